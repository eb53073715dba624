// HDF5 output: checkpoints (a restart continues bit for bit; bad files are
// refused with a dem::Error naming them), particle snapshots with their XDMF
// series, and time histories.

#include <dem/exceptions.h>
#include <dem/system.h>

#include <gtest/gtest.h>

#include "../dem/dem_test_helpers.h"
#include <io/checkpoint.h>
#include <io/history_table.h>
#include <io/snapshot_series.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <regex>
#include <thread>

namespace fs = std::filesystem;

namespace
{
  /// A fresh directory, removed at the end.
  struct TemporaryDirectory
  {
    fs::path path;

    TemporaryDirectory()
    {
      static int counter = 0;
      path               = fs::temp_directory_path() /
             ("demfem_hdf5_io_" + std::to_string(::getpid()) + "_" +
              std::to_string(counter++));
      fs::remove_all(path);
      fs::create_directories(path);
    }

    ~TemporaryDirectory()
    {
      fs::remove_all(path);
    }

    std::string
    operator/(const std::string &name) const
    {
      return (path / name).string();
    }
  };

  /// The inputs of a small scene: disks and ellipses of two materials,
  /// with random velocities, falling in a box with frictional walls.
  struct Scene
  {
    dem::ParticleStore         particles;
    std::vector<dem::Material> materials;
    std::vector<dem::Wall>     walls;
    dem::SystemParameters      parameters;

    Scene()
    {
      std::mt19937                           rng(7);
      std::uniform_real_distribution<double> u(0, 1);
      const double                           spacing = 0.0045;
      for (int j = 0; j < 8; ++j)
        for (int i = 0; i < 7; ++i)
          {
            const dem::Vec2 x{spacing * (i + 1), spacing * (j + 1)};
            const dem::Vec2 v{2 * u(rng) - 1, -1.5 * u(rng)};
            if ((i + j) % 3 == 0)
              particles.add_ellipse(
                x, 0.002, 0.0012, 6 * u(rng), 2650, 1, v, 5 * u(rng));
            else
              particles.add_disk(x, 0.001 + 0.0008 * u(rng), 2650, 0, v);
          }
      materials = {dem_test::glass(0.5, 0.5), dem_test::glass(0.6, 0.4)};
      materials[0].young_modulus = 1e8;
      materials[1].young_modulus = 2e8;
      walls = dem_test::box(0, 0, spacing * 8, spacing * 10, true);
      parameters.contact.normal_law = "paper";
      parameters.gravity            = {0, -100}; // a pile within few steps
    }

    dem::System
    make() const
    {
      return dem::System(particles, materials, walls, parameters);
    }
  };

  template <typename T>
  bool
  same_bits(const std::vector<T> &a, const std::vector<T> &b)
  {
    return a.size() == b.size() &&
           (a.empty() ||
            std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
  }

  bool
  same_bits(const std::vector<dem::Vec2> &a, const std::vector<dem::Vec2> &b)
  {
    if (a.size() != b.size())
      return false;
    for (std::size_t k = 0; k < a.size(); ++k)
      if (std::memcmp(&a[k].x, &b[k].x, sizeof(double)) != 0 ||
          std::memcmp(&a[k].y, &b[k].y, sizeof(double)) != 0)
        return false;
    return true;
  }

  bool
  same_bits(const std::vector<std::vector<dem::Vec2>> &a,
            const std::vector<std::vector<dem::Vec2>> &b)
  {
    if (a.size() != b.size())
      return false;
    for (std::size_t k = 0; k < a.size(); ++k)
      if (!same_bits(a[k], b[k]))
        return false;
    return true;
  }

  /// Every array of two particle stores is bitwise identical.
  void
  expect_same_particles(const dem::ParticleStore &a,
                        const dem::ParticleStore &b)
  {
#define DEMFEM_SAME(field) \
  EXPECT_TRUE(same_bits(a.field, b.field)) << "particle array " #field
    DEMFEM_SAME(x);
    DEMFEM_SAME(y);
    DEMFEM_SAME(theta);
    DEMFEM_SAME(vx);
    DEMFEM_SAME(vy);
    DEMFEM_SAME(omega);
    DEMFEM_SAME(fx);
    DEMFEM_SAME(fy);
    DEMFEM_SAME(torque);
    DEMFEM_SAME(mass);
    DEMFEM_SAME(inv_mass);
    DEMFEM_SAME(inertia);
    DEMFEM_SAME(inv_inertia);
    DEMFEM_SAME(radius);
    DEMFEM_SAME(semi_major);
    DEMFEM_SAME(semi_minor);
    DEMFEM_SAME(axis_x);
    DEMFEM_SAME(axis_y);
    DEMFEM_SAME(shape);
    DEMFEM_SAME(material);
    DEMFEM_SAME(id);
  }

  /// Every field of two states is bitwise identical.
  void
  expect_same_state(const dem::SystemState &a, const dem::SystemState &b)
  {
    expect_same_particles(a.particles, b.particles);
    EXPECT_TRUE(same_bits(a.wall_points, b.wall_points));
    EXPECT_TRUE(same_bits(a.wall_velocities, b.wall_velocities));
    EXPECT_TRUE(same_bits(a.wall_reference_points, b.wall_reference_points));
    EXPECT_EQ(a.step_count, b.step_count);
    EXPECT_EQ(std::memcmp(&a.start_time, &b.start_time, sizeof(double)), 0);
    EXPECT_EQ(a.n_rebuilds, b.n_rebuilds);
    DEMFEM_SAME(reference_x);
    DEMFEM_SAME(reference_y);
    DEMFEM_SAME(pair_i);
    DEMFEM_SAME(pair_j);
    DEMFEM_SAME(pair_displacement);
    EXPECT_TRUE(same_bits(a.pair_normal, b.pair_normal));
    DEMFEM_SAME(pair_touching);
    DEMFEM_SAME(wall_pair_particle);
    DEMFEM_SAME(wall_pair_wall);
    DEMFEM_SAME(wall_pair_segment);
    DEMFEM_SAME(wall_pair_displacement);
    EXPECT_TRUE(same_bits(a.wall_pair_normal, b.wall_pair_normal));
    DEMFEM_SAME(wall_pair_touching);
#undef DEMFEM_SAME
  }

  std::vector<char>
  bytes_of(const std::string &path)
  {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
  }

  void
  put_bytes(const std::string &path, const std::vector<char> &bytes)
  {
    std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }

  /// The message of the dem::Error that reading `path` throws ("" if none;
  /// another exception type fails the test).
  std::string
  read_error(const std::string &path)
  {
    try
      {
        io::read_checkpoint(path);
      }
    catch (const dem::Error &e)
      {
        return e.what();
      }
    return "";
  }

  io::Checkpoint
  checkpoint_of(const dem::System &system)
  {
    io::Checkpoint c;
    c.state                       = system.save_state();
    io::StateGroup &run           = c.layers.group("run");
    run.strings["phase"]          = "consolidate";
    run.strings["parameter file"] = "subsection a\n  set b = 1\nend\n";
    io::StateGroup &servo         = c.layers.group("boundary").group("servo");
    servo.reals["servo history"]  = {1.5, -2.25, 1e-300};
    servo.integers["rng"]         = {42, 7};
    return c;
  }
} // namespace


TEST(Checkpoint, RoundTripKeepsEveryFieldBitForBit)
{
  const Scene scene;
  dem::System system = scene.make();
  system.advance(12000);
  ASSERT_GT(system.n_contacts(), 10u) << "the test needs contacts";

  TemporaryDirectory dir;
  io::Checkpoint     c = checkpoint_of(system);
  // Values that a text format would lose.
  const double nan_payload = [] {
    std::uint64_t bits = 0x7ff8000000c0ffeeull;
    double        value;
    std::memcpy(&value, &bits, sizeof(value));
    return value;
  }();
  io::StateGroup &g       = c.layers.group("values");
  g.reals["special"]      = {-0.0,
                             std::numeric_limits<double>::infinity(),
                             -std::numeric_limits<double>::infinity(),
                             nan_payload,
                             std::numeric_limits<double>::denorm_min(),
                             std::numeric_limits<double>::max(),
                             0.1};
  g.reals["empty"]        = {};
  g.integers["large"]     = {std::numeric_limits<std::uint64_t>::max(), 0};
  g.strings["binary"]     = std::string("a\0b\xff\x01", 5);
  g.strings["empty text"] = "";
  g.strings["name with spaces, ü"] = "x";
  g.group("empty group");

  const std::string path = dir / "state.h5";
  io::write_checkpoint(path, c);
  const io::Checkpoint r = io::read_checkpoint(path);
  expect_same_state(c.state, r.state);
  // The groups and their datasets by name; the doubles bit for bit (NaN's
  // payload included, which == would not compare).
  const io::StateGroup &rg = r.layers.group("values", "test");
  ASSERT_EQ(rg.reals.size(), g.reals.size());
  for (const auto &[name, values] : g.reals)
    EXPECT_TRUE(same_bits(values, rg.reals.at(name))) << name;
  EXPECT_EQ(rg.integers, g.integers);
  EXPECT_EQ(rg.strings, g.strings);
  EXPECT_EQ(rg.groups.size(), 1u);
  EXPECT_TRUE(r.layers.group("run", "test") == c.layers.group("run"));
  EXPECT_TRUE(r.layers.group("boundary", "test") == c.layers.group("boundary"));
  EXPECT_FALSE(fs::exists(path + ".part"));
  EXPECT_FALSE(fs::exists(io::previous_checkpoint_path(path)));
}


TEST(Checkpoint, RestartContinuesBitwiseIdentically)
{
  const Scene scene;
  dem::System original = scene.make();
  original.advance(12000);
  ASSERT_GT(original.n_contacts(), 10u);

  TemporaryDirectory dir;
  const std::string  path = dir / "restart.h5";
  io::write_checkpoint(path, checkpoint_of(original));

  // A new run: the same inputs, then the state from the file.
  dem::System          restarted = scene.make();
  const io::Checkpoint c         = io::read_checkpoint(path);
  io::check_state_fits(restarted, c.state, path);
  restarted.restore_state(c.state);
  EXPECT_EQ(c.layers.group("run", "test").string("phase", "test"),
            "consolidate");

  original.advance(2000);
  restarted.advance(2000);
  EXPECT_EQ(original.step_count(), restarted.step_count());
  EXPECT_EQ(original.time(), restarted.time());
  expect_same_particles(original.particles(), restarted.particles());
  expect_same_state(original.save_state(), restarted.save_state());
}


TEST(Checkpoint, KeepsThePreviousOne)
{
  const Scene        scene;
  dem::System        system = scene.make();
  TemporaryDirectory dir;
  const std::string  path = dir / "run.h5";

  io::Checkpoint first = checkpoint_of(system);
  io::write_checkpoint(path, first);
  system.advance(200);
  io::Checkpoint second                       = checkpoint_of(system);
  second.layers.group("run").strings["phase"] = "cycle";
  io::write_checkpoint(path, second);

  EXPECT_EQ(io::read_checkpoint(path)
              .layers.group("run", "test")
              .string("phase", "test"),
            "cycle");
  const std::string previous = io::previous_checkpoint_path(path);
  EXPECT_EQ(io::read_checkpoint(previous).state.step_count, 0u);

  // A damaged latest checkpoint: the previous one is read instead, and a
  // write over the damaged file keeps the good previous one.
  std::vector<char> bytes = bytes_of(path);
  bytes.resize(bytes.size() / 2);
  put_bytes(path, bytes);
  std::string used;
  EXPECT_EQ(io::read_latest_checkpoint(path, &used).state.step_count, 0u);
  EXPECT_EQ(used, previous);
  io::write_checkpoint(path, second);
  EXPECT_EQ(io::read_checkpoint(previous).state.step_count, 0u);
  EXPECT_EQ(io::read_latest_checkpoint(path, &used).state.step_count, 200u);
  EXPECT_EQ(used, path);

  fs::remove(path);
  fs::remove(previous);
  try
    {
      io::read_latest_checkpoint(path);
      FAIL() << "no checkpoint, no error";
    }
  catch (const dem::Error &e)
    {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
      EXPECT_NE(std::string(e.what()).find(previous), std::string::npos);
    }
}


TEST(Checkpoint, TruncatedFilesAreRefused)
{
  const Scene        scene;
  dem::System        system = scene.make();
  TemporaryDirectory dir;
  const std::string  good = dir / "good.h5";
  io::write_checkpoint(good, checkpoint_of(system));
  const std::vector<char> bytes = bytes_of(good);
  ASSERT_GT(bytes.size(), 4096u);

  const std::string        bad = dir / "bad.h5";
  std::vector<std::size_t> lengths;
  for (std::size_t n = 0; n < bytes.size(); n += 97)
    lengths.push_back(n);
  for (std::size_t n = 1; n < 64; ++n)
    lengths.push_back(bytes.size() - n);
  for (const std::size_t n : lengths)
    {
      put_bytes(bad, std::vector<char>(bytes.begin(), bytes.begin() + n));
      const std::string message = read_error(bad);
      ASSERT_NE(message.find(bad), std::string::npos)
        << "truncated to " << n << " bytes: '" << message << "'";
    }
  // Bytes appended are refused too.
  std::vector<char> longer = bytes;
  longer.push_back('x');
  put_bytes(bad, longer);
  EXPECT_NE(read_error(bad).find("corrupt"), std::string::npos);
}


TEST(Checkpoint, CorruptFilesAreRefused)
{
  const Scene        scene;
  dem::System        system = scene.make();
  TemporaryDirectory dir;
  const std::string  good = dir / "good.h5";
  io::write_checkpoint(good, checkpoint_of(system));
  const std::vector<char> bytes = bytes_of(good);

  const std::string                          bad = dir / "bad.h5";
  std::mt19937                               rng(11);
  std::uniform_int_distribution<std::size_t> where(0, bytes.size() - 1);
  std::uniform_int_distribution<int>         bit(0, 7);
  for (int trial = 0; trial < 400; ++trial)
    {
      std::vector<char> damaged = bytes;
      const std::size_t k       = trial < 64 ? trial * 8 : where(rng);
      damaged[k] = static_cast<char>(damaged[k] ^ (1 << bit(rng)));
      put_bytes(bad, damaged);
      const std::string message = read_error(bad);
      ASSERT_NE(message.find(bad), std::string::npos)
        << "byte " << k << " changed: '" << message << "'";
    }
  // Random garbage after a valid header line.
  for (int trial = 0; trial < 50; ++trial)
    {
      std::vector<char> garbage(bytes.begin(), bytes.begin() + 20);
      for (int k = 0; k < 2000; ++k)
        garbage.push_back(static_cast<char>(rng()));
      put_bytes(bad, garbage);
      ASSERT_NE(read_error(bad).find(bad), std::string::npos);
    }
}


TEST(Checkpoint, ForeignFilesAreRefused)
{
  TemporaryDirectory dir;
  const Scene        scene;
  dem::System        system = scene.make();

  const std::string text = dir / "text.h5";
  std::ofstream(text) << "time,x\n0,1\n";
  EXPECT_NE(read_error(text).find("not a demfem checkpoint"),
            std::string::npos);

  const std::string empty = dir / "empty.h5";
  std::ofstream(empty).close();
  EXPECT_NE(read_error(empty).find("empty"), std::string::npos);

  // HDF5 files of another kind.
  io::SnapshotSeries series(dir.path.string(), "snap");
  series.write(system);
  const std::string snapshot = series.snapshot_path(0);
  EXPECT_NE(read_error(snapshot).find("an HDF5 file without the checkpoint"),
            std::string::npos)
    << read_error(snapshot);
  io::HistoryTable table;
  table.add_column("time", {0, 1});
  io::write_history_table(dir / "history.h5", table);
  EXPECT_NE(read_error(dir / "history.h5").find("not a demfem checkpoint"),
            std::string::npos);

  EXPECT_NE(read_error(dir / "missing.h5").find("cannot be opened"),
            std::string::npos);
  EXPECT_NE(read_error(dir.path.string()).find("not a regular file"),
            std::string::npos);

  io::write_checkpoint(dir / "good.h5", checkpoint_of(system));
  // A good header and checksum around content that is not a checkpoint:
  // another kind of HDF5 file, or no HDF5 at all.
  auto wrapped = [&](const std::vector<char> &body) {
    std::uint64_t hash = 14695981039346656037ull; // FNV-1a 64
    for (const char c : body)
      hash = (hash ^ static_cast<unsigned char>(c)) * 1099511628211ull;
    char header[512] = {};
    std::snprintf(header,
                  sizeof(header),
                  "demfem checkpoint 3\nbytes %zu\nfnv1a64 %016llx\n",
                  body.size() + 512,
                  static_cast<unsigned long long>(hash));
    std::vector<char> file(header, header + 512);
    file.insert(file.end(), body.begin(), body.end());
    put_bytes(dir / "wrapped.h5", file);
    return read_error(dir / "wrapped.h5");
  };
  EXPECT_NE(wrapped(bytes_of(snapshot)).find("not a demfem checkpoint"),
            std::string::npos)
    << wrapped(bytes_of(snapshot));
  std::vector<char> noise(5000);
  std::mt19937      rng(5);
  for (char &c : noise)
    c = static_cast<char>(rng());
  EXPECT_NE(wrapped(noise).find("cannot be read"), std::string::npos)
    << wrapped(noise);
  const std::vector<char> good = bytes_of(dir / "good.h5");
  EXPECT_EQ(wrapped(std::vector<char>(good.begin() + 512, good.end())), "")
    << "the test's header is not the writer's";

  // A later format version is named as such.
  std::vector<char> bytes = bytes_of(dir / "good.h5");
  bytes[18]               = '9';
  put_bytes(dir / "future.h5", bytes);
  EXPECT_NE(read_error(dir / "future.h5").find("format version 9"),
            std::string::npos)
    << read_error(dir / "future.h5");
  // So is an earlier one (version 2 had fewer history fields).
  bytes[18] = '2';
  put_bytes(dir / "earlier.h5", bytes);
  EXPECT_NE(read_error(dir / "earlier.h5")
              .find("format version 2; this demfem reads 3"),
            std::string::npos)
    << read_error(dir / "earlier.h5");
}


TEST(Checkpoint, BadNamesAndStatesAreRefusedBeforeWriting)
{
  TemporaryDirectory dir;
  const Scene        scene;
  dem::System        system = scene.make();
  const std::string  path   = dir / "c.h5";
  for (const std::string name : {"", ".", "a/b"})
    {
      io::Checkpoint c                  = checkpoint_of(system);
      c.layers.group("run").reals[name] = {1};
      EXPECT_THROW(io::write_checkpoint(path, c), dem::Error) << name;
      io::Checkpoint d = checkpoint_of(system);
      d.layers.group("run").group(name);
      EXPECT_THROW(io::write_checkpoint(path, d), dem::Error) << name;
    }
  {
    // A name twice in one group (a dataset and a group), and the DEM
    // state's name at the root.
    io::Checkpoint c                     = checkpoint_of(system);
    c.layers.group("run").reals["phase"] = {1};
    EXPECT_THROW(io::write_checkpoint(path, c), dem::Error);
    io::Checkpoint d = checkpoint_of(system);
    d.layers.group("dem");
    EXPECT_THROW(io::write_checkpoint(path, d), dem::Error);
  }
  io::Checkpoint c = checkpoint_of(system);
  c.state.pair_i.push_back(0); // pair arrays of unequal length
  EXPECT_THROW(io::write_checkpoint(path, c), dem::Error);
  c                       = checkpoint_of(system);
  c.state.particles.id[0] = 1000;
  EXPECT_THROW(io::write_checkpoint(path, c), dem::Error);
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".part"));
}


TEST(Checkpoint, StateMustFitTheScene)
{
  const Scene            scene;
  dem::System            system = scene.make();
  const dem::SystemState state  = system.save_state();
  EXPECT_NO_THROW(io::check_state_fits(system, state, "here"));

  Scene fewer;
  fewer.particles = dem::ParticleStore();
  fewer.particles.add_disk({0.01, 0.01}, 0.001, 2650, 0);
  dem::System other = fewer.make();
  try
    {
      io::check_state_fits(other, state, "file.h5");
      FAIL();
    }
  catch (const dem::Error &e)
    {
      EXPECT_NE(std::string(e.what()).find("file.h5"), std::string::npos);
      EXPECT_NE(std::string(e.what()).find("56 particles saved, 1 in the "
                                           "scene"),
                std::string::npos)
        << e.what();
    }

  Scene no_walls = scene;
  no_walls.walls.pop_back();
  EXPECT_THROW(io::check_state_fits(no_walls.make(), state, "x"), dem::Error);

  dem::SystemState bad_material      = state;
  bad_material.particles.material[3] = 7;
  EXPECT_THROW(io::check_state_fits(system, bad_material, "x"), dem::Error);
}


TEST(Snapshots, FilesAndXdmfSeries)
{
  const Scene         scene;
  dem::System         system = scene.make();
  TemporaryDirectory  dir;
  io::SnapshotSeries  series(dir.path.string(), "particles", 24);
  std::vector<double> times;
  for (int k = 0; k < 3; ++k)
    {
      series.write(system);
      times.push_back(system.time());
      system.advance(300);
    }
  ASSERT_EQ(series.size(), 3u);
  const std::size_t n = system.particles().size();

  // The outline of every particle lies on its boundary, in id order.
  const std::string   file = series.snapshot_path(2);
  const io::Hdf5Array centres =
    io::read_hdf5_array(file, "/particles/position");
  const io::Hdf5Array points = io::read_hdf5_array(file, "/outline/points");
  const io::Hdf5Array theta  = io::read_hdf5_array(file, "/particles/theta");
  const io::Hdf5Array a  = io::read_hdf5_array(file, "/particles/semi_major");
  const io::Hdf5Array b  = io::read_hdf5_array(file, "/particles/semi_minor");
  const io::Hdf5Array id = io::read_hdf5_array(file, "/particles/id");
  const io::Hdf5Array shape = io::read_hdf5_array(file, "/particles/shape");
  const io::Hdf5Array cells =
    io::read_hdf5_array(file, "/outline/connectivity");
  EXPECT_EQ(centres.dimensions, (std::vector<std::size_t>{n, 3}));
  EXPECT_EQ(points.dimensions, (std::vector<std::size_t>{24 * n, 3}));
  EXPECT_EQ(cells.dimensions, (std::vector<std::size_t>{n, 24}));
  std::size_t ellipses = 0;
  for (std::size_t k = 0; k < n; ++k)
    {
      EXPECT_EQ(id.values[k], k);
      ellipses += shape.values[k] == 1;
      const double c = std::cos(theta.values[k]), s = std::sin(theta.values[k]);
      for (std::size_t v = 0; v < 24; ++v)
        {
          const std::size_t q  = 24 * k + v;
          const double      dx = points.values[3 * q] - centres.values[3 * k];
          const double      dy =
            points.values[3 * q + 1] - centres.values[3 * k + 1];
          const double u = (c * dx + s * dy) / a.values[k];
          const double w = (-s * dx + c * dy) / b.values[k];
          EXPECT_NEAR(u * u + w * w, 1.0, 1e-9);
          EXPECT_EQ(cells.values[q], q);
        }
    }
  EXPECT_GT(ellipses, 5u);
  // The series: three times, each grid referencing its own file.
  std::ifstream       in(series.xdmf_path());
  const std::string   xml{std::istreambuf_iterator<char>(in), {}};
  const std::regex    time_value("<Time Value=\"([^\"]+)\"/>");
  std::vector<double> written;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), time_value);
       it != std::sregex_iterator();
       ++it)
    written.push_back(std::stod((*it)[1]));
  EXPECT_EQ(written, times);
  for (int k = 0; k < 3; ++k)
    EXPECT_NE(xml.find(fs::path(series.snapshot_path(k)).filename().string() +
                       ":/outline/points"),
              std::string::npos);
  EXPECT_NE(xml.find("TopologyType=\"Polygon\""), std::string::npos);
  EXPECT_NE(xml.find("TopologyType=\"Polyvertex\""), std::string::npos);
  EXPECT_NE(xml.find("TopologyType=\"Polyline\""), std::string::npos);
  for (const auto &entry : fs::directory_iterator(dir.path))
    EXPECT_NE(entry.path().extension(), ".part") << entry.path();

  // A restart from t = times[1]: the third snapshot goes, numbering goes on.
  io::SnapshotSeries resumed(dir.path.string(), "particles", 24);
  resumed.resume(times[1]);
  EXPECT_EQ(resumed.size(), 2u);
  EXPECT_FALSE(fs::exists(series.snapshot_path(2)));
  resumed.write(system);
  EXPECT_TRUE(fs::exists(series.snapshot_path(2)));
}


TEST(Snapshots, BadNamesAndDirectories)
{
  TemporaryDirectory dir;
  EXPECT_THROW(io::SnapshotSeries(dir.path.string(), "a/b"), dem::Error);
  EXPECT_THROW(io::SnapshotSeries(dir.path.string(), ""), dem::Error);
  EXPECT_THROW(io::SnapshotSeries(dir.path.string(), "x", 2), dem::Error);
  EXPECT_THROW(io::SnapshotSeries(dir / "missing", "x"), dem::Error);
}


TEST(Snapshots, ParallelWritersDoNotInterfere)
{
  // A sweep writes snapshots from several threads at once.
  const Scene              scene;
  TemporaryDirectory       dir;
  std::vector<std::thread> threads;
  std::vector<int>         failures(4, 0);
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t]() {
      try
        {
          dem::System        system = scene.make();
          io::SnapshotSeries series(dir.path.string(),
                                    "run" + std::to_string(t));
          for (int k = 0; k < 5; ++k)
            {
              series.write(system);
              system.advance(10);
            }
          io::HistoryTable table;
          table.add_column("time", {0.0, 1.0 * t});
          io::write_history_table(dir / ("h" + std::to_string(t) + ".h5"),
                                  table);
        }
      catch (...)
        {
          failures[t] = 1;
        }
    });
  for (std::thread &t : threads)
    t.join();
  for (int t = 0; t < 4; ++t)
    {
      EXPECT_EQ(failures[t], 0);
      EXPECT_EQ(io::read_history_table(dir / ("h" + std::to_string(t) + ".h5"))
                  .column("time")[1],
                t);
    }
}


TEST(History, RoundTripAndErrors)
{
  TemporaryDirectory dir;
  io::HistoryTable   table;
  table.add_column("time", {0.0, 0.5, 1.0});
  table.add_column("axial strain", {1e-5, -0.0, 3.0});
  table.add_text_column("phase", {"settle", "consolidate", "cycle"});
  const std::string path = dir / "history.h5";
  io::write_history_table(path, table);
  const io::HistoryTable r = io::read_history_table(path);
  EXPECT_EQ(r.names, table.names);
  EXPECT_EQ(r.text_names, table.text_names);
  EXPECT_EQ(r.column("axial strain"), table.column("axial strain"));
  EXPECT_TRUE(std::signbit(r.column("axial strain")[1]));
  EXPECT_EQ(r.text_columns, table.text_columns);
  EXPECT_EQ(io::read_hdf5_array(path, "/time").values, table.columns[0]);
  EXPECT_THROW(r.column("nope"), dem::Error);

  io::HistoryTable empty;
  empty.add_column("time", {});
  empty.add_text_column("phase", {});
  io::write_history_table(dir / "empty.h5", empty);
  EXPECT_EQ(io::read_history_table(dir / "empty.h5").text_columns[0].size(),
            0u);

  io::HistoryTable ragged = table;
  ragged.columns[1].pop_back();
  EXPECT_THROW(io::write_history_table(dir / "r.h5", ragged), dem::Error);
  io::HistoryTable twice = table;
  twice.add_column("time", {1, 2, 3});
  EXPECT_THROW(io::write_history_table(dir / "t.h5", twice), dem::Error);
  EXPECT_FALSE(fs::exists(dir / "r.h5"));

  std::ofstream(dir / "text.h5") << "not hdf5";
  EXPECT_THROW(io::read_history_table(dir / "text.h5"), dem::Error);
  EXPECT_THROW(io::read_hdf5_array(path, "/missing"), dem::Error);
}
