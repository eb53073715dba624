#ifndef dem_contact_law_h
#define dem_contact_law_h

#include <dem/material.h>
#include <dem/portable_math.h>

#include <array>
#include <cmath>
#include <map>
#include <string>

namespace dem
{
  /**
   * Everything a contact law needs to know about the two materials of a
   * contact, computed once per pair of materials (doc/design.md §2.3–2.4).
   * Body a is always a particle; body b is a particle or a boundary.
   */
  struct PairProperties
  {
    /// E*: 1/E* = (1−ν_a²)/E_a + (1−ν_b²)/E_b (a rigid b adds nothing).
    double effective_modulus = 0;
    /// Compliance weights w = k/(k_a + k_b), k = (1−ν²)/E (hertz_line R_g).
    double weight_a = 0.5;
    double weight_b = 0.5;
    /// ζ = −ln e / sqrt(π² + ln² e) from the pair restitution e.
    double damping_ratio = 0;
    /// Coulomb friction coefficient μ of the pair.
    double friction = 0;
    /// k_t / k_n, and its square root (the dashpot ratio η_t / C_N).
    double tangential_ratio      = 1;
    double sqrt_tangential_ratio = 1;
    /// True if body b is a rigid boundary (infinite E).
    bool b_is_rigid = false;
    /// Constants of the selected normal, damping and tangential laws for
    /// this pair, which each law computes from its own parameters in its
    /// `prepare_pair` (the `linear` law's k_n; README, "Extending").
    std::array<double, 4> normal_constants{};
    std::array<double, 4> damping_constants{};
    std::array<double, 4> tangential_constants{};
  };

  /**
   * A parameter that a contact law declares next to its formula: an entry
   * of subsection `contact` (README, "Extending"). The registry declares it
   * in the parameter file with the range [min_value, max_value] and hands
   * its value to the law.
   */
  struct LawParameter
  {
    /// The entry's name in the parameter file, e.g. "linear normal
    /// stiffness"; unique over all registered laws.
    const char *name;
    double      default_value;
    double      min_value;
    double      max_value;
    /// A value away from the default that changes the law's force, for the
    /// shared law tests.
    double example_value;
    /// The entry's help text, with the unit.
    const char *documentation;
  };

  /// The values of a law's parameters, in the order the law declares them.
  using LawValues = std::array<double, 4>;

  /// The parameters of the contact model (subsection `contact`).
  struct ContactParameters
  {
    std::string normal_law     = "paper";
    std::string damping_law    = "restitution";
    std::string tangential_law = "linear_coulomb";
    /// k_t/k_n; a value ≤ 0 means 2(1−ν)/(2−ν) with the pair's mean ν.
    double tangential_stiffness_ratio = 0;
    /// The values of the laws' own parameters (LawParameter) by entry
    /// name; a parameter not set here takes its default.
    std::map<std::string, double> law_parameters;
  };

  /**
   * Mixes two materials into the properties of their contact. Restitution
   * and friction of unlike materials are mixed by the geometric mean. The
   * laws that @p parameters select then add their constants (their
   * `prepare_pair`); an unknown law name throws std::invalid_argument.
   */
  PairProperties
  make_pair_properties(const Material          &a,
                       const Material          &b,
                       bool                     b_is_rigid,
                       const ContactParameters &parameters);

  /// ζ = −ln e / sqrt(π² + ln² e) (doc/design.md §2.3).
  inline double
  damping_ratio_from_restitution(const double restitution)
  {
    const double log_e = portable::log(restitution);
    return -log_e / std::sqrt(M_PI * M_PI + log_e * log_e);
  }

  /// Normal elastic force F_K and tangent stiffness K = dF_K/dδ.
  struct NormalResponse
  {
    double force     = 0;
    double stiffness = 0;
  };

  /**
   * ∫₀^δ F_K dδ' of a normal law by 8-point Gauss–Legendre quadrature, for
   * laws without a closed-form elastic energy (F_K is smooth on [0, δ]).
   */
  template <typename NormalLaw>
  double
  integrate_normal_force(const double          overlap,
                         const double          radius_a,
                         const double          radius_b,
                         const PairProperties &pair)
  {
    static constexpr double nodes[4]   = {0.1834346424956498,
                                          0.5255324099163290,
                                          0.7966664774136267,
                                          0.9602898564975363};
    static constexpr double weights[4] = {0.3626837833783620,
                                          0.3137066458778873,
                                          0.2223810344533745,
                                          0.1012285362903763};
    const double            half       = 0.5 * overlap;
    double                  sum        = 0;
    for (int k = 0; k < 4; ++k)
      for (const double sign : {-1.0, 1.0})
        sum += weights[k] * NormalLaw::evaluate(half * (1.0 + sign * nodes[k]),
                                                radius_a,
                                                radius_b,
                                                pair)
                              .force;
    return half * sum;
  }
} // namespace dem

#endif
