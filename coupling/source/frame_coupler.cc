#include <coupling/frame_coupler.h>
#include <dem/contact_law.h>

#include "frame_coupler_impl.h"
#include <io/fields.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

namespace coupling
{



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
        positions(f, window_start[f]);
        window_end[f] = window_start[f];
        window_velocity[f].assign(n, dem::Vec2{});
        pending_loads[f].assign(n, dem::Vec2{});
        vertex_forces[f].assign(n, dem::Vec2{});
        new_vertex_forces[f].assign(n, dem::Vec2{});
        impulse_deficit[f].assign(n, dem::Vec2{});
        window_load[f].assign(n, dem::Vec2{});
      }
  }



  void
  FrameCoupler::Impl::positions(const unsigned int      face,
                                std::vector<dem::Vec2> &x) const
  {
    frame.inner_face_positions(frame_faces[face], position_scratch);
    x.resize(position_scratch.size());
    for (std::size_t a = 0; a < x.size(); ++a)
      x[a] = to_vec(position_scratch[a]);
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
    // Window-averaged consistent nodal loads, plus the impulse the FE still
    // owes the grains spread over this window (§2.8, "Exact impulse"). A
    // node's load enters at the start (t = 0) of the segment beginning
    // there (the last node: the end of the last segment), where the shape
    // functions are 1 and 0.
    frame.clear_point_loads();
    const double inverse_m      = 1. / last_sub_steps;
    const double inverse_window = 1. / window;
    for (unsigned int f = 0; f < 4; ++f)
      {
        const unsigned int n_segments = polylines[f].n_segments();
        for (unsigned int a = 0; a < pending_loads[f].size(); ++a)
          {
            impulse_deficit[f][a] += dt * pending_loads[f][a];
            const dem::Vec2 load = inverse_m * pending_loads[f][a] +
                                   inverse_window * impulse_deficit[f][a];
            window_load[f][a] = load;
            if (load.x == 0. && load.y == 0.)
              continue;
            const bool last = a == n_segments;
            frame.add_point_load(frame_faces[f],
                                 last ? a - 1 : a,
                                 last ? 1. : 0.,
                                 {{load.x, load.y}});
          }
        std::fill(pending_loads[f].begin(),
                  pending_loads[f].end(),
                  dem::Vec2{});
      }

    frame.clear_point_springs();
    spring_places.clear();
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
      positions(f, window_start[f]);
    const Clock::time_point solve_start = Clock::now();
    frame.advance(window);
    ++n_windows;
    const Clock::time_point solve_end = Clock::now();
    timings.load_assembly += seconds(assembly_start, solve_start);
    timings.fe_solve += seconds(solve_start, solve_end);
    // What the FE integrated: the nodal loads and the springs' forces as
    // solved, shared among the nodes as they were.
    const std::vector<double> &spring_forces = frame.point_spring_forces();
    if (spring_forces.size() != spring_places.size())
      throw std::logic_error("coupling::FrameCoupler: the frame solved with "
                             "another set of springs");
    for (std::size_t c = 0; c < spring_places.size(); ++c)
      {
        const SpringPlace &sp = spring_places[c];
        const NodeWeights  nw = node_weights(polylines[sp.face],
                                            sp.segment,
                                            sp.t,
                                            parameters.load_interpolation);
        for (unsigned int b = 0; b < nw.n; ++b)
          window_load[sp.face][nw.node[b]] +=
            (nw.weight[b] * spring_forces[c]) * sp.direction;
      }
    for (unsigned int f = 0; f < 4; ++f)
      {
        positions(f, window_end[f]);
        for (std::size_t a = 0; a < window_end[f].size(); ++a)
          {
            impulse_deficit[f][a] -= window * window_load[f][a];
            face_impulse[f] += window * window_load[f][a];
            frame_work += dem::dot(window_load[f][a],
                                   window_end[f][a] - window_start[f][a]);
          }
        for (std::size_t a = 0; a < window_end[f].size(); ++a)
          window_velocity[f][a] =
            (1. / window) * (window_end[f][a] - window_start[f][a]);
      }
    timings.segment_update += seconds(solve_end, Clock::now());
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
    // The frame's damping as it is now (ElasticFrame::set_rayleigh_damping()
    // may have changed it since the construction).
    fem::FrameParameters frame_parameters = impl->frame_parameters;
    frame_parameters.rayleigh_mass = impl->frame.parameters().rayleigh_mass;
    frame_parameters.rayleigh_stiffness =
      impl->frame.parameters().rayleigh_stiffness;
    auto copy = std::make_unique<FrameCoupler>(frame_parameters,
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
        impl->positions(f, w.points);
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
    d.last_step_work = work;
    d.sub_step       = (d.sub_step + 1) % d.parameters.sub_steps;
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
  FrameCoupler::boundary_work() const
  {
    return impl->boundary_work;
  }



  double
  FrameCoupler::last_step_work() const
  {
    return impl->last_step_work;
  }



  double
  FrameCoupler::boundary_work(const fem::FrameFace face) const
  {
    return impl->face_work[static_cast<unsigned int>(face)];
  }



  dem::Vec2
  FrameCoupler::integrated_impulse(const fem::FrameFace face) const
  {
    return impl->face_impulse[static_cast<unsigned int>(face)];
  }



  dem::Vec2
  FrameCoupler::impulse_deficit(const fem::FrameFace face) const
  {
    dem::Vec2 sum;
    for (const dem::Vec2 &d :
         impl->impulse_deficit[static_cast<unsigned int>(face)])
      sum += d;
    return sum;
  }



  std::vector<FrameCoupler::ContactSpring>
  FrameCoupler::contact_springs() const
  {
    std::vector<ContactSpring> springs;
    for (const Impl::SpringPlace &s : impl->spring_places)
      springs.push_back(
        {frame_faces[s.face], s.segment, s.t, s.direction, s.stiffness});
    return springs;
  }



  double
  FrameCoupler::frame_work() const
  {
    return impl->frame_work;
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
    state.impulse_deficit        = d.impulse_deficit;
    state.face_impulse           = d.face_impulse;
    state.frame_work             = d.frame_work;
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
          state.vertex_forces[f].size() != d.vertex_forces[f].size() ||
          state.impulse_deficit[f].size() != d.impulse_deficit[f].size() ||
          state.face_impulse.size() != 4)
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
    d.impulse_deficit        = state.impulse_deficit;
    d.face_impulse           = state.face_impulse;
    d.frame_work             = state.frame_work;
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



  void
  FrameCoupler::save(io::StateGroup &group) const
  {
    io::save_fields(group, get_state());
  }


  void
  FrameCoupler::load(const io::StateGroup &group, const std::string &where)
  {
    CouplerState state;
    io::load_fields(group, state, where);
    set_state(state);
  }
} // namespace coupling
