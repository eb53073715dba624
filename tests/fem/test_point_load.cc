// Issue point 2: a point force on an inner face of the frame. Its consistent
// nodal loads sum to the force and carry its moment (doc/design.md §2.8), and
// the static reaction of the fixed face balances it.

#include <deal.II/base/mpi.h>
#include <deal.II/distributed/shared_tria.h>

#include <fem/elastic_body.h>
#include <fem/elastic_frame.h>
#include <fem/frame_mesh.h>

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

using namespace dealii;

namespace
{
  // A coarse frame: the identities tested here do not depend on resolution.
  fem::FrameParameters
  small_frame(const unsigned int degree)
  {
    fem::FrameParameters prm;
    prm.max_inner_element_length = 0.004;
    prm.degree                   = degree;
    prm.integration              = fem::TimeIntegration::quasi_static;
    return prm;
  }

  struct RandomLoad
  {
    fem::FrameFace        face;
    unsigned int          segment;
    double                t;
    std::array<double, 2> force;
  };

  RandomLoad
  random_load(std::mt19937        &rng,
              const fem::FrameFace face,
              const unsigned int   n_segments)
  {
    std::uniform_real_distribution<double> unit(0., 1.), force(-100., 100.);
    RandomLoad                             load;
    load.face = face;
    load.segment =
      std::min<unsigned int>(unit(rng) * n_segments, n_segments - 1);
    load.t     = unit(rng);
    load.force = {{force(rng), force(rng)}};
    return load;
  }

  constexpr std::array<fem::FrameFace, 4> faces = {{fem::FrameFace::bottom,
                                                    fem::FrameFace::top,
                                                    fem::FrameFace::left,
                                                    fem::FrameFace::right}};
} // namespace

// Nodal loads of one force at a random point of each inner face, for Q2 and
// Q3 (Gauss–Lobatto support points): Σ f_a = F and Σ X_a × f_a = X × F,
// X the point at fraction t of the reference segment. Both are sums of a
// few products of O(1) numbers: round-off 1e-13 relative.
TEST(PointLoad, NodalLoadsCarryForceAndMoment)
{
  for (const unsigned int degree : {2u, 3u})
    {
      const fem::FrameParameters         prm = small_frame(degree);
      parallel::shared::Triangulation<2> tria(MPI_COMM_SELF);
      fem::make_frame_mesh(tria, prm);
      fem::ElasticBodyParameters body_prm;
      body_prm.materials = {{fem::frame_ids::platen, prm.platen},
                            {fem::frame_ids::membrane, prm.membrane}};
      body_prm.degree    = degree;
      fem::ElasticBody<2> body(tria, body_prm, MPI_COMM_SELF);

      std::mt19937 rng(degree);
      for (unsigned int i = 0; i < faces.size(); ++i)
        {
          const unsigned int polyline =
            body.add_boundary_polyline(i, i < 2 ? 0 : 1);
          const auto &p = body.boundary_polyline(polyline);
          for (unsigned int trial = 0; trial < 5; ++trial)
            {
              const RandomLoad load =
                random_load(rng, faces[i], p.n_segments());
              const Tensor<1, 2> F({load.force[0], load.force[1]});
              const Point<2>     X =
                p.reference_points[load.segment] +
                load.t * (p.reference_points[load.segment + 1] -
                          p.reference_points[load.segment]);
              body.clear_point_loads();
              body.add_point_load(polyline, load.segment, load.t, F);

              const std::vector<Tensor<1, 2>> f =
                body.polyline_nodal_loads(polyline);
              Tensor<1, 2> sum;
              double       moment = 0.;
              for (unsigned int a = 0; a < f.size(); ++a)
                {
                  sum += f[a];
                  moment += p.reference_points[a][0] * f[a][1] -
                            p.reference_points[a][1] * f[a][0];
                }
              const double F_moment = X[0] * F[1] - X[1] * F[0];
              EXPECT_LT((sum - F).norm(), 1e-13 * F.norm());
              EXPECT_NEAR(moment, F_moment, 1e-13 * F.norm() * X.norm());
            }
        }
    }
}

// Static reaction of the fixed bottom face (the load cell): −ΣF, the force
// the support exerts on the body; with the top in displacement control
// (s = 0) the two supports share it. The reaction is a sum of residuals
// K u − f, and the residual of a backward-stable direct solve is ~ε‖K‖‖u‖:
// the identity holds to ε‖K‖‖u‖/‖F‖ relative, which depends on how well
// the loaded part is supported.
// - Forces on the bottom platen's inner face, default (latex) membrane:
//   ‖u‖/‖F‖ ~ 1e-11 m per N/m, ε‖K‖‖u‖/‖F‖ ~ 1e-15: tolerance 1e-10.
// - Forces on all four faces: the top platen hangs on the 1 mm membrane
//   strips, whose bending makes it a near-mechanism horizontally (the grains
//   support it in the coupled model). With latex, ‖u‖/‖F‖ ~ 0.1 m per N/m
//   and the identity holds only to ~1e-4, so this case uses a steel
//   membrane: ‖u‖/‖F‖ ~ 1e-6, ε‖K‖‖u‖/‖F‖ ~ 1e-10 per entry, summed over
//   ~100 entries: tolerance 1e-7 (measured 2e-8).
namespace
{
  void
  check_static_reaction(const bool            stiff_membrane,
                        const fem::TopControl control)
  {
    const double         tolerance = stiff_membrane ? 1e-7 : 1e-10;
    fem::FrameParameters prm       = small_frame(2);
    prm.initial_top_control        = control;
    if (stiff_membrane)
      prm.membrane = {2e11, 0.3, 7850.};
    fem::ElasticFrame frame(prm, MPI_COMM_SELF);

    std::mt19937          rng(11);
    std::array<double, 2> total{{0., 0.}};
    for (const fem::FrameFace face : faces)
      if (stiff_membrane || face == fem::FrameFace::bottom)
        for (unsigned int trial = 0; trial < 3; ++trial)
          {
            const RandomLoad load =
              random_load(rng,
                          face,
                          frame.inner_face_polyline(face).n_segments());
            frame.add_point_load(face, load.segment, load.t, load.force);
            total[0] += load.force[0];
            total[1] += load.force[1];
          }
    frame.advance(1.);

    std::array<double, 2> reaction =
      frame.reaction_force(fem::FrameFace::bottom);
    if (control == fem::TopControl::displacement)
      {
        const auto top = frame.reaction_force(fem::FrameFace::top);
        EXPECT_EQ(top[0], 0.); // x is free at the top
        reaction[1] += top[1];
      }
    const double scale = std::hypot(total[0], total[1]);
    std::cout << (stiff_membrane ? "stiff" : "latex")
              << " membrane: |R + ΣF| / |ΣF| = "
              << std::hypot(reaction[0] + total[0], reaction[1] + total[1]) /
                   scale
              << '\n';
    EXPECT_NEAR(reaction[0], -total[0], tolerance * scale);
    EXPECT_NEAR(reaction[1], -total[1], tolerance * scale);
  }
} // namespace

TEST(PointLoad, StaticReactionBalancesLoadOnBottomPlaten)
{
  check_static_reaction(false, fem::TopControl::load);
  check_static_reaction(false, fem::TopControl::displacement);
}

TEST(PointLoad, StaticReactionBalancesLoadsOnAllFaces)
{
  check_static_reaction(true, fem::TopControl::load);
  check_static_reaction(true, fem::TopControl::displacement);
}

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
