// The coupled triaxial protocol (doc/design.md §2.6–2.8): grains in the deal.II
// frame of platens and membranes through settling, consolidation and
// cycling. Containment over ten cycles, the effect of FE sub-stepping, and
// the frame's stiffness limits against the rigid walls.

#include <deal.II/base/mpi.h>

#include <cases/elastic_boundary.h>
#include <cases/triaxial.h>
#include <cases/triaxial_parameters.h>
#include <coupling/frame_coupler.h>
#include <dem/exceptions.h>

#include <gtest/gtest.h>

#include "../cases/triaxial_case.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace fs = std::filesystem;

namespace
{
  using test_support::Case;

  /// The frame of cases/coupled-backbone.prm around a small specimen, with
  /// elements of one particle radius along the faces unless told (the
  /// shipped case has 2r).
  std::string
  coupled_case(const std::string &specimen,
               const unsigned     cycles,
               const std::string &sub_steps,
               const std::string &element_length            = "auto",
               const std::string &cyclic_rayleigh_stiffness = "auto")
  {
    return specimen + R"(
subsection boundary
  set boundary = elastic
end
subsection elastic frame
  set rayleigh stiffness = 1e-6
  set cyclic rayleigh stiffness = )" +
           cyclic_rayleigh_stiffness + R"(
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
  ASSERT_TRUE(coupling::particles_outside(state.system).empty());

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
    if (!coupling::particles_outside(s.system).empty())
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


// The elastic frame takes over the consolidated specimen in a new
// dem::System: the grains keep their velocity damping (and the time). A
// restart in the consolidation against the frame sets the damping anew, so
// a lost damping made restarted runs differ from uninterrupted ones.
TEST(CoupledTriaxial, TakeOverKeepsTheVelocityDamping)
{
  const Case                      c(coupled_case(random_specimen, 1, "auto"));
  const cases::TriaxialParameters p     = c.parameters();
  cases::SpecimenState            state = cases::build_specimen(p);
  ASSERT_EQ(state.boundary->name(), "rigid");
  state.system.set_velocity_damping(123.);
  state.system.set_time(0.25);
  cases::take_over_consolidated_specimen(state, p);
  ASSERT_EQ(state.boundary->name(), "elastic");
  EXPECT_EQ(state.system.get_velocity_damping(), 123.);
  EXPECT_EQ(state.system.time(), 0.25);
}


// The frame takes over the specimen in a new dem::System that keeps the
// grain contacts' tangential springs (doc/design.md §2.7): the number of
// touching grain pairs and Σ|ξ| are the same just before and just after.
TEST(CoupledTriaxial, TakeOverKeepsTheTangentialSprings)
{
  // Settled and consolidated by the rigid walls, then taken over as the
  // protocol does.
  const Case                      c(coupled_case(random_specimen, 1, "auto"));
  const cases::TriaxialParameters p     = c.parameters();
  cases::TriaxialParameters       rigid = p;
  rigid.boundary.boundary               = "rigid";
  cases::SpecimenState state            = cases::build_specimen(rigid);
  cases::settle_and_consolidate(state, rigid, "");
  ASSERT_EQ(state.boundary->name(), "rigid");
  const auto springs = [](const dem::System &s) {
    double sum = 0;
    for (const dem::PairHistory &h : s.pair_history())
      sum += std::abs(h.displacement);
    return sum;
  };
  const std::vector<dem::PairHistory> before    = state.system.pair_history();
  const std::size_t                   n_before  = before.size();
  const double                        xi_before = springs(state.system);
  ASSERT_GT(n_before, 20u);
  ASSERT_GT(xi_before, 0.);
  cases::take_over_consolidated_specimen(state, p);
  ASSERT_EQ(state.boundary->name(), "elastic");
  const std::vector<dem::PairHistory> after = state.system.pair_history();
  EXPECT_EQ(after.size(), n_before);
  // Every contact is carried over. Not all bitwise: the new System
  // evaluates its forces once (Δt = 0, as refresh() does), and a sliding
  // contact's ξ is capped anew at −(F_t + η v_t)/k_t with the grains'
  // velocities at the step's end instead of the half-step ones of the
  // step's own evaluation. The others keep their ξ bit for bit: 64 of 68
  // here; over this specimen with seeds 1–8, 94.1–100 % of the contacts
  // (mean 98.0 %, sd 1.9 %; seed 1 the lowest), the bound 90 %. Σ|ξ| then
  // moves by the sliding contacts' share of that (over seeds 1–8 at most
  // 9.7e-6 relative, mean 3.2e-6; the bound 1e-4), while one
  // lost spring of average size would move it by 1/n, 1.5e-2 here, and
  // without the carried history Σ|ξ| would be 0.
  std::size_t n_found = 0, n_same = 0;
  for (const dem::PairHistory &b : before)
    for (const dem::PairHistory &a : after)
      if (a.id_a == b.id_a && a.id_b == b.id_b)
        {
          ++n_found;
          n_same += a.displacement == b.displacement;
        }
  EXPECT_EQ(n_found, n_before);
  EXPECT_GE(n_same, 9 * n_before / 10);
  EXPECT_NEAR(springs(state.system), xi_before, 1e-4 * xi_before);
  std::cout << "take-over: " << n_before << " grain contacts, " << n_same
            << " with the same spring, sum |xi| " << xi_before << " before, "
            << springs(state.system) << " after" << std::endl;
}


// dissipated_work is the boundary's work on the grains less the change of
// the grains' energy (doc/design.md §2.6 item 4): with e = 1, μ = 0 and no
// damping it stays near 0, while the frame takes up the cell pressure's
// pre-stress (work the grains never received; the former definition
// subtracted it). The faces' work is summed by the trapezoidal rule of the
// coupler (FrameCoupler::last_step_work); the end-of-step rule, −F·v ×
// Δt, drifted by 36 % of the work exchanged with the default grains.
// Two grain stiffnesses: quartz (E = 70 GPa) and the default scaled grains
// (E = 100 and 200 MPa), whose 2·10⁴ steps of 1.24 µs cover 25 ms of a
// grain gas bouncing against the light membrane, about 19 times the quartz
// run's time (the time step goes as 1/√E).
TEST(CoupledTriaxial, NoDissipationWithoutLosses)
{
  for (const bool quartz : {true, false})
    {
      std::string prm = random_specimen + R"(
subsection boundary
  set boundary = elastic
end
subsection elastic frame
  set rayleigh stiffness = 0
  set rayleigh mass      = 0
end
subsection material 4
  set young modulus = 1e8
end
)";
      for (unsigned int k = 0; k < 5; ++k)
        prm += "subsection material " + std::to_string(k) +
               "\n  set restitution = 1\n  set friction = 0\n" +
               (k < 2 && quartz ? "  set young modulus = 7e10\n" : "") +
               "end\n";
      const Case                      c(prm);
      const cases::TriaxialParameters p     = c.parameters();
      cases::SpecimenState            state = cases::build_specimen(p);
      cases::take_over_consolidated_specimen(state, p);
      ASSERT_EQ(state.boundary->name(), "elastic");
      state.system.set_velocity_damping(0.);
      cases::LoadTargets targets;
      targets.phase    = cases::Phase::consolidate;
      targets.pressure = 1e4;
      double scale = 0, largest = 0, frame = 0;
      for (unsigned int k = 1; k <= 20000; ++k)
        {
          cases::advance(state, targets);
          if (k % 100 != 0)
            continue;
          const cases::HistoryRow r =
            cases::measure(state, cases::Phase::consolidate);
          scale =
            std::max(scale, std::abs(state.input_work) + r.kinetic_energy);
          largest = std::max(largest, std::abs(r.dissipated_work));
          frame   = std::max(frame, r.boundary_energy);
        }
      ASSERT_GT(scale, 0.);
      // Quartz: measured 0.045 % (0.31 % with the end-of-step rule); over
      // this specimen with seeds 1–8, 0.045–0.15 % (mean 0.085 %), the
      // bound 1 %. The scaled grains: measured 2.7 %, the staggered
      // exchange's energy error over the longer run (the coupled gas of
      // CoupledDynamics.EnergyConservedByTheExplicitScheme drifts by
      // 1.1 % over 10⁵ steps); over seeds 1–8, 2.0–3.2 % (mean 2.6 %,
      // sd 0.41 %), the bound 5 %, 5.8 sd above that mean.
      EXPECT_LT(largest, (quartz ? 1e-2 : 5e-2) * scale);
      std::cout << (quartz ? "quartz" : "scaled") << " grains, no losses: "
                << "largest |dissipated work| " << largest << " J/m of "
                << scale << " J/m exchanged (frame energy " << frame
                << " J/m, which the former definition subtracted)" << std::endl;
    }
}


// The consolidation against the frame runs its own m (`consolidation sub
// steps`, default 1) and the cycles `sub steps`: with `sub steps = 4` the
// consolidated specimen is bitwise that of m = 1 throughout, and the cycles
// then differ. With `consolidation sub steps = auto` the consolidation runs
// m = 4 too and ends in another state, which shows the entry takes effect
// (on the 406-grain default specimen that state is 0.1 % looser:
// cases/README.md, "Sub-stepping").
TEST(CoupledTriaxial, ConsolidatesAgainstTheFrameWithItsOwnSubSteps)
{
  const auto with_consolidation_m = [](std::string prm, const char *m) {
    const std::string entry = "subsection elastic frame\n";
    return prm.insert(prm.find(entry) + entry.size(),
                      std::string("  set consolidation sub steps = ") + m +
                        "\n");
  };
  const std::string split = coupled_case(random_specimen, 1, "4");
  const std::string whole = coupled_case(random_specimen, 1, "1");
  const std::string four  = with_consolidation_m(split, "auto");

  double                 amplitude[2] = {0, 0};
  double                 height[3]    = {0, 0, 0};
  std::vector<dem::Vec2> positions[2];
  const std::string     *prm[3] = {&split, &whole, &four};
  for (unsigned k = 0; k < 3; ++k)
    {
      const Case                      c(*prm[k]);
      const cases::TriaxialParameters p     = c.parameters();
      cases::SpecimenState            state = cases::build_specimen(p);
      cases::settle_and_consolidate(state, p, "");
      const coupling::FrameCoupler &coupler =
        dynamic_cast<cases::ElasticBoundary &>(*state.boundary).frame_coupler();
      EXPECT_EQ(coupler.sub_steps(), k == 2 ? 4u : 1u);
      height[k] = state.reference_height;
      if (k == 2)
        break;
      const dem::ParticleStore &s = state.system.particles();
      positions[k].resize(s.size());
      for (std::size_t i = 0; i < s.size(); ++i)
        positions[k][s.id[i]] = s.position(i);
      fs::create_directories(c.dir / "out");
      amplitude[k] = cases::run_cyclic(state,
                                       p.cyclic.amplitude,
                                       p,
                                       (c.dir / "out").string())
                       .backbone.stress_amplitude;
      std::cout << (k == 0 ? "cycles with m = 4" : "cycles with m = 1")
                << ": stress amplitude " << amplitude[k] << " Pa" << std::endl;
    }
  EXPECT_EQ(height[0], height[1]);
  ASSERT_EQ(positions[0].size(), positions[1].size());
  std::size_t moved = 0;
  for (std::size_t i = 0; i < positions[0].size(); ++i)
    moved += positions[0][i].x != positions[1][i].x ||
             positions[0][i].y != positions[1][i].y;
  EXPECT_EQ(moved, 0u);
  EXPECT_NE(height[2], height[0]);
  std::cout << "consolidated h0: m = 1 " << height[0] << " m, m = 4 "
            << height[2] << " m" << std::endl;
  // The cycles ran another m. On a random specimen one run's stress
  // amplitude is chaotic at the few-per-cent level (here 6 % between the
  // two from the same state; over 6 pairs of 406-grain runs at s0 = 20 um
  // −0.49 %, standard error 0.25 %, cases/README.md), so the 2 % of the
  // brief is checked on the lattice below.
  EXPECT_GT(amplitude[1], 1e3);
  EXPECT_NE(amplitude[0], amplitude[1]);
}


// FE sub-stepping: m = 1, the entry's default m (auto, 4) and the shipped
// cases' m = 8 give loops whose stress amplitudes differ by less than 2 %.
// All consolidate against the frame with m = 1 (the default `consolidation
// sub steps`), so only the cycles' m differs; a regular lattice specimen,
// whose loops are not chaotic (a random one's are, above; over 16 random
// specimens m = 8 agrees with m = 1 within the spread: cases/README.md,
// "Sub-stepping"). The face elements are 0.7 r long: with elements of r
// every side grain of the lattice sits level with a support point, where
// its contact is shared by the two segments there and jumps between them
// as the membrane vibrates by nanometres; the m = 4 scheme turns that into
// a 5 % noise in the membrane force (measured: 82.9 against 87.5 kPa).
// Measured here: +0.006 % (m = 4) and +0.10 % (m = 8). m = 10, 12 and 16
// in the cycles stop here, a grain 0.10 radii into the right membrane.
TEST(CoupledTriaxial, SubSteppingChangesTheStressAmplitudeByLessThanTwoPercent)
{
  double      amplitude[3] = {0, 0, 0};
  const char *m[3]         = {"1", "auto", "8"};
  for (unsigned k = 0; k < 3; ++k)
    {
      const cases::CyclicResult r =
        Case(coupled_case(lattice_specimen, 2, m[k], "0.0007")).run_cyclic();
      amplitude[k] = r.backbone.stress_amplitude;
      std::cout << "m = " << m[k] << ": stress amplitude " << amplitude[k]
                << " Pa, D = " << r.backbone.damping_ratio << std::endl;
    }
  EXPECT_GT(amplitude[0], 1e3);
  EXPECT_NEAR(amplitude[1] / amplitude[0], 1.0, 0.02);
  EXPECT_NEAR(amplitude[2] / amplitude[0], 1.0, 0.02);
}


// The shipped windows: with the frame's stiffness-proportional damping in
// the cycles of cases/coupled-backbone.prm (`cyclic rayleigh stiffness =
// 1e-5`: ζ = α_K ω/2 = 1.6e-3 at the 50 Hz of this test, 0.5 at ω = 10⁵
// 1/s, the grains' contact frequencies against the membrane) windows of 16
// DEM steps run on the lattice, where they stop with α_K = 1e-6 s (below),
// and agree with m = 1 at the same damping; both consolidate with 1e-6 s.
// Measured: +0.02 % (m = 16). With 1e-5 s in both phases m = 16 gave
// −0.02 % and m = 24 −0.43 %, and m = 32 stopped. The same with the
// shipped case's elements of twice the particle radius (0.002 here):
// measured −0.004 %.
TEST(CoupledTriaxial, SixteenStepWindowsWithTheShippedDampingAgreeWithOneStep)
{
  for (const std::string element_length : {"0.0007", "0.002"})
    {
      SCOPED_TRACE("element length " + element_length);
      double      amplitude[2] = {0, 0};
      const char *m[2]         = {"1", "16"};
      for (unsigned k = 0; k < 2; ++k)
        {
          const cases::CyclicResult r =
            Case(
              coupled_case(lattice_specimen, 2, m[k], element_length, "1e-5"))
              .run_cyclic();
          amplitude[k] = r.backbone.stress_amplitude;
          std::cout << "element length " << element_length
                    << ", alpha_K = 1e-5 s, m = " << m[k]
                    << ": stress amplitude " << amplitude[k]
                    << " Pa, D = " << r.backbone.damping_ratio << std::endl;
        }
      EXPECT_GT(amplitude[0], 1e3);
      EXPECT_NEAR(amplitude[1] / amplitude[0], 1.0, 0.02);
    }
}


// A window too long for the lattice of the tests above at α_K = 1e-6 s
// (m = 16 in the cycles stops with a grain 0.10 radii into the right
// membrane): the stability guard's message keeps its advice and names the
// sub-steps entries and the frame's damping, since a smaller m or more
// damping of the membrane's fast modes is what steadies it.
TEST(CoupledTriaxial, UnstableWindowNamesTheSubSteps)
{
  std::string message;
  try
    {
      Case(coupled_case(lattice_specimen, 2, "16", "0.0007")).run_cyclic();
    }
  catch (const dem::Error &e)
    {
      message = e.what();
    }
  std::cout << message << std::endl;
  for (const std::string &fragment :
       {std::string("unstable run stopped"),
        std::string("numerics/max overlap fraction"),
        std::string("Lower the time step"),
        std::string("every m = 16 DEM steps"),
        std::string("'elastic frame/sub steps'"),
        std::string("'consolidation sub steps'"),
        std::string("'elastic frame/cyclic rayleigh stiffness'")})
    EXPECT_NE(message.find(fragment), std::string::npos) << fragment;
}


namespace
{
  /// The cyclic secant modulus of the parameter file's case.
  double
  secant_modulus(const std::string &prm, const std::string &label)
  {
    const cases::CyclicResult r = Case(prm).run_cyclic();
    std::cout << label << ": secant modulus " << r.backbone.secant_modulus
              << " Pa (stress amplitude " << r.backbone.stress_amplitude
              << " Pa)" << std::endl;
    return r.backbone.secant_modulus;
  }

  /// @p prm (of coupled_case()) with the membrane (material 4) and platen
  /// (material 3) moduli replaced.
  std::string
  with_frame_moduli(std::string prm, const double membrane, const double platen)
  {
    const std::string membrane_entry =
      "subsection material 4\n  set young modulus = 1e7\n";
    const std::size_t at = prm.find(membrane_entry);
    if (at == std::string::npos)
      throw std::logic_error("no membrane modulus in the case");
    std::ostringstream entries;
    entries << "subsection material 4\n  set young modulus = " << membrane
            << "\n";
    prm.replace(at, membrane_entry.size(), entries.str());
    std::ostringstream platen_entries;
    platen_entries << "subsection material 3\n  set young modulus = " << platen
                   << "\nend\n";
    return prm + platen_entries.str();
  }

  std::string
  with_rigid_walls(std::string prm)
  {
    const std::string entry = "set boundary = elastic";
    const std::size_t at    = prm.find(entry);
    if (at == std::string::npos)
      throw std::logic_error("no boundary entry in the case");
    return prm.replace(at, entry.size(), "set boundary = rigid");
  }
} // namespace


// The stiffness limits of the frame (doc/design.md §2.8), on the lattice
// specimen (the same packing in every run). The rigid case's side walls are
// servo-controlled at σ = p, so their flexible-boundary counterpart is the
// soft membrane: as E_m → 0 a tied membrane passes the cell pressure to the
// grains unchanged and carries no axial load, and the coupled secant
// modulus tends to the rigid-wall one. A stiffer membrane moves it away: it
// confines the sides and carries axial load (E_m → ∞ is a fixed side wall,
// not a servo). The platens tend to the rigid ones as E_p grows.
TEST(CoupledTriaxial, SofterMembranesAndStifferPlatensApproachTheRigidWalls)
{
  const std::string base  = coupled_case(lattice_specimen, 2, "auto", "0.0007");
  const double      rigid = secant_modulus(with_rigid_walls(base), "rigid");
  // Steel platens, membranes from 100 to 10 MPa.
  const double membrane_moduli[3] = {1e8, 3e7, 1e7};
  double       gap[3];
  for (unsigned int k = 0; k < 3; ++k)
    gap[k] = secant_modulus(with_frame_moduli(base, membrane_moduli[k], 2e11),
                            "E_m = " + std::to_string(membrane_moduli[k])) /
               rigid -
             1.;
  // Platens a thousand times softer than steel, 10 MPa membranes.
  const double soft_platen_gap =
    secant_modulus(with_frame_moduli(base, 1e7, 2e8), "E_p = 2e8") / rigid - 1.;
  for (unsigned int k = 0; k < 3; ++k)
    std::cout << "E_m = " << membrane_moduli[k]
              << " Pa, E_p = 2e11 Pa: elastic/rigid - 1 = " << gap[k]
              << std::endl;
  std::cout << "E_m = 1e7 Pa, E_p = 2e8 Pa: elastic/rigid - 1 = "
            << soft_platen_gap << std::endl;
  EXPECT_GT(rigid, 1e6);

  // The membrane's share is linear in E_m (measured 22.0, 6.5 and 2.3 %:
  // 2.2e-9 per Pa each) and its straight-line fit passes through the rigid
  // walls' modulus at E_m = 0 within 1 % (measured 0.06 %).
  EXPECT_GT(gap[0], gap[1]);
  EXPECT_GT(gap[1], gap[2]);
  EXPECT_GT(gap[2], 0.);
  double mean_e = 0, mean_gap = 0;
  for (unsigned int k = 0; k < 3; ++k)
    {
      mean_e += membrane_moduli[k] / 3;
      mean_gap += gap[k] / 3;
    }
  double sxy = 0, sxx = 0;
  for (unsigned int k = 0; k < 3; ++k)
    {
      sxy += (membrane_moduli[k] - mean_e) * (gap[k] - mean_gap);
      sxx += (membrane_moduli[k] - mean_e) * (membrane_moduli[k] - mean_e);
    }
  const double intercept = mean_gap - sxy / sxx * mean_e;
  std::cout << "gap at E_m = 0 (straight-line fit): " << intercept << std::endl;
  EXPECT_LT(std::abs(intercept), 0.01);

  // Platens 1000 times softer than steel lower the modulus by ~20 %
  // (measured −19.6 %); with steel ones only the membrane's share is left.
  EXPECT_LT(soft_platen_gap, -0.1);
  EXPECT_LT(std::abs(gap[2]), 0.2 * std::abs(soft_platen_gap));
}



namespace
{
  /// The whole text of a file.
  std::string
  read_file(const fs::path &path)
  {
    std::ifstream      in(path);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
  }

  /// The number after "key": in a run.json.
  double
  json_number(const std::string &json, const std::string &key)
  {
    const std::string quoted = "\"" + key + "\": ";
    const std::size_t at     = json.find(quoted);
    if (at == std::string::npos)
      throw std::runtime_error("no " + key + " in run.json");
    return std::stod(json.substr(at + quoted.size()));
  }
} // namespace


// `axial stress = grains` takes the loops from the grains' force on the
// bottom platen: the run itself is the same bit for bit (history.csv), and
// the stress amplitude falls by the membranes' share of the load cell. That
// share, for two strips of thickness t_m compressed with the specimen's
// axial strain in plane strain, is 2 t_m E_m/(1 − ν_m²) ε_a / L; the strips
// also bend between the grains and are tied to the platens. The measured
// share over the estimate is a statistic of the packing: over 12 packings
// (seeds 1–12) its mean is 0.90 and its standard deviation 0.12 (0.65 to
// 1.05). The test takes the mean over seeds 1–4 (its standard error about
// 0.06) and allows 30 %.
TEST(CoupledTriaxial, GrainStressLeavesOutTheMembranesShare)
{
  std::string       prm             = coupled_case(random_specimen, 2, "auto");
  const std::string amplitude_entry = "set amplitude         = 2e-5";
  const std::size_t at              = prm.find(amplitude_entry);
  ASSERT_NE(at, std::string::npos);
  prm.replace(at, amplitude_entry.size(), "set amplitude = 2e-4");
  const std::string grains_prm =
    prm + "subsection cyclic loading\n  set axial stress = grains\nend\n";

  const Case                load_cell(prm), grains(grains_prm);
  const cases::CyclicResult a = load_cell.run_cyclic();
  const cases::CyclicResult b = grains.run_cyclic();
  EXPECT_EQ(read_file(load_cell.dir / "out" / "history.csv"),
            read_file(grains.dir / "out" / "history.csv"));
  EXPECT_NE(read_file(load_cell.dir / "out" / "loops.csv"),
            read_file(grains.dir / "out" / "loops.csv"));
  EXPECT_NE(read_file(grains.dir / "out" / "run.json")
              .find("\"axial_stress\": \"grains\""),
            std::string::npos);

  const cases::TriaxialParameters p = load_cell.parameters();
  const dem::Material &membrane     = p.materials.at(p.frame.membrane_material);
  const double width = json_number(read_file(grains.dir / "out" / "run.json"),
                                   "consolidated_width");
  const double share = 2 * p.frame.membrane_thickness * membrane.young_modulus /
                       (1 - membrane.poisson_ratio * membrane.poisson_ratio) *
                       b.backbone.strain_amplitude / width;
  const double measured =
    a.backbone.stress_amplitude - b.backbone.stress_amplitude;
  std::cout << "stress amplitude: load cell " << a.backbone.stress_amplitude
            << " Pa, grains " << b.backbone.stress_amplitude
            << " Pa; difference " << measured << " Pa, strip estimate " << share
            << " Pa (width " << width << " m, strain amplitude "
            << b.backbone.strain_amplitude << ")" << std::endl;
  EXPECT_EQ(a.backbone.strain_amplitude, b.backbone.strain_amplitude);
  // Three more packings, from the load-cell runs' grain_stress_amplitude
  // (the grains run's stress amplitude, below).
  double sum_of_ratios = measured / share;
  for (const int seed : {2, 3, 4})
    {
      const Case other(prm + "subsection specimen\n  set seed = " +
                       std::to_string(seed) + "\nend\n");
      const cases::CyclicResult r = other.run_cyclic();
      const double w = json_number(read_file(other.dir / "out" / "run.json"),
                                   "consolidated_width");
      const double ratio =
        (r.backbone.stress_amplitude - r.backbone.grain_stress_amplitude) /
        (share * width / b.backbone.strain_amplitude *
         r.backbone.strain_amplitude / w);
      std::cout << "seed " << seed << ": measured share / estimate " << ratio
                << std::endl;
      sum_of_ratios += ratio;
    }
  std::cout << "seed 1: measured share / estimate " << measured / share
            << "; mean over 4 packings " << sum_of_ratios / 4 << std::endl;
  EXPECT_NEAR(sum_of_ratios / 4, 1.0, 0.3);
  // The load-cell run reports the grains' amplitude beside its own
  // (grain_stress_amplitude, doc/design.md §2.6 item 6): the grains run's
  // stress amplitude, bit for bit, so one run shows the membranes' share.
  ASSERT_EQ(a.loops.size(), b.loops.size());
  for (std::size_t k = 0; k < a.loops.size(); ++k)
    {
      EXPECT_EQ(a.loops[k].grain_stress_amplitude, b.loops[k].stress_amplitude);
      EXPECT_EQ(b.loops[k].grain_stress_amplitude, b.loops[k].stress_amplitude);
    }
  EXPECT_EQ(a.backbone.grain_stress_amplitude, b.backbone.stress_amplitude);
  EXPECT_GT(a.backbone.stress_amplitude, a.backbone.grain_stress_amplitude);
}


int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
