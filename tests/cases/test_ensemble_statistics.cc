// Statistics over specimens (doc/design.md §2.10, §2.11) against values
// computed independently by tests/cases/data/ensemble_statistics_reference.py
// (mpmath's incomplete beta function, python's statistics module).
#include <cases/ensemble_statistics.h>
#include <dem/exceptions.h>

#include <gtest/gtest.h>

#include <io/fields.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

namespace
{
  using namespace cases;

  void
  expect_relative(const double value, const double expected, const double tol)
  {
    EXPECT_LE(std::abs(value - expected), tol * std::abs(expected))
      << value << " against " << expected;
  }

  void
  expect_summary(const std::vector<double> &x,
                 const double               mean,
                 const double               sd,
                 const double               se,
                 const double               low,
                 const double               high)
  {
    const Summary s = summarize(x);
    EXPECT_EQ(s.n, x.size());
    expect_relative(s.mean, mean, 1e-14);
    expect_relative(s.sd, sd, 1e-13);
    expect_relative(s.se, se, 1e-13);
    expect_relative(s.ci_low, low, 1e-12);
    expect_relative(s.ci_high, high, 1e-12);
  }

  std::uint64_t
  checksum(const std::vector<double> &values)
  {
    // FNV-1a over the bit patterns.
    std::uint64_t h = 0xcbf29ce484222325ULL;
    for (const double v : values)
      {
        std::uint64_t bits;
        std::memcpy(&bits, &v, sizeof bits);
        for (int b = 0; b < 8; ++b)
          {
            h ^= (bits >> (8 * b)) & 0xff;
            h *= 0x100000001b3ULL;
          }
      }
    return h;
  }
} // namespace


TEST(EnsembleStatistics, StudentQuantilesMatchTheIncompleteBeta)
{
  EXPECT_NEAR(student_t_quantile(0.975, 1), 12.706204736174704646, 1e-10);
  EXPECT_NEAR(student_t_quantile(0.975, 2), 4.3026527297494638523, 1e-10);
  EXPECT_NEAR(student_t_quantile(0.975, 4), 2.7764451051977943578, 1e-10);
  EXPECT_NEAR(student_t_quantile(0.975, 29), 2.0452296421327042982, 1e-10);
  EXPECT_NEAR(student_t_quantile(0.9, 7), 1.4149239276505084776, 1e-10);
  EXPECT_NEAR(student_t_quantile(0.025, 4), -2.7764451051977943578, 1e-10);
  EXPECT_EQ(student_t_quantile(0.5, 3), 0.0);
  EXPECT_NEAR(student_t_cdf(1.5, 3), 0.88470806737758847386, 1e-15);
  EXPECT_NEAR(student_t_cdf(0.7, 10), 0.7500562149135578322, 1e-15);
  EXPECT_THROW(student_t_quantile(1.0, 3), dem::Error);
  EXPECT_THROW(student_t_quantile(0.9, 0), dem::Error);
}


TEST(EnsembleStatistics, MeanSpreadAndIntervalForTwoThreeFiveAndThirty)
{
  expect_summary({1.0, 2.0},
                 1.5,
                 0.70710678118654757,
                 0.50000000000000003,
                 -4.8531023680873528,
                 7.8531023680873528);
  expect_summary({2.5, 3.5, 4.0},
                 3.3333333333333335,
                 0.76376261582597338,
                 0.44095855184409846,
                 1.4360418165349528,
                 5.2306248501317142);
  expect_summary({10.0, 12.0, 9.5, 11.0, 13.5},
                 11.199999999999999,
                 1.6046806535881213,
                 0.7176350047203662,
                 9.2075258038255425,
                 13.192474196174456);
  std::vector<double> thirty;
  for (int k = 0; k < 30; ++k)
    thirty.push_back(0.1 * k + 0.01 * (k % 7));
  expect_summary(thirty,
                 1.4783333333333333,
                 0.88224667491711117,
                 0.16107546837867634,
                 1.1488970107848553,
                 1.8077696558818112);

  // One value: a mean, no spread.
  const Summary one = summarize({4.0});
  EXPECT_EQ(one.n, 1u);
  EXPECT_EQ(one.mean, 4.0);
  EXPECT_TRUE(std::isnan(one.sd) && std::isnan(one.ci_low) &&
              std::isnan(one.ci_high));
  EXPECT_FALSE(excludes_zero(one));
}


TEST(EnsembleStatistics, PairedRelativeDifferences)
{
  const std::vector<double> rigid   = {100.0, 120.0, 90.0, 110.0};
  const std::vector<double> elastic = {105.0, 130.0, 93.0, 118.0};
  const PairedDifference    d       = paired_difference(rigid, elastic);
  EXPECT_EQ(d.relative.n, 4u);
  expect_relative(d.relative.mean, 0.059848484848484845, 1e-14);
  expect_relative(d.relative.sd, 0.022490347553749814, 1e-13);
  expect_relative(d.relative.ci_low, 0.024061323109996039, 1e-12);
  expect_relative(d.relative.ci_high, 0.095635646586973651, 1e-12);
  EXPECT_TRUE(d.resolved);
  EXPECT_THROW(paired_difference({1.0}, {1.0, 2.0}), dem::Error);
  // A single pair gives the difference and no interval: not resolved.
  const PairedDifference single = paired_difference({2.0}, {3.0});
  EXPECT_EQ(single.relative.mean, 0.5);
  EXPECT_FALSE(single.resolved);
}


// A known difference injected into otherwise noisy tables is resolved;
// identical tables are not.
TEST(EnsembleStatistics, InjectedDifferenceResolvedIdenticalNot)
{
  SplitMix64          noise(7);
  std::vector<double> rigid, elastic;
  for (int k = 0; k < 5; ++k)
    {
      const double u = (noise.next() >> 11) * (1.0 / 9007199254740992.0);
      const double v = (noise.next() >> 11) * (1.0 / 9007199254740992.0);
      rigid.push_back(1e7 * (1 + 0.2 * u));
      elastic.push_back(rigid.back() * (1.1 + 0.02 * (v - 0.5)));
    }
  const PairedDifference injected = paired_difference(rigid, elastic);
  EXPECT_TRUE(injected.resolved);
  EXPECT_GT(injected.relative.ci_low, 0.08);
  EXPECT_LT(injected.relative.ci_high, 0.12);

  const PairedDifference same = paired_difference(rigid, rigid);
  EXPECT_FALSE(same.resolved);
  EXPECT_EQ(same.relative.mean, 0.0);
  EXPECT_EQ(same.relative.ci_low, 0.0);

  // The small spread of the ratios: a 3 % half-width needs few specimens;
  // a spread of 0.1 needs 46 (the reference script).
  const unsigned int few = specimens_for_half_width(injected.relative, 0.03);
  EXPECT_GE(few, 2u);
  EXPECT_LE(student_t_quantile(0.975, few - 1) * injected.relative.sd /
              std::sqrt(double(few)),
            0.03);
  Summary wide;
  wide.n                 = 5;
  wide.sd                = 0.1;
  const unsigned int n   = specimens_for_half_width(wide, 0.03);
  const double       t_n = student_t_quantile(0.975, n - 1);
  EXPECT_LE(t_n * 0.1 / std::sqrt(double(n)), 0.03);
  EXPECT_GT(student_t_quantile(0.975, n - 2) * 0.1 / std::sqrt(double(n - 1)),
            0.03);
  EXPECT_EQ(n, 46u);
}


TEST(EnsembleStatistics, SplitMixAndBootstrapReproducibleToTheBit)
{
  SplitMix64 g(42);
  EXPECT_EQ(g.next(), 0xbdd732262feb6e95ULL);
  EXPECT_EQ(g.next(), 0x28efe333b266f103ULL);
  EXPECT_EQ(g.next(), 0x47526757130f9f52ULL);

  const std::vector<double> x = {3.1, 2.7, 4.4, 3.9, 2.2, 3.5, 4.1};
  auto mean_and_max           = [&](const std::vector<std::size_t> &chosen)
    -> std::optional<std::vector<double>> {
    double sum = 0, max = x[chosen[0]];
    for (const std::size_t c : chosen)
      {
        sum += x[c];
        max = std::max(max, x[c]);
      }
    return std::vector<double>{sum / chosen.size(), max};
  };
  const auto first =
    bootstrap_percentile_intervals(x.size(), 2, 999, 2024, mean_and_max);
  const auto second =
    bootstrap_percentile_intervals(x.size(), 2, 999, 2024, mean_and_max);
  std::vector<double> a, b;
  for (std::size_t j = 0; j < 2; ++j)
    {
      a.insert(a.end(), {first[j].low, first[j].high});
      b.insert(b.end(), {second[j].low, second[j].high});
      EXPECT_EQ(first[j].n_estimates, 999u);
    }
  EXPECT_EQ(checksum(a), checksum(b));
  // The interval of the mean lies around the mean, inside the data.
  EXPECT_LT(first[0].low, 3.4143);
  EXPECT_GT(first[0].high, 3.4143);
  EXPECT_GT(first[0].low, 2.2);
  EXPECT_LT(first[0].high, 4.4);
  // The fixed seed's bits.
  EXPECT_EQ(checksum(a), 0x042c63c221755e81ULL) << std::hex << checksum(a);

  // Resamples the statistic refuses are left out.
  const auto none = bootstrap_percentile_intervals(
    x.size(), 1, 10, 1, [](const std::vector<std::size_t> &) {
      return std::optional<std::vector<double>>();
    });
  EXPECT_EQ(none[0].n_estimates, 0u);
  EXPECT_TRUE(std::isnan(none[0].low));
}


TEST(EnsembleStatistics, EnsembleBackboneMeansAndColumns)
{
  std::vector<std::vector<BackbonePoint>> specimens(
    3, std::vector<BackbonePoint>(2));
  for (std::size_t s = 0; s < 3; ++s)
    for (std::size_t k = 0; k < 2; ++k)
      {
        BackbonePoint &p   = specimens[s][k];
        p.amplitude        = 1e-5 * (k + 1);
        p.strain_amplitude = 1e-4 * (k + 1) * (1 + 0.1 * s);
        p.stress_amplitude = 1e3 * (k + 1);
        p.damping_ratio    = 0.05 + 0.01 * s;
        p.n_loops          = 2;
      }
  const EnsembleBackbone e = ensemble_backbone(specimens);
  ASSERT_EQ(e.mean.size(), 2u);
  EXPECT_DOUBLE_EQ(e.mean[1].strain_amplitude, 2e-4 * 1.1);
  EXPECT_DOUBLE_EQ(e.mean[0].damping_ratio, 0.06);
  EXPECT_EQ(e.mean[0].n_loops, 2u);
  EXPECT_EQ(e.summary[0].n_specimens, 3u);
  EXPECT_DOUBLE_EQ(e.summary[0].values[5][1], 0.01); // damping sd
  const std::vector<std::string> names =
    io::field_names<EnsembleBackbonePoint>();
  EXPECT_EQ(names.front(), "amplitude");
  EXPECT_EQ(names[1], "strain_amplitude_mean");
  EXPECT_EQ(names[5], "strain_amplitude_ci_high");
  // n_specimens after the first eight quantities; the later ones (the
  // volumetric, lateral and grain-stress quantities) after it.
  EXPECT_EQ(names[1 + 5 * EnsembleBackbonePoint::n_first_quantities],
            "n_specimens");
  EXPECT_EQ(names[2 + 5 * EnsembleBackbonePoint::n_first_quantities],
            "volumetric_strain_amplitude_mean");
  EXPECT_EQ(names.back(), "grain_stress_amplitude_ci_high");
  EXPECT_EQ(names.size(), 2 + 5 * EnsembleBackbonePoint::n_quantities);
  // The later quantities are summarized like the first ones.
  for (std::size_t s = 0; s < 3; ++s)
    for (std::size_t k = 0; k < 2; ++k)
      specimens[s][k].volumetric_strain_drift = -1e-5 * (s + 1);
  const EnsembleBackbone later = ensemble_backbone(specimens);
  EXPECT_DOUBLE_EQ(later.mean[0].volumetric_strain_drift, -2e-5);
  EXPECT_DOUBLE_EQ(later.summary[0].values[9][0], -2e-5);
  EXPECT_DOUBLE_EQ(later.summary[0].values[9][1], 1e-5); // sd
}


// Bootstrap intervals of the Hardin–Drnevich parameters over specimens
// whose backbones are exact hyperbolas with E_max spread by ±5 %: the
// interval of E_max holds the fit of the mean backbone and lies within the
// specimens' E_max; the same seed gives the same bits.
TEST(EnsembleStatistics, BootstrapOfTheModelOverSpecimens)
{
  SplitMix64                              noise(3);
  std::vector<std::vector<BackbonePoint>> specimens(6);
  double                                  e_low = 1e300, e_high = 0;
  for (std::vector<BackbonePoint> &specimen : specimens)
    {
      const double u = (noise.next() >> 11) * (1.0 / 9007199254740992.0) - 0.5;
      const double e_max = 1e8 * (1 + 0.1 * u), sigma_ult = 1e5;
      e_low  = std::min(e_low, e_max);
      e_high = std::max(e_high, e_max);
      for (const double eps : {1e-4, 3e-4, 1e-3, 3e-3})
        {
          BackbonePoint p;
          p.amplitude              = eps * 0.028;
          p.strain_amplitude       = eps;
          p.stress_amplitude       = eps / (1 / e_max + eps / sigma_ult);
          p.shear_strain_amplitude = 1.5 * eps;
          p.shear_stress_amplitude =
            1.5 * eps / (3 / e_max + 1.5 * eps / (0.5 * sigma_ult));
          p.secant_modulus = p.stress_amplitude / eps;
          p.damping_ratio  = 0.3 * (1 - 1 / (1 + 1.5 * eps / 1e-3));
          p.shear_modulus = p.shear_stress_amplitude / p.shear_strain_amplitude;
          p.n_loops       = 1;
          specimen.push_back(p);
        }
    }
  const ModelIntervals a = bootstrap_model_intervals(specimens, 1000, 11);
  const ModelIntervals b = bootstrap_model_intervals(specimens, 1000, 11);
  ASSERT_EQ(a.parameters.size(), 5u);
  EXPECT_EQ(a.parameters[0].first, "initial_modulus");
  EXPECT_EQ(a.parameters[4].first, "max_damping_ratio");
  std::vector<double> bits_a, bits_b;
  for (std::size_t j = 0; j < 5; ++j)
    {
      bits_a.insert(bits_a.end(),
                    {a.parameters[j].second.low, a.parameters[j].second.high});
      bits_b.insert(bits_b.end(),
                    {b.parameters[j].second.low, b.parameters[j].second.high});
      EXPECT_EQ(a.parameters[j].second.n_estimates, 1000u);
      EXPECT_LE(a.parameters[j].second.low, a.parameters[j].second.high);
    }
  EXPECT_EQ(checksum(bits_a), checksum(bits_b));
  const HardinDrnevichModel mean =
    fit_hardin_drnevich(ensemble_backbone(specimens).mean);
  const BootstrapInterval &e = a.parameters[0].second;
  EXPECT_LE(e.low, mean.initial_modulus);
  EXPECT_GE(e.high, mean.initial_modulus);
  EXPECT_GE(e.low, 0.99 * e_low);
  EXPECT_LE(e.high, 1.01 * e_high);
  // σ_ult is the same in every specimen: a narrow interval around it.
  EXPECT_NEAR(a.parameters[1].second.low, 1e5, 2e3);
  EXPECT_NEAR(a.parameters[1].second.high, 1e5, 2e3);
}
