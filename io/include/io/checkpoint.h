#ifndef io_checkpoint_h
#define io_checkpoint_h

#include <dem/system.h>

#include <io/state_group.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

// Checkpoints (doc/design.md §3 "Outputs"): the complete state of a run, from
// which it continues bitwise as if it had not stopped. The file is built in
// memory (the HDF5 core driver), written to `<file>.part`, synced and
// renamed into place (io/atomic_file.h); the HDF5 calls are serialised by
// one lock, so the writers may be used from the threads of a parallel
// sweep. HDF5 itself stays out of this header.

namespace io
{
  /**
   * A restart point: the complete DEM state (every field of SystemState, the
   * doubles bit for bit) and the state of the layers above it, each in its
   * own named group of `layers` (io/state_group.h): the run's cursor, history
   * and parameters, the boundary (servos, or the coupler with the FE body),
   * saved through their records' field tables (io/fields.h).
   */
  struct Checkpoint
  {
    dem::SystemState state;
    StateGroup       layers;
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
   * /dem/particles/<ParticleStore array>, /dem/<SystemState field> (points
   * as n×2, lists of point lists as `counts` + `points`), and the groups of
   * `layers` at the root, each an HDF5 group with its datasets (reals as
   * float64, integers as uint64, strings as uint8) and sub-groups by name.
   * (Format version 3, whose history rows and specimen state have the
   * volumetric, lateral-profile and weight-corrected fields; checkpoints
   * of earlier versions are refused with a message that says so.)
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
  check_state_fits(const dem::System      &system,
                   const dem::SystemState &state,
                   const std::string      &where);

} // namespace io

#endif
