#ifndef coupling_materials_h
#define coupling_materials_h

#include <dem/material.h>
#include <fem/elastic_frame.h>

namespace coupling
{
  /// The FE continuum's material of a DEM material: E, ν and ρ (the
  /// platens and the membrane are made of materials of the parameter
  /// file's list, doc/design.md §2.7).
  fem::ElasticMaterial
  fe_material(const dem::Material &material);
} // namespace coupling

#endif
