#ifndef coupling_frame_coupler_h
#define coupling_frame_coupler_h

#include <dem/system.h>
#include <dem/vec2.h>
#include <dem/wall.h>
#include <fem/elastic_frame.h>

#include <io/state_group.h>
#include <mpi.h>

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

namespace coupling
{
  /// The four inner faces in wall order: bottom, top, left, right (the
  /// order of fem::FrameFace).
  constexpr std::array<fem::FrameFace, 4> frame_faces = {
    {fem::FrameFace::bottom,
     fem::FrameFace::top,
     fem::FrameFace::left,
     fem::FrameFace::right}};

  /// What the implicit contact springs (CouplingParameters::
  /// implicit_contacts) assume the grain in a face contact does over the
  /// next window.
  enum class GrainMotion
  {
    /// It keeps its distance to the face's extrapolated motion: only the
    /// face's departure from that extrapolation changes the force.
    stationary,
    /// It moves ballistically, at its velocity and acceleration at the
    /// window start, and the predicted change may at most unload the
    /// contact (never pull the face).
    ballistic
  };

  /// How the elastic frame is coupled to the grains (doc/design.md §2.8).
  struct CouplingParameters
  {
    /// m: DEM sub-steps per FE window, Δt_FE = m Δt_DEM (m ≥ 1). 4 is
    /// stable on the cases tried; 8 and 16 were not on some (windows of
    /// 16 µs and more; cases/README.md, tests/bench/notes/sub-stepping.md).
    unsigned int sub_steps = 4;
    /// Index of the bottom face's wall in the dem::System's wall list; the
    /// four faces are consecutive walls in frame_faces order.
    std::uint32_t first_wall = 0;
    /// Indices into the DEM material table of the platens (bottom, top
    /// faces) and the membranes (left, right faces). Their E and ν enter
    /// E* (the walls are not rigid).
    std::uint32_t platen_material   = 0;
    std::uint32_t membrane_material = 0;
    /// Tangential (friction) force on the platens and on the membranes
    /// (doc/design.md §2.4: platens yes, membranes normal only).
    bool platen_friction   = true;
    bool membrane_friction = false;
    /**
     * Put each grain contact's normal stiffness and damping into the FE
     * step as an implicit spring–dashpot (fem::ElasticFrame::
     * add_point_spring()): the FE load of a window is then the previous
     * window's mean contact force plus its linear change with the face's
     * departure from its motion extrapolated over the window. Without it
     * the scheme is the plain explicit staggering, which is unstable for
     * the light membrane at m = 4. See grain_motion for the motion the
     * springs predict.
     */
    bool implicit_contacts = true;
    /**
     * The grain motion the contact springs predict (unless
     * grain_velocity_filter_time > 0). Largest energy drift of a bouncing
     * gas over 1e5 steps (tests/coupling/test_coupled_dynamics.cc), for
     * m = 1, 2, 4, 8: ballistic 0.70, 0.62, 0.28, 2.7 %; stationary 0.63,
     * 1.6, 2.3, 5.4 % (a loss: the FE feels the grain's own approach and
     * departure a window late). With the exact impulse (doc/design.md
     * §2.8), m = 1 and 4: ballistic 0.75 and 1.04 %, stationary 9.0 % at
     * m = 4.
     */
    GrainMotion grain_motion = GrainMotion::ballistic;
    /**
     * How a contact force is shared among the face nodes. `segment`
     * (default): 1 − t and t on the end points of the contact's segment,
     * the consistent nodal loads of the polyline the grains see, so the
     * power of the nodal loads on the FE equals the power of the contact
     * force on the polyline exactly. `shape_functions`: N_a(ξ) of the face
     * element (the consistent loads of the FE field, whose point velocity
     * differs from the polyline's inside an element).
     */
    fem::PointInterpolation load_interpolation =
      fem::PointInterpolation::segment;
    /// Time constant (s) of the low-pass filter on the grains' velocity
    /// with which implicit_contacts predicts their motion over a window;
    /// 0 (default): grain_motion decides. The prediction
    /// (e.g. 2e-4 s) replaces the face's own extrapolated motion as the
    /// springs' reference and makes the frame follow impacting grains as
    /// if they were infinitely heavy: the grains-plus-frame energy then
    /// grows by 18 % over 1e5 steps of a bouncing gas (1e-6 s: 13 %), against
    /// a 2.3 % loss with GrainMotion::stationary and 0.28 % with
    /// GrainMotion::ballistic (tests/coupling/test_coupled_dynamics.cc).
    double grain_velocity_filter_time = 0;
  };

  /// Wall-clock seconds spent in the coupling, by part (benchmarks).
  struct CouplingTimings
  {
    /// fem::ElasticFrame::advance(): the Newmark step with the implicit
    /// contact springs (the two solves).
    double fe_solve = 0;
    /// Window-averaged consistent nodal loads and contact springs handed to
    /// the frame at a window start.
    double load_assembly = 0;
    /// Reading the face polylines after a solve and moving the DEM walls'
    /// vertices every sub-step.
    double segment_update = 0;
    /// Mapping every step's grain–face contact forces to nodal loads and the
    /// boundary work.
    double load_accumulation = 0;
  };

  /// A force and its moment about the origin (N/m and N·m/m, per unit
  /// thickness).
  struct LoadResultant
  {
    dem::Vec2 force;
    double    moment = 0;
  };

  /// Everything a checkpoint of a FrameCoupler needs besides its parameters
  /// (the top displacement function is the caller's: set it again).
  struct CouplerState
  {
    fem::FrameState frame;
    /// Face support points at the start and the end of the current window.
    std::array<std::vector<dem::Vec2>, 4> window_start, window_end;
    /// Nodal loads accumulated in the current window, Σ_k N_a F_k (not yet
    /// divided by m).
    std::array<std::vector<dem::Vec2>, 4> pending_loads;
    /// DEM sub-steps done in the current window (0 … m−1).
    unsigned int sub_step = 0;
    /// m of the current window (0: the parameters' sub_steps), and m from
    /// the next window on if set_sub_steps() asked for another (0: none).
    unsigned int sub_steps      = 0;
    unsigned int next_sub_steps = 0;
    /// Windows solved so far; 0 before the first.
    unsigned long n_windows     = 0;
    double        dem_time_step = 0;
    /// Σ of the boundary's work on the grains, in all and per face.
    double                boundary_work = 0;
    std::array<double, 4> face_work{};
    /// The grain forces of the last step at the wall vertices (the linear
    /// split of each contact force), for the trapezoidal power.
    std::array<std::vector<dem::Vec2>, 4> vertex_forces;
    /// Per face node: the grains' impulse of the windows done minus the
    /// impulse the FE has integrated, this window's included (N·s/m); with
    /// the pending loads × Δt_DEM, the error the next window's load makes
    /// up for (doc/design.md §2.8, "Exact impulse").
    std::array<std::vector<dem::Vec2>, 4> impulse_deficit;
    /// Σ over the windows solved of the load the FE integrated × Δt_FE, per
    /// face (4 entries; N·s/m), and its work on the face nodes (J/m).
    std::vector<dem::Vec2> face_impulse;
    double                 frame_work = 0;
    /// The implicit contact springs' prediction of the grains' motion: the
    /// particle positions at the start of the last window and the filtered
    /// velocities (both by persistent id; empty before the first window).
    std::vector<dem::Vec2> window_start_particles, filtered_velocity;

    /// The field table (name, member, unit; io/fields.h): what a
    /// checkpoint keeps of the coupler.
    template <typename Self, typename Visit>
    static void
    for_each_field(Self &self, Visit &&visit)
    {
      visit("frame", self.frame, "");
      visit("window_start", self.window_start, "m");
      visit("window_end", self.window_end, "m");
      visit("pending_loads", self.pending_loads, "N/m");
      visit("sub_step", self.sub_step, "");
      visit("sub_steps", self.sub_steps, "");
      visit("next_sub_steps", self.next_sub_steps, "");
      visit("n_windows", self.n_windows, "");
      visit("dem_time_step", self.dem_time_step, "s");
      visit("boundary_work", self.boundary_work, "J/m");
      visit("face_work", self.face_work, "J/m");
      visit("vertex_forces", self.vertex_forces, "N/m");
      visit("impulse_deficit", self.impulse_deficit, "N s/m");
      visit("face_impulse", self.face_impulse, "N s/m");
      visit("frame_work", self.frame_work, "J/m");
      visit("window_start_particles", self.window_start_particles, "m");
      visit("filtered_velocity", self.filtered_velocity, "m/s");
    }
  };

  /**
   * The elastic frame (fem::ElasticFrame, doc/design.md §2.7) as the boundary
   * of a dem::System, coupled by the staggered scheme with FE sub-cycling of
   * doc/design.md §2.8.
   *
   * The four inner faces are four dem::Wall polylines through the faces'
   * support points (segment k of a wall is segment k of the face polyline).
   * Time is cut into FE windows of Δt_FE = m Δt_DEM. At the start of a
   * window the frame is advanced FIRST, by one Newmark step over the
   * window, with the consistent nodal loads of the grain contact forces
   * averaged over the previous window (Σ_k F_k / m at each contact point,
   * mapped through the face shape functions). The m DEM sub-steps then see
   * the face vertices move linearly from the window's start to its end
   * state: each sub-step starts with the vertices at x_n + (k/m)(x_{n+1} −
   * x_n) and moves them with (x_{n+1} − x_n)/Δt_FE, so the motion is
   * continuous across windows.
   *
   * Call before_dem_step() before and after_dem_step() after every
   * dem::System::step(). Collective on the communicator (every rank runs
   * the same DEM).
   */
  class FrameCoupler
  {
  public:
    FrameCoupler(const fem::FrameParameters &frame_parameters,
                 const CouplingParameters   &coupling_parameters,
                 MPI_Comm                    mpi_communicator = MPI_COMM_WORLD);
    ~FrameCoupler();

    FrameCoupler(const FrameCoupler &) = delete;
    FrameCoupler &
    operator=(const FrameCoupler &) = delete;

    /// A copy: a new frame with the same parameters, communicator, state
    /// and top displacement function (a sweep runs every amplitude from one
    /// consolidated state).
    std::unique_ptr<FrameCoupler>
    clone() const;

    const CouplingParameters &
    parameters() const;

    /// The four walls at the frame's current state (frame_faces order), to
    /// hand to the dem::System at parameters().first_wall.
    std::vector<dem::Wall>
    walls() const;

    /// @name The coupled step (doc/design.md §2.8)
    /// @{

    /// At a window start: advance the frame; then set the face vertices
    /// and velocities of the coming sub-step.
    void
    before_dem_step(dem::System &system);

    /// Accumulate the nodal loads of the step's grain–face contacts.
    void
    after_dem_step(const dem::System &system);

    /// Δt_FE = m Δt_DEM (0 before the first step).
    double
    window_length() const;

    /// DEM sub-steps done in the current window.
    unsigned int
    sub_step() const;

    unsigned long
    n_windows() const;

    /// @}
    /// @name The protocol (doc/design.md §2.6–2.7)
    /// @{

    /// Cell pressure p on the membranes' outer faces.
    void
    set_cell_pressure(double pressure);

    /// Pressure on the top platen while it is in load control.
    void
    set_top_pressure(double pressure);

    /**
     * Switch the top platen to displacement control from where it is. From
     * the next window on, its mean vertical displacement (FE displacement,
     * m, the meaning of fem::ElasticFrame::top_displacement()) at each
     * window's end time t (the DEM time) is @p displacement(t); without a
     * function it stays where it is.
     */
    void
    switch_top_to_displacement_control(
      std::function<double(double)> displacement = {});

    /// Replace the top displacement function (displacement control).
    void
    set_top_displacement_function(std::function<double(double)> displacement);

    /**
     * m = @p sub_steps DEM steps per FE window from the next window on (at
     * once between windows); the current window finishes with its own m.
     * The frame refactorises for the new Δt_FE at its next step. The
     * protocol consolidates against the frame with m = 1 and cycles with
     * the default m (cases/README.md, "Sub-stepping").
     */
    void
    set_sub_steps(unsigned int sub_steps);

    /// m of the current window (between windows: of the last one; a
    /// set_sub_steps() shows from the next window's start).
    unsigned int
    sub_steps() const;

    /// @}
    /// @name Measurements
    /// @{

    fem::ElasticFrame &
    frame();

    const fem::ElasticFrame &
    frame() const;

    /// The force the grains exerted on the face in the last DEM step (the
    /// sum of its contact forces).
    dem::Vec2
    grain_force(const dem::System &system, fem::FrameFace face) const;

    /// The load cell: the FE reaction of the fixed outer face of the bottom
    /// platen (+y when the specimen is compressed). Costs two sparse
    /// matrix–vector products.
    dem::Vec2
    load_cell_force() const;

    /// The mean coordinate of a face as the DEM sees it now: y of the
    /// bottom and top faces, x of the left and right faces (the mean over
    /// the face's length of the polyline).
    double
    face_position(const dem::System &system, fem::FrameFace face) const;

    /// FE kinetic + strain energy (J/m).
    double
    stored_energy() const;

    /// The work of the faces on the grains since the start (J/m),
    /// trapezoidal in time.
    double
    boundary_work() const;

    /// The faces' work on the grains in the last DEM step (J/m), the
    /// trapezoidal −½ (F_old + F_new)·v Δt of boundary_work(). With the
    /// face velocities changing from window to window, the end-of-step
    /// rule −F_new·v Δt does not telescope and drifts.
    double
    last_step_work() const;

    /// The same for one face.
    double
    boundary_work(fem::FrameFace face) const;

    /// Sum and moment (about the origin, reference positions of the face
    /// nodes) of the nodal loads accumulated in the current window (Σ over
    /// the sub-steps done, not divided by m).
    LoadResultant
    pending_load_resultant() const;

    /// Σ over the windows solved of the load the FE integrated on the face
    /// (nodal loads and implicit springs, each window's own) × Δt_FE: the
    /// impulse the grains gave the face equals it plus
    /// impulse_deficit(face) plus the pending loads × Δt_DEM (doc/design.md
    /// §2.8, "Exact impulse").
    dem::Vec2
    integrated_impulse(fem::FrameFace face) const;

    /// The sum over the face's nodes of CouplerState::impulse_deficit.
    dem::Vec2
    impulse_deficit(fem::FrameFace face) const;

    /// One implicit contact spring of the last window (doc/design.md §2.8).
    struct ContactSpring
    {
      fem::FrameFace face;
      unsigned int   segment;
      double         t;
      /// Unit direction (the contact's normal into the grain, or its
      /// tangent) and stiffness k.
      dem::Vec2 direction;
      double    stiffness;
    };

    /// The springs the last window's step solved with, in order.
    std::vector<ContactSpring>
    contact_springs() const;

    /// The work of the loads the FE integrated on the face nodes, Σ over
    /// the windows solved of f̄·Δu (J/m): what the frame received.
    double
    frame_work() const;

    /// @}
    /// @name Containment (doc/design.md §2.8: no grain crosses the FE surface)
    /// @{

    /// Whether @p point lies strictly inside the polygon of the four face
    /// walls of @p system (the deformed inner boundary).
    bool
    is_inside(const dem::System &system, dem::Vec2 point) const;

    /// Persistent ids of the particles whose centre is not inside.
    std::vector<std::uint32_t>
    particles_outside(const dem::System &system) const;

    /// Where the coupling's time went since construction (a clone starts at
    /// zero).
    const CouplingTimings &
    timings() const;

    /// @}
    /// @name Checkpoints
    /// @{

    CouplerState
    get_state() const;

    /// For a coupler built with the same parameters.
    void
    set_state(const CouplerState &state);

    /// The state into a checkpoint's group, by the field table of
    /// CouplerState (the FE body inside it, in its own group).
    void
    save(io::StateGroup &group) const;

    /// The state from a group save() wrote; dem::Error naming `where` and
    /// the missing or malformed field otherwise.
    void
    load(const io::StateGroup &group, const std::string &where);

    /// @}

  private:
    class Impl;
    std::unique_ptr<Impl> impl;
  };

  /// Whether @p point lies inside the closed polygon through @p vertices
  /// (even–odd rule; points on an edge count as outside).
  bool
  point_in_polygon(const std::vector<dem::Vec2> &vertices, dem::Vec2 point);

  /// The closed polygon of the four face walls (bottom, right, top reversed,
  /// left reversed), from walls in frame_faces order starting at
  /// @p first_wall.
  std::vector<dem::Vec2>
  inner_boundary_polygon(const std::vector<dem::Wall> &walls,
                         std::uint32_t                 first_wall = 0);

  /// Persistent ids, in increasing order, of the particles whose centre is
  /// not strictly inside inner_boundary_polygon(walls, @p first_wall).
  std::vector<std::uint32_t>
  particles_outside(const dem::System &system, std::uint32_t first_wall = 0);
} // namespace coupling

#endif
