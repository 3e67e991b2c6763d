#include "coordinator/stats/paired_t.h"

#include <cassert>
#include <cmath>
#include <limits>

#include "coordinator/stats/student_t.h"

namespace dpw::stats {

PairedResult PairedTTest(const SampleSummary& diff) {
  PairedResult r;
  const int64_t n = diff.n;
  r.valid = n >= 2;
  if (!r.valid) return r;
  const double m = diff.mean;
  r.mean = m;
  r.sd = std::sqrt(diff.variance);
  r.df = static_cast<double>(n - 1);
  if (diff.variance == 0.0) {  // every job changed by exactly the same amount
    r.ci95 = 0.0;
    r.t = m == 0.0 ? 0.0 : std::copysign(std::numeric_limits<double>::infinity(), m);
    r.p = m == 0.0 ? 1.0 : 0.0;
    return r;
  }
  const double se = std::sqrt(diff.variance / static_cast<double>(n));
  r.t = m / se;
  r.ci95 = StudentTQuantile(0.975, r.df) * se;
  r.p = 2.0 * (1.0 - StudentTCdf(std::fabs(m) / se, r.df));
  return r;
}

PairedResult PairedTTest(const std::vector<double>& a, const std::vector<double>& b) {
  assert(a.size() == b.size());
  std::vector<double> d(a.size());
  for (size_t i = 0; i < a.size(); ++i) d[i] = a[i] - b[i];
  return PairedTTest(Summarize(d.data(), static_cast<int64_t>(d.size())));
}

}  // namespace dpw::stats
