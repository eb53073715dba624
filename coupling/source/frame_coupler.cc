#include <coupling/frame_coupler.h>
#include <dem/contact_law.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

namespace coupling
{
  namespace
  {
    /// The nodes of a face polyline a point is tied to and their weights
    /// (fem::PointInterpolation).
    struct NodeWeights
    {
      unsigned int                n = 0;
      std::array<unsigned int, 8> node{};
      std::array<double, 8>       weight{};
    };
    dem::Vec2
    to_vec(const std::array<double, 2> &a)
    {
      return {a[0], a[1]};
    }

    /// Lagrange basis polynomial a over the nodes ξ_0..ξ_p, at ξ (the face
    /// shape functions of fem::face_coordinate()).
    double
    lagrange(const std::vector<double> &nodes,
             const unsigned int         a,
             const double               xi)
    {
      double value = 1.;
      for (unsigned int b = 0; b < nodes.size(); ++b)
        if (b != a)
          value *= (xi - nodes[b]) / (nodes[a] - nodes[b]);
      return value;
    }

    NodeWeights
    node_weights(const fem::FramePolyline     &polyline,
                 const unsigned int            segment,
                 const double                  t,
                 const fem::PointInterpolation interpolation)
    {
      NodeWeights w;
      if (interpolation == fem::PointInterpolation::segment)
        {
          w.n         = 2;
          w.node[0]   = segment;
          w.node[1]   = segment + 1;
          w.weight[0] = 1. - t;
          w.weight[1] = t;
          return w;
        }
      const unsigned int        p  = polyline.degree;
      const fem::FaceCoordinate fc = fem::face_coordinate(polyline, segment, t);
      if (p + 1 > w.node.size())
        throw std::invalid_argument("coupling: face degree too high");
      w.n = p + 1;
      for (unsigned int a = 0; a <= p; ++a)
        {
          w.node[a]   = fc.element * p + a;
          w.weight[a] = lagrange(polyline.element_coordinates, a, fc.xi);
        }
      return w;
    }
  } // namespace



  class FrameCoupler::Impl
  {
  public:
    Impl(const fem::FrameParameters &frame_parameters,
         const CouplingParameters   &parameters,
         MPI_Comm                    mpi_communicator);

    /// The face polylines' positions now.
    std::vector<dem::Vec2>
    positions(const unsigned int face) const;

    void
    start_window(const dem::System &system);

    /// @p last_sub_steps: m of the window that just ended.
    void
    add_contact_springs(const dem::System &system, unsigned int last_sub_steps);

    const dem::Wall &
    wall(const dem::System &system, const unsigned int face) const
    {
      return system.walls().at(parameters.first_wall + face);
    }

    fem::FrameParameters          frame_parameters;
    CouplingParameters            parameters;
    MPI_Comm                      mpi_communicator;
    fem::ElasticFrame             frame;
    std::function<double(double)> top_displacement;

    /// Per face: degree, ξ_j and reference positions of the support points.
    std::array<fem::FramePolyline, 4> polylines;

    std::array<std::vector<dem::Vec2>, 4> window_start, window_end;
    std::array<std::vector<dem::Vec2>, 4> window_velocity;
    std::array<std::vector<dem::Vec2>, 4> pending_loads;
    std::array<std::vector<dem::Vec2>, 4> vertex_forces, new_vertex_forces;
    /// Particle positions (by id) at the start of the previous window, for
    /// the grains' mean velocity over it.
    std::vector<dem::Vec2> window_start_particles;
    /// Their low-pass filtered velocity (by id).
    std::vector<dem::Vec2> filtered_velocity;
    unsigned int           sub_step = 0;
    /// m from the next window on (set_sub_steps(); 0: no change).
    unsigned int          next_sub_steps = 0;
    unsigned long         n_windows      = 0;
    double                dem_time_step  = 0;
    double                boundary_work  = 0;
    std::array<double, 4> face_work{};
    CouplingTimings       timings;
  };

  namespace
  {
    using Clock = std::chrono::steady_clock;

    double
    seconds(const Clock::time_point &from, const Clock::time_point &to)
    {
      return std::chrono::duration<double>(to - from).count();
    }
  } // namespace



  FrameCoupler::Impl::Impl(const fem::FrameParameters &frame_parameters,
                           const CouplingParameters   &parameters,
                           MPI_Comm                    mpi_communicator)
    : frame_parameters(frame_parameters)
    , parameters(parameters)
    , mpi_communicator(mpi_communicator)
    , frame(
        [&] {
          // The FE load of a window is the mean force over it (§2.8).
          fem::FrameParameters p = frame_parameters;
          p.load_timing          = fem::LoadTiming::step_mean;
          return p;
        }(),
        mpi_communicator)
  {
    if (parameters.sub_steps < 1)
      throw std::invalid_argument(
        "coupling::FrameCoupler: sub_steps (m) must be >= 1");
    for (unsigned int f = 0; f < 4; ++f)
      {
        polylines[f]        = frame.inner_face_polyline(frame_faces[f]);
        const std::size_t n = polylines[f].positions.size();
        window_start[f]     = positions(f);
        window_end[f]       = window_start[f];
        window_velocity[f].assign(n, dem::Vec2{});
        pending_loads[f].assign(n, dem::Vec2{});
        vertex_forces[f].assign(n, dem::Vec2{});
        new_vertex_forces[f].assign(n, dem::Vec2{});
      }
  }



  std::vector<dem::Vec2>
  FrameCoupler::Impl::positions(const unsigned int face) const
  {
    const fem::FramePolyline p = frame.inner_face_polyline(frame_faces[face]);
    std::vector<dem::Vec2>   x(p.positions.size());
    for (std::size_t a = 0; a < x.size(); ++a)
      x[a] = to_vec(p.positions[a]);
    return x;
  }



  // §2.8 step 3 first: the frame advances over the window with the loads
  // of the previous window, then the DEM sub-steps interpolate.
  void
  FrameCoupler::Impl::start_window(const dem::System &system)
  {
    const double dt = system.time_step();
    if (dem_time_step == 0)
      dem_time_step = dt;
    else if (dt != dem_time_step)
      throw std::logic_error("coupling::FrameCoupler: the DEM time step "
                             "changed during the run");
    // The loads pending are the last window's, of its m; a new m
    // (set_sub_steps()) starts with this window.
    const unsigned int last_sub_steps = parameters.sub_steps;
    if (next_sub_steps > 0)
      {
        parameters.sub_steps = next_sub_steps;
        next_sub_steps       = 0;
      }
    const double window = parameters.sub_steps * dt;

    if (frame.top_control() == fem::TopControl::displacement &&
        top_displacement)
      frame.set_top_displacement(top_displacement(system.time() + window));

    const Clock::time_point assembly_start = Clock::now();
    // Window-averaged consistent nodal loads. A node's load enters at the
    // start (t = 0) of the segment beginning there (the last node: the end
    // of the last segment), where the shape functions are 1 and 0.
    frame.clear_point_loads();
    const double inverse_m = 1. / last_sub_steps;
    for (unsigned int f = 0; f < 4; ++f)
      {
        const unsigned int n_segments = polylines[f].n_segments();
        for (unsigned int a = 0; a < pending_loads[f].size(); ++a)
          {
            const dem::Vec2 load = pending_loads[f][a];
            if (load.x == 0. && load.y == 0.)
              continue;
            const bool last = a == n_segments;
            frame.add_point_load(frame_faces[f],
                                 last ? a - 1 : a,
                                 last ? 1. : 0.,
                                 {{inverse_m * load.x, inverse_m * load.y}});
          }
        std::fill(pending_loads[f].begin(),
                  pending_loads[f].end(),
                  dem::Vec2{});
      }

    frame.clear_point_springs();
    if (parameters.implicit_contacts)
      {
        add_contact_springs(system, last_sub_steps);
        // The grains' mean velocity over the next window needs where they
        // start it (only for the velocity prediction).
        if (parameters.grain_velocity_filter_time > 0)
          {
            const dem::ParticleStore &s = system.particles();
            window_start_particles.resize(s.size());
            for (std::size_t i = 0; i < s.size(); ++i)
              window_start_particles[s.id[i]] = s.position(i);
          }
      }

    for (unsigned int f = 0; f < 4; ++f)
      window_start[f] = positions(f);
    const Clock::time_point solve_start = Clock::now();
    frame.advance(window);
    ++n_windows;
    const Clock::time_point solve_end = Clock::now();
    timings.load_assembly += seconds(assembly_start, solve_start);
    timings.fe_solve += seconds(solve_start, solve_end);
    for (unsigned int f = 0; f < 4; ++f)
      {
        window_end[f] = positions(f);
        for (std::size_t a = 0; a < window_end[f].size(); ++a)
          window_velocity[f][a] =
            (1. / window) * (window_end[f][a] - window_start[f][a]);
      }
    timings.segment_update += seconds(solve_end, Clock::now());
  }



  // The contacts of the last sub-step, each as a spring k and dashpot
  // c = 2ζ sqrt(k m) along its normal n (into the grain), about a reference
  // motion: the face's mean displacement in the previous window advanced by
  // one window at its mean velocity v̄, and along n by the grain's predicted
  // approach instead (GrainMotion::ballistic). The frame then feels
  // F̄ − n [k (n·u − ū) + c (n·v − v̄)] at the window's end (doc/design.md §2.8):
  // the previous window's mean force plus its linear change with the gap
  // between face and grain. k is the wall's summed contact stiffness shared
  // equally. (About the previous window's mean displacement itself, ū lags
  // by a window, and k (n·u − ū) ≈ k T n·v acts as a dashpot kT: the
  // bouncing-gas test lost 6.1 % of its energy with it, 2.3 % with the
  // face's extrapolation alone (GrainMotion::stationary), 0.28 % with the
  // ballistic grain. The grain's window-mean velocity of the last window
  // made it gain 4.2 %, and without the cap on the unloading, 2.4 %.)
  void
  FrameCoupler::Impl::add_contact_springs(const dem::System &system,
                                          const unsigned int last_sub_steps)
  {
    const dem::ParticleStore         &s         = system.particles();
    const std::vector<std::uint32_t>  index     = s.index_by_id();
    const std::vector<dem::Material> &materials = system.materials();
    const double window = parameters.sub_steps * system.time_step();
    // The grains' velocity, low-pass filtered over the windows (the mean
    // velocity of each window into a first-order filter): the motion of
    // the specimen, without the grains' own rattling.
    const bool   have_previous = window_start_particles.size() == index.size();
    const double tau           = parameters.grain_velocity_filter_time;
    if (tau > 0)
      filtered_velocity.resize(index.size());
    if (have_previous && tau > 0)
      {
        // Over the last window, of its own m.
        const double last = last_sub_steps * system.time_step();
        const double a    = last / (last + tau);
        for (std::size_t i = 0; i < s.size(); ++i)
          {
            const dem::Vec2 mean =
              (1. / last) * (s.position(i) - window_start_particles[s.id[i]]);
            filtered_velocity[s.id[i]] +=
              a * (mean - filtered_velocity[s.id[i]]);
          }
      }
    // The window's mean force is the mean over the sub-steps' ends,
    // T_{n−1} + k Δt_DEM, k = 1 … m: the face was then on average at the
    // fraction (m+1)/(2m) of its way through the window (m of that window).
    const double lag = 0.5 * (last_sub_steps + 1.) / last_sub_steps;
    const bool   ballistic =
      tau <= 0 && parameters.grain_motion == GrainMotion::ballistic;
    const double    dem_step = system.time_step();
    const dem::Vec2 gravity  = system.parameters().gravity;
    for (unsigned int f = 0; f < 4; ++f)
      {
        const dem::Wall &w = wall(system, f);
        if (w.contacts.empty() || !(w.contact_stiffness > 0.))
          continue;
        const double              k  = w.contact_stiffness / w.contacts.size();
        const fem::FramePolyline &pl = polylines[f];
        for (const dem::WallContact &c : w.contacts)
          {
            const std::size_t         i = index[c.particle_id];
            const dem::PairProperties pair =
              dem::make_pair_properties(materials[s.material[i]],
                                        materials[w.material],
                                        w.rigid,
                                        system.parameters().contact);
            const double damping =
              2. * pair.damping_ratio * std::sqrt(k * s.mass[i]);
            // The segment's normal on the grain's side (the grain pushes
            // the face along −n).
            const dem::Vec2 e = w.points[c.segment + 1] - w.points[c.segment];
            dem::Vec2       n = (1. / dem::norm(e)) * dem::Vec2{-e.y, e.x};
            if (dem::dot(n, c.force) > 0.)
              n = -n;
            // Mean displacement and velocity of the previous window at
            // the contact point, with the face shape functions.
            const NodeWeights nw =
              node_weights(pl, c.segment, c.t, parameters.load_interpolation);
            dem::Vec2 u, v;
            for (unsigned int b = 0; b < nw.n; ++b)
              {
                const unsigned int node = nw.node[b];
                const double       N    = nw.weight[b];
                u += N * (window_start[f][node] +
                          lag * (window_end[f][node] - window_start[f][node]) -
                          to_vec(pl.reference_positions[node]));
                v += N * window_velocity[f][node];
              }
            // The reference moves on by a window: at the face's mean
            // velocity (GrainMotion::stationary), at the grain's filtered
            // velocity, or along n as the grain does ballistically.
            dem::Vec2 reference_motion =
              window * (tau > 0 ? filtered_velocity[s.id[i]] : v);
            if (ballistic)
              {
                // The grain's motion along n (away from the face) from its
                // mean position over the last window's sub-step ends to
                // that over this window's, at constant acceleration a:
                // T (v + a Δt_DEM / 2) (exact for m = 1, velocity Verlet).
                // It counts up to f_n / k: the force may fall by at most
                // f_n, beyond that the grain has left the face.
                const dem::Vec2 acceleration =
                  s.inv_mass[i] * dem::Vec2{s.fx[i], s.fy[i]} + gravity;
                const double f_n = -dem::dot(n, c.force);
                const double departure =
                  std::min(window * dem::dot(n,
                                             s.velocity(i) +
                                               0.5 * dem_step * acceleration),
                           f_n / k);
                reference_motion +=
                  (departure - dem::dot(n, reference_motion)) * n;
              }
            frame.add_point_spring(frame_faces[f],
                                   c.segment,
                                   c.t,
                                   {{n.x, n.y}},
                                   k,
                                   damping,
                                   dem::dot(n, u + reference_motion),
                                   dem::dot(n, v),
                                   parameters.load_interpolation,
                                   lag);
            // A sticking frictional contact: its tangential spring
            // k_t = (k_t/k_n) k and dashpot too (doc/design.md §2.4); a
            // sliding one pulls with μ F_N whatever the face does.
            const dem::Vec2 tangent{-n.y, n.x};
            const double    f_n = -dem::dot(n, c.force);
            const double    f_t = dem::dot(tangent, c.force);
            if (w.tangential && pair.friction > 0 &&
                std::abs(f_t) < (1. - 1e-9) * pair.friction * f_n)
              frame.add_point_spring(frame_faces[f],
                                     c.segment,
                                     c.t,
                                     {{tangent.x, tangent.y}},
                                     pair.tangential_ratio * k,
                                     pair.sqrt_tangential_ratio * damping,
                                     dem::dot(tangent, u + reference_motion),
                                     dem::dot(tangent, v),
                                     parameters.load_interpolation,
                                     lag);
          }
      }
  }



  FrameCoupler::FrameCoupler(const fem::FrameParameters &frame_parameters,
                             const CouplingParameters   &coupling_parameters,
                             MPI_Comm                    mpi_communicator)
    : impl(std::make_unique<Impl>(frame_parameters,
                                  coupling_parameters,
                                  mpi_communicator))
  {}



  FrameCoupler::~FrameCoupler() = default;



  std::unique_ptr<FrameCoupler>
  FrameCoupler::clone() const
  {
    auto copy = std::make_unique<FrameCoupler>(impl->frame_parameters,
                                               impl->parameters,
                                               impl->mpi_communicator);
    copy->set_state(get_state());
    copy->impl->top_displacement = impl->top_displacement;
    return copy;
  }



  const CouplingParameters &
  FrameCoupler::parameters() const
  {
    return impl->parameters;
  }



  std::vector<dem::Wall>
  FrameCoupler::walls() const
  {
    static const std::array<const char *, 4> names = {
      {"bottom platen", "top platen", "left membrane", "right membrane"}};
    std::vector<dem::Wall> result(4);
    for (unsigned int f = 0; f < 4; ++f)
      {
        dem::Wall &w      = result[f];
        const bool platen = f < 2;
        w.name            = names[f];
        w.points          = impl->positions(f);
        w.velocities.assign(w.points.size(), dem::Vec2{});
        w.material        = platen ? impl->parameters.platen_material :
                                     impl->parameters.membrane_material;
        w.tangential      = platen ? impl->parameters.platen_friction :
                                     impl->parameters.membrane_friction;
        w.rigid           = false;
        w.record_contacts = true;
      }
    return result;
  }



  void
  FrameCoupler::before_dem_step(dem::System &system)
  {
    Impl &d = *impl;
    if (system.walls().size() < d.parameters.first_wall + 4)
      throw std::logic_error("coupling::FrameCoupler: the system has no "
                             "frame walls at first_wall");
    if (d.sub_step == 0)
      d.start_window(system);
    const Clock::time_point update_start = Clock::now();
    // The sub-step starts at x_n + (k/m)(x_{n+1} − x_n); the DEM's drift
    // then moves the vertices by Δt_DEM × velocity.
    const double s = static_cast<double>(d.sub_step) / d.parameters.sub_steps;
    for (unsigned int f = 0; f < 4; ++f)
      {
        dem::Wall &w = system.walls()[d.parameters.first_wall + f];
        for (std::size_t a = 0; a < w.points.size(); ++a)
          {
            w.points[a] = d.window_start[f][a] +
                          s * (d.window_end[f][a] - d.window_start[f][a]);
            w.velocities[a] = d.window_velocity[f][a];
          }
      }
    d.timings.segment_update += seconds(update_start, Clock::now());
  }



  void
  FrameCoupler::after_dem_step(const dem::System &system)
  {
    const Clock::time_point start = Clock::now();
    Impl                   &d     = *impl;
    const double            h     = system.time_step();
    double                  work  = 0;
    for (unsigned int f = 0; f < 4; ++f)
      {
        const dem::Wall          &w  = d.wall(system, f);
        const fem::FramePolyline &pl = d.polylines[f];
        std::vector<dem::Vec2>   &g  = d.new_vertex_forces[f];
        std::fill(g.begin(), g.end(), dem::Vec2{});
        for (const dem::WallContact &c : w.contacts)
          {
            // Consistent nodal loads (doc/design.md §2.8).
            const NodeWeights nw =
              node_weights(pl, c.segment, c.t, d.parameters.load_interpolation);
            for (unsigned int b = 0; b < nw.n; ++b)
              d.pending_loads[f][nw.node[b]] += nw.weight[b] * c.force;
            // The linear split onto the segment's vertices, the
            // interpolation the DEM uses for the wall velocity.
            g[c.segment] += (1. - c.t) * c.force;
            g[c.segment + 1] += c.t * c.force;
          }
        // −½ (F_old + F_new)·v h: the faces' work on the grains.
        double face_work = 0;
        for (std::size_t a = 0; a < g.size(); ++a)
          face_work -=
            0.5 * h * dem::dot(d.vertex_forces[f][a] + g[a], w.velocities[a]);
        d.face_work[f] += face_work;
        work += face_work;
        std::swap(d.vertex_forces[f], g);
      }
    d.boundary_work += work;
    d.sub_step = (d.sub_step + 1) % d.parameters.sub_steps;
    d.timings.load_accumulation += seconds(start, Clock::now());
  }



  const CouplingTimings &
  FrameCoupler::timings() const
  {
    return impl->timings;
  }



  double
  FrameCoupler::window_length() const
  {
    return impl->parameters.sub_steps * impl->dem_time_step;
  }



  unsigned int
  FrameCoupler::sub_step() const
  {
    return impl->sub_step;
  }



  unsigned long
  FrameCoupler::n_windows() const
  {
    return impl->n_windows;
  }



  void
  FrameCoupler::set_cell_pressure(const double pressure)
  {
    impl->frame.set_cell_pressure(pressure);
  }



  void
  FrameCoupler::set_top_pressure(const double pressure)
  {
    impl->frame.set_top_pressure(pressure);
  }



  void
  FrameCoupler::switch_top_to_displacement_control(
    std::function<double(double)> displacement)
  {
    impl->frame.switch_top_to_displacement_control();
    impl->top_displacement = std::move(displacement);
  }



  void
  FrameCoupler::set_sub_steps(const unsigned int sub_steps)
  {
    if (sub_steps < 1)
      throw std::invalid_argument(
        "coupling::FrameCoupler::set_sub_steps: m must be >= 1");
    impl->next_sub_steps = sub_steps;
  }



  unsigned int
  FrameCoupler::sub_steps() const
  {
    return impl->parameters.sub_steps;
  }



  void
  FrameCoupler::set_top_displacement_function(
    std::function<double(double)> displacement)
  {
    impl->top_displacement = std::move(displacement);
  }



  fem::ElasticFrame &
  FrameCoupler::frame()
  {
    return impl->frame;
  }



  const fem::ElasticFrame &
  FrameCoupler::frame() const
  {
    return impl->frame;
  }



  dem::Vec2
  FrameCoupler::grain_force(const dem::System   &system,
                            const fem::FrameFace face) const
  {
    return impl->wall(system, static_cast<unsigned int>(face)).force;
  }



  dem::Vec2
  FrameCoupler::load_cell_force() const
  {
    return to_vec(impl->frame.reaction_force(fem::FrameFace::bottom));
  }



  double
  FrameCoupler::face_position(const dem::System   &system,
                              const fem::FrameFace face) const
  {
    const unsigned int f          = static_cast<unsigned int>(face);
    const auto        &x          = impl->wall(system, f).points;
    const bool         horizontal = f < 2;
    double             sum = 0, length = 0;
    for (std::size_t k = 0; k + 1 < x.size(); ++k)
      {
        const double l = dem::norm(x[k + 1] - x[k]);
        const double c = horizontal ? x[k].y + x[k + 1].y : x[k].x + x[k + 1].x;
        sum += 0.5 * l * c;
        length += l;
      }
    return sum / length;
  }



  double
  FrameCoupler::stored_energy() const
  {
    return impl->frame.kinetic_energy() + impl->frame.strain_energy();
  }



  double
  FrameCoupler::power(const dem::System &system) const
  {
    double p = 0;
    for (unsigned int f = 0; f < 4; ++f)
      {
        const dem::Wall &w = impl->wall(system, f);
        for (const dem::WallContact &c : w.contacts)
          p -= dem::dot(c.force,
                        (1. - c.t) * w.velocities[c.segment] +
                          c.t * w.velocities[c.segment + 1]);
      }
    return p;
  }



  double
  FrameCoupler::boundary_work() const
  {
    return impl->boundary_work;
  }



  double
  FrameCoupler::boundary_work(const fem::FrameFace face) const
  {
    return impl->face_work[static_cast<unsigned int>(face)];
  }



  LoadResultant
  FrameCoupler::pending_load_resultant() const
  {
    LoadResultant r;
    for (unsigned int f = 0; f < 4; ++f)
      {
        const auto &x = impl->polylines[f].reference_positions;
        for (std::size_t a = 0; a < x.size(); ++a)
          {
            const dem::Vec2 load = impl->pending_loads[f][a];
            r.force += load;
            r.moment += dem::cross(to_vec(x[a]), load);
          }
      }
    return r;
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
    const std::vector<dem::Vec2> polygon =
      inner_boundary_polygon(system.walls(), impl->parameters.first_wall);
    const dem::ParticleStore  &s = system.particles();
    std::vector<std::uint32_t> outside;
    for (std::size_t i = 0; i < s.size(); ++i)
      if (!point_in_polygon(polygon, s.position(i)))
        outside.push_back(s.id[i]);
    std::sort(outside.begin(), outside.end());
    return outside;
  }



  CouplerState
  FrameCoupler::get_state() const
  {
    const Impl  &d = *impl;
    CouplerState state;
    state.frame                  = d.frame.get_state();
    state.window_start           = d.window_start;
    state.window_end             = d.window_end;
    state.pending_loads          = d.pending_loads;
    state.sub_step               = d.sub_step;
    state.sub_steps              = d.parameters.sub_steps;
    state.next_sub_steps         = d.next_sub_steps;
    state.n_windows              = d.n_windows;
    state.dem_time_step          = d.dem_time_step;
    state.boundary_work          = d.boundary_work;
    state.face_work              = d.face_work;
    state.vertex_forces          = d.vertex_forces;
    state.window_start_particles = d.window_start_particles;
    state.filtered_velocity      = d.filtered_velocity;
    return state;
  }



  void
  FrameCoupler::set_state(const CouplerState &state)
  {
    Impl &d = *impl;
    for (unsigned int f = 0; f < 4; ++f)
      if (state.window_start[f].size() != d.window_start[f].size() ||
          state.window_end[f].size() != d.window_end[f].size() ||
          state.pending_loads[f].size() != d.pending_loads[f].size() ||
          state.vertex_forces[f].size() != d.vertex_forces[f].size())
        throw std::invalid_argument("coupling::FrameCoupler::set_state: the "
                                    "state is of a different frame");
    const unsigned int sub_steps =
      state.sub_steps > 0 ? state.sub_steps : d.parameters.sub_steps;
    if (state.sub_step >= sub_steps)
      throw std::invalid_argument("coupling::FrameCoupler::set_state: the "
                                  "state has a different number of sub-steps");
    d.frame.set_state(state.frame);
    d.window_start           = state.window_start;
    d.window_end             = state.window_end;
    d.pending_loads          = state.pending_loads;
    d.sub_step               = state.sub_step;
    d.parameters.sub_steps   = sub_steps;
    d.next_sub_steps         = state.next_sub_steps;
    d.n_windows              = state.n_windows;
    d.dem_time_step          = state.dem_time_step;
    d.boundary_work          = state.boundary_work;
    d.face_work              = state.face_work;
    d.vertex_forces          = state.vertex_forces;
    d.window_start_particles = state.window_start_particles;
    d.filtered_velocity      = state.filtered_velocity;
    const double window      = d.parameters.sub_steps * d.dem_time_step;
    for (unsigned int f = 0; f < 4; ++f)
      for (std::size_t a = 0; a < d.window_end[f].size(); ++a)
        d.window_velocity[f][a] =
          window > 0 ?
            (1. / window) * (d.window_end[f][a] - d.window_start[f][a]) :
            dem::Vec2{};
  }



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
} // namespace coupling
