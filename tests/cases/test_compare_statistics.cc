// comparison.csv as a statistical result (doc/design.md §2.11): the paired
// differences of synthetic ensembles, a known difference resolved, identical
// boundaries not, one specimen without an interval.
#include <cases/compare.h>
#include <cases/ensemble_statistics.h>

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace
{
  using namespace cases;

  /// K specimens, amplitudes 1e-5 and 1e-4, hyperbolic with noise; the
  /// stresses scaled by `factor` and a second noise of relative size
  /// `jitter` (seeded).
  std::vector<std::vector<BackbonePoint>>
  ensemble(const unsigned int  k,
           const double        factor,
           const double        jitter,
           const std::uint64_t seed)
  {
    SplitMix64 noise(seed), spread(99);
    auto       uniform = [](SplitMix64 &g) {
      return (g.next() >> 11) * (1.0 / 9007199254740992.0) - 0.5;
    };
    std::vector<std::vector<BackbonePoint>> specimens(k);
    for (std::vector<BackbonePoint> &s : specimens)
      for (const double s0 : {1e-5, 1e-4})
        {
          BackbonePoint p;
          p.amplitude        = s0;
          p.strain_amplitude = s0 / 0.028;
          p.stress_amplitude = 1e8 * p.strain_amplitude *
                               (1 + 0.1 * uniform(spread)) * factor *
                               (1 + jitter * uniform(noise));
          p.secant_modulus = p.stress_amplitude / p.strain_amplitude;
          p.damping_ratio  = 0.05 * (1 + 0.1 * uniform(spread));
          p.n_loops        = 1;
          // The later quantities: strains as the strain amplitude (the
          // same in both variants), the grains' stress as the stress.
          p.volumetric_strain_amplitude = 0.3 * p.strain_amplitude;
          p.volumetric_strain_drift     = -1e-2 * p.strain_amplitude;
          p.lateral_strain_amplitude    = 0.2 * p.strain_amplitude;
          p.lateral_strain_drift        = 1e-3 * p.strain_amplitude;
          p.grain_stress_amplitude      = 0.9 * p.stress_amplitude;
          s.push_back(p);
        }
    return specimens;
  }

  std::vector<std::string>
  lines(const std::string &path)
  {
    std::ifstream            in(path);
    std::vector<std::string> result;
    for (std::string line; std::getline(in, line);)
      result.push_back(line);
    return result;
  }
} // namespace


TEST(CompareStatistics, InjectedDifferenceResolvedIdenticalNot)
{
  const auto                       rigid   = ensemble(5, 1.0, 0.0, 1);
  const auto                       elastic = ensemble(5, 1.1, 0.02, 2);
  const std::vector<ComparisonRow> rows    = compare_ensembles(rigid, elastic);
  // Two amplitudes, too few points for a fit: 4 quantities per amplitude,
  // then the 5 later ones per amplitude.
  ASSERT_EQ(rows.size(), 18u);
  EXPECT_EQ(rows[7].quantity, "damping_ratio");
  EXPECT_EQ(rows[8].quantity, "volumetric_strain_amplitude");
  EXPECT_EQ(rows[17].quantity, "grain_stress_amplitude");
  for (const ComparisonRow &row : rows)
    {
      EXPECT_EQ(row.paired.relative.n, 5u);
      if (row.quantity == "stress_amplitude" ||
          row.quantity == "secant_modulus" ||
          row.quantity == "grain_stress_amplitude")
        {
          EXPECT_TRUE(row.paired.resolved) << row.quantity;
          EXPECT_NEAR(row.paired.relative.mean, 0.1, 0.02);
          EXPECT_GT(row.paired.relative.ci_low, 0.05);
        }
      else // strains and damping: the same in both
        EXPECT_FALSE(row.paired.resolved) << row.quantity;
    }
  for (const ComparisonRow &row : compare_ensembles(rigid, rigid))
    {
      EXPECT_FALSE(row.paired.resolved) << row.quantity;
      EXPECT_EQ(row.paired.relative.mean, 0.0);
    }
  std::ostringstream verdict;
  print_comparison_verdict(verdict, rows);
  EXPECT_NE(verdict.str().find("not resolved"), std::string::npos);
  EXPECT_NE(verdict.str().find("  stress_amplitude"), std::string::npos);
  EXPECT_NE(verdict.str().find("specimens for +-3 %"), std::string::npos);
  // Another half-width: its header, and the stress amplitude's count is
  // specimens_for_half_width's at that width (fewer than at ±3 %).
  std::ostringstream wider;
  print_comparison_verdict(wider, rows, 0.05);
  EXPECT_NE(wider.str().find("specimens for +-5 %"), std::string::npos);
  for (const ComparisonRow &row : rows)
    if (row.quantity == "stress_amplitude")
      {
        const unsigned int at_5 =
          cases::specimens_for_half_width(row.paired.relative, 0.05);
        const unsigned int at_3 =
          cases::specimens_for_half_width(row.paired.relative, 0.03);
        EXPECT_GE(at_5, 2u);
        EXPECT_LT(at_5, at_3);
        std::istringstream lines(wider.str());
        bool               found = false;
        for (std::string line; std::getline(lines, line);)
          if (line.rfind("  stress_amplitude ", 0) == 0)
            {
              EXPECT_EQ(line.substr(line.find_last_of(' ') + 1),
                        std::to_string(at_5))
                << line;
              found = true;
              break;
            }
        EXPECT_TRUE(found) << wider.str();
        break;
      }
}


TEST(CompareStatistics, OneSpecimenWritesNoInterval)
{
  const auto rigid   = ensemble(1, 1.0, 0.0, 1);
  const auto elastic = ensemble(1, 1.1, 0.0, 1);
  const auto path =
    std::filesystem::temp_directory_path() /
    ("compare_statistics_" + std::to_string(::getpid()) + ".csv");
  write_comparison_csv(path.string(), compare_backbones(rigid[0], elastic[0]));
  const std::vector<std::string> table = lines(path.string());
  std::filesystem::remove(path);
  ASSERT_EQ(table.size(), 19u);
  EXPECT_EQ(table[0],
            "quantity,amplitude,rigid,elastic,difference,relative_difference,"
            "n_specimens,relative_difference_ci_low,"
            "relative_difference_ci_high,resolved");
  // stress_amplitude of the first amplitude: 10 % more, one specimen.
  const std::string &row = table[2];
  EXPECT_EQ(row.rfind("stress_amplitude,", 0), 0u) << row;
  EXPECT_NE(row.find(",1,,,false"), std::string::npos) << row;
}
