#ifndef dem_laws_linear_coulomb_tangential_h
#define dem_laws_linear_coulomb_tangential_h

#include <dem/contact_law.h>

#include <cmath>

namespace dem
{
  /**
   * Tangential spring with history, dashpot and Coulomb cap (doc/design.md
   * §2.4, Cundall & Strack): ξ += v_t Δt, F_t = −k_t ξ − η_t v_t with k_t = α K
   * and η_t = 2 ζ sqrt(k_t m*) = sqrt(α) C_N; if |F_t| > μ F_N the force is
   * capped and ξ reset so that the spring alone gives the capped force less the
   * dashpot, ξ = −(F_t + η_t v_t)/k_t.
   */
  struct LinearCoulombTangential
  {
    static constexpr const char *name = "linear_coulomb";
    static constexpr const char *description =
      "spring k_t = ratio * K with history, dashpot, Coulomb cap";

    /// Returns F_t (force on body b along t = ẑ × n) and updates ξ;
    /// `normal_damping` is the normal dashpot coefficient C_N of the contact.
    static double
    force(double               &displacement,
          const double          tangential_velocity,
          const double          dt,
          const double          normal_force,
          const double          normal_stiffness,
          const double          normal_damping,
          const PairProperties &pair)
    {
      displacement += tangential_velocity * dt;
      const double stiffness = pair.tangential_ratio * normal_stiffness;
      const double dashpot   = pair.sqrt_tangential_ratio * normal_damping;
      double f = -stiffness * displacement - dashpot * tangential_velocity;
      const double limit = pair.friction * normal_force;
      if (std::abs(f) > limit)
        {
          f            = std::copysign(limit, f);
          displacement = stiffness > 0 ?
                           -(f + dashpot * tangential_velocity) / stiffness :
                           0;
        }
      return f;
    }

    static double
    elastic_energy(const double          displacement,
                   const double          normal_stiffness,
                   const PairProperties &pair)
    {
      return 0.5 * pair.tangential_ratio * normal_stiffness * displacement *
             displacement;
    }
  };
} // namespace dem

#endif
