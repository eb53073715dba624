#ifndef cases_scene_h
#define cases_scene_h

#include <dem/material.h>
#include <dem/system.h>
#include <dem/wall.h>

#include <ostream>
#include <string>
#include <vector>

namespace cases
{
  /**
   * `demfem scene FILE.prm`: a free DEM scene from a particles file, walls
   * and materials (the research and verification harness).
   */
  struct SceneParameters
  {
    std::string                parameter_file;
    std::string                particles_file;
    std::string                output_directory;
    double                     end_time                  = 0;
    double                     output_interval           = 0;
    double                     initial_overlap_tolerance = 0.01;
    dem::SystemParameters      system;
    std::vector<dem::Material> materials;
    std::vector<dem::Wall>     walls;
    /// Every parameter as used, in .prm form.
    std::string parameters_text;
  };

  /// Reads and checks a scene file; `output_directory` overrides the file's
  /// entry when not empty. Nothing is written.
  SceneParameters
  read_scene_parameters(const std::string &parameter_file,
                        const std::string &output_directory = "");

  /// Every entry with its documentation, unit and range (one material and
  /// one wall subsection stand for all).
  void
  print_scene_parameters(std::ostream &out);

  /// Runs the scene and writes particles.csv, walls.csv, parameters.prm,
  /// the final snapshot and its picture into the output directory.
  void
  run_scene(const SceneParameters &parameters);
} // namespace cases

#endif
