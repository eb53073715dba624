#ifndef dem_laws_hertz_line_normal_law_h
#define dem_laws_hertz_line_normal_law_h

#include <dem/contact_law.h>
#include <dem/portable_math.h>

#include <cmath>

namespace dem
{
  /**
   * Johnson's approach of two parallel cylinders inverted exactly
   * (doc/design.md §2.3, doc/verification.md §1):
   * with x = F/(π E*), R_g = R1^w1 R2^w2 and c = 4 R_g²/R*,
   * δ = x (ln(c/x) − 1), i.e. F = π E* c exp(W₋₁(−e δ/c) − 1).
   *
   * Solved for y = ln(c/x) > 2 by Newton on y − ln(y − 1) = ln(c/δ) (a
   * convex function, so the iteration converges monotonically after the
   * first step). Tangent stiffness π E* / (y − 2); energy π E* x² (y/2 − 3/4).
   * Valid for δ < c/e², about R.
   */
  struct HertzLineNormalLaw
  {
    static constexpr const char *name = "hertz_line";
    static constexpr const char *description =
      "Johnson's cylinder approach inverted exactly (Lambert W_-1)";

    /// y = ln(c/x) for the overlap δ; c as above.
    static double
    log_ratio(const double overlap, const double c)
    {
      const double l = portable::log(c / overlap);
      if (!(l > 2.0))
        return 2.0; // δ ≥ c/e²: beyond the law's range, stiffest point
      double y = l + portable::log(l);
      for (int iteration = 0; iteration < 30; ++iteration)
        {
          const double h    = y - portable::log(y - 1.0) - l;
          const double step = h * (y - 1.0) / (y - 2.0);
          y -= step;
          if (std::abs(step) <= 1e-15 * y)
            break;
        }
      return y;
    }

    static double
    length_scale(const double          radius_a,
                 const double          radius_b,
                 const PairProperties &pair)
    {
      // pow(∞, 0) = 1: a rigid flat boundary drops out of R_g.
      const double r_g =
        portable::pow(radius_a, pair.weight_a) *
        (pair.weight_b > 0 ? portable::pow(radius_b, pair.weight_b) : 1.0);
      return 4.0 * r_g * r_g * (1.0 / radius_a + 1.0 / radius_b);
    }

    static NormalResponse
    evaluate(const double          overlap,
             const double          radius_a,
             const double          radius_b,
             const PairProperties &pair)
    {
      if (overlap <= 0)
        return {0, 0};
      const double c = length_scale(radius_a, radius_b, pair);
      const double y = log_ratio(overlap, c);
      const double x = c * portable::exp(-y);
      return {M_PI * pair.effective_modulus * x,
              M_PI * pair.effective_modulus / std::max(y - 2.0, 1e-12)};
    }

    static double
    elastic_energy(const double          overlap,
                   const double          radius_a,
                   const double          radius_b,
                   const PairProperties &pair)
    {
      if (overlap <= 0)
        return 0;
      const double c = length_scale(radius_a, radius_b, pair);
      const double y = log_ratio(overlap, c);
      const double x = c * portable::exp(-y);
      return M_PI * pair.effective_modulus * x * x * (0.5 * y - 0.75);
    }

    /// A flat elastic body makes ln(4 R2/b) diverge: the law is undefined.
    static const char *
    check_pair(const PairProperties &pair, const bool b_is_flat)
    {
      if (b_is_flat && !pair.b_is_rigid)
        return "the hertz_line law is undefined against a flat boundary with "
               "finite Young's modulus (Johnson's ln(4R/b) diverges); use "
               "normal law = paper or linear, or a rigid boundary";
      return nullptr;
    }
  };
} // namespace dem

#endif
