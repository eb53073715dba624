#include <dem/wall.h>

namespace dem
{
  Wall
  make_straight_wall(const std::string  &name,
                     const Vec2          p0,
                     const Vec2          p1,
                     const std::uint32_t material,
                     const bool          tangential,
                     const Vec2          velocity)
  {
    Wall wall;
    wall.name       = name;
    wall.points     = {p0, p1};
    wall.velocities = {velocity, velocity};
    wall.material   = material;
    wall.tangential = tangential;
    return wall;
  }
} // namespace dem
