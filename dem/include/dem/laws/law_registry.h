#ifndef dem_laws_law_registry_h
#define dem_laws_law_registry_h

// The contact laws known by name (doc/design.md §2.3–2.4). A law is a struct in
// its own header with static functions and, if it has any, its own parameters
// (see README, "Extending"); adding one means including its header here and
// adding it to its list. From these lists come the parameter file's entries
// and help text, the pair constants, the checks of every pair type and the
// shared law tests. The force loop is instantiated for every combination, so
// the laws inline into it.

#include <dem/laws/hertz_line_normal_law.h>
#include <dem/laws/linear_coulomb_tangential.h>
#include <dem/laws/linear_normal_law.h>
#include <dem/laws/paper_normal_law.h>
#include <dem/laws/restitution_damping.h>

#include <cstddef>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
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

  /// Calls f with a null pointer of every law type of a list, in order.
  template <typename F, typename... Laws>
  inline void
  for_each_law(LawList<Laws...>, F &&f)
  {
    (f(static_cast<Laws *>(nullptr)), ...);
  }

  /// "name = description; …" of every law of a list: the help text of the
  /// entry that selects one.
  template <typename... Laws>
  std::string
  law_help(LawList<Laws...> laws)
  {
    std::string help;
    for_each_law(laws, [&](auto *law) {
      using Law = std::remove_pointer_t<decltype(law)>;
      help += (help.empty() ? "" : "; ") + std::string(Law::name) + " = " +
              Law::description;
    });
    return help;
  }

  namespace internal
  {
    template <typename Law, typename = void>
    struct HasParameters : std::false_type
    {};
    template <typename Law>
    struct HasParameters<Law, std::void_t<decltype(Law::parameters)>>
      : std::true_type
    {};

    template <typename Law, typename = void>
    struct HasPreparePair : std::false_type
    {};
    template <typename Law>
    struct HasPreparePair<Law,
                          std::void_t<decltype(Law::prepare_pair(
                            std::declval<const LawValues &>(),
                            std::declval<PairProperties &>()))>>
      : std::true_type
    {};

    template <typename Law, typename = void>
    struct DeclaresStiffnessSource : std::false_type
    {};
    template <typename Law>
    struct DeclaresStiffnessSource<
      Law,
      std::void_t<decltype(Law::stiffness_from_young_modulus(
        std::declval<const LawValues &>()))>> : std::true_type
    {};
  } // namespace internal

  /// The parameters a law declares (none if it has no `parameters`).
  template <typename Law>
  std::vector<LawParameter>
  law_parameters()
  {
    if constexpr (internal::HasParameters<Law>::value)
      {
        static_assert(std::size(Law::parameters) <= LawValues().size(),
                      "a law has at most 4 parameters");
        return {std::begin(Law::parameters), std::end(Law::parameters)};
      }
    else
      return {};
  }

  /// The values of a law's parameters from @p contact (their defaults
  /// where not set), in the order the law declares them.
  template <typename Law>
  LawValues
  law_values(const ContactParameters &contact)
  {
    LawValues                       values{};
    const std::vector<LawParameter> declared = law_parameters<Law>();
    for (std::size_t k = 0; k < declared.size(); ++k)
      {
        const auto set = contact.law_parameters.find(declared[k].name);
        values[k]      = set == contact.law_parameters.end() ?
                           declared[k].default_value :
                           set->second;
      }
    return values;
  }

  /// Adds a law's constants to a pair (its `prepare_pair`, if it has one).
  template <typename Law>
  void
  prepare_pair(const ContactParameters &contact, PairProperties &pair)
  {
    if constexpr (internal::HasPreparePair<Law>::value)
      Law::prepare_pair(law_values<Law>(contact), pair);
  }

  /**
   * Whether the normal stiffness of a law comes from the materials' E, so
   * that the Rayleigh step of the grains bounds the time step beside the
   * spring limit (doc/design.md §2.5). A law whose stiffness is its own
   * (the linear law with `linear normal stiffness`) says so with a static
   * `bool stiffness_from_young_modulus(const LawValues &)`; a law without
   * that function takes its stiffness from E.
   */
  template <typename Law>
  bool
  stiffness_from_young_modulus(const ContactParameters &contact)
  {
    if constexpr (internal::DeclaresStiffnessSource<Law>::value)
      return Law::stiffness_from_young_modulus(law_values<Law>(contact));
    else
      return true;
  }

  /// The parameters of every registered law, with the kind ("normal",
  /// "damping", "tangential") and name of the law that declares each.
  struct RegisteredLawParameter
  {
    LawParameter parameter;
    std::string  kind;
    std::string  law;
  };

  /// The parameters of the laws of a list, all of the kind @p kind.
  template <typename... Laws>
  std::vector<RegisteredLawParameter>
  law_parameter_list(LawList<Laws...> laws, const std::string &kind)
  {
    std::vector<RegisteredLawParameter> list;
    for_each_law(laws, [&](auto *law) {
      using Law = std::remove_pointer_t<decltype(law)>;
      for (const LawParameter &p : law_parameters<Law>())
        list.push_back({p, kind, Law::name});
    });
    return list;
  }

  /// The parameters of every registered law: the entries of subsection
  /// `contact` beyond the choice of laws.
  inline std::vector<RegisteredLawParameter>
  registered_law_parameters()
  {
    std::vector<RegisteredLawParameter> all =
      law_parameter_list(NormalLaws{}, "normal");
    for (auto &&more : {law_parameter_list(DampingLaws{}, "damping"),
                        law_parameter_list(TangentialLaws{}, "tangential")})
      all.insert(all.end(), more.begin(), more.end());
    return all;
  }

  /**
   * Why normal law Law cannot describe a pair that a system meets
   * (doc/design.md §2.3): its check_pair of every pair of two particle
   * materials (b curved) and of every particle material with every wall
   * (b flat). @p particle_pairs is the n × n table of the materials,
   * @p used marks the particles' materials, @p wall_pairs the n × n_walls
   * table. Empty if the law describes them all.
   */
  template <typename Law>
  std::string
  pair_problem(const std::vector<PairProperties> &particle_pairs,
               const std::vector<bool>           &used,
               const std::vector<PairProperties> &wall_pairs,
               const std::size_t                  n_walls)
  {
    const std::size_t n = used.size();
    for (std::size_t a = 0; a < n; ++a)
      {
        if (!used[a])
          continue;
        for (std::size_t b = a; b < n; ++b)
          if (used[b])
            if (const char *problem =
                  Law::check_pair(particle_pairs[a * n + b], false))
              return "materials " + std::to_string(a) + " and " +
                     std::to_string(b) + ": " + problem;
        for (std::size_t w = 0; w < n_walls; ++w)
          if (const char *problem =
                Law::check_pair(wall_pairs[a * n_walls + w], true))
            return "wall " + std::to_string(w) + " and material " +
                   std::to_string(a) + ": " + problem;
      }
    return {};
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
