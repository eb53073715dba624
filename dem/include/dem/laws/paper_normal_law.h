#ifndef dem_laws_paper_normal_law_h
#define dem_laws_paper_normal_law_h

#include <dem/contact_law.h>

#include <algorithm>

namespace dem
{
  /**
   * The seed paper's normal law (doc/design.md §2.3, paper eqs. 4–5): the
   * contact half-width b follows from the overlap through the chord geometry
   * δ = R1 − sqrt(R1² − b²) + R2 − sqrt(R2² − b²), then the 2D Hertz
   * relation F_K = π E* b² / (4 R*). For small δ, F_K ≈ (π E* / 2) δ.
   *
   * The chord relation is solved in closed form: with R1 the smaller radius
   * and κ2 = 1/R2 (0 for a flat body), t1 = R1 − sqrt(R1² − b²) is
   * t1 = δ (2 − δ κ2) / (2 (R1 κ2 + 1 − δ κ2)) and b² = t1 (2 R1 − t1).
   */
  struct PaperNormalLaw
  {
    static constexpr const char *name = "paper";
    static constexpr const char *description =
      "chord half-width + 2D Hertz, F = pi E* b^2/(4 R*) (paper eqs. 4-5)";

    static NormalResponse
    evaluate(const double          overlap,
             const double          radius_a,
             const double          radius_b,
             const PairProperties &pair)
    {
      const double r1      = std::min(radius_a, radius_b);
      const double kappa2  = 1.0 / std::max(radius_a, radius_b);
      const double num     = overlap * (2.0 - overlap * kappa2);
      const double inv_den = 0.5 / (r1 * kappa2 + 1.0 - overlap * kappa2);
      const double t1      = std::min(num * inv_den, r1);
      const double half_sq = t1 * (2.0 * r1 - t1); // b²
      // d t1/dδ = (dnum − t1 dden)/den with dnum = 2 − 2δκ2, dden = −2κ2.
      const double dt1 =
        (2.0 - 2.0 * overlap * kappa2 + 2.0 * t1 * kappa2) * inv_den;
      const double dhalf_sq = dt1 * (2.0 * r1 - 2.0 * t1);
      // π E* / (4 R*) with 1/R* = 1/R1 + 1/R2.
      const double scale =
        0.25 * M_PI * pair.effective_modulus * (1.0 / r1 + kappa2);
      return {scale * half_sq, scale * std::max(dhalf_sq, 0.0)};
    }

    static double
    elastic_energy(const double          overlap,
                   const double          radius_a,
                   const double          radius_b,
                   const PairProperties &pair)
    {
      return integrate_normal_force<PaperNormalLaw>(overlap,
                                                    radius_a,
                                                    radius_b,
                                                    pair);
    }

    /// Every pair is admissible.
    static const char *
    check_pair(const PairProperties &, const bool /*b_is_flat*/)
    {
      return nullptr;
    }
  };
} // namespace dem

#endif
