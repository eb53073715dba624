// The dynamic triaxial protocol with rigid walls (doc/design.md §2.6–2.7):
// servo control, force balance after consolidation, a linear elastic lattice,
// and bad input stopping before anything runs.

#include <cases/parameter_file.h>
#include <cases/plausibility.h>
#include <cases/triaxial.h>
#include <cases/triaxial_parameters.h>
#include <dem/exceptions.h>

#include <gtest/gtest.h>

#include "triaxial_case.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

namespace fs = std::filesystem;

namespace
{
  using test_support::Case;

  /// A small frictional random packing of disks and ellipses (~200 grains).
  const std::string random_specimen = R"(
subsection specimen
  set arrangement      = random
  set particle radius  = 0.001
  set width            = 10
  set height           = 20
  set ellipse fraction = 0.3
  set aspect ratio     = 1.5
end
subsection consolidation
  set confining pressure = 1e5
end
subsection cyclic loading
  set amplitude         = 2e-5
  set frequency         = 10
  set cycles            = 2
  set samples per cycle = 100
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
)";

  /// The lattice of disks with the linear law, e = 1 and μ = 0.
  const std::string elastic_lattice = R"(
subsection specimen
  set arrangement      = lattice
  set particle radius  = 0.001
  set width            = 10
  set height           = 20
  set ellipse fraction = 0
end
subsection boundary
  set side friction   = false
  set platen friction = false
end
subsection consolidation
  set confining pressure   = 1e5
  set damping              = 3000
  set kinetic energy ratio = 1e-6
end
subsection cyclic loading
  set amplitude         = 1e-5
  set frequency         = 10
  set cycles            = 3
  set samples per cycle = 100
end
subsection contact
  set normal law = linear
end
subsection material 0
  set young modulus = 1e8
  set friction      = 0
  set restitution   = 1
end
subsection material 1
  set young modulus = 1e8
  set friction      = 0
  set restitution   = 1
end
subsection material 2
  set friction    = 0
  set restitution = 1
end
)";
} // namespace

// After consolidation the bottom carries the top load plus the grains'
// weight (frictionless side walls), within 1% of the bottom force. The
// grains' forces are balanced to an unbalanced force ratio of 1e-4: the
// default 0.01 bounds each grain's imbalance, not their sum, and lets the
// column as a whole carry about 1 % of the load as inertia (measured: 1.0 %
// at 0.01; at 1e-4 0.084 % here, and over this specimen with seeds 1–8
// 0.001–0.088 %, mean 0.051 %).
TEST(Triaxial, ConsolidatedSpecimenIsInForceBalance)
{
  const Case                      c(random_specimen + R"(
subsection consolidation
  set unbalanced force ratio = 1e-4
end
)");
  const cases::TriaxialParameters p     = c.parameters();
  cases::SpecimenState            state = cases::build_specimen(p);
  cases::settle_and_consolidate(state, p, "");
  const cases::BoundaryMeasurement m = state.boundary->measure(state.system);
  double                           weight = 0;
  for (const double mass : state.system.particles().mass)
    weight += mass * 9.81;
  EXPECT_NEAR(m.bottom_force, m.top_force + weight, 0.01 * m.bottom_force);
  // The walls hold p (the consolidation criterion, 1%).
  EXPECT_NEAR(m.top_force / m.width(), 1e5, 1e3);
  EXPECT_NEAR(m.left_force / m.height(), 1e5, 1e3);
  EXPECT_NEAR(m.right_force / m.height(), 1e5, 1e3);
  EXPECT_GT(weight, 0.005 * m.bottom_force); // gravity matters here
  // history.csv's weight_corrected_bottom_stress (doc/design.md §2.6 item
  // 4), the paper's stress, is the top stress at rest: the same balance, to
  // the same 1 % of the bottom stress.
  const cases::HistoryRow row =
    cases::measure(state, cases::Phase::consolidate);
  EXPECT_NEAR(row.weight_corrected_bottom_stress,
              row.bottom_grain_stress - weight / row.width,
              1e-9 * row.bottom_grain_stress);
  EXPECT_NEAR(row.weight_corrected_bottom_stress,
              row.top_axial_stress,
              0.01 * row.bottom_grain_stress);
  std::cout << "weight-corrected bottom stress "
            << row.weight_corrected_bottom_stress << " Pa, top stress "
            << row.top_axial_stress << " Pa: "
            << std::abs(row.weight_corrected_bottom_stress -
                        row.top_axial_stress) /
                 row.bottom_grain_stress
            << " of the bottom stress\n";
}

// The side servos hold the confining pressure within 2% while the top
// cycles, at every recorded sample of the cyclic phase. The largest error
// of a run: 0.089 % here; over this specimen with seeds 1–8, 0.058–0.125 %
// (mean 0.086 %, sd 0.020 %).
TEST(Triaxial, ServoHoldsConfiningPressureDuringCycles)
{
  const Case                c(random_specimen);
  const cases::CyclicResult r = c.run_cyclic();
  ASSERT_EQ(r.loops.size(), 2u);
  // run_cyclic works on a copy: read its history back.
  std::ifstream in(c.dir / "out" / "history.csv");
  std::string   line;
  std::getline(in, line);
  ASSERT_EQ(line.rfind("time,phase,top_displacement,axial_strain,axial_stress,"
                       "lateral_strain,volumetric_strain,confining_stress",
                       0),
            0u);
  std::size_t cyclic = 0;
  double      worst  = 0;
  while (std::getline(in, line))
    {
      std::stringstream fields(line);
      std::string       value[8];
      for (std::string &v : value)
        std::getline(fields, v, ',');
      if (value[1] != "cyclic")
        continue;
      ++cyclic;
      worst = std::max(worst, std::abs(std::stod(value[7]) - 1e5) / 1e5);
    }
  EXPECT_EQ(cyclic, 200u);
  EXPECT_LT(worst, 0.02);
  // The loops are real: the stress follows the strain.
  EXPECT_GT(r.backbone.stress_amplitude, 1e3);
  EXPECT_GT(r.backbone.damping_ratio, 0.0);
}


// With rigid walls the load cell is the bottom wall's force on the grains,
// so `axial stress = grains` gives the same loops, bit for bit.
TEST(Triaxial, RigidWallsGiveTheSameLoopsForEitherAxialStress)
{
  const Case                c_load_cell(random_specimen);
  const Case                c_grains(random_specimen + R"(
subsection cyclic loading
  set axial stress = grains
end
)");
  const cases::CyclicResult r = c_load_cell.run_cyclic();
  c_grains.run_cyclic();
  // The grains' stress amplitude is the load cell's (doc/design.md §2.6
  // item 6): with rigid walls the two are the same force.
  for (const cases::LoopResult &loop : r.loops)
    EXPECT_EQ(loop.grain_stress_amplitude, loop.stress_amplitude);
  EXPECT_EQ(r.backbone.grain_stress_amplitude, r.backbone.stress_amplitude);
  const auto text = [](const std::filesystem::path &path) {
    std::ifstream      in(path);
    std::ostringstream out;
    out << in.rdbuf();
    return out.str();
  };
  const std::string loops = text(c_load_cell.dir / "out" / "loops.csv");
  EXPECT_GT(loops.size(), 100u);
  EXPECT_EQ(loops, text(c_grains.dir / "out" / "loops.csv"));
  EXPECT_NE(text(c_grains.dir / "out" / "run.json")
              .find("\"axial_stress\": \"grains\""),
            std::string::npos);
}

// A regular lattice with the linear law, e = 1 and μ = 0 is elastic under
// small-amplitude cycling: D below 0.01, secant modulus stable to 1%
// between cycles (measured: D 3.2·10⁻⁴, 9.0·10⁻⁴ and 1.06·10⁻³; the modulus
// 0.43 % up from the first cycle to the second, 0.01 % to the third). The
// lattice is regular, no random draw: one run.
TEST(Triaxial, ElasticLatticeHasNoDampingAndAStableModulus)
{
  const Case                c(elastic_lattice);
  const cases::CyclicResult r = c.run_cyclic();
  ASSERT_EQ(r.loops.size(), 3u);
  for (std::size_t k = 0; k < r.loops.size(); ++k)
    {
      EXPECT_LT(r.loops[k].damping_ratio, 0.01) << "cycle " << k + 1;
      EXPECT_GT(r.loops[k].secant_modulus, 0.0);
      if (k > 0)
        {
          EXPECT_NEAR(r.loops[k].secant_modulus / r.loops[k - 1].secant_modulus,
                      1.0,
                      0.01)
            << "cycle " << k + 1;
        }
    }
}

// A misspelt entry names the file, the line, the subsection and the
// declared entries closest to it; a misspelt subsection the same.
TEST(Triaxial, UnknownEntryNamesTheClosestDeclared)
{
  const Case        entry("# a comment\nsubsection consolidation\n"
                          "  set confining presure = 1e5\nend\n");
  const std::string message = entry.error();
  for (const std::string &fragment :
       {std::string("case.prm:3"),
        std::string("'confining presure'"),
        std::string("subsection 'consolidation'"),
        std::string("closest declared entries are 'confining pressure'")})
    EXPECT_NE(message.find(fragment), std::string::npos)
      << fragment << " in '" << message << "'";
  EXPECT_FALSE(fs::exists(entry.dir / "out"));

  const Case section("subsection consolidaton\n  set damping = 1\nend\n");
  EXPECT_NE(section.error().find(
              "case.prm:1: there is no subsection 'consolidaton' at the top "
              "level; the closest declared subsections are 'consolidation'"),
            std::string::npos)
    << section.error();

  EXPECT_EQ(cases::edit_distance("confining presure", "Confining Pressure"),
            1u);
  EXPECT_EQ(cases::closest_names("amplitde",
                                 {"frequency", "amplitudes", "amplitude"},
                                 2),
            (std::vector<std::string>{"amplitude", "amplitudes"}));
}

// Values the file admits but that are probably not meant warn with what was
// seen and the plausible range, each at its threshold (plausibility.h).
TEST(Triaxial, PlausibilityWarningsAndTheirThresholds)
{
  namespace pl        = cases::plausibility;
  const auto contains = [](const std::vector<std::string> &warnings,
                           const std::string              &fragment) {
    for (const std::string &w : warnings)
      if (w.find(fragment) != std::string::npos)
        return true;
    return false;
  };
  // Quartz, E = 70 GPa, with p = 200 meant as kPa.
  const auto kpa = Case("subsection consolidation\n  set confining pressure = "
                        "200\nend\nsubsection material 0\n  set young "
                        "modulus = 7e10\nend\nsubsection material 1\n  set "
                        "young modulus = 7e10\nend\n")
                     .parameters();
  const auto glass = cases::specimen_warnings(kpa, 0);
  ASSERT_EQ(glass.size(), 2u); // disks and ellipses
  EXPECT_TRUE(contains(glass, "stiffness number E*/p = 1.867e+08")) << glass[0];
  EXPECT_TRUE(contains(glass, "confining pressure = 200 Pa"));
  EXPECT_TRUE(contains(glass, "plausible: p in [3733, 7.467e+08] Pa"));

  // κ = E/(2(1 − ν²))/p at both ends of [50, 1e7], ν = 0.
  const auto kappa = [](const double k) {
    return Case("subsection consolidation\n  set confining pressure = 1e5\n"
                "end\nsubsection specimen\n  set ellipse fraction = 0\nend\n"
                "subsection material 0\n  set poisson ratio = 0\n"
                "  set young modulus = " +
                std::to_string(2 * k * 1e5) + "\nend\n")
      .parameters();
  };
  EXPECT_TRUE(
    cases::specimen_warnings(kappa(pl::min_stiffness_number), 0).empty());
  EXPECT_EQ(
    cases::specimen_warnings(kappa(0.99 * pl::min_stiffness_number), 0).size(),
    1u);
  EXPECT_TRUE(
    cases::specimen_warnings(kappa(pl::max_stiffness_number), 0).empty());
  EXPECT_EQ(
    cases::specimen_warnings(kappa(1.01 * pl::max_stiffness_number), 0).size(),
    1u);
  // The linear law with its own stiffness: κ of E* = 4 k_n/π.
  const auto spring = Case("subsection contact\n  set normal law = linear\n"
                           "  set linear normal stiffness = 1e3\nend\n")
                        .parameters();
  EXPECT_TRUE(contains(cases::specimen_warnings(spring, 0),
                       "contact/linear normal stiffness = 1000 Pa"));

  // The shipped scaled values warn of nothing (f = 10 Hz, dt = 1.2 µs).
  const Case scaled(random_specimen);
  const auto p = scaled.parameters();
  EXPECT_TRUE(cases::specimen_warnings(p, 1.2e-6).empty());
  EXPECT_TRUE(cases::amplitude_warnings(p, 2e-5).empty());

  // Steps per cycle: T = 0.1 s against [100, 1e7].
  EXPECT_TRUE(cases::specimen_warnings(p, 0.1 / 101).empty());
  EXPECT_TRUE(cases::specimen_warnings(p, 0.1 / 0.99e7).empty());
  const auto coarse = cases::specimen_warnings(p, 0.1 / 99);
  ASSERT_EQ(coarse.size(), 1u);
  EXPECT_TRUE(contains(coarse, "99 steps per loading cycle")) << coarse[0];
  EXPECT_TRUE(contains(coarse, "plausible: a frequency in"));
  EXPECT_EQ(cases::specimen_warnings(p, 0.1 / 1.01e7).size(), 1u);

  // Strain amplitude s0/h with h = 2 r height = 0.04 m.
  const double h = 0.04;
  EXPECT_TRUE(
    cases::amplitude_warnings(p, pl::max_strain_amplitude * h * 0.999).empty());
  const auto large =
    cases::amplitude_warnings(p, pl::max_strain_amplitude * h * 1.01);
  ASSERT_EQ(large.size(), 1u);
  EXPECT_TRUE(contains(large, "plausible: s0 in [4e-09, 0.0012] m"))
    << large[0];
  EXPECT_TRUE(
    cases::amplitude_warnings(p, pl::min_strain_amplitude * h * 1.01).empty());
  EXPECT_EQ(
    cases::amplitude_warnings(p, pl::min_strain_amplitude * h * 0.99).size(),
    1u);
}

// A consolidation that cannot converge says what it saw and what to change:
// grains held apart (no gravity, no settling) with servos that creep never
// form a specimen, touch no wall, and the servos run at their clamp.
TEST(Triaxial, ConsolidationThatCannotConvergeSaysWhatItSaw)
{
  const Case                      apart(R"(
subsection specimen
  set arrangement      = random
  set particle radius  = 0.001
  set width            = 5
  set height           = 10
end
subsection boundary
  set servo max velocity = 1e-9
end
subsection consolidation
  set settling time = 0
  set time limit    = 0.002
end
subsection time
  set gravity = 0, 0
end
subsection material 0
  set young modulus = 1e8
end
subsection material 1
  set young modulus = 1e8
end
)");
  const cases::TriaxialParameters p     = apart.parameters();
  cases::SpecimenState            state = cases::build_specimen(p);
  std::string                     message;
  try
    {
      cases::settle_and_consolidate(state, p, "");
    }
  catch (const dem::Error &e)
    {
      message = e.what();
    }
  for (const std::string &fragment :
       {std::string("did not converge within the time limit"),
        std::string("the specimen never formed"),
        std::string("touch no grain"),
        std::string("velocity clamp 1e-09 m/s"),
        std::string("raise boundary/servo max velocity"),
        std::string("consolidation/time limit")})
    EXPECT_NE(message.find(fragment), std::string::npos)
      << fragment << " in '" << message << "'";
}

// `cyclic rayleigh stiffness`: auto takes `rayleigh stiffness`, and 0 is a
// value of its own (not auto).
TEST(Triaxial, CyclicRayleighStiffnessIsAutoOrANumber)
{
  const auto cyclic = [](const std::string &value) {
    return Case("subsection elastic frame\n  set rayleigh stiffness = 2e-6\n" +
                (value.empty() ?
                   std::string() :
                   "  set cyclic rayleigh stiffness = " + value + "\n") +
                "end\n")
      .parameters()
      .frame.cyclic_rayleigh_stiffness;
  };
  EXPECT_EQ(cyclic(""), 2e-6);
  EXPECT_EQ(cyclic("auto"), 2e-6);
  EXPECT_EQ(cyclic(" Auto "), 2e-6);
  EXPECT_EQ(cyclic("0"), 0.);
  EXPECT_EQ(cyclic("1e-5"), 1e-5);
}

// Bad input stops with a clear message before anything runs (nothing is
// written).
TEST(Triaxial, BadInputStopsBeforeAnythingRuns)
{
  struct Bad
  {
    std::string section, entry, value, fragment;
    bool        sweep;
  };
  const std::vector<Bad> cases_ = {
    {"cyclic loading", "amplitude", "0", "amplitude s0 must be > 0", false},
    {"cyclic loading", "amplitude", "-1e-5", "must be > 0", false},
    {"cyclic loading", "frequency", "0", "frequency", false},
    {"cyclic loading", "frequency", "-3", "must be > 0 (Hz)", false},
    {"consolidation", "confining pressure", "-1", "must be >= 0", false},
    {"specimen", "width", "10.5", "whole number", false},
    {"specimen", "height", "7.25", "whole number", false},
    {"cyclic loading", "amplitudes", "", "at least one amplitude", true},
    {"cyclic loading", "amplitudes", "1e-5, -2e-5", "amplitudes", true},
    {"specimen", "ellipse fraction", "0.7", "at most 0.5", false},
    {"specimen", "disk material", "7", "no such material", false},
    {"cyclic loading", "amplitude", "0.5", "quarter of the specimen", false},
    {"output", "stop time", "-1", "stop time", false},
    {"elastic frame", "sub steps", "0", "'elastic frame/sub steps'", false},
    {"elastic frame",
     "consolidation sub steps",
     "0",
     "'elastic frame/consolidation sub steps'",
     false},
    {"elastic frame", "consolidation sub steps", "2.5", "whole number", false},
    {"elastic frame",
     "cyclic rayleigh stiffness",
     "-1e-5",
     "'elastic frame/cyclic rayleigh stiffness' = '-1e-5': expected 'auto' or "
     "a number in [0,",
     false},
    {"elastic frame",
     "cyclic rayleigh stiffness",
     "same",
     "'elastic frame/cyclic rayleigh stiffness'",
     false},
    {"output", "snapshot specimens", "-1", "'output/snapshot specimens'", true},
    {"output", "snapshot specimens", "1.5", "'all' or a whole number", true},
    {"output", "snapshot specimens", "first", "'all' or a whole number", true},
    // (with an amplitude for the sweep, which needs one first)
    {"output",
     "stop time",
     "0.01\nend\nsubsection cyclic loading\n  set amplitudes = 1e-5",
     "sweep and compare run to the end",
     true}};
  for (const Bad &b : cases_)
    {
      const std::string prm = "subsection " + b.section + "\n  set " + b.entry +
                              " = " + b.value + "\nend\n";
      const Case        c(prm);
      const std::string message = c.error(b.sweep);
      EXPECT_NE(message.find(b.fragment), std::string::npos)
        << b.entry << " = " << b.value << ": '" << message << "'";
      EXPECT_FALSE(fs::exists(c.dir / "out"));
    }
  // A good file passes.
  EXPECT_EQ(Case("").error(), "");
}


// The inertial number of run.json (doc/design.md §2.6.1): a disk (r = 1 mm,
// ρ = 2000) and an ellipse of the same area (a = 2 mm, b = 0.5 mm, ρ =
// 3000, so 1.5 times the mass) have d = 2 sqrt(a b) = 2 mm each and the
// mass-weighted ρ = (2000 + 1.5 · 3000)/2.5 = 2600 kg/m³; I = 2π f ε_a d
// sqrt(ρ/p) to round-off (1e-12). Above 10⁻³ a warning says so.
TEST(Plausibility, InertialNumber)
{
  dem::ParticleStore g;
  g.add_disk({0, 0}, 1e-3, 2000, 0);
  g.add_ellipse({0.01, 0}, 2e-3, 0.5e-3, 0.3, 3000, 1);
  std::vector<dem::Material> materials(2);
  materials[0].density = 2000;
  materials[1].density = 3000;
  const cases::InertialNumber i =
    cases::inertial_number(g, materials, 1e-3, 10, 1e5);
  const double expected = 2 * M_PI * 10 * 1e-3 * 2e-3 * std::sqrt(2600 / 1e5);
  EXPECT_NEAR(i.diameter, 2e-3, 1e-15);
  EXPECT_NEAR(i.density, 2600, 1e-9);
  EXPECT_NEAR(i.value, expected, 1e-12 * expected);
  EXPECT_TRUE(cases::inertial_number_warnings(i).empty());
  const cases::InertialNumber fast =
    cases::inertial_number(g, materials, 1e-3, 1e4, 1e5);
  ASSERT_GT(fast.value, 1e-3);
  const std::vector<std::string> w = cases::inertial_number_warnings(fast);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("inertial number I"), std::string::npos) << w[0];
  EXPECT_TRUE(
    std::isnan(cases::inertial_number(g, materials, 1e-3, 10, 0).value));
}


// lateral_profile.csv's widths (doc/design.md §2.6 item 8): per bin of
// height the extent of the grains across, a disk by its radius, an ellipse
// by its horizontal half-extent sqrt(a² cos²θ + b² sin²θ); an empty bin 0.
TEST(LateralProfile, GrainWidths)
{
  dem::ParticleStore g;
  g.add_disk({0, 0.05}, 1e-3, 2000, 0);
  g.add_ellipse({0.01, 0.05}, 2e-3, 1e-3, 0, 2000, 0);
  g.add_ellipse({0.02, 0.95}, 2e-3, 1e-3, M_PI / 2, 2000, 0);
  const std::vector<double> w = cases::grain_width_profile(g, 0, 1);
  ASSERT_EQ(w.size(), cases::lateral_profile_bins);
  EXPECT_NEAR(w[0], 0.01 + 2e-3 + 1e-3, 1e-15);
  EXPECT_NEAR(w[9], 2e-3, 1e-15);
  EXPECT_EQ(w[5], 0.0);
}
