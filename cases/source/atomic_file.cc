#include <cases/atomic_file.h>
#include <dem/exceptions.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace cases
{
  AtomicFile::AtomicFile(const std::string &path)
    : final_path(path)
    , temporary_path(path + ".part")
  {
    out.open(temporary_path, std::ios::out | std::ios::trunc);
    if (!out)
      throw dem::Error("cannot open '" + temporary_path +
                       "' for writing: " + std::strerror(errno));
    out.precision(17);
  }

  AtomicFile::~AtomicFile()
  {
    if (!committed)
      {
        out.close();
        std::remove(temporary_path.c_str());
      }
  }

  void
  AtomicFile::commit()
  {
    out.flush();
    const bool ok = static_cast<bool>(out);
    out.close();
    if (!ok || out.fail())
      {
        std::remove(temporary_path.c_str());
        committed = true;
        throw dem::Error("writing '" + final_path +
                         "' failed (disk full or I/O error)");
      }
    if (std::rename(temporary_path.c_str(), final_path.c_str()) != 0)
      throw dem::Error("cannot rename '" + temporary_path + "' to '" +
                       final_path + "': " + std::strerror(errno));
    committed = true;
  }

  void
  prepare_output_directory(const std::string &directory)
  {
    namespace fs = std::filesystem;
    std::error_code error;
    fs::create_directories(directory, error);
    if (error)
      throw dem::Error("output directory '" + directory +
                       "' cannot be created: " + error.message());
    const std::string probe = directory + "/.demfem-write-test";
    std::FILE        *f     = std::fopen(probe.c_str(), "w");
    if (f == nullptr)
      throw dem::Error("output directory '" + directory +
                       "' is not writable: " + std::strerror(errno));
    std::fclose(f);
    std::remove(probe.c_str());
  }
} // namespace cases
