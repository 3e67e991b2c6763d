// The pure scheduler: assignment to free credits, loss, attempts, stale results, retries.
#include "coordinator/service/scheduler.h"

#include <gtest/gtest.h>

namespace dpw {
namespace {

std::vector<EpisodeStats> Rows(int64_t first, int64_t n) {
  std::vector<EpisodeStats> rows(static_cast<size_t>(n));
  for (int64_t i = 0; i < n; ++i) {
    rows[i].episode = first + i;
    rows[i].train_return = 10.0 * (first + i);
    rows[i].steps = 3;
  }
  return rows;
}

uint64_t DigestOfRange(int64_t n) { return DigestOf(Rows(0, n)); }

AttemptReport Report(const std::string& id, int64_t attempt, AttemptKind kind,
                     int64_t episodes = 0, uint64_t digest = 0, const std::string& error = "") {
  AttemptReport r;
  r.job_id = id;
  r.attempt = attempt;
  r.kind = kind;
  r.episodes = episodes;
  r.digest = digest;
  r.cpu_seconds = 0.5;
  r.error = error;
  return r;
}

Scheduler WithJobs(int n, SchedulerOptions opt = {}) {
  Scheduler s(opt);
  for (int i = 0; i < n; ++i) s.AddJob("j" + std::to_string(i), 4, JobPhase::kPending, 0, 0);
  return s;
}

// Runs attempt `attempt` of `id` on `worker` to a clean finish.
SchedulerEvent Complete(Scheduler& s, const std::string& id, int64_t attempt,
                        const std::string& worker, double now = 1) {
  const auto rows = Rows(0, 4);
  EXPECT_EQ(s.OnChunk(id, attempt, worker, 0, rows.data(), 4, now), ReportVerdict::kAccepted);
  SchedulerEvent ev;
  EXPECT_EQ(s.OnFinished(Report(id, attempt, AttemptKind::kDone, 4, DigestOfRange(4)), worker,
                         now, &ev),
            ReportVerdict::kAccepted);
  return ev;
}

TEST(Scheduler, AssignsOnlyToFreeCreditsOfLiveWorkers) {
  Scheduler s = WithJobs(10);
  EXPECT_TRUE(s.Assign(0).empty());  // no workers yet
  s.WorkerUp("w1", 2);            // 2 slots × (1 + 1 queued) = 4 credits
  auto a = s.Assign(0);
  ASSERT_EQ(a.size(), 4u);
  for (const auto& x : a) {
    EXPECT_EQ(x.worker_id, "w1");
    EXPECT_EQ(x.attempt, 1);
  }
  EXPECT_TRUE(s.Assign(0).empty());  // full
  EXPECT_EQ(Complete(s, a[0].job_id, 1, "w1").kind, SchedulerEvent::Kind::kDone);
  auto b = s.Assign(0);
  ASSERT_EQ(b.size(), 1u);  // exactly the freed credit
  EXPECT_EQ(b[0].job_id, "j4");
  EXPECT_EQ(s.counts().done, 1);
  EXPECT_EQ(s.counts().queued, 4);
  EXPECT_EQ(s.counts().pending, 5);
}

// One 1-slot worker with 4 credits (prefetch 3) and `refill_batch`: fills it, completes
// the first `done` jobs, and returns what Assign gives then.
std::vector<Assignment> RefillAfter(int64_t refill_batch, int done) {
  SchedulerOptions opt;
  opt.queue_per_slot = 3;
  opt.refill_batch = refill_batch;
  Scheduler s = WithJobs(20, opt);
  s.WorkerUp("w", 1);
  const auto first = s.Assign(0);
  EXPECT_EQ(first.size(), 4u);
  for (int i = 0; i < done && i < static_cast<int>(first.size()); ++i)
    Complete(s, first[i].job_id, 1, "w");
  return s.Assign(0);
}

TEST(Scheduler, RefillsInBatchesButNeverLetsTheQueueRunDry) {
  EXPECT_TRUE(RefillAfter(2, 1).empty());  // one credit free, three jobs held: wait
  const auto two = RefillAfter(2, 2);      // two free: both at once
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[0].job_id, "j4");
  EXPECT_EQ(two[1].job_id, "j5");
  // A batch larger than the queue: refilled as soon as the queue is empty.
  EXPECT_TRUE(RefillAfter(4, 2).empty());   // two held: one running, one queued
  EXPECT_EQ(RefillAfter(4, 3).size(), 3u);  // only the running one held
}

TEST(Scheduler, SpreadsOverWorkersAndHonoursPrefetch) {
  SchedulerOptions opt;
  opt.queue_per_slot = 0;
  Scheduler s = WithJobs(10, opt);
  s.WorkerUp("a", 1);
  s.WorkerUp("b", 3);
  const auto as = s.Assign(0);
  ASSERT_EQ(as.size(), 4u);
  EXPECT_EQ(s.JobsOn("a").size(), 1u);
  EXPECT_EQ(s.JobsOn("b").size(), 3u);
}

TEST(Scheduler, EachJobToExactlyOneWorker) {
  Scheduler s = WithJobs(50);
  s.WorkerUp("a", 4);
  s.WorkerUp("b", 4);
  s.WorkerUp("c", 4);
  std::set<std::string> seen;
  for (int round = 0; round < 20 && !s.finished(); ++round) {
    for (const auto& x : s.Assign(round)) {
      EXPECT_TRUE(seen.insert(x.job_id).second) << x.job_id << " assigned twice";
      Complete(s, x.job_id, x.attempt, x.worker_id, round);
    }
  }
  EXPECT_TRUE(s.finished());
  EXPECT_EQ(seen.size(), 50u);
  EXPECT_EQ(s.counts().done, 50);
}

TEST(Scheduler, ReassignsOnWorkerLossCountingOnlyStartedJobs) {
  SchedulerOptions opt;
  Scheduler s = WithJobs(4, opt);
  s.WorkerUp("w1", 1);  // 2 credits: one will start, one stays queued
  const auto a = s.Assign(0);
  ASSERT_EQ(a.size(), 2u);
  const auto first = Rows(0, 1);
  EXPECT_EQ(s.OnChunk(a[0].job_id, 1, "w1", 0, first.data(), 1, 0.1), ReportVerdict::kAccepted);
  EXPECT_EQ(s.OnAccepted(a[1].job_id, 1, "w1", 0.1), ReportVerdict::kAccepted);  // held, not started
  const auto events = s.WorkerLost("w1", 1);
  ASSERT_EQ(events.size(), 2u);
  int retries = 0, requeues = 0;
  for (const auto& e : events) {
    if (e.kind == SchedulerEvent::Kind::kRetry) {
      ++retries;
      EXPECT_EQ(e.job_id, a[0].job_id);
      EXPECT_EQ(e.failures, 1);
    } else {
      EXPECT_EQ(e.kind, SchedulerEvent::Kind::kRequeued);
      EXPECT_EQ(e.job_id, a[1].job_id);
      EXPECT_EQ(e.failures, 0);
      ++requeues;
    }
  }
  EXPECT_EQ(retries, 1);
  EXPECT_EQ(requeues, 1);
  EXPECT_EQ(s.live_workers(), 0);
  s.WorkerUp("w2", 2);
  const auto b = s.Assign(2);
  ASSERT_EQ(b.size(), 4u);
  // The two lost jobs come back first, with their next attempt.
  EXPECT_EQ(b[0].attempt + b[1].attempt, 4);
  for (const auto& x : b) EXPECT_EQ(x.worker_id, "w2");
}

TEST(Scheduler, AttemptNumbersIncreaseOnEveryAssignment) {
  Scheduler s(SchedulerOptions{});
  s.AddJob("j", 4, JobPhase::kPending, /*attempts=*/5, /*failures=*/1);  // from the store
  s.WorkerUp("w", 1);
  auto a = s.Assign(0);
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].attempt, 6);
  SchedulerEvent ev;
  s.OnFinished(Report("j", 6, AttemptKind::kInterrupted), "w", 1, &ev);
  EXPECT_EQ(ev.kind, SchedulerEvent::Kind::kRequeued);
  EXPECT_EQ(ev.failures, 1);  // interruption is not a failure
  a = s.Assign(1);
  EXPECT_EQ(a[0].attempt, 7);
}

TEST(Scheduler, StaleResultsAreIgnored) {
  Scheduler s = WithJobs(1);
  s.WorkerUp("w1", 1);
  s.Assign(0);
  s.WorkerLost("w1", 1);  // attempt 1 is over
  s.WorkerUp("w2", 1);
  const auto a = s.Assign(1);
  ASSERT_EQ(a[0].attempt, 2);
  const auto rows = Rows(0, 4);
  EXPECT_EQ(s.OnChunk("j0", 1, "w1", 0, rows.data(), 4, 2), ReportVerdict::kStale);
  SchedulerEvent ev;
  EXPECT_EQ(s.OnFinished(Report("j0", 1, AttemptKind::kDone, 4, DigestOfRange(4)), "w1", 2, &ev),
            ReportVerdict::kStale);
  EXPECT_EQ(s.phase("j0"), JobPhase::kQueued);
  EXPECT_EQ(Complete(s, "j0", 2, "w2").kind, SchedulerEvent::Kind::kDone);
  // Anything after done is stale too.
  EXPECT_EQ(s.OnChunk("j0", 2, "w2", 0, rows.data(), 4, 3), ReportVerdict::kStale);
  EXPECT_EQ(s.OnChunk("nope", 1, "w2", 0, rows.data(), 4, 3), ReportVerdict::kUnknownJob);
}

TEST(Scheduler, ChunksMustBeContiguousAndWithinTheJob) {
  Scheduler s = WithJobs(1);
  s.WorkerUp("w", 1);
  s.Assign(0);
  const auto r01 = Rows(0, 2), r23 = Rows(2, 2), r24 = Rows(2, 3);
  EXPECT_EQ(s.OnChunk("j0", 1, "w", 2, r23.data(), 2, 1), ReportVerdict::kRejected);  // gap
  EXPECT_EQ(s.OnChunk("j0", 1, "w", 0, r01.data(), 2, 1), ReportVerdict::kAccepted);
  EXPECT_EQ(s.OnChunk("j0", 1, "w", 0, r01.data(), 2, 1), ReportVerdict::kRejected);  // duplicate
  EXPECT_EQ(s.OnChunk("j0", 1, "w", 2, r24.data(), 3, 1), ReportVerdict::kRejected);  // too many
  auto bad = Rows(2, 2);
  bad[1].episode = 7;
  EXPECT_EQ(s.OnChunk("j0", 1, "w", 2, bad.data(), 2, 1), ReportVerdict::kRejected);  // mislabelled
  EXPECT_EQ(s.OnChunk("j0", 1, "w", 2, r23.data(), 2, 1), ReportVerdict::kAccepted);
}

TEST(Scheduler, DoneRequiresEveryEpisodeAndTheDigest) {
  Scheduler s = WithJobs(2);
  s.WorkerUp("w", 2);
  s.Assign(0);
  const auto r = Rows(0, 3);
  s.OnChunk("j0", 1, "w", 0, r.data(), 3, 1);
  SchedulerEvent ev;
  s.OnFinished(Report("j0", 1, AttemptKind::kDone, 4, DigestOfRange(4)), "w", 1, &ev);
  EXPECT_EQ(ev.kind, SchedulerEvent::Kind::kRetry);
  EXPECT_NE(ev.error.find("incomplete curve"), std::string::npos);
  const auto all = Rows(0, 4);
  s.OnChunk("j1", 1, "w", 0, all.data(), 4, 1);
  s.OnFinished(Report("j1", 1, AttemptKind::kDone, 4, DigestOfRange(4) ^ 1), "w", 1, &ev);
  EXPECT_EQ(ev.kind, SchedulerEvent::Kind::kRetry);
  EXPECT_EQ(ev.error, "curve digest mismatch");
}

TEST(Scheduler, FailedAfterMaxAttempts) {
  SchedulerOptions opt;
  opt.max_attempts = 3;
  Scheduler s = WithJobs(1, opt);
  s.WorkerUp("w", 1);
  SchedulerEvent ev;
  for (int i = 1; i <= 3; ++i) {
    const auto a = s.Assign(i);
    ASSERT_EQ(a.size(), 1u) << i;
    s.OnFinished(Report("j0", a[0].attempt, AttemptKind::kFailed, 0, 0, "boom"), "w", i, &ev);
    EXPECT_EQ(ev.failures, i);
  }
  EXPECT_EQ(ev.kind, SchedulerEvent::Kind::kFailed);
  EXPECT_EQ(ev.error, "boom");
  EXPECT_EQ(s.phase("j0"), JobPhase::kFailed);
  EXPECT_TRUE(s.Assign(10).empty());
  EXPECT_TRUE(s.finished());
  EXPECT_EQ(s.counts().failed, 1);
}

TEST(Scheduler, TimeoutsFailSilentStartedJobsAndStalledQueues) {
  SchedulerOptions opt;
  opt.job_timeout_s = 10;
  Scheduler s = WithJobs(3, opt);
  s.WorkerUp("w", 1);  // 2 credits
  const auto a = s.Assign(0);
  s.OnAccepted(a[0].job_id, 1, "w", 1);
  s.OnAccepted(a[1].job_id, 1, "w", 1);
  const auto r = Rows(0, 1);
  s.OnChunk(a[0].job_id, 1, "w", 0, r.data(), 1, 8);  // progress at t = 8 refreshes both
  EXPECT_TRUE(s.CheckTimeouts(15).empty());
  const auto late = s.CheckTimeouts(18.5);
  ASSERT_EQ(late.size(), 2u);
  for (const auto& e : late) {
    EXPECT_EQ(e.kind, SchedulerEvent::Kind::kRetry);
    EXPECT_NE(e.error.find("job timeout"), std::string::npos);
  }
  EXPECT_EQ(s.counts().pending, 3);
}

TEST(Scheduler, UnacknowledgedAssignmentsAreResentThenRequeued) {
  SchedulerOptions opt;
  opt.ack_timeout_s = 1;
  opt.max_sends = 3;
  opt.queue_per_slot = 0;
  Scheduler s = WithJobs(2, opt);
  s.WorkerUp("w", 2);
  const auto a = s.Assign(0);
  ASSERT_EQ(a.size(), 2u);
  s.OnAccepted(a[0].job_id, 1, "w", 0.5);  // one acknowledged, one lost in discovery
  std::vector<SchedulerEvent> ev;
  EXPECT_TRUE(s.DueResends(0.9, &ev).empty());  // not yet due
  auto again = s.DueResends(1.5, &ev);
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again[0].job_id, a[1].job_id);
  EXPECT_EQ(again[0].attempt, 1);  // the same attempt, sent again
  EXPECT_TRUE(s.DueResends(2.0, &ev).empty());
  EXPECT_EQ(s.DueResends(2.6, &ev).size(), 1u);  // third send
  EXPECT_TRUE(ev.empty());
  EXPECT_TRUE(s.DueResends(3.7, &ev).empty());
  ASSERT_EQ(ev.size(), 1u);  // three sends, never acknowledged: back to pending
  EXPECT_EQ(ev[0].kind, SchedulerEvent::Kind::kRequeued);
  EXPECT_EQ(ev[0].failures, 0);
  EXPECT_EQ(s.phase(a[1].job_id), JobPhase::kPending);
  // The acknowledged one times out (job_timeout 60 s after its acknowledgement).
  EXPECT_TRUE(s.CheckTimeouts(30).empty());
  const auto late = s.CheckTimeouts(61);
  ASSERT_EQ(late.size(), 1u);
  EXPECT_EQ(late[0].job_id, a[0].job_id);
}

TEST(Scheduler, ReportsCountOnlyFromTheWorkerGivenTheAttempt) {
  Scheduler s = WithJobs(1);
  s.WorkerUp("w", 1);
  s.WorkerUp("x", 1);
  const auto a = s.Assign(0);
  ASSERT_EQ(a.size(), 1u);
  const std::string other = a[0].worker_id == "w" ? "x" : "w";
  const auto rows = Rows(0, 4);
  EXPECT_EQ(s.OnAccepted("j0", 1, other, 0.1), ReportVerdict::kNotAssignee);
  EXPECT_EQ(s.OnChunk("j0", 1, other, 0, rows.data(), 4, 0.1), ReportVerdict::kNotAssignee);
  SchedulerEvent ev;
  // A forged failure, interruption or completion from anyone else changes nothing.
  for (AttemptKind k : {AttemptKind::kFailed, AttemptKind::kInterrupted, AttemptKind::kDone})
    EXPECT_EQ(s.OnFinished(Report("j0", 1, k, 4, DigestOfRange(4), "forged"), other, 0.2, &ev),
              ReportVerdict::kNotAssignee);
  EXPECT_EQ(s.phase("j0"), JobPhase::kQueued);
  EXPECT_EQ(s.failures("j0"), 0);
  EXPECT_EQ(Complete(s, "j0", 1, a[0].worker_id).kind, SchedulerEvent::Kind::kDone);
}

TEST(Scheduler, AFailedJobAvoidsItsWorkerWhileAnotherCanTakeIt) {
  SchedulerOptions opt;
  opt.queue_per_slot = 0;
  Scheduler s = WithJobs(1, opt);
  s.WorkerUp("a", 1);
  auto first = s.Assign(0);
  ASSERT_EQ(first.size(), 1u);
  SchedulerEvent ev;
  s.OnFinished(Report("j0", 1, AttemptKind::kFailed, 0, 0, "boom"), "a", 1, &ev);
  EXPECT_EQ(ev.kind, SchedulerEvent::Kind::kRetry);
  s.WorkerUp("b", 1);
  auto second = s.Assign(2);
  ASSERT_EQ(second.size(), 1u);
  EXPECT_EQ(second[0].worker_id, "b");  // "a" is free too, but the job failed there
  s.OnFinished(Report("j0", 2, AttemptKind::kFailed, 0, 0, "boom"), "b", 3, &ev);
  // Every live worker failed it: it may go back to one of them rather than wait.
  auto third = s.Assign(4);
  ASSERT_EQ(third.size(), 1u);
  EXPECT_EQ(third[0].attempt, 3);
}

TEST(Scheduler, ASilentWorkerIsSetAsideAndTheSweepEnds) {
  SchedulerOptions opt;
  opt.queue_per_slot = 3;
  opt.ack_timeout_s = 0.3;
  opt.max_sends = 30;
  Scheduler s = WithJobs(40, opt);
  s.WorkerUp("silent", 8);  // announces 8 slots, never answers
  s.WorkerUp("honest", 1);
  double now = 0;
  int64_t given_to_silent_after_set_aside = 0;
  for (; now < 120 && !s.finished(); now += 0.05) {
    std::vector<SchedulerEvent> ev;
    s.DueResends(now, &ev);
    s.CheckTimeouts(now);
    for (const auto& x : s.Assign(now)) {
      if (x.worker_id == "honest") {
        Complete(s, x.job_id, x.attempt, "honest", now);
      } else if (s.set_aside("silent")) {
        ++given_to_silent_after_set_aside;
      }
    }
  }
  EXPECT_TRUE(s.finished()) << "stalled at t = " << now;
  EXPECT_LT(now, 20.0);  // about one resend cycle (9 s) lost, not a minute per job
  EXPECT_EQ(s.counts().done, 40);
  EXPECT_TRUE(s.set_aside("silent"));
  EXPECT_EQ(given_to_silent_after_set_aside, 0);
  const auto news = s.TakeSetAside();
  ASSERT_EQ(news.size(), 1u);
  EXPECT_EQ(news[0].first, "silent");
  EXPECT_TRUE(s.TakeSetAside().empty());
  EXPECT_EQ(s.set_aside_workers(), 1);
  EXPECT_EQ(s.live_slots(), 1);
}

TEST(Scheduler, AWorkerThatAcknowledgesThenGoesSilentLosesItsJobsToOthers) {
  SchedulerOptions opt;
  opt.job_timeout_s = 10;
  opt.queue_per_slot = 0;
  Scheduler s = WithJobs(6, opt);
  s.WorkerUp("mute", 3);
  auto a = s.Assign(0);
  ASSERT_EQ(a.size(), 3u);
  for (const auto& x : a) EXPECT_EQ(s.OnAccepted(x.job_id, 1, "mute", 0.1), ReportVerdict::kAccepted);
  s.WorkerUp("honest", 1);
  const auto late = s.CheckTimeouts(11);
  EXPECT_EQ(late.size(), 3u);
  EXPECT_TRUE(s.set_aside("mute"));  // three timeouts in a row
  double now = 11;
  for (; now < 30 && !s.finished(); now += 0.1) {
    for (const auto& x : s.Assign(now)) {
      EXPECT_EQ(x.worker_id, "honest") << x.job_id;
      Complete(s, x.job_id, x.attempt, "honest", now);
    }
  }
  EXPECT_TRUE(s.finished());
  for (const auto& x : a) EXPECT_EQ(s.failures(x.job_id), 1) << x.job_id;  // once, not twice
}

TEST(Scheduler, StrikesAreForgivenByAGoodCurve) {
  SchedulerOptions opt;
  opt.job_timeout_s = 10;
  opt.queue_per_slot = 0;
  Scheduler s = WithJobs(10, opt);
  s.WorkerUp("w", 1);
  double now = 0;
  // Two timeouts, a success, two timeouts: never three in a row.
  for (int round = 0; round < 5; ++round) {
    auto a = s.Assign(now);
    ASSERT_EQ(a.size(), 1u) << round;
    if (round == 2) {
      Complete(s, a[0].job_id, a[0].attempt, "w", now);
    } else {
      s.OnAccepted(a[0].job_id, a[0].attempt, "w", now);
      now += 11;
      EXPECT_EQ(s.CheckTimeouts(now).size(), 1u);
    }
  }
  EXPECT_FALSE(s.set_aside("w"));
}

TEST(Scheduler, FinalJobsFromTheStoreAreNotRun) {
  Scheduler s(SchedulerOptions{});
  s.AddJob("a", 4, JobPhase::kDone, 1, 0);
  s.AddJob("b", 4, JobPhase::kFailed, 3, 3);
  s.AddJob("c", 4, JobPhase::kRunning, 2, 0);  // was running when the coordinator died
  s.WorkerUp("w", 4);
  const auto a = s.Assign(0);
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].job_id, "c");
  EXPECT_EQ(a[0].attempt, 3);
}

}  // namespace
}  // namespace dpw
