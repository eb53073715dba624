// Tangential spring, dashpot and Coulomb cap (doc/design.md §2.4) against
// rigid-body mechanics.

#include <dem/system.h>

#include <gtest/gtest.h>

#include "dem_test_helpers.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <utility>
#include <vector>

namespace
{
  constexpr double r = 0.005;
  constexpr double g = 9.81;

  /// A disk resting on a long frictional floor with gravity tilted by
  /// `slope` (equivalent to an inclined plane).
  dem::System
  disk_on_floor(const double    mu,
                const double    slope,
                const dem::Vec2 velocity,
                const double    omega)
  {
    dem::ParticleStore s;
    // Start at the static overlap under the normal load so that the normal
    // contact is quiet from the first step.
    s.add_disk({0, r - 2.2e-9}, r, 2800, 0, velocity, omega);
    dem::SystemParameters p = dem_test::parameters("linear");
    p.gravity               = {g * std::sin(slope), -g * std::cos(slope)};
    dem::Material m         = dem_test::glass(0.5, mu);
    m.young_modulus         = 1e8;
    return dem::System(
      s,
      {m},
      {dem::make_straight_wall("floor", {-10, 0}, {10, 0}, 0, true)},
      p);
  }
} // namespace

// A disk launched sliding without spin ends rolling at v = v0/(1 + I/(m r²))
// = 2 v0/3 with ω r = v (Coulomb friction does the transition; 1%: the
// dashpot and the spring's elastic creep change it by ~1e-3).
TEST(Tangential, SlidingDiskEndsRolling)
{
  const double v0     = 0.5;
  dem::System  system = disk_on_floor(0.3, 0, {v0, 0}, 0);
  // Sliding lasts v0/(3 μ g) ≈ 57 ms; run 3× that.
  while (system.time() < 0.17)
    system.step();
  const auto &s = system.particles();
  EXPECT_NEAR(s.vx[0] / (2 * v0 / 3), 1.0, 1e-2);
  EXPECT_NEAR(-s.omega[0] * r / s.vx[0], 1.0, 1e-2);
}

// On a slope with tan α < 3 μ a disk rolls without slipping, accelerating at
// g sin α / (1 + I/(m r²)) = (2/3) g sin α: static friction, the spring
// below the cap. With tan α > 3 μ it slides, and its centre accelerates at
// g (sin α − μ cos α): kinetic friction at the cap. 1%: as above.
TEST(Tangential, InclinedPlaneStaticAndKineticFriction)
{
  // Rolling without slip: a = (2/3) g sin α.
  {
    const double slope  = 0.2; // tan α = 0.203 < 3 μ = 0.9
    dem::System  system = disk_on_floor(0.3, slope, {0, 0}, 0);
    while (system.time() < 0.05)
      system.step();
    const double v1 = system.particles().vx[0], t1 = system.time();
    while (system.time() < 0.15)
      system.step();
    const double a = (system.particles().vx[0] - v1) / (system.time() - t1);
    EXPECT_NEAR(a / (2.0 / 3.0 * g * std::sin(slope)), 1.0, 1e-2);
  }
  // Sliding: a = g (sin α − μ cos α) for the centre.
  {
    const double slope  = 0.9; // tan α = 1.26 > 3 μ = 0.3
    dem::System  system = disk_on_floor(0.1, slope, {0, 0}, 0);
    while (system.time() < 0.02)
      system.step();
    const double v1 = system.particles().vx[0], t1 = system.time();
    while (system.time() < 0.06)
      system.step();
    const double a = (system.particles().vx[0] - v1) / (system.time() - t1);
    EXPECT_NEAR(a / (g * (std::sin(slope) - 0.1 * std::cos(slope))), 1.0, 1e-2);
  }
}

// A disk rolling without slip down a slope (tan α = 0.203 < 3 μ: the
// spring holds F_t = m g sin α / 3 below the cap) over a floor of two
// collinear segments, across their vertex at x = 5 mm: the contact passes
// from segment 0 to segment 1 with its spring, and F_t is that of the
// one-segment floor at every step (without the carried spring it drops to
// 0 at the vertex and rings). Measured bitwise equal: on y = 0 both
// segments give the disk the same normal and distance exactly. 1e-12 of
// F_t leaves room for a floor whose segments round differently (the
// contact's geometry is computed against another segment after the
// vertex), and is far below the 100 % jump of a reset spring.
TEST(Tangential, SpringCarriesAcrossACollinearVertex)
{
  const double slope = 0.2, mu = 0.3;
  const auto   run = [&](const std::vector<dem::Vec2> &floor) {
    dem::ParticleStore s;
    s.add_disk({0, r - 2.2e-9}, r, 2800, 0);
    dem::SystemParameters p = dem_test::parameters("linear");
    p.gravity               = {g * std::sin(slope), -g * std::cos(slope)};
    dem::Material m         = dem_test::glass(0.5, mu);
    m.young_modulus         = 1e8;
    dem::Wall wall =
      dem::make_straight_wall("floor", {-10, 0}, {10, 0}, 0, true);
    wall.points = floor;
    wall.velocities.assign(floor.size(), dem::Vec2{});
    wall.segment_forces.assign(floor.size() - 1, dem::Vec2{});
    dem::System               system(s, {m}, {wall}, p);
    std::vector<double>       f_t;
    std::vector<unsigned int> segment;
    while (system.time() < 0.12)
      {
        system.step();
        f_t.push_back(system.walls()[0].force.x);
        segment.push_back(system.walls()[0].segment_forces.size() > 1 &&
                          system.walls()[0].segment_forces[1].y != 0.);
      }
    return std::make_pair(f_t, segment);
  };
  const auto one = run({{-10, 0}, {10, 0}});
  const auto two = run({{-10, 0}, {0.005, 0}, {10, 0}});
  ASSERT_EQ(one.first.size(), two.first.size());
  // The disk does cross the vertex.
  ASSERT_EQ(two.second.front(), 0u);
  ASSERT_EQ(two.second.back(), 1u);
  const double expected = -2800 * M_PI * r * r * g * std::sin(slope) / 3;
  double       largest  = 0;
  for (std::size_t k = 0; k < one.first.size(); ++k)
    largest = std::max(largest, std::abs(two.first[k] - one.first[k]));
  EXPECT_LE(largest, 1e-12 * std::abs(expected));
  std::cout << one.first.size() << " steps, vertex crossed at step "
            << std::find(two.second.begin(), two.second.end(), 1u) -
                 two.second.begin()
            << ", largest |F_t(two) - F_t(one)| / F_t = "
            << largest / std::abs(expected) << std::endl;
  EXPECT_NEAR(std::abs(two.first.back() / expected), 1., 1e-2);
}

// A side wall with `tangential = false` transmits no tangential force even
// with friction in both materials (the paper's membrane sides).
TEST(Tangential, NormalOnlyWall)
{
  dem::ParticleStore s;
  s.add_disk({r - 1e-6, 0}, r, 2800, 0, {0, 1.0});
  dem::SystemParameters p = dem_test::parameters("paper");
  dem::System           system(
    s,
    {dem_test::glass(0.5, 0.9)},
    {dem::make_straight_wall("side", {0, -1}, {0, 1}, 0, false)},
    p);
  for (int k = 0; k < 10; ++k)
    {
      system.step();
      if (system.walls()[0].n_contacts == 0)
        break; // bounced off
      EXPECT_EQ(system.walls()[0].force.y, 0.0);
      // Only round-off torque: the normal force passes through the centre.
      EXPECT_NEAR(system.particles().omega[0], 0.0, 1e-12);
    }
}
