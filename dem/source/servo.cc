#include <dem/exceptions.h>
#include <dem/servo.h>

#include <algorithm>
#include <cmath>

namespace dem
{
  WallServo::WallServo(const Vec2 outward_normal, const ServoParameters &p)
    : normal(outward_normal)
    , settings(p)
    , history(std::max(1u, p.window), 0.0)
  {
    if (!(p.gain_factor > 0 && p.gain_factor <= 0.8))
      throw Error("servo gain factor = " + std::to_string(p.gain_factor) +
                  " must lie in (0, 0.8]");
    if (!(p.max_velocity > 0) || !std::isfinite(p.max_velocity))
      throw Error("servo maximum velocity must be > 0");
    if (p.window < 1)
      throw Error("servo averaging window must be at least one step");
  }


  void
  WallServo::measure(const Wall &wall)
  {
    history[next] = dot(wall.force, normal);
    next          = (next + 1) % history.size();
    filled        = std::min(filled + 1, history.size());
  }


  double
  WallServo::averaged_force() const
  {
    if (filled == 0)
      return 0;
    double sum = 0;
    for (std::size_t k = 0; k < filled; ++k)
      sum += history[k];
    return sum / static_cast<double>(filled);
  }


  Vec2
  WallServo::velocity(const Wall  &wall,
                      const double target_force,
                      const double dt) const
  {
    double v;
    if (wall.contact_stiffness > 0)
      v = settings.gain_factor / (wall.contact_stiffness * dt) *
          (averaged_force() - target_force);
    else
      v = target_force > 0 ? -settings.max_velocity : 0.0;
    v = std::clamp(v, -settings.max_velocity, settings.max_velocity);
    return v * normal;
  }


  void
  WallServo::set_state(const State &state)
  {
    if (state.samples.size() != history.size() ||
        state.next_sample >= history.size() ||
        state.filled_samples > history.size())
      throw Error("the saved servo state does not match its window");
    history = state.samples;
    next    = state.next_sample;
    filled  = state.filled_samples;
  }
} // namespace dem
