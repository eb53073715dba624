#ifdef DEMFEM_WITH_COUPLING
// The elastic boundary exists only when the coupling module is built.

#  include <cases/atomic_file.h>
#  include <cases/elastic_boundary.h>
#  include <dem/exceptions.h>

namespace cases
{
  namespace
  {
    fem::ElasticMaterial
    fe_material(const dem::Material &m)
    {
      fem::ElasticMaterial e;
      e.young_modulus = m.young_modulus;
      e.poisson_ratio = m.poisson_ratio;
      e.density       = m.density;
      return e;
    }
  } // namespace


  ElasticBoundary::ElasticBoundary(const TriaxialParameters &p,
                                   const double              width,
                                   const double              height)
    : frame_width(width)
    , frame_height(height)
  {
    const ElasticFrameParameters &f = p.frame;
    fem::FrameParameters          frame;
    frame.width              = width;
    frame.height             = height;
    frame.platen_thickness   = f.platen_thickness;
    frame.membrane_thickness = f.membrane_thickness;
    frame.max_inner_element_length =
      f.element_length > 0 ? f.element_length : p.radius();
    frame.platen              = fe_material(p.materials[f.platen_material]);
    frame.membrane            = fe_material(p.materials[f.membrane_material]);
    frame.degree              = f.degree;
    frame.platen_grading      = f.platen_grading;
    frame.guided_top          = f.guided_top;
    frame.rayleigh_mass       = f.rayleigh_mass;
    frame.rayleigh_stiffness  = f.rayleigh_stiffness;
    frame.integration         = fem::TimeIntegration::newmark;
    frame.initial_top_control = fem::TopControl::load;
    frame.overlap_solves      = f.overlap_solves;

    coupling::CouplingParameters c;
    if (f.sub_steps > 0)
      c.sub_steps = f.sub_steps;
    cyclic_sub_steps = c.sub_steps;
    if (f.consolidation_sub_steps > 0)
      c.sub_steps = f.consolidation_sub_steps;
    c.first_wall        = 0;
    c.platen_material   = f.platen_material;
    c.membrane_material = f.membrane_material;
    c.platen_friction   = p.boundary.platen_friction;
    c.membrane_friction = p.boundary.side_friction;
    c.grain_motion = f.ballistic_grains ? coupling::GrainMotion::ballistic :
                                          coupling::GrainMotion::stationary;
    coupler = std::make_unique<coupling::FrameCoupler>(frame, c, MPI_COMM_SELF);
  }


  ElasticBoundary::ElasticBoundary(const ElasticBoundary &other)
    : SpecimenBoundary(other)
    , coupler(other.coupler->clone())
    , frame_width(other.frame_width)
    , frame_height(other.frame_height)
    , applied_pressure(other.applied_pressure)
    , cyclic_started(other.cyclic_started)
    , cyclic_start(other.cyclic_start)
    , function_installed(other.function_installed)
    , cyclic_sub_steps(other.cyclic_sub_steps)
  {}


  void
  ElasticBoundary::before_step(dem::System &system, const LoadTargets &targets)
  {
    // The cell pressure on the membranes always; on the top platen while it
    // is load-controlled.
    if (targets.pressure != applied_pressure)
      {
        coupler->set_cell_pressure(targets.pressure);
        if (!cyclic_started)
          coupler->set_top_pressure(targets.pressure);
        applied_pressure = targets.pressure;
      }
    if (targets.phase == Phase::cyclic && !cyclic_started)
      {
        // From here the top platen follows s(t) down from where it is.
        cyclic_start          = coupler->frame().top_displacement();
        const double start    = cyclic_start;
        const auto   lowering = targets.lowering;
        coupler->switch_top_to_displacement_control(
          [start, lowering](const double t) { return start - lowering(t); });
        coupler->set_sub_steps(cyclic_sub_steps);
        cyclic_started     = true;
        function_installed = true;
      }
    else if (cyclic_started && !function_installed)
      {
        const double start    = cyclic_start;
        const auto   lowering = targets.lowering;
        coupler->set_top_displacement_function(
          [start, lowering](const double t) { return start - lowering(t); });
        function_installed = true;
      }
    coupler->before_dem_step(system);
  }


  void
  ElasticBoundary::after_step(dem::System &system)
  {
    coupler->after_dem_step(system);
  }


  BoundaryMeasurement
  ElasticBoundary::measure(const dem::System &system) const
  {
    using fem::FrameFace;
    BoundaryMeasurement m;
    m.bottom          = coupler->face_position(system, FrameFace::bottom);
    m.top             = coupler->face_position(system, FrameFace::top);
    m.left            = coupler->face_position(system, FrameFace::left);
    m.right           = coupler->face_position(system, FrameFace::right);
    m.bottom_force    = -coupler->grain_force(system, FrameFace::bottom).y;
    m.top_force       = coupler->grain_force(system, FrameFace::top).y;
    m.left_force      = -coupler->grain_force(system, FrameFace::left).x;
    m.right_force     = coupler->grain_force(system, FrameFace::right).x;
    m.load_cell_force = coupler->load_cell_force().y;
    return m;
  }


  double
  ElasticBoundary::power(const dem::System &system) const
  {
    return coupler->power(system);
  }


  double
  ElasticBoundary::stored_energy() const
  {
    return coupler->stored_energy();
  }


  namespace
  {
    std::vector<double>
    flatten(const std::vector<dem::Vec2> &points)
    {
      std::vector<double> out;
      for (const dem::Vec2 &v : points)
        {
          out.push_back(v.x);
          out.push_back(v.y);
        }
      return out;
    }

    std::vector<dem::Vec2>
    unflatten(const std::vector<double> &values)
    {
      std::vector<dem::Vec2> out(values.size() / 2);
      for (std::size_t k = 0; k < out.size(); ++k)
        out[k] = {values[2 * k], values[2 * k + 1]};
      return out;
    }
  } // namespace


  void
  ElasticBoundary::save(dem::Checkpoint &checkpoint) const
  {
    const coupling::CouplerState c = coupler->get_state();
    auto                        &r = checkpoint.reals;
    r["elastic displacement"]      = c.frame.body.displacement;
    r["elastic velocity"]          = c.frame.body.velocity;
    r["elastic acceleration"]      = c.frame.body.acceleration;
    r["elastic load"]              = c.frame.body.load;
    r["elastic point load"]        = c.frame.body.point_load;
    r["elastic dirichlet offset"]  = c.frame.body.dirichlet_offset;
    r["elastic scalars"]           = {c.frame.body.time,
                                      c.frame.body.external_work,
                                      c.frame.body.point_load_work,
                                      c.frame.top_displacement,
                                      c.frame.top_pressure,
                                      c.frame.cell_pressure,
                                      c.dem_time_step,
                                      c.boundary_work,
                                      applied_pressure,
                                      cyclic_start};
    for (unsigned f = 0; f < 4; ++f)
      {
        const std::string face             = std::to_string(f);
        r["elastic window start " + face]  = flatten(c.window_start[f]);
        r["elastic window end " + face]    = flatten(c.window_end[f]);
        r["elastic pending loads " + face] = flatten(c.pending_loads[f]);
        r["elastic vertex forces " + face] = flatten(c.vertex_forces[f]);
      }
    r["elastic frame size"] = {frame_width, frame_height};
    r["elastic face work"]  = {c.face_work.begin(), c.face_work.end()};
    r["elastic time step"]  = {c.frame.body.time_step};
    r["elastic window start particles"]     = flatten(c.window_start_particles);
    r["elastic filtered velocity"]          = flatten(c.filtered_velocity);
    checkpoint.integers["elastic counters"] = {static_cast<std::uint64_t>(
                                                 c.frame.top_control),
                                               c.sub_step,
                                               c.n_windows,
                                               cyclic_started ? 1u : 0u,
                                               c.sub_steps,
                                               c.next_sub_steps};
  }


  void
  ElasticBoundary::restore(const dem::Checkpoint &checkpoint)
  {
    auto real = [&](const std::string &name) {
      const auto it = checkpoint.reals.find(name);
      if (it == checkpoint.reals.end())
        throw dem::Error("checkpoint: '" + name + "' is missing");
      return it->second;
    };
    coupling::CouplerState c;
    c.frame.body.displacement     = real("elastic displacement");
    c.frame.body.velocity         = real("elastic velocity");
    c.frame.body.acceleration     = real("elastic acceleration");
    c.frame.body.load             = real("elastic load");
    c.frame.body.point_load       = real("elastic point load");
    c.frame.body.dirichlet_offset = real("elastic dirichlet offset");
    const std::vector<double> v   = real("elastic scalars");
    const auto counters = checkpoint.integers.find("elastic counters");
    if (v.size() != 10 || counters == checkpoint.integers.end() ||
        counters->second.size() != 6)
      throw dem::Error("checkpoint: the elastic frame state is malformed");
    c.frame.body.time            = v[0];
    c.frame.body.external_work   = v[1];
    c.frame.body.point_load_work = v[2];
    c.frame.top_displacement     = v[3];
    c.frame.top_pressure         = v[4];
    c.frame.cell_pressure        = v[5];
    c.dem_time_step              = v[6];
    c.boundary_work              = v[7];
    applied_pressure             = v[8];
    cyclic_start                 = v[9];
    for (unsigned f = 0; f < 4; ++f)
      {
        const std::string face = std::to_string(f);
        c.window_start[f]  = unflatten(real("elastic window start " + face));
        c.window_end[f]    = unflatten(real("elastic window end " + face));
        c.pending_loads[f] = unflatten(real("elastic pending loads " + face));
        c.vertex_forces[f] = unflatten(real("elastic vertex forces " + face));
      }
    const std::vector<double> face_work = real("elastic face work");
    const std::vector<double> time_step = real("elastic time step");
    if (face_work.size() != 4 || time_step.size() != 1)
      throw dem::Error("checkpoint: the elastic frame state is malformed");
    std::copy(face_work.begin(), face_work.end(), c.face_work.begin());
    c.frame.body.time_step = time_step[0];
    c.window_start_particles =
      unflatten(real("elastic window start particles"));
    c.filtered_velocity = unflatten(real("elastic filtered velocity"));
    c.frame.top_control = static_cast<fem::TopControl>(counters->second[0]);
    c.sub_step          = static_cast<unsigned>(counters->second[1]);
    c.n_windows         = counters->second[2];
    cyclic_started      = counters->second[3] != 0;
    c.sub_steps         = static_cast<unsigned>(counters->second[4]);
    c.next_sub_steps    = static_cast<unsigned>(counters->second[5]);
    function_installed  = false;
    coupler->set_state(c);
  }


  std::array<double, 2>
  ElasticBoundary::saved_frame_size(const dem::Checkpoint &checkpoint)
  {
    const auto it = checkpoint.reals.find("elastic frame size");
    if (it == checkpoint.reals.end() || it->second.size() != 2)
      throw dem::Error("checkpoint: the elastic frame size is missing");
    return {{it->second[0], it->second[1]}};
  }


  void
  ElasticBoundary::write_fields(const std::string &directory,
                                const unsigned int index,
                                const double       time)
  {
    coupler->frame().write_output(directory, index, time);
  }


  bool
  ElasticBoundary::write_outline(const std::string &path) const
  {
    AtomicFile    file(path);
    std::ostream &out = file.stream();
    out.precision(10);
    out << "cell,part,x,y\n";
    const auto outlines = coupler->frame().deformed_cell_outlines(4);
    for (std::size_t c = 0; c < outlines.size(); ++c)
      for (const auto &x : outlines[c].points)
        out << c << ','
            << (outlines[c].material == fem::frame_ids::platen ? "platen" :
                                                                 "membrane")
            << ',' << x[0] << ',' << x[1] << '\n';
    file.commit();
    return true;
  }
} // namespace cases

#endif
