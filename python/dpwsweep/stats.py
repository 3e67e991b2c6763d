"""The reader's statistics, each ported operation for operation from the C++ module
coordinator/stats/ (namespace dpw::stats), so that the reader prints the CLI's numbers:

- t_cdf, t_quantile: Student's t (student_t.h: StudentTCdf, StudentTQuantile);
- Z975, T95_MAX_DF, t95_factor: the views' 95% factor (student_t.h kZ975, kT95MaxDf;
  t95.h T95Factor) over the DB's t95 table;
- view_stats: a cell's n, mean, stddev and ci95 as the views define them (cell_stats.h:
  OnePassSums, OnePassStddev, Ci95HalfWidth, FinishCell);
- summarize, sample_stddev, welch_test: sample summaries and Welch's test (welch.h:
  Summarize, SampleStddev, WelchTest).

Bit for bit where the C library's lgamma can be called (ctypes), else to the last bits of
CPython's own math.lgamma. Pure functions.
"""

import math
from typing import Dict, NamedTuple, Optional, Sequence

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


def _t_pdf(t: float, df: float) -> float:
    """The density of Student's t with `df` degrees of freedom at `t` (StudentTPdf)."""
    return math.exp(_lgamma(0.5 * (df + 1.0)) - _lgamma(0.5 * df) -
                    0.5 * math.log(df * math.pi) - 0.5 * (df + 1.0) * math.log1p(t * t / df))


def t_quantile(p: float, df: float) -> float:
    """Returns the t with t_cdf(t, df) = p, for 0 < p < 1 and df > 0, else NaN
    (StudentTQuantile: Newton steps on the CDF kept inside a shrinking bracket)."""
    if not df > 0.0 or not (0.0 < p < 1.0):
        return _NAN
    if p == 0.5:
        return 0.0
    if p < 0.5:
        return -t_quantile(1.0 - p, df)
    # A bracket [lo, hi] of the root, by doubling.
    lo, hi = 0.0, 1.0
    while t_cdf(hi, df) < p:
        lo = hi
        hi *= 2.0
        if hi > 1e300:
            return math.inf
    # Newton steps from the bracket's middle; a step leaving the bracket bisects instead.
    x = 0.5 * (lo + hi)
    for _ in range(400):
        f = t_cdf(x, df) - p
        if f == 0.0:
            return x
        if f < 0.0:
            lo = x
        else:
            hi = x
        step = f / _t_pdf(x, df)
        nxt = x - step
        if not (lo < nxt < hi):
            nxt = 0.5 * (lo + hi)
        if nxt == x or math.fabs(nxt - x) <= 2e-16 * math.fabs(x):
            return nxt
        if hi - lo <= 2e-16 * hi:
            return 0.5 * (lo + hi)
        x = nxt
    return x


def t95(df: int) -> float:
    """Returns t_quantile(0.975, df) for df >= 1, 0 for df < 1 (StudentT95: the values of
    the DB's t95 table)."""
    return t_quantile(0.975, float(df)) if df >= 1 else 0.0


class Summary(NamedTuple):
    """One sample: size, mean and sample variance (n - 1 denominator; 0 when n < 2)."""
    n: int
    mean: float
    variance: float


def summarize(xs: Sequence[float]) -> Summary:
    """Returns the summary of `xs` by Welford's update (Summarize)."""
    mean, m2 = 0.0, 0.0
    for i, x in enumerate(xs):
        d = x - mean
        mean += d / float(i + 1)
        m2 += d * (x - mean)
    n = len(xs)
    return Summary(n, mean if n > 0 else 0.0, m2 / float(n - 1) if n > 1 else 0.0)


def sample_stddev(s: Summary) -> float:
    """Returns the sample standard deviation of `s`, sqrt(variance); NaN with fewer than 2
    values (SampleStddev)."""
    return math.sqrt(s.variance) if s.n > 1 else _NAN


class Welch(NamedTuple):
    """Welch's two-sided t-test of mean(b) - mean(a)."""
    valid: bool  # False when either sample has fewer than 2 values
    diff: float  # mean(b) - mean(a)
    se: float  # sqrt(var_a / n_a + var_b / n_b)
    df: float  # Welch–Satterthwaite degrees of freedom
    ci95: float  # half-width of the 95% confidence interval of diff
    p: float  # two-sided p-value of diff != 0


def welch_test(a: Summary, b: Summary) -> Welch:
    """Returns Welch's test of b against a (WelchTest); both variances 0: df = n_a + n_b - 2,
    ci95 = 0."""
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


# z = Φ⁻¹(0.975): the views' factor beyond the t95 table (kZ975).
Z975 = 1.959963984540054
# The t95 table covers 1..T95_MAX_DF degrees of freedom (kT95MaxDf).
T95_MAX_DF = 1000


def t95_factor(df: int, table: Dict[int, float]) -> float:
    """Returns the factor of the views' ci95 for df >= 1 (T95Factor): the DB's t95 table's
    t (`table`, df → t: StudentT95's values), Z975 beyond it."""
    return table.get(df, Z975)


class ViewStats(NamedTuple):
    """One cell's statistics with the views' NULLs: mean None without values; stddev and
    ci95 None unless n > 1."""
    n: int
    mean: Optional[float]
    stddev: Optional[float]
    ci95: Optional[float]


def view_stats(xs: Sequence[float], table: Dict[int, float]) -> ViewStats:
    """Returns the statistics of `xs`, summed in their order, as the views define them
    (FinishCell over OnePassSums): mean Σx / n; stddev √max(0, (Σx² − (Σx)²/n)/(n − 1)),
    exactly 0 when every value is equal (OnePassStddev); ci95 t95_factor(n − 1) · stddev /
    √n (Ci95HalfWidth). `table` is the DB's t95 table."""
    n = len(xs)
    if n == 0:
        return ViewStats(0, None, None, None)
    s = 0.0
    sxx = 0.0
    for x in xs:
        s += x
        sxx += x * x
    mean = s / float(n)
    if n < 2:
        return ViewStats(n, mean, None, None)
    if min(xs) == max(xs):
        sd = 0.0
    else:
        sd = math.sqrt(max(0.0, (sxx - s * s / float(n)) / float(n - 1)))
    return ViewStats(n, mean, sd, t95_factor(n - 1, table) * sd / math.sqrt(float(n)))
