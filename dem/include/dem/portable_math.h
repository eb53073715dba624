#ifndef dem_portable_math_h
#define dem_portable_math_h

/**
 * @file
 * Elementary functions that give the same bits on every x86-64 machine and
 * build.
 *
 * The system libm chooses at run time between code paths by CPU (fused
 * multiply-add and AVX2 variants against SSE2 ones), and these may differ in
 * the last bit; the granular simulation amplifies any last-bit difference.
 * The functions here use only IEEE-754 basic operations (+, −, ×, ÷, sqrt,
 * comparisons) and integer manipulation of the bits of doubles, all of which
 * are correctly rounded, so a result depends only on the source: the same
 * bits with -march=x86-64 and -march=native, as long as the translation unit
 * is compiled with -ffp-contract=off and without -ffast-math (as the project
 * does). There are no intrinsics, no std::fma, no long double and no call of
 * libm (std::sqrt is IEEE's correctly rounded square root).
 *
 * <h3>Building blocks</h3>
 * Double-double values hi + lo (|lo| ≤ ulp(hi)/2) carry the reduced
 * arguments and the intermediate results that need more than 53 bits. The
 * exact sum of two doubles is formed with the two-sum sequence (6
 * operations; 3 when the larger operand is known), the product with a
 * splitting product: each factor is cut into its upper 26 bits (by masking
 * the significand) and the rest, which makes the partial products exact and
 * the product's error known to 2⁻¹⁰⁵ relative (squares, where less is
 * needed, to 2⁻⁷⁷). Polynomial coefficients are
 * minimax fits (Remez exchange with the relative error as weight, each
 * coefficient rounded to double in turn and the others re-fitted); the
 * tables hold correctly rounded values of the mathematical constants.
 *
 * <h3>Methods</h3>
 * - sin, cos, sincos: x = k·π/2 + r, |r| <= π/4, with r as a double-double.
 *   For |x| < 2²⁰·π/2 ≈ 1.65e6 (Cody–Waite): π/2 is split into
 *   P1 + P2 + P3, P1 and P2 of 33 bits so that k·P1 and k·P2 are exact for
 *   k < 2²⁰, and x − k·P1 is exact (Sterbenz); the sum with P3 carries π/2
 *   to 2⁻¹²³. When |r| < 2⁻³⁰ (x within 2⁻³⁰ of a multiple of π/2, which
 *   the fast sum cannot resolve to full relative accuracy) a second step
 *   uses a 4-part constant good to 2⁻¹⁵⁹. From 1.65e6 on, the reduction is
 *   exact for every finite double (Payne–Hanek): the 53-bit significand
 *   times a 192-bit window of the bits of 2/π in integer arithmetic, which
 *   leaves at least 128 good bits of r; it costs about three times the
 *   Cody–Waite path (see Speed). Then sin r = r + r³·S(r²) and
 *   cos r = 1 − r²/2 + r⁴·C(r²), S and C of degree 5 (relative errors
 *   2⁻⁵⁷·⁹ and 2⁻⁶³·⁹ on |r| <= π/4). The large terms, r³·s0 and r²/2, are
 *   formed exactly (r cut into its upper 13 bits and the rest) and summed
 *   with their rounding errors, so that only terms below 2⁻¹⁰ of the result
 *   are rounded before the final addition; the low part of r enters through
 *   the first-order terms. The quadrant selects ±sin or ±cos. sincos
 *   performs the same operations as sin and cos, so its two results are
 *   bitwise those of the separate calls.
 * - atan, atan2: the octant is taken out first (|y| <= |x| by symmetry,
 *   then π/2 −, π − or π/2 + the octant angle, in double-double). The octant
 *   angle atan(q), q = y/x ∈ [0, 1], is atan(c) + atan(t) with c = j/32
 *   nearest to q, t = (y − c·x)/(x + c·y), |t| <= 1/64; the numerator is
 *   exact, the quotient is formed as a double-double (one division and one
 *   exact product), atan(c) comes from a table of 33 double-double values and
 *   atan(t) = t + t³·A(t²), A of degree 3 (relative error 2⁻⁷²). Ratios
 *   below 2⁻³⁰ return the correctly rounded quotient y/x, which is then
 *   within 2⁻⁶⁰ of atan(y/x); huge and tiny arguments are scaled by a power
 *   of two first.
 * - exp: x = (128·m + j)·ln2/128 + r with |r| <= ln2/256 (ln2/128 in two
 *   parts, the first of 35 bits, so that its product with the integer is
 *   exact), exp x = 2^m · 2^(j/128) · (1 + p(r)), p(r) = r + r²·E(r), E of
 *   degree 3 (relative error 2⁻⁶⁵), 2^(j/128) from a table of 128
 *   double-doubles. Results below 2⁻¹⁰²² are rounded once, directly to the
 *   subnormal grid (no double rounding).
 * - log, log1p: x = 2^k·z with z ∈ [0.6875, 1.375); the bits of z pick one
 *   of 128 subintervals with a 24-bit 1/c (c = 1 on both sides of z = 1, so
 *   that log 1 = 0 and log(1 + tiny) keep full relative accuracy) and
 *   log c as a double-double. t = z/c − 1 is exact as a double-double
 *   (|t| <= 1/128), log x = k·ln2 + log c + log1p(t), log1p(t) = t − t²/2 +
 *   t³·L(t), L of degree 6 (relative error 2⁻⁷⁴). The large terms are summed
 *   exactly. log1p(y) evaluates the series directly for
 *   −1/256 <= y < 1/128; otherwise it forms 1 + y exactly as a
 *   double-double and adds the low part's first-order term.
 * - pow: for x > 0, exp(y·log x) with log x to about 2⁻⁶⁸ relative (t²
 *   and its sum with the large terms exact), y·log x as a double-double and
 *   the exponential of that double-double, so that the error of the product
 *   (|y·log x| up to 745) stays far below an ulp of the result.
 *   pow(x, 1) = x, pow(x, 2) = x·x and pow(x, −1) = 1/x exactly; negative x
 *   with integer y by the parity of y; the special cases of C99 Annex F
 *   otherwise. |y| > 2⁶⁴ (with x != 1) overflows or underflows.
 * - hypot: |x| >= |y| after a swap; a ratio beyond 2⁵⁴ returns |x|;
 *   otherwise both are scaled by a power of two into [2⁻⁵⁰⁰, 2⁵⁰⁰] (no
 *   overflow or underflow), x² + y² is formed as a double-double, r = sqrt
 *   of its upper part, and the result is r + (x² + y² − r²)/(2r), with a
 *   single rounding on the subnormal grid when the result is subnormal.
 *
 * <h3>Accuracy</h3>
 * Largest error measured, in ulps of the result, against the 64-bit
 * long double functions over 10⁶ random arguments per function
 * (tests/dem/test_portable_math.cc, which checks <= 1 ulp), confirmed
 * against 113-bit quadruple precision over 10⁶ arguments per range (5·10⁶
 * for sin):
 *
 * | function | arguments                                        | max ulp |
 * | -------- | ------------------------------------------------ | ------- |
 * | sin, cos | [−π, π], [−1e6, 1e6], abs(x) in [2⁻³⁰, 2²⁰)      | 0.59    |
 * | sin, cos | abs(x) in [2²⁰, 2¹⁰²⁴) (exact reduction)         | 0.59    |
 * | sin, cos | the doubles next to k·π/2, k < 2²⁰               | 0.50    |
 * | atan     | [−2, 2], abs(x) in [2⁻⁴⁰, 2⁶⁰)                   | 0.501   |
 * | atan2    | all quadrants, abs(x), abs(y) in [2⁻¹⁰⁷⁴, 2¹⁰⁰⁰) | 0.501   |
 * | exp      | [−745, 709.78], subnormal results included       | 0.507   |
 * | log      | (0, 2⁹⁹⁷) with subnormals; 1 ± [2⁻⁶⁰, 2⁻⁴)       | 0.504   |
 * | log1p    | (−1, 2⁹⁹⁷)                                       | 0.503   |
 * | pow      | x > 0 and abs(y·log x) < 700; x < 0, y integer   | 0.508   |
 * | pow      | subnormal results                                | 0.502   |
 * | hypot    | all magnitudes, subnormals included              | 0.500   |
 *
 * <h3>Speed</h3>
 * Nanoseconds per call in a loop over 4096 independent random arguments
 * (throughput; the best of several runs), -O3 -march=native on an AMD EPYC
 * (Zen 3), against the C library of the same machine (glibc 2.36, its FMA
 * variants):
 *
 * | function and arguments          | here | libm |
 * | ------------------------------- | ---- | ---- |
 * | sin, cos on [−π, π]             | 10.6 | 9.8  |
 * | sin on [−1e6, 1e6]              | 10.7 | 10.9 |
 * | sin on [1e7, 1e300]             | 29   | 71   |
 * | sincos on [−π, π]               | 16.9 | 13.2 |
 * | atan2 on the unit circle        | 26.2 | 20.8 |
 * | atan on [−1, 1]                 | 11.5 | 9.0  |
 * | atan on [−10, 10]               | 18.4 | 9.5  |
 * | exp on [−700, 700]              | 4.9  | 7.6  |
 * | exp on [−1, 1]                  | 4.6  | 5.6  |
 * | log on (0, 1e300]               | 7.2  | 4.9  |
 * | log1p on [−0.5, 10]             | 10.0 | 7.8  |
 * | log1p on [−1e-3, 1e-3]          | 3.7  | 4.4  |
 * | pow, x in [0.1, 10], y in ±50   | 22.2 | 13.7 |
 * | hypot on [−10, 10]²             | 10.2 | 7.8  |
 *
 * Special values follow C99 Annex F: NaN in gives NaN out, sin(±0) = ±0,
 * sin(±∞) = cos(±∞) = NaN, atan(±∞) = ±π/2, atan2 handles signed zeros and
 * infinities in all quadrants, exp(−∞) = +0, exp(+∞) = +∞, log(±0) = −∞,
 * log(x < 0) = NaN, log1p(−1) = −∞, pow(x, ±0) = 1 and pow(1, y) = 1 even
 * for NaN, hypot(±∞, NaN) = +∞. Results that are exact in mathematics come
 * out exact: exp(0) = 1, log(1) = 0, cos(0) = 1, atan2(0, 1) = 0,
 * pow(x, 1) = x, pow(x, 2) = x·x, hypot(3, 4) = 5; and since the error
 * before the final rounding stays far below half an ulp, exactly
 * representable results such as pow(2, 10) = 1024 or pow(3, 20) come out
 * exact. Floating-point exception flags and errno are not set in any
 * defined way.
 */

#include <cstddef>

namespace dem
{
  /// Elementary functions with the same bits on every IEEE-754 machine.
  namespace portable
  {
    /// Sine of `x` (radians).
    double
    sin(double x);

    /// Cosine of `x` (radians).
    double
    cos(double x);

    /// Sine and cosine of `x` from one argument reduction: `s` and `c` are
    /// bitwise sin(x) and cos(x).
    void
    sincos(double x, double &s, double &c);

    /// sincos() of the n arguments x[k] into s[k] and c[k], the same bits:
    /// one vectorised loop for the arguments below 2²⁰·π/2 (the Cody–Waite
    /// reduction, both of its branches, selected), then sincos() again for
    /// the others (tiny, huge, infinite or NaN).
    void
    sincos_many(std::size_t n, const double *x, double *s, double *c);

    /// Arc tangent of y/x in [−π, π], with the quadrant from the signs.
    double
    atan2(double y, double x);

    /// Arc tangent of `x`, in [−π/2, π/2].
    double
    atan(double x);

    /// e to the power `x`.
    double
    exp(double x);

    /// Natural logarithm of `x`.
    double
    log(double x);

    /// log(1 + x), accurate also for small |x|.
    double
    log1p(double x);

    /// `x` to the power `y`.
    double
    pow(double x, double y);

    /// sqrt(x² + y²) without intermediate overflow or underflow.
    double
    hypot(double x, double y);
  } // namespace portable
} // namespace dem

#endif
