// The System: construction and validation, the choice of the contact laws,
// the time-step limits, the velocity-Verlet step and the diagnostics
// (doc/design.md §2.5). The neighbour list is in neighbor_list.cc, the
// particle-pair forces in pair_forces.cc, the particle–wall contacts in
// wall_contacts.cc, the energies, stress sums and saved state in
// system_state.cc.
#include <dem/exceptions.h>
#include <dem/portable_math.h>
#include <dem/system.h>
#include <dem/time_step.h>

#include "system_internals.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <type_traits>

namespace dem
{
  using namespace system_internals;

  namespace
  {
    /// Coordinates and sizes beyond this (m) are input errors: the cell grid
    /// and the arithmetic of contacts need a sane range.
    constexpr double        max_coordinate = 1e9;
    constexpr std::uint32_t max_particles  = 0x80000000u;

    std::string
    to_string(const double value)
    {
      std::ostringstream s;
      s.precision(6);
      s << value;
      return s.str();
    }

    /// "safety f x min(Rayleigh .. s, spring limit .. s), the .. limit
    /// binding", or the spring limit alone when the Rayleigh step does not
    /// apply.
    std::string
    describe_limits(const TimeStepLimits &limits)
    {
      if (!limits.rayleigh_applies)
        return "safety " + to_string(limits.safety) + " x spring limit " +
               to_string(limits.spring) +
               " s (no Rayleigh step: the normal law's stiffness does not "
               "come from E)";
      return "safety " + to_string(limits.safety) + " x min(Rayleigh " +
             to_string(limits.rayleigh) + " s, spring limit " +
             to_string(limits.spring) + " s), the " + limits.binding() +
             " limit binding";
    }

    std::string
    join(const std::vector<std::string> &names)
    {
      std::string result;
      for (const std::string &name : names)
        result += (result.empty() ? "" : " | ") + name;
      return result;
    }
  } // namespace


  System::System(ParticleStore           particles,
                 std::vector<Material>   materials,
                 std::vector<Wall>       walls,
                 const SystemParameters &parameters)
    : store(std::move(particles))
    , material_list(std::move(materials))
    , wall_list(std::move(walls))
    , params(parameters)
  {
    if (material_list.empty())
      throw Error("no material is defined");
    for (std::size_t m = 0; m < material_list.size(); ++m)
      validate(material_list[m], "material " + std::to_string(m));
    if (store.size() == 0)
      throw Error("the scene has no particles");
    if (store.size() >= max_particles)
      throw Error("too many particles (at most 2^31 - 1)");

    smallest_radius = infinity;
    for (std::size_t i = 0; i < store.size(); ++i)
      {
        const std::string where = "particle " + std::to_string(store.id[i]);
        if (store.material[i] >= material_list.size())
          throw Error(where + ": material " +
                      std::to_string(store.material[i]) +
                      " is not defined (materials 0.." +
                      std::to_string(material_list.size() - 1) + ")");
        if (!(store.semi_minor[i] > 0) ||
            !(store.semi_major[i] >= store.semi_minor[i]) ||
            !std::isfinite(store.semi_major[i]))
          throw Error(where + ": semi-axes must satisfy a >= b > 0");
        for (const double v : {store.x[i],
                               store.y[i],
                               store.theta[i],
                               store.vx[i],
                               store.vy[i],
                               store.omega[i]})
          if (!std::isfinite(v))
            throw Error(where + ": position, orientation and velocity must "
                                "be finite numbers");
        if (!(std::abs(store.x[i]) <= max_coordinate &&
              std::abs(store.y[i]) <= max_coordinate &&
              store.semi_major[i] <= max_coordinate))
          throw Error(where + ": coordinates and sizes must lie within ±" +
                      to_string(max_coordinate) + " m");
        smallest_radius = std::min(smallest_radius, store.semi_minor[i]);
      }

    for (std::size_t w = 0; w < wall_list.size(); ++w)
      {
        Wall             &wall  = wall_list[w];
        const std::string where = "wall " + std::to_string(w);
        if (wall.points.size() < 2)
          throw Error(where + ": a wall needs at least two points");
        if (wall.velocities.size() != wall.points.size())
          {
            const Vec2 v =
              wall.velocities.empty() ? Vec2{} : wall.velocities.front();
            wall.set_velocity(v);
          }
        if (wall.material >= material_list.size())
          throw Error(where + ": material " + std::to_string(wall.material) +
                      " is not defined");
        if (wall.n_segments() >= (1u << 20))
          throw Error(where + ": too many segments (at most 2^20)");
        for (std::size_t k = 0; k < wall.n_segments(); ++k)
          if (!(norm(wall.segment_end(k) - wall.segment_start(k)) > 0))
            throw Error(where + ": segment " + std::to_string(k) +
                        " has zero length (repeated point)");
        for (const Vec2 &p : wall.points)
          if (!std::isfinite(p.x) || !std::isfinite(p.y))
            throw Error(where + ": points must be finite numbers");
        wall.segment_forces.assign(wall.n_segments(), Vec2{});
      }
    if (wall_list.size() >= 4096)
      throw Error("too many walls (at most 4095)");

    select_laws();

    const std::size_t n_materials = material_list.size();
    pair_table.resize(n_materials * n_materials);
    for (std::size_t a = 0; a < n_materials; ++a)
      for (std::size_t b = 0; b < n_materials; ++b)
        pair_table[a * n_materials + b] = make_pair_properties(material_list[a],
                                                               material_list[b],
                                                               false,
                                                               params.contact);
    wall_pair_table.resize(n_materials * wall_list.size());
    for (std::size_t a = 0; a < n_materials; ++a)
      for (std::size_t w = 0; w < wall_list.size(); ++w)
        wall_pair_table[a * wall_list.size() + w] =
          make_pair_properties(material_list[a],
                               material_list[wall_list[w].material],
                               wall_list[w].rigid,
                               params.contact);
    // Every pair type the particles meet, checked by the normal law.
    std::vector<bool> used(n_materials, false);
    for (const std::uint32_t m : store.material)
      used[m] = true;
    find_law(params.contact.normal_law, NormalLaws{}, [&](auto *normal) {
      using N = std::remove_pointer_t<decltype(normal)>;
      const std::string problem =
        pair_problem<N>(pair_table, used, wall_pair_table, wall_list.size());
      if (!problem.empty())
        throw Error(problem);
    });

    compute_time_step_limits();
    if (!(params.time_step_safety > 0 && params.time_step_safety <= 1))
      throw Error("time step safety = " + to_string(params.time_step_safety) +
                  " must lie in (0, 1]");
    if (params.time_step > 0)
      {
        if (params.time_step > limits.stable() * (1 + 1e-12))
          throw Error(
            "time step = " + to_string(params.time_step) +
            " s exceeds the stable time step " + to_string(limits.stable()) +
            " s = " + describe_limits(limits) +
            "; use a smaller time step, 'auto', or a larger time step "
            "safety (at most 1)");
        dt = params.time_step;
      }
    else if (params.time_step == 0)
      dt = limits.stable();
    else
      throw Error("time step = " + to_string(params.time_step) +
                  " must be > 0 (or auto)");

    if (params.neighbor_skin < 0)
      throw Error("neighbor skin must be >= 0 (0 = auto)");
    skin =
      params.neighbor_skin > 0 ? params.neighbor_skin : 0.3 * smallest_radius;

    rebuild_neighbors();
    (this->*force_function)(0.0);
    const OverlapReport initial = largest_overlap();
    if (initial.fraction > params.initial_overlap_tolerance)
      {
        std::ostringstream message;
        message.precision(4);
        message << "the initial state has an overlap of " << initial.fraction
                << " radii between ";
        if (initial.wall)
          message << "particle " << initial.id_a << " and wall " << initial.id_b
                  << " ('" << wall_list[initial.id_b].name << "')";
        else
          message << "particles " << initial.id_a << " and " << initial.id_b;
        message << " (allowed: " << params.initial_overlap_tolerance
                << " of the smaller radius, numerics/initial overlap "
                   "tolerance)";
        throw InitialOverlapError(message.str(),
                                  initial.id_a,
                                  initial.id_b,
                                  initial.wall,
                                  initial.fraction);
      }
  }


  void
  System::select_laws()
  {
    const ContactParameters &c = params.contact;
    if (!find_law(c.normal_law, NormalLaws{}, [](auto *) {}))
      throw Error("normal law = " + c.normal_law +
                  " is unknown; allowed: " + join(law_names(NormalLaws{})));
    if (!find_law(c.damping_law, DampingLaws{}, [](auto *) {}))
      throw Error("damping law = " + c.damping_law +
                  " is unknown; allowed: " + join(law_names(DampingLaws{})));
    if (!find_law(c.tangential_law, TangentialLaws{}, [](auto *) {}))
      throw Error("tangential law = " + c.tangential_law + " is unknown; " +
                  "allowed: " + join(law_names(TangentialLaws{})));

    find_law(c.normal_law, NormalLaws{}, [&](auto *normal) {
      using N                 = std::remove_pointer_t<decltype(normal)>;
      normal_function         = &N::evaluate;
      limits.rayleigh_applies = stiffness_from_young_modulus<N>(c);
    });
    // The loops over the laws, each instantiated for every registered
    // combination in its own file.
    force_function      = force_function_of(c);      // pair_forces.cc
    wall_force_function = wall_force_function_of(c); // wall_contacts.cc
    energy_function     = energy_function_of(c);     // system_state.cc
  }


  void
  System::compute_time_step_limits()
  {
    // §2.5: Rayleigh step of the smallest particle, spring limit
    // 2 sqrt(m* / K_max) with K_max the tangent stiffness at a reference
    // overlap and m* of the lightest particles.
    // The Rayleigh step only if the stiffness comes from E (a linear
    // spring of its own has no elastic wave to resolve).
    limits.safety   = params.time_step_safety;
    limits.rayleigh = infinity;
    double min_mass = infinity;
    for (std::size_t i = 0; i < store.size(); ++i)
      {
        const Material &m = material_list[store.material[i]];
        if (limits.rayleigh_applies)
          limits.rayleigh = std::min(limits.rayleigh,
                                     rayleigh_time_step(store.semi_minor[i],
                                                        m.density,
                                                        m.shear_modulus(),
                                                        m.poisson_ratio));
        min_mass = std::min(min_mass, store.mass[i]);
      }
    const double reference_overlap =
      params.reference_overlap_fraction * smallest_radius;
    // Only the materials the particles use (a wall material may be far
    // stiffer, but only its pairs with particles matter).
    const std::size_t n_materials = material_list.size();
    std::vector<bool> used(n_materials, false);
    for (const std::uint32_t m : store.material)
      used[m] = true;
    limits.spring = infinity;
    for (std::size_t a = 0; a < n_materials; ++a)
      {
        if (!used[a])
          continue;
        for (std::size_t b = 0; b < n_materials; ++b)
          if (used[b])
            {
              const double k = normal_function(reference_overlap,
                                               smallest_radius,
                                               smallest_radius,
                                               pair_table[a * n_materials + b])
                                 .stiffness;
              if (k > 0)
                limits.spring =
                  std::min(limits.spring, spring_time_step(0.5 * min_mass, k));
            }
        for (std::size_t w = 0; w < wall_list.size(); ++w)
          {
            const double k =
              normal_function(reference_overlap,
                              smallest_radius,
                              infinity,
                              wall_pair_table[a * wall_list.size() + w])
                .stiffness;
            if (k > 0)
              limits.spring =
                std::min(limits.spring, spring_time_step(min_mass, k));
          }
      }
  }


  void
  System::step()
  {
    const double      h  = dt;
    const double      gx = params.gravity.x;
    const double      gy = params.gravity.y;
    const std::size_t n  = store.size();
    ParticleStore    &s  = store;

    // Velocity Verlet (§2.5): half kick with the forces of the last step,
    // then drift. The half-step velocities feed the dashpots. The optional
    // preparation damping multiplies the velocities by exp(−c Δt/2) per
    // half kick (undamped: by 1, which changes no bit).
    const bool   damped         = velocity_damping > 0;
    const double damping_factor = portable::exp(-0.5 * velocity_damping * h);
    const double factor         = damped ? damping_factor : 1.0;
    const ParticleArrays a      = particle_arrays(store);
    const double        *rx = reference_x.data(), *ry = reference_y.data();
    // Kick and drift of particle i, with the two maxima of the stability
    // guard and the skin criterion: one vectorised loop (the ellipses'
    // axes follow in their own loop, below).
    const auto drift =
      [a, rx, ry, h, gx, gy,
       factor](const std::size_t i, double &step_ratio_sq, double &disp_sq)
        __attribute__((always_inline))
    {
      a.vx[i] *= factor;
      a.vy[i] *= factor;
      a.omega[i] *= factor;
      a.vx[i] += 0.5 * h * (a.fx[i] * a.inv_mass[i] + gx);
      a.vy[i] += 0.5 * h * (a.fy[i] * a.inv_mass[i] + gy);
      a.omega[i] += 0.5 * h * a.torque[i] * a.inv_inertia[i];
      a.x[i] += h * a.vx[i];
      a.y[i] += h * a.vy[i];
      a.theta[i] += h * a.omega[i];
      const double r = a.semi_minor[i];
      step_ratio_sq =
        std::max(step_ratio_sq,
                 h * h * (a.vx[i] * a.vx[i] + a.vy[i] * a.vy[i]) / (r * r));
      const double ddx = a.x[i] - rx[i];
      const double ddy = a.y[i] - ry[i];
      disp_sq          = std::max(disp_sq, ddx * ddx + ddy * ddy);
    };
    double max_step_ratio_sq = 0;
    double max_disp_sq       = 0;
    if (n > parallel_threshold)
      {
#pragma omp parallel for simd schedule(static) firstprivate(drift) \
  reduction(max                                                    \
            : max_step_ratio_sq, max_disp_sq)
        for (std::size_t i = 0; i < n; ++i)
          drift(i, max_step_ratio_sq, max_disp_sq);
      }
    else
      {
        const auto own = drift;
#pragma omp simd reduction(max : max_step_ratio_sq, max_disp_sq)
        for (std::size_t i = 0; i < n; ++i)
          own(i, max_step_ratio_sq, max_disp_sq);
      }
    // The axes (cos θ, sin θ) of the ellipses, in blocks: the angles
    // gathered, portable::sincos_many (vectorised, the bits of
    // unit_vector()), the axes scattered.
    const std::size_t n_ellipses = ellipse_index.size();
    const std::size_t n_axis_blocks =
      (n_ellipses + axis_block - 1) / axis_block;
    for_each_index(n_axis_blocks,
                   n_ellipses > tracked_parallel_threshold,
                   [a, e = ellipse_index.data(), n_ellipses](
                     const std::size_t b) {
                     const std::size_t begin = b * axis_block;
                     const std::size_t m =
                       std::min(axis_block, n_ellipses - begin);
                     // theta zeroed: GCC 12 warns of an array passed as a
                     // const pointer whose tail may be unset.
                     alignas(64) double theta[axis_block] = {},
                                        sin_t[axis_block], cos_t[axis_block];
                     for (std::size_t k = 0; k < m; ++k)
                       theta[k] = a.theta[e[begin + k]];
                     portable::sincos_many(m, theta, sin_t, cos_t);
                     for (std::size_t k = 0; k < m; ++k)
                       {
                         a.axis_x[e[begin + k]] = cos_t[k];
                         a.axis_y[e[begin + k]] = sin_t[k];
                       }
                   });
    max_displacement_sq = max_disp_sq;
    for (Wall &wall : wall_list)
      for (std::size_t k = 0; k < wall.points.size(); ++k)
        wall.points[k] += h * wall.velocities[k];
    ++step_count_;

    const double step_limit = params.stability.max_step_fraction;
    if (!(max_step_ratio_sq <= step_limit * step_limit))
      {
        std::size_t worst = 0;
        double      value = -1;
        for (std::size_t i = 0; i < n; ++i)
          {
            const double r = h * norm(s.velocity(i)) / s.semi_minor[i];
            if (!(r <= value))
              {
                worst = i;
                value = std::isnan(r) ? infinity : r;
                if (std::isnan(r))
                  break;
              }
          }
        fail_step("particle moved " + to_string(value) +
                    " radii in one step (limit " + to_string(step_limit) +
                    " = numerics/max step fraction)",
                  worst);
      }

    if (needs_rebuild())
      rebuild_neighbors();
    (this->*force_function)(h);
    check_overlaps();

    // The second half kick, then the damping. (The arrays anew: a rebuild
    // may have sorted the store into new ones.)
    const ParticleArrays b    = particle_arrays(store);
    const auto           kick = [a = b, h, gx, gy, factor](const std::size_t i)
      __attribute__((always_inline))
    {
      a.vx[i] += 0.5 * h * (a.fx[i] * a.inv_mass[i] + gx);
      a.vy[i] += 0.5 * h * (a.fy[i] * a.inv_mass[i] + gy);
      a.omega[i] += 0.5 * h * a.torque[i] * a.inv_inertia[i];
      a.vx[i] *= factor;
      a.vy[i] *= factor;
      a.omega[i] *= factor;
    };
    simd_for_each_index(n, n > parallel_threshold, kick);
  }


  void
  System::advance(const std::uint64_t n)
  {
    for (std::uint64_t k = 0; k < n; ++k)
      step();
  }


  void
  System::refresh()
  {
    rebuild_neighbors();
    (this->*force_function)(0.0);
  }


  void
  System::fail_step(const std::string &what, const std::size_t i) const
  {
    std::ostringstream message;
    message.precision(6);
    message << "unstable run stopped at t = " << time() << " s (step "
            << step_count_ << "): " << what << "; particle id " << store.id[i]
            << " at (" << store.x[i] << ", " << store.y[i] << "), velocity ("
            << store.vx[i] << ", " << store.vy[i] << ") m/s; time step " << dt
            << " s against the stable " << limits.stable() << " s ("
            << describe_limits(limits)
            << "). Lower the time step or the loading rate, or check the "
               "particle stiffness.";
    throw Error(message.str());
  }


  void
  System::fail_too_deep(const std::size_t p, const bool wall) const
  {
    std::ostringstream what;
    what << "the contact geometry of ";
    if (wall)
      what << "particle " << store.id[wall_pair_particle[p]] << " and wall "
           << wall_pair_wall[p] << " ('" << wall_list[wall_pair_wall[p]].name
           << "') segment " << wall_pair_segment[p];
    else
      what << "particles " << store.id[pair_i[p]] << " and "
           << store.id[pair_j[p]];
    what << " is meaningless: the overlap exceeds " << max_relative_overlap
         << " of the smaller semi-axis (nearly concentric bodies)";
    fail_step(what.str(), wall ? wall_pair_particle[p] : pair_i[p]);
  }


  System::OverlapReport
  System::largest_overlap() const
  {
    OverlapReport worst;
    for (std::size_t p = 0; p < pair_i.size(); ++p)
      if (pair_touching[p])
        {
          ContactGeometry g;
          pair_geometry(p, g);
          const double ratio =
            g.overlap /
            std::min(store.semi_minor[pair_i[p]], store.semi_minor[pair_j[p]]);
          if (!(ratio <= worst.fraction))
            worst = {std::isnan(ratio) ? infinity : ratio,
                     store.id[pair_i[p]],
                     store.id[pair_j[p]],
                     false};
        }
    for (std::size_t c = 0; c < wall_pair_particle.size(); ++c)
      if (wall_pair_touching[c])
        {
          ContactGeometry g;
          double          t, share;
          wall_geometry(c, g, t, share);
          const double ratio =
            g.overlap / store.semi_minor[wall_pair_particle[c]];
          if (!(ratio <= worst.fraction))
            worst = {std::isnan(ratio) ? infinity : ratio,
                     store.id[wall_pair_particle[c]],
                     wall_pair_wall[c],
                     true};
        }
    return worst;
  }


  void
  System::check_overlaps() const
  {
    // The stability guard on overlaps (README "Stability"): δ may not exceed
    // max_overlap_fraction of the smaller semi-minor axis.
    const double limit = params.stability.max_overlap_fraction;
    if (max_overlap_fraction <= limit)
      return;
    const OverlapReport worst = largest_overlap();
    std::ostringstream  what;
    what.precision(6);
    if (worst.wall)
      what << "overlap of " << worst.fraction << " radii between particle "
           << worst.id_a << " and wall " << worst.id_b << " ('"
           << wall_list[worst.id_b].name << "')";
    else
      what << "overlap of " << worst.fraction << " radii between particles "
           << worst.id_a << " and " << worst.id_b;
    // The entry of the parameter files (subsection numerics) that sets it.
    what << " (limit " << limit
         << " = numerics/max overlap fraction: raise it only if overlaps "
            "this deep are meant, the contact laws assume small ones)";
    fail_step(what.str(), store.index_by_id()[worst.id_a]);
  }


  double
  System::unbalanced_force_ratio() const
  {
    double      unbalanced = 0, contact = 0;
    std::size_t n_contacts = 0;
    for (std::size_t i = 0; i < store.size(); ++i)
      unbalanced += norm(Vec2{store.fx[i] + store.mass[i] * params.gravity.x,
                              store.fy[i] + store.mass[i] * params.gravity.y});
    for (std::size_t p = 0; p < pair_i.size(); ++p)
      if (pair_touching[p])
        {
          contact += norm(Vec2{pair_fx[p], pair_fy[p]});
          ++n_contacts;
        }
    for (std::size_t c = 0; c < wall_pair_particle.size(); ++c)
      if (wall_pair_touching[c])
        {
          contact += norm(Vec2{wall_pair_fx[c], wall_pair_fy[c]});
          ++n_contacts;
        }
    if (n_contacts == 0 || contact == 0)
      return infinity;
    return (unbalanced / static_cast<double>(store.size())) /
           (contact / static_cast<double>(n_contacts));
  }


  std::size_t
  System::n_contacts() const
  {
    return static_cast<std::size_t>(
      std::count(pair_touching.begin(), pair_touching.end(), 1));
  }


  std::vector<double>
  System::contact_force_magnitudes() const
  {
    std::vector<double> sum(store.size(), 0.0);
    for (std::size_t p = 0; p < pair_i.size(); ++p)
      if (pair_touching[p])
        {
          const double f = norm(Vec2{pair_fx[p], pair_fy[p]});
          sum[pair_i[p]] += f;
          sum[pair_j[p]] += f;
        }
    for (std::size_t c = 0; c < wall_pair_particle.size(); ++c)
      if (wall_pair_touching[c])
        sum[wall_pair_particle[c]] +=
          norm(Vec2{wall_pair_fx[c], wall_pair_fy[c]});
    return sum;
  }


  std::vector<System::PairForce>
  System::touching_pairs() const
  {
    std::vector<PairForce> result;
    for (std::size_t p = 0; p < pair_i.size(); ++p)
      if (pair_touching[p])
        {
          result.push_back({store.id[pair_i[p]],
                            store.id[pair_j[p]],
                            {pair_fx[p], pair_fy[p]},
                            pair_point[p]});
        }
    return result;
  }
} // namespace dem
