// The shared law tests (tests/dem/law_checks.h) over every registered law,
// so that a law added to dem/include/dem/laws/law_registry.h joins them
// without a line here; the registry's own wiring: pair constants, help
// text, the check of every pair type.

#include <dem/contact_law.h>
#include <dem/exceptions.h>
#include <dem/laws/law_registry.h>
#include <dem/system.h>

#include <gtest/gtest.h>

#include "dem_test_helpers.h"
#include "law_checks.h"

#include <set>
#include <string>
#include <type_traits>

namespace
{
  template <typename List, typename F>
  unsigned int
  count_laws(List list, F &&f)
  {
    unsigned int n = 0;
    dem::for_each_law(list, [&](auto *law) {
      f(law);
      ++n;
    });
    return n;
  }

  /// Test laws that refuse one pair type, for the check of every pair type.
  struct RefusesCurvedPairs
  {
    static const char *
    check_pair(const dem::PairProperties &, const bool b_is_flat)
    {
      return b_is_flat ? nullptr : "no curved pairs";
    }
  };
  struct RefusesSoftWalls
  {
    static const char *
    check_pair(const dem::PairProperties &pair, const bool b_is_flat)
    {
      return b_is_flat && !pair.b_is_rigid ? "no elastic walls" : nullptr;
    }
  };
} // namespace


// K = dF/dδ, dU/dδ = F, zero at contact, symmetry, for every pair type and
// every registered normal law.
TEST(NormalLaws, StiffnessAndEnergyAreDerivatives)
{
  const unsigned int n = count_laws(dem::NormalLaws{}, [](auto *law) {
    using Law = std::remove_pointer_t<decltype(law)>;
    law_checks::check_normal_law<Law>();
    // With the example values of its own parameters as well.
    dem::ContactParameters examples;
    for (const dem::LawParameter &p : dem::law_parameters<Law>())
      examples.law_parameters[p.name] = p.example_value;
    law_checks::check_normal_law<Law>(examples);
  });
  EXPECT_EQ(n, dem::law_names(dem::NormalLaws{}).size());
}

TEST(NormalLaws, OwnParametersReachTheForce)
{
  count_laws(dem::NormalLaws{}, [](auto *law) {
    using Law = std::remove_pointer_t<decltype(law)>;
    law_checks::check_law_parameters<Law>();
    law_checks::check_normal_law_parameters_reach_the_force<Law>();
  });
}

TEST(DampingLaws, DissipateAndAreSymmetric)
{
  count_laws(dem::DampingLaws{}, [](auto *law) {
    using Law = std::remove_pointer_t<decltype(law)>;
    law_checks::check_damping_law<Law>();
    law_checks::check_law_parameters<Law>();
  });
}

TEST(TangentialLaws, CoulombLimitAndEnergy)
{
  count_laws(dem::TangentialLaws{}, [](auto *law) {
    using Law = std::remove_pointer_t<decltype(law)>;
    law_checks::check_tangential_law<Law>();
    law_checks::check_law_parameters<Law>();
  });
}

// Names are unique within a kind, every law has a description, and the
// help text of each selecting entry names every law with its description.
TEST(LawRegistry, NamesDescriptionsAndHelp)
{
  const auto check = [](auto list) {
    const std::string     help = dem::law_help(list);
    std::set<std::string> names;
    dem::for_each_law(list, [&](auto *law) {
      using Law = std::remove_pointer_t<decltype(law)>;
      EXPECT_TRUE(names.insert(Law::name).second) << Law::name;
      EXPECT_NE(help.find(std::string(Law::name) + " = " + Law::description),
                std::string::npos)
        << help;
    });
  };
  check(dem::NormalLaws{});
  check(dem::DampingLaws{});
  check(dem::TangentialLaws{});
  std::set<std::string> parameters;
  for (const dem::RegisteredLawParameter &p : dem::registered_law_parameters())
    EXPECT_TRUE(parameters.insert(p.parameter.name).second) << p.parameter.name;
}

// make_pair_properties hands the selected law its parameter: the linear
// law's k_n is `linear normal stiffness`, or π E*/4 when that is 0; an
// unknown law is refused.
TEST(LawRegistry, PairConstantsFromTheSelectedLaw)
{
  const dem::Material    glass = dem_test::glass();
  dem::ContactParameters contact;
  contact.normal_law  = "linear";
  const double e_star = 1.0 / (2 * (1 - 0.2 * 0.2) / 48e9); // two glass bodies
  EXPECT_NEAR(dem::make_pair_properties(glass, glass, false, contact)
                  .normal_constants[0] /
                (0.25 * M_PI * e_star),
              1.0,
              1e-15);
  contact.law_parameters["linear normal stiffness"] = 3.5e8;
  EXPECT_EQ(
    dem::make_pair_properties(glass, glass, false, contact).normal_constants[0],
    3.5e8);
  EXPECT_FALSE(
    dem::stiffness_from_young_modulus<dem::LinearNormalLaw>(contact));
  contact.normal_law = "no such law";
  EXPECT_THROW(dem::make_pair_properties(glass, glass, false, contact),
               std::invalid_argument);
}

// check_pair runs for every pair type: each pair of the particles'
// materials (b curved) and each particle material with each wall (b flat),
// and not for materials no particle uses.
TEST(LawRegistry, CheckPairForEveryPairType)
{
  std::vector<dem::PairProperties> particles(4); // 2 materials
  std::vector<dem::PairProperties> walls(2);     // 2 materials × 1 wall
  walls[0].b_is_rigid = true;
  walls[1].b_is_rigid = false;
  EXPECT_EQ(
    dem::pair_problem<RefusesCurvedPairs>(particles, {true, false}, walls, 1),
    "materials 0 and 0: no curved pairs");
  EXPECT_EQ(
    dem::pair_problem<RefusesSoftWalls>(particles, {true, false}, walls, 1),
    "");
  EXPECT_EQ(
    dem::pair_problem<RefusesSoftWalls>(particles, {false, true}, walls, 1),
    "wall 0 and material 1: no elastic walls");
  EXPECT_EQ(
    dem::pair_problem<RefusesCurvedPairs>(particles, {false, false}, walls, 1),
    "");

  // The system refuses a law that cannot describe one of its pairs: the
  // hertz_line law against a flat wall of finite E.
  dem::ParticleStore s;
  s.add_disk({0, 0}, 0.01, 2800, 0);
  std::vector<dem::Wall> floor = {
    dem::make_straight_wall("floor", {-1, -0.02}, {1, -0.02}, 0, true)};
  floor[0].rigid = false;
  try
    {
      const dem::System system(s,
                               {dem_test::glass()},
                               floor,
                               dem_test::parameters("hertz_line"));
      ADD_FAILURE() << "an elastic flat wall was accepted by hertz_line";
    }
  catch (const dem::Error &e)
    {
      EXPECT_NE(std::string(e.what()).find("wall 0 and material 0: the "
                                           "hertz_line law is undefined"),
                std::string::npos)
        << e.what();
    }
}
