// Q-learning with double progressive widening: the paper's Algorithm 2 (DESIGN §3).
// Pure: knows no environment and no DDS; observations and actions are points of boxes.
#pragma once

#include <cstdint>
#include <vector>

#include "common/learner_params.h"
#include "common/rng.h"
#include "common/box.h"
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
    if (action_schedule_.Exceeds(node.visits, node.q.size())) {
      const uint64_t k = action_schedule_.Width(node.visits);
      while (node.q.size() < k) AppendAction(&node, Draw(act_box_));
    }
    const uint32_t a = Greedy(node, rng_);
    node.pair_visits[a] += 1;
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
      Node& node = nodes_[s];
      const uint64_t m =
          p_.state_rule == StateRule::kGlobal ? nodes_.size() : node.children[a];
      if (hit.d2 > 0.0 && state_schedule_.Exceeds(node.pair_visits[a], m)) {
        node.children[a] += 1;
        s_next = AddState(next);  // may reallocate nodes_: `node` is dead below
      }
    }
    const double target = terminal ? reward : reward + p_.gamma * MaxQ(nodes_[s_next]);
    double& q = nodes_[s].q[a];
    q += p_.alpha * (target - q);
    return s_next;
  }

  // Returns argmax_a Q(s, a) with ties broken by `tie_rng`, changing nothing (evaluation).
  uint32_t GreedyAction(uint32_t s, Rng& tie_rng) const { return Greedy(nodes_[s], tie_rng); }

  // Appends state `o` with a copy of A0, Q = q_init and zero counts; returns its index.
  uint32_t AddState(const Obs& o) {
    Node node;
    for (const auto& a : a0_) AppendAction(&node, a);
    nodes_.push_back(std::move(node));
    return states_index_.Add(o);
  }

  // Returns the value of action a of state s.
  const Action& action(uint32_t s, uint32_t a) const { return nodes_[s].actions[a]; }
  // Returns Q(s, a).
  double q(uint32_t s, uint32_t a) const { return nodes_[s].q[a]; }
  // Returns n(s).
  uint64_t visits(uint32_t s) const { return nodes_[s].visits; }
  // Returns n(s, a).
  uint64_t visits(uint32_t s, uint32_t a) const { return nodes_[s].pair_visits[a]; }
  // Returns the number of states added from (s, a).
  uint64_t children(uint32_t s, uint32_t a) const { return nodes_[s].children[a]; }
  // Returns |A(s)|.
  size_t num_actions(uint32_t s) const { return nodes_[s].q.size(); }
  // Returns state s's point.
  const Obs& state(uint32_t s) const { return states_index_.point(s); }
  // Returns |S|.
  size_t num_states() const { return nodes_.size(); }
  // Returns Σ_s |A(s)|.
  size_t total_actions() const { return total_actions_; }
  // Returns the parameters.
  const LearnerParams& params() const { return p_; }

 private:
  struct Node {
    std::vector<Action> actions;
    std::vector<double> q;
    std::vector<uint64_t> pair_visits;  // n(s, a)
    std::vector<uint64_t> children;     // states added from (s, a)
    uint64_t visits = 0;                // n(s)
  };

  template <int D>
  Vec<D> Draw(const Box<D>& box) {
    Vec<D> v;
    for (int d = 0; d < D; ++d) v[d] = rng_.Uniform(box.lo[d], box.hi[d]);
    return v;
  }

  void AppendAction(Node* node, const Action& a) {
    node->actions.push_back(a);
    node->q.push_back(p_.q_init);
    node->pair_visits.push_back(0);
    node->children.push_back(0);
    ++total_actions_;
  }

  static double MaxQ(const Node& node) {
    const double* q = node.q.data();
    const size_t k = node.q.size();
    double best = q[0];
    for (size_t i = 1; i < k; ++i) best = q[i] > best ? q[i] : best;
    return best;
  }

  // Eq. 2: the greedy action; among equal maxima the r-th, r uniform from `rng`.
  static uint32_t Greedy(const Node& node, Rng& rng) {
    const double* q = node.q.data();
    const size_t k = node.q.size();
    double best = q[0];
    uint32_t first = 0, ties = 1;
    for (size_t i = 1; i < k; ++i) {
      if (q[i] > best) {
        best = q[i];
        first = static_cast<uint32_t>(i);
        ties = 1;
      } else if (q[i] == best) {
        ++ties;
      }
    }
    if (ties == 1) return first;
    uint64_t r = rng.UniformIndex(ties);
    for (size_t i = first;; ++i) {
      if (q[i] == best && r-- == 0) return static_cast<uint32_t>(i);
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

}  // namespace dpw
