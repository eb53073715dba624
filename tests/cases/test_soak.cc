// Soak: a long rigid-wall run (scaled down: many short cycles of a small
// specimen) keeps its memory flat after the start. The only growth allowed
// is the history table itself (22 doubles per recorded row).

#include <cases/triaxial.h>
#include <cases/triaxial_parameters.h>

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

namespace
{
  /// Resident memory of this process in bytes (/proc/self/statm).
  double
  resident_bytes()
  {
    std::ifstream in("/proc/self/statm");
    double        pages = 0, resident = 0;
    in >> pages >> resident;
    return resident * static_cast<double>(sysconf(_SC_PAGESIZE));
  }
} // namespace

TEST(Soak, MemoryStaysFlatOverALongRun)
{
  const fs::path dir =
    fs::temp_directory_path() / ("demfem_soak_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "out");
  std::ofstream(dir / "soak.prm") << R"(
subsection specimen
  set arrangement      = random
  set particle radius  = 0.001
  set width            = 8
  set height           = 16
  set ellipse fraction = 0.3
end
subsection cyclic loading
  set amplitude         = 2e-5
  set frequency         = 100
  set cycles            = 60
  set samples per cycle = 50
end
subsection output
  set snapshots           = false
  set snapshots per cycle = 0
end
subsection material 0
  set young modulus = 1e8
  set restitution   = 0.5
end
subsection material 1
  set young modulus = 2e8
  set restitution   = 0.5
end
)";
  setenv("DEMFEM_NO_PLOTS", "1", 1);
  const cases::TriaxialParameters p =
    cases::read_triaxial_parameters((dir / "soak.prm").string(),
                                    false,
                                    (dir / "out").string());
  cases::SpecimenState state = cases::build_specimen(p);
  cases::settle_and_consolidate(state, p, "");

  static std::vector<double>      samples;
  static std::size_t              rows_at_sample = 0;
  static std::vector<std::size_t> rows;
  samples.clear();
  rows.clear();
  state.after_step = [](const cases::SpecimenState &s) {
    if (s.system.step_count() % 20000 == 0)
      {
        samples.push_back(resident_bytes());
        rows.push_back(s.history.size());
      }
    (void)rows_at_sample;
  };
  const cases::CyclicResult r =
    cases::run_cyclic(state, p.cyclic.amplitude, p, (dir / "out").string());
  EXPECT_EQ(r.loops.size(), 60u);
  ASSERT_GE(samples.size(), 8u) << "the run must be long enough to sample";
  // After the first quarter (allocations of the first rebuilds, the output
  // buffers), the resident memory may grow only by the history rows.
  const std::size_t start = samples.size() / 4;
  double            worst = 0;
  for (std::size_t k = start; k < samples.size(); ++k)
    worst = std::max(worst,
                     samples[k] - samples[start] -
                       22.0 * 8.0 * static_cast<double>(rows[k] - rows[start]));
  std::cout << "resident memory " << samples[start] / 1e6 << " MB at sample "
            << start << ", largest growth beyond the history " << worst / 1e3
            << " kB over " << samples.size() - start << " samples\n";
  EXPECT_LT(worst, 256e3); // below a quarter of a megabyte
  fs::remove_all(dir);
}
