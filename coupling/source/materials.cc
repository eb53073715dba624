#include <coupling/materials.h>

namespace coupling
{
  fem::ElasticMaterial
  fe_material(const dem::Material &material)
  {
    fem::ElasticMaterial e;
    e.young_modulus = material.young_modulus;
    e.poisson_ratio = material.poisson_ratio;
    e.density       = material.density;
    return e;
  }
} // namespace coupling
