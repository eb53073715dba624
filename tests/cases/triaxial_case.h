// A parameter file of the triaxial protocol in a temporary directory, for
// the tests of tests/cases and tests/coupling.
#ifndef tests_cases_triaxial_case_h
#define tests_cases_triaxial_case_h

#include <cases/triaxial.h>
#include <cases/triaxial_parameters.h>
#include <dem/exceptions.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace test_support
{
  /// A temporary directory holding one parameter file (case.prm); outputs
  /// go to its out/. Plots are off. Removed with the object.
  struct Case
  {
    std::filesystem::path dir;

    explicit Case(const std::string &prm)
    {
      static int counter = 0;
      dir                = std::filesystem::temp_directory_path() /
            ("demfem_case_" + std::to_string(::getpid()) + "_" +
             std::to_string(counter++));
      std::filesystem::remove_all(dir);
      std::filesystem::create_directories(dir);
      std::ofstream(dir / "case.prm") << prm;
      setenv("DEMFEM_NO_PLOTS", "1", 1);
    }

    ~Case()
    {
      std::filesystem::remove_all(dir);
    }

    cases::TriaxialParameters
    parameters(const bool sweep = false) const
    {
      return cases::read_triaxial_parameters((dir / "case.prm").string(),
                                             sweep,
                                             (dir / "out").string());
    }

    /// The case's specimen built, settled and consolidated, and its
    /// cyclic phase run into out/.
    cases::CyclicResult
    run_cyclic() const
    {
      const cases::TriaxialParameters p     = parameters();
      cases::SpecimenState            state = cases::build_specimen(p);
      cases::settle_and_consolidate(state, p, "");
      std::filesystem::create_directories(dir / "out");
      return cases::run_cyclic(state,
                               p.cyclic.amplitude,
                               p,
                               (dir / "out").string());
    }

    /// The input error of the file, or "" if it reads.
    std::string
    error(const bool sweep = false) const
    {
      try
        {
          parameters(sweep);
        }
      catch (const dem::Error &e)
        {
          return e.what();
        }
      return "";
    }
  };
} // namespace test_support

#endif
