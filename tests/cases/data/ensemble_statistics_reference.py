#!/usr/bin/env python3
"""Reference values of tests/cases/test_ensemble_statistics.cc, computed
independently of the C++ code: Student's t quantiles by mpmath (50 digits,
the regularized incomplete beta function inverted by findroot), means and
sample standard deviations by python's statistics module, splitmix64 by
python integers. Run: python3 ensemble_statistics_reference.py"""
import statistics
import mpmath

mpmath.mp.dps = 50


def t_cdf(t, nu):
    # P(T <= t) = 1 - I_{nu/(nu+t^2)}(nu/2, 1/2)/2 for t >= 0
    x = nu / (nu + t * t)
    return 1 - mpmath.betainc(nu / 2, mpmath.mpf(1) / 2, 0, x, regularized=True) / 2


def t_quantile(p, nu):
    return mpmath.findroot(lambda t: t_cdf(t, nu) - p, mpmath.mpf(2))


for nu in (1, 2, 4, 29):
    print(f"t_0.975({nu}) = {mpmath.nstr(t_quantile(mpmath.mpf('0.975'), nu), 20)}")
print(f"t_0.9(7) = {mpmath.nstr(t_quantile(mpmath.mpf('0.9'), 7), 20)}")
print(f"cdf(1.5, 3) = {mpmath.nstr(t_cdf(mpmath.mpf('1.5'), 3), 20)}")
print(f"cdf(0.7, 10) = {mpmath.nstr(t_cdf(mpmath.mpf('0.7'), 10), 20)}")

samples = {
    "n2": [1.0, 2.0],
    "n3": [2.5, 3.5, 4.0],
    "n5": [10.0, 12.0, 9.5, 11.0, 13.5],
    "n30": [0.1 * k + 0.01 * (k % 7) for k in range(30)],
}
for name, x in samples.items():
    n = len(x)
    m = mpmath.mpf(statistics.fmean(x))
    sd = mpmath.mpf(statistics.stdev(x))
    se = sd / mpmath.sqrt(n)
    t = t_quantile(mpmath.mpf("0.975"), n - 1)
    print(f"{name}: mean {mpmath.nstr(m, 17)} sd {mpmath.nstr(sd, 17)} "
          f"se {mpmath.nstr(se, 17)} ci [{mpmath.nstr(m - t * se, 17)}, "
          f"{mpmath.nstr(m + t * se, 17)}]")

rigid = [100.0, 120.0, 90.0, 110.0]
elastic = [105.0, 130.0, 93.0, 118.0]
d = [(e - r) / abs(r) for r, e in zip(rigid, elastic)]
m, sd = statistics.fmean(d), statistics.stdev(d)
t = t_quantile(mpmath.mpf("0.975"), len(d) - 1)
se = mpmath.mpf(sd) / mpmath.sqrt(len(d))
print(f"paired: mean {m!r} sd {sd!r} ci [{mpmath.nstr(m - t * se, 17)}, "
      f"{mpmath.nstr(m + t * se, 17)}]")

M = (1 << 64) - 1
state = 42
out = []
for _ in range(3):
    state = (state + 0x9E3779B97F4A7C15) & M
    z = state
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & M
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & M
    out.append(z ^ (z >> 31))
print("splitmix64(42):", ", ".join(f"0x{v:016x}" for v in out))

# The specimens a 3 % half-width needs with a spread of 0.1: the smallest n
# with t_0.975(n-1) 0.1/sqrt(n) <= 0.03.
n = 2
while t_quantile(mpmath.mpf("0.975"), n - 1) * mpmath.mpf("0.1") / mpmath.sqrt(n) > mpmath.mpf("0.03"):
    n += 1
print("specimens for 3 % at sd 0.1:", n)

# Cross-check with scipy where it is installed (Debian: python3-scipy). Its
# ppf is an approximation: for nu = 1 it is 2.6e-10 above the exact
# tan(0.475 pi) = 12.706204736174704..., which mpmath gives.
try:
    from scipy import stats
    for nu in (1, 2, 4, 29):
        print(f"scipy t_0.975({nu}) = {stats.t.ppf(0.975, nu)!r}")
    print(f"scipy t_0.9(7) = {stats.t.ppf(0.9, 7)!r}")
except ImportError:
    pass
