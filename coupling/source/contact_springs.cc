#include <dem/contact_law.h>
#include <dem/laws/law_registry.h>

#include "frame_coupler_impl.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace coupling
{
  NodeWeights
  node_weights(const fem::FramePolyline     &polyline,
               const unsigned int            segment,
               const double                  t,
               const fem::PointInterpolation interpolation)
  {
    NodeWeights w;
    if (interpolation == fem::PointInterpolation::segment)
      {
        w.n         = 2;
        w.node[0]   = segment;
        w.node[1]   = segment + 1;
        w.weight[0] = 1. - t;
        w.weight[1] = t;
        return w;
      }
    const unsigned int        p  = polyline.degree;
    const fem::FaceCoordinate fc = fem::face_coordinate(polyline, segment, t);
    if (p + 1 > w.node.size())
      throw std::invalid_argument("coupling: face degree too high");
    w.n = p + 1;
    for (unsigned int a = 0; a <= p; ++a)
      {
        w.node[a] = fc.element * p + a;
        w.weight[a] =
          fem::face_shape_function(polyline.element_coordinates, a, fc.xi);
      }
    return w;
  }



  void
  FrameCoupler::Impl::add_spring(const unsigned int f,
                                 const unsigned int segment,
                                 const double       t,
                                 const dem::Vec2    direction,
                                 const double       stiffness,
                                 const double       damping,
                                 const double       reference_displacement,
                                 const double       reference_velocity,
                                 const double       position_weight)
  {
    frame.add_point_spring(frame_faces[f],
                           segment,
                           t,
                           {{direction.x, direction.y}},
                           stiffness,
                           damping,
                           reference_displacement,
                           reference_velocity,
                           parameters.load_interpolation,
                           position_weight);
    spring_places.push_back({f, segment, t, direction, stiffness});
  }



  // The contacts of the last sub-step, each as a spring k and dashpot
  // c = 2ζ sqrt(k m) along its normal n (into the grain), about a reference
  // motion: the face's mean displacement in the previous window advanced by
  // one window at its mean velocity v̄, and along n by the grain's predicted
  // approach instead (GrainMotion::ballistic). The frame then feels
  // F̄ − n [k (n·u − ū) + c (n·v − v̄)] at the window's end (doc/design.md §2.8):
  // the previous window's mean force plus its linear change with the gap
  // between face and grain. k and n are the contact's own (its normal
  // stiffness and normal; a vertex contact's normal is not the segment's).
  // (About the previous window's mean displacement itself, ū lags by a window,
  // and k (n·u − ū) ≈ k T n·v acts as a dashpot kT: the bouncing-gas test
  // lost 6.1 % of its energy with it, 2.3 % with the face's extrapolation alone
  // (GrainMotion::stationary), 0.28 % with the ballistic grain. The grain's
  // window-mean velocity of the last window made it gain 4.2 %, and without the
  // cap on the unloading, 2.4 %.)
  void
  FrameCoupler::Impl::add_contact_springs(const dem::System &system,
                                          const unsigned int last_sub_steps)
  {
    const dem::ParticleStore         &s         = system.particles();
    const std::vector<std::uint32_t>  index     = s.index_by_id();
    const std::vector<dem::Material> &materials = system.materials();
    const double window = parameters.sub_steps * system.time_step();
    // The grains' velocity, low-pass filtered over the windows (the mean
    // velocity of each window into a first-order filter): the motion of
    // the specimen, without the grains' own rattling.
    const bool   have_previous = window_start_particles.size() == index.size();
    const double tau           = parameters.grain_velocity_filter_time;
    if (tau > 0)
      filtered_velocity.resize(index.size());
    if (have_previous && tau > 0)
      {
        // Over the last window, of its own m.
        const double last = last_sub_steps * system.time_step();
        const double a    = last / (last + tau);
        for (std::size_t i = 0; i < s.size(); ++i)
          {
            const dem::Vec2 mean =
              (1. / last) * (s.position(i) - window_start_particles[s.id[i]]);
            filtered_velocity[s.id[i]] +=
              a * (mean - filtered_velocity[s.id[i]]);
          }
      }
    // The window's mean force is the mean over the sub-steps' ends,
    // T_{n−1} + k Δt_DEM, k = 1 … m: the face was then on average at the
    // fraction (m+1)/(2m) of its way through the window (m of that window).
    const double lag = 0.5 * (last_sub_steps + 1.) / last_sub_steps;
    const bool   ballistic =
      tau <= 0 && parameters.grain_motion == GrainMotion::ballistic;
    const double    dem_step = system.time_step();
    const dem::Vec2 gravity  = system.parameters().gravity;
    for (unsigned int f = 0; f < 4; ++f)
      {
        const dem::Wall          &w  = wall(system, f);
        const fem::FramePolyline &pl = polylines[f];
        for (const dem::WallContact &c : w.contacts)
          {
            // The contact's own stiffness and normal (§2.8).
            const double k = c.stiffness;
            if (!(k > 0.))
              continue;
            const std::size_t         i = index[c.particle_id];
            const dem::PairProperties pair =
              dem::make_pair_properties(materials[s.material[i]],
                                        materials[w.material],
                                        w.rigid,
                                        system.parameters().contact);
            // The pair's damping law at the spring's stiffness, with the
            // grain's mass (the face is of infinite mass).
            const double damping = dem::damping_coefficient(
              system.parameters().contact, k, s.mass[i], pair);
            // The contact's normal into the grain (the grain pushes the
            // face along −n).
            const dem::Vec2 n = -c.normal;
            // Mean displacement and velocity of the previous window at
            // the contact point, with the face shape functions.
            const NodeWeights nw =
              node_weights(pl, c.segment, c.t, parameters.load_interpolation);
            dem::Vec2 u, v;
            for (unsigned int b = 0; b < nw.n; ++b)
              {
                const unsigned int node = nw.node[b];
                const double       N    = nw.weight[b];
                u += N * (window_start[f][node] +
                          lag * (window_end[f][node] - window_start[f][node]) -
                          to_vec(pl.reference_positions[node]));
                v += N * window_velocity[f][node];
              }
            // The reference moves on by a window: at the face's mean
            // velocity (GrainMotion::stationary), at the grain's filtered
            // velocity, or along n as the grain does ballistically.
            dem::Vec2 reference_motion =
              window * (tau > 0 ? filtered_velocity[s.id[i]] : v);
            if (ballistic)
              {
                // The grain's motion along n (away from the face) from its
                // mean position over the last window's sub-step ends to
                // that over this window's, at constant acceleration a:
                // T (v + a Δt_DEM / 2) (exact for m = 1, velocity Verlet).
                // It counts up to f_n / k: the force may fall by at most
                // f_n, beyond that the grain has left the face.
                const dem::Vec2 acceleration =
                  s.inv_mass[i] * dem::Vec2{s.fx[i], s.fy[i]} + gravity;
                const double f_n = -dem::dot(n, c.force);
                const double departure =
                  std::min(window * dem::dot(n,
                                             s.velocity(i) +
                                               0.5 * dem_step * acceleration),
                           f_n / k);
                reference_motion +=
                  (departure - dem::dot(n, reference_motion)) * n;
              }
            add_spring(f,
                       c.segment,
                       c.t,
                       n,
                       k,
                       damping,
                       dem::dot(n, u + reference_motion),
                       dem::dot(n, v),
                       lag);
            // A sticking frictional contact: its tangential spring
            // k_t = (k_t/k_n) k and dashpot too (doc/design.md §2.4); a
            // sliding one pulls with μ F_N whatever the face does.
            const dem::Vec2 tangent{-n.y, n.x};
            const double    f_n = -dem::dot(n, c.force);
            const double    f_t = dem::dot(tangent, c.force);
            if (w.tangential && pair.friction > 0 &&
                std::abs(f_t) < (1. - 1e-9) * pair.friction * f_n)
              add_spring(f,
                         c.segment,
                         c.t,
                         tangent,
                         pair.tangential_ratio * k,
                         pair.sqrt_tangential_ratio * damping,
                         dem::dot(tangent, u + reference_motion),
                         dem::dot(tangent, v),
                         lag);
          }
      }
  }
} // namespace coupling
