#include <dem/time_step.h>

#include <cmath>

namespace dem
{
  double
  rayleigh_time_step(const double radius,
                     const double density,
                     const double shear_modulus,
                     const double poisson_ratio)
  {
    return M_PI * radius * std::sqrt(density / shear_modulus) /
           (0.1631 * poisson_ratio + 0.8766);
  }

  double
  spring_time_step(const double effective_mass, const double stiffness)
  {
    return 2.0 * std::sqrt(effective_mass / stiffness);
  }
} // namespace dem
