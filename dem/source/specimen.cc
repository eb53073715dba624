#include <dem/exceptions.h>
#include <dem/portable_math.h>
#include <dem/specimen.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace dem
{
  namespace
  {
    constexpr double pi = 3.14159265358979323846;
    /// Largest number of particles a generator builds (ids are 32-bit and
    /// the System takes at most 2³¹ − 1 particles).
    constexpr std::size_t max_particles = (std::size_t(1) << 31) - 1;

    std::string
    to_string(const double value)
    {
      std::ostringstream s;
      s.precision(10);
      s << value;
      return s.str();
    }

    void
    require(const bool ok, const std::string &where, const std::string &what)
    {
      if (!ok)
        throw Error(where + ": " + what);
    }

    void
    require_positive(const double       value,
                     const std::string &where,
                     const std::string &name)
    {
      require(std::isfinite(value) && value > 0,
              where,
              name + " = " + to_string(value) + " must be a finite number > 0");
    }

    /**
     * Distance from the point (px, py), px, py ≥ 0, outside the ellipse
     * x²/a² + y²/b² = 1 to the ellipse (Eberly, "Distance from a point to an
     * ellipse"): the foot point is (a² px/(t + a²), b² py/(t + b²)) with t > 0
     * the root of F(t) = (a px/(t + a²))² + (b py/(t + b²))² − 1, which
     * decreases strictly on [0, ∞) from F(0) > 0; F ≤ 0 at
     * t = sqrt(a² px² + b² py²). Bisection to the last bit.
     */
    double
    point_ellipse_distance(const double a,
                           const double b,
                           const double px,
                           const double py)
    {
      const double a2 = a * a;
      const double b2 = b * b;
      auto         f  = [&](const double t) {
        const double u = a * px / (t + a2);
        const double v = b * py / (t + b2);
        return u * u + v * v - 1.0;
      };
      double lo = 0.0;
      double hi = std::sqrt(a2 * px * px + b2 * py * py);
      for (int k = 0; k < 2000; ++k)
        {
          const double mid = 0.5 * (lo + hi);
          if (!(mid > lo && mid < hi))
            break;
          (f(mid) > 0.0 ? lo : hi) = mid;
        }
      const double t = 0.5 * (lo + hi);
      return portable::hypot(px - a2 * px / (t + a2), py - b2 * py / (t + b2));
    }

    /**
     * b/r of the paper's ellipse (doc/design.md §2.1): in the frame of the
     * ellipse (a = 2, r = 1) the disk above it has its centre at (1, 2); the
     * distance of that centre to the ellipse falls strictly as b grows
     * (larger ellipses contain smaller ones), from 1.17 at b = 1 to
     * √5 − 2 at b = 2. Bisection of distance(b) = 1 to the last bit.
     */
    double
    compute_paper_ratio()
    {
      double lo = 1.0;
      double hi = 2.0;
      for (int k = 0; k < 200; ++k)
        {
          const double mid = 0.5 * (lo + hi);
          if (!(mid > lo && mid < hi))
            break;
          (point_ellipse_distance(2.0, mid, 1.0, 2.0) > 1.0 ? lo : hi) = mid;
        }
      // The end point whose distance is closer to 1.
      const double e_lo = point_ellipse_distance(2.0, lo, 1.0, 2.0) - 1.0;
      const double e_hi = point_ellipse_distance(2.0, hi, 1.0, 2.0) - 1.0;
      return std::abs(e_lo) <= std::abs(e_hi) ? lo : hi;
    }

    /// Partial Fisher–Yates shuffle: the first `count` entries of `items`
    /// become a uniform random choice of `count` of them (portable draws).
    template <typename T>
    void
    choose_first(std::vector<T>   &items,
                 const std::size_t count,
                 std::mt19937     &rng)
    {
      for (std::size_t k = 0; k < count; ++k)
        {
          const std::size_t j = k + uniform_index(rng, items.size() - k);
          std::swap(items[k], items[j]);
        }
    }
  } // namespace



  double
  uniform_real(std::mt19937 &rng)
  {
    // genrand_res53: 27 + 26 random bits; exact in double arithmetic.
    const std::uint32_t high = static_cast<std::uint32_t>(rng()) >> 5;
    const std::uint32_t low  = static_cast<std::uint32_t>(rng()) >> 6;
    return (high * 67108864.0 + low) * (1.0 / 9007199254740992.0);
  }



  std::uint32_t
  uniform_index(std::mt19937 &rng, const std::uint64_t n)
  {
    constexpr std::uint64_t range = std::uint64_t(1) << 32;
    if (n == 0 || n > range)
      throw Error("uniform_index: n = " + std::to_string(n) +
                  " must lie in [1, 2^32]");
    const std::uint64_t limit = range - range % n; // a multiple of n
    for (;;)
      {
        const std::uint64_t u = static_cast<std::uint32_t>(rng());
        if (u < limit)
          return static_cast<std::uint32_t>(u % n);
      }
  }



  double
  paper_ellipse_minor_axis(const double radius)
  {
    require_positive(radius, "paper ellipse", "radius");
    static const double ratio = compute_paper_ratio();
    return ratio * radius;
  }



  ParticleStore
  make_regular_arrangement(const RegularArrangementParameters &p,
                           RegularArrangementSummary          *summary)
  {
    // doc/design.md §2.1: the seed's Fig. 1.
    const std::string where = "regular arrangement";
    require_positive(p.radius, where, "radius");
    require(std::isfinite(p.origin.x) && std::isfinite(p.origin.y),
            where,
            "the origin must be finite");
    require(p.columns > 0 && p.rows > 0,
            where,
            "columns = " + std::to_string(p.columns) +
              " and rows = " + std::to_string(p.rows) + " must be > 0");
    require(std::size_t(p.columns) * p.rows <= max_particles,
            where,
            "too many lattice sites (at most 2^31 - 1)");
    require(std::isfinite(p.ellipse_fraction) && p.ellipse_fraction >= 0 &&
              p.ellipse_fraction <= 0.5,
            where,
            "ellipse fraction = " + to_string(p.ellipse_fraction) +
              " must lie in [0, 0.5] (0.5: every pair of one checkerboard "
              "colour)");
    require_positive(p.disk_density, where, "disk density");
    require_positive(p.ellipse_density, where, "ellipse density");

    const double      r             = p.radius;
    const double      spacing       = 2.0 * r;
    const double      b             = paper_ellipse_minor_axis(r);
    const std::size_t pairs_per_row = p.columns / 2;
    const std::size_t n_pairs       = std::size_t(p.rows) * pairs_per_row;

    // Admissible pairs (checkerboard, boundary rows), in generation order.
    std::vector<std::uint32_t> admissible;
    for (std::size_t row = 0; row < p.rows; ++row)
      {
        const bool boundary = row == 0 || row + 1 == p.rows;
        if (boundary && !p.ellipses_in_boundary_rows)
          continue;
        for (std::size_t k = 0; k < pairs_per_row; ++k)
          if ((row + k) % 2 == 0)
            admissible.push_back(
              static_cast<std::uint32_t>(row * pairs_per_row + k));
      }
    const std::size_t n_ellipses = static_cast<std::size_t>(
      std::llround(p.ellipse_fraction * static_cast<double>(n_pairs)));
    if (n_ellipses > admissible.size())
      throw Error(
        where + ": ellipse fraction = " + to_string(p.ellipse_fraction) +
        " asks for " + std::to_string(n_ellipses) + " of the " +
        std::to_string(n_pairs) + " pairs, but only " +
        std::to_string(admissible.size()) +
        " can hold an ellipse (one checkerboard colour" +
        (p.ellipses_in_boundary_rows ? "" : ", bottom and top rows excluded") +
        "); the largest fraction is " +
        to_string(static_cast<double>(admissible.size()) /
                  static_cast<double>(n_pairs)) +
        (p.ellipses_in_boundary_rows ?
           "" :
           " (allow ellipses in the boundary rows for the full "
           "checkerboard)"));

    std::mt19937 rng(p.seed);
    choose_first(admissible, n_ellipses, rng);
    std::vector<bool> is_ellipse(n_pairs, false);
    for (std::size_t k = 0; k < n_ellipses; ++k)
      is_ellipse[admissible[k]] = true;

    ParticleStore store;
    for (std::size_t row = 0; row < p.rows; ++row)
      {
        const double y =
          p.origin.y + (static_cast<double>(row) + 0.5) * spacing;
        for (std::size_t i = 0; i < p.columns; ++i)
          {
            const std::size_t pair = i / 2;
            if (pair < pairs_per_row && is_ellipse[row * pairs_per_row + pair])
              {
                // One ellipse at the pair's midpoint, a = 2r.
                if (i % 2 == 0)
                  store.add_ellipse(
                    {p.origin.x + static_cast<double>(i + 1) * spacing, y},
                    spacing,
                    b,
                    0.0,
                    p.ellipse_density,
                    p.ellipse_material);
                continue;
              }
            store.add_disk(
              {p.origin.x + (static_cast<double>(i) + 0.5) * spacing, y},
              r,
              p.disk_density,
              p.disk_material);
          }
      }

    if (summary != nullptr)
      {
        summary->n_pairs            = n_pairs;
        summary->n_admissible_pairs = admissible.size();
        summary->n_ellipses         = n_ellipses;
        summary->n_disks            = store.size() - n_ellipses;
        summary->semi_minor_axis    = b;
      }
    return store;
  }



  ParticleStore
  make_random_packing(const RandomPackingParameters &p,
                      RandomPackingSummary          *summary)
  {
    // doc/design.md §2.1: the random polydisperse extension.
    const std::string where = "random packing";
    require(std::isfinite(p.origin.x) && std::isfinite(p.origin.y),
            where,
            "the origin must be finite");
    require_positive(p.width, where, "width");
    require_positive(p.height, where, "height");
    require_positive(p.min_radius, where, "min radius");
    require_positive(p.max_radius, where, "max radius");
    require(p.min_radius <= p.max_radius,
            where,
            "min radius = " + to_string(p.min_radius) +
              " must not exceed max radius = " + to_string(p.max_radius));
    require(std::isfinite(p.ellipse_fraction) && p.ellipse_fraction >= 0 &&
              p.ellipse_fraction <= 1,
            where,
            "ellipse fraction = " + to_string(p.ellipse_fraction) +
              " must lie in [0, 1]");
    require(std::isfinite(p.aspect_ratio) && p.aspect_ratio >= 1,
            where,
            "aspect ratio = " + to_string(p.aspect_ratio) +
              " must be a finite number >= 1 (a/b)");
    require_positive(p.gap, where, "gap");
    require_positive(p.disk_density, where, "disk density");
    require_positive(p.ellipse_density, where, "ellipse density");

    // The cell holds the largest bounding circle with the gap.
    const double sqrt_k = std::sqrt(p.aspect_ratio);
    const double diameter =
      2.0 * p.max_radius * (p.ellipse_fraction > 0 ? sqrt_k : 1.0);
    const double cell = (1.0 + p.gap) * diameter;
    // The factor forgives round-off in width/cell for an exact multiple; the
    // particles keep a margin far larger than the excess.
    const double fit_x = std::floor(p.width / cell * (1.0 + 1e-12));
    const double fit_y = std::floor(p.height / cell * (1.0 + 1e-12));
    if (!(fit_x >= 1 && fit_y >= 1))
      throw Error(where + ": the region " + to_string(p.width) + " x " +
                  to_string(p.height) + " m holds no cell of size " +
                  to_string(cell) + " m = (1 + gap) x the largest particle " +
                  "diameter " + to_string(diameter) + " m");
    require(fit_x * fit_y <= static_cast<double>(max_particles),
            where,
            "the region holds too many cells (at most 2^31 - 1)");
    const std::size_t n_columns = static_cast<std::size_t>(fit_x);
    const std::size_t n_rows    = static_cast<std::size_t>(fit_y);
    const std::size_t n_cells   = n_columns * n_rows;
    const std::size_t n         = p.n_particles == 0 ? n_cells : p.n_particles;
    if (n > n_cells)
      throw Error(where + ": " + std::to_string(n) +
                  " particles asked for, but the region holds only " +
                  std::to_string(n_cells) + " cells (" +
                  std::to_string(n_columns) + " x " + std::to_string(n_rows) +
                  " of size " + to_string(cell) + " m)");

    // The ellipses: an exact count, chosen first.
    std::mt19937      rng(p.seed);
    const std::size_t n_ellipses = static_cast<std::size_t>(
      std::llround(p.ellipse_fraction * static_cast<double>(n)));
    std::vector<std::uint32_t> order(n);
    for (std::size_t k = 0; k < n; ++k)
      order[k] = static_cast<std::uint32_t>(k);
    choose_first(order, n_ellipses, rng);
    std::vector<bool> is_ellipse(n, false);
    for (std::size_t k = 0; k < n_ellipses; ++k)
      is_ellipse[order[k]] = true;

    // Columns centred in the width, rows from the bottom; a bounding box
    // stays gap·D/4 inside its cell.
    const double x0 =
      p.origin.x + 0.5 * (p.width - static_cast<double>(n_columns) * cell);
    const double  half_room = 0.5 * cell - 0.25 * p.gap * diameter;
    double        area      = 0;
    ParticleStore store;
    for (std::size_t k = 0; k < n; ++k)
      {
        const double u_radius = uniform_real(rng);
        const double u_angle  = uniform_real(rng);
        const double u_x      = uniform_real(rng);
        const double u_y      = uniform_real(rng);
        const double r =
          p.min_radius + (p.max_radius - p.min_radius) * u_radius;
        const double cx =
          x0 + (static_cast<double>(k % n_columns) + 0.5) * cell;
        const double cy =
          p.origin.y + (static_cast<double>(k / n_columns) + 0.5) * cell;
        double half_x = r, half_y = r, a = r, b = r, theta = 0;
        if (is_ellipse[k])
          {
            // Equal area: a b = r².
            a              = r * sqrt_k;
            b              = r / sqrt_k;
            theta          = pi * u_angle;
            const double c = portable::cos(theta);
            const double s = portable::sin(theta);
            half_x         = std::sqrt(a * a * c * c + b * b * s * s);
            half_y         = std::sqrt(a * a * s * s + b * b * c * c);
          }
        const double slack_x = std::max(0.0, half_room - half_x);
        const double slack_y = std::max(0.0, half_room - half_y);
        const Vec2   position{cx + (2.0 * u_x - 1.0) * slack_x,
                            cy + (2.0 * u_y - 1.0) * slack_y};
        if (is_ellipse[k])
          store.add_ellipse(
            position, a, b, theta, p.ellipse_density, p.ellipse_material);
        else
          store.add_disk(position, r, p.disk_density, p.disk_material);
        area += pi * a * b;
      }

    if (summary != nullptr)
      {
        summary->n_placed       = n;
        summary->n_ellipses     = n_ellipses;
        summary->n_columns      = n_columns;
        summary->n_rows         = n_rows;
        summary->cell_size      = cell;
        summary->solid_fraction = area / (p.width * p.height);
      }
    return store;
  }
} // namespace dem
