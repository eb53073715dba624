#ifndef fem_body_state_h
#define fem_body_state_h

#include <vector>

namespace fem
{
  /**
   * The state of an elastic body for checkpoints. Vectors hold one entry per
   * DOF in a global order that does not depend on the number of MPI ranks
   * (the order of a serial DOF enumeration, cell by cell).
   */
  struct BodyState
  {
    double              time = 0.;
    std::vector<double> displacement;
    std::vector<double> velocity;
    std::vector<double> acceleration;
    /// The external load vector the current state is in equilibrium with
    /// (needed for the trapezoidal work integrals).
    std::vector<double> load;
    /// The point-load part of `load`.
    std::vector<double> point_load;
    /// Per-DOF offsets of prescribed displacements (ElasticBody::
    /// add_dirichlet_boundary() with keep_current_shape).
    std::vector<double> dirichlet_offset;
    double              external_work   = 0.;
    double              point_load_work = 0.;
    /// Δt of the last step (step means of LoadTiming::step_mean).
    double time_step = 0.;

    /// The field table (name, member, unit): a checkpoint saves the body by
    /// it (io/fields.h).
    template <typename Self, typename Visit>
    static void
    for_each_field(Self &self, Visit &&visit)
    {
      visit("time", self.time, "s");
      visit("displacement", self.displacement, "m");
      visit("velocity", self.velocity, "m/s");
      visit("acceleration", self.acceleration, "m/s2");
      visit("load", self.load, "N/m");
      visit("point_load", self.point_load, "N/m");
      visit("dirichlet_offset", self.dirichlet_offset, "m");
      visit("external_work", self.external_work, "J/m");
      visit("point_load_work", self.point_load_work, "J/m");
      visit("time_step", self.time_step, "s");
    }
  };
} // namespace fem

#endif
