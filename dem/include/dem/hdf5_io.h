#ifndef dem_hdf5_io_h
#define dem_hdf5_io_h

#include <dem/system.h>

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

// HDF5 output of the DEM (doc/design.md §3 "Outputs"): checkpoints, particle
// snapshots with their XDMF time series for ParaView, and time histories.
// Every file is complete or absent: it is built in memory (the HDF5 core
// driver), written to `<file>.part` and renamed into place; a failed write
// (disk full, unwritable directory) throws dem::Error naming the file and
// leaves what was on disk before. The HDF5 calls are serialised by one lock,
// so the writers may be used from the threads of a parallel sweep. HDF5
// itself stays out of this header.

namespace dem
{
  /**
   * A restart point: the complete DEM state (every field of SystemState, the
   * doubles bit for bit) and what the protocol adds under names of its own:
   * the phase, the parameter file text, servo histories, FE state vectors,
   * the random-generator state, …
   *
   * Names are any non-empty text without '/' and other than ".".
   */
  struct Checkpoint
  {
    SystemState                                       state;
    std::map<std::string, std::vector<double>>        reals;
    std::map<std::string, std::vector<std::uint64_t>> integers;
    /// Byte strings: any bytes, NUL included.
    std::map<std::string, std::string> strings;
  };

  /**
   * Writes a checkpoint so that a crash at any moment leaves a good one on
   * disk: the file is written to `<path>.part` and synced; a valid checkpoint
   * already at `path` becomes `<path>.previous` (replacing the one before);
   * then `<path>.part` is renamed to `path` and the directory is synced. At
   * every instant `path` is either the old or the new checkpoint, complete.
   *
   * The file is a standard HDF5 file (h5dump and h5py read it) whose
   * 512-byte user block holds a text header: the format, the file size and
   * a 64-bit FNV-1a checksum of everything after the header. Inside:
   * /state/particles/<ParticleStore array>, /state/<SystemState field>
   * (points as n×2, lists of point lists as `counts` + `points`), and the
   * groups /reals, /integers and /strings (bytes as uint8) by name.
   *
   * Throws dem::Error if a name is not allowed, the state is inconsistent or
   * the file cannot be written (then nothing on disk has changed).
   */
  void
  write_checkpoint(const std::string &path, const Checkpoint &checkpoint);

  /**
   * Reads a checkpoint. The header, the size and the checksum are checked
   * before HDF5 sees a byte, then every dataset's type and shape and the
   * consistency of the state (sizes, indices in range). A missing,
   * truncated, corrupt or foreign file gives a dem::Error naming it.
   */
  Checkpoint
  read_checkpoint(const std::string &path);

  /// `<path>.previous`: where write_checkpoint keeps the checkpoint before.
  std::string
  previous_checkpoint_path(const std::string &path);

  /**
   * read_checkpoint(path), or the previous checkpoint if `path` is missing
   * or bad; the error names both files if neither is good. `used_path`, if
   * given, receives the file that was read.
   */
  Checkpoint
  read_latest_checkpoint(const std::string &path,
                         std::string       *used_path = nullptr);

  /**
   * Checks that `state` belongs to a System built from the same inputs as
   * `system` (particle and wall counts, wall vertex counts, materials and
   * indices in range), so that System::restore_state can take it; throws
   * dem::Error naming `where` otherwise.
   */
  void
  check_state_fits(const System      &system,
                   const SystemState &state,
                   const std::string &where);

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
    write(const System &system, double time);

    void
    write(const System &system)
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

  /**
   * A time history by columns, for `<name>.h5` beside the CSV: numeric
   * columns (doubles) and text columns (e.g. `phase`), all of the same
   * length. Each column is a 1-D dataset at the root named after it (text
   * as UTF-8 strings); the root attributes `columns` and `text_columns`
   * list the names in order.
   */
  struct HistoryTable
  {
    std::vector<std::string>              names;
    std::vector<std::vector<double>>      columns;
    std::vector<std::string>              text_names;
    std::vector<std::vector<std::string>> text_columns;

    void
    add_column(const std::string &name, std::vector<double> values)
    {
      names.push_back(name);
      columns.push_back(std::move(values));
    }

    void
    add_text_column(const std::string &name, std::vector<std::string> values)
    {
      text_names.push_back(name);
      text_columns.push_back(std::move(values));
    }

    /// The column of that name; throws dem::Error if there is none.
    const std::vector<double> &
    column(const std::string &name) const;
  };

  /// Writes the table (atomically); dem::Error for unequal column lengths,
  /// a bad or repeated name, or a failed write.
  void
  write_history_table(const std::string &path, const HistoryTable &table);

  HistoryTable
  read_history_table(const std::string &path);

  /// One dataset of any numeric type, converted to double (row-major).
  struct Hdf5Array
  {
    std::vector<std::size_t> dimensions;
    std::vector<double>      values;
  };

  /// Reads `dataset` (e.g. "/particles/theta") from an HDF5 file, for tests
  /// and post-processing; dem::Error if the file or the dataset is missing.
  Hdf5Array
  read_hdf5_array(const std::string &path, const std::string &dataset);
} // namespace dem

#endif
