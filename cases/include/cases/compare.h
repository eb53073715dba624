#ifndef cases_compare_h
#define cases_compare_h

#include <cases/analysis.h>
#include <cases/ensemble_statistics.h>
#include <cases/triaxial_parameters.h>

#include <string>
#include <vector>

namespace cases
{
  /// One row of comparison.csv: a quantity of the rigid and the elastic run
  /// (with several specimens: their means, doc/design.md §2.11).
  struct ComparisonRow
  {
    std::string quantity;
    /// s0 of the row's amplitude; NaN for the fitted model's parameters.
    double amplitude = 0;
    double rigid     = 0;
    double elastic   = 0;
    /// The paired relative differences (elastic − rigid)/|rigid| over the
    /// specimens, their mean and 95 % interval, and whether the interval
    /// excludes zero.
    PairedDifference paired;
  };

  /**
   * The rows of comparison.csv from the backbones of the specimens
   * (`rigid[s][k]`, `elastic[s][k]`: amplitude k of specimen s, both from
   * the same specimen s): per amplitude the strain and stress amplitudes,
   * the secant modulus and the damping ratio; then the Hardin–Drnevich
   * parameters (E_max, sigma_ult, G_max, gamma_r, D_max, r_squared) fitted
   * to the mean backbones, where both could be fitted, their paired
   * differences from the specimens whose two sweeps could be fitted; then
   * per amplitude the volumetric and lateral strain amplitudes and drifts
   * and the grains' stress amplitude (doc/design.md §2.6 item 6).
   */
  std::vector<ComparisonRow>
  compare_ensembles(const std::vector<std::vector<BackbonePoint>> &rigid,
                    const std::vector<std::vector<BackbonePoint>> &elastic);

  /// compare_ensembles() of one specimen.
  std::vector<ComparisonRow>
  compare_backbones(const std::vector<BackbonePoint> &rigid,
                    const std::vector<BackbonePoint> &elastic);

  /**
   * Writes comparison.csv: `quantity,amplitude,rigid,elastic,difference,
   * relative_difference,n_specimens,relative_difference_ci_low,
   * relative_difference_ci_high,resolved` (difference = elastic − rigid;
   * relative_difference the mean paired relative difference, with one
   * specimen (elastic − rigid)/|rigid|; the interval empty and resolved
   * `false` with fewer than two specimens).
   */
  void
  write_comparison_csv(const std::string                &path,
                       const std::vector<ComparisonRow> &rows);

  /// The verdict table of `demfem compare`: per row the mean difference, its
  /// interval, resolved or not, and the specimens a 95 % interval of
  /// ±@p half_width (a relative difference; 0.03: ±3 %) needs.
  void
  print_comparison_verdict(std::ostream                     &out,
                           const std::vector<ComparisonRow> &rows,
                           double                            half_width = 0.03);

  /**
   * `demfem compare`: the sweep of the file with rigid servo-controlled walls
   * (DIR/rigid) and with the elastic frame (DIR/elastic), the same specimen,
   * protocol and amplitudes; then comparison.csv, comparison.png (backbones,
   * G/G_max, D), comparison_loops.png (the loops side by side) and
   * deformed_frame.png (the grains in the deformed membranes and platens at
   * the peak of the largest amplitude) in DIR.
   */
  void
  run_compare(const TriaxialParameters &parameters);
} // namespace cases

#endif
