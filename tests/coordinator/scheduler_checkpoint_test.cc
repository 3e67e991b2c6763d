// The scheduler's resume points: set by a checkpoint, kept across requeues and lost
// workers, dropped when an attempt from it fails; attempts start at it.
#include <gtest/gtest.h>

#include "coordinator/service/scheduler.h"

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

uint64_t DigestStateOf(int64_t n) {
  CurveDigest d;
  for (const auto& r : Rows(0, n)) d.Add(r);
  return d.value();
}

AttemptReport Report(const std::string& id, int64_t attempt, AttemptKind kind, int64_t episodes = 0,
                     uint64_t digest = 0) {
  AttemptReport r;
  r.job_id = id;
  r.attempt = attempt;
  r.kind = kind;
  r.episodes = episodes;
  r.digest = digest;
  return r;
}

// One job "j" of 10 episodes, one worker "w1" (1 slot); attempt 1 assigned and fed
// episodes [0, 6) with a checkpoint at 6.
Scheduler WithCheckpointAt6() {
  Scheduler s(SchedulerOptions{});
  s.AddJob("j", 10, JobPhase::kPending, 0, 0);
  s.WorkerUp("w1", 1);
  const auto a = s.Assign(0);
  EXPECT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].first_episode, 0);
  const auto rows = Rows(0, 6);
  EXPECT_EQ(s.OnChunk("j", 1, "w1", 0, rows.data(), 6, 1), ReportVerdict::kAccepted);
  EXPECT_EQ(s.OnCheckpoint("j", 1, "w1", 6), ReportVerdict::kAccepted);
  EXPECT_EQ(s.resume_at("j"), 6);
  return s;
}

TEST(SchedulerCheckpoint, TakenOnlyFromTheAssigneeAtTheEpisodesReceived) {
  Scheduler s(SchedulerOptions{});
  s.AddJob("j", 10, JobPhase::kPending, 0, 0);
  s.WorkerUp("w1", 1);
  s.WorkerUp("w2", 1);
  const auto a = s.Assign(0);
  ASSERT_EQ(a.size(), 1u);
  const std::string other = a[0].worker_id == "w1" ? "w2" : "w1";
  const auto rows = Rows(0, 4);
  ASSERT_EQ(s.OnChunk("j", 1, a[0].worker_id, 0, rows.data(), 4, 1), ReportVerdict::kAccepted);
  EXPECT_EQ(s.OnCheckpoint("j", 1, other, 4), ReportVerdict::kNotAssignee);
  EXPECT_EQ(s.OnCheckpoint("j", 2, a[0].worker_id, 4), ReportVerdict::kStale);
  EXPECT_EQ(s.OnCheckpoint("x", 1, a[0].worker_id, 4), ReportVerdict::kUnknownJob);
  EXPECT_EQ(s.OnCheckpoint("j", 1, a[0].worker_id, 3), ReportVerdict::kRejected);
  EXPECT_EQ(s.OnCheckpoint("j", 1, a[0].worker_id, 5), ReportVerdict::kRejected);
  EXPECT_EQ(s.resume_at("j"), 0);
  EXPECT_EQ(s.OnCheckpoint("j", 1, a[0].worker_id, 4), ReportVerdict::kAccepted);
  EXPECT_EQ(s.resume_at("j"), 4);
}

TEST(SchedulerCheckpoint, KeptWhenTheWorkerIsLostAndTheNextAttemptStartsThere) {
  Scheduler s = WithCheckpointAt6();
  const auto lost = s.WorkerLost("w1", 2);
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_EQ(lost[0].kind, SchedulerEvent::Kind::kRetry);
  EXPECT_EQ(lost[0].keep_below, 6);
  s.WorkerUp("w2", 1);
  const auto b = s.Assign(3);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0].attempt, 2);
  EXPECT_EQ(b[0].first_episode, 6);
  // Chunks must start at the resume point.
  const auto from0 = Rows(0, 4);
  EXPECT_EQ(s.OnChunk("j", 2, "w2", 0, from0.data(), 4, 4), ReportVerdict::kRejected);
  const auto rest = Rows(6, 4);
  ASSERT_EQ(s.OnChunk("j", 2, "w2", 6, rest.data(), 4, 4), ReportVerdict::kAccepted);
  // The final digest is over the whole curve: the rows before 6 count.
  SchedulerEvent ev;
  ASSERT_EQ(s.OnFinished(Report("j", 2, AttemptKind::kDone, 10, DigestOfRange(10)), "w2", 5, &ev),
            ReportVerdict::kAccepted);
  EXPECT_EQ(ev.kind, SchedulerEvent::Kind::kDone);
}

TEST(SchedulerCheckpoint, ADigestOfTheRowsAfterTheResumePointAloneIsAMismatch) {
  Scheduler s = WithCheckpointAt6();
  s.WorkerLost("w1", 2);
  s.WorkerUp("w2", 1);
  ASSERT_EQ(s.Assign(3).size(), 1u);
  const auto rest = Rows(6, 4);
  ASSERT_EQ(s.OnChunk("j", 2, "w2", 6, rest.data(), 4, 4), ReportVerdict::kAccepted);
  SchedulerEvent ev;
  ASSERT_EQ(s.OnFinished(Report("j", 2, AttemptKind::kDone, 10, DigestOf(rest)), "w2", 5, &ev),
            ReportVerdict::kAccepted);
  EXPECT_EQ(ev.kind, SchedulerEvent::Kind::kRetry);
  EXPECT_EQ(ev.keep_below, 0);  // dropped: a bad record must not loop
  EXPECT_EQ(s.resume_at("j"), 0);
  s.WorkerUp("w3", 1);
  const auto c = s.Assign(6);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].first_episode, 0);
}

TEST(SchedulerCheckpoint, KeptOnInterruptionAndTimeout) {
  Scheduler s = WithCheckpointAt6();
  SchedulerEvent ev;
  ASSERT_EQ(s.OnFinished(Report("j", 1, AttemptKind::kInterrupted, 6), "w1", 2, &ev),
            ReportVerdict::kAccepted);
  EXPECT_EQ(ev.kind, SchedulerEvent::Kind::kRequeued);
  EXPECT_EQ(ev.keep_below, 6);
  const auto b = s.Assign(3);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0].first_episode, 6);
  ASSERT_EQ(s.OnAccepted("j", 2, "w1", 3), ReportVerdict::kAccepted);
  const auto late = s.CheckTimeouts(3 + SchedulerOptions{}.job_timeout_s + 1);
  ASSERT_EQ(late.size(), 1u);
  EXPECT_EQ(late[0].kind, SchedulerEvent::Kind::kRetry);
  EXPECT_EQ(late[0].keep_below, 6);
  EXPECT_EQ(s.resume_at("j"), 6);
}

TEST(SchedulerCheckpoint, DroppedWhenAnAttemptFromItReportsAFailure) {
  Scheduler s = WithCheckpointAt6();
  s.WorkerLost("w1", 2);
  s.WorkerUp("w2", 1);
  ASSERT_EQ(s.Assign(3).size(), 1u);
  SchedulerEvent ev;
  ASSERT_EQ(s.OnFinished(Report("j", 2, AttemptKind::kFailed), "w2", 4, &ev),
            ReportVerdict::kAccepted);
  EXPECT_EQ(ev.kind, SchedulerEvent::Kind::kRetry);
  EXPECT_EQ(ev.keep_below, 0);
  EXPECT_EQ(s.resume_at("j"), 0);
}

TEST(SchedulerCheckpoint, DroppedWhenAnAttemptFromItEndsIncomplete) {
  Scheduler s = WithCheckpointAt6();
  s.WorkerLost("w1", 2);
  s.WorkerUp("w2", 1);
  ASSERT_EQ(s.Assign(3).size(), 1u);
  SchedulerEvent ev;
  ASSERT_EQ(s.OnFinished(Report("j", 2, AttemptKind::kDone, 10, DigestOfRange(10)), "w2", 4, &ev),
            ReportVerdict::kAccepted);  // no rows after 6 arrived
  EXPECT_EQ(ev.kind, SchedulerEvent::Kind::kRetry);
  EXPECT_EQ(ev.keep_below, 0);
  EXPECT_EQ(s.resume_at("j"), 0);
}

TEST(SchedulerCheckpoint, AResumePointFromTheStoreStartsTheFirstAttempt) {
  Scheduler s(SchedulerOptions{});
  s.AddJob("j", 10, JobPhase::kPending, 3, 1, 6, DigestStateOf(6));
  s.AddJob("k", 10, JobPhase::kPending, 0, 0, 10, 0);  // not < episodes: ignored
  EXPECT_EQ(s.resume_at("j"), 6);
  EXPECT_EQ(s.resume_at("k"), 0);
  s.WorkerUp("w1", 1);
  const auto a = s.Assign(0);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[0].job_id, "j");
  EXPECT_EQ(a[0].attempt, 4);
  EXPECT_EQ(a[0].first_episode, 6);
  const auto rest = Rows(6, 4);
  ASSERT_EQ(s.OnChunk("j", 4, "w1", 6, rest.data(), 4, 1), ReportVerdict::kAccepted);
  SchedulerEvent ev;
  ASSERT_EQ(s.OnFinished(Report("j", 4, AttemptKind::kDone, 10, DigestOfRange(10)), "w1", 1, &ev),
            ReportVerdict::kAccepted);
  EXPECT_EQ(ev.kind, SchedulerEvent::Kind::kDone);
}

TEST(SchedulerCheckpoint, ALaterCheckpointMovesTheResumePoint) {
  Scheduler s = WithCheckpointAt6();
  const auto more = Rows(6, 2);
  ASSERT_EQ(s.OnChunk("j", 1, "w1", 6, more.data(), 2, 2), ReportVerdict::kAccepted);
  ASSERT_EQ(s.OnCheckpoint("j", 1, "w1", 8), ReportVerdict::kAccepted);
  const auto lost = s.WorkerLost("w1", 3);
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_EQ(lost[0].keep_below, 8);
  s.WorkerUp("w2", 1);
  const auto b = s.Assign(4);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0].first_episode, 8);
  const auto tail = Rows(8, 2);
  ASSERT_EQ(s.OnChunk("j", 2, "w2", 8, tail.data(), 2, 5), ReportVerdict::kAccepted);
  SchedulerEvent ev;
  ASSERT_EQ(s.OnFinished(Report("j", 2, AttemptKind::kDone, 10, DigestOfRange(10)), "w2", 5, &ev),
            ReportVerdict::kAccepted);
  EXPECT_EQ(ev.kind, SchedulerEvent::Kind::kDone);
}

TEST(SchedulerCheckpoint, AFinalFailureDropsIt) {
  SchedulerOptions opt;
  opt.max_attempts = 1;
  Scheduler s(opt);
  s.AddJob("j", 10, JobPhase::kPending, 0, 0, 6, DigestStateOf(6));
  s.WorkerUp("w1", 1);
  ASSERT_EQ(s.Assign(0).size(), 1u);
  const auto one = Rows(6, 1);
  ASSERT_EQ(s.OnChunk("j", 1, "w1", 6, one.data(), 1, 0), ReportVerdict::kAccepted);
  const auto ev = s.WorkerLost("w1", 1);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, SchedulerEvent::Kind::kFailed);
  EXPECT_EQ(ev[0].keep_below, 0);
}

}  // namespace
}  // namespace dpw
