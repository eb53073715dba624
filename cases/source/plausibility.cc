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


  void
  report_warnings(const std::vector<std::string> &warnings)
  {
    for (const std::string &w : warnings)
      std::cerr << "warning: " << w << '\n';
    std::cerr.flush();
  }
} // namespace cases
