// The Verlet list of the System (doc/design.md §2.5, "Neighbours"): the
// skin criterion, the cell grid, the candidate particle pairs and
// particle–segment pairs with their history carried over, the spatial sort
// of the particles, and the pair index the force loops and the gather use.
#include <dem/exceptions.h>
#include <dem/system.h>

#include "system_internals.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <type_traits>

namespace dem
{
  using namespace system_internals;

  namespace
  {
    /// Key of a particle pair by persistent ids, order-independent.
    std::uint64_t
    pair_key(const std::uint32_t id_a, const std::uint32_t id_b)
    {
      const std::uint32_t lo = std::min(id_a, id_b);
      const std::uint32_t hi = std::max(id_a, id_b);
      return (static_cast<std::uint64_t>(lo) << 32) | hi;
    }

    std::uint64_t
    wall_pair_key(const std::uint32_t id,
                  const std::uint32_t wall,
                  const std::uint32_t segment)
    {
      return (static_cast<std::uint64_t>(id) << 32) |
             (static_cast<std::uint64_t>(wall) << 20) | segment;
    }

    struct SavedHistory
    {
      std::uint64_t key;
      double        displacement;
      Vec2          normal;

      bool
      operator<(const SavedHistory &other) const
      {
        return key < other.key;
      }
    };

    const SavedHistory *
    find_history(const std::vector<SavedHistory> &saved,
                 const std::uint64_t              key)
    {
      const auto it =
        std::lower_bound(saved.begin(), saved.end(), SavedHistory{key, 0, {}});
      return (it != saved.end() && it->key == key) ? &*it : nullptr;
    }

    double
    point_segment_distance_sq(const Vec2 c, const Vec2 a, const Vec2 b)
    {
      const Vec2   e    = b - a;
      const double len2 = norm_squared(e);
      double       t    = len2 > 0 ? dot(c - a, e) / len2 : 0.0;
      t                 = std::clamp(t, 0.0, 1.0);
      return norm_squared(c - (a + t * e));
    }
  } // namespace


  std::vector<PairHistory>
  System::pair_history() const
  {
    std::vector<PairHistory> history;
    for (std::size_t p = 0; p < pair_i.size(); ++p)
      if (pair_touching[p])
        {
          const std::uint32_t a = store.id[pair_i[p]];
          const std::uint32_t b = store.id[pair_j[p]];
          history.push_back({std::min(a, b),
                             std::max(a, b),
                             pair_displacement[p],
                             a > b ? -pair_normal[p] : pair_normal[p]});
        }
    std::sort(history.begin(),
              history.end(),
              [](const PairHistory &x, const PairHistory &y) {
                return pair_key(x.id_a, x.id_b) < pair_key(y.id_a, y.id_b);
              });
    return history;
  }


  void
  System::set_pair_history(const std::vector<PairHistory> &history)
  {
    std::vector<SavedHistory> saved;
    saved.reserve(history.size());
    for (const PairHistory &h : history)
      saved.push_back({pair_key(h.id_a, h.id_b),
                       h.displacement,
                       h.id_a > h.id_b ? -h.normal : h.normal});
    std::sort(saved.begin(), saved.end());
    for (std::size_t p = 0; p < pair_i.size(); ++p)
      {
        const std::uint32_t a = store.id[pair_i[p]];
        const std::uint32_t b = store.id[pair_j[p]];
        if (const SavedHistory *h = find_history(saved, pair_key(a, b)))
          {
            pair_displacement[p] = h->displacement;
            pair_normal[p]       = a > b ? -h->normal : h->normal;
            pair_touching[p]     = 1;
          }
      }
    (this->*force_function)(0.0);
  }


  bool
  System::needs_rebuild() const
  {
    double max_wall_sq = 0;
    for (std::size_t w = 0; w < wall_list.size(); ++w)
      for (std::size_t k = 0; k < wall_list[w].points.size(); ++k)
        max_wall_sq = std::max(max_wall_sq,
                               norm_squared(wall_list[w].points[k] -
                                            wall_reference_points[w][k]));
    const double d = std::sqrt(max_displacement_sq);
    return 2.0 * d > skin || d + std::sqrt(max_wall_sq) > skin;
  }


  void
  System::sort_spatially(const std::vector<std::uint32_t> &cell_of_particle,
                         const std::size_t                 n_cells)
  {
    // Counting sort by cell: particles of one cell become contiguous, so
    // the pair loop walks memory in order.
    std::vector<std::uint32_t> start(n_cells + 1, 0);
    for (const std::uint32_t c : cell_of_particle)
      ++start[c + 1];
    std::partial_sum(start.begin(), start.end(), start.begin());
    std::vector<std::uint32_t> new_to_old(store.size());
    for (std::uint32_t i = 0; i < store.size(); ++i)
      new_to_old[start[cell_of_particle[i]]++] = i;
    store.permute(new_to_old);
  }


  void
  System::rebuild_neighbors()
  {
    const std::size_t n = store.size();

    // 1. The history of touching contacts, keyed by persistent ids; the
    //    stored normal angle is made to point from the lower id.
    std::vector<SavedHistory> saved;
    for (std::size_t p = 0; p < pair_i.size(); ++p)
      if (pair_touching[p])
        {
          const std::uint32_t a = store.id[pair_i[p]];
          const std::uint32_t b = store.id[pair_j[p]];
          saved.push_back({pair_key(a, b),
                           pair_displacement[p],
                           a > b ? -pair_normal[p] : pair_normal[p]});
        }
    std::sort(saved.begin(), saved.end());
    std::vector<SavedHistory> saved_walls;
    for (std::size_t c = 0; c < wall_pair_particle.size(); ++c)
      if (wall_pair_touching[c])
        saved_walls.push_back({wall_pair_key(store.id[wall_pair_particle[c]],
                                             wall_pair_wall[c],
                                             wall_pair_segment[c]),
                               wall_pair_displacement[c],
                               wall_pair_normal[c]});
    std::sort(saved_walls.begin(), saved_walls.end());

    // 2. The cell grid over the particles' bounding box; a cell holds the
    //    largest interaction distance. Its size is capped at ~4N cells.
    double x_min = infinity, y_min = infinity;
    double x_max = -infinity, y_max = -infinity, r_max = 0;
    for (std::size_t i = 0; i < n; ++i)
      {
        x_min = std::min(x_min, store.x[i]);
        x_max = std::max(x_max, store.x[i]);
        y_min = std::min(y_min, store.y[i]);
        y_max = std::max(y_max, store.y[i]);
        r_max = std::max(r_max, store.radius[i]);
      }
    // At most ~4N cells, counted in double so that a particle far away
    // cannot overflow the cell count.
    double       cell      = 2.0 * r_max + skin;
    const double extent_x  = x_max - x_min;
    const double extent_y  = y_max - y_min;
    const double max_cells = 4.0 * static_cast<double>(n) + 64.0;
    if (!std::isfinite(extent_x) || !std::isfinite(extent_y))
      throw Error("particle positions are not finite (an unstable run?)");
    auto cells_of = [&](const double size) {
      return (std::floor(extent_x / size) + 1.0) *
             (std::floor(extent_y / size) + 1.0);
    };
    if (cells_of(cell) > max_cells)
      cell *= std::sqrt(cells_of(cell) / max_cells);
    while (cells_of(cell) > max_cells)
      cell *= 1.1;
    auto dims = [&](const double size) {
      return std::pair<std::size_t, std::size_t>{
        static_cast<std::size_t>(extent_x / size) + 1,
        static_cast<std::size_t>(extent_y / size) + 1};
    };
    const auto [nx, ny]        = dims(cell);
    const std::size_t n_cells  = nx * ny;
    const double      inv_cell = 1.0 / cell;
    auto              cell_x   = [&](const double x) {
      return std::min(static_cast<std::size_t>((x - x_min) * inv_cell), nx - 1);
    };
    auto cell_y = [&](const double y) {
      return std::min(static_cast<std::size_t>((y - y_min) * inv_cell), ny - 1);
    };
    std::vector<std::uint32_t> cell_of(n);
    for (std::size_t i = 0; i < n; ++i)
      cell_of[i] = static_cast<std::uint32_t>(cell_x(store.x[i]) +
                                              nx * cell_y(store.y[i]));

    if (params.sort_interval > 0 && n_rebuilds_ % params.sort_interval == 0)
      {
        // Sorted with the cell index across the shorter side of the grid
        // varying fastest: neighbouring lines of cells then lie about
        // min(nx, ny) cells apart in memory (a slab of 10^6 particles
        // would otherwise put rows ~10^4 particles apart).
        if (nx > ny)
          {
            std::vector<std::uint32_t> key(n);
            for (std::size_t i = 0; i < n; ++i)
              key[i] = static_cast<std::uint32_t>(cell_of[i] / nx +
                                                  ny * (cell_of[i] % nx));
            sort_spatially(key, n_cells);
            for (std::size_t i = 0; i < n; ++i)
              cell_of[i] = static_cast<std::uint32_t>(cell_x(store.x[i]) +
                                                      nx * cell_y(store.y[i]));
          }
        else
          {
            sort_spatially(cell_of, n_cells);
            std::sort(cell_of.begin(), cell_of.end());
          }
      }
    ++n_rebuilds_;

    std::vector<std::uint32_t> cell_start(n_cells + 1, 0);
    for (const std::uint32_t c : cell_of)
      ++cell_start[c + 1];
    std::partial_sum(cell_start.begin(), cell_start.end(), cell_start.begin());
    std::vector<std::uint32_t> cell_list(n);
    {
      std::vector<std::uint32_t> fill(cell_start.begin(), cell_start.end() - 1);
      for (std::uint32_t i = 0; i < n; ++i)
        cell_list[fill[cell_of[i]]++] = i;
    }

    // 3. Candidate pairs: own cell (j > i) and four forward cells, in a
    //    count pass and a fill pass so the order is thread-independent.
    static constexpr int forward[4][2] = {{1, 0}, {-1, 1}, {0, 1}, {1, 1}};
    auto                 visit = [&](const std::uint32_t i, auto &&emit) {
      const std::size_t cx = cell_of[i] % nx;
      const std::size_t cy = cell_of[i] / nx;
      const double      xi = store.x[i], yi = store.y[i];
      const double      ri    = store.radius[i] + skin;
      auto              check = [&](const std::uint32_t j) {
        const double dx  = store.x[j] - xi;
        const double dy  = store.y[j] - yi;
        const double cut = ri + store.radius[j];
        if (dx * dx + dy * dy < cut * cut)
          emit(j);
      };
      const std::size_t c = cell_of[i];
      for (std::uint32_t k = cell_start[c]; k < cell_start[c + 1]; ++k)
        if (cell_list[k] > i)
          check(cell_list[k]);
      for (const auto &o : forward)
        {
          const long qx = static_cast<long>(cx) + o[0];
          const long qy = static_cast<long>(cy) + o[1];
          if (qx < 0 || qx >= static_cast<long>(nx) ||
              qy >= static_cast<long>(ny))
            continue;
          const std::size_t q =
            static_cast<std::size_t>(qx) + nx * static_cast<std::size_t>(qy);
          for (std::uint32_t k = cell_start[q]; k < cell_start[q + 1]; ++k)
            check(cell_list[k]);
        }
    };
    std::vector<std::uint32_t> count(n + 1, 0);
#pragma omp parallel for schedule(dynamic, 512) if (n > parallel_threshold)
    for (std::size_t i = 0; i < n; ++i)
      {
        std::uint32_t found = 0;
        visit(static_cast<std::uint32_t>(i), [&](std::uint32_t) { ++found; });
        count[i + 1] = found;
      }
    std::partial_sum(count.begin(), count.end(), count.begin());
    const std::size_t n_pairs = count[n];
    pair_i.resize(n_pairs);
    pair_j.resize(n_pairs);
#pragma omp parallel for schedule(dynamic, 512) if (n > parallel_threshold)
    for (std::size_t i = 0; i < n; ++i)
      {
        std::uint32_t slot = count[i];
        visit(static_cast<std::uint32_t>(i), [&](const std::uint32_t j) {
          pair_i[slot] = static_cast<std::uint32_t>(i);
          pair_j[slot] = j;
          ++slot;
        });
      }

    // 4. History transfer.
    pair_displacement.assign(n_pairs, 0.0);
    pair_normal.assign(n_pairs, Vec2{});
    pair_touching.assign(n_pairs, 0);
    pair_fx.assign(n_pairs, 0.0);
    pair_fy.assign(n_pairs, 0.0);
    pair_torque_j.assign(n_pairs, 0.0);
    pair_point.assign(n_pairs, Vec2{});
    if (!saved.empty())
      {
#pragma omp parallel for schedule(static) if (n_pairs > parallel_threshold)
        for (std::size_t p = 0; p < n_pairs; ++p)
          {
            const std::uint32_t a = store.id[pair_i[p]];
            const std::uint32_t b = store.id[pair_j[p]];
            if (const SavedHistory *h = find_history(saved, pair_key(a, b)))
              {
                pair_displacement[p] = h->displacement;
                pair_normal[p]       = a > b ? -h->normal : h->normal;
                pair_touching[p]     = 1;
              }
          }
      }
    build_pair_index();

    // 5. Candidate particle–segment pairs: segments binned into the cells
    //    their inflated bounding boxes cover.
    const double               reach = r_max + skin;
    std::vector<std::uint32_t> segment_cell_count(n_cells + 1, 0);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> binned; // (w, k)
    std::vector<std::uint32_t>                           binned_cell;
    for (std::uint32_t w = 0; w < wall_list.size(); ++w)
      for (std::uint32_t k = 0; k < wall_list[w].n_segments(); ++k)
        {
          const Vec2   a    = wall_list[w].segment_start(k);
          const Vec2   b    = wall_list[w].segment_end(k);
          const double lo_x = std::min(a.x, b.x) - reach;
          const double hi_x = std::max(a.x, b.x) + reach;
          const double lo_y = std::min(a.y, b.y) - reach;
          const double hi_y = std::max(a.y, b.y) + reach;
          if (hi_x < x_min || lo_x > x_max || hi_y < y_min || lo_y > y_max)
            continue;
          for (std::size_t qy = cell_y(std::max(lo_y, y_min));
               qy <= cell_y(std::min(hi_y, y_max));
               ++qy)
            for (std::size_t qx = cell_x(std::max(lo_x, x_min));
                 qx <= cell_x(std::min(hi_x, x_max));
                 ++qx)
              {
                binned.emplace_back(w, k);
                binned_cell.push_back(static_cast<std::uint32_t>(qx + nx * qy));
                ++segment_cell_count[qx + nx * qy + 1];
              }
        }
    std::partial_sum(segment_cell_count.begin(),
                     segment_cell_count.end(),
                     segment_cell_count.begin());
    std::vector<std::pair<std::uint32_t, std::uint32_t>> cell_segments(
      binned.size());
    {
      std::vector<std::uint32_t> fill(segment_cell_count.begin(),
                                      segment_cell_count.end() - 1);
      for (std::size_t e = 0; e < binned.size(); ++e)
        cell_segments[fill[binned_cell[e]]++] = binned[e];
    }
    auto visit_walls = [&](const std::uint32_t i, auto &&emit) {
      const std::uint32_t c   = cell_of[i];
      const Vec2          ci  = store.position(i);
      const double        cut = store.radius[i] + skin;
      for (std::uint32_t e = segment_cell_count[c];
           e < segment_cell_count[c + 1];
           ++e)
        {
          const auto [w, k] = cell_segments[e];
          if (point_segment_distance_sq(ci,
                                        wall_list[w].segment_start(k),
                                        wall_list[w].segment_end(k)) <
              cut * cut)
            emit(w, k);
        }
    };
    std::vector<std::uint32_t> wall_count(n + 1, 0);
    if (!cell_segments.empty())
      {
#pragma omp parallel for schedule(dynamic, 512) if (n > parallel_threshold)
        for (std::size_t i = 0; i < n; ++i)
          {
            std::uint32_t found = 0;
            visit_walls(static_cast<std::uint32_t>(i),
                        [&](std::uint32_t, std::uint32_t) { ++found; });
            wall_count[i + 1] = found;
          }
      }
    std::partial_sum(wall_count.begin(), wall_count.end(), wall_count.begin());
    const std::size_t n_wall_pairs = wall_count[n];
    wall_pair_particle.resize(n_wall_pairs);
    wall_pair_wall.resize(n_wall_pairs);
    wall_pair_segment.resize(n_wall_pairs);
    if (n_wall_pairs > 0)
      {
#pragma omp parallel for schedule(dynamic, 512) if (n > parallel_threshold)
        for (std::size_t i = 0; i < n; ++i)
          {
            std::uint32_t slot = wall_count[i];
            visit_walls(static_cast<std::uint32_t>(i),
                        [&](const std::uint32_t w, const std::uint32_t k) {
                          wall_pair_particle[slot] =
                            static_cast<std::uint32_t>(i);
                          wall_pair_wall[slot]    = w;
                          wall_pair_segment[slot] = k;
                          ++slot;
                        });
          }
      }
    wall_pair_displacement.assign(n_wall_pairs, 0.0);
    wall_pair_normal.assign(n_wall_pairs, Vec2{});
    wall_pair_touching.assign(n_wall_pairs, 0);
    wall_pair_fx.assign(n_wall_pairs, 0.0);
    wall_pair_fy.assign(n_wall_pairs, 0.0);
    wall_pair_px.assign(n_wall_pairs, 0.0);
    wall_pair_py.assign(n_wall_pairs, 0.0);
    wall_pair_t.assign(n_wall_pairs, 0.0);
    wall_pair_stiffness.assign(n_wall_pairs, 0.0);
    wall_pair_contact_normal.assign(n_wall_pairs, Vec2{});
    for (std::size_t c = 0; c < n_wall_pairs; ++c)
      if (const SavedHistory *h =
            find_history(saved_walls,
                         wall_pair_key(store.id[wall_pair_particle[c]],
                                       wall_pair_wall[c],
                                       wall_pair_segment[c])))
        {
          wall_pair_displacement[c] = h->displacement;
          wall_pair_normal[c]       = h->normal;
          wall_pair_touching[c]     = 1;
        }

    // 6. Reference positions for the skin criterion.
    reference_x         = store.x;
    reference_y         = store.y;
    max_displacement_sq = 0;
    wall_reference_points.resize(wall_list.size());
    for (std::size_t w = 0; w < wall_list.size(); ++w)
      wall_reference_points[w] = wall_list[w].points;
  }


  void
  System::build_pair_index()
  {
    // The pairs in blocks of one kind each (pair_kind_of), each block in the
    // order of the pairs' first members, so that each kernel runs over a
    // contiguous range: two disks [0, n_disk_pairs()), then an ellipse and a
    // disk (the disk second, then first), then two ellipses
    // (pair_kind_begin). Particle i's own disk pairs are [pair_start[i],
    // pair_start[i+1]); shape_own_pairs lists its own pairs with an ellipse
    // (in pair order, so kind by kind), j_pairs the pairs in which it is
    // the second member.
    const std::size_t n       = store.size();
    const std::size_t n_pairs = pair_i.size();
    const auto        kind    = [&](const std::size_t p) {
      return pair_kind_of(store.shape[pair_i[p]] == Shape::ellipse,
                          store.shape[pair_j[p]] == Shape::ellipse);
    };
    // Sorted by (kind, first member), stably; a rebuild's pairs are
    // already in first-member order, a restored state's may be in any.
    const auto key = [&](const std::size_t p) {
      return std::make_pair(kind(p), pair_i[p]);
    };
    bool sorted = true;
    for (std::size_t p = 1; p < n_pairs && sorted; ++p)
      sorted = !(key(p) < key(p - 1));
    if (!sorted)
      {
        std::vector<std::uint32_t> order(n_pairs);
        std::iota(order.begin(), order.end(), 0u);
        std::stable_sort(order.begin(),
                         order.end(),
                         [&](const std::uint32_t a, const std::uint32_t b) {
                           return key(a) < key(b);
                         });
        const auto permuted = [&](auto &values) {
          std::remove_reference_t<decltype(values)> result(values.size());
          for (std::size_t k = 0; k < order.size(); ++k)
            result[k] = values[order[k]];
          values.swap(result);
        };
        permuted(pair_i);
        permuted(pair_j);
        permuted(pair_displacement);
        permuted(pair_normal);
        permuted(pair_touching);
      }

    pair_kind_begin.fill(0);
    for (std::size_t p = 0; p < n_pairs; ++p)
      ++pair_kind_begin[kind(p) + 1];
    std::partial_sum(pair_kind_begin.begin(),
                     pair_kind_begin.end(),
                     pair_kind_begin.begin());
    const std::size_t first_shape = n_disk_pairs();

    pair_start.assign(n + 1, 0);
    shape_own_start.assign(n + 1, 0);
    j_pair_start.assign(n + 1, 0);
    for (std::size_t p = 0; p < n_pairs; ++p)
      {
        ++(p < first_shape ? pair_start : shape_own_start)[pair_i[p] + 1];
        ++j_pair_start[pair_j[p] + 1];
      }
    for (std::vector<std::uint32_t> *start :
         {&pair_start, &shape_own_start, &j_pair_start})
      std::partial_sum(start->begin(), start->end(), start->begin());
    // The lists in pair order.
    const auto list = [n_pairs](const std::vector<std::uint32_t> &start,
                                const std::vector<std::uint32_t> &member,
                                const std::size_t                 first,
                                std::vector<std::uint32_t>       &pairs) {
      pairs.resize(start.back());
      std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
      for (std::size_t p = first; p < n_pairs; ++p)
        pairs[fill[member[p]]++] = static_cast<std::uint32_t>(p);
    };
    list(shape_own_start, pair_i, first_shape, shape_own_pairs);
    list(j_pair_start, pair_j, 0, j_pairs);
    pair_torque_i.assign(n_pairs, 0.0);

    ellipse_index.clear();
    for (std::uint32_t i = 0; i < n; ++i)
      if (store.shape[i] == Shape::ellipse)
        ellipse_index.push_back(i);
  }
} // namespace dem
