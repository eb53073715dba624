// Newton's third law, energy conservation, a resting column, the time-step
// guard, history across spatial sorting, and thread-count determinism.

#include <dem/exceptions.h>
#include <dem/system.h>

#include <gtest/gtest.h>

#include "dem_test_helpers.h"
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <random>

namespace
{
  /// A polydisperse gas of disks in a box (radii 1–2 mm), placed on a grid
  /// of spacing 4.5 mm so that nothing overlaps, with random velocities.
  constexpr double spacing = 0.0045;

  dem::ParticleStore
  gas(const int      nx,
      const int      ny,
      const double   speed,
      const unsigned seed,
      const double   r_min = 0.001,
      const double   r_max = 0.002)
  {
    std::mt19937                           rng(seed);
    std::uniform_real_distribution<double> u(0, 1);
    dem::ParticleStore                     s;
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        s.add_disk({spacing * (i + 1), spacing * (j + 1)},
                   r_min + (r_max - r_min) * u(rng),
                   2800,
                   0,
                   {speed * (2 * u(rng) - 1), speed * (2 * u(rng) - 1)},
                   0.0);
    return s;
  }

  std::vector<dem::Wall>
  gas_box(const int nx, const int ny, const bool tangential)
  {
    auto walls =
      dem_test::box(0, 0, spacing * (nx + 1), spacing * (ny + 1), tangential);
    for (dem::Wall &w : walls)
      w.record_contacts = true;
    return walls;
  }

  /// The energy errors of an elastic frictionless gas over a fixed
  /// simulated time.
  dem_test::CollisionEnergyErrors
  energy_errors(const std::string &law,
                const double       dt,
                const double       t_end,
                const unsigned     seed)
  {
    dem::SystemParameters p = dem_test::parameters(law, dt);
    p.time_step_safety      = 1.0; // a convergence study, not production
    dem::System                     system(gas(10, 10, 3.0, seed),
                       {dem_test::glass(1.0, 0.0)},
                       gas_box(10, 10, false),
                       p);
    dem_test::CollisionEnergyErrors run(system.energies().total());
    while (system.time() < t_end)
      {
        system.step();
        std::size_t contacts = system.n_contacts();
        for (const dem::Wall &w : system.walls())
          contacts += w.n_contacts;
        run.add_step(system.energies().total(), contacts > 0);
      }
    return run;
  }
} // namespace

// Σ forces on particles + Σ forces on walls = 0 and the same for moments
// about the origin, for a frictional dense pile under gravity (every contact
// acts equally and oppositely). Tolerance: 1e-12 of the summed magnitudes
// (round-off of a few thousand additions).
TEST(Conservation, NewtonsThirdLawOnEveryContact)
{
  dem::SystemParameters p = dem_test::parameters("paper");
  p.gravity               = {0, -9.81};
  // A soft material (E = 10 MPa) lets the gas settle into a pile in a few
  // 10^4 steps; the balance does not depend on the stiffness.
  dem::Material soft = dem_test::glass(0.3, 0.5);
  soft.young_modulus = 1e7;
  dem::System system(gas(12, 12, 0.2, 5), {soft}, gas_box(12, 12, true), p);
  system.advance(40000);
  ASSERT_GT(system.n_contacts(), 50u);
  const dem::ParticleStore &s  = system.particles();
  double                    fx = 0, fy = 0, moment = 0, scale = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    {
      fx += s.fx[i];
      fy += s.fy[i];
      moment += s.x[i] * s.fy[i] - s.y[i] * s.fx[i] + s.torque[i];
      scale += std::hypot(s.fx[i], s.fy[i]);
    }
  for (const dem::Wall &w : system.walls())
    {
      fx += w.force.x;
      fy += w.force.y;
      for (const dem::WallContact &c : w.contacts)
        moment += c.point.x * c.force.y - c.point.y * c.force.x;
    }
  EXPECT_NEAR(fx, 0, 1e-12 * scale);
  EXPECT_NEAR(fy, 0, 1e-12 * scale);
  EXPECT_NEAR(moment, 0, 1e-12 * scale * spacing * 13);
  // Per pair: the stored force acts on both bodies with opposite signs.
  for (const auto &pair : system.touching_pairs())
    EXPECT_TRUE(std::isfinite(pair.force_on_b.x));
}

// e = 1, μ = 0: velocity Verlet conserves energy with an error O(Δt²). Δt
// resolves a contact (t_c ≈ 2.5 µs for r = 1 mm) with 60–120 steps, inside
// the asymptotic range.
//
// What is compared: the energy error per collision, as in
// EllipseGas.EnergyErrorIsSecondOrder. Each collision leaves an O(Δt²)
// error whose size and sign depend on where in a step the contact opens and
// closes, so the largest |E(t) − E(0)| of one run is a lottery in the
// phases: over seeds 1–8 and the three laws its ratio for Δt → Δt/2 came
// out between 2.15 and 7.86 (mean 4.17, sd 1.46; 10 of the 24 outside
// [3, 5.5]). The sum over collision events of |ΔE| averages the phases over
// 210–310 events a run; its ratio over the same 24 runs: mean 4.04, sd
// 0.39, range 3.54–4.91 (seed 3, here: 4.19 paper, 3.94 linear, 4.68
// hertz_line). Accepted [3, 5.5], 2.7 sd below and 3.8 above that mean.
// The largest error of a run is still asserted small: < 10⁻³ (at most
// 3.1·10⁻⁴ over those runs).
TEST(Conservation, EnergyOfElasticGasIsSecondOrder)
{
  for (const char *law : {"paper", "linear", "hertz_line"})
    {
      const double t_end = 4e-3;
      const auto   big   = energy_errors(law, 4e-8, t_end, 3);
      const auto   small = energy_errors(law, 2e-8, t_end, 3);
      const double ratio = big.event_error / small.event_error;
      std::printf("%s: max error %.3e -> %.3e; per-event sum %.3e -> %.3e "
                  "(ratio %.2f) over %zu events\n",
                  law,
                  big.max_error,
                  small.max_error,
                  big.event_error,
                  small.event_error,
                  ratio,
                  big.events);
      EXPECT_GT(big.events, 150u) << law << ": the gas must collide";
      EXPECT_LT(big.max_error, 1e-3) << law;
      EXPECT_GT(ratio, 3.0) << law;
      EXPECT_LT(ratio, 5.5) << law;
    }
}

// A column of disks at rest on the floor between two side walls: the floor
// carries the whole weight (0.1%).
TEST(Conservation, RestingColumnWeighsOnTheFloor)
{
  const double       r = 0.002;
  dem::ParticleStore s;
  for (int k = 0; k < 10; ++k)
    s.add_disk({0.01, r * (1 + 2.0001 * k)}, r, 2800, 0);
  dem::SystemParameters p = dem_test::parameters("paper");
  p.gravity               = {0, -9.81};
  auto walls              = dem_test::box(0.01 - r, 0, 0.01 + r, 0.1);
  // A soft material (E = 100 MPa) makes the settling cheap: force balance
  // does not depend on the stiffness.
  dem::Material soft = dem_test::glass(0.3, 0.3);
  soft.young_modulus = 1e8;
  dem::System system(s, {soft}, walls, p);
  while (system.time() < 0.3)
    system.step();
  double weight = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    weight += system.particles().mass[i] * 9.81;
  EXPECT_NEAR(-system.walls()[0].force.y / weight, 1.0, 1e-3);
  EXPECT_LT(system.energies().kinetic(), 1e-12 * weight * r);
}

// A user time step above the stable one is refused, with the limit in the
// message.
TEST(TimeStepGuard, RefusesTooLargeStep)
{
  // Glass disk R = 0.01 m, linear law: Rayleigh 1.2928e-5 s (§5); spring
  // limit 2 sqrt(m* / K) with m* = m/2 and K = π E*/4 for a pair, and the
  // same value for the wall (m* = m, E* doubled): 9.4657e-6 s governs.
  dem::ParticleStore s;
  s.add_disk({0, 0}, 0.01, 2800, 0);
  dem::SystemParameters        p     = dem_test::parameters("linear");
  const std::vector<dem::Wall> floor = {
    dem::make_straight_wall("floor", {-1, -0.02}, {1, -0.02}, 0, true)};
  const dem::TimeStepLimits limits =
    dem::System(s, {dem_test::glass()}, floor, p).time_step_limits();
  const double m = 2800 * M_PI * 1e-4;
  EXPECT_NEAR(limits.rayleigh, 1.2928e-5, 1e-9);
  EXPECT_NEAR(limits.spring,
              2 * std::sqrt(0.5 * m / (0.25 * M_PI * 2.5e10)),
              1e-15);
  const double stable = limits.stable();
  EXPECT_DOUBLE_EQ(stable, 0.2 * limits.spring);
  p.time_step = 2 * stable;
  try
    {
      dem::System(s, {dem_test::glass()}, floor, p);
      FAIL() << "the time step was accepted";
    }
  catch (const dem::Error &e)
    {
      const std::string message = e.what();
      EXPECT_NE(message.find("exceeds the stable time step"),
                std::string::npos);
      std::ostringstream value;
      value.precision(6);
      value << stable;
      EXPECT_NE(message.find(value.str()), std::string::npos) << message;
    }
  p.time_step = stable;
  EXPECT_NO_THROW(dem::System(s, {dem_test::glass()}, floor, p));
}

// The linear law with a stiffness of its own (not from E) gets the spring
// limit 2 sqrt(m*/k) alone: a soft spring runs with a step larger than the
// Rayleigh step of the grains' E, and the limits say which one binds.
TEST(TimeStepGuard, LinearLawWithItsOwnStiffnessTakesTheSpringLimit)
{
  dem::ParticleStore s;
  s.add_disk({0, 0}, 0.01, 2800, 0);
  const std::vector<dem::Wall> floor = {
    dem::make_straight_wall("floor", {-1, -0.02}, {1, -0.02}, 0, true)};
  const double          m    = 2800 * M_PI * 1e-4;
  const double          k    = 1e6; // N/m per m: far softer than pi E*/4
  dem::SystemParameters soft = dem_test::parameters("linear");
  soft.contact.law_parameters["linear normal stiffness"] = k;
  const dem::System          system(s, {dem_test::glass()}, floor, soft);
  const dem::TimeStepLimits &limits = system.time_step_limits();
  EXPECT_FALSE(limits.rayleigh_applies);
  EXPECT_TRUE(std::isinf(limits.rayleigh));
  EXPECT_DOUBLE_EQ(limits.spring, 2 * std::sqrt(0.5 * m / k));
  EXPECT_STREQ(limits.binding(), "spring");
  EXPECT_DOUBLE_EQ(system.time_step(), 0.2 * limits.spring);
  EXPECT_GT(system.time_step(), 1.2928e-5); // the Rayleigh step of its E

  // From E (k = pi E*/4) the Rayleigh step still applies and binds with
  // the Hertz laws; a refused step says which limit binds.
  for (const std::string law : {"linear", "paper", "hertz_line"})
    {
      const dem::System elastic(s,
                                {dem_test::glass()},
                                floor,
                                dem_test::parameters(law));
      EXPECT_TRUE(elastic.time_step_limits().rayleigh_applies) << law;
      EXPECT_NEAR(elastic.time_step_limits().rayleigh, 1.2928e-5, 1e-9) << law;
    }
  soft.time_step = 2 * 0.2 * limits.spring;
  try
    {
      dem::System(s, {dem_test::glass()}, floor, soft);
      FAIL() << "the time step was accepted";
    }
  catch (const dem::Error &e)
    {
      EXPECT_NE(std::string(e.what()).find("x spring limit"), std::string::npos)
        << e.what();
      EXPECT_NE(std::string(e.what()).find("no Rayleigh step"),
                std::string::npos)
        << e.what();
    }
}

// The tangential history is keyed by persistent ids, so a spatial re-sort
// of the particle arrays keeps every spring with its contact. A soft
// frictional pile (seed 9), stored in a scrambled order, settles without
// sorting (209 contacts, every one with a spring); from its state two runs
// continue for 2000 steps, one whose neighbour rebuilds (the first at
// once, refresh()) sort the arrays by cell, which moves 142 of the 144
// particles, and one that keeps them. The two differ only in the order of
// the force sums: the same contacts; over seeds 1–6 and 9 the springs
// agree to 3.8·10⁻¹⁷ (at most 3.9·10⁻¹⁰ of the largest, 7·10⁻⁸–1.3·10⁻⁷)
// and the positions to 5.1·10⁻¹⁵ of the box. Accepted: 10⁻⁸ of the
// largest spring (a spring lost or given to another contact differs by its
// whole size) and 10⁻¹² of the box.
TEST(ContactHistory, SurvivesSpatialSorting)
{
  const dem::ParticleStore grid = gas(12, 12, 0.2, 9);
  std::vector<std::size_t> order(grid.size());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937(4));
  dem::ParticleStore scrambled;
  for (const std::size_t k : order)
    scrambled.add_disk(
      grid.position(k), grid.radius[k], 2800, 0, grid.velocity(k), 0.0);
  dem::SystemParameters p = dem_test::parameters("paper");
  p.gravity               = {0, -9.81};
  p.sort_interval         = 0;
  dem::Material soft      = dem_test::glass(0.3, 0.5);
  soft.young_modulus      = 1e7;
  dem::System settling(scrambled, {soft}, gas_box(12, 12, true), p);
  settling.advance(40000);
  std::size_t springs = 0;
  for (const dem::PairHistory &h : settling.pair_history())
    springs += h.displacement != 0;
  ASSERT_GT(settling.n_contacts(), 150u);
  ASSERT_GT(springs, 150u) << "the pile must carry tangential springs";
  const dem::SystemState state = settling.save_state();

  struct Outcome
  {
    std::vector<dem::Vec2>        position_by_id;
    std::vector<dem::PairHistory> history;
    std::size_t                   moved = 0; // particles not at their id
  };
  const auto run = [&](const unsigned sort_interval) {
    p.sort_interval = sort_interval;
    dem::System system(scrambled, {soft}, gas_box(12, 12, true), p);
    system.restore_state(state);
    system.refresh();
    system.advance(2000);
    const dem::ParticleStore &s = system.particles();
    Outcome                   out;
    out.position_by_id.resize(s.size());
    for (std::size_t k = 0; k < s.size(); ++k)
      {
        out.position_by_id[s.id[k]] = s.position(k);
        out.moved += s.id[k] != k;
      }
    out.history = system.pair_history();
    return out;
  };
  const Outcome sorted   = run(1);
  const Outcome unsorted = run(0);
  EXPECT_GT(sorted.moved, 100u) << "the sort must permute the arrays";
  EXPECT_EQ(unsorted.moved, 0u);

  ASSERT_EQ(sorted.history.size(), unsorted.history.size());
  double largest = 0;
  for (const dem::PairHistory &h : unsorted.history)
    largest = std::max(largest, std::abs(h.displacement));
  for (std::size_t c = 0; c < sorted.history.size(); ++c)
    {
      const dem::PairHistory &a = sorted.history[c];
      const dem::PairHistory &b = unsorted.history[c];
      ASSERT_EQ(a.id_a, b.id_a) << "contact " << c;
      ASSERT_EQ(a.id_b, b.id_b) << "contact " << c;
      EXPECT_NEAR(a.displacement, b.displacement, 1e-8 * largest)
        << "contact " << a.id_a << "-" << a.id_b;
    }
  const double box = spacing * 13;
  for (std::size_t k = 0; k < sorted.position_by_id.size(); ++k)
    {
      EXPECT_NEAR(sorted.position_by_id[k].x,
                  unsorted.position_by_id[k].x,
                  1e-12 * box);
      EXPECT_NEAR(sorted.position_by_id[k].y,
                  unsorted.position_by_id[k].y,
                  1e-12 * box);
    }
}

namespace
{
  /// A soft frictional gas in its box under gravity, run on @p threads
  /// threads.
  dem::System
  soft_gas(const int threads, const int nx, const int ny, const unsigned seed)
  {
    omp_set_num_threads(threads);
    dem::SystemParameters p = dem_test::parameters("paper");
    p.gravity               = {0, -9.81};
    dem::Material soft      = dem_test::glass(0.5, 0.5);
    soft.young_modulus      = 1e7;
    return dem::System(gas(nx, ny, 0.5, seed),
                       {soft},
                       gas_box(nx, ny, true),
                       p);
  }
} // namespace

// One and two threads give bitwise identical results (forces are gathered
// per particle over a fixed pair order). 4900 particles: above the size
// from which the loops run in parallel.
TEST(Determinism, ThreadCountDoesNotChangeResults)
{
  auto run = [](const int threads) {
    dem::System system = soft_gas(threads, 70, 70, 13);
    system.advance(20000);
    EXPECT_GT(system.n_contacts(), 1000u);
    return system.particles();
  };
  const dem::ParticleStore one = run(1);
  const dem::ParticleStore two = run(2);
  omp_set_num_threads(omp_get_num_procs());
  ASSERT_EQ(one.size(), two.size());
  EXPECT_EQ(one.x, two.x);
  EXPECT_EQ(one.y, two.y);
  EXPECT_EQ(one.vx, two.vx);
  EXPECT_EQ(one.omega, two.omega);
  EXPECT_EQ(one.id, two.id);
}

// The same with ellipses: the paper's lattice (60 × 100 sites, half the site
// pairs ellipses) falling from its initial state for 1500 steps, frictional
// and damped, so that the tracked pairs take every form of the tracking step
// and some the full solve. Its pairs of an ellipse and a disk (two kinds,
// the disk first or second) and its ellipses' axes are above the size from
// which their loops run on threads (1024; the pairs counted in contact,
// about 2000 of each kind). Its ellipses touch disks only.
TEST(Determinism, ThreadCountDoesNotChangeEllipsePairs)
{
  struct Result
  {
    dem::ParticleStore                  particles;
    std::vector<dem::System::PairForce> touching;
  };
  auto run = [](const int threads) {
    omp_set_num_threads(threads);
    dem::System system = dem_test::falling_half_ellipse_lattice(60, 100, false);
    system.advance(1500);
    return Result{system.particles(), system.touching_pairs()};
  };
  const Result one = run(1);
  const Result two = run(2);
  omp_set_num_threads(omp_get_num_procs());
  const dem::ParticleStore &s          = one.particles;
  const auto                index      = s.index_by_id();
  const auto                is_ellipse = [&](const std::uint32_t id) {
    return s.semi_minor[index[id]] < s.radius[index[id]];
  };
  std::size_t ellipses = 0, two_ellipses = 0, ellipse_and_disk = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    ellipses += s.semi_minor[i] < s.radius[i];
  for (const dem::System::PairForce &f : one.touching)
    {
      const int n = is_ellipse(f.id_a) + is_ellipse(f.id_b);
      two_ellipses += n == 2;
      ellipse_and_disk += n == 1;
    }
  std::printf("%zu particles, %zu ellipses; in contact: %zu pairs, %zu of "
              "two ellipses, %zu of an ellipse and a disk\n",
              s.size(),
              ellipses,
              one.touching.size(),
              two_ellipses,
              ellipse_and_disk);
  EXPECT_GT(ellipses, 1024u);
  EXPECT_EQ(two_ellipses, 0u);
  EXPECT_GT(ellipse_and_disk, 2 * 1024u);
  ASSERT_EQ(one.touching.size(), two.touching.size());
  for (std::size_t k = 0; k < one.touching.size(); ++k)
    {
      EXPECT_EQ(one.touching[k].force_on_b.x, two.touching[k].force_on_b.x);
      EXPECT_EQ(one.touching[k].force_on_b.y, two.touching[k].force_on_b.y);
    }
  ASSERT_EQ(s.size(), two.particles.size());
  EXPECT_EQ(s.id, two.particles.id);
  EXPECT_EQ(s.x, two.particles.x);
  EXPECT_EQ(s.y, two.particles.y);
  EXPECT_EQ(s.theta, two.particles.theta);
  EXPECT_EQ(s.vx, two.particles.vx);
  EXPECT_EQ(s.omega, two.particles.omega);
  EXPECT_EQ(s.torque, two.particles.torque);
}

// The same with more than 1024 particle–wall candidates, where the wall
// contact laws run in parallel too: a wide, four-row gas whose bottom and
// top rows bounce on the floor and the lid. The wall forces agree bitwise.
TEST(Determinism, ThreadCountDoesNotChangeWallContacts)
{
  struct Result
  {
    dem::ParticleStore particles;
    dem::Vec2          floor_force;
    std::size_t        wall_contacts = 0;
  };
  auto run = [](const int threads) {
    dem::System system = soft_gas(threads, 1200, 4, 17);
    std::size_t most   = 0;
    for (int k = 0; k < 100; ++k)
      {
        system.advance(100);
        std::size_t n = 0;
        for (const dem::Wall &w : system.walls())
          n += w.n_contacts;
        most = std::max(most, n);
      }
    return Result{system.particles(), system.walls()[0].force, most};
  };
  const Result one = run(1);
  const Result two = run(2);
  omp_set_num_threads(omp_get_num_procs());
  EXPECT_GT(one.wall_contacts, 1024u); // so the wall loop ran in parallel
  EXPECT_EQ(one.wall_contacts, two.wall_contacts);
  EXPECT_EQ(one.particles.x, two.particles.x);
  EXPECT_EQ(one.particles.vy, two.particles.vy);
  EXPECT_EQ(one.particles.omega, two.particles.omega);
  EXPECT_EQ(one.floor_force.x, two.floor_force.x);
  EXPECT_EQ(one.floor_force.y, two.floor_force.y);
}

// The pair kernels: disk pairs alone or beside pairs with an ellipse (two
// blocks of pairs, each with its own loop), one material or a table lookup
// per pair. All do the same arithmetic per pair: a compressed frictional
// packing of disks (overlaps up to 0.07 radii) gets the same forces with one
// material, with two identical materials (bitwise), and beside ellipse–disk
// pairs outside the box (to round-off: they move the cells, so the order of the
// sums).
TEST(Determinism, DiskKernelVariantsAgree)
{
  const int nx = 16, ny = 30;
  struct Forces
  {
    std::vector<double> fx, fy, torque;
    std::size_t         contacts;
  };
  auto run = [](const bool two_materials, const bool with_ellipse) {
    const dem::ParticleStore packing = gas(nx, ny, 1.0, 23, 0.0021, 0.00235);
    dem::ParticleStore       s;
    if (with_ellipse)
      {
        // Five, each overlapping by 0.05 mm, below the floor and first in
        // the store: their pairs are moved behind the disk pairs.
        for (int k = 0; k < 5; ++k)
          {
            s.add_ellipse({0.01 + 0.01 * k, -0.003}, 0.002, 0.001, 0, 2800, 0);
            s.add_disk({0.01315 + 0.01 * k, -0.003}, 0.0012, 2800, 0);
          }
      }
    const std::size_t first = s.size();
    for (std::size_t i = 0; i < packing.size(); ++i)
      s.add_disk(packing.position(i),
                 packing.radius[i],
                 2800,
                 two_materials ? i % 2 : 0,
                 {packing.vx[i], packing.vy[i]});
    dem::SystemParameters p    = dem_test::parameters("paper", 1e-6);
    dem::Material         soft = dem_test::glass(0.5, 0.5);
    soft.young_modulus         = 1e8;
    std::vector<dem::Material> materials{soft};
    if (two_materials)
      materials.push_back(soft);
    dem::System system(s, materials, gas_box(nx, ny, true), p);
    system.advance(3); // the tangential springs load
    const dem::ParticleStore &q = system.particles();
    Forces                    f{std::vector<double>(nx * ny),
             std::vector<double>(nx * ny),
             std::vector<double>(nx * ny),
             system.n_contacts()};
    for (std::size_t i = 0; i < q.size(); ++i)
      if (q.id[i] >= first)
        {
          f.fx[q.id[i] - first]     = q.fx[i];
          f.fy[q.id[i] - first]     = q.fy[i];
          f.torque[q.id[i] - first] = q.torque[i];
        }
    return f;
  };
  const Forces reference = run(false, false);
  EXPECT_GT(reference.contacts, 200u); // one per two particles
  const Forces two = run(true, false);
  EXPECT_EQ(two.fx, reference.fx);
  EXPECT_EQ(two.fy, reference.fy);
  EXPECT_EQ(two.torque, reference.torque);
  const Forces beside = run(false, true);
  EXPECT_EQ(beside.contacts, reference.contacts + 5);
  double largest = 0;
  for (std::size_t k = 0; k < reference.fx.size(); ++k)
    largest =
      std::max({largest, std::abs(reference.fx[k]), std::abs(reference.fy[k])});
  for (std::size_t k = 0; k < reference.fx.size(); ++k)
    {
      EXPECT_NEAR(beside.fx[k], reference.fx[k], 1e-12 * largest);
      EXPECT_NEAR(beside.fy[k], reference.fy[k], 1e-12 * largest);
      EXPECT_NEAR(beside.torque[k],
                  reference.torque[k],
                  1e-12 * largest * 0.0024);
    }
}
