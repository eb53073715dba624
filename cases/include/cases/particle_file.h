#ifndef cases_particle_file_h
#define cases_particle_file_h

#include <dem/material.h>
#include <dem/particle_store.h>
#include <dem/system.h>

#include <ostream>
#include <string>
#include <vector>

namespace cases
{
  /// The header a particles file must start with (an interface).
  inline constexpr const char *particle_file_header =
    "shape,x,y,theta,vx,vy,omega,r,a,b,material";

  /**
   * Reads a particles file: the header above, then one particle per line.
   * `shape` is disk (uses r) or ellipse (uses a ≥ b > 0); the unused size
   * fields may be empty. The density comes from the material. Throws
   * dem::Error naming the file and line for a wrong header, a wrong number of
   * fields, a field that is not a finite number, a non-positive size, b > a,
   * an unknown material.
   */
  dem::ParticleStore
  read_particle_file(const std::string                &path,
                     const std::vector<dem::Material> &materials);

  /// Writes particles in the same format (particle order by id).
  void
  write_particle_file(std::ostream &out, const dem::ParticleStore &particles);

  /**
   * The System of a particles file: an initial overlap beyond `tolerance`
   * of the smaller radius becomes a dem::Error naming the lines of `path`.
   */
  dem::System
  make_system(dem::ParticleStore                particles,
              const std::vector<dem::Material> &materials,
              const std::vector<dem::Wall>     &walls,
              dem::SystemParameters             parameters,
              const std::string                &path,
              double                            tolerance);

  /// One row per particle, by id: time,id,x,y,theta,vx,vy,omega,fx,fy,torque.
  inline constexpr const char *particle_history_header =
    "time,id,x,y,theta,vx,vy,omega,fx,fy,torque";
  void
  write_particle_rows(std::ostream &out, const dem::System &system);

  /// One row per wall: time,wall,fx,fy (force the grains exert on it).
  inline constexpr const char *wall_history_header = "time,wall,fx,fy";
  void
  write_wall_rows(std::ostream &out, const dem::System &system);

  /// A picture-ready snapshot for plots/plot_specimen.py:
  /// id,shape,x,y,theta,r,a,b,material,contact_force.
  void
  write_snapshot(const std::string &path, const dem::System &system);

  /// The walls as segments for plots/plot_specimen.py: wall,x0,y0,x1,y1.
  void
  write_boundary(const std::string &path, const std::vector<dem::Wall> &walls);
} // namespace cases

#endif
