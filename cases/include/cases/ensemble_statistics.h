#ifndef cases_ensemble_statistics_h
#define cases_ensemble_statistics_h

#include <cases/analysis.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

/**
 * Statistics over an ensemble of specimens (doc/design.md §2.10, §2.11):
 * means, spreads and Student-t intervals, paired relative differences and a
 * seeded percentile bootstrap. Free of deal.II; only +, −, ×, ÷, sqrt and
 * dem::portable::atan reach the results, so that they are the same bits on
 * every machine.
 */
namespace cases
{
  /**
   * P(T ≤ t) for Student's t with `degrees_of_freedom` ≥ 1 (the closed form
   * for whole degrees of freedom, doc/design.md §2.11).
   */
  double
  student_t_cdf(double t, unsigned int degrees_of_freedom);

  /**
   * The quantile t_p of Student's t: student_t_cdf(t_p, dof) = p, for p in
   * (0, 1), by bisection on the distribution function (to the last bit the
   * bisection can resolve, well within 1e-10).
   */
  double
  student_t_quantile(double p, unsigned int degrees_of_freedom);

  /**
   * Mean, sample standard deviation, standard error and the confidence
   * interval of the mean x̄ ± t_{(1+level)/2, n−1} s/√n of n values. With
   * n < 2 everything but n and the mean is NaN (no spread can be measured);
   * with n = 0 the mean is NaN too.
   */
  struct Summary
  {
    unsigned int n       = 0;
    double       mean    = 0;
    double       sd      = 0;
    double       se      = 0;
    double       ci_low  = 0;
    double       ci_high = 0;
  };

  /// The Summary of `values`, summed in their order.
  Summary
  summarize(const std::vector<double> &values, double level = 0.95);

  /// The interval of `summary` excludes zero (n ≥ 2 only).
  bool
  excludes_zero(const Summary &summary);

  /**
   * The smallest n ≥ 2 for which t_{(1+level)/2, n−1} s/√n ≤ half_width,
   * s the measured standard deviation of `summary`: how many specimens an
   * interval of that half-width needs (0 when s is not known, i.e. n < 2;
   * capped at 10^6).
   */
  unsigned int
  specimens_for_half_width(const Summary &summary,
                           double         half_width,
                           double         level = 0.95);

  /**
   * Paired relative differences d_k = (b_k − a_k)/|a_k| of two variants of
   * the same specimens (a rigid, b elastic); pairs with a_k = 0 are left
   * out. Throws dem::Error when the sizes differ.
   */
  std::vector<double>
  paired_relative_differences(const std::vector<double> &a,
                              const std::vector<double> &b);

  /**
   * The statistic of the paired relative differences: their Summary and
   * whether its interval excludes zero (`resolved`; never with fewer than
   * two pairs).
   */
  struct PairedDifference
  {
    Summary relative;
    bool    resolved = false;
  };

  PairedDifference
  paired_difference(const std::vector<double> &a,
                    const std::vector<double> &b,
                    double                     level = 0.95);

  /**
   * splitmix64 (Steele, Lea, Flood 2014): a 64-bit generator of integer
   * operations only, the same sequence on every machine.
   */
  class SplitMix64
  {
  public:
    explicit SplitMix64(std::uint64_t seed)
      : state(seed)
    {}

    std::uint64_t
    next();

    /// An index in [0, n) (n ≥ 1), by the remainder of next().
    std::size_t
    below(std::size_t n);

  private:
    std::uint64_t state;
  };

  /**
   * The p quantile of sorted values by linear interpolation between order
   * statistics (Hyndman and Fan's type 7, numpy's default).
   */
  double
  sorted_quantile(const std::vector<double> &sorted, double p);

  /// A percentile interval of the bootstrap and how many resamples it has.
  struct BootstrapInterval
  {
    double       low         = 0;
    double       high        = 0;
    unsigned int n_estimates = 0;
  };

  /**
   * Percentile bootstrap (doc/design.md §2.10): `n_resamples` times draw n
   * indices in [0, n) with replacement from SplitMix64(seed), evaluate
   * `statistic` on them (a vector of m estimates, or nullopt when it cannot
   * be evaluated, e.g. a fit fails: that resample is left out), and return
   * per estimate the (1 − level)/2 and (1 + level)/2 quantiles. An estimate
   * without resamples has NaN bounds. The same seed gives the same bits.
   */
  std::vector<BootstrapInterval>
  bootstrap_percentile_intervals(
    std::size_t                           n,
    std::size_t                           m,
    unsigned int                          n_resamples,
    std::uint64_t                         seed,
    const std::function<std::optional<std::vector<double>>(
      const std::vector<std::size_t> &)> &statistic,
    double                                level = 0.95);

  /**
   * One row of backbone_ensemble.csv: per backbone quantity the Summary
   * over specimens at amplitude s0.
   */
  struct EnsembleBackbonePoint
  {
    /// The quantities of BackbonePoint that are summarized, in column order:
    /// the first n_first_quantities before n_specimens, the others (the
    /// volumetric, lateral and grain-stress quantities) after it.
    static constexpr std::size_t                        n_quantities       = 13;
    static constexpr std::size_t                        n_first_quantities = 8;
    static const std::array<const char *, n_quantities> quantities;
    static const std::array<const char *, n_quantities> units;

    /// s0 (m).
    double amplitude = 0;
    /// mean, sd, se, ci_low, ci_high of each quantity.
    std::array<std::array<double, 5>, n_quantities> values{};
    unsigned int                                    n_specimens = 0;

    /// The field table (io/fields.h): the columns of backbone_ensemble.csv,
    /// amplitude, then `<quantity>_mean,_sd,_se,_ci_low,_ci_high` for the
    /// first n_first_quantities, then n_specimens, then the same for the
    /// others (new columns go at the end).
    template <typename Self, typename Visit>
    static void
    for_each_field(Self &self, Visit &&visit)
    {
      visit("amplitude", self.amplitude, "m");
      const std::vector<std::string> &names = column_names();
      for (std::size_t q = 0; q < n_first_quantities; ++q)
        for (std::size_t j = 0; j < 5; ++j)
          visit(names[5 * q + j].c_str(), self.values[q][j], units[q]);
      visit("n_specimens", self.n_specimens, "");
      for (std::size_t q = n_first_quantities; q < n_quantities; ++q)
        for (std::size_t j = 0; j < 5; ++j)
          visit(names[5 * q + j].c_str(), self.values[q][j], units[q]);
    }

    /// `<quantity>_<statistic>` for every quantity and statistic.
    static const std::vector<std::string> &
    column_names();
  };

  /// The value of quantity q (EnsembleBackbonePoint::quantities) of a point.
  double
  backbone_quantity(const BackbonePoint &point, std::size_t q);

  /**
   * The ensemble of a sweep: `specimens[s][k]` is amplitude k of specimen s
   * (all with the same amplitudes). `mean[k]` has every field of
   * BackbonePoint the mean over specimens (n_loops that of the first
   * specimen); `summary[k]` the rows of backbone_ensemble.csv.
   */
  struct EnsembleBackbone
  {
    std::vector<BackbonePoint>         mean;
    std::vector<EnsembleBackbonePoint> summary;
  };

  EnsembleBackbone
  ensemble_backbone(const std::vector<std::vector<BackbonePoint>> &specimens);

  /// The backbone whose points are the means over the specimens `chosen`
  /// (with repetitions) of `specimens`.
  std::vector<BackbonePoint>
  mean_backbone(const std::vector<std::vector<BackbonePoint>> &specimens,
                const std::vector<std::size_t>                &chosen);

  /// Writes backbone_ensemble.csv (17 significant digits).
  void
  write_backbone_ensemble_csv(const std::string                        &path,
                              const std::vector<EnsembleBackbonePoint> &rows);

  /**
   * Bootstrap intervals over specimens of the Hardin–Drnevich parameters
   * fitted to the mean backbone of each resample: initial_modulus (E_max),
   * ultimate_stress (σ_ult), initial_shear_modulus (G_max),
   * reference_shear_strain (γ_r), max_damping_ratio (D_max).
   */
  struct ModelIntervals
  {
    std::vector<std::pair<std::string, BootstrapInterval>> parameters;
    unsigned int                                           n_specimens = 0;
    unsigned int                                           n_resamples = 0;
    std::uint64_t                                          seed        = 0;
  };

  ModelIntervals
  bootstrap_model_intervals(
    const std::vector<std::vector<BackbonePoint>> &specimens,
    unsigned int                                   n_resamples,
    std::uint64_t                                  seed);
} // namespace cases

#endif
