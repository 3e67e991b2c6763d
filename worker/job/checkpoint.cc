#include "worker/job/checkpoint.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "common/job_id.h"
#include "common/learner_params.h"
#include "envs/task_registry.h"
#include "worker/job/byte_codec.h"
#include "worker/learner/widening_schedule.h"

namespace dpw {
namespace {

constexpr size_t kChecksumBytes = 8;
constexpr size_t kMaxTask = 255;
constexpr int kIdBytes = 16;

Status Bad(const std::string& what) { return Status::Corruption("checkpoint: " + what); }

std::string ToHex(const uint8_t* b, size_t n) {
  static const char kDigits[] = "0123456789abcdef";
  std::string s;
  for (size_t i = 0; i < n; ++i) {
    s.push_back(kDigits[b[i] >> 4]);
    s.push_back(kDigits[b[i] & 15]);
  }
  return s;
}

// Returns the bytes of 32 hex digits (JobId's form); zeros for anything else.
std::vector<uint8_t> FromHex(const std::string& hex) {
  std::vector<uint8_t> out(kIdBytes, 0);
  if (hex.size() != 2 * kIdBytes) return out;
  auto nibble = [](char c) { return c <= '9' ? c - '0' : c - 'a' + 10; };
  for (int i = 0; i < kIdBytes; ++i)
    out[i] = static_cast<uint8_t>(nibble(hex[2 * i]) << 4 | nibble(hex[2 * i + 1]));
  return out;
}

// Returns the observation and action dimensions of `task`'s env (its registration), or
// false.
bool TaskDims(const std::string& task, int* obs, int* act) {
  const TaskRegistration* t = FindTaskRegistration(task);
  if (t == nullptr) return false;
  *obs = t->obs_dim;
  *act = t->act_dim;
  return true;
}

void WriteRng(ByteWriter& w, const RngState& s) {
  for (uint64_t word : s.words) w.U64(word);
  w.Fixed(s.index, 2);
}

void ReadRng(ByteReader& r, RngState* s) {
  for (auto& word : s->words) word = r.U64("rng state");
  s->index = static_cast<uint32_t>(r.Fixed(2, "rng index"));
  if (r.ok() && s->index > RngState::kWords) r.Fail("rng index > 312");
}

// Reads `n` doubles that must be finite, appending them to *out.
void ReadFinite(ByteReader& r, size_t n, const char* what, std::vector<double>* out) {
  for (size_t i = 0; i < n && r.ok(); ++i) {
    const double v = r.F64(what);
    if (r.ok() && !std::isfinite(v)) r.Fail(std::string("not finite: ") + what);
    out->push_back(v);
  }
}

// Checks the envelope (size, magic, version, checksum) and reads the header fields.
// Returns the reader positioned after next_episode, or an error.
Status ReadHeader(const uint8_t* data, size_t size, ByteReader* r, CheckpointHeader* h) {
  const size_t head = std::min(size, sizeof kCheckpointMagic);
  if (head > 0 && std::memcmp(data, kCheckpointMagic, head) != 0)
    return Bad("not a checkpoint record (bad magic)");
  if (size < sizeof kCheckpointMagic + 4)
    return Bad("truncated record (" + std::to_string(size) + " bytes)");
  char magic[sizeof kCheckpointMagic];
  r->Bytes(magic, sizeof magic, "magic");
  h->version = static_cast<uint32_t>(r->Fixed(4, "version"));
  if (h->version != kCheckpointVersion)
    return Status::InvalidArgument("checkpoint: format version " + std::to_string(h->version) +
                                   " is not supported (this build reads version " +
                                   std::to_string(kCheckpointVersion) + ")");
  if (size < sizeof kCheckpointMagic + 4 + kChecksumBytes) return Bad("truncated record");
  const size_t body = size - kChecksumBytes;
  ByteReader tail(data + body, kChecksumBytes);
  if (tail.U64("checksum") != CheckpointChecksum(data, body))
    return Bad("checksum mismatch (damaged or truncated record)");
  *r = ByteReader(data, body);
  r->Bytes(magic, sizeof magic, "magic");
  r->Fixed(4, "version");
  if (r->Fixed(4, "flags") != 0 && r->ok()) r->Fail("unknown flags");
  uint8_t id[kIdBytes];
  r->Bytes(id, sizeof id, "job id");
  const size_t task_len = r->Fixed(2, "task length");
  if (r->ok() && (task_len == 0 || task_len > kMaxTask)) r->Fail("bad task length");
  if (r->ok()) {
    h->task.resize(task_len);
    r->Bytes(h->task.data(), task_len, "task");
  }
  h->job_id = ToHex(id, sizeof id);
  h->episodes = static_cast<int64_t>(r->U64("episodes"));
  h->next_episode = static_cast<int64_t>(r->U64("next episode"));
  if (r->ok() && (h->episodes < 1 || h->episodes > kMaxEpisodes))
    r->Fail("episodes outside [1, 10^8]");
  if (r->ok() && (h->next_episode < 0 || h->next_episode > h->episodes))
    r->Fail("next episode outside [0, episodes]");
  if (!r->ok()) return Bad(r->error());
  return Status::Ok();
}

// Reads the digest, the total steps and the recent returns into *c (whose next_episode is
// set), checking them against the episodes and `max_steps`.
void ReadTotals(ByteReader& r, int64_t max_steps, Checkpoint* c) {
  c->digest_state = r.U64("digest");
  c->total_steps = static_cast<int64_t>(r.U64("total steps"));
  if (r.ok() && (c->total_steps < 0 || c->total_steps > c->next_episode * max_steps ||
                 c->total_steps < c->next_episode))
    r.Fail("total steps do not fit the episodes and max_steps");
  const size_t window = r.Fixed(1, "window size");
  if (r.ok() && static_cast<int64_t>(window) != std::min(kSummaryWindow, c->next_episode))
    r.Fail("window size is not min(20, next episode)");
  ReadFinite(r, r.ok() ? window : 0, "recent return", &c->recent_returns);
}

// Reads the learner's dimensions (which must be the task's) and the four random streams.
void ReadDimsAndStreams(ByteReader& r, int obs_dim, int act_dim, EpisodeLoopState* loop) {
  LearnerState& l = loop->learner;
  l.obs_dim = static_cast<int>(r.Fixed(1, "observation dimension"));
  l.act_dim = static_cast<int>(r.Fixed(1, "action dimension"));
  if (r.ok() && (l.obs_dim != obs_dim || l.act_dim != act_dim))
    r.Fail("dimensions do not match the task");
  ReadRng(r, &l.rng);
  ReadRng(r, &loop->dynamics);
  ReadRng(r, &loop->placement);
  ReadRng(r, &loop->evaluation);
}

// What a state's counts must fit while reading the states.
struct StateCounts {
  uint64_t k0 = 0;            // |A0|
  uint64_t steps = 0;         // the total steps
  uint64_t visits_sum = 0;    // Σ n(s) so far
  uint64_t children_sum = 0;  // Σ children so far
};

// Reads one state (point, n(s), |A(s)|, its action slots) into *l, checking its counts
// against the widening rule and *counts (which it advances). Fails `r` on any misfit.
void ReadState(ByteReader& r, const WideningSchedule& widening, StateCounts* counts,
               LearnerState* l) {
  ReadFinite(r, l->obs_dim, "state point", &l->points);
  const uint64_t ns = r.Var("n(s)");
  const uint64_t k = r.Var("|A(s)|");
  if (!r.ok()) return;
  if (ns > counts->steps - counts->visits_sum) return r.Fail("Σ n(s) exceeds the total steps");
  counts->visits_sum += ns;
  const uint64_t k0 = counts->k0;
  const uint64_t want_k = ns == 0 ? k0 : std::max<uint64_t>(k0, widening.Width(ns));
  if (k != want_k) return r.Fail("|A(s)| is not the widening rule's width at n(s)");
  if (k > r.remaining() / 10) return r.Fail("truncated: actions");
  l->state_visits.push_back(ns);
  l->num_actions.push_back(static_cast<uint32_t>(k));
  uint64_t nsa_sum = 0;
  for (uint64_t a = 0; a < k && r.ok(); ++a) {
    LearnerState::Slot slot;
    slot.q = r.F64("Q");
    slot.visits = r.Var("n(s,a)");
    slot.children = r.Var("children");
    if (!r.ok()) break;
    if (!std::isfinite(slot.q)) r.Fail("not finite: Q");
    if (slot.visits > ns - nsa_sum) r.Fail("Σ_a n(s,a) exceeds n(s)");
    if (slot.children > slot.visits) r.Fail("children exceed n(s,a)");
    if (!r.ok()) break;
    nsa_sum += slot.visits;
    counts->children_sum += slot.children;
    l->slots.push_back(slot);
    if (a >= k0) ReadFinite(r, l->act_dim, "action", &l->widened);
  }
  if (r.ok() && nsa_sum != ns) r.Fail("n(s) is not Σ_a n(s,a)");
}

// Reads A0 and every state into *l (dimensions set), checking the counts against the
// job's parameters `p` and the total steps.
void ReadStates(ByteReader& r, const LearnerParams& p, uint64_t steps, LearnerState* l) {
  const int obs_dim = l->obs_dim, act_dim = l->act_dim;
  const uint64_t k0 = r.Var("|A0|");
  if (r.ok() && k0 != static_cast<uint64_t>(p.init)) r.Fail("|A0| is not init");
  if (r.ok() && k0 * act_dim * 8 > r.remaining()) r.Fail("truncated: A0");
  ReadFinite(r, r.ok() ? k0 * act_dim : 0, "A0", &l->a0);
  const uint64_t n = r.Var("|S|");
  if (r.ok() && (n < k0 || n - k0 > steps)) r.Fail("|S| outside [init, init + total steps]");
  // Each state takes at least its point, two varints and |A0| slots of 10 bytes.
  const uint64_t min_state = obs_dim * 8 + 2 + k0 * 10;
  if (r.ok() && n > r.remaining() / min_state) r.Fail("truncated: states");
  if (r.ok()) {
    l->points.reserve(n * obs_dim);
    l->state_visits.reserve(n);
    l->num_actions.reserve(n);
  }
  const WideningSchedule widening(p.c, p.lambda_action);
  StateCounts counts;
  counts.k0 = k0;
  counts.steps = steps;
  for (uint64_t s = 0; s < n && r.ok(); ++s) ReadState(r, widening, &counts, l);
  if (r.ok() && counts.visits_sum != steps) r.Fail("Σ n(s) is not the total steps");
  if (r.ok() && counts.children_sum != n - k0) r.Fail("states added is not Σ children");
}

// Reads the env's state, the record's last field.
void ReadEnvState(ByteReader& r, EpisodeLoopState* loop) {
  const uint64_t env_len = r.Var("env state length");
  if (r.ok() && env_len > r.remaining()) r.Fail("truncated: env state");
  if (r.ok()) {
    loop->env.resize(env_len);
    r.Bytes(loop->env.data(), env_len, "env state");
  }
  if (r.ok() && r.remaining() != 0) r.Fail("trailing bytes");
}

}  // namespace

uint64_t CheckpointChecksum(const uint8_t* data, size_t size) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (size_t i = 0; i < size; ++i) {
    h ^= data[i];
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::vector<uint8_t> EncodeCheckpoint(const Checkpoint& c) {
  const LearnerState& l = c.loop.learner;
  std::vector<uint8_t> out;
  out.reserve(4 * (RngState::kWords * 8 + 2) + 128 + l.points.size() * 8 + l.slots.size() * 12 +
              l.widened.size() * 8 + c.loop.env.size());
  ByteWriter w(&out);
  w.Bytes(kCheckpointMagic, sizeof kCheckpointMagic);
  w.Fixed(kCheckpointVersion, 4);
  w.Fixed(0, 4);  // flags
  const std::vector<uint8_t> id = FromHex(c.job_id);
  w.Bytes(id.data(), id.size());
  w.Fixed(c.task.size(), 2);
  w.Bytes(c.task.data(), c.task.size());
  w.U64(static_cast<uint64_t>(c.episodes));
  w.U64(static_cast<uint64_t>(c.next_episode));
  w.U64(c.digest_state);
  w.U64(static_cast<uint64_t>(c.total_steps));
  w.Fixed(c.recent_returns.size(), 1);
  for (double v : c.recent_returns) w.F64(v);
  w.Fixed(static_cast<uint64_t>(l.obs_dim), 1);
  w.Fixed(static_cast<uint64_t>(l.act_dim), 1);
  WriteRng(w, l.rng);
  WriteRng(w, c.loop.dynamics);
  WriteRng(w, c.loop.placement);
  WriteRng(w, c.loop.evaluation);
  const size_t k0 = l.num_a0();
  w.Var(k0);
  for (double v : l.a0) w.F64(v);
  w.Var(l.num_states());
  size_t slot = 0, wide = 0;
  for (size_t s = 0; s < l.num_states(); ++s) {
    for (int d = 0; d < l.obs_dim; ++d) w.F64(l.points[s * l.obs_dim + d]);
    w.Var(l.state_visits[s]);
    w.Var(l.num_actions[s]);
    for (uint32_t a = 0; a < l.num_actions[s]; ++a, ++slot) {
      w.F64(l.slots[slot].q);
      w.Var(l.slots[slot].visits);
      w.Var(l.slots[slot].children);
      if (a >= k0)
        for (int d = 0; d < l.act_dim; ++d) w.F64(l.widened[wide++]);
    }
  }
  w.Var(c.loop.env.size());
  w.Bytes(c.loop.env.data(), c.loop.env.size());
  w.U64(CheckpointChecksum(out.data(), out.size()));
  return out;
}

StatusOr<CheckpointHeader> PeekCheckpoint(const uint8_t* data, size_t size) {
  ByteReader r(data, size);
  CheckpointHeader h;
  if (Status st = ReadHeader(data, size, &r, &h); !st.ok()) return st;
  return h;
}

StatusOr<Checkpoint> DecodeCheckpoint(const std::vector<uint8_t>& bytes, const Job& job) {
  return DecodeCheckpoint(bytes.data(), bytes.size(), job);
}

StatusOr<Checkpoint> DecodeCheckpoint(const uint8_t* data, size_t size, const Job& job) {
  ByteReader r(data, size);
  CheckpointHeader h;
  if (Status st = ReadHeader(data, size, &r, &h); !st.ok()) return st;
  const std::string want_id = JobId(job);
  if (h.task != job.task || h.job_id != want_id || h.episodes != job.episodes)
    return Status::InvalidArgument("checkpoint: the record is of job " + h.job_id + " (" + h.task +
                                   "), not of this job " + want_id + " (" + job.task + ")");
  int obs_dim = 0, act_dim = 0;
  if (!TaskDims(job.task, &obs_dim, &act_dim))
    return Status::InvalidArgument("checkpoint: unknown task '" + job.task + "'");
  const int64_t max_steps = job.params.Has("max_steps") ? job.params.Int("max_steps") : 0;

  Checkpoint c;
  c.task = h.task;
  c.job_id = h.job_id;
  c.episodes = h.episodes;
  c.next_episode = h.next_episode;
  ReadTotals(r, max_steps, &c);
  ReadDimsAndStreams(r, obs_dim, act_dim, &c.loop);
  ReadStates(r, LearnerParams::FromParamSet(job.params), static_cast<uint64_t>(c.total_steps),
             &c.loop.learner);
  ReadEnvState(r, &c.loop);
  if (!r.ok()) return Bad(r.error());
  return c;
}

}  // namespace dpw
