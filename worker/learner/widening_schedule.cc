#include "worker/learner/widening_schedule.h"

#include <cmath>

namespace dpw {
namespace {

// Counts beyond this are never reached by a run (2^62 steps).
constexpr uint64_t kHorizon = uint64_t{1} << 62;

}  // namespace

uint64_t WideningSchedule::Width(uint64_t n) const {
  const double w = std::ceil(c_ * std::pow(static_cast<double>(n), e_));
  if (!(w < 1.8e19)) return UINT64_MAX;
  return static_cast<uint64_t>(w);
}

void WideningSchedule::Grow(uint64_t m) {
  // Thresholds are non-decreasing in m, so doubling keeps amortised O(1) per lookup.
  uint64_t target = std::max<uint64_t>(m + 1, cache_.size() * 2);
  cache_.reserve(target);
  while (cache_.size() < target) cache_.push_back(Compute(cache_.size()));
}

uint64_t WideningSchedule::Compute(uint64_t m) const {
  // n^0 is 1 for every n (std::pow(0, 0) == 1): the width is the constant ceil(C).
  if (e_ == 0.0) return Width(0) > m ? 0 : kNever;
  if (Width(0) > m) return 0;
  // Estimate from the inverse, then find the exact least n with Width(n) > m: Width is
  // non-decreasing in n, so gallop from the estimate to a bracket lo < T <= hi
  // (Width(lo) <= m < Width(hi)) and bisect it, O(log n) evaluations of the formula. The
  // estimate can be far off where n^e rounds to 1 (e = 1e-20: every n < 2^62).
  const double est = std::pow(static_cast<double>(m) / c_, 1.0 / e_);
  if (!(est < static_cast<double>(kHorizon))) return kNever;
  uint64_t n = static_cast<uint64_t>(est);
  if (n == 0) n = 1;
  if (n >= kHorizon) n = kHorizon - 1;
  uint64_t lo = 0, hi = 0;  // Width(0) <= m is known
  if (Width(n) > m) {
    hi = n;
    for (uint64_t step = 1; hi - lo > 1; step *= 2) {  // down from n
      const uint64_t probe = hi > step ? hi - step : 0;
      if (probe == 0 || Width(probe) <= m) {
        lo = probe;
        break;
      }
      hi = probe;
    }
  } else {
    lo = n;
    for (uint64_t step = 1;; step *= 2) {  // up from n, to the horizon at most
      const uint64_t probe = kHorizon - 1 - lo > step ? lo + step : kHorizon - 1;
      if (Width(probe) > m) {
        hi = probe;
        break;
      }
      if (probe == kHorizon - 1) return kNever;
      lo = probe;
    }
  }
  while (hi - lo > 1) {
    const uint64_t mid = lo + (hi - lo) / 2;
    (Width(mid) > m ? hi : lo) = mid;
  }
  return hi;
}

}  // namespace dpw
