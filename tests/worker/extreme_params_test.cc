// Every valid job terminates: one-episode jobs at the extremes of the valid ranges of λ, λ',
// C and room3d's motion end, each within its step cap. A job runs on its own thread and
// the test waits with a deadline, failing instead of hanging.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "envs/task_registry.h"
#include "worker/job/job_runner.h"

namespace dpw {
namespace {

// Generous for a loaded machine under sanitizers; each of these jobs takes milliseconds.
constexpr auto kDeadline = std::chrono::seconds(120);

struct Outcome {
  std::mutex mu;
  std::condition_variable cv;
  bool finished = false;
  StatusOr<JobSummary> summary = Status::Internal("not run");
  std::vector<EpisodeStats> rows;
};

// Runs `job` on a thread; fails (and exits: the thread cannot be stopped) when it has not
// ended by the deadline. Returns the outcome.
std::shared_ptr<Outcome> RunWithDeadline(const Job& job, const std::string& what) {
  auto out = std::make_shared<Outcome>();
  std::thread([job, out] {
    std::vector<EpisodeStats> rows;
    auto s = RunJob(job, [&](const EpisodeStats& e) { rows.push_back(e); });
    std::lock_guard<std::mutex> lock(out->mu);
    out->summary = std::move(s);
    out->rows = std::move(rows);
    out->finished = true;
    out->cv.notify_all();
  }).detach();
  std::unique_lock<std::mutex> lock(out->mu);
  if (!out->cv.wait_for(lock, kDeadline, [&] { return out->finished; })) {
    std::fprintf(stderr, "FAILED: %s did not end within %lld s\n", what.c_str(),
                 static_cast<long long>(kDeadline.count()));
    std::fflush(stderr);
    std::_Exit(1);
  }
  return out;
}

Job MustMake(const std::string& task, const std::map<std::string, ParamValue>& given) {
  auto job = MakeJob(*FindTask(task), given, 1, 1);
  EXPECT_TRUE(job.ok()) << job.status().message();
  return job.ok() ? *job : Job{};
}

std::string Describe(const std::map<std::string, ParamValue>& given) {
  std::string s;
  for (const auto& [k, v] : given) s += k + "=" + ParamValueToString(v) + " ";
  return s;
}

void ExpectEndsWithinCap(const std::string& task, const std::map<std::string, ParamValue>& given) {
  const Job job = MustMake(task, given);
  if (job.task.empty()) return;
  const std::string what = task + " " + Describe(given);
  auto out = RunWithDeadline(job, what);
  ASSERT_TRUE(out->summary.ok()) << what << out->summary.status().message();
  ASSERT_EQ(out->rows.size(), 1u) << what;
  const int64_t cap = job.params.Int("max_steps");
  EXPECT_GE(out->rows[0].steps, 1) << what;
  EXPECT_LE(out->rows[0].steps, cap) << what;
  EXPECT_GE(out->rows[0].n_states, 1) << what;
}

const double kNearOne = std::nextafter(1.0, 0.0);

TEST(ExtremeParams, TreasureHuntLambdasAndCTerminate) {
  const std::vector<double> lambdas = {0.0, 1e-300, 1e-20, 1e-15, 0.5, kNearOne};
  for (double c : {1e-300, 1.0, 100.0}) {
    for (double l : lambdas) {
      for (double la : lambdas) {
        ExpectEndsWithinCap("treasure_hunt", {{"C", c}, {"lambda", l}, {"lambda_action", la}});
      }
    }
  }
}

// The tester's case: run-one --lambda 1e-20 never ended (the widening threshold walked to
// 2^62); and --lambda-action 1e-320 (a denormal).
TEST(ExtremeParams, TesterCasesTerminate) {
  ExpectEndsWithinCap("treasure_hunt", {{"lambda", 1e-20}});
  ExpectEndsWithinCap("treasure_hunt", {{"lambda_action", 1e-320}});
  ExpectEndsWithinCap("treasure_hunt", {{"lambda", 1e-320}, {"init", int64_t{5}}});
  ExpectEndsWithinCap("treasure_hunt", {{"lambda", kNearOne},
                                        {"lambda_action", kNearOne},
                                        {"C", 100.0},
                                        {"init", int64_t{1000}},
                                        {"state_rule", std::string("per_pair")}});
}

TEST(ExtremeParams, Room3dMotionAtItsBoundsTerminates) {
  ExpectEndsWithinCap("room3d", {{"substep", 0.001}, {"max_forward", 100.0}});
  ExpectEndsWithinCap("room3d", {{"substep", 0.001},
                                 {"max_forward", 100.0},
                                 {"lambda", 1e-20},
                                 {"C", 100.0},
                                 {"lambda_action", kNearOne}});
  ExpectEndsWithinCap("room3d", {{"substep", 1e300}, {"max_forward", 1e-300}});
}

// Values past the bounds are refused, naming the key and the rule.
TEST(ExtremeParams, OutOfRangeValuesAreRefusedNamingTheKey) {
  struct Case {
    std::string task, key;
    ParamValue value;
    std::string rule;
  };
  const std::vector<Case> cases = {
      {"treasure_hunt", "C", 0.0, "C: value 0 is out of range (must be a number in (0, 100])"},
      {"treasure_hunt", "C", 1e308,
       "C: value 1e+308 is out of range (must be a number in (0, 100])"},
      {"treasure_hunt", "lambda", 1.0,
       "lambda: value 1 is out of range (must be a number in [0, 1))"},
      {"treasure_hunt", "init", int64_t{1000000},
       "init: value 1000000 is out of range (must be an integer in [1, 1000])"},
      {"room3d", "substep", 1e-320,
       "substep: value 9.9998886718268301e-321 is out of range (must be a number >= 0.001)"},
      {"room3d", "max_forward", 1e308,
       "max_forward: value 1e+308 is out of range (must be a number in (0, 100])"},
  };
  for (const auto& c : cases) {
    auto job = MakeJob(*FindTask(c.task), {{c.key, c.value}}, 1, 1);
    ASSERT_FALSE(job.ok()) << c.key;
    EXPECT_EQ(job.status().message(), c.rule);
  }
}

}  // namespace
}  // namespace dpw
