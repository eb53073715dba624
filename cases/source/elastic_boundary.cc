#include <cases/elastic_boundary.h>
#include <coupling/materials.h>
#include <dem/exceptions.h>

#include <io/atomic_file.h>
#include <io/fields.h>

namespace cases
{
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
    frame.platen   = coupling::fe_material(p.materials[f.platen_material]);
    frame.membrane = coupling::fe_material(p.materials[f.membrane_material]);
    frame.degree   = f.degree;
    frame.platen_grading      = f.platen_grading;
    frame.guided_top          = f.guided_top;
    frame.condensed_platens   = f.condensed_platens;
    frame.rayleigh_mass       = f.rayleigh_mass;
    frame.rayleigh_stiffness  = f.rayleigh_stiffness;
    frame.integration         = fem::TimeIntegration::newmark;
    frame.initial_top_control = fem::TopControl::load;
    frame.overlap_solves      = f.overlap_solves;

    coupling::CouplingParameters c;
    if (f.sub_steps > 0)
      c.sub_steps = f.sub_steps;
    cyclic_sub_steps          = c.sub_steps;
    cyclic_rayleigh_mass      = f.rayleigh_mass;
    cyclic_rayleigh_stiffness = f.cyclic_rayleigh_stiffness;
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
    , cyclic_rayleigh_mass(other.cyclic_rayleigh_mass)
    , cyclic_rayleigh_stiffness(other.cyclic_rayleigh_stiffness)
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
        // The FE step of this window is behind; the next, the first of
        // the cycles' m, takes the cycles' damping.
        coupler->frame().set_rayleigh_damping(cyclic_rayleigh_mass,
                                              cyclic_rayleigh_stiffness);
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
  ElasticBoundary::step_work(const dem::System &) const
  {
    return coupler->last_step_work();
  }


  std::string
  ElasticBoundary::instability_advice() const
  {
    const unsigned int m = coupler->sub_steps();
    if (m <= 1)
      return {};
    return " The elastic frame exchanges forces with the grains every m = " +
           std::to_string(m) +
           " DEM steps here ('elastic frame/sub steps' in the cycles, "
           "'consolidation sub steps' before): a smaller m (8, 4 or 1), "
           "or more stiffness-proportional damping of the frame in the "
           "cycles ('elastic frame/cyclic rayleigh stiffness'; 1e-5 s "
           "steadies m = 16 in the shipped cases), steadies a grain "
           "against a soft membrane (cases/README.md, \"Sub-stepping\").";
  }


  double
  ElasticBoundary::stored_energy() const
  {
    return coupler->stored_energy();
  }


  void
  ElasticBoundary::save(io::StateGroup &group) const
  {
    coupler->save(group.group("coupler"));
    ElasticBoundary::for_each_field(
      *this, [&group](const char *name, const auto &value, const char *) {
        io::save_field(group, name, value);
      });
  }


  void
  ElasticBoundary::restore(const io::StateGroup &group)
  {
    const std::string where = "checkpoint: boundary";
    coupler->load(group.group("coupler", where), where + "/coupler");
    ElasticBoundary::for_each_field(
      *this, [&](const char *name, auto &value, const char *) {
        io::load_field(group, name, value, where);
      });
    function_installed = false;
    // A checkpoint of the cycles: the frame was built with the
    // consolidation's damping; the cycles' is the file's.
    if (cyclic_started)
      coupler->frame().set_rayleigh_damping(cyclic_rayleigh_mass,
                                            cyclic_rayleigh_stiffness);
  }


  std::array<double, 2>
  ElasticBoundary::saved_frame_size(const io::StateGroup &group)
  {
    std::array<double, 2> size{};
    io::load_field(group, "frame_width", size[0], "checkpoint: boundary");
    io::load_field(group, "frame_height", size[1], "checkpoint: boundary");
    return size;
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
    io::AtomicFile file(path);
    std::ostream  &out = file.stream();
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
