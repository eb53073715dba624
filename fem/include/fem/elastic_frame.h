#ifndef fem_elastic_frame_h
#define fem_elastic_frame_h

#include <fem/body_state.h>
#include <fem/elastic_parameters.h>
#include <fem/frame_ids.h>

#include <mpi.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace fem
{
  /// The inner faces of the frame, the boundary DEM sees (doc/design.md §2.7).
  enum class FrameFace
  {
    bottom,
    top,
    left,
    right
  };

  /// How the top face (frame_ids::top) is driven.
  enum class TopControl
  {
    /// Pressure on the top face (consolidation).
    load,
    /// Vertical displacement prescribed, horizontal free (cyclic loading).
    displacement
  };

  /**
   * Geometry, materials and discretisation of the elastic frame. Lengths in
   * m. The defaults are the benchmark frame around 20 × 40 disks of
   * diameter 2 mm: steel platens and a latex membrane.
   */
  struct FrameParameters
  {
    /// L, width of the specimen.
    double width = 0.04;
    /// h, height of the specimen.
    double height = 0.08;
    /// t_p.
    double platen_thickness = 0.01;
    /// t_m.
    double membrane_thickness = 0.001;
    /// Upper bound of the element length along the inner faces; the same
    /// bound is used across the membrane (and the platens if ungraded).
    double max_inner_element_length = 0.001;
    /**
     * Ratio of the heights of successive element rows through each platen,
     * from its inner face outwards (1: equal rows no higher than
     * max_inner_element_length). With q > 1 the n rows h, q h, …, q^{n−1} h
     * fill t_p, n the fewest with h ≤ max_inner_element_length: fine next to
     * the grains, coarse at the outer face. 2 makes 4 rows for t_p = 10 mm
     * (0.67 … 5.3 mm) instead of 10 and halves the DOFs of the default
     * frame; the coupled model uses it (cases/README.md).
     */
    double platen_grading = 1.;

    ElasticMaterial platen{200e9, 0.3, 7850.};
    ElasticMaterial membrane{1.4e6, 0.49, 930.};

    unsigned int degree = 2;
    /// C = α_M M + α_K K (α_M in 1/s, α_K in s).
    double          rayleigh_mass       = 0.;
    double          rayleigh_stiffness  = 0.;
    TimeIntegration integration         = TimeIntegration::newmark;
    LoadTiming      load_timing         = LoadTiming::step_end;
    TopControl      initial_top_control = TopControl::load;
    /// ElasticBodyParameters::overlap_solves and solve_thread.
    bool overlap_solves = true;
    bool solve_thread   = true;
    /// The top face cannot move sideways (u_x = 0 on it, in load and in
    /// displacement control): a top platen guided by the loading piston.
    /// false: the top platen may translate and tilt (held only by the
    /// membranes).
    bool guided_top = false;
    /// The platens' interiors statically condensed onto their inner and
    /// outer faces and the membranes' ends (ElasticBodyParameters::
    /// condensed_materials; doc/design.md §2.7, "Condensed platens"); the
    /// membranes stay the full dynamic continuum. false: the whole frame
    /// is the continuum.
    bool condensed_platens = false;
  };

  /**
   * The support points of one inner face after the last step, in order:
   * increasing x on the bottom and top faces, increasing y on the left and
   * right faces. Segment k joins points k and k+1 (see face_coordinate()).
   */
  struct FramePolyline
  {
    unsigned int degree = 0;
    /// ξ_0 = 0 < … < ξ_p = 1: reference coordinates of the support points
    /// of a face element along the polyline (Gauss–Lobatto for p ≥ 3).
    std::vector<double>                element_coordinates;
    std::vector<std::array<double, 2>> reference_positions;
    std::vector<std::array<double, 2>> positions;
    std::vector<std::array<double, 2>> velocities;

    unsigned int
    n_segments() const
    {
      return positions.empty() ? 0 : positions.size() - 1;
    }
  };

  /// A point on a face element: the element and the reference coordinate
  /// ξ ∈ [0, 1] along the polyline direction.
  struct FaceCoordinate
  {
    unsigned int element = 0;
    double       xi      = 0.;
  };

  /**
   * The point at fraction t ∈ [0, 1] of segment k lies on face element
   * e = k / p at ξ = ξ_j + t (ξ_{j+1} − ξ_j), j = k mod p. Its consistent
   * nodal loads are N_a(ξ) F on the points e·p + a, with N_a the Lagrange
   * polynomials over ξ_0..ξ_p (doc/design.md §2.8).
   */
  FaceCoordinate
  face_coordinate(const FramePolyline &polyline,
                  const unsigned int   segment,
                  const double         t);

  /// The face shape function N_a(ξ): the Lagrange polynomial a over the
  /// nodes ξ_0..ξ_p (FramePolyline::element_coordinates).
  double
  face_shape_function(const std::vector<double> &nodes,
                      unsigned int               a,
                      double                     xi);

  /// A force (N/m) and its moment about the origin (N·m/m).
  struct FrameLoadResultant
  {
    std::array<double, 2> force{};
    double                moment = 0.;
  };

  /// Everything needed to continue a run (loads are the caller's: they are
  /// added again every step).
  struct FrameState
  {
    BodyState  body;
    TopControl top_control      = TopControl::load;
    double     top_displacement = 0.;
    double     top_pressure     = 0.;
    double     cell_pressure    = 0.;

    /// The field table (name, member, unit; io/fields.h).
    template <typename Self, typename Visit>
    static void
    for_each_field(Self &self, Visit &&visit)
    {
      visit("body", self.body, "");
      visit("top_control", self.top_control, "");
      visit("top_displacement", self.top_displacement, "m");
      visit("top_pressure", self.top_pressure, "Pa");
      visit("cell_pressure", self.cell_pressure, "Pa");
    }
  };

  /**
   * The elastic frame around the granular specimen (doc/design.md §2.7): bottom
   * platen fixed at its outer face, top platen loaded by a pressure or
   * driven by a prescribed vertical displacement, membranes under cell
   * pressure, plane-strain elastodynamics (Newmark β = 1/4, γ = 1/2) or
   * quasi-statics, deal.II with Trilinos on the ranks of a communicator.
   *
   * All member functions are collective: every rank calls them in the same
   * order with the same arguments (the DEM is replicated on every rank).
   * MPI must be initialised (dealii::Utilities::MPI::MPI_InitFinalize).
   */
  class ElasticFrame
  {
  public:
    explicit ElasticFrame(const FrameParameters &parameters,
                          MPI_Comm mpi_communicator = MPI_COMM_WORLD);
    ~ElasticFrame();
    ElasticFrame(const ElasticFrame &) = delete;
    ElasticFrame &
    operator=(const ElasticFrame &) = delete;

    const FrameParameters &
    parameters() const;

    unsigned long
    n_dofs() const;

    /// ElasticBody::n_condensed_dofs().
    unsigned int
    n_condensed_dofs() const;

    /// The largest element length along the inner faces actually used.
    double
    inner_element_length() const;

    /// Positions, velocities and reference positions of the face's support
    /// points after the last step.
    FramePolyline
    inner_face_polyline(const FrameFace face) const;

    /// The positions of inner_face_polyline() alone, into @p positions
    /// (resized; its storage is reused from call to call).
    void
    inner_face_positions(const FrameFace                     face,
                         std::vector<std::array<double, 2>> &positions) const;

    /// @name Loads from the grains (doc/design.md §2.8)
    /// @{

    void
    clear_point_loads();

    /// Consistent nodal loads f_a = N_a(ξ) F of a force (N/m) at fraction
    /// @p t of @p segment of the face's polyline; they persist until
    /// clear_point_loads().
    void
    add_point_load(const FrameFace              face,
                   const unsigned int           segment,
                   const double                 t,
                   const std::array<double, 2> &force,
                   const PointInterpolation     interpolation =
                     PointInterpolation::shape_functions);

    /// The sum of the forces added on a face since clear_point_loads() (the
    /// grains' force on it, doc/design.md §2.7). Corner nodes are shared by two
    /// faces, so this is not a sum over the face's nodal loads.
    std::array<double, 2>
    point_load_sum(const FrameFace face) const;

    /// Sum and moment about the origin of all point loads as assembled in
    /// the FE load vector (reference positions of the nodes: small strain).
    FrameLoadResultant
    point_load_resultant() const;

    /**
     * An implicit linear spring and dashpot at fraction @p t of @p segment
     * of the face's polyline, along the unit vector @p direction n: the
     * frame feels −n [k (n·u − u_ref) + c (n·v − v_ref)], u at the fraction
     * @p position_weight of the step, v at its end or its mean velocity
     * (see ElasticBody::add_point_spring()). Persists until
     * clear_point_springs(). The coupling puts the grain contacts'
     * stiffness and damping into the FE step with it (doc/design.md §2.8).
     */
    void
    add_point_spring(const FrameFace              face,
                     const unsigned int           segment,
                     const double                 t,
                     const std::array<double, 2> &direction,
                     const double                 stiffness,
                     const double                 damping,
                     const double                 reference_displacement,
                     const double                 reference_velocity,
                     const PointInterpolation     interpolation =
                       PointInterpolation::shape_functions,
                     const double position_weight = 1.);

    void
    clear_point_springs();

    /// Sum and moment about the origin of the spring forces of the last
    /// step.
    FrameLoadResultant
    point_spring_resultant() const;

    /// ElasticBody::point_spring_forces(): each spring's force along its
    /// direction in the last step, in the order added.
    const std::vector<double> &
    point_spring_forces() const;

    /// @}
    /// @name Boundary conditions
    /// @{

    /// Cell pressure p (Pa) on the membranes' outer faces.
    void
    set_cell_pressure(const double pressure);

    /// Pressure on the top face, applied in load control.
    void
    set_top_pressure(const double pressure);

    /// Rayleigh damping α_M, α_K from the next step on
    /// (ElasticBody::set_rayleigh_damping()).
    void
    set_rayleigh_damping(const double mass, const double stiffness);

    /**
     * Switch the top face to displacement control, starting from where it
     * is: the top face keeps its current shape and moves rigidly in y, its
     * mean vertical displacement being top_displacement(). Refactorises at
     * the next step.
     */
    void
    switch_top_to_displacement_control();

    /// Back to load control with the pressure of set_top_pressure().
    void
    switch_top_to_load_control();

    TopControl
    top_control() const;

    /// The prescribed mean vertical displacement of the top face (m) in
    /// displacement control; only the value changes, no refactorisation.
    void
    set_top_displacement(const double displacement);

    /// @}
    /// @name Time stepping
    /// @{

    /// One Newmark step (or one static solve) with the current loads
    /// (ElasticBody::advance()).
    void
    advance(const double dt);

    /// ElasticBody::finish_step().
    void
    finish_step() const;

    double
    time() const;

    /// How often the effective matrix has been factorised.
    unsigned int
    n_factorizations() const;
    /// ElasticBody::n_deferred_steps().
    unsigned int
    n_deferred_steps() const;

    /// ElasticBody::n_threaded_woodbury_steps().
    unsigned int
    n_threaded_woodbury_steps() const;

    /// ElasticBody::has_solve_thread().
    bool
    has_solve_thread() const;

    /// @}
    /// @name Measurements
    /// @{

    /**
     * The force (N/m) the support exerts on the body: bottom, the reaction
     * of the fixed outer face (the load cell; +y when the specimen is
     * compressed); top, the reaction of the displacement-controlled face
     * (−y in compression) or, in load control, the applied pressure's
     * resultant (0, −p (L + 2 t_m)).
     */
    std::array<double, 2>
    reaction_force(const FrameFace face) const;

    /// Mean vertical displacement and velocity of the top face.
    double
    top_displacement() const;

    double
    top_velocity() const;

    double
    kinetic_energy() const;

    double
    strain_energy() const;

    /// The work of the point loads, Σ ½ (f_n + f_{n+1})·Δu.
    double
    point_load_work() const;

    /// The work of all applied loads (point loads and pressures).
    double
    external_work() const;

    /// A cell's deformed outline: frame_ids::platen or membrane, and the
    /// points (x, y) + u counter-clockwise along its edges.
    struct CellOutline
    {
      unsigned int                       material;
      std::vector<std::array<double, 2>> points;
    };

    /// ElasticBody::deformed_cell_outlines(): every cell of the frame
    /// (on one rank), @p points_per_edge points on each edge.
    std::vector<CellOutline>
    deformed_cell_outlines(const unsigned int points_per_edge) const;

    /**
     * Displacement, velocity, stresses, von Mises stress and material id:
     * `frame_<step>.pvtu` with `frame.pvd`, `frame_<step>.h5` with
     * `frame.xdmf`, in @p directory (created if needed).
     */
    void
    write_output(const std::string &directory,
                 const unsigned int step,
                 const double       time);

    /// @}
    /// @name Checkpoints
    /// @{

    FrameState
    get_state() const;

    /// For a frame built with the same parameters.
    void
    set_state(const FrameState &state);

    /// @}

  private:
    class Impl;
    std::unique_ptr<Impl> impl;
  };
} // namespace fem

#endif
