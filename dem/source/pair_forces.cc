// The particle-pair forces of the System (doc/design.md §2.2–2.4): the
// pair geometry with the full common-normal solve, the branch-free kernels
// of the disk pairs and of the tracked pairs with an ellipse, the full-solve
// loop, and compute_forces(), which gathers the pair forces per particle and
// then adds the particle–wall contacts (wall_contacts.cc).
#pragma GCC optimize("no-trapping-math")
#include <dem/ellipse_geometry.h>
#include <dem/kernel_set.h>
#include <dem/system.h>

#include "system_internals.h"

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace dem
{
  using namespace system_internals;

  namespace
  {
    /// The force on j and the torques on i and j of one particle pair.
    struct PairResponse
    {
      double fx, fy, torque_i, torque_j;
    };

    /**
     * One pair contact's laws (doc/design.md §2.3–2.4) from its geometry:
     * normal n (from i to j), overlap, the contact point's arms r_i and r_j
     * from the centres, the relative centre velocity v_j − v_i. Branch-free: a
     * pair that does not touch (`on` false) returns zero and clears its
     * tangential history, so the loops that call it vectorise.
     */
    template <typename Normal, typename Damping, typename Tangential>
    inline PairResponse
    pair_response(const bool            on,
                  const double          overlap,
                  const double          radius_a,
                  const double          radius_b,
                  const double          nx,
                  const double          ny,
                  const double          rix,
                  const double          riy,
                  const double          rjx,
                  const double          rjy,
                  const double          dvx,
                  const double          dvy,
                  const double          omega_i,
                  const double          omega_j,
                  const double          effective_mass,
                  const PairProperties &pp,
                  const double          dt_spring,
                  double               &displacement)
    {
      const NormalResponse nr =
        Normal::evaluate(overlap, radius_a, radius_b, pp);
      // v_rel = v_j + ω_j ẑ×r_j − v_i − ω_i ẑ×r_i
      const double vrx = dvx - omega_j * rjy + omega_i * riy;
      const double vry = dvy + omega_j * rjx - omega_i * rix;
      const double v_n = vrx * nx + vry * ny;
      const double v_t = -vrx * ny + vry * nx; // along t = (−n_y, n_x)
      const double c_n = Damping::coefficient(nr.stiffness, effective_mass, pp);
      const double f_push = nr.force - c_n * v_n;
      const double f_n    = on && f_push > 0 ? f_push : 0.0; // no pulling
      double       slip   = displacement;
      const double f_tang =
        Tangential::force(slip, v_t, dt_spring, f_n, nr.stiffness, c_n, pp);
      const bool   sticks = on && pp.friction > 0;
      const double f_t    = sticks ? f_tang : 0.0;
      displacement        = sticks ? slip : 0.0;
      const double fx     = f_n * nx - f_t * ny;
      const double fy     = f_n * ny + f_t * nx;
      return {fx, fy, -(rix * fy - riy * fx), rjx * fy - rjy * fx};
    }
  } // namespace


  bool
  System::pair_geometry(const std::size_t p,
                        ContactGeometry  &g,
                        Vec2             &normal,
                        bool             &too_deep) const
  {
    // §2.2: disks analytically, ellipses by the common-normal method,
    // warm-started from the pair's last normal.
    const std::size_t i = pair_i[p];
    const std::size_t j = pair_j[p];
    const Shape       a = store.shape[i];
    const Shape       b = store.shape[j];
    GeometryStatus    status;
    if (a == Shape::disk && b == Shape::disk)
      {
        g = disk_disk_contact(store.position(i),
                              store.radius[i],
                              store.position(j),
                              store.radius[j]);
        return g.overlap > 0;
      }
    // Bounding circles apart: no contact, the warm normal stays.
    const double dx = store.x[j] - store.x[i], dy = store.y[j] - store.y[i];
    const double reach = store.radius[i] + store.radius[j];
    if (dx * dx + dy * dy >= reach * reach)
      return false;
    if (a == Shape::ellipse && b == Shape::ellipse)
      status = ellipse_ellipse_contact(ellipse_of(store, i),
                                       ellipse_of(store, j),
                                       normal,
                                       g);
    else if (a == Shape::ellipse)
      status = ellipse_disk_contact(
        ellipse_of(store, i), store.position(j), store.radius[j], normal, g);
    else
      {
        // The solver's normal points from the ellipse j to the disk i.
        Vec2 reversed = -normal;
        status        = ellipse_disk_contact(ellipse_of(store, j),
                                      store.position(i),
                                      store.radius[i],
                                      reversed,
                                      g);
        normal        = -reversed;
        g.normal      = -g.normal;
        std::swap(g.radius_a, g.radius_b);
      }
    if (status == GeometryStatus::too_deep)
      {
        too_deep = true;
        return false;
      }
    return status == GeometryStatus::ok && g.overlap > 0;
  }


  bool
  System::pair_geometry(const std::size_t p, ContactGeometry &g) const
  {
    Vec2 normal   = pair_normal[p];
    bool too_deep = false;
    return pair_geometry(p, g, normal, too_deep);
  }



  // The pair loops read the arrays through a private copy of these pointers
  // (`firstprivate`): through the vectors' members, or a shared copy, the
  // compiler reloads them on every pair and does not vectorise.
  struct System::PairArrays
  {
    const std::uint32_t *pi, *pj;
    const double *x, *y, *vx, *vy, *omega, *radius, *semi_minor, *inv_mass;
    const double *axis_x, *axis_y;
    const std::uint32_t  *material;
    const PairProperties *table;
    std::size_t           n_materials;
    double               *displacement;
    Vec2                 *normal;
    std::uint8_t         *touching;
    double               *fx, *fy, *torque_i, *torque_j;
    Vec2                 *point;

    /// Pair p's results into its own slots (always inlined, as the loops'
    /// bodies).
    [[gnu::always_inline]] void
    store(const std::size_t   p,
          const PairResponse &r,
          const double        point_x,
          const double        point_y,
          const bool          on) const
    {
      fx[p]       = r.fx;
      fy[p]       = r.fy;
      torque_i[p] = r.torque_i;
      torque_j[p] = r.torque_j;
      point[p].x  = point_x;
      point[p].y  = point_y;
      touching[p] = on ? 1 : 0;
    }

    /// The properties of the pair of i and j (the one entry with one
    /// material).
    template <bool one_material>
    [[gnu::always_inline]] const PairProperties &
    properties(const std::uint32_t i, const std::uint32_t j) const
    {
      return one_material ? table[0] :
                            table[material[i] * n_materials + material[j]];
    }

    /// pair_response for particles i and j, with their velocities, masses
    /// and properties (always inlined, as the loops' bodies).
    template <typename Normal,
              typename Damping,
              typename Tangential,
              bool one_material>
    [[gnu::always_inline]] PairResponse
    respond(const std::uint32_t i,
            const std::uint32_t j,
            const bool          on,
            const double        overlap,
            const double        radius_a,
            const double        radius_b,
            const double        nx,
            const double        ny,
            const double        rix,
            const double        riy,
            const double        rjx,
            const double        rjy,
            const double        dt_spring,
            double             &pair_displacement) const
    {
      return pair_response<Normal, Damping, Tangential>(
        on,
        overlap,
        radius_a,
        radius_b,
        nx,
        ny,
        rix,
        riy,
        rjx,
        rjy,
        vx[j] - vx[i],
        vy[j] - vy[i],
        omega[i],
        omega[j],
        1.0 / (inv_mass[i] + inv_mass[j]),
        properties<one_material>(i, j),
        dt_spring,
        pair_displacement);
    }
  };


  System::PairArrays
  System::pair_arrays()
  {
    const ParticleStore &s = store;
    return {
      pair_i.data(),        pair_j.data(),
      s.x.data(),           s.y.data(),
      s.vx.data(),          s.vy.data(),
      s.omega.data(),       s.radius.data(),
      s.semi_minor.data(),  s.inv_mass.data(),
      s.axis_x.data(),      s.axis_y.data(),
      s.material.data(),    pair_table.data(),
      material_list.size(), pair_displacement.data(),
      pair_normal.data(),   pair_touching.data(),
      pair_fx.data(),       pair_fy.data(),
      pair_torque_i.data(), pair_torque_j.data(),
      pair_point.data(),
    };
  }

  namespace
  {
    // The forms of the tracking step in tracked_pair_loop's geometry.
    constexpr int one_step_form = 0, two_step_form = 1, either_form = 2;
  } // namespace


  template <typename Normal, typename Damping, typename Tangential>
  double
  System::shape_pair_loop(const double dt_spring)
  {
    // The pairs with an ellipse that tracked_pair_loop left: new contacts,
    // fast turns, cold starts. The full common-normal solve (§2.2), then the
    // laws; few pairs per step.
    const PairArrays  a           = pair_arrays();
    const std::size_t first_shape = n_disk_pairs();
    const std::size_t n_shape     = pair_i.size() - first_shape;
    slow_pairs.clear();
    for (std::size_t q = 0; q < n_shape; ++q)
      if (shape_slow[q])
        slow_pairs.push_back(static_cast<std::uint32_t>(first_shape + q));

    const ParticleStore &s      = store;
    const std::size_t    n_slow = slow_pairs.size();
    if (n_slow == 0)
      return 0.0;
    std::size_t too_deep_pair = pair_i.size();
    const auto  solve         = [&](const std::size_t k) {
      const std::size_t   p = slow_pairs[k];
      const std::uint32_t i = a.pi[p];
      const std::uint32_t j = a.pj[p];
      ContactGeometry     g;
      bool                deep = false;
      const bool          on   = pair_geometry(p, g, pair_normal[p], deep);
      if (deep)
        {
#pragma omp critical(dem_too_deep)
          too_deep_pair = std::min<std::size_t>(too_deep_pair, p);
        }
      if (!on)
        {
          // Finite values for the laws, whose result is discarded.
          g.normal   = {1.0, 0.0};
          g.overlap  = 0.5 * s.semi_minor[i];
          g.point    = s.position(i);
          g.radius_a = s.radius[i];
          g.radius_b = s.radius[j];
        }
      const PairResponse r =
        a.template respond<Normal, Damping, Tangential, false>(
          i,
          j,
          on,
          g.overlap,
          g.radius_a,
          g.radius_b,
          g.normal.x,
          g.normal.y,
          g.point.x - a.x[i],
          g.point.y - a.y[i],
          g.point.x - a.x[j],
          g.point.y - a.y[j],
          dt_spring,
          a.displacement[p]);
      a.store(p, r, g.point.x, g.point.y, on);
      return on ? g.overlap / std::min(a.semi_minor[i], a.semi_minor[j]) : 0.0;
    };
    const double max_fraction =
      max_over(n_slow, n_slow > parallel_threshold, solve);
    if (too_deep_pair < pair_i.size())
      fail_too_deep(too_deep_pair, false);
    return max_fraction;
  }


} // namespace dem


// The kernels for the build's instruction set.
#define DEM_KERNEL_NAME(name) name
#include "pair_kernels.h"
#undef DEM_KERNEL_NAME


#if defined(DEM_AVX2_KERNELS)
// In a build for the generic x86-64, the same kernels once more for AVX2
// (dem/kernel_set.h), with loop helpers of their own: a function for SSE2
// cannot always-inline one for AVX2. The functions this region calls
// (pair_response, the laws, std::) are the build's own and inline into the
// AVX2 code, whose instruction set contains theirs. Only the copy's own
// functions (named *_avx2) are defined here, so no inline function that the
// SSE2 code may link to is compiled for AVX2 (GenericBuildGivesTheSameBits
// checks the executable). No FMA: the products and sums round as in the
// baseline (README.md, "Reproducibility").
#  pragma GCC push_options
#  pragma GCC target("avx2")
#  define DEM_KERNEL_NAME(name) name##_avx2
#  include "loop_helpers.h"
#  include "pair_kernels.h"
#  undef DEM_KERNEL_NAME
#  pragma GCC pop_options
#endif


namespace dem
{
  System::ForceFunction
  System::force_function_of(const ContactParameters &contact)
  {
    ForceFunction result = nullptr;
    bind_laws(contact,
              [&result](auto *normal, auto *damping, auto *tangential) {
                using N = std::remove_pointer_t<decltype(normal)>;
                using D = std::remove_pointer_t<decltype(damping)>;
                using T = std::remove_pointer_t<decltype(tangential)>;
                result  = &System::compute_forces<N, D, T>;
#if defined(DEM_AVX2_KERNELS)
                if (selected_kernel_set() == KernelSet::avx2)
                  result = &System::compute_forces_avx2<N, D, T>;
#endif
              });
    return result;
  }
} // namespace dem
