#include "coordinator/adaptive/holm.h"

#include <gtest/gtest.h>

#include <vector>

namespace dpw::adaptive {
namespace {

TEST(HolmAdjustTest, WorkedExample) {
  // Sorted: 0.005·4 = 0.02, 0.01·3 = 0.03, 0.03·2 = 0.06, 0.04·1 = 0.04 → max so far
  // 0.06 (R: p.adjust(c(0.01, 0.04, 0.03, 0.005), "holm") = 0.03 0.06 0.06 0.02).
  const std::vector<double> adj = HolmAdjust({0.01, 0.04, 0.03, 0.005});
  ASSERT_EQ(adj.size(), 4u);
  EXPECT_NEAR(adj[0], 0.03, 1e-15);
  EXPECT_NEAR(adj[1], 0.06, 1e-15);
  EXPECT_NEAR(adj[2], 0.06, 1e-15);
  EXPECT_NEAR(adj[3], 0.02, 1e-15);
}

TEST(HolmAdjustTest, CapsAtOne) {
  const std::vector<double> adj = HolmAdjust({0.2, 0.6, 0.9});
  EXPECT_NEAR(adj[0], 0.6, 1e-15);  // 0.2·3
  EXPECT_EQ(adj[1], 1.0);           // 0.6·2 = 1.2
  EXPECT_EQ(adj[2], 1.0);
}

TEST(HolmAdjustTest, OneValueIsUnchangedAndNoneGivesNone) {
  EXPECT_EQ(HolmAdjust({0.037}), std::vector<double>({0.037}));
  EXPECT_TRUE(HolmAdjust({}).empty());
}

TEST(HolmAdjustTest, EqualValuesGetEqualAdjustmentsWhateverTheirPositions) {
  const std::vector<double> a = HolmAdjust({0.01, 0.02, 0.01});
  const std::vector<double> b = HolmAdjust({0.01, 0.01, 0.02});
  EXPECT_EQ(a[0], a[2]);
  EXPECT_EQ(a[0], b[0]);
  EXPECT_EQ(a[1], b[2]);
  EXPECT_NEAR(a[0], 0.03, 1e-15);  // 0.01·3, then max(0.03, 0.01·2)
  EXPECT_NEAR(a[1], 0.03, 1e-15);  // max(0.03, 0.02·1)
}

}  // namespace
}  // namespace dpw::adaptive
