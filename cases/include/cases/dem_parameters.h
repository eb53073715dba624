#ifndef cases_dem_parameters_h
#define cases_dem_parameters_h

#include <dem/laws/law_registry.h>
#include <dem/material.h>
#include <dem/system.h>
#include <dem/wall.h>

#include <string>
#include <vector>

namespace dealii
{
  class ParameterHandler;
}

namespace cases
{
  // The .prm subsections shared by every command that runs the DEM
  // (deal.II ParameterHandler, one declare/parse pair per subsection as in
  // step-44). The parsed values are plain dem:: structs: the DEM itself
  // never sees deal.II.

  /// `subsection contact`: the normal, damping and tangential laws.
  void
  declare_contact_parameters(dealii::ParameterHandler &prm);
  dem::ContactParameters
  parse_contact_parameters(dealii::ParameterHandler &prm);

  /// The entries of the laws' own parameters (LawParameter: name, default,
  /// range, help) in the current subsection; declare_contact_parameters
  /// declares those of every registered law.
  void
  declare_law_parameters(
    dealii::ParameterHandler                       &prm,
    const std::vector<dem::RegisteredLawParameter> &parameters);
  /// Their values into `contact.law_parameters`.
  void
  parse_law_parameters(
    dealii::ParameterHandler                       &prm,
    const std::vector<dem::RegisteredLawParameter> &parameters,
    dem::ContactParameters                         &contact);

  /// `subsection material <k>` for k = 0 … n−1.
  void
  declare_material_parameters(dealii::ParameterHandler &prm,
                              unsigned int              n,
                              const dem::Material      &defaults = {});

  /// `subsection material <k>` for one k, with the given defaults;
  /// `young_modulus_note` is appended to the documentation of its E (why
  /// the default is what it is).
  void
  declare_material(dealii::ParameterHandler &prm,
                   unsigned int              k,
                   const dem::Material      &defaults,
                   const std::string        &young_modulus_note = "");
  std::vector<dem::Material>
  parse_material_parameters(dealii::ParameterHandler &prm, unsigned int n);

  /// `subsection wall <k>` for k = 0 … n−1: polylines.
  void
  declare_wall_parameters(dealii::ParameterHandler &prm, unsigned int n);
  std::vector<dem::Wall>
  parse_wall_parameters(dealii::ParameterHandler &prm,
                        unsigned int              n,
                        unsigned int              n_materials);

  /// `subsection numerics`: neighbour list, stability guard.
  void
  declare_numerics_parameters(dealii::ParameterHandler &prm);
  /// Fills the numerics fields of `system`.
  void
  parse_numerics_parameters(dealii::ParameterHandler &prm,
                            dem::SystemParameters    &system);
} // namespace cases

#endif
