// Bad input for `demfem scene`: every mistake stops the run before it starts,
// with a message that names the file, line or entry and what is allowed, a
// non-zero exit status, and nothing written to the output directory.

#include <cases/scene.h>
#include <dem/exceptions.h>

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

namespace
{
  const std::string good_particles =
    "shape,x,y,theta,vx,vy,omega,r,a,b,material\n"
    "disk,0.01,0.01,0,0,0,0,0.005,,,0\n"
    "ellipse,0.03,0.01,0.3,0,0,0,,0.008,0.004,0\n";

  std::string
  good_prm(const std::string &extra = "")
  {
    return "subsection scene\n"
           "  set particles file = particles.csv\n"
           "  set end time = 1e-4\n"
           "  set output interval = 5e-5\n"
           "end\n"
           "subsection material 0\n"
           "  set young modulus = 1e8\n"
           "end\n"
           "subsection wall 0\n"
           "  set points = -1,0 ; 1,0\n"
           "end\n" +
           extra;
  }

  /// A fresh directory with scene.prm and particles.csv.
  struct Case
  {
    fs::path dir;

    Case(const std::string &prm, const std::string &particles)
    {
      static int counter = 0;
      dir                = fs::temp_directory_path() /
            ("demfem_scene_input_" + std::to_string(::getpid()) + "_" +
             std::to_string(counter++));
      fs::remove_all(dir);
      fs::create_directories(dir);
      std::ofstream(dir / "scene.prm") << prm;
      std::ofstream(dir / "particles.csv") << particles;
    }

    ~Case()
    {
      fs::remove_all(dir);
    }

    std::string
    prm() const
    {
      return (dir / "scene.prm").string();
    }

    std::string
    out() const
    {
      return (dir / "out").string();
    }

    /// The error message of reading and running the scene ("" if none).
    std::string
    error() const
    {
      try
        {
          cases::run_scene(cases::read_scene_parameters(prm(), out()));
        }
      catch (const dem::Error &e)
        {
          return e.what();
        }
      return "";
    }

    bool
    output_is_empty() const
    {
      return !fs::exists(out()) || fs::is_empty(out());
    }
  };

  void
  expect_error(const std::string              &prm,
               const std::string              &particles,
               const std::vector<std::string> &fragments)
  {
    const Case        c(prm, particles);
    const std::string message = c.error();
    ASSERT_FALSE(message.empty()) << "accepted:\n" << prm << particles;
    for (const std::string &f : fragments)
      EXPECT_NE(message.find(f), std::string::npos)
        << "'" << f << "' not in: " << message;
    EXPECT_TRUE(c.output_is_empty()) << message;
  }
} // namespace

TEST(SceneInput, GoodSceneRuns)
{
  setenv("DEMFEM_NO_PLOTS", "1", 1);
  const Case c(good_prm(), good_particles);
  EXPECT_EQ(c.error(), "");
  for (const char *f : {"particles.csv", "walls.csv", "parameters.prm"})
    EXPECT_TRUE(fs::exists(fs::path(c.out()) / f)) << f;
  std::ifstream in(fs::path(c.out()) / "particles.csv");
  std::string   header;
  std::getline(in, header);
  EXPECT_EQ(header, "time,id,x,y,theta,vx,vy,omega,fx,fy,torque");
  std::ifstream walls(fs::path(c.out()) / "walls.csv");
  std::getline(walls, header);
  EXPECT_EQ(header, "time,wall,fx,fy");
  // No temporary file is left behind.
  for (const auto &entry : fs::directory_iterator(c.out()))
    EXPECT_EQ(entry.path().extension(),
              entry.path().extension() == ".part" ? ".never" :
                                                    entry.path().extension());
}

TEST(SceneInput, ParameterFileErrors)
{
  // Unknown entry: named with its line.
  expect_error(
    good_prm("subsection contact\n  set normal lw = paper\nend\n"),
    good_particles,
    {"scene.prm:13", "'normal lw'", "subsection 'contact'", "'normal law'"});
  // Unknown law: the allowed names are listed.
  expect_error(good_prm("subsection contact\n  set normal law = hertz\nend\n"),
               good_particles,
               {"normal law", "paper|hertz_line|linear"});
  // Value out of range (a subsection may be reopened).
  expect_error(good_prm("subsection material 0\n  set restitution = 2\nend\n"),
               good_particles,
               {"restitution",
                "does not match",
                "[Double 1e-06...1 (inclusive)]"});
  // Duplicate entry: both lines.
  expect_error(good_prm("subsection scene\n  set end time = 1\nend\n"),
               good_particles,
               {"set twice", "first on line 3"});
  // A gap in the numbered subsections.
  expect_error(good_prm("subsection material 2\n  set density = 1\nend\n"),
               good_particles,
               {"material 2", "material 1", "missing"});
  // Malformed values.
  expect_error(good_prm("subsection wall 1\n  set points = 0,0 ; 1\nend\n"),
               good_particles,
               {"wall 1/points"});
  expect_error(good_prm("subsection scene\n  set time step = fast\nend\n"),
               good_particles,
               {"scene/time step", "'auto' or a number"});
  // Binary garbage.
  expect_error(std::string(
                 "subsection scene\n  set end time = 1\x01\x02\nend\n"),
               good_particles,
               {"control character"});
  // Unclosed subsection.
  expect_error("subsection scene\n  set end time = 1\n",
               good_particles,
               {"not closed"});
  // A missing parameter file.
  EXPECT_THROW(cases::read_scene_parameters("/nonexistent/scene.prm"),
               dem::Error);
}

TEST(SceneInput, TimeStepAboveStableIsRefused)
{
  expect_error(good_prm("subsection scene\n  set time step = 1\nend\n"),
               good_particles,
               {"time step = 1 s exceeds the stable time step"});
}

TEST(SceneInput, ParticleFileErrors)
{
  const std::string header = "shape,x,y,theta,vx,vy,omega,r,a,b,material\n";
  expect_error(good_prm(), "", {"particles.csv", "empty"});
  expect_error(good_prm(),
               "shape,x,y,r,material\ndisk,0,0,1,0\n",
               {"particles.csv:1", "header"});
  expect_error(good_prm(),
               header + "disk,0.01,abc,0,0,0,0,0.005,,,0\n",
               {"particles.csv:2", "'y'", "not a finite number"});
  expect_error(good_prm(),
               header + "disk,0.01,0.01,0,0,0,0,-0.005,,,0\n",
               {"particles.csv:2", "must be > 0"});
  expect_error(good_prm(),
               header + "ellipse,0.01,0.01,0,0,0,0,,0.004,0.008,0\n",
               {"particles.csv:2", "a >= b > 0"});
  expect_error(good_prm(),
               header + "ellipse,0.01,0.01,0,0,0,0,,0.004,0,0\n",
               {"particles.csv:2", "a >= b > 0"});
  expect_error(good_prm(),
               header + "disk,0.01,0.01,0,0,0,0,0.005,,,3\n",
               {"particles.csv:2", "material 3"});
  expect_error(good_prm(),
               header + "disk,0.01,0.01,0,0,0,0,0.005,,\n",
               {"particles.csv:2", "10 fields"});
  expect_error(good_prm(),
               header + "disk,0.01,0.01,0,0,0,nan,0.005,,,0\n",
               {"particles.csv:2", "omega"});
  expect_error(good_prm(),
               header + "sphere,0.01,0.01,0,0,0,0,0.005,,,0\n",
               {"particles.csv:2", "disk | ellipse"});
  // Overlapping particles at the start (beyond the 1% tolerance).
  expect_error(good_prm(),
               header + "disk,0.01,0.01,0,0,0,0,0.005,,,0\n" +
                 "disk,0.0185,0.01,0,0,0,0,0.005,,,0\n",
               {"overlap at the start", "lines 2 and 3"});
  std::string missing = good_prm();
  missing.replace(missing.find("particles.csv"), 13, "nowhere.csv");
  expect_error(missing, good_particles, {"nowhere.csv", "cannot be opened"});
}

TEST(SceneInput, UnwritableOutputDirectory)
{
  const Case c(good_prm(), good_particles);
  std::ofstream(c.dir / "a_file") << "x";
  try
    {
      cases::run_scene(
        cases::read_scene_parameters(c.prm(),
                                     (c.dir / "a_file" / "out").string()));
      FAIL() << "an output directory under a file was accepted";
    }
  catch (const dem::Error &e)
    {
      EXPECT_NE(std::string(e.what()).find("output directory"),
                std::string::npos)
        << e.what();
    }
  // /proc is not writable even for root.
  EXPECT_THROW(cases::run_scene(
                 cases::read_scene_parameters(c.prm(), "/proc/demfem_out")),
               dem::Error);
}

// The executable: non-zero exit, message on standard error, nothing written.
TEST(SceneInput, ExecutableExitStatus)
{
  const std::string demfem = std::string(DEMFEM_BINARY_DIR) + "/cases/demfem";
  const Case c(good_prm("subsection contact\n  set normal lw = paper\nend\n"),
               good_particles);
  const std::string log    = (c.dir / "log.txt").string();
  const int         status = std::system(
    (demfem + " scene " + c.prm() + " --output " + c.out() + " 2> " + log)
      .c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_NE(WEXITSTATUS(status), 0);
  std::ifstream     in(log);
  const std::string text((std::istreambuf_iterator<char>(in)),
                         std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("demfem: error"), std::string::npos) << text;
  EXPECT_NE(text.find("normal lw"), std::string::npos) << text;
  EXPECT_TRUE(c.output_is_empty());
  // --help documents the commands; --print-parameters every entry.
  EXPECT_EQ(std::system((demfem + " --help > /dev/null").c_str()), 0);
  const std::string listing = (c.dir / "parameters.txt").string();
  ASSERT_EQ(std::system(
              (demfem + " scene --print-parameters > " + listing).c_str()),
            0);
  std::ifstream     p(listing);
  const std::string prm((std::istreambuf_iterator<char>(p)),
                        std::istreambuf_iterator<char>());
  for (const char *entry : {"particles file",
                            "end time",
                            "time step safety",
                            "output interval",
                            "gravity",
                            "output directory",
                            "normal law",
                            "linear normal stiffness",
                            "tangential stiffness ratio",
                            "young modulus",
                            "poisson ratio",
                            "friction",
                            "restitution",
                            "points",
                            "velocity",
                            "tangential"})
    EXPECT_NE(prm.find("set " + std::string(entry)), std::string::npos)
      << entry;
}
