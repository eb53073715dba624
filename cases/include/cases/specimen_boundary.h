#ifndef cases_specimen_boundary_h
#define cases_specimen_boundary_h

#include <dem/servo.h>
#include <dem/system.h>
#include <dem/wall.h>

#include <io/state_group.h>

#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace cases
{
  /// The phases of the dynamic triaxial protocol (doc/design.md §2.6).
  enum class Phase
  {
    settle,
    consolidate,
    cyclic
  };

  /// `settle`, `consolidate` or `cyclic` (the history.csv column).
  const char *
  phase_name(Phase phase);

  /// The text of a phase in tables (io/fields.h: write_csv_row).
  inline const char *
  field_text(const Phase phase)
  {
    return phase_name(phase);
  }

  /// What the boundary must do during the coming step.
  struct LoadTargets
  {
    Phase phase = Phase::settle;
    /// Cell pressure p on the sides (and on the top while consolidating).
    double pressure = 0;
    /// Cyclic phase: the downward displacement s(t) of the top from where it
    /// was when the cyclic phase began (t: simulated time).
    std::function<double(double)> lowering;
  };

  /**
   * What the protocol reads from the boundary (compression positive, per
   * unit thickness): the positions of the four faces the grains touch and
   * the forces the grains exert on them.
   */
  struct BoundaryMeasurement
  {
    /// y of the bottom and top faces, x of the left and right faces.
    double bottom = 0, top = 0, left = 0, right = 0;
    /// Grain force on the bottom face (downward), top face (upward), left
    /// face (leftward) and right face (rightward), in N/m.
    double bottom_force = 0, top_force = 0, left_force = 0, right_force = 0;
    /// The axial force a load cell under the bottom reads: the FE reaction
    /// for the elastic frame, the grain force for a rigid wall.
    double load_cell_force = 0;

    double
    width() const
    {
      return right - left;
    }

    double
    height() const
    {
      return top - bottom;
    }
  };

  /**
   * The boundary of the specimen as the protocol sees it: rigid
   * servo-controlled walls or the elastic FE frame. Both present themselves
   * to the DEM as walls (segments); the protocol drives either through this
   * interface, so the same code runs both.
   */
  class SpecimenBoundary
  {
  public:
    virtual ~SpecimenBoundary() = default;

    /// An independent copy (a sweep runs every amplitude from one
    /// consolidated state).
    virtual std::unique_ptr<SpecimenBoundary>
    clone() const = 0;

    /// `rigid` or `elastic`.
    virtual std::string
    name() const = 0;

    /// Sets the motion of the walls for the coming DEM step.
    virtual void
    before_step(dem::System &system, const LoadTargets &targets) = 0;

    /// Called once between settling and consolidation.
    virtual void
    prepare_consolidation(dem::System & /*system*/)
    {}

    /// Takes note of the forces of the step just done.
    virtual void
    after_step(dem::System &system) = 0;

    virtual BoundaryMeasurement
    measure(const dem::System &system) const = 0;

    /// Work of the boundary on the grains over the step just done, in J/m
    /// (doc/design.md §2.6 item 4).
    virtual double
    step_work(const dem::System &system) const = 0;

    /// What the boundary adds to the advice of an unstable run's message
    /// (empty: nothing), appended after the DEM's own.
    virtual std::string
    instability_advice() const
    {
      return {};
    }

    /// Elastic energy stored in the boundary (0 for rigid walls), J/m.
    virtual double
    stored_energy() const
    {
      return 0;
    }

    /// Saves the boundary's own state into its group of a checkpoint ...
    virtual void
    save(io::StateGroup &group) const = 0;

    /// ... and takes it back (the walls themselves are in the DEM state).
    virtual void
    restore(const io::StateGroup &group) = 0;

    /// Wall-clock seconds the boundary spent in its own work since it was
    /// made or copied, by part (run.json: boundary_seconds); none for rigid
    /// walls.
    virtual std::vector<std::pair<std::string, double>>
    timings() const
    {
      return {};
    }

    /// Writes fields for ParaView (the FE frame), if any.
    virtual void
    write_fields(const std::string & /*directory*/,
                 unsigned int /*index*/,
                 double /*time*/)
    {}

    /// Writes the boundary's deformed bodies for pictures and returns true
    /// (the FE frame: `cell,part,x,y`, a row per outline point), or writes
    /// nothing and returns false (rigid walls).
    virtual bool
    write_outline(const std::string & /*path*/) const
    {
      return false;
    }
  };

  /// Indices of the four walls of the rigid box.
  namespace rigid_walls
  {
    constexpr unsigned int bottom = 0, top = 1, left = 2, right = 3;
  }

  /**
   * Four rigid walls: the bottom is fixed; the sides are servo-controlled to
   * hold p; the top is servo-controlled at p while consolidating and follows
   * the prescribed displacement in the cyclic phase (doc/design.md §2.7).
   */
  class RigidBoundary : public SpecimenBoundary
  {
  public:
    /// The servos of the walls made by box_walls().
    explicit RigidBoundary(const dem::ServoParameters &servo);

    std::unique_ptr<SpecimenBoundary>
    clone() const override
    {
      return std::make_unique<RigidBoundary>(*this);
    }

    std::string
    name() const override
    {
      return "rigid";
    }

    /// The walls to hand to the dem::System (in rigid_walls order).
    static std::vector<dem::Wall>
    box_walls(double        width,
              double        height,
              double        margin,
              std::uint32_t material,
              bool          platen_friction,
              bool          side_friction);

    void
    before_step(dem::System &system, const LoadTargets &targets) override;

    /// Lowers the top wall onto the highest grain.
    void
    prepare_consolidation(dem::System &system) override;

    void
    after_step(dem::System &system) override;

    BoundaryMeasurement
    measure(const dem::System &system) const override;

    /// −Σ F·v Δt over the walls with the forces and velocities at the end
    /// of the step (the walls' velocities change smoothly).
    double
    step_work(const dem::System &system) const override;

    void
    save(io::StateGroup &group) const override;

    void
    restore(const io::StateGroup &group) override;

    /// The servos of the top, left and right walls (checkpoints).
    std::vector<dem::WallServo> &
    servos()
    {
      return servo;
    }

    /// Top position at the start of the cyclic phase (NaN before it).
    double cyclic_top = std::numeric_limits<double>::quiet_NaN();

  private:
    std::vector<dem::WallServo> servo; // top, left, right
  };
} // namespace cases

#endif
