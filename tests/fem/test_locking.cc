// Issue point 5: a nearly incompressible (ν = 0.49) thick cylinder under
// external (cell) pressure, plane strain, against Lamé's solution: Q2
// matches, Q1 on the same mesh locks.

#include <deal.II/base/mpi.h>
#include <deal.II/grid/grid_generator.h>

#include <fem/elastic_body.h>

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

using namespace dealii;

namespace
{
  constexpr double a = 1., b = 2., p = 1e5, E = 1.4e6;

  // Lamé, plane strain, p_i = 0, p_o = p: u_r = A r + B / r with
  // A = −(1+ν)(1−2ν) p b² / (E (b²−a²)), B = −(1+ν) p a² b² / (E (b²−a²)).
  double
  radial_displacement(const double r, const double nu)
  {
    const double A =
      -(1. + nu) * (1. - 2. * nu) * p * b * b / (E * (b * b - a * a));
    const double B = -(1. + nu) * p * a * a * b * b / (E * (b * b - a * a));
    return A * r + B / r;
  }

  // Largest error of u_r at points just inside the inner and outer circle
  // and on the mid-radius, relative to |u_r(a)|.
  double
  lame_error(const unsigned int degree,
             const double       nu,
             const unsigned int n_refinements)
  {
    Triangulation<2> tria;
    GridGenerator::quarter_hyper_shell(tria, Point<2>(), a, b, 0, true);
    tria.refine_global(n_refinements);
    // Symmetry faces: 2 on x = 0, 3 on y = 0 (set from the face centres).
    for (const auto &cell : tria.active_cell_iterators())
      for (const auto &face : cell->face_iterators())
        if (face->at_boundary() && face->boundary_id() >= 2)
          face->set_boundary_id(std::abs(face->center()[0]) < 1e-12 ? 2 : 3);
    fem::ElasticBodyParameters prm;
    prm.materials[0]   = {E, nu, 930.};
    prm.degree         = degree;
    prm.mapping_degree = 2;
    prm.integration    = fem::TimeIntegration::quasi_static;
    fem::ElasticBody<2> body(tria, prm, MPI_COMM_SELF);
    body.add_dirichlet_boundary(2,
                                ComponentMask(std::vector<bool>{true, false}));
    body.add_dirichlet_boundary(3,
                                ComponentMask(std::vector<bool>{false, true}));
    body.set_pressure(1, p);
    body.advance(1.);

    double error = 0.;
    for (const double r : {a + 1e-3, 0.5 * (a + b), b - 1e-3})
      for (const double phi : {0.1, 0.4, 0.8, 1.2, 1.5})
        {
          const Point<2>     x(r * std::cos(phi), r * std::sin(phi));
          const Tensor<1, 2> u   = body.displacement_at(x);
          const double       u_r = u * x / r;
          error = std::max(error, std::abs(u_r - radial_displacement(r, nu)));
        }
    return error / std::abs(radial_displacement(a, nu));
  }
} // namespace

// Two global refinements of deal.II's quarter shell: 12 × 4 cells across
// the wall (b − a = a), MappingQ2 for the curved faces in both cases.
// Measured: Q2 0.1% at ν = 0.49; Q1 14% at ν = 0.49 but 0.9% at ν = 0.3.
// - Q2 within the 1%.
// - Q1 locks: its error at ν = 0.49 is ten times Q2's and more than five
//   times its own at ν = 0.3 on the same mesh, so it is volumetric locking,
//   not resolution.
TEST(Locking, Q2MatchesLameAndQ1Locks)
{
  const double q2     = lame_error(2, 0.49, 2);
  const double q1     = lame_error(1, 0.49, 2);
  const double q1_low = lame_error(1, 0.3, 2);
  std::cout << "relative error of u_r, nu = 0.49: Q2 " << q2 << ", Q1 " << q1
            << "; Q1 at nu = 0.3: " << q1_low << '\n';
  EXPECT_LT(q2, 0.01);
  EXPECT_GT(q1, 10. * q2);
  EXPECT_GT(q1, 5. * q1_low);
}

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
