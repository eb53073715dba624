#ifndef dem_servo_h
#define dem_servo_h

#include <dem/vec2.h>
#include <dem/wall.h>

#include <vector>

namespace dem
{
  /// Settings of a wall servo (doc/design.md §2.7).
  struct ServoParameters
  {
    /// α in G = α/(K_c Δt); at most 0.8. The window delays the loop by
    /// about window/2 steps: α × window below ~2 keeps it stable.
    double gain_factor = 0.2;
    /// Velocity clamp in m/s (> 0).
    double max_velocity = 0.1;
    /// Number of steps the measured force is averaged over (≥ 1).
    unsigned int window = 5;
  };

  /**
   * Stress control of a rigid wall, as PFC's wall servo (doc/design.md §2.7):
   * the wall moves along its outward normal n with
   *   v = clamp(G (F − F_target), ±v_max),  G = α / (K_c Δt),
   * where F = (force of the grains on the wall)·n, averaged over the last
   * `window` steps, and K_c is the summed normal contact stiffness on the
   * wall. One step then corrects about α of the force error. With no
   * contact the wall approaches at v_max.
   */
  class WallServo
  {
  public:
    WallServo() = default;
    WallServo(Vec2 outward_normal, const ServoParameters &parameters);

    /// Records the wall's current force; call once per step.
    void
    measure(const Wall &wall);

    /// The wall velocity for the next step of length dt.
    Vec2
    velocity(const Wall &wall, double target_force, double dt) const;

    /// Window-averaged normal force (compression positive).
    double
    averaged_force() const;

    const Vec2 &
    outward_normal() const
    {
      return normal;
    }

    /// What a checkpoint keeps of a servo: the force samples of its window,
    /// the slot of the next one and how many are filled.
    struct State
    {
      std::vector<double> samples;
      std::size_t         next_sample    = 0;
      std::size_t         filled_samples = 0;

      /// The field table (name, member, unit; io/fields.h).
      template <typename Self, typename Visit>
      static void
      for_each_field(Self &self, Visit &&visit)
      {
        visit("samples", self.samples, "N/m");
        visit("next_sample", self.next_sample, "");
        visit("filled_samples", self.filled_samples, "");
      }
    };

    State
    state() const
    {
      return {history, next, filled};
    }

    /// A state of a servo with the same window; dem::Error otherwise.
    void
    set_state(const State &state);

  private:
    Vec2                normal{0, 1};
    ServoParameters     settings;
    std::vector<double> history;
    std::size_t         next   = 0;
    std::size_t         filled = 0;
  };
} // namespace dem

#endif
