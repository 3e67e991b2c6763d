#include "coordinator/spec/spec_diff.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "envs/task_registry.h"

namespace dpw {
namespace {

using Kind = SpecChange::Kind;

constexpr char kBase[] = R"(name = "g"
task = "treasure_hunt"
seeds = 10
episodes = 300
description = "first"
[params]
C = 1.0
[grid]
lambda = [0.0, 0.5]
variant = ["plain", "hole"]
)";

SweepSpec P(const std::string& text) {
  auto s = ParseSweepSpec(text, FindTask, TaskNames());
  EXPECT_TRUE(s.ok()) << s.status().message() << "\n" << text;
  return s.ok() ? *s : SweepSpec{};
}

// Returns kBase with `from` replaced by `to` (once; `from` must occur).
std::string Edit(const std::string& from, const std::string& to, std::string text = kBase) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

std::vector<SpecChange> Diff(const std::string& after) {
  return DiffSweepSpecs(P(kBase), P(after));
}

std::vector<std::string> Whats(const std::vector<SpecChange>& changes) {
  std::vector<std::string> out;
  for (const auto& c : changes) out.push_back(c.what);
  return out;
}

std::vector<std::string> Ids(const SweepSpec& spec) {
  auto jobs = ExpandSweep(spec, FindTask);
  EXPECT_TRUE(jobs.ok());
  std::vector<std::string> ids;
  for (const auto& j : *jobs) ids.push_back(j.id);
  return ids;
}

GrowthPlan Plan(const std::string& after) {
  auto jobs = ExpandSweep(P(after), FindTask);
  EXPECT_TRUE(jobs.ok());
  return PlanGrowth(Ids(P(kBase)), *jobs);
}

TEST(SpecDiffTest, FormattingCommentsAndOrderAreNoDifference) {
  const std::string same =
      "# a comment\ntask = 'treasure_hunt'\nname = \"g\"\nepisodes = 300\nseeds = 10\n"
      "description = \"first\"\n[grid]\nlambda = [0.0, 0.50]  # again\nvariant = ['plain', "
      "'hole']\n"
      "[params]\nC = 1\n";
  EXPECT_TRUE(Diff(same).empty()) << JoinChanges(Diff(same));
  EXPECT_EQ(Plan(same).missing, 0u);
  EXPECT_TRUE(Plan(same).added.empty());
}

TEST(SpecDiffTest, EachKindOfChange) {
  const auto d = [](const std::string& from, const std::string& to) {
    return Diff(Edit(from, to));
  };
  auto c = d("episodes = 300", "episodes = 400");
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].what, "episodes 300 → 400");
  EXPECT_EQ(c[0].kind, Kind::kAlters);

  c = d("seeds = 10", "seeds = 20");
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].what, "seeds 10..19 added");
  EXPECT_EQ(c[0].kind, Kind::kAdds);

  c = d("seeds = 10", "seeds = 5");
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].what, "seeds 5..9 removed");
  EXPECT_EQ(c[0].kind, Kind::kRemoves);

  c = d("seeds = 10", "seeds = [0, 1, 2, 4, 5, 6, 7, 8, 9, 12]");
  EXPECT_EQ(Whats(c), (std::vector<std::string>{"seed 3 removed", "seed 12 added"}));

  c = d("lambda = [0.0, 0.5]", "lambda = [0.0, 0.25, 0.5]");
  EXPECT_EQ(Whats(c), (std::vector<std::string>{"grid.lambda: 0.25 added"}));
  EXPECT_EQ(c[0].kind, Kind::kAdds);

  c = d("lambda = [0.0, 0.5]", "lambda = [0.0]");
  EXPECT_EQ(Whats(c), (std::vector<std::string>{"grid.lambda: 0.5 removed"}));
  EXPECT_EQ(c[0].kind, Kind::kRemoves);

  c = d("variant = [\"plain\", \"hole\"]\n", "");
  EXPECT_EQ(Whats(c), (std::vector<std::string>{"grid.variant removed (was plain, hole)"}));

  c = d("[grid]\n", "[grid]\ninit = [1, 5]\n");
  EXPECT_EQ(Whats(c), (std::vector<std::string>{"grid.init added (1, 5)"}));

  c = d("C = 1.0", "C = 2.0");
  EXPECT_EQ(Whats(c), (std::vector<std::string>{"params.C 1 → 2"}));
  c = d("C = 1.0", "C = 1.0\nalpha = 0.2");
  EXPECT_EQ(Whats(c), (std::vector<std::string>{"params.alpha 0.2 added"}));
  c = d("C = 1.0\n", "");
  EXPECT_EQ(Whats(c), (std::vector<std::string>{"params.C removed (was 1)"}));

  c = Diff(Edit("task = \"treasure_hunt\"", "task = \"room3d\"",
                Edit("variant = [\"plain\", \"hole\"]\n", "")));
  ASSERT_FALSE(c.empty());
  EXPECT_EQ(c[0].what, "task treasure_hunt → room3d");

  c = d("description = \"first\"", "description = \"second\"\nmax_attempts = 5\njob_timeout = 75");
  EXPECT_EQ(Whats(c), (std::vector<std::string>{"description changed", "max_attempts 3 → 5",
                                                "job_timeout 1 min → 1 min 15 s"}));
  for (const auto& x : c) EXPECT_EQ(x.kind, Kind::kNoJobs);
}

TEST(SpecDiffTest, SampleChanges) {
  const std::string s = std::string(kBase) +
                        "[sample]\nsamples = 8\nalpha = { uniform = [0.05, 0.5] }\n"
                        "init = { int = [1, 4] }\n";
  const auto d = [&](const std::string& from, const std::string& to) {
    return Whats(DiffSweepSpecs(P(s), P(Edit(from, to, s))));
  };
  EXPECT_EQ(d("samples = 8", "samples = 16"), (std::vector<std::string>{"sample.samples 8 → 16"}));
  EXPECT_EQ(DiffSweepSpecs(P(s), P(Edit("samples = 8", "samples = 4", s)))[0].kind, Kind::kRemoves);
  EXPECT_EQ(d("samples = 8", "samples = 8\nsampler = \"random\""),
            (std::vector<std::string>{"sample.sampler sobol → random"}));
  EXPECT_EQ(d("samples = 8", "samples = 8\nsample_seed = 3"),
            (std::vector<std::string>{"sample.sample_seed 0 → 3"}));
  EXPECT_EQ(d("uniform = [0.05, 0.5]", "uniform = [0.05, 0.6]"),
            (std::vector<std::string>{"sample.alpha uniform [0.05, 0.5] → uniform [0.05, 0.6]"}));
  EXPECT_EQ(
      d("uniform = [0.05, 0.5]", "loguniform = [0.05, 0.5]"),
      (std::vector<std::string>{"sample.alpha uniform [0.05, 0.5] → loguniform [0.05, 0.5]"}));
  EXPECT_EQ(d("init = { int = [1, 4] }\n", ""),
            (std::vector<std::string>{"sample.init removed (was int [1, 4])"}));
  EXPECT_EQ(
      d("init = { int = [1, 4] }\n", "init = { int = [1, 4] }\ngamma = { choice = [0.5, 0.9] }\n"),
      (std::vector<std::string>{"sample.gamma added (choice [0.5, 0.9])"}));
  EXPECT_EQ(d("alpha = { uniform = [0.05, 0.5] }\ninit = { int = [1, 4] }\n",
              "init = { int = [1, 4] }\nalpha = { uniform = [0.05, 0.5] }\n"),
            (std::vector<std::string>{"the order of the sampled keys changed"}));
  EXPECT_EQ(Whats(DiffSweepSpecs(P(kBase), P(s))), (std::vector<std::string>{"[sample] added"}));
}

TEST(SpecDiffTest, GrowthPlanTakesOnlyAdditions) {
  // More seeds, a new grid value: the old jobs are all kept, the new ones added in order.
  GrowthPlan p = Plan(Edit("seeds = 10", "seeds = 20"));
  EXPECT_EQ(p.missing, 0u);
  EXPECT_EQ(p.added.size(), 40u);
  p = Plan(Edit("lambda = [0.0, 0.5]", "lambda = [0.0, 0.5, 0.75]"));
  EXPECT_EQ(p.missing, 0u);
  ASSERT_EQ(p.added.size(), 20u);
  EXPECT_EQ(p.added.front(), 40u);  // the new cells come last in row-major order
  // A changed episode count changes every job; fewer seeds drop some.
  EXPECT_EQ(Plan(Edit("episodes = 300", "episodes = 400")).missing, 40u);
  EXPECT_EQ(Plan(Edit("seeds = 10", "seeds = 5")).missing, 20u);
  // A fixed value equal to the default is no change of any job.
  EXPECT_EQ(Plan(Edit("C = 1.0", "C = 1.0\nalpha = 0.15")).missing, 0u);
  // More samples keep the earlier points.
  const std::string s =
      std::string(kBase) + "[sample]\nsamples = 4\nalpha = { uniform = [0.05, 0.5] }\n";
  auto more = ExpandSweep(P(Edit("samples = 4", "samples = 6", s)), FindTask);
  ASSERT_TRUE(more.ok());
  p = PlanGrowth(Ids(P(s)), *more);
  EXPECT_EQ(p.missing, 0u);
  EXPECT_EQ(p.added.size(), 2u * 4u * 10u);
  // A wider range moves every point.
  auto wider = ExpandSweep(P(Edit("[0.05, 0.5]", "[0.05, 0.6]", s)), FindTask);
  EXPECT_EQ(PlanGrowth(Ids(P(s)), *wider).missing, 160u);
}

TEST(SpecDiffTest, RefusalNamesTheDifference) {
  const std::string episodes = Edit("episodes = 300", "episodes = 400");
  EXPECT_EQ(GrowthRefusal("g", Plan(episodes).missing, Diff(episodes)),
            "sweep g already exists and this spec would change 40 of its jobs: episodes 300 → "
            "400; use a new sweep name (done jobs with the same parameters are reused)");
  const std::string fewer = Edit("seeds = 10", "seeds = 5", Edit("description = \"first\"", ""));
  EXPECT_EQ(GrowthRefusal("g", Plan(fewer).missing, Diff(fewer)),
            "sweep g already exists and this spec would drop 20 jobs: seeds 5..9 removed; use a "
            "new sweep name (done jobs with the same parameters are reused)");
  EXPECT_EQ(GrowthRefusal("g", 3, {}),
            "sweep g already exists and this spec would change 3 of its jobs: its jobs differ; "
            "use a new sweep name (done jobs with the same parameters are reused)");
}

}  // namespace
}  // namespace dpw
