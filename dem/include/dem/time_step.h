#ifndef dem_time_step_h
#define dem_time_step_h

namespace dem
{
  /**
   * Rayleigh time step of a particle of radius `radius` (doc/design.md §2.5,
   * paper eq. 7): Δt_R = π R sqrt(ρ/G) / (0.1631 ν + 0.8766).
   */
  double
  rayleigh_time_step(double radius,
                     double density,
                     double shear_modulus,
                     double poisson_ratio);

  /**
   * Spring limit of the central-difference scheme (§2.5): 2 sqrt(m* / K).
   */
  double
  spring_time_step(double effective_mass, double stiffness);
} // namespace dem

#endif
