#include "coordinator/analysis/stats.h"

#include <cmath>
#include <limits>

namespace dpw {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// The continued fraction of the regularized incomplete beta I_x(a, b) (modified Lentz;
// Numerical Recipes §6.4), converging fast for x < (a + 1) / (a + b + 2).
double BetaContinuedFraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300, kEps = 1e-16;
  const double qab = a + b, qap = a + 1.0, qam = a - 1.0;
  double c = 1.0, d = 1.0 - qab * x / qap;
  if (std::fabs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= 100000; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1.0 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1.0 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::fabs(del - 1.0) < kEps) break;
  }
  return h;
}

// Returns the regularized incomplete beta function I_x(a, b) for a, b > 0, 0 ≤ x ≤ 1.
double IncompleteBeta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double front = std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) +
                                a * std::log(x) + b * std::log1p(-x));
  if (x < (a + 1.0) / (a + b + 2.0)) return front * BetaContinuedFraction(a, b, x) / a;
  return 1.0 - front * BetaContinuedFraction(b, a, 1.0 - x) / b;
}

}  // namespace

double StudentTCdf(double t, double df) {
  if (!(df > 0.0) || std::isnan(t)) return kNan;
  if (std::isinf(t)) return t > 0 ? 1.0 : 0.0;
  // Far beyond any sample size the normal distribution is exact to double precision
  // (and the continued fraction would need ~√df terms).
  if (df > 1e10) return 0.5 * std::erfc(-t / std::sqrt(2.0));
  // P(|T| > |t|) = I_{df/(df+t²)}(df/2, 1/2).
  const double x = df / (df + t * t);
  const double tail = 0.5 * IncompleteBeta(0.5 * df, 0.5, x);
  return t > 0 ? 1.0 - tail : tail;
}

double StudentTQuantile(double p, double df) {
  if (!(df > 0.0) || !(p > 0.0 && p < 1.0)) return kNan;
  if (p == 0.5) return 0.0;
  if (p < 0.5) return -StudentTQuantile(1.0 - p, df);
  double lo = 0.0, hi = 1.0;
  while (StudentTCdf(hi, df) < p) {
    lo = hi;
    hi *= 2.0;
    if (hi > 1e300) return std::numeric_limits<double>::infinity();
  }
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (StudentTCdf(mid, df) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

SampleSummary Summarize(const double* x, int64_t n) {
  SampleSummary s;
  s.n = n;
  if (n <= 0) return s;
  // Welford's update: stable for returns of any magnitude.
  double mean = 0.0, m2 = 0.0;
  for (int64_t i = 0; i < n; ++i) {
    const double d = x[i] - mean;
    mean += d / static_cast<double>(i + 1);
    m2 += d * (x[i] - mean);
  }
  s.mean = mean;
  s.variance = n > 1 ? m2 / static_cast<double>(n - 1) : 0.0;
  return s;
}

WelchResult WelchTest(const SampleSummary& a, const SampleSummary& b) {
  WelchResult r;
  r.diff = b.mean - a.mean;
  if (a.n < 2 || b.n < 2) return r;
  r.valid = true;
  const double va = a.variance / static_cast<double>(a.n);
  const double vb = b.variance / static_cast<double>(b.n);
  const double se2 = va + vb;
  if (!(se2 > 0.0)) {  // both samples constant: the difference is exact
    r.df = static_cast<double>(a.n + b.n - 2);
    r.p = r.diff == 0.0 ? 1.0 : 0.0;
    return r;
  }
  r.se = std::sqrt(se2);
  r.df =
      se2 * se2 / (va * va / static_cast<double>(a.n - 1) + vb * vb / static_cast<double>(b.n - 1));
  r.ci95 = StudentTQuantile(0.975, r.df) * r.se;
  const double t = std::fabs(r.diff) / r.se;
  r.p = std::fmin(1.0, 2.0 * StudentTCdf(-t, r.df));
  return r;
}

}  // namespace dpw
