#ifndef cases_triaxial_outputs_h
#define cases_triaxial_outputs_h

// The triaxial run's console lines and pictures, shared by the protocol
// (triaxial.cc) and the sweep (sweep.cc). Private to cases/.

#include <cases/specimen_boundary.h>
#include <cases/triaxial_parameters.h>
#include <dem/system.h>

#include <string>

namespace cases
{
  /// A line on standard output, whole even with parallel runs.
  void
  say(const std::string &line);

  /// parameters.prm: the parameter text the run was started with.
  void
  write_parameters(const std::string &directory, const TriaxialParameters &p);

  /// NAME.csv (the grains), boundary_NAME.csv (the walls the grains
  /// touch), frame_NAME.csv (the FE frame's deformed cells, if elastic) and
  /// NAME.png of them all.
  void
  picture(const dem::System      &system,
          const SpecimenBoundary &boundary,
          const std::string      &directory,
          const std::string      &name,
          const std::string      &title);
} // namespace cases

#endif
