"""Small exact statistics, ported operation for operation from coordinator/stats/
(student_t.cc, welch.cc).

Student's t distribution for any (non-integer) degrees of freedom and Welch's
unequal-variance t-test, so that `Database.compare` gives the numbers of
`dpw-coordinator compare`: bit for bit where the C library's lgamma can be called
(ctypes), else to the last bits of CPython's own math.lgamma. Pure functions.
"""

import math
from typing import NamedTuple, Sequence

_NAN = float("nan")


def _c_lgamma():
    """Returns the C library's lgamma (what coordinator/stats/student_t.cc calls), or None.

    CPython's math.lgamma is its own implementation, which differs from glibc's in the
    last bits; with the C one, p-values and intervals equal the CLI's bit for bit."""
    try:
        import ctypes
        import ctypes.util
        try:
            lib = ctypes.CDLL("libm.so.6")
        except OSError:
            name = ctypes.util.find_library("m")
            if name is None:
                return None
            lib = ctypes.CDLL(name)
        f = lib.lgamma
        f.restype = ctypes.c_double
        f.argtypes = [ctypes.c_double]
        if abs(f(4.5) - math.lgamma(4.5)) > 1e-12:  # not the function it should be
            return None
        return f
    except (ImportError, OSError, AttributeError):
        return None


_lgamma = _c_lgamma() or math.lgamma


def _beta_continued_fraction(a: float, b: float, x: float) -> float:
    """The continued fraction of I_x(a, b) (modified Lentz; Numerical Recipes §6.4)."""
    tiny, eps = 1e-300, 1e-16
    qab, qap, qam = a + b, a + 1.0, a - 1.0
    c = 1.0
    d = 1.0 - qab * x / qap
    if math.fabs(d) < tiny:
        d = tiny
    d = 1.0 / d
    h = d
    for m in range(1, 100001):
        m2 = 2.0 * m
        aa = m * (b - m) * x / ((qam + m2) * (a + m2))
        d = 1.0 + aa * d
        if math.fabs(d) < tiny:
            d = tiny
        c = 1.0 + aa / c
        if math.fabs(c) < tiny:
            c = tiny
        d = 1.0 / d
        h *= d * c
        aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2))
        d = 1.0 + aa * d
        if math.fabs(d) < tiny:
            d = tiny
        c = 1.0 + aa / c
        if math.fabs(c) < tiny:
            c = tiny
        d = 1.0 / d
        delta = d * c
        h *= delta
        if math.fabs(delta - 1.0) < eps:
            break
    return h


def _incomplete_beta(a: float, b: float, x: float) -> float:
    """Returns the regularized incomplete beta function I_x(a, b), a, b > 0, 0 <= x <= 1."""
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    front = math.exp(_lgamma(a + b) - _lgamma(a) - _lgamma(b) + a * math.log(x) +
                     b * math.log1p(-x))
    if x < (a + 1.0) / (a + b + 2.0):
        return front * _beta_continued_fraction(a, b, x) / a
    return 1.0 - front * _beta_continued_fraction(b, a, 1.0 - x) / b


def t_cdf(t: float, df: float) -> float:
    """Returns P(T <= t) for Student's t with df > 0 degrees of freedom; NaN for df <= 0."""
    if not df > 0.0 or math.isnan(t):
        return _NAN
    if math.isinf(t):
        return 1.0 if t > 0 else 0.0
    if df > 1e10:
        return 0.5 * math.erfc(-t / math.sqrt(2.0))
    x = df / (df + t * t)
    tail = 0.5 * _incomplete_beta(0.5 * df, 0.5, x)
    return 1.0 - tail if t > 0 else tail


def t_quantile(p: float, df: float) -> float:
    """Returns the t with t_cdf(t, df) = p (bisection), for 0 < p < 1, df > 0; else NaN."""
    if not df > 0.0 or not (0.0 < p < 1.0):
        return _NAN
    if p == 0.5:
        return 0.0
    if p < 0.5:
        return -t_quantile(1.0 - p, df)
    lo, hi = 0.0, 1.0
    while t_cdf(hi, df) < p:
        lo = hi
        hi *= 2.0
        if hi > 1e300:
            return math.inf
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if mid <= lo or mid >= hi:
            break
        if t_cdf(mid, df) < p:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


class Summary(NamedTuple):
    """One sample: size, mean and sample variance (n - 1 denominator; 0 when n < 2)."""
    n: int
    mean: float
    variance: float


def summarize(xs: Sequence[float]) -> Summary:
    """Returns the summary of `xs` by Welford's update, as coordinator/stats/welch.cc does."""
    mean, m2 = 0.0, 0.0
    for i, x in enumerate(xs):
        d = x - mean
        mean += d / float(i + 1)
        m2 += d * (x - mean)
    n = len(xs)
    return Summary(n, mean if n > 0 else 0.0, m2 / float(n - 1) if n > 1 else 0.0)


class Welch(NamedTuple):
    """Welch's two-sided t-test of mean(b) - mean(a)."""
    valid: bool  # False when either sample has fewer than 2 values
    diff: float  # mean(b) - mean(a)
    se: float  # sqrt(var_a / n_a + var_b / n_b)
    df: float  # Welch–Satterthwaite degrees of freedom
    ci95: float  # half-width of the 95% confidence interval of diff
    p: float  # two-sided p-value of diff != 0


def welch_test(a: Summary, b: Summary) -> Welch:
    """Returns Welch's test of b against a; both variances 0: df = n_a + n_b - 2, ci95 = 0."""
    diff = b.mean - a.mean
    if a.n < 2 or b.n < 2:
        return Welch(False, diff, 0.0, 0.0, 0.0, 1.0)
    va = a.variance / float(a.n)
    vb = b.variance / float(b.n)
    se2 = va + vb
    if not se2 > 0.0:  # both samples constant: the difference is exact
        return Welch(True, diff, 0.0, float(a.n + b.n - 2), 0.0, 1.0 if diff == 0.0 else 0.0)
    se = math.sqrt(se2)
    df = se2 * se2 / (va * va / float(a.n - 1) + vb * vb / float(b.n - 1))
    ci95 = t_quantile(0.975, df) * se
    t = math.fabs(diff) / se
    return Welch(True, diff, se, df, ci95, min(1.0, 2.0 * t_cdf(-t, df)))


# z = Φ⁻¹(0.975): the t95 quantile beyond the DB's t95 table (coordinator/stats/student_t.h).
Z975 = 1.959963984540054


def mean_sd_ci(xs: Sequence[float], t95: dict):
    """Returns (n, mean, stddev, ci95) of `xs` under the rule of the DB's curve_stats view:
    mean None when n = 0; stddev and ci95 None unless n > 1; stddev exactly 0 when every
    value is equal; ci95 = t95[n - 1] · stddev / √n, z beyond the table."""
    n = len(xs)
    if n == 0:
        return 0, None, None, None
    mean = math.fsum(xs) / n
    if n < 2:
        return n, mean, None, None
    if min(xs) == max(xs):
        sd = 0.0
    else:
        sd = math.sqrt(math.fsum((x - mean) * (x - mean) for x in xs) / (n - 1))
    return n, mean, sd, t95.get(n - 1, Z975) * sd / math.sqrt(n)
