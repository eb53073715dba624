#include <dem/ellipse_geometry.h>
#include <dem/portable_math.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace dem
{
  namespace
  {
    constexpr double pi       = 3.14159265358979323846;
    constexpr double two_pi   = 2.0 * pi;
    constexpr double infinity = std::numeric_limits<double>::infinity();
    constexpr double nan      = std::numeric_limits<double>::quiet_NaN();
    constexpr double epsilon  = std::numeric_limits<double>::epsilon();

    /// Convergence in the normal angle (rad).
    constexpr double angle_tolerance = 1e-14;
    /// Grid of a cold start: samples per 2π are grid_factor · k^{3/2} for the
    /// larger aspect ratio k of the pair, within [min_grid, max_grid]. It
    /// keeps the bracketing minima of g apart (tested for k ≤ 5).
    constexpr double grid_factor = 8.0;
    constexpr int    min_grid    = 16;
    constexpr int    max_grid    = 256;
    /// Newton steps of a warm start before it falls back to bracketing.
    constexpr int max_warm_newton = 8;
    /// Iterations of the bracketed (Newton–bisection) refinement.
    constexpr int max_bracket_iterations = 100;

    /// The angle wrapped into [−π, π].
    inline double
    wrap_angle(const double angle)
    {
      return angle - two_pi * std::nearbyint(angle / two_pi);
    }

    /**
     * One body's share of g at the world normal n (doc/design.md §2.2): the
     * centred support w = h(n) − c·n, its φ-derivative w', the radius of
     * curvature R (for a support function w'' = R − w), and the body-frame
     * normal (cos ψ, sin ψ). The values at −n are the same w, w', R.
     */
    struct SupportTerms
    {
      double w;
      double dw;
      double radius;
      double cos_psi;
      double sin_psi;
    };

    /// An ellipse with the squares of its semi-axes precomputed.
    struct EllipseShape
    {
      explicit EllipseShape(const Ellipse &e)
        : center(e.center)
        , axis(e.axis)
        , a2(e.a * e.a)
        , b2(e.b * e.b)
        , a2b2(a2 * b2)
        , a2_minus_b2(a2 - b2)
      {}

      /// w = sqrt(a² cos²ψ + b² sin²ψ), w' = −(a² − b²) cos ψ sin ψ / w,
      /// R = a²b²/w³ (doc/verification.md §2).
      SupportTerms
      terms(const Vec2 &n) const
      {
        const double c       = dot(n, axis);
        const double s       = cross(axis, n);
        const double w       = std::sqrt(a2 * c * c + b2 * s * s);
        const double inverse = 1.0 / w;
        return {w,
                -a2_minus_b2 * c * s * inverse,
                a2b2 * inverse * inverse * inverse,
                c,
                s};
      }

      /// s(n) − c for the normal whose terms are given:
      /// R_θ (a² cos ψ, b² sin ψ) / w.
      Vec2
      offset(const SupportTerms &t) const
      {
        return (1.0 / t.w) *
               rotate({a2 * t.cos_psi, b2 * t.sin_psi}, axis.x, axis.y);
      }

      Vec2   center;
      Vec2   axis;
      double a2;
      double b2;
      double a2b2;
      double a2_minus_b2;
    };

    /// A disk (radius 0: a point): w = r, w' = 0, R = r.
    struct DiskShape
    {
      SupportTerms
      terms(const Vec2 &n) const
      {
        return {radius, 0.0, radius, n.x, n.y};
      }

      Vec2
      offset(const SupportTerms &t) const
      {
        return radius * Vec2{t.cos_psi, t.sin_psi};
      }

      Vec2   center;
      double radius;
    };

    /// g and its first two φ-derivatives at one normal angle.
    struct Sample
    {
      double       phi;
      Vec2         n;
      double       g;
      double       dg;
      double       d2g;
      SupportTerms a;
      SupportTerms b;
    };

    /**
     * g(φ) = w_A + w_B − d·n, g' = w_A' + w_B' − d·t, g'' = R_A + R_B − g
     * (doc/design.md §2.2, d = c_B − c_A, t = (−sin φ, cos φ)).
     */
    template <class ShapeB>
    struct PairFunction
    {
      Sample
      at(const double phi, const Vec2 &n) const
      {
        Sample s;
        s.phi = phi;
        s.n   = n;
        s.a   = body_a.terms(n);
        s.b   = body_b.terms(n);
        s.g   = s.a.w + s.b.w - dot(d, n);
        s.dg  = s.a.dw + s.b.dw - cross(n, d);
        s.d2g = s.a.radius + s.b.radius - s.g;
        return s;
      }

      Sample
      operator()(const double phi) const
      {
        return at(phi, {portable::cos(phi), portable::sin(phi)});
      }

      const EllipseShape &body_a;
      const ShapeB       &body_b;
      Vec2                d;
      /// |g'| below which g' is round-off: 8ε times the size of its terms.
      double gradient_noise;
    };

    /**
     * The sample `step` away from x. Small steps turn x.n by the Taylor
     * series of cos and sin (|step| ≤ 1e-3: truncation below 1e-21), which
     * spares std::cos and std::sin in the last Newton steps.
     */
    template <class F>
    Sample
    step_from(const F &f, const Sample &x, const double step)
    {
      if (!(std::abs(step) <= 1e-3))
        return f.at(x.phi + step,
                    rotate(x.n, portable::cos(step), portable::sin(step)));
      const double s2 = step * step;
      const double c  = 1.0 - s2 * (0.5 - s2 * (1.0 / 24.0));
      const double s  = step * (1.0 - s2 * (1.0 / 6.0 - s2 * (1.0 / 120.0)));
      return f.at(x.phi + step, rotate(x.n, c, s));
    }

    /**
     * Newton's method on g' safeguarded by bisection in a bracket with
     * g'(lo) < 0 < g'(hi), which always holds a local minimum of g; `x` is a
     * sample inside [lo, hi]. Converges to angle_tolerance in φ or to
     * round-off in g'.
     */
    template <class F>
    Sample
    refine_in_bracket(const F &f, double lo, double hi, Sample x)
    {
      double step_before = hi - lo;
      double step        = step_before;
      for (int i = 0; i < max_bracket_iterations; ++i)
        {
          if (std::abs(x.dg) <= f.gradient_noise)
            return x;
          if (x.dg < 0.0)
            lo = x.phi;
          else
            hi = x.phi;
          if (hi - lo <= angle_tolerance)
            return x;
          double next = x.phi - x.dg / x.d2g;
          if (!(x.d2g > 0.0) || !(next > lo && next < hi) ||
              std::abs(2.0 * (next - x.phi)) > std::abs(step_before))
            next = 0.5 * (lo + hi);
          step_before = step;
          step        = next - x.phi;
          if (std::abs(step) <= angle_tolerance)
            return x;
          x = step_from(f, x, step);
        }
      return x;
    }

    /**
     * Cold start (doc/design.md §2.2): sample g and g' on a grid of `n_grid`
     * angles that starts on the centre line (`first`), refine every grid
     * cell where g' changes sign from − to + and keep the lowest minimum.
     */
    template <class F>
    [[gnu::noinline]] Sample
    cold_solve(const F &f, const int n_grid, const Sample &first)
    {
      std::array<double, max_grid> g;
      std::array<double, max_grid> dg;
      const double                 h     = two_pi / n_grid;
      const double                 cos_h = portable::cos(h);
      const double                 sin_h = portable::sin(h);
      g[0]                               = first.g;
      dg[0]                              = first.dg;
      Vec2 n                             = first.n;
      for (int k = 1; k < n_grid; ++k)
        {
          n              = rotate(n, cos_h, sin_h);
          const Sample s = f.at(first.phi + k * h, n);
          g[k]           = s.g;
          dg[k]          = s.dg;
        }

      Sample best;
      bool   found = false;
      for (int k = 0; k < n_grid; ++k)
        {
          const int next = (k + 1 == n_grid) ? 0 : k + 1;
          if (dg[k] < 0.0 && dg[next] >= 0.0)
            {
              const double lo = first.phi + k * h;
              const double hi = lo + h;
              const Sample r =
                refine_in_bracket(f, lo, hi, f(g[k] <= g[next] ? lo : hi));
              if (!found || r.g < best.g)
                best = r;
              found = true;
            }
        }
      if (!found)
        {
          // g' never changes sign: g is constant to round-off (concentric
          // circles); any grid angle is a minimiser.
          const int k = static_cast<int>(
            std::min_element(g.begin(), g.begin() + n_grid) - g.begin());
          best = f(first.phi + k * h);
        }
      return best;
    }

    /**
     * Warm start (doc/design.md §2.2): Newton from the previous normal angle,
     * steps limited to one grid cell `h`. If g'' ≤ 0, a step is too long or
     * Newton is slow, walk downhill cell by cell to a sign change of g' and
     * refine there. Returns false if even that fails (then start cold).
     */
    template <class F>
    bool
    warm_solve(const F      &f,
               const Sample &start,
               const double  h,
               const double  tolerance,
               Sample       &x)
    {
      // φ is counted from the start (every move is a step_from()).
      x         = start;
      double lo = -infinity;
      double hi = infinity;
      for (int i = 0;; ++i)
        {
          if (std::abs(x.dg) <= f.gradient_noise)
            return true;
          if (x.dg < 0.0)
            lo = x.phi;
          else
            hi = x.phi;
          if (i == max_warm_newton || !(x.d2g > 0.0))
            break;
          const double step = -x.dg / x.d2g;
          if (std::abs(step) <= tolerance)
            return true;
          const double next = x.phi + step;
          if (std::abs(step) > h || !(next > lo && next < hi))
            break;
          x = step_from(f, x, step);
        }

      // Fallback: a bracket from the Newton steps, or a walk downhill.
      if (hi - lo <= h)
        {
          x = refine_in_bracket(f, lo, hi, x);
          return true;
        }
      const double direction = x.dg < 0.0 ? 1.0 : -1.0;
      const int    max_walk  = static_cast<int>(two_pi / h) + 1;
      for (int k = 0; k < max_walk; ++k)
        {
          const Sample y = step_from(f, x, direction * h);
          if (direction * y.dg >= 0.0)
            {
              const Sample &start = y.g <= x.g ? y : x;
              x = direction > 0.0 ? refine_in_bracket(f, x.phi, y.phi, start) :
                                    refine_in_bracket(f, y.phi, x.phi, start);
              return true;
            }
          if (y.g > x.g)
            return false;
          x = y;
        }
      return false;
    }

    /// Grid size of a cold start for the larger aspect ratio k of the pair.
    inline int
    grid_size(const double aspect)
    {
      const double n = grid_factor * aspect * std::sqrt(aspect);
      return n >= max_grid ? max_grid :
                             std::max(min_grid, static_cast<int>(std::ceil(n)));
    }

    /**
     * The common-normal solve for ellipse A and body B (an ellipse or a
     * disk), and the contact record it gives (doc/design.md §2.2).
     */
    /// How a warm start is used: the exact mode of the angle interface, or
    /// the fast mode of the stepper (warm_normal interface).
    struct WarmMode
    {
      /// A warm normal that is already a separating axis ends the call.
      bool early_out;
      /// Newton stops when its step falls below this (rad).
      double tolerance;
    };
    constexpr WarmMode exact_mode{false, angle_tolerance};
    /// The stepper's mode: an angle error of 1e-10 rad changes the overlap by
    /// ~R·1e-20 (g is stationary) and the force direction by 1e-10.
    constexpr WarmMode stepper_mode{true, 1e-10};

    template <class ShapeB>
    GeometryStatus
    common_normal_contact(const Ellipse   &a,
                          const ShapeB    &body_b,
                          const double     aspect,
                          const double     scale_b,
                          const double     min_semi_axis,
                          const bool       b_is_vertex,
                          const Vec2      &warm_normal,
                          const WarmMode  &mode,
                          ContactGeometry &out,
                          bool            &warm_kept)
    {
      const EllipseShape   body_a(a);
      const Vec2           d = body_b.center - a.center;
      PairFunction<ShapeB> f{body_a, body_b, d, 0.0};
      // A warm normal of length 2 is a separating axis from a cold start:
      // it serves the separation test only (no Newton from it).
      const double length_sq = norm_squared(warm_normal);
      const bool   axis_only = length_sq > 2.0;
      bool         warm      = length_sq > 0.0 && !axis_only;
      warm_kept              = false;
      Sample start;
      if (length_sq > 0.0)
        {
          start = f.at(0.0, axis_only ? 0.5 * warm_normal : warm_normal);
          if (mode.early_out && start.g < 0.0)
            {
              // The stored normal still separates the bodies: no contact,
              // and it stays. Only the overlap (an upper bound of −gap) is
              // valid in `out`.
              out.normal  = start.n;
              out.overlap = start.g;
              warm_kept   = true;
              return GeometryStatus::separated;
            }
          if (mode.early_out && warm && start.d2g > 0.0)
            {
              // Tracking: between two steps the minimiser moves by ~1e-6
              // rad, so one Newton step from the last normal is within
              // ~step² of it. Its result follows from the start's terms to
              // first order: g_min = g + g' step/2, and the support points
              // move by R t step (ds/dφ = R t for a support function).
              const double step = -start.dg / start.d2g;
              if (std::abs(step) <= tracking_step)
                {
                  const Vec2 t = perp(start.n);
                  out.normal   = rotate(start.n, 1.0 - 0.5 * step * step, step);
                  out.overlap  = start.g + 0.5 * start.dg * step;
                  const Vec2 offset_a =
                    body_a.offset(start.a) + (start.a.radius * step) * t;
                  const Vec2 offset_b =
                    body_b.offset(start.b) + (start.b.radius * step) * t;
                  out.point    = a.center + 0.5 * (offset_a + d - offset_b);
                  out.radius_a = start.a.radius;
                  out.radius_b = b_is_vertex ? infinity : start.b.radius;
                  warm_kept    = true;
                  return out.overlap > max_relative_overlap * min_semi_axis ?
                           GeometryStatus::too_deep :
                           GeometryStatus::ok;
                }
            }
        }

      const double aspect_a = std::max(a.a, a.b) / std::min(a.a, a.b);
      const double distance = norm(d);
      f.gradient_noise =
        8.0 * epsilon * (distance + std::max(a.a, a.b) * aspect_a + scale_b);
      const int    n_grid = grid_size(std::max(aspect, aspect_a));
      const double h      = two_pi / n_grid;

      Sample x;
      bool   separated = false;
      bool   warm_ok   = false;
      if (warm)
        {
          // The start's g' may lie below the now-known noise level.
          warm_ok = warm_solve(f, start, h, mode.tolerance, x);
        }
      if (!warm_ok)
        {
          const Sample centre_line =
            distance > 0.0 ?
              f.at(portable::atan2(d.y, d.x), (1.0 / distance) * d) :
              f.at(0.0, {1.0, 0.0});
          if (centre_line.g < 0.0 && !warm)
            {
              // A separating axis: no contact (§2.2 early-out).
              x         = centre_line;
              separated = true;
            }
          else
            x = cold_solve(f, n_grid, centre_line);
        }

      out.normal  = x.n;
      out.overlap = x.g;
      out.point =
        a.center + 0.5 * (body_a.offset(x.a) + d - body_b.offset(x.b));
      out.radius_a = x.a.radius;
      out.radius_b = b_is_vertex ? infinity : x.b.radius;
      if (separated)
        {
          // The stepper keeps the axis for its next separation test.
          if (mode.early_out)
            {
              out.normal = 2.0 * x.n;
              warm_kept  = true;
            }
          return GeometryStatus::separated;
        }
      warm_kept = true;
      return x.g > max_relative_overlap * min_semi_axis ?
               GeometryStatus::too_deep :
               GeometryStatus::ok;
    }

    /// Status of an analytic (circle) result.
    inline GeometryStatus
    status_of(const double overlap, const double min_semi_axis)
    {
      return overlap > max_relative_overlap * min_semi_axis ?
               GeometryStatus::too_deep :
               GeometryStatus::ok;
    }
  } // namespace



  Ellipse::Ellipse(const Vec2  &center,
                   const double a,
                   const double b,
                   const double theta)
    : center(center)
    , a(a)
    , b(b)
    , axis(unit_vector(theta))
  {}



  double
  Ellipse::orientation() const
  {
    return portable::atan2(axis.y, axis.x);
  }



  const char *
  to_string(const GeometryStatus status)
  {
    switch (status)
      {
        case GeometryStatus::ok:
          return "ok";
        case GeometryStatus::separated:
          return "separated";
        case GeometryStatus::too_deep:
          return "too deep (overlap above max_relative_overlap times the "
                 "smallest semi-axis: a centre inside the other body or "
                 "nearly concentric bodies)";
      }
    return "unknown";
  }



  double
  support(const Ellipse &ellipse, const Vec2 &n)
  {
    return dot(ellipse.center, n) + EllipseShape(ellipse).terms(n).w;
  }



  Vec2
  support_point(const Ellipse &ellipse, const Vec2 &n)
  {
    const EllipseShape shape(ellipse);
    return ellipse.center + shape.offset(shape.terms(n));
  }



  double
  curvature_radius(const Ellipse &ellipse, const Vec2 &n)
  {
    return EllipseShape(ellipse).terms(n).radius;
  }



  namespace
  {
    /// The three common-normal contacts with a warm normal and a mode.
    GeometryStatus
    ellipse_ellipse(const Ellipse   &a,
                    const Ellipse   &b,
                    const Vec2      &warm_normal,
                    const WarmMode  &mode,
                    ContactGeometry &out,
                    bool            &warm_kept)
    {
      const double min_semi_axis = std::min({a.a, a.b, b.a, b.b});
      if (a.a == a.b && b.a == b.b)
        {
          // Two circles: exactly the disk–disk result (§2.2).
          out       = disk_disk_contact(a.center, a.a, b.center, b.a);
          warm_kept = true;
          return status_of(out.overlap, min_semi_axis);
        }
      const double       aspect_b = std::max(b.a, b.b) / std::min(b.a, b.b);
      const EllipseShape shape_b(b);
      return common_normal_contact(a,
                                   shape_b,
                                   aspect_b,
                                   std::max(b.a, b.b) * aspect_b,
                                   min_semi_axis,
                                   false,
                                   warm_normal,
                                   mode,
                                   out,
                                   warm_kept);
    }

    GeometryStatus
    ellipse_disk(const Ellipse   &ellipse,
                 const Vec2      &center,
                 const double     radius,
                 const bool       vertex,
                 const Vec2      &warm_normal,
                 const WarmMode  &mode,
                 ContactGeometry &out,
                 bool            &warm_kept)
    {
      const double min_semi_axis = vertex ?
                                     std::min(ellipse.a, ellipse.b) :
                                     std::min({ellipse.a, ellipse.b, radius});
      if (ellipse.a == ellipse.b)
        {
          out = disk_disk_contact(ellipse.center, ellipse.a, center, radius);
          if (vertex)
            out.radius_b = infinity;
          warm_kept = true;
          return status_of(out.overlap, min_semi_axis);
        }
      return common_normal_contact(ellipse,
                                   DiskShape{center, radius},
                                   1.0,
                                   radius,
                                   min_semi_axis,
                                   vertex,
                                   warm_normal,
                                   mode,
                                   out,
                                   warm_kept);
    }

    /// The angle interface: exact mode, warm start and result as angles.
    template <typename Solve>
    GeometryStatus
    by_angle(const double warm_angle, double &normal_angle, Solve &&solve)
    {
      const Vec2 warm =
        std::isfinite(warm_angle) ?
          Vec2{portable::cos(warm_angle), portable::sin(warm_angle)} :
          Vec2{0.0, 0.0};
      ContactGeometry     *out    = nullptr;
      bool                 kept   = false;
      const GeometryStatus status = solve(warm, out, kept);
      normal_angle = kept ? portable::atan2(out->normal.y, out->normal.x) : nan;
      return status;
    }

    /// The warm-normal interface: the stepper's fast mode.
    inline void
    keep(const bool kept, const ContactGeometry &out, Vec2 &warm_normal)
    {
      warm_normal = kept ? out.normal : Vec2{0.0, 0.0};
    }
  } // namespace



  GeometryStatus
  ellipse_ellipse_contact(const Ellipse   &a,
                          const Ellipse   &b,
                          const double     warm_angle,
                          ContactGeometry &out,
                          double          &normal_angle)
  {
    return by_angle(warm_angle,
                    normal_angle,
                    [&](const Vec2 &w, ContactGeometry *&o, bool &kept) {
                      o = &out;
                      return ellipse_ellipse(a, b, w, exact_mode, out, kept);
                    });
  }



  GeometryStatus
  ellipse_ellipse_contact(const Ellipse   &a,
                          const Ellipse   &b,
                          Vec2            &warm_normal,
                          ContactGeometry &out)
  {
    bool                 kept;
    const GeometryStatus status =
      ellipse_ellipse(a, b, warm_normal, stepper_mode, out, kept);
    keep(kept, out, warm_normal);
    return status;
  }



  GeometryStatus
  ellipse_disk_contact(const Ellipse   &ellipse,
                       const Vec2      &center,
                       const double     radius,
                       const double     warm_angle,
                       ContactGeometry &out,
                       double          &normal_angle)
  {
    return by_angle(
      warm_angle,
      normal_angle,
      [&](const Vec2 &w, ContactGeometry *&o, bool &kept) {
        o = &out;
        return ellipse_disk(
          ellipse, center, radius, false, w, exact_mode, out, kept);
      });
  }



  GeometryStatus
  ellipse_disk_contact(const Ellipse   &ellipse,
                       const Vec2      &center,
                       const double     radius,
                       Vec2            &warm_normal,
                       ContactGeometry &out)
  {
    bool                 kept;
    const GeometryStatus status = ellipse_disk(
      ellipse, center, radius, false, warm_normal, stepper_mode, out, kept);
    keep(kept, out, warm_normal);
    return status;
  }



  GeometryStatus
  ellipse_point_contact(const Ellipse   &ellipse,
                        const Vec2      &point,
                        const double     warm_angle,
                        ContactGeometry &out,
                        double          &normal_angle)
  {
    return by_angle(warm_angle,
                    normal_angle,
                    [&](const Vec2 &w, ContactGeometry *&o, bool &kept) {
                      o = &out;
                      return ellipse_disk(
                        ellipse, point, 0.0, true, w, exact_mode, out, kept);
                    });
  }



  GeometryStatus
  ellipse_point_contact(const Ellipse   &ellipse,
                        const Vec2      &point,
                        Vec2            &warm_normal,
                        ContactGeometry &out)
  {
    bool                 kept;
    const GeometryStatus status = ellipse_disk(
      ellipse, point, 0.0, true, warm_normal, stepper_mode, out, kept);
    keep(kept, out, warm_normal);
    return status;
  }



  GeometryStatus
  ellipse_segment_contact(const Ellipse   &ellipse,
                          const Vec2      &p0,
                          const Vec2      &p1,
                          ContactGeometry &out,
                          double          &line_parameter)
  {
    const Vec2   e      = p1 - p0;
    const double length = norm(e);
    if (!(length > 0.0))
      {
        line_parameter = 0.0;
        double angle;
        return ellipse_point_contact(ellipse, p0, nan, out, angle);
      }
    // The line normal m towards the centre; the deepest point s = s_E(−m).
    Vec2         m        = (1.0 / length) * perp(e);
    const Vec2   r        = ellipse.center - p0;
    const double distance = dot(r, m);
    if (distance < 0.0)
      m = -m;
    const EllipseShape shape(ellipse);
    const SupportTerms t       = shape.terms(m);
    const Vec2         offset  = shape.offset(t); // s_E(m) − c = −(s − c)
    const double       overlap = t.w - std::abs(distance);

    out.normal     = -m;
    out.overlap    = overlap;
    out.point      = ellipse.center - offset + (0.5 * overlap) * m;
    out.radius_a   = t.radius;
    out.radius_b   = infinity;
    line_parameter = dot(r - offset, e) / (length * length);
    return status_of(overlap, std::min(ellipse.a, ellipse.b));
  }
} // namespace dem
