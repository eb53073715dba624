#ifndef dem_contact_law_h
#define dem_contact_law_h

#include <dem/material.h>
#include <dem/portable_math.h>

#include <cmath>
#include <string>
#include <type_traits>
#include <utility>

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
    /// k_n of the `linear` law in N/m per m of thickness.
    double linear_stiffness = 0;
    /// True if body b is a rigid boundary (infinite E).
    bool b_is_rigid = false;
  };

  /// The parameters of the contact model (subsection `contact`).
  struct ContactParameters
  {
    std::string normal_law     = "paper";
    std::string damping_law    = "restitution";
    std::string tangential_law = "linear_coulomb";
    /// k_n of the linear law; 0 means π E*/4 of the pair.
    double linear_normal_stiffness = 0;
    /// k_t/k_n; a value ≤ 0 means 2(1−ν)/(2−ν) with the pair's mean ν.
    double tangential_stiffness_ratio = 0;
  };

  namespace internal
  {
    template <typename Law, typename = void>
    struct DeclaresStiffnessSource : std::false_type
    {};

    template <typename Law>
    struct DeclaresStiffnessSource<
      Law,
      std::void_t<decltype(Law::stiffness_from_young_modulus(
        std::declval<const ContactParameters &>()))>> : std::true_type
    {};
  } // namespace internal

  /**
   * Whether the normal stiffness of a law comes from the materials' E, so
   * that the Rayleigh step of the grains bounds the time step beside the
   * spring limit (doc/design.md §2.5). A law whose stiffness is its own
   * (the linear law with `linear normal stiffness`) says so with a static
   * `bool stiffness_from_young_modulus(const ContactParameters &)`; a law
   * without that function takes its stiffness from E.
   */
  template <typename Law>
  bool
  stiffness_from_young_modulus(const ContactParameters &parameters)
  {
    if constexpr (internal::DeclaresStiffnessSource<Law>::value)
      return Law::stiffness_from_young_modulus(parameters);
    else
      return true;
  }

  /**
   * Mixes two materials into the properties of their contact. Restitution
   * and friction of unlike materials are mixed by the geometric mean.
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
