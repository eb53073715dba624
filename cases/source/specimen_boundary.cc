#include <cases/specimen_boundary.h>
#include <dem/exceptions.h>

#include <io/fields.h>

#include <algorithm>
#include <cmath>

namespace cases
{
  const char *
  phase_name(const Phase phase)
  {
    switch (phase)
      {
        case Phase::settle:
          return "settle";
        case Phase::consolidate:
          return "consolidate";
        case Phase::cyclic:
          return "cyclic";
      }
    return "unknown";
  }


  std::vector<dem::Wall>
  RigidBoundary::box_walls(const double        width,
                           const double        height,
                           const double        margin,
                           const std::uint32_t material,
                           const bool          platen_friction,
                           const bool          side_friction)
  {
    // Walls around [0, width] × [0, height]; `margin` extends them beyond
    // the corners so that they keep overlapping when they move.
    using dem::make_straight_wall;
    return {
      make_straight_wall(
        "bottom", {-margin, 0}, {width + margin, 0}, material, platen_friction),
      make_straight_wall("top",
                         {-margin, height},
                         {width + margin, height},
                         material,
                         platen_friction),
      make_straight_wall(
        "left", {0, -margin}, {0, height + margin}, material, side_friction),
      make_straight_wall("right",
                         {width, -margin},
                         {width, height + margin},
                         material,
                         side_friction)};
  }


  RigidBoundary::RigidBoundary(const dem::ServoParameters &parameters)
  {
    servo = {dem::WallServo({0, 1}, parameters),
             dem::WallServo({-1, 0}, parameters),
             dem::WallServo({1, 0}, parameters)};
  }


  void
  RigidBoundary::before_step(dem::System &system, const LoadTargets &targets)
  {
    std::vector<dem::Wall>   &w  = system.walls();
    const double              dt = system.time_step();
    const BoundaryMeasurement m  = measure(system);
    w[rigid_walls::bottom].set_velocity({0, 0});
    switch (targets.phase)
      {
        case Phase::settle:
          for (dem::Wall &wall : w)
            wall.set_velocity({0, 0});
          return;
        case Phase::consolidate:
          w[rigid_walls::top].set_velocity(servo[0].velocity(
            w[rigid_walls::top], targets.pressure * m.width(), dt));
          break;
        case Phase::cyclic:
          {
            // Reach the prescribed position exactly at the end of the step.
            if (std::isnan(cyclic_top))
              cyclic_top = m.top;
            const double target =
              cyclic_top - targets.lowering(system.time() + dt);
            w[rigid_walls::top].set_velocity({0, (target - m.top) / dt});
            break;
          }
      }
    w[rigid_walls::left].set_velocity(servo[1].velocity(
      w[rigid_walls::left], targets.pressure * m.height(), dt));
    w[rigid_walls::right].set_velocity(servo[2].velocity(
      w[rigid_walls::right], targets.pressure * m.height(), dt));
  }


  void
  RigidBoundary::prepare_consolidation(dem::System &system)
  {
    const dem::ParticleStore &s = system.particles();
    double highest              = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < s.size(); ++i)
      highest = std::max(highest, s.y[i] + s.radius[i]);
    dem::Wall &top = system.walls()[rigid_walls::top];
    if (top.points[0].y > highest)
      {
        top.translate({0, highest - top.points[0].y});
        system.refresh();
      }
  }


  void
  RigidBoundary::after_step(dem::System &system)
  {
    const std::vector<dem::Wall> &w = system.walls();
    servo[0].measure(w[rigid_walls::top]);
    servo[1].measure(w[rigid_walls::left]);
    servo[2].measure(w[rigid_walls::right]);
  }


  BoundaryMeasurement
  RigidBoundary::measure(const dem::System &system) const
  {
    const std::vector<dem::Wall> &w = system.walls();
    BoundaryMeasurement           m;
    m.bottom          = w[rigid_walls::bottom].points[0].y;
    m.top             = w[rigid_walls::top].points[0].y;
    m.left            = w[rigid_walls::left].points[0].x;
    m.right           = w[rigid_walls::right].points[0].x;
    m.bottom_force    = -w[rigid_walls::bottom].force.y;
    m.top_force       = w[rigid_walls::top].force.y;
    m.left_force      = -w[rigid_walls::left].force.x;
    m.right_force     = w[rigid_walls::right].force.x;
    m.load_cell_force = m.bottom_force;
    return m;
  }


  void
  RigidBoundary::save(io::StateGroup &group) const
  {
    for (std::size_t k = 0; k < servo.size(); ++k)
      io::save_fields(group.group("servo " + std::to_string(k)),
                      servo[k].state());
    io::save_field(group, "cyclic_top", cyclic_top);
  }


  void
  RigidBoundary::restore(const io::StateGroup &group)
  {
    const std::string where = "checkpoint: boundary";
    for (std::size_t k = 0; k < servo.size(); ++k)
      {
        const std::string     name = "servo " + std::to_string(k);
        dem::WallServo::State state;
        io::load_fields(group.group(name, where), state, where + "/" + name);
        servo[k].set_state(state);
      }
    io::load_field(group, "cyclic_top", cyclic_top, where);
  }


  double
  RigidBoundary::step_work(const dem::System &system) const
  {
    // A wall exerts −F on the grains (F: force of the grains on the wall).
    double power = 0;
    for (const dem::Wall &wall : system.walls())
      power -= dem::dot(wall.force, wall.velocities[0]);
    return power * system.time_step();
  }
} // namespace cases
