#include "worker/learner/nearest_index.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/rng.h"

namespace dpw {
namespace {

template <int D>
typename NearestIndex<D>::Hit BruteForce(const std::vector<Vec<D>>& pts, const Vec<D>& q) {
  typename NearestIndex<D>::Hit best{0, INFINITY};
  for (size_t i = 0; i < pts.size(); ++i) {
    const double d2 = SquaredDistance<D>(pts[i], q);
    if (d2 < best.d2) best = {static_cast<uint32_t>(i), d2};
  }
  return best;
}

// Lattice points make exact ties common; `clustered` packs most points near one corner.
template <int D>
void CheckAgainstBruteForce(size_t n, bool lattice, bool clustered, uint64_t seed) {
  Rng rng(seed);
  Box<D> box;
  for (int d = 0; d < D; ++d) {
    box.lo[d] = 0.0;
    box.hi[d] = 15.0;
  }
  NearestIndex<D> index(box);
  std::vector<Vec<D>> pts;
  auto draw = [&](double spread) {
    Vec<D> p;
    for (int d = 0; d < D; ++d)
      p[d] = lattice ? std::floor(rng.Uniform(0, spread + 1)) : rng.Uniform(0, spread);
    return p;
  };
  for (size_t i = 0; i < n; ++i) {
    const Vec<D> p = draw(clustered && i % 10 != 0 ? 1.5 : 15.0);
    pts.push_back(p);
    ASSERT_EQ(index.Add(p), i);
    // Query at several sizes while growing, across the linear/grid threshold.
    if (i % 7 == 0 || i + 1 == n) {
      for (int k = 0; k < 20; ++k) {
        const Vec<D> q = draw(15.0);
        const auto want = BruteForce<D>(pts, q);
        const auto got = index.Nearest(q);
        ASSERT_EQ(got.index, want.index) << "n=" << pts.size();
        ASSERT_EQ(got.d2, want.d2);
      }
    }
  }
  // Queries outside the box and exactly on stored points.
  for (int k = 0; k < 50; ++k) {
    Vec<D> q = draw(15.0);
    q[0] = k % 2 ? -7.0 - k : 30.0 + k;
    EXPECT_EQ(index.Nearest(q).index, BruteForce<D>(pts, q).index);
    const Vec<D>& p = pts[static_cast<size_t>(k) % pts.size()];
    const auto hit = index.Nearest(p);
    EXPECT_EQ(hit.d2, 0.0);
    EXPECT_EQ(hit.index, BruteForce<D>(pts, p).index);  // lowest index among duplicates
  }
}

TEST(NearestIndex, EqualsBruteForceBelowAndAboveThreshold2D) {
  for (size_t n : {1ul, 10ul, NearestIndex<2>::kLinearLimit - 1, NearestIndex<2>::kLinearLimit,
                   NearestIndex<2>::kLinearLimit + 1, 300ul, 3000ul}) {
    SCOPED_TRACE(n);
    CheckAgainstBruteForce<2>(n, /*lattice=*/false, false, n);
    CheckAgainstBruteForce<2>(n, /*lattice=*/true, false, n + 1);
    CheckAgainstBruteForce<2>(n, /*lattice=*/true, /*clustered=*/true, n + 2);
    CheckAgainstBruteForce<2>(n, false, true, n + 3);
  }
}

TEST(NearestIndex, EqualsBruteForce4D) {
  for (size_t n : {40ul, 100ul, 2000ul}) {
    CheckAgainstBruteForce<4>(n, false, false, 10 + n);
    CheckAgainstBruteForce<4>(n, true, true, 20 + n);
  }
}

TEST(NearestIndex, PointsOutsideTheBoxGrowTheGrid) {
  NearestIndex<2> index(Box<2>{{0, 0}, {1, 1}});
  std::vector<Vec<2>> pts;
  Rng rng(3);
  for (int i = 0; i < 500; ++i) {
    Vec<2> p{rng.Uniform(-50, 50), rng.Uniform(-1, 2)};
    pts.push_back(p);
    index.Add(p);
  }
  for (int k = 0; k < 500; ++k) {
    Vec<2> q{rng.Uniform(-60, 60), rng.Uniform(-3, 3)};
    ASSERT_EQ(index.Nearest(q).index, BruteForce<2>(pts, q).index);
  }
}

TEST(NearestIndex, TiesGoToLowestIndex) {
  NearestIndex<2> index(Box<2>{{0, 0}, {10, 10}});
  // Four points at distance 1 from (5, 5), inserted in a scrambled order, many times over
  // so the grid path is taken too.
  for (int rep = 0; rep < 30; ++rep) {
    index.Add({6, 5});
    index.Add({5, 4});
    index.Add({4, 5});
    index.Add({5, 6});
  }
  const auto hit = index.Nearest({5, 5});
  EXPECT_EQ(hit.index, 0u);
  EXPECT_EQ(hit.d2, 1.0);
  EXPECT_EQ(index.Nearest({4.9, 5}).index, 2u);
}

}  // namespace
}  // namespace dpw
