#ifndef io_atomic_file_h
#define io_atomic_file_h

#include <cstddef>
#include <fstream>
#include <string>
#include <vector>

/**
 * @file
 * Output files that are complete or absent: every writer of the project
 * (CSV tables, JSON, parameter files, HDF5 checkpoints, snapshots and
 * histories) writes `<path>.part` and renames it into place, so a run that
 * fails or is killed leaves either the old file or the new one, never a part
 * of one. Failures (disk full, unwritable directory) throw dem::Error naming
 * the file and saying why.
 */

namespace io
{
  /**
   * A text output file: written to `<path>.part` and renamed to `<path>` by
   * commit(). A file that is never committed (the run failed) is removed by
   * the destructor.
   */
  class AtomicFile
  {
  public:
    explicit AtomicFile(const std::string &path);
    ~AtomicFile();
    AtomicFile(const AtomicFile &) = delete;
    AtomicFile &
    operator=(const AtomicFile &) = delete;

    std::ofstream &
    stream()
    {
      return out;
    }

    /// Flushes, checks for write errors (disk full) and renames into place.
    void
    commit();

    const std::string &
    path() const
    {
      return final_path;
    }

  private:
    std::string   final_path;
    std::string   temporary_path;
    std::ofstream out;
    bool          committed = false;
  };

  /// `data` as the file `path`, complete or absent (`<path>.part`, then
  /// renamed); `what` names the kind of file in errors.
  void
  write_file_atomically(const std::string                &path,
                        const std::vector<unsigned char> &data,
                        const std::string                &what);

  /// Writes `data` to a new file `path` (replacing one there), synced to
  /// the disk if `durable`; on failure the file is removed and dem::Error
  /// thrown.
  void
  write_whole_file(const std::string   &path,
                   const unsigned char *data,
                   std::size_t          size,
                   bool                 durable,
                   const std::string   &what);

  /// Renames `temporary` to `path`; on failure removes `temporary` and
  /// throws.
  void
  replace_file(const std::string &temporary,
               const std::string &path,
               const std::string &what);

  /// Syncs the directory of `file` (best effort: not every file system
  /// supports it), so that a rename survives a crash.
  void
  sync_directory(const std::string &file);

  /// The bytes of a regular file, at most `limit`; dem::Error naming it
  /// otherwise.
  std::vector<unsigned char>
  read_whole_file(const std::string &path,
                  const std::string &what,
                  std::size_t        limit = static_cast<std::size_t>(-1));

  /// Creates the directory (and parents) and checks that it is writable;
  /// throws dem::Error with the path otherwise.
  void
  prepare_output_directory(const std::string &directory);
} // namespace io

#endif
