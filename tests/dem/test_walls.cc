// Boundary segments (doc/design.md §2.2, §2.7): polylines, the shared-vertex
// rule, prescribed motion and reported forces.

#include <dem/system.h>

#include <gtest/gtest.h>

#include "dem_test_helpers.h"

#include <cmath>
#include <optional>
#include <stdexcept>
#include <utility>

namespace
{
  constexpr double r = 0.01;

  /// One glass disk at `center`, pressed into the walls, no gravity.
  dem::System
  disk_on(const dem::Vec2 center, std::vector<dem::Wall> walls)
  {
    dem::ParticleStore particles;
    particles.add_disk(center, r, 2800, 0);
    dem::SystemParameters p = dem_test::parameters("paper");
    return dem::System(particles, {dem_test::glass(0.5, 0.4)}, walls, p);
  }

  dem::Wall
  polyline(const std::vector<dem::Vec2> &points)
  {
    dem::Wall wall;
    wall.name   = "polyline";
    wall.points = points;
    wall.set_velocity({0, 0});
    return wall;
  }
} // namespace

// A disk resting on the shared vertex of two collinear segments feels exactly
// the force it feels on one segment, and counts one contact. Off the vertex
// (and across it) the force equals the single-segment force too.
TEST(Walls, SharedVertexOfCollinearSegmentsCountsOnce)
{
  const double overlap = 1e-5;
  for (const double dx : {0.0, 1e-12, -1e-12, 1e-6, -1e-6, 0.3 * r, -0.3 * r})
    {
      const dem::Vec2 center{0.05 + dx, r - overlap};
      dem::System     one = disk_on(center, {polyline({{0, 0}, {0.1, 0}})});
      dem::System     two =
        disk_on(center, {polyline({{0, 0}, {0.05, 0}, {0.1, 0}})});
      const dem::Vec2 f1 = one.walls()[0].force;
      const dem::Vec2 f2 = two.walls()[0].force;
      ASSERT_LT(f1.y, 0) << "the disk must press the wall down";
      const double scale = std::abs(f1.y);
      EXPECT_NEAR(f2.y, f1.y, 1e-12 * scale) << dx;
      EXPECT_NEAR(f2.x, f1.x, 1e-12 * scale) << dx;
      EXPECT_EQ(two.walls()[0].n_contacts, 1u) << dx;
      EXPECT_NEAR(two.particles().fy[0], -f1.y, 1e-12 * scale);
    }
}

// A deformed FE face bends slightly towards a disk over one of its support
// points (a valley of 1e-10 m … 1e-5 m over 10 mm segments): the disk then
// projects into both segments' interiors, and the two share one contact. The
// total force equals the force on a straight wall to the order of the bend
// (the overlaps differ by less than the valley depth), never twice it.
TEST(Walls, SlightlyConcaveVertexPressesTheDiskOnce)
{
  const double overlap = 1e-5;
  for (const double depth : {1e-10, 1e-8, 1e-6})
    for (const double dx : {0.0, 1e-9, -1e-9, 0.1 * r, -0.1 * r})
      {
        const dem::Vec2 center{0.01 + dx, r - overlap};
        dem::System flat = disk_on(center, {polyline({{-0.01, 0}, {0.03, 0}})});
        dem::System bent =
          disk_on(center, {polyline({{-0.01, 0}, {0.01, -depth}, {0.03, 0}})});
        const double f_flat = flat.walls()[0].force.y;
        const double f_bent = bent.walls()[0].force.y;
        ASSERT_LT(f_flat, 0);
        // The force grows with the overlap, which the valley lowers by at
        // most its depth: |ΔF| ≤ K depth with K ≈ F/δ · 2 (Hertz line
        // contact is stiffer than linear by less than that).
        EXPECT_NEAR(f_bent / f_flat, 1.0, 2 * depth / overlap + 1e-12)
          << "depth " << depth << ", dx " << dx;
        EXPECT_NEAR(bent.particles().fy[0], -f_bent, 1e-12 * std::abs(f_bent));
      }
}

// At a convex bend the disk beyond both segments touches the vertex only,
// with the normal from the vertex; in a concave corner it touches both
// segments' interiors.
TEST(Walls, ConvexVertexAndConcaveCorner)
{
  // Convex: a roof ridge at (0.05, 0.02) with slopes of 45°.
  const dem::Vec2 ridge{0.05, 0.02};
  const dem::Vec2 center{0.05, 0.02 + r - 1e-5};
  dem::System roof = disk_on(center, {polyline({{0.03, 0}, ridge, {0.07, 0}})});
  EXPECT_EQ(roof.walls()[0].n_contacts, 1u);
  const dem::Vec2 f = roof.walls()[0].force;
  EXPECT_NEAR(f.x, 0, 1e-12 * std::abs(f.y));
  EXPECT_LT(f.y, 0); // the disk pushes the ridge down
  // Concave corner: floor and wall of a box, disk pressed into the corner.
  dem::System corner =
    disk_on({r - 1e-5, r - 1e-5}, {polyline({{0.1, 0}, {0, 0}, {0, 0.1}})});
  EXPECT_EQ(corner.walls()[0].n_contacts, 2u);
  EXPECT_NEAR(corner.walls()[0].force.x,
              corner.walls()[0].force.y,
              1e-12 * std::abs(corner.walls()[0].force.y));
}

// A closed polyline (last point = first point joined) acts on every side.
TEST(Walls, ClosedPolyline)
{
  dem::Wall box = polyline({{0, 0}, {0.1, 0}, {0.1, 0.1}, {0, 0.1}});
  box.closed    = true;
  dem::System s = disk_on({0.1 - r + 1e-5, 0.05}, {box}); // right side
  EXPECT_EQ(s.walls()[0].n_contacts, 1u);
  EXPECT_GT(s.walls()[0].force.x, 0);
  dem::System t = disk_on({0.05, 0.1 - r + 1e-5}, {box}); // top (closing) side
  EXPECT_EQ(t.walls()[0].n_contacts, 1u);
  EXPECT_GT(t.walls()[0].force.y, 0);
}

// A wall with a prescribed velocity moves by v Δt per step and pushes a
// disk; the force reported on the wall is opposite to the force on the disk.
TEST(Walls, PrescribedVelocityAndReportedForce)
{
  dem::Wall piston =
    dem::make_straight_wall("piston", {0, 0}, {0.1, 0}, 0, false, {0, 0.1});
  dem::ParticleStore particles;
  particles.add_disk({0.05, r + 1e-4}, r, 2800, 0);
  dem::SystemParameters p = dem_test::parameters("linear");
  dem::System           system(particles, {dem_test::glass(0.5)}, {piston}, p);
  const std::uint64_t   n = 20000;
  system.advance(n);
  EXPECT_NEAR(system.walls()[0].points[0].y,
              0.1 * n * system.time_step(),
              1e-12);
  // The disk has been pushed up: it moves at least as fast as the piston.
  EXPECT_GT(system.particles().vy[0], 0.05);
  const double fy = system.walls()[0].force.y;
  EXPECT_NEAR(fy, -system.particles().fy[0], 1e-12 * std::abs(fy) + 1e-300);
}

// Per-segment forces add up to the wall force, and recorded contacts carry
// the segment, the local coordinate and the force.
TEST(Walls, SegmentForcesAndRecordedContacts)
{
  dem::Wall floor       = polyline({{0, 0}, {0.04, 0}, {0.1, 0}});
  floor.record_contacts = true;
  dem::ParticleStore particles;
  particles.add_disk({0.02, r - 1e-5}, r, 2800, 0);
  particles.add_disk({0.07, r - 2e-5}, r, 2800, 0);
  dem::System      s(particles,
                {dem_test::glass(0.5)},
                {floor},
                dem_test::parameters("paper"));
  const dem::Wall &w = s.walls()[0];
  ASSERT_EQ(w.contacts.size(), 2u);
  EXPECT_EQ(w.contacts[0].segment + w.contacts[1].segment, 1u);
  for (const dem::WallContact &c : w.contacts)
    {
      const dem::Vec2 a = w.segment_start(c.segment);
      const dem::Vec2 b = w.segment_end(c.segment);
      EXPECT_NEAR(c.point.x, a.x + c.t * (b.x - a.x), 1e-12);
      EXPECT_NEAR(w.segment_forces[c.segment].y, c.force.y, 1e-9);
    }
  EXPECT_NEAR(w.force.y,
              w.segment_forces[0].y + w.segment_forces[1].y,
              1e-12 * std::abs(w.force.y));
}

// The disk's path through the vertex rule (the centre's projection, the
// distance to the segment's line or vertex) and the ellipse's (the support
// point, ellipse_segment_contact, ellipse_point_contact) decide alike:
// disks placed around a polyline with slight (5e-5 rad) and sharp (45°)
// bends, at r (1 + δ) from a segment or a vertex with δ down to ±1e-12,
// touch exactly as the same circles do as ellipses of equal axes, and feel
// the same force (to 1e-9: the two paths round differently, by ~1e-16 of
// r).
TEST(Walls, DiskTouchesAsTheEqualAxesEllipse)
{
  const std::vector<dem::Vec2> points{{0, 0},
                                      {0.5 * r, 0},
                                      {r, 2.5e-5 * r},
                                      {1.5 * r, 0},
                                      {2 * r, 0},
                                      {2.5 * r, 0.5 * r},
                                      {3 * r, 0.5 * r}};
  const dem::Wall              wall = polyline(points);
  const auto force_on = [&](const dem::Vec2 center, const bool as_ellipse) {
    dem::ParticleStore particles;
    if (as_ellipse)
      particles.add_ellipse(center, r, r, 0.3, 2800, 0);
    else
      particles.add_disk(center, r, 2800, 0);
    dem::System s(particles,
                  {dem_test::glass(0.5, 0.4)},
                  {wall},
                  dem_test::parameters("paper"));
    return std::make_pair(s.walls()[0].n_contacts, s.walls()[0].force);
  };
  // Placed too deep into a neighbouring segment (inside a bend), a System
  // stops at the initial-overlap guard: no result.
  const auto result_on = [&](const dem::Vec2 center, const bool as_ellipse)
    -> std::optional<decltype(force_on(center, as_ellipse))> {
    try
      {
        return force_on(center, as_ellipse);
      }
    catch (const std::exception &)
      {
        return std::nullopt;
      }
  };
  unsigned int n_placed = 0, n_touching = 0;
  const auto   compare = [&](const dem::Vec2 center) {
    const auto disk    = result_on(center, false);
    const auto ellipse = result_on(center, true);
    // Both stop at the guard, or neither does.
    EXPECT_EQ(disk.has_value(), ellipse.has_value())
      << center.x << " " << center.y;
    if (!disk || !ellipse)
      return;
    const auto [n_disk, f_disk]       = *disk;
    const auto [n_ellipse, f_ellipse] = *ellipse;
    ++n_placed;
    n_touching += n_disk > 0;
    EXPECT_EQ(n_disk, n_ellipse) << center.x << " " << center.y;
    const double scale = std::abs(f_ellipse.x) + std::abs(f_ellipse.y);
    EXPECT_NEAR(f_disk.x, f_ellipse.x, 1e-9 * scale) << center.x;
    EXPECT_NEAR(f_disk.y, f_ellipse.y, 1e-9 * scale) << center.x;
  };
  const std::vector<double> deltas{
    -0.05, -1e-3, -1e-6, -1e-9, -1e-12, 1e-12, 1e-9, 1e-6, 1e-3, 0.05};
  for (std::size_t k = 0; k + 1 < points.size(); ++k)
    {
      const dem::Vec2 a = points[k], b = points[k + 1];
      const dem::Vec2 unit_normal = (1.0 / dem::norm(b - a)) * dem::perp(b - a);
      for (const double u : {0.13, 0.5, 0.91})
        for (const double side : {1.0, -1.0})
          for (const double delta : deltas)
            compare(a + u * (b - a) + (side * r * (1 + delta)) * unit_normal);
      // Around the vertex a: directions all round, the same distances.
      for (int j = 0; j < 12; ++j)
        for (const double delta : deltas)
          {
            const double angle = 0.5236 * j + 0.1;
            compare(a + (r * (1 + delta)) *
                          dem::Vec2{std::cos(angle), std::sin(angle)});
          }
    }
  // Both outcomes occur, many at the edge of touching.
  EXPECT_GT(n_touching, n_placed / 4);
  EXPECT_LT(n_touching, 3 * n_placed / 4);
}
