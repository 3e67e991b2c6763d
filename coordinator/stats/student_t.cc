#include "coordinator/stats/student_t.h"

#include <cmath>
#include <limits>

namespace dpw::stats {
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

// The density of Student's t with `df` degrees of freedom at `t`.
double StudentTPdf(double t, double df) {
  return std::exp(std::lgamma(0.5 * (df + 1.0)) - std::lgamma(0.5 * df) -
                  0.5 * std::log(df * M_PI) - 0.5 * (df + 1.0) * std::log1p(t * t / df));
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
  // A bracket [lo, hi] of the root, by doubling.
  double lo = 0.0, hi = 1.0;
  while (StudentTCdf(hi, df) < p) {
    lo = hi;
    hi *= 2.0;
    if (hi > 1e300) return std::numeric_limits<double>::infinity();
  }
  // Newton steps from the bracket's middle; a step leaving the bracket bisects instead.
  // Each evaluation shrinks the bracket, so this ends at the bisection's answer.
  double x = 0.5 * (lo + hi);
  for (int i = 0; i < 400; ++i) {
    const double f = StudentTCdf(x, df) - p;
    if (f == 0.0) return x;
    (f < 0.0 ? lo : hi) = x;
    const double step = f / StudentTPdf(x, df);
    double next = x - step;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (next == x || std::fabs(next - x) <= 2e-16 * std::fabs(x)) return next;
    if (hi - lo <= 2e-16 * hi) return 0.5 * (lo + hi);
    x = next;
  }
  return x;
}

double StudentT95(int df) {
  if (df < 1) return 0.0;
  return StudentTQuantile(0.975, static_cast<double>(df));
}

}  // namespace dpw::stats
