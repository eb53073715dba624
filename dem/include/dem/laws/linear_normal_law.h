#ifndef dem_laws_linear_normal_law_h
#define dem_laws_linear_normal_law_h

#include <dem/contact_law.h>

namespace dem
{
  /**
   * Linear spring F_K = k_n δ (doc/design.md §2.3), for cross-checks with other
   * DEM codes. k_n is `linear normal stiffness`, or π E* / 4 of the pair when
   * that is 0.
   */
  struct LinearNormalLaw
  {
    static constexpr const char *name        = "linear";
    static constexpr const char *description = "linear spring F = k_n delta";

    static NormalResponse
    evaluate(const double overlap,
             const double /*radius_a*/,
             const double /*radius_b*/,
             const PairProperties &pair)
    {
      return {pair.linear_stiffness * overlap, pair.linear_stiffness};
    }

    static double
    elastic_energy(const double overlap,
                   const double /*radius_a*/,
                   const double /*radius_b*/,
                   const PairProperties &pair)
    {
      return 0.5 * pair.linear_stiffness * overlap * overlap;
    }

    static const char *
    check_pair(const PairProperties &, const bool)
    {
      return nullptr;
    }

    // A k_n of its own does not come from E: no Rayleigh limit then.
    static bool
    stiffness_from_young_modulus(const ContactParameters &parameters)
    {
      return !(parameters.linear_normal_stiffness > 0);
    }
  };
} // namespace dem

#endif
