#ifndef cases_compare_h
#define cases_compare_h

#include <cases/analysis.h>
#include <cases/triaxial_parameters.h>

#include <string>
#include <vector>

namespace cases
{
  /// One row of comparison.csv: a quantity of the rigid and the elastic run.
  struct ComparisonRow
  {
    std::string quantity;
    /// s0 of the row's amplitude; NaN for the fitted model's parameters.
    double amplitude = 0;
    double rigid     = 0;
    double elastic   = 0;
  };

  /**
   * The rows of comparison.csv from the two backbones: per amplitude the
   * strain and stress amplitudes, the secant modulus and the damping ratio;
   * then the Hardin–Drnevich parameters of each fit (E_max, sigma_ult,
   * G_max, gamma_r, D_max, r_squared) where both sweeps could be fitted.
   */
  std::vector<ComparisonRow>
  compare_backbones(const std::vector<BackbonePoint> &rigid,
                    const std::vector<BackbonePoint> &elastic);

  /// Writes comparison.csv: `quantity,amplitude,rigid,elastic,difference,
  /// relative_difference` (difference = elastic − rigid, relative to rigid).
  void
  write_comparison_csv(const std::string                &path,
                       const std::vector<ComparisonRow> &rows);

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
