#ifndef dem_particle_store_h
#define dem_particle_store_h

#include <dem/vec2.h>

#include <cstdint>
#include <vector>

namespace dem
{
  /// The shape of a particle; the contact pipeline branches on it.
  enum class Shape : std::uint8_t
  {
    disk    = 0,
    ellipse = 1
  };

  /**
   * All particles in struct-of-arrays layout (doc/design.md §3): one array per
   * quantity, indexed by the particle's current position in the store. The
   * order changes when the store is sorted spatially; `id` is the persistent
   * identity a particle keeps for its whole life (input order).
   *
   * Per unit thickness (doc/design.md §2): mass m = ρ·area in kg/m, moment of
   * inertia in kg·m (disk m r²/2, ellipse m (a²+b²)/4).
   */
  class ParticleStore
  {
  public:
    std::vector<double> x, y, theta;
    std::vector<double> vx, vy, omega;
    /// Sum of the contact forces and torques (gravity is not included).
    std::vector<double> fx, fy, torque;
    std::vector<double> mass, inv_mass, inertia, inv_inertia;
    /// Bounding radius: r for a disk, the semi-major axis a for an ellipse.
    std::vector<double> radius;
    /// Semi-axes a ≥ b; a disk has a = b = r.
    std::vector<double> semi_major, semi_minor;
    /// Unit vector of the major axis, (cos θ, sin θ): kept up to date for
    /// ellipses only (the contact loop never recomputes it).
    std::vector<double>        axis_x, axis_y;
    std::vector<Shape>         shape;
    std::vector<std::uint32_t> material;
    std::vector<std::uint32_t> id;

    std::size_t
    size() const
    {
      return x.size();
    }

    /// Adds a disk of radius r with the given density; returns its index.
    std::size_t
    add_disk(Vec2          position,
             double        radius,
             double        density,
             std::uint32_t material,
             Vec2          velocity         = {},
             double        angular_velocity = 0.0,
             double        orientation      = 0.0);

    /// Adds an ellipse with semi-axes a ≥ b > 0 at orientation θ (angle of
    /// the major axis from x); returns its index.
    std::size_t
    add_ellipse(Vec2          position,
                double        semi_major,
                double        semi_minor,
                double        orientation,
                double        density,
                std::uint32_t material,
                Vec2          velocity         = {},
                double        angular_velocity = 0.0);

    /// Reorders every array: new index k holds the particle that was at
    /// old index new_to_old[k].
    void
    permute(const std::vector<std::uint32_t> &new_to_old);

    /// Index of every particle by id: result[id] = current index.
    std::vector<std::uint32_t>
    index_by_id() const;

    Vec2
    position(const std::size_t i) const
    {
      return {x[i], y[i]};
    }

    Vec2
    velocity(const std::size_t i) const
    {
      return {vx[i], vy[i]};
    }

    bool
    is_disk(const std::size_t i) const
    {
      return shape[i] == Shape::disk;
    }

    /// True if any particle is an ellipse (with a > b).
    bool
    has_ellipses() const;

  private:
    void
    push_common(Vec2          position,
                Vec2          velocity,
                double        orientation,
                double        angular_velocity,
                double        mass,
                double        inertia,
                std::uint32_t material);
  };
} // namespace dem

#endif
