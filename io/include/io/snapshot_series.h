#ifndef io_snapshot_series_h
#define io_snapshot_series_h

#include <dem/system.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

// Particle snapshots as HDF5 files with an XDMF time series for ParaView
// (doc/design.md §3 "Outputs"); each file is complete or absent
// (io/atomic_file.h).

namespace io
{
  /**
   * Particle snapshots for ParaView: `<directory>/<basename>_000000.h5`,
   * `_000001.h5`, … and the time series `<directory>/<basename>.xdmf`
   * (XDMF 3) that references them by relative name (open the .xdmf).
   *
   * Each snapshot holds, in id order: the particle centres as a point set
   * (grid `centres`) and each particle's outline as a polygon of
   * `vertices_per_particle` vertices on its boundary, so that ellipses look
   * like ellipses (grid `particles`); both carry id, shape (0 disk,
   * 1 ellipse), material, θ, semi-axes a and b, velocity, angular
   * velocity, contact force, torque and the sum of the contact force
   * magnitudes. A third grid `walls` has the wall segments with the wall
   * index and the segment forces.
   *
   * HDF5 layout: /time; /particles/{position (N×3), vertex, id, shape,
   * material, theta, semi_major, semi_minor, velocity (N×3),
   * angular_velocity, force (N×3), torque, contact_force};
   * /outline/{points (24N×3), connectivity (N×24)}; /walls/{points,
   * connectivity, wall, force}. Checked with ParaView 5.11 (Xdmf3 readers
   * and the XDMF 2 reader).
   */
  class SnapshotSeries
  {
  public:
    /// `basename` may hold letters, digits, '.', '_' and '-'. The directory
    /// must exist. Nothing is written before the first snapshot.
    SnapshotSeries(std::string  directory,
                   std::string  basename,
                   unsigned int vertices_per_particle = 24);

    /// Writes the next snapshot file, then rewrites the .xdmf.
    void
    write(const dem::System &system, double time);

    void
    write(const dem::System &system)
    {
      write(system, system.time());
    }

    /**
     * After a restart from a checkpoint at `time`: takes over the snapshots
     * already in the directory up to `time`, deletes the later ones and
     * rewrites the .xdmf; the next write() continues the numbering.
     */
    void
    resume(double time);

    std::size_t
    size() const
    {
      return entries.size();
    }

    /// Path of the .xdmf file.
    std::string
    xdmf_path() const;

    /// Path of snapshot k.
    std::string
    snapshot_path(std::size_t k) const;

  private:
    struct Entry
    {
      double        time;
      std::uint64_t n_particles, n_wall_points, n_wall_segments;
    };

    void
    write_xdmf() const;

    std::string        directory;
    std::string        basename;
    unsigned int       vertices;
    std::vector<Entry> entries;
  };

} // namespace io

#endif
