#ifndef dem_wall_h
#define dem_wall_h

#include <dem/vec2.h>

#include <cstdint>
#include <string>
#include <vector>

namespace dem
{
  /// One grain–wall contact, as the coupling needs it (doc/design.md §2.8).
  struct WallContact
  {
    /// Segment k of the polyline, from point k to point k+1.
    std::uint32_t segment = 0;
    /// Local coordinate of the contact point along the segment, in [0, 1].
    double t = 0;
    /// Contact point.
    Vec2 point;
    /// Force the grain exerts on the wall.
    Vec2 force;
    /// Persistent id of the grain.
    std::uint32_t particle_id = 0;
    /// The contact's normal stiffness (times its share where two segments
    /// share it at a vertex, doc/design.md §2.2) and its unit normal, from
    /// the grain into the wall (a vertex contact's is not the segment's).
    double stiffness = 0;
    Vec2   normal;
  };

  /**
   * A boundary seen by the DEM (doc/design.md §2.7): a polyline of straight
   * segments with a position and a velocity per vertex. Rigid walls move all
   * vertices with one velocity; the FE frame sets every vertex itself. Each
   * step the DEM moves the vertices by velocity × Δt.
   */
  struct Wall
  {
    std::string       name;
    std::vector<Vec2> points;
    std::vector<Vec2> velocities;
    /// Index into the material table.
    std::uint32_t material = 0;
    /// Tangential (friction) force on this wall's contacts.
    bool tangential = true;
    /// Infinitely stiff (its E and ν drop out of E*).
    bool rigid = true;
    /// The last point joins the first.
    bool closed = false;
    /// Keep every contact in `contacts` after each force evaluation.
    bool record_contacts = false;

    /// Total force the grains exert on the wall (last force evaluation).
    Vec2 force;
    /// Force on each segment.
    std::vector<Vec2> segment_forces;
    /// Sum of the normal contact stiffnesses on the wall (servo gain K_c).
    double contact_stiffness = 0;
    /// Number of grains touching the wall.
    std::uint32_t n_contacts = 0;
    /// Contacts of the last force evaluation, if record_contacts.
    std::vector<WallContact> contacts;

    std::size_t
    n_segments() const
    {
      return points.size() < 2 ? 0 : closed ? points.size() : points.size() - 1;
    }

    /// End points of segment k.
    Vec2
    segment_start(const std::size_t k) const
    {
      return points[k];
    }

    Vec2
    segment_end(const std::size_t k) const
    {
      return points[(k + 1) % points.size()];
    }

    bool
    has_previous(const std::size_t k) const
    {
      return closed || k > 0;
    }

    bool
    has_next(const std::size_t k) const
    {
      return closed || k + 1 < n_segments();
    }

    /// Sets one velocity for every vertex.
    void
    set_velocity(const Vec2 v)
    {
      velocities.assign(points.size(), v);
    }

    /// Moves every vertex by d.
    void
    translate(const Vec2 d)
    {
      for (Vec2 &p : points)
        p += d;
    }
  };

  /// A straight wall from p0 to p1 with the given velocity.
  Wall
  make_straight_wall(const std::string &name,
                     Vec2               p0,
                     Vec2               p1,
                     std::uint32_t      material,
                     bool               tangential,
                     Vec2               velocity = {});
} // namespace dem

#endif
