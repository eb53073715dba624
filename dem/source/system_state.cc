// The System's state and sums over it: the saved state for checkpoints
// (save_state, restore_state), the energies with the contacts' elastic
// energy (doc/design.md §2.3–2.4) and the Love–Weber stress sum.
#include <dem/exceptions.h>
#include <dem/system.h>

#include "system_internals.h"

#include <algorithm>
#include <type_traits>

namespace dem
{
  using namespace system_internals;

  Energies
  System::energies() const
  {
    Energies e;
    for (std::size_t i = 0; i < store.size(); ++i)
      {
        e.translational +=
          0.5 * store.mass[i] *
          (store.vx[i] * store.vx[i] + store.vy[i] * store.vy[i]);
        e.rotational +=
          0.5 * store.inertia[i] * store.omega[i] * store.omega[i];
        e.potential -= store.mass[i] * (params.gravity.x * store.x[i] +
                                        params.gravity.y * store.y[i]);
      }
    e.elastic = (this->*energy_function)();
    return e;
  }


  template <typename Normal, typename Damping, typename Tangential>
  double
  System::elastic_energy() const
  {
    double energy = 0;
    for (std::size_t p = 0; p < pair_i.size(); ++p)
      if (pair_touching[p])
        {
          ContactGeometry g;
          if (!pair_geometry(p, g))
            continue;
          const PairProperties &pp = pair_properties(pair_i[p], pair_j[p]);
          energy +=
            Normal::elastic_energy(g.overlap, g.radius_a, g.radius_b, pp) +
            Tangential::elastic_energy(
              pair_displacement[p],
              Normal::evaluate(g.overlap, g.radius_a, g.radius_b, pp).stiffness,
              pp);
        }
    for (std::size_t c = 0; c < wall_pair_particle.size(); ++c)
      if (wall_pair_touching[c])
        {
          ContactGeometry   g;
          double            t, share;
          const std::size_t i = wall_pair_particle[c];
          if (!wall_geometry(c, g, t, share))
            continue;
          const PairProperties &pp = wall_properties(i, wall_pair_wall[c]);
          energy +=
            share *
            (Normal::elastic_energy(g.overlap, g.radius_a, g.radius_b, pp) +
             Tangential::elastic_energy(
               wall_pair_displacement[c],
               Normal::evaluate(g.overlap, g.radius_a, g.radius_b, pp)
                 .stiffness,
               pp));
        }
    return energy;
  }


  System::EnergyFunction
  System::energy_function_of(const ContactParameters &contact)
  {
    EnergyFunction result = nullptr;
    bind_laws(contact,
              [&result](auto *normal, auto *damping, auto *tangential) {
                using N = std::remove_pointer_t<decltype(normal)>;
                using D = std::remove_pointer_t<decltype(damping)>;
                using T = std::remove_pointer_t<decltype(tangential)>;
                result  = &System::elastic_energy<N, D, T>;
              });
    return result;
  }


  std::array<double, 4>
  System::contact_stress_sum() const
  {
    // Love–Weber, compression positive: Σ f_on_b ⊗ (x_b − x_a) over pairs,
    // Σ f_on_particle ⊗ (x_particle − x_c) over wall contacts.
    std::array<double, 4> sum{0, 0, 0, 0};
    for (std::size_t p = 0; p < pair_i.size(); ++p)
      if (pair_touching[p])
        {
          const double lx = store.x[pair_j[p]] - store.x[pair_i[p]];
          const double ly = store.y[pair_j[p]] - store.y[pair_i[p]];
          sum[0] += pair_fx[p] * lx;
          sum[1] += pair_fx[p] * ly;
          sum[2] += pair_fy[p] * lx;
          sum[3] += pair_fy[p] * ly;
        }
    for (std::size_t c = 0; c < wall_pair_particle.size(); ++c)
      if (wall_pair_touching[c])
        {
          const double lx = store.x[wall_pair_particle[c]] - wall_pair_px[c];
          const double ly = store.y[wall_pair_particle[c]] - wall_pair_py[c];
          sum[0] += wall_pair_fx[c] * lx;
          sum[1] += wall_pair_fx[c] * ly;
          sum[2] += wall_pair_fy[c] * lx;
          sum[3] += wall_pair_fy[c] * ly;
        }
    return sum;
  }


  SystemState
  System::save_state() const
  {
    SystemState state;
    state.particles = store;
    for (const Wall &wall : wall_list)
      {
        state.wall_points.push_back(wall.points);
        state.wall_velocities.push_back(wall.velocities);
        state.wall_forces.push_back(wall.force);
        state.wall_segment_forces.push_back(wall.segment_forces);
        state.wall_contact_stiffness.push_back(wall.contact_stiffness);
        state.wall_n_contacts.push_back(wall.n_contacts);
        state.wall_contacts.push_back(wall.contacts);
      }
    state.wall_reference_points  = wall_reference_points;
    state.step_count             = step_count_;
    state.start_time             = start_time;
    state.n_rebuilds             = n_rebuilds_;
    state.reference_x            = reference_x;
    state.reference_y            = reference_y;
    state.pair_i                 = pair_i;
    state.pair_j                 = pair_j;
    state.pair_displacement      = pair_displacement;
    state.pair_normal            = pair_normal;
    state.pair_touching          = pair_touching;
    state.wall_pair_particle     = wall_pair_particle;
    state.wall_pair_wall         = wall_pair_wall;
    state.wall_pair_segment      = wall_pair_segment;
    state.wall_pair_displacement = wall_pair_displacement;
    state.wall_pair_normal       = wall_pair_normal;
    state.wall_pair_touching     = wall_pair_touching;
    return state;
  }


  void
  System::restore_state(const SystemState &state)
  {
    if (state.particles.size() != store.size() ||
        state.wall_points.size() != wall_list.size())
      throw Error("the saved state does not match this scene (particle or "
                  "wall count differs)");
    store = state.particles;
    for (std::size_t w = 0; w < wall_list.size(); ++w)
      {
        Wall &wall      = wall_list[w];
        wall.points     = state.wall_points[w];
        wall.velocities = state.wall_velocities[w];
        if (w < state.wall_forces.size())
          {
            wall.force             = state.wall_forces[w];
            wall.segment_forces    = state.wall_segment_forces[w];
            wall.contact_stiffness = state.wall_contact_stiffness[w];
            wall.n_contacts        = state.wall_n_contacts[w];
            wall.contacts          = state.wall_contacts[w];
          }
      }
    wall_reference_points     = state.wall_reference_points;
    step_count_               = state.step_count;
    start_time                = state.start_time;
    n_rebuilds_               = state.n_rebuilds;
    reference_x               = state.reference_x;
    reference_y               = state.reference_y;
    pair_i                    = state.pair_i;
    pair_j                    = state.pair_j;
    pair_displacement         = state.pair_displacement;
    pair_normal               = state.pair_normal;
    pair_touching             = state.pair_touching;
    wall_pair_particle        = state.wall_pair_particle;
    wall_pair_wall            = state.wall_pair_wall;
    wall_pair_segment         = state.wall_pair_segment;
    wall_pair_displacement    = state.wall_pair_displacement;
    wall_pair_normal          = state.wall_pair_normal;
    wall_pair_touching        = state.wall_pair_touching;
    const std::size_t n_pairs = pair_i.size();
    pair_fx.assign(n_pairs, 0.0);
    pair_fy.assign(n_pairs, 0.0);
    pair_torque_j.assign(n_pairs, 0.0);
    pair_point.assign(n_pairs, Vec2{});
    const std::size_t n_wall_pairs = wall_pair_particle.size();
    wall_pair_fx.assign(n_wall_pairs, 0.0);
    wall_pair_fy.assign(n_wall_pairs, 0.0);
    wall_pair_px.assign(n_wall_pairs, 0.0);
    wall_pair_py.assign(n_wall_pairs, 0.0);
    wall_pair_t.assign(n_wall_pairs, 0.0);
    wall_pair_stiffness.assign(n_wall_pairs, 0.0);
    wall_pair_contact_normal.assign(n_wall_pairs, Vec2{});
    build_pair_index();
    max_displacement_sq = 0;
    for (std::size_t i = 0; i < store.size(); ++i)
      max_displacement_sq =
        std::max(max_displacement_sq,
                 (store.x[i] - reference_x[i]) * (store.x[i] - reference_x[i]) +
                   (store.y[i] - reference_y[i]) *
                     (store.y[i] - reference_y[i]));
  }
} // namespace dem
