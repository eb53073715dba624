#include <dem/exceptions.h>
#include <dem/material.h>

#include <cmath>
#include <sstream>

namespace dem
{
  namespace
  {
    void
    require(const bool ok, const std::string &where, const std::string &what)
    {
      if (!ok)
        throw Error(where + ": " + what);
    }
  } // namespace

  void
  validate(const Material &m, const std::string &where)
  {
    auto value = [](const double v) {
      std::ostringstream s;
      s << v;
      return s.str();
    };
    require(std::isfinite(m.density) && m.density > 0,
            where,
            "density = " + value(m.density) + " must be > 0 (kg/m^3)");
    require(std::isfinite(m.young_modulus) && m.young_modulus > 0,
            where,
            "young modulus = " + value(m.young_modulus) + " must be > 0 (Pa)");
    require(std::isfinite(m.poisson_ratio) && m.poisson_ratio > -1 &&
              m.poisson_ratio < 0.5,
            where,
            "poisson ratio = " + value(m.poisson_ratio) +
              " must lie in (-1, 0.5)");
    require(std::isfinite(m.friction) && m.friction >= 0,
            where,
            "friction = " + value(m.friction) + " must be >= 0");
    require(std::isfinite(m.restitution) && m.restitution > 0 &&
              m.restitution <= 1,
            where,
            "restitution = " + value(m.restitution) + " must lie in (0, 1]");
  }
} // namespace dem
