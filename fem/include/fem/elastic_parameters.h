#ifndef fem_elastic_parameters_h
#define fem_elastic_parameters_h

#include <map>
#include <set>

namespace fem
{
  /**
   * An isotropic linear elastic material (doc/design.md §2.7). In 2D the body
   * is in plane strain: ε_zz = 0, σ_zz = λ (ε_xx + ε_yy).
   */
  struct ElasticMaterial
  {
    /// E in Pa.
    double young_modulus = 200e9;
    /// ν, dimensionless, in (−1, 0.5).
    double poisson_ratio = 0.3;
    /// ρ in kg/m³ (masses are per unit thickness, doc/design.md §2).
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

  /**
   * How a point at fraction t of segment k of a boundary polyline is tied
   * to the polyline's nodes (point loads and point springs, doc/design.md
   * §2.8).
   */
  enum class PointInterpolation
  {
    /// N_a(ξ) of the face element, ξ the point's reference coordinate: the
    /// consistent nodal loads of the FE displacement field.
    shape_functions,
    /// 1 − t and t on the segment's two end points: the consistent nodal
    /// loads of the piecewise-linear polyline through the nodes (the
    /// boundary a DEM sees).
    segment
  };

  /// How advance(dt) integrates in time.
  enum class TimeIntegration
  {
    /// Newmark, β = 1/4, γ = 1/2 (trapezoidal rule, doc/design.md §2.7).
    newmark,
    /// K u = f each step; velocity = Δu/Δt, acceleration = 0.
    quasi_static
  };

  /**
   * What the loads of a Newmark step stand for (doc/design.md §2.7–2.8).
   */
  enum class LoadTiming
  {
    /// The load at the end of the step, f_{n+1}: the trapezoidal rule
    /// (β = 1/4, γ = 1/2) then works with (f_n + f_{n+1})/2.
    step_end,
    /**
     * The mean load over the step, f̄: M (v_{n+1} − v_n)/Δt + C v̄ + K ū =
     * f̄ with ū, v̄ the means of the step's end values and Δu = Δt v̄ (the
     * same matrix as step_end, Crank–Nicolson in u and v). The loads' work
     * is f̄·Δu exactly, and the reactions are the step means. For loads
     * that are averages over the step, like the DEM forces of a coupling
     * window. Quasi-statics ignores it.
     */
    step_mean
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
    LoadTiming      load_timing        = LoadTiming::step_end;
    /// With implicit point springs on one MPI rank, while it is cheap: the
    /// new positions of the polylines come from the interface compliance,
    /// and the solve that spreads the springs' correction through the rest
    /// of the body is left to complete later, beside the caller (on a
    /// second thread, see solve_thread). false: the correction is solved
    /// for the whole body at once (the results agree to round-off).
    bool overlap_solves = true;
    /// The deferred solve runs on a worker thread when a core is free for
    /// it; false: at once, before advance() returns (the same arithmetic,
    /// the same results bit for bit).
    bool solve_thread = true;
    /**
     * Static (Guyan) condensation (doc/design.md §2.7, "Condensed
     * platens"). The DOFs of the cells of these materials that lie neither
     * on a boundary face with an id in retained_boundaries nor on a face
     * shared with a cell of another material follow the retained DOFs b by
     * the body's static response, u_c = T u_b with T = −K_cc⁻¹ K_cb, and the
     * body is the Ritz reduction of the continuum onto that subspace
     * (K̃ = PᵀKP, M̃ = PᵀMP, f̃ = Pᵀf). Empty: the full continuum. One MPI
     * rank only.
     */
    std::set<unsigned int> condensed_materials;
    std::set<unsigned int> retained_boundaries;
  };
} // namespace fem

#endif
