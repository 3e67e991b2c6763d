#include "coordinator/spec/sobol.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <set>
#include <vector>

#include "common/rng.h"

namespace dpw {
namespace {

// Joe and Kuo's rows for dimensions 2..32 (s, a, m_1..m_s), restated here so that the test
// checks the generator's table and recurrence against an independent computation.
struct Row {
  int s;
  unsigned a;
  std::vector<unsigned> m;
};
const std::vector<Row>& Rows() {
  static const std::vector<Row> rows = {
      {1, 0, {1}},
      {2, 1, {1, 3}},
      {3, 1, {1, 3, 1}},
      {3, 2, {1, 1, 1}},
      {4, 1, {1, 1, 3, 3}},
      {4, 4, {1, 3, 5, 13}},
      {5, 2, {1, 1, 5, 5, 17}},
      {5, 4, {1, 1, 5, 5, 5}},
      {5, 7, {1, 1, 7, 11, 19}},
      {5, 11, {1, 1, 5, 1, 1}},
      {5, 13, {1, 1, 1, 3, 11}},
      {5, 14, {1, 3, 5, 5, 31}},
      {6, 1, {1, 3, 3, 9, 7, 49}},
      {6, 13, {1, 1, 1, 15, 21, 21}},
      {6, 16, {1, 3, 1, 13, 27, 49}},
      {6, 19, {1, 1, 1, 15, 7, 5}},
      {6, 22, {1, 3, 1, 15, 13, 25}},
      {6, 25, {1, 1, 5, 5, 19, 61}},
      {7, 1, {1, 3, 7, 11, 23, 15, 103}},
      {7, 4, {1, 3, 7, 13, 13, 15, 69}},
      {7, 7, {1, 1, 3, 13, 7, 35, 63}},
      {7, 8, {1, 3, 5, 9, 1, 25, 53}},
      {7, 14, {1, 3, 1, 13, 9, 35, 107}},
      {7, 19, {1, 3, 1, 5, 27, 61, 31}},
      {7, 21, {1, 1, 5, 11, 19, 41, 61}},
      {7, 28, {1, 3, 5, 3, 3, 13, 69}},
      {7, 31, {1, 1, 7, 13, 1, 19, 1}},
      {7, 32, {1, 3, 7, 5, 13, 19, 59}},
      {7, 37, {1, 1, 3, 9, 25, 29, 41}},
      {7, 41, {1, 3, 5, 13, 23, 1, 55}},
      {7, 42, {1, 3, 7, 3, 13, 59, 17}},
  };
  return rows;
}

// Returns m_1..m_32 of 0-based dimension `dim` by the integer recurrence of Bratley and
// Fox in its m-form: m_k = 2a_1 m_{k−1} ⊕ 4a_2 m_{k−2} ⊕ … ⊕ 2^s m_{k−s} ⊕ m_{k−s}.
std::vector<uint64_t> MValues(int dim) {
  std::vector<uint64_t> m(32, 1);
  if (dim == 0) return m;
  const Row& r = Rows()[static_cast<size_t>(dim - 1)];
  for (int k = 0; k < 32; ++k) {
    if (k < r.s) {
      m[k] = r.m[k];
      continue;
    }
    uint64_t x = (m[k - r.s] << r.s) ^ m[k - r.s];
    for (int j = 1; j < r.s; ++j)
      if ((r.a >> (r.s - 1 - j)) & 1u) x ^= m[k - j] << j;
    m[k] = x;
  }
  return m;
}

// Point `i` of 0-based dimension `dim` in natural (not Gray-code) order would differ;
// this one follows the Gray code like the generator: x = ⊕ over bits of gray(i).
uint32_t Reference(uint32_t i, int dim) {
  const std::vector<uint64_t> m = MValues(dim);
  const uint32_t gray = i ^ (i >> 1);
  uint32_t x = 0;
  for (int k = 0; k < 32; ++k)
    if ((gray >> k) & 1u) x ^= static_cast<uint32_t>(m[k] << (31 - k));
  return x;
}

TEST(SobolTest, FirstPointsOfTheUnscrambledSequenceArePublishedOnes) {
  // The first 8 points in 3 dimensions (Joe–Kuo directions, Gray-code order; the values
  // SciPy's qmc.Sobol(d=3, scramble=False) prints).
  const double expected[8][3] = {{0, 0, 0},
                                 {0.5, 0.5, 0.5},
                                 {0.75, 0.25, 0.25},
                                 {0.25, 0.75, 0.75},
                                 {0.375, 0.375, 0.625},
                                 {0.875, 0.875, 0.125},
                                 {0.625, 0.125, 0.875},
                                 {0.125, 0.625, 0.375}};
  const SobolSequence seq(3, false, 0);
  for (uint32_t i = 0; i < 8; ++i) {
    const std::vector<double> p = seq.Point(i);
    for (int d = 0; d < 3; ++d) EXPECT_EQ(p[d], expected[i][d]) << "point " << i << " dim " << d;
  }
}

TEST(SobolTest, EveryDimensionMatchesTheIndependentRecurrence) {
  const SobolSequence seq(kSobolMaxDims, false, 0);
  for (int d = 0; d < kSobolMaxDims; ++d)
    for (uint32_t i : {1u, 2u, 3u, 5u, 100u, 1023u, 4096u, 65535u, 1000001u, 0xFFFFFFFFu})
      ASSERT_EQ(seq.RawBits(i, d), Reference(i, d)) << "point " << i << " dim " << d;
}

TEST(SobolTest, EachCoordinateOfTheFirstPowerOfTwoPointsStratifies) {
  // The first 2^m points of every dimension hit each interval [j/2^m, (j+1)/2^m) once.
  for (const bool scramble : {false, true}) {
    const SobolSequence seq(kSobolMaxDims, scramble, 7);
    for (int m : {1, 4, 10}) {
      const uint32_t n = 1u << m;
      for (int d = 0; d < kSobolMaxDims; ++d) {
        std::set<uint64_t> cells;
        for (uint32_t i = 0; i < n; ++i) cells.insert(static_cast<uint64_t>(seq.Point(i)[d] * n));
        ASSERT_EQ(cells.size(), n) << "m " << m << " dim " << d << " scramble " << scramble;
      }
    }
  }
}

TEST(SobolTest, FirstTwoDimensionsFormA0m2Net) {
  // Every elementary interval of area 2^-m holds exactly one of the first 2^m points,
  // unscrambled and scrambled (Owen's scrambling keeps the net property).
  for (const bool scramble : {false, true}) {
    const SobolSequence seq(2, scramble, 3);
    const int m = 8;
    const uint32_t n = 1u << m;
    for (int a = 0; a <= m; ++a) {
      std::set<std::pair<uint64_t, uint64_t>> boxes;
      for (uint32_t i = 0; i < n; ++i) {
        const std::vector<double> p = seq.Point(i);
        boxes.insert({static_cast<uint64_t>(p[0] * (1u << a)),
                      static_cast<uint64_t>(p[1] * (1u << (m - a)))});
      }
      ASSERT_EQ(boxes.size(), n) << "a " << a << " scramble " << scramble;
    }
  }
}

TEST(SobolTest, ScrambledPointsAreAPureFunctionOfIndexDimsAndSeed) {
  const SobolSequence a(5, true, 42), b(5, true, 42), other(5, true, 43);
  int differ = 0;
  for (uint32_t i = 0; i < 200; ++i) {
    ASSERT_EQ(a.Point(i), b.Point(i));
    differ += a.Point(i) != other.Point(i);
    for (double x : a.Point(i)) {
      ASSERT_GE(x, 0.0);
      ASSERT_LT(x, 1.0);
    }
  }
  EXPECT_EQ(differ, 200);
  // The first point is no longer the origin.
  EXPECT_NE(a.Point(0), std::vector<double>(5, 0.0));
  // A dimension's values do not depend on how many dimensions follow it.
  const SobolSequence wide(9, true, 42);
  for (uint32_t i = 0; i < 50; ++i)
    for (int d = 0; d < 5; ++d) ASSERT_EQ(wide.Point(i)[d], a.Point(i)[d]);
}

TEST(SobolTest, ScrambledValuesAreFrozen) {
  // The bits of the scrambled points enter job ids: this digest of the first 1024
  // points in 6 dimensions, seed 0, must never change (a change re-identifies every
  // sampled job in every DB).
  const SobolSequence seq(6, true, 0);
  uint64_t h = 0;
  for (uint32_t i = 0; i < 1024; ++i)
    for (double x : seq.Point(i)) h = SplitMix64(h ^ static_cast<uint64_t>(x * 0x1.0p53));
  EXPECT_EQ(h, 1415520990911957212u) << "digest " << h;
}

}  // namespace
}  // namespace dpw
