// The worker's acknowledgement rule, without DDS: an assignment is acknowledged only if
// its attempt has reported nothing within the delay.
#include "worker/service/ack_tracker.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace dpw {
namespace {

TEST(AckTracker, AcknowledgesOnlyWhatHasNotReportedWithinTheDelay) {
  AckTracker<int> acks(0.1);
  std::set<int> reported;
  auto has_reported = [&](int t) { return reported.count(t) > 0; };
  EXPECT_TRUE(std::isinf(acks.NextDueIn(0)));
  acks.Arrived(1, 0.00);
  acks.Arrived(2, 0.02);
  acks.Arrived(3, 0.05);
  EXPECT_DOUBLE_EQ(acks.NextDueIn(0.04), 0.1 - 0.04);
  EXPECT_TRUE(acks.Due(0.09, has_reported).empty());  // none due yet
  reported.insert(1);                                  // job 1 streamed a chunk
  EXPECT_TRUE(acks.Due(0.11, has_reported).empty());  // 1 needs none, 2 not yet due
  EXPECT_EQ(acks.size(), 2u);
  EXPECT_EQ(acks.Due(0.125, has_reported), std::vector<int>({2}));
  reported.insert(3);
  EXPECT_TRUE(acks.Due(1.0, has_reported).empty());  // 3 reported before it was due
  EXPECT_EQ(acks.size(), 0u);
}

TEST(AckTracker, DueInArrivalOrderAndOnlyOnce) {
  AckTracker<int> acks(0.1);
  auto never = [](int) { return false; };
  for (int i = 0; i < 5; ++i) acks.Arrived(i, 0.01 * i);
  EXPECT_EQ(acks.Due(0.125, never), std::vector<int>({0, 1, 2}));
  EXPECT_NEAR(acks.NextDueIn(0.125), 0.005, 1e-12);  // 3 arrived at 0.03
  EXPECT_DOUBLE_EQ(acks.NextDueIn(0.2), 0.0);        // overdue
  EXPECT_EQ(acks.Due(0.5, never), std::vector<int>({3, 4}));
  EXPECT_TRUE(acks.Due(9, never).empty());
}

TEST(AckTracker, TheDefaultDelayIsTheProtocols) {
  AckTracker<int> acks;
  acks.Arrived(7, 0);
  EXPECT_DOUBLE_EQ(acks.NextDueIn(0), protocol::kAckDelayS);
  // The coordinator resends after kResendAfterS: an acknowledgement must come before.
  EXPECT_LT(protocol::kAckDelayS, protocol::kResendAfterS);
}

}  // namespace
}  // namespace dpw
