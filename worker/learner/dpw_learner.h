// Q-learning with double progressive widening: the paper's Algorithm 2 (docs/design.md §3).
// Pure: knows no environment and no DDS; observations and actions are points of boxes.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "common/learner_params.h"
#include "common/rng.h"
#include "common/box.h"
#include "common/status.h"
#include "worker/learner/learner_state.h"
#include "worker/learner/nearest_index.h"
#include "worker/learner/widening_schedule.h"

namespace dpw {

// The learner over observations in R^ObsDim and actions in R^ActDim. One step of
// Algorithm 2 is SelectAction (steps 1–3) then, once the env has answered, Learn
// (steps 4–7). No heap allocation per step beyond the amortised growth of S and A(s).
// Not thread-safe; one learner per job.
template <int ObsDim, int ActDim>
class DpwLearner {
 public:
  using Obs = Vec<ObsDim>;
  using Action = Vec<ActDim>;

  // Start of a run: draws `init` states from `obs_box` and `init` actions A0 from
  // `act_box` with `rng` (the learner stream, which the learner keeps); every state gets
  // A0 with Q = q_init and zero counts.
  DpwLearner(const LearnerParams& p, const Box<ObsDim>& obs_box, const Box<ActDim>& act_box,
             Rng rng)
      : p_(p),
        act_box_(act_box),
        rng_(std::move(rng)),
        states_index_(obs_box),
        state_schedule_(p.c, p.lambda),
        action_schedule_(p.c, p.lambda_action) {
    std::vector<Obs> init_states(static_cast<size_t>(p.init));
    for (auto& s : init_states) s = Draw(obs_box);
    a0_.resize(static_cast<size_t>(p.init));
    for (auto& a : a0_) a = Draw(act_box);
    for (const auto& s : init_states) AddState(s);
  }

  // Returns the explored state nearest to `o` (step 5's rule; used at episode start).
  uint32_t NearestState(const Obs& o) const { return states_index_.Nearest(o).index; }

  // Steps 1–3 in state s: n(s) += 1; widen A(s) to k = ceil(C · n(s)^λ') actions; pick
  // argmax_a Q(s, a) (ties uniformly at random); n(s, a) += 1. Returns the action index.
  uint32_t SelectAction(uint32_t s) {
    Node& node = nodes_[s];
    node.visits += 1;
    if (action_schedule_.Exceeds(node.visits, node.slots.size())) {
      const uint64_t k = action_schedule_.Width(node.visits);
      while (node.slots.size() < k) AppendAction(&node, Draw(act_box_));
    }
    const uint32_t a = Greedy(node, rng_);
    node.slots[a].visits += 1;
    return a;
  }

  // Steps 4–7 after taking action a in state s and observing (next, reward, terminal):
  // add `next` to S if ceil(C · n(s,a)^λ) > m and next ∉ S; s' = the nearest state;
  // Q(s,a) += α (target − Q(s,a)) with target = r if terminal else r + γ max Q(s', ·).
  // Returns s'.
  uint32_t Learn(uint32_t s, uint32_t a, const Obs& next, double reward, bool terminal) {
    const auto hit = states_index_.Nearest(next);
    uint32_t s_next = hit.index;
    {
      Slot& slot = nodes_[s].slots[a];
      const uint64_t m = p_.state_rule == StateRule::kGlobal ? nodes_.size() : slot.children;
      if (hit.d2 > 0.0 && state_schedule_.Exceeds(slot.visits, m)) {
        slot.children += 1;
        s_next = AddState(next);  // may reallocate nodes_: `slot` is dead below
      }
    }
    const double target = terminal ? reward : reward + p_.gamma * MaxQ(nodes_[s_next]);
    Node& node = nodes_[s];
    const double q = node.slots[a].q;
    SetQ(&node, a, q + p_.alpha * (target - q));
    return s_next;
  }

  // Returns argmax_a Q(s, a) with ties broken by `tie_rng`, changing nothing (evaluation).
  uint32_t GreedyAction(uint32_t s, Rng& tie_rng) const { return Greedy(nodes_[s], tie_rng); }

  // Appends state `o` with a copy of A0, Q = q_init and zero counts; returns its index.
  uint32_t AddState(const Obs& o) {
    Node node;
    node.slots.reserve(a0_.size());
    for (const auto& a : a0_) AppendAction(&node, a);
    nodes_.push_back(std::move(node));
    return states_index_.Add(o);
  }

  // Returns the value of action a of state s.
  const Action& action(uint32_t s, uint32_t a) const { return nodes_[s].slots[a].action; }
  // Returns Q(s, a).
  double q(uint32_t s, uint32_t a) const { return nodes_[s].slots[a].q; }
  // Returns n(s).
  uint64_t visits(uint32_t s) const { return nodes_[s].visits; }
  // Returns n(s, a).
  uint64_t visits(uint32_t s, uint32_t a) const { return nodes_[s].slots[a].visits; }
  // Returns the number of states added from (s, a).
  uint64_t children(uint32_t s, uint32_t a) const { return nodes_[s].slots[a].children; }
  // Returns |A(s)|.
  size_t num_actions(uint32_t s) const { return nodes_[s].slots.size(); }
  // Returns state s's point.
  const Obs& state(uint32_t s) const { return states_index_.point(s); }
  // Returns |S|.
  size_t num_states() const { return nodes_.size(); }
  // Returns Σ_s |A(s)|.
  size_t total_actions() const { return total_actions_; }
  // Returns the parameters.
  const LearnerParams& params() const { return p_; }

  // Writes the learner's complete state into *out (checkpoints; not on the step path).
  void SaveTo(LearnerState* out) const;
  // Replaces this learner's state by `st`. Requires a learner just constructed for the
  // same job: its init states and A0 (drawn from the job's seed) must equal the record's,
  // every other action must lie in the action box and the arrays must fit together;
  // otherwise returns a Corruption error and leaves the learner unusable. The spatial
  // index is rebuilt by adding the points in their original order, which reproduces the
  // original index exactly (so every nearest-neighbour answer, ties included); the
  // per-state max-Q caches start stale (a rescan gives what the cache held).
  Status RestoreFrom(const LearnerState& st);

 private:
  // Everything of one (s, a), contiguous with the state's other actions.
  struct Slot {
    double q;
    uint64_t visits;    // n(s, a)
    uint64_t children;  // states added from (s, a)
    Action action;
  };
  // The maximum of Q(s, ·), its lowest index and how many actions attain it: a cache,
  // exactly what a scan would give while valid (ties > 0).
  struct MaxScan {
    double max = 0.0;
    uint32_t first = 0;
    uint32_t ties = 0;  // 0: stale
    bool valid() const { return ties > 0; }
  };
  // One state: 48 bytes, so that the per-step header reads stay within one cache line.
  struct Node {
    std::vector<Slot> slots;  // A(s) by action index
    uint64_t visits = 0;      // n(s)
    MaxScan scan;
  };

  template <int D>
  Vec<D> Draw(const Box<D>& box) {
    Vec<D> v;
    for (int d = 0; d < D; ++d) v[d] = rng_.Uniform(box.lo[d], box.hi[d]);
    return v;
  }

  void AppendAction(Node* node, const Action& a) {
    const uint32_t index = static_cast<uint32_t>(node->slots.size());
    node->slots.push_back(Slot{p_.q_init, 0, 0, a});
    ++total_actions_;
    MaxScan& c = node->scan;
    if (!c.valid()) return;
    if (p_.q_init > c.max) {
      c = {p_.q_init, index, 1};
    } else if (p_.q_init == c.max) {
      ++c.ties;
    }
  }

  // Sets Q(s, a) = value, keeping the node's cached scan exact where that is cheap.
  static void SetQ(Node* node, uint32_t a, double value) {
    double& q = node->slots[a].q;
    const double old = q;
    q = value;
    MaxScan& c = node->scan;
    if (!c.valid()) return;
    if (value > c.max) {
      c = {value, a, 1};
    } else if (old == c.max) {
      if (value < c.max) c.ties = 0;  // a maximum fell: rescan when next needed
    } else if (value == c.max) {
      ++c.ties;
      c.first = a < c.first ? a : c.first;
    }
  }

  // Returns the node's scan, computing it (one pass) if the cache is stale.
  static const MaxScan& Scan(const Node& node) {
    MaxScan& c = const_cast<MaxScan&>(node.scan);  // a cache: logically const
    if (c.valid()) return c;
    const Slot* slot = node.slots.data();
    const uint32_t k = static_cast<uint32_t>(node.slots.size());
    double best = slot[0].q;
    uint32_t first = 0, ties = 1;
    for (uint32_t i = 1; i < k; ++i) {
      const double v = slot[i].q;
      if (v > best) {
        best = v;
        first = i;
        ties = 1;
      } else {
        ties += v == best;
      }
    }
    c = {best, first, ties};
    return c;
  }

  static double MaxQ(const Node& node) { return Scan(node).max; }

  // Eq. 2: the greedy action; among the equal maxima the r-th, r uniform from `rng`
  // (drawn only when there is a tie).
  static uint32_t Greedy(const Node& node, Rng& rng) {
    const MaxScan& c = Scan(node);
    if (c.ties == 1) return c.first;
    const Slot* slot = node.slots.data();
    uint64_t r = rng.UniformIndex(c.ties);
    for (uint32_t i = c.first;; ++i) {
      if (slot[i].q == c.max && r-- == 0) return i;
    }
  }

  LearnerParams p_;
  Box<ActDim> act_box_;
  Rng rng_;
  std::vector<Action> a0_;
  std::vector<Node> nodes_;
  NearestIndex<ObsDim> states_index_;
  WideningSchedule state_schedule_;
  WideningSchedule action_schedule_;
  size_t total_actions_ = 0;
};

template <int ObsDim, int ActDim>
void DpwLearner<ObsDim, ActDim>::SaveTo(LearnerState* out) const {
  LearnerState& st = *out;
  st = LearnerState{};
  st.obs_dim = ObsDim;
  st.act_dim = ActDim;
  st.rng = rng_.state();
  for (const Action& a : a0_) st.a0.insert(st.a0.end(), a.begin(), a.end());
  const size_t n = nodes_.size();
  st.points.reserve(n * ObsDim);
  st.state_visits.reserve(n);
  st.num_actions.reserve(n);
  st.slots.reserve(total_actions_);
  st.widened.reserve((total_actions_ - n * a0_.size()) * ActDim);
  for (size_t s = 0; s < n; ++s) {
    const Obs& p = states_index_.point(s);
    st.points.insert(st.points.end(), p.begin(), p.end());
    const Node& node = nodes_[s];
    st.state_visits.push_back(node.visits);
    st.num_actions.push_back(static_cast<uint32_t>(node.slots.size()));
    for (size_t a = 0; a < node.slots.size(); ++a) {
      const Slot& slot = node.slots[a];
      st.slots.push_back({slot.q, slot.visits, slot.children});
      if (a >= a0_.size())
        st.widened.insert(st.widened.end(), slot.action.begin(), slot.action.end());
    }
  }
}

template <int ObsDim, int ActDim>
Status DpwLearner<ObsDim, ActDim>::RestoreFrom(const LearnerState& st) {
  auto bad = [](const std::string& what) { return Status::Corruption("learner state: " + what); };
  const size_t k0 = a0_.size();
  const size_t n = st.num_states();
  if (st.obs_dim != ObsDim || st.act_dim != ActDim) return bad("dimensions do not match the task");
  if (st.a0.size() != k0 * ActDim) return bad("|A0| does not match init");
  if (std::memcmp(st.a0.data(), a0_.data(), st.a0.size() * sizeof(double)) != 0)
    return bad("A0 differs from this job's (another seed or parameters)");
  if (n < nodes_.size() || st.points.size() != n * ObsDim || st.num_actions.size() != n)
    return bad("the state arrays do not fit together");
  for (size_t s = 0; s < nodes_.size(); ++s) {
    if (std::memcmp(&st.points[s * ObsDim], states_index_.point(s).data(), sizeof(Obs)) != 0)
      return bad("the init states differ from this job's (another seed or parameters)");
  }
  size_t total = 0, widened = 0;
  for (uint32_t k : st.num_actions) {
    if (k < k0) return bad("a state has fewer actions than A0");
    total += k;
    widened += k - k0;
  }
  if (st.slots.size() != total || st.widened.size() != widened * ActDim)
    return bad("the action arrays do not fit together");
  for (size_t i = 0; i < st.widened.size(); ++i) {
    const int d = static_cast<int>(i % ActDim);
    const double v = st.widened[i];
    if (!(v >= act_box_.lo[d] && v <= act_box_.hi[d]))
      return bad("an action lies outside the action box");
  }
  auto restored = Rng::FromState(st.rng);
  if (!restored.ok()) return restored.status();
  rng_ = std::move(restored).value();
  // The init states are already in the index (the constructor added them in this order).
  for (size_t s = states_index_.size(); s < n; ++s) {
    Obs p;
    std::memcpy(p.data(), &st.points[s * ObsDim], sizeof(Obs));
    states_index_.Add(p);
  }
  nodes_.resize(n);
  total_actions_ = total;
  size_t slot_i = 0, wide_i = 0;
  for (size_t s = 0; s < n; ++s) {
    Node& node = nodes_[s];
    node.visits = st.state_visits[s];
    node.scan = MaxScan{};
    node.slots.clear();
    node.slots.reserve(st.num_actions[s]);
    for (uint32_t a = 0; a < st.num_actions[s]; ++a, ++slot_i) {
      const LearnerState::Slot& in = st.slots[slot_i];
      Action value;
      if (a < k0) {
        value = a0_[a];
      } else {
        std::memcpy(value.data(), &st.widened[wide_i], sizeof(Action));
        wide_i += ActDim;
      }
      node.slots.push_back(Slot{in.q, in.visits, in.children, value});
    }
  }
  return Status::Ok();
}

}  // namespace dpw
