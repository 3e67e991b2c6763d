// When progressive widening adds an element: the thresholds of ceil(C · n^e) > m.
#pragma once

#include <cstdint>
#include <vector>

namespace dpw {

// For a fixed C > 0 and exponent e ∈ [0, 1), answers "is ceil(C · n^e) > m?" for counts
// n, m ≥ 0 in O(1) by caching T(m) = the least n with ceil(C · n^e) > m, computed with
// the exact formula (std::pow) so the answers equal direct evaluation. Not thread-safe.
class WideningSchedule {
 public:
  // A threshold that no count reaches.
  static constexpr uint64_t kNever = UINT64_MAX;

  // Creates the schedule of ceil(c · n^exponent).
  WideningSchedule(double c, double exponent) : c_(c), e_(exponent) {}

  // Returns ceil(C · n^e), the formula itself.
  uint64_t Width(uint64_t n) const;
  // Returns true iff ceil(C · n^e) > m.
  bool Exceeds(uint64_t n, uint64_t m) { return n >= Threshold(m); }
  // Returns T(m): the least n ≥ 0 with ceil(C · n^e) > m, or kNever.
  uint64_t Threshold(uint64_t m) {
    if (m >= cache_.size()) Grow(m);
    return cache_[m];
  }

 private:
  void Grow(uint64_t m);
  uint64_t Compute(uint64_t m) const;

  double c_, e_;
  std::vector<uint64_t> cache_;
};

}  // namespace dpw
