// Issue point 3: the first axial period of a slender platen-like bar from a
// free Newmark vibration, Rayleigh damping of that mode, and the static
// tip deflection of a cantilever against (Timoshenko) beam theory.

#include <deal.II/base/mpi.h>
#include <deal.II/grid/grid_generator.h>

#include <fem/elastic_body.h>

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

using namespace dealii;

namespace
{
  const fem::ElasticMaterial steel{200e9, 0.3, 7850.};

  // A bar [0, L]×[0, H] with ids 0 (x=0), 1 (x=L), 2 (y=0), 3 (y=H).
  void
  make_bar(Triangulation<2>  &tria,
           const double       L,
           const double       H,
           const unsigned int n_x,
           const unsigned int n_y)
  {
    GridGenerator::subdivided_hyper_rectangle(
      tria, {n_x, n_y}, Point<2>(0., 0.), Point<2>(L, H), true);
    for (const auto &cell : tria.active_cell_iterators())
      cell->set_material_id(0);
  }

  struct FreeVibration
  {
    double period;
    double damping_ratio;
  };

  // Fixed–free bar on a roller at x = 0 (u_x = 0, u_y = 0 at one corner),
  // lateral faces free: in plane strain the rod modulus is E' = E/(1−ν²)
  // (σ_yy = 0, ε_zz = 0), c = sqrt(E'/ρ), T_1 = 4L/c. Released from the
  // first mode shape u_x = U sin(πx/2L) with its Poisson contraction
  // u_y = −ν/(1−ν) ε_xx y. Period from the zero crossings of the mean tip
  // displacement, damping ratio from the logarithmic decrement of its peaks.
  FreeVibration
  free_vibration(const double L,
                 const double H,
                 const double rayleigh_stiffness,
                 const double steps_per_period,
                 const double n_periods)
  {
    Triangulation<2> tria;
    make_bar(tria, L, H, 40, 2);
    fem::ElasticBodyParameters prm;
    prm.materials[0]       = steel;
    prm.rayleigh_stiffness = rayleigh_stiffness;
    fem::ElasticBody<2> body(tria, prm, MPI_COMM_SELF);
    body.add_dirichlet_boundary(0,
                                ComponentMask(std::vector<bool>{true, false}));
    body.add_dirichlet_vertex(Point<2>(0., 0.),
                              ComponentMask(std::vector<bool>{false, true}));
    const unsigned int tip = body.add_boundary_mean(1, 0);

    const double U = 1e-6 * L, k = M_PI / (2. * L);
    const double nu_strip = steel.poisson_ratio / (1. - steel.poisson_ratio);
    body.set_initial_condition(
      [&](const Point<2> &x) {
        return Tensor<1, 2>({U * std::sin(k * x[0]),
                             -nu_strip * U * k * std::cos(k * x[0]) * x[1]});
      },
      [](const Point<2> &) { return Tensor<1, 2>(); });

    const double c  = std::sqrt(steel.plane_strain_modulus() / steel.density);
    const double T  = 4. * L / c;
    const double dt = T / steps_per_period;
    std::vector<double> crossings, peaks;
    double u_prev2 = 0., u_prev = body.boundary_mean_displacement(tip);
    for (unsigned int n = 1; n <= n_periods * steps_per_period; ++n)
      {
        body.advance(dt);
        const double u = body.boundary_mean_displacement(tip);
        if ((u_prev > 0.) != (u > 0.))
          crossings.push_back(body.time() - dt * u / (u - u_prev));
        if (n >= 2 && std::abs(u_prev) > std::abs(u) &&
            std::abs(u_prev) > std::abs(u_prev2))
          peaks.push_back(std::abs(u_prev));
        u_prev2 = u_prev;
        u_prev  = u;
      }
    FreeVibration result;
    result.period =
      2. * (crossings.back() - crossings.front()) / (crossings.size() - 1);
    // Half-period decrement between successive |peaks|: δ/2 = πζ/sqrt(1−ζ²).
    const double half_decrement =
      std::log(peaks.front() / peaks.back()) / (peaks.size() - 1);
    result.damping_ratio =
      half_decrement / std::sqrt(M_PI * M_PI + half_decrement * half_decrement);
    return result;
  }
} // namespace

// 1D theory is exact up to lateral inertia (Rayleigh–Love, relative
// ~(ν' π r_g / 2L)² / 2 ~ 5e-5 for L/H = 20), Q2 dispersion (h = L/40,
// ~1e-6) and Newmark's period elongation (ω Δt)²/12 = 2e-5 at 400 steps
// per period: the 1% is met by far (measured 1.1e-4).
TEST(Vibration, AxialPeriodOfFixedFreeBar)
{
  const double        L = 0.2, H = 0.01;
  const FreeVibration v = free_vibration(L, H, 0., 400., 3.);
  const double        T =
    4. * L / std::sqrt(steel.plane_strain_modulus() / steel.density);
  std::cout << "period " << v.period << " s, 4L/c = " << T
            << " s, relative error " << v.period / T - 1. << '\n';
  EXPECT_NEAR(v.period / T, 1., 0.01);
  EXPECT_NEAR(v.damping_ratio, 0., 1e-3);
}

// Stiffness-proportional damping gives mode 1 the ratio ζ = α_K ω_1 / 2;
// Newmark's trapezoidal rule adds none. Tolerance 2% of ζ: the peaks also
// carry the (more damped) higher modes excited by the imperfect initial
// shape, and sampling puts each peak up to Δt/2 off (measured 0.2%).
TEST(Vibration, RayleighDampingRatio)
{
  const double L = 0.2, H = 0.01;
  const double omega =
    2. * M_PI /
    (4. * L / std::sqrt(steel.plane_strain_modulus() / steel.density));
  const double        zeta = 0.02;
  const FreeVibration v    = free_vibration(L, H, 2. * zeta / omega, 400., 3.);
  std::cout << "damping ratio " << v.damping_ratio << ", expected " << zeta
            << '\n';
  EXPECT_NEAR(v.damping_ratio, zeta, 0.02 * zeta);
}

// Cantilever L/H = 20 clamped at x = 0, shear load P (N/m) spread uniformly
// over the end face, static. Plane-strain Timoshenko beam:
// δ = P L³ / (3 E' I) + P L / (κ G H), E' = E/(1−ν²), I = H³/12, κ = 5/6.
// Shear is 0.2% of δ; the clamped face and the end load differ from the
// beam's idealisation by O(H/L)² too, and Q2 on 80×4 elements converges
// the bending to 1e-5: tolerance 1% (the issue's), measured −0.2%.
TEST(Vibration, CantileverTipDeflection)
{
  const double     L = 0.2, H = 0.01, P = 1e3;
  Triangulation<2> tria;
  make_bar(tria, L, H, 80, 4);
  fem::ElasticBodyParameters prm;
  prm.materials[0] = steel;
  prm.integration  = fem::TimeIntegration::quasi_static;
  fem::ElasticBody<2> body(tria, prm, MPI_COMM_SELF);
  body.add_dirichlet_boundary(0, ComponentMask(2, true));
  body.set_traction(1, Tensor<1, 2>({0., -P / H}));
  const unsigned int tip = body.add_boundary_mean(1, 1);
  body.advance(1.);

  const double I     = H * H * H / 12.;
  const double kappa = 5. / 6.;
  const double delta = P * L * L * L / (3. * steel.plane_strain_modulus() * I) +
                       P * L / (kappa * steel.shear_modulus() * H);
  const double measured = -body.boundary_mean_displacement(tip);
  std::cout << "tip deflection " << measured << " m, beam theory " << delta
            << " m, relative error " << measured / delta - 1. << '\n';
  EXPECT_NEAR(measured / delta, 1., 0.01);
  // The clamp carries the load.
  EXPECT_NEAR(body.reaction_force(0)[1], P, 1e-8 * P);
}

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
