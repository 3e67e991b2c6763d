#include "coordinator/spec/sweep_spec.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "common/job_id.h"
#include "coordinator/spec/toml_limits.h"
#include "envs/task_registry.h"

namespace dpw {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr char kFullSpec[] = R"(
name     = "fig1-treasure-hunt"
task     = "treasure_hunt"
seeds    = 500
episodes = 300
description = "Figure 1"
max_attempts = 5
job_timeout = 12.5

[params]
C = 1.0
alpha = 0.15

[grid]
lambda  = [0.0, 0.25, 0.3333333333333333, 0.5]
init    = [1, 5]
variant = ["plain", "noise", "hole", "hole_noise"]
)";

const std::vector<std::pair<std::string, std::string>> kHeader = {
    {"name", R"(name = "t1")"},
    {"task", R"(task = "treasure_hunt")"},
    {"seeds", "seeds = 3"},
    {"episodes", "episodes = 10"},
};

// Returns a valid minimal spec with header lines replaced by `overrides` (key → line;
// an empty line removes the key), followed by `tail`.
std::string Spec(const std::map<std::string, std::string>& overrides,
                 const std::string& tail = "") {
  std::string s;
  for (const auto& [key, line] : kHeader) {
    auto it = overrides.find(key);
    const std::string& text = it == overrides.end() ? line : it->second;
    if (!text.empty()) s += text + "\n";
  }
  return s + tail;
}

// Returns a valid minimal spec followed by `tail`.
std::string Spec(const std::string& tail = "") { return Spec({}, tail); }

StatusOr<SweepSpec> Parse(const std::string& text) {
  return ParseSweepSpec(text, FindTask, TaskNames());
}

// Returns the error message of parsing `text`, checking it is a one-line InvalidArgument.
std::string ErrorOf(const std::string& text) {
  auto spec = Parse(text);
  if (spec.ok()) {
    ADD_FAILURE() << "parsed:\n" << text;
    return "";
  }
  EXPECT_EQ(spec.status().code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(spec.status().message().find('\n'), std::string::npos) << spec.status().message();
  return spec.status().message();
}

std::vector<SweepJob> Expand(const std::string& text) {
  auto spec = Parse(text);
  EXPECT_TRUE(spec.ok()) << spec.status().message();
  if (!spec.ok()) return {};
  auto jobs = ExpandSweep(*spec, FindTask);
  EXPECT_TRUE(jobs.ok()) << jobs.status().message();
  return jobs.ok() ? jobs.value() : std::vector<SweepJob>{};
}

std::vector<std::string> SortedIds(const std::vector<SweepJob>& jobs) {
  std::vector<std::string> ids;
  for (const auto& j : jobs) ids.push_back(j.id);
  std::sort(ids.begin(), ids.end());
  return ids;
}

// --- parsing valid specs ---

TEST(ParseSweepSpecTest, FullSpec) {
  auto spec = Parse(kFullSpec);
  ASSERT_TRUE(spec.ok()) << spec.status().message();
  EXPECT_EQ(spec->name, "fig1-treasure-hunt");
  EXPECT_EQ(spec->task, "treasure_hunt");
  EXPECT_EQ(spec->description, "Figure 1");
  EXPECT_EQ(spec->episodes, 300);
  EXPECT_EQ(spec->max_attempts, 5);
  EXPECT_DOUBLE_EQ(spec->job_timeout_s, 12.5);
  ASSERT_EQ(spec->seeds.size(), 500u);
  EXPECT_EQ(spec->seeds.front(), 0u);
  EXPECT_EQ(spec->seeds.back(), 499u);
  ASSERT_EQ(spec->params.size(), 2u);
  EXPECT_EQ(spec->params.at("C"), ParamValue(1.0));
  EXPECT_EQ(spec->params.at("alpha"), ParamValue(0.15));
  // File order, not key order.
  ASSERT_EQ(spec->grid.size(), 3u);
  EXPECT_EQ(spec->grid[0].first, "lambda");
  EXPECT_EQ(spec->grid[1].first, "init");
  EXPECT_EQ(spec->grid[2].first, "variant");
  EXPECT_EQ(spec->grid[0].second, (std::vector<ParamValue>{0.0, 0.25, 0.3333333333333333, 0.5}));
  EXPECT_EQ(spec->grid[1].second, (std::vector<ParamValue>{int64_t{1}, int64_t{5}}));
  EXPECT_EQ(spec->grid[2].second.size(), 4u);
  EXPECT_EQ(spec->grid[2].second[3], ParamValue(std::string("hole_noise")));
  EXPECT_EQ(spec->JobCount(), 4u * 2u * 4u * 500u);
  EXPECT_EQ(spec->source, kFullSpec);
}

TEST(ParseSweepSpecTest, MinimalSpecTakesDefaults) {
  auto spec = Parse(Spec());
  ASSERT_TRUE(spec.ok()) << spec.status().message();
  EXPECT_EQ(spec->description, "");
  EXPECT_EQ(spec->max_attempts, 3);
  EXPECT_DOUBLE_EQ(spec->job_timeout_s, 60.0);
  EXPECT_TRUE(spec->params.empty());
  EXPECT_TRUE(spec->grid.empty());
  EXPECT_EQ(spec->seeds, (std::vector<uint64_t>{0, 1, 2}));
  EXPECT_EQ(spec->JobCount(), 3u);
}

TEST(ParseSweepSpecTest, SeedListKeepsOrder) {
  auto spec = Parse(Spec({{"seeds", "seeds = [5, 2, 9, 0]"}}));
  ASSERT_TRUE(spec.ok()) << spec.status().message();
  EXPECT_EQ(spec->seeds, (std::vector<uint64_t>{5, 2, 9, 0}));
}

TEST(ParseSweepSpecTest, ValuesConvertedToParamKinds) {
  auto spec = Parse(Spec("job_timeout = 30\n[params]\nC = 2\ninit = 5.0\n"));
  ASSERT_TRUE(spec.ok()) << spec.status().message();
  EXPECT_EQ(spec->params.at("C"), ParamValue(2.0));
  EXPECT_EQ(spec->params.at("init"), ParamValue(int64_t{5}));
  EXPECT_DOUBLE_EQ(spec->job_timeout_s, 30.0);
}

TEST(ParseSweepSpecTest, InlineGridTableKeepsFileOrder) {
  auto spec = Parse(Spec("grid = { variant = [\"hole\"], init = [1, 2], C = [1, 2, 3] }\n"));
  ASSERT_TRUE(spec.ok()) << spec.status().message();
  ASSERT_EQ(spec->grid.size(), 3u);
  EXPECT_EQ(spec->grid[0].first, "variant");
  EXPECT_EQ(spec->grid[1].first, "init");
  EXPECT_EQ(spec->grid[2].first, "C");
  EXPECT_EQ(spec->JobCount(), 1u * 2u * 3u * 3u);
}

TEST(ParseSweepSpecTest, NameRules) {
  EXPECT_TRUE(Parse(Spec({{"name", "name = \"A-z_0.9\""}})).ok());
  EXPECT_TRUE(Parse(Spec({{"name", "name = \"" + std::string(64, 'n') + "\""}})).ok());
  EXPECT_TRUE(Parse(Spec({{"name", "name = \"0.a\""}})).ok());
  const std::string rule =
      "name: must be a string of 1..64 characters from [A-Za-z0-9._-] that starts with a "
      "letter or digit, got ";
  EXPECT_THAT(ErrorOf(Spec({{"name", "name = \".\""}})), StartsWith(rule));
  EXPECT_THAT(ErrorOf(Spec({{"name", "name = \"..\""}})), StartsWith(rule));
  EXPECT_THAT(ErrorOf(Spec({{"name", "name = \"-x\""}})), StartsWith(rule));
  EXPECT_THAT(ErrorOf(Spec({{"name", "name = \"_x\""}})), StartsWith(rule));
  EXPECT_THAT(ErrorOf(Spec({{"name", "name = \"" + std::string(65, 'n') + "\""}})),
              StartsWith(rule));
  EXPECT_THAT(ErrorOf(Spec({{"name", "name = \"a b\""}})), StartsWith(rule));
  EXPECT_THAT(ErrorOf(Spec({{"name", "name = \"x/y\""}})), StartsWith(rule));
  EXPECT_THAT(ErrorOf(Spec({{"name", "name = \"\""}})), StartsWith(rule));
  EXPECT_THAT(ErrorOf(Spec({{"name", "name = 5"}})), StartsWith(rule));
}

// --- validation errors ---

TEST(ParseSweepSpecErrorTest, LambdaOutOfRangeInGrid) {
  EXPECT_EQ(ErrorOf(Spec("[grid]\nlambda = [0.0, 0.5, 1.0]\n")),
            "grid.lambda[2]: value 1 is out of range (must be a number in [0, 1))");
}

TEST(ParseSweepSpecErrorTest, LearnerParamRanges) {
  EXPECT_THAT(ErrorOf(Spec("[params]\nC = 0\n")), StartsWith("params.C: value 0 is out of range"));
  EXPECT_THAT(ErrorOf(Spec("[params]\nalpha = 0\n")),
              StartsWith("params.alpha: value 0 is out of range (must be a number in (0, 1])"));
  EXPECT_THAT(ErrorOf(Spec("[params]\ngamma = 1.0\n")),
              StartsWith("params.gamma: value 1 is out of range (must be a number in [0, 1))"));
  EXPECT_THAT(ErrorOf(Spec("[params]\nlambda = 1\n")), StartsWith("params.lambda: value 1"));
  EXPECT_THAT(ErrorOf(Spec("[params]\nq_init = inf\n")),
              StartsWith("params.q_init: not a finite number"));
}

TEST(ParseSweepSpecErrorTest, Episodes) {
  const std::string rule = "episodes: must be an integer in [1, 100000000]";
  EXPECT_EQ(ErrorOf(Spec({{"episodes", "episodes = 0"}})), rule + ", got 0");
  EXPECT_THAT(ErrorOf(Spec({{"episodes", "episodes = 100000001"}})), StartsWith(rule));
  EXPECT_THAT(ErrorOf(Spec({{"episodes", "episodes = 1.5"}})), StartsWith(rule));
  EXPECT_THAT(ErrorOf(Spec({{"episodes", "episodes = \"300\""}})), StartsWith(rule));
  EXPECT_TRUE(Parse(Spec({{"episodes", "episodes = 100000000"}})).ok());
}

TEST(ParseSweepSpecErrorTest, SeedsCountAndList) {
  const std::string rule =
      "seeds: must be a positive count or a non-empty list of distinct integers >= 0";
  EXPECT_THAT(ErrorOf(Spec({{"seeds", "seeds = 0"}})), StartsWith(rule));
  EXPECT_THAT(ErrorOf(Spec({{"seeds", "seeds = -4"}})), StartsWith(rule));
  EXPECT_THAT(ErrorOf(Spec({{"seeds", "seeds = []"}})), StartsWith(rule));
  EXPECT_THAT(ErrorOf(Spec({{"seeds", "seeds = 2.0"}})), StartsWith(rule));
  EXPECT_THAT(ErrorOf(Spec({{"seeds", "seeds = \"all\""}})), StartsWith(rule));
}

TEST(ParseSweepSpecErrorTest, SeedsListElements) {
  const std::string negative = ErrorOf(Spec({{"seeds", "seeds = [1, -2]"}}));
  EXPECT_THAT(negative, StartsWith("seeds[1]: seed -2 is negative"));
  EXPECT_THAT(negative, HasSubstr("distinct integers >= 0"));
  EXPECT_THAT(ErrorOf(Spec({{"seeds", "seeds = [1, 2, 1]"}})),
              StartsWith("seeds[2]: duplicate seed 1"));
  EXPECT_THAT(ErrorOf(Spec({{"seeds", "seeds = [1, 2.5]"}})),
              StartsWith("seeds[1]: expected an integer, got 2.5"));
}

TEST(ParseSweepSpecErrorTest, UnknownTopLevelKey) {
  EXPECT_THAT(ErrorOf(Spec("sedes = 3\n")), StartsWith("unknown key 'sedes' (allowed: name,"));
  EXPECT_THAT(ErrorOf(Spec("[parms]\nC = 1\n")), StartsWith("unknown key 'parms'"));
}

TEST(ParseSweepSpecErrorTest, UnknownParameter) {
  EXPECT_EQ(ErrorOf(Spec("[params]\nfoo = 1\n")),
            "params.foo: unknown parameter for task treasure_hunt");
  EXPECT_EQ(ErrorOf(Spec("[grid]\nfoo = [1]\n")),
            "grid.foo: unknown parameter for task treasure_hunt");
}

TEST(ParseSweepSpecErrorTest, WrongValueTypes) {
  EXPECT_THAT(ErrorOf(Spec("[params]\nlambda = \"x\"\n")),
              StartsWith("params.lambda: expected a number, got 'x'"));
  EXPECT_THAT(ErrorOf(Spec("[grid]\ninit = [1, 1.5]\n")),
              StartsWith("grid.init[1]: expected an integer, got 1.5"));
  EXPECT_THAT(ErrorOf(Spec("[params]\nC = true\n")),
              StartsWith("params.C: expected a number, got a boolean"));
  EXPECT_THAT(ErrorOf(Spec("[params]\nvariant = 1\n")),
              StartsWith("params.variant: expected a string, got 1"));
  EXPECT_THAT(ErrorOf(Spec("[grid]\nlambda = [[0.5]]\n")),
              StartsWith("grid.lambda[0]: expected a number, got a list"));
}

TEST(ParseSweepSpecErrorTest, UnknownChoice) {
  EXPECT_EQ(ErrorOf(Spec("[grid]\nvariant = [\"plain\", \"holes\"]\n")),
            "grid.variant[1]: unknown value 'holes' (must be one of plain, noise, hole, "
            "hole_noise)");
}

TEST(ParseSweepSpecErrorTest, ParamBothFixedAndSwept) {
  EXPECT_THAT(ErrorOf(Spec("[params]\nlambda = 0.5\n[grid]\nlambda = [0.0, 0.5]\n")),
              StartsWith("grid.lambda: also given in [params]"));
}

TEST(ParseSweepSpecErrorTest, UnknownTask) {
  EXPECT_EQ(ErrorOf(Spec({{"task", "task = \"x\""}})),
            "task: unknown task 'x' (known: room3d, treasure_hunt)");
  auto no_list = ParseSweepSpec(Spec({{"task", "task = \"x\""}}), FindTask);
  ASSERT_FALSE(no_list.ok());
  EXPECT_EQ(no_list.status().message(), "task: unknown task 'x'");
  EXPECT_THAT(ErrorOf(Spec({{"task", "task = 3"}})),
              StartsWith("task: must be the name of a task"));
}

TEST(ParseSweepSpecErrorTest, MissingRequiredKeys) {
  for (const auto& [key, line] : kHeader) {
    EXPECT_THAT(ErrorOf(Spec({{key, ""}})), StartsWith(key + ": required key is missing"));
  }
}

TEST(ParseSweepSpecErrorTest, GridListShape) {
  EXPECT_THAT(ErrorOf(Spec("[grid]\ninit = 5\n")),
              StartsWith("grid.init: must be a non-empty list"));
  EXPECT_THAT(ErrorOf(Spec("[grid]\ninit = []\n")),
              StartsWith("grid.init: must be a non-empty list"));
  EXPECT_THAT(ErrorOf(Spec("grid = [1]\n")), StartsWith("grid: must be a table"));
  EXPECT_THAT(ErrorOf(Spec("params = 3\n")), StartsWith("params: must be a table"));
}

TEST(ParseSweepSpecErrorTest, DuplicateGridValues) {
  EXPECT_THAT(ErrorOf(Spec("[grid]\ninit = [1, 2, 1]\n")),
              StartsWith("grid.init[2]: duplicate value 1"));
  EXPECT_THAT(ErrorOf(Spec("[grid]\nlambda = [0.5, 0.50]\n")),
              StartsWith("grid.lambda[1]: duplicate value 0.5"));
  // 1 and 1.0 are the same real.
  EXPECT_THAT(ErrorOf(Spec("[grid]\nC = [1, 1.0]\n")), StartsWith("grid.C[1]: duplicate value 1"));
  EXPECT_THAT(ErrorOf(Spec("[grid]\nvariant = [\"hole\", \"hole\"]\n")),
              StartsWith("grid.variant[1]: duplicate value hole"));
}

TEST(ParseSweepSpecErrorTest, JobLimit) {
  EXPECT_EQ(ErrorOf(Spec({{"seeds", "seeds = 1000000"}}, "[grid]\nlambda = [0.0, 0.5]\n")),
            "grid: 2000000 jobs exceed the limit of 1000000");
  EXPECT_EQ(ErrorOf(Spec({{"seeds", "seeds = 1000001"}})),
            "seeds: 1000001 jobs exceed the limit of 1000000");
  // The tester's 435-byte spec of 10^7 jobs: refused before anything is allocated.
  EXPECT_EQ(ErrorOf(Spec({{"seeds", "seeds = 10000000"}})),
            "seeds: 10000000 jobs exceed the limit of 1000000");
  // Overflowing products are caught too.
  std::string grid = "[grid]\n";
  const char* keys[] = {"C",       "lambda",  "lambda_action", "alpha",
                        "gamma",   "hole_x",  "q_init",        "room_size",
                        "start_x", "start_y", "treasure_x",    "treasure_y"};
  for (const char* k : keys) {
    grid += std::string(k) + " = [";
    for (int i = 1; i <= 50; ++i) grid += (i > 1 ? ", " : "") + std::to_string(i / 100.0);
    grid += "]\n";
  }
  EXPECT_THAT(ErrorOf(Spec({{"seeds", "seeds = 1000000"}}, grid)), StartsWith("grid: "));
}

TEST(ParseSweepSpecErrorTest, JobLimitBoundaryIsAccepted) {
  auto spec = Parse(Spec({{"seeds", "seeds = 500000"}}, "[grid]\nlambda = [0.0, 0.5]\n"));
  ASSERT_TRUE(spec.ok()) << spec.status().message();
  EXPECT_EQ(spec->JobCount(), kMaxSweepJobs);
}

TEST(ParseSweepSpecErrorTest, OptionalKeys) {
  const std::string attempts = "max_attempts: must be an integer in [1, 100]";
  EXPECT_THAT(ErrorOf(Spec("max_attempts = 0\n")), StartsWith(attempts));
  EXPECT_THAT(ErrorOf(Spec("max_attempts = 101\n")), StartsWith(attempts));
  EXPECT_TRUE(Parse(Spec("max_attempts = 100\n")).ok());
  const std::string timeout = "job_timeout: must be a number of seconds in [1, 604800] (7 days)";
  EXPECT_THAT(ErrorOf(Spec("job_timeout = 0\n")), StartsWith(timeout));
  EXPECT_THAT(ErrorOf(Spec("job_timeout = 1e-9\n")), StartsWith(timeout));
  EXPECT_THAT(ErrorOf(Spec("job_timeout = 0.999\n")), StartsWith(timeout));
  EXPECT_THAT(ErrorOf(Spec("job_timeout = 1e308\n")), StartsWith(timeout));
  EXPECT_THAT(ErrorOf(Spec("job_timeout = 604801\n")), StartsWith(timeout));
  EXPECT_TRUE(Parse(Spec("job_timeout = 1\n")).ok());
  EXPECT_TRUE(Parse(Spec("job_timeout = 604800\n")).ok());
  EXPECT_THAT(ErrorOf(Spec("job_timeout = -1.5\n")), StartsWith(timeout));
  EXPECT_THAT(ErrorOf(Spec("job_timeout = inf\n")), StartsWith(timeout));
  EXPECT_THAT(ErrorOf(Spec("job_timeout = \"1m\"\n")), StartsWith(timeout));
  EXPECT_THAT(ErrorOf(Spec("description = 3\n")), StartsWith("description: must be a string"));
}

TEST(ParseSweepSpecErrorTest, SpecSizeIsCheckedBeforeParsing) {
  const std::string big = Spec("description = \"" + std::string(kMaxSpecBytes, 'd') + "\"\n");
  EXPECT_EQ(ErrorOf(big),
            "spec: " + std::to_string(big.size()) + " bytes exceed the limit of 1048576");
  EXPECT_TRUE(Parse(Spec("description = \"" + std::string(1000000, 'd') + "\"\n")).ok());
}

TEST(ParseSweepSpecErrorTest, NestingIsCheckedBeforeParsing) {
  // The tester's crash: a dotted table header 50 000 levels deep.
  std::string header = "[a";
  for (int i = 0; i < 50000; ++i) header += ".a";
  EXPECT_THAT(ErrorOf(Spec(header + "]\n")),
              StartsWith("spec: line 5 nests deeper than 32 levels"));
  EXPECT_THAT(ErrorOf(Spec("x = " + std::string(100000, '[') + "\n")),
              StartsWith("spec: line 5 nests deeper than 32 levels"));
  EXPECT_THAT(ErrorOf(Spec("x = " + std::string(40, '{') + "\n")),
              StartsWith("spec: line 5 nests deeper than 32 levels"));
  std::string dotted = "a";
  for (int i = 0; i < 33; ++i) dotted += ".a";
  EXPECT_THAT(ErrorOf(Spec(dotted + " = 1\n")), StartsWith("spec: line 5 nests deeper"));
  // 32 levels pass the pre-scan (and fail later, as an unknown key); brackets and dots in
  // strings and comments do not count.
  std::string ok = "a";
  for (int i = 0; i < 31; ++i) ok += ".a";
  EXPECT_THAT(ErrorOf(Spec(ok + " = 1\n")), StartsWith("unknown key 'a'"));
  EXPECT_TRUE(Parse(Spec("description = \"" + std::string(100, '[') + std::string(100, '.') +
                         "\" # " + std::string(100, '{') + "\n"))
                  .ok());
  EXPECT_TRUE(Parse(Spec("description = '''\n" + std::string(100, '[') + "'''\n")).ok());
}

TEST(ParseSweepSpecErrorTest, MessagesQuoteShortAndOnOneLine) {
  // A long value is not echoed whole, and no message carries a raw newline or control
  // character from the spec.
  const std::string huge(1000000, 'v');
  for (const std::string& msg :
       {ErrorOf(Spec({{"task", "task = \"" + huge + "\""}})),
        ErrorOf(Spec("[params]\nstate_rule = \"" + huge + "\"\n")),
        ErrorOf(Spec("[params]\n\"a\\nb\\u001b\" = 1\n")), ErrorOf(Spec("\"a\\nb\" = 1\n")),
        ErrorOf(Spec("[grid]\n\"x\\ty\" = [1]\n")), ErrorOf(Spec({{"name", "name = \"a\\nb\""}})),
        ErrorOf("name = \"\x01\"\x02\n")}) {
    EXPECT_LT(msg.size(), 400u) << msg;
    for (char ch : msg) EXPECT_FALSE(static_cast<unsigned char>(ch) < 0x20) << msg;
  }
  EXPECT_EQ(ErrorOf(Spec("[params]\n\"a\\nb\" = 1\n")),
            "params.'a\\nb': unknown parameter for task treasure_hunt");
}

TEST(ParseSweepSpecErrorTest, MalformedToml) {
  const std::string msg = ErrorOf("name = \"x\"\ntask = = 3\n");
  EXPECT_THAT(msg, StartsWith("TOML syntax error at line 2, column "));
  EXPECT_THAT(ErrorOf("name = \"x\"\nseeds = [1, 2\n"), StartsWith("TOML syntax error at line "));
  EXPECT_THAT(ErrorOf(Spec("seeds = 4\n")), StartsWith("TOML syntax error at line 5"));
}

// --- expansion ---

TEST(ExpandSweepTest, OrderIsRowMajorWithSeedsInnermost) {
  const auto jobs = Expand(Spec({{"seeds", "seeds = [3, 1]"}},
                                "[grid]\nlambda = [0.0, 0.5]\nvariant = [\"plain\", \"hole\"]\n"));
  ASSERT_EQ(jobs.size(), 8u);
  const double lambdas[] = {0.0, 0.0, 0.0, 0.0, 0.5, 0.5, 0.5, 0.5};
  const char* variants[] = {"plain", "plain", "hole", "hole", "plain", "plain", "hole", "hole"};
  const uint64_t seeds[] = {3, 1, 3, 1, 3, 1, 3, 1};
  for (size_t i = 0; i < jobs.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(jobs[i].job.params.Real("lambda"), lambdas[i]);
    EXPECT_EQ(jobs[i].job.params.Str("variant"), variants[i]);
    EXPECT_EQ(jobs[i].job.seed, seeds[i]);
    EXPECT_EQ(jobs[i].job.episodes, 10);
    EXPECT_EQ(jobs[i].job.task, "treasure_hunt");
    EXPECT_EQ(jobs[i].cell, (std::map<std::string, ParamValue>{
                                {"lambda", lambdas[i]}, {"variant", std::string(variants[i])}}));
    EXPECT_EQ(jobs[i].id, JobId(jobs[i].job));
  }
}

TEST(ExpandSweepTest, SizeMatchesJobCountAndIdsAreUnique) {
  auto spec = Parse(kFullSpec);
  ASSERT_TRUE(spec.ok());
  auto jobs = ExpandSweep(*spec, FindTask);
  ASSERT_TRUE(jobs.ok()) << jobs.status().message();
  ASSERT_EQ(jobs->size(), spec->JobCount());
  std::set<std::string> ids;
  for (const auto& j : *jobs) ids.insert(j.id);
  EXPECT_EQ(ids.size(), jobs->size());
}

TEST(ExpandSweepTest, JobsAreCompleteWithDefaults) {
  const auto jobs = Expand(Spec("[params]\nC = 2\n[grid]\nlambda = [0.25, 0.5]\n"));
  ASSERT_EQ(jobs.size(), 6u);
  const size_t n_defs = JobParamDefs(*FindTask("treasure_hunt")).size();
  for (const auto& j : jobs) {
    EXPECT_EQ(j.job.params.values().size(), n_defs);
    EXPECT_EQ(j.job.params.Real("lambda_action"), j.job.params.Real("lambda"));
    EXPECT_EQ(j.job.params.Real("C"), 2.0);
    EXPECT_EQ(j.job.params.Real("alpha"), 0.15);
    EXPECT_EQ(j.job.params.Real("room_size"), 15.0);
    EXPECT_EQ(j.job.params.Str("variant"), "plain");
    EXPECT_EQ(j.cell.size(), 1u);
  }
}

TEST(ExpandSweepTest, NoGridIsOneCell) {
  for (const std::string tail : {"", "[grid]\n"}) {
    const auto jobs = Expand(Spec(tail));
    ASSERT_EQ(jobs.size(), 3u);
    for (size_t i = 0; i < jobs.size(); ++i) {
      EXPECT_EQ(jobs[i].job.seed, i);
      EXPECT_TRUE(jobs[i].cell.empty());
    }
  }
}

TEST(ExpandSweepTest, ReorderedSpecGivesSameIds) {
  const std::string reordered = R"(
[grid]
variant = ["hole_noise", "hole", "noise", "plain"]
init    = [5, 1]
lambda  = [0.50, 0.3333333333333333, 0.25, 0]
)";
  const std::string head = R"(
episodes = 300
max_attempts = 5
seeds    = 500
task     = "treasure_hunt"
job_timeout = 12.5
name     = "fig1-treasure-hunt"
description = "Figure 1"
[params]
alpha = 0.150
C = 1
)";
  const auto a = Expand(kFullSpec);
  const auto b = Expand(head + reordered);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_NE(a.front().id, b.front().id);  // a different order...
  EXPECT_EQ(SortedIds(a), SortedIds(b));  // ...of the same jobs
}

TEST(ExpandSweepTest, IdsChangeWhenAFixedParamChanges) {
  const auto a = Expand(Spec("[params]\nC = 1.0\n[grid]\nlambda = [0.0, 0.5]\n"));
  const auto b = Expand(Spec("[params]\nC = 2.0\n[grid]\nlambda = [0.0, 0.5]\n"));
  const auto c = Expand(Spec("[grid]\nlambda = [0.0, 0.5]\n"));
  ASSERT_EQ(a.size(), 6u);
  ASSERT_EQ(b.size(), 6u);
  std::set<std::string> ids;
  for (const auto& j : a) ids.insert(j.id);
  for (const auto& j : b) ids.insert(j.id);
  EXPECT_EQ(ids.size(), 12u);
  EXPECT_EQ(SortedIds(a), SortedIds(c));  // C = 1.0 is the default
}

TEST(ExpandSweepTest, UnknownTaskIsAnError) {
  auto spec = Parse(Spec());
  ASSERT_TRUE(spec.ok());
  SweepSpec other = *spec;
  other.task = "nope";
  auto jobs = ExpandSweep(other, FindTask);
  ASSERT_FALSE(jobs.ok());
  EXPECT_THAT(jobs.status().message(), StartsWith("task: unknown task 'nope'"));
}

// --- files ---

TEST(LoadSweepSpecTest, ReadsFile) {
  const std::string path =
      ::testing::TempDir() + "sweep_spec_test_" + std::to_string(::getpid()) + ".toml";
  {
    std::ofstream out(path, std::ios::binary);
    out << kFullSpec;
  }
  auto spec = LoadSweepSpec(path, FindTask);
  std::remove(path.c_str());
  ASSERT_TRUE(spec.ok()) << spec.status().message();
  EXPECT_EQ(spec->name, "fig1-treasure-hunt");
  EXPECT_EQ(spec->source, kFullSpec);
}

TEST(LoadSweepSpecTest, MissingFileIsIoErrorNamingPath) {
  auto spec = LoadSweepSpec("/nonexistent/dir/spec.toml", FindTask);
  ASSERT_FALSE(spec.ok());
  EXPECT_EQ(spec.status().code(), Status::Code::kIoError);
  EXPECT_THAT(spec.status().message(), HasSubstr("/nonexistent/dir/spec.toml"));
}

}  // namespace
}  // namespace dpw
