#ifndef dem_laws_linear_normal_law_h
#define dem_laws_linear_normal_law_h

#include <dem/contact_law.h>

#include <cmath>
#include <limits>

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
    static constexpr const char *description = "spring F = k_n delta";

    static constexpr LawParameter parameters[] = {
      {"linear normal stiffness",
       0,
       0,
       std::numeric_limits<double>::max(),
       1e9,
       "k_n of the linear law in N/m per m of thickness (Pa); 0 means pi "
       "E*/4 of each pair. Only for linear."}};

    /// normal_constants[0] = k_n of the pair.
    static void
    prepare_pair(const LawValues &values, PairProperties &pair)
    {
      pair.normal_constants[0] =
        values[0] > 0 ? values[0] : 0.25 * M_PI * pair.effective_modulus;
    }

    static NormalResponse
    evaluate(const double overlap,
             const double /*radius_a*/,
             const double /*radius_b*/,
             const PairProperties &pair)
    {
      const double k_n = pair.normal_constants[0];
      return {k_n * overlap, k_n};
    }

    static double
    elastic_energy(const double overlap,
                   const double /*radius_a*/,
                   const double /*radius_b*/,
                   const PairProperties &pair)
    {
      return 0.5 * pair.normal_constants[0] * overlap * overlap;
    }

    static const char *
    check_pair(const PairProperties &, const bool)
    {
      return nullptr;
    }

    // A k_n of its own does not come from E: no Rayleigh limit then.
    static bool
    stiffness_from_young_modulus(const LawValues &values)
    {
      return !(values[0] > 0);
    }
  };
} // namespace dem

#endif
