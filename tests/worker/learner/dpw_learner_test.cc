// Every rule of docs/design.md §3 on hand-checkable cases.
#include "worker/learner/dpw_learner.h"

#include <gtest/gtest.h>

#include <cmath>

namespace dpw {
namespace {

using Learner = DpwLearner<2, 1>;
const Box<2> kObsBox{{0, 0}, {10, 10}};
const Box<1> kActBox{{0}, {6.283185307179586}};

LearnerParams Params(double lambda, double lambda_action, int64_t init, double c = 1.0) {
  LearnerParams p;
  p.lambda = lambda;
  p.lambda_action = lambda_action;
  p.init = init;
  p.c = c;
  return p;
}

// A fresh far-away observation each call: never already in S.
Vec<2> FreshObs(int i) { return {0.001 * (i + 1), 9.0}; }

TEST(DpwLearner, StartDrawsInitStatesAndSharedInitActions) {
  Learner l(Params(0.5, 0.5, 5), kObsBox, kActBox, Rng(1));
  ASSERT_EQ(l.num_states(), 5u);
  EXPECT_EQ(l.total_actions(), 25u);
  for (uint32_t s = 0; s < 5; ++s) {
    const auto& p = l.state(s);
    EXPECT_GE(p[0], 0.0);
    EXPECT_LE(p[0], 10.0);
    ASSERT_EQ(l.num_actions(s), 5u);
    for (uint32_t a = 0; a < 5; ++a) {
      EXPECT_EQ(l.action(s, a), l.action(0, a));  // A(s) = a copy of A0
      EXPECT_EQ(l.q(s, a), 0.0);
      EXPECT_EQ(l.visits(s, a), 0u);
    }
    EXPECT_EQ(l.visits(s), 0u);
  }
  EXPECT_NE(l.action(0, 0), l.action(0, 1));
}

TEST(DpwLearner, QInitIsTheQOfEveryNewPair) {
  LearnerParams p = Params(0, 0.5, 2);
  p.q_init = 7.5;
  Learner l(p, kObsBox, kActBox, Rng(1));
  for (int i = 0; i < 30; ++i) l.SelectAction(0);
  for (uint32_t a = 0; a < l.num_actions(0); ++a) EXPECT_EQ(l.q(0, a), 7.5);
}

TEST(DpwLearner, ActionWideningIsCeilCNPowLambdaActionKeepingInit) {
  for (int64_t init : {1, 5}) {
    Learner l(Params(0.0, 0.5, init), kObsBox, kActBox, Rng(2));
    const auto a0 = l.action(0, 0);
    for (uint64_t n = 1; n <= 400; ++n) {
      const uint32_t a = l.SelectAction(0);
      ASSERT_LT(a, l.num_actions(0));
      const size_t k = static_cast<size_t>(std::ceil(std::sqrt(static_cast<double>(n))));
      ASSERT_EQ(l.num_actions(0), std::max<size_t>(k, static_cast<size_t>(init))) << n;
      ASSERT_EQ(l.visits(0), n);
    }
    EXPECT_EQ(l.action(0, 0), a0);  // the init actions are always kept
    EXPECT_EQ(l.num_actions(0), 20u);  // ceil(sqrt(400))
    if (init > 1) {
      EXPECT_EQ(l.num_actions(1), static_cast<size_t>(init));  // an unvisited state
    }
  }
}

TEST(DpwLearner, ActionWideningWithConstantC) {
  // λ' = 0: k = ceil(C) for every n; C = 2.5 gives 3 actions from the first visit.
  Learner l(Params(0.0, 0.0, 1, 2.5), kObsBox, kActBox, Rng(3));
  l.SelectAction(0);
  EXPECT_EQ(l.num_actions(0), 3u);
  for (int i = 0; i < 1000; ++i) l.SelectAction(0);
  EXPECT_EQ(l.num_actions(0), 3u);
}

TEST(DpwLearner, LambdaZeroAddsNothing) {
  for (int64_t init : {1, 5}) {
    Learner l(Params(0.0, 0.0, init), kObsBox, kActBox, Rng(4));
    uint32_t s = 0;
    for (int i = 0; i < 5000; ++i) {
      const uint32_t a = l.SelectAction(s);
      s = l.Learn(s, a, FreshObs(i), -1.0, false);
    }
    EXPECT_EQ(l.num_states(), static_cast<size_t>(init));
    EXPECT_EQ(l.total_actions(), static_cast<size_t>(init * init));
  }
}

TEST(DpwLearner, GlobalStateWideningHandChecked) {
  // λ = 0.5, C = 1, one action: add when ceil(sqrt(n(s,a))) > |S|.
  Learner l(Params(0.5, 0.0, 1), kObsBox, kActBox, Rng(5));
  const size_t want[] = {1, 2, 2, 2, 3, 3, 3, 3, 3, 4, 4, 4, 4, 4, 4, 4, 5};
  for (int n = 1; n <= 17; ++n) {
    const uint32_t a = l.SelectAction(0);
    ASSERT_EQ(a, 0u);
    const size_t before = l.num_states();
    const uint32_t s_next = l.Learn(0, a, FreshObs(n), -1.0, false);
    ASSERT_EQ(l.num_states(), want[n - 1]) << "n(s,a) = " << n;
    if (l.num_states() > before) {
      EXPECT_EQ(s_next, before);  // s' is the state just added
      EXPECT_EQ(l.state(s_next), FreshObs(n));
      EXPECT_EQ(l.num_actions(s_next), 1u);
      EXPECT_EQ(l.action(s_next, 0), l.action(0, 0));
    }
  }
}

TEST(DpwLearner, ObservationAlreadyInSIsNotAdded) {
  Learner l(Params(0.5, 0.0, 1), kObsBox, kActBox, Rng(6));
  const Vec<2> same = l.state(0);
  for (int n = 0; n < 200; ++n) {
    const uint32_t a = l.SelectAction(0);
    EXPECT_EQ(l.Learn(0, a, same, -1.0, false), 0u);
  }
  EXPECT_EQ(l.num_states(), 1u);
}

TEST(DpwLearner, PerPairStateWideningCountsChildrenOfThePair) {
  LearnerParams p = Params(0.5, 0.0, 1);
  p.state_rule = StateRule::kPerPair;
  Learner l(p, kObsBox, kActBox, Rng(7));
  // add when ceil(sqrt(n(s,a))) > children(s,a)
  const size_t want[] = {2, 3, 3, 3, 4, 4, 4, 4, 4, 5};
  for (int n = 1; n <= 10; ++n) {
    const uint32_t a = l.SelectAction(0);
    l.Learn(0, a, FreshObs(n), -1.0, false);
    ASSERT_EQ(l.num_states(), want[n - 1]) << n;
    EXPECT_EQ(l.children(0, a), want[n - 1] - 1);
  }
}

TEST(DpwLearner, LambdaZeroWithCAboveSizeFillsUpToCeilC) {
  // λ = 0, C = 3 > |S| = 1: ceil(3) > |S| adds until |S| = 3, then never again.
  Learner l(Params(0.0, 0.0, 1, 3.0), kObsBox, kActBox, Rng(8));
  for (int i = 0; i < 100; ++i) {
    const uint32_t a = l.SelectAction(0);
    l.Learn(0, a, FreshObs(i), -1.0, false);
  }
  EXPECT_EQ(l.num_states(), 3u);
}

TEST(DpwLearner, GreedyPicksTheLargestQ) {
  LearnerParams p = Params(0.0, 0.0, 3);
  p.alpha = 1.0;  // Q = r after a terminal update
  Learner l(p, kObsBox, kActBox, Rng(9));
  const Vec<2> here = l.state(0);
  const uint32_t s = l.NearestState(here);
  // Each action once (untried ones tie at q_init = 0, above the negative rewards).
  std::vector<bool> seen(3, false);
  for (int i = 0; i < 3; ++i) {
    const uint32_t a = l.SelectAction(s);
    ASSERT_FALSE(seen[a]);
    seen[a] = true;
    l.Learn(s, a, here, -(1.0 + a), true);
    EXPECT_EQ(l.q(s, a), -(1.0 + a));
  }
  for (int i = 0; i < 50; ++i) {
    const uint32_t a = l.SelectAction(s);
    EXPECT_EQ(a, 0u);
    l.Learn(s, a, here, -1.0, true);
  }
}

TEST(DpwLearner, TiesAreBrokenUniformlyAmongMaximaOnly) {
  LearnerParams p = Params(0.0, 0.0, 4);
  p.alpha = 1.0;
  Learner l(p, kObsBox, kActBox, Rng(10));
  const uint32_t s = 0;
  const uint32_t low = l.SelectAction(s);
  l.Learn(s, low, l.state(s), -5.0, true);  // one action below the others
  std::vector<int> count(4, 0);
  const int n = 30000;
  for (int i = 0; i < n; ++i) ++count[l.SelectAction(s)];
  EXPECT_EQ(count[low], 0);
  for (uint32_t a = 0; a < 4; ++a)
    if (a != low) {
      EXPECT_NEAR(count[a], n / 3.0, 5 * std::sqrt(n * (1 / 3.0) * (2 / 3.0)));
    }
}

TEST(DpwLearner, TieBreaksComeFromTheLearnerStream) {
  Learner a(Params(0.0, 0.0, 6), kObsBox, kActBox, Rng(11));
  Learner b(Params(0.0, 0.0, 6), kObsBox, kActBox, Rng(11));
  Learner c(Params(0.0, 0.0, 6), kObsBox, kActBox, Rng(12));
  int differ = 0;
  for (int i = 0; i < 100; ++i) {
    const uint32_t x = a.SelectAction(0);
    EXPECT_EQ(x, b.SelectAction(0));
    differ += x != c.SelectAction(0);
  }
  EXPECT_GT(differ, 0);
}

TEST(DpwLearner, GreedyActionChangesNothing) {
  Learner l(Params(0.5, 0.5, 3), kObsBox, kActBox, Rng(13));
  Rng tie(1);
  for (int i = 0; i < 100; ++i) l.GreedyAction(0, tie);
  EXPECT_EQ(l.visits(0), 0u);
  EXPECT_EQ(l.num_actions(0), 3u);
  EXPECT_EQ(l.num_states(), 3u);
}

TEST(DpwLearner, UpdateIsEquation3TerminalAndBootstrapped) {
  LearnerParams p = Params(0.0, 0.0, 1);
  p.alpha = 0.5;
  p.gamma = 0.5;
  Learner l(p, kObsBox, kActBox, Rng(14));
  const Vec<2> far{9.5, 9.5};
  const uint32_t s1 = l.AddState(far);
  ASSERT_EQ(s1, 1u);
  // Q(s1, 0) = 0 + 0.5 (4 - 0) = 2 (terminal: target = r).
  uint32_t a = l.SelectAction(s1);
  EXPECT_EQ(l.Learn(s1, a, far, 4.0, true), s1);
  EXPECT_EQ(l.q(s1, 0), 2.0);
  // From s0 to s1, not terminal: target = 1 + 0.5 · max Q(s1, ·) = 2; Q = 0 + 0.5 · 2 = 1.
  const uint32_t s0 = 0;
  a = l.SelectAction(s0);
  EXPECT_EQ(l.Learn(s0, a, far, 1.0, false), s1);
  EXPECT_EQ(l.q(s0, 0), 1.0);
  // Terminal from s0: target = r = 3; Q = 1 + 0.5 (3 - 1) = 2 (s1's value is ignored).
  a = l.SelectAction(s0);
  l.Learn(s0, a, far, 3.0, true);
  EXPECT_EQ(l.q(s0, 0), 2.0);
  EXPECT_EQ(l.visits(s0), 2u);
  EXPECT_EQ(l.visits(s0, 0), 2u);
}

TEST(DpwLearner, NextStateIsTheNearestExploredState) {
  Learner l(Params(0.0, 0.0, 1), kObsBox, kActBox, Rng(15));
  l.AddState({1, 1});
  l.AddState({8, 8});
  const uint32_t a = l.SelectAction(0);
  EXPECT_EQ(l.Learn(0, a, {7.5, 7.9}, 0.0, false), 2u);
  EXPECT_EQ(l.NearestState({1.2, 0.9}), 1u);
}

}  // namespace
}  // namespace dpw
