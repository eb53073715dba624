#ifndef coupling_frame_coupler_impl_h
#define coupling_frame_coupler_impl_h

// The coupler's state between the grains and the FE frame, shared by
// frame_coupler.cc (the exchange of each window) and contact_springs.cc
// (the implicit springs of the grains' contacts). Private to coupling/.

#include <coupling/frame_coupler.h>

#include <array>
#include <chrono>
#include <functional>
#include <vector>

namespace coupling
{
  /// The nodes of a face polyline a point is tied to and their weights
  /// (fem::PointInterpolation).
  struct NodeWeights
  {
    unsigned int                n = 0;
    std::array<unsigned int, 8> node{};
    std::array<double, 8>       weight{};
  };

  /// The face polyline's nodes a point at fraction @p t of @p segment is
  /// tied to, and their weights: the face shape functions N_a(ξ)
  /// (fem::face_shape_function) or, with PointInterpolation::segment, the
  /// segment's two ends.
  NodeWeights
  node_weights(const fem::FramePolyline &polyline,
               unsigned int              segment,
               double                    t,
               fem::PointInterpolation   interpolation);

  inline dem::Vec2
  to_vec(const std::array<double, 2> &a)
  {
    return {a[0], a[1]};
  }


  class FrameCoupler::Impl
  {
  public:
    Impl(const fem::FrameParameters &frame_parameters,
         const CouplingParameters   &parameters,
         MPI_Comm                    mpi_communicator);

    /// The face polyline's positions now, into @p x (its storage reused).
    void
    positions(const unsigned int face, std::vector<dem::Vec2> &x) const;

    void
    start_window(const dem::System &system);

    /// @p last_sub_steps: m of the window that just ended.
    void
    add_contact_springs(const dem::System &system, unsigned int last_sub_steps);

    /// An implicit spring on face @p f, recorded in spring_places.
    void
    add_spring(unsigned int f,
               unsigned int segment,
               double       t,
               dem::Vec2    direction,
               double       stiffness,
               double       damping,
               double       reference_displacement,
               double       reference_velocity,
               double       position_weight);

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
    /// positions()' copy of the frame's.
    mutable std::vector<std::array<double, 2>> position_scratch;

    std::array<std::vector<dem::Vec2>, 4> window_start, window_end;
    std::array<std::vector<dem::Vec2>, 4> window_velocity;
    std::array<std::vector<dem::Vec2>, 4> pending_loads;
    std::array<std::vector<dem::Vec2>, 4> vertex_forces, new_vertex_forces;
    std::array<std::vector<dem::Vec2>, 4> impulse_deficit;
    std::vector<dem::Vec2> face_impulse = std::vector<dem::Vec2>(4);
    double                 frame_work   = 0;
    /// The load each face node received in the window being solved (point
    /// loads, then the springs' forces added after the solve).
    std::array<std::vector<dem::Vec2>, 4> window_load;
    /// Where add_contact_springs() put each spring, in the frame's order.
    struct SpringPlace
    {
      unsigned int face, segment;
      double       t;
      dem::Vec2    direction;
      double       stiffness;
    };
    std::vector<SpringPlace> spring_places;
    /// Particle positions (by id) at the start of the previous window, for
    /// the grains' mean velocity over it.
    std::vector<dem::Vec2> window_start_particles;
    /// Their low-pass filtered velocity (by id).
    std::vector<dem::Vec2> filtered_velocity;
    unsigned int           sub_step = 0;
    /// m from the next window on (set_sub_steps(); 0: no change).
    unsigned int  next_sub_steps = 0;
    unsigned long n_windows      = 0;
    double        dem_time_step  = 0;
    double        boundary_work  = 0;
    /// The last after_dem_step()'s share of it (set before it is read).
    double                last_step_work = 0;
    std::array<double, 4> face_work{};
    CouplingTimings       timings;
  };
} // namespace coupling

#endif
