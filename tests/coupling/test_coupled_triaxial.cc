// The coupled triaxial protocol (DESIGN.md §2.6–2.8): grains in the deal.II
// frame of platens and membranes through settling, consolidation and
// cycling. Containment over ten cycles and the effect of FE sub-stepping.

#include <deal.II/base/mpi.h>

#include <cases/triaxial.h>
#include <cases/triaxial_parameters.h>
#include <coupling/frame_coupler.h>

#include <gtest/gtest.h>

#include "../cases/triaxial_case.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

namespace
{
  using test_support::Case;

  /// The frame of cases/coupled-backbone.prm around a small specimen.
  std::string
  coupled_case(const std::string &specimen,
               const unsigned     cycles,
               const std::string &sub_steps,
               const std::string &element_length = "auto")
  {
    return specimen + R"(
subsection boundary
  set boundary = elastic
end
subsection elastic frame
  set rayleigh stiffness = 1e-6
  set element length     = )" +
           element_length + R"(
  set sub steps          = )" +
           sub_steps + R"(
end
subsection consolidation
  set confining pressure = 1e5
  set damping            = 50
end
subsection cyclic loading
  set amplitude         = 2e-5
  set frequency         = 50
  set cycles            = )" +
           std::to_string(cycles) + R"(
  set samples per cycle = 50
end
subsection material 0
  set young modulus = 1e8
  set restitution   = 0.5
end
subsection material 1
  set young modulus = 2e8
  set poisson ratio = 0.2
  set restitution   = 0.5
end
subsection material 4
  set young modulus = 1e7
end
subsection output
  set snapshots = false
end
)";
  }

  const std::string random_specimen = R"(
subsection specimen
  set arrangement      = random
  set particle radius  = 0.001
  set width            = 8
  set height           = 16
  set ellipse fraction = 0.3
  set aspect ratio     = 1.5
end
)";

  const std::string lattice_specimen = R"(
subsection specimen
  set arrangement      = lattice
  set particle radius  = 0.001
  set width            = 6
  set height           = 12
  set ellipse fraction = 0.3
end
)";

  /// Persistent ids of the grains whose centre is not strictly inside the
  /// polygon of the four face walls.
  std::vector<std::uint32_t>
  grains_outside(const dem::System &system)
  {
    const std::vector<dem::Vec2> polygon =
      coupling::inner_boundary_polygon(system.walls());
    const dem::ParticleStore  &s = system.particles();
    std::vector<std::uint32_t> outside;
    for (std::size_t i = 0; i < s.size(); ++i)
      if (!coupling::point_in_polygon(polygon, s.position(i)))
        outside.push_back(s.id[i]);
    return outside;
  }
} // namespace


// Over ten coupled cycles every grain centre stays inside the deformed inner
// boundary, checked after every DEM step; and the check does catch a grain
// put just outside the deformed membrane.
TEST(CoupledTriaxial, NoGrainLeavesTheFrameOverTenCycles)
{
  const Case                      c(coupled_case(random_specimen, 10, "auto"));
  const cases::TriaxialParameters p     = c.parameters();
  cases::SpecimenState            state = cases::build_specimen(p);
  cases::settle_and_consolidate(state, p, "");
  ASSERT_EQ(state.boundary->name(), "elastic");
  ASSERT_TRUE(grains_outside(state.system).empty());

  // The check catches a centre just beyond the deformed left membrane and
  // accepts one just inside it.
  {
    const std::vector<dem::Vec2> polygon =
      coupling::inner_boundary_polygon(state.system.walls());
    const dem::Wall &left = state.system.walls()[2];
    const dem::Vec2  mid  = left.points[left.points.size() / 2];
    EXPECT_FALSE(coupling::point_in_polygon(polygon, {mid.x - 1e-7, mid.y}));
    EXPECT_TRUE(coupling::point_in_polygon(polygon, {mid.x + 1e-7, mid.y}));
    EXPECT_NE(mid.x, 0.0); // the membrane has deformed
  }

  fs::create_directories(c.dir / "out");
  std::uint64_t steps = 0, violations = 0;
  state.after_step = [&](const cases::SpecimenState &s) {
    ++steps;
    if (!grains_outside(s.system).empty())
      ++violations;
  };
  const cases::CyclicResult r =
    cases::run_cyclic(state, p.cyclic.amplitude, p, (c.dir / "out").string());
  ASSERT_EQ(r.loops.size(), 10u);
  const double expected_steps = 10 * p.period() / state.system.time_step();
  EXPECT_GT(steps, 0.99 * expected_steps);
  EXPECT_EQ(violations, 0u);
  EXPECT_GT(r.backbone.stress_amplitude, 1e3); // the grains were loaded
}


// FE sub-stepping: m = 1 and the default m (auto, 4) give
// loops whose stress amplitudes differ by less than 2 %. A regular lattice
// specimen, so that the consolidated states of the two runs are the same
// packing and only the coupling's time discretisation differs. The face
// elements are 0.7 r long: with elements of r every side grain of the
// lattice sits level with a support point, where its contact is shared by
// the two segments there and jumps between them as the membrane vibrates by
// nanometres; the m = 4 scheme turns that into a 5 % noise in the membrane
// force (measured: 82.9 against 87.5 kPa). Measured here: 0.005 %.
TEST(CoupledTriaxial, SubSteppingChangesTheStressAmplitudeByLessThanTwoPercent)
{
  double      amplitude[2] = {0, 0};
  const char *m[2]         = {"1", "auto"};
  for (unsigned k = 0; k < 2; ++k)
    {
      const Case c(coupled_case(lattice_specimen, 2, m[k], "0.0007"));
      const cases::TriaxialParameters p     = c.parameters();
      cases::SpecimenState            state = cases::build_specimen(p);
      cases::settle_and_consolidate(state, p, "");
      fs::create_directories(c.dir / "out");
      const cases::CyclicResult r = cases::run_cyclic(state,
                                                      p.cyclic.amplitude,
                                                      p,
                                                      (c.dir / "out").string());
      amplitude[k]                = r.backbone.stress_amplitude;
      std::cout << "m = " << m[k] << ": stress amplitude " << amplitude[k]
                << " Pa, D = " << r.backbone.damping_ratio << std::endl;
    }
  EXPECT_GT(amplitude[0], 1e3);
  EXPECT_NEAR(amplitude[1] / amplitude[0], 1.0, 0.02);
}


int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
