// demfem: coupled DEM–FEM model of the dynamic triaxial section.
// The command-line driver: one sub-command per kind of run.

#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>

#include <cases/compare.h>
#include <cases/scene.h>
#include <cases/triaxial.h>
#include <dem/exceptions.h>
#include <dem/kernel_set.h>

#include <cstring>
#include <iostream>
#include <string>
#include <vector>

namespace
{
  const char *usage =
    R"(demfem: coupled DEM-FEM model of the dynamic triaxial section

usage:
  demfem run FILE.prm [--output DIR]     the dynamic triaxial test at one
                                          amplitude: settle, consolidate, cycle
  demfem sweep FILE.prm [--output DIR]   the amplitudes of the file, then the
                                          backbone and the Hardin-Drnevich fit
                                          (mpirun -np K spreads the amplitudes)
  demfem compare FILE.prm [--output DIR] the sweep with rigid walls and with
                                          the elastic frame side by side:
                                          comparison.csv and plots
  demfem restart CHECKPOINT              continues a run from its checkpoint
                                          (DIR/checkpoint.h5)
  demfem scene FILE.prm [--output DIR]   a free DEM scene (particles file, walls)
  demfem <command> --print-parameters     every entry of <command> with its
                                          documentation, unit and range
  demfem --help                           this text

Results go to the output directory of the .prm file (relative to the working
directory) unless --output DIR is given. Errors in the input stop the run
before anything is written; the exit status is then non-zero.
)";

  int
  fail(const std::string &message)
  {
    std::cerr << "demfem: error: " << message << '\n';
    return 1;
  }
} // namespace


int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  dealii::deal_II_exceptions::disable_abort_on_exception();

  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" ||
      args[0] == "help")
    {
      std::cout << usage;
      return args.empty() ? 1 : 0;
    }
  const std::string command = args[0];
  std::string       file, output;
  bool              print_parameters = false;
  for (std::size_t k = 1; k < args.size(); ++k)
    {
      if (args[k] == "--print-parameters")
        print_parameters = true;
      else if (args[k] == "--output")
        {
          if (k + 1 == args.size())
            return fail("--output needs a directory");
          output = args[++k];
        }
      else if (!args[k].empty() && args[k][0] == '-')
        return fail("unknown option '" + args[k] + "' (see demfem --help)");
      else if (file.empty())
        file = args[k];
      else
        return fail("more than one parameter file given ('" + file + "', '" +
                    args[k] + "')");
    }

  try
    {
      // DEMFEM_KERNELS (dem/kernel_set.h) is checked before anything is
      // read or written.
      dem::selected_kernel_set();
      if (command == "scene")
        {
          if (print_parameters)
            {
              cases::print_scene_parameters(std::cout);
              return 0;
            }
          if (file.empty())
            return fail("demfem scene needs a parameter file");
          cases::run_scene(cases::read_scene_parameters(file, output));
          return 0;
        }
      if (command == "restart")
        {
          if (file.empty())
            return fail("demfem restart needs a checkpoint file");
          cases::install_signal_handlers();
          cases::restart_triaxial(file);
          return 0;
        }
      if (command == "run" || command == "sweep" || command == "compare")
        {
          if (print_parameters)
            {
              cases::print_triaxial_parameters(std::cout);
              return 0;
            }
          if (file.empty())
            return fail("demfem " + command + " needs a parameter file");
          cases::TriaxialParameters parameters;
          try
            {
              parameters =
                cases::read_triaxial_parameters(file, command != "run", output);
            }
          catch (const dem::Error &e)
            {
              // Every rank reads the same file and fails alike: one message.
              const bool first =
                dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
              return first ? fail(e.what()) : 1;
            }
          cases::install_signal_handlers();
          if (command == "run")
            cases::run_triaxial(parameters);
          else if (command == "compare")
            cases::run_compare(parameters);
          else
            cases::run_sweep(parameters);
          return 0;
        }
      return fail("unknown command '" + command + "' (see demfem --help)");
    }
  catch (const cases::Stopped &e)
    {
      std::cout << e.what() << std::endl;
      return 0;
    }
  catch (const cases::Interrupted &e)
    {
      std::cerr << "demfem: stopped: " << e.what() << '\n';
      return 130;
    }
  catch (const dem::Error &e)
    {
      return fail(e.what());
    }
  catch (const dealii::ExceptionBase &e)
    {
      std::cerr << "demfem: error:\n";
      e.print_info(std::cerr);
      return 1;
    }
  catch (const std::exception &e)
    {
      return fail(e.what());
    }
}
