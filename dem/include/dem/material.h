#ifndef dem_material_h
#define dem_material_h

#include <string>
#include <vector>

namespace dem
{
  /**
   * The material of a particle or a boundary (doc/design.md §2.1).
   */
  struct Material
  {
    /// ρ in kg/m³.
    double density = 2650.0;
    /// E in Pa.
    double young_modulus = 7e10;
    /// ν, dimensionless.
    double poisson_ratio = 0.25;
    /// Coulomb friction coefficient μ.
    double friction = 0.5;
    /// Coefficient of restitution e in (0, 1].
    double restitution = 0.9;

    /// Shear modulus G = E / (2(1+ν)).
    double
    shear_modulus() const
    {
      return young_modulus / (2.0 * (1.0 + poisson_ratio));
    }

    /// Plane-strain compliance (1 − ν²)/E, the term of 1/E* (§2.3).
    double
    compliance() const
    {
      return (1.0 - poisson_ratio * poisson_ratio) / young_modulus;
    }
  };

  /// Throws dem::Error naming `where` if a value is out of its range.
  void
  validate(const Material &material, const std::string &where);
} // namespace dem

#endif
