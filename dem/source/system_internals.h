// Private to the DEM core's System (dem/source/system.cc, neighbor_list.cc,
// pair_forces.cc, wall_contacts.cc, system_state.cc): the loop helpers, the
// thresholds that decide when a loop runs on threads, and the binding of the
// registered contact laws. Not installed, not part of the interface.
#ifndef dem_source_system_internals_h
#define dem_source_system_internals_h

#include <dem/contact_law.h>
#include <dem/ellipse_geometry.h>
#include <dem/laws/law_registry.h>
#include <dem/particle_store.h>

#include <algorithm>
#include <cstddef>
#include <limits>
#include <string>

// The loop helpers (for_each_index, max_over, simd_max_over,
// simd_for_each_index): a loop on threads only above parallel_threshold.
#define DEM_KERNEL_NAME(name) name
#include "loop_helpers.h"
#undef DEM_KERNEL_NAME

namespace dem
{
  namespace system_internals
  {
    /// The particle arrays the integration reads and writes, as plain
    /// pointers (a loop through the vectors' members reloads them on every
    /// particle and does not vectorise).
    struct ParticleArrays
    {
      double       *x, *y, *theta, *vx, *vy, *omega;
      double       *axis_x, *axis_y;
      const double *fx, *fy, *torque, *inv_mass, *inv_inertia, *semi_minor;
    };

    inline ParticleArrays
    particle_arrays(ParticleStore &s)
    {
      return {s.x.data(),
              s.y.data(),
              s.theta.data(),
              s.vx.data(),
              s.vy.data(),
              s.omega.data(),
              s.axis_x.data(),
              s.axis_y.data(),
              s.fx.data(),
              s.fy.data(),
              s.torque.data(),
              s.inv_mass.data(),
              s.inv_inertia.data(),
              s.semi_minor.data()};
    }

    inline constexpr double infinity = std::numeric_limits<double>::infinity();
    /// Loops shorter than this run on one thread (fork/join costs more).
    inline constexpr std::size_t parallel_threshold = 4096;
    /// Disk pairs per block of the disk pair kernel (disk_pair_loop): its
    /// per-block arrays, 13 doubles a pair, stay in the L1 cache.
    inline constexpr std::size_t disk_block = 128;
    /// Pairs per block of the tracked pair kernel (tracked_pair_loop): its
    /// per-block arrays, 16 doubles a pair, stay in the L1 cache.
    inline constexpr std::size_t tracked_block = 128;
    /// Turning pairs of a block (track_warm_normal_once) from which the
    /// block's next step takes them all vectorised
    /// (track_warm_normal_either) instead of one at a time.
    inline constexpr std::size_t many_turning = 4;

    /// Ellipses per block of the axes' update in System::step (three arrays
    /// of this many doubles on the stack).
    inline constexpr std::size_t axis_block = 256;
    /// Particle–wall candidates (heavier than a particle's update) that
    /// make the wall contact loop worth threads.
    inline constexpr std::size_t wall_parallel_threshold = 1024;
    /// Tracked pairs (tracked_pair_loop, about 1.8 disk pairs of work each)
    /// and ellipses (their axes' sincos in System::step) that make their
    /// loops worth threads.
    inline constexpr std::size_t tracked_parallel_threshold = 1024;

    /**
     * Calls f(Normal *, Damping *, Tangential *) (null pointers) with the
     * registered laws that `contact` names. Every registered combination is
     * instantiated where this is called: each file that defines templates
     * over the laws binds them through it (System::select_laws()).
     */
    template <typename F>
    inline void
    bind_laws(const ContactParameters &contact, F &&f)
    {
      find_law(contact.normal_law, NormalLaws{}, [&](auto *normal) {
        find_law(contact.damping_law, DampingLaws{}, [&](auto *damping) {
          find_law(contact.tangential_law,
                   TangentialLaws{},
                   [&](auto *tangential) { f(normal, damping, tangential); });
        });
      });
    }

    /// Particle i of the store as an Ellipse (a disk: a = b = r).
    inline Ellipse
    ellipse_of(const ParticleStore &s, const std::size_t i)
    {
      Ellipse e;
      e.center = s.position(i);
      e.a      = s.semi_major[i];
      e.b      = s.semi_minor[i];
      e.axis   = {s.axis_x[i], s.axis_y[i]};
      return e;
    }
  } // namespace system_internals
} // namespace dem

#endif
