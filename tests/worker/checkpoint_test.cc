// The checkpoint record: round trip, and every damaged, truncated, foreign, other-version
// or other-job record is refused with a clear error, never read out of bounds.
#include "worker/job/checkpoint.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "common/job_id.h"
#include "common/rng.h"
#include "tests/worker/checkpoint_util.h"

namespace dpw {
namespace {

using testing::RunWith;
using testing::TreasureJob;

// Rewrites the record's trailing checksum to match its (modified) body.
void FixChecksum(std::vector<uint8_t>* r) {
  const size_t body = r->size() - 8;
  const uint64_t h = CheckpointChecksum(r->data(), body);
  for (int i = 0; i < 8; ++i) (*r)[body + i] = static_cast<uint8_t>(h >> (8 * i));
}

std::vector<uint8_t> RecordOf(const Job& job, int64_t at) {
  auto run = RunWith(job, {}, at);
  EXPECT_EQ(run.records.size(), 1u);
  return run.records.empty() ? std::vector<uint8_t>{} : run.records[0];
}

TEST(Checkpoint, RoundTripIsExact) {
  const Job job = TreasureJob("hole_noise", 0.5, 5, 3, 40, 10);
  const std::vector<uint8_t> rec = RecordOf(job, 23);
  auto c = DecodeCheckpoint(rec, job);
  ASSERT_TRUE(c.ok()) << c.status().message();
  EXPECT_EQ(c->task, "treasure_hunt");
  EXPECT_EQ(c->job_id, JobId(job));
  EXPECT_EQ(c->episodes, 40);
  EXPECT_EQ(c->next_episode, 23);
  EXPECT_EQ(c->recent_returns.size(), 20u);
  EXPECT_EQ(c->loop.learner.num_a0(), 5u);
  EXPECT_GE(c->loop.learner.num_states(), 5u);
  EXPECT_TRUE(c->loop.env.empty());
  EXPECT_EQ(EncodeCheckpoint(*c), rec);  // decode ∘ encode is the identity
  auto h = PeekCheckpoint(rec.data(), rec.size());
  ASSERT_TRUE(h.ok()) << h.status().message();
  EXPECT_EQ(h->version, kCheckpointVersion);
  EXPECT_EQ(h->job_id, JobId(job));
  EXPECT_EQ(h->next_episode, 23);
  EXPECT_EQ(std::string(rec.begin(), rec.begin() + 7), "DPWCKPT");
}

TEST(Checkpoint, EveryTruncationIsAnError) {
  const Job job = TreasureJob("noise", 0.5, 5, 2, 20, 5);
  const std::vector<uint8_t> rec = RecordOf(job, 12);
  for (size_t len = 0; len < rec.size(); ++len) {
    std::vector<uint8_t> cut(rec.begin(),
                             rec.begin() + len);  // its own allocation: ASan sees overreads
    auto c = DecodeCheckpoint(cut.data(), cut.size(), job);
    ASSERT_FALSE(c.ok()) << len;
    ASSERT_EQ(c.status().code(), Status::Code::kCorruption) << len << " " << c.status().message();
  }
  EXPECT_FALSE(PeekCheckpoint(nullptr, 0).ok());
}

TEST(Checkpoint, EveryFlippedByteIsAnError) {
  const Job job = TreasureJob("hole", 0.5, 1, 4, 20);
  const std::vector<uint8_t> rec = RecordOf(job, 9);
  for (size_t i = 0; i < rec.size(); ++i) {
    std::vector<uint8_t> bad = rec;
    bad[i] ^= 0x5a;
    auto c = DecodeCheckpoint(bad, job);
    ASSERT_FALSE(c.ok()) << "byte " << i;
  }
}

// With the checksum fixed after the flip, the structural checks alone stand between a
// damaged record and the runner: each mutant is refused by the decoder or by the runner's
// restore, or (a changed random state, Q or count that still fits) runs to the end; none
// crashes or reads out of bounds (the ASan/UBSan build runs this too).
TEST(Checkpoint, FlipsBehindAValidChecksumAreRefusedOrRunCleanly) {
  // Short episodes (max_steps 20): the ~20 000 runnable mutants run fast.
  auto made = MakeJob(TreasureHuntSchema(),
                      {{"lambda", 0.5},
                       {"init", int64_t{5}},
                       {"variant", std::string("noise")},
                       {"max_steps", int64_t{20}},
                       {"eval_every", int64_t{10}},
                       {"eval_episodes", int64_t{1}}},
                      6, 10);
  ASSERT_TRUE(made.ok()) << made.status().message();
  const Job& job = *made;
  const std::vector<uint8_t> rec = RecordOf(job, 9);
  // The four random streams' words (312 × 8 bytes each, any value valid) lie between the
  // header (magic … the 9 recent returns, the two dimensions) and the learner; of those
  // every 16th byte is enough.
  const size_t rng_begin = 8 + 4 + 4 + 16 + 2 + 13 + 4 * 8 + 1 + 9 * 8 + 2;
  const size_t rng_end = rng_begin + 4 * (312 * 8 + 2);
  int decode_refused = 0, restore_refused = 0, ran = 0;
  for (size_t i = 0; i + 8 < rec.size(); i += (i >= rng_begin && i + 16 < rng_end) ? 16 : 1) {
    for (uint8_t mask : {uint8_t{0x01}, uint8_t{0xff}}) {
      std::vector<uint8_t> bad = rec;
      bad[i] ^= mask;
      FixChecksum(&bad);
      auto c = DecodeCheckpoint(bad, job);
      if (!c.ok()) {
        ++decode_refused;
        continue;
      }
      RunJobOptions opt;
      opt.resume = &*c;
      int64_t rows = 0;
      auto s = RunJob(
          job, [&](const EpisodeStats&) { ++rows; }, opt);
      if (!s.ok()) {
        ++restore_refused;
        EXPECT_EQ(rows, 0);  // refused before any row
        EXPECT_EQ(s.status().code(), Status::Code::kCorruption) << s.status().message();
      } else {
        ++ran;
        EXPECT_EQ(s->episodes, job.episodes);
      }
    }
  }
  EXPECT_GT(decode_refused, 0);
  EXPECT_GT(restore_refused, 0);  // e.g. A0 or an init state changed
  EXPECT_GT(ran, 0);              // e.g. a random stream's word changed
  std::printf("%d refused by the decoder, %d by the restore, %d ran\n", decode_refused,
              restore_refused, ran);
}

TEST(Checkpoint, OtherVersionIsRefusedNamingIt) {
  const Job job = TreasureJob("plain", 0.5, 1, 1, 10);
  std::vector<uint8_t> rec = RecordOf(job, 5);
  rec[8] = 2;  // version 2, checksum fixed: a sound record of a later format
  FixChecksum(&rec);
  auto c = DecodeCheckpoint(rec, job);
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.status().code(), Status::Code::kInvalidArgument);
  EXPECT_NE(c.status().message().find("format version 2"), std::string::npos)
      << c.status().message();
  rec[8] = 2;  // with a stale checksum the version is still what the error names
  EXPECT_NE(DecodeCheckpoint(rec, job).status().message().find("version 2"), std::string::npos);
}

TEST(Checkpoint, OtherJobIsRefusedNamingBothIds) {
  const Job job = TreasureJob("plain", 0.5, 1, 1, 10);
  const std::vector<uint8_t> rec = RecordOf(job, 5);
  for (const Job& other : {TreasureJob("plain", 0.5, 1, 2, 10),    // another seed
                           TreasureJob("plain", 0.25, 1, 1, 10),   // another λ
                           TreasureJob("plain", 0.5, 1, 1, 11),    // other episodes
                           testing::RoomJob(0.5, 1, 1, 10, 0)}) {  // another task
    auto c = DecodeCheckpoint(rec, other);
    ASSERT_FALSE(c.ok());
    EXPECT_EQ(c.status().code(), Status::Code::kInvalidArgument);
    EXPECT_NE(c.status().message().find(JobId(job)), std::string::npos);
    EXPECT_NE(c.status().message().find(JobId(other)), std::string::npos);
  }
  // A Checkpoint of another job handed straight to RunJob is refused too.
  auto c = DecodeCheckpoint(rec, job);
  ASSERT_TRUE(c.ok());
  RunJobOptions opt;
  opt.resume = &*c;
  EXPECT_FALSE(RunJob(
                   TreasureJob("plain", 0.5, 1, 2, 10), [](const EpisodeStats&) {}, opt)
                   .ok());
}

TEST(Checkpoint, ForeignBytesAreRefused) {
  const Job job = TreasureJob("plain", 0.5, 1, 1, 10);
  const std::string text = "episode,train_return,test_return,steps,n_states,n_actions\n";
  auto c = DecodeCheckpoint(reinterpret_cast<const uint8_t*>(text.data()), text.size(), job);
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.status().code(), Status::Code::kCorruption);
  EXPECT_NE(c.status().message().find("magic"), std::string::npos);
  std::vector<uint8_t> empty;
  EXPECT_FALSE(DecodeCheckpoint(empty, job).ok());
}

TEST(Checkpoint, StructuralChecksNameTheField) {
  const Job job = TreasureJob("plain", 0.5, 1, 1, 10);
  const std::vector<uint8_t> rec = RecordOf(job, 5);
  // next_episode (bytes 8+4+4+16+2+13 = 47 .. 54 after episodes) beyond the job's end.
  const size_t next_at = 8 + 4 + 4 + 16 + 2 + std::string("treasure_hunt").size() + 8;
  std::vector<uint8_t> bad = rec;
  bad[next_at] = 11;
  FixChecksum(&bad);
  auto c = DecodeCheckpoint(bad, job);
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.status().message().find("next episode"), std::string::npos) << c.status().message();
  // total steps (after next episode and the digest) raised by one: Σ n(s) no longer fits.
  bad = rec;
  bad[next_at + 16] ^= 1;
  FixChecksum(&bad);
  c = DecodeCheckpoint(bad, job);
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.status().message().find("n(s)"), std::string::npos) << c.status().message();
}

TEST(RngState, ContinuesTheStreamExactlyAtEveryIndex) {
  Rng a(12345);
  for (int n = 0; n < 700; ++n) {  // indices 0..312 across two twists
    const RngState st = a.state();
    ASSERT_LE(st.index, RngState::kWords);
    auto b = Rng::FromState(st);
    ASSERT_TRUE(b.ok());
    Rng copy = a;
    for (int k = 0; k < 5; ++k) ASSERT_EQ(b.value().NextU64(), copy.NextU64()) << n;
    a.NextU64();
  }
  RngState bad = a.state();
  bad.index = 313;
  EXPECT_EQ(Rng::FromState(bad).status().code(), Status::Code::kCorruption);
}

}  // namespace
}  // namespace dpw
