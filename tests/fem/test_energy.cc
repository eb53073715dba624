// Issue point 4: undamped Newmark (β = 1/4, γ = 1/2) conserves the discrete
// energy ½vᵀMv + ½uᵀKu exactly, for any step (unconditional stability), and
// the work of the applied loads balances the energy.

#include <deal.II/base/mpi.h>
#include <deal.II/grid/grid_generator.h>

#include <fem/elastic_body.h>

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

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

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
