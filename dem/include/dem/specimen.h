#ifndef dem_specimen_h
#define dem_specimen_h

#include <dem/particle_store.h>
#include <dem/vec2.h>

#include <cstddef>
#include <cstdint>
#include <random>

namespace dem
{
  /**
   * @name Portable random numbers
   *
   * The specimen generators draw only from std::mt19937, whose output
   * sequence the C++ standard fixes bit for bit, through the two helpers
   * below. std::uniform_real_distribution, std::uniform_int_distribution and
   * std::shuffle are not used: their algorithms are left to the standard
   * library, so the same seed would give different specimens with libstdc++,
   * libc++ and MSVC. With these helpers a seed gives the same specimen on
   * every machine and compiler.
   */
  /// @{

  /**
   * A double uniform in [0, 1) with 53 random bits, from two 32-bit draws:
   * ((u₁ >> 5) · 2²⁶ + (u₂ >> 6)) · 2⁻⁵³ (Matsumoto and Nishimura's
   * genrand_res53). Every step is exact in IEEE double arithmetic.
   */
  double
  uniform_real(std::mt19937 &rng);

  /**
   * An integer uniform in [0, n) for 0 < n ≤ 2³², without modulo bias:
   * 32-bit draws at or above the largest multiple of n are rejected.
   */
  std::uint32_t
  uniform_index(std::mt19937 &rng, std::uint64_t n);

  /// @}

  /**
   * The semi-minor axis b of the paper's ellipse (doc/design.md §2.1, the seed's
   * Fig. 2) for disks of radius r: the ellipse with a = 2r that replaces two
   * horizontally adjacent disks of the square lattice of spacing 2r and is
   * exactly tangent to the disks of the rows above and below, i.e. its
   * distance to the point (r, 2r) of its own frame is r.
   *
   * b/r = 1.11256318656308307… (the paper rounds it to 1.112; its tangency
   * angle β = 13.12°). It is found once by bisection on b ∈ [r, 2r] to the
   * last bit, each step measuring the point–ellipse distance with Eberly's
   * bisection on the foot-point equation; the result is cached.
   */
  double
  paper_ellipse_minor_axis(double radius);

  /**
   * The paper's regular arrangement (doc/design.md §2.1, the seed's Fig. 1).
   *
   * `columns` × `rows` lattice sites of spacing 2r with disk centres at
   * origin + ((i + ½) 2r, (j + ½) 2r): the region origin + [0, 2r·columns] ×
   * [0, 2r·rows]. The sites of each row are grouped in fixed horizontal
   * pairs (columns 2k, 2k+1; an odd last column stays a disk). A chosen
   * number of pairs becomes one ellipse with a = 2r,
   * b = paper_ellipse_minor_axis(r), orientation 0, centred at the pair's
   * midpoint; it touches the neighbouring disks at its tips and the two
   * disks above and below it, and overlaps nothing.
   *
   * Admissible pairs: since 2b > 2r, ellipses in the same pair column of
   * adjacent rows would overlap, so only the pairs of one checkerboard colour,
   * (row + pair) even, can hold ellipses. An ellipse in the bottom or top
   * row would also reach b − r = 0.11256 r beyond the region (the rigid
   * walls or the platens at the lattice boundary); those rows are admissible
   * only with `ellipses_in_boundary_rows`.
   *
   * The number of ellipses is round(ellipse_fraction × pairs) over ALL pairs
   * of the lattice (rows × ⌊columns/2⌋); 0.5 asks for the full checkerboard,
   * which needs `ellipses_in_boundary_rows` (otherwise the largest fraction
   * is (admissible pairs)/(pairs), about ½ (rows − 2)/rows, and a larger
   * request is an error). The pairs are drawn at random among the admissible
   * ones by a partial Fisher–Yates shuffle with std::mt19937(seed) and
   * uniform_index(): the same seed gives the same specimen everywhere.
   */
  struct RegularArrangementParameters
  {
    /// Lower-left corner of the lattice (m).
    Vec2 origin = {0.0, 0.0};
    /// Disk radius r (m); the lattice spacing is 2r.
    double radius = 0.001;
    /// Lattice sites per row and number of rows.
    unsigned int columns = 20;
    unsigned int rows    = 20;
    /// Fraction of all horizontal site pairs that become ellipses, in
    /// [0, 0.5].
    double ellipse_fraction = 0.0;
    /// Allow ellipses in the bottom and top rows (they then reach b − r
    /// beyond the lattice boundary).
    bool ellipses_in_boundary_rows = false;
    /// Seed of the std::mt19937 that chooses the ellipse pairs.
    std::uint32_t seed = 1;
    /// Material index and density (kg/m³) of the disks and of the ellipses.
    std::uint32_t disk_material    = 0;
    std::uint32_t ellipse_material = 0;
    double        disk_density     = 2650.0;
    double        ellipse_density  = 2650.0;
  };

  /// What make_regular_arrangement() built.
  struct RegularArrangementSummary
  {
    /// Horizontal site pairs of the lattice, rows × ⌊columns/2⌋.
    std::size_t n_pairs = 0;
    /// Pairs that may hold an ellipse (checkerboard, boundary rows).
    std::size_t n_admissible_pairs = 0;
    std::size_t n_ellipses         = 0;
    std::size_t n_disks            = 0;
    /// The ellipses' semi-minor axis b.
    double semi_minor_axis = 0;
  };

  /**
   * Builds the paper's arrangement. Particles are added row by row from
   * the bottom, left to right (ids 0..n−1 in that order; a pair's two disks
   * or its ellipse in place), at rest. Throws dem::Error for r ≤ 0, zero
   * columns or rows, a fraction outside [0, 0.5] or above the admissible
   * maximum, a density ≤ 0, or a non-finite value.
   */
  ParticleStore
  make_regular_arrangement(const RegularArrangementParameters &parameters,
                           RegularArrangementSummary *summary = nullptr);

  /**
   * A random polydisperse loose packing (doc/design.md §2.1, the research
   * extension), meant to be settled under gravity before use.
   *
   * Radii are uniform in [min_radius, max_radius] (by count; the mean radius
   * is (min_radius + max_radius)/2, the mean area π (r_min² + r_min r_max +
   * r_max²)/3). Exactly round(ellipse_fraction × n) particles, chosen by a
   * partial Fisher–Yates shuffle, are ellipses with aspect ratio
   * k = a/b ≥ 1 and the area of the disk they replace, a = r √k, b = r/√k
   * (a·b = r²), at a random orientation in [0, π); the others are disks of
   * radius r.
   *
   * Placement: one particle per cell of a square grid of cell size
   * c = (1 + gap) D, D the largest bounding diameter (2 max_radius, or
   * 2 max_radius √k with ellipses). The columns are centred in the width and
   * the rows start at the bottom; cells are filled row by row from the
   * bottom, left to right. Each particle is moved by a random jitter within
   * its cell that keeps its axis-aligned bounding box gap·D/4 inside the
   * cell, so any two particles are at least gap·D/2 apart and all lie inside
   * the region: no overlap by construction.
   *
   * Random numbers: std::mt19937(seed), uniform_real() and uniform_index()
   * only (portable, see above). The ellipse choice comes first, then four
   * doubles per particle in id order: radius, orientation, jitter x, jitter
   * y.
   */
  struct RandomPackingParameters
  {
    /// Lower-left corner of the region (m).
    Vec2 origin = {0.0, 0.0};
    /// Region width and height (m).
    double width  = 0.04;
    double height = 0.08;
    /// Radius distribution: uniform in [min_radius, max_radius] (m).
    double min_radius = 0.0005;
    double max_radius = 0.001;
    /// Fraction of the particles, by count, that are ellipses, in [0, 1].
    double ellipse_fraction = 0.0;
    /// a/b ≥ 1 of the ellipses.
    double aspect_ratio = 2.0;
    /// Cell size (1 + gap) D; neighbours keep at least gap·D/2 apart.
    double gap = 0.1;
    /// Number of particles; 0 fills every cell of the region.
    std::size_t n_particles = 0;
    /// Seed of the std::mt19937.
    std::uint32_t seed = 1;
    /// Material index and density (kg/m³) of the disks and of the ellipses.
    std::uint32_t disk_material    = 0;
    std::uint32_t ellipse_material = 0;
    double        disk_density     = 2650.0;
    double        ellipse_density  = 2650.0;
  };

  /// What make_random_packing() built.
  struct RandomPackingSummary
  {
    /// Particles placed (the store's size).
    std::size_t n_placed   = 0;
    std::size_t n_ellipses = 0;
    /// The grid: columns, rows and cell size (m).
    std::size_t n_columns = 0;
    std::size_t n_rows    = 0;
    double      cell_size = 0;
    /// Particle area over region area.
    double solid_fraction = 0;
  };

  /**
   * Builds the random packing; ids 0..n−1 in placement order, at rest.
   * Throws dem::Error for a non-positive or non-finite size, radius or
   * density, min_radius > max_radius, a fraction outside [0, 1], an aspect
   * ratio < 1, a negative gap, a region that holds no cell, or more
   * particles asked for than cells.
   */
  ParticleStore
  make_random_packing(const RandomPackingParameters &parameters,
                      RandomPackingSummary          *summary = nullptr);
} // namespace dem

#endif
