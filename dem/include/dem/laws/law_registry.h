#ifndef dem_laws_law_registry_h
#define dem_laws_law_registry_h

// The contact laws known by name (doc/design.md §2.3–2.4). A law is a struct in
// its own header with static functions (see README, "Extending"); adding one
// means including its header here and adding it to its list. The force loop
// is instantiated for every combination, so the laws inline into it.

#include <dem/laws/hertz_line_normal_law.h>
#include <dem/laws/linear_coulomb_tangential.h>
#include <dem/laws/linear_normal_law.h>
#include <dem/laws/paper_normal_law.h>
#include <dem/laws/restitution_damping.h>

#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace dem
{
  template <typename... Laws>
  struct LawList
  {};

  using NormalLaws =
    LawList<PaperNormalLaw, HertzLineNormalLaw, LinearNormalLaw>;
  using DampingLaws    = LawList<RestitutionDamping>;
  using TangentialLaws = LawList<LinearCoulombTangential>;

  /// The names of the laws of a list, in order.
  template <typename... Laws>
  std::vector<std::string>
  law_names(LawList<Laws...>)
  {
    return {Laws::name...};
  }

  /// Calls f with a null pointer of the law type whose name matches;
  /// returns whether one did.
  template <typename F, typename... Laws>
  inline bool
  find_law(const std::string &name, LawList<Laws...>, F &&f)
  {
    return (
      (name == Laws::name ? (f(static_cast<Laws *>(nullptr)), true) : false) ||
      ...);
  }

  /**
   * The damping coefficient C of the law that `contact.damping_law` names,
   * at tangent stiffness K and effective mass m* (doc/design.md §2.3): what
   * the pair loops use, for other users of a contact (the coupling's
   * contact springs).
   */
  inline double
  damping_coefficient(const ContactParameters &contact,
                      const double             stiffness,
                      const double             effective_mass,
                      const PairProperties    &pair)
  {
    double     coefficient = 0;
    const bool found =
      find_law(contact.damping_law, DampingLaws{}, [&](auto *law) {
        using Law   = std::remove_pointer_t<decltype(law)>;
        coefficient = Law::coefficient(stiffness, effective_mass, pair);
      });
    if (!found)
      throw std::invalid_argument("damping law = " + contact.damping_law +
                                  " is unknown");
    return coefficient;
  }
} // namespace dem

#endif
