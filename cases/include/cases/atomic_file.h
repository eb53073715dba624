#ifndef cases_atomic_file_h
#define cases_atomic_file_h

#include <fstream>
#include <string>

namespace cases
{
  /**
   * An output file that is complete or absent: it is written to
   * `<path>.part` and renamed to `<path>` by commit(). A file that is never
   * committed (the run failed) is removed by the destructor.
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

  /// Creates the directory (and parents) and checks that it is writable;
  /// throws dem::Error with the path otherwise.
  void
  prepare_output_directory(const std::string &directory);
} // namespace cases

#endif
