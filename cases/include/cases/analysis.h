#ifndef cases_analysis_h
#define cases_analysis_h

#include <cstddef>
#include <functional>
#include <map>
#include <string>
#include <vector>

/**
 * Loop and backbone analysis of the cyclic phase (doc/design.md §2.6 items 5–7,
 * doc/verification.md §7, doc/design.md §2.9).
 *
 * Conventions (the files users' scripts read rely on them):
 * - compression positive;
 * - axial strain ε1 = s/h (s the top displacement, downward positive);
 * - lateral strain ε3 = −ΔL/L from the side walls (negative when the specimen
 *   bulges); volumetric ε_v = ε1 + ε3;
 * - deviator stress σ_d = σ_axial − σ_confining;
 * - 45° Mohr plane: τ = σ_d/2, γ = ε1 − ε3 (measured) and the paper's assumed
 *   γ = (1+ν) ε1 for comparison;
 * - the loading s(t) = s0 (1 + sin(ωt + φ0)) gives one-sided loops, so every
 *   amplitude is a single amplitude over a loop: x_a = (x_max − x_min)/2.
 */
namespace io
{
  class JsonWriter;
}

namespace cases
{
  /**
   * Signed area of the closed polygon (x_i, y_i), i = 0..n−1, the last vertex
   * joined to the first (shoelace formula): positive when counter-clockwise.
   * Fewer than three vertices give 0. Vertices are taken relative to the first
   * one, which keeps the round-off small for loops far from the origin.
   */
  double
  signed_shoelace_area(const std::vector<double> &x,
                       const std::vector<double> &y);

  /// |signed_shoelace_area(x, y)|.
  double
  shoelace_area(const std::vector<double> &x, const std::vector<double> &y);

  /**
   * Time series of the cyclic phase, one entry per output step.
   */
  struct CyclicSeries
  {
    /// t (s), strictly increasing.
    std::vector<double> time;
    /// ε1 = s/h.
    std::vector<double> axial_strain;
    /// σ_d = σ_axial − σ_confining (Pa).
    std::vector<double> deviator_stress;
    /// ε3 = −ΔL/L.
    std::vector<double> lateral_strain;
    /// ε_v = 1 − L h/(L0 h0) (history column volumetric_strain). Empty:
    /// compute_loops() takes 1 − (1 − ε1)(1 − ε3) (exact for a fixed
    /// bottom face).
    std::vector<double> volumetric_strain;
    /// σ_grains − σ_confining, the grains' force on the bottom face / L less
    /// the confining stress (Pa), whatever deviator_stress is (cyclic
    /// loading/axial stress). Empty: compute_loops() takes deviator_stress.
    std::vector<double> grain_deviator_stress;
  };

  /**
   * What compute_loops() needs to know about the loading.
   */
  struct LoopParameters
  {
    /// T = 2π/ω (s).
    double period = 0.0;
    /// t0, the time at which cycle 1 starts (s).
    double start_time = 0.0;
    /// ν of the assumed γ = (1+ν) ε1 (0.5: undrained).
    double poisson_ratio = 0.5;
    /// A cycle with fewer samples is an error (the loop area would be
    /// meaningless).
    unsigned int min_samples_per_cycle = 8;
  };

  /**
   * One stress–strain loop (doc/design.md §2.6 items 5–6).
   */
  struct LoopResult
  {
    /// 1-based cycle number k: the loop spans [t0+(k−1)T, t0+kT].
    unsigned int cycle = 0;
    /// Samples in the loop (both ends included).
    std::size_t n_samples = 0;
    /// ε_a = (ε_max − ε_min)/2.
    double strain_amplitude = 0.0;
    /// σ_a = (σ_max − σ_min)/2 (Pa).
    double stress_amplitude = 0.0;
    /// E_sec = σ_a/ε_a (Pa).
    double secant_modulus = 0.0;
    /// W_D = |∮σ dε| (J/m³), shoelace area of the loop closed by its chord.
    double dissipated_energy = 0.0;
    /// W_S = σ_a ε_a/2 (J/m³).
    double stored_energy = 0.0;
    /// D = W_D/(4π W_S).
    double damping_ratio = 0.0;
    /// γ_a, single amplitude of the measured γ = ε1 − ε3.
    double shear_strain_amplitude = 0.0;
    /// τ_a = σ_a/2 (Pa).
    double shear_stress_amplitude = 0.0;
    /// The paper's assumed γ_a = (1+ν) ε_a.
    double shear_strain_amplitude_assumed = 0.0;
    /// G_sec = τ_a/γ_a (Pa), with the measured γ_a.
    double shear_modulus = 0.0;
    /**
     * Equivalent-linear decomposition of the loop: the linear viscoelastic
     * loop of the same ε_a, σ_a and area has loss modulus
     * E'' = W_D/(π ε_a²) and storage modulus E' = sqrt(E_sec² − E''²)
     * (E_sec² = E'² + E''²). For σ = E ε + η ε̇ these are E and ηω, and
     * E''/(2E') = ηω/(2E) is the damping ratio of the dashpot. E' is 0 when
     * the loop is fuller than an ellipse (E'' > E_sec).
     */
    double storage_modulus = 0.0;
    /// See storage_modulus (Pa).
    double loss_modulus = 0.0;
    /**
     * Volumetric and lateral strain of the cycle (doc/design.md §2.6 item 6):
     * the drift is the value at the cycle's end less that at its start
     * (dilatancy or compaction per cycle: ratcheting); the amplitude is
     * (max − min)/2 of the value less the chord from start to end, so that
     * the drift does not enter it (ε = a sin ωt + b t gives a and b T).
     */
    double volumetric_strain_amplitude = 0.0;
    /// See volumetric_strain_amplitude.
    double volumetric_strain_drift = 0.0;
    /// The same for ε3.
    double lateral_strain_amplitude = 0.0;
    /// See lateral_strain_amplitude.
    double lateral_strain_drift = 0.0;
    /// (max − min)/2 of σ_grains − σ_confining (Pa), the grains' value
    /// whatever stress the loop uses: with the elastic boundary,
    /// stress_amplitude − grain_stress_amplitude is the membrane's share.
    double grain_stress_amplitude = 0.0;

    /// The field table (name, member, unit; io/fields.h): the columns of
    /// loops.csv, in this order (n_samples and stored_energy are not
    /// among them).
    template <typename Self, typename Visit>
    static void
    for_each_field(Self &self, Visit &&visit)
    {
      visit("cycle", self.cycle, "");
      visit("strain_amplitude", self.strain_amplitude, "1");
      visit("stress_amplitude", self.stress_amplitude, "Pa");
      visit("secant_modulus", self.secant_modulus, "Pa");
      visit("dissipated_energy", self.dissipated_energy, "J/m3");
      visit("damping_ratio", self.damping_ratio, "1");
      visit("shear_strain_amplitude", self.shear_strain_amplitude, "1");
      visit("shear_stress_amplitude", self.shear_stress_amplitude, "Pa");
      visit("shear_strain_amplitude_assumed",
            self.shear_strain_amplitude_assumed,
            "1");
      visit("shear_modulus", self.shear_modulus, "Pa");
      visit("storage_modulus", self.storage_modulus, "Pa");
      visit("loss_modulus", self.loss_modulus, "Pa");
      visit("volumetric_strain_amplitude",
            self.volumetric_strain_amplitude,
            "1");
      visit("volumetric_strain_drift", self.volumetric_strain_drift, "1");
      visit("lateral_strain_amplitude", self.lateral_strain_amplitude, "1");
      visit("lateral_strain_drift", self.lateral_strain_drift, "1");
      visit("grain_stress_amplitude", self.grain_stress_amplitude, "Pa");
    }
  };

  /**
   * Splits the series into the complete cycles [t0+(k−1)T, t0+kT] and
   * analyses each loop. Samples before t0 are ignored; a trailing partial
   * cycle is ignored. A cycle counts as complete when the series reaches its
   * end to within one (median) sampling interval; the series must start
   * within one interval of t0. Throws dem::Error for a malformed series, no
   * complete cycle, too few samples in a cycle, or a zero amplitude.
   */
  std::vector<LoopResult>
  compute_loops(const CyclicSeries &series, const LoopParameters &parameters);

  /**
   * Which loops of a run stand for its amplitude on the backbone.
   */
  enum class RepresentativeLoop
  {
    /// The mean of the last ⌈n/2⌉ complete cycles (the first cycles still
    /// carry the transient from the consolidated state).
    mean_of_last_half,
    /// The last complete cycle.
    last_cycle
  };

  /**
   * One point of the backbone curve: the loop tip (ε_a, σ_a) of a run with
   * top-displacement amplitude s0 (doc/design.md §2.6 item 7).
   */
  struct BackbonePoint
  {
    /// s0 (m).
    double amplitude = 0.0;
    /// ε_a, mean over the representative loops.
    double strain_amplitude = 0.0;
    /// σ_a (Pa), mean over the representative loops.
    double stress_amplitude = 0.0;
    /// γ_a (measured), mean over the representative loops.
    double shear_strain_amplitude = 0.0;
    /// τ_a (Pa), mean over the representative loops.
    double shear_stress_amplitude = 0.0;
    /// E_sec = σ_a/ε_a of the means above, so that it is the slope to the
    /// point (Pa).
    double secant_modulus = 0.0;
    /// D, mean of the loops' damping ratios.
    double damping_ratio = 0.0;
    /// (1+ν) ε_a, mean over the representative loops.
    double shear_strain_amplitude_assumed = 0.0;
    /// G_sec = τ_a/γ_a of the means above (Pa).
    double shear_modulus = 0.0;
    /// How many loops were averaged.
    unsigned int n_loops = 0;
    /// The means over the representative loops of the LoopResult fields of
    /// the same names.
    double volumetric_strain_amplitude = 0.0;
    double volumetric_strain_drift     = 0.0;
    double lateral_strain_amplitude    = 0.0;
    double lateral_strain_drift        = 0.0;
    double grain_stress_amplitude      = 0.0;

    /// The field table (name, member, unit; io/fields.h): the columns of
    /// backbone.csv, in this order, and what a sweep's ranks exchange.
    template <typename Self, typename Visit>
    static void
    for_each_field(Self &self, Visit &&visit)
    {
      visit("amplitude", self.amplitude, "m");
      visit("strain_amplitude", self.strain_amplitude, "1");
      visit("stress_amplitude", self.stress_amplitude, "Pa");
      visit("shear_strain_amplitude", self.shear_strain_amplitude, "1");
      visit("shear_stress_amplitude", self.shear_stress_amplitude, "Pa");
      visit("secant_modulus", self.secant_modulus, "Pa");
      visit("damping_ratio", self.damping_ratio, "1");
      visit("shear_strain_amplitude_assumed",
            self.shear_strain_amplitude_assumed,
            "1");
      visit("shear_modulus", self.shear_modulus, "Pa");
      visit("n_loops", self.n_loops, "");
      visit("volumetric_strain_amplitude",
            self.volumetric_strain_amplitude,
            "1");
      visit("volumetric_strain_drift", self.volumetric_strain_drift, "1");
      visit("lateral_strain_amplitude", self.lateral_strain_amplitude, "1");
      visit("lateral_strain_drift", self.lateral_strain_drift, "1");
      visit("grain_stress_amplitude", self.grain_stress_amplitude, "Pa");
    }
  };

  /**
   * The backbone point of a run with amplitude s0 from its loops (in cycle
   * order, as compute_loops() returns them). The default averages the last
   * ⌈n/2⌉ loops.
   */
  BackbonePoint
  backbone_point(
    double                         amplitude,
    const std::vector<LoopResult> &loops,
    RepresentativeLoop choice = RepresentativeLoop::mean_of_last_half);

  /// The cycle numbers of the loops backbone_point() averages (run.json
  /// `loops_used`), in cycle order.
  std::vector<unsigned int>
  representative_cycles(
    const std::vector<LoopResult> &loops,
    RepresentativeLoop choice = RepresentativeLoop::mean_of_last_half);

  /**
   * The least-squares slope dσ_a/dk of stress_amplitude against the cycle
   * number k over the representative loops (run.json
   * `stress_amplitude_drift_per_cycle`, Pa per cycle): how far the loops
   * averaged for the backbone are from a steady state. 0 with one loop.
   */
  double
  stress_amplitude_drift_per_cycle(
    const std::vector<LoopResult> &loops,
    RepresentativeLoop choice = RepresentativeLoop::mean_of_last_half);

  /**
   * The hyperbola y = x/(a + b x) fitted by linear least squares of x/y
   * against x (x/y = a + b x). r_squared is the coefficient of determination
   * of the fitted hyperbola against the measured y, in y space:
   * R² = 1 − Σ(y_i − ŷ_i)² / Σ(y_i − ȳ)².
   */
  struct HyperbolaFit
  {
    /// a = 1/(initial slope).
    double a = 0.0;
    /// b = 1/(asymptote).
    double       b         = 0.0;
    double       r_squared = 0.0;
    unsigned int n_points  = 0;

    /// ŷ(x) = x/(a + b x).
    double
    value(double x) const
    {
      return x / (a + b * x);
    }
  };

  /**
   * Fits y = x/(a + b x) (doc/design.md §2.6 item 7). Needs at least two points
   * with distinct x, all x and y positive, and a fit with a > 0 and b > 0
   * (a positive initial modulus and a finite asymptote); throws dem::Error
   * otherwise, naming `what` (e.g. "backbone").
   */
  HyperbolaFit
  fit_hyperbola(const std::vector<double> &x,
                const std::vector<double> &y,
                const std::string         &what = "hyperbola");

  /**
   * The Hardin–Drnevich model of a sweep (doc/design.md §2.6 item 7,
   * doc/design.md §2.9):
   * - axial backbone σ_d = ε_d/(a + b ε_d): E_max = 1/a, σ_ult = 1/b;
   * - shear backbone τ_a = γ_a/(a' + b' γ_a) on the measured γ_a:
   *   G_max = 1/a', τ_max = 1/b', γ_r = τ_max/G_max;
   * - G/G_max = 1/(1 + γ/γ_r);
   * - D = D_max (1 − G/G_max), D_max by least squares over the sweep's damping
   *   ratios with G/G_max from the model at each γ_a.
   * JSON keys (write_model_json): E_max, sigma_ult, G_max, gamma_r, D_max,
   * r_squared (= axial.r_squared, in σ space), model = "hardin-drnevich".
   */
  struct HardinDrnevichModel
  {
    HyperbolaFit axial;
    HyperbolaFit shear;
    /// E_max = 1/a (Pa).
    double initial_modulus = 0.0;
    /// σ_ult = 1/b (Pa).
    double ultimate_stress = 0.0;
    /// G_max = 1/a' (Pa).
    double initial_shear_modulus = 0.0;
    /// τ_max = 1/b' (Pa).
    double shear_strength = 0.0;
    /// γ_r = τ_max/G_max.
    double reference_shear_strain = 0.0;
    /// D_max.
    double max_damping_ratio = 0.0;
    /// R² of D = D_max (1 − G/G_max) against the measured D (0 when the
    /// measured D are all equal and the model does not match them).
    double damping_r_squared = 0.0;
    /// false when the fit is degenerate (assess_fit()): its parameters lie
    /// far outside what the sweep measured, or it explains the damping
    /// worse than the mean; `reason` says which. JSON keys valid, reason.
    bool        valid = true;
    std::string reason;

    /// G/G_max = 1/(1 + γ/γ_r).
    double
    modulus_ratio(double shear_strain) const
    {
      return 1.0 / (1.0 + shear_strain / reference_shear_strain);
    }

    /// D = D_max (1 − G/G_max).
    double
    damping_ratio(double shear_strain) const
    {
      return max_damping_ratio * (1.0 - modulus_ratio(shear_strain));
    }
  };

  /**
   * Fits the Hardin–Drnevich model to a sweep's backbone points (at least
   * three: two parameters per hyperbola and one degree of freedom for R²).
   * Throws dem::Error for too few points, non-positive or non-finite
   * amplitudes, or a fit that gives no positive E_max, σ_ult, G_max, τ_max.
   */
  HardinDrnevichModel
  fit_hardin_drnevich(const std::vector<BackbonePoint> &points);

  /**
   * Whether a fitted model describes the sweep it was fitted to (sets
   * model.valid and model.reason; fit_hardin_drnevich() calls it). A model
   * is not valid when σ_ult exceeds fit_range_factor times the largest
   * measured stress amplitude (no softening within the sweep: a straight
   * backbone gives b ≈ 0), when γ_r lies more than fit_range_factor beyond
   * the measured shear strains on either side, or when the damping R² is
   * negative (D_max (1 − G/G_max) explains the damping ratios worse than
   * their mean).
   */
  void
  assess_fit(HardinDrnevichModel              &model,
             const std::vector<BackbonePoint> &points);

  /// How far beyond the measured range a fitted parameter may lie.
  constexpr double fit_range_factor = 10.0;

  /**
   * Writes `loops.csv`: the header
   * `cycle,strain_amplitude,stress_amplitude,secant_modulus,dissipated_energy,
   * damping_ratio,shear_strain_amplitude,shear_stress_amplitude,
   * shear_strain_amplitude_assumed,shear_modulus,storage_modulus,loss_modulus,
   * volumetric_strain_amplitude,volumetric_strain_drift,
   * lateral_strain_amplitude,lateral_strain_drift,grain_stress_amplitude`
   * (one line) and a row per loop, 17 significant digits, through AtomicFile.
   */
  void
  write_loops_csv(const std::string             &path,
                  const std::vector<LoopResult> &loops);

  /**
   * Writes `backbone.csv`: the header
   * `amplitude,strain_amplitude,stress_amplitude,shear_strain_amplitude,
   * shear_stress_amplitude,secant_modulus,damping_ratio,
   * shear_strain_amplitude_assumed,shear_modulus,n_loops,
   * volumetric_strain_amplitude,volumetric_strain_drift,
   * lateral_strain_amplitude,lateral_strain_drift,grain_stress_amplitude`
   * (one line) and a row per point.
   */
  void
  write_backbone_csv(const std::string                &path,
                     const std::vector<BackbonePoint> &points);

  /**
   * Writes `model.json` with the keys E_max, sigma_ult, G_max, gamma_r, D_max,
   * r_squared, model ("hardin-drnevich"), and the extras a, b, a_shear,
   * b_shear, tau_max, r_squared_shear, r_squared_damping, n_points, units,
   * valid and reason (assess_fit()); then whatever `more` writes (an
   * ensemble's confidence intervals).
   */
  void
  write_model_json(const std::string                           &path,
                   const HardinDrnevichModel                   &model,
                   const std::function<void(io::JsonWriter &)> &more = {});

  /**
   * A CSV table read by read_csv_table(): numeric columns and text columns
   * by name, in file order.
   */
  class CsvTable
  {
  public:
    /// The file it was read from (for messages).
    const std::string &
    source() const
    {
      return path;
    }

    /// Column names in file order.
    const std::vector<std::string> &
    names() const
    {
      return column_names;
    }

    std::size_t
    n_rows() const
    {
      return rows;
    }

    bool
    has_column(const std::string &name) const;

    /// A numeric column; throws dem::Error naming the file if it is absent
    /// or a text column.
    const std::vector<double> &
    column(const std::string &name) const;

    /// A text column (e.g. `phase`); throws dem::Error if absent or numeric.
    const std::vector<std::string> &
    text_column(const std::string &name) const;

  private:
    std::string                                     path;
    std::vector<std::string>                        column_names;
    std::size_t                                     rows = 0;
    std::map<std::string, std::vector<double>>      numeric;
    std::map<std::string, std::vector<std::string>> text;

    friend CsvTable
    read_csv_table(const std::string              &path,
                   const std::vector<std::string> &text_columns);
  };

  /**
   * Reads a `history.csv`-style file: a header line of column names, then
   * comma-separated rows; every column is numeric except those named in
   * `text_columns`. Blank lines are skipped. Throws dem::Error naming the
   * file and line for a missing file, an empty or duplicate column name, a
   * row with the wrong number of fields, or a field that is not a number.
   */
  CsvTable
  read_csv_table(const std::string              &path,
                 const std::vector<std::string> &text_columns = {"phase"});

  /**
   * The rows of a history table whose `phase` is `cyclic`, as a series
   * (columns time, axial_strain, deviator_stress, lateral_strain, and
   * volumetric_strain and bottom_grain_stress − confining_stress when the
   * table has them). With @p axial_stress `grains` (cyclic loading/axial
   * stress) the deviator is bottom_grain_stress − confining_stress instead,
   * with `weight_corrected` weight_corrected_bottom_stress −
   * confining_stress. Throws dem::Error if a column is missing, there is no
   * cyclic row, or @p axial_stress is none of `load_cell`, `grains`,
   * `weight_corrected`.
   */
  CyclicSeries
  cyclic_series(const CsvTable    &history,
                const std::string &axial_stress = "load_cell");

  /**
   * The history column whose value less confining_stress is the deviator
   * of the loops for a choice of `cyclic loading/axial stress` (run.json
   * `axial_stress_column`): load_cell → axial_stress, grains →
   * bottom_grain_stress, weight_corrected → weight_corrected_bottom_stress.
   * Throws dem::Error for another choice.
   */
  std::string
  axial_stress_column(const std::string &axial_stress);
} // namespace cases

#endif
