#include "common/param.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/job.h"
#include "common/learner_params.h"

namespace dpw {
namespace {

TaskSchema EmptyTask() { return TaskSchema{"t", "test", {}}; }

std::string ErrorOf(const std::map<std::string, ParamValue>& given, int64_t seed = 0,
                    int64_t episodes = 1) {
  auto job = MakeJob(EmptyTask(), given, seed, episodes);
  return job.ok() ? std::string("ok") : job.status().message();
}

TEST(ParamSet, DefaultsFilledAndLambdaActionFollowsLambda) {
  auto job = MakeJob(EmptyTask(), {{"lambda", 0.5}}, 0, 1);
  ASSERT_TRUE(job.ok()) << job.status().message();
  const LearnerParams p = LearnerParams::FromParamSet(job->params);
  EXPECT_EQ(p.lambda, 0.5);
  EXPECT_EQ(p.lambda_action, 0.5);
  EXPECT_EQ(p.c, 1.0);
  EXPECT_EQ(p.alpha, 0.15);
  EXPECT_EQ(p.gamma, 0.85);
  EXPECT_EQ(p.init, 1);
  EXPECT_EQ(p.q_init, 0.0);
  EXPECT_EQ(p.state_rule, StateRule::kGlobal);
  EXPECT_EQ(job->params.Int("eval_every"), 0);
}

TEST(ParamSet, LambdaActionCanDiffer) {
  auto job = MakeJob(EmptyTask(), {{"lambda", 0.5}, {"lambda_action", 0.25}}, 0, 1);
  ASSERT_TRUE(job.ok());
  EXPECT_EQ(job->params.Real("lambda_action"), 0.25);
}

TEST(ParamSet, IntegerAcceptedForReal) {
  auto job = MakeJob(EmptyTask(), {{"C", int64_t{2}}}, 0, 1);
  ASSERT_TRUE(job.ok());
  EXPECT_EQ(job->params.Real("C"), 2.0);
  EXPECT_TRUE(std::holds_alternative<double>(job->params.values().at("C")));
}

TEST(ParamSet, RejectsOutOfRangeNamingTheKey) {
  EXPECT_EQ(ErrorOf({{"lambda", 1.0}}),
            "lambda: value 1 is out of range (must be a number in [0, 1))");
  EXPECT_NE(ErrorOf({{"lambda", -0.1}}).find("lambda:"), std::string::npos);
  EXPECT_EQ(ErrorOf({{"C", 0.0}}), "C: value 0 is out of range (must be a number in (0, 100])");
  EXPECT_EQ(ErrorOf({{"C", 100.5}}),
            "C: value 100.5 is out of range (must be a number in (0, 100])");
  EXPECT_EQ(ErrorOf({{"C", 1e-300}}), "ok");
  EXPECT_EQ(ErrorOf({{"C", 100.0}}), "ok");
  EXPECT_EQ(ErrorOf({{"init", int64_t{1001}}}),
            "init: value 1001 is out of range (must be an integer in [1, 1000])");
  EXPECT_NE(ErrorOf({{"alpha", 0.0}}).find("alpha:"), std::string::npos);
  EXPECT_EQ(ErrorOf({{"alpha", 1.0}}), "ok");
  EXPECT_NE(ErrorOf({{"gamma", 1.0}}).find("gamma:"), std::string::npos);
  EXPECT_EQ(ErrorOf({{"gamma", 0.0}}), "ok");
  EXPECT_NE(ErrorOf({{"init", int64_t{0}}}).find("init:"), std::string::npos);
  EXPECT_NE(ErrorOf({{"init", 1.5}}).find("init: expected an integer"), std::string::npos);
  EXPECT_NE(ErrorOf({{"state_rule", std::string("mcts")}}).find("state_rule: unknown value"),
            std::string::npos);
  EXPECT_NE(ErrorOf({{"lambda", std::string("x")}}).find("lambda: expected a number"),
            std::string::npos);
  EXPECT_NE(ErrorOf({{"q_init", std::nan("")}}).find("q_init: not a finite number"),
            std::string::npos);
  EXPECT_EQ(ErrorOf({{"nope", 1.0}}), "nope: unknown parameter");
}

// Values and names from the input are quoted short, one line, control characters escaped.
TEST(ParamSet, MessagesQuoteInputShortAndOnOneLine) {
  const std::string msg = ErrorOf({{"state_rule", std::string(1 << 20, 'x') + "\n"}});
  EXPECT_LT(msg.size(), 300u) << msg;
  EXPECT_NE(msg.find("(1048577 bytes)"), std::string::npos) << msg;
  EXPECT_EQ(ErrorOf({{"a\nb", 1.0}}), "'a\\nb': unknown parameter");
  EXPECT_NE(ErrorOf({{"lambda", std::string("\x1b[31m")}}).find("'\\x1b[31m'"), std::string::npos);
}

TEST(MakeJob, RejectsSeedAndEpisodes) {
  EXPECT_NE(ErrorOf({}, -1).find("seed:"), std::string::npos);
  EXPECT_NE(ErrorOf({}, 0, 0).find("episodes:"), std::string::npos);
  EXPECT_NE(ErrorOf({}, 0, kMaxEpisodes + 1).find("episodes:"), std::string::npos);
  EXPECT_EQ(ErrorOf({}, 0, kMaxEpisodes), "ok");
}

TEST(ParamValueToString, RoundTrips) {
  EXPECT_EQ(ParamValueToString(ParamValue(int64_t{5})), "5");
  EXPECT_EQ(ParamValueToString(ParamValue(0.5)), "0.5");
  EXPECT_EQ(ParamValueToString(ParamValue(1.0 / 3.0)), "0.33333333333333331");
  EXPECT_EQ(ParamValueToString(ParamValue(std::string("hole"))), "hole");
}

TEST(ParamValueToDisplayString, ShortestTextThatReadsBack) {
  EXPECT_EQ(ParamValueToDisplayString(ParamValue(0.15)), "0.15");
  EXPECT_EQ(ParamValueToDisplayString(ParamValue(1.0 / 3.0)), "0.3333333333333333");
  EXPECT_EQ(std::stod(ParamValueToDisplayString(ParamValue(1.0 / 3.0))), 1.0 / 3.0);
  EXPECT_EQ(ParamValueToDisplayString(ParamValue(int64_t{5})), "5");
  EXPECT_EQ(ParamValueToDisplayString(ParamValue(std::string("hole"))), "hole");
}

}  // namespace
}  // namespace dpw
