#include <dem/exceptions.h>

#include <fcntl.h>
#include <io/atomic_file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace io
{
  using dem::Error;

  namespace
  {
    std::string
    error_text(const int error)
    {
      std::string text = std::strerror(error);
      if (error == ENOSPC || error == EFBIG || error == EDQUOT)
        text += " (disk full or file size limit)";
      return text;
    }

  } // namespace


  void
  write_whole_file(const std::string   &path,
                   const unsigned char *data,
                   const std::size_t    size,
                   const bool           durable,
                   const std::string   &what)
  {
    const int fd =
      ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0)
      throw Error("cannot create " + what + " '" + path +
                  "': " + error_text(errno));
    int         error = 0;
    std::size_t done  = 0;
    while (done < size)
      {
        const ssize_t n = ::write(fd, data + done, size - done);
        if (n < 0 && errno == EINTR)
          continue;
        if (n <= 0)
          {
            error = n < 0 ? errno : EIO;
            break;
          }
        done += static_cast<std::size_t>(n);
      }
    if (error == 0 && durable && ::fsync(fd) != 0)
      error = errno;
    if (::close(fd) != 0 && error == 0)
      error = errno;
    if (error != 0)
      {
        ::unlink(path.c_str());
        throw Error("writing " + what + " '" + path +
                    "' failed: " + error_text(error));
      }
  }

  void
  sync_directory(const std::string &file)
  {
    const std::string directory =
      std::filesystem::path(file).parent_path().string();
    const int fd = ::open(directory.empty() ? "." : directory.c_str(),
                          O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd >= 0)
      {
        ::fsync(fd); // not every file system supports it; best effort
        ::close(fd);
      }
  }

  void
  replace_file(const std::string &temporary,
               const std::string &path,
               const std::string &what)
  {
    if (std::rename(temporary.c_str(), path.c_str()) != 0)
      {
        const int error = errno;
        ::unlink(temporary.c_str());
        throw Error("cannot rename '" + temporary + "' to " + what + " '" +
                    path + "': " + std::strerror(error));
      }
  }

  void
  write_file_atomically(const std::string                &path,
                        const std::vector<unsigned char> &data,
                        const std::string                &what)
  {
    const std::string temporary = path + ".part";
    write_whole_file(temporary, data.data(), data.size(), false, what);
    replace_file(temporary, path, what);
  }

  std::vector<unsigned char>
  read_whole_file(const std::string &path,
                  const std::string &what,
                  const std::size_t  limit)
  {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0)
      throw Error(what + " '" + path +
                  "' cannot be opened: " + std::strerror(errno));
    struct stat status;
    if (::fstat(fd, &status) != 0 || !S_ISREG(status.st_mode))
      {
        ::close(fd);
        throw Error(what + " '" + path + "' is not a regular file");
      }
    std::vector<unsigned char> data;
    unsigned char              buffer[1 << 16];
    while (data.size() < limit)
      {
        const ssize_t n =
          ::read(fd,
                 buffer,
                 std::min<std::size_t>(sizeof(buffer), limit - data.size()));
        if (n < 0 && errno == EINTR)
          continue;
        if (n < 0)
          {
            const int error = errno;
            ::close(fd);
            throw Error("reading " + what + " '" + path +
                        "' failed: " + std::strerror(error));
          }
        if (n == 0)
          break;
        data.insert(data.end(), buffer, buffer + n);
      }
    ::close(fd);
    return data;
  }


  AtomicFile::AtomicFile(const std::string &path)
    : final_path(path)
    , temporary_path(path + ".part")
  {
    out.open(temporary_path, std::ios::out | std::ios::trunc);
    if (!out)
      throw Error("cannot open '" + temporary_path +
                  "' for writing: " + error_text(errno));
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
    committed = true;
    if (!ok || out.fail())
      {
        std::remove(temporary_path.c_str());
        throw Error("writing '" + final_path +
                    "' failed (disk full or I/O error)");
      }
    replace_file(temporary_path, final_path, "file");
  }


  void
  prepare_output_directory(const std::string &directory)
  {
    namespace fs = std::filesystem;
    std::error_code error;
    fs::create_directories(directory, error);
    if (error)
      throw Error("output directory '" + directory +
                  "' cannot be created: " + error.message());
    const std::string probe = directory + "/.demfem-write-test";
    std::FILE        *f     = std::fopen(probe.c_str(), "w");
    if (f == nullptr)
      throw Error("output directory '" + directory +
                  "' is not writable: " + std::strerror(errno));
    std::fclose(f);
    std::remove(probe.c_str());
  }
} // namespace io
