#include <cases/plausibility.h>
#include <cases/run_support.h>
#include <dem/laws/law_registry.h>

#include <cmath>
#include <iostream>
#include <set>

// Values the parameter file admits but that are probably not meant: the
// thresholds are in cases/include/cases/plausibility.h.

namespace cases
{
  std::vector<std::string>
  specimen_warnings(const TriaxialParameters &p, const double time_step)
  {
    using namespace plausibility;
    std::vector<std::string> warnings;
    const double             pressure = p.consolidation.confining_pressure;
    std::set<unsigned>       grains{p.specimen.disk_material};
    if (p.specimen.ellipse_fraction > 0)
      grains.insert(p.specimen.ellipse_material);
    const double k_n =
      dem::law_values<dem::LinearNormalLaw>(p.system.contact)[0];
    const bool from_spring = p.system.contact.normal_law == "linear" && k_n > 0;
    for (const unsigned k : grains)
      if (pressure > 0 && k < p.materials.size())
        {
          const dem::Material &m = p.materials[k];
          const double         e_star =
            from_spring ?
                      4 * k_n / M_PI :
                      m.young_modulus / (2 * (1 - m.poisson_ratio * m.poisson_ratio));
          const double kappa = e_star / pressure;
          if (kappa >= min_stiffness_number && kappa <= max_stiffness_number)
            continue;
          const std::string source =
            from_spring ?
              "contact/linear normal stiffness = " + short_number(k_n) +
                " Pa (E* = 4 k_n/pi = " + short_number(e_star) + " Pa)" :
              "material " + std::to_string(k) +
                "/young modulus = " + short_number(m.young_modulus) +
                " Pa (E* = E/(2(1 - nu^2)) = " + short_number(e_star) + " Pa)";
          warnings.push_back(
            "stiffness number E*/p = " + short_number(kappa) + " of " + source +
            " against consolidation/confining pressure = " +
            short_number(pressure) + " Pa lies outside [" +
            short_number(min_stiffness_number) + ", " +
            short_number(max_stiffness_number) +
            "], the range the contact laws are meant for; plausible: p in [" +
            short_number(e_star / max_stiffness_number) + ", " +
            short_number(e_star / min_stiffness_number) +
            "] Pa for this E* (p and E are in Pa; cases/README.md, Particle "
            "stiffness, scaled)");
        }
    if (time_step > 0 && p.cyclic.frequency > 0)
      {
        const double steps = p.period() / time_step;
        if (steps < min_steps_per_cycle || steps > max_steps_per_cycle)
          warnings.push_back(
            "time/time step = " + short_number(time_step) + " s gives " +
            short_number(steps) + " steps per loading cycle (period " +
            short_number(p.period()) + " s of cyclic loading/frequency = " +
            short_number(p.cyclic.frequency) + " Hz), outside [" +
            short_number(min_steps_per_cycle) + ", " +
            short_number(max_steps_per_cycle) +
            "]; plausible: a frequency in [" +
            short_number(1 / (max_steps_per_cycle * time_step)) + ", " +
            short_number(1 / (min_steps_per_cycle * time_step)) +
            "] Hz for this step" +
            (steps > max_steps_per_cycle ?
               std::string(" (or stiffer-than-meant grains: see the "
                           "stiffness number)") :
               std::string(" (the loops need many steps per cycle)")));
      }
    return warnings;
  }


  std::vector<std::string>
  amplitude_warnings(const TriaxialParameters &p, const double amplitude)
  {
    using namespace plausibility;
    std::vector<std::string> warnings;
    const double h      = 2 * p.specimen.particle_radius * p.specimen.height;
    const double strain = amplitude / h;
    if (strain < min_strain_amplitude || strain > max_strain_amplitude)
      warnings.push_back(
        "amplitude s0 = " + short_number(amplitude) +
        " m is a strain amplitude s0/h = " + short_number(strain) +
        " of the specimen height h = " + short_number(h) + " m, outside [" +
        short_number(min_strain_amplitude) + ", " +
        short_number(max_strain_amplitude) + "]; plausible: s0 in [" +
        short_number(min_strain_amplitude * h) + ", " +
        short_number(max_strain_amplitude * h) + "] m (s0 is in m)");
    return warnings;
  }


  InertialNumber
  inertial_number(const dem::ParticleStore         &particles,
                  const std::vector<dem::Material> &materials,
                  const double                      strain_amplitude,
                  const double                      frequency,
                  const double                      pressure)
  {
    // §2.6.1: I = ε̇ d sqrt(ρ/p), d the number mean of 2 sqrt(a b), ρ the
    // mass-weighted mean.
    InertialNumber result;
    double         diameters = 0, mass = 0, mass_density = 0;
    for (std::size_t i = 0; i < particles.size(); ++i)
      {
        diameters +=
          2 * std::sqrt(particles.semi_major[i] * particles.semi_minor[i]);
        mass += particles.mass[i];
        mass_density +=
          particles.mass[i] * materials.at(particles.material[i]).density;
      }
    const double n     = static_cast<double>(particles.size());
    result.diameter    = n > 0 ? diameters / n : 0;
    result.density     = mass > 0 ? mass_density / mass : 0;
    result.pressure    = pressure;
    result.strain_rate = 2 * M_PI * frequency * strain_amplitude;
    result.value       = pressure > 0 ? result.strain_rate * result.diameter *
                                    std::sqrt(result.density / pressure) :
                                        std::nan("");
    return result;
  }


  std::vector<std::string>
  inertial_number_warnings(const InertialNumber &inertial)
  {
    using namespace plausibility;
    std::vector<std::string> warnings;
    if (inertial.value > max_inertial_number)
      warnings.push_back(
        "inertial number I = strain rate * d * sqrt(rho/p) = " +
        short_number(inertial.value) + " (peak strain rate " +
        short_number(inertial.strain_rate) +
        " 1/s, d = " + short_number(inertial.diameter) +
        " m, rho = " + short_number(inertial.density) +
        " kg/m^3, p = " + short_number(inertial.pressure) + " Pa) exceeds " +
        short_number(max_inertial_number) +
        ": the loading is not quasi-static, the loops carry inertia; "
        "plausible: cyclic loading/frequency below " +
        short_number(max_inertial_number / inertial.value) +
        " times the present one (I is proportional to it; doc/design.md "
        "§2.6.1)");
    return warnings;
  }


  void
  report_warnings(const std::vector<std::string> &warnings)
  {
    for (const std::string &w : warnings)
      std::cerr << "warning: " << w << '\n';
    std::cerr.flush();
  }
} // namespace cases
