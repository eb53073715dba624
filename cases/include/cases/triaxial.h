#ifndef cases_triaxial_h
#define cases_triaxial_h

#include <cases/analysis.h>
#include <cases/specimen_boundary.h>
#include <cases/triaxial_parameters.h>
#include <dem/system.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace cases
{
  /**
   * One row of history.csv (compression positive, per unit thickness).
   * Strains and the top displacement are measured from the consolidated
   * specimen (L0, h0) in the cyclic phase, and from the initial specimen
   * before it.
   */
  struct HistoryRow
  {
    double time  = 0;
    Phase  phase = Phase::settle;
    /// s: downward displacement of the top face (m).
    double top_displacement = 0;
    /// ε1 = s / h0.
    double axial_strain = 0;
    /// Load-cell force / L(t): the bottom wall (rigid) or the FE reaction at
    /// the fixed face (elastic), in Pa.
    double axial_stress = 0;
    /// ε3 = −(L − L0)/L0.
    double lateral_strain = 0;
    /// ε_v = 1 − L h/(L0 h0).
    double volumetric_strain = 0;
    /// Mean side-face stress (F_left + F_right)/(2 h(t)).
    double confining_stress    = 0;
    double deviator_stress     = 0; // σ_axial − σ_confining
    double top_axial_stress    = 0; // grain force on the top face / L
    double bottom_grain_stress = 0; // grain force on the bottom face / L
    double shear_strain        = 0; // γ = ε1 − ε3 (45° plane)
    double shear_stress        = 0; // τ = σ_d / 2
    /// Love–Weber stress of the grains, σ = Σ f ⊗ l / (L h).
    double love_mean_stress     = 0;
    double love_deviator_stress = 0;
    double kinetic_energy       = 0;
    double elastic_energy       = 0;
    /// Energy stored in the boundary (the FE frame), J/m.
    double boundary_energy = 0;
    /// Work of the boundary on the grains minus the change of energy.
    double dissipated_work        = 0;
    double unbalanced_force_ratio = 0;
    double width                  = 0;
    double height                 = 0;
    /// (grain force on the bottom face − the grains' weight Σ m_i (−g_y))
    /// / L(t), in Pa: the seed paper's axial stress, the bottom boundary
    /// force corrected for the weight of the grains above it (doc/design.md
    /// §2.6 item 4).
    double weight_corrected_bottom_stress = 0;

    /// The field table (name, member, unit; io/fields.h): the columns of
    /// history.csv and history.h5 and the history of a checkpoint, in this
    /// order. The first eight, time … confining_stress, are the interface
    /// that users' scripts read: new columns go at the end.
    template <typename Self, typename Visit>
    static void
    for_each_field(Self &self, Visit &&visit)
    {
      visit("time", self.time, "s");
      visit("phase", self.phase, "");
      visit("top_displacement", self.top_displacement, "m");
      visit("axial_strain", self.axial_strain, "1");
      visit("axial_stress", self.axial_stress, "Pa");
      visit("lateral_strain", self.lateral_strain, "1");
      visit("volumetric_strain", self.volumetric_strain, "1");
      visit("confining_stress", self.confining_stress, "Pa");
      visit("deviator_stress", self.deviator_stress, "Pa");
      visit("top_axial_stress", self.top_axial_stress, "Pa");
      visit("bottom_grain_stress", self.bottom_grain_stress, "Pa");
      visit("shear_strain", self.shear_strain, "1");
      visit("shear_stress", self.shear_stress, "Pa");
      visit("love_mean_stress", self.love_mean_stress, "Pa");
      visit("love_deviator_stress", self.love_deviator_stress, "Pa");
      visit("kinetic_energy", self.kinetic_energy, "J/m");
      visit("elastic_energy", self.elastic_energy, "J/m");
      visit("boundary_energy", self.boundary_energy, "J/m");
      visit("dissipated_work", self.dissipated_work, "J/m");
      visit("unbalanced_force_ratio", self.unbalanced_force_ratio, "1");
      visit("width", self.width, "m");
      visit("height", self.height, "m");
      visit("weight_corrected_bottom_stress",
            self.weight_corrected_bottom_stress,
            "Pa");
    }
  };

  void
  write_history(const std::string &path, const std::vector<HistoryRow> &rows);

  /**
   * The specimen with its boundary at some point of the protocol. It can be
   * copied: a sweep runs every amplitude from one consolidated state.
   */
  /**
   * Where a protocol run stands, beyond the specimen itself: enough to
   * continue it from any step (checkpoints).
   */
  struct RunCursor
  {
    Phase phase = Phase::settle;
    /// The phase of the cyclic loading has begun (the amplitude is set).
    bool cycling = false;
    /// The boundary of the consolidation has taken over the specimen.
    bool taken_over = false;
    /// The elastic frame has replaced the rigid box (elastic boundary).
    bool frame_fitted = false;
    /// The picture at peak load has been made.
    bool peak_taken = false;
    /// Time at which the current phase began.
    double phase_start = 0;
    /// Time of the next history row.
    double next_sample = 0;
    /// s0 of the cyclic phase.
    double amplitude = 0;
    /// HDF5 snapshots of the cyclic phase written so far.
    std::uint64_t snapshots = 0;
    /// The phase is finished (consolidation reached equilibrium, the
    /// cycles are done).
    bool done = false;

    /// The field table (name, member, unit; io/fields.h).
    template <typename Self, typename Visit>
    static void
    for_each_field(Self &self, Visit &&visit)
    {
      visit("phase", self.phase, "");
      visit("cycling", self.cycling, "");
      visit("taken_over", self.taken_over, "");
      visit("frame_fitted", self.frame_fitted, "");
      visit("peak_taken", self.peak_taken, "");
      visit("phase_start", self.phase_start, "s");
      visit("next_sample", self.next_sample, "s");
      visit("amplitude", self.amplitude, "m");
      visit("snapshots", self.snapshots, "");
      visit("done", self.done, "");
    }
  };

  /// Equal bins of lateral_profile.csv over the specimen height.
  constexpr unsigned int lateral_profile_bins = 10;

  /**
   * The extent of the grains across the specimen in `lateral_profile_bins`
   * equal bins of height between `bottom` and `top` (doc/design.md §2.6
   * item 8): in each bin, by the grains' centres, max(x + e) − min(x − e)
   * with e the grain's horizontal half-extent (r for a disk,
   * sqrt(a² cos²θ + b² sin²θ) for an ellipse); 0 for an empty bin.
   */
  std::vector<double>
  grain_width_profile(const dem::ParticleStore &particles,
                      double                    bottom,
                      double                    top);

  /**
   * Writes `lateral_profile.csv`: the header
   * `z_over_height,width_consolidated,width_peak,lateral_strain_peak` and a
   * row per bin (its centre z/h), lateral_strain_peak = −(w_peak −
   * w_consolidated)/w_consolidated (NaN for an empty bin).
   */
  void
  write_lateral_profile_csv(const std::string         &path,
                            const std::vector<double> &consolidated,
                            const std::vector<double> &peak);

  struct SpecimenState
  {
    SpecimenState(dem::System system, std::unique_ptr<SpecimenBoundary> b);
    SpecimenState(const SpecimenState &other);
    SpecimenState &
    operator=(const SpecimenState &other);

    RunCursor cursor;
    /// Called after every step (checkpoints, signals); may throw to stop.
    std::function<void(const SpecimenState &)> after_step;

    dem::System                       system;
    std::unique_ptr<SpecimenBoundary> boundary;
    std::vector<HistoryRow>           history;
    /// L0, h0 and the top position the strains are measured from.
    double reference_width = 0, reference_height = 0, reference_top = 0;
    /// Work of the boundary on the grains since the start (J/m).
    double input_work = 0;
    /// Grain energy (kinetic + elastic + potential) at the start.
    double initial_energy = 0;
    /// Consolidation end (the start of the cyclic phase).
    double consolidation_time = 0;
    /// grain_width_profile() of the consolidated specimen and at the peak
    /// of the last cycle's compression (lateral_profile.csv).
    std::vector<double> consolidated_widths =
      std::vector<double>(lateral_profile_bins, 0.0);
    std::vector<double> peak_widths =
      std::vector<double>(lateral_profile_bins, 0.0);

    /// What a checkpoint keeps of the run besides the DEM state and the
    /// boundary (io/fields.h).
    template <typename Self, typename Visit>
    static void
    for_each_field(Self &self, Visit &&visit)
    {
      visit("cursor", self.cursor, "");
      visit("history", self.history, "");
      visit("reference_width", self.reference_width, "m");
      visit("reference_height", self.reference_height, "m");
      visit("reference_top", self.reference_top, "m");
      visit("input_work", self.input_work, "J/m");
      visit("initial_energy", self.initial_energy, "J/m");
      visit("consolidation_time", self.consolidation_time, "s");
      visit("consolidated_widths", self.consolidated_widths, "m");
      visit("peak_widths", self.peak_widths, "m");
    }
  };

  /// The specimen and its boundary as the parameters describe them.
  SpecimenState
  build_specimen(const TriaxialParameters &parameters);

  /// For the elastic boundary, replaces the rigid box the specimen was
  /// consolidated in by the FE frame fitted around it, its inner faces where
  /// the rigid walls are (nothing for rigid walls). The contact histories
  /// start afresh against the frame.
  void
  take_over_consolidated_specimen(SpecimenState            &state,
                                  const TriaxialParameters &parameters);

  /// Advances one DEM step with the boundary doing what `targets` ask.
  void
  advance(SpecimenState &state, const LoadTargets &targets);

  /// A history row of the current state.
  HistoryRow
  measure(const SpecimenState &state, Phase phase);

  /**
   * Settling under gravity, then consolidation to p until the criteria of
   * ConsolidationParameters hold (a dem::Error after the time limit). Writes
   * the consolidated snapshot into `directory` when snapshots are on.
   */
  void
  settle_and_consolidate(SpecimenState            &state,
                         const TriaxialParameters &parameters,
                         const std::string        &directory);

  /// Results of one amplitude.
  struct CyclicResult
  {
    double                  amplitude = 0;
    std::vector<LoopResult> loops;
    BackbonePoint           backbone;
    double                  wall_seconds = 0;
  };

  /**
   * The cyclic phase of one amplitude from `state` (a copy is advanced),
   * with its outputs in `directory`: history.csv, loops.csv, run.json,
   * parameters.prm, loops.png and the peak-load picture.
   */
  CyclicResult
  run_cyclic(SpecimenState             state,
             double                    amplitude,
             const TriaxialParameters &parameters,
             const std::string        &directory);

  /// `demfem run`: one amplitude, everything in the output directory.
  /// With checkpoints on, the run writes `checkpoint.h5` there.
  void
  run_triaxial(const TriaxialParameters &parameters);

  /**
   * `demfem restart CHECKPOINT`: continues the run saved in the checkpoint
   * (its parameters are in it) and writes the same outputs, bitwise, as the
   * run would have written without the interruption.
   */
  void
  restart_triaxial(const std::string &checkpoint);

  /// Thrown when SIGINT or SIGTERM stopped a run after a final checkpoint.
  class Interrupted : public std::runtime_error
  {
  public:
    explicit Interrupted(const std::string &message)
      : std::runtime_error(message)
    {}
  };

  /// Thrown when a run reached its stop time (output/stop time) and wrote
  /// its checkpoint: a planned stop, not an error.
  class Stopped : public std::runtime_error
  {
  public:
    explicit Stopped(const std::string &message)
      : std::runtime_error(message)
    {}
  };

  /// Installs the SIGINT/SIGTERM handlers that let a run stop cleanly.
  void
  install_signal_handlers();

  /**
   * `demfem sweep`: one consolidation, then every amplitude (in parallel,
   * and over the MPI ranks), then backbone.csv, model.json and the plots.
   * Returns the backbone (with several specimens: the ensemble means).
   */
  std::vector<BackbonePoint>
  run_sweep(const TriaxialParameters &parameters);

  /// The backbones of a sweep's specimens and the sweep's backbone.
  struct SweepResult
  {
    /// specimens[s][k]: amplitude k of specimen s.
    std::vector<std::vector<BackbonePoint>> specimens;
    /// The backbone of backbone.csv: the single specimen's, or the
    /// ensemble means (doc/design.md §2.11).
    std::vector<BackbonePoint> backbone;
  };

  /**
   * The sweep of run_sweep() over `specimen/specimens` specimens: every
   * (specimen, amplitude) run spread over the MPI ranks and threads; with
   * more than one specimen each has its folder SWEEP/specimen_01, … with the
   * files of a single-specimen sweep, and SWEEP holds the ensemble's
   * backbone.csv (means), backbone_ensemble.csv and model.json.
   */
  SweepResult
  run_ensemble_sweep(const TriaxialParameters &parameters);

  /// The folder of specimen s (from 0) of an ensemble: SWEEP/specimen_01, …
  std::string
  specimen_directory(const std::string &sweep, std::size_t s);

  /// The output directory of amplitude k (from 0) of a sweep:
  /// SWEEP/amplitude_01, amplitude_02, …
  std::string
  amplitude_directory(const std::string &sweep, std::size_t k);
} // namespace cases

#endif
