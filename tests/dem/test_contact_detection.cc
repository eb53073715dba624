// The O(N) Verlet/cell-list contact set against an O(N²) search (issue:
// random packings of 10^4 disks with a 10:1 size ratio), before and after
// motion, with and without spatial sorting.

#include <dem/system.h>

#include <gtest/gtest.h>

#include "dem_test_helpers.h"

#include <algorithm>
#include <random>
#include <set>
#include <utility>

namespace
{
  using PairSet = std::set<std::pair<std::uint32_t, std::uint32_t>>;

  /// Touching pairs by brute force over all N(N−1)/2 pairs, by id.
  PairSet
  brute_force_contacts(const dem::ParticleStore &s)
  {
    PairSet pairs;
    for (std::size_t i = 0; i < s.size(); ++i)
      for (std::size_t j = i + 1; j < s.size(); ++j)
        {
          const double dx  = s.x[j] - s.x[i];
          const double dy  = s.y[j] - s.y[i];
          const double sum = s.radius[i] + s.radius[j];
          if (dx * dx + dy * dy < sum * sum)
            pairs.emplace(std::min(s.id[i], s.id[j]),
                          std::max(s.id[i], s.id[j]));
        }
    return pairs;
  }

  PairSet
  system_contacts(const dem::System &system)
  {
    PairSet pairs;
    for (const auto &p : system.touching_pairs())
      pairs.emplace(std::min(p.id_a, p.id_b), std::max(p.id_a, p.id_b));
    return pairs;
  }

  /// n disks with radii uniform in [0.1, 1] mm at random positions in a
  /// square sized for an area fraction of about 0.8 (many overlaps).
  dem::ParticleStore
  random_packing(const std::size_t n, const unsigned seed)
  {
    std::mt19937                           rng(seed);
    std::uniform_real_distribution<double> radius(1e-4, 1e-3);
    std::vector<double>                    radii(n);
    double                                 area = 0;
    for (double &r : radii)
      {
        r = radius(rng);
        area += M_PI * r * r;
      }
    const double                           side = std::sqrt(area / 0.8);
    std::uniform_real_distribution<double> position(0, side);
    std::uniform_real_distribution<double> speed(-1, 1);
    dem::ParticleStore                     s;
    for (const double r : radii)
      s.add_disk(
        {position(rng), position(rng)}, r, 2650, 0, {speed(rng), speed(rng)});
    return s;
  }

  dem::SystemParameters
  detection_parameters(const unsigned sort_interval)
  {
    dem::SystemParameters p = dem_test::parameters("linear", 1e-7);
    // Forces negligible: pure kinematics.
    p.contact.law_parameters["linear normal stiffness"] = 1.0;
    p.stability.max_overlap_fraction = 1e9; // random packings overlap deeply
    p.initial_overlap_tolerance      = 1e9;
    p.stability.max_step_fraction    = 1e9;
    p.time_step_safety               = 1.0;
    p.sort_interval                  = sort_interval;
    return p;
  }
} // namespace

TEST(ContactDetection, MatchesBruteForceOnPolydispersePacking)
{
  for (const unsigned sort_interval : {0u, 1u})
    {
      dem::System   system(random_packing(10000, 7),
                         {dem_test::glass()},
                         {},
                         detection_parameters(sort_interval));
      const PairSet expected = brute_force_contacts(system.particles());
      ASSERT_GT(expected.size(), 5000u); // a dense packing, not a gas
      EXPECT_EQ(system_contacts(system), expected);
      EXPECT_EQ(system.n_contacts(), expected.size());
    }
}

// After the particles have moved (several rebuilds driven by the skin
// criterion, and steps in between that reuse the list), the contact set is
// still exact.
TEST(ContactDetection, StaysExactWhileParticlesMove)
{
  for (const unsigned sort_interval : {0u, 3u})
    {
      dem::System system(random_packing(10000, 11),
                         {dem_test::glass()},
                         {},
                         detection_parameters(sort_interval));
      // Each step moves a particle up to 1.4e-7 m against a skin of 30 µm:
      // the list is reused for ~100 steps between rebuilds.
      std::uint64_t checked = 0;
      for (int round = 0; round < 6; ++round)
        {
          system.advance(round == 0 ? 1 : 170);
          EXPECT_EQ(system_contacts(system),
                    brute_force_contacts(system.particles()))
            << "round " << round;
          ++checked;
        }
      EXPECT_GT(system.n_rebuilds(), 2u);
      EXPECT_EQ(checked, 6u);
    }
}
