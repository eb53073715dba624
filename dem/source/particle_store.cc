#include <dem/particle_store.h>
#include <dem/portable_math.h>

#include <cmath>

namespace dem
{
  void
  ParticleStore::push_common(const Vec2          position,
                             const Vec2          velocity,
                             const double        orientation,
                             const double        angular_velocity,
                             const double        m,
                             const double        moment_of_inertia,
                             const std::uint32_t material_id)
  {
    id.push_back(static_cast<std::uint32_t>(x.size()));
    x.push_back(position.x);
    y.push_back(position.y);
    theta.push_back(orientation);
    axis_x.push_back(portable::cos(orientation));
    axis_y.push_back(portable::sin(orientation));
    vx.push_back(velocity.x);
    vy.push_back(velocity.y);
    omega.push_back(angular_velocity);
    fx.push_back(0.0);
    fy.push_back(0.0);
    torque.push_back(0.0);
    mass.push_back(m);
    inv_mass.push_back(1.0 / m);
    inertia.push_back(moment_of_inertia);
    inv_inertia.push_back(1.0 / moment_of_inertia);
    material.push_back(material_id);
  }

  std::size_t
  ParticleStore::add_disk(const Vec2          position,
                          const double        r,
                          const double        density,
                          const std::uint32_t material_id,
                          const Vec2          velocity,
                          const double        angular_velocity,
                          const double        orientation)
  {
    // §2.1: m = ρ π r², I = m r²/2 per unit thickness.
    const double m = density * M_PI * r * r;
    push_common(position,
                velocity,
                orientation,
                angular_velocity,
                m,
                0.5 * m * r * r,
                material_id);
    radius.push_back(r);
    semi_major.push_back(r);
    semi_minor.push_back(r);
    shape.push_back(Shape::disk);
    return x.size() - 1;
  }

  std::size_t
  ParticleStore::add_ellipse(const Vec2          position,
                             const double        a,
                             const double        b,
                             const double        orientation,
                             const double        density,
                             const std::uint32_t material_id,
                             const Vec2          velocity,
                             const double        angular_velocity)
  {
    // §2.1: m = ρ π a b, I = m (a² + b²)/4 per unit thickness.
    const double m = density * M_PI * a * b;
    push_common(position,
                velocity,
                orientation,
                angular_velocity,
                m,
                0.25 * m * (a * a + b * b),
                material_id);
    radius.push_back(a);
    semi_major.push_back(a);
    semi_minor.push_back(b);
    shape.push_back(Shape::ellipse);
    return x.size() - 1;
  }

  namespace
  {
    template <typename T>
    void
    permute_array(std::vector<T>                   &values,
                  const std::vector<std::uint32_t> &new_to_old,
                  std::vector<T>                   &scratch)
    {
      scratch.resize(values.size());
      for (std::size_t k = 0; k < new_to_old.size(); ++k)
        scratch[k] = values[new_to_old[k]];
      values.swap(scratch);
    }
  } // namespace

  void
  ParticleStore::permute(const std::vector<std::uint32_t> &new_to_old)
  {
    std::vector<double> scratch;
    for (std::vector<double> *array : {&x,
                                       &y,
                                       &theta,
                                       &vx,
                                       &vy,
                                       &omega,
                                       &fx,
                                       &fy,
                                       &torque,
                                       &mass,
                                       &inv_mass,
                                       &inertia,
                                       &inv_inertia,
                                       &radius,
                                       &semi_major,
                                       &semi_minor,
                                       &axis_x,
                                       &axis_y})
      permute_array(*array, new_to_old, scratch);
    std::vector<Shape> shape_scratch;
    permute_array(shape, new_to_old, shape_scratch);
    std::vector<std::uint32_t> index_scratch;
    permute_array(material, new_to_old, index_scratch);
    permute_array(id, new_to_old, index_scratch);
  }

  std::vector<std::uint32_t>
  ParticleStore::index_by_id() const
  {
    std::vector<std::uint32_t> index(size());
    for (std::size_t k = 0; k < size(); ++k)
      index[id[k]] = static_cast<std::uint32_t>(k);
    return index;
  }

  bool
  ParticleStore::has_ellipses() const
  {
    for (std::size_t k = 0; k < size(); ++k)
      if (shape[k] == Shape::ellipse && semi_major[k] > semi_minor[k])
        return true;
    return false;
  }
} // namespace dem
