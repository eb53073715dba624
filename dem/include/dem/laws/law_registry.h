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

#include <string>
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
} // namespace dem

#endif
