#include <dem/contact_law.h>
#include <dem/laws/law_registry.h>

#include <cmath>
#include <stdexcept>
#include <type_traits>

namespace dem
{
  PairProperties
  make_pair_properties(const Material          &a,
                       const Material          &b,
                       const bool               b_is_rigid,
                       const ContactParameters &parameters)
  {
    PairProperties pair;
    const double   compliance_a = a.compliance();
    const double   compliance_b = b_is_rigid ? 0.0 : b.compliance();
    pair.effective_modulus      = 1.0 / (compliance_a + compliance_b);
    pair.weight_a               = compliance_a / (compliance_a + compliance_b);
    pair.weight_b               = compliance_b / (compliance_a + compliance_b);
    pair.b_is_rigid             = b_is_rigid;
    pair.damping_ratio =
      damping_ratio_from_restitution(std::sqrt(a.restitution * b.restitution));
    pair.friction              = std::sqrt(a.friction * b.friction);
    const double nu            = 0.5 * (a.poisson_ratio + b.poisson_ratio);
    pair.tangential_ratio      = parameters.tangential_stiffness_ratio > 0 ?
                                   parameters.tangential_stiffness_ratio :
                                   2.0 * (1.0 - nu) / (2.0 - nu);
    pair.sqrt_tangential_ratio = std::sqrt(pair.tangential_ratio);
    // The selected laws' constants from their own parameters.
    const auto prepare = [&](auto *law) {
      prepare_pair<std::remove_pointer_t<decltype(law)>>(parameters, pair);
    };
    if (!find_law(parameters.normal_law, NormalLaws{}, prepare) ||
        !find_law(parameters.damping_law, DampingLaws{}, prepare) ||
        !find_law(parameters.tangential_law, TangentialLaws{}, prepare))
      throw std::invalid_argument("contact laws " + parameters.normal_law +
                                  ", " + parameters.damping_law + ", " +
                                  parameters.tangential_law +
                                  ": one of them is unknown");
    return pair;
  }
} // namespace dem
