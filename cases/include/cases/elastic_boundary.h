#ifndef cases_elastic_boundary_h
#define cases_elastic_boundary_h

#include <cases/specimen_boundary.h>
#include <cases/triaxial_parameters.h>
#include <coupling/frame_coupler.h>

#include <array>
#include <memory>

namespace cases
{
  /**
   * The elastic boundary (doc/design.md §2.7–2.8): the deal.II frame of platens
   * and membranes through the coupling layer. The cell pressure acts on the
   * membranes' outer faces; the top platen is load-controlled at p while
   * consolidating and then follows the prescribed displacement; the axial
   * stress is the load cell under the fixed bottom platen.
   */
  class ElasticBoundary : public SpecimenBoundary
  {
  public:
    /// A frame around [0, width] × [0, height]; its FE body lives on
    /// MPI_COMM_SELF (each rank runs whole cases).
    ElasticBoundary(const TriaxialParameters &parameters,
                    double                    width,
                    double                    height);

    ElasticBoundary(const ElasticBoundary &other);

    std::unique_ptr<SpecimenBoundary>
    clone() const override
    {
      return std::make_unique<ElasticBoundary>(*this);
    }

    std::string
    name() const override
    {
      return "elastic";
    }

    /// The four faces as DEM walls (bottom, top, left, right).
    std::vector<dem::Wall>
    walls() const
    {
      return coupler->walls();
    }

    void
    before_step(dem::System &system, const LoadTargets &targets) override;

    void
    after_step(dem::System &system) override;

    BoundaryMeasurement
    measure(const dem::System &system) const override;

    /// The faces' work of the step by the trapezoidal rule in time, as the
    /// coupler sums it (coupling::FrameCoupler::last_step_work()).
    double
    step_work(const dem::System &system) const override;

    /// With m > 1 DEM steps per FE step: names the sub-steps entries.
    std::string
    instability_advice() const override;

    double
    stored_energy() const override;

    void
    save(io::StateGroup &group) const override;

    void
    restore(const io::StateGroup &group) override;

    std::vector<std::pair<std::string, double>>
    timings() const override
    {
      const coupling::CouplingTimings &t = coupler->timings();
      return {{"fe_solve", t.fe_solve},
              {"load_assembly", t.load_assembly},
              {"segment_update", t.segment_update},
              {"load_accumulation", t.load_accumulation}};
    }

    void
    write_fields(const std::string &directory,
                 unsigned int       index,
                 double             time) override;

    /// The frame's cells, deformed: `part` is platen or membrane, the
    /// points of each cell run counter-clockwise, 4 on every edge.
    bool
    write_outline(const std::string &path) const override;

    coupling::FrameCoupler &
    frame_coupler()
    {
      return *coupler;
    }

    /// The undeformed frame's inner width and height (the FE reference
    /// configuration), as save() stores them in the boundary's group.
    static std::array<double, 2>
    saved_frame_size(const io::StateGroup &group);

  private:
    /// What a checkpoint keeps of the boundary besides the coupler (its own
    /// group, "coupler"), by name (io/fields.h).
    template <typename Self, typename Visit>
    static void
    for_each_field(Self &self, Visit &&visit)
    {
      visit("frame_width", self.frame_width, "m");
      visit("frame_height", self.frame_height, "m");
      visit("applied_pressure", self.applied_pressure, "Pa");
      visit("cyclic_started", self.cyclic_started, "");
      visit("cyclic_start", self.cyclic_start, "m");
    }

    std::unique_ptr<coupling::FrameCoupler> coupler;
    /// L and h of the undeformed frame.
    double frame_width = 0, frame_height = 0;
    double applied_pressure = -1;
    bool   cyclic_started   = false;
    /// The top platen's displacement when the cyclic phase began.
    double cyclic_start = 0;
    /// The displacement function is installed in this process (a function
    /// is not part of a checkpoint: it is rebuilt after a restart).
    bool function_installed = false;
    /// m of the cyclic phase; the consolidation against the frame runs
    /// its own (TriaxialParameters: consolidation_sub_steps).
    unsigned int cyclic_sub_steps = 4;
    /// Rayleigh damping of the cyclic phase (α_M, α_K), from its first
    /// window; the consolidation runs with the frame's own.
    double cyclic_rayleigh_mass = 0, cyclic_rayleigh_stiffness = 0;
  };
} // namespace cases

#endif
