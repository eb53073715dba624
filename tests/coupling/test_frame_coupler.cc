// The coupling layer (doc/design.md §2.8): the FE frame's inner faces as DEM
// walls, consistent nodal loads of the grain contact forces, containment.

#include <deal.II/base/mpi.h>

#include <coupling/frame_coupler.h>

#include <gtest/gtest.h>

#include "coupling_test_support.h"

#include <array>
#include <cmath>
#include <iostream>
#include <memory>
#include <vector>

namespace
{
  using test_support::coupling_parameters;
  using test_support::small_frame;

  /// DEM materials: 0 grains, 1 platens, 2 membranes (the FE frame's
  /// materials by default).
  std::vector<dem::Material>
  dem_materials()
  {
    dem::Material grain;
    dem::Material platen;
    platen.young_modulus = 200e9;
    platen.poisson_ratio = 0.3;
    platen.density       = 7850.;
    dem::Material membrane;
    membrane.young_modulus = 1.4e6;
    membrane.poisson_ratio = 0.49;
    membrane.density       = 930.;
    membrane.friction      = 0.;
    return {grain, platen, membrane};
  }

  /// The reference position (1 − t) X_k + t X_{k+1} of a contact on the
  /// face polyline: where the segment loads sit and, on a straight
  /// reference face with equidistant support points (degree 2), also the
  /// point Σ_a N_a(ξ) X_a of the shape-function loads.
  dem::Vec2
  reference_point(const fem::FramePolyline &p, const dem::WallContact &c)
  {
    const auto &a = p.reference_positions.at(c.segment);
    const auto &b = p.reference_positions.at(c.segment + 1);
    return {(1. - c.t) * a[0] + c.t * b[0], (1. - c.t) * a[1] + c.t * b[1]};
  }

  /// doc/design.md §2.8 invariant: after every DEM step the coupler's pending
  /// nodal loads have the sum and moment of the contact forces of the
  /// window's sub-steps so far, and at each window start the FE gets their
  /// mean. With @p new_m, set_sub_steps(new_m) is called at
  /// @p switch_step, inside a window: that window ends with its own m, the
  /// next ones have new_m, and each FE load is the mean over its window's
  /// own number of sub-steps.
  void
  check_force_balance(const fem::PointInterpolation interpolation,
                      const unsigned int            switch_step      = 0,
                      const unsigned int            new_m            = 0,
                      const unsigned long           expected_windows = 6)
  {
    const fem::FrameParameters   f = small_frame();
    coupling::CouplingParameters c = coupling_parameters();
    c.load_interpolation           = interpolation;
    coupling::FrameCoupler coupler(f, c, MPI_COMM_SELF);

    // Disks slightly overlapping each face (1e-4 r on the steel platens,
    // 1e-2 r on the soft membranes), one in the bottom-left corner touching
    // two faces, one centred on a bottom support point; velocities into
    // the faces and along the platens (friction). Δt = 2e-8 s keeps all
    // contacts closed for the 24 steps (the platen contacts' half period
    // is ~1.5e-6 s).
    const double       r = 1e-3, dp = r - 1e-7, dm = r - 1e-5;
    dem::ParticleStore particles;
    const double       rho = dem_materials()[0].density;
    particles.add_disk({0.005, dp}, r, rho, 0, {0.3, -0.2});           // bottom
    particles.add_disk({0.0123, dp}, r, rho, 0, {-0.1, -0.1});         // bottom
    particles.add_disk({0.011, f.height - dp}, r, rho, 0, {0.2, 0.1}); // top
    particles.add_disk({dm, 0.021}, r, rho, 0, {-0.1, 0.05});          // left
    particles.add_disk({f.width - dm, 0.017}, r, rho, 0, {0.1, 0.});   // right
    particles.add_disk({dm, dp}, r, rho, 0, {-0.05, -0.05});           // corner
    dem::SystemParameters sp; // gravity (0, −9.81)
    sp.time_step = 2e-8;
    dem::System system(particles, dem_materials(), coupler.walls(), sp);

    std::array<fem::FramePolyline, 4> polylines;
    for (unsigned int w = 0; w < 4; ++w)
      polylines[w] =
        coupler.frame().inner_face_polyline(coupling::frame_faces[w]);

    dem::Vec2 force_sum, last_window_force;
    double    moment_sum = 0, last_window_moment = 0;
    // Scales for the relative error: Σ|F| and Σ|X||F| over the window.
    double       force_scale = 0, moment_scale = 0;
    double       last_force_scale = 0, last_moment_scale = 0;
    double       max_force_error = 0, max_moment_error = 0;
    double       max_fe_force_error = 0, max_fe_moment_error = 0;
    unsigned int n_fe_checks = 0;
    unsigned int window_m = 0, last_window_m = 0;
    for (unsigned int step = 0; step < 24; ++step)
      {
        if (new_m > 0 && step == switch_step)
          {
            ASSERT_NE(coupler.sub_step(), 0u) << "switch inside a window";
            const unsigned int m_before = coupler.sub_steps();
            coupler.set_sub_steps(new_m);
            EXPECT_EQ(coupler.sub_steps(), m_before);
          }
        const bool window_start = coupler.sub_step() == 0;
        // The impulse the FE owes (doc/design.md §2.8, "Exact impulse")
        // before the window starts: sum and moment at the nodes'
        // reference positions.
        dem::Vec2 owed;
        double    owed_moment = 0;
        {
          const coupling::CouplerState state = coupler.get_state();
          for (unsigned int w = 0; w < 4; ++w)
            for (std::size_t a = 0; a < state.impulse_deficit[w].size(); ++a)
              {
                const auto     &x = polylines[w].reference_positions[a];
                const dem::Vec2 d = state.impulse_deficit[w][a];
                owed += d;
                owed_moment += dem::cross({x[0], x[1]}, d);
              }
        }
        if (window_start)
          {
            last_window_force  = force_sum;
            last_window_moment = moment_sum;
            last_force_scale   = force_scale;
            last_moment_scale  = moment_scale;
            force_sum          = {};
            moment_sum = force_scale = moment_scale = 0;
          }
        coupler.before_dem_step(system);
        if (window_start)
          {
            last_window_m = window_m;
            window_m      = coupler.sub_steps();
            EXPECT_EQ(window_m,
                      new_m > 0 && step > switch_step ? new_m : c.sub_steps);
          }
        if (window_start && step > 0)
          {
            // The FE got the mean of the last window's loads, Σ/m, m of
            // that window, plus the impulse owed, the last window's
            // included (Σ Δt_DEM), over this window's length T.
            const fem::FrameLoadResultant fe =
              coupler.frame().point_load_resultant();
            const double    m = last_window_m, h = system.time_step();
            const double    T = window_m * h;
            const dem::Vec2 expected =
              (1. / m) * last_window_force +
              (1. / T) * (owed + h * last_window_force);
            const double expected_moment =
              last_window_moment / m +
              (owed_moment + h * last_window_moment) / T;
            max_fe_force_error =
              std::max(max_fe_force_error,
                       std::hypot(fe.force[0] - expected.x,
                                  fe.force[1] - expected.y) /
                         (last_force_scale / m + dem::norm(owed) / T));
            max_fe_moment_error =
              std::max(max_fe_moment_error,
                       std::abs(fe.moment - expected_moment) /
                         (last_moment_scale / m + std::abs(owed_moment) / T));
            ++n_fe_checks;
          }
        system.step();
        coupler.after_dem_step(system);

        for (unsigned int w = 0; w < 4; ++w)
          {
            const dem::Wall &wall = system.walls()[w];
            ASSERT_FALSE(wall.contacts.empty())
              << "no contact on wall " << w << " at step " << step;
            for (const dem::WallContact &k : wall.contacts)
              {
                const dem::Vec2 x = reference_point(polylines[w], k);
                force_sum += k.force;
                moment_sum += dem::cross(x, k.force);
                force_scale += dem::norm(k.force);
                moment_scale += dem::norm(x) * dem::norm(k.force);
              }
          }
        const coupling::LoadResultant pending =
          coupler.pending_load_resultant();
        max_force_error =
          std::max(max_force_error,
                   dem::norm(pending.force - force_sum) / force_scale);
        max_moment_error =
          std::max(max_moment_error,
                   std::abs(pending.moment - moment_sum) / moment_scale);
      }
    EXPECT_EQ(coupler.n_windows(), expected_windows);
    EXPECT_EQ(n_fe_checks, expected_windows - 1);
    // Round-off: a few dozen contact forces summed in a different order,
    // relative to Σ|F| (resp. Σ|X||F|), ε ≈ 2e-16 times the term count.
    EXPECT_LT(max_force_error, 1e-12);
    EXPECT_LT(max_moment_error, 1e-12);
    // The same for the FE assembly of the nodal loads (one more division
    // by m and the FE's own summation).
    EXPECT_LT(max_fe_force_error, 1e-12);
    EXPECT_LT(max_fe_moment_error, 1e-12);
    std::cout << "force balance errors: pending " << max_force_error << " / "
              << max_moment_error << ", FE " << max_fe_force_error << " / "
              << max_fe_moment_error << std::endl;
  }
} // namespace


// The four walls lie on the undeformed inner faces, in frame_faces order,
// and close into the inner boundary polygon.
TEST(FrameCoupler, WallsAreTheInnerFaces)
{
  const fem::FrameParameters         f = small_frame();
  const coupling::CouplingParameters c;
  coupling::FrameCoupler             coupler(f, c, MPI_COMM_SELF);
  const std::vector<dem::Wall>       walls = coupler.walls();
  ASSERT_EQ(walls.size(), 4u);
  const double eps = 1e-15;
  EXPECT_NEAR(walls[0].points.front().x, 0., eps);
  EXPECT_NEAR(walls[0].points.back().x, f.width, eps);
  for (const dem::Vec2 &x : walls[0].points)
    EXPECT_NEAR(x.y, 0., eps);
  for (const dem::Vec2 &x : walls[1].points)
    EXPECT_NEAR(x.y, f.height, eps);
  for (const dem::Vec2 &x : walls[2].points)
    EXPECT_NEAR(x.x, 0., eps);
  for (const dem::Vec2 &x : walls[3].points)
    EXPECT_NEAR(x.x, f.width, eps);
  EXPECT_TRUE(
    coupling::point_in_polygon(coupling::inner_boundary_polygon(walls),
                               {0.5 * f.width, 0.5 * f.height}));
  EXPECT_FALSE(
    coupling::point_in_polygon(coupling::inner_boundary_polygon(walls),
                               {-1e-6, 0.5 * f.height}));
  EXPECT_FALSE(walls[0].rigid);
  EXPECT_TRUE(walls[0].tangential);  // platens with friction
  EXPECT_FALSE(walls[2].tangential); // membranes normal only
}


// A copy (FrameCoupler::clone(), as a copied specimen state makes) has the
// frame's damping as it is, not as it was built: a run copied in the cycles
// goes on with the cycles' α_K (`cyclic rayleigh stiffness`).
TEST(FrameCoupler, CloneKeepsTheFramesDamping)
{
  fem::FrameParameters f = small_frame();
  f.rayleigh_stiffness   = 1e-6;
  coupling::FrameCoupler coupler(f,
                                 coupling::CouplingParameters(),
                                 MPI_COMM_SELF);
  coupler.frame().set_rayleigh_damping(2., 1e-5);
  const std::unique_ptr<coupling::FrameCoupler> copy = coupler.clone();
  EXPECT_EQ(copy->frame().parameters().rayleigh_mass, 2.);
  EXPECT_EQ(copy->frame().parameters().rayleigh_stiffness, 1e-5);
  EXPECT_EQ(coupler.frame().parameters().rayleigh_stiffness, 1e-5);
}


TEST(FrameCoupler, PendingLoadsBalanceContactForcesSegment)
{
  check_force_balance(fem::PointInterpolation::segment);
}


TEST(FrameCoupler, PendingLoadsBalanceContactForcesShapeFunctions)
{
  check_force_balance(fem::PointInterpolation::shape_functions);
}


// m = 4 to 2 at step 9, inside the third window (steps 8–11): windows
// start at steps 0, 4, 8, then 12, 14, … 22, nine in all; the third
// window's loads are divided by 4, the later ones' by 2.
TEST(FrameCoupler, SubStepsChangeAtTheNextWindow)
{
  ASSERT_EQ(coupling_parameters().sub_steps, 4u);
  check_force_balance(fem::PointInterpolation::segment, 9, 2, 9);
}


int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
