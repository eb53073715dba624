#include <coupling/frame_coupler.h>

#include "frame_coupler_impl.h"

#include <algorithm>
#include <stdexcept>

// Containment (doc/design.md §2.8): no grain crosses the FE surface.

namespace coupling
{
  bool
  point_in_polygon(const std::vector<dem::Vec2> &v, const dem::Vec2 p)
  {
    // Even–odd rule: count the edges a ray towards +x crosses.
    bool              inside = false;
    const std::size_t n      = v.size();
    for (std::size_t i = 0, j = n - 1; i < n; j = i++)
      if ((v[i].y > p.y) != (v[j].y > p.y))
        {
          const double x =
            v[j].x + (p.y - v[j].y) * (v[i].x - v[j].x) / (v[i].y - v[j].y);
          if (p.x < x)
            inside = !inside;
        }
    return inside;
  }



  std::vector<dem::Vec2>
  inner_boundary_polygon(const std::vector<dem::Wall> &walls,
                         const std::uint32_t           first_wall)
  {
    if (walls.size() < first_wall + 4)
      throw std::invalid_argument("coupling::inner_boundary_polygon: need "
                                  "four walls from first_wall on");
    const auto &bottom = walls[first_wall].points;
    const auto &top    = walls[first_wall + 1].points;
    const auto &left   = walls[first_wall + 2].points;
    const auto &right  = walls[first_wall + 3].points;
    // Counter-clockwise; the corners are shared by two faces: each face
    // contributes all its points but its last.
    std::vector<dem::Vec2> polygon;
    polygon.insert(polygon.end(), bottom.begin(), bottom.end() - 1);
    polygon.insert(polygon.end(), right.begin(), right.end() - 1);
    polygon.insert(polygon.end(), top.rbegin(), top.rend() - 1);
    polygon.insert(polygon.end(), left.rbegin(), left.rend() - 1);
    return polygon;
  }



  std::vector<std::uint32_t>
  particles_outside(const dem::System &system, const std::uint32_t first_wall)
  {
    const std::vector<dem::Vec2> polygon =
      inner_boundary_polygon(system.walls(), first_wall);
    const dem::ParticleStore  &s = system.particles();
    std::vector<std::uint32_t> outside;
    for (std::size_t i = 0; i < s.size(); ++i)
      if (!point_in_polygon(polygon, s.position(i)))
        outside.push_back(s.id[i]);
    std::sort(outside.begin(), outside.end());
    return outside;
  }


  bool
  FrameCoupler::is_inside(const dem::System &system,
                          const dem::Vec2    point) const
  {
    return point_in_polygon(inner_boundary_polygon(system.walls(),
                                                   impl->parameters.first_wall),
                            point);
  }



  std::vector<std::uint32_t>
  FrameCoupler::particles_outside(const dem::System &system) const
  {
    return coupling::particles_outside(system, impl->parameters.first_wall);
  }
} // namespace coupling
