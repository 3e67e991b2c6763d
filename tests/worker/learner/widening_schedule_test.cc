#include "worker/learner/widening_schedule.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <optional>
#include <vector>

namespace dpw {
namespace {

constexpr uint64_t kHorizon = uint64_t{1} << 62;

// The schedule's former rule (estimate, then walk one n at a time), with the walk capped
// at `cap` steps: nullopt where it would walk further (for e = 1e-20, to 2^62).
std::optional<uint64_t> WalkingThreshold(double c, double e, uint64_t m, uint64_t cap) {
  const WideningSchedule w(c, e);
  if (e == 0.0) return w.Width(0) > m ? 0 : WideningSchedule::kNever;
  if (w.Width(0) > m) return 0;
  const double est = std::pow(static_cast<double>(m) / c, 1.0 / e);
  if (!(est < static_cast<double>(kHorizon))) return WideningSchedule::kNever;
  uint64_t n = static_cast<uint64_t>(est), steps = 0;
  if (n == 0) n = 1;
  while (n > 1 && w.Width(n - 1) > m) {
    --n;
    if (++steps > cap) return std::nullopt;
  }
  while (w.Width(n) <= m) {
    if (++n >= kHorizon) return WideningSchedule::kNever;
    if (++steps > cap) return std::nullopt;
  }
  return n;
}

// Widening constants and exponents from the ends of their valid ranges and between.
const std::vector<double>& Constants() {
  static const std::vector<double> v = {1e-300, 1e-9, 1e-3, 0.5, 1.0, 1.0 + 1e-15, 2.5, 7.0, 100.0};
  return v;
}
const std::vector<double>& Exponents() {
  static const std::vector<double> v = {1e-300,
                                        1e-20,
                                        1e-17,
                                        1e-15,
                                        1e-9,
                                        1e-3,
                                        0.1,
                                        0.25,
                                        1.0 / 3.0,
                                        0.5,
                                        0.75,
                                        0.99,
                                        std::nextafter(1.0, 0.0)};
  return v;
}
const std::vector<uint64_t>& Bounds() {
  static const std::vector<uint64_t> v = [] {
    std::vector<uint64_t> m;
    for (uint64_t i = 0; i < 130; ++i) m.push_back(i);
    // Threshold(m) caches every threshold up to m: bounds stay as small as |S| and |A(s)|.
    for (uint64_t b : {1000ull, 4097ull, 20000ull}) m.push_back(b);
    return m;
  }();
  return v;
}

TEST(WideningSchedule, WidthIsCeilCNPowE) {
  WideningSchedule s(1.0, 0.5);
  EXPECT_EQ(s.Width(1), 1u);
  EXPECT_EQ(s.Width(2), 2u);  // ceil(1.414)
  EXPECT_EQ(s.Width(4), 2u);
  EXPECT_EQ(s.Width(5), 3u);
  EXPECT_EQ(s.Width(100), 10u);
  EXPECT_EQ(s.Width(101), 11u);
  WideningSchedule c3(3.0, 0.25);
  EXPECT_EQ(c3.Width(16), 6u);  // 3 · 2
  EXPECT_EQ(c3.Width(17), 7u);
}

TEST(WideningSchedule, ExceedsEqualsDirectEvaluation) {
  for (double c : {0.5, 1.0, 2.5, 7.0}) {
    for (double e : {0.0, 0.1, 0.25, 1.0 / 3.0, 0.5, 0.75, 0.99}) {
      WideningSchedule s(c, e);
      for (uint64_t m = 0; m < 60; ++m) {
        for (uint64_t n = 0; n < 3000; n += (n < 200 ? 1 : 37)) {
          const bool direct = std::ceil(c * std::pow(static_cast<double>(n), e)) >
                              static_cast<double>(m);
          ASSERT_EQ(s.Exceeds(n, m), direct) << "c=" << c << " e=" << e << " n=" << n
                                             << " m=" << m;
        }
      }
    }
  }
}

// Every threshold is exact: Width(T) > m >= Width(T - 1), or kNever when even the
// horizon's count does not exceed m; and it equals the former walking rule wherever that
// ended within 10^5 steps.
TEST(WideningSchedule, ThresholdsEqualDirectEvaluationAtExtremes) {
  int compared = 0;
  for (double c : Constants()) {
    for (double e : Exponents()) {
      WideningSchedule s(c, e);
      for (uint64_t m : Bounds()) {
        const uint64_t t = s.Threshold(m);
        SCOPED_TRACE(testing::Message() << "c=" << c << " e=" << e << " m=" << m << " T=" << t);
        if (t == WideningSchedule::kNever) {
          EXPECT_LE(s.Width(kHorizon - 1), m);
        } else {
          ASSERT_LT(t, kHorizon);
          EXPECT_GT(s.Width(t), m);
          if (t > 0) {
            EXPECT_LE(s.Width(t - 1), m);
          }
        }
        if (auto old = WalkingThreshold(c, e, m, 100000)) {
          EXPECT_EQ(t, *old);
          ++compared;
        }
      }
    }
  }
  EXPECT_GT(compared, 10000);
}

// λ = 1e-20: n^λ rounds to 1 for every n < 2^62, so ceil(C · n^λ) never exceeds C = 1; the
// former rule walked n to 2^62 to find that out. Now it is a few dozen evaluations.
TEST(WideningSchedule, TinyExponentAnswersAtOnce) {
  const auto start = std::chrono::steady_clock::now();
  WideningSchedule s(1.0, 1e-20);
  EXPECT_EQ(s.Threshold(0), 1u);
  EXPECT_EQ(s.Threshold(1), WideningSchedule::kNever);
  EXPECT_FALSE(s.Exceeds(1000000, 1));
  WideningSchedule t(1.0, 1e-15);  // 2^(1e-15) > 1: width 2 from n = 2
  EXPECT_EQ(t.Threshold(1), 2u);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
}

TEST(WideningSchedule, ZeroExponentIsConstantWidth) {
  WideningSchedule s(1.0, 0.0);
  EXPECT_FALSE(s.Exceeds(1000000, 1));
  EXPECT_TRUE(s.Exceeds(5, 0));
  EXPECT_EQ(s.Threshold(1), WideningSchedule::kNever);
  WideningSchedule c(2.5, 0.0);  // ceil(2.5) = 3
  EXPECT_TRUE(c.Exceeds(1, 2));
  EXPECT_FALSE(c.Exceeds(1, 3));
}

}  // namespace
}  // namespace dpw
