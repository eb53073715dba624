#ifndef dem_laws_restitution_damping_h
#define dem_laws_restitution_damping_h

#include <dem/contact_law.h>

#include <cmath>

namespace dem
{
  /**
   * Viscous normal damping from the restitution coefficient (doc/design.md
   * §2.3): F_C = −C_N v_n with C_N = 2 ζ sqrt(K m*), K the current tangent
   * stiffness and ζ = −ln e / sqrt(π² + ln² e).
   */
  struct RestitutionDamping
  {
    static constexpr const char *name = "restitution";
    static constexpr const char *description =
      "viscous, C = 2 zeta sqrt(K m*), zeta from the restitution";

    static double
    coefficient(const double          stiffness,
                const double          effective_mass,
                const PairProperties &pair)
    {
      return 2.0 * pair.damping_ratio * std::sqrt(stiffness * effective_mass);
    }
  };
} // namespace dem

#endif
