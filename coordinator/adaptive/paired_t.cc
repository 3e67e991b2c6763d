#include "coordinator/adaptive/paired_t.h"

#include <cassert>
#include <cmath>
#include <limits>

#include "coordinator/stats/student_t.h"

// The Student t functions are in dpw::store today and may move to dpw::stats: both are
// opened here so that the unqualified name finds whichever holds them.
namespace dpw::store {}
namespace dpw::stats {}

namespace dpw::adaptive {
namespace {

// Returns P(T_df <= t) from coordinator/stats/student_t.h.
double TCdf(double t, double df) {
  using namespace dpw::store;  // NOLINT(build/namespaces)
  using namespace dpw::stats;  // NOLINT(build/namespaces)
  return StudentTCdf(t, df);
}

}  // namespace

PairedTResult PairedTTest(const std::vector<double>& a, const std::vector<double>& b) {
  assert(a.size() == b.size() && a.size() >= 2);
  PairedTResult r;
  r.n = static_cast<int64_t>(a.size());
  const double n = static_cast<double>(r.n);
  // Two passes: the mean, then the squared deviations from it.
  double sum = 0.0;
  for (size_t i = 0; i < a.size(); ++i) sum += a[i] - b[i];
  r.mean_diff = sum / n;
  double ss = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    const double dev = (a[i] - b[i]) - r.mean_diff;
    ss += dev * dev;
  }
  r.sd_diff = std::sqrt(ss / (n - 1.0));
  r.df = n - 1.0;
  if (!(r.sd_diff > 0.0)) {  // every difference equal: no sampling error
    r.t = r.mean_diff == 0.0 ? 0.0
                             : std::copysign(std::numeric_limits<double>::infinity(), r.mean_diff);
    r.p = r.mean_diff == 0.0 ? 1.0 : 0.0;
    return r;
  }
  r.t = r.mean_diff / (r.sd_diff / std::sqrt(n));
  r.p = std::fmin(1.0, 2.0 * TCdf(-std::fabs(r.t), r.df));
  return r;
}

}  // namespace dpw::adaptive
