// Verification of the ellipse contact geometry (doc/design.md §2.2,
// doc/verification.md §2) against an independent
// brute-force reference.

#include <dem/contact_geometry.h>
#include <dem/ellipse_geometry.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

namespace
{
  using dem::ContactGeometry;
  using dem::Ellipse;
  using dem::GeometryStatus;
  using dem::Vec2;

  constexpr double pi       = 3.14159265358979323846;
  constexpr double infinity = std::numeric_limits<double>::infinity();
  const double     no_angle = std::numeric_limits<double>::quiet_NaN();

  // -------------------------------------------------------------------------
  // The independent reference. Boundaries are parametric,
  // x(t) = c + a cos t u + b sin t u⊥ (a disk: a = b = r, a point: r = 0),
  // and the minimum of g over the normal angle is found by brute force:
  // a dense grid, zooming on every grid minimum, then bisection on a
  // finite-difference derivative. None of it uses dem/source/
  // ellipse_geometry.cc (the φ-form support formulas, the grid, Newton).
  // -------------------------------------------------------------------------
  struct Body
  {
    Vec2   c;
    double a;
    double b;
    double theta;
  };

  Vec2
  boundary_offset(const Body &body, const double t)
  {
    const Vec2 u{std::cos(body.theta), std::sin(body.theta)};
    return body.a * std::cos(t) * u + body.b * std::sin(t) * dem::perp(u);
  }

  /// The parameter t maximising x(t)·n = c·n + a cos t (u·n) + b sin t (u⊥·n).
  double
  support_parameter(const Body &body, const Vec2 &n)
  {
    const Vec2 u{std::cos(body.theta), std::sin(body.theta)};
    return std::atan2(body.b * dot(dem::perp(u), n), body.a * dot(u, n));
  }

  Vec2
  reference_support_offset(const Body &body, const Vec2 &n)
  {
    return boundary_offset(body, support_parameter(body, n));
  }

  /// Radius of curvature in the parametric form (doc/verification.md §2):
  /// R(t) = (a² sin²t + b² cos²t)^{3/2} / (ab).
  double
  reference_curvature_radius(const Body &body, const Vec2 &n)
  {
    if (body.a == body.b)
      return body.a;
    const double t = support_parameter(body, n);
    const double s = body.a * std::sin(t);
    const double c = body.b * std::cos(t);
    return std::pow(s * s + c * c, 1.5) / (body.a * body.b);
  }

  double
  angle_between(const Vec2 &m, const Vec2 &n)
  {
    return std::abs(std::atan2(cross(m, n), dot(m, n)));
  }

  /// Brute-force global minimiser of a 2π-periodic function.
  template <class F>
  double
  brute_force_argmin(const F &f)
  {
    constexpr int         n = 1024;
    const double          h = 2.0 * pi / n;
    std::array<double, n> v;
    for (int k = 0; k < n; ++k)
      v[k] = f(k * h);
    double best_x     = 0.0;
    double best_value = infinity;
    for (int k = 0; k < n; ++k)
      {
        if (v[k] > v[(k + n - 1) % n] || v[k] > v[(k + 1) % n])
          continue;
        // Zoom: 33 samples on [x − w, x + w], keep the lowest, w /= 8.
        double x = k * h;
        for (double w = h; w > 1e-6; w /= 8.0)
          {
            double bx = x;
            double bv = infinity;
            for (int j = -16; j <= 16; ++j)
              {
                const double y  = x + j * w / 16.0;
                const double fy = f(y);
                if (fy < bv)
                  {
                    bv = fy;
                    bx = y;
                  }
              }
            x = bx;
          }
        // Values are flat to round-off within ~1e-7 of the minimiser; the
        // root of a 4th-order central difference (h = 1e-4) fixes it better.
        const double fd = 1e-4;
        const auto   df = [&](const double y) {
          return (f(y - 2 * fd) - 8 * f(y - fd) + 8 * f(y + fd) -
                  f(y + 2 * fd)) /
                 (12 * fd);
        };
        double lo = x - 1e-5;
        double hi = x + 1e-5;
        if (df(lo) < 0.0 && df(hi) > 0.0)
          {
            for (int i = 0; i < 40; ++i)
              {
                const double mid          = 0.5 * (lo + hi);
                (df(mid) < 0.0 ? lo : hi) = mid;
              }
            x = 0.5 * (lo + hi);
          }
        const double fx = f(x);
        if (fx < best_value)
          {
            best_value = fx;
            best_x     = x;
          }
      }
    return best_x;
  }

  /// The reference common-normal contact of two parametric bodies.
  struct Reference
  {
    Vec2   normal;
    double overlap;
    Vec2   point;
    double radius_a;
    double radius_b;
  };

  Reference
  reference_contact(const Body &a, const Body &b)
  {
    const auto g = [&](const double phi) {
      const Vec2 n{std::cos(phi), std::sin(phi)};
      const Vec2 pa = a.c + reference_support_offset(a, n);
      const Vec2 pb = b.c + reference_support_offset(b, -n);
      return dot(pa - pb, n);
    };
    const double phi = brute_force_argmin(g);
    const Vec2   n{std::cos(phi), std::sin(phi)};
    const Vec2   pa = a.c + reference_support_offset(a, n);
    const Vec2   pb = b.c + reference_support_offset(b, -n);
    return {n,
            dot(pa - pb, n),
            0.5 * (pa + pb),
            reference_curvature_radius(a, n),
            b.a > 0.0 ? reference_curvature_radius(b, -n) : infinity};
  }

  // -------------------------------------------------------------------------
  // Random configurations.
  // -------------------------------------------------------------------------
  using Random = std::mt19937_64;

  double
  uniform(Random &random, const double lo, const double hi)
  {
    return std::uniform_real_distribution<double>(lo, hi)(random);
  }

  /// A random ellipse: b ∈ [0.5, 2], aspect ratio in [1, 5] (5 % circles,
  /// 5 % exactly 5), any orientation, centre in [−5, 5]².
  Body
  random_ellipse(Random &random)
  {
    const double b    = uniform(random, 0.5, 2.0);
    const double draw = uniform(random, 0.0, 1.0);
    const double k =
      draw < 0.05 ? 1.0 : (draw < 0.1 ? 5.0 : uniform(random, 1.0, 5.0));
    return {{uniform(random, -5, 5), uniform(random, -5, 5)},
            k * b,
            b,
            uniform(random, -pi, pi)};
  }

  /// Target overlap: 45 % near tangent (1e-9 to 1e-3 of b_min), 45 % deep
  /// (up to 0.2 b_min), 10 % a near-tangent gap.
  double
  random_overlap(Random &random, const double b_min)
  {
    const double draw = uniform(random, 0.0, 1.0);
    if (draw < 0.45)
      return b_min * std::pow(10.0, uniform(random, -9.0, -3.0));
    if (draw < 0.9)
      return b_min * uniform(random, 0.0, 0.2);
    return -b_min * std::pow(10.0, uniform(random, -9.0, -3.0));
  }

  /// Moves B so that the bodies have the common normal `n` with
  /// (p_A − p_B)·n = overlap (the global minimum for small overlaps and
  /// gaps; the reference decides in every case).
  void
  place(const Body &a, Body &b, const Vec2 &n, const double overlap)
  {
    const Vec2 pa = a.c + reference_support_offset(a, n);
    b.c           = pa - reference_support_offset(b, -n) - overlap * n;
  }

  Ellipse
  ellipse_of(const Body &body)
  {
    return Ellipse(body.c, body.a, body.b, body.theta);
  }

  /// The largest errors of a set of contacts against the reference.
  struct ErrorStatistics
  {
    double overlap = 0.0; // relative to b_min
    double normal  = 0.0; // rad
    double point   = 0.0; // relative to max(R_A, R_B, b_min)
    double radius  = 0.0; // relative
    int    sign    = 0;   // contact decided wrongly
    int    checked = 0;

    void
    add(const ContactGeometry &g, const Reference &r, const double b_min)
    {
      ++checked;
      overlap = std::max(overlap, std::abs(g.overlap - r.overlap) / b_min);
      normal  = std::max(normal, angle_between(g.normal, r.normal));
      const double r_max =
        std::max({b_min,
                  std::isfinite(r.radius_a) ? r.radius_a : 0.0,
                  std::isfinite(r.radius_b) ? r.radius_b : 0.0});
      point  = std::max(point, norm(g.point - r.point) / r_max);
      radius = std::max(radius, std::abs(g.radius_a - r.radius_a) / r.radius_a);
      if (std::isfinite(r.radius_b))
        radius =
          std::max(radius, std::abs(g.radius_b - r.radius_b) / r.radius_b);
      if (std::abs(r.overlap) > 1e-12 * b_min &&
          (g.overlap > 0.0) != (r.overlap > 0.0))
        ++sign;
    }

    void
    print(const char *name) const
    {
      std::printf("[ %s ] %d configurations: max |Δδ|/b_min %.2e, max normal "
                  "error %.2e rad, max |Δx_c|/R_max %.2e, max |ΔR|/R %.2e, "
                  "wrong contact decisions %d\n",
                  name,
                  checked,
                  overlap,
                  normal,
                  point,
                  radius,
                  sign);
    }

    // Tolerances: overlap 1e-6 b_min and normal 1e-6 rad (the brief). The
    // contact point slides along the boundaries by at most ½(R_A + R_B) ≤
    // R_max per radian of normal, so a normal error of 1e-6 moves it by at
    // most 1e-6 R_max: tolerance 1e-6 R_max. R(φ) changes by at most
    // (3/2)(a/b − b/a) ≤ 7.2 relative per radian for a/b ≤ 5: tolerance
    // 1e-5 relative for the radii.
    void
    expect_within_tolerance() const
    {
      EXPECT_LE(overlap, 1e-6);
      EXPECT_LE(normal, 1e-6);
      EXPECT_LE(point, 1e-6);
      EXPECT_LE(radius, 1e-5);
      EXPECT_EQ(sign, 0);
    }
  };

  bool
  is_finite(const ContactGeometry &g)
  {
    return std::isfinite(g.normal.x) && std::isfinite(g.normal.y) &&
           std::isfinite(g.overlap) && std::isfinite(g.point.x) &&
           std::isfinite(g.point.y) && !std::isnan(g.radius_a) &&
           !std::isnan(g.radius_b);
  }

  double
  min_semi_axis(const Body &a, const Body &b)
  {
    return std::min({a.a, a.b, b.a, b.b});
  }
} // namespace



// support(), support_point() and curvature_radius() against the parametric
// boundary: the support is the largest projection of 1e4 boundary samples
// (which undershoot it by at most a (π/1e4)²/2 ~ 5e-8 a), the support point
// is the parametric maximiser (round-off), R the parametric t-form.
TEST(EllipseGeometry, SupportFunctionsAgainstBoundary)
{
  Random random(1);
  double max_support = 0.0, max_point = 0.0, max_radius = 0.0;
  for (int i = 0; i < 200; ++i)
    {
      const Body    body = random_ellipse(random);
      const Ellipse e    = ellipse_of(body);
      const Vec2    n    = dem::unit_vector(uniform(random, -pi, pi));
      double        best = -infinity;
      for (int k = 0; k < 10000; ++k)
        best =
          std::max(best,
                   dot(body.c + boundary_offset(body, 2 * pi * k / 1e4), n));
      EXPECT_GE(dem::support(e, n), best - 1e-14 * body.a);
      max_support = std::max(max_support, (dem::support(e, n) - best) / body.a);
      max_point   = std::max(max_point,
                           norm(dem::support_point(e, n) - body.c -
                                reference_support_offset(body, n)) /
                             body.a);
      const double r = reference_curvature_radius(body, n);
      max_radius =
        std::max(max_radius, std::abs(dem::curvature_radius(e, n) - r) / r);
    }
  std::printf("[ support ] max (h − sampled max)/a %.2e, support point "
              "%.2e a, radius %.2e relative\n",
              max_support,
              max_point,
              max_radius);
  EXPECT_LE(max_support, 1e-7);
  EXPECT_LE(max_point, 1e-14);
  EXPECT_LE(max_radius, 1e-12);
}



// R = b²/a at the tips and a²/b on the flanks (doc/design.md §2.2), to
// round-off.
TEST(EllipseGeometry, CurvatureAtTipsAndFlanks)
{
  for (const double theta : {0.0, 0.3, -2.0, pi / 2})
    {
      const Ellipse e({1.0, -2.0}, 3.0, 0.7, theta);
      const Vec2    u = dem::unit_vector(theta);
      for (const Vec2 n : {u, -u})
        EXPECT_NEAR(dem::curvature_radius(e, n), 0.7 * 0.7 / 3.0, 1e-15);
      for (const Vec2 n : {dem::perp(u), -dem::perp(u)})
        EXPECT_NEAR(dem::curvature_radius(e, n), 3.0 * 3.0 / 0.7, 1e-13);
      // The support points are the tips and the flank points.
      const Vec2 tip = dem::support_point(e, u);
      EXPECT_NEAR(tip.x, 1.0 + 3.0 * u.x, 1e-15);
      EXPECT_NEAR(tip.y, -2.0 + 3.0 * u.y, 1e-15);
      EXPECT_NEAR(dem::support(e, dem::perp(u)),
                  dot(e.center, dem::perp(u)) + 0.7,
                  1e-15);
    }
}



// A disk meeting the ellipse along its major axis: normal along the axis,
// R = b²/a; along the minor axis: R = a²/b; overlap δ analytic.
TEST(EllipseGeometry, DiskAlongAxes)
{
  const double a = 2.0, b = 0.8, r = 0.6, delta = 1e-3;
  for (const double theta : {0.0, 0.7, -2.5})
    {
      const Ellipse e({0.5, 0.25}, a, b, theta);
      const Vec2    u = dem::unit_vector(theta);
      for (const bool major : {true, false})
        {
          const Vec2      n = major ? u : dem::perp(u);
          const double    h = major ? a : b;
          ContactGeometry g;
          double          angle;
          const Vec2      center = e.center + (h + r - delta) * n;
          for (const double warm : {no_angle, std::atan2(n.y, n.x) + 0.1})
            {
              EXPECT_EQ(dem::ellipse_disk_contact(e, center, r, warm, g, angle),
                        GeometryStatus::ok);
              EXPECT_LT(angle_between(g.normal, n), 1e-14);
              EXPECT_NEAR(g.overlap, delta, 1e-14);
              EXPECT_NEAR(g.radius_a, major ? b * b / a : a * a / b, 1e-13);
              EXPECT_EQ(g.radius_b, r);
              const Vec2 x = e.center + (h - 0.5 * delta) * n;
              EXPECT_LT(norm(g.point - x), 1e-14);
            }
        }
    }
}



// An ellipse with a = b is a disk: disk_disk_contact() to round-off.
TEST(EllipseGeometry, CircleEqualsDiskDisk)
{
  Random random(2);
  for (int i = 0; i < 1000; ++i)
    {
      const double ra = uniform(random, 0.5, 2.0), rb = uniform(random, 0.5, 2);
      const Vec2   ca{uniform(random, -5, 5), uniform(random, -5, 5)};
      const Vec2   cb =
        ca + (ra + rb - uniform(random, -0.1, 0.2) * std::min(ra, rb)) *
               dem::unit_vector(uniform(random, -pi, pi));
      const ContactGeometry d = dem::disk_disk_contact(ca, ra, cb, rb);
      ContactGeometry       g;
      double                angle;
      const auto            same = [&](const ContactGeometry &x) {
        const double s = ra + rb;
        EXPECT_LE(norm(x.normal - d.normal), 1e-14);
        EXPECT_LE(std::abs(x.overlap - d.overlap), 1e-14 * s);
        EXPECT_LE(norm(x.point - d.point), 1e-14 * (s + norm(ca)));
        EXPECT_LE(std::abs(x.radius_b - d.radius_b), 1e-14 * s);
      };
      dem::ellipse_ellipse_contact(Ellipse(ca, ra, ra, uniform(random, -3, 3)),
                                   Ellipse(cb, rb, rb, 0.0),
                                   no_angle,
                                   g,
                                   angle);
      same(g);
      EXPECT_EQ(g.radius_a, ra);
      EXPECT_NEAR(angle, std::atan2(d.normal.y, d.normal.x), 1e-15);
      dem::ellipse_disk_contact(
        Ellipse(ca, ra, ra, 1.0), cb, rb, 0.3, g, angle);
      same(g);
    }
}



// Ellipse–ellipse against the brute-force reference: 1e4 random pairs.
TEST(EllipseGeometry, EllipseEllipseAgainstBruteForce)
{
  Random          random(3);
  ErrorStatistics stats;
  int             early_out = 0;
  for (int i = 0; i < 10000; ++i)
    {
      const Body   a     = random_ellipse(random);
      Body         b     = random_ellipse(random);
      const double b_min = min_semi_axis(a, b);
      place(a,
            b,
            dem::unit_vector(uniform(random, -pi, pi)),
            random_overlap(random, b_min));
      ContactGeometry      g;
      double               angle;
      const GeometryStatus status = dem::ellipse_ellipse_contact(
        ellipse_of(a), ellipse_of(b), no_angle, g, angle);
      const Reference r = reference_contact(a, b);
      ASSERT_TRUE(is_finite(g));
      if (status == GeometryStatus::separated)
        {
          // Early-out: a gap, and an upper bound of the signed distance.
          ++early_out;
          EXPECT_LT(r.overlap, 0.0);
          EXPECT_LT(g.overlap, 0.0);
          EXPECT_GE(g.overlap, r.overlap - 1e-14 * b_min);
          continue;
        }
      ASSERT_EQ(status, GeometryStatus::ok) << i;
      EXPECT_NEAR(angle, std::atan2(g.normal.y, g.normal.x), 1e-15);
      stats.add(g, r, b_min);
    }
  stats.print("ellipse-ellipse");
  std::printf("[ ellipse-ellipse ] %d separated by the centre-line "
              "early-out\n",
              early_out);
  stats.expect_within_tolerance();
}



// Ellipse–disk against the reference: 1e4 random pairs, r ∈ [0.2, 3].
TEST(EllipseGeometry, EllipseDiskAgainstBruteForce)
{
  Random          random(4);
  ErrorStatistics stats;
  for (int i = 0; i < 10000; ++i)
    {
      const Body   a = random_ellipse(random);
      const double r = uniform(random, 0.2, 3.0);
      Body         b{{0, 0}, r, r, 0.0};
      const double b_min = min_semi_axis(a, b);
      place(a,
            b,
            dem::unit_vector(uniform(random, -pi, pi)),
            random_overlap(random, b_min));
      ContactGeometry      g;
      double               angle;
      const GeometryStatus status =
        dem::ellipse_disk_contact(ellipse_of(a), b.c, r, no_angle, g, angle);
      const Reference r_ = reference_contact(a, b);
      ASSERT_TRUE(is_finite(g));
      if (status == GeometryStatus::separated)
        {
          EXPECT_LT(r_.overlap, 0.0);
          EXPECT_GE(g.overlap, r_.overlap - 1e-14 * b_min);
          continue;
        }
      ASSERT_EQ(status, GeometryStatus::ok) << i;
      stats.add(g, r_, b_min);
    }
  stats.print("ellipse-disk");
  stats.expect_within_tolerance();
}



// Ellipse–point (a boundary vertex) against the reference: 2000 points
// inside (up to 0.2 b deep) and just outside the ellipse.
TEST(EllipseGeometry, EllipsePointAgainstBruteForce)
{
  Random          random(5);
  ErrorStatistics stats;
  for (int i = 0; i < 2000; ++i)
    {
      const Body a = random_ellipse(random);
      Body       b{{0, 0}, 0.0, 0.0, 0.0};
      place(a,
            b,
            dem::unit_vector(uniform(random, -pi, pi)),
            random_overlap(random, a.b));
      ContactGeometry      g;
      double               angle;
      const GeometryStatus status =
        dem::ellipse_point_contact(ellipse_of(a), b.c, no_angle, g, angle);
      const Reference r = reference_contact(a, b);
      ASSERT_TRUE(is_finite(g));
      EXPECT_EQ(g.radius_b, infinity);
      if (status == GeometryStatus::separated)
        {
          EXPECT_LT(r.overlap, 0.0);
          continue;
        }
      ASSERT_EQ(status, GeometryStatus::ok) << i;
      stats.add(g, r, a.b);
    }
  stats.print("ellipse-point");
  stats.expect_within_tolerance();
}



// Ellipse–segment against the deepest boundary point found by brute force
// over the boundary parameter: 1e4 random segments and ellipses.
TEST(EllipseGeometry, EllipseSegmentAgainstBruteForce)
{
  Random          random(6);
  ErrorStatistics stats;
  double          max_t = 0.0;
  for (int i = 0; i < 10000; ++i)
    {
      Body       a = random_ellipse(random);
      const Vec2 p0{uniform(random, -5, 5), uniform(random, -5, 5)};
      const Vec2 e =
        uniform(random, 0.5, 5.0) * dem::unit_vector(uniform(random, -pi, pi));
      const Vec2   p1 = p0 + e;
      const double t  = uniform(random, -0.5, 1.5);
      // Side of the line and depth; the centre goes where s_E(−m) lies
      // `overlap` beyond the line at parameter t.
      const Vec2 m = (uniform(random, 0, 1) < 0.5 ? 1.0 : -1.0) *
                     (1.0 / norm(e)) * dem::perp(e);
      const double overlap = random_overlap(random, a.b);
      a.c = p0 + t * e - overlap * m - reference_support_offset(a, -m);

      // Reference: the boundary point deepest beyond the line.
      const Vec2 m_ref  = dot(a.c - p0, dem::perp(e)) > 0 ?
                            (1.0 / norm(e)) * dem::perp(e) :
                            (-1.0 / norm(e)) * dem::perp(e);
      const auto height = [&](const double s) {
        return dot(a.c + boundary_offset(a, s) - p0, m_ref);
      };
      const double s     = brute_force_argmin(height);
      const Vec2   deep  = a.c + boundary_offset(a, s);
      Reference    r     = {-m_ref, -height(s), {}, 0.0, infinity};
      r.point            = deep + (0.5 * r.overlap) * m_ref;
      r.radius_a         = reference_curvature_radius(a, -m_ref);
      const double t_ref = dot(deep + r.overlap * m_ref - p0, e) / dot(e, e);

      ContactGeometry      g;
      double               t_out;
      const GeometryStatus status =
        dem::ellipse_segment_contact(ellipse_of(a), p0, p1, g, t_out);
      ASSERT_EQ(status, GeometryStatus::ok);
      EXPECT_EQ(g.radius_b, infinity);
      stats.add(g, r, a.b);
      max_t = std::max(max_t, std::abs(t_out - t_ref) * norm(e) / a.a);
    }
  stats.print("ellipse-segment");
  std::printf("[ ellipse-segment ] max |Δt| |p1 − p0| / a %.2e\n", max_t);
  stats.expect_within_tolerance();
  EXPECT_LE(max_t, 1e-6);
}



// The bound the particle–wall geometry uses to skip an ellipse's support
// point (dem/source/wall_contacts.cc, sure_side): the point of
// ellipse_segment_contact projects onto the segment's line within a − b of
// the centre's projection, and the bound is tight (its maximum
// (a² − b²) sin θ cos θ / (a² cos² θ + b² sin² θ)^½ over θ is a − b,
// reached at tan θ = (b/a)^½). 10⁵ random ellipses (a/b up to 5) and
// segments in [−5, 5]², on either side of the line.
TEST(EllipseGeometry, SupportPointProjectsWithinTheAxesDifference)
{
  Random random(17);
  double largest = 0.0; // |Δt| |p1 − p0| / (a − b)
  for (int i = 0; i < 100000; ++i)
    {
      const Body a = random_ellipse(random);
      const Vec2 p0{uniform(random, -5, 5), uniform(random, -5, 5)};
      const Vec2 e =
        uniform(random, 0.2, 5.0) * dem::unit_vector(uniform(random, -pi, pi));
      ContactGeometry g;
      double          t;
      dem::ellipse_segment_contact(ellipse_of(a), p0, p0 + e, g, t);
      const double t_centre = dot(a.c - p0, e) / dot(e, e);
      const double shift    = std::abs(t - t_centre) * norm(e);
      // (Round-off of the two projections: 10⁻¹² of the lengths involved;
      // the geometry's margin is 10⁻⁹ a.)
      ASSERT_LE(shift, (a.a - a.b) + 1e-12 * (a.a + norm(a.c - p0)))
        << "a " << a.a << ", b " << a.b;
      if (a.a > a.b) // (5 % are circles: no shift)
        largest = std::max(largest, shift / (a.a - a.b));
    }
  std::printf("[ support shift ] max |t − t_centre| |p1 − p0| / (a − b) "
              "%.6f\n",
              largest);
  EXPECT_GT(largest, 0.999);
}



// A zero-length segment is the point p0; a centre on the line is too deep.
TEST(EllipseGeometry, SegmentDegenerateCases)
{
  const Ellipse   e({0, 0}, 2.0, 1.0, 0.4);
  ContactGeometry g, p;
  double          t, angle;
  const Vec2      q{2.1, 0.3};
  dem::ellipse_segment_contact(e, q, q, g, t);
  dem::ellipse_point_contact(e, q, no_angle, p, angle);
  EXPECT_EQ(t, 0.0);
  EXPECT_EQ(g.overlap, p.overlap);
  EXPECT_EQ(dem::ellipse_segment_contact(e, {-3, 0}, {3, 0}, g, t),
            GeometryStatus::too_deep);
  EXPECT_TRUE(is_finite(g));
}



// Warm start: perturb a contact (centres by 1e-3 b_min, orientations by
// 1e-3 rad) and restart from the previous angle; the cold solve of the
// perturbed pair gives the same contact to round-off.
TEST(EllipseGeometry, WarmStartEqualsCold)
{
  Random random(7);
  double max_overlap = 0.0, max_normal = 0.0, max_point = 0.0;
  int    compared = 0;
  for (int i = 0; i < 20000; ++i)
    {
      const bool   disk = i % 2 == 1;
      const Body   a    = random_ellipse(random);
      const double r    = uniform(random, 0.2, 3.0);
      Body         b = disk ? Body{{0, 0}, r, r, 0.0} : random_ellipse(random);
      const double b_min = min_semi_axis(a, b);
      place(a,
            b,
            dem::unit_vector(uniform(random, -pi, pi)),
            b_min * uniform(random, 1e-3, 0.2));
      const auto contact = [&](const Body      &x,
                               const Body      &y,
                               double           warm,
                               ContactGeometry &g,
                               double          &angle) {
        return disk ? dem::ellipse_disk_contact(
                        ellipse_of(x), y.c, y.a, warm, g, angle) :
                      dem::ellipse_ellipse_contact(
                        ellipse_of(x), ellipse_of(y), warm, g, angle);
      };
      ContactGeometry g0, cold, warm;
      double          angle0, angle_cold, angle_warm;
      ASSERT_EQ(contact(a, b, no_angle, g0, angle0), GeometryStatus::ok);

      Body a1 = a, b1 = b;
      a1.theta += uniform(random, -1e-3, 1e-3);
      b1.theta += disk ? 0.0 : uniform(random, -1e-3, 1e-3);
      b1.c +=
        1e-3 * b_min * Vec2{uniform(random, -1, 1), uniform(random, -1, 1)};
      const GeometryStatus s_cold = contact(a1, b1, no_angle, cold, angle_cold);
      const GeometryStatus s_warm = contact(a1, b1, angle0, warm, angle_warm);
      ASSERT_TRUE(is_finite(warm));
      ASSERT_EQ(s_warm, GeometryStatus::ok);
      if (s_cold != GeometryStatus::ok)
        {
          EXPECT_LT(warm.overlap, 0.0);
          continue;
        }
      ++compared;
      max_overlap =
        std::max(max_overlap, std::abs(warm.overlap - cold.overlap) / b_min);
      max_normal =
        std::max(max_normal, angle_between(warm.normal, cold.normal));
      max_point = std::max(max_point, norm(warm.point - cold.point) / b_min);
    }
  std::printf("[ warm start ] %d pairs: warm − cold: max |Δδ|/b_min %.2e, "
              "normal %.2e rad, |Δx_c|/b_min %.2e\n",
              compared,
              max_overlap,
              max_normal,
              max_point);
  // Both converge to the same minimum to round-off (1e-14 in φ or g' at
  // round-off); x_c moves by at most R_max/b_min ≤ 10² times the angle.
  EXPECT_LE(max_overlap, 1e-13);
  EXPECT_LE(max_normal, 1e-10);
  EXPECT_LE(max_point, 1e-8);
}



// Swapping A and B: the same contact with the opposite normal and the radii
// swapped, half of the swapped solves warm-started from the first one's
// angle + π. Tolerances: both solves converge to 1e-14 in φ or to round-off
// in g' (normal 1e-10 rad with margin), then x_c within R_max/b_min ≤ 10²
// and R within 7.2 times that relative (see ErrorStatistics).
TEST(EllipseGeometry, SwapGivesOppositeNormal)
{
  Random random(8);
  double max_overlap = 0.0, max_normal = 0.0, max_point = 0.0, max_radius = 0.0;
  for (int i = 0; i < 5000; ++i)
    {
      const Body   a     = random_ellipse(random);
      Body         b     = random_ellipse(random);
      const double b_min = min_semi_axis(a, b);
      place(a,
            b,
            dem::unit_vector(uniform(random, -pi, pi)),
            b_min * uniform(random, 1e-9, 0.2));
      ContactGeometry ab, ba;
      double          angle_ab, angle_ba;
      const Ellipse   ea = ellipse_of(a), eb = ellipse_of(b);
      const double    warm = i % 2 ? no_angle : uniform(random, -pi, pi);
      ASSERT_EQ(dem::ellipse_ellipse_contact(ea, eb, no_angle, ab, angle_ab),
                GeometryStatus::ok);
      ASSERT_EQ(
        dem::ellipse_ellipse_contact(
          eb, ea, std::isnan(warm) ? no_angle : angle_ab + pi, ba, angle_ba),
        GeometryStatus::ok);
      max_overlap =
        std::max(max_overlap, std::abs(ab.overlap - ba.overlap) / b_min);
      max_normal = std::max(max_normal, angle_between(ab.normal, -ba.normal));
      max_point  = std::max(max_point, norm(ab.point - ba.point) / b_min);
      max_radius =
        std::max({max_radius,
                  std::abs(ab.radius_a - ba.radius_b) / ab.radius_a,
                  std::abs(ab.radius_b - ba.radius_a) / ab.radius_b});
    }
  std::printf("[ swap ] max |Δδ|/b_min %.2e, normal %.2e rad, |Δx_c|/b_min "
              "%.2e, |ΔR|/R %.2e\n",
              max_overlap,
              max_normal,
              max_point,
              max_radius);
  EXPECT_LE(max_overlap, 1e-13);
  EXPECT_LE(max_normal, 1e-10);
  EXPECT_LE(max_point, 1e-8);
  EXPECT_LE(max_radius, 1e-9);
}



// 1e4 separated pairs whose bounding circles overlap (placed with a gap of
// 1e-9 to 1 b_min along a random common normal): never a contact, checked
// against the reference; exact gaps where the full solve ran.
TEST(EllipseGeometry, SeparatedPairsNoFalseContact)
{
  Random          random(9);
  ErrorStatistics stats;
  int             pairs = 0, early_out = 0, false_contacts = 0;
  while (pairs < 10000)
    {
      const Body   a     = random_ellipse(random);
      Body         b     = random_ellipse(random);
      const double b_min = min_semi_axis(a, b);
      place(a,
            b,
            dem::unit_vector(uniform(random, -pi, pi)),
            -b_min * std::pow(10.0, uniform(random, -9.0, 0.0)));
      if (norm(b.c - a.c) >= a.a + b.a)
        continue;
      ++pairs;
      const Reference r = reference_contact(a, b);
      ASSERT_LT(r.overlap, 0.0);
      ContactGeometry      g;
      double               angle;
      const GeometryStatus status = dem::ellipse_ellipse_contact(
        ellipse_of(a), ellipse_of(b), no_angle, g, angle);
      ASSERT_TRUE(is_finite(g));
      if (!(g.overlap < 0.0) || status == GeometryStatus::too_deep)
        ++false_contacts;
      if (status == GeometryStatus::separated)
        {
          ++early_out;
          EXPECT_GE(g.overlap, r.overlap - 1e-14 * b_min);
        }
      else
        stats.add(g, r, b_min);
    }
  stats.print("separated");
  std::printf("[ separated ] %d pairs, %d by the early-out, %d false "
              "contacts\n",
              pairs,
              early_out,
              false_contacts);
  EXPECT_EQ(false_contacts, 0);
  stats.expect_within_tolerance();
}



// Random pairs with overlapping bounding circles, placed anywhere (not along
// a chosen normal): contact or not decided as the reference does, exact
// overlap or gap whenever the full solve runs and the pair is not too deep.
TEST(EllipseGeometry, RandomPairsContactDecision)
{
  Random          random(10);
  ErrorStatistics stats;
  int             contacts = 0, gaps = 0, deep = 0;
  for (int i = 0; i < 5000; ++i)
    {
      const Body a = random_ellipse(random);
      Body       b = random_ellipse(random);
      b.c          = a.c + uniform(random, 0.3, 1.0) * (a.a + b.a) *
                    dem::unit_vector(uniform(random, -pi, pi));
      const double         b_min = min_semi_axis(a, b);
      const Reference      r     = reference_contact(a, b);
      ContactGeometry      g;
      double               angle;
      const GeometryStatus status = dem::ellipse_ellipse_contact(
        ellipse_of(a), ellipse_of(b), no_angle, g, angle);
      ASSERT_TRUE(is_finite(g));
      if (r.overlap > 0.5 * b_min)
        {
          ++deep;
          EXPECT_EQ(status, GeometryStatus::too_deep) << i;
          continue;
        }
      (r.overlap > 0.0 ? contacts : gaps) += 1;
      if (status == GeometryStatus::separated)
        EXPECT_LT(r.overlap, 0.0);
      else
        {
          // Near the too_deep threshold the status may go either way.
          if (r.overlap < 0.49 * b_min)
            {
              EXPECT_EQ(status, GeometryStatus::ok) << i;
            }
          stats.add(g, r, b_min);
        }
    }
  stats.print("random pairs");
  std::printf("[ random pairs ] %d contacts, %d gaps, %d too deep\n",
              contacts,
              gaps,
              deep);
  stats.expect_within_tolerance();
}



// Nearly concentric pairs and centres inside the other body: too_deep, and
// every output finite (never NaN).
TEST(EllipseGeometry, TooDeepNeverNaN)
{
  Random random(11);
  for (int i = 0; i < 2000; ++i)
    {
      const Body   a = random_ellipse(random);
      Body         b = random_ellipse(random);
      const double offset =
        i < 100 ? 0.0 : std::pow(10.0, uniform(random, -16, -1));
      b.c = a.c + offset * dem::unit_vector(uniform(random, -pi, pi));
      ContactGeometry g;
      double          angle;
      for (const double warm : {no_angle, uniform(random, -10.0, 10.0)})
        {
          EXPECT_EQ(dem::ellipse_ellipse_contact(
                      ellipse_of(a), ellipse_of(b), warm, g, angle),
                    GeometryStatus::too_deep);
          EXPECT_TRUE(is_finite(g));
          EXPECT_TRUE(std::isfinite(angle));
          EXPECT_EQ(
            dem::ellipse_disk_contact(ellipse_of(a), b.c, b.b, warm, g, angle),
            GeometryStatus::too_deep);
          EXPECT_TRUE(is_finite(g));
          EXPECT_EQ(
            dem::ellipse_point_contact(ellipse_of(a), b.c, warm, g, angle),
            GeometryStatus::too_deep);
          EXPECT_TRUE(is_finite(g));
        }
    }
  // Identical ellipses and concentric circles.
  const Ellipse   e({1, 1}, 2.0, 1.0, 0.3);
  ContactGeometry g;
  double          angle;
  EXPECT_EQ(dem::ellipse_ellipse_contact(e, e, no_angle, g, angle),
            GeometryStatus::too_deep);
  EXPECT_TRUE(is_finite(g));
  const Ellipse c({1, 1}, 1.0, 1.0, 0.0);
  EXPECT_EQ(dem::ellipse_ellipse_contact(c, c, no_angle, g, angle),
            GeometryStatus::too_deep);
  EXPECT_TRUE(is_finite(g));
  EXPECT_STRNE(dem::to_string(GeometryStatus::too_deep), "");
}



// Mean time per call (printed, not asserted): warm-started calls after a
// typical DEM step (centres moved by 1e-5 b_min, orientations by 1e-5 rad)
// and cold calls.
TEST(EllipseGeometry, Timing)
{
  using Clock = std::chrono::steady_clock;
  Random random(12);
  for (const bool disk : {false, true})
    {
      constexpr int        n = 10000;
      std::vector<Ellipse> a(n), b(n);
      std::vector<double>  r(n), angle(n);
      for (int i = 0; i < n; ++i)
        {
          Body         x  = random_ellipse(random);
          const double rb = uniform(random, 0.2, 3.0);
          Body y = disk ? Body{{0, 0}, rb, rb, 0.0} : random_ellipse(random);
          const double b_min = min_semi_axis(x, y);
          place(x,
                y,
                dem::unit_vector(uniform(random, -pi, pi)),
                b_min * uniform(random, 1e-4, 0.05));
          ContactGeometry g;
          if (disk)
            dem::ellipse_disk_contact(
              ellipse_of(x), y.c, rb, no_angle, g, angle[i]);
          else
            dem::ellipse_ellipse_contact(
              ellipse_of(x), ellipse_of(y), no_angle, g, angle[i]);
          x.theta += uniform(random, -1e-5, 1e-5);
          y.theta += disk ? 0.0 : uniform(random, -1e-5, 1e-5);
          y.c +=
            1e-5 * b_min * Vec2{uniform(random, -1, 1), uniform(random, -1, 1)};
          a[i] = ellipse_of(x);
          b[i] = ellipse_of(y);
          r[i] = rb;
        }
      double     sum = 0.0;
      const auto run = [&](const bool warm, const int passes) {
        const auto start = Clock::now();
        for (int p = 0; p < passes; ++p)
          for (int i = 0; i < n; ++i)
            {
              ContactGeometry g;
              double          out;
              const double    w = warm ? angle[i] : no_angle;
              if (disk)
                dem::ellipse_disk_contact(a[i], b[i].center, r[i], w, g, out);
              else
                dem::ellipse_ellipse_contact(a[i], b[i], w, g, out);
              sum += g.overlap;
            }
        return std::chrono::duration<double, std::nano>(Clock::now() - start)
                 .count() /
               (double(n) * passes);
      };
      const double warm = run(true, 20);
      const double cold = run(false, 5);
      std::printf("[ timing ] ellipse-%s: warm-started %.0f ns/call, cold "
                  "%.0f ns/call (checksum %.3g)\n",
                  disk ? "disk" : "ellipse",
                  warm,
                  cold,
                  sum);
    }
}
