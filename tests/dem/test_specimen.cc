// The specimen generators of doc/design.md §2.1: the paper's regular
// arrangement (its Fig. 1) and the random polydisperse packing.

#include <dem/contact_geometry.h>
#include <dem/ellipse_geometry.h>
#include <dem/exceptions.h>
#include <dem/laws/paper_normal_law.h>
#include <dem/specimen.h>
#include <dem/system.h>

#include <gtest/gtest.h>

#include "dem_test_helpers.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace
{
  using dem::Vec2;

  constexpr double pi      = 3.14159265358979323846;
  const double     no_warm = std::numeric_limits<double>::quiet_NaN();

  bool
  is_ellipse(const dem::ParticleStore &s, const std::size_t i)
  {
    return s.shape[i] == dem::Shape::ellipse;
  }

  dem::Ellipse
  ellipse_of(const dem::ParticleStore &s, const std::size_t i)
  {
    return dem::Ellipse(s.position(i),
                        s.semi_major[i],
                        s.semi_minor[i],
                        s.theta[i]);
  }

  /**
   * The signed distance of particles i and j (> 0: gap, < 0: overlap) by
   * the library's geometry (disk_disk_contact, the common-normal solver of
   * ellipse_geometry.h). An early-out `separated` result only bounds the
   * gap, so it is solved again warm from the centre line, which gives the
   * exact local minimum of g there.
   */
  double
  signed_distance(const dem::ParticleStore &s,
                  const std::size_t         i,
                  const std::size_t         j)
  {
    if (!is_ellipse(s, i) && !is_ellipse(s, j))
      return -dem::disk_disk_contact(s.position(i),
                                     s.radius[i],
                                     s.position(j),
                                     s.radius[j])
                .overlap;
    dem::ContactGeometry g;
    double               angle;
    auto                 solve =
      [&](const std::size_t a, const std::size_t b, const double warm) {
        if (is_ellipse(s, b))
          return dem::ellipse_ellipse_contact(
            ellipse_of(s, a), ellipse_of(s, b), warm, g, angle);
        return dem::ellipse_disk_contact(
          ellipse_of(s, a), s.position(b), s.radius[b], warm, g, angle);
      };
    const std::size_t   a      = is_ellipse(s, i) ? i : j;
    const std::size_t   b      = a == i ? j : i;
    dem::GeometryStatus status = solve(a, b, no_warm);
    if (status == dem::GeometryStatus::separated)
      {
        const Vec2 d = s.position(b) - s.position(a);
        status       = solve(a, b, std::atan2(d.y, d.x));
      }
    EXPECT_EQ(status, dem::GeometryStatus::ok) << i << " " << j;
    return -g.overlap;
  }

  /// Centred support function, independent of ellipse_geometry.cc:
  /// sqrt(a² (n·u)² + b² (n·u⊥)²) (r for a disk).
  double
  centred_support(const dem::ParticleStore &s,
                  const std::size_t         i,
                  const Vec2               &n)
  {
    const Vec2   u{std::cos(s.theta[i]), std::sin(s.theta[i])};
    const double c = dot(n, u);
    const double t = cross(u, n);
    return std::sqrt(s.semi_major[i] * s.semi_major[i] * c * c +
                     s.semi_minor[i] * s.semi_minor[i] * t * t);
  }

  /**
   * A rigorous lower bound of the gap of two convex bodies: for any unit n,
   * (x_j − x_i)·n − h_i(n) − h_j(−n) ≤ distance (separating axis). The
   * maximum over 2048 angles (which include 0, π/2, π, 3π/2) is taken;
   * negative if no sampled axis separates them.
   */
  double
  gap_lower_bound(const dem::ParticleStore &s,
                  const std::size_t         i,
                  const std::size_t         j)
  {
    const Vec2 d    = s.position(j) - s.position(i);
    double     best = -std::numeric_limits<double>::infinity();
    for (int k = 0; k < 2048; ++k)
      {
        const double phi = 2 * pi * k / 2048;
        const Vec2   n{std::cos(phi), std::sin(phi)};
        best = std::max(best,
                        dot(d, n) - centred_support(s, i, n) -
                          centred_support(s, j, n));
      }
    return best;
  }

  dem::RegularArrangementParameters
  lattice(const unsigned columns,
          const unsigned rows,
          const double   fraction,
          const bool     boundary_rows,
          const unsigned seed = 1)
  {
    dem::RegularArrangementParameters p;
    p.origin                    = {-0.013, 0.004};
    p.radius                    = 0.002;
    p.columns                   = columns;
    p.rows                      = rows;
    p.ellipse_fraction          = fraction;
    p.ellipses_in_boundary_rows = boundary_rows;
    p.seed                      = seed;
    p.disk_material             = 0;
    p.ellipse_material          = 1;
    p.disk_density              = 2650;
    p.ellipse_density           = 2800;
    return p;
  }

  /// Lattice sites (column, row) a particle covers: one for a disk, the
  /// pair for an ellipse, from its position (independent of the generator).
  std::vector<std::pair<long, long>>
  sites_of(const dem::ParticleStore                &s,
           const std::size_t                        i,
           const dem::RegularArrangementParameters &p)
  {
    const double spacing = 2 * p.radius;
    const long   row     = std::lround((s.y[i] - p.origin.y) / spacing - 0.5);
    if (is_ellipse(s, i))
      {
        const long right = std::lround((s.x[i] - p.origin.x) / spacing);
        return {{right - 1, row}, {right, row}};
      }
    return {{std::lround((s.x[i] - p.origin.x) / spacing - 0.5), row}};
  }

  using PairSet = std::set<std::pair<std::size_t, std::size_t>>;

  /// The pairs that must touch: particles covering 4-adjacent sites.
  PairSet
  lattice_neighbours(const dem::ParticleStore                &s,
                     const dem::RegularArrangementParameters &p)
  {
    std::vector<long> owner(std::size_t(p.columns) * p.rows, -1);
    for (std::size_t i = 0; i < s.size(); ++i)
      for (const auto &[c, r] : sites_of(s, i, p))
        {
          EXPECT_TRUE(c >= 0 && c < long(p.columns) && r >= 0 &&
                      r < long(p.rows));
          EXPECT_EQ(owner[r * p.columns + c], -1) << "site covered twice";
          owner[r * p.columns + c] = long(i);
        }
    for (const long o : owner)
      EXPECT_GE(o, 0) << "site not covered";
    PairSet pairs;
    for (long r = 0; r < long(p.rows); ++r)
      for (long c = 0; c < long(p.columns); ++c)
        {
          const long here = owner[r * p.columns + c];
          for (const auto &[dc, dr] : {std::pair{1, 0}, std::pair{0, 1}})
            if (c + dc < long(p.columns) && r + dr < long(p.rows))
              {
                const long there = owner[(r + dr) * p.columns + c + dc];
                if (there != here)
                  pairs.emplace(std::min(here, there), std::max(here, there));
              }
        }
    return pairs;
  }

  std::size_t
  count_ellipses(const dem::ParticleStore &s)
  {
    std::size_t n = 0;
    for (std::size_t i = 0; i < s.size(); ++i)
      n += is_ellipse(s, i);
    return n;
  }

  /// Every array of two stores is identical.
  void
  expect_identical(const dem::ParticleStore &a, const dem::ParticleStore &b)
  {
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(a.x, b.x);
    EXPECT_EQ(a.y, b.y);
    EXPECT_EQ(a.theta, b.theta);
    EXPECT_EQ(a.semi_major, b.semi_major);
    EXPECT_EQ(a.semi_minor, b.semi_minor);
    EXPECT_EQ(a.mass, b.mass);
    EXPECT_EQ(a.inertia, b.inertia);
    EXPECT_EQ(a.material, b.material);
    EXPECT_EQ(a.id, b.id);
    EXPECT_TRUE(a.shape == b.shape);
  }

  template <typename F>
  void
  expect_error(F &&f, const std::string &fragment)
  {
    try
      {
        f();
        ADD_FAILURE() << "no dem::Error (expected '" << fragment << "')";
      }
    catch (const dem::Error &e)
      {
        EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos)
          << e.what();
      }
  }
} // namespace

// ---------------------------------------------------------------------------
// Portable random numbers.
// ---------------------------------------------------------------------------

// The helpers' outputs for a fixed seed are pinned: the values were computed
// by an independent Python implementation of MT19937 (init_genrand) and the
// same bit recipes, so a change of algorithm or a library that differs is
// caught. The first check is the C++ standard's own requirement on mt19937.
TEST(PortableRandom, MatchesIndependentImplementation)
{
  std::mt19937 standard;
  standard.discard(9999);
  EXPECT_EQ(standard(), 4123659995u);

  std::mt19937 rng(2024);
  EXPECT_EQ(dem::uniform_real(rng), 0.5880145188953979);
  EXPECT_EQ(dem::uniform_real(rng), 0.6991087476815825);

  rng.seed(2024);
  const std::vector<std::uint64_t> n = {
    1, 2, 3, 10, 1000, std::uint64_t(1) << 32, 3000000000u};
  const std::vector<std::uint32_t> expected = {
    0, 0, 1, 0, 523, 2555999780u, 188156350u};
  for (std::size_t k = 0; k < n.size(); ++k)
    EXPECT_EQ(dem::uniform_index(rng, n[k]), expected[k]) << n[k];
  EXPECT_THROW(dem::uniform_index(rng, 0), dem::Error);

  double lo = 1, hi = 0;
  for (int k = 0; k < 100000; ++k)
    {
      const double u = dem::uniform_real(rng);
      lo             = std::min(lo, u);
      hi             = std::max(hi, u);
    }
  EXPECT_GE(lo, 0.0);
  EXPECT_LT(hi, 1.0);
}

// ---------------------------------------------------------------------------
// The paper's arrangement.
// ---------------------------------------------------------------------------

// b/r: 1.11256 to 6 digits (doc/design.md §2.1), and to round-off against the
// root of the tangency equations solved with 40 digits (mpmath): the point
// (2 cos t, b sin t) + r n(t) = (r, 2r), b/r = 1.1125631865630830658.
// Tolerance 2 ulp. The library's ellipse–disk solver confirms tangency
// (overlap below 1e-15 r) and the paper's angle β = 13.12° of the tangent
// point's normal from the y axis.
TEST(PaperArrangement, EllipseMinorAxis)
{
  const double ratio = dem::paper_ellipse_minor_axis(1.0);
  EXPECT_NEAR(ratio, 1.11256, 5e-6);
  EXPECT_NEAR(ratio, 1.1125631865630830658, 4.5e-16);
  for (const double r : {1e-4, 0.003, 2.5})
    EXPECT_NEAR(dem::paper_ellipse_minor_axis(r) / r, ratio, 4.5e-16);

  const double         r = 0.003;
  const dem::Ellipse   e({0, 0}, 2 * r, dem::paper_ellipse_minor_axis(r), 0);
  dem::ContactGeometry g;
  double               angle;
  ASSERT_EQ(dem::ellipse_disk_contact(e, {r, 2 * r}, r, no_warm, g, angle),
            dem::GeometryStatus::ok);
  EXPECT_LT(std::abs(g.overlap), 1e-15 * r);
  EXPECT_NEAR(std::atan2(g.normal.x, g.normal.y) * 180 / pi, 13.12, 5e-3);

  expect_error([] { dem::paper_ellipse_minor_axis(0); }, "radius");
  expect_error([] { dem::paper_ellipse_minor_axis(-1); }, "radius");
  expect_error([] { dem::paper_ellipse_minor_axis(std::nan("")); }, "radius");
}

// The Fig. 1 arrangement for several sizes (odd and even columns) and
// fractions: every lattice site is covered once; every pair of particles
// covering 4-adjacent sites is tangent, |signed distance| < 1e-9 r (the
// library's geometry; observed 2.6e-15 r: round-off of the lattice
// coordinates), and every other pair within r of bounding-circle contact
// has a clear gap (rigorous separating-axis bound > 0.8 r; the smallest,
// (2√2 − 2) r = 0.828 r, is that of diagonal disks). Ellipses only on
// admissible pairs
// ((row + pair) even), with a = 2r, b = paper_ellipse_minor_axis(r), θ = 0,
// their own material and density.
TEST(PaperArrangement, TangentWithoutOverlap)
{
  struct Case
  {
    unsigned columns, rows;
    double   fraction;
    bool     boundary_rows;
  };
  double worst_tangent = 0, smallest_clear = 1e300;
  for (const Case &c : {Case{2, 3, 0.0, false},
                        Case{2, 3, 0.5, true},
                        Case{7, 5, 0.25, true},
                        Case{7, 5, 0.5, true},
                        Case{12, 10, 0.0, false},
                        Case{12, 10, 0.25, false},
                        Case{12, 10, 0.4, false},
                        Case{12, 10, 0.5, true},
                        Case{13, 11, 0.25, true}})
    {
      const auto                     p = lattice(c.columns,
                             c.rows,
                             c.fraction,
                             c.boundary_rows,
                             c.columns + 17 * c.rows);
      dem::RegularArrangementSummary summary;
      const dem::ParticleStore s = dem::make_regular_arrangement(p, &summary);
      const double             r = p.radius;
      const double             b = dem::paper_ellipse_minor_axis(r);
      const std::size_t        pairs = std::size_t(c.rows) * (c.columns / 2);
      const std::size_t        n_ell = std::llround(c.fraction * double(pairs));
      SCOPED_TRACE(std::to_string(c.columns) + " x " + std::to_string(c.rows) +
                   ", fraction " + std::to_string(c.fraction));
      EXPECT_EQ(count_ellipses(s), n_ell);
      EXPECT_EQ(summary.n_ellipses, n_ell);
      EXPECT_EQ(summary.n_pairs, pairs);
      EXPECT_EQ(s.size(), std::size_t(c.columns) * c.rows - n_ell);
      for (std::size_t i = 0; i < s.size(); ++i)
        {
          EXPECT_EQ(s.id[i], i);
          if (is_ellipse(s, i))
            {
              const auto sites = sites_of(s, i, p);
              EXPECT_EQ(sites[0].first % 2, 0);
              EXPECT_EQ((sites[0].first / 2 + sites[0].second) % 2, 0);
              EXPECT_EQ(s.semi_major[i], 2 * r);
              EXPECT_EQ(s.semi_minor[i], b);
              EXPECT_EQ(s.theta[i], 0.0);
              EXPECT_EQ(s.material[i], 1u);
              EXPECT_DOUBLE_EQ(s.mass[i], 2800 * pi * 2 * r * b);
              if (!c.boundary_rows)
                EXPECT_TRUE(sites[0].second > 0 &&
                            sites[0].second + 1 < long(c.rows));
            }
          else
            {
              EXPECT_EQ(s.radius[i], r);
              EXPECT_EQ(s.material[i], 0u);
              EXPECT_DOUBLE_EQ(s.mass[i], 2650 * pi * r * r);
            }
        }

      const PairSet expected = lattice_neighbours(s, p);
      PairSet       tangent;
      for (std::size_t i = 0; i < s.size(); ++i)
        for (std::size_t j = i + 1; j < s.size(); ++j)
          {
            const double reach = s.radius[i] + s.radius[j] + r;
            if (norm(s.position(j) - s.position(i)) >= reach)
              continue; // bounding circles r apart
            if (expected.count({i, j}))
              {
                const double d = signed_distance(s, i, j);
                worst_tangent  = std::max(worst_tangent, std::abs(d) / r);
                EXPECT_LT(std::abs(d), 1e-9 * r) << i << " " << j;
                if (std::abs(d) < 1e-9 * r)
                  tangent.emplace(i, j);
              }
            else
              {
                const double gap = gap_lower_bound(s, i, j);
                smallest_clear   = std::min(smallest_clear, gap / r);
                EXPECT_GT(gap, 0.8 * r) << i << " " << j;
              }
          }
      EXPECT_EQ(tangent, expected);
    }
  std::printf("largest |distance| of a tangent pair: %.3g r; smallest gap "
              "of the others: %.4f r\n",
              worst_tangent,
              smallest_clear);
}

// Default mode: everything lies inside the lattice region (an ellipse's
// box is x ± 2r, y ± b), and with ellipses in the boundary rows they reach
// exactly b − r beyond it.
TEST(PaperArrangement, InsideTheLatticeRegion)
{
  for (const bool boundary_rows : {false, true})
    {
      const auto p = lattice(12, 8, boundary_rows ? 0.5 : 0.375, boundary_rows);
      const dem::ParticleStore s = dem::make_regular_arrangement(p);
      const double             r = p.radius;
      const double             b = dem::paper_ellipse_minor_axis(r);
      double lo = 1e300, hi = -1e300, left = 1e300, right = -1e300;
      for (std::size_t i = 0; i < s.size(); ++i)
        {
          const double half_y = is_ellipse(s, i) ? b : r;
          lo                  = std::min(lo, s.y[i] - half_y);
          hi                  = std::max(hi, s.y[i] + half_y);
          left                = std::min(left, s.x[i] - s.semi_major[i]);
          right               = std::max(right, s.x[i] + s.semi_major[i]);
        }
      const double excess = boundary_rows ? b - r : 0.0;
      EXPECT_NEAR(lo, p.origin.y - excess, 1e-12 * r);
      EXPECT_NEAR(hi, p.origin.y + 16 * r + excess, 1e-12 * r);
      EXPECT_NEAR(left, p.origin.x, 1e-12 * r);
      EXPECT_NEAR(right, p.origin.x + 24 * r, 1e-12 * r);
    }
}

// The choice of pairs: same seed → identical store; different seeds →
// different choices; the count is round(fraction × pairs) exactly for many
// fractions; the full checkerboard at 0.5 with boundary rows and at the
// admissible maximum without. Pinned: the chosen pairs for two seeds,
// computed by the independent Python MT19937 with the documented partial
// Fisher–Yates shuffle (pair index = row × pairs per row + pair).
TEST(PaperArrangement, ReproducibleChoice)
{
  const auto a = dem::make_regular_arrangement(lattice(20, 16, 0.25, false, 5));
  const auto b = dem::make_regular_arrangement(lattice(20, 16, 0.25, false, 5));
  expect_identical(a, b);

  std::set<std::vector<double>> choices;
  for (unsigned seed = 1; seed <= 5; ++seed)
    {
      const auto s =
        dem::make_regular_arrangement(lattice(20, 16, 0.25, false, seed));
      std::vector<double> centres;
      for (std::size_t i = 0; i < s.size(); ++i)
        if (is_ellipse(s, i))
          {
            centres.push_back(s.x[i]);
            centres.push_back(s.y[i]);
          }
      choices.insert(centres);
    }
  EXPECT_EQ(choices.size(), 5u) << "five seeds, five different choices";

  for (const double f : {0.0, 0.01, 0.1, 0.123, 0.2, 0.3, 0.33, 0.4375})
    {
      dem::RegularArrangementSummary summary;
      const auto                     s =
        dem::make_regular_arrangement(lattice(20, 16, f, false), &summary);
      EXPECT_EQ(count_ellipses(s), std::size_t(std::llround(f * 160))) << f;
      EXPECT_EQ(summary.n_admissible_pairs, 70u); // rows 1..14, half each
    }
  for (const double f : {0.45, 0.5})
    {
      const auto s = dem::make_regular_arrangement(lattice(20, 16, f, true));
      EXPECT_EQ(count_ellipses(s), std::size_t(std::llround(f * 160))) << f;
    }

  auto chosen_pairs = [](const dem::RegularArrangementParameters &p) {
    const dem::ParticleStore s = dem::make_regular_arrangement(p);
    std::vector<long>        pairs;
    for (std::size_t i = 0; i < s.size(); ++i)
      if (is_ellipse(s, i))
        {
          const auto site = sites_of(s, i, p)[0];
          pairs.push_back(site.second * long(p.columns / 2) + site.first / 2);
        }
    return pairs;
  };
  EXPECT_EQ(chosen_pairs(lattice(8, 6, 0.25, false, 7)),
            (std::vector<long>{5, 7, 10, 13, 15, 18}));
  EXPECT_EQ(chosen_pairs(lattice(9, 7, 0.4, true, 123)),
            (std::vector<long>{0, 2, 5, 8, 10, 15, 16, 18, 21, 24, 26}));
}

// Bad input gives a dem::Error that says what is wrong.
TEST(PaperArrangement, RejectsBadInput)
{
  auto build = [](auto change) {
    return [change] {
      auto p = lattice(10, 10, 0.2, false);
      change(p);
      dem::make_regular_arrangement(p);
    };
  };
  using P = dem::RegularArrangementParameters;
  expect_error(build([](P &p) { p.radius = 0; }), "radius");
  expect_error(build([](P &p) { p.radius = -1e-3; }), "radius");
  expect_error(build([](P &p) { p.radius = std::nan(""); }), "radius");
  expect_error(build([](P &p) { p.radius = INFINITY; }), "radius");
  expect_error(build([](P &p) { p.columns = 0; }), "columns");
  expect_error(build([](P &p) { p.rows = 0; }), "rows");
  expect_error(build([](P &p) { p.ellipse_fraction = -0.01; }), "[0, 0.5]");
  expect_error(build([](P &p) { p.ellipse_fraction = 0.51; }), "[0, 0.5]");
  expect_error(build([](P &p) { p.ellipse_fraction = std::nan(""); }),
               "ellipse fraction");
  expect_error(build([](P &p) { p.origin.x = INFINITY; }), "origin");
  expect_error(build([](P &p) { p.disk_density = 0; }), "disk density");
  expect_error(build([](P &p) { p.ellipse_density = std::nan(""); }),
               "ellipse density");
  // 10 x 10: 50 pairs, 20 admissible without the boundary rows.
  expect_error(build([](P &p) { p.ellipse_fraction = 0.5; }),
               "the largest fraction is 0.4");
  EXPECT_NO_THROW(build([](P &p) { p.ellipse_fraction = 0.4; })());
}

// A System built from the arrangement, with rigid walls on the lattice
// boundary and different materials for disks and ellipses, starts without
// overlap beyond round-off: the constructor's overlap guard passes, the
// elastic energy is below that of every contact at 1e-9 r, and without
// gravity nothing moves in 200 steps (kinetic energy below the same
// bound).
TEST(PaperArrangement, SystemStartsWithoutOverlap)
{
  for (const double fraction : {0.0, 0.25, 0.45})
    {
      const auto               p       = lattice(20, 20, fraction, false);
      const dem::ParticleStore s       = dem::make_regular_arrangement(p);
      dem::Material            disk    = dem_test::glass(0.5, 0.5);
      dem::Material            ellipse = dem_test::glass(0.5, 0.5);
      ellipse.young_modulus            = 20e9;
      ellipse.poisson_ratio            = 0.3;
      const double w = 40 * p.radius, h = 40 * p.radius;
      auto         walls = dem_test::box(
        p.origin.x, p.origin.y, p.origin.x + w, p.origin.y + h, true);
      dem::System system(s,
                         {disk, ellipse},
                         walls,
                         dem_test::parameters("paper"));
      // Elastic energy of a contact at δ = 1e-9 r, F ≈ (π E*/2) δ with the
      // stiffest pair (disk–wall).
      const double e_star = 1 / disk.compliance();
      const double delta  = 1e-9 * p.radius;
      const double bound  = (4 * s.size()) * 0.25 * pi * e_star * delta * delta;
      EXPECT_LT(system.energies().elastic, bound) << fraction;
      system.advance(200);
      EXPECT_LT(system.energies().kinetic(), bound) << fraction;
    }
}

// ---------------------------------------------------------------------------
// The random packing.
// ---------------------------------------------------------------------------

namespace
{
  dem::RandomPackingParameters
  packing(const unsigned seed)
  {
    dem::RandomPackingParameters p;
    p.origin           = {0.01, -0.02};
    p.width            = 0.14;
    p.height           = 0.14;
    p.min_radius       = 0.0005;
    p.max_radius       = 0.001;
    p.ellipse_fraction = 0.3;
    p.aspect_ratio     = 2.0;
    p.gap              = 0.1;
    p.seed             = seed;
    p.disk_material    = 0;
    p.ellipse_material = 1;
    p.disk_density     = 2650;
    p.ellipse_density  = 2800;
    return p;
  }
} // namespace

// About 2000 particles: no overlap (all N(N−1)/2 pairs: bounding circles
// apart, or a rigorous separating-axis gap of at least the promised gap·D/2);
// every particle's bounding box inside the region; radii in [r_min, r_max]
// with mean (r_min + r_max)/2 within 4 standard errors; ellipses with
// a/b = k and a·b = r² to round-off, θ ∈ [0, π); the ellipse count
// round(fraction × n) (the issue asks ±1).
TEST(RandomPacking, NoOverlapInsideBoundsAndDistribution)
{
  const auto                p = packing(3);
  dem::RandomPackingSummary summary;
  const dem::ParticleStore  s = dem::make_random_packing(p, &summary);
  ASSERT_EQ(summary.n_placed, s.size());
  EXPECT_GE(s.size(), 1900u);
  EXPECT_LE(s.size(), 2100u);
  const double d_max     = 2 * p.max_radius * std::sqrt(p.aspect_ratio);
  const double clearance = 0.5 * p.gap * d_max;
  EXPECT_DOUBLE_EQ(summary.cell_size, (1 + p.gap) * d_max);
  EXPECT_EQ(summary.n_columns * summary.n_rows, s.size());

  const std::size_t n_ell = count_ellipses(s);
  EXPECT_EQ(n_ell, summary.n_ellipses);
  EXPECT_LE(std::abs(double(n_ell) - p.ellipse_fraction * s.size()), 1.0);

  double sum_r = 0, area = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    {
      EXPECT_EQ(s.id[i], i);
      const double a = s.semi_major[i], b = s.semi_minor[i];
      const double r = std::sqrt(a * b);
      EXPECT_GE(r, p.min_radius * (1 - 1e-15));
      EXPECT_LE(r, p.max_radius * (1 + 1e-15));
      sum_r += r;
      area += pi * a * b;
      if (is_ellipse(s, i))
        {
          EXPECT_NEAR(a / b, p.aspect_ratio, 1e-14);
          EXPECT_GE(s.theta[i], 0.0);
          EXPECT_LT(s.theta[i], pi);
          EXPECT_EQ(s.material[i], 1u);
          EXPECT_DOUBLE_EQ(s.mass[i], 2800 * pi * a * b);
        }
      else
        EXPECT_EQ(s.material[i], 0u);
      const double c = std::cos(s.theta[i]), t = std::sin(s.theta[i]);
      const double hx = std::sqrt(a * a * c * c + b * b * t * t);
      const double hy = std::sqrt(a * a * t * t + b * b * c * c);
      EXPECT_GE(s.x[i] - hx, p.origin.x);
      EXPECT_LE(s.x[i] + hx, p.origin.x + p.width);
      EXPECT_GE(s.y[i] - hy, p.origin.y);
      EXPECT_LE(s.y[i] + hy, p.origin.y + p.height);
    }
  const double mean = sum_r / s.size();
  const double error =
    (p.max_radius - p.min_radius) / std::sqrt(12.0 * s.size());
  EXPECT_NEAR(mean, 0.5 * (p.min_radius + p.max_radius), 4 * error);
  EXPECT_NEAR(summary.solid_fraction, area / (p.width * p.height), 1e-12);

  std::size_t close_pairs = 0;
  double      smallest    = 1e300;
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = i + 1; j < s.size(); ++j)
      {
        // Bounding circles farther apart than D (≥ the clearance) need no
        // check; the others (all neighbouring cells) get the rigorous bound.
        const double reach = s.radius[i] + s.radius[j] + d_max;
        if (norm_squared(s.position(j) - s.position(i)) >= reach * reach)
          continue;
        ++close_pairs;
        const double gap = gap_lower_bound(s, i, j);
        smallest         = std::min(smallest, gap);
        EXPECT_GE(gap, clearance * (1 - 1e-9)) << i << " " << j;
      }
  EXPECT_GT(close_pairs, 2 * s.size()) << "the check must see the neighbours";
  std::printf("%zu particles (%zu ellipses), solid fraction %.3f; %zu close "
              "pairs, smallest gap %.4g D (promised %.4g D)\n",
              s.size(),
              n_ell,
              summary.solid_fraction,
              close_pairs,
              smallest / d_max,
              clearance / d_max);
}

// Same seed → identical store; another seed → a different one; a given
// particle count fills the first cells from the bottom; disks only when the
// fraction is 0 (the cell then sized by the largest disk).
TEST(RandomPacking, ReproducibleAndCounts)
{
  expect_identical(dem::make_random_packing(packing(11)),
                   dem::make_random_packing(packing(11)));
  const auto a = dem::make_random_packing(packing(11));
  const auto b = dem::make_random_packing(packing(12));
  ASSERT_EQ(a.size(), b.size());
  EXPECT_NE(a.x, b.x);
  EXPECT_NE(a.semi_major, b.semi_major);

  auto p        = packing(4);
  p.n_particles = 500;
  dem::RandomPackingSummary summary;
  const auto                s = dem::make_random_packing(p, &summary);
  EXPECT_EQ(s.size(), 500u);
  EXPECT_EQ(summary.n_placed, 500u);
  EXPECT_EQ(count_ellipses(s), 150u);
  for (std::size_t i = 0; i < s.size(); ++i)
    EXPECT_LT(s.y[i],
              p.origin.y + (500 / summary.n_columns + 1) * summary.cell_size);

  p.ellipse_fraction = 0;
  p.n_particles      = 0;
  const auto disks   = dem::make_random_packing(p, &summary);
  EXPECT_EQ(count_ellipses(disks), 0u);
  EXPECT_DOUBLE_EQ(summary.cell_size, (1 + p.gap) * 2 * p.max_radius);

  p.ellipse_fraction = 1;
  EXPECT_EQ(count_ellipses(dem::make_random_packing(p)),
            dem::make_random_packing(p).size());
}

// A System accepts the packing inside rigid walls on the region boundary
// (the constructor's overlap guard passes) and no contact is in touch: the
// packing is meant to be settled under gravity from here.
TEST(RandomPacking, StartsASystemWithoutContacts)
{
  auto p                              = packing(21);
  p.n_particles                       = 600;
  const dem::ParticleStore s          = dem::make_random_packing(p);
  dem::SystemParameters    parameters = dem_test::parameters("paper");
  parameters.gravity                  = {0, -9.81};
  dem::System system(s,
                     {dem_test::glass(0.5, 0.5), dem_test::glass(0.5, 0.5)},
                     dem_test::box(p.origin.x,
                                   p.origin.y,
                                   p.origin.x + p.width,
                                   p.origin.y + p.height,
                                   true),
                     parameters);
  EXPECT_EQ(system.n_contacts(), 0u);
  EXPECT_EQ(system.energies().elastic, 0.0);
  system.advance(100);
  EXPECT_EQ(system.n_contacts(), 0u);
  for (const dem::Wall &w : system.walls())
    EXPECT_EQ(w.n_contacts, 0u) << w.name;
}

TEST(RandomPacking, RejectsBadInput)
{
  auto build = [](auto change) {
    return [change] {
      auto p = packing(1);
      change(p);
      dem::make_random_packing(p);
    };
  };
  using P = dem::RandomPackingParameters;
  expect_error(build([](P &p) { p.width = 0; }), "width");
  expect_error(build([](P &p) { p.height = std::nan(""); }), "height");
  expect_error(build([](P &p) { p.min_radius = 0; }), "min radius");
  expect_error(build([](P &p) { p.max_radius = INFINITY; }), "max radius");
  expect_error(build([](P &p) { p.min_radius = 0.002; }),
               "must not exceed max radius");
  expect_error(build([](P &p) { p.ellipse_fraction = 1.5; }), "[0, 1]");
  expect_error(build([](P &p) { p.aspect_ratio = 0.5; }), "aspect ratio");
  expect_error(build([](P &p) { p.gap = -0.1; }), "gap");
  expect_error(build([](P &p) { p.disk_density = -1; }), "disk density");
  expect_error(build([](P &p) { p.width = 0.001; }), "holds no cell");
  expect_error(build([](P &p) { p.n_particles = 1000000; }),
               "particles asked for");
}
