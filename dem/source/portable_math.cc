// Implementation of dem/portable_math.h: only IEEE-754 basic operations and
// integer manipulation of the bits of doubles (see the header for the
// methods and their accuracy).

#include <dem/kernel_set.h>
#include <dem/portable_math.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace dem
{
  namespace portable
  {
    namespace
    {
      // ---------------------------------------------------------------
      // Bits and double-double building blocks
      // ---------------------------------------------------------------

      inline std::uint64_t
      to_bits(const double x)
      {
        std::uint64_t u;
        std::memcpy(&u, &x, sizeof u);
        return u;
      }

      inline double
      from_bits(const std::uint64_t u)
      {
        double x;
        std::memcpy(&x, &u, sizeof x);
        return x;
      }

      constexpr std::uint64_t sign_mask     = 0x8000000000000000ULL;
      constexpr std::uint64_t exponent_mask = 0x7ff0000000000000ULL;
      constexpr std::uint64_t mantissa_mask = 0x000fffffffffffffULL;

      inline double
      abs_value(const double x)
      {
        return from_bits(to_bits(x) & ~sign_mask);
      }

      inline bool
      sign_bit(const double x)
      {
        return (to_bits(x) & sign_mask) != 0;
      }

      /// |x| with the sign of s.
      inline double
      with_sign(const double x, const double s)
      {
        return from_bits((to_bits(x) & ~sign_mask) | (to_bits(s) & sign_mask));
      }

      inline bool
      is_nan(const double x)
      {
        return (to_bits(x) & ~sign_mask) > exponent_mask;
      }

      /// 2^e for -1022 <= e <= 1023.
      inline double
      power_of_two(const int e)
      {
        return from_bits(static_cast<std::uint64_t>(e + 1023) << 52);
      }

      constexpr double infinity  = std::numeric_limits<double>::infinity();
      constexpr double quiet_nan = std::numeric_limits<double>::quiet_NaN();

      /// 1.5·2⁵²: (x + shift) − shift rounds |x| < 2⁵¹ to an integer.
      constexpr double round_shift = 0x1.8p52;

      inline double
      round_to_integer(const double x)
      {
        return (x + round_shift) - round_shift;
      }

      /// s + e = a + b exactly, s = fl(a + b).
      inline void
      two_sum(const double a, const double b, double &s, double &e)
      {
        s              = a + b;
        const double v = s - a;
        e              = (a - (s - v)) + (b - v);
      }

      /// s + e = a + b exactly when the exponent of a is at least that of b
      /// (in particular when |a| >= |b|).
      inline void
      fast_two_sum(const double a, const double b, double &s, double &e)
      {
        s = a + b;
        e = b - (s - a);
      }

      /// The upper 26 bits of the significand of x (the lower 27 cleared):
      /// x − upper(x) is exact and has at most 27 bits.
      inline double
      upper_half(const double x)
      {
        return from_bits(to_bits(x) & 0xfffffffff8000000ULL);
      }

      /// p = fl(a·b) and p + e = a·b to about 2⁻¹⁰⁵ relative (of the
      /// partial products of the 26- and 27-bit halves only the last one,
      /// of the two low halves, may round).
      inline void
      two_product(const double a, const double b, double &p, double &e)
      {
        p               = a * b;
        const double ah = upper_half(a);
        const double al = a - ah;
        const double bh = upper_half(b);
        const double bl = b - bh;
        e               = (((ah * bh - p) + ah * bl) + al * bh) + al * bl;
      }

      /// p + e = a² to 2⁻⁷⁷ relative: with a = h + l, h the upper 26 bits,
      /// p = h² (exact) and e = l·(h + a), below 2⁻²⁵·p.
      inline void
      two_square(const double a, double &p, double &e)
      {
        const double h = upper_half(a);
        p              = h * h;
        e              = (a - h) * (h + a);
      }

      // ---------------------------------------------------------------
      // sin, cos: reduction by π/2 and the kernels on [−π/4, π/4]
      // ---------------------------------------------------------------

      /// 2/π.
      constexpr double inv_pio2 = 0x1.45f306dc9c883p-1;
      /// π/2 = pio2_1 + pio2_2 + pio2_3 to 2⁻¹²³; pio2_1 and pio2_2 have 33
      /// bits, so their products with an integer k < 2²⁰ are exact.
      constexpr double pio2_1 = 0x1.921fb544p+0;
      constexpr double pio2_2 = 0x1.0b4611a6p-34;
      constexpr double pio2_3 = 0x1.3198a2e037073p-69;
      /// π/2 = pio2_1 + pio2_2 + pio2_3s + pio2_4 to 2⁻¹⁵⁹ (pio2_3s of 33
      /// bits).
      constexpr double pio2_3s = 0x1.3198a2ep-69;
      constexpr double pio2_4  = 0x1.b839a252049c1p-104;
      /// π/2 as a double-double (to 2⁻¹⁰⁹).
      constexpr double pio2_hi = 0x1.921fb54442d18p+0;
      constexpr double pio2_lo = 0x1.1a62633145c07p-54;
      /// Below 2²⁰·π/2 the quotient k < 2²⁰ and the Cody–Waite reduction
      /// holds.
      constexpr double medium_limit = 0x1.921fb54442d18p+20;

      /// The bits of 2/π: word i > 0 holds bits 64(i − 1) + 1 … 64 i after
      /// the binary point, word 0 the (zero) bits before it. reduce_large
      /// reads up to word 19 (for the largest exponent).
      constexpr std::uint64_t two_over_pi_bits[21] = {
        0x0000000000000000ULL, 0xa2f9836e4e441529ULL, 0xfc2757d1f534ddc0ULL,
        0xdb6295993c439041ULL, 0xfe5163abdebbc561ULL, 0xb7246e3a424dd2e0ULL,
        0x06492eea09d1921cULL, 0xfe1deb1cb129a73eULL, 0xe88235f52ebb4484ULL,
        0xe99c7026b45f7e41ULL, 0x3991d639835339f4ULL, 0x9c845f8bbdf9283bULL,
        0x1ff897ffde05980fULL, 0xef2f118b5a0a6d1fULL, 0x6d367ecf27cb09b7ULL,
        0x4f463f669e5fea2dULL, 0x7527bac7ebe5f17bULL, 0x3d0739f78a5292eaULL,
        0x6bfb5fb11f8d5d08ULL, 0x56033046fc7b6babULL, 0xf0cfbc209af4361dULL};

      /// (hi, lo) = a·b as a 128-bit product.
      inline void
      multiply_64(const std::uint64_t a,
                  const std::uint64_t b,
                  std::uint64_t      &hi,
                  std::uint64_t      &lo)
      {
        const std::uint64_t a0 = a & 0xffffffffULL, a1 = a >> 32;
        const std::uint64_t b0 = b & 0xffffffffULL, b1 = b >> 32;
        const std::uint64_t p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0,
                            p11 = a1 * b1;
        const std::uint64_t middle =
          (p00 >> 32) + (p01 & 0xffffffffULL) + (p10 & 0xffffffffULL);
        lo = (middle << 32) | (p00 & 0xffffffffULL);
        hi = p11 + (p01 >> 32) + (p10 >> 32) + (middle >> 32);
      }

      /**
       * Exact reduction of a finite |x| >= medium_limit: x = n·π/2 + hi + lo
       * with |hi + lo| <= π/4 and a relative error below 2⁻⁷⁰; returns n
       * (only n mod 4 is meaningful).
       *
       * |x| = m·2^e with m < 2⁵³ an integer. With 2/π = Σ b_j 2^−j, the terms
       * of x·2/π with j <= e − 2 are multiples of 4 and drop out; the window
       * W of the 192 bits b_(e−1) … b_(e+190) gives x·2/π = m·W·2⁻¹⁹⁰ mod 4
       * up to less than 2⁻¹³⁷. The low 192 bits of m·W hold the quadrant in
       * their top two bits and the fraction below, which is rounded to the
       * nearest quadrant, converted to a double-double and multiplied by π/2.
       */
      int
      reduce_large(const double x, double &hi, double &lo)
      {
        const std::uint64_t ix = to_bits(x) & ~sign_mask;
        const int           e  = static_cast<int>(ix >> 52) - 1075;
        const std::uint64_t m  = (ix & mantissa_mask) | (1ULL << 52);
        // Bit b_j is bit j + 63 of the table, counted from the top of word 0.
        const int     first = e + 62;
        const int     word  = first >> 6;
        const int     shift = first & 63;
        std::uint64_t w[3];
        for (int i = 0; i < 3; ++i)
          w[i] = shift == 0 ?
                   two_over_pi_bits[word + i] :
                   (two_over_pi_bits[word + i] << shift) |
                     (two_over_pi_bits[word + i + 1] >> (64 - shift));
        // m·W mod 2^192 in the words r2 (top), r1, r0.
        std::uint64_t h2, l2, h1, l1;
        multiply_64(m, w[2], h2, l2);
        multiply_64(m, w[1], h1, l1);
        const std::uint64_t l0    = m * w[0];
        const std::uint64_t r0    = l2;
        const std::uint64_t r1    = h2 + l1;
        const std::uint64_t carry = r1 < h2 ? 1 : 0;
        const std::uint64_t r2    = h1 + l0 + carry;
        int                 n     = static_cast<int>(r2 >> 62);
        // The fraction in [0, 1) as a 192-bit number a2 a1 a0.
        std::uint64_t a2       = (r2 << 2) | (r1 >> 62);
        std::uint64_t a1       = (r1 << 2) | (r0 >> 62);
        std::uint64_t a0       = r0 << 2;
        const bool    negative = (a2 >> 63) != 0;
        if (negative)
          {
            // Fraction >= 1/2: the next quadrant, and 1 − fraction.
            ++n;
            a0                     = ~a0 + 1;
            const std::uint64_t c0 = a0 == 0 ? 1 : 0;
            a1                     = ~a1 + c0;
            const std::uint64_t c1 = (c0 != 0 && a1 == 0) ? 1 : 0;
            a2                     = ~a2 + c1;
          }
        // Normalise so that the top bit of a2 is set.
        int zeros = 0;
        while (a2 == 0 && zeros < 192)
          {
            a2 = a1;
            a1 = a0;
            a0 = 0;
            zeros += 64;
          }
        if (a2 == 0)
          {
            hi = lo = 0.0;
            return 0;
          }
        while ((a2 >> 63) == 0)
          {
            a2 = (a2 << 1) | (a1 >> 63);
            a1 = (a1 << 1) | (a0 >> 63);
            a0 <<= 1;
            ++zeros;
          }
        // fraction = (q1·2⁻⁵³ + q2·2⁻¹⁰⁶)·2^−zeros, both conversions exact.
        const std::uint64_t q1 = a2 >> 11;
        const std::uint64_t q2 = ((a2 & 0x7ffULL) << 42) | (a1 >> 22);
        const double f_hi = static_cast<double>(static_cast<std::int64_t>(q1)) *
                            power_of_two(-53 - zeros);
        const double f_lo = static_cast<double>(static_cast<std::int64_t>(q2)) *
                            power_of_two(-106 - zeros);
        double p, pe;
        two_product(f_hi, pio2_hi, p, pe);
        pe += f_hi * pio2_lo + f_lo * pio2_hi;
        fast_two_sum(p, pe, hi, lo);
        if (negative)
          {
            hi = -hi;
            lo = -lo;
          }
        if (sign_bit(x))
          {
            hi = -hi;
            lo = -lo;
            n  = -n;
          }
        return n;
      }

      /// x = n·π/2 + hi + lo for |x| < medium_limit (Cody–Waite); returns n.
      inline int
      reduce_medium(const double x, double &hi, double &lo)
      {
        const double kd = round_to_integer(x * inv_pio2);
        const double t  = x - kd * pio2_1; // exact (Sterbenz)
        double       r, e;
        two_sum(t, -(kd * pio2_2), r, e);
        if (abs_value(r) > 0x1p-30)
          fast_two_sum(r, e - kd * pio2_3, hi, lo);
        else
          {
            // Close to a multiple of π/2: two more exact terms.
            double r2, e2;
            two_sum(r, -(kd * pio2_3s), r2, e2);
            fast_two_sum(r2, (e + e2) - kd * pio2_4, hi, lo);
          }
        return static_cast<int>(kd);
      }

      // sin r = r + r³·S(r²) on |r| <= π/4, relative error 2⁻⁵⁷·⁹.
      constexpr double s0 = -0x1.5555555555548p-3;
      constexpr double s1 = 0x1.111111110f730p-7;
      constexpr double s2 = -0x1.a01a019be9217p-13;
      constexpr double s3 = 0x1.71de35552b52cp-19;
      constexpr double s4 = -0x1.ae5e4b83e46f4p-26;
      constexpr double s5 = 0x1.5d8b559495e30p-33;
      // cos r = 1 − r²/2 + r⁴·C(r²) on |r| <= π/4, relative error 2⁻⁶³·⁹.
      constexpr double c0 = 0x1.555555555554bp-5;
      constexpr double c1 = -0x1.6c16c16c15013p-10;
      constexpr double c2 = 0x1.a01a019c8ed07p-16;
      constexpr double c3 = -0x1.27e4f7f1410dap-22;
      constexpr double c4 = 0x1.1ee9db8e2ed98p-29;
      constexpr double c5 = -0x1.8fa65e910319fp-37;

      /// s0 = s0_hi + s0_lo, s0_hi of 13 bits.
      constexpr double s0_hi = -0x1.555p-3;
      constexpr double s0_lo = -0x1.5555555520000p-17;

      /// x with its significand cut to the upper 13 bits: the square and
      /// the cube of the result are exact, and so is the cube times a
      /// 13-bit constant.
      inline double
      upper_13(const double x)
      {
        return from_bits(to_bits(x) & 0xffffff0000000000ULL);
      }

      /// sin(hi + lo) for |hi + lo| <= π/4, |lo| <= ulp(hi).
      inline double
      sin_kernel(const double hi, const double lo)
      {
        // sin hi = hi + hi³·s0 + hi³·z·Q(z), z = hi². The cubic term, up to
        // a tenth of the result, must not be rounded before the final sum:
        // with hi = a + b, a = upper_13(hi), hi³ = a³ + (3a·b·hi + b³), a³
        // and a³·s0_hi are exact and the rest is below 2⁻¹⁰ of the cubic
        // term.
        const double a  = upper_13(hi);
        const double b  = hi - a;
        const double a3 = (a * a) * a;
        const double m  = a3 * s0_hi;
        const double r3 = ((3.0 * a) * b) * hi + (b * b) * b;
        const double z  = hi * hi;
        const double z2 = z * z;
        const double q  = (s1 + z * s2) + z2 * ((s3 + z * s4) + z2 * s5);
        double       s, e;
        fast_two_sum(hi, m, s, e);
        // sin(hi + lo) = sin hi + lo·cos hi, cos hi ≈ 1 − z/2 here.
        return s + (e + ((a3 * s0_lo + r3 * s0) +
                         ((a3 + r3) * (z * q) + lo * (1.0 - 0.5 * z))));
      }

      /// cos(hi + lo) for |hi + lo| <= π/4, |lo| <= ulp(hi).
      inline double
      cos_kernel(const double hi, const double lo)
      {
        // cos hi = 1 − z/2 + z²·C(z), z = hi²: with hi = a + b as in
        // sin_kernel, z/2 = a²/2 (exact) + b·(a + hi)/2; w is 1 − a²/2
        // rounded and (1 − w) − a²/2 its rounding error.
        const double a  = upper_13(hi);
        const double b  = hi - a;
        const double h  = 0.5 * (a * a);
        const double w  = 1.0 - h;
        const double z  = hi * hi;
        const double z2 = z * z;
        const double p =
          (c0 + z * c1) + z2 * ((c2 + z * c3) + z2 * (c4 + z * c5));
        // cos(hi + lo) = cos hi − lo·sin hi.
        return w +
               ((((1.0 - w) - h) - 0.5 * (b * (a + hi))) + (z2 * p - hi * lo));
      }

      /// For the quadrant n, the value of sin given the kernels' sin and cos
      /// of the reduced argument: sin, cos, −sin, −cos for n = 0, 1, 2, 3
      /// (mod 4), selected with bit operations.
      /// n: a quadrant count or, in its two lowest bits, one (sincos_many).
      inline double
      select_quadrant(const std::uint64_t n,
                      const double        sin_r,
                      const double        cos_r)
      {
        const std::uint64_t odd  = 0 - (n & 1);
        const std::uint64_t sign = (n & 2) << 62;
        return from_bits(((to_bits(cos_r) & odd) | (to_bits(sin_r) & ~odd)) ^
                         sign);
      }

      inline double
      select_quadrant(const int n, const double sin_r, const double cos_r)
      {
        return select_quadrant(static_cast<std::uint64_t>(n & 3), sin_r, cos_r);
      }

      /// sin of n·π/2 + hi + lo.
      inline double
      sin_quadrant(const int n, const double hi, const double lo)
      {
        const double v = (n & 1) != 0 ? cos_kernel(hi, lo) : sin_kernel(hi, lo);
        return (n & 2) != 0 ? -v : v;
      }

      // ---------------------------------------------------------------
      // atan, atan2
      // ---------------------------------------------------------------

      /// atan(j/32), j = 0 … 32, as double-doubles.
      constexpr double atan_table[33][2] = {
        {0x0.0p+0, 0x0.0p+0},
        {0x1.ffd55bba97625p-6, -0x1.5ec431444912cp-60},
        {0x1.ff55bb72cfdeap-5, -0x1.c934d86d23f1dp-60},
        {0x1.7ee182602f10fp-4, -0x1.cfb654c0c3d98p-58},
        {0x1.fd5ba9aac2f6ep-4, -0x1.cd37686760c17p-59},
        {0x1.3d6eee8c6626cp-3, 0x1.61a3b0ce9281bp-57},
        {0x1.7b97b4bce5b02p-3, 0x1.347b0b4f881cap-58},
        {0x1.b90d7529260a2p-3, 0x1.17b10d2e0e5abp-61},
        {0x1.f5b75f92c80ddp-3, 0x1.8ab6e3cf7afbdp-57},
        {0x1.18bf5a30bf178p-2, 0x1.30ca4748b1bf9p-57},
        {0x1.362773707ebccp-2, -0x1.963a544b672d8p-57},
        {0x1.530ad9951cd4ap-2, -0x1.2566480884082p-57},
        {0x1.6f61941e4def1p-2, -0x1.c63aae6f6e918p-56},
        {0x1.8b24d394a1b25p-2, 0x1.b6d0ba3748fa8p-56},
        {0x1.a64eec3cc23fdp-2, -0x1.24dec1b50b7ffp-56},
        {0x1.c0db4c94ec9f0p-2, -0x1.cc1ce70934c34p-56},
        {0x1.dac670561bb4fp-2, 0x1.a2b7f222f65e2p-56},
        {0x1.f40dd0b541418p-2, -0x1.a3992dc382a23p-57},
        {0x1.0657e94db30d0p-1, -0x1.d5b495f6349e6p-56},
        {0x1.1255d9bfbd2a9p-1, -0x1.2bdaee1c0ee35p-58},
        {0x1.1e00babdefeb4p-1, -0x1.928df287a668fp-58},
        {0x1.2958e59308e31p-1, -0x1.09e73b0c6c087p-56},
        {0x1.345f01cce37bbp-1, 0x1.1021137c71102p-55},
        {0x1.3f13fb89e96f4p-1, 0x1.ecf8b492644f0p-56},
        {0x1.4978fa3269ee1p-1, 0x1.2419a87f2a458p-56},
        {0x1.538f57b89061fp-1, -0x1.1bb74abda520cp-55},
        {0x1.5d58987169b18p-1, 0x1.0028e4bc5e7cap-57},
        {0x1.66d663923e087p-1, -0x1.6ea6febe8bbbap-56},
        {0x1.700a7c5784634p-1, -0x1.8c34d25aadef6p-56},
        {0x1.78f6bbd5d315ep-1, 0x1.406a089803740p-55},
        {0x1.819d0b7158a4dp-1, -0x1.bf76229d3b917p-56},
        {0x1.89ff5ff57f1f8p-1, -0x1.55b9a5e177a1bp-55},
        {0x1.921fb54442d18p-1, 0x1.1a62633145c07p-55},
      };

      // atan t = t + t³·A(t²) on |t| <= 1/64, relative error 2⁻⁷².
      constexpr double a0 = -0x1.5555555555555p-2;
      constexpr double a1 = 0x1.99999999926d0p-3;
      constexpr double a2 = -0x1.249247b88940dp-3;
      constexpr double a3 = 0x1.c6e4bd53b2fe9p-4;

      constexpr double pi_hi      = 0x1.921fb54442d18p+1;
      constexpr double pi_lo      = 0x1.1a62633145c07p-53;
      constexpr double pio4_hi    = 0x1.921fb54442d18p-1;
      constexpr double three_pio4 = 0x1.2d97c7f3321d2p+1;

      /// x with the lower 13 bits of the significand cleared (40 bits).
      inline double
      upper_40(const double x)
      {
        return from_bits(to_bits(x) & 0xffffffffffffe000ULL);
      }

      /// atan(c) + atan(th + tl) for c = j/32, |th| <= 1/64 (|tl| small
      /// against th), as hi + lo with hi = fl(atan(c) + th); lo holds the
      /// rest, t³ term included (not normalised).
      inline void
      atan_finish(const int    j,
                  const double th,
                  const double tl,
                  double      &hi,
                  double      &lo)
      {
        const double z    = th * th;
        const double z2   = z * z;
        const double poly = (th * z) * ((a0 + z * a1) + z2 * (a2 + z * a3));
        // The derivative of atan at th is 1/(1 + th²) ≈ 1 − z for tl.
        double e;
        two_sum(atan_table[j][0], th, hi, e);
        lo = e + (atan_table[j][1] + (tl * (1.0 - z) + poly));
      }

      /**
       * atan x as hi + lo for 2⁻²⁷ <= x <= 1 (relative error below 2⁻⁶²;
       * as atan_finish).
       * With c = j/32 nearest to x, t = (x − c)/(1 + c·x): x − c is exact
       * (Sterbenz; x > 1/64 when j >= 1), and 1 + c·x = dh + dl exactly,
       * dh = 1 + c·(upper 40 bits of x) being a multiple of 2⁻⁵⁰ below 2.
       */
      inline void
      atan_unit(const double x, double &hi, double &lo)
      {
        const double jd      = round_to_integer(32.0 * x);
        const double c       = jd * 0x1p-5;
        const double xh      = upper_40(x);
        const double nh      = x - c;
        const double dh      = 1.0 + c * xh;
        const double dl      = c * (x - xh);
        const double inverse = 1.0 / dh;
        const double th      = nh * inverse;
        double       p, pe;
        two_product(th, dh, p, pe);
        const double tl = (((nh - p) - pe) - th * dl) * inverse;
        atan_finish(static_cast<int>(jd), th, tl, hi, lo);
      }

      /**
       * atan(y/x) as hi + lo for 0 < y <= x with 2⁻⁵⁰⁰ <= x <= 2⁵⁰⁰ and
       * y/x >= 2⁻³² (relative error below 2⁻⁶²; as atan_finish). With c = j/32
       * nearest to y/x, t = (y − c·x)/(x + c·y): the numerator is exact as a
       * double-double (c has 6 bits; y − c·x_high is exact by Sterbenz,
       * since y/x > 1/64 when j >= 1), the denominator good to 2⁻⁹², and
       * the quotient is a double-double from one division.
       */
      inline void
      atan_ratio(const double y, const double x, double &hi, double &lo)
      {
        // j = round(32 y/x); 32 y/x <= 1/2 rounds to 0 (ties to even).
        const double jd = round_to_integer(32.0 * (y / x));
        const double c  = jd * 0x1p-5;
        const double xh = upper_half(x);
        double       nh, nl;
        two_sum(y - c * xh, -(c * (x - xh)), nh, nl);
        const double yh = upper_40(y);
        double       dh, dl;
        fast_two_sum(x, c * yh, dh, dl);
        dl += c * (y - yh);
        const double inverse = 1.0 / dh;
        const double th      = nh * inverse;
        double       p, pe;
        two_product(th, dh, p, pe);
        const double tl = ((((nh - p) - pe) + nl) - th * dl) * inverse;
        atan_finish(static_cast<int>(jd), th, tl, hi, lo);
      }

      /**
       * atan(y/x) in [0, π/4] as hi + lo for 0 < y <= x finite: ratios
       * below 2⁻³⁰ give the correctly rounded quotient (within 2⁻⁶⁰ of the
       * arc tangent) and lo = 0, the others atan_ratio after an exact
       * scaling of both into its range.
       */
      inline void
      atan_octant(double y, double x, double &hi, double &lo)
      {
        if (static_cast<int>(to_bits(x) >> 52) -
              static_cast<int>(to_bits(y) >> 52) >
            30)
          {
            hi = y / x;
            lo = 0.0;
            return;
          }
        if (x > 0x1p500)
          {
            x *= 0x1p-600;
            y *= 0x1p-600;
          }
        else if (x < 0x1p-500)
          {
            x *= 0x1p600;
            y *= 0x1p600;
          }
        atan_ratio(y, x, hi, lo);
      }

      /// For atan2 by (|y| > |x|, x < 0): the octant angle a enters as
      /// base + sign·a.
      constexpr double atan2_base[4][2] = {{0.0, 0.0},
                                           {pi_hi, pi_lo},
                                           {pio2_hi, pio2_lo},
                                           {pio2_hi, pio2_lo}};
      constexpr double atan2_sign[4]    = {1.0, -1.0, -1.0, 1.0};

      // ---------------------------------------------------------------
      // exp
      // ---------------------------------------------------------------

      /// 128/ln 2; ln2/128 = ln2_128_hi + ln2_128_lo to 2⁻⁹⁸, the high part
      /// of 35 bits (exact products with integers below 2¹⁸).
      constexpr double inv_ln2_128 = 0x1.71547652b82fep+7;
      constexpr double ln2_128_hi  = 0x1.62e42fefcp-8;
      constexpr double ln2_128_lo  = -0x1.c610ca86c3899p-44;

      /// 2^(j/128), j = 0 … 127, as double-doubles.
      constexpr double exp_table[128][2] = {
        {0x1.0000000000000p+0, 0x0.0p+0},
        {0x1.0163da9fb3335p+0, 0x1.b61299ab8cdb7p-54},
        {0x1.02c9a3e778061p+0, -0x1.19083535b085dp-56},
        {0x1.04315e86e7f85p+0, -0x1.0a31c1977c96ep-54},
        {0x1.059b0d3158574p+0, 0x1.d73e2a475b465p-55},
        {0x1.0706b29ddf6dep+0, -0x1.c91dfe2b13c27p-55},
        {0x1.0874518759bc8p+0, 0x1.186be4bb284ffp-57},
        {0x1.09e3ecac6f383p+0, 0x1.1487818316136p-54},
        {0x1.0b5586cf9890fp+0, 0x1.8a62e4adc610bp-54},
        {0x1.0cc922b7247f7p+0, 0x1.01edc16e24f71p-54},
        {0x1.0e3ec32d3d1a2p+0, 0x1.03a1727c57b53p-59},
        {0x1.0fb66affed31bp+0, -0x1.b9bedc44ebd7bp-57},
        {0x1.11301d0125b51p+0, -0x1.6c51039449b3ap-54},
        {0x1.12abdc06c31ccp+0, -0x1.1b514b36ca5c7p-58},
        {0x1.1429aaea92de0p+0, -0x1.32fbf9af1369ep-54},
        {0x1.15a98c8a58e51p+0, 0x1.2406ab9eeab0ap-55},
        {0x1.172b83c7d517bp+0, -0x1.19041b9d78a76p-55},
        {0x1.18af9388c8deap+0, -0x1.11023d1970f6cp-54},
        {0x1.1a35beb6fcb75p+0, 0x1.e5b4c7b4968e4p-55},
        {0x1.1bbe084045cd4p+0, -0x1.95386352ef607p-54},
        {0x1.1d4873168b9aap+0, 0x1.e016e00a2643cp-54},
        {0x1.1ed5022fcd91dp+0, -0x1.1df98027bb78cp-54},
        {0x1.2063b88628cd6p+0, 0x1.dc775814a8495p-55},
        {0x1.21f49917ddc96p+0, 0x1.2a97e9494a5eep-55},
        {0x1.2387a6e756238p+0, 0x1.9b07eb6c70573p-54},
        {0x1.251ce4fb2a63fp+0, 0x1.ac155bef4f4a4p-55},
        {0x1.26b4565e27cddp+0, 0x1.2bd339940e9d9p-55},
        {0x1.284dfe1f56381p+0, -0x1.a4c3a8c3f0d7ep-54},
        {0x1.29e9df51fdee1p+0, 0x1.612e8afad1255p-55},
        {0x1.2b87fd0dad990p+0, -0x1.10adcd6381aa4p-59},
        {0x1.2d285a6e4030bp+0, 0x1.0024754db41d5p-54},
        {0x1.2ecafa93e2f56p+0, 0x1.1ca0f45d52383p-56},
        {0x1.306fe0a31b715p+0, 0x1.6f46ad23182e4p-55},
        {0x1.32170fc4cd831p+0, 0x1.a9ce78e18047cp-55},
        {0x1.33c08b26416ffp+0, 0x1.32721843659a6p-54},
        {0x1.356c55f929ff1p+0, -0x1.b5cee5c4e4628p-55},
        {0x1.371a7373aa9cbp+0, -0x1.63aeabf42eae2p-54},
        {0x1.38cae6d05d866p+0, -0x1.e958d3c9904bdp-54},
        {0x1.3a7db34e59ff7p+0, -0x1.5e436d661f5e3p-56},
        {0x1.3c32dc313a8e5p+0, -0x1.efff8375d29c3p-54},
        {0x1.3dea64c123422p+0, 0x1.ada0911f09ebcp-55},
        {0x1.3fa4504ac801cp+0, -0x1.7d023f956f9f3p-54},
        {0x1.4160a21f72e2ap+0, -0x1.ef3691c309278p-58},
        {0x1.431f5d950a897p+0, -0x1.1c7dde35f7999p-55},
        {0x1.44e086061892dp+0, 0x1.89b7a04ef80d0p-59},
        {0x1.46a41ed1d0057p+0, 0x1.c944bd1648a76p-54},
        {0x1.486a2b5c13cd0p+0, 0x1.3c1a3b69062f0p-56},
        {0x1.4a32af0d7d3dep+0, 0x1.9cb62f3d1be56p-54},
        {0x1.4bfdad5362a27p+0, 0x1.d4397afec42e2p-56},
        {0x1.4dcb299fddd0dp+0, 0x1.8ecdbbc6a7833p-54},
        {0x1.4f9b2769d2ca7p+0, -0x1.4b309d25957e3p-54},
        {0x1.516daa2cf6642p+0, -0x1.f768569bd93efp-55},
        {0x1.5342b569d4f82p+0, -0x1.07abe1db13cadp-55},
        {0x1.551a4ca5d920fp+0, -0x1.d689cefede59bp-55},
        {0x1.56f4736b527dap+0, 0x1.9bb2c011d93adp-54},
        {0x1.58d12d497c7fdp+0, 0x1.295e15b9a1de8p-55},
        {0x1.5ab07dd485429p+0, 0x1.6324c054647adp-54},
        {0x1.5c9268a5946b7p+0, 0x1.c4b1b816986a2p-60},
        {0x1.5e76f15ad2148p+0, 0x1.ba6f93080e65ep-54},
        {0x1.605e1b976dc09p+0, -0x1.3e2429b56de47p-54},
        {0x1.6247eb03a5585p+0, -0x1.383c17e40b497p-54},
        {0x1.6434634ccc320p+0, -0x1.c483c759d8933p-55},
        {0x1.6623882552225p+0, -0x1.bb60987591c34p-54},
        {0x1.68155d44ca973p+0, 0x1.038ae44f73e65p-57},
        {0x1.6a09e667f3bcdp+0, -0x1.bdd3413b26456p-54},
        {0x1.6c012750bdabfp+0, -0x1.2895667ff0b0dp-56},
        {0x1.6dfb23c651a2fp+0, -0x1.bbe3a683c88abp-57},
        {0x1.6ff7df9519484p+0, -0x1.83c0f25860ef6p-55},
        {0x1.71f75e8ec5f74p+0, -0x1.16e4786887a99p-55},
        {0x1.73f9a48a58174p+0, -0x1.0a8d96c65d53cp-54},
        {0x1.75feb564267c9p+0, -0x1.0245957316dd3p-54},
        {0x1.780694fde5d3fp+0, 0x1.866b80a02162dp-54},
        {0x1.7a11473eb0187p+0, -0x1.41577ee04992fp-55},
        {0x1.7c1ed0130c132p+0, 0x1.f124cd1164dd6p-54},
        {0x1.7e2f336cf4e62p+0, 0x1.05d02ba15797ep-56},
        {0x1.80427543e1a12p+0, -0x1.27c86626d972bp-54},
        {0x1.82589994cce13p+0, -0x1.d4c1dd41532d8p-54},
        {0x1.8471a4623c7adp+0, -0x1.8d684a341cdfbp-55},
        {0x1.868d99b4492edp+0, -0x1.fc6f89bd4f6bap-54},
        {0x1.88ac7d98a6699p+0, 0x1.994c2f37cb53ap-54},
        {0x1.8ace5422aa0dbp+0, 0x1.6e9f156864b27p-54},
        {0x1.8cf3216b5448cp+0, -0x1.0d55e32e9e3aap-56},
        {0x1.8f1ae99157736p+0, 0x1.5cc13a2e3976cp-55},
        {0x1.9145b0b91ffc6p+0, -0x1.dd6792e582524p-54},
        {0x1.93737b0cdc5e5p+0, -0x1.75fc781b57ebcp-57},
        {0x1.95a44cbc8520fp+0, -0x1.64b7c96a5f039p-56},
        {0x1.97d829fde4e50p+0, -0x1.d185b7c1b85d1p-54},
        {0x1.9a0f170ca07bap+0, -0x1.173bd91cee632p-54},
        {0x1.9c49182a3f090p+0, 0x1.c7c46b071f2bep-56},
        {0x1.9e86319e32323p+0, 0x1.824ca78e64c6ep-56},
        {0x1.a0c667b5de565p+0, -0x1.359495d1cd533p-54},
        {0x1.a309bec4a2d33p+0, 0x1.6305c7ddc36abp-54},
        {0x1.a5503b23e255dp+0, -0x1.d2f6edb8d41e1p-54},
        {0x1.a799e1330b358p+0, 0x1.bcb7ecac563c7p-54},
        {0x1.a9e6b5579fdbfp+0, 0x1.0fac90ef7fd31p-54},
        {0x1.ac36bbfd3f37ap+0, -0x1.f9234cae76cd0p-55},
        {0x1.ae89f995ad3adp+0, 0x1.7a1cd345dcc81p-54},
        {0x1.b0e07298db666p+0, -0x1.bdef54c80e425p-54},
        {0x1.b33a2b84f15fbp+0, -0x1.2805e3084d708p-57},
        {0x1.b59728de5593ap+0, -0x1.c71dfbbba6de3p-54},
        {0x1.b7f76f2fb5e47p+0, -0x1.5584f7e54ac3bp-56},
        {0x1.ba5b030a1064ap+0, -0x1.efcd30e54292ep-54},
        {0x1.bcc1e904bc1d2p+0, 0x1.23dd07a2d9e84p-55},
        {0x1.bf2c25bd71e09p+0, -0x1.efdca3f6b9c73p-54},
        {0x1.c199bdd85529cp+0, 0x1.11065895048ddp-55},
        {0x1.c40ab5fffd07ap+0, 0x1.b4537e083c60ap-54},
        {0x1.c67f12e57d14bp+0, 0x1.2884dff483cadp-54},
        {0x1.c8f6d9406e7b5p+0, 0x1.1acbc48805c44p-56},
        {0x1.cb720dcef9069p+0, 0x1.503cbd1e949dbp-56},
        {0x1.cdf0b555dc3fap+0, -0x1.dd83b53829d72p-55},
        {0x1.d072d4a07897cp+0, -0x1.cbc3743797a9cp-54},
        {0x1.d2f87080d89f2p+0, -0x1.d487b719d8578p-54},
        {0x1.d5818dcfba487p+0, 0x1.2ed02d75b3707p-55},
        {0x1.d80e316c98398p+0, -0x1.11ec18beddfe8p-54},
        {0x1.da9e603db3285p+0, 0x1.c2300696db532p-54},
        {0x1.dd321f301b460p+0, 0x1.2da5778f018c3p-54},
        {0x1.dfc97337b9b5fp+0, -0x1.1a5cd4f184b5cp-54},
        {0x1.e264614f5a129p+0, -0x1.7b627817a1496p-54},
        {0x1.e502ee78b3ff6p+0, 0x1.39e8980a9cc8fp-55},
        {0x1.e7a51fbc74c83p+0, 0x1.2d522ca0c8de2p-54},
        {0x1.ea4afa2a490dap+0, -0x1.e9c23179c2893p-54},
        {0x1.ecf482d8e67f1p+0, -0x1.c93f3b411ad8cp-54},
        {0x1.efa1bee615a27p+0, 0x1.dc7f486a4b6b0p-54},
        {0x1.f252b376bba97p+0, 0x1.3a1a5bf0d8e43p-54},
        {0x1.f50765b6e4540p+0, 0x1.9d3e12dd8a18bp-54},
        {0x1.f7bfdad9cbe14p+0, -0x1.dbb12d006350ap-54},
        {0x1.fa7c1819e90d8p+0, 0x1.74853f3a5931ep-55},
        {0x1.fd3c22b8f71f1p+0, 0x1.2eb74966579e7p-57},
      };

      // exp r = 1 + r + r²·E(r) on |r| <= ln2/256, relative error 2⁻⁶⁵.
      constexpr double e0 = 0x1.ffffffffffda6p-2;
      constexpr double e1 = 0x1.555555555577cp-3;
      constexpr double e2 = 0x1.55555d1869bf7p-5;
      constexpr double e3 = 0x1.11110f011113cp-7;

      /**
       * exp(x + xl) for −746 <= x <= 710 and |xl| <= ulp(x); overflows to
       * +∞ and rounds subnormal results once.
       */
      inline double
      exp_core(const double x, const double xl)
      {
        const double kd = round_to_integer(x * inv_ln2_128);
        const int    k  = static_cast<int>(kd);
        // x − kd·ln2_128_hi is exact (Sterbenz; kd·ln2_128_hi is exact).
        const double r  = ((x - kd * ln2_128_hi) - kd * ln2_128_lo) + xl;
        const int    j  = k & 127;
        const int    m  = (k - j) / 128;
        const double r2 = r * r;
        const double p  = r + r2 * ((e0 + r * e1) + r2 * (e2 + r * e3));
        const double th = exp_table[j][0];
        // 2^(j/128)·(1 + p) = th + tail.
        const double tail = exp_table[j][1] + th * p;
        if (m > -1022)
          {
            if (m < 1023)
              return (th + tail) * power_of_two(m);
            // 2^m itself overflows: scale in two steps.
            return ((th + tail) * power_of_two(m - 1)) * 2.0;
          }
        // The result is near or below 2⁻¹⁰²²: with u = result·2¹⁰²², the
        // subnormal grid is that of multiples of 2⁻⁵² in u, the grid of the
        // doubles in [1, 2); adding 1 rounds u once, on that grid.
        const double scale = power_of_two(m + 1022);
        const double uh    = th * scale;
        const double ul    = tail * scale;
        const double u     = uh + ul;
        if (u >= 1.0)
          return u * 0x1p-1022;
        const double w  = 1.0 + uh;
        const double we = (1.0 - w) + uh; // exact
        const double w2 = w + (we + ul);
        return (w2 - 1.0) * 0x1p-1022; // both exact
      }

      // ---------------------------------------------------------------
      // log, log1p
      // ---------------------------------------------------------------

      /// ln 2 = ln2_hi + ln2_lo to 2⁻¹⁰², the high part of 42 bits (exact
      /// products with exponents below 2¹¹).
      constexpr double ln2_hi = 0x1.62e42fefa38p-1;
      constexpr double ln2_lo = 0x1.ef35793c76730p-45;

      /// Subinterval i of z ∈ [0.6875, 1.375): [0.6875 + i/256, + 1/256)
      /// for i < 80, [1 + (i − 80)/128, + 1/128) from 80 on. Each row: 1/c
      /// (24 bits; 1 for the two subintervals next to z = 1), and
      /// log c = −log(1/c) as a high part on the grid of ln2_hi (multiples
      /// of 2⁻⁴²: k·ln2_hi + high part is exact) and a double for the rest.
      constexpr double log_table[128][3] = {
        {0x1.734f0c0000000p+0, -0x1.7cc7f6f347000p-2, 0x1.7d01638033aeap-44},
        {0x1.7137860000000p+0, -0x1.76feea5d47000p-2, -0x1.69997c93f204ep-46},
        {0x1.6f26020000000p+0, -0x1.713e35386a000p-2, -0x1.76a0061938a98p-46},
        {0x1.6d1a620000000p+0, -0x1.6b85b3abfa000p-2, -0x1.fd1a40d332ff3p-45},
        {0x1.6b14900000000p+0, -0x1.65d556f4ce000p-2, -0x1.cd3f4a582f6f9p-53},
        {0x1.6914740000000p+0, -0x1.602d09a709000p-2, -0x1.ea08976e418afp-46},
        {0x1.6719f40000000p+0, -0x1.5a8caf83ee000p-2, 0x1.95dbb0a7f5b78p-48},
        {0x1.6524f80000000p+0, -0x1.54f430c7be000p-2, -0x1.a6d34c08ca452p-46},
        {0x1.63356c0000000p+0, -0x1.4f638013aa000p-2, 0x1.fcfcacb2de886p-44},
        {0x1.614b360000000p+0, -0x1.49da7dbfcc000p-2, -0x1.06992cdaaef3ap-44},
        {0x1.5f66440000000p+0, -0x1.4459202d3a000p-2, 0x1.812e892274dc8p-47},
        {0x1.5d867c0000000p+0, -0x1.3edf458417000p-2, 0x1.f0a9e297faafcp-44},
        {0x1.5babcc0000000p+0, -0x1.396ce231bc000p-2, 0x1.5d92c5673e352p-47},
        {0x1.59d6200000000p+0, -0x1.3401e3eaed000p-2, 0x1.1b8f355526e72p-44},
        {0x1.5805600000000p+0, -0x1.2e9e2b8e12000p-2, -0x1.42f0c128d1317p-45},
        {0x1.56397c0000000p+0, -0x1.2941b0b987000p-2, 0x1.21944b72f6c33p-44},
        {0x1.54725e0000000p+0, -0x1.23ec584dec000p-2, 0x1.6e8b4c8a5991dp-44},
        {0x1.52aff60000000p+0, -0x1.1e9e183c8a000p-2, 0x1.8479f53c15f98p-44},
        {0x1.50f22e0000000p+0, -0x1.1956d385bc000p-2, -0x1.7d24e3ad1a45cp-45},
        {0x1.4f38f60000000p+0, -0x1.14167e6767000p-2, -0x1.e09a3024d7322p-44},
        {0x1.4d843c0000000p+0, -0x1.0edd064378000p-2, -0x1.016a52d84528bp-47},
        {0x1.4bd3ee0000000p+0, -0x1.09aa57a26c000p-2, -0x1.b4efd61736304p-44},
        {0x1.4a27fa0000000p+0, -0x1.047e5e31e8000p-2, -0x1.d51000d0a1e6dp-45},
        {0x1.4880520000000p+0, -0x1.feb22276a0000p-3, -0x1.f31a7de006adbp-45},
        {0x1.46dce40000000p+0, -0x1.f474b5c4e0000p-3, 0x1.bd7ebf1cfa71bp-44},
        {0x1.453d9e0000000p+0, -0x1.ea4448d84a000p-3, -0x1.5e6b1e372f262p-44},
        {0x1.43a2740000000p+0, -0x1.e020d27236000p-3, 0x1.5be04ad6ece1fp-45},
        {0x1.420b520000000p+0, -0x1.d60a157104000p-3, 0x1.5e3b0efc4c134p-44},
        {0x1.40782e0000000p+0, -0x1.cc001295b4000p-3, 0x1.e8a5a5cc9ecfap-46},
        {0x1.3ee8f40000000p+0, -0x1.c20289a180000p-3, 0x1.93292e55ce120p-45},
        {0x1.3d5d9a0000000p+0, -0x1.b81178d382000p-3, -0x1.d85063c1da89ep-46},
        {0x1.3bd60e0000000p+0, -0x1.ae2ca9be72000p-3, -0x1.7995d2e588b3ep-44},
        {0x1.3a52440000000p+0, -0x1.a4540b3e6a000p-3, -0x1.5f7b5c8243af3p-44},
        {0x1.38d22e0000000p+0, -0x1.9a877e06ba000p-3, -0x1.43bcdbf159cafp-44},
        {0x1.3755be0000000p+0, -0x1.90c6e177cc000p-3, 0x1.a47277693cd71p-46},
        {0x1.35dce60000000p+0, -0x1.8712139d0e000p-3, -0x1.328dec2f9af9fp-44},
        {0x1.34679a0000000p+0, -0x1.7d68fe72f6000p-3, 0x1.532a417f5df39p-45},
        {0x1.32f5ce0000000p+0, -0x1.73cb8adcfe000p-3, 0x1.da53d8d1d318ap-44},
        {0x1.3187760000000p+0, -0x1.6a39a0a3be000p-3, 0x1.90ad56665b947p-44},
        {0x1.301c820000000p+0, -0x1.60b30b830a000p-3, 0x1.73d67499879a4p-44},
        {0x1.2eb4ea0000000p+0, -0x1.5737cbb818000p-3, -0x1.9b93b26b86e55p-44},
        {0x1.2d50a00000000p+0, -0x1.4dc7b817bc000p-3, -0x1.c75b60ae1d464p-47},
        {0x1.2bef980000000p+0, -0x1.4462b3bc9c000p-3, 0x1.89360a737fc77p-44},
        {0x1.2a91ca0000000p+0, -0x1.3b08bc0d80000p-3, 0x1.aec7d7275f517p-44},
        {0x1.2937260000000p+0, -0x1.31b996aba4000p-3, -0x1.f02c263a6137bp-44},
        {0x1.27dfa40000000p+0, -0x1.28753ef11a000p-3, -0x1.734fc359868aep-44},
        {0x1.268b380000000p+0, -0x1.1f3b93bf26000p-3, 0x1.6066e9b067a88p-46},
        {0x1.2539d80000000p+0, -0x1.160c80c4b2000p-3, -0x1.ec142a900b313p-45},
        {0x1.23eb7a0000000p+0, -0x1.0ce7f0c4cc000p-3, -0x1.3eb1bac2710cdp-46},
        {0x1.22a0120000000p+0, -0x1.03cdbf7d1e000p-3, -0x1.817f07169ba68p-44},
        {0x1.2157980000000p+0, -0x1.f57bc79900000p-4, -0x1.76a4c9ea8aff8p-46},
        {0x1.2012020000000p+0, -0x1.e3708b5304000p-4, -0x1.05bd3e6c69521p-45},
        {0x1.1ecf440000000p+0, -0x1.d1797ba218000p-4, -0x1.35f51b5f061b0p-44},
        {0x1.1d8f560000000p+0, -0x1.bf9680f9fc000p-4, -0x1.3f81b8d7724dep-45},
        {0x1.1c52300000000p+0, -0x1.adc78265b0000p-4, 0x1.579d209c2345ap-44},
        {0x1.1b17c60000000p+0, -0x1.9c0c2ba4d4000p-4, 0x1.ad1951e8b42b6p-44},
        {0x1.19e0120000000p+0, -0x1.8a647d391c000p-4, -0x1.c19482f9f6ccdp-44},
        {0x1.18ab080000000p+0, -0x1.78d01f23d8000p-4, -0x1.6711794b0e70cp-47},
        {0x1.1778a20000000p+0, -0x1.674f0ee364000p-4, -0x1.a65accca2708bp-44},
        {0x1.1648d60000000p+0, -0x1.55e10e20e0000p-4, -0x1.922500e0afb3bp-47},
        {0x1.151b9a0000000p+0, -0x1.4485dc8dbc000p-4, -0x1.fa67a68d15f4bp-44},
        {0x1.13f0e80000000p+0, -0x1.333d734184000p-4, 0x1.ff3b6ace50af5p-49},
        {0x1.12c8b80000000p+0, -0x1.2207ac8784000p-4, -0x1.472c4fc004aa9p-44},
        {0x1.11a3020000000p+0, -0x1.10e4612cb0000p-4, 0x1.7e109a845d805p-44},
        {0x1.107fbc0000000p+0, -0x1.ffa694dab8000p-5, -0x1.2fd08983860dfp-45},
        {0x1.0f5ee00000000p+0, -0x1.dda8b7c680000p-5, 0x1.1caac64d4aed9p-45},
        {0x1.0e40660000000p+0, -0x1.bbced3a690000p-5, 0x1.885088bdfb456p-46},
        {0x1.0d24460000000p+0, -0x1.9a188df740000p-5, 0x1.0ed8aceb405d4p-44},
        {0x1.0c0a780000000p+0, -0x1.7885892358000p-5, 0x1.0d92d084f92a2p-46},
        {0x1.0af2f80000000p+0, -0x1.5715df4040000p-5, 0x1.8e055df93ffbep-44},
        {0x1.09ddba0000000p+0, -0x1.35c8b2ca10000p-5, -0x1.820c4def45c63p-44},
        {0x1.08cabc0000000p+0, -0x1.149e568008000p-5, 0x1.3030c9a1c45fap-44},
        {0x1.07b9f20000000p+0, -0x1.e72bccc140000p-6, 0x1.93062499a534bp-45},
        {0x1.06ab5a0000000p+0, -0x1.a55f624c60000p-6, 0x1.dec419f2b5285p-45},
        {0x1.059eea0000000p+0, -0x1.63d615c690000p-6, -0x1.7ab2f895961afp-47},
        {0x1.04949c0000000p+0, -0x1.228f827ea0000p-6, -0x1.686df2803cc03p-45},
        {0x1.038c6c0000000p+0, -0x1.c3177b4c80000p-7, 0x1.44245fce37d0bp-44},
        {0x1.0286500000000p+0, -0x1.4192bb9680000p-7, -0x1.95f4755d3a613p-46},
        {0x1.0182440000000p+0, -0x1.8121bb4580000p-8, -0x1.a1bbb82e18d5cp-46},
        {0x1.0000000000000p+0, 0x0.0p+0, 0x0.0p+0},
        {0x1.0000000000000p+0, 0x0.0p+0, 0x0.0p+0},
        {0x1.fa11ca0000000p-1, 0x1.7dc49e7820000p-7, -0x1.ea453db5aedfap-44},
        {0x1.f6310a0000000p-1, 0x1.3cea5df470000p-6, -0x1.68e0bb2d11538p-44},
        {0x1.f25f640000000p-1, 0x1.b9fc0afb00000p-6, -0x1.b97bf0ae65efdp-44},
        {0x1.ee9c800000000p-1, 0x1.1b0d909240000p-5, -0x1.3381e9ae9df10p-44},
        {0x1.eae8080000000p-1, 0x1.58a5b57c90000p-5, -0x1.b23e395718b0ep-45},
        {0x1.e741aa0000000p-1, 0x1.95c836cc90000p-5, -0x1.c0be197c4f058p-45},
        {0x1.e3a9180000000p-1, 0x1.d276b22db0000p-5, 0x1.6b943c787885bp-46},
        {0x1.e01e020000000p-1, 0x1.0759824990000p-4, -0x1.b8e3f64b59fedp-44},
        {0x1.dca01e0000000p-1, 0x1.253f6120a0000p-4, 0x1.4189d7b69873fp-44},
        {0x1.d92f220000000p-1, 0x1.42edcd9a64000p-4, 0x1.bc6a0ea7d0151p-46},
        {0x1.d5cac80000000p-1, 0x1.60658ad374000p-4, 0x1.0c3b9dee9c50dp-44},
        {0x1.d272ca0000000p-1, 0x1.7da76907b0000p-4, 0x1.2cee8c481006fp-44},
        {0x1.cf26e60000000p-1, 0x1.9ab4225204000p-4, -0x1.8a2072678cdf7p-45},
        {0x1.cbe6da0000000p-1, 0x1.b78c7d2b10000p-4, -0x1.24f7f3c3d1dd4p-44},
        {0x1.c8b2660000000p-1, 0x1.d4313a96cc000p-4, -0x1.93d5a79144461p-45},
        {0x1.c5894e0000000p-1, 0x1.f0a3039118000p-4, -0x1.d36060343122ep-44},
        {0x1.c26b540000000p-1, 0x1.06714f3ca6000p-3, -0x1.a38539cde76e2p-45},
        {0x1.bf583e0000000p-1, 0x1.14785c6e74000p-3, 0x1.5ed771057a4a1p-46},
        {0x1.bc4fd60000000p-1, 0x1.2266f328a6000p-3, -0x1.4c7e1b83f8e84p-45},
        {0x1.b951e20000000p-1, 0x1.303d74c648000p-3, -0x1.15295ccdb166fp-50},
        {0x1.b65e2e0000000p-1, 0x1.3dfc2c26cc000p-3, 0x1.8abf362b930e7p-45},
        {0x1.b374840000000p-1, 0x1.4ba37269a6000p-3, -0x1.420f9b3ecb41dp-44},
        {0x1.b094b40000000p-1, 0x1.5933896982000p-3, 0x1.2eb88b6918e20p-48},
        {0x1.adbe880000000p-1, 0x1.66acd4072a000p-3, 0x1.aa1c5bfc6c770p-44},
        {0x1.aaf1d20000000p-1, 0x1.740f93fc04000p-3, -0x1.08b1018f0b768p-44},
        {0x1.a82e660000000p-1, 0x1.815c059c36000p-3, -0x1.00262792efc78p-44},
        {0x1.a574100000000p-1, 0x1.8e92902886000p-3, 0x1.a8b74b13f58d5p-44},
        {0x1.a2c2a80000000p-1, 0x1.9bb36547e0000p-3, -0x1.1dc18a1c998d1p-45},
        {0x1.a01a020000000p-1, 0x1.a8becdf082000p-3, 0x1.e38524f20ae63p-44},
        {0x1.9d79f20000000p-1, 0x1.b5b51740fc000p-3, -0x1.4a9066c043ed5p-44},
        {0x1.9ae24e0000000p-1, 0x1.c2968890c2000p-3, -0x1.cd402ded86c9bp-45},
        {0x1.9852f00000000p-1, 0x1.cf6359209c000p-3, 0x1.7b9639a216c06p-45},
        {0x1.95cbb00000000p-1, 0x1.dc1bcdcabe000p-3, 0x1.916e1a63196c6p-44},
        {0x1.934c680000000p-1, 0x1.e8c0250aa6000p-3, -0x1.6804b80e8e72ap-45},
        {0x1.90d4f20000000p-1, 0x1.f550a0ecb8000p-3, -0x1.2d402a0afc21ep-45},
        {0x1.8e65280000000p-1, 0x1.00e6c38ad5000p-2, 0x1.e188d52b24cadp-50},
        {0x1.8bfce80000000p-1, 0x1.071b860cd6000p-2, -0x1.bcb83a3e019fbp-44},
        {0x1.899c100000000p-1, 0x1.0d46b3d9ab000p-2, 0x1.d41a1f63b293bp-44},
        {0x1.87427c0000000p-1, 0x1.13686fa13b000p-2, -0x1.d3c4299d6a450p-44},
        {0x1.84f00c0000000p-1, 0x1.1980d34542000p-2, 0x1.b7dde7a364a5fp-45},
        {0x1.82a4a00000000p-1, 0x1.1f8ffa248a000p-2, 0x1.7956c040cc921p-45},
        {0x1.8060180000000p-1, 0x1.2596011df7000p-2, 0x1.8e7c4224ea3f8p-44},
        {0x1.7e22560000000p-1, 0x1.2b9301378a000p-2, -0x1.67ac9d6e70e7ep-45},
        {0x1.7beb3a0000000p-1, 0x1.31871a4144000p-2, 0x1.8fd1d948b82f3p-46},
        {0x1.79baa60000000p-1, 0x1.37726827fe000p-2, -0x1.e74b62c4944f9p-44},
        {0x1.7790820000000p-1, 0x1.3d54f7e81f000p-2, 0x1.c6e41598fe6f7p-44},
        {0x1.756cac0000000p-1, 0x1.432ef2f84f000p-2, -0x1.fb037931707cfp-44},
      };

      // log1p t = t − t²/2 + t³·L(t) on −1/256 <= t <= 1/128, relative
      // error 2⁻⁷⁴.
      constexpr double l0 = 0x1.5555555555555p-2;
      constexpr double l1 = -0x1.ffffffffffef8p-3;
      constexpr double l2 = 0x1.99999999b7febp-3;
      constexpr double l3 = -0x1.55555581134f7p-3;
      constexpr double l4 = 0x1.24923f7780972p-3;
      constexpr double l5 = -0x1.ffc7746318a9bp-4;
      constexpr double l6 = 0x1.b2ec35117ce4cp-4;

      /// t³·L(t), given t² = fl(t·t) (Estrin's scheme).
      inline double
      log1p_cubic(const double t, const double t2)
      {
        const double t4 = t2 * t2;
        return (t * t2) * (((l0 + t * l1) + t2 * (l2 + t * l3)) +
                           t4 * ((l4 + t * l5) + t2 * l6));
      }

      /// Bits of 0.6875, the lower end of the range of z.
      constexpr std::uint64_t log_offset = 0x3fe6000000000000ULL;

      /**
       * log x as hi + lo (not normalised) for finite x > 0. With `accurate`
       * the square t² is formed to 2⁻⁷⁷ and its high part summed exactly,
       * for about 2⁻⁶⁸ relative (pow); without, t² is rounded and added to
       * the low part, for about 2⁻⁶⁰ relative.
       */
      template <bool accurate>
      inline void
      log_core(double x, double &hi, double &lo)
      {
        std::uint64_t ix    = to_bits(x);
        int           extra = 0;
        if (ix < 0x0010000000000000ULL)
          {
            // Subnormal: scale into the normal range.
            x *= 0x1p52;
            ix    = to_bits(x);
            extra = -52;
          }
        const std::uint64_t tmp = ix - log_offset;
        const int           i   = static_cast<int>((tmp >> 45) & 127);
        // The exponent k of x = 2^k·z, z ∈ [0.6875, 1.375): the top 12 bits
        // of tmp as a signed number.
        const std::uint64_t top = tmp >> 52;
        const int k = static_cast<int>(top) - (top >= 2048 ? 4096 : 0) + extra;
        const double z         = from_bits(ix - (tmp & 0xfff0000000000000ULL));
        const double inverse_c = log_table[i][0];
        // t = z/c − 1 exactly: the halves of z times the 24-bit 1/c are
        // exact products and zh/c − 1 is exact (Sterbenz).
        const double zh = upper_half(z);
        const double zl = z - zh;
        double       th, tl;
        two_sum(zh * inverse_c - 1.0, zl * inverse_c, th, tl);
        const double kd   = k;
        const double t2   = th * th;
        const double poly = log1p_cubic(th, t2);
        // k ln2 + log c + t − t²/2 + t³·L(t); d/dt of the series is 1 − t,
        // which carries tl. u1 is 0 or larger than |t| (|log c| exceeds the
        // half-width of its subinterval), so the fast sums are exact.
        const double u1 = kd * ln2_hi + log_table[i][1]; // exact
        double       u2, f2;
        fast_two_sum(u1, th, u2, f2);
        const double low =
          f2 + ((kd * ln2_lo + log_table[i][2]) + tl * (1.0 - th));
        if (accurate)
          {
            double q, qe, u3, f3;
            two_square(th, q, qe);
            fast_two_sum(u2, -0.5 * q, u3, f3);
            hi = u3;
            lo = f3 + (low + (poly - 0.5 * qe));
          }
        else
          {
            hi = u2;
            lo = low + (poly - 0.5 * t2);
          }
      }

      // ---------------------------------------------------------------
      // pow
      // ---------------------------------------------------------------

      /// 0 if y is not an integer, 1 if an odd integer, 2 if an even one
      /// (y finite and nonzero).
      inline int
      integer_kind(const double y)
      {
        const std::uint64_t iy = to_bits(y) & ~sign_mask;
        const int           e  = static_cast<int>(iy >> 52) - 1023;
        if (e < 0)
          return 0;
        if (e > 52)
          return 2;
        const std::uint64_t m     = (iy & mantissa_mask) | (1ULL << 52);
        const int           shift = 52 - e;
        if ((m & ((1ULL << shift) - 1)) != 0)
          return 0;
        return ((m >> shift) & 1) != 0 ? 1 : 2;
      }

      /// pow(x, y) for finite x > 0 and 0 < |y| <= 2⁶⁴: exp(y·log x) with
      /// y·log x as a double-double.
      inline double
      pow_positive(const double x, const double y)
      {
        double lh, ll, p, pe, zh, zl;
        log_core<true>(x, lh, ll);
        two_product(y, lh, p, pe);
        // ll is not small against ulp(lh) (it holds the t³ terms): the sum
        // is normalised so that the reduction in exp_core sees all of it.
        fast_two_sum(p, pe + y * ll, zh, zl);
        if (zh > 710.0)
          return infinity;
        if (zh < -746.0)
          return 0.0;
        return exp_core(zh, zl);
      }
    } // namespace

    // -----------------------------------------------------------------
    // The functions
    // -----------------------------------------------------------------

    double
    sin(const double x)
    {
      const double ax = abs_value(x);
      double       hi, lo;
      int          n;
      if (ax < medium_limit)
        {
          if (ax < 0x1p-26)
            return x; // |sin x − x| < ulp(x)/4; keeps −0
          n = reduce_medium(x, hi, lo);
        }
      else
        {
          if (!(ax < infinity))
            return x - x; // NaN for ±∞ and NaN
          n = reduce_large(x, hi, lo);
        }
      return sin_quadrant(n, hi, lo);
    }

    double
    cos(const double x)
    {
      const double ax = abs_value(x);
      double       hi, lo;
      int          n;
      if (ax < medium_limit)
        {
          if (ax < 0x1p-26)
            return ax < 0x1p-27 ? 1.0 : cos_kernel(x, 0.0);
          n = reduce_medium(x, hi, lo);
        }
      else
        {
          if (!(ax < infinity))
            return x - x;
          n = reduce_large(x, hi, lo);
        }
      return sin_quadrant(n + 1, hi, lo);
    }

    void
    sincos(const double x, double &s, double &c)
    {
      const double ax = abs_value(x);
      double       hi, lo;
      int          n;
      if (ax < medium_limit)
        {
          if (ax < 0x1p-26)
            {
              s = x;
              c = ax < 0x1p-27 ? 1.0 : cos_kernel(x, 0.0);
              return;
            }
          n = reduce_medium(x, hi, lo);
        }
      else
        {
          if (!(ax < infinity))
            {
              s = c = x - x;
              return;
            }
          n = reduce_large(x, hi, lo);
        }
      const double sin_r = sin_kernel(hi, lo);
      const double cos_r = cos_kernel(hi, lo);
      s                  = select_quadrant(n, sin_r, cos_r);
      c                  = select_quadrant(n + 1, sin_r, cos_r);
    }

    namespace
    {
      /// sincos_many()'s vectorised loop (always inlined: into the baseline
      /// and into the AVX2 copy below).
      [[gnu::always_inline]] inline void
      sincos_main_path(const std::size_t n,
                       const double     *x,
                       double           *s,
                       double           *c)
      {
        // sincos() on its main path, every branch computed and selected:
        // the same operations in the same order, so the same bits. Every x
        // takes that path; the loop after it gives the others (huge, tiny or
        // not finite) sincos() itself, so what this one made of them does not
        // matter. A select of the argument here (x, or 1 for the others) kept
        // the loop scalar on SSE2: GCC split the product with 2/π into two
        // branches. The quadrant comes from the bits of the shifted sum of
        // round_to_integer(), whose low mantissa bits are the integer's
        // (modulo 4, as in two's complement, for round_shift = 1.5·2⁵²):
        // a conversion to int does not vectorise on SSE2 either.
#pragma omp simd
        for (std::size_t k = 0; k < n; ++k)
          {
            const double        xm      = x[k];
            const double        shifted = xm * inv_pio2 + round_shift;
            const double        kd      = shifted - round_shift;
            const std::uint64_t q       = to_bits(shifted);
            const double        t       = xm - kd * pio2_1;
            double              r, e;
            two_sum(t, -(kd * pio2_2), r, e);
            double hi_far, lo_far, r2, e2, hi_near, lo_near;
            fast_two_sum(r, e - kd * pio2_3, hi_far, lo_far);
            two_sum(r, -(kd * pio2_3s), r2, e2);
            fast_two_sum(r2, (e + e2) - kd * pio2_4, hi_near, lo_near);
            // `far` as a mask from the sign bit of 2⁻³⁰ − |r| (set exactly
            // when |r| > 2⁻³⁰): a bool converted to a 64-bit mask does not
            // vectorise on SSE2, and GCC turns selects of the results into
            // a branch that keeps the loop scalar.
            const std::uint64_t mask =
              0 - (to_bits(0x1p-30 - std::abs(r)) >> 63);
            const double hi =
              from_bits((to_bits(hi_far) & mask) | (to_bits(hi_near) & ~mask));
            const double lo =
              from_bits((to_bits(lo_far) & mask) | (to_bits(lo_near) & ~mask));
            const double sin_r = sin_kernel(hi, lo);
            const double cos_r = cos_kernel(hi, lo);
            s[k]               = select_quadrant(q, sin_r, cos_r);
            c[k]               = select_quadrant(q + 1, sin_r, cos_r);
          }
      }

#if defined(DEM_AVX2_KERNELS)
      /// The same loop compiled for AVX2, in a build for the generic x86-64
      /// (dem/kernel_set.h): no FMA, so the same bits.
      __attribute__((target("avx2"))) void
      sincos_main_path_avx2(const std::size_t n,
                            const double     *x,
                            double           *s,
                            double           *c)
      {
        sincos_main_path(n, x, s, c);
      }
#endif
    } // namespace

    void
    sincos_many(const std::size_t n, const double *x, double *s, double *c)
    {
#if defined(DEM_AVX2_KERNELS)
      if (selected_kernel_set() == KernelSet::avx2)
        sincos_main_path_avx2(n, x, s, c);
      else
#endif
        sincos_main_path(n, x, s, c);
      // The arguments off the main path (huge, tiny or not finite).
      for (std::size_t k = 0; k < n; ++k)
        {
          const double ax = abs_value(x[k]);
          if (!(ax < medium_limit) || ax < 0x1p-26)
            sincos(x[k], s[k], c[k]);
        }
    }

    double
    atan(const double x)
    {
      const double ax = abs_value(x);
      if (ax < 0x1p-27)
        return x; // |atan x − x| < ulp(x)/4; keeps −0
      double hi, lo;
      if (ax <= 1.0)
        {
          atan_unit(ax, hi, lo);
          return with_sign(hi + lo, x);
        }
      if (!(ax <= 0x1p31))
        {
          if (is_nan(x))
            return x + x;
          // π/2 − 1/|x|: the cubic term is below 2⁻⁹³.
          return with_sign(pio2_hi + (pio2_lo - 1.0 / ax), x);
        }
      // π/2 − atan(1/|x|).
      atan_ratio(1.0, ax, hi, lo);
      double r, e;
      fast_two_sum(pio2_hi, -hi, r, e);
      return with_sign(r + (e + (pio2_lo - lo)), x);
    }

    double
    atan2(const double y, const double x)
    {
      if (is_nan(x) || is_nan(y))
        return x + y;
      const double ax         = abs_value(x);
      const double ay         = abs_value(y);
      const bool   x_negative = sign_bit(x);
      if (ay == 0.0)
        return x_negative ? with_sign(pi_hi, y) : y;
      if (ax == 0.0)
        return with_sign(pio2_hi, y);
      if (ax == infinity)
        {
          if (ay == infinity)
            return with_sign(x_negative ? three_pio4 : pio4_hi, y);
          return x_negative ? with_sign(pi_hi, y) : with_sign(0.0, y);
        }
      if (ay == infinity)
        return with_sign(pio2_hi, y);
      // The octant angle a = atan(small/large) and the result
      // base + sign·a, base and sign by the octant.
      const bool   swap = ay > ax;
      const double num  = swap ? ax : ay;
      const double den  = swap ? ay : ax;
      double       hi, lo;
      atan_octant(num, den, hi, lo);
      const int    octant = (swap ? 2 : 0) + (x_negative ? 1 : 0);
      const double sign   = atan2_sign[octant];
      double       s, e;
      fast_two_sum(atan2_base[octant][0], sign * hi, s, e);
      return with_sign(s + (e + (atan2_base[octant][1] + sign * lo)), y);
    }

    double
    exp(const double x)
    {
      if (!(abs_value(x) < 708.0))
        {
          if (is_nan(x))
            return x + x;
          if (x > 0x1.62e42fefa39efp+9) // ln of the largest double
            return infinity;
          if (x < -746.0) // below ln 2⁻¹⁰⁷⁵: rounds to +0
            return 0.0;
        }
      return exp_core(x, 0.0);
    }

    double
    log(const double x)
    {
      const std::uint64_t ix = to_bits(x);
      if (ix - 0x0010000000000000ULL >= 0x7fe0000000000000ULL)
        {
          // Zero, subnormal, negative, infinite or NaN.
          if ((ix & ~sign_mask) == 0)
            return -infinity;
          if (is_nan(x))
            return x + x;
          if (sign_bit(x))
            return quiet_nan;
          if (x == infinity)
            return x;
        }
      double hi, lo;
      log_core<false>(x, hi, lo);
      return hi + lo;
    }

    double
    log1p(const double x)
    {
      const double ax = abs_value(x);
      if (ax < 0x1p-54)
        return x; // |log1p x − x| < ulp(x)/4; keeps −0
      if (!(x > -1.0))
        {
          if (x == -1.0)
            return -infinity;
          return is_nan(x) ? x + x : quiet_nan;
        }
      if (x == infinity)
        return x;
      if (x >= -0x1p-8 && x < 0x1p-7)
        {
          // The range of t in log_core: log1p x = x − x²/2 + x³·L(x)
          // directly, without rounding 1 + x.
          const double x2   = x * x;
          const double poly = log1p_cubic(x, x2);
          return x + (poly - 0.5 * x2);
        }
      // u + ul = 1 + x exactly; log(u + ul) = log u + ul/u to 2⁻¹⁰⁶.
      double u, ul;
      two_sum(1.0, x, u, ul);
      double hi, lo;
      log_core<false>(u, hi, lo);
      return hi + (lo + ul / u);
    }

    double
    pow(const double x, const double y)
    {
      const std::uint64_t ix = to_bits(x);
      const std::uint64_t iy = to_bits(y) & ~sign_mask;
      // Main path: x positive and normal, 2⁻⁶⁰ <= |y| <= 2⁶⁴, y != 1, 2.
      if (ix - 0x0010000000000000ULL >= 0x7fe0000000000000ULL ||
          iy - 0x3c30000000000000ULL >=
            0x43f0000000000000ULL - 0x3c30000000000000ULL ||
          y == 1.0 || y == 2.0 || y == -1.0)
        {
          if (y == 1.0)
            return x;
          if (y == 2.0)
            return x * x;
          if (y == 0.0 || x == 1.0)
            return 1.0;
          if (is_nan(x) || is_nan(y))
            return x + y;
          if (y == -1.0)
            return 1.0 / x;
          const double ax = abs_value(x);
          const double ay = abs_value(y);
          if (ay == infinity)
            {
              if (ax == 1.0)
                return 1.0; // pow(−1, ±∞)
              return (ax > 1.0) == (y > 0.0) ? infinity : 0.0;
            }
          const int  kind     = integer_kind(y);
          const bool negative = sign_bit(x) && kind == 1;
          if (ax == 0.0 || ax == infinity)
            {
              // pow(±0, y) = 1/pow(±∞, y); the sign is x's for odd integers.
              const double r = (y > 0.0) == (ax == infinity) ? infinity : 0.0;
              return negative ? -r : r;
            }
          if (sign_bit(x) && kind == 0)
            return quiet_nan;
          // ax > 0 finite (possibly subnormal), y finite nonzero, ax != 1.
          double r;
          if (ay > 0x1p64)
            {
              // |y·log x| >= 2⁶⁴·2⁻⁵³: overflow or underflow.
              r = (ax > 1.0) == (y > 0.0) ? infinity : 0.0;
            }
          else
            r = pow_positive(ax, y);
          return negative ? -r : r;
        }
      return pow_positive(x, y);
    }

    double
    hypot(const double x, const double y)
    {
      double a = abs_value(x);
      double b = abs_value(y);
      if ((to_bits(a) & exponent_mask) == exponent_mask ||
          (to_bits(b) & exponent_mask) == exponent_mask)
        {
          // An infinity wins over a NaN.
          if (a == infinity || b == infinity)
            return infinity;
          return x + y;
        }
      if (b > a)
        {
          const double t = a;
          a              = b;
          b              = t;
        }
      if (b == 0.0)
        return a;
      // b < 2⁻⁵⁴·a: sqrt(a² + b²) = a(1 + (b/a)²/2) rounds to a.
      if (static_cast<int>(to_bits(a) >> 52) -
            static_cast<int>(to_bits(b) >> 52) >
          54)
        return a;
      double scale = 1.0;
      if (a > 0x1p500)
        {
          a *= 0x1p-600;
          b *= 0x1p-600;
          scale = 0x1p600;
        }
      else if (a < 0x1p-500)
        {
          a *= 0x1p600;
          b *= 0x1p600;
          scale = 0x1p-600;
        }
      // s = a² + b² = sh + sl, normalised so that r = sqrt(sh) is within an
      // ulp of the root.
      double aa, ae, bb, be, t, te, sh, sl;
      two_square(a, aa, ae);
      two_square(b, bb, be);
      fast_two_sum(aa, bb, t, te); // aa >= bb
      fast_two_sum(t, te + (ae + be), sh, sl);
      const double r = std::sqrt(sh);
      double       rr, re;
      two_square(r, rr, re);
      // sqrt(s) = r + (s − r²)/(2r) to second order; s − r² is tiny.
      const double d          = ((sh - rr) - re) + sl;
      const double correction = d / (r + r);
      if (scale < 1.0 && r < 0x1p-422)
        {
          // The result is subnormal: round r + correction once, on its
          // grid (2⁻¹⁰⁷⁴ after the scaling, the grid of [2⁻⁴²², 2⁻⁴²¹)
          // before).
          const double w  = 0x1p-422 + r;
          const double we = (0x1p-422 - w) + r; // exact
          return ((w + (we + correction)) - 0x1p-422) * scale;
        }
      return (r + correction) * scale;
    }
  } // namespace portable
} // namespace dem
