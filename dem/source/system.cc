#include <dem/ellipse_geometry.h>
#include <dem/exceptions.h>
#include <dem/laws/law_registry.h>
#include <dem/portable_math.h>
#include <dem/system.h>
#include <dem/time_step.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <type_traits>

namespace dem
{
  namespace
  {
    // Entering an OpenMP region costs about a microsecond even on one
    // thread (libgomp sets up a team for it): a step of 75 particles ran
    // about 45 % faster without them (tests/bench/README.md). So the loops
    // of a step enter a region only above parallel_threshold, through these
    // helpers. Each thread takes its own copy of the body, and the serial
    // branch one of its own: loads through a shared closure keep a loop
    // scalar.

    /// body(k) for k in [0, n), in an OpenMP loop when `parallel`.
    template <typename Body>
    inline void
    for_each_index(const std::size_t n, const bool parallel, Body body)
    {
      if (parallel)
        {
#pragma omp parallel for schedule(static) firstprivate(body)
          for (std::size_t k = 0; k < n; ++k)
            body(k);
        }
      else
        {
          const Body own = body;
          for (std::size_t k = 0; k < n; ++k)
            own(k);
        }
    }

    /// The largest of 0 and body(k) over k in [0, n), in an OpenMP loop
    /// when `parallel`.
    template <typename Body>
    inline double
    max_over(const std::size_t n, const bool parallel, Body body)
    {
      double largest = 0;
      if (parallel)
        {
#pragma omp parallel for schedule(static) firstprivate(body) \
  reduction(max                                              \
            : largest)
          for (std::size_t k = 0; k < n; ++k)
            largest = std::max(largest, body(k));
        }
      else
        {
          const Body own = body;
          for (std::size_t k = 0; k < n; ++k)
            largest = std::max(largest, own(k));
        }
      return largest;
    }

    /// max_over, vectorised.
    template <typename Body>
    [[gnu::always_inline]] inline double
    simd_max_over(const std::size_t n, const bool parallel, Body body)
    {
      double largest = 0;
      if (parallel)
        {
#pragma omp parallel for simd schedule(static) firstprivate(body) \
  reduction(max                                                   \
            : largest)
          for (std::size_t k = 0; k < n; ++k)
            largest = std::max(largest, body(k));
        }
      else
        {
          const Body own = body;
#pragma omp simd reduction(max : largest)
          for (std::size_t k = 0; k < n; ++k)
            largest = std::max(largest, own(k));
        }
      return largest;
    }


    constexpr double infinity = std::numeric_limits<double>::infinity();
    /// Coordinates and sizes beyond this (m) are input errors: the cell grid
    /// and the arithmetic of contacts need a sane range.
    constexpr double max_coordinate = 1e9;
    /// Loops shorter than this run on one thread (fork/join costs more).
    constexpr std::size_t parallel_threshold = 4096;
    /// Particle–wall candidates (heavier than a particle's update) that
    /// make the wall contact loop worth threads.
    constexpr std::size_t   wall_parallel_threshold = 1024;
    constexpr std::uint32_t max_particles           = 0x80000000u;

    std::string
    to_string(const double value)
    {
      std::ostringstream s;
      s.precision(6);
      s << value;
      return s.str();
    }

    std::string
    join(const std::vector<std::string> &names)
    {
      std::string result;
      for (const std::string &name : names)
        result += (result.empty() ? "" : " | ") + name;
      return result;
    }

    /// Calls f with a null pointer of the law type whose name matches.
    template <typename F, typename... Laws>
    bool
    find_law(const std::string &name, LawList<Laws...>, F &&f)
    {
      return ((name == Laws::name ? (f(static_cast<Laws *>(nullptr)), true) :
                                    false) ||
              ...);
    }

    /// Key of a particle pair by persistent ids, order-independent.
    std::uint64_t
    pair_key(const std::uint32_t id_a, const std::uint32_t id_b)
    {
      const std::uint32_t lo = std::min(id_a, id_b);
      const std::uint32_t hi = std::max(id_a, id_b);
      return (static_cast<std::uint64_t>(lo) << 32) | hi;
    }

    std::uint64_t
    wall_pair_key(const std::uint32_t id,
                  const std::uint32_t wall,
                  const std::uint32_t segment)
    {
      return (static_cast<std::uint64_t>(id) << 32) |
             (static_cast<std::uint64_t>(wall) << 20) | segment;
    }

    struct SavedHistory
    {
      std::uint64_t key;
      double        displacement;
      Vec2          normal;

      bool
      operator<(const SavedHistory &other) const
      {
        return key < other.key;
      }
    };

    const SavedHistory *
    find_history(const std::vector<SavedHistory> &saved,
                 const std::uint64_t              key)
    {
      const auto it =
        std::lower_bound(saved.begin(), saved.end(), SavedHistory{key, 0, {}});
      return (it != saved.end() && it->key == key) ? &*it : nullptr;
    }

    double
    point_segment_distance_sq(const Vec2 c, const Vec2 a, const Vec2 b)
    {
      const Vec2   e    = b - a;
      const double len2 = norm_squared(e);
      double       t    = len2 > 0 ? dot(c - a, e) / len2 : 0.0;
      t                 = std::clamp(t, 0.0, 1.0);
      return norm_squared(c - (a + t * e));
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
        {
          const PairProperties pair =
            make_pair_properties(material_list[a],
                                 material_list[wall_list[w].material],
                                 wall_list[w].rigid,
                                 params.contact);
          if (const char *problem = check_function(pair, true))
            throw Error("wall " + std::to_string(w) + ": " + problem);
          wall_pair_table[a * wall_list.size() + w] = pair;
        }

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
            " s = safety " + to_string(limits.safety) + " x min(Rayleigh " +
            to_string(limits.rayleigh) + " s, spring limit " +
            to_string(limits.spring) +
            " s); use a smaller time step, 'auto', or a larger time step "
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
                << " of the smaller radius)";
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
      using N = std::remove_pointer_t<decltype(normal)>;
      find_law(c.damping_law, DampingLaws{}, [&](auto *damping) {
        using D = std::remove_pointer_t<decltype(damping)>;
        find_law(c.tangential_law, TangentialLaws{}, [&](auto *tangential) {
          using T         = std::remove_pointer_t<decltype(tangential)>;
          force_function  = &System::compute_forces<N, D, T>;
          energy_function = &System::elastic_energy<N, D, T>;
          normal_function = &N::evaluate;
          check_function  = &N::check_pair;
        });
      });
    });
  }


  void
  System::compute_time_step_limits()
  {
    // §2.5: Rayleigh step of the smallest particle, spring limit
    // 2 sqrt(m* / K_max) with K_max the tangent stiffness at a reference
    // overlap and m* of the lightest particles.
    limits.safety   = params.time_step_safety;
    limits.rayleigh = infinity;
    double min_mass = infinity;
    for (std::size_t i = 0; i < store.size(); ++i)
      {
        const Material &m = material_list[store.material[i]];
        limits.rayleigh   = std::min(limits.rayleigh,
                                   rayleigh_time_step(store.semi_minor[i],
                                                      m.density,
                                                      m.shear_modulus(),
                                                      m.poisson_ratio));
        min_mass          = std::min(min_mass, store.mass[i]);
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
    // half kick.
    const bool   damped            = velocity_damping > 0;
    const double damping_factor    = portable::exp(-0.5 * velocity_damping * h);
    double       max_step_ratio_sq = 0;
    double       max_disp_sq       = 0;
    // (One OpenMP region per step, with two maxima, left as it is: as a
    // lambda this loop ran slower.)
#pragma omp parallel for schedule(static) if (n > parallel_threshold) \
  reduction(max                                                       \
            : max_step_ratio_sq, max_disp_sq)
    for (std::size_t i = 0; i < n; ++i)
      {
        if (damped)
          {
            s.vx[i] *= damping_factor;
            s.vy[i] *= damping_factor;
            s.omega[i] *= damping_factor;
          }
        s.vx[i] += 0.5 * h * (s.fx[i] * s.inv_mass[i] + gx);
        s.vy[i] += 0.5 * h * (s.fy[i] * s.inv_mass[i] + gy);
        s.omega[i] += 0.5 * h * s.torque[i] * s.inv_inertia[i];
        s.x[i] += h * s.vx[i];
        s.y[i] += h * s.vy[i];
        s.theta[i] += h * s.omega[i];
        if (s.shape[i] == Shape::ellipse)
          {
            const Vec2 axis = unit_vector(s.theta[i]);
            s.axis_x[i]     = axis.x;
            s.axis_y[i]     = axis.y;
          }
        const double r = s.semi_minor[i];
        max_step_ratio_sq =
          std::max(max_step_ratio_sq,
                   h * h * (s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i]) / (r * r));
        const double ddx = s.x[i] - reference_x[i];
        const double ddy = s.y[i] - reference_y[i];
        max_disp_sq      = std::max(max_disp_sq, ddx * ddx + ddy * ddy);
      }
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
                    " radii in one step (limit " + to_string(step_limit) + ")",
                  worst);
      }

    if (needs_rebuild())
      rebuild_neighbors();
    (this->*force_function)(h);
    check_overlaps();

    const auto kick =
      [&s, h, gx, gy, damped, damping_factor](const std::size_t i) {
        s.vx[i] += 0.5 * h * (s.fx[i] * s.inv_mass[i] + gx);
        s.vy[i] += 0.5 * h * (s.fy[i] * s.inv_mass[i] + gy);
        s.omega[i] += 0.5 * h * s.torque[i] * s.inv_inertia[i];
        if (damped)
          {
            s.vx[i] *= damping_factor;
            s.vy[i] *= damping_factor;
            s.omega[i] *= damping_factor;
          }
      };
    for_each_index(n, n > parallel_threshold, kick);
  }


  void
  System::advance(const std::uint64_t n)
  {
    for (std::uint64_t k = 0; k < n; ++k)
      step();
  }


  bool
  System::needs_rebuild() const
  {
    double max_wall_sq = 0;
    for (std::size_t w = 0; w < wall_list.size(); ++w)
      for (std::size_t k = 0; k < wall_list[w].points.size(); ++k)
        max_wall_sq = std::max(max_wall_sq,
                               norm_squared(wall_list[w].points[k] -
                                            wall_reference_points[w][k]));
    const double d = std::sqrt(max_displacement_sq);
    return 2.0 * d > skin || d + std::sqrt(max_wall_sq) > skin;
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
            << " s against the stable " << limits.stable() << " s (Rayleigh "
            << limits.rayleigh << " s, spring " << limits.spring
            << " s). Lower the time step or the loading rate, or check the "
               "particle stiffness.";
    throw Error(message.str());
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
           << wall_list[worst.id_b].name << "') (limit " << limit << ")";
    else
      what << "overlap of " << worst.fraction << " radii between particles "
           << worst.id_a << " and " << worst.id_b << " (limit " << limit << ")";
    fail_step(what.str(), store.index_by_id()[worst.id_a]);
  }


  namespace
  {
    Ellipse
    ellipse_of(const ParticleStore &s, const std::size_t i)
    {
      Ellipse e;
      e.center = s.position(i);
      e.a      = s.semi_major[i];
      e.b      = s.semi_minor[i];
      e.axis   = {s.axis_x[i], s.axis_y[i]};
      return e;
    }


    /// The force on j and the torques on i and j of one particle pair.
    struct PairResponse
    {
      double fx, fy, torque_i, torque_j;
    };

    /**
     * One pair contact's laws (doc/design.md §2.3–2.4) from its geometry:
     * normal n (from i to j), overlap, the contact point's arms r_i and r_j
     * from the centres, the relative centre velocity v_j − v_i. Branch-free: a
     * pair that does not touch (`on` false) returns zero and clears its
     * tangential history, so the loops that call it vectorise.
     */
    template <typename Normal, typename Damping, typename Tangential>
    inline PairResponse
    pair_response(const bool            on,
                  const double          overlap,
                  const double          radius_a,
                  const double          radius_b,
                  const double          nx,
                  const double          ny,
                  const double          rix,
                  const double          riy,
                  const double          rjx,
                  const double          rjy,
                  const double          dvx,
                  const double          dvy,
                  const double          omega_i,
                  const double          omega_j,
                  const double          effective_mass,
                  const PairProperties &pp,
                  const double          dt_spring,
                  double               &displacement)
    {
      const NormalResponse nr =
        Normal::evaluate(overlap, radius_a, radius_b, pp);
      // v_rel = v_j + ω_j ẑ×r_j − v_i − ω_i ẑ×r_i
      const double vrx = dvx - omega_j * rjy + omega_i * riy;
      const double vry = dvy + omega_j * rjx - omega_i * rix;
      const double v_n = vrx * nx + vry * ny;
      const double v_t = -vrx * ny + vry * nx; // along t = (−n_y, n_x)
      const double c_n = Damping::coefficient(nr.stiffness, effective_mass, pp);
      const double f_push = nr.force - c_n * v_n;
      const double f_n    = on && f_push > 0 ? f_push : 0.0; // no pulling
      double       slip   = displacement;
      const double f_tang =
        Tangential::force(slip, v_t, dt_spring, f_n, nr.stiffness, c_n, pp);
      const bool   sticks = on && pp.friction > 0;
      const double f_t    = sticks ? f_tang : 0.0;
      displacement        = sticks ? slip : 0.0;
      const double fx     = f_n * nx - f_t * ny;
      const double fy     = f_n * ny + f_t * nx;
      return {fx, fy, -(rix * fy - riy * fx), rjx * fy - rjy * fx};
    }
  } // namespace


  bool
  System::pair_geometry(const std::size_t p,
                        ContactGeometry  &g,
                        Vec2             &normal,
                        bool             &too_deep) const
  {
    // §2.2: disks analytically, ellipses by the common-normal method,
    // warm-started from the pair's last normal.
    const std::size_t i = pair_i[p];
    const std::size_t j = pair_j[p];
    const Shape       a = store.shape[i];
    const Shape       b = store.shape[j];
    GeometryStatus    status;
    if (a == Shape::disk && b == Shape::disk)
      {
        g = disk_disk_contact(store.position(i),
                              store.radius[i],
                              store.position(j),
                              store.radius[j]);
        return g.overlap > 0;
      }
    // Bounding circles apart: no contact, the warm normal stays.
    const double dx = store.x[j] - store.x[i], dy = store.y[j] - store.y[i];
    const double reach = store.radius[i] + store.radius[j];
    if (dx * dx + dy * dy >= reach * reach)
      return false;
    if (a == Shape::ellipse && b == Shape::ellipse)
      status = ellipse_ellipse_contact(ellipse_of(store, i),
                                       ellipse_of(store, j),
                                       normal,
                                       g);
    else if (a == Shape::ellipse)
      status = ellipse_disk_contact(
        ellipse_of(store, i), store.position(j), store.radius[j], normal, g);
    else
      {
        // The solver's normal points from the ellipse j to the disk i.
        Vec2 reversed = -normal;
        status        = ellipse_disk_contact(ellipse_of(store, j),
                                      store.position(i),
                                      store.radius[i],
                                      reversed,
                                      g);
        normal        = -reversed;
        g.normal      = -g.normal;
        std::swap(g.radius_a, g.radius_b);
      }
    if (status == GeometryStatus::too_deep)
      {
        too_deep = true;
        return false;
      }
    return status == GeometryStatus::ok && g.overlap > 0;
  }


  bool
  System::pair_geometry(const std::size_t p, ContactGeometry &g) const
  {
    Vec2 normal   = pair_normal[p];
    bool too_deep = false;
    return pair_geometry(p, g, normal, too_deep);
  }


  bool
  System::wall_geometry(const std::size_t i,
                        const Wall       &wall,
                        const std::size_t k,
                        ContactGeometry  &g,
                        double           &t,
                        Vec2             &normal,
                        bool             &too_deep,
                        double           &share) const
  {
    share = 1.0;
    // §2.2: closest point on the segment (ellipse: its support point in the
    // direction of the wall); a vertex shared by two segments belongs to the
    // segment that starts there, and only if the particle does not project
    // into the previous segment's interior: one contact per vertex, none
    // beside an interior contact.
    const Vec2 c    = store.position(i);
    const Vec2 a    = wall.segment_start(k);
    const Vec2 b    = wall.segment_end(k);
    const bool disk = store.shape[i] == Shape::disk;
    Ellipse    e;
    if (!disk)
      e = ellipse_of(store, i);
    // Parameter along segment q of the particle's projection: the centre for
    // a disk, the support point for an ellipse.
    GeometryStatus line_status = GeometryStatus::ok;
    auto           parameter =
      [&](const Vec2 &p0, const Vec2 &p1, ContactGeometry &line) {
        if (disk)
          return dot(c - p0, p1 - p0) / norm_squared(p1 - p0);
        double s;
        line_status = ellipse_segment_contact(e, p0, p1, line, s);
        return s;
      };
    ContactGeometry line;
    t = parameter(a, b, line);
    if (line_status == GeometryStatus::too_deep && t > 0 && t < 1)
      {
        too_deep = true;
        return false;
      }
    Vec2 vertex;
    if (t > 0 && t < 1)
      {
        // A vertex where the polyline bends by less than 10° towards the
        // particle: the particle may project into the interior of both
        // segments there, and both would press it with nearly the same
        // overlap. The two share the contact: this segment's share is the
        // particle's distance past the vertex along it over the sum of that
        // and the distance before the vertex along the neighbour, 1/2 on
        // the bisector and 0 where the projection onto this segment reaches
        // the vertex. A real corner keeps both contacts whole.
        const double length        = norm(b - a);
        const double reach         = store.radius[i];
        const auto   bent_slightly = [&](const Vec2 &p0, const Vec2 &p1) {
          return dot(b - a, p1 - p0) > 0.984807753 * length * norm(p1 - p0);
        };
        // The neighbour q0 → q1 and the particle's distance past the
        // vertex along this segment; before: the neighbour precedes it.
        const auto share_with = [&](const Vec2  &q0,
                                    const Vec2  &q1,
                                    const double here,
                                    const bool   before) {
          ContactGeometry neighbour;
          const double    along = parameter(q0, q1, neighbour);
          if (along > 0 && along < 1 && bent_slightly(q0, q1))
            {
              const double there = (before ? 1 - along : along) * norm(q1 - q0);
              share *= here / (here + there);
            }
        };
        if (wall.has_previous(k) && t * length < reach)
          share_with(wall.segment_start(k == 0 ? wall.n_segments() - 1 : k - 1),
                     a,
                     t * length,
                     true);
        if (wall.has_next(k) && (1 - t) * length < reach)
          share_with(b,
                     wall.segment_end(k + 1 == wall.n_segments() ? 0 : k + 1),
                     (1 - t) * length,
                     false);
        if (!disk)
          {
            g = line;
            return g.overlap > 0;
          }
        // Interior: the distance along the segment's unit normal (better
        // conditioned than the difference to the projected point).
        const Vec2   unit_normal = (1.0 / norm(b - a)) * perp(b - a);
        const double side        = dot(c - a, unit_normal);
        const double r           = store.radius[i];
        if (!(std::abs(side) < r))
          return false;
        g.normal   = side > 0 ? -unit_normal : unit_normal;
        g.overlap  = r - std::abs(side);
        g.point    = c + (r - 0.5 * g.overlap) * g.normal;
        g.radius_a = r;
        g.radius_b = infinity;
        return true;
      }
    else if (t <= 0)
      {
        if (wall.has_previous(k))
          {
            const std::size_t kp = k == 0 ? wall.n_segments() - 1 : k - 1;
            ContactGeometry   previous;
            const double tp = parameter(wall.segment_start(kp), a, previous);
            if (tp > 0 && tp < 1)
              return false;
          }
        t      = 0;
        vertex = a;
      }
    else
      {
        if (wall.has_next(k))
          return false;
        t      = 1;
        vertex = b;
      }
    // Vertex contact; the vertex counts as flat in the contact law.
    if (disk)
      {
        const Vec2   d    = vertex - c;
        const double dist = norm(d);
        const double r    = store.radius[i];
        if (!(dist < r))
          return false;
        g.normal =
          dist > 0 ? (1.0 / dist) * d : (1.0 / norm(b - a)) * perp(b - a);
        g.overlap  = r - dist;
        g.point    = 0.5 * (c + r * g.normal + vertex);
        g.radius_a = r;
        g.radius_b = infinity;
        return true;
      }
    const GeometryStatus status = ellipse_point_contact(e, vertex, normal, g);
    if (status == GeometryStatus::too_deep)
      {
        too_deep = true;
        return false;
      }
    return status == GeometryStatus::ok && g.overlap > 0;
  }


  bool
  System::wall_geometry(const std::size_t c,
                        ContactGeometry  &g,
                        double           &t,
                        double           &share) const
  {
    Vec2 normal   = wall_pair_normal[c];
    bool too_deep = false;
    return wall_geometry(wall_pair_particle[c],
                         wall_list[wall_pair_wall[c]],
                         wall_pair_segment[c],
                         g,
                         t,
                         normal,
                         too_deep,
                         share);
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



  // The pair loops read the arrays through a private copy of these pointers
  // (`firstprivate`): through the vectors' members, or a shared copy, the
  // compiler reloads them on every pair and does not vectorise.
  struct System::PairArrays
  {
    const std::uint32_t *pi, *pj;
    const double *x, *y, *vx, *vy, *omega, *radius, *semi_minor, *inv_mass;
    const double *semi_major, *axis_x, *axis_y;
    const std::uint32_t  *material;
    const PairProperties *table;
    std::size_t           n_materials;
    double               *displacement;
    Vec2                 *normal;
    std::uint8_t         *touching;
    double               *fx, *fy, *torque_i, *torque_j;
    Vec2                 *point;

    /// Pair p's results into its own slots (always inlined, as the loops'
    /// bodies).
    [[gnu::always_inline]] void
    store(const std::size_t   p,
          const PairResponse &r,
          const double        point_x,
          const double        point_y,
          const bool          on) const
    {
      fx[p]       = r.fx;
      fy[p]       = r.fy;
      torque_i[p] = r.torque_i;
      torque_j[p] = r.torque_j;
      point[p].x  = point_x;
      point[p].y  = point_y;
      touching[p] = on ? 1 : 0;
    }

    /// The properties of the pair of i and j (the one entry with one
    /// material).
    template <bool one_material>
    [[gnu::always_inline]] const PairProperties &
    properties(const std::uint32_t i, const std::uint32_t j) const
    {
      return one_material ? table[0] :
                            table[material[i] * n_materials + material[j]];
    }

    /// pair_response for particles i and j, with their velocities, masses
    /// and properties (always inlined, as the loops' bodies).
    template <typename Normal,
              typename Damping,
              typename Tangential,
              bool one_material>
    [[gnu::always_inline]] PairResponse
    respond(const std::uint32_t i,
            const std::uint32_t j,
            const bool          on,
            const double        overlap,
            const double        radius_a,
            const double        radius_b,
            const double        nx,
            const double        ny,
            const double        rix,
            const double        riy,
            const double        rjx,
            const double        rjy,
            const double        dt_spring,
            double             &pair_displacement) const
    {
      return pair_response<Normal, Damping, Tangential>(
        on,
        overlap,
        radius_a,
        radius_b,
        nx,
        ny,
        rix,
        riy,
        rjx,
        rjy,
        vx[j] - vx[i],
        vy[j] - vy[i],
        omega[i],
        omega[j],
        1.0 / (inv_mass[i] + inv_mass[j]),
        properties<one_material>(i, j),
        dt_spring,
        pair_displacement);
    }
  };


  System::PairArrays
  System::pair_arrays()
  {
    const ParticleStore &s = store;
    return {pair_i.data(),
            pair_j.data(),
            s.x.data(),
            s.y.data(),
            s.vx.data(),
            s.vy.data(),
            s.omega.data(),
            s.radius.data(),
            s.semi_minor.data(),
            s.inv_mass.data(),
            s.semi_major.data(),
            s.axis_x.data(),
            s.axis_y.data(),
            s.material.data(),
            pair_table.data(),
            material_list.size(),
            pair_displacement.data(),
            pair_normal.data(),
            pair_touching.data(),
            pair_fx.data(),
            pair_fy.data(),
            pair_torque_i.data(),
            pair_torque_j.data(),
            pair_point.data()};
  }


  template <typename Normal,
            typename Damping,
            typename Tangential,
            bool one_material>
  double
  System::disk_pair_loop(const double dt_spring)
  {
    // The disk pair of §2.3 with n = (x_j − x_i)/d, δ = R_i + R_j − d and
    // the contact point at the arm a_i = R_i − δ/2 from i (a_j = R_j − δ/2
    // from j): r_i = a_i n and r_j = −a_j n. Every pair runs the same
    // arithmetic, touching or not, and selects the result (pair_response):
    // no branch, so the loop vectorises. With one material the properties are
    // the same for every pair and need no per-pair gather from the table.
    const PairArrays  a       = pair_arrays();
    const std::size_t n_pairs = n_disk_pairs; // the first block
    // One pair; always inlined, or the loop stays scalar.
    const auto pair =
      [a, dt_spring](const std::size_t p) __attribute__((always_inline))
    {
      const std::uint32_t i   = a.pi[p];
      const std::uint32_t j   = a.pj[p];
      const double        dx  = a.x[j] - a.x[i];
      const double        dy  = a.y[j] - a.y[i];
      const double        sum = a.radius[i] + a.radius[j];
      const double        d   = std::sqrt(dx * dx + dy * dy);
      const bool          on  = d < sum;
      // A pair apart evaluates the law at a harmless overlap.
      const double       overlap = on ? sum - d : 0.5 * sum;
      const double       inv_d   = 1.0 / d;
      const double       nx      = dx * inv_d;
      const double       ny      = dy * inv_d;
      const double       arm_i   = a.radius[i] - 0.5 * overlap;
      const double       arm_j   = a.radius[j] - 0.5 * overlap;
      const PairResponse r =
        a.template respond<Normal, Damping, Tangential, one_material>(
          i,
          j,
          on,
          overlap,
          a.radius[i],
          a.radius[j],
          nx,
          ny,
          arm_i * nx,
          arm_i * ny,
          -arm_j * nx,
          -arm_j * ny,
          dt_spring,
          a.displacement[p]);
      a.store(p, r, a.x[i] + arm_i * nx, a.y[i] + arm_i * ny, on);
      const double fraction =
        on ? overlap / std::min(a.radius[i], a.radius[j]) : 0.0;
      return fraction;
    };
    return simd_max_over(n_pairs, n_pairs > parallel_threshold, pair);
  }


  template <typename Normal, typename Damping, typename Tangential>
  double
  System::disk_pair_forces(const double dt_spring)
  {
    return material_list.size() == 1 ?
             disk_pair_loop<Normal, Damping, Tangential, true>(dt_spring) :
             disk_pair_loop<Normal, Damping, Tangential, false>(dt_spring);
  }


  template <typename Normal,
            typename Damping,
            typename Tangential,
            bool one_material>
  double
  System::tracked_pair_loop(const double dt_spring)
  {
    // The pairs with an ellipse whose warm normal needs at most the tracking
    // step (track_warm_normal, §2.2), or still separates them, or whose
    // bounding circles are apart: most pairs of a specimen in every step.
    // Like disk_pair_loop, every pair runs the same arithmetic and selects
    // its result; a pair that needs the full solve is flagged in
    // `shape_slow` and left to shape_pair_loop (its history and normal
    // untouched here). A disk takes part as an ellipse with a = b = r.
    const PairArrays  a           = pair_arrays();
    const std::size_t first_shape = n_disk_pairs;
    const std::size_t n_shape     = pair_i.size() - first_shape;
    std::uint8_t     *slow        = shape_slow.data();
    // One pair; always inlined, or the loop stays scalar.
    const auto pair = [a, slow, first_shape, dt_spring](const std::size_t q)
      __attribute__((always_inline))
    {
      const std::size_t   p     = first_shape + q;
      const std::uint32_t i     = a.pi[p];
      const std::uint32_t j     = a.pj[p];
      const double        dx    = a.x[j] - a.x[i];
      const double        dy    = a.y[j] - a.y[i];
      const double        reach = a.radius[i] + a.radius[j];
      const bool          apart = dx * dx + dy * dy >= reach * reach;
      // The warm normal: zero for a new contact, of length 2 a separating
      // axis from a cold start (pair_geometry's conventions).
      const double        warm_x    = a.normal[p].x;
      const double        warm_y    = a.normal[p].y;
      const double        length_sq = warm_x * warm_x + warm_y * warm_y;
      const bool          has_warm  = length_sq > 0.0;
      const bool          axis_only = length_sq > 2.0;
      const double        scale     = axis_only ? 0.5 : 1.0;
      const double        nx0       = has_warm ? scale * warm_x : 1.0;
      const double        ny0       = has_warm ? scale * warm_y : 0.0;
      const TrackedNormal tn        = track_warm_normal(
        nx0,
        ny0,
        dx,
        dy,
        {a.semi_major[i], a.semi_minor[i], a.axis_x[i], a.axis_y[i]},
        {a.semi_major[j], a.semi_minor[j], a.axis_x[j], a.axis_y[j]});
      const double smaller_minor = std::min(a.semi_minor[i], a.semi_minor[j]);
      const double smallest_axis =
        std::min(smaller_minor, std::min(a.semi_major[i], a.semi_major[j]));
      // Two circles take disk_disk_contact in the full solve, exactly.
      // (`&` and `|`: the comparisons all run, as in track_warm_normal.)
      const bool round = (a.semi_major[i] == a.semi_minor[i]) &
                         (a.semi_major[j] == a.semi_minor[j]);
      const bool solvable  = !apart & !round & has_warm;
      const bool separated = solvable & tn.separated;
      const bool shallow   = tn.overlap <= max_relative_overlap * smallest_axis;
      const bool tracked   = solvable & !axis_only & tn.tracked & shallow;
      const bool fast      = apart | separated | tracked;
      const bool on        = tracked & (tn.overlap > 0.0);
      // A pair not in contact evaluates the laws at harmless values.
      const double       overlap      = on ? tn.overlap : 0.5 * smaller_minor;
      const double       nx           = on ? tn.normal_x : 1.0;
      const double       ny           = on ? tn.normal_y : 0.0;
      const double       rix          = on ? tn.offset_x : 0.0;
      const double       riy          = on ? tn.offset_y : 0.0;
      double             displacement = a.displacement[p];
      const PairResponse r =
        a.template respond<Normal, Damping, Tangential, one_material>(
          i,
          j,
          on,
          overlap,
          tn.radius_a,
          tn.radius_b,
          nx,
          ny,
          rix,
          riy,
          rix - dx,
          riy - dy,
          dt_spring,
          displacement);
      a.store(p, r, a.x[i] + rix, a.y[i] + riy, on);
      a.displacement[p] = fast ? displacement : a.displacement[p];
      // Kept: apart (the warm normal stays); separated (the unit normal);
      // tracked (the turned normal); slow (untouched here).
      a.normal[p].x = tracked ? tn.normal_x : separated ? nx0 : warm_x;
      a.normal[p].y = tracked ? tn.normal_y : separated ? ny0 : warm_y;
      slow[q]       = fast ? 0 : 1;
      return on ? tn.overlap / smaller_minor : 0.0;
    };
    return simd_max_over(n_shape, n_shape > parallel_threshold, pair);
  }


  template <typename Normal, typename Damping, typename Tangential>
  double
  System::shape_pair_loop(const double dt_spring)
  {
    // The pairs with an ellipse that tracked_pair_loop left: new contacts,
    // fast turns, cold starts. The full common-normal solve (§2.2), then the
    // laws; few pairs per step.
    const PairArrays  a           = pair_arrays();
    const std::size_t first_shape = n_disk_pairs;
    const std::size_t n_shape     = pair_i.size() - first_shape;
    slow_pairs.clear();
    for (std::size_t q = 0; q < n_shape; ++q)
      if (shape_slow[q])
        slow_pairs.push_back(static_cast<std::uint32_t>(first_shape + q));

    const ParticleStore &s      = store;
    const std::size_t    n_slow = slow_pairs.size();
    if (n_slow == 0)
      return 0.0;
    std::size_t too_deep_pair = pair_i.size();
    const auto  solve         = [&](const std::size_t k) {
      const std::size_t   p = slow_pairs[k];
      const std::uint32_t i = a.pi[p];
      const std::uint32_t j = a.pj[p];
      ContactGeometry     g;
      bool                deep = false;
      const bool          on   = pair_geometry(p, g, pair_normal[p], deep);
      if (deep)
        {
#pragma omp critical(dem_too_deep)
          too_deep_pair = std::min<std::size_t>(too_deep_pair, p);
        }
      if (!on)
        {
          // Finite values for the laws, whose result is discarded.
          g.normal   = {1.0, 0.0};
          g.overlap  = 0.5 * s.semi_minor[i];
          g.point    = s.position(i);
          g.radius_a = s.radius[i];
          g.radius_b = s.radius[j];
        }
      const PairResponse r =
        a.template respond<Normal, Damping, Tangential, false>(
          i,
          j,
          on,
          g.overlap,
          g.radius_a,
          g.radius_b,
          g.normal.x,
          g.normal.y,
          g.point.x - a.x[i],
          g.point.y - a.y[i],
          g.point.x - a.x[j],
          g.point.y - a.y[j],
          dt_spring,
          a.displacement[p]);
      a.store(p, r, g.point.x, g.point.y, on);
      return on ? g.overlap / std::min(a.semi_minor[i], a.semi_minor[j]) : 0.0;
    };
    const double max_fraction =
      max_over(n_slow, n_slow > parallel_threshold, solve);
    if (too_deep_pair < pair_i.size())
      fail_too_deep(too_deep_pair, false);
    return max_fraction;
  }


  template <typename Normal, typename Damping, typename Tangential>
  double
  System::shape_pair_forces(const double dt_spring)
  {
    shape_slow.resize(pair_i.size() - n_disk_pairs);
    if (shape_slow.empty())
      {
        slow_pairs.clear();
        return 0.0; // no pair with an ellipse: no OpenMP region either
      }
    const double tracked =
      material_list.size() == 1 ?
        tracked_pair_loop<Normal, Damping, Tangential, true>(dt_spring) :
        tracked_pair_loop<Normal, Damping, Tangential, false>(dt_spring);
    return std::max(tracked,
                    shape_pair_loop<Normal, Damping, Tangential>(dt_spring));
  }


  template <typename Normal, typename Damping, typename Tangential>
  void
  System::compute_forces(const double dt_spring)
  {
    ParticleStore &s = store;

    // Particle pairs (§2.3–2.4): every pair writes the force on j and both
    // torques into its own slots; the sums per particle follow in pair
    // order, so the result does not depend on the thread count. Disk pairs
    // take the vectorised kernel; pairs with an ellipse the vectorised
    // tracking step, or else the full common-normal solve.
    double max_fraction =
      std::max(disk_pair_forces<Normal, Damping, Tangential>(dt_spring),
               shape_pair_forces<Normal, Damping, Tangential>(dt_spring));

    // Both shares per particle: its own pairs, then those where it is the
    // second member, each in pair order.
    const std::size_t n      = s.size();
    const auto        gather = [&](const std::size_t k) {
      double     fx = 0, fy = 0, torque = 0;
      const auto add_own = [&](const std::uint32_t begin,
                               const std::uint32_t end) {
        for (std::uint32_t p = begin; p < end; ++p)
          {
            fx -= pair_fx[p];
            fy -= pair_fy[p];
            torque += pair_torque_i[p];
          }
      };
      add_own(pair_start[k], pair_start[k + 1]);
      add_own(shape_pair_start[k], shape_pair_start[k + 1]);
      for (std::uint32_t e = j_pair_start[k]; e < j_pair_start[k + 1]; ++e)
        {
          const std::uint32_t p = j_pairs[e];
          fx += pair_fx[p];
          fy += pair_fy[p];
          torque += pair_torque_j[p];
        }
      s.fx[k]     = fx;
      s.fy[k]     = fy;
      s.torque[k] = torque;
    };
    for_each_index(n, n > parallel_threshold, gather);

    // Particle–wall contacts, in candidate order (few, serial).
    for (Wall &wall : wall_list)
      {
        wall.force = {};
        std::fill(wall.segment_forces.begin(),
                  wall.segment_forces.end(),
                  Vec2{});
        wall.contact_stiffness = 0;
        wall.n_contacts        = 0;
        wall.contacts.clear();
      }
    // The contact laws per candidate (in parallel: each writes only its
    // own slots), then the sums on particles and walls in candidate order,
    // so the result does not depend on the thread count.
    const std::size_t n_wall_pairs  = wall_pair_particle.size();
    std::size_t       too_deep_wall = n_wall_pairs;
    const auto        wall_contact  = [&](const std::size_t c) {
      const std::uint32_t i    = wall_pair_particle[c];
      const std::uint32_t w    = wall_pair_wall[c];
      const std::uint32_t k    = wall_pair_segment[c];
      const Wall         &wall = wall_list[w];
      ContactGeometry     g;
      double              t;
      bool                deep = false;
      double              share;
      const bool          touching =
        wall_geometry(i, wall, k, g, t, wall_pair_normal[c], deep, share);
      if (deep)
        {
#pragma omp critical(dem_too_deep_wall)
          too_deep_wall = std::min(too_deep_wall, c);
        }
      if (!touching)
        {
          wall_pair_touching[c]     = 0;
          wall_pair_displacement[c] = 0;
          wall_pair_fx[c]           = 0;
          wall_pair_fy[c]           = 0;
          return 0.0;
        }
      wall_pair_touching[c]    = 1;
      const PairProperties &pp = wall_properties(i, w);
      const NormalResponse  nr =
        Normal::evaluate(g.overlap, g.radius_a, g.radius_b, pp);
      const double m   = s.mass[i];
      const Vec2   r_i = g.point - s.position(i);
      const Vec2   v_p = {s.vx[i] - s.omega[i] * r_i.y,
                          s.vy[i] + s.omega[i] * r_i.x};
      const Vec2   v_w = (1.0 - t) * wall.velocities[k] +
                       t * wall.velocities[(k + 1) % wall.points.size()];
      const Vec2   v_rel = v_w - v_p;
      const Vec2   tt    = perp(g.normal);
      const double v_n   = dot(v_rel, g.normal);
      const double v_t   = dot(v_rel, tt);
      const double c_n   = Damping::coefficient(nr.stiffness, m, pp);
      double       f_n   = nr.force - c_n * v_n;
      f_n                = f_n > 0 ? f_n : 0.0;
      double f_t         = 0;
      if (wall.tangential && pp.friction > 0)
        f_t = Tangential::force(wall_pair_displacement[c],
                                v_t,
                                dt_spring,
                                f_n,
                                nr.stiffness,
                                c_n,
                                pp);
      else
        wall_pair_displacement[c] = 0;
      // On the wall; a contact shared by two segments at a vertex
      // (wall_geometry) counts with its share on each.
      const Vec2 f           = share * (f_n * g.normal + f_t * tt);
      wall_pair_fx[c]        = -f.x;
      wall_pair_fy[c]        = -f.y;
      wall_pair_px[c]        = g.point.x;
      wall_pair_py[c]        = g.point.y;
      wall_pair_t[c]         = t;
      wall_pair_stiffness[c] = share * nr.stiffness;
      return g.overlap / s.semi_minor[i];
    };
    max_fraction = std::max(max_fraction,
                            max_over(n_wall_pairs,
                                     n_wall_pairs > wall_parallel_threshold,
                                     wall_contact));
    if (too_deep_wall < n_wall_pairs)
      fail_too_deep(too_deep_wall, true);

    for (std::size_t c = 0; c < n_wall_pairs; ++c)
      if (wall_pair_touching[c])
        {
          const std::uint32_t i     = wall_pair_particle[c];
          const std::uint32_t k     = wall_pair_segment[c];
          Wall               &wall  = wall_list[wall_pair_wall[c]];
          const Vec2          f     = {-wall_pair_fx[c], -wall_pair_fy[c]};
          const Vec2          point = {wall_pair_px[c], wall_pair_py[c]};
          s.fx[i] -= f.x;
          s.fy[i] -= f.y;
          s.torque[i] -= cross(point - s.position(i), f);
          wall.force += f;
          wall.segment_forces[k] += f;
          wall.contact_stiffness += wall_pair_stiffness[c];
          ++wall.n_contacts;
          if (wall.record_contacts)
            wall.contacts.push_back({k, wall_pair_t[c], point, f, s.id[i]});
        }
    max_overlap_fraction = max_fraction;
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


  void
  System::sort_spatially(const std::vector<std::uint32_t> &cell_of_particle,
                         const std::size_t                 n_cells)
  {
    // Counting sort by cell: particles of one cell become contiguous, so
    // the pair loop walks memory in order.
    std::vector<std::uint32_t> start(n_cells + 1, 0);
    for (const std::uint32_t c : cell_of_particle)
      ++start[c + 1];
    std::partial_sum(start.begin(), start.end(), start.begin());
    std::vector<std::uint32_t> new_to_old(store.size());
    for (std::uint32_t i = 0; i < store.size(); ++i)
      new_to_old[start[cell_of_particle[i]]++] = i;
    store.permute(new_to_old);
  }


  void
  System::rebuild_neighbors()
  {
    const std::size_t n = store.size();

    // 1. The history of touching contacts, keyed by persistent ids; the
    //    stored normal angle is made to point from the lower id.
    std::vector<SavedHistory> saved;
    for (std::size_t p = 0; p < pair_i.size(); ++p)
      if (pair_touching[p])
        {
          const std::uint32_t a = store.id[pair_i[p]];
          const std::uint32_t b = store.id[pair_j[p]];
          saved.push_back({pair_key(a, b),
                           pair_displacement[p],
                           a > b ? -pair_normal[p] : pair_normal[p]});
        }
    std::sort(saved.begin(), saved.end());
    std::vector<SavedHistory> saved_walls;
    for (std::size_t c = 0; c < wall_pair_particle.size(); ++c)
      if (wall_pair_touching[c])
        saved_walls.push_back({wall_pair_key(store.id[wall_pair_particle[c]],
                                             wall_pair_wall[c],
                                             wall_pair_segment[c]),
                               wall_pair_displacement[c],
                               wall_pair_normal[c]});
    std::sort(saved_walls.begin(), saved_walls.end());

    // 2. The cell grid over the particles' bounding box; a cell holds the
    //    largest interaction distance. Its size is capped at ~4N cells.
    double x_min = infinity, y_min = infinity;
    double x_max = -infinity, y_max = -infinity, r_max = 0;
    for (std::size_t i = 0; i < n; ++i)
      {
        x_min = std::min(x_min, store.x[i]);
        x_max = std::max(x_max, store.x[i]);
        y_min = std::min(y_min, store.y[i]);
        y_max = std::max(y_max, store.y[i]);
        r_max = std::max(r_max, store.radius[i]);
      }
    // At most ~4N cells, counted in double so that a particle far away
    // cannot overflow the cell count.
    double       cell      = 2.0 * r_max + skin;
    const double extent_x  = x_max - x_min;
    const double extent_y  = y_max - y_min;
    const double max_cells = 4.0 * static_cast<double>(n) + 64.0;
    if (!std::isfinite(extent_x) || !std::isfinite(extent_y))
      throw Error("particle positions are not finite (an unstable run?)");
    auto cells_of = [&](const double size) {
      return (std::floor(extent_x / size) + 1.0) *
             (std::floor(extent_y / size) + 1.0);
    };
    if (cells_of(cell) > max_cells)
      cell *= std::sqrt(cells_of(cell) / max_cells);
    while (cells_of(cell) > max_cells)
      cell *= 1.1;
    auto dims = [&](const double size) {
      return std::pair<std::size_t, std::size_t>{
        static_cast<std::size_t>(extent_x / size) + 1,
        static_cast<std::size_t>(extent_y / size) + 1};
    };
    const auto [nx, ny]        = dims(cell);
    const std::size_t n_cells  = nx * ny;
    const double      inv_cell = 1.0 / cell;
    auto              cell_x   = [&](const double x) {
      return std::min(static_cast<std::size_t>((x - x_min) * inv_cell), nx - 1);
    };
    auto cell_y = [&](const double y) {
      return std::min(static_cast<std::size_t>((y - y_min) * inv_cell), ny - 1);
    };
    std::vector<std::uint32_t> cell_of(n);
    for (std::size_t i = 0; i < n; ++i)
      cell_of[i] = static_cast<std::uint32_t>(cell_x(store.x[i]) +
                                              nx * cell_y(store.y[i]));

    if (params.sort_interval > 0 && n_rebuilds_ % params.sort_interval == 0)
      {
        // Sorted with the cell index across the shorter side of the grid
        // varying fastest: neighbouring lines of cells then lie about
        // min(nx, ny) cells apart in memory (a slab of 10^6 particles
        // would otherwise put rows ~10^4 particles apart).
        if (nx > ny)
          {
            std::vector<std::uint32_t> key(n);
            for (std::size_t i = 0; i < n; ++i)
              key[i] = static_cast<std::uint32_t>(cell_of[i] / nx +
                                                  ny * (cell_of[i] % nx));
            sort_spatially(key, n_cells);
            for (std::size_t i = 0; i < n; ++i)
              cell_of[i] = static_cast<std::uint32_t>(cell_x(store.x[i]) +
                                                      nx * cell_y(store.y[i]));
          }
        else
          {
            sort_spatially(cell_of, n_cells);
            std::sort(cell_of.begin(), cell_of.end());
          }
      }
    ++n_rebuilds_;

    std::vector<std::uint32_t> cell_start(n_cells + 1, 0);
    for (const std::uint32_t c : cell_of)
      ++cell_start[c + 1];
    std::partial_sum(cell_start.begin(), cell_start.end(), cell_start.begin());
    std::vector<std::uint32_t> cell_list(n);
    {
      std::vector<std::uint32_t> fill(cell_start.begin(), cell_start.end() - 1);
      for (std::uint32_t i = 0; i < n; ++i)
        cell_list[fill[cell_of[i]]++] = i;
    }

    // 3. Candidate pairs: own cell (j > i) and four forward cells, in a
    //    count pass and a fill pass so the order is thread-independent.
    static constexpr int forward[4][2] = {{1, 0}, {-1, 1}, {0, 1}, {1, 1}};
    auto                 visit = [&](const std::uint32_t i, auto &&emit) {
      const std::size_t cx = cell_of[i] % nx;
      const std::size_t cy = cell_of[i] / nx;
      const double      xi = store.x[i], yi = store.y[i];
      const double      ri    = store.radius[i] + skin;
      auto              check = [&](const std::uint32_t j) {
        const double dx  = store.x[j] - xi;
        const double dy  = store.y[j] - yi;
        const double cut = ri + store.radius[j];
        if (dx * dx + dy * dy < cut * cut)
          emit(j);
      };
      const std::size_t c = cell_of[i];
      for (std::uint32_t k = cell_start[c]; k < cell_start[c + 1]; ++k)
        if (cell_list[k] > i)
          check(cell_list[k]);
      for (const auto &o : forward)
        {
          const long qx = static_cast<long>(cx) + o[0];
          const long qy = static_cast<long>(cy) + o[1];
          if (qx < 0 || qx >= static_cast<long>(nx) ||
              qy >= static_cast<long>(ny))
            continue;
          const std::size_t q =
            static_cast<std::size_t>(qx) + nx * static_cast<std::size_t>(qy);
          for (std::uint32_t k = cell_start[q]; k < cell_start[q + 1]; ++k)
            check(cell_list[k]);
        }
    };
    std::vector<std::uint32_t> count(n + 1, 0);
#pragma omp parallel for schedule(dynamic, 512) if (n > parallel_threshold)
    for (std::size_t i = 0; i < n; ++i)
      {
        std::uint32_t found = 0;
        visit(static_cast<std::uint32_t>(i), [&](std::uint32_t) { ++found; });
        count[i + 1] = found;
      }
    std::partial_sum(count.begin(), count.end(), count.begin());
    const std::size_t n_pairs = count[n];
    pair_i.resize(n_pairs);
    pair_j.resize(n_pairs);
#pragma omp parallel for schedule(dynamic, 512) if (n > parallel_threshold)
    for (std::size_t i = 0; i < n; ++i)
      {
        std::uint32_t slot = count[i];
        visit(static_cast<std::uint32_t>(i), [&](const std::uint32_t j) {
          pair_i[slot] = static_cast<std::uint32_t>(i);
          pair_j[slot] = j;
          ++slot;
        });
      }

    // 4. History transfer.
    pair_displacement.assign(n_pairs, 0.0);
    pair_normal.assign(n_pairs, Vec2{});
    pair_touching.assign(n_pairs, 0);
    pair_fx.assign(n_pairs, 0.0);
    pair_fy.assign(n_pairs, 0.0);
    pair_torque_j.assign(n_pairs, 0.0);
    pair_point.assign(n_pairs, Vec2{});
    if (!saved.empty())
      {
#pragma omp parallel for schedule(static) if (n_pairs > parallel_threshold)
        for (std::size_t p = 0; p < n_pairs; ++p)
          {
            const std::uint32_t a = store.id[pair_i[p]];
            const std::uint32_t b = store.id[pair_j[p]];
            if (const SavedHistory *h = find_history(saved, pair_key(a, b)))
              {
                pair_displacement[p] = h->displacement;
                pair_normal[p]       = a > b ? -h->normal : h->normal;
                pair_touching[p]     = 1;
              }
          }
      }
    build_pair_index();

    // 5. Candidate particle–segment pairs: segments binned into the cells
    //    their inflated bounding boxes cover.
    const double               reach = r_max + skin;
    std::vector<std::uint32_t> segment_cell_count(n_cells + 1, 0);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> binned; // (w, k)
    std::vector<std::uint32_t>                           binned_cell;
    for (std::uint32_t w = 0; w < wall_list.size(); ++w)
      for (std::uint32_t k = 0; k < wall_list[w].n_segments(); ++k)
        {
          const Vec2   a    = wall_list[w].segment_start(k);
          const Vec2   b    = wall_list[w].segment_end(k);
          const double lo_x = std::min(a.x, b.x) - reach;
          const double hi_x = std::max(a.x, b.x) + reach;
          const double lo_y = std::min(a.y, b.y) - reach;
          const double hi_y = std::max(a.y, b.y) + reach;
          if (hi_x < x_min || lo_x > x_max || hi_y < y_min || lo_y > y_max)
            continue;
          for (std::size_t qy = cell_y(std::max(lo_y, y_min));
               qy <= cell_y(std::min(hi_y, y_max));
               ++qy)
            for (std::size_t qx = cell_x(std::max(lo_x, x_min));
                 qx <= cell_x(std::min(hi_x, x_max));
                 ++qx)
              {
                binned.emplace_back(w, k);
                binned_cell.push_back(static_cast<std::uint32_t>(qx + nx * qy));
                ++segment_cell_count[qx + nx * qy + 1];
              }
        }
    std::partial_sum(segment_cell_count.begin(),
                     segment_cell_count.end(),
                     segment_cell_count.begin());
    std::vector<std::pair<std::uint32_t, std::uint32_t>> cell_segments(
      binned.size());
    {
      std::vector<std::uint32_t> fill(segment_cell_count.begin(),
                                      segment_cell_count.end() - 1);
      for (std::size_t e = 0; e < binned.size(); ++e)
        cell_segments[fill[binned_cell[e]]++] = binned[e];
    }
    auto visit_walls = [&](const std::uint32_t i, auto &&emit) {
      const std::uint32_t c   = cell_of[i];
      const Vec2          ci  = store.position(i);
      const double        cut = store.radius[i] + skin;
      for (std::uint32_t e = segment_cell_count[c];
           e < segment_cell_count[c + 1];
           ++e)
        {
          const auto [w, k] = cell_segments[e];
          if (point_segment_distance_sq(ci,
                                        wall_list[w].segment_start(k),
                                        wall_list[w].segment_end(k)) <
              cut * cut)
            emit(w, k);
        }
    };
    std::vector<std::uint32_t> wall_count(n + 1, 0);
    if (!cell_segments.empty())
      {
#pragma omp parallel for schedule(dynamic, 512) if (n > parallel_threshold)
        for (std::size_t i = 0; i < n; ++i)
          {
            std::uint32_t found = 0;
            visit_walls(static_cast<std::uint32_t>(i),
                        [&](std::uint32_t, std::uint32_t) { ++found; });
            wall_count[i + 1] = found;
          }
      }
    std::partial_sum(wall_count.begin(), wall_count.end(), wall_count.begin());
    const std::size_t n_wall_pairs = wall_count[n];
    wall_pair_particle.resize(n_wall_pairs);
    wall_pair_wall.resize(n_wall_pairs);
    wall_pair_segment.resize(n_wall_pairs);
    if (n_wall_pairs > 0)
      {
#pragma omp parallel for schedule(dynamic, 512) if (n > parallel_threshold)
        for (std::size_t i = 0; i < n; ++i)
          {
            std::uint32_t slot = wall_count[i];
            visit_walls(static_cast<std::uint32_t>(i),
                        [&](const std::uint32_t w, const std::uint32_t k) {
                          wall_pair_particle[slot] =
                            static_cast<std::uint32_t>(i);
                          wall_pair_wall[slot]    = w;
                          wall_pair_segment[slot] = k;
                          ++slot;
                        });
          }
      }
    wall_pair_displacement.assign(n_wall_pairs, 0.0);
    wall_pair_normal.assign(n_wall_pairs, Vec2{});
    wall_pair_touching.assign(n_wall_pairs, 0);
    wall_pair_fx.assign(n_wall_pairs, 0.0);
    wall_pair_fy.assign(n_wall_pairs, 0.0);
    wall_pair_px.assign(n_wall_pairs, 0.0);
    wall_pair_py.assign(n_wall_pairs, 0.0);
    wall_pair_t.assign(n_wall_pairs, 0.0);
    wall_pair_stiffness.assign(n_wall_pairs, 0.0);
    for (std::size_t c = 0; c < n_wall_pairs; ++c)
      if (const SavedHistory *h =
            find_history(saved_walls,
                         wall_pair_key(store.id[wall_pair_particle[c]],
                                       wall_pair_wall[c],
                                       wall_pair_segment[c])))
        {
          wall_pair_displacement[c] = h->displacement;
          wall_pair_normal[c]       = h->normal;
          wall_pair_touching[c]     = 1;
        }

    // 6. Reference positions for the skin criterion.
    reference_x         = store.x;
    reference_y         = store.y;
    max_displacement_sq = 0;
    wall_reference_points.resize(wall_list.size());
    for (std::size_t w = 0; w < wall_list.size(); ++w)
      wall_reference_points[w] = wall_list[w].points;
  }


  void
  System::build_pair_index()
  {
    // The disk pairs first, then the pairs with an ellipse, each block in
    // the order of the pairs' first members, so each kernel runs over a
    // contiguous range: [0, n_disk_pairs) and [n_disk_pairs, n_pairs).
    // Particle i's own pairs are
    // [pair_start[i], pair_start[i+1]) in the first block and
    // [shape_pair_start[i], shape_pair_start[i+1]) in the second. j_pairs
    // lists, per particle, the pairs in which it is the second member.
    const std::size_t n            = store.size();
    const std::size_t n_pairs      = pair_i.size();
    const auto        is_disk_pair = [&](const std::size_t p) {
      return store.shape[pair_i[p]] == Shape::disk &&
             store.shape[pair_j[p]] == Shape::disk;
    };
    // Sorted by (block, first member), stably; a rebuild's pairs are
    // already in first-member order, a restored state's may be in any.
    const auto key = [&](const std::size_t p) {
      return std::make_pair(!is_disk_pair(p), pair_i[p]);
    };
    bool sorted = true;
    for (std::size_t p = 1; p < n_pairs && sorted; ++p)
      sorted = !(key(p) < key(p - 1));
    if (!sorted)
      {
        std::vector<std::uint32_t> order(n_pairs);
        std::iota(order.begin(), order.end(), 0u);
        std::stable_sort(order.begin(),
                         order.end(),
                         [&](const std::uint32_t a, const std::uint32_t b) {
                           return key(a) < key(b);
                         });
        const auto permuted = [&](auto &values) {
          std::remove_reference_t<decltype(values)> result(values.size());
          for (std::size_t k = 0; k < order.size(); ++k)
            result[k] = values[order[k]];
          values.swap(result);
        };
        permuted(pair_i);
        permuted(pair_j);
        permuted(pair_displacement);
        permuted(pair_normal);
        permuted(pair_touching);
      }
    n_disk_pairs = 0;
    while (n_disk_pairs < n_pairs && is_disk_pair(n_disk_pairs))
      ++n_disk_pairs;

    pair_start.assign(n + 1, 0);
    shape_pair_start.assign(n + 1, 0);
    j_pair_start.assign(n + 1, 0);
    for (std::size_t p = 0; p < n_pairs; ++p)
      {
        ++(p < n_disk_pairs ? pair_start : shape_pair_start)[pair_i[p] + 1];
        ++j_pair_start[pair_j[p] + 1];
      }
    std::partial_sum(pair_start.begin(), pair_start.end(), pair_start.begin());
    shape_pair_start[0] = n_disk_pairs;
    std::partial_sum(shape_pair_start.begin(),
                     shape_pair_start.end(),
                     shape_pair_start.begin());
    std::partial_sum(j_pair_start.begin(),
                     j_pair_start.end(),
                     j_pair_start.begin());
    j_pairs.resize(n_pairs);
    std::vector<std::uint32_t> fill(j_pair_start.begin(),
                                    j_pair_start.end() - 1);
    for (std::uint32_t p = 0; p < n_pairs; ++p)
      j_pairs[fill[pair_j[p]]++] = p;
    pair_torque_i.assign(n_pairs, 0.0);
  }


  void
  System::refresh()
  {
    rebuild_neighbors();
    (this->*force_function)(0.0);
  }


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
