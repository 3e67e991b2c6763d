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
  // Estimate from the inverse, then correct with the exact formula (monotone in n).
  const double est = std::pow(static_cast<double>(m) / c_, 1.0 / e_);
  if (!(est < static_cast<double>(kHorizon))) return kNever;
  uint64_t n = static_cast<uint64_t>(est);
  if (n == 0) n = 1;
  while (n > 1 && Width(n - 1) > m) --n;
  while (Width(n) <= m) {
    if (++n >= kHorizon) return kNever;
  }
  return n;
}

}  // namespace dpw
