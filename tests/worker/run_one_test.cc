// dpw-worker run-one as a user runs it: a real process, its stdout and stderr.
#include <gtest/gtest.h>

#include <sstream>

#include "tests/support/subprocess.h"

namespace dpw {
namespace {

using testing::ProcessResult;
using testing::RunProcess;

ProcessResult RunOne(std::vector<std::string> args) {
  args.insert(args.begin(), {DPW_WORKER_BIN, "run-one"});
  return RunProcess(args);
}

std::vector<std::string> Lines(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

TEST(RunOne, PrintsCsvCurveAndSummary) {
  const auto r = RunOne({"--task", "treasure_hunt", "--variant", "hole", "--lambda", "0.5",
                         "--init", "5", "--seed", "1", "--episodes", "300"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = Lines(r.out);
  ASSERT_EQ(lines.size(), 301u);
  EXPECT_EQ(lines[0], "episode,train_return,test_return,steps,n_states,n_actions");
  EXPECT_EQ(lines[1].rfind("0,", 0), 0u);
  EXPECT_EQ(lines[300].rfind("299,", 0), 0u);
  EXPECT_NE(lines[1].find(",,"), std::string::npos);  // empty test_return
  EXPECT_NE(r.err.find("final mean return"), std::string::npos);
  EXPECT_NE(r.err.find("|S|"), std::string::npos);
  EXPECT_EQ(Lines(r.err).size(), 1u);
}

TEST(RunOne, SameCommandSameOutput) {
  const std::vector<std::string> args = {"--task", "treasure_hunt", "--variant", "noise",
                                         "--lambda", "0.25", "--seed", "7", "--episodes", "50"};
  EXPECT_EQ(RunOne(args).out, RunOne(args).out);
}

TEST(RunOne, JsonFormat) {
  const auto r = RunOne({"--task", "treasure_hunt", "--lambda", "0.5", "--seed", "2",
                         "--episodes", "20", "--eval-every", "10", "--format", "json", "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"curve\""), std::string::npos);
  EXPECT_NE(r.out.find("\"test_return\": null"), std::string::npos);
  EXPECT_NE(r.out.find("\"lambda_action\": 0.5"), std::string::npos);
  EXPECT_TRUE(r.err.empty());
}

struct BadCase {
  std::vector<std::string> args;
  std::string names;  // what the one-line error must name
};

TEST(RunOne, BadInputGivesOneLineErrorNamingTheOption) {
  const std::vector<std::string> ok = {"--task", "treasure_hunt", "--lambda", "0.5", "--seed",
                                       "1", "--episodes", "5"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = ok;
    for (size_t i = 0; i + 1 < extra.size(); i += 2) {
      bool replaced = false;
      for (size_t j = 0; j + 1 < a.size(); j += 2)
        if (a[j] == extra[i]) a[j + 1] = extra[i + 1], replaced = true;
      if (!replaced) a.insert(a.end(), {extra[i], extra[i + 1]});
    }
    return a;
  };
  const std::vector<BadCase> cases = {
      {with({"--task", "chess"}), "--task"},
      {with({"--variant", "lava"}), "--variant"},
      {with({"--lambda", "1"}), "--lambda"},
      {with({"--lambda", "abc"}), "--lambda"},
      {with({"--alpha", "0"}), "--alpha"},
      {with({"--gamma", "1"}), "--gamma"},
      {with({"--seed", "-1"}), "--seed"},
      {with({"--episodes", "0"}), "--episodes"},
      {with({"--C", "0"}), "--C"},
      {with({"--init", "0"}), "--init"},
      {with({"--state-rule", "mcts"}), "--state-rule"},
      {with({"--format", "xml"}), "--format"},
      {with({"--no-such-option", "1"}), "--no-such-option"},
  };
  for (const auto& c : cases) {
    const auto r = RunOne(c.args);
    EXPECT_NE(r.exit_code, 0) << c.names;
    EXPECT_EQ(Lines(r.err).size(), 1u) << r.err;
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(c.names), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << c.names;
  }
}

TEST(RunOne, HelpListsEveryParameter) {
  const auto r = RunOne({"--help"});
  EXPECT_EQ(r.exit_code, 0);
  for (const char* opt : {"--lambda", "--lambda-action", "--C", "--alpha", "--gamma", "--init",
                          "--q-init", "--state-rule", "--eval-every", "--eval-episodes",
                          "--variant", "--max-steps", "--noise-scale", "--hole-radius"})
    EXPECT_NE(r.out.find(opt), std::string::npos) << opt;
}

}  // namespace
}  // namespace dpw
