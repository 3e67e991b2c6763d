#include "coordinator/stats/welch.h"

#include <cmath>
#include <limits>

#include "coordinator/stats/student_t.h"

namespace dpw::stats {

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

double SampleStddev(const SampleSummary& s) {
  return s.n > 1 ? std::sqrt(s.variance) : std::numeric_limits<double>::quiet_NaN();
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

}  // namespace dpw::stats
