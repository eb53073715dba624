// Output that cannot be written: a full disk (simulated with RLIMIT_FSIZE,
// SIGXFSZ ignored, so that a write past the limit fails with EFBIG) and an
// unwritable output directory give a dem::Error naming the file from every
// writer (AtomicFile and the CSV writers, HDF5 snapshots and histories,
// checkpoints); no partial file is left, and a checkpoint already on disk
// stays valid with the same contents.

#include <cases/particle_file.h>
#include <cases/triaxial.h>
#include <dem/exceptions.h>
#include <dem/system.h>

#include <gtest/gtest.h>

#include <io/atomic_file.h>
#include <io/checkpoint.h>
#include <io/history_table.h>
#include <io/snapshot_series.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>

namespace fs = std::filesystem;

namespace
{
  struct TemporaryDirectory
  {
    fs::path path;

    TemporaryDirectory()
    {
      static int counter = 0;
      path               = fs::temp_directory_path() /
             ("demfem_output_failures_" + std::to_string(::getpid()) + "_" +
              std::to_string(counter++));
      fs::remove_all(path);
      fs::create_directories(path);
    }

    ~TemporaryDirectory()
    {
      fs::permissions(path, fs::perms::owner_all, fs::perm_options::add);
      fs::remove_all(path);
    }

    std::string
    operator/(const std::string &name) const
    {
      return (path / name).string();
    }

    /// The names of the files in the directory.
    std::vector<std::string>
    files() const
    {
      std::vector<std::string> names;
      for (const auto &entry : fs::directory_iterator(path))
        names.push_back(entry.path().filename().string());
      std::sort(names.begin(), names.end());
      return names;
    }
  };

  /// While alive, no file may grow beyond `bytes`: a write past the limit
  /// fails with EFBIG, as on a full disk.
  class FileSizeLimit
  {
  public:
    explicit FileSizeLimit(const rlim_t bytes)
    {
      ::getrlimit(RLIMIT_FSIZE, &old_limit);
      old_handler    = std::signal(SIGXFSZ, SIG_IGN);
      rlimit limit   = old_limit;
      limit.rlim_cur = bytes;
      EXPECT_EQ(::setrlimit(RLIMIT_FSIZE, &limit), 0);
    }

    ~FileSizeLimit()
    {
      ::setrlimit(RLIMIT_FSIZE, &old_limit);
      std::signal(SIGXFSZ, old_handler);
    }

  private:
    rlimit old_limit;
    void (*old_handler)(int);
  };

  std::vector<char>
  bytes_of(const std::string &path)
  {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
  }

  /// The message of the dem::Error `f` throws ("" if it throws none).
  std::string
  error_of(const std::function<void()> &f)
  {
    try
      {
        f();
      }
    catch (const dem::Error &e)
      {
        return e.what();
      }
    return "";
  }

  /// The error names the file (or its temporary) and says why.
  void
  expect_error(const std::function<void()> &f,
               const std::string           &path,
               const std::string           &reason)
  {
    const std::string message = error_of(f);
    ASSERT_FALSE(message.empty()) << "no error writing " << path;
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find(reason), std::string::npos) << message;
  }

  /// A small scene: 40 disks and ellipses in a box.
  dem::System
  make_system()
  {
    dem::ParticleStore s;
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 8; ++i)
        if ((i + j) % 2 == 0)
          s.add_disk({0.005 * (i + 1), 0.005 * (j + 1)}, 0.002, 2650, 0);
        else
          s.add_ellipse(
            {0.005 * (i + 1), 0.005 * (j + 1)}, 0.0022, 0.0012, 0.5, 2650, 0);
    dem::Material m;
    m.young_modulus              = 1e8;
    std::vector<dem::Wall> walls = {
      dem::make_straight_wall("bottom", {0, 0}, {0.045, 0}, 0, true),
      dem::make_straight_wall("left", {0, 0}, {0, 0.03}, 0, true),
      dem::make_straight_wall("right", {0.045, 0}, {0.045, 0.03}, 0, true)};
    return dem::System(s, {m}, walls, dem::SystemParameters());
  }

  io::Checkpoint
  checkpoint_of(const dem::System &system, const std::string &phase)
  {
    io::Checkpoint c;
    c.state                                          = system.save_state();
    c.layers.group("run").strings["phase"]           = phase;
    c.layers.group("boundary").reals["servo"]        = {1, 2, 3};
    c.layers.group("boundary").integers["rng state"] = {12345};
    return c;
  }

  void
  expect_same_checkpoint(const io::Checkpoint &a, const io::Checkpoint &b)
  {
    EXPECT_TRUE(a.layers == b.layers);
    EXPECT_EQ(a.state.step_count, b.state.step_count);
    EXPECT_EQ(a.state.particles.x, b.state.particles.x);
    EXPECT_EQ(a.state.particles.vy, b.state.particles.vy);
    EXPECT_EQ(a.state.pair_displacement, b.state.pair_displacement);
  }

  /**
   * Runs `f` where the directory is not writable: as root (who may write
   * anywhere) in a child process that becomes `nobody` first. Returns the
   * failures `f` reports.
   */
  std::string
  without_write_permission(const fs::path                     &directory,
                           const std::function<std::string()> &f)
  {
    fs::permissions(directory,
                    fs::perms::owner_read | fs::perms::owner_exec |
                      fs::perms::group_read | fs::perms::group_exec |
                      fs::perms::others_read | fs::perms::others_exec);
    std::string failures;
    if (::geteuid() != 0)
      failures = f();
    else
      {
        int channel[2];
        EXPECT_EQ(::pipe(channel), 0);
        std::fflush(nullptr);
        const pid_t child = ::fork();
        if (child == 0)
          {
            ::close(channel[0]);
            std::string result;
            if (::setgid(65534) != 0 || ::setuid(65534) != 0)
              result =
                "cannot become nobody: " + std::string(std::strerror(errno));
            else
              result = f();
            [[maybe_unused]] const ssize_t n =
              ::write(channel[1], result.data(), result.size());
            ::_exit(0);
          }
        ::close(channel[1]);
        char    buffer[4096];
        ssize_t n;
        while ((n = ::read(channel[0], buffer, sizeof(buffer))) > 0)
          failures.append(buffer, static_cast<std::size_t>(n));
        ::close(channel[0]);
        int status = 0;
        ::waitpid(child, &status, 0);
        if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
          failures += "the unprivileged child failed (status " +
                      std::to_string(status) + ")";
      }
    fs::permissions(directory, fs::perms::owner_all, fs::perm_options::add);
    return failures;
  }

  /// In a child process (no gtest there): "" or what went wrong.
  std::string
  check_error(const std::function<void()> &f,
              const std::string           &path,
              const std::string           &reason)
  {
    std::string message;
    try
      {
        f();
        return "no error writing " + path + "\n";
      }
    catch (const dem::Error &e)
      {
        message = e.what();
      }
    catch (const std::exception &e)
      {
        return "not a dem::Error: " + std::string(e.what()) + "\n";
      }
    if (message.find(path) == std::string::npos ||
        message.find(reason) == std::string::npos)
      return "'" + path + "' or '" + reason + "' not in: " + message + "\n";
    return "";
  }
} // namespace


TEST(DiskFull, AtomicFileCommitFails)
{
  TemporaryDirectory dir;
  const std::string  path = dir / "big.csv";
  {
    const FileSizeLimit limit(64 * 1024);
    io::AtomicFile      file(path);
    for (int k = 0; k < 100000; ++k)
      file.stream() << k << ",0.123456789012345,abc\n";
    expect_error([&] { file.commit(); }, path, "disk full");
  }
  EXPECT_TRUE(dir.files().empty()) << dir.files().front();
}


TEST(DiskFull, CsvWritersFail)
{
  TemporaryDirectory             dir;
  const dem::System              system = make_system();
  std::vector<cases::HistoryRow> rows(500);
  {
    const FileSizeLimit limit(1024);
    expect_error([&] { cases::write_snapshot(dir / "snapshot.csv", system); },
                 dir / "snapshot.csv",
                 "disk full");
    expect_error([&] { cases::write_history(dir / "history.csv", rows); },
                 dir / "history.csv",
                 "disk full");
  }
  {
    const FileSizeLimit limit(64);
    expect_error(
      [&] { cases::write_boundary(dir / "boundary.csv", system.walls()); },
      dir / "boundary.csv",
      "disk full");
  }
  EXPECT_TRUE(dir.files().empty()) << dir.files().front();
}


TEST(DiskFull, Hdf5SnapshotFailsAndTheSeriesStaysIntact)
{
  TemporaryDirectory dir;
  dem::System        system = make_system();
  io::SnapshotSeries series(dir.path.string(), "particles");
  series.write(system);
  const std::vector<char> xdmf  = bytes_of(series.xdmf_path());
  const std::vector<char> first = bytes_of(series.snapshot_path(0));
  system.advance(10);
  {
    const FileSizeLimit limit(4096);
    expect_error([&] { series.write(system); },
                 series.snapshot_path(1),
                 "disk full");
  }
  EXPECT_EQ(series.size(), 1u);
  EXPECT_EQ(bytes_of(series.xdmf_path()), xdmf);
  EXPECT_EQ(bytes_of(series.snapshot_path(0)), first);
  EXPECT_EQ(dir.files(),
            (std::vector<std::string>{"particles.xdmf",
                                      "particles_000000.h5"}));
  // Space again: the series goes on.
  series.write(system);
  EXPECT_EQ(series.size(), 2u);
}


TEST(DiskFull, Hdf5HistoryFails)
{
  TemporaryDirectory dir;
  io::HistoryTable   table;
  table.add_column("time", std::vector<double>(10000, 1.0));
  table.add_text_column("phase", std::vector<std::string>(10000, "cycle"));
  {
    const FileSizeLimit limit(4096);
    expect_error([&] { io::write_history_table(dir / "history.h5", table); },
                 dir / "history.h5",
                 "disk full");
  }
  EXPECT_TRUE(dir.files().empty()) << dir.files().front();
}


TEST(DiskFull, CheckpointOnDiskStaysValid)
{
  TemporaryDirectory   dir;
  dem::System          system = make_system();
  const std::string    path   = dir / "checkpoint.h5";
  const io::Checkpoint old    = checkpoint_of(system, "consolidate");
  io::write_checkpoint(path, old);
  const std::vector<char> bytes = bytes_of(path);

  system.advance(20);
  io::Checkpoint next = checkpoint_of(system, "cycle");
  next.layers.group("boundary").strings["fe state"] =
    std::string(1 << 20, 'x'); // larger than before
  {
    const FileSizeLimit limit(bytes.size() + 1000);
    expect_error([&] { io::write_checkpoint(path, next); }, path, "disk full");
  }
  EXPECT_EQ(bytes_of(path), bytes);
  expect_same_checkpoint(io::read_checkpoint(path), old);
  EXPECT_EQ(dir.files(), (std::vector<std::string>{"checkpoint.h5"}));

  // With space, the new one goes in and the old one becomes the previous.
  io::write_checkpoint(path, next);
  expect_same_checkpoint(io::read_checkpoint(path), next);
  expect_same_checkpoint(
    io::read_checkpoint(io::previous_checkpoint_path(path)), old);
}


TEST(UnwritableDirectory, MissingOrNotADirectory)
{
  TemporaryDirectory dir;
  std::ofstream(dir / "file") << "a regular file";
  const std::string bad    = dir / "file/out";
  const dem::System system = make_system();
  expect_error([&] { io::AtomicFile file(bad + "/x.csv"); },
               bad + "/x.csv",
               "cannot open");
  expect_error([&] { io::prepare_output_directory(bad); }, bad, "cannot be");
  expect_error([&] { io::SnapshotSeries(bad, "particles"); },
               bad,
               "does not exist");
  expect_error(
    [&] { io::write_checkpoint(bad + "/c.h5", checkpoint_of(system, "a")); },
    bad + "/c.h5",
    "cannot create");
  expect_error(
    [&] { io::write_history_table(bad + "/h.h5", io::HistoryTable()); },
    bad + "/h.h5",
    "cannot create");
}


TEST(UnwritableDirectory, EveryWriterFailsAndTheCheckpointStays)
{
  TemporaryDirectory   dir;
  dem::System          system = make_system();
  const std::string    path   = dir / "checkpoint.h5";
  const io::Checkpoint old    = checkpoint_of(system, "consolidate");
  io::write_checkpoint(path, old);
  const std::vector<char> bytes = bytes_of(path);
  io::SnapshotSeries      series(dir.path.string(), "particles");
  system.advance(20);
  const io::Checkpoint next = checkpoint_of(system, "cycle");

  const std::string failures = without_write_permission(dir.path, [&] {
    std::string f;
    f += check_error([&] { io::AtomicFile file(dir / "a.csv"); },
                     dir / "a.csv",
                     "Permission denied");
    f += check_error([&] { io::prepare_output_directory(dir.path); },
                     dir.path.string(),
                     "not writable");
    f += check_error([&] { cases::write_snapshot(dir / "s.csv", system); },
                     dir / "s.csv",
                     "Permission denied");
    f += check_error([&] { series.write(system); },
                     series.snapshot_path(0),
                     "Permission denied");
    f += check_error(
      [&] { io::write_history_table(dir / "h.h5", io::HistoryTable()); },
      dir / "h.h5",
      "Permission denied");
    f += check_error([&] { io::write_checkpoint(path, next); },
                     path,
                     "Permission denied");
    return f;
  });
  EXPECT_EQ(failures, "");
  EXPECT_EQ(bytes_of(path), bytes);
  expect_same_checkpoint(io::read_checkpoint(path), old);
  EXPECT_EQ(dir.files(), (std::vector<std::string>{"checkpoint.h5"}));
}
