// The kernels of the particle-pair forces (doc/design.md §2.2–2.4), as
// member templates of System: the branch-free loops of the disk pairs and of
// the tracked pairs with an ellipse, and compute_forces(), which runs them
// and gathers the pair forces per particle.
//
// No include guard: pair_forces.cc includes this twice, with
// DEM_KERNEL_NAME(n) defined as n for the build's instruction set, and, in a
// build for the generic x86-64 (DEMFEM_NATIVE=OFF), once more with n_avx2
// inside a region compiled for AVX2, which runs on CPUs that have it
// (dem/kernel_set.h). Both copies are the same source, compiled without
// fused operations, so they give the same bits.
#ifndef DEM_KERNEL_NAME
#  error "pair_kernels.h needs DEM_KERNEL_NAME (see pair_forces.cc)"
#endif

namespace dem
{
  template <typename Normal,
            typename Damping,
            typename Tangential,
            bool one_material>
  double
  System::DEM_KERNEL_NAME(disk_pair_loop)(const double dt_spring)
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
    return DEM_KERNEL_NAME(
      max_over)(n_blocks, n_pairs > parallel_threshold, block);
  }


  template <typename Normal, typename Damping, typename Tangential>
  double
  System::DEM_KERNEL_NAME(disk_pair_forces)(const double dt_spring)
  {
    return material_list.size() == 1 ?
             DEM_KERNEL_NAME(disk_pair_loop)<Normal, Damping, Tangential, true>(
               dt_spring) :
             DEM_KERNEL_NAME(
               disk_pair_loop)<Normal, Damping, Tangential, false>(dt_spring);
  }

  template <typename Normal,
            typename Damping,
            typename Tangential,
            bool one_material,
            int  kind>
  double
  System::DEM_KERNEL_NAME(tracked_pair_loop)(const double  dt_spring,
                                             std::uint8_t *many)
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
    return DEM_KERNEL_NAME(
      max_over)(n_blocks, n_shape > tracked_parallel_threshold, block);
  }


  template <typename Normal, typename Damping, typename Tangential>
  double
  System::DEM_KERNEL_NAME(shape_pair_forces)(const double dt_spring)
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
        fraction = DEM_KERNEL_NAME(
          tracked_pair_loop)<Normal, Damping, Tangential, true, kind>(dt_spring,
                                                                      many);
      else
        fraction = DEM_KERNEL_NAME(
          tracked_pair_loop)<Normal, Damping, Tangential, false, kind>(
          dt_spring, many);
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
  System::DEM_KERNEL_NAME(compute_forces)(const double dt_spring)
  {
    ParticleStore &s = store;

    // Particle pairs (§2.3–2.4): every pair writes the force on j and both
    // torques into its own slots; the sums per particle follow in pair
    // order, so the result does not depend on the thread count. Disk pairs
    // take the vectorised kernel; pairs with an ellipse the vectorised
    // tracking step, or else the full common-normal solve.
    double max_fraction = std::max(DEM_KERNEL_NAME(disk_pair_forces) < Normal,
                                   Damping,
                                   Tangential > (dt_spring),
                                   DEM_KERNEL_NAME(shape_pair_forces) < Normal,
                                   Damping,
                                   Tangential > (dt_spring));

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
    DEM_KERNEL_NAME(for_each_index)(n, n > parallel_threshold, gather);

    // Particle–wall contacts (wall_contacts.cc), after the gather: they add
    // to the particles' sums.
    max_overlap_fraction =
      std::max(max_fraction, (this->*wall_force_function)(dt_spring));
  }
} // namespace dem
