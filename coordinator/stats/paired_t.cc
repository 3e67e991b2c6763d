#include "coordinator/stats/paired_t.h"

#include <cmath>

#include "coordinator/stats/student_t.h"

namespace dpw::stats {

PairedResult PairedTTest(const SampleSummary& diff) {
  PairedResult r;
  const int64_t n = diff.n;
  r.valid = n >= 2;
  if (!r.valid) return r;
  const double m = diff.mean;
  if (diff.variance == 0.0) {  // every job changed by exactly the same amount
    r.ci95 = 0.0;
    r.p = m == 0.0 ? 1.0 : 0.0;
    return r;
  }
  const double se = std::sqrt(diff.variance / static_cast<double>(n));
  const double df = static_cast<double>(n - 1);
  r.ci95 = StudentTQuantile(0.975, df) * se;
  r.p = 2.0 * (1.0 - StudentTCdf(std::fabs(m) / se, df));
  return r;
}

}  // namespace dpw::stats
