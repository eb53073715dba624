#ifndef cases_plausibility_h
#define cases_plausibility_h

#include <cases/triaxial_parameters.h>
#include <dem/material.h>
#include <dem/particle_store.h>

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
    /// The inertial number I of the cyclic loading (doc/design.md §2.6.1):
    /// quasi-static below it.
    constexpr double max_inertial_number = 1e-3;
  } // namespace plausibility

  /**
   * The inertial number I = ε̇ d sqrt(ρ/p) of a cyclic run (doc/design.md
   * §2.6.1), with ε̇ = 2π f ε_a the peak strain rate of the measured strain
   * amplitude ε_a, d the mean equivalent-area grain diameter 2 sqrt(a b),
   * ρ the mass-weighted mean grain density and p the confining pressure.
   * value is NaN when p ≤ 0.
   */
  struct InertialNumber
  {
    double value       = 0;
    double strain_rate = 0;
    double diameter    = 0;
    double density     = 0;
    double pressure    = 0;
  };

  InertialNumber
  inertial_number(const dem::ParticleStore         &particles,
                  const std::vector<dem::Material> &materials,
                  double                            strain_amplitude,
                  double                            frequency,
                  double                            pressure);

  /// The warning when I exceeds plausibility::max_inertial_number.
  std::vector<std::string>
  inertial_number_warnings(const InertialNumber &inertial);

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
