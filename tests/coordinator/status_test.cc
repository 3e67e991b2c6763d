// `status`'s rule for a sweep whose coordinator is gone, and the age text it prints.
#include <gtest/gtest.h>

#include <cmath>

#include "coordinator/analysis/report.h"

namespace dpw {
namespace {

bool Alive(int64_t) { return true; }
bool Dead(int64_t) { return false; }

SweepRecord Running(double age, const std::string& host = "here", int64_t pid = 42) {
  SweepRecord r;
  r.name = "s";
  r.state = "running";
  r.coordinator_host = host;
  r.coordinator_pid = pid;
  r.heartbeat_age_s = age;
  return r;
}

TEST(CoordinatorGone, FreshHeartbeatOfALiveCoordinatorIsRunning) {
  EXPECT_EQ(CoordinatorGoneState(Running(1.0), "here", Alive), "");
  EXPECT_EQ(CoordinatorGoneState(Running(kCoordinatorGoneAfterS), "here", Alive), "");
  // Another host's pid says nothing here.
  EXPECT_EQ(CoordinatorGoneState(Running(1.0, "there"), "here", Dead), "");
}

TEST(CoordinatorGone, StaleHeartbeatOrDeadPidOnThisHostIsNotRunning) {
  EXPECT_EQ(CoordinatorGoneState(Running(180.0, "there"), "here", Alive),
            "not running (coordinator last seen 3 min ago)");
  EXPECT_EQ(CoordinatorGoneState(Running(kCoordinatorGoneAfterS + 0.5), "here", Alive),
            "not running (coordinator last seen 16 s ago)");
  EXPECT_EQ(CoordinatorGoneState(Running(2.0), "here", Dead),
            "not running (coordinator last seen 2 s ago)");
}

TEST(CoordinatorGone, FinalStatesAndUnrecordedCoordinatorsAreShownAsStored) {
  for (const char* state : {"done", "failed", "interrupted"}) {
    SweepRecord r = Running(1e6);
    r.state = state;
    EXPECT_EQ(CoordinatorGoneState(r, "here", Dead), "") << state;
  }
  EXPECT_EQ(CoordinatorGoneState(Running(std::nan("")), "here", Dead), "");
  EXPECT_EQ(CoordinatorGoneState(Running(2.0, "", 0), "", Dead), "");
}

TEST(AgeText, Units) {
  EXPECT_EQ(AgeText(0.2), "0 s");
  EXPECT_EQ(AgeText(-3), "0 s");
  EXPECT_EQ(AgeText(119), "119 s");
  EXPECT_EQ(AgeText(180), "3 min");
  EXPECT_EQ(AgeText(3 * 3600), "3 h");
  EXPECT_EQ(AgeText(5 * 86400), "5 days");
}

}  // namespace
}  // namespace dpw
