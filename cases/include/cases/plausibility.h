#ifndef cases_plausibility_h
#define cases_plausibility_h

#include <cases/triaxial_parameters.h>

#include <string>
#include <vector>

namespace cases
{
  /**
   * Plausibility of a triaxial case: values every check of the parameter
   * file admits but that are probably not what was meant (a confining
   * pressure in kPa, an amplitude in mm). They do not stop the run; each
   * warning says what it saw, the plausible range and what to change. They
   * go to standard error and to run.json's "warnings".
   */
  namespace plausibility
  {
    /// The stiffness number κ = E*/p of the grain contacts (E* of two equal
    /// grains, E/(2(1 − ν²)); for the linear law with an explicit stiffness
    /// k_n the E* = 4 k_n/π it stands for) is meant to lie in this range:
    /// below it the overlaps exceed ~1 % of the radius, beyond the
    /// small-overlap contact laws (cases/README.md: the shipped cases have
    /// κ ≈ 500–1000, quartz at 100 kPa ≈ 4·10⁵); above it the grains are
    /// so stiff against p that p was probably meant in kPa (or E in MPa).
    constexpr double min_stiffness_number = 50;
    constexpr double max_stiffness_number = 1e7;
    /// The strain amplitude s0/h of the cyclic loading, as a fraction.
    constexpr double min_strain_amplitude = 1e-7;
    constexpr double max_strain_amplitude = 0.03;
    /// Time steps per loading cycle.
    constexpr double min_steps_per_cycle = 100;
    constexpr double max_steps_per_cycle = 1e7;
  } // namespace plausibility

  /// The warnings on the materials against p and on the time step against
  /// the loading period (time_step: the step the system runs with).
  std::vector<std::string>
  specimen_warnings(const TriaxialParameters &p, double time_step);

  /// The warnings on an amplitude s0 (m) against the specimen height.
  std::vector<std::string>
  amplitude_warnings(const TriaxialParameters &p, double amplitude);

  /// Writes each warning to standard error as "warning: ...".
  void
  report_warnings(const std::vector<std::string> &warnings);
} // namespace cases

#endif
