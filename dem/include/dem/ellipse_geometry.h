#ifndef dem_ellipse_geometry_h
#define dem_ellipse_geometry_h

#include <dem/contact_geometry.h>
#include <dem/vec2.h>

#include <cmath>

namespace dem
{
  /**
   * An elliptical disk (doc/design.md §2.1): centre, semi-axes a ≥ b > 0 and
   * the unit vector of the major axis, (cos θ, sin θ). The axis is stored
   * instead of θ so that the contact loop does not recompute cos θ and sin θ
   * for every pair; build it with the constructor from θ. The formulas below
   * hold for any a, b > 0 (a < b is an ellipse turned by 90°).
   */
  struct Ellipse
  {
    /// The unit circle at the origin.
    Ellipse() = default;

    /// The ellipse with centre `center`, semi-axes `a`, `b` and orientation
    /// `theta` (angle of the major axis from x).
    Ellipse(const Vec2 &center, double a, double b, double theta);

    /// The orientation θ of the major axis, in (−π, π].
    double
    orientation() const;

    Vec2   center;
    double a = 1.0;
    double b = 1.0;
    /// Unit vector of the major axis, (cos θ, sin θ).
    Vec2 axis = {1.0, 0.0};
  };

  /**
   * Outcome of a contact-geometry computation. Every output is finite whatever
   * the status; the caller throws a dem::Error on `too_deep` (to_string()
   * names the status for the message).
   */
  enum class GeometryStatus
  {
    /// Full solve: ContactGeometry::overlap is the signed distance (δ > 0 in
    /// contact, δ < 0 the exact gap).
    ok,
    /// Early-out of a new contact: the centre line is a separating axis, so
    /// there is no contact. The overlap is then only an upper bound of the
    /// (negative) signed distance (the gap is at least −overlap), the normal
    /// is the centre line, and the returned normal angle is NaN (the next call
    /// starts cold).
    separated,
    /// The overlap exceeds max_relative_overlap times the smallest semi-axis
    /// (or radius): the geometry no longer describes a contact. This also
    /// covers a centre inside the other body and nearly concentric pairs,
    /// whose overlap is at least the other body's minor semi-axis.
    too_deep
  };

  /// The name of a status, for error messages.
  const char *
  to_string(GeometryStatus status);

  /**
   * Largest overlap accepted as a contact, as a fraction of the smallest
   * semi-axis (or disk radius) of the pair (doc/design.md §2.2); beyond it the
   * status is GeometryStatus::too_deep.
   */
  constexpr double max_relative_overlap = 0.5;

  /**
   * Support function h(n) = c·n + sqrt(a² n'_x² + b² n'_y²) of the ellipse,
   * with n' the unit vector `n` in the body frame
   * (doc/verification.md §2).
   */
  double
  support(const Ellipse &ellipse, const Vec2 &n);

  /**
   * Support point s(φ) = c + R_θ (a² cos φ, b² sin φ) / sqrt(a² cos²φ + b²
   * sin²φ): the boundary point whose outward unit normal is `n` (φ its
   * body-frame angle).
   */
  Vec2
  support_point(const Ellipse &ellipse, const Vec2 &n);

  /**
   * Radius of curvature R(φ) = a²b² / (a² cos²φ + b² sin²φ)^{3/2} at the
   * boundary point whose outward unit normal is `n` (doc/design.md §2.2): b²/a
   * at the tips, a²/b on the flanks.
   */
  double
  curvature_radius(const Ellipse &ellipse, const Vec2 &n);

  /**
   * Ellipse–ellipse contact by the common-normal (support-function) method
   * (doc/design.md §2.2): δ = min over φ of g(φ) = h_A(n) + h_B(−n) − (c_B −
   * c_A)·n, n = (cos φ, sin φ) from A to B. At the minimiser the support
   * points p_A = s_A(n), p_B = s_B(−n) share the normal n; the result is
   * normal n, overlap (p_A − p_B)·n, point ½(p_A + p_B), radius_a = R_A(n),
   * radius_b = R_B(−n).
   *
   * @param warm_angle The normal angle returned by the previous call for this
   *   pair, or NaN for a new contact. Warm: safeguarded Newton from it, which
   *   follows the local minimum of g continuously (the normal does not jump
   *   between the minima a deep pair of elongated ellipses may have). Cold: a
   *   separating-axis test along the centre line, then a grid over φ fine
   *   enough for the aspect ratios, then every bracketed minimum refined;
   *   the global minimum wins. Both converge to 1e-14 in φ or to round-off
   *   in g'.
   * @param out The contact geometry (finite whatever the status).
   * @param normal_angle The angle of out.normal, to pass back as warm_angle
   *   next time (NaN after GeometryStatus::separated).
   *
   * Two circles (a = b for both) give disk_disk_contact() exactly.
   */
  GeometryStatus
  ellipse_ellipse_contact(const Ellipse   &a,
                          const Ellipse   &b,
                          double           warm_angle,
                          ContactGeometry &out,
                          double          &normal_angle);

  /**
   * The same as the function above for the stepper: the warm start is the
   * last normal itself (zero: a new contact), updated in place, so that no
   * trigonometric function is evaluated in the common case. Two differences
   * make it fast: a warm normal that still separates the bodies ends the
   * call at once (status `separated`, the normal kept), and Newton stops
   * when its step is below 1e-10 rad (the overlap then errs by ~R·1e-20, the
   * force direction by 1e-10).
   */
  GeometryStatus
  ellipse_ellipse_contact(const Ellipse   &a,
                          const Ellipse   &b,
                          Vec2            &warm_normal,
                          ContactGeometry &out);

  /**
   * Ellipse–disk contact: the common-normal method of
   * ellipse_ellipse_contact() with h_disk(n) = c·n + r. The normal points
   * from the ellipse to the disk; radius_b = r. A circular ellipse gives
   * disk_disk_contact() exactly. Parameters as for ellipse_ellipse_contact();
   * too_deep uses min(b, r). Use ellipse_point_contact() for r = 0.
   */
  GeometryStatus
  ellipse_disk_contact(const Ellipse   &ellipse,
                       const Vec2      &center,
                       double           radius,
                       double           warm_angle,
                       ContactGeometry &out,
                       double          &normal_angle);

  /// The stepper's form, as for ellipse_ellipse_contact().
  GeometryStatus
  ellipse_disk_contact(const Ellipse   &ellipse,
                       const Vec2      &center,
                       double           radius,
                       Vec2            &warm_normal,
                       ContactGeometry &out);

  /**
   * Ellipse against a point (a boundary vertex, doc/design.md §2.2): the disk
   * of radius 0, i.e. the signed distance of the point inside the ellipse. The
   * normal points from the ellipse to the point, the contact point is the
   * midpoint of the point and the ellipse's support point, radius_b = +inf
   * (the vertex counts as flat in the contact law). too_deep uses b.
   * Parameters as for ellipse_ellipse_contact().
   */
  GeometryStatus
  ellipse_point_contact(const Ellipse   &ellipse,
                        const Vec2      &point,
                        double           warm_angle,
                        ContactGeometry &out,
                        double          &normal_angle);

  /// The stepper's form, as for ellipse_ellipse_contact().
  GeometryStatus
  ellipse_point_contact(const Ellipse   &ellipse,
                        const Vec2      &point,
                        Vec2            &warm_normal,
                        ContactGeometry &out);

  /**
   * Ellipse against the line through the boundary segment p0→p1 (doc/design.md
   * §2.2; doc/verification.md §2.6). With m the line's unit
   * normal towards the ellipse centre and s = s_E(−m): overlap
   * δ = −(s − p0)·m, normal −m (ellipse to wall), contact point the midpoint
   * of s and its projection s + δ m onto the line, radius_a = R_E(−m),
   * radius_b = +inf. Closed form, no iteration.
   *
   * @param line_parameter The parameter t ∈ ℝ of the projected point along
   *   p0→p1 (0 at p0, 1 at p1); the caller decides interior (0 ≤ t ≤ 1) or
   *   vertex contact (then ellipse_point_contact()).
   *
   * A segment of zero length is treated as the point p0 (t = 0). A centre on
   * the line takes m = perp(p1 − p0)/|p1 − p0| (and is too_deep anyway).
   */
  GeometryStatus
  ellipse_segment_contact(const Ellipse   &ellipse,
                          const Vec2      &p0,
                          const Vec2      &p1,
                          ContactGeometry &out,
                          double          &line_parameter);

  /**
   * Newton steps of the common-normal method below this (rad) are taken to
   * first order by the stepper (the error, ~step², stays below 1e-12 rad).
   */
  constexpr double tracking_step = 1e-6;

  /// A body of the stepper's tracking step: semi-axes and unit major axis
  /// (a disk: a = b = r, any axis; or a RoundBody).
  struct TrackedBody
  {
    double a, b, axis_x, axis_y;
  };

  /// A disk in the stepper's tracking step: w = r, w' = 0, R = r and the
  /// support point c + r n exactly, where a TrackedBody with a = b = r has
  /// them to rounding, at the cost of a square root, a division and the
  /// axis (doc/design.md §2.2).
  struct RoundBody
  {
    double r;
  };

  /// One body's terms of the common-normal method at the unit normal n:
  /// w(n), w'(n), R(n) and the support point minus the centre, in the world
  /// frame (doc/verification.md §2).
  struct BodyTerms
  {
    double w, dw, radius, support_x, support_y;
  };

  /// With ψ the angle of n in the body's frame: w = sqrt(a² cos²ψ + b² sin²ψ),
  /// w' = −(a² − b²) cos ψ sin ψ / w, R = a²b²/w³, and the support point
  /// R_θ (a² cos ψ, b² sin ψ) / w.
  [[gnu::always_inline]] inline BodyTerms
  body_terms(const double nx, const double ny, const TrackedBody &A)
  {
    const double cos_a = nx * A.axis_x + ny * A.axis_y;
    const double sin_a = A.axis_x * ny - A.axis_y * nx;
    const double a2    = A.a * A.a;
    const double b2    = A.b * A.b;
    const double w     = std::sqrt(a2 * cos_a * cos_a + b2 * sin_a * sin_a);
    const double inv   = 1.0 / w;
    const double px    = a2 * cos_a * inv;
    const double py    = b2 * sin_a * inv;
    return {w,
            -(a2 - b2) * cos_a * sin_a * inv,
            a2 * b2 * inv * inv * inv,
            A.axis_x * px - A.axis_y * py,
            A.axis_y * px + A.axis_x * py};
  }

  /// A disk's terms: w = R = r, w' = 0, the support point r n.
  [[gnu::always_inline]] inline BodyTerms
  body_terms(const double nx, const double ny, const RoundBody &A)
  {
    return {A.r, 0.0, A.r, A.r * nx, A.r * ny};
  }

  /**
   * g, g', g'' of the common-normal method (doc/design.md §2.2) at the unit
   * normal n for the bodies A and B (each a TrackedBody or a RoundBody),
   * d = c_B − c_A: g = w_A + w_B − d·n, g' = w_A' + w_B' − d·t,
   * g'' = R_A + R_B − g, t = (−n_y, n_x).
   */
  struct CommonNormalTerms
  {
    template <typename BodyA, typename BodyB>
    [[gnu::always_inline]] CommonNormalTerms(const double nx,
                                             const double ny,
                                             const double dx,
                                             const double dy,
                                             const BodyA &A,
                                             const BodyB &B)
      : nx(nx)
      , ny(ny)
      , a(body_terms(nx, ny, A))
      , b(body_terms(nx, ny, B))
    {
      g   = a.w + b.w - (dx * nx + dy * ny);
      dg  = a.dw + b.dw - (nx * dy - ny * dx);
      d2g = a.radius + b.radius - g;
    }

    double    nx, ny;
    BodyTerms a, b;
    double    g, dg, d2g;
  };

  /// The outcome of track_warm_normal() and track_warm_normal_once(); the
  /// contact is relative to c_A.
  struct TrackedNormal
  {
    /// g(n) < 0: the warm normal still separates the bodies.
    bool separated;
    /// The Newton steps reach the minimum: the geometry below is the
    /// stepper's result.
    bool tracked;
    /// The unit normal, from A to B.
    double normal_x, normal_y;
    double overlap;
    /// The contact point minus c_A.
    double offset_x, offset_y;
    double radius_a, radius_b;
  };

  /**
   * The geometry of the tracking step from the terms `x` at a normal and a
   * last Newton step `step` from it, of at most tracking_step and taken to
   * first order: the overlap is g + g's/2, the support points move by R t s
   * (ds/dφ = R t for a support function), and the normal turns by s. The
   * flags are the caller's. Always inlined, as the callers.
   */
  [[gnu::always_inline]] inline TrackedNormal
  tracked_geometry(const CommonNormalTerms &x,
                   const double             step,
                   const double             dx,
                   const double             dy)
  {
    TrackedNormal out;
    out.separated  = false;
    out.tracked    = false;
    const double c = 1.0 - 0.5 * step * step;
    out.normal_x   = c * x.nx - step * x.ny;
    out.normal_y   = step * x.nx + c * x.ny;
    out.overlap    = x.g + 0.5 * x.dg * step;
    // The support points moved along t by R s.
    const double ta        = x.a.radius * step;
    const double tb        = x.b.radius * step;
    const double offset_ax = x.a.support_x - ta * x.ny;
    const double offset_ay = x.a.support_y + ta * x.nx;
    const double offset_bx = x.b.support_x - tb * x.ny;
    const double offset_by = x.b.support_y + tb * x.nx;
    out.offset_x           = 0.5 * (offset_ax + dx - offset_bx);
    out.offset_y           = 0.5 * (offset_ay + dy - offset_by);
    out.radius_a           = x.a.radius;
    out.radius_b           = x.b.radius;
    return out;
  }

  /**
   * The stepper's tracking of the common-normal minimum (doc/design.md
   * §2.2) for the bodies A and B (as in CommonNormalTerms) from the warm
   * unit normal n of the last step, with one evaluation of the terms: the
   * Newton step s on g' from n must be at most tracking_step and is taken
   * to first order (tracked_geometry()). `turning` marks a pair whose step
   * is longer, up to 1e-3 rad, which track_warm_normal() may still cover.
   * Branch-free, inline and on scalars, so that the stepper's pair loop
   * vectorises over pairs. Always inlined: a call would keep the loop
   * scalar.
   */
  template <typename BodyA, typename BodyB>
  [[gnu::always_inline]] inline TrackedNormal
  track_warm_normal_once(const double nx,
                         const double ny,
                         const double dx,
                         const double dy,
                         const BodyA &A,
                         const BodyB &B,
                         bool        &turning)
  {
    const CommonNormalTerms start(nx, ny, dx, dy, A, B);
    const double            step = -start.dg / start.d2g;
    TrackedNormal           out  = tracked_geometry(start, step, dx, dy);
    out.separated                = start.g < 0.0;
    // `&`, not `&&`: every comparison runs, so the loop has no branch (a
    // comparison that may run or not keeps GCC from vectorising).
    const bool converging = !out.separated & (start.d2g > 0.0);
    out.tracked           = converging & (std::abs(step) <= tracking_step);
    turning =
      converging & (std::abs(step) > tracking_step) & (std::abs(step) <= 1e-3);
    return out;
  }

  /**
   * The tracking for a normal that turns faster than tracking_step a step
   * (track_warm_normal_once() marks it `turning`): a Newton step on g' from
   * n, of at most 1e-3 rad (the normal turned by the Taylor series of cos
   * and sin), then the terms at the new normal give a second step, which
   * must be at most tracking_step and is taken to first order
   * (tracked_geometry()). Newton converges quadratically, so this covers
   * normals that turn by up to ~1e-4 rad a step. A pair with neither flag
   * set takes the full solve (ellipse_ellipse_contact(),
   * ellipse_disk_contact()).
   */
  template <typename BodyA, typename BodyB>
  [[gnu::always_inline]] inline TrackedNormal
  track_warm_normal(const double nx,
                    const double ny,
                    const double dx,
                    const double dy,
                    const BodyA &A,
                    const BodyB &B)
  {
    const CommonNormalTerms start(nx, ny, dx, dy, A, B);
    const double            first = -start.dg / start.d2g;
    const double            f2    = first * first;
    // cos and sin of the first step (|step| ≤ 1e-3: truncation below 1e-21).
    const double c1 = 1.0 - f2 * (0.5 - f2 * (1.0 / 24.0));
    const double s1 = first * (1.0 - f2 * (1.0 / 6.0 - f2 * (1.0 / 120.0)));
    const CommonNormalTerms x(
      c1 * nx - s1 * ny, s1 * nx + c1 * ny, dx, dy, A, B);
    const double  step = -x.dg / x.d2g;
    TrackedNormal out  = tracked_geometry(x, step, dx, dy);
    out.separated      = start.g < 0.0;
    out.tracked        = !out.separated & (start.d2g > 0.0) &
                  (std::abs(first) <= 1e-3) & (x.d2g > 0.0) &
                  (std::abs(step) <= tracking_step);
    return out;
  }

  /**
   * track_warm_normal_once() and track_warm_normal() in one, for a block of
   * pairs of which many turn: each pair gets the bits of the form its first
   * step calls for (the one step up to tracking_step, else the two), and
   * `turning` as from track_warm_normal_once(). Branch-free, so that it
   * vectorises; it costs the two evaluations for every pair.
   */
  template <typename BodyA, typename BodyB>
  [[gnu::always_inline]] inline TrackedNormal
  track_warm_normal_either(const double nx,
                           const double ny,
                           const double dx,
                           const double dy,
                           const BodyA &A,
                           const BodyB &B,
                           bool        &turning)
  {
    const CommonNormalTerms start(nx, ny, dx, dy, A, B);
    const double            first = -start.dg / start.d2g;
    const double            f2    = first * first;
    // As in track_warm_normal().
    const double c1 = 1.0 - f2 * (0.5 - f2 * (1.0 / 24.0));
    const double s1 = first * (1.0 - f2 * (1.0 / 6.0 - f2 * (1.0 / 120.0)));
    const CommonNormalTerms x(
      c1 * nx - s1 * ny, s1 * nx + c1 * ny, dx, dy, A, B);
    const double        step  = -x.dg / x.d2g;
    const bool          small = std::abs(first) <= tracking_step;
    const TrackedNormal once  = tracked_geometry(start, first, dx, dy);
    const TrackedNormal twice = tracked_geometry(x, step, dx, dy);
    TrackedNormal       out;
    out.separated         = start.g < 0.0;
    const bool converging = !out.separated & (start.d2g > 0.0);
    const bool in_reach   = std::abs(first) <= 1e-3;
    turning               = converging & !small & in_reach;
    out.tracked =
      converging &
      (small | (in_reach & (x.d2g > 0.0) & (std::abs(step) <= tracking_step)));
    out.normal_x = small ? once.normal_x : twice.normal_x;
    out.normal_y = small ? once.normal_y : twice.normal_y;
    out.overlap  = small ? once.overlap : twice.overlap;
    out.offset_x = small ? once.offset_x : twice.offset_x;
    out.offset_y = small ? once.offset_y : twice.offset_y;
    out.radius_a = small ? once.radius_a : twice.radius_a;
    out.radius_b = small ? once.radius_b : twice.radius_b;
    return out;
  }
} // namespace dem

#endif
