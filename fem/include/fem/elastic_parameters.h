#ifndef fem_elastic_parameters_h
#define fem_elastic_parameters_h

#include <map>

namespace fem
{
  /**
   * An isotropic linear elastic material (DESIGN.md §2.7). In 2D the body is
   * in plane strain: ε_zz = 0, σ_zz = λ (ε_xx + ε_yy).
   */
  struct ElasticMaterial
  {
    /// E in Pa.
    double young_modulus = 200e9;
    /// ν, dimensionless, in (−1, 0.5).
    double poisson_ratio = 0.3;
    /// ρ in kg/m³ (masses are per unit thickness, DESIGN.md §2).
    double density = 7850.;

    /// Lamé's λ = E ν / ((1+ν)(1−2ν)).
    double
    lame_lambda() const
    {
      return young_modulus * poisson_ratio /
             ((1. + poisson_ratio) * (1. - 2. * poisson_ratio));
    }

    /// Shear modulus μ = G = E / (2(1+ν)).
    double
    shear_modulus() const
    {
      return young_modulus / (2. * (1. + poisson_ratio));
    }

    /// Plane-strain modulus of a strip free at its sides, E / (1 − ν²).
    double
    plane_strain_modulus() const
    {
      return young_modulus / (1. - poisson_ratio * poisson_ratio);
    }

    /// P-wave (constrained) modulus λ + 2μ.
    double
    p_wave_modulus() const
    {
      return lame_lambda() + 2. * shear_modulus();
    }
  };

  /// How advance(dt) integrates in time.
  enum class TimeIntegration
  {
    /// Newmark, β = 1/4, γ = 1/2 (trapezoidal rule, DESIGN.md §2.7).
    newmark,
    /// K u = f each step; velocity = Δu/Δt, acceleration = 0.
    quasi_static
  };

  /**
   * What fem::ElasticBody needs besides the mesh. The material of a cell is
   * `materials.at(cell->material_id())`.
   */
  struct ElasticBodyParameters
  {
    std::map<unsigned int, ElasticMaterial> materials;
    /// Degree of the FE_Q displacement element (2: no locking at ν = 0.49).
    unsigned int degree = 2;
    /// Degree of the geometry mapping (1 for straight-sided cells).
    unsigned int mapping_degree = 1;
    /// Rayleigh damping C = α_M M + α_K K: α_M in 1/s, α_K in s.
    double          rayleigh_mass      = 0.;
    double          rayleigh_stiffness = 0.;
    TimeIntegration integration        = TimeIntegration::newmark;
  };
} // namespace fem

#endif
