#ifndef fem_elastic_body_h
#define fem_elastic_body_h

#include <deal.II/base/point.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>
#include <deal.II/base/types.h>
#include <deal.II/fe/component_mask.h>
#include <deal.II/grid/tria.h>

#include <fem/body_state.h>
#include <fem/elastic_parameters.h>

#include <mpi.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace fem
{
  /**
   * The support points of the boundary faces with one boundary id, in order
   * along a coordinate axis (doc/design.md §2.7: the faces DEM sees as
   * segments).
   *
   * Face element e carries the points e·p, …, e·p + p (p = degree; elements
   * share their end points). Segment k joins points k and k+1 and lies on
   * element e = k / p, between the local points j = k mod p and j+1. The
   * point at fraction t ∈ [0, 1] of segment k has the reference coordinate
   * ξ = ξ_j + t (ξ_{j+1} − ξ_j) on element e, where ξ_j = element_coordinates
   * are the reference positions of the face support points (Gauss–Lobatto,
   * so not equidistant for p ≥ 3), measured along the polyline direction.
   */
  template <int dim>
  struct BoundaryPolyline
  {
    unsigned int degree = 0;
    /// ξ_0 = 0 < ξ_1 < … < ξ_p = 1.
    std::vector<double>             element_coordinates;
    std::vector<dealii::Point<dim>> reference_points;
    /// Reference point + displacement after the last step.
    std::vector<dealii::Point<dim>>     points;
    std::vector<dealii::Tensor<1, dim>> velocities;

    unsigned int
    n_segments() const
    {
      return reference_points.empty() ? 0 : reference_points.size() - 1;
    }
  };

  /**
   * A linear elastic body in plane strain (dim = 2; only dim = 2 is
   * instantiated), discretised with FESystem(FE_Q(p), dim) on any conforming
   * mesh with material and boundary ids, on one or more MPI ranks
   * (parallel::shared::Triangulation for more than one; Trilinos matrices
   * and vectors, direct solver Amesos_Klu).
   *
   * Time integration (doc/design.md §2.7) in displacement-increment form:
   * with c0 = 1/(βΔt²), c1 = γ/(βΔt), A = K + c0 M + c1 C and
   * C = α_M M + α_K K, each step solves
   *   A Δu = f_{n+1} − K u_n + M (v_n/(βΔt) + (1/(2β) − 1) a_n)
   *          + C ((γ/β − 1) v_n + Δt (γ/(2β) − 1) a_n),
   * then updates a and v by Newmark's formulas. The matrix A, with the rows
   * of prescribed DOFs replaced by a scaled identity, is factorised once and
   * reused; it is refactorised only when the set of prescribed DOFs (the
   * boundary-condition type) or Δt changes, never when prescribed values
   * change.
   *
   * Functions marked collective must be called by every rank of the
   * communicator, in the same order and with the same arguments.
   */
  template <int dim>
  class ElasticBody
  {
  public:
    /// The triangulation must outlive the body.
    ElasticBody(const dealii::Triangulation<dim> &triangulation,
                const ElasticBodyParameters      &parameters,
                MPI_Comm mpi_communicator = MPI_COMM_WORLD);
    ~ElasticBody();

    dealii::types::global_dof_index
    n_dofs() const;

    /// How many of the DOFs follow the others by the static condensation
    /// (ElasticBodyParameters::condensed_materials); 0 without it.
    unsigned int
    n_condensed_dofs() const;

    const ElasticBodyParameters &
    get_parameters() const;

    double
    time() const;

    /// How often the effective matrix has been factorised.
    unsigned int
    n_factorizations() const;

    /// How many steps left their springs' correction solve to
    /// complete later (ElasticBodyParameters::overlap_solves).
    unsigned int
    n_deferred_steps() const;

    /// How many steps solved their springs' Woodbury system on the OpenMP
    /// threads (many springs on one rank; the same bits on any number).
    unsigned int
    n_threaded_woodbury_steps() const;

    /// Whether the deferred solves run on a worker thread
    /// (ElasticBodyParameters::solve_thread, and a core free for it).
    bool
    has_solve_thread() const;

    /// @name Prescribed displacements
    /// @{

    /**
     * Prescribe the displacement components in @p components on the faces
     * with @p boundary_id: u_i = offset_i + value. The offsets are zero, or
     * with @p keep_current_shape u_i − value at the time of the call, so the
     * boundary continues from where it is (a switch from load to
     * displacement control). Returns the group index. Changing the set of
     * groups triggers a refactorisation at the next step. Every rank makes
     * the same calls. Groups should not share DOFs (a shared DOF takes the
     * value of the later group and counts in both reactions).
     *
     * Newmark derives the velocity and acceleration of prescribed DOFs from
     * their displacements; prescribe smooth histories (a jump in velocity
     * makes the trapezoidal rule's velocity oscillate step to step).
     */
    unsigned int
    add_dirichlet_boundary(const dealii::types::boundary_id boundary_id,
                           const dealii::ComponentMask     &components,
                           const double                     value = 0.,
                           const bool keep_current_shape          = false);

    /// As add_dirichlet_boundary() for the DOFs at one mesh vertex.
    unsigned int
    add_dirichlet_vertex(const dealii::Point<dim>    &vertex,
                         const dealii::ComponentMask &components,
                         const double                 value = 0.);

    void
    remove_dirichlet(const unsigned int group);

    /// Changes the prescribed value only: no refactorisation.
    void
    set_dirichlet_value(const unsigned int group, const double value);

    double
    get_dirichlet_value(const unsigned int group) const;

    /**
     * Sum over the group's DOFs of the residual M a + C v + K u − f: the
     * force the support exerts on the body (a compressed body pushes down
     * on a support below it, whose reaction then points up, +y).
     * Components that the group does not prescribe are zero. Collective.
     */
    dealii::Tensor<1, dim>
    reaction_force(const unsigned int group) const;

    /// @}
    /// @name Loads
    /// @{

    /// Pressure p on the faces with this id: traction −p n on the reference
    /// normal n (small strain).
    void
    set_pressure(const dealii::types::boundary_id boundary_id,
                 const double                     pressure);

    /**
     * Rayleigh damping C = α_M M + α_K K from the next step on
     * (doc/design.md §2.7): the effective matrix is refactorised there and
     * the terms of the step that depend on C are formed anew. The same
     * values change nothing.
     */
    void
    set_rayleigh_damping(const double mass, const double stiffness);

    /// Traction vector on the faces with this id.
    void
    set_traction(const dealii::types::boundary_id boundary_id,
                 const dealii::Tensor<1, dim>    &traction);

    /**
     * Register the boundary faces with @p boundary_id as a polyline ordered
     * by coordinate @p axis (the faces must form one chain, and be straight:
     * the support points are placed on the chord between the face's
     * vertices). Collective.
     */
    unsigned int
    add_boundary_polyline(const dealii::types::boundary_id boundary_id,
                          const unsigned int               axis);

    /// Up to date after every step (and after set_state()).
    const BoundaryPolyline<dim> &
    boundary_polyline(const unsigned int polyline) const;

    void
    clear_point_loads();

    /**
     * Add the consistent nodal loads f_a = N_a(ξ) F of a force F at fraction
     * @p t of @p segment of a polyline (see BoundaryPolyline for the map to
     * ξ), or with PointInterpolation::segment f = (1 − t) F and t F on the
     * segment's end points. Loads persist until clear_point_loads(). Every rank
     * makes the same calls; each adds the entries of the DOFs it owns.
     */
    void
    add_point_load(const unsigned int            polyline,
                   const unsigned int            segment,
                   const double                  t,
                   const dealii::Tensor<1, dim> &force,
                   const PointInterpolation      interpolation =
                     PointInterpolation::shape_functions);

    /// The point loads accumulated at the polyline's nodes. Collective.
    std::vector<dealii::Tensor<1, dim>>
    polyline_nodal_loads(const unsigned int polyline) const;

    /**
     * Sum and moment about @p center of the point loads (add_point_load())
     * as assembled in the load vector, with the reference support points
     * of the DOFs (small strain). Collective.
     */
    void
    point_load_resultant(const dealii::Point<dim> &center,
                         dealii::Tensor<1, dim>   &force,
                         double                   &moment) const;

    /**
     * A linear spring and dashpot at fraction @p t of @p segment of a
     * polyline, acting along the unit vector @p direction n and treated
     * implicitly: the body feels the point load
     *   −n [k (n·u − u_ref) + c (n·v − v_ref)]
     * (consistent nodal loads, like add_point_load()), u = (1 − s) u_n +
     * s u_{n+1} with s = @p position_weight, and v the velocity at the end
     * of the step, or with LoadTiming::step_mean the step's mean velocity
     * Δu/Δt (quasi-statics: Δu/Δt). Springs persist
     * until clear_point_springs(); their forces join the point loads in
     * the load vector, the reactions and point_load_work().
     *
     * They do not change the factorised matrix: advance() applies them by
     * the Woodbury formula with the dense compliance A⁻¹ restricted to the
     * polyline DOFs (computed once per factorisation, one solve per DOF)
     * and a second solve per step; the springs' r × r system is factorised
     * up to 64 springs and solved by CG, preconditioned by its blocks of one
     * polyline each, above. Every rank makes the same calls.
     * (doc/design.md §2.8: the grain contacts' stiffness and damping in the FE
     * step of the coupling.)
     */
    void
    add_point_spring(const unsigned int            polyline,
                     const unsigned int            segment,
                     const double                  t,
                     const dealii::Tensor<1, dim> &direction,
                     const double                  stiffness,
                     const double                  damping,
                     const double                  reference_displacement,
                     const double                  reference_velocity,
                     const PointInterpolation      interpolation =
                       PointInterpolation::shape_functions,
                     const double position_weight = 1.);

    void
    clear_point_springs();

    unsigned int
    n_point_springs() const;

    /// Sum and moment about @p center of the spring forces of the last
    /// step. Collective.
    void
    point_spring_resultant(const dealii::Point<dim> &center,
                           dealii::Tensor<1, dim>   &force,
                           double                   &moment) const;

    /// The force of each spring of the last step along its direction n, in
    /// the order added (the body felt f n, shared by the spring's
    /// weights); empty if the last step had none. Replicated.
    const std::vector<double> &
    point_spring_forces() const;

    /// @}
    /// @name Time stepping
    /// @{

    /**
     * Interpolate an initial displacement and velocity and set the
     * acceleration from M a = f − K u − C v (zero at prescribed DOFs).
     * Collective.
     */
    void
    set_initial_condition(
      const std::function<dealii::Tensor<1, dim>(const dealii::Point<dim> &)>
        &displacement,
      const std::function<dealii::Tensor<1, dim>(const dealii::Point<dim> &)>
        &velocity);

    /// One Newmark step, or one static solve, of length @p dt. Collective.
    /// The polylines are up to date when it returns; the rest of a deferred
    /// step (ElasticBodyParameters::overlap_solves) may still be running on
    /// the worker thread, and every other method waits for it.
    void
    advance(const double dt);

    /// Waits until the last step is complete (the other methods do so
    /// themselves; for timing).
    void
    finish_step() const;

    /// @}
    /// @name Results (collective)
    /// @{

    /// ½ vᵀ M v (in quasi-static mode v is the secant velocity Δu/Δt).
    double
    kinetic_energy() const;

    /// ½ uᵀ K u.
    double
    strain_energy() const;

    /// Σ_n ½ (f_n + f_{n+1})·(u_{n+1} − u_n) of all applied loads
    /// (pressures, tractions, point loads): the trapezoidal rule that makes
    /// the undamped Newmark energy balance exact.
    double
    external_work() const;

    /// The same sum for the point loads alone.
    double
    point_load_work() const;

    /// Register a boundary mean ∫ u_c ds / ∫ ds over the faces with this id.
    unsigned int
    add_boundary_mean(const dealii::types::boundary_id boundary_id,
                      const unsigned int               component);

    double
    boundary_mean_displacement(const unsigned int mean) const;

    double
    boundary_mean_velocity(const unsigned int mean) const;

    dealii::Tensor<1, dim>
    displacement_at(const dealii::Point<dim> &point) const;

    /// One cell's deformed outline: its material id and the points x + u(x)
    /// along its edges.
    struct CellOutline
    {
      dealii::types::material_id      material;
      std::vector<dealii::Point<dim>> points;
    };

    /**
     * The deformed outline of every cell this rank owns (all of them on
     * one rank), for pictures: @p points_per_edge points on each edge (a
     * vertex and equally spaced points towards the next vertex),
     * counter-clockwise from the cell's first vertex. 2D only; collective.
     */
    std::vector<CellOutline>
    deformed_cell_outlines(const unsigned int points_per_edge) const;

    /// The in-plane stress at a point (σ_zz = λ tr ε in plane strain).
    dealii::SymmetricTensor<2, dim>
    stress_at(const dealii::Point<dim> &point) const;

    /**
     * Estimate 2/ω_max, the stability limit of an explicit (central
     * difference) scheme, by power iteration on M⁻¹K restricted to the free
     * DOFs. The Rayleigh quotient approaches ω_max² from below, so the
     * estimate is never below the true limit.
     */
    double
    estimate_critical_time_step(const unsigned int n_iterations = 200) const;

    /**
     * deal.II DataOut: displacement, velocity, stress σ_xx, σ_yy, σ_xy,
     * σ_zz, von Mises stress, material id and MPI subdomain. Writes
     * `<basename>_<step>.pvtu` (+ .vtu pieces) with a `<basename>.pvd`
     * record of all times written so far, and `<basename>_<step>.h5` with a
     * `<basename>.xdmf` file. Collective.
     */
    void
    write_output(const std::string &directory,
                 const std::string &basename,
                 const unsigned int step,
                 const double       time);

    /// @}
    /// @name Checkpoints (collective)
    /// @{

    BodyState
    get_state() const;

    /// The body must have the same mesh, degree and DOF count.
    void
    set_state(const BodyState &state);

    /// @}

  private:
    class Impl;
    std::unique_ptr<Impl> impl;
  };
} // namespace fem

#endif
