// Ellipse dynamics through the whole System (doc/design.md §2.1–2.5): resting
// on the flat side, energy and momentum conservation, the equal-curvature
// circle of the contact law, circles as ellipses, deep overlaps and the
// off-centre torque.

#include <dem/contact_law.h>
#include <dem/ellipse_geometry.h>
#include <dem/exceptions.h>
#include <dem/laws/paper_normal_law.h>
#include <dem/specimen.h>
#include <dem/system.h>

#include <gtest/gtest.h>

#include "dem_test_helpers.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace
{
  using dem::Vec2;

  constexpr double pi       = 3.14159265358979323846;
  constexpr double infinity = std::numeric_limits<double>::infinity();

  /// Parameters with the time step set to `fraction` × the stable one of
  /// the scene (doc/design.md §2.5).
  dem::SystemParameters
  with_step_fraction(dem::SystemParameters             p,
                     const dem::ParticleStore         &s,
                     const std::vector<dem::Material> &materials,
                     const std::vector<dem::Wall>     &walls,
                     const double                      fraction)
  {
    p.time_step       = 0;
    const double step = dem::System(s, materials, walls, p).time_step();
    p.time_step       = fraction * step;
    return p;
  }

  /// Index of every particle by id (the System sorts its store).
  std::size_t
  index_of(const dem::System &system, const std::uint32_t id)
  {
    return system.particles().index_by_id()[id];
  }

  /// A gas from the random packing (doc/design.md §2.1) in a square of side
  /// `width` (cells of (1 + gap) × the largest diameter): radii 0.8–1 mm, a
  /// fraction of ellipses of aspect ratio 2, random velocities up to
  /// `speed` and spins up to speed / (2b).
  dem::ParticleStore
  gas(const double   width,
      const double   ellipse_fraction,
      const double   speed,
      const unsigned seed,
      const double   gap = 0.05)
  {
    dem::RandomPackingParameters p;
    p.width              = width;
    p.height             = width;
    p.min_radius         = 0.0008;
    p.max_radius         = 0.001;
    p.ellipse_fraction   = ellipse_fraction;
    p.aspect_ratio       = 2;
    p.gap                = gap;
    p.seed               = seed;
    p.disk_density       = 2800;
    p.ellipse_density    = 2800;
    dem::ParticleStore s = dem::make_random_packing(p);
    std::mt19937       rng(seed + 1000);
    for (std::size_t i = 0; i < s.size(); ++i)
      {
        s.vx[i] = speed * (2 * dem::uniform_real(rng) - 1);
        s.vy[i] = speed * (2 * dem::uniform_real(rng) - 1);
        s.omega[i] =
          0.5 * speed / s.semi_minor[i] * (2 * dem::uniform_real(rng) - 1);
      }
    return s;
  }

  template <typename F>
  std::string
  error_message(F &&f)
  {
    try
      {
        f();
      }
    catch (const dem::Error &e)
      {
        return e.what();
      }
    return "";
  }
} // namespace

// ---------------------------------------------------------------------------
// An ellipse dropped tilted comes to rest on its flat side.
// ---------------------------------------------------------------------------

// a = 2b = 2 cm, tilted 45°, released 2 mm above a frictional floor
// (e = 0.1, μ = 0.1). It lands on its lower flank, tips over, slides and
// rocks about θ = 0 and comes to rest lying flat: |θ mod π| < 1e-3 rad
// (observed 1e-4), the centre at the height b − δ_w of the weight's
// equilibrium overlap (F_paper(δ_w; R = a²/b, flat wall) = m g, solved by
// bisection here) to 1e-3 δ_w, and kinetic energy below 1e-7 m g b
// (observed ~1e-9: the residual rocking of 1e-4 rad).
//
// The material is soft (E = 30 kPa, δ_w = 3.5% of b), on purpose: the model
// has no rolling resistance, so once the ellipse rolls without slipping only
// the contact dashpots damp its rocking, at a rate that scales as
// (δ_w/b)^{3/2}. This one decays with a time constant of ~9 s; a glass
// ellipse (δ_w/b ~ 1e-8) would rock for ever in any feasible run.
TEST(EllipseDrop, ComesToRestOnItsFlatSide)
{
  const double  a = 0.02, b = 0.01, theta0 = pi / 4, g = 9.81;
  dem::Material soft  = dem_test::glass(0.1, 0.1);
  soft.young_modulus  = 3e4;
  const double height = std::sqrt(a * a * std::sin(theta0) * std::sin(theta0) +
                                  b * b * std::cos(theta0) * std::cos(theta0));
  dem::ParticleStore s;
  s.add_ellipse({0, height + 0.002}, a, b, theta0, 2800, 0);
  const std::vector<dem::Wall> floor = {
    dem::make_straight_wall("floor", {-1, 0}, {1, 0}, 0, true)};
  dem::SystemParameters p = dem_test::parameters("paper");
  p.gravity               = {0, -g};
  p                       = with_step_fraction(p, s, {soft}, floor, 0.5);
  dem::System system(s, {soft}, floor, p);
  // The rocking decays as exp(−t/9 s) from ~0.05 rad: 60 s leave 1e-4 rad.
  system.advance(static_cast<std::uint64_t>(60.0 / system.time_step()));

  const dem::ParticleStore &q = system.particles();
  const double              m = q.mass[0];
  const dem::PairProperties wall_pair =
    dem::make_pair_properties(soft, soft, true, p.contact);
  double lo = 0, hi = 0.1 * b;
  for (int k = 0; k < 200; ++k)
    {
      const double mid = 0.5 * (lo + hi);
      (dem::PaperNormalLaw::evaluate(mid, a * a / b, infinity, wall_pair)
             .force < m * g ?
         lo :
         hi)           = mid;
    }
  const double delta_w = lo;
  const double tilt    = std::remainder(q.theta[0], pi);
  std::printf("after %.0f s: tilt %.2e rad, height %.7f m (b - delta_w = "
              "%.7f m), kinetic energy %.2e m g b\n",
              system.time(),
              tilt,
              q.y[0],
              b - delta_w,
              system.energies().kinetic() / (m * g * b));
  EXPECT_NEAR(delta_w / b, 0.035, 0.005);
  EXPECT_LT(std::abs(tilt), 1e-3);
  EXPECT_NEAR(q.y[0], b - delta_w, 1e-3 * delta_w);
  EXPECT_LT(system.energies().kinetic(), 1e-7 * m * g * b);
}

// ---------------------------------------------------------------------------
// Energy of an elastic frictionless gas: O(Δt²).
// ---------------------------------------------------------------------------

namespace
{
  /// The energy errors of a run, and how many of its collision events had
  /// a wall or a particle pair in touch.
  struct EnergyRun
  {
    dem_test::CollisionEnergyErrors errors;
    std::size_t                     wall_events = 0;
    std::size_t                     pair_events = 0;
  };

  /**
   * A 3 cm box of 100 particles (half ellipses), e = 1, μ = 0, no gravity,
   * run for 4 ms; the collision events as in
   * dem_test::CollisionEnergyErrors (between events E is the kinetic energy
   * of free flight).
   */
  EnergyRun
  energy_run(const std::string &law, const double dt)
  {
    const double width = 0.03;
    dem::System  system(gas(width, 0.5, 4.0, 1),
                       {dem_test::glass(1.0, 0.0)},
                       dem_test::box(0, 0, width, width),
                       dem_test::parameters(law, dt));
    EXPECT_LT(dt, 0.5 * system.time_step_limits().stable());
    EXPECT_TRUE(system.particles().has_ellipses());
    EnergyRun run{dem_test::CollisionEnergyErrors(system.energies().total())};
    bool      wall_seen = false, pair_seen = false;
    while (system.time() < 4e-3)
      {
        system.step();
        std::size_t wall_contacts = 0;
        for (const dem::Wall &w : system.walls())
          wall_contacts += w.n_contacts;
        const std::size_t pair_contacts = system.n_contacts();
        wall_seen |= wall_contacts > 0;
        pair_seen |= pair_contacts > 0;
        const bool touching = wall_contacts + pair_contacts > 0;
        if (run.errors.add_step(system.energies().total(), touching))
          {
            run.wall_events += wall_seen;
            run.pair_events += pair_seen;
          }
        if (!touching)
          wall_seen = pair_seen = false;
      }
    return run;
  }
} // namespace

// e = 1, μ = 0: translational + rotational + elastic energy is conserved up
// to the O(Δt²) error of velocity Verlet. Δt = 5e-8 s and 2.5e-8 s resolve a
// contact (~1.5 µs) with 30 and 60 steps, well below the stable step
// (1.1e-7 s).
//
// What is compared: the energy error per collision. The force has a kink at
// δ = 0 (F ∝ δ near contact for both laws), so each collision leaves an
// energy error of O(Δt²) whose size and sign depend on where in a step the
// contact opens and closes (one disk hitting a wall: −8.7e-4 … +9.6e-4 of E
// for the same Δt, and exactly ×1/4 at Δt/2 with the same phase). Over a
// run these add up like a random walk, so the largest |E(t) − E(0)| of one
// run is a lottery in the phases: its ratio for Δt → Δt/2 came out between
// 1.7 and 11 for the gases, seeds and laws tried (3.2 and 2.8 here). The
// sum over collision events of |ΔE| averages the phases over ~600 events
// (about 100 with walls), and its ratio is 4 within the statistical spread
// of ~200 effective events (observed 3.7–4.5, here 3.87 paper and 4.34 linear);
// accepted [3, 5.5]. The largest error of the run is still asserted small, with
// room for its lottery: < 10⁻² at Δt and < 2.5·10⁻³ at Δt/2 (here 1.4·10⁻³
// and 4.2·10⁻⁴ paper, 6.0·10⁻⁴ and 2.1·10⁻⁴ linear; over seeds 1–8 at most
// 3.5·10⁻³ and 4.4·10⁻⁴, paper, and the per-event ratio 3.7–4.5).
//
// The `paper` law depends on the curvature radii, which change as an
// ellipse turns during a contact, so F·n is not exactly the gradient of its
// elastic energy: a Δt-independent floor remains, far below the Δt² error
// here (it shows at Δt/4, ratio 3.8). The `linear` law has no such floor.
TEST(EllipseGas, EnergyErrorIsSecondOrder)
{
  for (const std::string law : {"paper", "linear"})
    {
      const EnergyRun big   = energy_run(law, 5e-8);
      const EnergyRun small = energy_run(law, 2.5e-8);
      const double    ratio = big.errors.event_error / small.errors.event_error;
      std::printf("%s: max error %.3e -> %.3e (ratio %.2f); per-event sum "
                  "%.3e -> %.3e (ratio %.2f); %zu events (%zu with walls, "
                  "%zu with particle pairs)\n",
                  law.c_str(),
                  big.errors.max_error,
                  small.errors.max_error,
                  big.errors.max_error / small.errors.max_error,
                  big.errors.event_error,
                  small.errors.event_error,
                  ratio,
                  big.errors.events,
                  big.wall_events,
                  big.pair_events);
      EXPECT_GT(big.errors.events, 400u) << law;
      EXPECT_GT(big.wall_events, 50u) << law;
      EXPECT_GT(big.pair_events, 300u) << law;
      EXPECT_LT(big.errors.max_error, 1e-2) << law;
      EXPECT_LT(small.errors.max_error, 2.5e-3) << law;
      EXPECT_GT(ratio, 3.0) << law;
      EXPECT_LT(ratio, 5.5) << law;
    }
}

// ---------------------------------------------------------------------------
// Momentum and angular momentum of a free ellipse gas.
// ---------------------------------------------------------------------------

// 289 ellipses, no walls, no gravity, μ = 0, e = 0.8, nearly touching at
// the start and imploding towards their centre while turning
// (v = −c (x − x₀) + Ω ẑ × (x − x₀) + noise, random spins). Every pair force
// acts equally and oppositely at one contact point, so total linear
// momentum Σ m v and angular momentum Σ m x × v + Σ I ω are invariants, and
// velocity Verlet keeps them exactly (each half kick adds Σ torques = 0, the
// drift adds v × v = 0): only round-off remains. Tolerance 1e-10 relative
// (of Σ m|v| and of |L(0)|, which the imposed rotation makes comparable
// with Σ m |x × v|); observed 5e-16 and 4e-14. Many collisions must have
// happened: ≥ 1500 new contacts (observed 2300). A soft material
// (E = 100 MPa, overlaps ≤ 3% of b) makes a free flight take few steps;
// the invariants do not depend on the stiffness.
TEST(EllipseGas, MomentumAndAngularMomentumAreConserved)
{
  const double       width = 0.05;
  dem::ParticleStore s     = gas(width, 1.0, 2.0, 7, 0.01);
  const Vec2         centre{0.5 * width, 0.5 * width};
  for (std::size_t i = 0; i < s.size(); ++i)
    {
      const Vec2 r = s.position(i) - centre;
      s.vx[i] += -100 * r.x - 100 * r.y;
      s.vy[i] += -100 * r.y + 100 * r.x;
    }
  dem::Material soft                         = dem_test::glass(0.8, 0.0);
  soft.young_modulus                         = 1e8;
  const std::vector<dem::Material> materials = {soft};
  const dem::SystemParameters      p =
    with_step_fraction(dem_test::parameters("paper"), s, materials, {}, 0.5);
  dem::System system(s, materials, {}, p);

  auto momentum = [&] {
    const dem::ParticleStore &q  = system.particles();
    double                    px = 0, py = 0, l = 0, p_scale = 0, l_scale = 0;
    for (std::size_t i = 0; i < q.size(); ++i)
      {
        px += q.mass[i] * q.vx[i];
        py += q.mass[i] * q.vy[i];
        const double orbital = q.mass[i] * cross(q.position(i), q.velocity(i));
        l += orbital + q.inertia[i] * q.omega[i];
        p_scale += q.mass[i] * norm(q.velocity(i));
        l_scale += std::abs(orbital) + std::abs(q.inertia[i] * q.omega[i]);
      }
    return std::array<double, 5>{px, py, l, p_scale, l_scale};
  };
  const auto start = momentum();
  EXPECT_GT(std::abs(start[2]), 0.2 * start[4]);

  using PairSet = std::set<std::pair<std::uint32_t, std::uint32_t>>;
  PairSet     touching;
  std::size_t new_contacts = 0;
  double      worst_p = 0, worst_l = 0;
  while (system.time() < 0.01)
    {
      system.step();
      if (system.step_count() % 2 == 1)
        continue; // a contact lasts ~30 steps: every other step sees it
      PairSet now;
      for (const auto &c : system.touching_pairs())
        now.emplace(std::min(c.id_a, c.id_b), std::max(c.id_a, c.id_b));
      for (const auto &pair : now)
        new_contacts += touching.count(pair) == 0;
      touching.swap(now);
      if (system.step_count() % 50 == 0)
        {
          const auto m = momentum();
          worst_p =
            std::max(worst_p,
                     std::hypot(m[0] - start[0], m[1] - start[1]) / start[3]);
          worst_l =
            std::max(worst_l, std::abs(m[2] - start[2]) / std::abs(start[2]));
        }
    }
  std::printf("%llu steps, %zu new contacts; largest relative change of "
              "momentum %.2e, of angular momentum %.2e\n",
              static_cast<unsigned long long>(system.step_count()),
              new_contacts,
              worst_p,
              worst_l);
  EXPECT_GT(new_contacts, 1500u);
  EXPECT_LT(worst_p, 1e-10);
  EXPECT_LT(worst_l, 1e-10);
}

// ---------------------------------------------------------------------------
// The equal-curvature circle (doc/design.md §2.2–2.3).
// ---------------------------------------------------------------------------

// A disk (r = 1 cm) against an ellipse (a = 2 cm, b = 1 cm) at overlap
// δ = 1e-4 m, at rest, without gravity: along the major axis the contact
// force is the disk–disk force of the paper law with the tip radius
// R = b²/a, along the minor axis with R = a²/b (the paper's replacement
// circle). Checked for the ellipse turned by θ = 0 and 35° (the disk placed
// along the turned axis), against PaperNormalLaw::evaluate to 1e-10
// relative, the direction along the axis to 1e-12 and no torque on the
// ellipse (1e-12 |F| a): the geometry along an axis is exact, so only
// round-off differs.
TEST(EqualCurvatureCircle, DiskOnTheAxesOfAnEllipse)
{
  const double                a = 0.02, b = 0.01, r = 0.01, delta = 1e-4;
  const dem::Material         glass = dem_test::glass(0.5, 0.3);
  const dem::SystemParameters p     = dem_test::parameters("paper");
  const dem::PairProperties   pair =
    dem::make_pair_properties(glass, glass, false, p.contact);
  for (const double theta : {0.0, 35 * pi / 180})
    for (const bool major : {true, false})
      {
        const Vec2   axis   = dem::unit_vector(major ? theta : theta + pi / 2);
        const double half   = major ? a : b;
        const double radius = major ? b * b / a : a * a / b;
        dem::ParticleStore s;
        s.add_ellipse({0.1, 0.2}, a, b, theta, 2800, 0);
        s.add_disk(Vec2{0.1, 0.2} + (half + r - delta) * axis, r, 2650, 0);
        dem::System  system(s, {glass}, {}, p);
        const double expected =
          dem::PaperNormalLaw::evaluate(delta, r, radius, pair).force;
        const dem::ParticleStore &q    = system.particles();
        const std::size_t         disk = index_of(system, 1);
        const std::size_t         ell  = index_of(system, 0);
        const Vec2                f    = {q.fx[disk], q.fy[disk]};
        SCOPED_TRACE(std::string(major ? "major" : "minor") + " axis, theta " +
                     std::to_string(theta));
        EXPECT_NEAR(dot(f, axis) / expected, 1.0, 1e-10);
        EXPECT_LT(std::abs(cross(axis, f)), 1e-12 * expected);
        EXPECT_NEAR(q.fx[ell], -f.x, 1e-12 * expected);
        EXPECT_NEAR(q.fy[ell], -f.y, 1e-12 * expected);
        EXPECT_LT(std::abs(q.torque[ell]), 1e-12 * expected * a);
        // A different radius would be visible: R = r instead of b²/a
        // changes the force by more than 1e-4.
        EXPECT_GT(std::abs(
                    dem::PaperNormalLaw::evaluate(delta, r, r, pair).force /
                      expected -
                    1.0),
                  1e-4);
      }
}

// ---------------------------------------------------------------------------
// An ellipse with a = b is a disk.
// ---------------------------------------------------------------------------

// Sixteen particles of radii 3–4 mm at up to 3 m/s under gravity in a 4 cm
// box with frictional walls (e = 0.6, μ = 0.4), run side by side: once all
// disks, once all ellipses with a = b = r (random orientations and spins).
// Mass and inertia agree (m r²/2 = m (a² + b²)/4) and every contact reduces
// to the circle formulas, so the two runs agree to round-off over the
// collision sequence of the first 1.5 ms (≥ 5 particle and ≥ 3 wall
// contacts, with friction), at every step: positions (and r θ) to 1e-12 of
// the box, observed 1e-15; velocities (and r ω) to 1e-12 of box / t_c,
// t_c = 5 µs the contact duration, since a position difference δx shows in
// the velocity as ~δx / t_c while in contact; observed 8e-12 m/s against
// 8e-9. Not longer: the first round-off difference (the ellipse–segment
// closed form, after ~1.2 ms) grows tenfold with every collision or so, as
// any difference in a granular flow does (chaos), and would reach 1e-12 of
// the box after ~10 more collisions.
TEST(CircularEllipse, BehavesAsADisk)
{
  const double box = 0.04, speed = 3.0; // m, m/s
  auto         build = [&](const bool as_ellipses) {
    dem::ParticleStore s;
    std::mt19937       rng(3);
    for (int k = 0; k < 16; ++k)
      {
        const double r = 0.003 + 0.001 * dem::uniform_real(rng);
        const Vec2   x{0.01 * (k % 4 + 0.5), 0.01 * (k / 4 + 0.5)};
        const Vec2   v{speed * (2 * dem::uniform_real(rng) - 1),
                     speed * (2 * dem::uniform_real(rng) - 1)};
        const double omega = speed / r * (dem::uniform_real(rng) - 0.5);
        const double theta = pi * dem::uniform_real(rng);
        if (as_ellipses)
          s.add_ellipse(x, r, r, theta, 2650, 0, v, omega);
        else
          s.add_disk(x, r, 2650, 0, v, omega, theta);
      }
    dem::SystemParameters p = dem_test::parameters("paper", 1.5e-7);
    p.gravity               = {0, -9.81};
    return dem::System(s,
                       {dem_test::glass(0.6, 0.4)},
                       dem_test::box(0, 0, box, box, true),
                       p);
  };
  dem::System disks    = build(false);
  dem::System ellipses = build(true);
  EXPECT_LT(disks.time_step(), 0.5 * disks.time_step_limits().stable());
  EXPECT_TRUE(ellipses.particles().shape[0] == dem::Shape::ellipse);
  double      worst_x = 0, worst_v = 0;
  std::size_t pair_events = 0, wall_events = 0;
  std::size_t pairs_before = 0, walls_before = 0;
  while (disks.time() < 1.5e-3)
    {
      disks.step();
      ellipses.step();
      const dem::ParticleStore &a  = disks.particles();
      const dem::ParticleStore &b  = ellipses.particles();
      const auto                ia = a.index_by_id();
      const auto                ib = b.index_by_id();
      for (std::uint32_t id = 0; id < a.size(); ++id)
        {
          const std::size_t i = ia[id], j = ib[id];
          const double      r = a.radius[i];
          worst_x             = std::max({worst_x,
                                          std::abs(a.x[i] - b.x[j]),
                                          std::abs(a.y[i] - b.y[j]),
                                          r * std::abs(a.theta[i] - b.theta[j])});
          worst_v             = std::max({worst_v,
                                          std::abs(a.vx[i] - b.vx[j]),
                                          std::abs(a.vy[i] - b.vy[j]),
                                          r * std::abs(a.omega[i] - b.omega[j])});
        }
      // Contact events: rises of the number of touching contacts.
      std::size_t walls = 0;
      for (const dem::Wall &w : disks.walls())
        walls += w.n_contacts;
      const std::size_t pairs = disks.n_contacts();
      pair_events += pairs > pairs_before ? pairs - pairs_before : 0;
      wall_events += walls > walls_before ? walls - walls_before : 0;
      pairs_before = pairs;
      walls_before = walls;
    }
  std::printf("largest difference over %llu steps: position %.2e m, "
              "velocity %.2e m/s; %zu pair and %zu wall contact events\n",
              static_cast<unsigned long long>(disks.step_count()),
              worst_x,
              worst_v,
              pair_events,
              wall_events);
  EXPECT_GE(pair_events, 5u);
  EXPECT_GE(wall_events, 3u);
  EXPECT_LT(worst_x, 1e-12 * box);
  EXPECT_LT(worst_v, 1e-12 * box / 5e-6);
}

// ---------------------------------------------------------------------------
// Deep overlaps give a clear error, never NaN.
// ---------------------------------------------------------------------------

// Nearly concentric bodies have no meaningful contact geometry (the overlap
// exceeds half the smaller semi-axis): constructing the System throws a
// dem::Error naming both particles (ids 0 and 1), for ellipse–ellipse and
// ellipse–disk pairs, exactly or nearly concentric. A shallower but still
// excessive overlap (0.2 b) is refused by the overlap guard, again naming
// the particles, and so is an ellipse whose centre sits on a wall (naming
// the particle and the wall). Two soft ellipses (E = 10 MPa) driven into
// each other at 10 m/s stop with the overlap guard's message naming both
// before any NaN appears (unguarded, their overlap reaches 0.23 b).
TEST(DeepOverlap, ClearErrorNamingTheParticles)
{
  const double                     a = 0.002, b = 0.001;
  const dem::SystemParameters      p     = dem_test::parameters("paper");
  const std::vector<dem::Material> glass = {dem_test::glass(0.5, 0.3)};
  auto expect_named                      = [&](const dem::ParticleStore     &s,
                          const std::vector<dem::Wall> &walls,
                          const std::string            &fragment) {
    const std::string message =
      error_message([&] { dem::System(s, glass, walls, p); });
    EXPECT_NE(message.find(fragment), std::string::npos)
      << "message: '" << message << "'";
    EXPECT_EQ(message.find("nan"), std::string::npos) << message;
  };
  for (const double offset : {0.0, 1e-4 * b, 0.05 * b})
    {
      dem::ParticleStore ee;
      ee.add_ellipse({0, 0}, a, b, 0.0, 2800, 0);
      ee.add_ellipse({offset, 0.5 * offset}, a, b, 1.0, 2800, 0);
      expect_named(ee, {}, "particles 0 and 1");
      expect_named(ee, {}, "nearly concentric");

      dem::ParticleStore ed;
      ed.add_ellipse({0, 0}, a, b, 0.3, 2800, 0);
      ed.add_disk({offset, -offset}, 0.8 * b, 2800, 0);
      expect_named(ed, {}, "particles 0 and 1");
    }
  dem::ParticleStore shallow;
  shallow.add_ellipse({0, 0}, a, b, 0.0, 2800, 0);
  shallow.add_ellipse({0, 2 * b - 0.2 * b}, a, b, 0.0, 2800, 0);
  expect_named(shallow, {}, "overlap of 0.2 radii between particles 0 and 1");

  dem::ParticleStore on_wall;
  on_wall.add_ellipse({0, 0}, a, b, 0.5, 2800, 0);
  const std::vector<dem::Wall> floor = {
    dem::make_straight_wall("floor", {-1, 0}, {1, 0}, 0, true)};
  expect_named(on_wall, floor, "wall 0 ('floor')");
  expect_named(on_wall, floor, "particle 0");

  dem::ParticleStore collide;
  collide.add_ellipse({0, 0}, a, b, 0.2, 2800, 0, {5, 0});
  collide.add_ellipse({2.2 * a, 0}, a, b, 1.2, 2800, 0, {-5, 0});
  std::vector<dem::Material> soft = glass;
  soft[0].young_modulus           = 1e7;
  dem::System       system(collide,
                     soft,
                     {},
                     with_step_fraction(p, collide, soft, {}, 0.25));
  const std::string message = error_message([&] {
    for (int k = 0; k < 100000; ++k)
      system.step();
  });
  EXPECT_NE(message.find("overlap of"), std::string::npos)
    << "message: '" << message << "'";
  EXPECT_NE(message.find("between particles 0 and 1"), std::string::npos)
    << "message: '" << message << "'";
  for (std::size_t i = 0; i < 2; ++i)
    {
      EXPECT_TRUE(std::isfinite(system.particles().x[i]));
      EXPECT_TRUE(std::isfinite(system.particles().fx[i]));
      EXPECT_TRUE(std::isfinite(system.particles().torque[i]));
    }
}

// The overlap guard names the parameter-file entry that sets its limit,
// next to its advice (README.md, Stability guard).
TEST(DeepOverlap, GuardMessageNamesTheParameterEntry)
{
  const double               a = 0.002, b = 0.001;
  dem::SystemParameters      p    = dem_test::parameters("paper");
  std::vector<dem::Material> soft = {dem_test::glass(0.5, 0.3)};
  soft[0].young_modulus           = 1e7;
  dem::ParticleStore collide;
  collide.add_ellipse({0, 0}, a, b, 0.2, 2800, 0, {5, 0});
  collide.add_ellipse({2.2 * a, 0}, a, b, 1.2, 2800, 0, {-5, 0});
  p.stability.max_step_fraction = 1e9;
  dem::System       system(collide,
                     soft,
                     {},
                     with_step_fraction(p, collide, soft, {}, 0.25));
  const std::string message = error_message([&] {
    for (int k = 0; k < 100000; ++k)
      system.step();
  });
  for (const std::string fragment :
       {std::string("overlap of"),
        std::string("(limit 0.1 = numerics/max overlap fraction"),
        std::string("Lower the time step or the loading rate")})
    EXPECT_NE(message.find(fragment), std::string::npos)
      << fragment << " in '" << message << "'";
}

// ---------------------------------------------------------------------------
// The torque of the off-centre contact (doc/design.md §2.2).
// ---------------------------------------------------------------------------

// An ellipse (a = 2b = 2 mm, θ = 30°) pressed on a frictional floor while
// sliding and spinning: its torque is (x_c − x) × F with both the normal
// and the tangential part, where the contact point is computed here from
// the support point s = s_E(−ŷ) (ellipse_geometry.h): x_c = (s_x, s_y/2),
// the midpoint of s and its projection on the floor. Checked after every
// step while the contact carries a force (≥ 10 steps; it opens after ~15,
// when the friction torque has turned the ellipse off the floor) against the
// particle's force and torque and the wall's recorded contact: point to 1e-12
// b, force sum to 1e-12 |F|, torque to 1e-12 of |F| a. Both parts must matter:
// the normal force's lever x_c − x is ~0.9 mm sideways, and the tangential
// force is at the Coulomb cap μ F_N (sliding at 5 m/s: the dashpot alone
// exceeds the cap).
TEST(OffCentreTorque, EllipseOnAWall)
{
  const double       a = 0.002, b = 0.001, theta = pi / 6, delta = 1e-7;
  const double       h = std::sqrt(a * a * std::sin(theta) * std::sin(theta) +
                             b * b * std::cos(theta) * std::cos(theta));
  dem::ParticleStore s;
  s.add_ellipse({0, h - delta}, a, b, theta, 2800, 0, {5.0, -0.5}, 50.0);
  std::vector<dem::Wall> floor = {
    dem::make_straight_wall("floor", {-1, 0}, {1, 0}, 0, true)};
  floor[0].record_contacts                   = true;
  const std::vector<dem::Material> materials = {dem_test::glass(0.5, 0.3)};
  const dem::SystemParameters      p         = with_step_fraction(
    dem_test::parameters("paper"), s, materials, floor, 0.25);
  dem::System system(s, materials, floor, p);
  double      largest_normal_part = 0, largest_tangential_part = 0;
  int         checked = 0;
  for (int k = 1; k <= 40; ++k)
    {
      system.step();
      const dem::ParticleStore &q = system.particles();
      const dem::Wall          &w = system.walls()[0];
      if (w.contacts.empty() || !(q.fy[0] > 0))
        break; // the contact has opened
      ++checked;
      ASSERT_EQ(w.contacts.size(), 1u) << "step " << k;
      const dem::Ellipse e(q.position(0), a, b, q.theta[0]);
      const Vec2         support = dem::support_point(e, {0, -1});
      const Vec2         x_c{support.x, 0.5 * support.y};
      const Vec2         f{q.fx[0], q.fy[0]};
      const double       scale = norm(f);
      EXPECT_NEAR(w.contacts[0].point.x, x_c.x, 1e-12 * b);
      EXPECT_NEAR(w.contacts[0].point.y, x_c.y, 1e-12 * b);
      EXPECT_NEAR(w.contacts[0].force.x, -f.x, 1e-12 * scale);
      EXPECT_NEAR(w.contacts[0].force.y, -f.y, 1e-12 * scale);
      const Vec2   lever           = x_c - q.position(0);
      const double normal_part     = lever.x * f.y;  // F_N ŷ
      const double tangential_part = -lever.y * f.x; // F_t x̂
      EXPECT_NEAR(q.torque[0],
                  normal_part + tangential_part,
                  1e-12 * scale * a);
      EXPECT_NEAR(std::abs(f.x), 0.3 * f.y, 1e-9 * f.y) << "at the cap";
      largest_normal_part =
        std::max(largest_normal_part, std::abs(normal_part) / (scale * a));
      largest_tangential_part =
        std::max(largest_tangential_part,
                 std::abs(tangential_part) / (scale * a));
    }
  std::printf("checked %d steps in contact; largest torque parts / (|F| a): "
              "normal %.3f, tangential %.3f\n",
              checked,
              largest_normal_part,
              largest_tangential_part);
  EXPECT_GE(checked, 10);
  EXPECT_GT(largest_normal_part, 0.2);
  EXPECT_GT(largest_tangential_part, 0.05);
}

// Two ellipses pressed together at an angle with relative sliding: the
// torque on each is (x_c − x_i) × F_i with F_i = ∓F of the touching pair
// (System::touching_pairs(): contact point and force on the second body),
// at every step while in contact (≥ 10 steps), to 1e-12 |F| a; the contact
// point lies off both centre lines (torques ≥ 0.1 |F| a), and the pair exerts
// no net moment about the origin (Newton's third law with a common point), to
// 1e-12.
TEST(OffCentreTorque, TwoEllipses)
{
  const double       a = 0.002, b = 0.001;
  dem::ParticleStore s;
  s.add_ellipse({0, 0}, a, b, 0.9, 2800, 0, {0, 0.3}, -20.0);
  // B along the direction 0.3 rad from A, at the centre distance that gives
  // the overlap 2e-6 m (bisection: overlapping at 2b, apart at 2a).
  const Vec2         direction = dem::unit_vector(0.3);
  const dem::Ellipse A({0, 0}, a, b, 0.9);
  auto               overlap_at = [&](const double distance) {
    dem::ContactGeometry g;
    double               angle;
    dem::ellipse_ellipse_contact(A,
                                 dem::Ellipse(distance * direction, a, b, -0.5),
                                 std::nan(""),
                                 g,
                                 angle);
    return g.overlap;
  };
  double lo = 2 * b, hi = 2 * a * 1.01;
  for (int k = 0; k < 100; ++k)
    {
      const double mid                   = 0.5 * (lo + hi);
      (overlap_at(mid) > 2e-6 ? lo : hi) = mid;
    }
  const double distance = lo;
  ASSERT_NEAR(overlap_at(distance), 2e-6, 1e-12);
  s.add_ellipse(distance * direction, a, b, -0.5, 2800, 0, {0, -0.3}, 30.0);
  const std::vector<dem::Material> materials = {dem_test::glass(0.5, 0.3)};
  const dem::SystemParameters      p =
    with_step_fraction(dem_test::parameters("paper"), s, materials, {}, 0.25);
  dem::System system(s, materials, {}, p);
  double      smallest_lever = infinity;
  int         checked        = 0;
  for (int k = 1; k <= 40; ++k)
    {
      system.step();
      const auto pairs = system.touching_pairs();
      if (pairs.empty() || !(norm(pairs[0].force_on_b) > 0))
        break; // the contact has opened
      ++checked;
      ASSERT_EQ(pairs.size(), 1u) << "step " << k;
      const dem::ParticleStore &q   = system.particles();
      const std::size_t         i   = index_of(system, pairs[0].id_a);
      const std::size_t         j   = index_of(system, pairs[0].id_b);
      const Vec2                f   = pairs[0].force_on_b;
      const Vec2                x_c = pairs[0].point;
      const double              F   = norm(f);
      EXPECT_NEAR(q.fx[j], f.x, 1e-12 * F);
      EXPECT_NEAR(q.fy[i], -f.y, 1e-12 * F);
      const double torque_i = cross(x_c - q.position(i), -1.0 * f);
      const double torque_j = cross(x_c - q.position(j), f);
      EXPECT_NEAR(q.torque[i], torque_i, 1e-12 * F * a);
      EXPECT_NEAR(q.torque[j], torque_j, 1e-12 * F * a);
      EXPECT_NEAR(cross(q.position(i), -1.0 * f) + q.torque[i] +
                    cross(q.position(j), f) + q.torque[j],
                  0.0,
                  1e-12 * F * a);
      smallest_lever = std::min({smallest_lever,
                                 std::abs(torque_i) / (F * a),
                                 std::abs(torque_j) / (F * a)});
    }
  std::printf("checked %d steps in contact; smallest torque / (|F| a) "
              "%.3f\n",
              checked,
              smallest_lever);
  EXPECT_GE(checked, 10);
  EXPECT_GT(smallest_lever, 0.1);
}

// ---------------------------------------------------------------------------
// The stepper's tracking step agrees with the full common-normal solve.
// ---------------------------------------------------------------------------

// Most pairs with an ellipse take the vectorised tracking step of the
// stepper (track_warm_normal_once: one Newton step from the last normal to
// first order, or track_warm_normal's two for a normal that turns faster,
// doc/design.md §2.2); a System built from the same
// state starts with no normals, so its first force evaluation solves every
// pair in full. The paper's lattice with half the site pairs ellipses,
// settled under gravity for 4000 steps, then run for 500 more with e = 1
// and μ = 0 (the forces then depend on the positions and orientations
// only), once with one material and once with two identical ones (the
// per-pair table lookup). Every pair must have been tracked (fewer than
// 10 % solved in full; observed none). Forces must agree to 1e-10 of the
// largest and torques to 1e-10 of the largest force times the radius
// (observed 3.6e-11 and 1.5e-11): the tracked normal errs by ~s² ≤ 1e-12
// rad, the full solve stops at Newton steps of 1e-10 rad, and the sums run
// in another order. Dropping the R s t term of the tracked contact point
// gives 5e-10 in the torques.
TEST(EllipseTracking, AgreesWithTheFullSolve)
{
  for (const bool two_materials : {false, true})
    {
      const double radius = 0.001; // of the lattice's disks
      const dem_test::HalfEllipseLattice lattice =
        dem_test::half_ellipse_lattice(12, 16, two_materials);
      const dem::ParticleStore &s      = lattice.particles;
      const double              width  = lattice.width;
      const double              height = lattice.height;
      // Settled with damping and friction first, then elastic and smooth.
      std::vector<dem::Material> materials{dem_test::glass(0.5, 0.3)};
      materials[0].young_modulus = 1e7;
      if (two_materials)
        materials.push_back(materials[0]);
      dem::SystemParameters p = dem_test::parameters("paper");
      p.gravity               = {0, -9.81};
      const std::vector<dem::Wall> walls =
        dem_test::box(0, 0, width, 2 * height, false);
      dem::System settling(s, materials, walls, p);
      settling.advance(4000);
      for (dem::Material &m : materials)
        {
          m.restitution = 1.0;
          m.friction    = 0.0;
        }
      dem::System tracked(settling.particles(), materials, walls, p);
      tracked.advance(500);
      const dem::System full(tracked.particles(), materials, walls, p);

      // Most pairs were tracked, and the full solve saw every pair.
      EXPECT_GT(tracked.n_ellipse_pairs(), 150u);
      EXPECT_LT(tracked.n_full_geometry_solves(),
                tracked.n_ellipse_pairs() / 10);
      EXPECT_GT(full.n_full_geometry_solves(), full.n_ellipse_pairs() / 2);
      EXPECT_EQ(full.n_contacts(), tracked.n_contacts());
      EXPECT_GT(tracked.n_contacts(), 150u);

      const dem::ParticleStore &a       = tracked.particles();
      const dem::ParticleStore &b       = full.particles();
      const auto                ib      = b.index_by_id();
      double                    largest = 0;
      for (std::size_t i = 0; i < a.size(); ++i)
        largest = std::max({largest, std::abs(a.fx[i]), std::abs(a.fy[i])});
      EXPECT_GT(largest, 0.0);
      double worst_force = 0, worst_torque = 0;
      for (std::size_t i = 0; i < a.size(); ++i)
        {
          const std::size_t j = ib[a.id[i]];
          worst_force         = std::max({worst_force,
                                          std::abs(a.fx[i] - b.fx[j]),
                                          std::abs(a.fy[i] - b.fy[j])});
          worst_torque =
            std::max(worst_torque, std::abs(a.torque[i] - b.torque[j]));
        }
      std::printf("%s: %zu of %zu pairs with an ellipse solved in full; "
                  "largest difference %.2e of the force, %.2e of force × r "
                  "in the torque\n",
                  two_materials ? "two materials" : "one material",
                  tracked.n_full_geometry_solves(),
                  tracked.n_ellipse_pairs(),
                  worst_force / largest,
                  worst_torque / (largest * radius));
      EXPECT_LT(worst_force, 1e-10 * largest);
      EXPECT_LT(worst_torque, 1e-10 * largest * radius);
    }
}

namespace
{
  // B (in `moved`) placed against A along `direction` so that they overlap
  // by about 1 % of b: deep along the direction first, then along the
  // common normal; `full` and `full_angle` are the full solve's result
  // there (a cold start).
  void
  place_in_contact(const dem::Ellipse   &A,
                   const double          direction,
                   const double          b,
                   dem::Ellipse         &moved,
                   dem::ContactGeometry &full,
                   double               &full_angle)
  {
    const dem::Vec2 u{std::cos(direction), std::sin(direction)};
    const double    reach =
      dem::support(A, u) + dem::support(moved, dem::Vec2{-u.x, -u.y});
    moved.center = (reach - 0.2 * b) * u;
    for (int k = 0; k < 4; ++k)
      {
        ASSERT_EQ(dem::ellipse_ellipse_contact(
                    A, moved, std::nan(""), full, full_angle),
                  dem::GeometryStatus::ok);
        moved.center = moved.center + (full.overlap - 0.01 * b) * full.normal;
      }
    ASSERT_EQ(
      dem::ellipse_ellipse_contact(A, moved, std::nan(""), full, full_angle),
      dem::GeometryStatus::ok);
    ASSERT_GT(full.overlap, 0.005 * b);
  }
} // namespace

// The two forms of the tracking step against the full solve, pair by pair
// (and track_warm_normal_either against them, bitwise):
// 200 pairs of ellipses (semi-axes 1.2 and 0.8 mm, one in four a disk of
// 1 mm), random orientations, overlapping by about 1 % of b. From the
// converged normal of a cold full solve turned by δ: for δ up to
// tracking_step, track_warm_normal_once() tracks the pair; for 3e-6 to
// 5e-5 rad it marks the pair turning and track_warm_normal() tracks it;
// beyond 1e-3 rad neither does (the full solve then takes it). The tracked
// normal errs by about (g‴/2g″) s² after a Newton step s ≤ 1e-6 rad, at
// most ~1e-11 rad for these shapes, the bound for the normal and for the
// contact point (over a); the overlap is stationary in the normal, so its
// error is the round-off of g = w_A + w_B − d·n, bound 1e-13 of b; the
// radii of curvature are first order in s, |R′/R| s ≲ 3e-6, bound 1e-5
// (observed 5.0e-13 rad, 1.6e-15 of b, 5.2e-13 of a and 1.1e-6).
TEST(EllipseTracking, OneStepAndTwoStepsAgreeWithTheFullSolve)
{
  std::mt19937                           rng(7);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  const double                           a = 1.2e-3, b = 0.8e-3, r = 1e-3;
  double worst_normal = 0, worst_overlap = 0, worst_point = 0;
  double worst_radius = 0;
  int    n_once = 0, n_twice = 0, n_full = 0;
  for (int pair = 0; pair < 200; ++pair)
    {
      const bool           disk = pair % 4 == 3;
      const dem::Ellipse   A({0, 0}, a, b, angle(rng));
      const dem::Ellipse   B({0, 0}, disk ? r : a, disk ? r : b, angle(rng));
      dem::Ellipse         moved = B;
      dem::ContactGeometry full;
      double               full_angle;
      ASSERT_NO_FATAL_FAILURE(
        place_in_contact(A, angle(rng), b, moved, full, full_angle));
      const dem::TrackedBody body_a{A.a, A.b, A.axis.x, A.axis.y};
      const dem::TrackedBody body_b{moved.a,
                                    moved.b,
                                    moved.axis.x,
                                    moved.axis.y};
      for (const double delta :
           {1e-8, -1e-7, 5e-7, 9e-7, 3e-6, -1e-5, 5e-5, 3e-3, -5e-3})
        {
          const double             nx = std::cos(full_angle + delta);
          const double             ny = std::sin(full_angle + delta);
          bool                     turning;
          const dem::TrackedNormal once = dem::track_warm_normal_once(
            nx, ny, moved.center.x, moved.center.y, body_a, body_b, turning);
          const dem::TrackedNormal twice = dem::track_warm_normal(
            nx, ny, moved.center.x, moved.center.y, body_a, body_b);
          EXPECT_FALSE(once.separated);
          const bool small = std::abs(delta) <= dem::tracking_step;
          const bool fast  = std::abs(delta) <= 1e-4;
          EXPECT_EQ(once.tracked, small) << "pair " << pair << " δ " << delta;
          EXPECT_EQ(turning, !small && fast)
            << "pair " << pair << " δ " << delta;
          if (!small)
            EXPECT_EQ(twice.tracked, fast) << "pair " << pair << " δ " << delta;
          // The vectorised form of both gives the bits of the form the
          // pair's step calls for, and the same flags.
          bool                     either_turning;
          const dem::TrackedNormal either =
            dem::track_warm_normal_either(nx,
                                          ny,
                                          moved.center.x,
                                          moved.center.y,
                                          body_a,
                                          body_b,
                                          either_turning);
          const dem::TrackedNormal &called_for = turning ? twice : once;
          EXPECT_EQ(either_turning, turning);
          EXPECT_EQ(either.separated, called_for.separated);
          EXPECT_EQ(either.tracked, called_for.tracked);
          if (either.tracked)
            {
              const double got[]  = {either.normal_x,
                                     either.normal_y,
                                     either.overlap,
                                     either.offset_x,
                                     either.offset_y,
                                     either.radius_a,
                                     either.radius_b};
              const double want[] = {called_for.normal_x,
                                     called_for.normal_y,
                                     called_for.overlap,
                                     called_for.offset_x,
                                     called_for.offset_y,
                                     called_for.radius_a,
                                     called_for.radius_b};
              for (int v = 0; v < 7; ++v)
                EXPECT_EQ(got[v], want[v])
                  << "pair " << pair << " δ " << delta << " value " << v;
            }
          const dem::TrackedNormal *tracked =
            small ? &once : (fast ? &twice : nullptr);
          if (tracked == nullptr)
            {
              ++n_full;
              continue;
            }
          ++(small ? n_once : n_twice);
          worst_normal = std::max(worst_normal,
                                  std::abs(tracked->normal_x * full.normal.y -
                                           tracked->normal_y * full.normal.x));
          EXPECT_NEAR(std::hypot(tracked->normal_x, tracked->normal_y),
                      1.0,
                      1e-15);
          worst_overlap =
            std::max(worst_overlap, std::abs(tracked->overlap - full.overlap));
          worst_point = std::max({worst_point,
                                  std::abs(tracked->offset_x - full.point.x),
                                  std::abs(tracked->offset_y - full.point.y)});
          // The radii are those at the normal the last Newton step starts
          // from, up to tracking_step from the minimum: |R′/R| s ≲ 3e-6.
          worst_radius = std::max(
            {worst_radius,
             std::abs(tracked->radius_a - full.radius_a) / full.radius_a,
             std::abs(tracked->radius_b - full.radius_b) / full.radius_b});
        }
    }
  std::printf("%d pairs tracked in one step, %d in two, %d left to the full "
              "solve; largest differences: normal %.2e rad, overlap %.2e of "
              "b, point %.2e of a, radii %.2e relative\n",
              n_once,
              n_twice,
              n_full,
              worst_normal,
              worst_overlap / b,
              worst_point / a,
              worst_radius);
  EXPECT_EQ(n_once, 800);
  EXPECT_EQ(n_twice, 600);
  EXPECT_EQ(n_full, 400);
  EXPECT_LT(worst_normal, 1e-11);
  EXPECT_LT(worst_overlap, 1e-13 * b);
  EXPECT_LT(worst_point, 1e-11 * a);
  EXPECT_LT(worst_radius, 1e-5);
}

// A disk in the tracking step as a RoundBody (w = R = r, w' = 0, support
// point c + r n, exactly), the form the stepper uses for the pairs of an
// ellipse and a disk, on either side of the pair: 100 pairs of an ellipse
// (semi-axes 1.2 and 0.8 mm) and a disk of 1 mm as in the test above,
// overlapping by about 1 % of b. A TrackedBody with a = b = r has the same
// terms to rounding: w' = 0 exactly (a² − b² = 0), w, R and the support
// point within 16 ulp of r (cos²ψ + sin²ψ is 1 to 2 ulp, R = r⁴/w³ triples
// w's error; observed 3.9 ulp). Against the
// full solve, with the disk second and, swapped, first (normal and d
// reversed, the point taken from the disk's centre), the bounds of the test
// above hold: the normal and the point 1e-11 (rad, of a), the overlap
// 1e-13 of b, the radii 1e-5 relative, and a tracked disk's radius is r
// exactly. The flags are those of the TrackedBody form.
TEST(EllipseTracking, ADiskAsARoundBodyAgreesWithTheFullSolve)
{
  std::mt19937                           rng(11);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  const double                           a = 1.2e-3, b = 0.8e-3, r = 1e-3;
  double worst_normal = 0, worst_overlap = 0, worst_point = 0;
  double worst_radius = 0, worst_terms = 0, worst_slope = 0;
  int    n_tracked = 0;
  for (int pair = 0; pair < 100; ++pair)
    {
      const dem::Ellipse   A({0, 0}, a, b, angle(rng));
      const dem::Ellipse   B({0, 0}, r, r, angle(rng));
      dem::Ellipse         moved = B;
      dem::ContactGeometry full;
      double               full_angle;
      ASSERT_NO_FATAL_FAILURE(
        place_in_contact(A, angle(rng), b, moved, full, full_angle));
      const dem::TrackedBody ellipse{A.a, A.b, A.axis.x, A.axis.y};
      const dem::TrackedBody disk_as_ellipse{r, r, moved.axis.x, moved.axis.y};
      const dem::RoundBody   disk{r};
      const double           dx = moved.center.x, dy = moved.center.y;
      for (const double delta : {1e-8, -1e-7, 5e-7, 3e-6, -1e-5, 5e-5, 3e-3})
        {
          const double nx = std::cos(full_angle + delta);
          const double ny = std::sin(full_angle + delta);
          // The terms of the two forms of the disk.
          const dem::BodyTerms round = dem::body_terms(nx, ny, disk);
          const dem::BodyTerms axes  = dem::body_terms(nx, ny, disk_as_ellipse);
          EXPECT_EQ(round.w, r);
          EXPECT_EQ(round.radius, r);
          EXPECT_EQ(round.dw, 0.0);
          worst_terms = std::max({worst_terms,
                                  std::abs(axes.w - r) / r,
                                  std::abs(axes.radius - r) / r,
                                  std::abs(axes.support_x - r * nx) / r,
                                  std::abs(axes.support_y - r * ny) / r});
          worst_slope = std::max(worst_slope, std::abs(axes.dw) / r);

          bool                     turning_axes, turning_second, turning_first;
          const dem::TrackedNormal by_axes = dem::track_warm_normal_once(
            nx, ny, dx, dy, ellipse, disk_as_ellipse, turning_axes);
          // The disk second, then first: from its centre, n and d reversed.
          const dem::TrackedNormal second = dem::track_warm_normal_once(
            nx, ny, dx, dy, ellipse, disk, turning_second);
          const dem::TrackedNormal first = dem::track_warm_normal_once(
            -nx, -ny, -dx, -dy, disk, ellipse, turning_first);
          EXPECT_EQ(second.tracked, by_axes.tracked)
            << "pair " << pair << " δ " << delta;
          EXPECT_EQ(first.tracked, by_axes.tracked)
            << "pair " << pair << " δ " << delta;
          EXPECT_EQ(turning_second, turning_axes);
          EXPECT_EQ(turning_first, turning_axes);
          // A turning pair takes the two steps, as in the stepper.
          const dem::TrackedNormal second_twice =
            dem::track_warm_normal(nx, ny, dx, dy, ellipse, disk);
          const dem::TrackedNormal first_twice =
            dem::track_warm_normal(-nx, -ny, -dx, -dy, disk, ellipse);
          const dem::TrackedNormal &s = turning_axes ? second_twice : second;
          const dem::TrackedNormal &f = turning_axes ? first_twice : first;
          if (!s.tracked)
            {
              EXPECT_FALSE(f.tracked);
              continue;
            }
          ASSERT_TRUE(f.tracked);
          ++n_tracked;
          EXPECT_EQ(s.radius_b, r);
          EXPECT_EQ(f.radius_a, r);
          worst_normal = std::max(
            {worst_normal,
             std::abs(s.normal_x * full.normal.y - s.normal_y * full.normal.x),
             std::abs(f.normal_x * full.normal.y -
                      f.normal_y * full.normal.x)});
          EXPECT_LT(f.normal_x * full.normal.x + f.normal_y * full.normal.y,
                    -0.99);
          worst_overlap = std::max({worst_overlap,
                                    std::abs(s.overlap - full.overlap),
                                    std::abs(f.overlap - full.overlap)});
          worst_point   = std::max({worst_point,
                                    std::abs(s.offset_x - full.point.x),
                                    std::abs(s.offset_y - full.point.y),
                                    std::abs(f.offset_x + dx - full.point.x),
                                    std::abs(f.offset_y + dy - full.point.y)});
          worst_radius =
            std::max({worst_radius,
                      std::abs(s.radius_a - full.radius_a) / full.radius_a,
                      std::abs(f.radius_b - full.radius_a) / full.radius_a});
        }
    }
  std::printf("%d ellipse-disk pairs tracked; the disk's terms with axes "
              "within %.2e of r's (w' %.2e r); largest differences to the "
              "full solve: normal %.2e rad, overlap %.2e of b, point %.2e of "
              "a, radius %.2e relative\n",
              n_tracked,
              worst_terms,
              worst_slope,
              worst_normal,
              worst_overlap / b,
              worst_point / a,
              worst_radius);
  EXPECT_EQ(n_tracked, 600);
  EXPECT_LT(worst_terms, 16 * std::numeric_limits<double>::epsilon());
  EXPECT_EQ(worst_slope, 0.0);
  EXPECT_LT(worst_normal, 1e-11);
  EXPECT_LT(worst_overlap, 1e-13 * b);
  EXPECT_LT(worst_point, 1e-11 * a);
  EXPECT_LT(worst_radius, 1e-5);
}
