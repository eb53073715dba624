#ifndef tests_dem_law_checks_h
#define tests_dem_law_checks_h

// The checks every contact law must pass (README, "Extending"), written once
// as templates: tests/dem/test_law_registry.cc runs them over every
// registered law, tests/cases/test_sample_law.cc over the README's sample
// law.

#include <dem/contact_law.h>
#include <dem/laws/law_registry.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace law_checks
{
  inline constexpr double infinity = std::numeric_limits<double>::infinity();

  /// A pair type a law meets, with the curvature radii at the contact.
  struct PairCase
  {
    std::string         what;
    double              radius_a;
    double              radius_b;
    bool                b_is_flat;
    dem::PairProperties pair;
  };

  /// Glass-like (E = 48 GPa, ν = 0.2) and softer (E = 5 GPa, ν = 0.3)
  /// materials, restitution 0.5, friction 0.4.
  inline dem::Material
  material(const double young_modulus, const double poisson_ratio)
  {
    dem::Material m;
    m.density       = 2600;
    m.young_modulus = young_modulus;
    m.poisson_ratio = poisson_ratio;
    m.restitution   = 0.5;
    m.friction      = 0.4;
    return m;
  }

  /**
   * The pair types of a specimen: like and unlike particles of unlike
   * radii (b curved), a particle on a rigid and on an elastic flat wall.
   * The pairs are mixed by the registered default laws and then take the
   * constants of Law from @p contact, as make_pair_properties does for the
   * selected law.
   */
  template <typename Law>
  std::vector<PairCase>
  pair_cases(const dem::ContactParameters &contact)
  {
    const dem::Material          glass = material(48e9, 0.2);
    const dem::Material          soft  = material(5e9, 0.3);
    const dem::ContactParameters mixing;
    std::vector<PairCase>        cases = {
             {"like particles", 0.004, 0.004, false, {}},
             {"unlike particles", 0.002, 0.013, false, {}},
             {"particle on a rigid wall", 0.01, infinity, true, {}},
             {"particle on an elastic wall", 0.01, infinity, true, {}}};
    cases[0].pair = dem::make_pair_properties(glass, glass, false, mixing);
    cases[1].pair = dem::make_pair_properties(glass, soft, false, mixing);
    cases[2].pair = dem::make_pair_properties(glass, glass, true, mixing);
    cases[3].pair = dem::make_pair_properties(glass, soft, false, mixing);
    for (PairCase &c : cases)
      dem::prepare_pair<Law>(contact, c.pair);
    return cases;
  }

  /// The pair as seen from body b: radii and compliance weights swapped.
  inline dem::PairProperties
  swapped(dem::PairProperties pair)
  {
    std::swap(pair.weight_a, pair.weight_b);
    return pair;
  }

  /**
   * A normal law (doc/design.md §2.3): zero force and energy at contact,
   * positive force and stiffness in contact, K = dF/dδ and dU/dδ = F by
   * central differences (relative 1e-6: the difference step is 1e-4 δ, its
   * truncation error O(1e-8) for these smooth laws), symmetry in the two
   * bodies (relative 1e-12: the same formula with the factors in another
   * order), for every pair type that check_pair admits, at overlaps from
   * 1e-5 to 1e-2 of the smaller radius.
   */
  template <typename Law>
  void
  check_normal_law(const dem::ContactParameters &contact = {})
  {
    const std::string law = Law::name;
    EXPECT_FALSE(law.empty());
    EXPECT_FALSE(std::string(Law::description).empty()) << law;
    unsigned int admitted = 0;
    for (const PairCase &c : pair_cases<Law>(contact))
      {
        const std::string where = law + ", " + c.what;
        if (Law::check_pair(c.pair, c.b_is_flat) != nullptr)
          continue;
        ++admitted;
        const double ra = c.radius_a, rb = c.radius_b;
        EXPECT_EQ(Law::evaluate(0, ra, rb, c.pair).force, 0.0) << where;
        EXPECT_EQ(Law::elastic_energy(0, ra, rb, c.pair), 0.0) << where;
        for (const double fraction : {1e-5, 1e-3, 1e-2})
          {
            const double              delta = fraction * std::min(ra, rb);
            const double              h     = 1e-4 * delta;
            const dem::NormalResponse n = Law::evaluate(delta, ra, rb, c.pair);
            EXPECT_GT(n.force, 0.0) << where << " δ = " << delta;
            EXPECT_GT(n.stiffness, 0.0) << where << " δ = " << delta;
            const double dk = (Law::evaluate(delta + h, ra, rb, c.pair).force -
                               Law::evaluate(delta - h, ra, rb, c.pair).force) /
                              (2 * h);
            const double du = (Law::elastic_energy(delta + h, ra, rb, c.pair) -
                               Law::elastic_energy(delta - h, ra, rb, c.pair)) /
                              (2 * h);
            EXPECT_NEAR(n.stiffness / dk, 1.0, 1e-6)
              << where << " δ = " << delta;
            EXPECT_NEAR(du / n.force, 1.0, 1e-6) << where << " δ = " << delta;
            if (!c.b_is_flat)
              {
                const dem::NormalResponse m =
                  Law::evaluate(delta, rb, ra, swapped(c.pair));
                EXPECT_NEAR(m.force / n.force, 1.0, 1e-12)
                  << where << " δ = " << delta;
                EXPECT_NEAR(m.stiffness / n.stiffness, 1.0, 1e-12)
                  << where << " δ = " << delta;
              }
          }
      }
    // A law describes at least the particle pairs and the rigid wall.
    EXPECT_GE(admitted, 3u) << law;
  }

  /**
   * A law's own parameters: a default and an example value inside the
   * declared range, names not taken by another registered law, and the
   * example value reaching the law (the force of the normal law at
   * δ = 1e-3 R changes by more than 1e-6 relative).
   */
  template <typename Law>
  void
  check_law_parameters()
  {
    for (const dem::LawParameter &p : dem::law_parameters<Law>())
      {
        const std::string where = std::string(Law::name) + ", " + p.name;
        EXPECT_FALSE(std::string(p.documentation).empty()) << where;
        EXPECT_LE(p.min_value, p.default_value) << where;
        EXPECT_LE(p.default_value, p.max_value) << where;
        EXPECT_LE(p.min_value, p.example_value) << where;
        EXPECT_LE(p.example_value, p.max_value) << where;
        EXPECT_NE(p.example_value, p.default_value) << where;
        unsigned int declared = 0;
        for (const dem::RegisteredLawParameter &r :
             dem::registered_law_parameters())
          if (std::string(r.parameter.name) == p.name)
            {
              ++declared;
              EXPECT_EQ(r.law, Law::name)
                << where << " is declared by " << r.law << " too";
            }
        EXPECT_LE(declared, 1u) << where;
        for (const char *fixed : {"normal law",
                                  "damping law",
                                  "tangential law",
                                  "tangential stiffness ratio"})
          EXPECT_NE(std::string(fixed), p.name) << where;
      }
  }

  /// The example values of a normal law's parameters change its force.
  template <typename Law>
  void
  check_normal_law_parameters_reach_the_force()
  {
    for (const dem::LawParameter &p : dem::law_parameters<Law>())
      {
        dem::ContactParameters changed;
        changed.law_parameters[p.name] = p.example_value;
        const PairCase a     = pair_cases<Law>(dem::ContactParameters{})[1];
        const PairCase b     = pair_cases<Law>(changed)[1];
        const double   delta = 1e-3 * a.radius_a;
        const double   fa =
          Law::evaluate(delta, a.radius_a, a.radius_b, a.pair).force;
        const double fb =
          Law::evaluate(delta, b.radius_a, b.radius_b, b.pair).force;
        EXPECT_GT(std::abs(fb / fa - 1.0), 1e-6)
          << Law::name << ": " << p.name << " = " << p.example_value
          << " does not change the force";
      }
  }

  /**
   * A damping law: a non-negative, finite coefficient (it dissipates) for
   * every pair type and stiffness, symmetric in the two bodies.
   */
  template <typename Law>
  void
  check_damping_law(const dem::ContactParameters &contact = {})
  {
    for (const PairCase &c : pair_cases<Law>(contact))
      for (const double stiffness : {0.0, 1e6, 3e10})
        for (const double mass : {1e-4, 0.3})
          {
            const double coefficient =
              Law::coefficient(stiffness, mass, c.pair);
            EXPECT_TRUE(std::isfinite(coefficient)) << Law::name << c.what;
            EXPECT_GE(coefficient, 0.0) << Law::name << ", " << c.what;
            EXPECT_EQ(Law::coefficient(stiffness, mass, swapped(c.pair)),
                      coefficient)
              << Law::name << ", " << c.what;
          }
  }

  /**
   * A tangential law (doc/design.md §2.4): no force without displacement
   * and slip, the Coulomb limit |F_t| ≤ μ F_N (relative 1e-12), a
   * non-negative stored energy, and below the limit at rest the force is
   * −dU/dξ (central difference, relative 1e-6).
   */
  template <typename Law>
  void
  check_tangential_law(const dem::ContactParameters &contact = {})
  {
    const double dt = 1e-7, normal_force = 50, normal_stiffness = 2e10,
                 normal_damping = 20;
    for (const PairCase &c : pair_cases<Law>(contact))
      {
        const std::string where = std::string(Law::name) + ", " + c.what;
        double            xi    = 0;
        EXPECT_EQ(
          Law::force(
            xi, 0, dt, normal_force, normal_stiffness, normal_damping, c.pair),
          0.0)
          << where;
        EXPECT_EQ(xi, 0.0) << where;
        for (const double velocity : {-3.0, -1e-3, 0.0, 2e-4, 5.0})
          for (const double start : {-1e-6, 0.0, 3e-9, 1e-5})
            {
              xi             = start;
              const double f = Law::force(xi,
                                          velocity,
                                          dt,
                                          normal_force,
                                          normal_stiffness,
                                          normal_damping,
                                          c.pair);
              EXPECT_LE(std::abs(f),
                        c.pair.friction * normal_force * (1 + 1e-12))
                << where << " v = " << velocity << " ξ0 = " << start;
              EXPECT_GE(Law::elastic_energy(xi, normal_stiffness, c.pair), 0.0)
                << where;
            }
        // Below the Coulomb limit, at rest: F_t = −dU/dξ.
        const double xi0 = 1e-10, h = 1e-4 * xi0;
        xi             = xi0;
        const double f = Law::force(
          xi, 0, dt, normal_force, normal_stiffness, normal_damping, c.pair);
        ASSERT_LT(std::abs(f), c.pair.friction * normal_force) << where;
        const double du =
          (Law::elastic_energy(xi0 + h, normal_stiffness, c.pair) -
           Law::elastic_energy(xi0 - h, normal_stiffness, c.pair)) /
          (2 * h);
        EXPECT_NEAR(-du / f, 1.0, 1e-6) << where;
      }
  }
} // namespace law_checks

#endif
