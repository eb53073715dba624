// The implicit point springs of the FE step (ElasticBody::add_point_spring,
// doc/design.md §2.8), solved by the Woodbury formula with a dense r × r
// Cholesky factorisation. After the step, every spring's force must follow
// its law from the state the step produced,
//   f = −n [k (n·u − u_ref) + c (n·v − v_ref)],
// with u and v read back from the polylines, and the springs must be in
// equilibrium with the supports. Many springs on all four faces make the
// Woodbury matrix large and full (the couplings between springs through
// the body are what the Cholesky factorisation resolves).

#include <deal.II/base/mpi.h>

#include <fem/elastic_frame.h>

#include <gtest/gtest.h>

#include <omp.h>

#include <array>
#include <cmath>
#include <iostream>
#include <random>
#include <thread>

namespace
{
  constexpr std::array<fem::FrameFace, 4> faces = {{fem::FrameFace::bottom,
                                                    fem::FrameFace::top,
                                                    fem::FrameFace::left,
                                                    fem::FrameFace::right}};

  struct Spring
  {
    fem::FrameFace        face;
    unsigned int          segment;
    double                t;
    std::array<double, 2> n;
    double stiffness, damping, reference_displacement, reference_velocity;
  };

  struct Check
  {
    // |F_reported − F_law| / |F_law| and the same for the moment.
    double force_error = 0, moment_error = 0;
    // |R + ΣF| / |ΣF|, R the supports' reaction.
    double balance_error = 0;
    double force_scale   = 0;
    // The polylines' displacements and velocities after every step, the
    // body's displacement, velocity and acceleration at the end.
    std::array<std::vector<double>, 5> trace;
    unsigned int                       n_deferred_steps          = 0;
    unsigned int                       n_threaded_woodbury_steps = 0;
    bool                               solve_thread              = false;
  };

  /// ElasticBodyParameters::overlap_solves and solve_thread.
  struct Overlap
  {
    bool deferred = true, thread = true;
  };

  /// The law of every spring from the frame's state after a step, and the
  /// resultant and (statics) the supports' balance.
  Check
  check_step(const fem::ElasticFrame   &frame,
             const std::vector<Spring> &springs,
             const bool                 dynamic,
             const double               dt)
  {
    // The law from the new state (segment interpolation: 1 − t and t on
    // the segment's end points), and its resultant about the origin with
    // the reference points, as the frame reports it.
    std::array<double, 2> force{{0., 0.}};
    double                moment = 0.;
    for (const Spring &s : springs)
      {
        const fem::FramePolyline &p  = frame.inner_face_polyline(s.face);
        double                    nu = 0., nv = 0.;
        std::array<double, 2>     x{{0., 0.}};
        for (unsigned int b = 0; b < 2; ++b)
          {
            const unsigned int a = s.segment + b;
            const double       N = b == 0 ? 1. - s.t : s.t;
            for (unsigned int d = 0; d < 2; ++d)
              {
                nu += N * s.n[d] *
                      (p.positions[a][d] - p.reference_positions[a][d]);
                nv += N * s.n[d] * p.velocities[a][d];
                x[d] += N * p.reference_positions[a][d];
              }
          }
        // Quasi-statics: the velocity of the step is Δu/Δt (u_0 = 0; the
        // quasi-static springs have no dashpots after the first step).
        if (!dynamic)
          nv = nu / dt;
        const double magnitude =
          -(s.stiffness * (nu - s.reference_displacement) +
            s.damping * (nv - s.reference_velocity));
        const std::array<double, 2> f{{magnitude * s.n[0], magnitude * s.n[1]}};
        force[0] += f[0];
        force[1] += f[1];
        moment += x[0] * f[1] - x[1] * f[0];
      }

    const fem::FrameLoadResultant reported = frame.point_spring_resultant();
    Check                         check;
    check.force_scale = std::hypot(force[0], force[1]);
    check.force_error =
      std::hypot(reported.force[0] - force[0], reported.force[1] - force[1]) /
      check.force_scale;
    check.moment_error = std::abs(reported.moment - moment) / std::abs(moment);

    // Statics only: the bottom and top supports carry the springs' sum.
    if (!dynamic)
      {
        const auto bottom   = frame.reaction_force(fem::FrameFace::bottom);
        const auto top      = frame.reaction_force(fem::FrameFace::top);
        check.balance_error = std::hypot(bottom[0] + top[0] + force[0],
                                         bottom[1] + top[1] + force[1]) /
                              check.force_scale;
      }
    return check;
  }


  /**
   * A steel frame (platens and membranes: the top platen is then well
   * supported, so the static balance holds to ~1e-10; see
   * test_point_load.cc) with @p n_springs springs at random points of the
   * four inner faces, random directions, stiffnesses within a decade of
   * @p stiffness_scale (steel, a 4 mm element: E h ~ 1e9 N/m per m of
   * depth, so 1e8–1e9 change the solution by O(1)), reference
   * displacements of ~1 µm. One step; then the law of every spring from the new
   * state. With @p n_steps > 1 the steps repeat, each with the even springs
   * of the last and new odd ones (as grain contacts come and go), and the
   * errors are the largest over the steps.
   */
  Check
  check_springs(const fem::TimeIntegration integration,
                const unsigned int         n_springs,
                const double               stiffness_scale,
                const unsigned int         n_steps        = 1,
                const Overlap              overlap        = {},
                const double               element_length = 0.004)
  {
    fem::FrameParameters prm;
    prm.overlap_solves           = overlap.deferred;
    prm.solve_thread             = overlap.thread;
    prm.max_inner_element_length = element_length;
    prm.membrane                 = {2e11, 0.3, 7850.};
    prm.integration              = integration;
    prm.initial_top_control      = fem::TopControl::displacement;
    fem::ElasticFrame frame(prm, MPI_COMM_SELF);
    const bool        dynamic = integration == fem::TimeIntegration::newmark;
    const double      dt      = dynamic ? 1e-5 : 1.;

    std::mt19937                           rng(7);
    std::uniform_real_distribution<double> unit(0., 1.);
    const auto                             draw = [&](const unsigned int c) {
      Spring             s;
      const unsigned int n_segments =
        frame.inner_face_polyline(faces[c % 4]).n_segments();
      s.face = faces[c % 4];
      s.segment =
        std::min<unsigned int>(unit(rng) * n_segments, n_segments - 1);
      s.t                = unit(rng);
      const double angle = 2. * M_PI * unit(rng);
      s.n = {{std::cos(angle), std::sin(angle)}};
      s.stiffness = stiffness_scale * std::pow(10., 2. * unit(rng) - 1.);
      s.damping = dynamic ? 1e-5 * s.stiffness * unit(rng) : 0.;
      s.reference_displacement = 1e-6 * (2. * unit(rng) - 1.);
      s.reference_velocity = dynamic ? 1e-2 * (2. * unit(rng) - 1.) : 0.;
      return s;
    };
    std::vector<Spring> springs(n_springs);
    Check               check;
    for (unsigned int step = 0; step < n_steps; ++step)
      {
        frame.clear_point_springs();
        for (unsigned int c = 0; c < n_springs; ++c)
          {
            if (step == 0 || c % 2 == 1)
              springs[c] = draw(c);
            const Spring &s = springs[c];
            frame.add_point_spring(s.face,
                                   s.segment,
                                   s.t,
                                   s.n,
                                   s.stiffness,
                                   s.damping,
                                   s.reference_displacement,
                                   s.reference_velocity,
                                   fem::PointInterpolation::segment);
          }
        frame.advance(dt);
        const Check step_check = check_step(frame, springs, dynamic, dt);
        check.force_scale      = step_check.force_scale;
        check.force_error = std::max(check.force_error, step_check.force_error);
        check.moment_error =
          std::max(check.moment_error, step_check.moment_error);
        check.balance_error =
          std::max(check.balance_error, step_check.balance_error);
        for (const fem::FrameFace face : faces)
          {
            const fem::FramePolyline &p = frame.inner_face_polyline(face);
            for (unsigned int a = 0; a < p.positions.size(); ++a)
              for (unsigned int d = 0; d < 2; ++d)
                {
                  check.trace[0].push_back(p.positions[a][d] -
                                           p.reference_positions[a][d]);
                  check.trace[1].push_back(p.velocities[a][d]);
                }
          }
      }
    const fem::FrameState state     = frame.get_state();
    check.trace[2]                  = state.body.displacement;
    check.trace[3]                  = state.body.velocity;
    check.trace[4]                  = state.body.acceleration;
    check.n_deferred_steps          = frame.n_deferred_steps();
    check.n_threaded_woodbury_steps = frame.n_threaded_woodbury_steps();
    check.solve_thread              = frame.has_solve_thread();
    std::cout << (dynamic ? "Newmark" : "quasi-static") << ", " << n_springs
              << " springs: |ΣF| = " << check.force_scale
              << " N/m, force error " << check.force_error << ", moment error "
              << check.moment_error << ", balance error " << check.balance_error
              << std::endl;
    return check;
  }
} // namespace

// Newmark (the coupled model's integration), with dashpots: the law holds
// to round-off. The mass term keeps the step's matrix well conditioned;
// measured 4e-13 (1 spring) to 7e-11 (8): tolerance 1e-9. Dropping the
// couplings between springs from G gives errors of O(1) (the stiffnesses
// are the body's own), as does a wrong sign of a reference.
TEST(PointSpring, NewmarkStateFollowsEverySpringLaw)
{
  for (const unsigned int n : {1u, 8u, 120u})
    {
      const Check c = check_springs(fem::TimeIntegration::newmark, n, 1e9);
      EXPECT_LT(c.force_error, 1e-9);
      EXPECT_LT(c.moment_error, 1e-9);
    }
}

// Twenty Newmark steps in which half the springs stay and half move to
// new random points every step, as grain contacts come and go: with 8
// springs G is factorised whole; with 120 it is solved by CG, and the
// interface DOFs the springs touch keep their rows of the compliance from
// step to step, new ones added and all rebuilt when most are stale.
// Measured: as one step (the same tolerance).
TEST(PointSpring, NewmarkSpringsComingAndGoing)
{
  for (const unsigned int n : {8u, 120u})
    {
      const Check c = check_springs(fem::TimeIntegration::newmark, n, 1e9, 20);
      EXPECT_LT(c.force_error, 1e-9);
      EXPECT_LT(c.moment_error, 1e-9);
    }
}

// The springs' correction deferred (ElasticBodyParameters::overlap_solves):
// the polylines' new positions from the interface compliance, the solve
// for the rest of the body on the worker thread while the caller goes on.
// The same twenty steps as above, deferred on the thread, deferred in
// turn, and solved whole: the thread must change nothing, bit for bit,
// and the deferred steps must agree
// with the whole solve to round-off, positions and velocities of the
// polylines after every step and the whole state at the end (measured
// 2e-14 to 3.5e-13 of the largest entry of each; tolerance 1e-11; the
// correction left out of the polylines gives O(1)). Every step
// is deferred with 8 springs, none when the scheme is off, and the spring
// laws hold as before.
TEST(PointSpring, DeferredCorrectionAgreesWithTheWholeSolve)
{
  const auto run = [](const Overlap overlap) {
    return check_springs(fem::TimeIntegration::newmark, 8, 1e9, 20, overlap);
  };
  const Check threaded = run({true, true});
  const Check in_turn  = run({true, false});
  const Check whole    = run({false, false});
  EXPECT_EQ(threaded.n_deferred_steps, 20u);
  EXPECT_EQ(in_turn.n_deferred_steps, 20u);
  EXPECT_EQ(whole.n_deferred_steps, 0u);
  // The thread half compares two different executions only if the worker
  // ran: it must wherever a second core is free for it.
  EXPECT_FALSE(in_turn.solve_thread);
  if (std::thread::hardware_concurrency() >= 2)
    EXPECT_TRUE(threaded.solve_thread);
  else
    std::cout << "one core: no worker thread, the thread half compares the "
                 "same execution twice"
              << std::endl;
  EXPECT_LT(threaded.force_error, 1e-9);
  EXPECT_LT(threaded.moment_error, 1e-9);
  const char *names[5] = {"polyline displacement",
                          "polyline velocity",
                          "displacement",
                          "velocity",
                          "acceleration"};
  for (unsigned int k = 0; k < 5; ++k)
    {
      const std::vector<double> &a = threaded.trace[k], &b = in_turn.trace[k],
                                &c = whole.trace[k];
      ASSERT_EQ(a.size(), c.size());
      ASSERT_EQ(b.size(), c.size());
      std::size_t n_different = 0;
      double      scale = 0., difference = 0.;
      for (std::size_t i = 0; i < c.size(); ++i)
        {
          n_different += a[i] != b[i];
          scale      = std::max(scale, std::abs(c[i]));
          difference = std::max(difference, std::abs(a[i] - c[i]));
        }
      std::cout << names[k] << ": deferred against whole " << difference / scale
                << " of the largest entry " << scale
                << "; thread against in turn: " << n_different
                << " entries differ" << std::endl;
      EXPECT_GT(scale, 0.);
      EXPECT_EQ(n_different, 0u);
      EXPECT_LT(difference, 1e-11 * scale);
    }
}

// Many springs on a finer frame (400 springs, 2 mm elements: E = H W has
// more than 10⁵ entries) solve their Woodbury system on the OpenMP threads
// (ElasticBody::n_threaded_woodbury_steps): one thread and two give the
// same bits in every step, polylines and state, and the laws hold. Two
// threads are asked for even on one core, so the threaded path runs
// wherever the test does.
TEST(PointSpring, ThreadCountDoesNotChangeTheWoodburyStep)
{
  const int  threads = omp_get_max_threads();
  const auto run     = [](const int n_threads) {
    omp_set_num_threads(n_threads);
    return check_springs(
      fem::TimeIntegration::newmark, 400, 1e9, 4, {false, false}, 0.002);
  };
  const Check one = run(1);
  const Check two = run(2);
  omp_set_num_threads(threads);
  EXPECT_EQ(one.n_threaded_woodbury_steps, 0u);
  EXPECT_EQ(two.n_threaded_woodbury_steps, 4u);
  EXPECT_LT(two.force_error, 1e-9);
  EXPECT_LT(two.moment_error, 1e-9);
  for (unsigned int k = 0; k < 5; ++k)
    {
      ASSERT_EQ(one.trace[k].size(), two.trace[k].size());
      ASSERT_FALSE(one.trace[k].empty());
      std::size_t n_different = 0;
      for (std::size_t i = 0; i < one.trace[k].size(); ++i)
        n_different += one.trace[k][i] != two.trace[k][i];
      EXPECT_EQ(n_different, 0u) << "trace " << k;
    }
}

// Quasi-statics: K alone, in which the top platen is a near-mechanism
// sideways (test_point_load.cc), so the displacements are accurate only to
// ~1e-10 relative, and a stiff spring's law subtracts two nearly equal
// numbers (n·u ≈ u_ref), which amplifies that by its stiffness over the
// body's: the errors grow in proportion to the springs' stiffness (1e9
// springs gave ten times the errors of these 1e8 ones). Measured 1.2e-12
// (1 spring), 4e-10 (8), 3e-8 (120): tolerance 1e-6. The supports'
// reaction balances the springs to the same accuracy.
TEST(PointSpring, QuasiStaticStateFollowsEverySpringLaw)
{
  for (const unsigned int n : {1u, 8u, 120u})
    {
      const Check c = check_springs(fem::TimeIntegration::quasi_static, n, 1e8);
      EXPECT_LT(c.force_error, 1e-6);
      EXPECT_LT(c.moment_error, 1e-6);
      EXPECT_LT(c.balance_error, 1e-6);
    }
}

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
