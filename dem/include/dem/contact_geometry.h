#ifndef dem_contact_geometry_h
#define dem_contact_geometry_h

#include <dem/vec2.h>

#include <cmath>
#include <limits>

namespace dem
{
  /**
   * The one record every contact reduces to (doc/design.md §2.2), whatever the
   * shapes of the two bodies A and B.
   */
  struct ContactGeometry
  {
    /// Unit normal, pointing from body A towards body B.
    Vec2 normal;
    /// Overlap δ: positive in contact, negative for a gap.
    double overlap = -std::numeric_limits<double>::infinity();
    /// Contact point x_c: the midpoint of the two surface points.
    Vec2 point;
    /// Radius of curvature of A at the contact point (infinity: flat).
    double radius_a = std::numeric_limits<double>::infinity();
    /// Radius of curvature of B at the contact point (infinity: flat).
    double radius_b = std::numeric_limits<double>::infinity();
  };

  /**
   * Disk–disk contact: analytic (doc/design.md §2.2). The overlap is
   * r_a + r_b − |x_b − x_a|; coincident centres give the normal +x.
   */
  inline ContactGeometry
  disk_disk_contact(const Vec2  &center_a,
                    const double radius_a,
                    const Vec2  &center_b,
                    const double radius_b)
  {
    ContactGeometry g;
    const Vec2      d        = center_b - center_a;
    const double    distance = norm(d);
    g.normal   = distance > 0.0 ? (1.0 / distance) * d : Vec2{1, 0};
    g.overlap  = radius_a + radius_b - distance;
    g.point    = center_a + (radius_a - 0.5 * g.overlap) * g.normal;
    g.radius_a = radius_a;
    g.radius_b = radius_b;
    return g;
  }
} // namespace dem

#endif
