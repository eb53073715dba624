#include <dem/contact_law.h>

#include <cmath>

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
    pair.linear_stiffness      = parameters.linear_normal_stiffness > 0 ?
                                   parameters.linear_normal_stiffness :
                                   0.25 * M_PI * pair.effective_modulus;
    return pair;
  }
} // namespace dem
