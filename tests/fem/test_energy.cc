// Issue point 4: undamped Newmark (β = 1/4, γ = 1/2) conserves the discrete
// energy ½vᵀMv + ½uᵀKu exactly, for any step (unconditional stability), and
// the work of the applied loads balances the energy.

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <fem/elastic_body.h>

#include <gtest/gtest.h>

// The private products of fem/source (M's in the Newmark step, the rows
// the reactions read).
#include "../../fem/source/compact_rows.h"

#include <cmath>
#include <iostream>
#include <random>

using namespace dealii;

namespace
{
  // A steel cantilever 0.2 m × 0.02 m, 10×2 Q2 elements, clamped at x = 0;
  // ids 0 (x=0), 1 (x=L), 2 (y=0), 3 (y=H).
  struct Cantilever
  {
    explicit Cantilever(const double rayleigh_mass = 0.)
    {
      GridGenerator::subdivided_hyper_rectangle(
        tria, {10, 2}, Point<2>(0., 0.), Point<2>(L, H), true);
      for (const auto &cell : tria.active_cell_iterators())
        cell->set_material_id(0);
      fem::ElasticBodyParameters prm;
      prm.materials[0]  = {200e9, 0.3, 7850.};
      prm.rayleigh_mass = rayleigh_mass;
      body = std::make_unique<fem::ElasticBody<2>>(tria, prm, MPI_COMM_SELF);
      body->add_dirichlet_boundary(0, ComponentMask(2, true));
    }

    double
    energy() const
    {
      return body->kinetic_energy() + body->strain_energy();
    }

    static constexpr double              L = 0.2, H = 0.02;
    Triangulation<2>                     tria;
    std::unique_ptr<fem::ElasticBody<2>> body;
  };

  // Free vibration from u = 0 and v_y = V (x/L)² (a = 0 is then
  // consistent); the largest relative deviation of the energy over n steps.
  double
  energy_drift(const double dt, const unsigned int n_steps)
  {
    Cantilever beam;
    beam.body->set_initial_condition(
      [](const Point<2> &) { return Tensor<1, 2>(); },
      [](const Point<2> &x) {
        return Tensor<1, 2>({0., std::pow(x[0] / Cantilever::L, 2)});
      });
    const double E0    = beam.energy();
    double       drift = 0.;
    for (unsigned int n = 0; n < n_steps; ++n)
      {
        beam.body->advance(dt);
        drift = std::max(drift, std::abs(beam.energy() / E0 - 1.));
      }
    return drift;
  }
} // namespace

// The trapezoidal rule conserves the discrete energy exactly; what remains
// is round-off, ~1e-15 per step and a random walk over 1e4 steps
// (measured 3e-11): tolerance 1e-8 (the issue's). Below the explicit limit
// and at ten times it (the estimate approaches 2/ω_max from above, so the
// step is at least ten times the true limit).
TEST(Energy, UndampedNewmarkConservesEnergy)
{
  Cantilever   beam;
  const double dt_critical = beam.body->estimate_critical_time_step();
  std::cout << "explicit stability limit " << dt_critical << " s\n";
  ASSERT_GT(dt_critical, 0.);
  for (const double factor : {0.5, 10.})
    {
      const double drift = energy_drift(factor * dt_critical, 10000);
      std::cout << "dt = " << factor << " × limit: relative energy drift over "
                << "1e4 steps " << drift << '\n';
      EXPECT_LT(drift, 1e-8);
    }
}

// Constant point loads on the top face from rest: ½vᵀMv + ½uᵀKu equals the
// trapezoidal work of the loads to round-off (1e-10); with mass-proportional
// damping the energy falls short of the work (dissipation > 0).
TEST(Energy, WorkOfLoadsBalancesEnergy)
{
  for (const double alpha_m : {0., 200.})
    {
      Cantilever         beam(alpha_m);
      const unsigned int top = beam.body->add_boundary_polyline(3, 0);
      const unsigned int n   = beam.body->boundary_polyline(top).n_segments();
      beam.body->add_point_load(top, n - 1, 0.7, Tensor<1, 2>({3e3, -1e4}));
      beam.body->add_point_load(top, n / 2, 0.2, Tensor<1, 2>({-1e3, 5e3}));
      const double dt = 1e-5;
      for (unsigned int step = 0; step < 500; ++step)
        {
          if (step == 250)
            beam.body->clear_point_loads(); // unloading: work then decreases
          beam.body->advance(dt);
        }
      const double W = beam.body->point_load_work();
      EXPECT_EQ(W, beam.body->external_work());
      std::cout << "alpha_M = " << alpha_m << ": energy " << beam.energy()
                << " J/m, work " << W << " J/m\n";
      if (alpha_m == 0.)
        EXPECT_NEAR(beam.energy(), W, 1e-10 * W);
      else
        EXPECT_LT(beam.energy(), 0.99 * W);
    }
}

// The Newmark step's product with M leaves out M's stored zeros
// (fem/source/compact_rows.h): the consistent mass of a Q2 displacement on
// K's sparsity, assembled as the body does (same component only), on a
// distorted 5×3 mesh. Every entry of the 1D Q2 mass matrix is non-zero, so
// exactly the cross-component half of the stored entries is left out, and
// each row sums the same products in the same order as Epetra's product:
// the results must agree bit for bit, for any x; so must each row of it
// by row_product() (the rows the reactions read).
TEST(Energy, MassProductWithoutStoredZerosIsEpetrasBitForBit)
{
  Triangulation<2> tria;
  GridGenerator::subdivided_hyper_rectangle(tria,
                                            {5, 3},
                                            Point<2>(0., 0.),
                                            Point<2>(0.05, 0.02));
  GridTools::distort_random(0.2, tria, true, 7);
  const FESystem<2> fe(FE_Q<2>(2), 2);
  DoFHandler<2>     dofs(tria);
  dofs.distribute_dofs(fe);
  DynamicSparsityPattern pattern(dofs.n_dofs());
  DoFTools::make_sparsity_pattern(dofs, pattern);
  TrilinosWrappers::SparseMatrix mass;
  mass.reinit(dofs.locally_owned_dofs(), pattern, MPI_COMM_SELF);
  const QGauss<2>    quadrature(3);
  FEValues<2>        values(fe, quadrature, update_values | update_JxW_values);
  FullMatrix<double> cell_mass(fe.n_dofs_per_cell());
  std::vector<types::global_dof_index> indices(fe.n_dofs_per_cell());
  for (const auto &cell : dofs.active_cell_iterators())
    {
      values.reinit(cell);
      cell_mass = 0.;
      for (unsigned int q = 0; q < quadrature.size(); ++q)
        for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
          for (unsigned int j = 0; j < fe.n_dofs_per_cell(); ++j)
            if (fe.system_to_component_index(i).first ==
                fe.system_to_component_index(j).first)
              cell_mass(i, j) += 7850. * values.shape_value(i, q) *
                                 values.shape_value(j, q) * values.JxW(q);
      cell->get_dof_indices(indices);
      mass.add(indices, cell_mass);
    }
  mass.compress(VectorOperation::add);

  fem::CompactRows compact;
  ASSERT_TRUE(compact.reinit(mass.trilinos_matrix()));
  EXPECT_EQ(2 * compact.n_entries(), mass.n_nonzero_elements());
  TrilinosWrappers::MPI::Vector x(dofs.locally_owned_dofs(), MPI_COMM_SELF),
    y(x), z(x);
  std::mt19937                           random(3);
  std::uniform_real_distribution<double> uniform(-1., 1.);
  for (unsigned int trial = 0; trial < 3; ++trial)
    {
      for (double &entry : x)
        entry = std::ldexp(uniform(random), trial * 20 - 20);
      mass.vmult(y, x);
      compact.vmult(z.begin(), x.begin());
      unsigned int n_different = 0, n_rows_different = 0;
      for (unsigned int i = 0; i < dofs.n_dofs(); ++i)
        {
          n_different += y[i] != z[i];
          n_rows_different +=
            y[i] != fem::row_product(mass.trilinos_matrix(), i, x.begin());
        }
      EXPECT_EQ(n_different, 0u) << "trial " << trial;
      EXPECT_EQ(n_rows_different, 0u) << "trial " << trial;
    }
  std::cout << mass.n_nonzero_elements() << " stored entries, "
            << compact.n_entries() << " non-zero\n";
}

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
