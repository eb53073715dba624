#include <deal.II/base/exceptions.h>
#include <deal.II/base/parameter_handler.h>

#include <cases/dem_parameters.h>
#include <cases/parameter_file.h>
#include <cases/particle_file.h>
#include <cases/run_support.h>
#include <cases/scene.h>
#include <dem/exceptions.h>
#include <dem/system.h>

#include <io/atomic_file.h>

#include <iostream>

namespace cases
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  namespace
  {
    void
    declare_scene(ParameterHandler  &prm,
                  const unsigned int n_materials,
                  const unsigned int n_walls)
    {
      prm.enter_subsection("scene");
      prm.declare_entry("particles file",
                        "particles.csv",
                        Patterns::Anything(),
                        "Particles to start from (header shape,x,y,theta,vx,"
                        "vy,omega,r,a,b,material), relative to the .prm file.");
      prm.declare_entry("end time",
                        "0.01",
                        Patterns::Double(0),
                        "Simulated time to run, in s.");
      prm.declare_entry("time step",
                        "auto",
                        Patterns::Anything(),
                        "Time step in s, or auto = safety x min(Rayleigh, "
                        "spring limit) (doc/design.md 2.5). A larger value is "
                        "refused.");
      prm.declare_entry("time step safety",
                        "0.2",
                        Patterns::Double(1e-6, 1),
                        "Safety factor f in (0, 1] of the stable time step.");
      prm.declare_entry("output interval",
                        "1e-4",
                        Patterns::Double(1e-300),
                        "Simulated time between outputs, in s (> 0).");
      prm.declare_entry("gravity",
                        "0, -9.81",
                        Patterns::Anything(),
                        "Gravitational acceleration 'gx, gy' in m/s^2.");
      prm.declare_entry("output directory",
                        "out",
                        Patterns::Anything(),
                        "Where results go, relative to the working directory "
                        "(demfem --output DIR overrides it).");
      prm.leave_subsection();
      declare_contact_parameters(prm);
      declare_numerics_parameters(prm);
      declare_material_parameters(prm, n_materials);
      declare_wall_parameters(prm, n_walls);
    }
  } // namespace


  SceneParameters
  parse_scene_parameters(const std::string &parameter_file,
                         const std::string &output_directory)
  {
    const ParameterFileScan scan = scan_parameter_file(parameter_file);
    scan.require_contiguous("material", 1);
    scan.require_contiguous("wall");
    const unsigned int n_materials = std::max(1u, scan.count("material"));
    ParameterHandler   prm;
    declare_scene(prm, n_materials, scan.count("wall"));
    parse_parameter_file(prm, parameter_file);

    SceneParameters p;
    p.parameter_file = parameter_file;
    prm.enter_subsection("scene");
    p.particles_file =
      resolve_path(prm.get("particles file"), directory_of(parameter_file));
    p.end_time                = prm.get_double("end time");
    p.output_interval         = prm.get_double("output interval");
    p.system.time_step        = parse_auto_or_number(prm.get("time step"),
                                              "scene/time step",
                                              1e-300,
                                              1e300);
    p.system.time_step_safety = prm.get_double("time step safety");
    p.system.gravity = parse_vector(prm.get("gravity"), "scene/gravity");
    p.output_directory =
      output_directory.empty() ? prm.get("output directory") : output_directory;
    if (!output_directory.empty())
      prm.set("output directory", output_directory);
    prm.leave_subsection();
    if (p.output_directory.empty())
      throw dem::Error("entry 'scene/output directory' is empty");

    p.system.contact = parse_contact_parameters(prm);
    parse_numerics_parameters(prm, p.system);
    prm.enter_subsection("numerics");
    p.initial_overlap_tolerance = prm.get_double("initial overlap tolerance");
    prm.leave_subsection();
    p.materials = parse_material_parameters(prm, n_materials);
    p.walls     = parse_wall_parameters(prm, scan.count("wall"), n_materials);
    p.parameters_text = parameters_as_text(prm);
    return p;
  }


  SceneParameters
  read_scene_parameters(const std::string &parameter_file,
                        const std::string &output_directory)
  {
    // A value the pattern admits but get_double() cannot convert (1e-400)
    // comes as a deal.II exception: make it a dem::Error too.
    try
      {
        return parse_scene_parameters(parameter_file, output_directory);
      }
    catch (const dealii::ExceptionBase &e)
      {
        std::ostringstream info;
        e.print_info(info);
        std::string message;
        for (const char c : info.str())
          message += (c == '\n') ? ' ' : c;
        throw dem::Error("parameter file '" + parameter_file + "': " + message);
      }
  }



  void
  print_scene_parameters(std::ostream &out)
  {
    ParameterHandler prm;
    declare_scene(prm, 1, 1);
    print_documented_parameters(out, prm);
  }


  void
  run_scene(const SceneParameters &p)
  {
    // Everything that can be wrong with the input is found before the first
    // file is written.
    dem::ParticleStore particles =
      read_particle_file(p.particles_file, p.materials);
    dem::System system = make_system(std::move(particles),
                                     p.materials,
                                     p.walls,
                                     p.system,
                                     p.particles_file,
                                     p.initial_overlap_tolerance);
    io::prepare_output_directory(p.output_directory);

    const std::string dir = p.output_directory + "/";
    io::AtomicFile    parameters(dir + "parameters.prm");
    parameters.stream() << p.parameters_text;
    parameters.commit();
    io::AtomicFile particle_history(dir + "particles.csv");
    io::AtomicFile wall_history(dir + "walls.csv");
    particle_history.stream() << particle_history_header << '\n';
    wall_history.stream() << wall_history_header << '\n';

    std::cout << "scene: " << system.particles().size() << " particles, "
              << system.walls().size() << " walls, time step "
              << system.time_step() << " s (stable "
              << system.time_step_limits().stable() << " s), "
              << static_cast<long>(p.end_time / system.time_step())
              << " steps\n";

    double last_output = -1;
    auto   output      = [&]() {
      write_particle_rows(particle_history.stream(), system);
      write_wall_rows(wall_history.stream(), system);
      last_output = system.time();
    };
    output();
    double   next_output = p.output_interval;
    Progress progress("scene", 0, p.end_time);
    try
      {
        while (system.time() < p.end_time - 0.5 * system.time_step())
          {
            system.step();
            if (system.time() >= next_output - 0.5 * system.time_step())
              {
                output();
                next_output += p.output_interval;
              }
            progress.update(system.time());
          }
      }
    catch (const dem::Error &)
      {
        // Keep the histories up to the last good output, then report.
        progress.finish();
        particle_history.commit();
        wall_history.commit();
        throw;
      }
    progress.finish();
    if (system.time() > last_output + 0.5 * system.time_step())
      output(); // the end time, if it is not an output time
    particle_history.commit();
    wall_history.commit();
    write_snapshot(dir + "snapshot_final.csv", system);
    write_boundary(dir + "boundary_final.csv", system.walls());
    run_plot("plot_specimen.py",
             {dir + "snapshot_final.csv",
              "--boundary",
              dir + "boundary_final.csv",
              "--output",
              dir + "specimen_final.png",
              "--title",
              "t = " + std::to_string(system.time()) + " s"});
    std::cout << "scene: done at t = " << system.time() << " s; results in "
              << p.output_directory
              << written_files(p.output_directory,
                               {"particles.csv",
                                "walls.csv",
                                "parameters.prm",
                                "specimen_final.png"})
              << "\n";
  }
} // namespace cases
