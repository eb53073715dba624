#ifndef dem_ellipse_geometry_h
#define dem_ellipse_geometry_h

#include <dem/contact_geometry.h>
#include <dem/vec2.h>

namespace dem
{
  /**
   * An elliptical disk (DESIGN.md §2.1): centre, semi-axes a ≥ b > 0 and the
   * unit vector of the major axis, (cos θ, sin θ). The axis is stored instead
   * of θ so that the contact loop does not recompute cos θ and sin θ for every
   * pair; build it with the constructor from θ. The formulas below hold for
   * any a, b > 0 (a < b is an ellipse turned by 90°).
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
   * semi-axis (or disk radius) of the pair (DESIGN.md §2.2); beyond it the
   * status is GeometryStatus::too_deep.
   */
  constexpr double max_relative_overlap = 0.5;

  /**
   * Support function h(n) = c·n + sqrt(a² n'_x² + b² n'_y²) of the ellipse,
   * with n' the unit vector `n` in the body frame
   * (reference/contact-and-verification.md §2).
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
   * boundary point whose outward unit normal is `n` (DESIGN.md §2.2): b²/a at
   * the tips, a²/b on the flanks.
   */
  double
  curvature_radius(const Ellipse &ellipse, const Vec2 &n);

  /**
   * Ellipse–ellipse contact by the common-normal (support-function) method
   * (DESIGN.md §2.2): δ = min over φ of g(φ) = h_A(n) + h_B(−n) − (c_B −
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
   * Ellipse against a point (a boundary vertex, DESIGN.md §2.2): the disk of
   * radius 0, i.e. the signed distance of the point inside the ellipse. The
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
   * Ellipse against the line through the boundary segment p0→p1 (DESIGN.md
   * §2.2; reference/contact-and-verification.md §2.6). With m the line's unit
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
} // namespace dem

#endif
