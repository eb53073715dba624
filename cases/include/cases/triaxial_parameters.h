#ifndef cases_triaxial_parameters_h
#define cases_triaxial_parameters_h

#include <dem/material.h>
#include <dem/servo.h>
#include <dem/system.h>

#include <limits>
#include <ostream>
#include <string>
#include <vector>

namespace cases
{
  /// The specimen (doc/design.md §2.1, §2.6 item 1).
  struct SpecimenParameters
  {
    /// `lattice`: the paper's Fig. 1 arrangement; `random`: polydisperse.
    std::string arrangement = "lattice";
    /// Lattice: disk radius r; random: the largest radius.
    double particle_radius = 1e-3;
    /// Width L and height h in particle diameters (2r).
    double width  = 20;
    double height = 40;
    /// Lattice: fraction of horizontal site pairs turned into ellipses
    /// (≤ 0.5); random: fraction of the particles that are ellipses.
    double ellipse_fraction          = 0.25;
    bool   ellipses_in_boundary_rows = false;
    /// Random: smallest radius as a fraction of the largest.
    double min_radius_ratio = 0.6;
    /// Random: a/b of the ellipses.
    double   aspect_ratio = 2.0;
    unsigned seed         = 1;
    /// Independent specimens of a sweep or comparison, seeds seed,
    /// seed + 1, … (doc/design.md §2.11).
    unsigned specimens = 1;
    /// demfem compare's verdict table: the specimens a 95 % interval of
    /// this half-width (a relative difference) needs.
    double   target_half_width = 0.03;
    unsigned disk_material     = 0;
    unsigned ellipse_material  = 1;
  };

  /// The boundary model and the walls (doc/design.md §2.7).
  struct BoundaryParameters
  {
    /// `rigid` (servo-controlled walls) or `elastic` (the FE frame).
    std::string boundary      = "rigid";
    unsigned    wall_material = 2;
    /// Friction on the top and bottom walls (the paper: yes).
    bool platen_friction = true;
    /// Friction on the side walls (the paper: no, normal only).
    bool side_friction = false;
    /// Servo of the rigid walls; max_velocity 0 means auto.
    dem::ServoParameters servo;
  };

  /// Settling under gravity and consolidation to the confining pressure.
  struct ConsolidationParameters
  {
    /// p in Pa (≥ 0).
    double confining_pressure = 1e5;
    /// Settling ends when the unbalanced-force ratio falls below this, or
    /// after settling_time.
    double settling_time = 0.02;
    /// Consolidation ends when the wall stresses are within stress_tolerance
    /// of p, the unbalanced-force ratio is below unbalanced_force_ratio and
    /// the kinetic energy over the elastic energy is below
    /// kinetic_energy_ratio; it fails after time_limit.
    double unbalanced_force_ratio = 0.01;
    double kinetic_energy_ratio   = 1e-3;
    double stress_tolerance       = 0.01;
    double time_limit             = 1.0;
    /// Velocity damping c (1/s) during settling and consolidation only.
    double damping = 0;
    /// p rises linearly from 0 over this time at the start of
    /// consolidation (s).
    double pressure_ramp = 0.01;
  };

  /// Cyclic loading s(t) = s0 (1 + sin(ωt + φ0)) (doc/design.md §2.6 item 3).
  struct CyclicParameters
  {
    /// s0 of `demfem run`, in m.
    double amplitude = 1e-5;
    /// The s0 of `demfem sweep`, in m.
    std::vector<double> amplitudes;
    /// f = ω/2π in Hz.
    double frequency = 10;
    /// φ0 in rad; −π/2 starts from rest.
    double   phase             = -1.5707963267948966;
    unsigned cycles            = 4;
    unsigned samples_per_cycle = 200;
    /// `mean_of_last_half` or `last_cycle`: the loop of a run that goes into
    /// the backbone.
    std::string representative_loop = "mean_of_last_half";
    /// `load_cell`, `grains` or `weight_corrected`: the axial stress of the
    /// loops and the backbone, the bottom platen's reaction (history.csv
    /// `axial_stress`), the grains' force on its inner face
    /// (`bottom_grain_stress`, the membrane correction of an elastic run;
    /// the same for rigid walls) or that force less the grains' weight
    /// (`weight_corrected_bottom_stress`, the seed paper's stress).
    std::string axial_stress = "load_cell";
    /// Parallel runs of a sweep (0: one per core).
    unsigned parallel_runs = 0;
  };

  /// The deal.II frame of the elastic boundary (doc/design.md §2.7).
  struct ElasticFrameParameters
  {
    /// Indices of the platen and membrane materials: their E, ν, ρ make the
    /// FE body, and they are the DEM materials of the faces (E*, friction,
    /// restitution).
    unsigned platen_material    = 3;
    unsigned membrane_material  = 4;
    double   platen_thickness   = 0.01;
    double   membrane_thickness = 0.001;
    /// Element length along the inner faces; 0 means the particle radius.
    double   element_length = 0;
    unsigned degree         = 2;
    /// Rayleigh damping C = α_M M + α_K K.
    double rayleigh_mass      = 0;
    double rayleigh_stiffness = 0;
    /// α_K of the cyclic phase (`cyclic rayleigh stiffness`; auto: the
    /// same as rayleigh_stiffness), from the first window of the cycles.
    double cyclic_rayleigh_stiffness = 0;
    /// The top platen cannot move sideways (fem::FrameParameters).
    bool guided_top = true;
    /// Row height ratio through the platens (fem::FrameParameters).
    double platen_grading = 2;
    /// The platens' interiors statically condensed ("platen model =
    /// condensed"; fem::FrameParameters::condensed_platens).
    bool condensed_platens = false;
    /// DEM steps per FE step m in the cyclic phase; 0 means the default of
    /// the coupler.
    unsigned sub_steps = 0;
    /// m while the specimen consolidates against the frame; 0 means
    /// sub_steps.
    unsigned consolidation_sub_steps = 1;
    /// The contact springs predict the grains' ballistic approach
    /// (coupling::GrainMotion::ballistic); false: stationary.
    bool ballistic_grains = true;
    /// The FE step's second solve overlaps the DEM sub-steps
    /// (fem::ElasticBodyParameters::overlap_solves).
    bool overlap_solves = true;
  };

  /// Everything `demfem run`, `sweep` and `compare` read.
  struct TriaxialParameters
  {
    std::string                parameter_file;
    std::string                output_directory;
    SpecimenParameters         specimen;
    BoundaryParameters         boundary;
    ElasticFrameParameters     frame;
    ConsolidationParameters    consolidation;
    CyclicParameters           cyclic;
    dem::SystemParameters      system;
    std::vector<dem::Material> materials;
    /// Poisson ratio of the assumed-γ form (1+ν)ε of the analysis.
    double analysis_poisson_ratio = 0.5;
    bool   snapshots              = true;
    /// HDF5 particle snapshots (and FE fields) per cycle of the cyclic
    /// phase (0: none).
    unsigned snapshots_per_cycle = 10;
    /// With specimens > 1: the specimens 0 .. snapshot_specimens − 1 write
    /// the snapshots per cycle, the others none (all: the largest value).
    unsigned snapshot_specimens = std::numeric_limits<unsigned>::max();
    /// Checkpoint every this much simulated time (s; 0: never) and every
    /// this much wall time (s; 0: never).
    double checkpoint_interval      = 0;
    double checkpoint_wall_interval = 600;
    /// `demfem run` stops at this simulated time with a checkpoint (s; 0:
    /// runs to the end).
    double stop_time = 0;
    /// Every parameter as used, in .prm form.
    std::string parameters_text;
    /// With specimens > 1: specimen s's parameters in .prm form, a
    /// single-specimen file with seed + s (doc/design.md §2.11).
    std::vector<std::string> specimen_parameters_text;

    /// Lattice radius or largest random radius.
    double
    radius() const
    {
      return specimen.particle_radius;
    }

    double
    angular_frequency() const;

    double
    period() const
    {
      return 1.0 / cyclic.frequency;
    }
  };

  /**
   * Reads and checks a triaxial parameter file. `sweep` requires a
   * non-empty amplitude list. Every value is checked here (s0 > 0, ω > 0,
   * p ≥ 0, L and h whole multiples of the diameter for the lattice, …), so
   * that a bad file stops before anything runs. `output_directory` overrides
   * the file's entry when not empty.
   */
  TriaxialParameters
  read_triaxial_parameters(const std::string &parameter_file,
                           bool               sweep,
                           const std::string &output_directory = "");

  /**
   * The parameters of specimen s (from 0) of an ensemble: seed + s, one
   * specimen, its own parameter text; `parameters` itself when it holds a
   * single specimen.
   */
  TriaxialParameters
  specimen_parameters(const TriaxialParameters &parameters, unsigned int s);

  /**
   * The largest number of specimens an ensemble can hold in the machine's
   * memory (sysconf): one specimen's grains at a time (an estimate of the
   * bytes per grain and the grains of one specimen) and every specimen's
   * parameters and results (1 MB each); at least 1.
   */
  unsigned int
  max_specimens(const SpecimenParameters &specimen);

  /// Every entry with its documentation, unit and range.
  void
  print_triaxial_parameters(std::ostream &out);
} // namespace cases

#endif
