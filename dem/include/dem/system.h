#ifndef dem_system_h
#define dem_system_h

#include <dem/contact_geometry.h>
#include <dem/contact_law.h>
#include <dem/material.h>
#include <dem/particle_store.h>
#include <dem/wall.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace dem
{
  /// Limits of the stability guard (doc/design.md §2.5; README "Stability").
  struct StabilityLimits
  {
    /// Largest overlap allowed, as a fraction of the smaller semi-minor
    /// axis (radius) of the two bodies.
    double max_overlap_fraction = 0.1;
    /// Largest distance a particle may move in one step, as a fraction of
    /// its semi-minor axis (radius).
    double max_step_fraction = 0.05;
  };

  struct SystemParameters
  {
    Vec2 gravity{0.0, -9.81};
    /// Δt in s; 0 selects safety × the stable time step.
    double time_step = 0.0;
    /// f in Δt = f · min(Δt_R, 2 sqrt(m* / K_max)) (doc/design.md §2.5).
    double time_step_safety = 0.2;
    /// Overlap, as a fraction of the smallest radius, at which K_max of the
    /// spring limit is evaluated.
    double reference_overlap_fraction = 0.05;
    /// Verlet skin in m; 0 selects 0.3 × the smallest semi-minor axis.
    double neighbor_skin = 0.0;
    /// Spatial sort of the particles every this many neighbour rebuilds
    /// (0: never).
    unsigned int sort_interval = 10;
    /// Largest overlap of the initial state, as a fraction of the smaller
    /// radius; more makes the constructor throw InitialOverlapError.
    double            initial_overlap_tolerance = 0.1;
    ContactParameters contact;
    StabilityLimits   stability;
  };

  /// The time-step limits of §2.5, computed from the particles.
  struct TimeStepLimits
  {
    /// +inf when the normal law's stiffness does not come from E (the
    /// linear law with its own k_n): then the spring limit alone applies.
    double rayleigh = 0;
    double spring   = 0;
    double safety   = 0.2;
    /// Whether the Rayleigh step applies (see rayleigh).
    bool rayleigh_applies = true;

    /// Which limit sets critical(): "rayleigh" or "spring".
    const char *
    binding() const
    {
      return rayleigh < spring ? "rayleigh" : "spring";
    }

    /// min(Δt_R, spring limit).
    double
    critical() const
    {
      return rayleigh < spring ? rayleigh : spring;
    }

    /// The largest step the code accepts: safety × critical().
    double
    stable() const
    {
      return safety * critical();
    }
  };

  struct Energies
  {
    double translational = 0;
    double rotational    = 0;
    /// Normal and tangential spring energy of all contacts.
    double elastic = 0;
    /// −Σ m g·x.
    double potential = 0;

    double
    kinetic() const
    {
      return translational + rotational;
    }

    double
    total() const
    {
      return kinetic() + elastic + potential;
    }
  };

  /// The complete mutable state of a System, for checkpoints: restoring it
  /// continues the run bitwise identically.
  struct SystemState
  {
    ParticleStore                  particles;
    std::vector<std::vector<Vec2>> wall_points, wall_velocities;
    std::vector<std::vector<Vec2>> wall_reference_points;
    std::uint64_t                  step_count = 0;
    double                         start_time = 0;
    std::uint64_t                  n_rebuilds = 0;
    std::vector<double>            reference_x, reference_y;
    std::vector<std::uint32_t>     pair_i, pair_j;
    std::vector<double>            pair_displacement;
    std::vector<Vec2>              pair_normal;
    std::vector<std::uint8_t>      pair_touching;
    std::vector<std::uint32_t>     wall_pair_particle, wall_pair_wall,
      wall_pair_segment;
    std::vector<double>       wall_pair_displacement;
    std::vector<Vec2>         wall_pair_normal;
    std::vector<std::uint8_t> wall_pair_touching;
    /// The walls' results of the last force evaluation (a servo or the
    /// coupling reads them before the next step).
    std::vector<Vec2>                     wall_forces;
    std::vector<std::vector<Vec2>>        wall_segment_forces;
    std::vector<double>                   wall_contact_stiffness;
    std::vector<std::uint32_t>            wall_n_contacts;
    std::vector<std::vector<WallContact>> wall_contacts;
  };

  /// The history of one touching grain–grain contact, keyed by the
  /// particles' persistent ids (id_a < id_b): the tangential spring ξ and
  /// the contact normal, from a to b (the warm start of ellipse pairs).
  struct PairHistory
  {
    std::uint32_t id_a = 0, id_b = 0;
    double        displacement = 0;
    Vec2          normal;
  };

  /**
   * The DEM: particles, walls, contact laws and the velocity-Verlet stepper
   * (doc/design.md §2.2–2.5).
   *
   * Contact detection is a Verlet list with skin built from a cell grid
   * (O(N)); it is rebuilt when a particle or wall vertex has moved far
   * enough to close the skin. The per-contact history (tangential spring ξ,
   * warm-start normal of ellipse pairs) is keyed by the particles'
   * persistent ids, so it survives the spatial sorting of the store.
   *
   * Threads: every loop over particles or pairs writes only its own
   * entries; forces are gathered per particle over a fixed list of its
   * pairs, so the summation order does not depend on the thread count and
   * results are bitwise identical for any number of threads.
   */
  class System
  {
  public:
    System(ParticleStore           particles,
           std::vector<Material>   materials,
           std::vector<Wall>       walls,
           const SystemParameters &parameters);

    /// One velocity-Verlet step.
    void
    step();

    /// n steps.
    void
    advance(std::uint64_t n);

    /**
     * Mass-proportional damping of the particle velocities, dv/dt = −c v
     * (c in 1/s), applied exactly in each half kick: for bringing a specimen
     * to rest during preparation. 0 (the default) leaves the dynamics
     * untouched.
     */
    void
    set_velocity_damping(const double rate)
    {
      velocity_damping = rate;
    }

    double
    get_velocity_damping() const
    {
      return velocity_damping;
    }

    double
    time() const
    {
      return start_time + static_cast<double>(step_count_) * dt;
    }

    double
    time_step() const
    {
      return dt;
    }

    std::uint64_t
    step_count() const
    {
      return step_count_;
    }

    /// Restarts the clock at `t` (a System that continues another's run).
    void
    set_time(const double t)
    {
      start_time  = t;
      step_count_ = 0;
    }

    const TimeStepLimits &
    time_step_limits() const
    {
      return limits;
    }

    ParticleStore &
    particles()
    {
      return store;
    }

    const ParticleStore &
    particles() const
    {
      return store;
    }

    std::vector<Wall> &
    walls()
    {
      return wall_list;
    }

    const std::vector<Wall> &
    walls() const
    {
      return wall_list;
    }

    const std::vector<Material> &
    materials() const
    {
      return material_list;
    }

    const SystemParameters &
    parameters() const
    {
      return params;
    }

    /// Energies at the current (full-step) velocities.
    Energies
    energies() const;

    /// Σ over contacts of f ⊗ l (Love–Weber, doc/design.md §2.6 item 4), in
    /// N·m per m: xx, xy, yx, yy. Divide by the area for the stress.
    std::array<double, 4>
    contact_stress_sum() const;

    /// Mean unbalanced force (contact force + weight) over the mean contact
    /// force magnitude; +inf without contacts.
    double
    unbalanced_force_ratio() const;

    /// The deepest contact, as a fraction of the smaller semi-minor axis.
    struct OverlapReport
    {
      double fraction = 0;
      /// Persistent ids; for a wall contact id_b is the wall index.
      std::uint32_t id_a = 0, id_b = 0;
      bool          wall = false;
    };
    OverlapReport
    largest_overlap() const;

    /// Particle–particle contacts in touch.
    std::size_t
    n_contacts() const;

    std::size_t
    n_neighbor_pairs() const
    {
      return pair_i.size();
    }

    std::uint64_t
    n_rebuilds() const
    {
      return n_rebuilds_;
    }

    /// Candidate pairs with an ellipse (the rest are disk pairs).
    std::size_t
    n_ellipse_pairs() const
    {
      return pair_i.size() - n_disk_pairs();
    }

    /// Of those, the pairs that took the full common-normal solve in the
    /// last force evaluation (doc/design.md §2.2): new contacts and cold
    /// starts; the others were apart or tracked from their last normal.
    std::size_t
    n_full_geometry_solves() const
    {
      return slow_pairs.size();
    }

    /// Sum of |normal contact force| on every particle (for pictures).
    std::vector<double>
    contact_force_magnitudes() const;

    /// The id pairs and forces (on the higher-index body) of the touching
    /// particle pairs, for tests and output.
    struct PairForce
    {
      std::uint32_t id_a, id_b;
      Vec2          force_on_b;
      Vec2          point;
    };
    std::vector<PairForce>
    touching_pairs() const;

    /// Call after changing particle or wall data from outside the stepper:
    /// rebuilds the neighbour list and recomputes the forces without
    /// advancing the tangential springs.
    void
    refresh();

    SystemState
    save_state() const;

    /// The histories of the touching grain–grain contacts, in increasing
    /// (id_a, id_b).
    std::vector<PairHistory>
    pair_history() const;

    /**
     * Give the contacts of this System's neighbour list that are in
     * @p history that history, as if they had been touching all along,
     * and recompute the forces without advancing the springs (refresh()):
     * a new System over the same grains (the elastic frame taking over the
     * specimen, doc/design.md §2.7) keeps the tangential springs.
     */
    void
    set_pair_history(const std::vector<PairHistory> &history);

    void
    restore_state(const SystemState &state);

    /// Smallest semi-minor axis among the particles.
    double
    min_radius() const
    {
      return smallest_radius;
    }

  private:
    using ForceFunction     = void (System::*)(double);
    using WallForceFunction = double (System::*)(double);
    using EnergyFunction    = double (System::*)() const;
    using NormalFunction    = NormalResponse (*)(double,
                                              double,
                                              double,
                                              const PairProperties &);

    // --- Construction, laws, step, diagnostics (system.cc)

    /// Binds the laws of params.contact: the function pointers below.
    void
    select_laws();

    void
    compute_time_step_limits();

    void
    check_overlaps() const;

    [[noreturn]] void
    fail_step(const std::string &what, std::size_t particle) const;

    [[noreturn]] void
    fail_too_deep(std::size_t pair, bool wall) const;

    // --- Neighbour list (neighbor_list.cc)

    void
    rebuild_neighbors();

    void
    build_pair_index();

    void
    sort_spatially(const std::vector<std::uint32_t> &cell_of_particle,
                   std::size_t                       n_cells);

    bool
    needs_rebuild() const;

    // --- Particle-pair forces (pair_forces.cc)

    /// All contact forces: the particle pairs, their gather per particle,
    /// then the particle–wall contacts (wall_force_function).
    template <typename Normal, typename Damping, typename Tangential>
    void
    compute_forces(double dt_spring);

    /// compute_forces for the laws that `contact` names (every registered
    /// combination is instantiated in pair_forces.cc).
    static ForceFunction
    force_function_of(const ContactParameters &contact);

    /// The arrays the pair loops read and write, as plain pointers.
    struct PairArrays;
    PairArrays
    pair_arrays();

    /// The forces of the disk pairs (the first block): one branch-free loop
    /// over pairs that the compiler vectorises. Returns the largest overlap
    /// over the smaller radius.
    template <typename Normal, typename Damping, typename Tangential>
    double
    disk_pair_forces(double dt_spring);

    template <typename Normal,
              typename Damping,
              typename Tangential,
              bool one_material>
    double
    disk_pair_loop(double dt_spring);

    /// The forces of the pairs with an ellipse (the blocks after the disk
    /// pairs, one kind each): the vectorised tracking step where it holds,
    /// else the full solve.
    template <typename Normal, typename Damping, typename Tangential>
    double
    shape_pair_forces(double dt_spring);

    /// The tracking step for the pairs of one kind with an ellipse, `many`
    /// its blocks' entries of shape_block_turning.
    template <typename Normal,
              typename Damping,
              typename Tangential,
              bool one_material,
              int  kind>
    double
    tracked_pair_loop(double dt_spring, std::uint8_t *many);

    /// The kernels above once more, compiled for AVX2 (pair_forces.cc), in
    /// a build for the generic x86-64: force_function_of() takes them on a
    /// CPU with AVX2 (dem/kernel_set.h).
    template <typename Normal, typename Damping, typename Tangential>
    void
    compute_forces_avx2(double dt_spring);
    template <typename Normal, typename Damping, typename Tangential>
    double
    disk_pair_forces_avx2(double dt_spring);
    template <typename Normal,
              typename Damping,
              typename Tangential,
              bool one_material>
    double
    disk_pair_loop_avx2(double dt_spring);
    template <typename Normal, typename Damping, typename Tangential>
    double
    shape_pair_forces_avx2(double dt_spring);
    template <typename Normal,
              typename Damping,
              typename Tangential,
              bool one_material,
              int  kind>
    double
    tracked_pair_loop_avx2(double dt_spring, std::uint8_t *many);

    /// The pairs with an ellipse that tracked_pair_loop flagged: the full
    /// geometry solve, then the laws.
    template <typename Normal, typename Damping, typename Tangential>
    double
    shape_pair_loop(double dt_spring);

    /// Geometry of candidate pair p, warm-started from `normal` (the last
    /// normal from i to j, zero for none), which it updates; false if not in
    /// touch or if the pair is too deep (then `too_deep` is set).
    bool
    pair_geometry(std::size_t      p,
                  ContactGeometry &g,
                  Vec2            &normal,
                  bool            &too_deep) const;

    /// The same without changing the stored warm start (for diagnostics).
    bool
    pair_geometry(std::size_t p, ContactGeometry &g) const;

    // --- Particle–wall contacts (wall_contacts.cc)

    /// The particle–wall contacts: the laws per candidate, then the sums on
    /// particles and walls in candidate order. Returns the largest overlap
    /// over the semi-minor axis.
    template <typename Normal, typename Damping, typename Tangential>
    double
    wall_contact_forces(double dt_spring);

    /// wall_contact_forces for the laws that `contact` names.
    static WallForceFunction
    wall_force_function_of(const ContactParameters &contact);

    /**
     * Geometry of a particle against one segment of a wall with the
     * polyline vertex rule (§2.2); false if not in touch or too deep.
     * @p share is the segment's part of the contact: 1, except where the
     * particle lies in the interior of two neighbouring segments that bend
     * slightly towards it (a deformed FE face), which then share one
     * contact with weights that go smoothly from 1 to 0 across the vertex.
     */
    bool
    wall_geometry(std::size_t      particle,
                  const Wall      &wall,
                  std::size_t      segment,
                  ContactGeometry &g,
                  double          &t,
                  Vec2            &normal,
                  bool            &too_deep,
                  double          &share) const;

    bool
    wall_geometry(std::size_t      c,
                  ContactGeometry &g,
                  double          &t,
                  double          &share) const;

    // --- Energies (system_state.cc)

    template <typename Normal, typename Damping, typename Tangential>
    double
    elastic_energy() const;

    /// elastic_energy for the laws that `contact` names.
    static EnergyFunction
    energy_function_of(const ContactParameters &contact);

    const PairProperties &
    pair_properties(const std::size_t i, const std::size_t j) const
    {
      return pair_table[store.material[i] * material_list.size() +
                        store.material[j]];
    }

    const PairProperties &
    wall_properties(const std::size_t particle, const std::size_t wall) const
    {
      return wall_pair_table[store.material[particle] * wall_list.size() +
                             wall];
    }

    ParticleStore         store;
    std::vector<Material> material_list;
    std::vector<Wall>     wall_list;
    SystemParameters      params;
    TimeStepLimits        limits;
    double                dt               = 0;
    double                velocity_damping = 0;
    double                skin             = 0;
    double                smallest_radius  = 0;
    double                start_time       = 0;
    std::uint64_t         step_count_      = 0;
    std::uint64_t         n_rebuilds_      = 0;

    ForceFunction     force_function      = nullptr;
    WallForceFunction wall_force_function = nullptr;
    EnergyFunction    energy_function     = nullptr;
    NormalFunction    normal_function     = nullptr;

    /// Per pair of particle materials, row-major.
    std::vector<PairProperties> pair_table;
    /// Per particle material and wall, row-major.
    std::vector<PairProperties> wall_pair_table;

    // Verlet list of candidate particle pairs (store indices).
    std::vector<std::uint32_t> pair_i, pair_j;
    std::vector<double>        pair_displacement; // ξ
    std::vector<Vec2>          pair_normal; // warm-start normal, zero: none
    std::vector<std::uint8_t>  pair_touching;
    std::vector<double>        pair_fx, pair_fy; // force on j
    std::vector<double>        pair_torque_j;    // torque on j
    std::vector<double>        pair_torque_i;    // torque on i
    std::vector<Vec2>          pair_point;       // contact point
    // The kinds of pair, in the order of their blocks (build_pair_index):
    // two disks, an ellipse and a disk (the disk the second member, or the
    // first), two ellipses.
    static constexpr int n_pair_kinds = 4;
    enum PairKind : int
    {
      disk_disk       = 0,
      ellipse_disk    = 1,
      disk_ellipse    = 2,
      ellipse_ellipse = 3
    };
    static constexpr int
    pair_kind_of(const bool ellipse_i, const bool ellipse_j)
    {
      return ellipse_i ? (ellipse_j ? ellipse_ellipse : ellipse_disk) :
                         (ellipse_j ? disk_ellipse : disk_disk);
    }
    // The pairs of kind c are [pair_kind_begin[c], pair_kind_begin[c+1]):
    // the disk pairs [0, n_disk_pairs()), the pairs with an ellipse the
    // rest; per step, those of the latter that need the full geometry solve
    // (a flag per pair of the block, and their indices).
    std::array<std::size_t, n_pair_kinds + 1> pair_kind_begin{};
    std::size_t
    n_disk_pairs() const
    {
      return pair_kind_begin[disk_disk + 1];
    }
    std::vector<std::uint8_t>  shape_slow;
    std::vector<std::uint32_t> slow_pairs;
    // Per block of tracked_pair_loop: many of its pairs turned in the last
    // step, so it runs the two-step form vectorised (the choice of a path
    // only: a pair's result does not depend on it).
    std::vector<std::uint8_t> shape_block_turning;
    // Own pairs of particle i: the disk pairs [pair_start[i],
    // pair_start[i+1]), then those with an ellipse, kind by kind, in
    // shape_own_pairs[shape_own_start[i] ...]; pairs where a particle is the
    // second member: j_pairs[j_pair_start[k] ...].
    std::vector<std::uint32_t> pair_start, shape_own_start, shape_own_pairs,
      j_pair_start, j_pairs;
    // The ellipses' store indices (their axes follow θ in every step).
    std::vector<std::uint32_t> ellipse_index;

    // Candidate particle–segment pairs.
    std::vector<std::uint32_t> wall_pair_particle, wall_pair_wall,
      wall_pair_segment;
    std::vector<double>       wall_pair_displacement;
    std::vector<Vec2>         wall_pair_normal;
    std::vector<std::uint8_t> wall_pair_touching;
    std::vector<double>       wall_pair_fx, wall_pair_fy; // on the particle
    std::vector<double>       wall_pair_px, wall_pair_py; // contact point
    // Of the last force evaluation: segment parameter and shared stiffness.
    std::vector<double> wall_pair_t, wall_pair_stiffness;
    std::vector<Vec2>   wall_pair_contact_normal;
    // The springs and contact flags as the force evaluation found them (a
    // new contact takes over the spring of its neighbouring segment's).
    std::vector<double>       wall_pair_last_displacement;
    std::vector<std::uint8_t> wall_pair_last_touching;

    // Positions at the last rebuild (skin criterion).
    std::vector<double>            reference_x, reference_y;
    std::vector<std::vector<Vec2>> wall_reference_points;
    double                         max_displacement_sq = 0;
    /// Largest overlap fraction of the last force evaluation.
    double max_overlap_fraction = 0;
  };
} // namespace dem

#endif
