// The parameter files shipped in cases/ read and pass every check of the
// readers (a broken entry would stop a user's first run), and the coupled
// default case is the specimen and protocol of rigid-backbone.prm, as
// cases/README.md says, so that its rigid half is that experiment.

#include <cases/plausibility.h>
#include <cases/scene.h>
#include <cases/triaxial.h>
#include <cases/triaxial_parameters.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace
{
  const fs::path cases_dir = fs::path(DEMFEM_SOURCE_DIR) / "cases";

  cases::TriaxialParameters
  read_case(const std::string &name)
  {
    return cases::read_triaxial_parameters((cases_dir / name).string(),
                                           true,
                                           "unused-output");
  }
} // namespace


TEST(ShippedCases, EveryTriaxialFileReads)
{
  std::vector<fs::path> files;
  for (const fs::directory_entry &e : fs::directory_iterator(cases_dir))
    if (e.path().extension() == ".prm")
      files.push_back(e.path());
  // coupled-backbone, lattice-backbone, rigid-backbone at least.
  ASSERT_GE(files.size(), 3u);
  for (const fs::path &file : files)
    {
      SCOPED_TRACE(file.string());
      EXPECT_NO_THROW(
        cases::read_triaxial_parameters(file.string(), true, "unused-output"));
    }
  EXPECT_FALSE(fs::exists("unused-output")) << "a reader wrote output";
}


// The shipped cases' values are plausible (plausibility.h): no warning on
// their stiffness number, time step or amplitudes, and their loading is
// quasi-static at every amplitude (doc/design.md §2.6.1): the inertial
// number with the strain amplitude bounded by s0 over 3/4 of the built
// height (a settled and consolidated specimen keeps more: the default's
// 68 of 80 mm) stays below the warning's 10⁻³.
TEST(ShippedCases, NoPlausibilityWarnings)
{
  for (const std::string name : {"coupled-backbone.prm",
                                 "resolved-comparison.prm",
                                 "rigid-backbone.prm",
                                 "lattice-backbone.prm"})
    {
      SCOPED_TRACE(name);
      const cases::TriaxialParameters p     = read_case(name);
      const cases::SpecimenState      state = cases::build_specimen(p);
      for (const std::string &w :
           cases::specimen_warnings(p, state.system.time_step()))
        ADD_FAILURE() << w;
      const dem::ParticleStore &grains = state.system.particles();
      ASSERT_GT(grains.size(), 0u);
      double bottom = grains.y[0], top = grains.y[0];
      for (std::size_t i = 0; i < grains.size(); ++i)
        {
          bottom = std::min(bottom, grains.y[i] - grains.radius[i]);
          top    = std::max(top, grains.y[i] + grains.radius[i]);
        }
      ASSERT_GT(top, bottom);
      for (const double s0 : p.cyclic.amplitudes)
        {
          for (const std::string &w : cases::amplitude_warnings(p, s0))
            ADD_FAILURE() << w;
          const cases::InertialNumber inertia =
            cases::inertial_number(grains,
                                   p.materials,
                                   s0 / (0.75 * (top - bottom)),
                                   p.cyclic.frequency,
                                   p.consolidation.confining_pressure);
          EXPECT_GT(inertia.value, 0.0);
          for (const std::string &w : cases::inertial_number_warnings(inertia))
            ADD_FAILURE() << "s0 = " << s0 << ": " << w;
        }
    }
}


TEST(ShippedCases, SceneFileReads)
{
  EXPECT_NO_THROW(cases::read_scene_parameters(
    (cases_dir / "settling" / "settling.prm").string(), "unused-output"));
  EXPECT_FALSE(fs::exists("unused-output")) << "a reader wrote output";
}


TEST(ShippedCases, CoupledDefaultIsTheRigidExperimentsSpecimen)
{
  const cases::TriaxialParameters coupled = read_case("coupled-backbone.prm");
  const cases::TriaxialParameters rigid   = read_case("rigid-backbone.prm");
  EXPECT_EQ(coupled.boundary.boundary, "elastic");
  EXPECT_EQ(rigid.boundary.boundary, "rigid");

  const cases::SpecimenParameters &a = coupled.specimen;
  const cases::SpecimenParameters &b = rigid.specimen;
  EXPECT_EQ(a.arrangement, b.arrangement);
  EXPECT_EQ(a.particle_radius, b.particle_radius);
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  EXPECT_EQ(a.ellipse_fraction, b.ellipse_fraction);
  EXPECT_EQ(a.min_radius_ratio, b.min_radius_ratio);
  EXPECT_EQ(a.aspect_ratio, b.aspect_ratio);
  EXPECT_EQ(a.seed, b.seed);

  // The grains' materials, the confining pressure and the cycles' drive.
  for (const unsigned m : {a.disk_material, a.ellipse_material})
    {
      SCOPED_TRACE("material " + std::to_string(m));
      ASSERT_LT(m, coupled.materials.size());
      ASSERT_LT(m, rigid.materials.size());
      EXPECT_EQ(coupled.materials[m].density, rigid.materials[m].density);
      EXPECT_EQ(coupled.materials[m].young_modulus,
                rigid.materials[m].young_modulus);
      EXPECT_EQ(coupled.materials[m].poisson_ratio,
                rigid.materials[m].poisson_ratio);
      EXPECT_EQ(coupled.materials[m].friction, rigid.materials[m].friction);
      EXPECT_EQ(coupled.materials[m].restitution,
                rigid.materials[m].restitution);
    }
  EXPECT_EQ(coupled.consolidation.confining_pressure,
            rigid.consolidation.confining_pressure);
  // The frequency is the comparison's own, 30 Hz against the experiment's
  // 10 Hz (cases/README.md, "The default comparison"); both quasi-static
  // (NoPlausibilityWarnings).
  EXPECT_EQ(coupled.cyclic.amplitudes, rigid.cyclic.amplitudes);
  EXPECT_GE(coupled.cyclic.frequency, rigid.cyclic.frequency);
  EXPECT_EQ(coupled.cyclic.cycles, rigid.cyclic.cycles);
  EXPECT_EQ(coupled.system.time_step, rigid.system.time_step);
  EXPECT_EQ(coupled.system.time_step_safety, rigid.system.time_step_safety);

  // The faces' elements are twice the particle radius long, the mesh the
  // face-mesh study of 48 paired specimens compared with one radius
  // (cases/README.md, "Face mesh").
  EXPECT_EQ(coupled.frame.element_length, 2 * a.particle_radius);
}


// resolved-comparison.prm is the default comparison with more specimens:
// every entry the same but the number of specimens and the output
// directory, so that its intervals are those of the default case's
// specimens, more of them.
TEST(ShippedCases, ResolvedComparisonIsTheDefaultWithMoreSpecimens)
{
  const cases::TriaxialParameters coupled = read_case("coupled-backbone.prm");
  const cases::TriaxialParameters resolved =
    read_case("resolved-comparison.prm");
  EXPECT_GT(resolved.specimen.specimens, coupled.specimen.specimens);
  EXPECT_GT(coupled.specimen.specimens, 1u);
  const auto entries = [](const std::string &text) {
    std::istringstream       in(text);
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);)
      if (line.find("set specimens ") == std::string::npos &&
          line.find("set output directory ") == std::string::npos)
        lines.push_back(line);
    return lines;
  };
  const std::vector<std::string> a = entries(coupled.parameters_text);
  const std::vector<std::string> b = entries(resolved.parameters_text);
  ASSERT_GT(a.size(), 50u);
  EXPECT_EQ(a, b);
}
