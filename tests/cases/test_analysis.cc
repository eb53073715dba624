// Loop and backbone analysis (doc/design.md §2.6 items 5–7,
// doc/verification.md §7) against closed-form answers.
#include <cases/analysis.h>
#include <dem/exceptions.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

namespace
{
  constexpr double pi = 3.14159265358979323846;

  double
  relative_error(double value, double expected)
  {
    return std::abs(value - expected) / std::abs(expected);
  }

  // A fresh directory per test (ctest runs the tests in parallel).
  std::filesystem::path
  scratch_directory()
  {
    const auto *info = ::testing::UnitTest::GetInstance()->current_test_info();
    const auto  path = std::filesystem::temp_directory_path() /
                      (std::string("demfem_test_analysis_") +
                       info->test_suite_name() + "_" + info->name());
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
    return path;
  }

  std::string
  first_line(const std::filesystem::path &path)
  {
    std::ifstream in(path);
    std::string   line;
    std::getline(in, line);
    return line;
  }

  void
  write_text(const std::filesystem::path &path, const std::string &text)
  {
    std::ofstream out(path);
    out << text;
  }

  // Expects dem::Error whose message contains `fragment`.
  template <typename F>
  void
  expect_error(F &&f, const std::string &fragment)
  {
    try
      {
        f();
        ADD_FAILURE() << "no dem::Error (expected one mentioning '" << fragment
                      << "')";
      }
    catch (const dem::Error &e)
      {
        EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos)
          << "message: " << e.what();
      }
  }

  // The loading of §2.6 item 3 with φ0 = −π/2: ε = ε0 (1 + sin(ωt − π/2)),
  // `samples` per cycle over `cycles` (may be fractional) cycles from t0;
  // σ = E ε + η ε̇ and ε3 = −ν_lateral ε1.
  cases::CyclicSeries
  viscoelastic_series(double       young_modulus,
                      double       viscosity,
                      double       omega,
                      double       strain_0,
                      double       t0,
                      unsigned int samples,
                      double       cycles,
                      double       lateral_ratio)
  {
    const double        period = 2 * pi / omega;
    cases::CyclicSeries series;
    for (unsigned int i = 0; i <= cycles * samples; ++i)
      {
        const double t      = t0 + i * period / samples;
        const double phase  = omega * (t - t0) - pi / 2;
        const double strain = strain_0 * (1 + std::sin(phase));
        const double rate   = strain_0 * omega * std::cos(phase);
        series.time.push_back(t);
        series.axial_strain.push_back(strain);
        series.deviator_stress.push_back(young_modulus * strain +
                                         viscosity * rate);
        series.lateral_strain.push_back(-lateral_ratio * strain);
      }
    return series;
  }
} // namespace



// Shoelace area of closed polygons, both orientations.
TEST(ShoelaceArea, Polygons)
{
  // Unit square, counter-clockwise, then reversed.
  std::vector<double> x = {0, 1, 1, 0}, y = {0, 0, 1, 1};
  EXPECT_EQ(cases::signed_shoelace_area(x, y), 1.0);
  std::vector<double> xr(x.rbegin(), x.rend()), yr(y.rbegin(), y.rend());
  EXPECT_EQ(cases::signed_shoelace_area(xr, yr), -1.0);
  EXPECT_EQ(cases::shoelace_area(xr, yr), 1.0);

  // Right triangle with legs 4 and 3, clockwise.
  EXPECT_EQ(cases::signed_shoelace_area({0, 0, 4}, {0, 3, 0}), -6.0);

  // The same square far from the origin (vertices relative to the first).
  EXPECT_EQ(cases::shoelace_area({1e6, 1e6 + 1, 1e6 + 1, 1e6},
                                 {2e6, 2e6, 2e6 + 1, 2e6 + 1}),
            1.0);

  // Regular 12-gon of circumradius 2: (n/2) R² sin(2π/n) = 12.
  std::vector<double> px, py;
  for (int i = 0; i < 12; ++i)
    {
      px.push_back(3 + 2 * std::cos(2 * pi * i / 12));
      py.push_back(-1 + 2 * std::sin(2 * pi * i / 12));
    }
  EXPECT_NEAR(cases::signed_shoelace_area(px, py), 12.0, 1e-14);

  // Degenerate and malformed input.
  EXPECT_EQ(cases::shoelace_area({0, 1}, {0, 1}), 0.0);
  EXPECT_THROW(cases::shoelace_area({0, 1, 1}, {0, 1}), dem::Error);
}



// σ = E ε + η ε̇ on ε = ε0 (1 + sin(ωt − π/2)): σ_a = ε0 sqrt(E² + (ηω)²),
// W_D = π ηω ε0². The equivalent-linear decomposition of the loop gives back
// E' = E and E'' = ηω, hence D = E''/(2E') = ηω/(2E); the ASTM ratio
// W_D/(4π W_S) with W_S = σ_a ε_a/2 is ηω/(2 E_sec). 20000 samples per cycle
// keep the discretisation error (sampled peaks, inscribed polygon) near 1e-8.
TEST(Loops, LinearViscoelastic)
{
  const double E = 50e6, eta_omega = 0.2 * E, omega = 2 * pi * 5;
  const double strain_0 = 1e-3, t0 = 0.3, lateral_ratio = 0.3;
  const auto   series = viscoelastic_series(
    E, eta_omega / omega, omega, strain_0, t0, 20000, 3.25, lateral_ratio);

  cases::LoopParameters parameters;
  parameters.period        = 2 * pi / omega;
  parameters.start_time    = t0;
  parameters.poisson_ratio = 0.4;
  const auto loops         = cases::compute_loops(series, parameters);
  ASSERT_EQ(loops.size(), 3u);

  const double secant  = std::sqrt(E * E + eta_omega * eta_omega);
  const double damping = eta_omega / (2 * E);
  for (const auto &loop : loops)
    {
      const double storage = loop.storage_modulus;
      const double d       = loop.loss_modulus / (2 * storage);
      EXPECT_EQ(loop.n_samples, 20001u);
      EXPECT_LT(relative_error(loop.strain_amplitude, strain_0), 1e-12);
      EXPECT_LT(relative_error(loop.stress_amplitude, strain_0 * secant), 1e-7);
      EXPECT_LT(relative_error(loop.secant_modulus, secant), 1e-7);
      EXPECT_LT(relative_error(loop.dissipated_energy,
                               pi * eta_omega * strain_0 * strain_0),
                1e-7);
      EXPECT_LT(relative_error(storage, E), 1e-7);
      EXPECT_LT(relative_error(loop.loss_modulus, eta_omega), 1e-7);
      EXPECT_LT(relative_error(d, damping), 1e-7);
      EXPECT_LT(relative_error(loop.damping_ratio, eta_omega / (2 * secant)),
                1e-7);
      // 45° plane: γ = ε1 − ε3 = (1 + 0.3) ε1, τ = σ_d/2.
      EXPECT_LT(relative_error(loop.shear_strain_amplitude,
                               (1 + lateral_ratio) * strain_0),
                1e-12);
      EXPECT_EQ(loop.shear_stress_amplitude, loop.stress_amplitude / 2);
      EXPECT_LT(relative_error(loop.shear_strain_amplitude_assumed,
                               1.4 * strain_0),
                1e-12);
      EXPECT_DOUBLE_EQ(loop.shear_modulus,
                       loop.shear_stress_amplitude /
                         loop.shear_strain_amplitude);
      std::cout << "cycle " << loop.cycle
                << ": relative error E = " << relative_error(storage, E)
                << ", D = " << relative_error(d, damping) << ", W_D = "
                << relative_error(loop.dissipated_energy,
                                  pi * eta_omega * strain_0 * strain_0)
                << ", E_sec = " << relative_error(loop.secant_modulus, secant)
                << "\n";
    }
}



// n full cycles and a partial one give n loops, numbered from 1; samples
// before t0 are ignored; sampling need not divide the period.
TEST(Loops, SplitIntoCycles)
{
  const double omega = 2 * pi, E = 1e6, eta = 1e4;
  {
    auto series = viscoelastic_series(E, eta, omega, 1e-3, -0.5, 64, 4.6, 0);
    cases::LoopParameters parameters;
    parameters.period = 1.0;
    // Cycle 1 starts half a period into the series.
    parameters.start_time = 0.0;
    const auto loops      = cases::compute_loops(series, parameters);
    ASSERT_EQ(loops.size(), 4u);
    for (unsigned int k = 0; k < loops.size(); ++k)
      {
        EXPECT_EQ(loops[k].cycle, k + 1);
        EXPECT_EQ(loops[k].n_samples, 65u);
      }
  }
  {
    // 50.3 samples per period: cycle ends fall between samples.
    cases::CyclicSeries series;
    for (int i = 0; i <= 5 * 50.3; ++i)
      {
        const double t = i / 50.3;
        series.time.push_back(t);
        series.axial_strain.push_back(1 - std::cos(omega * t));
        series.deviator_stress.push_back(1 - std::cos(omega * t - 0.1));
        series.lateral_strain.push_back(0);
      }
    cases::LoopParameters parameters;
    parameters.period = 1.0;
    EXPECT_EQ(cases::compute_loops(series, parameters).size(), 5u);
    series.time.resize(4 * 50.3 + 1);
    series.axial_strain.resize(series.time.size());
    series.deviator_stress.resize(series.time.size());
    series.lateral_strain.resize(series.time.size());
    EXPECT_EQ(cases::compute_loops(series, parameters).size(), 4u);
  }
}



// Malformed input gives a dem::Error that says what is wrong.
TEST(Loops, BadInput)
{
  const double omega = 2 * pi;
  const auto   good  = viscoelastic_series(1e6, 1e4, omega, 1e-3, 0, 64, 2, 0);
  cases::LoopParameters parameters;
  parameters.period = 1.0;

  auto series = good;
  series.deviator_stress.pop_back();
  expect_error([&] { cases::compute_loops(series, parameters); },
               "different lengths");

  series = good;
  std::swap(series.time[5], series.time[6]);
  expect_error([&] { cases::compute_loops(series, parameters); },
               "not strictly increasing");

  series                 = good;
  series.axial_strain[3] = std::nan("");
  expect_error([&] { cases::compute_loops(series, parameters); },
               "axial_strain[3] is not finite");

  expect_error([&] { cases::compute_loops(cases::CyclicSeries(), parameters); },
               "0 samples");

  auto bad_period   = parameters;
  bad_period.period = 0;
  expect_error([&] { cases::compute_loops(good, bad_period); },
               "period must be positive");

  auto bad_nu          = parameters;
  bad_nu.poisson_ratio = 0.6;
  expect_error([&] { cases::compute_loops(good, bad_nu); }, "Poisson ratio");

  auto late       = parameters;
  late.start_time = -0.5;
  expect_error([&] { cases::compute_loops(good, late); },
               "after the start of cycle 1");

  // Less than one cycle.
  const auto short_series =
    viscoelastic_series(1e6, 1e4, omega, 1e-3, 0, 64, 0.7, 0);
  expect_error([&] { cases::compute_loops(short_series, parameters); },
               "no complete cycle");

  // 5 samples per cycle (6 with both ends) is fewer than 8.
  const auto sparse = viscoelastic_series(1e6, 1e4, omega, 1e-3, 0, 5, 2, 0);
  expect_error([&] { cases::compute_loops(sparse, parameters); },
               "cycle 1 has 6 samples");

  series = good;
  std::fill(series.axial_strain.begin(), series.axial_strain.end(), 1e-3);
  expect_error([&] { cases::compute_loops(series, parameters); },
               "cycle 1 has zero amplitude");

  // ε3 = ε1: γ = ε1 − ε3 does not vary.
  series                = good;
  series.lateral_strain = series.axial_strain;
  expect_error([&] { cases::compute_loops(series, parameters); },
               "zero shear strain amplitude");
}



// The representative loop: mean of the last ⌈n/2⌉ cycles, or the last one.
TEST(Backbone, RepresentativeLoop)
{
  std::vector<cases::LoopResult> loops(5);
  for (unsigned int k = 0; k < 5; ++k)
    {
      loops[k].cycle                          = k + 1;
      loops[k].strain_amplitude               = 1e-3 * (k + 1);
      loops[k].stress_amplitude               = 1e3 * (k + 1) * (k + 1);
      loops[k].shear_strain_amplitude         = 2e-3 * (k + 1);
      loops[k].shear_stress_amplitude         = loops[k].stress_amplitude / 2;
      loops[k].shear_strain_amplitude_assumed = 1.5e-3 * (k + 1);
      loops[k].damping_ratio                  = 0.01 * (k + 1);
    }

  // Cycles 3, 4, 5.
  const auto mean = cases::backbone_point(2e-4, loops);
  EXPECT_EQ(mean.amplitude, 2e-4);
  EXPECT_EQ(mean.n_loops, 3u);
  EXPECT_DOUBLE_EQ(mean.strain_amplitude, 4e-3);
  EXPECT_DOUBLE_EQ(mean.stress_amplitude, 1e3 * (9 + 16 + 25) / 3.0);
  EXPECT_DOUBLE_EQ(mean.shear_strain_amplitude, 8e-3);
  EXPECT_DOUBLE_EQ(mean.shear_stress_amplitude, mean.stress_amplitude / 2);
  EXPECT_DOUBLE_EQ(mean.shear_strain_amplitude_assumed, 6e-3);
  EXPECT_DOUBLE_EQ(mean.damping_ratio, 0.04);
  EXPECT_DOUBLE_EQ(mean.secant_modulus,
                   mean.stress_amplitude / mean.strain_amplitude);
  EXPECT_DOUBLE_EQ(mean.shear_modulus,
                   mean.shear_stress_amplitude / mean.shear_strain_amplitude);

  const auto last =
    cases::backbone_point(2e-4, loops, cases::RepresentativeLoop::last_cycle);
  EXPECT_EQ(last.n_loops, 1u);
  EXPECT_DOUBLE_EQ(last.stress_amplitude, 25e3);
  EXPECT_DOUBLE_EQ(last.damping_ratio, 0.05);

  // One loop: ⌈1/2⌉ = 1.
  EXPECT_EQ(cases::backbone_point(1e-4, {loops[0]}).n_loops, 1u);

  expect_error([&] { cases::backbone_point(1e-4, {}); }, "no loops");
  expect_error([&] { cases::backbone_point(0, loops); }, "must be positive");
}



// Points on σ = ε/(a + b ε), τ = γ/(a' + b' γ) and D = D_max (1 − G/G_max)
// give the parameters back to round-off.
TEST(Backbone, HardinDrnevichRecoversParameters)
{
  const double a = 1 / 80e6, b = 1 / 200e3;        // E_max, σ_ult
  const double a_shear = 1 / 30e6, b_shear = 1e-5; // G_max, τ_max = 1e5
  const double d_max   = 0.25;
  const double gamma_r = a_shear / b_shear;

  std::vector<cases::BackbonePoint> points;
  for (int i = 0; i < 6; ++i)
    {
      cases::BackbonePoint p;
      p.amplitude        = 1e-5 * std::pow(3.0, i);
      p.strain_amplitude = 1e-5 * std::pow(3.0, i);
      p.stress_amplitude = p.strain_amplitude / (a + b * p.strain_amplitude);
      p.shear_strain_amplitude = 1.4 * p.strain_amplitude;
      p.shear_stress_amplitude = p.shear_strain_amplitude /
                                 (a_shear + b_shear * p.shear_strain_amplitude);
      p.damping_ratio =
        d_max * (1 - 1 / (1 + p.shear_strain_amplitude / gamma_r));
      points.push_back(p);
    }

  const auto model = cases::fit_hardin_drnevich(points);
  EXPECT_LT(relative_error(model.axial.a, a), 1e-12);
  EXPECT_LT(relative_error(model.axial.b, b), 1e-12);
  EXPECT_LT(relative_error(model.initial_modulus, 80e6), 1e-12);
  EXPECT_LT(relative_error(model.ultimate_stress, 200e3), 1e-12);
  EXPECT_NEAR(model.axial.r_squared, 1.0, 1e-14);
  EXPECT_EQ(model.axial.n_points, 6u);

  EXPECT_LT(relative_error(model.shear.a, a_shear), 1e-12);
  EXPECT_LT(relative_error(model.shear.b, b_shear), 1e-12);
  EXPECT_LT(relative_error(model.initial_shear_modulus, 30e6), 1e-12);
  EXPECT_LT(relative_error(model.shear_strength, 1e5), 1e-12);
  EXPECT_LT(relative_error(model.reference_shear_strain, gamma_r), 1e-12);
  EXPECT_NEAR(model.shear.r_squared, 1.0, 1e-14);

  EXPECT_LT(relative_error(model.max_damping_ratio, d_max), 1e-12);
  EXPECT_NEAR(model.damping_r_squared, 1.0, 1e-14);
  EXPECT_DOUBLE_EQ(model.modulus_ratio(gamma_r), 0.5);
  EXPECT_DOUBLE_EQ(model.damping_ratio(gamma_r), d_max / 2);
  EXPECT_TRUE(model.valid) << model.reason;
  EXPECT_EQ(model.reason, "");
}



// A straight backbone (an elastic specimen, D ≈ 1e-5) still fits a
// hyperbola, with σ_ult far beyond the measured stresses and a damping
// model worse than the mean: flagged as not valid, with the reasons, in
// the model and in model.json; a hyperbolic backbone is valid.
TEST(Backbone, DegenerateFitIsMarkedInvalid)
{
  const auto sweep = [](const double               a,
                        const double               b,
                        const std::vector<double> &damping) {
    std::vector<cases::BackbonePoint> points;
    for (std::size_t i = 0; i < damping.size(); ++i)
      {
        cases::BackbonePoint p;
        p.amplitude        = 2e-5 * std::pow(2.0, i);
        p.strain_amplitude = 3e-4 * std::pow(2.0, i);
        p.stress_amplitude = p.strain_amplitude / (a + b * p.strain_amplitude);
        p.shear_strain_amplitude = 1.5 * p.strain_amplitude;
        p.shear_stress_amplitude = p.stress_amplitude / 2;
        p.damping_ratio          = damping[i];
        points.push_back(p);
      }
    return points;
  };
  // E = 30 MPa, σ_ult = 1 GPa: straight up to the largest 290 kPa.
  const auto straight = cases::fit_hardin_drnevich(
    sweep(1 / 30e6, 1e-9, {1.1e-5, 0.9e-5, 1.2e-5, 0.8e-5, 1.1e-5, 0.9e-5}));
  EXPECT_FALSE(straight.valid);
  EXPECT_NE(straight.reason.find("sigma_ult"), std::string::npos)
    << straight.reason;
  EXPECT_NE(straight.reason.find("largest measured stress amplitude"),
            std::string::npos)
    << straight.reason;
  EXPECT_NE(straight.reason.find("gamma_r"), std::string::npos)
    << straight.reason;
  EXPECT_LT(straight.damping_r_squared, 0);
  EXPECT_NE(straight.reason.find("damping R^2"), std::string::npos)
    << straight.reason;

  // E = 30 MPa, σ_ult = 80 kPa, D rising with γ as the model has it.
  auto hyperbolic = sweep(1 / 30e6, 1 / 80e3, std::vector<double>(6, 0.0));
  {
    const auto first = cases::fit_hardin_drnevich(hyperbolic);
    for (auto &p : hyperbolic)
      p.damping_ratio =
        0.3 * (1 - first.modulus_ratio(p.shear_strain_amplitude));
  }
  const auto proper = cases::fit_hardin_drnevich(hyperbolic);
  EXPECT_TRUE(proper.valid) << proper.reason;

  const auto dir = scratch_directory();
  for (const auto &[model, expected] :
       {std::pair<const cases::HardinDrnevichModel *, std::string>{
          &straight, "\"valid\": false"},
        {&proper, "\"valid\": true"}})
    {
      cases::write_model_json((dir / "model.json").string(), *model);
      std::ifstream     in(dir / "model.json");
      const std::string text((std::istreambuf_iterator<char>(in)),
                             std::istreambuf_iterator<char>());
      EXPECT_NE(text.find(expected), std::string::npos) << text;
      EXPECT_NE(text.find("\"reason\": \"" + model->reason + "\""),
                std::string::npos)
        << text;
      EXPECT_NE(text.find("\"sigma_ult\""), std::string::npos);
    }
  std::filesystem::remove_all(dir);
}



// Noisy points: the fit is the least-squares line of ε/σ against ε, and R² is
// the coefficient of determination in σ space.
TEST(Backbone, HyperbolaFitQuality)
{
  const std::vector<double> x   = {1e-4, 2e-4, 4e-4, 8e-4};
  const std::vector<double> y   = {9.5e3, 17.0e3, 30.0e3, 45.0e3};
  const auto                fit = cases::fit_hyperbola(x, y);

  // Normal equations of q = a + b x, q = x/y, solved by hand.
  double sx = 0, sq = 0, sxx = 0, sxq = 0;
  for (int i = 0; i < 4; ++i)
    {
      const double q = x[i] / y[i];
      sx += x[i];
      sq += q;
      sxx += x[i] * x[i];
      sxq += x[i] * q;
    }
  const double b = (4 * sxq - sx * sq) / (4 * sxx - sx * sx);
  const double a = (sq - b * sx) / 4;
  EXPECT_LT(relative_error(fit.a, a), 1e-10);
  EXPECT_LT(relative_error(fit.b, b), 1e-10);

  double mean = 0, residual = 0, total = 0;
  for (double v : y)
    mean += v / 4;
  for (int i = 0; i < 4; ++i)
    {
      const double fitted = x[i] / (a + b * x[i]);
      residual += (y[i] - fitted) * (y[i] - fitted);
      total += (y[i] - mean) * (y[i] - mean);
    }
  EXPECT_NEAR(fit.r_squared, 1 - residual / total, 1e-10);
  EXPECT_LT(fit.r_squared, 1.0);
}



TEST(Backbone, FitErrors)
{
  const auto on_hyperbola = [](double a, double b, std::vector<double> x) {
    std::vector<double> y;
    for (double v : x)
      y.push_back(v / (a + b * v));
    return y;
  };

  expect_error([] { cases::fit_hyperbola({1e-3}, {1e3}, "backbone"); },
               "backbone fit: 1 points");
  expect_error(
    [] {
      cases::fit_hyperbola({1e-3, 2e-3}, {1e3});
    },
    "2 x values but 1 y values");
  expect_error(
    [] {
      cases::fit_hyperbola({1e-3, 0}, {1e3, 2e3});
    },
    "point 1 (0, 2000) is not positive");
  expect_error(
    [] {
      cases::fit_hyperbola({1e-3, 2e-3}, {1e3, -2e3});
    },
    "not positive");
  expect_error(
    [] {
      cases::fit_hyperbola({1e-3, 1e-3}, {1e3, 2e3});
    },
    "same x");
  // a < 0: x/y = −1e-9 + 1e-5 x.
  const std::vector<double> x = {1e-3, 3e-3, 1e-2};
  expect_error([&] { cases::fit_hyperbola(x, on_hyperbola(-1e-9, 1e-5, x)); },
               "no positive initial modulus");
  // b < 0: stiffening.
  const std::vector<double> small = {1e-4, 3e-4, 1e-3};
  expect_error(
    [&] { cases::fit_hyperbola(small, on_hyperbola(1e-8, -1e-6, small)); },
    "no finite asymptote");

  std::vector<cases::BackbonePoint> two(2);
  expect_error([&] { cases::fit_hardin_drnevich(two); }, "at least 3");
  std::vector<cases::BackbonePoint> three(3);
  for (int i = 0; i < 3; ++i)
    {
      three[i].strain_amplitude       = x[i];
      three[i].stress_amplitude       = x[i] / (1e-8 + 1e-5 * x[i]);
      three[i].shear_strain_amplitude = 0; // not measured
      three[i].shear_stress_amplitude = three[i].stress_amplitude / 2;
    }
  expect_error([&] { cases::fit_hardin_drnevich(three); },
               "shear backbone fit: point 0");
}



// The writers give the exact headers and the numbers back bit for bit.
TEST(Writers, RoundTrip)
{
  const auto directory = scratch_directory();

  const auto series =
    viscoelastic_series(3e7, 2e5, 2 * pi * 2, 2e-3, 0, 256, 3, 0.2);
  cases::LoopParameters parameters;
  parameters.period = 0.5;
  const auto loops  = cases::compute_loops(series, parameters);
  cases::write_loops_csv((directory / "loops.csv").string(), loops);
  EXPECT_EQ(first_line(directory / "loops.csv"),
            "cycle,strain_amplitude,stress_amplitude,secant_modulus,"
            "dissipated_energy,damping_ratio,shear_strain_amplitude,"
            "shear_stress_amplitude,shear_strain_amplitude_assumed,"
            "shear_modulus,storage_modulus,loss_modulus,"
            "volumetric_strain_amplitude,volumetric_strain_drift,"
            "lateral_strain_amplitude,lateral_strain_drift,"
            "grain_stress_amplitude");
  EXPECT_FALSE(std::filesystem::exists(directory / "loops.csv.part"));
  const auto table = cases::read_csv_table((directory / "loops.csv").string());
  ASSERT_EQ(table.n_rows(), loops.size());
  for (std::size_t i = 0; i < loops.size(); ++i)
    {
      EXPECT_EQ(table.column("cycle")[i], loops[i].cycle);
      EXPECT_EQ(table.column("strain_amplitude")[i], loops[i].strain_amplitude);
      EXPECT_EQ(table.column("stress_amplitude")[i], loops[i].stress_amplitude);
      EXPECT_EQ(table.column("secant_modulus")[i], loops[i].secant_modulus);
      EXPECT_EQ(table.column("dissipated_energy")[i],
                loops[i].dissipated_energy);
      EXPECT_EQ(table.column("damping_ratio")[i], loops[i].damping_ratio);
      EXPECT_EQ(table.column("shear_strain_amplitude")[i],
                loops[i].shear_strain_amplitude);
      EXPECT_EQ(table.column("shear_stress_amplitude")[i],
                loops[i].shear_stress_amplitude);
      EXPECT_EQ(table.column("shear_strain_amplitude_assumed")[i],
                loops[i].shear_strain_amplitude_assumed);
      EXPECT_EQ(table.column("shear_modulus")[i], loops[i].shear_modulus);
      EXPECT_EQ(table.column("storage_modulus")[i], loops[i].storage_modulus);
      EXPECT_EQ(table.column("loss_modulus")[i], loops[i].loss_modulus);
      EXPECT_EQ(table.column("volumetric_strain_amplitude")[i],
                loops[i].volumetric_strain_amplitude);
      EXPECT_EQ(table.column("volumetric_strain_drift")[i],
                loops[i].volumetric_strain_drift);
      EXPECT_EQ(table.column("lateral_strain_amplitude")[i],
                loops[i].lateral_strain_amplitude);
      EXPECT_EQ(table.column("lateral_strain_drift")[i],
                loops[i].lateral_strain_drift);
      EXPECT_EQ(table.column("grain_stress_amplitude")[i],
                loops[i].grain_stress_amplitude);
    }

  std::vector<cases::BackbonePoint> points;
  for (int i = 1; i <= 4; ++i)
    {
      cases::BackbonePoint p;
      p.amplitude               = 1e-4 * i / 3.0;
      p.strain_amplitude        = p.amplitude / 0.07;
      p.stress_amplitude        = p.strain_amplitude / (1e-8 + 3e-6 * i);
      p.shear_strain_amplitude  = 1.3 * p.strain_amplitude;
      p.shear_stress_amplitude  = p.stress_amplitude / 2;
      p.damping_ratio           = 0.01 * std::sqrt(i);
      p.n_loops                 = i;
      p.volumetric_strain_drift = -1e-5 / i;
      p.grain_stress_amplitude  = 0.9 * p.stress_amplitude;
      points.push_back(p);
    }
  const auto backbone = directory / "backbone.csv";
  cases::write_backbone_csv(backbone.string(), points);
  EXPECT_EQ(first_line(backbone),
            "amplitude,strain_amplitude,stress_amplitude,"
            "shear_strain_amplitude,shear_stress_amplitude,secant_modulus,"
            "damping_ratio,shear_strain_amplitude_assumed,shear_modulus,"
            "n_loops,volumetric_strain_amplitude,volumetric_strain_drift,"
            "lateral_strain_amplitude,lateral_strain_drift,"
            "grain_stress_amplitude");
  const auto back = cases::read_csv_table(backbone.string());
  ASSERT_EQ(back.n_rows(), points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    {
      EXPECT_EQ(back.column("amplitude")[i], points[i].amplitude);
      EXPECT_EQ(back.column("strain_amplitude")[i], points[i].strain_amplitude);
      EXPECT_EQ(back.column("stress_amplitude")[i], points[i].stress_amplitude);
      EXPECT_EQ(back.column("shear_strain_amplitude")[i],
                points[i].shear_strain_amplitude);
      EXPECT_EQ(back.column("shear_stress_amplitude")[i],
                points[i].shear_stress_amplitude);
      EXPECT_EQ(back.column("damping_ratio")[i], points[i].damping_ratio);
      EXPECT_EQ(back.column("n_loops")[i], points[i].n_loops);
      EXPECT_EQ(back.column("volumetric_strain_drift")[i],
                points[i].volumetric_strain_drift);
      EXPECT_EQ(back.column("grain_stress_amplitude")[i],
                points[i].grain_stress_amplitude);
    }

  const auto model = cases::fit_hardin_drnevich(points);
  const auto json  = directory / "model.json";
  cases::write_model_json(json.string(), model);
  std::ifstream     in(json);
  const std::string text((std::istreambuf_iterator<char>(in)),
                         std::istreambuf_iterator<char>());
  const auto        value = [&](const std::string &key) {
    const auto at = text.find("\"" + key + "\": ");
    EXPECT_NE(at, std::string::npos) << key;
    return std::strtod(text.c_str() + at + key.size() + 4, nullptr);
  };
  EXPECT_NE(text.find("\"model\": \"hardin-drnevich\""), std::string::npos);
  EXPECT_EQ(value("E_max"), model.initial_modulus);
  EXPECT_EQ(value("sigma_ult"), model.ultimate_stress);
  EXPECT_EQ(value("G_max"), model.initial_shear_modulus);
  EXPECT_EQ(value("gamma_r"), model.reference_shear_strain);
  EXPECT_EQ(value("D_max"), model.max_damping_ratio);
  EXPECT_EQ(value("r_squared"), model.axial.r_squared);
  EXPECT_EQ(value("r_squared_shear"), model.shear.r_squared);
  EXPECT_EQ(value("tau_max"), model.shear_strength);
  EXPECT_EQ(value("a"), model.axial.a);
  EXPECT_EQ(value("b"), model.axial.b);
  EXPECT_EQ(value("n_points"), 4.0);
}



TEST(Writers, UnwritableDirectory)
{
  const std::string missing = "/nonexistent-demfem-directory/sub";
  expect_error([&] { cases::write_loops_csv(missing + "/loops.csv", {}); },
               missing + "/loops.csv.part");
  expect_error(
    [&] { cases::write_backbone_csv(missing + "/backbone.csv", {}); },
    "cannot open");
  expect_error(
    [&] {
      cases::write_model_json(missing + "/model.json",
                              cases::HardinDrnevichModel());
    },
    "cannot open");

  // JSON has no NaN: refused before the file is opened.
  const auto directory         = scratch_directory();
  auto       model             = cases::HardinDrnevichModel();
  model.reference_shear_strain = std::nan("");
  expect_error(
    [&] {
      cases::write_model_json((directory / "model.json").string(), model);
    },
    "gamma_r is not finite");
  EXPECT_FALSE(std::filesystem::exists(directory / "model.json"));
}



// history.csv-style tables: columns by name, a text phase column, errors
// naming file and line.
TEST(CsvReader, HistoryTable)
{
  const auto directory = scratch_directory();
  const auto path      = (directory / "history.csv").string();
  write_text(path,
             "time,phase,axial_strain,deviator_stress,lateral_strain\r\n"
             "0,consolidate,0,0,0\r\n"
             "0.5, cyclic ,1e-3,+2.5e3,-1e-4\r\n"
             "\r\n"
             "1.0,cyclic,2E-3,5000,-2e-4\r\n");
  const auto table = cases::read_csv_table(path);
  EXPECT_EQ(table.n_rows(), 3u);
  EXPECT_EQ(table.names().size(), 5u);
  EXPECT_EQ(table.names()[1], "phase");
  EXPECT_TRUE(table.has_column("lateral_strain"));
  EXPECT_FALSE(table.has_column("volumetric_strain"));
  EXPECT_EQ(table.text_column("phase")[1], "cyclic");
  EXPECT_EQ(table.column("deviator_stress")[1], 2.5e3);
  EXPECT_EQ(table.column("axial_strain")[2], 2e-3);
  expect_error([&] { table.column("volumetric_strain"); },
               "no numeric column 'volumetric_strain' (columns: time, phase");
  expect_error([&] { table.column("phase"); }, "no numeric column 'phase'");
  expect_error([&] { table.text_column("time"); }, "no text column 'time'");

  const auto series = cases::cyclic_series(table);
  EXPECT_EQ(series.time, (std::vector<double>{0.5, 1.0}));
  EXPECT_EQ(series.axial_strain, (std::vector<double>{1e-3, 2e-3}));
  EXPECT_EQ(series.deviator_stress, (std::vector<double>{2.5e3, 5e3}));
  EXPECT_EQ(series.lateral_strain, (std::vector<double>{-1e-4, -2e-4}));
}



// The series of `axial stress = grains`: bottom_grain_stress −
// confining_stress; a table without those columns and an unknown choice
// are refused.
TEST(CsvReader, GrainStressSeries)
{
  const auto directory = scratch_directory();
  const auto path      = (directory / "history.csv").string();
  write_text(path,
             "time,phase,axial_strain,deviator_stress,lateral_strain,"
             "bottom_grain_stress,confining_stress\n"
             "0,consolidate,0,0,0,1e5,1e5\n"
             "0.5,cyclic,1e-3,2.5e3,-1e-4,101500,1e5\n"
             "1.0,cyclic,2e-3,5e3,-2e-4,104000,100500\n");
  const auto table = cases::read_csv_table(path);
  EXPECT_EQ(cases::cyclic_series(table).deviator_stress,
            (std::vector<double>{2.5e3, 5e3}));
  const auto grains = cases::cyclic_series(table, "grains");
  EXPECT_EQ(grains.deviator_stress, (std::vector<double>{1.5e3, 3.5e3}));
  EXPECT_EQ(grains.time, (std::vector<double>{0.5, 1.0}));
  expect_error([&] { cases::cyclic_series(table, "membrane"); },
               "axial stress 'membrane' is none of load_cell, grains, "
               "weight_corrected");

  write_text(path,
             "time,phase,axial_strain,deviator_stress,lateral_strain\n"
             "0.5,cyclic,1e-3,2.5e3,-1e-4\n");
  expect_error(
    [&] { cases::cyclic_series(cases::read_csv_table(path), "grains"); },
    "no numeric column 'bottom_grain_stress'");
}



TEST(CsvReader, Errors)
{
  const auto directory = scratch_directory();
  const auto path      = (directory / "bad.csv").string();

  expect_error([&] { cases::read_csv_table(path); }, "cannot open '" + path);

  write_text(path, "");
  expect_error([&] { cases::read_csv_table(path); }, "is empty");

  write_text(path, "time,,x\n");
  expect_error([&] { cases::read_csv_table(path); },
               path + "':1: empty column name");

  write_text(path, "time,x,time\n");
  expect_error([&] { cases::read_csv_table(path); }, "'time' appears twice");

  write_text(path, "time,phase,x\n0,settle,1\n1,settle\n");
  expect_error([&] { cases::read_csv_table(path); },
               path + "':3: 2 fields, but the header has 3");

  write_text(path, "time,phase,x\n0,settle,1\n1,settle,2\n2,cyclic,1.5e\n");
  expect_error([&] { cases::read_csv_table(path); },
               path + "':4: column 'x': '1.5e' is not a number");

  write_text(path, "time,phase,x\n0,settle,\n");
  expect_error([&] { cases::read_csv_table(path); }, "'' is not a number");

  write_text(path,
             "time,phase,axial_strain,deviator_stress,lateral_strain\n"
             "0,settle,0,0,0\n");
  expect_error([&] { cases::cyclic_series(cases::read_csv_table(path)); },
               "no row in phase 'cyclic'");

  write_text(path, "time,phase,axial_strain\n0,cyclic,0\n");
  expect_error([&] { cases::cyclic_series(cases::read_csv_table(path)); },
               "no numeric column 'deviator_stress'");
}



// Volumetric and lateral strain per loop (doc/design.md §2.6 item 6):
// ε_v = a sin ωτ + b τ and ε3 = c sin ωτ + d τ (τ = t − t0) give the
// amplitudes a, c and the drifts b T, d T per cycle; the grains' deviator
// 0.7 σ gives 0.7 σ_a. With 64 samples per cycle the samples hit the peaks
// of sin and both cycle ends, so only round-off remains (the values are
// O(1e-3) and pass through a few operations: 1e-12 relative). With 30
// samples the sampled peak of sin lies within π/30 of the true one:
// a cos(π/30) ≤ amplitude ≤ a.
TEST(Loops, VolumetricAndLateralStrain)
{
  const double T = 0.2, omega = 2 * pi / T, t0 = 0.5;
  const double a = 1e-3, b = 2e-3, c = 4e-4, d = -1e-3;
  for (const unsigned int samples : {64u, 30u})
    {
      cases::CyclicSeries series =
        viscoelastic_series(1e7, 0, omega, 1e-3, t0, samples, 3, 0);
      series.lateral_strain.clear();
      for (std::size_t i = 0; i < series.time.size(); ++i)
        {
          const double tau = series.time[i] - t0;
          series.volumetric_strain.push_back(a * std::sin(omega * tau) +
                                             b * tau);
          series.lateral_strain.push_back(c * std::sin(omega * tau) + d * tau);
          series.grain_deviator_stress.push_back(0.7 *
                                                 series.deviator_stress[i]);
        }
      cases::LoopParameters parameters;
      parameters.period     = T;
      parameters.start_time = t0;
      const auto loops      = cases::compute_loops(series, parameters);
      ASSERT_EQ(loops.size(), 3u);
      const double low =
        (samples == 64 ? 1.0 : std::cos(pi / samples)) * (1 - 1e-12);
      for (const auto &loop : loops)
        {
          EXPECT_LT(relative_error(loop.volumetric_strain_drift, b * T), 1e-12);
          EXPECT_LT(relative_error(loop.lateral_strain_drift, d * T), 1e-12);
          EXPECT_GE(loop.volumetric_strain_amplitude, low * a);
          EXPECT_LE(loop.volumetric_strain_amplitude, (1 + 1e-12) * a);
          EXPECT_GE(loop.lateral_strain_amplitude, low * c);
          EXPECT_LE(loop.lateral_strain_amplitude, (1 + 1e-12) * c);
          EXPECT_LT(relative_error(loop.grain_stress_amplitude,
                                   0.7 * loop.stress_amplitude),
                    1e-14);
        }
      // Without the optional columns: ε_v = 1 − (1 − ε1)(1 − ε3) and the
      // loops' own deviator.
      series.volumetric_strain.clear();
      series.grain_deviator_stress.clear();
      const auto plain = cases::compute_loops(series, parameters);
      EXPECT_EQ(plain[0].grain_stress_amplitude, plain[0].stress_amplitude);
      EXPECT_GT(plain[0].volumetric_strain_amplitude, 0);
      series.volumetric_strain = {0.0};
      expect_error([&] { cases::compute_loops(series, parameters); },
                   "volumetric_strain has 1 values");
    }
}



// The representative loops of run.json (`loops_used`) and the drift of the
// stress amplitude over them: σ_a = 100 + 5 k Pa has slope 5 Pa per cycle
// (exact in binary: 1e-12 for the sums); the backbone means the new
// quantities over the same loops.
TEST(Backbone, LoopsUsedAndStressDrift)
{
  std::vector<cases::LoopResult> loops;
  for (unsigned int k = 1; k <= 5; ++k)
    {
      cases::LoopResult loop;
      loop.cycle                       = k;
      loop.strain_amplitude            = 1e-4;
      loop.stress_amplitude            = 100 + 5.0 * k;
      loop.shear_strain_amplitude      = 1e-4;
      loop.shear_stress_amplitude      = loop.stress_amplitude / 2;
      loop.volumetric_strain_amplitude = 1e-5 * k;
      loop.volumetric_strain_drift     = -2e-6 * k;
      loop.lateral_strain_amplitude    = 3e-5;
      loop.lateral_strain_drift        = 1e-6;
      loop.grain_stress_amplitude      = 90 + 5.0 * k;
      loops.push_back(loop);
    }
  using cases::RepresentativeLoop;
  EXPECT_EQ(cases::representative_cycles(loops),
            (std::vector<unsigned int>{3, 4, 5}));
  EXPECT_EQ(cases::representative_cycles(loops, RepresentativeLoop::last_cycle),
            (std::vector<unsigned int>{5}));
  EXPECT_NEAR(cases::stress_amplitude_drift_per_cycle(loops), 5.0, 1e-12);
  EXPECT_EQ(cases::stress_amplitude_drift_per_cycle(
              loops, RepresentativeLoop::last_cycle),
            0.0);
  const std::vector<cases::LoopResult> four(loops.begin(), loops.begin() + 4);
  EXPECT_EQ(cases::representative_cycles(four),
            (std::vector<unsigned int>{3, 4}));
  EXPECT_NEAR(cases::stress_amplitude_drift_per_cycle(four), 5.0, 1e-12);

  const cases::BackbonePoint p = cases::backbone_point(1e-5, loops);
  EXPECT_NEAR(p.volumetric_strain_amplitude, 4e-5, 1e-18);
  EXPECT_NEAR(p.volumetric_strain_drift, -8e-6, 1e-18);
  EXPECT_NEAR(p.lateral_strain_amplitude, 3e-5, 1e-18);
  EXPECT_NEAR(p.lateral_strain_drift, 1e-6, 1e-18);
  EXPECT_NEAR(p.grain_stress_amplitude, 110, 1e-12);
}



// The series of a history with volumetric_strain and the grains' stress:
// both read, whatever stress the loops use.
TEST(CsvReader, VolumetricAndGrainColumns)
{
  const auto directory = scratch_directory();
  const auto path      = (directory / "history.csv").string();
  write_text(path,
             "time,phase,axial_strain,deviator_stress,lateral_strain,"
             "volumetric_strain,bottom_grain_stress,confining_stress,"
             "weight_corrected_bottom_stress\n"
             "0,consolidate,0,0,0,0,1e5,1e5,99000\n"
             "0.5,cyclic,1e-3,2.5e3,-1e-4,9e-4,101500,1e5,100500\n"
             "1.0,cyclic,2e-3,5e3,-2e-4,1.8e-3,104000,100500,103000\n");
  const auto table  = cases::read_csv_table(path);
  const auto series = cases::cyclic_series(table);
  EXPECT_EQ(series.volumetric_strain, (std::vector<double>{9e-4, 1.8e-3}));
  EXPECT_EQ(series.grain_deviator_stress, (std::vector<double>{1.5e3, 3.5e3}));
  EXPECT_EQ(series.deviator_stress, (std::vector<double>{2.5e3, 5e3}));
  // axial stress = weight_corrected: the paper's stress less the confining
  // stress; the grains' deviator stays the grains'.
  const auto paper = cases::cyclic_series(table, "weight_corrected");
  EXPECT_EQ(paper.deviator_stress, (std::vector<double>{500, 2500}));
  EXPECT_EQ(paper.grain_deviator_stress, series.grain_deviator_stress);
  EXPECT_EQ(cases::axial_stress_column("load_cell"), "axial_stress");
  EXPECT_EQ(cases::axial_stress_column("grains"), "bottom_grain_stress");
  EXPECT_EQ(cases::axial_stress_column("weight_corrected"),
            "weight_corrected_bottom_stress");
}
