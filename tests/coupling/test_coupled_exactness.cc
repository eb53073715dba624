// The exchange between grains and frame is exact (doc/design.md §2.8,
// "Exact impulse"): the impulse the FE integrates on each face equals the
// impulse the grains gave it, up to the impulse the coupler still owes
// (carried into the next window) and the current window's pending loads.

#include <deal.II/base/mpi.h>

#include <coupling/frame_coupler.h>

#include <gtest/gtest.h>

#include "coupling_test_support.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <vector>

namespace
{
  using test_support::coupling_parameters;
  using test_support::small_frame;

  /// DEM materials: 0 grains, 1 platens, 2 membranes (the frame's).
  std::vector<dem::Material>
  dem_materials(const fem::FrameParameters &f,
                const double                restitution,
                const double                friction)
  {
    const auto dem_material = [&](const fem::ElasticMaterial *e,
                                  const double                mu) {
      dem::Material m;
      if (e != nullptr)
        {
          m.young_modulus = e->young_modulus;
          m.poisson_ratio = e->poisson_ratio;
          m.density       = e->density;
        }
      m.restitution = restitution;
      m.friction    = mu;
      return m;
    };
    return {dem_material(nullptr, friction),
            dem_material(&f.platen, friction),
            dem_material(&f.membrane, 0.)};
  }

  /// What the grains gave each face, summed over the DEM steps: the impulse
  /// Σ_k F_k Δt and its scale Σ_k |F_k| Δt.
  struct Exchange
  {
    std::array<dem::Vec2, 4> impulse{};
    std::array<double, 4>    scale{};
    /// Over the run: the largest impulse mismatch relative to the scale,
    /// and per face the largest impulse owed at a window end (deficit +
    /// pending impulse).
    double                max_impulse_error = 0;
    std::array<double, 4> max_owed{};
  };

  /// A dem::System inside a FrameCoupler's frame, with the grains' impulse
  /// on each face summed every step.
  struct Coupled
  {
    Coupled(const fem::FrameParameters         &f,
            const coupling::CouplingParameters &c,
            const dem::ParticleStore           &particles,
            const std::vector<dem::Material>   &materials,
            const dem::SystemParameters        &parameters)
      : coupler(f, c, MPI_COMM_SELF)
      , system(particles, materials, coupler.walls(), parameters)
    {}

    /// Σ_k F_k Δt = Σ_windows f̄ Δt_FE + deficit + pending × Δt, per face.
    void
    check()
    {
      const double h = system.time_step();
      for (unsigned int f = 0; f < 4; ++f)
        {
          if (exchange.scale[f] == 0.)
            continue;
          const fem::FrameFace face = coupling::frame_faces[f];
          // The pending loads of this face alone.
          const dem::Vec2 pending = h * pending_load(f);
          const dem::Vec2 owed    = coupler.impulse_deficit(face) + pending;
          const dem::Vec2 balance =
            coupler.integrated_impulse(face) + owed - exchange.impulse[f];
          exchange.max_impulse_error =
            std::max(exchange.max_impulse_error,
                     dem::norm(balance) / exchange.scale[f]);
          if (coupler.sub_step() == 0)
            exchange.max_owed[f] =
              std::max(exchange.max_owed[f], dem::norm(owed));
        }
    }

    /// Σ of the face's contact forces accumulated in the current window.
    dem::Vec2
    pending_load(const unsigned int f) const
    {
      return window_sum[f];
    }

    coupling::FrameCoupler   coupler;
    dem::System              system;
    Exchange                 exchange;
    std::array<dem::Vec2, 4> window_sum{};
  };

  /// Steps @p s @p n times, keeping the current window's contact-force sums
  /// (the pending loads per face; the coupler's pending_load_resultant() is
  /// over all faces): they are pending until the next window starts.
  void
  run(Coupled &s, const unsigned long n)
  {
    for (unsigned long k = 0; k < n; ++k)
      {
        if (s.coupler.sub_step() == 0)
          s.window_sum = {};
        s.coupler.before_dem_step(s.system);
        s.system.step();
        s.coupler.after_dem_step(s.system);
        const double h = s.system.time_step();
        for (unsigned int f = 0; f < 4; ++f)
          for (const dem::WallContact &c : s.system.walls()[f].contacts)
            {
              s.exchange.impulse[f] += h * c.force;
              s.exchange.scale[f] += h * dem::norm(c.force);
              s.window_sum[f] += c.force;
            }
        s.check();
      }
  }

  /// The largest impulse owed at a window end relative to the face's
  /// impulse scale at the end, over the faces touched.
  double
  largest_owed(const Exchange &e)
  {
    double r = 0;
    for (unsigned int f = 0; f < 4; ++f)
      if (e.scale[f] > 0.)
        r = std::max(r, e.max_owed[f] / e.scale[f]);
    return r;
  }

  /// The frame's received work against the faces' work on the grains,
  /// relative to the largest |work| seen.
  double
  work_mismatch(const Coupled &s, const double scale)
  {
    return std::abs(s.coupler.frame_work() + s.coupler.boundary_work()) / scale;
  }
} // namespace



// One disk flying up at 0.5 m/s onto the top platen (no gravity), inside a
// segment, rebounding, and on for as long again: the impulse the frame
// integrated on the top face is the grain's to round-off at every step, and
// the impulse still owed at a window end is small.
TEST(CoupledExactness, ImpulseOfAGrainBouncingOnTheTopPlaten)
{
  const fem::FrameParameters f = small_frame();
  const double               r = 1e-3;
  dem::ParticleStore         particles;
  particles.add_disk({0.0103, f.height - r - 1e-6}, r, 2650., 0, {0., 0.5});
  dem::SystemParameters sp;
  sp.gravity = {0., 0.};
  Coupled s(
    f, coupling_parameters(), particles, dem_materials(f, 0.8, 0.5), sp);
  s.coupler.set_cell_pressure(0.);
  s.coupler.set_top_pressure(0.);

  double max_work = 0, max_work_error = 0;
  for (unsigned int k = 0; k < 4000; ++k)
    {
      run(s, 1);
      max_work = std::max(max_work, std::abs(s.coupler.boundary_work()));
      if (s.coupler.sub_step() == 0 && max_work > 0)
        max_work_error = std::max(max_work_error, work_mismatch(s, max_work));
    }
  ASSERT_GT(s.exchange.scale[1], 0.);          // the disk hit the top
  EXPECT_LT(s.system.particles().vy[0], -0.1); // and rebounded
  EXPECT_LT(s.exchange.max_impulse_error, 1e-12);
  // Owed at a window end: the last window's prediction error, a small part
  // of the impact's impulse.
  EXPECT_LT(largest_owed(s.exchange), 0.5);
  std::cout << "bouncing grain: impulse error " << s.exchange.max_impulse_error
            << ", largest owed " << largest_owed(s.exchange)
            << " of the impact's impulse, frame work " << s.coupler.frame_work()
            << " (the FE's own count " << s.coupler.frame().point_load_work()
            << ", stored " << s.coupler.stored_energy() << "), boundary work "
            << s.coupler.boundary_work() << ", grain kinetic energy "
            << s.system.energies().kinetic()
            << ", work mismatch (frame received + faces' work on grains) "
            << max_work_error << " of the largest work" << std::endl;
}



namespace
{
  /// 98 grains (disks and ellipses, friction 0.5, restitution 0.5) falling
  /// and bouncing under gravity in the frame, with random velocities, for
  /// 20 000 DEM steps: the exchange, and the largest mismatch of the frame's
  /// received work against the faces' work on the grains.
  Exchange
  ninety_eight_grains(const bool condensed_platens, double &max_work_error)
  {
    fem::FrameParameters f = small_frame();
    // A stiff membrane (E = 1 GPa, as the energy tests'): the 2 m/s
    // impacts stay small-strain.
    f.membrane                               = {1e9, 0.3, 1000.};
    f.condensed_platens                      = condensed_platens;
    const double                           r = 0.9e-3;
    std::mt19937                           random(23);
    std::uniform_real_distribution<double> velocity(-2., 2.);
    dem::ParticleStore                     particles;
    for (unsigned int i = 0; i < 7; ++i)
      for (unsigned int j = 0; j < 14; ++j)
        {
          const dem::Vec2 x{(i + 0.5) * f.width / 7, (j + 0.5) * f.height / 14};
          const dem::Vec2 v{velocity(random), velocity(random)};
          if ((i + j) % 3 == 0)
            particles.add_ellipse(x, r, 0.7 * r, 0.3 * j, 2650., 0, v);
          else
            particles.add_disk(x, r, 2650., 0, v);
        }
    EXPECT_EQ(particles.size(), 98u);
    Coupled s(f,
              coupling_parameters(),
              particles,
              dem_materials(f, 0.5, 0.5),
              dem::SystemParameters{});
    EXPECT_EQ(s.coupler.frame().n_condensed_dofs() > 0, condensed_platens);
    s.coupler.set_cell_pressure(0.);
    s.coupler.set_top_pressure(0.);

    double max_work = 0;
    max_work_error  = 0;
    for (unsigned int k = 0; k < 20000; ++k)
      {
        run(s, 1);
        max_work = std::max(max_work, std::abs(s.coupler.boundary_work()));
        if (s.coupler.sub_step() == 0 && max_work > 0)
          max_work_error = std::max(max_work_error, work_mismatch(s, max_work));
      }
    std::cout << "98 grains" << (condensed_platens ? ", condensed platens" : "")
              << ": impulse error " << s.exchange.max_impulse_error
              << ", largest owed " << largest_owed(s.exchange)
              << ", frame work " << s.coupler.frame_work() << ", boundary work "
              << s.coupler.boundary_work() << ", work mismatch "
              << max_work_error << " of the largest work" << std::endl;
    return s.exchange;
  }
} // namespace


// The 98 grains touch every face, with sliding and sticking contacts and
// springs that come and go: the impulse balance holds at every step on
// every face.
TEST(CoupledExactness, ImpulseOfNinetyEightGrains)
{
  double         max_work_error;
  const Exchange exchange = ninety_eight_grains(false, max_work_error);
  for (unsigned int f = 0; f < 4; ++f)
    EXPECT_GT(exchange.scale[f], 0.) << "face " << f << " untouched";
  EXPECT_LT(exchange.max_impulse_error, 1e-12);
}


// The same with the platens condensed (doc/design.md §2.7, "Condensed
// platens"): the reduced frame takes part in the same exact exchange.
// (Its run is another sample of the packing's chaos; the loops compare as
// ensembles, cases/README.md, "Platen model".)
TEST(CoupledExactness, ImpulseOfNinetyEightGrainsWithCondensedPlatens)
{
  double         max_work_error;
  const Exchange exchange = ninety_eight_grains(true, max_work_error);
  for (unsigned int f = 0; f < 4; ++f)
    EXPECT_GT(exchange.scale[f], 0.) << "face " << f << " untouched";
  EXPECT_LT(exchange.max_impulse_error, 1e-12);
}


// A disk (E = 1e8 Pa) and a tilted ellipse (E = 5e8 Pa) resting on the
// bottom platen under gravity: each enters the FE step as a spring of its
// own contact's stiffness along its own normal, so the springs' stiffness
// Σ k n ⊗ n is the contacts' Σ k_c n_c ⊗ n_c (not the face's mean
// stiffness along the segment normal, which would give each k = K_c / 2).
TEST(CoupledExactness, ContactSpringsAreTheContactsOwn)
{
  const fem::FrameParameters f         = small_frame();
  std::vector<dem::Material> materials = dem_materials(f, 0.5, 0.5);
  materials.push_back(materials[0]);
  materials[0].young_modulus = 1e8;
  materials[3].young_modulus = 5e8;
  const double       r       = 1e-3;
  dem::ParticleStore particles;
  particles.add_disk({0.005, r}, r, 2650., 0);
  // Tilted by 0.4 rad, its lowest point 0.82 r below its centre.
  particles.add_ellipse({0.0143, 0.82 * r}, 1.3 * r, 0.7 * r, 0.4, 2650., 3);
  Coupled s(f, coupling_parameters(), particles, materials, {});
  s.coupler.set_cell_pressure(0.);
  s.coupler.set_top_pressure(0.);
  // Until both touch at a window start (the springs are those of the last
  // sub-step's contacts).
  unsigned int checked = 0;
  for (unsigned int k = 0; k < 20000 && checked < 20; ++k)
    {
      const bool window_start = s.coupler.sub_step() == 0;
      const std::vector<dem::WallContact> contacts =
        s.system.walls()[0].contacts;
      run(s, 1);
      if (!window_start || contacts.size() != 2 || k < 4000)
        continue;
      const std::vector<coupling::FrameCoupler::ContactSpring> springs =
        s.coupler.contact_springs();
      std::array<double, 3> from_springs{}, from_contacts{};
      double                scale = 0;
      for (const auto &c : contacts)
        {
          from_contacts[0] += c.stiffness * c.normal.x * c.normal.x;
          from_contacts[1] += c.stiffness * c.normal.x * c.normal.y;
          from_contacts[2] += c.stiffness * c.normal.y * c.normal.y;
          scale += c.stiffness;
        }
      std::array<double, 2> k_normal{};
      unsigned int          n_normal = 0;
      for (const auto &sp : springs)
        {
          ASSERT_EQ(sp.face, fem::FrameFace::bottom);
          // The normal springs (a sticking contact adds a tangential one,
          // perpendicular, of α k).
          bool normal = false;
          for (const auto &c : contacts)
            if (std::abs(dem::dot(sp.direction, c.normal) + 1.) < 1e-14 &&
                sp.segment == c.segment && sp.t == c.t)
              normal = true;
          if (!normal)
            continue;
          ASSERT_LT(n_normal, 2u);
          k_normal[n_normal++] = sp.stiffness;
          from_springs[0] += sp.stiffness * sp.direction.x * sp.direction.x;
          from_springs[1] += sp.stiffness * sp.direction.x * sp.direction.y;
          from_springs[2] += sp.stiffness * sp.direction.y * sp.direction.y;
        }
      ASSERT_EQ(n_normal, 2u);
      for (unsigned int a = 0; a < 3; ++a)
        EXPECT_NEAR(from_springs[a], from_contacts[a], 1e-14 * scale);
      // The two contacts' stiffnesses differ (E* differs): a shared mean
      // would not do.
      EXPECT_GT(std::abs(k_normal[0] - k_normal[1]),
                0.1 * (k_normal[0] + k_normal[1]));
      ++checked;
    }
  EXPECT_EQ(checked, 20u);
  std::cout << "contact springs: checked " << checked << " windows"
            << std::endl;
}


// After the switch to displacement control the top face moves at the
// prescribed rate: s(t) lowers it at ṡ = −0.01 m/s from where it was, and
// its velocity (fem::ElasticFrame::top_velocity) is ṡ after every window.
// (The step-mean scheme's v_{n+1} = 2 Δu/Δt − v_n on a prescribed DOF
// alternates between 0 and 2ṡ when it starts from rest.)
TEST(CoupledExactness, TopMovesAtThePrescribedRate)
{
  const fem::FrameParameters f = small_frame();
  dem::ParticleStore         particles;
  particles.add_disk({0.01, 0.02}, 1e-3, 2650., 0);
  dem::SystemParameters sp;
  sp.gravity = {0., 0.};
  Coupled s(
    f, coupling_parameters(), particles, dem_materials(f, 0.5, 0.5), sp);
  s.coupler.set_cell_pressure(0.);
  s.coupler.set_top_pressure(0.);
  run(s, 40);
  ASSERT_EQ(s.coupler.sub_step(), 0u);
  const double rate = -0.01, t0 = s.system.time();
  const double u0 = s.coupler.frame().top_displacement();
  s.coupler.switch_top_to_displacement_control(
    [=](const double t) { return u0 + rate * (t - t0); });
  double largest = 0;
  for (unsigned int k = 0; k < 40; ++k)
    {
      run(s, 4);
      ASSERT_EQ(s.coupler.sub_step(), 0u);
      largest =
        std::max(largest,
                 std::abs(s.coupler.frame().top_velocity() / rate - 1.));
    }
  EXPECT_NEAR(s.coupler.frame().top_displacement(),
              u0 + rate * (s.system.time() - t0),
              1e-12 * std::abs(rate) * (s.system.time() - t0));
  EXPECT_LT(largest, 1e-9);
  std::cout << "top velocity after the switch: largest |v / s' - 1| " << largest
            << std::endl;
}


int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
