// Head-on impacts of two disks and of a disk on a rigid wall, for each normal
// law, against doc/verification.md §1 and §4.

#include <dem/laws/hertz_line_normal_law.h>
#include <dem/laws/linear_normal_law.h>
#include <dem/laws/paper_normal_law.h>
#include <dem/system.h>

#include <gtest/gtest.h>

#include "dem_test_helpers.h"

#include <cmath>
#include <functional>

namespace
{
  struct ImpactResult
  {
    double max_overlap = 0;
    double peak_force  = 0;
    double duration    = 0;
    double restitution = 0;
  };

  /// Two equal glass disks R = 0.01 m approaching with relative speed v0,
  /// or (wall = true) one disk hitting a rigid wall at v0.
  ImpactResult
  impact(const std::string &law,
         const double       v0,
         const double       restitution,
         const bool         wall,
         const double       steps_per_contact = 4000)
  {
    const double           r = 0.01;
    dem::ParticleStore     particles;
    std::vector<dem::Wall> walls;
    if (wall)
      {
        particles.add_disk({0, r}, r, 2800, 0, {0, -v0});
        walls.push_back(
          dem::make_straight_wall("floor", {-1, 0}, {1, 0}, 0, false));
      }
    else
      {
        particles.add_disk({-r, 0}, r, 2800, 0, {0.5 * v0, 0});
        particles.add_disk({r, 0}, r, 2800, 0, {-0.5 * v0, 0});
      }
    // Δt from a coarse estimate of the contact time (linear law, πE*/4).
    const double m_eff = wall ? 2800 * M_PI * r * r : 0.5 * 2800 * M_PI * r * r;
    const double e_eff = wall ? 5e10 : 2.5e10;
    const double t_est = M_PI * std::sqrt(m_eff / (0.25 * M_PI * e_eff));
    dem::System  system(particles,
                       {dem_test::glass(restitution)},
                       walls,
                       dem_test::parameters(law, t_est / steps_per_contact));
    ImpactResult result;
    bool         started  = false;
    double       t_start  = 0;
    double       v_before = v0;
    for (int k = 0; k < 100 * steps_per_contact; ++k)
      {
        system.step();
        const auto  &s = system.particles();
        const double overlap =
          wall ? r - s.y[0] : 2 * r - std::abs(s.x[1] - s.x[0]);
        const double force = wall ? std::abs(s.fy[0]) : std::abs(s.fx[0]);
        if (overlap > 0)
          {
            if (!started)
              {
                started = true;
                // Contact began inside this step: interpolate its start.
                const double rate = v_before;
                t_start           = system.time() - overlap / rate;
              }
            result.max_overlap = std::max(result.max_overlap, overlap);
            result.peak_force  = std::max(result.peak_force, force);
          }
        else if (started)
          {
            const double v_after = wall ? s.vy[0] : s.vx[1] - s.vx[0];
            // Separation happened inside this step.
            result.duration =
              system.time() + overlap / std::abs(v_after) - t_start;
            result.restitution = std::abs(v_after) / v0;
            return result;
          }
      }
    ADD_FAILURE() << "the contact did not end";
    return result;
  }
} // namespace

// hertz_line, glass pair: reference table of §4 ("2D unit-test values").
// Tolerance 0.2%: the reference gives 5 significant digits and the step is
// 1/4000 of the contact time (Verlet error ~ (Δt/t_c)² ≈ 1e-7; the contact
// start/end interpolation error is below 1e-4 of t_c).
TEST(NormalImpact, HertzLineGlassPairMatchesReference)
{
  struct Row
  {
    double v0, max_overlap, peak_force, duration;
  };
  for (const Row &row : {Row{0.1, 8.6992e-7, 5258.24, 2.7008e-5},
                         Row{1.0, 7.8872e-6, 58528.9, 2.4422e-5},
                         Row{5.0, 3.6300e-5, 320982, 2.2417e-5}})
    {
      const ImpactResult r = impact("hertz_line", row.v0, 1.0, false);
      EXPECT_NEAR(r.max_overlap / row.max_overlap, 1.0, 2e-3) << row.v0;
      EXPECT_NEAR(r.peak_force / row.peak_force, 1.0, 2e-3) << row.v0;
      EXPECT_NEAR(r.duration / row.duration, 1.0, 2e-3) << row.v0;
      EXPECT_NEAR(r.restitution, 1.0, 1e-6);
    }
}

// linear law with K = π E*/4: t_c = π sqrt(m* / K) = 1.48687e-5 s and
// δ_max = v0 sqrt(m* / K) (§4).
TEST(NormalImpact, LinearGlassPairMatchesReference)
{
  const double       m_eff = 0.43982;
  const double       k     = 0.25 * M_PI * 2.5e10;
  const ImpactResult r     = impact("linear", 1.0, 1.0, false);
  EXPECT_NEAR(r.duration / 1.48687e-5, 1.0, 1e-3);
  EXPECT_NEAR(r.max_overlap / std::sqrt(m_eff / k), 1.0, 1e-3);
  EXPECT_NEAR(r.peak_force / (k * std::sqrt(m_eff / k)), 1.0, 1e-3);
}

// The paper law against an independent integration of m* δ'' = −F(δ), where
// F(δ) solves the chord relation δ = R1 − sqrt(R1² − b²) + R2 −
// sqrt(R2² − b²) for b by bisection (not the closed form of the code) and
// F = π E* b²/(4 R*). RK4 with 2e5 steps; agreement within 1% (the issue's
// bound; observed agreement is ~1e-5).
namespace
{
  double
  paper_force_by_bisection(const double delta,
                           const double r1,
                           const double r2,
                           const double e_star)
  {
    auto chord = [&](const double b) {
      return r1 - std::sqrt(r1 * r1 - b * b) + r2 - std::sqrt(r2 * r2 - b * b);
    };
    double lo = 0, hi = std::min(r1, r2);
    for (int k = 0; k < 200; ++k)
      {
        const double mid               = 0.5 * (lo + hi);
        (chord(mid) < delta ? lo : hi) = mid;
      }
    const double b      = 0.5 * (lo + hi);
    const double r_star = r1 * r2 / (r1 + r2);
    return M_PI * e_star * b * b / (4 * r_star);
  }

  ImpactResult
  reference_paper_impact(const double v0)
  {
    const double r = 0.01, m = 0.43982297150257105, e_star = 2.5e10;
    const double h = 2.5e-5 / 2e5;
    double       d = 0, v = v0, t = 0;
    ImpactResult out;
    auto         acc = [&](const double x) {
      return x > 0 ? -paper_force_by_bisection(x, r, r, e_star) / m : 0.0;
    };
    while (true)
      {
        const double k1x = v, k1v = acc(d);
        const double k2x = v + 0.5 * h * k1v, k2v = acc(d + 0.5 * h * k1x);
        const double k3x = v + 0.5 * h * k2v, k3v = acc(d + 0.5 * h * k2x);
        const double k4x = v + h * k3v, k4v = acc(d + h * k3x);
        const double d_new = d + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
        v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
        t += h;
        if (d_new <= 0 && t > h)
          {
            out.duration = t - h + h * d / (d - d_new);
            break;
          }
        d               = d_new;
        out.max_overlap = std::max(out.max_overlap, d);
        out.peak_force =
          std::max(out.peak_force, paper_force_by_bisection(d, r, r, e_star));
      }
    return out;
  }
} // namespace

TEST(NormalImpact, PaperLawMatchesIndependentIntegration)
{
  for (const double v0 : {0.1, 1.0, 5.0})
    {
      const ImpactResult code = impact("paper", v0, 1.0, false);
      const ImpactResult ref  = reference_paper_impact(v0);
      EXPECT_NEAR(code.max_overlap / ref.max_overlap, 1.0, 1e-2) << v0;
      EXPECT_NEAR(code.peak_force / ref.peak_force, 1.0, 1e-2) << v0;
      EXPECT_NEAR(code.duration / ref.duration, 1.0, 1e-2) << v0;
      // The observed agreement is far tighter than the 1% bound.
      EXPECT_NEAR(code.max_overlap / ref.max_overlap, 1.0, 1e-4) << v0;
    }
}

// Restitution with the dashpot and the no-pulling clip, against the
// velocity-Verlet values of §4 ("F clipped ≥ 0" column): linear 0.5 → 0.550,
// 0.8 → 0.808; log law with tangent stiffness 0.5 → 0.544. The reference
// prints three digits, so the tolerance is ±0.003.
TEST(NormalImpact, RestitutionWithClipping)
{
  EXPECT_NEAR(impact("linear", 1.0, 0.5, false).restitution, 0.550, 3e-3);
  EXPECT_NEAR(impact("linear", 1.0, 0.8, false).restitution, 0.808, 3e-3);
  EXPECT_NEAR(impact("hertz_line", 1.0, 0.5, false).restitution, 0.544, 3e-3);
  // e = 1 is elastic for every law.
  for (const char *law : {"paper", "hertz_line", "linear"})
    EXPECT_NEAR(impact(law, 1.0, 1.0, false).restitution, 1.0, 1e-6) << law;
}

// Disk on a rigid wall: the wall is a disk of infinite E and R (§2.3), so
// for the linear law K = π E1/(4(1−ν²)) and m* = m; hertz_line with c = 4R.
TEST(NormalImpact, DiskOnRigidWall)
{
  const double       r = 0.01, m = 2800 * M_PI * r * r;
  const double       k      = 0.25 * M_PI * 48e9 / (1 - 0.04);
  const ImpactResult linear = impact("linear", 0.2, 1.0, true);
  EXPECT_NEAR(linear.duration / (M_PI * std::sqrt(m / k)), 1.0, 1e-3);
  EXPECT_NEAR(linear.max_overlap / (0.2 * std::sqrt(m / k)), 1.0, 1e-3);
  EXPECT_NEAR(linear.restitution, 1.0, 1e-6);

  // hertz_line on the wall: energy balance ½ m v0² = U(δ_max) with the
  // closed-form energy, and restitution 1.
  const ImpactResult  hertz = impact("hertz_line", 0.2, 1.0, true);
  dem::PairProperties pair;
  pair.effective_modulus = 48e9 / (1 - 0.04);
  pair.weight_a          = 1;
  pair.weight_b          = 0;
  pair.b_is_rigid        = true;
  const double energy    = dem::HertzLineNormalLaw::elastic_energy(
    hertz.max_overlap, r, std::numeric_limits<double>::infinity(), pair);
  EXPECT_NEAR(energy / (0.5 * m * 0.2 * 0.2), 1.0, 1e-4);
  EXPECT_NEAR(hertz.restitution, 1.0, 1e-6);
  // Restitution on the wall matches the pair value for the same law and e
  // (same ζ, m* and K scale together).
  EXPECT_NEAR(impact("linear", 1.0, 0.5, true).restitution, 0.550, 3e-3);
}

// The force laws themselves against the computed values of §1.
TEST(NormalLaws, HertzLineReferenceValues)
{
  dem::PairProperties pair;
  pair.effective_modulus = 2.5e10;
  pair.weight_a = pair.weight_b = 0.5;
  const double r                = 0.01;
  struct Row
  {
    double delta, force, secant, tangent;
  };
  for (const Row &row : {Row{1e-7, 512.6074, 0.205, 0.219},
                         Row{1e-6, 6115.596, 0.245, 0.265},
                         Row{1e-5, 76094.02, 0.304, 0.337}})
    {
      const dem::NormalResponse n =
        dem::HertzLineNormalLaw::evaluate(row.delta, r, r, pair);
      EXPECT_NEAR(n.force / row.force, 1.0, 1e-6);
      EXPECT_NEAR(n.force / row.delta / 2.5e10, row.secant, 5e-4);
      EXPECT_NEAR(n.stiffness / 2.5e10, row.tangent, 5e-4);
    }
  // Glass disk on a rigid wall: P(1e-6) = 12993.68 N/m.
  dem::PairProperties wall;
  wall.effective_modulus = 48e9 / (1 - 0.04);
  wall.weight_a          = 1;
  wall.weight_b          = 0;
  wall.b_is_rigid        = true;
  EXPECT_NEAR(dem::HertzLineNormalLaw::evaluate(
                1e-6, r, std::numeric_limits<double>::infinity(), wall)
                  .force /
                12993.68,
              1.0,
              1e-6);
}

// The paper law's small-overlap limit: F ≈ (π E*/2) δ. (Stiffness and
// energy of every law against its force: tests/dem/test_law_registry.cc.)
TEST(NormalLaws, PaperSmallOverlapLimit)
{
  dem::PairProperties pair;
  pair.effective_modulus = 2.5e10;
  EXPECT_NEAR(dem::PaperNormalLaw::evaluate(1e-9, 0.01, 0.02, pair).force /
                (0.5 * M_PI * 2.5e10 * 1e-9),
              1.0,
              1e-6);
}
