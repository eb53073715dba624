// The README's sample law ("Extending: adding a contact law"), compiled
// from the README's own code block (tests/cases/CMakeLists.txt extracts
// it), through the shared law tests and the parameter file.

#include <deal.II/base/parameter_handler.h>

#include <cases/dem_parameters.h>
#include <dem/laws/law_registry.h>

#include <gtest/gtest.h>

#include "../dem/law_checks.h"
#include "power_normal_law.h" // from README.md

#include <cmath>
#include <string>

namespace
{
  using SampleLaws = dem::LawList<dem::PowerNormalLaw>;
}

TEST(SampleLaw, PassesTheSharedLawTests)
{
  law_checks::check_normal_law<dem::PowerNormalLaw>();
  law_checks::check_law_parameters<dem::PowerNormalLaw>();
  law_checks::check_normal_law_parameters_reach_the_force<
    dem::PowerNormalLaw>();
  EXPECT_EQ(dem::law_help(SampleLaws{}), "power = F = k delta^1.5");
}

// Its parameter is an entry of subsection `contact` with the declared
// default and range, and the value set in a file reaches the force:
// F = k δ^1.5 to round-off.
TEST(SampleLaw, ParameterFromTheParameterFile)
{
  const std::vector<dem::RegisteredLawParameter> parameters =
    dem::law_parameter_list(SampleLaws{}, "normal");
  ASSERT_EQ(parameters.size(), 1u);
  EXPECT_EQ(parameters[0].law, "power");
  const auto read = [&](const std::string &text) {
    dealii::ParameterHandler prm;
    prm.enter_subsection("contact");
    cases::declare_law_parameters(prm, parameters);
    prm.leave_subsection();
    prm.parse_input_from_string(text);
    dem::ContactParameters contact;
    prm.enter_subsection("contact");
    cases::parse_law_parameters(prm, parameters, contact);
    prm.leave_subsection();
    return contact;
  };
  EXPECT_EQ(dem::law_values<dem::PowerNormalLaw>(read(""))[0], 1e13);
  const dem::ContactParameters contact =
    read("subsection contact\n  set power law stiffness = 2e13\nend\n");
  EXPECT_EQ(dem::law_values<dem::PowerNormalLaw>(contact)[0], 2e13);
  dem::PairProperties pair;
  dem::prepare_pair<dem::PowerNormalLaw>(contact, pair);
  const double delta = 3e-6;
  EXPECT_NEAR(dem::PowerNormalLaw::evaluate(delta, 0.01, 0.01, pair).force /
                (2e13 * std::pow(delta, 1.5)),
              1.0,
              1e-15);
  EXPECT_FALSE(dem::stiffness_from_young_modulus<dem::PowerNormalLaw>(contact));
  // Outside the declared range [0, max]: refused by the parameter file.
  EXPECT_ANY_THROW(
    read("subsection contact\n  set power law stiffness = -1\nend\n"));
}
