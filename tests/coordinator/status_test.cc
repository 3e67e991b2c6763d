// `status`: the rule for a sweep whose coordinator is gone, the age text it prints, and
// the report (rate over the run's own time, ETA only while running, running vs queued)
// as text and JSON.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "coordinator/analysis/status_report.h"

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

// A sweep of 20 jobs, 3 s into a run that has done 5: 2 workers of 1 slot hold 4 jobs
// each (prefetch), none reported started yet (tiny jobs).
struct Fixture {
  SweepRecord rec = Running(0.5);
  SweepProgress p;
  SweepActivity a;
  std::vector<SweepWorker> w;
  Fixture() {
    rec.task = "treasure_hunt";
    rec.run_seconds = 3.0;
    rec.claimed_at = "2026-12-15T09:00:00.000Z";
    p.done = 5;
    p.running = 8;
    p.pending = 7;
    a.live_workers = 2;
    a.done_this_run = 5;
    for (const char* id : {"w1", "w2"}) {
      SweepWorker x;
      x.id = id;
      x.slots = 1;
      x.held = 4;
      x.serving = true;
      x.done = 2;
      w.push_back(x);
    }
  }
  StatusReport Build(const std::string& gone = "") const {
    return BuildStatusReport(rec, p, a, w, 0, gone);
  }
};

TEST(StatusReport, RateIsOverTheRunsOwnTimeAndEtaFollowsIt) {
  Fixture f;
  const StatusReport r = f.Build();
  EXPECT_TRUE(r.alive);
  EXPECT_DOUBLE_EQ(r.rate, 5.0 / 3.0);
  EXPECT_DOUBLE_EQ(r.eta_s, 15 / (5.0 / 3.0));  // 15 jobs left: 9 s, not 5 min
  const std::string t = StatusText(r);
  EXPECT_NE(t.find("this run: 5 job(s) done in 0:00:03 (1.7 jobs/s); ETA: 0:00:09"),
            std::string::npos)
      << t;
  EXPECT_NE(t.find("live workers: 2"), std::string::npos) << t;
}

TEST(StatusReport, RunningIsWhatWorkersRunAndTheRestIsQueued) {
  Fixture f;
  StatusReport r = f.Build();
  EXPECT_EQ(r.running, 2);  // one slot each
  EXPECT_EQ(r.queued, 6);
  EXPECT_NE(StatusText(r).find("2 running, 6 queued on workers, 7 pending"), std::string::npos);
  f.w[0].slots = 2;
  f.w[1].started = 3;  // long jobs: started ones reported (more than its slots: trusted)
  r = f.Build();
  EXPECT_EQ(r.running, 5);
  EXPECT_EQ(r.queued, 3);
  ASSERT_EQ(r.workers.size(), 2u);
  EXPECT_EQ(r.workers[0].running, 2);
  EXPECT_EQ(r.workers[1].queued, 1);
}

TEST(StatusReport, NoEtaNorLiveWorkersUnlessRunning) {
  Fixture f;
  for (const char* state : {"done", "failed", "interrupted"}) {
    f.rec.state = state;
    const StatusReport r = f.Build();
    EXPECT_FALSE(r.alive);
    EXPECT_TRUE(std::isnan(r.eta_s)) << state;
    EXPECT_EQ(r.live_workers, 0);
    EXPECT_DOUBLE_EQ(r.rate, 5.0 / 3.0);  // the last run's, to its end
    const std::string t = StatusText(r);
    EXPECT_EQ(t.find("ETA"), std::string::npos) << t;
    EXPECT_EQ(t.find("live workers"), std::string::npos) << t;
    EXPECT_NE(t.find("last run: 5 job(s)"), std::string::npos) << t;
    EXPECT_EQ(r.running, 0);  // nothing reported started; nobody runs them now
  }
  // Gone without a word: the run ended at its last heartbeat, 1 s before "now".
  f.rec = Running(1.0);
  f.rec.run_seconds = 3.0;
  const StatusReport gone = f.Build("not running (coordinator last seen 1 s ago)");
  EXPECT_FALSE(gone.alive);
  EXPECT_TRUE(std::isnan(gone.eta_s));
  EXPECT_DOUBLE_EQ(gone.run_seconds, 2.0);
  EXPECT_EQ(gone.shown_state, "not running (coordinator last seen 1 s ago)");
}

TEST(StatusReport, NoRateBeforeAnyClaimAndUnknownEtaBeforeTheFirstJob) {
  Fixture f;
  f.rec.run_seconds = std::nan("");
  StatusReport r = f.Build();
  EXPECT_TRUE(std::isnan(r.rate));
  EXPECT_TRUE(std::isnan(r.eta_s));
  EXPECT_EQ(StatusText(r).find("run:"), std::string::npos);
  f = Fixture();
  f.a.done_this_run = 0;
  r = f.Build();
  EXPECT_DOUBLE_EQ(r.rate, 0.0);
  EXPECT_TRUE(std::isnan(r.eta_s));
  EXPECT_NE(StatusText(r).find("ETA: unknown (no job done yet in this run)"), std::string::npos);
}

TEST(StatusReport, JsonHasTheCountsRateEtaAndWorkers) {
  Fixture f;
  f.rec.tags = {"fig1"};
  f.rec.note = "n";
  auto j = nlohmann::json::parse(StatusJson(f.Build(), -1));
  EXPECT_EQ(j["name"], "s");
  EXPECT_EQ(j["state"], "running");
  EXPECT_EQ(j["running_now"], true);
  EXPECT_EQ(j["jobs"]["total"], 20);
  EXPECT_EQ(j["jobs"]["running"], 2);
  EXPECT_EQ(j["jobs"]["queued"], 6);
  EXPECT_DOUBLE_EQ(j["run"]["rate_jobs_per_s"].get<double>(), 5.0 / 3.0);
  EXPECT_DOUBLE_EQ(j["eta_s"].get<double>(), 9.0);
  ASSERT_EQ(j["workers"].size(), 2u);
  EXPECT_EQ(j["workers"][0]["id"], "w1");
  EXPECT_EQ(j["workers"][0]["queued"], 3);
  EXPECT_EQ(j["tags"][0], "fig1");
  EXPECT_EQ(j["note"], "n");
  f.rec.state = "done";
  j = nlohmann::json::parse(StatusJson(f.Build(), 1));
  EXPECT_TRUE(j["eta_s"].is_null());
  EXPECT_EQ(j["running_now"], false);
  EXPECT_EQ(j["live_workers"], 0);
}

}  // namespace
}  // namespace dpw
