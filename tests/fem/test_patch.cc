// Issue point 1: patch test. A free-standing block under boundary loads that
// belong to a uniform stress state must reproduce it exactly (the linear
// displacement field lies in the FE space, also on distorted cells).

#include <deal.II/base/mpi.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>

#include <fem/elastic_body.h>

#include <gtest/gtest.h>

#include <iostream>
#include <random>

using namespace dealii;

namespace
{
  constexpr double length = 2., width = 1.;

  // A distorted 6×3 block with boundary ids 0 (x=0), 1 (x=L), 2 (y=0),
  // 3 (y=W).
  void
  make_block(Triangulation<2> &tria)
  {
    GridGenerator::subdivided_hyper_rectangle(
      tria, {6, 3}, Point<2>(0., 0.), Point<2>(length, width), true);
    for (const auto &cell : tria.active_cell_iterators())
      cell->set_material_id(0); // colorize also numbers the cells
    GridTools::distort_random(0.25, tria, true, 42);
  }

  fem::ElasticBodyParameters
  steel(const unsigned int degree)
  {
    fem::ElasticBodyParameters prm;
    prm.materials[0] = {200e9, 0.3, 7850.};
    prm.degree       = degree;
    prm.integration  = fem::TimeIntegration::quasi_static;
    return prm;
  }

  // Minimal supports: (0,0) fixed, (L,0) on a roller in y. Their reactions
  // must vanish for self-equilibrated loads.
  void
  support_minimally(fem::ElasticBody<2> &body)
  {
    body.add_dirichlet_vertex(Point<2>(0., 0.), ComponentMask(2, true));
    body.add_dirichlet_vertex(Point<2>(length, 0.),
                              ComponentMask(std::vector<bool>{false, true}));
  }

  // Boundary tractions t = σ n of a constant stress σ.
  void
  apply_stress(fem::ElasticBody<2> &body, const SymmetricTensor<2, 2> &sigma)
  {
    const Tensor<1, 2> ex({1., 0.}), ey({0., 1.});
    body.set_traction(0, -(sigma * ex));
    body.set_traction(1, sigma * ex);
    body.set_traction(2, -(sigma * ey));
    body.set_traction(3, sigma * ey);
  }

  // Largest deviation of the stress from σ at random points, relative to |σ|.
  double
  stress_error(const fem::ElasticBody<2>   &body,
               const SymmetricTensor<2, 2> &sigma)
  {
    std::mt19937                           rng(7);
    std::uniform_real_distribution<double> ux(0.05, length - 0.05),
      uy(0.05, width - 0.05);
    double error = 0.;
    for (unsigned int i = 0; i < 40; ++i)
      error =
        std::max(error,
                 (body.stress_at(Point<2>(ux(rng), uy(rng))) - sigma).norm() /
                   sigma.norm());
    return error;
  }
} // namespace

// Uniform pressure p on all sides: σ = −p I, u = ε x with
// ε = −p (1+ν)(1−2ν)/E (plane strain). Round-off of a direct solve of a
// system with condition number ~1e5 stays below 1e-10 relative.
TEST(PatchTest, UniformPressureGivesUniformStress)
{
  for (const unsigned int degree : {1u, 2u})
    {
      Triangulation<2> tria;
      make_block(tria);
      fem::ElasticBody<2> body(tria, steel(degree), MPI_COMM_SELF);
      support_minimally(body);
      const double p = 1e6;
      for (const types::boundary_id b : {0, 1, 2, 3})
        body.set_pressure(b, p);
      body.advance(1.);

      const SymmetricTensor<2, 2> sigma = -p * unit_symmetric_tensor<2>();
      const double                error = stress_error(body, sigma);
      std::cout << "Q" << degree << ": max |σ + p I| / |p I| = " << error
                << '\n';
      EXPECT_LT(error, 1e-10);

      const double eps = -p * (1.3 * 0.4) / 200e9;
      for (const Point<2> x : {Point<2>(0.3, 0.7), Point<2>(1.9, 0.1)})
        {
          const Tensor<1, 2> u = body.displacement_at(x);
          EXPECT_NEAR(u[0], eps * x[0], 1e-10 * std::abs(eps) * length);
          EXPECT_NEAR(u[1], eps * x[1], 1e-10 * std::abs(eps) * length);
        }
      // The supports carry nothing: the loads are in equilibrium.
      EXPECT_LT(body.reaction_force(0).norm(), 1e-10 * p * length);
      EXPECT_LT(body.reaction_force(1).norm(), 1e-10 * p * length);
    }
}

// A general constant stress (tension, compression and shear) through
// tractions on a distorted mesh.
TEST(PatchTest, GeneralConstantStress)
{
  Triangulation<2> tria;
  make_block(tria);
  fem::ElasticBody<2> body(tria, steel(2), MPI_COMM_SELF);
  support_minimally(body);
  SymmetricTensor<2, 2> sigma;
  sigma[0][0] = 3e6;
  sigma[1][1] = -1e6;
  sigma[0][1] = 2e6;
  apply_stress(body, sigma);
  body.advance(1.);
  const double error = stress_error(body, sigma);
  std::cout << "general stress: max |σ_h − σ| / |σ| = " << error << '\n';
  EXPECT_LT(error, 1e-10);
}

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
