// The portable elementary functions (dem/portable_math.h): accuracy against a
// 64-bit-significand reference, the special values of C99 Annex F, sincos
// against sin and cos, correctly rounded reference values, and a checksum of
// the bits of many results, which must be the same on every x86-64 machine
// and build.

#include <dem/portable_math.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace
{
  namespace pm = dem::portable;

  constexpr double infinity     = std::numeric_limits<double>::infinity();
  const double     not_a_number = std::numeric_limits<double>::quiet_NaN();
  constexpr double pi           = 0x1.921fb54442d18p+1;
  constexpr double pi_2         = 0x1.921fb54442d18p+0;
  constexpr double pi_4         = 0x1.921fb54442d18p-1;
  constexpr double pi3_4        = 0x1.2d97c7f3321d2p+1;

  using Rng = std::mt19937_64;

  std::uint64_t
  bits(const double x)
  {
    std::uint64_t u;
    std::memcpy(&u, &x, sizeof u);
    return u;
  }

  double
  from_bits(const std::uint64_t u)
  {
    double x;
    std::memcpy(&x, &u, sizeof x);
    return x;
  }

  // ---------------------------------------------------------------------
  // Arguments: drawn from the generator's bits with IEEE operations only,
  // so that they are the same everywhere (no libm, no distribution object).
  // ---------------------------------------------------------------------

  /// Uniform in [0, 1).
  double
  unit(Rng &rng)
  {
    return static_cast<double>(rng() >> 11) * 0x1p-53;
  }

  /// Uniform in [a, b).
  double
  uniform(Rng &rng, const double a, const double b)
  {
    return a + (b - a) * unit(rng);
  }

  /// Positive, with the binary exponent uniform in [e_lo, e_hi) and a
  /// uniform significand (subnormal below 2⁻¹⁰²²).
  double
  log_uniform(Rng &rng, const int e_lo, const int e_hi)
  {
    const int e =
      e_lo + static_cast<int>(rng() % static_cast<std::uint64_t>(e_hi - e_lo));
    const std::uint64_t r = rng();
    if (e >= -1022)
      return from_bits((static_cast<std::uint64_t>(e + 1023) << 52) |
                       (r & 0x000fffffffffffffULL));
    const int shift = e + 1074; // 0 … 51
    return from_bits((1ULL << shift) | (r & ((1ULL << shift) - 1)));
  }

  double
  random_sign(Rng &rng, const double x)
  {
    return (rng() & 1) != 0 ? -x : x;
  }

  // ---------------------------------------------------------------------
  // Error in ulps of the double result against a long double reference.
  // ---------------------------------------------------------------------

  double
  ulp_error(const double value, const long double reference)
  {
    if (std::isnan(reference) || std::isnan(value))
      return std::isnan(reference) && std::isnan(value) ? 0.0 : infinity;
    const long double largest = DBL_MAX;
    if (std::fabs(reference) > largest)
      {
        // Beyond the largest double: +∞ or the largest double, whichever
        // is nearer, with the ulp of the top binade.
        if (std::isinf(value) && (value > 0) == (reference > 0))
          return std::fabs(reference) >= largest + std::ldexp(1.0L, 970) ?
                   0.0 :
                   infinity;
      }
    if (std::isinf(value))
      return std::isinf(reference) && (value > 0) == (reference > 0) ? 0.0 :
                                                                       infinity;
    int exponent;
    std::frexp(reference, &exponent); // |reference| = f·2^exponent, f ≥ 1/2
    const long double ulp =
      std::ldexp(1.0L, std::max(exponent - 1, -1022) - 52);
    return static_cast<double>(
      std::fabs(static_cast<long double>(value) - reference) / ulp);
  }

  struct Worst
  {
    double ulps = 0.0;
    double x    = 0.0;
    double y    = 0.0;
  };

  /// Largest error of f against reference over n arguments from draw.
  Worst
  measure_1(const int                                      n,
            Rng                                           &rng,
            const std::function<double(Rng &)>            &draw,
            const std::function<double(double)>           &f,
            const std::function<long double(long double)> &reference)
  {
    Worst worst;
    for (int i = 0; i < n; ++i)
      {
        const double x = draw(rng);
        const double e = ulp_error(f(x), reference(x));
        if (e > worst.ulps)
          worst = {e, x, 0.0};
      }
    return worst;
  }

  Worst
  measure_2(
    const int                                                   n,
    Rng                                                        &rng,
    const std::function<void(Rng &, double &, double &)>       &draw,
    const std::function<double(double, double)>                &f,
    const std::function<long double(long double, long double)> &reference)
  {
    Worst worst;
    for (int i = 0; i < n; ++i)
      {
        double x, y;
        draw(rng, x, y);
        const double e = ulp_error(f(x, y), reference(x, y));
        if (e > worst.ulps)
          worst = {e, x, y};
      }
    return worst;
  }

  void
  report(const std::string &range, const Worst &worst)
  {
    std::printf("[ %s ] max error %.4f ulp at (%.17g, %.17g)\n",
                range.c_str(),
                worst.ulps,
                worst.x,
                worst.y);
    EXPECT_LE(worst.ulps, 1.0)
      << range << " at (" << worst.x << ", " << worst.y << ")";
  }

  // The references: the long double functions of the C library.
  long double
  sin_ref(const long double x)
  {
    return std::sin(x);
  }

  long double
  cos_ref(const long double x)
  {
    return std::cos(x);
  }

  long double
  atan_ref(const long double x)
  {
    return std::atan(x);
  }

  long double
  exp_ref(const long double x)
  {
    return std::exp(x);
  }

  long double
  log_ref(const long double x)
  {
    return std::log(x);
  }

  long double
  log1p_ref(const long double x)
  {
    return std::log1p(x);
  }

  long double
  atan2_ref(const long double y, const long double x)
  {
    return std::atan2(y, x);
  }

  long double
  pow_ref(const long double x, const long double y)
  {
    return std::pow(x, y);
  }

  long double
  hypot_ref(const long double x, const long double y)
  {
    return std::hypot(x, y);
  }

  double
  sin_of(const double x)
  {
    return pm::sin(x);
  }

  double
  cos_of(const double x)
  {
    return pm::cos(x);
  }

  // About 10⁶ arguments per function, split over its ranges.
  constexpr int per_function = 1000000;
} // namespace

// ---------------------------------------------------------------------------
// Accuracy: at most 1 ulp over the ranges that matter (the header lists the
// maxima measured).
// ---------------------------------------------------------------------------

TEST(PortableMath, SinCosAccuracy)
{
  Rng       rng(20240611);
  const int n = per_function / 4;
  for (const bool is_sin : {true, false})
    {
      const auto        f    = is_sin ? sin_of : cos_of;
      const auto        ref  = is_sin ? sin_ref : cos_ref;
      const std::string name = is_sin ? "sin" : "cos";
      report(name + " [-pi, pi]",
             measure_1(
               n, rng, [](Rng &r) { return uniform(r, -pi, pi); }, f, ref));
      report(name + " [-1e6, 1e6]",
             measure_1(
               n, rng, [](Rng &r) { return uniform(r, -1e6, 1e6); }, f, ref));
      report(name + " |x| in [2^-30, 2^20)",
             measure_1(
               n,
               rng,
               [](Rng &r) { return random_sign(r, log_uniform(r, -30, 20)); },
               f,
               ref));
      // Beyond the Cody–Waite range: the exact reduction.
      report(name + " |x| in [2^20, 2^1024)",
             measure_1(
               n / 4,
               rng,
               [](Rng &r) { return random_sign(r, log_uniform(r, 20, 1024)); },
               f,
               ref));
    }
}

TEST(PortableMath, SinCosNearMultiplesOfHalfPi)
{
  // The doubles next to k·π/2 for k < 2²⁰, where the Cody–Waite reduction
  // takes its second step: all k below 10⁵, then random ones.
  Worst worst;
  Rng   rng(7);
  for (int i = 0; i < 200000; ++i)
    {
      const double      k      = i < 100000 ? static_cast<double>(i) :
                                              static_cast<double>(rng() % (1ULL << 20));
      const long double target = k * 1.5707963267948966192313216916397514L;
      const double      x      = static_cast<double>(target);
      for (int step = -2; step <= 2; ++step)
        {
          const double xs = from_bits(bits(x) + step);
          if (!(xs > 0))
            continue;
          for (const bool is_sin : {true, false})
            {
              const double e =
                is_sin ? ulp_error(pm::sin(xs), std::sin((long double)xs)) :
                         ulp_error(pm::cos(xs), std::cos((long double)xs));
              if (e > worst.ulps)
                worst = {e, xs, is_sin ? 1.0 : 0.0};
            }
        }
    }
  report("sin, cos next to k pi/2 (y = 1: sin)", worst);
}

TEST(PortableMath, Atan2Accuracy)
{
  Rng       rng(42);
  const int n = per_function / 4;
  // All quadrants and magnitudes: tiny and huge ratios included.
  report("atan2 |y|, |x| in [2^-1000, 2^1000)",
         measure_2(
           n,
           rng,
           [](Rng &r, double &y, double &x) {
             y = random_sign(r, log_uniform(r, -1000, 1000));
             x = random_sign(r, log_uniform(r, -1000, 1000));
           },
           pm::atan2,
           atan2_ref));
  report("atan2 on circles",
         measure_2(
           n,
           rng,
           [](Rng &r, double &y, double &x) {
             double       sin_t, cos_t;
             const double scale = log_uniform(r, -20, 20);
             pm::sincos(uniform(r, -pi, pi), sin_t, cos_t);
             y = scale * sin_t;
             x = scale * cos_t;
           },
           pm::atan2,
           atan2_ref));
  report("atan2 ratio in [2^-40, 2^40)",
         measure_2(
           n,
           rng,
           [](Rng &r, double &y, double &x) {
             x = random_sign(r, log_uniform(r, -500, 500));
             y = random_sign(r, std::fabs(x) * log_uniform(r, -40, 40));
           },
           pm::atan2,
           atan2_ref));
  report("atan2 subnormal",
         measure_2(
           n,
           rng,
           [](Rng &r, double &y, double &x) {
             y = random_sign(r, log_uniform(r, -1074, -1000));
             x = random_sign(r, log_uniform(r, -1074, -1000));
           },
           pm::atan2,
           atan2_ref));
}

TEST(PortableMath, AtanAccuracy)
{
  Rng       rng(43);
  const int n = per_function / 2;
  report("atan [-2, 2]",
         measure_1(
           n,
           rng,
           [](Rng &r) { return uniform(r, -2.0, 2.0); },
           pm::atan,
           atan_ref));
  report("atan |x| in [2^-40, 2^60)",
         measure_1(
           n,
           rng,
           [](Rng &r) { return random_sign(r, log_uniform(r, -40, 60)); },
           pm::atan,
           atan_ref));
}

TEST(PortableMath, ExpAccuracy)
{
  Rng       rng(44);
  const int n = per_function / 4;
  report("exp [-745, 709.78]",
         measure_1(
           n,
           rng,
           [](Rng &r) { return uniform(r, -745.0, 709.78); },
           pm::exp,
           exp_ref));
  report(
    "exp [-1, 1]",
    measure_1(
      n, rng, [](Rng &r) { return uniform(r, -1.0, 1.0); }, pm::exp, exp_ref));
  report("exp subnormal results [-745.13, -708.4]",
         measure_1(
           n,
           rng,
           [](Rng &r) { return uniform(r, -745.13, -708.4); },
           pm::exp,
           exp_ref));
  report("exp |x| in [2^-60, 1)",
         measure_1(
           n,
           rng,
           [](Rng &r) { return random_sign(r, log_uniform(r, -60, 0)); },
           pm::exp,
           exp_ref));
}

TEST(PortableMath, LogAccuracy)
{
  Rng       rng(45);
  const int n = per_function / 3;
  report("log (0, 2^997) incl. subnormals",
         measure_1(
           n,
           rng,
           [](Rng &r) { return log_uniform(r, -1074, 997); },
           pm::log,
           log_ref));
  report(
    "log [0.5, 2]",
    measure_1(
      n, rng, [](Rng &r) { return uniform(r, 0.5, 2.0); }, pm::log, log_ref));
  report("log 1 ± [2^-60, 2^-4)",
         measure_1(
           n,
           rng,
           [](Rng &r) { return 1.0 + random_sign(r, log_uniform(r, -60, -4)); },
           pm::log,
           log_ref));
}

TEST(PortableMath, Log1pAccuracy)
{
  Rng       rng(46);
  const int n = per_function / 3;
  report("log1p [2^-60, 2^997)",
         measure_1(
           n,
           rng,
           [](Rng &r) { return log_uniform(r, -60, 997); },
           pm::log1p,
           log1p_ref));
  report("log1p -[2^-60, 1)",
         measure_1(
           n,
           rng,
           [](Rng &r) { return -log_uniform(r, -60, 0); },
           pm::log1p,
           log1p_ref));
  report("log1p -1 + [2^-53, 2^-1)",
         measure_1(
           n,
           rng,
           [](Rng &r) { return -1.0 + log_uniform(r, -53, -1); },
           pm::log1p,
           log1p_ref));
}

TEST(PortableMath, PowAccuracy)
{
  Rng       rng(47);
  const int n = per_function / 5;
  // y so that |y log x| < 700.
  const auto moderate = [](Rng &r, double &x, double &y) {
    x                   = log_uniform(r, -1000, 1000);
    const long double l = std::log(static_cast<long double>(x));
    y                   = static_cast<double>(uniform(r, -700.0, 700.0) / l);
  };
  report("pow x in [2^-1000, 2^1000), |y log x| < 700",
         measure_2(n, rng, moderate, pm::pow, pow_ref));
  report("pow x = 1 ± [2^-40, 2^-4), |y log x| < 700",
         measure_2(
           n,
           rng,
           [](Rng &r, double &x, double &y) {
             x = 1.0 + random_sign(r, log_uniform(r, -40, -4));
             const long double l = std::log(static_cast<long double>(x));
             y = static_cast<double>(uniform(r, -700.0, 700.0) / l);
           },
           pm::pow,
           pow_ref));
  report("pow x in [0.5, 2], y in [-100, 100]",
         measure_2(
           n,
           rng,
           [](Rng &r, double &x, double &y) {
             x = uniform(r, 0.5, 2.0);
             y = uniform(r, -100.0, 100.0);
           },
           pm::pow,
           pow_ref));
  report("pow x < 0, integer y",
         measure_2(
           n,
           rng,
           [](Rng &r, double &x, double &y) {
             x = -log_uniform(r, -8, 8);
             y = static_cast<double>(static_cast<int>(r() % 161) - 80);
           },
           pm::pow,
           pow_ref));
  report("pow subnormal results",
         measure_2(
           n,
           rng,
           [](Rng &r, double &x, double &y) {
             x                   = log_uniform(r, -30, -1);
             const long double l = std::log(static_cast<long double>(x));
             y = static_cast<double>(uniform(r, -745.1, -708.5) / l);
           },
           pm::pow,
           pow_ref));
}

TEST(PortableMath, HypotAccuracy)
{
  Rng       rng(48);
  const int n = per_function / 3;
  report("hypot |x|, |y| in [2^-1074, 2^1024)",
         measure_2(
           n,
           rng,
           [](Rng &r, double &x, double &y) {
             x = random_sign(r, log_uniform(r, -1074, 1024));
             y = random_sign(r, log_uniform(r, -1074, 1024));
           },
           pm::hypot,
           hypot_ref));
  report("hypot |y/x| in [2^-30, 2^30)",
         measure_2(
           n,
           rng,
           [](Rng &r, double &x, double &y) {
             x = random_sign(r, log_uniform(r, -1040, 990));
             y = random_sign(r, std::fabs(x) * log_uniform(r, -30, 30));
           },
           pm::hypot,
           hypot_ref));
  report("hypot subnormal",
         measure_2(
           n,
           rng,
           [](Rng &r, double &x, double &y) {
             x = random_sign(r, log_uniform(r, -1074, -1022));
             y = random_sign(r, log_uniform(r, -1074, -1022));
           },
           pm::hypot,
           hypot_ref));
}

// ---------------------------------------------------------------------------
// Special values (C99 Annex F) and results that are exact in mathematics,
// compared bit for bit (so the sign of a zero counts); a NaN only has to be
// a NaN.
// ---------------------------------------------------------------------------

TEST(PortableMath, SpecialValues)
{
  struct Case
  {
    const char *what;
    double      got;
    double      expected;
  };
  const double tiny = 0x1p-1074;
  double       s = 0.0, c = 0.0;
  const Case   cases[] = {
      // sin, cos, sincos
    {"sin(+0)", pm::sin(0.0), 0.0},
    {"sin(-0)", pm::sin(-0.0), -0.0},
    {"sin(+inf)", pm::sin(infinity), not_a_number},
    {"sin(-inf)", pm::sin(-infinity), not_a_number},
    {"sin(nan)", pm::sin(not_a_number), not_a_number},
    {"sin(tiny)", pm::sin(tiny), tiny},
    {"sin(-1e-300)", pm::sin(-1e-300), -1e-300},
    {"cos(+0)", pm::cos(0.0), 1.0},
    {"cos(-0)", pm::cos(-0.0), 1.0},
    {"cos(+inf)", pm::cos(infinity), not_a_number},
    {"cos(nan)", pm::cos(not_a_number), not_a_number},
    {"sincos(-0).s", (pm::sincos(-0.0, s, c), s), -0.0},
    {"sincos(-0).c", (pm::sincos(-0.0, s, c), c), 1.0},
    {"sincos(inf).s", (pm::sincos(infinity, s, c), s), not_a_number},
    {"sincos(inf).c", (pm::sincos(infinity, s, c), c), not_a_number},
    // atan
    {"atan(+0)", pm::atan(0.0), 0.0},
    {"atan(-0)", pm::atan(-0.0), -0.0},
    {"atan(+inf)", pm::atan(infinity), pi_2},
    {"atan(-inf)", pm::atan(-infinity), -pi_2},
    {"atan(nan)", pm::atan(not_a_number), not_a_number},
    {"atan(1)", pm::atan(1.0), pi_4},
    {"atan(-1)", pm::atan(-1.0), -pi_4},
    {"atan(1e300)", pm::atan(1e300), pi_2},
    // atan2
    {"atan2(+0, +0)", pm::atan2(0.0, 0.0), 0.0},
    {"atan2(-0, +0)", pm::atan2(-0.0, 0.0), -0.0},
    {"atan2(+0, -0)", pm::atan2(0.0, -0.0), pi},
    {"atan2(-0, -0)", pm::atan2(-0.0, -0.0), -pi},
    {"atan2(+0, -1)", pm::atan2(0.0, -1.0), pi},
    {"atan2(-0, -1)", pm::atan2(-0.0, -1.0), -pi},
    {"atan2(+0, 1)", pm::atan2(0.0, 1.0), 0.0},
    {"atan2(-0, 1)", pm::atan2(-0.0, 1.0), -0.0},
    {"atan2(1, +0)", pm::atan2(1.0, 0.0), pi_2},
    {"atan2(1, -0)", pm::atan2(1.0, -0.0), pi_2},
    {"atan2(-1, +0)", pm::atan2(-1.0, 0.0), -pi_2},
    {"atan2(-1, -0)", pm::atan2(-1.0, -0.0), -pi_2},
    {"atan2(1, -inf)", pm::atan2(1.0, -infinity), pi},
    {"atan2(-1, -inf)", pm::atan2(-1.0, -infinity), -pi},
    {"atan2(1, +inf)", pm::atan2(1.0, infinity), 0.0},
    {"atan2(-1, +inf)", pm::atan2(-1.0, infinity), -0.0},
    {"atan2(+inf, 1)", pm::atan2(infinity, 1.0), pi_2},
    {"atan2(-inf, -1)", pm::atan2(-infinity, -1.0), -pi_2},
    {"atan2(+inf, -inf)", pm::atan2(infinity, -infinity), pi3_4},
    {"atan2(-inf, -inf)", pm::atan2(-infinity, -infinity), -pi3_4},
    {"atan2(+inf, +inf)", pm::atan2(infinity, infinity), pi_4},
    {"atan2(-inf, +inf)", pm::atan2(-infinity, infinity), -pi_4},
    {"atan2(nan, 1)", pm::atan2(not_a_number, 1.0), not_a_number},
    {"atan2(1, not_a_number)", pm::atan2(1.0, not_a_number), not_a_number},
    {"atan2(1, 1)", pm::atan2(1.0, 1.0), pi_4},
    {"atan2(-1, -1)", pm::atan2(-1.0, -1.0), -pi3_4},
    {"atan2(1e-300, 1e300)", pm::atan2(1e-300, 1e300), 0.0},
    {"atan2(tiny, 1)", pm::atan2(tiny, 1.0), tiny},
    {"atan2(1e300, 1e-300)", pm::atan2(1e300, 1e-300), pi_2},
    {"atan2(-1e-300, -1e300)", pm::atan2(-1e-300, -1e300), -pi},
    // exp
    {"exp(+0)", pm::exp(0.0), 1.0},
    {"exp(-0)", pm::exp(-0.0), 1.0},
    {"exp(+inf)", pm::exp(infinity), infinity},
    {"exp(-inf)", pm::exp(-infinity), 0.0},
    {"exp(nan)", pm::exp(not_a_number), not_a_number},
    {"exp(710)", pm::exp(710.0), infinity},
    {"exp(-746)", pm::exp(-746.0), 0.0},
    {"exp(-745.2)", pm::exp(-745.2), 0.0},
    {"exp(-745.1)", pm::exp(-745.1), tiny},
    {"exp(ln max)", pm::exp(0x1.62e42fefa39efp+9), 0x1.fffffffffff2ap+1023},
    // log
    {"log(+0)", pm::log(0.0), -infinity},
    {"log(-0)", pm::log(-0.0), -infinity},
    {"log(1)", pm::log(1.0), 0.0},
    {"log(-1)", pm::log(-1.0), not_a_number},
    {"log(-inf)", pm::log(-infinity), not_a_number},
    {"log(+inf)", pm::log(infinity), infinity},
    {"log(nan)", pm::log(not_a_number), not_a_number},
    {"log(tiny)", pm::log(tiny), -0x1.74385446d71c3p+9},
    // log1p
    {"log1p(+0)", pm::log1p(0.0), 0.0},
    {"log1p(-0)", pm::log1p(-0.0), -0.0},
    {"log1p(-1)", pm::log1p(-1.0), -infinity},
    {"log1p(-2)", pm::log1p(-2.0), not_a_number},
    {"log1p(-inf)", pm::log1p(-infinity), not_a_number},
    {"log1p(+inf)", pm::log1p(infinity), infinity},
    {"log1p(nan)", pm::log1p(not_a_number), not_a_number},
    {"log1p(tiny)", pm::log1p(tiny), tiny},
    {"log1p(-1e-300)", pm::log1p(-1e-300), -1e-300},
    // pow
    {"pow(nan, 0)", pm::pow(not_a_number, 0.0), 1.0},
    {"pow(nan, -0)", pm::pow(not_a_number, -0.0), 1.0},
    {"pow(1, not_a_number)", pm::pow(1.0, not_a_number), 1.0},
    {"pow(1, inf)", pm::pow(1.0, infinity), 1.0},
    {"pow(nan, 1)", pm::pow(not_a_number, 1.0), not_a_number},
    {"pow(2, not_a_number)", pm::pow(2.0, not_a_number), not_a_number},
    {"pow(+0, -3)", pm::pow(0.0, -3.0), infinity},
    {"pow(-0, -3)", pm::pow(-0.0, -3.0), -infinity},
    {"pow(-0, -2)", pm::pow(-0.0, -2.0), infinity},
    {"pow(-0, -2.5)", pm::pow(-0.0, -2.5), infinity},
    {"pow(-0, -inf)", pm::pow(-0.0, -infinity), infinity},
    {"pow(+0, 3)", pm::pow(0.0, 3.0), 0.0},
    {"pow(-0, 3)", pm::pow(-0.0, 3.0), -0.0},
    {"pow(-0, 2)", pm::pow(-0.0, 2.0), 0.0},
    {"pow(-0, 0.5)", pm::pow(-0.0, 0.5), 0.0},
    {"pow(-0, inf)", pm::pow(-0.0, infinity), 0.0},
    {"pow(-1, inf)", pm::pow(-1.0, infinity), 1.0},
    {"pow(-1, -inf)", pm::pow(-1.0, -infinity), 1.0},
    {"pow(0.5, -inf)", pm::pow(0.5, -infinity), infinity},
    {"pow(-0.5, -inf)", pm::pow(-0.5, -infinity), infinity},
    {"pow(2, -inf)", pm::pow(2.0, -infinity), 0.0},
    {"pow(0.5, inf)", pm::pow(0.5, infinity), 0.0},
    {"pow(-2, inf)", pm::pow(-2.0, infinity), infinity},
    {"pow(-inf, -3)", pm::pow(-infinity, -3.0), -0.0},
    {"pow(-inf, -2)", pm::pow(-infinity, -2.0), 0.0},
    {"pow(-inf, -0.5)", pm::pow(-infinity, -0.5), 0.0},
    {"pow(-inf, 3)", pm::pow(-infinity, 3.0), -infinity},
    {"pow(-inf, 2)", pm::pow(-infinity, 2.0), infinity},
    {"pow(-inf, 0.5)", pm::pow(-infinity, 0.5), infinity},
    {"pow(+inf, -1e-300)", pm::pow(infinity, -1e-300), 0.0},
    {"pow(+inf, 1e-300)", pm::pow(infinity, 1e-300), infinity},
    {"pow(-8, 1/3)", pm::pow(-8.0, 1.0 / 3.0), not_a_number},
    {"pow(-2, 0.5)", pm::pow(-2.0, 0.5), not_a_number},
    {"pow(-2, 3)", pm::pow(-2.0, 3.0), -8.0},
    {"pow(-2, -3)", pm::pow(-2.0, -3.0), -0.125},
    {"pow(-2, 1e300)", pm::pow(-2.0, 1e300), infinity},
    {"pow(-0.5, 1e300)", pm::pow(-0.5, 1e300), 0.0},
    {"pow(2, 10)", pm::pow(2.0, 10.0), 1024.0},
    {"pow(2, -1074)", pm::pow(2.0, -1074.0), tiny},
    {"pow(2, 1024)", pm::pow(2.0, 1024.0), infinity},
    {"pow(10, 5)", pm::pow(10.0, 5.0), 1e5},
    {"pow(3, 20)", pm::pow(3.0, 20.0), 3486784401.0},
    {"pow(0.1, 1)", pm::pow(0.1, 1.0), 0.1},
    {"pow(0.1, 2)", pm::pow(0.1, 2.0), 0.1 * 0.1},
    {"pow(3, -1)", pm::pow(3.0, -1.0), 1.0 / 3.0},
    {"pow(4, 0.5)", pm::pow(4.0, 0.5), 2.0},
    {"pow(tiny, 0.5)", pm::pow(tiny, 0.5), 0x1p-537},
    {"pow(1.5, 1e-300)", pm::pow(1.5, 1e-300), 1.0},
    // hypot
    {"hypot(3, 4)", pm::hypot(3.0, 4.0), 5.0},
    {"hypot(-3, -4)", pm::hypot(-3.0, -4.0), 5.0},
    {"hypot(+0, -0)", pm::hypot(0.0, -0.0), 0.0},
    {"hypot(-2, 0)", pm::hypot(-2.0, 0.0), 2.0},
    {"hypot(inf, not_a_number)", pm::hypot(infinity, not_a_number), infinity},
    {"hypot(nan, -inf)", pm::hypot(not_a_number, -infinity), infinity},
    {"hypot(nan, 1)", pm::hypot(not_a_number, 1.0), not_a_number},
    {"hypot(1e308, 1e308)", pm::hypot(1e308, 1e308), 0x1.92c80954c51f5p+1023},
    {"hypot(DBL_MAX, DBL_MAX)", pm::hypot(DBL_MAX, DBL_MAX), infinity},
    {"hypot(3 tiny, 4 tiny)", pm::hypot(3 * tiny, 4 * tiny), 5 * tiny},
    {"hypot(3e-300, 4e-300)", pm::hypot(3e-300, 4e-300), 5e-300},
    {"hypot(1, 1e-300)", pm::hypot(1.0, 1e-300), 1.0},
  };
  for (const Case &k : cases)
    {
      if (std::isnan(k.expected))
        EXPECT_TRUE(std::isnan(k.got)) << k.what << " = " << k.got;
      else
        EXPECT_EQ(bits(k.got), bits(k.expected))
          << k.what << " = " << k.got << ", expected " << k.expected;
    }
}

// ---------------------------------------------------------------------------
// sincos is bitwise sin and cos.
// ---------------------------------------------------------------------------

namespace
{
  /// The i-th argument of the sincos tests: five classes in turn.
  double
  sincos_argument(Rng &rng, const int i)
  {
    switch (i % 5)
      {
        case 0:
          return uniform(rng, -pi, pi);
        case 1:
          return uniform(rng, -1e6, 1e6);
        case 2:
          return random_sign(rng, log_uniform(rng, -1074, 1024));
        case 3:
          {
            // Next to a multiple of π/2.
            const double k    = static_cast<double>(rng() % (1ULL << 20));
            const int    step = static_cast<int>(rng() % 5) - 2;
            return from_bits(bits(k * pi_2) + step);
          }
        default:
          return random_sign(rng, log_uniform(rng, -30, 3));
      }
  }
} // namespace

TEST(PortableMath, SincosIsSinAndCos)
{
  Rng rng(49);
  int checked = 0;
  for (int i = 0; i < per_function; ++i)
    {
      const double x = sincos_argument(rng, i);
      double       s, c;
      pm::sincos(x, s, c);
      ASSERT_EQ(bits(s), bits(pm::sin(x))) << "x = " << x;
      ASSERT_EQ(bits(c), bits(pm::cos(x))) << "x = " << x;
      ++checked;
    }
  EXPECT_EQ(checked, per_function);
}

// sincos_many is sincos, bit for bit, on every class of argument above and
// on the special values, in batches of every length up to 300 (the
// vectorised loop's remainders included).
TEST(PortableMath, SincosManyIsSincos)
{
  Rng                 rng(50);
  std::vector<double> x;
  for (int i = 0; i < per_function; ++i)
    {
      x.push_back(sincos_argument(rng, i));
      if (i % 1000 == 0)
        for (const double special : {0.0,
                                     -0.0,
                                     0x1p-26,
                                     -0x1p-27,
                                     0x1.921fb54442d18p+20,
                                     std::numeric_limits<double>::infinity(),
                                     std::numeric_limits<double>::quiet_NaN(),
                                     std::numeric_limits<double>::denorm_min()})
          x.push_back(special);
    }
  std::vector<double> s(x.size()), c(x.size());
  std::size_t         begin = 0;
  for (std::size_t length = 0; begin < x.size(); length = (length + 1) % 301)
    {
      const std::size_t m = std::min(length, x.size() - begin);
      pm::sincos_many(m, x.data() + begin, s.data() + begin, c.data() + begin);
      begin += m;
    }
  for (std::size_t k = 0; k < x.size(); ++k)
    {
      double s_k, c_k;
      pm::sincos(x[k], s_k, c_k);
      ASSERT_EQ(bits(s[k]), bits(s_k)) << "x = " << x[k];
      ASSERT_EQ(bits(c[k]), bits(c_k)) << "x = " << x[k];
    }
}

// ---------------------------------------------------------------------------
// Reference values: the exact values rounded to 20 significant digits
// (evaluated with 80-digit arithmetic, mpmath), each farther than 2⁻⁵⁶ of
// itself from a midpoint between doubles, so that the decimal string rounds
// to the correctly rounded double. The functions must give exactly that.
// ---------------------------------------------------------------------------

TEST(PortableMath, CorrectlyRoundedReferenceValues)
{
  struct Case
  {
    const char *what;
    double      got;
    const char *value;
  };
  const Case cases[] = {
    {"sin(1)", pm::sin(1.0), "8.4147098480789650665e-1"},
    {"cos(1)", pm::cos(1.0), "5.403023058681397174e-1"},
    {"sin(1e6)", pm::sin(1e6), "-3.4999350217129295212e-1"},
    {"cos(-123456.789)", pm::cos(-123456.789), "5.1672532718701382663e-2"},
    {"sin(1e22)", pm::sin(1e22), "-8.5220084976718880177e-1"},
    {"cos(1e300)", pm::cos(1e300), "-5.7538611195754904669e-1"},
    {"sin(fl(pi))", pm::sin(pi), "1.2246467991473531772e-16"},
    {"cos(fl(pi/2))", pm::cos(pi_2), "6.1232339957367658861e-17"},
    {"sin(fl(pi/4))", pm::sin(pi_4), "7.0710678118654750275e-1"},
    {"atan2(-0.5, -3)", pm::atan2(-0.5, -3.0), "-2.9764439761751664002"},
    {"atan2(1e-300, 3e-300)",
     pm::atan2(1e-300, 3e-300),
     "3.2175055439664217682e-1"},
    {"atan(0.75)", pm::atan(0.75), "6.435011087932843868e-1"},
    {"atan(1e10)", pm::atan(1e10), "1.5707963266948966192"},
    {"atan(-0.01)", pm::atan(-0.01), "-9.9996666866652384145e-3"},
    {"exp(1)", pm::exp(1.0), "2.7182818284590452354"},
    {"exp(-745)", pm::exp(-745.0), "2.8223507304719370764e-324"},
    {"exp(709.78)", pm::exp(709.78), "1.7928227943945156209e+308"},
    {"exp(-708.9)", pm::exp(-708.9), "1.3447506992632946914e-308"},
    {"exp(1e-10)", pm::exp(1e-10), "1.0000000001"},
    {"log(2)", pm::log(2.0), "6.9314718055994530942e-1"},
    {"log(1e-310)", pm::log(1e-310), "-7.138013788281541651e+2"},
    {"log(1.0000000001)", pm::log(1.0000000001), "1.0000000826903709908e-10"},
    {"log(1e300)", pm::log(1e300), "6.9077552789821370526e+2"},
    {"log1p(1e-10)", pm::log1p(1e-10), "9.9999999995000003644e-11"},
    {"log1p(-0.5)", pm::log1p(-0.5), "-6.9314718055994530942e-1"},
    {"log1p(1e300)", pm::log1p(1e300), "6.9077552789821370526e+2"},
    {"pow(2, 0.5)", pm::pow(2.0, 0.5), "1.4142135623730950488"},
    {"pow(10, -300.5)", pm::pow(10.0, -300.5), "3.162277660168379332e-301"},
    {"pow(1.0000001, 1e7)", pm::pow(1.0000001, 1e7), "2.7182816941320815706"},
    {"pow(-1.5, -7)", pm::pow(-1.5, -7.0), "-5.8527663465935070873e-2"},
    {"pow(0.5, 1074.5)", pm::pow(0.5, 1074.5), "3.49357168525656604e-324"},
    {"hypot(1e300, 1e300)",
     pm::hypot(1e300, 1e300),
     "1.4142135623730951231e+300"},
    {"hypot(1, 1e-8)", pm::hypot(1.0, 1e-8), "1.00000000000000005"},
    {"hypot(3e-320, 4e-320)",
     pm::hypot(3e-320, 4e-320),
     "4.9999443359134150271e-320"},
  };
  for (const Case &k : cases)
    EXPECT_EQ(bits(k.got), bits(std::strtod(k.value, nullptr)))
      << k.what << " = " << k.got << ", expected " << k.value;
}

// ---------------------------------------------------------------------------
// The same bits everywhere: a checksum of the results over fixed arguments,
// recorded once. It must not change with the machine, -march or the
// optimisation level; a deliberate change of an algorithm changes it (and
// then the recorded value, with the reason in the commit).
// ---------------------------------------------------------------------------

TEST(PortableMath, BitsMatchRecordedChecksum)
{
  Rng           rng(2024);
  std::uint64_t hash = 0xcbf29ce484222325ULL; // FNV-1a, 64 bits
  const auto    mix  = [&hash](const double v) {
    std::uint64_t u = bits(v);
    for (int i = 0; i < 8; ++i)
      {
        hash ^= u & 0xff;
        hash *= 0x100000001b3ULL;
        u >>= 8;
      }
  };
  for (int i = 0; i < 20000; ++i)
    {
      const double a = random_sign(rng, log_uniform(rng, -40, 24));
      const double b = random_sign(rng, log_uniform(rng, -1074, 1024));
      const double u = uniform(rng, -745.0, 709.0);
      const double p = log_uniform(rng, -1074, 1024);
      double       s, c;
      pm::sincos(a, s, c);
      mix(s);
      mix(c);
      mix(pm::sin(b));
      mix(pm::cos(b));
      mix(pm::atan2(a, b));
      mix(pm::atan(a));
      mix(pm::exp(u));
      mix(pm::log(p));
      mix(pm::log1p(p));
      const double x = log_uniform(rng, -8, 8);
      const double y = uniform(rng, -80.0, 80.0);
      mix(pm::pow(x, y));
      mix(pm::hypot(a, b));
    }
  std::printf("[ checksum ] %016llx\n", static_cast<unsigned long long>(hash));
  EXPECT_EQ(hash, 0x652f884d677b9ed8ULL);
}
