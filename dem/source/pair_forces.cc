// The particle-pair forces of the System (doc/design.md §2.2–2.4): the
// pair geometry with the full common-normal solve, the branch-free kernels
// of the disk pairs and of the tracked pairs with an ellipse, the full-solve
// loop, and compute_forces(), which gathers the pair forces per particle and
// then adds the particle–wall contacts (wall_contacts.cc).
#pragma GCC optimize("no-trapping-math")
#include <dem/ellipse_geometry.h>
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


  template <typename Normal,
            typename Damping,
            typename Tangential,
            bool one_material>
  double
  System::disk_pair_loop(const double dt_spring)
  {
    // The disk pair of §2.3 with n = (x_j − x_i)/d, δ = R_i + R_j − d and
    // the contact point at the arm a_i = R_i − δ/2 from i (a_j = R_j − δ/2
    // from j): r_i = a_i n and r_j = −a_j n. Every pair runs the same
    // arithmetic, touching or not, and selects the result (pair_response):
    // no branch, so the loops vectorise. With one material the properties
    // are the same for every pair and need no per-pair gather from the table.
    //
    // The pairs go in blocks of disk_block, each in two vectorised loops: the
    // geometry, which gathers the two particles' data, into arrays of the
    // block (in L1), then the laws over those arrays. One loop doing both,
    // with the byte store of the contact flag, was vectorised 32 pairs wide
    // and spent about half of its time moving values to and from the stack
    // (tests/bench/notes/dem-kernel.md, "AVX2 profile"). The arithmetic of a
    // pair is the same expressions in the same order, so the results are the
    // same bits (and the same for any thread count: each pair writes its own
    // slots).
    const PairArrays  a        = pair_arrays();
    const std::size_t n_pairs  = n_disk_pairs(); // the first block
    const std::size_t n_blocks = (n_pairs + disk_block - 1) / disk_block;
    // One block; always inlined, or the loops stay scalar.
    const auto block = [a, dt_spring, n_pairs](const std::size_t b)
      __attribute__((always_inline))
    {
      const std::size_t  begin = b * disk_block;
      const std::size_t  m     = std::min(disk_block, n_pairs - begin);
      alignas(64) double on_[disk_block], overlap_[disk_block];
      alignas(64) double ri_[disk_block], rj_[disk_block];
      alignas(64) double nx_[disk_block], ny_[disk_block];
      alignas(64) double arm_i_[disk_block], arm_j_[disk_block];
      alignas(64) double dvx_[disk_block], dvy_[disk_block];
      alignas(64) double wi_[disk_block], wj_[disk_block];
      alignas(64) double mass_[disk_block];
      double             largest = 0;
      // 1. Geometry: the gathers and the pair's kinematics.
#pragma omp simd reduction(max : largest)
      for (std::size_t k = 0; k < m; ++k)
        {
          const std::size_t   p   = begin + k;
          const std::uint32_t i   = a.pi[p];
          const std::uint32_t j   = a.pj[p];
          const double        dx  = a.x[j] - a.x[i];
          const double        dy  = a.y[j] - a.y[i];
          const double        sum = a.radius[i] + a.radius[j];
          const double        d   = std::sqrt(dx * dx + dy * dy);
          const bool          on  = d < sum;
          // A pair apart evaluates the law at a harmless overlap.
          const double overlap = on ? sum - d : 0.5 * sum;
          const double inv_d   = 1.0 / d;
          const double nx      = dx * inv_d;
          const double ny      = dy * inv_d;
          const double arm_i   = a.radius[i] - 0.5 * overlap;
          const double arm_j   = a.radius[j] - 0.5 * overlap;
          on_[k]               = on ? 1.0 : 0.0;
          overlap_[k]          = overlap;
          ri_[k]               = a.radius[i];
          rj_[k]               = a.radius[j];
          nx_[k]               = nx;
          ny_[k]               = ny;
          arm_i_[k]            = arm_i;
          arm_j_[k]            = arm_j;
          dvx_[k]              = a.vx[j] - a.vx[i];
          dvy_[k]              = a.vy[j] - a.vy[i];
          wi_[k]               = a.omega[i];
          wj_[k]               = a.omega[j];
          mass_[k]             = 1.0 / (a.inv_mass[i] + a.inv_mass[j]);
          a.point[p].x         = a.x[i] + arm_i * nx;
          a.point[p].y         = a.y[i] + arm_i * ny;
          const double fraction =
            on ? overlap / std::min(a.radius[i], a.radius[j]) : 0.0;
          largest = std::max(largest, fraction);
        }
        // 2. The laws over the block's arrays.
#pragma omp simd
      for (std::size_t k = 0; k < m; ++k)
        {
          const std::size_t  p     = begin + k;
          const double       nx    = nx_[k];
          const double       ny    = ny_[k];
          const double       arm_i = arm_i_[k];
          const double       arm_j = arm_j_[k];
          const PairResponse r     = pair_response<Normal, Damping, Tangential>(
            on_[k] != 0.0,
            overlap_[k],
            ri_[k],
            rj_[k],
            nx,
            ny,
            arm_i * nx,
            arm_i * ny,
            -arm_j * nx,
            -arm_j * ny,
            dvx_[k],
            dvy_[k],
            wi_[k],
            wj_[k],
            mass_[k],
            a.template properties<one_material>(a.pi[p], a.pj[p]),
            dt_spring,
            a.displacement[p]);
          a.fx[p]       = r.fx;
          a.fy[p]       = r.fy;
          a.torque_i[p] = r.torque_i;
          a.torque_j[p] = r.torque_j;
        }
      // 3. The contact flags: a byte store in loop 1 or 2 would make GCC
      // vectorise that loop 32 pairs wide (the width of a byte vector), and
      // its doubles would then take 8 registers each.
      for (std::size_t k = 0; k < m; ++k)
        a.touching[begin + k] = on_[k] != 0.0 ? 1 : 0;
      return largest;
    };
    return max_over(n_blocks, n_pairs > parallel_threshold, block);
  }


  template <typename Normal, typename Damping, typename Tangential>
  double
  System::disk_pair_forces(const double dt_spring)
  {
    return material_list.size() == 1 ?
             disk_pair_loop<Normal, Damping, Tangential, true>(dt_spring) :
             disk_pair_loop<Normal, Damping, Tangential, false>(dt_spring);
  }


  namespace
  {
    // The forms of the tracking step in tracked_pair_loop's geometry.
    constexpr int one_step_form = 0, two_step_form = 1, either_form = 2;
  } // namespace


  template <typename Normal,
            typename Damping,
            typename Tangential,
            bool one_material,
            int  kind>
  double
  System::tracked_pair_loop(const double dt_spring, std::uint8_t *many)
  {
    // The pairs with an ellipse whose warm normal needs at most the tracking
    // step (track_warm_normal_once, or track_warm_normal for a normal that
    // turns faster, §2.2), or still separates them, or whose bounding
    // circles are apart: most pairs of a specimen in every step.
    // Like disk_pair_loop, every pair runs the same arithmetic and selects
    // its result; a pair that needs the full solve is flagged in
    // `shape_slow` and left to shape_pair_loop (its history and normal
    // untouched here). A disk takes part as an ellipse with a = b = r.
    //
    // As in disk_pair_loop, the pairs go in blocks of tracked_block, each in
    // three loops: the geometry (the gathers and the tracking step) into
    // arrays of the block, the laws over those arrays, then the byte stores
    // of the flags. One loop with the byte stores was vectorised 32 pairs
    // wide on AVX2, and more than half of its instructions went to the stack
    // (tests/bench/notes/dem-kernel.md, "The tracked pairs in blocks"). The
    // geometry loop evaluates the common-normal terms once a pair; the pairs
    // it marks `turning` (a Newton step longer than tracking_step) take the
    // two-step tracking after it, one at a time (about 10⁻⁵ of the pairs of
    // a settled specimen; "One evaluation a pair" there). A block in which
    // many_turning or more pairs turned in the last step runs both forms
    // vectorised instead (a specimen in motion). What a pair gets depends
    // on its own data only, not on the path, so the results are the same
    // bits for any block, build and thread count.
    //
    // One call runs the pairs of one kind (build_pair_index); in the pairs
    // of an ellipse and a disk, the disk is a RoundBody (w = R = r exactly,
    // without its axis), and `many` is the kind's first entry of
    // shape_block_turning.
    constexpr bool    round_i     = kind == disk_ellipse;
    constexpr bool    round_j     = kind == ellipse_disk;
    const PairArrays  a           = pair_arrays();
    const std::size_t first_shape = n_disk_pairs();
    const std::size_t first       = pair_kind_begin[kind];
    const std::size_t n_shape     = pair_kind_begin[kind + 1] - first;
    const std::size_t n_blocks = (n_shape + tracked_block - 1) / tracked_block;
    // The pairs' flags, from the kind's first pair on.
    std::uint8_t *slow = shape_slow.data() + (first - first_shape);
    // One block; always inlined, or the loops stay scalar.
    const auto block =
      [a, slow, many, first, n_shape, dt_spring](const std::size_t b)
        __attribute__((always_inline))
    {
      const std::size_t  begin = b * tracked_block;
      const std::size_t  m     = std::min(tracked_block, n_shape - begin);
      alignas(64) double on_[tracked_block], fast_[tracked_block];
      alignas(64) double overlap_[tracked_block];
      alignas(64) double ra_[tracked_block], rb_[tracked_block];
      alignas(64) double nx_[tracked_block], ny_[tracked_block];
      alignas(64) double rix_[tracked_block], riy_[tracked_block];
      alignas(64) double rjx_[tracked_block], rjy_[tracked_block];
      alignas(64) double dvx_[tracked_block], dvy_[tracked_block];
      alignas(64) double wi_[tracked_block], wj_[tracked_block];
      alignas(64) double mass_[tracked_block];
      alignas(64) double turning_[tracked_block];
      // 1. Geometry: the gathers, the tracking step, the flags, the contact
      // point and the kept normal. `form`: one_step (track_warm_normal_once,
      // marking the turning pairs), two_steps (track_warm_normal, for a
      // pair the one-step form marked turning) or either
      // (track_warm_normal_either: each pair as its step calls for).
      const auto geometry = [&](const std::size_t k, const auto form_tag)
        __attribute__((always_inline))
      {
        constexpr int       form      = decltype(form_tag)::value;
        constexpr bool      two_steps = form == two_step_form;
        const std::size_t   p         = first + begin + k;
        const std::uint32_t i         = a.pi[p];
        const std::uint32_t j         = a.pj[p];
        const double        dx        = a.x[j] - a.x[i];
        const double        dy        = a.y[j] - a.y[i];
        // A particle's bounding radius is its semi-major axis (a disk's
        // radius its semi-minor one too).
        const double major_i = a.radius[i];
        const double major_j = a.radius[j];
        const double minor_i = round_i ? major_i : a.semi_minor[i];
        const double minor_j = round_j ? major_j : a.semi_minor[j];
        const double reach   = major_i + major_j;
        const bool   apart   = dx * dx + dy * dy >= reach * reach;
        // The warm normal: zero for a new contact, of length 2 a separating
        // axis from a cold start (pair_geometry's conventions). A turning
        // pair's is still the last step's: the one-step pass keeps it.
        const double warm_x    = a.normal[p].x;
        const double warm_y    = a.normal[p].y;
        const double length_sq = warm_x * warm_x + warm_y * warm_y;
        const bool   has_warm  = length_sq > 0.0;
        const bool   axis_only = length_sq > 2.0;
        const double scale     = axis_only ? 0.5 : 1.0;
        const double nx0       = has_warm ? scale * warm_x : 1.0;
        const double ny0       = has_warm ? scale * warm_y : 0.0;
        // The semi-axes are in locals: std::min of two loads through the
        // pointers is a conditional load, which keeps the loop scalar.
        const auto body = [&a](const std::uint32_t n,
                               const double        major,
                               const double        minor,
                               const auto          round_tag)
          __attribute__((always_inline))
        {
          if constexpr (decltype(round_tag)::value)
            return RoundBody{major};
          else
            return TrackedBody{major, minor, a.axis_x[n], a.axis_y[n]};
        };
        const auto body_i =
          body(i, major_i, minor_i, std::bool_constant<round_i>());
        const auto body_j =
          body(j, major_j, minor_j, std::bool_constant<round_j>());
        bool                turns = false;
        const TrackedNormal tn =
          form == two_step_form ?
            track_warm_normal(nx0, ny0, dx, dy, body_i, body_j) :
          form == one_step_form ?
            track_warm_normal_once(nx0, ny0, dx, dy, body_i, body_j, turns) :
            track_warm_normal_either(nx0, ny0, dx, dy, body_i, body_j, turns);
        // The smallest semi-axis (a >= b for every particle, System's
        // checks).
        const double smaller_minor = std::min(minor_i, minor_j);
        // Two circles take disk_disk_contact in the full solve, exactly.
        // (`&` and `|`: the comparisons all run, as in track_warm_normal.)
        const bool round     = (major_i == minor_i) & (major_j == minor_j);
        const bool solvable  = !apart & !round & has_warm;
        const bool separated = solvable & tn.separated;
        const bool shallow = tn.overlap <= max_relative_overlap * smaller_minor;
        const bool tracked = solvable & !axis_only & tn.tracked & shallow;
        const bool fast    = apart | separated | tracked;
        const bool on      = tracked & (tn.overlap > 0.0);
        if (!two_steps)
          turning_[k] = solvable & !axis_only & turns ? 1.0 : 0.0;
        // A pair not in contact evaluates the laws at harmless values.
        const double rix = on ? tn.offset_x : 0.0;
        const double riy = on ? tn.offset_y : 0.0;
        on_[k]           = on ? 1.0 : 0.0;
        fast_[k]         = fast ? 1.0 : 0.0;
        overlap_[k]      = on ? tn.overlap : 0.5 * smaller_minor;
        ra_[k]           = tn.radius_a;
        rb_[k]           = tn.radius_b;
        nx_[k]           = on ? tn.normal_x : 1.0;
        ny_[k]           = on ? tn.normal_y : 0.0;
        rix_[k]          = rix;
        riy_[k]          = riy;
        rjx_[k]          = rix - dx;
        rjy_[k]          = riy - dy;
        dvx_[k]          = a.vx[j] - a.vx[i];
        dvy_[k]          = a.vy[j] - a.vy[i];
        wi_[k]           = a.omega[i];
        wj_[k]           = a.omega[j];
        mass_[k]         = 1.0 / (a.inv_mass[i] + a.inv_mass[j]);
        a.point[p].x     = a.x[i] + rix;
        a.point[p].y     = a.y[i] + riy;
        // Kept: apart (the warm normal stays); separated (the unit normal);
        // tracked (the turned normal); slow or turning (untouched here).
        a.normal[p].x = tracked ? tn.normal_x : separated ? nx0 : warm_x;
        a.normal[p].y = tracked ? tn.normal_y : separated ? ny0 : warm_y;
        return on ? tn.overlap / smaller_minor : 0.0;
      };
      double      largest   = 0;
      std::size_t n_turning = 0;
      using One             = std::integral_constant<int, one_step_form>;
      using Two             = std::integral_constant<int, two_step_form>;
      using Either          = std::integral_constant<int, either_form>;
      if (many[b] != 0)
        {
#pragma omp simd reduction(max : largest)
          for (std::size_t k = 0; k < m; ++k)
            largest = std::max(largest, geometry(k, Either()));
          for (std::size_t k = 0; k < m; ++k)
            n_turning += turning_[k] != 0.0;
        }
      else
        {
#pragma omp simd reduction(max : largest)
          for (std::size_t k = 0; k < m; ++k)
            largest = std::max(largest, geometry(k, One()));
          // The turning pairs again, with two steps (their first pass gave
          // them no contact and kept their normal).
          for (std::size_t k = 0; k < m; ++k)
            if (turning_[k] != 0.0)
              {
                ++n_turning;
                largest = std::max(largest, geometry(k, Two()));
              }
        }
      many[b] = n_turning >= many_turning ? 1 : 0;
      // 2. The laws over the block's arrays; a slow pair's history stays.
#pragma omp      simd
      for (std::size_t k = 0; k < m; ++k)
        {
               const std::size_t  p            = first + begin + k;
               double             displacement = a.displacement[p];
               const PairResponse r = pair_response<Normal, Damping, Tangential>(
            on_[k] != 0.0,
            overlap_[k],
            ra_[k],
            rb_[k],
            nx_[k],
            ny_[k],
            rix_[k],
            riy_[k],
            rjx_[k],
            rjy_[k],
            dvx_[k],
            dvy_[k],
            wi_[k],
            wj_[k],
            mass_[k],
            a.template properties<one_material>(a.pi[p], a.pj[p]),
            dt_spring,
            displacement);
               a.fx[p]       = r.fx;
               a.fy[p]       = r.fy;
               a.torque_i[p] = r.torque_i;
               a.torque_j[p] = r.torque_j;
               a.displacement[p] =
            fast_[k] != 0.0 ? displacement : a.displacement[p];
        }
      // 3. The flags: a byte store in loop 1 or 2 would make GCC vectorise
      // that loop 32 pairs wide.
      for (std::size_t k = 0; k < m; ++k)
        {
               a.touching[first + begin + k] = on_[k] != 0.0 ? 1 : 0;
               slow[begin + k]               = fast_[k] != 0.0 ? 0 : 1;
        }
      return largest;
    };
    return max_over(n_blocks, n_shape > parallel_threshold, block);
  }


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


  template <typename Normal, typename Damping, typename Tangential>
  double
  System::shape_pair_forces(const double dt_spring)
  {
    shape_slow.resize(pair_i.size() - n_disk_pairs());
    if (shape_slow.empty())
      {
        slow_pairs.clear();
        return 0.0; // no pair with an ellipse: no OpenMP region either
      }
    // The kinds with an ellipse, each in its own blocks of
    // shape_block_turning.
    const auto n_blocks = [this](const int kind) {
      const std::size_t n = pair_kind_begin[kind + 1] - pair_kind_begin[kind];
      return (n + tracked_block - 1) / tracked_block;
    };
    shape_block_turning.resize(n_blocks(ellipse_disk) + n_blocks(disk_ellipse) +
                                 n_blocks(ellipse_ellipse),
                               0);
    const bool    one_material = material_list.size() == 1;
    std::uint8_t *many         = shape_block_turning.data();
    double        tracked      = 0;
    const auto    run          = [&](const auto kind_tag) {
      constexpr int kind = decltype(kind_tag)::value;
      double        fraction;
      if (one_material)
        fraction =
          tracked_pair_loop<Normal, Damping, Tangential, true, kind>(dt_spring,
                                                                     many);
      else
        fraction =
          tracked_pair_loop<Normal, Damping, Tangential, false, kind>(dt_spring,
                                                                      many);
      tracked = std::max(tracked, fraction);
      many += n_blocks(kind);
    };
    run(std::integral_constant<int, ellipse_disk>());
    run(std::integral_constant<int, disk_ellipse>());
    run(std::integral_constant<int, ellipse_ellipse>());
    return std::max(tracked,
                    shape_pair_loop<Normal, Damping, Tangential>(dt_spring));
  }


  template <typename Normal, typename Damping, typename Tangential>
  void
  System::compute_forces(const double dt_spring)
  {
    ParticleStore &s = store;

    // Particle pairs (§2.3–2.4): every pair writes the force on j and both
    // torques into its own slots; the sums per particle follow in pair
    // order, so the result does not depend on the thread count. Disk pairs
    // take the vectorised kernel; pairs with an ellipse the vectorised
    // tracking step, or else the full common-normal solve.
    double max_fraction =
      std::max(disk_pair_forces<Normal, Damping, Tangential>(dt_spring),
               shape_pair_forces<Normal, Damping, Tangential>(dt_spring));

    // Both shares per particle: its own pairs, then those where it is the
    // second member, each in pair order.
    const std::size_t n      = s.size();
    const auto        gather = [&](const std::size_t k) {
      double     fx = 0, fy = 0, torque = 0;
      const auto add_own = [&](const std::uint32_t begin,
                               const std::uint32_t end) {
        for (std::uint32_t p = begin; p < end; ++p)
          {
            fx -= pair_fx[p];
            fy -= pair_fy[p];
            torque += pair_torque_i[p];
          }
      };
      add_own(pair_start[k], pair_start[k + 1]);
      for (std::uint32_t e = shape_own_start[k]; e < shape_own_start[k + 1];
           ++e)
        {
          const std::uint32_t p = shape_own_pairs[e];
          fx -= pair_fx[p];
          fy -= pair_fy[p];
          torque += pair_torque_i[p];
        }
      for (std::uint32_t e = j_pair_start[k]; e < j_pair_start[k + 1]; ++e)
        {
          const std::uint32_t p = j_pairs[e];
          fx += pair_fx[p];
          fy += pair_fy[p];
          torque += pair_torque_j[p];
        }
      s.fx[k]     = fx;
      s.fy[k]     = fy;
      s.torque[k] = torque;
    };
    for_each_index(n, n > parallel_threshold, gather);

    // Particle–wall contacts (wall_contacts.cc), after the gather: they add
    // to the particles' sums.
    max_overlap_fraction =
      std::max(max_fraction, (this->*wall_force_function)(dt_spring));
  }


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
              });
    return result;
  }
} // namespace dem
