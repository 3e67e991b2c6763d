// Sweep specs with a [sample] table: parsing (each rule), the points and the expansion.
#include "coordinator/spec/sweep_sample.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "common/job_id.h"
#include "coordinator/spec/sweep_spec.h"
#include "envs/task_registry.h"

namespace dpw {
namespace {

using ::testing::HasSubstr;

constexpr char kHead[] = R"(name = "s1"
task = "treasure_hunt"
seeds = 2
episodes = 10
)";

StatusOr<SweepSpec> Parse(const std::string& tail) {
  return ParseSweepSpec(kHead + tail, FindTask, TaskNames());
}

SweepSpec MustParse(const std::string& tail) {
  auto spec = Parse(tail);
  EXPECT_TRUE(spec.ok()) << spec.status().message() << "\n" << tail;
  return spec.ok() ? *spec : SweepSpec{};
}

std::string ErrorOf(const std::string& tail) {
  auto spec = Parse(tail);
  if (spec.ok()) {
    ADD_FAILURE() << "parsed:\n" << tail;
    return "";
  }
  EXPECT_EQ(spec.status().code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(spec.status().message().find('\n'), std::string::npos);
  return spec.status().message();
}

std::vector<SweepJob> Expand(const SweepSpec& spec) {
  auto jobs = ExpandSweep(spec, FindTask);
  EXPECT_TRUE(jobs.ok()) << jobs.status().message();
  return jobs.ok() ? *jobs : std::vector<SweepJob>{};
}

TEST(SampleParseTest, SubTablesAndInlineTablesAreTheSame) {
  const SweepSpec a = MustParse(
      "[sample]\nsamples = 8\nsampler = \"random\"\nsample_seed = 5\n"
      "[sample.alpha]\nuniform = [0.05, 0.5]\n[sample.C]\nloguniform = [0.1, 10]\n");
  const SweepSpec b = MustParse(
      "[sample]\nsamples = 8\nsampler = \"random\"\nsample_seed = 5\n"
      "alpha = { uniform = [0.05, 0.5] }\nC = { loguniform = [0.1, 10] }\n");
  for (const SweepSpec* s : {&a, &b}) {
    EXPECT_EQ(s->samples, 8);
    EXPECT_EQ(s->sampler, "random");
    EXPECT_EQ(s->sample_seed, 5u);
    ASSERT_EQ(s->sample.size(), 2u);
    EXPECT_EQ(s->sample[0].key, "alpha");  // file order
    EXPECT_EQ(s->sample[0].dist, SampledParam::Dist::kUniform);
    EXPECT_EQ(s->sample[0].lo, 0.05);
    EXPECT_EQ(s->sample[0].hi, 0.5);
    EXPECT_EQ(s->sample[1].key, "C");
    EXPECT_EQ(s->sample[1].dist, SampledParam::Dist::kLogUniform);
  }
  const auto ja = ExpandSweep(a, FindTask), jb = ExpandSweep(b, FindTask);
  ASSERT_TRUE(ja.ok() && jb.ok());
  ASSERT_EQ(ja->size(), 16u);
  for (size_t i = 0; i < ja->size(); ++i) EXPECT_EQ((*ja)[i].id, (*jb)[i].id);
}

TEST(SampleParseTest, DefaultsAndOtherDistributions) {
  const SweepSpec s = MustParse(
      "[sample]\nsamples = 4\ninit = { int = [1, 5] }\nvariant = { choice = [\"plain\", \"hole\"] "
      "}\n"
      "gamma = { choice = [0.5, 0.9] }\n");
  EXPECT_EQ(s.sampler, "sobol");
  EXPECT_EQ(s.sample_seed, 0u);
  ASSERT_EQ(s.sample.size(), 3u);
  EXPECT_EQ(s.sample[0].dist, SampledParam::Dist::kInt);
  EXPECT_EQ(s.sample[0].lo, 1.0);
  EXPECT_EQ(s.sample[0].hi, 5.0);
  EXPECT_EQ(s.sample[1].choices,
            (std::vector<ParamValue>{std::string("plain"), std::string("hole")}));
  EXPECT_EQ(s.sample[2].choices, (std::vector<ParamValue>{0.5, 0.9}));
  EXPECT_EQ(s.JobCount(), 4u * 2u);
  // Without [sample] nothing changes.
  const SweepSpec plain = MustParse("[grid]\nlambda = [0.0, 0.5]\n");
  EXPECT_TRUE(plain.sample.empty());
  EXPECT_EQ(plain.JobCount(), 4u);
}

TEST(SampleParseTest, EachRuleHasItsError) {
  const std::string u = "alpha = { uniform = [0.05, 0.5] }\n";
  EXPECT_EQ(ErrorOf("[sample]\n" + u),
            "sample.samples: required key is missing (must be an "
            "integer in [1, 1000000])");
  EXPECT_THAT(ErrorOf("[sample]\nsamples = 0\n" + u),
              HasSubstr("sample.samples: must be an integer in [1, 1000000], got 0"));
  EXPECT_THAT(ErrorOf("[sample]\nsamples = 1000001\n" + u), HasSubstr("sample.samples: "));
  EXPECT_THAT(ErrorOf("[sample]\nsamples = 2\nsampler = \"halton\"\n" + u),
              HasSubstr("sample.sampler: must be \"sobol\" or \"random\", got 'halton'"));
  EXPECT_THAT(ErrorOf("[sample]\nsamples = 2\nsample_seed = -1\n" + u),
              HasSubstr("sample.sample_seed: must be an integer in [0, "));
  EXPECT_THAT(ErrorOf("[sample]\nsamples = 2\n"), HasSubstr("sample: no parameter to sample"));
  EXPECT_THAT(ErrorOf("sample = 3\n"), HasSubstr("sample: must be a table"));
  EXPECT_THAT(ErrorOf("[sample]\nsamples = 2\nbogus = { uniform = [0, 1] }\n"),
              HasSubstr("sample.bogus: unknown parameter for task treasure_hunt"));
  EXPECT_THAT(ErrorOf("[params]\nalpha = 0.1\n[sample]\nsamples = 2\n" + u),
              HasSubstr("sample.alpha: also given in [params]"));
  EXPECT_THAT(ErrorOf("[grid]\nalpha = [0.1]\n[sample]\nsamples = 2\n" + u),
              HasSubstr("sample.alpha: also given in [grid]"));
  EXPECT_THAT(ErrorOf("[sample]\nsamples = 2\nalpha = [0.1, 0.2]\n"),
              HasSubstr("sample.alpha: must be a table with one of uniform = [lo, hi]"));
  EXPECT_THAT(ErrorOf("[sample]\nsamples = 2\nalpha = { uniform = [0.1, 0.2], int = [1, 2] }\n"),
              HasSubstr("sample.alpha: must be a table with one of"));
  EXPECT_THAT(ErrorOf("[sample]\nsamples = 2\nalpha = { normal = [0.1, 0.2] }\n"),
              HasSubstr("sample.alpha.normal: unknown distribution (allowed: uniform, "
                        "loguniform, int, choice)"));
  EXPECT_THAT(ErrorOf("[sample]\nsamples = 2\nalpha = { uniform = [0.1] }\n"),
              HasSubstr("sample.alpha.uniform: must be a list [lo, hi] of two numbers"));
  EXPECT_THAT(ErrorOf("[sample]\nsamples = 2\nalpha = { uniform = [0.5, 0.1] }\n"),
              HasSubstr("sample.alpha.uniform: lo must be below hi"));
  EXPECT_THAT(ErrorOf("[sample]\nsamples = 2\nalpha = { uniform = [0.5, \"x\"] }\n"),
              HasSubstr("sample.alpha.uniform[1]: must be a number, got 'x'"));
  // Both ends are values of the parameter: α ∈ (0, 1].
  EXPECT_THAT(ErrorOf("[sample]\nsamples = 2\nalpha = { uniform = [0.0, 0.5] }\n"),
              HasSubstr("sample.alpha.uniform[0]: "));
  EXPECT_THAT(ErrorOf("[sample]\nsamples = 2\nalpha = { uniform = [0.5, 1.5] }\n"),
              HasSubstr("sample.alpha.uniform[1]: "));
  EXPECT_THAT(ErrorOf("[sample]\nsamples = 2\nq_init = { loguniform = [-1, 1] }\n"),
              HasSubstr("sample.q_init.loguniform: lo must be > 0 for a log-uniform range"));
  EXPECT_THAT(ErrorOf("[sample]\nsamples = 2\ninit = { uniform = [1, 5] }\n"),
              HasSubstr("sample.init.uniform: is for real parameters; init is an integer "
                        "parameter (use int = [lo, hi] or choice)"));
  EXPECT_THAT(ErrorOf("[sample]\nsamples = 2\nalpha = { int = [1, 5] }\n"),
              HasSubstr("sample.alpha.int: is for integer parameters; alpha is a real parameter"));
  EXPECT_THAT(ErrorOf("[sample]\nsamples = 2\nvariant = { uniform = [1, 5] }\n"),
              HasSubstr("sample.variant.uniform: is for real parameters; variant is a choice"));
  EXPECT_THAT(ErrorOf("[sample]\nsamples = 2\ninit = { int = [1, 2.5] }\n"),
              HasSubstr("sample.init.int[1]: must be an integer, got 2.5"));
  EXPECT_THAT(ErrorOf("[sample]\nsamples = 2\ninit = { int = [0, 5] }\n"),
              HasSubstr("sample.init.int[0]: "));
  EXPECT_THAT(ErrorOf("[sample]\nsamples = 2\nvariant = { choice = [] }\n"),
              HasSubstr("sample.variant.choice: must be a non-empty list"));
  EXPECT_THAT(ErrorOf("[sample]\nsamples = 2\nvariant = { choice = [\"plain\", \"plain\"] }\n"),
              HasSubstr("sample.variant.choice[1]: duplicate value plain"));
  EXPECT_THAT(ErrorOf("[sample]\nsamples = 2\nvariant = { choice = [\"nope\"] }\n"),
              HasSubstr("sample.variant.choice[0]: "));
}

TEST(SampleParseTest, JobLimitCountsSamplesBeforeExpansion) {
  EXPECT_THAT(ErrorOf("[grid]\nlambda = [0.0, 0.5]\n[sample]\nsamples = 250001\n"
                      "alpha = { uniform = [0.05, 0.5] }\n"),
              HasSubstr("sample: 1000004 jobs exceed the limit of 1000000"));
  const SweepSpec ok = MustParse(
      "[grid]\nlambda = [0.0, 0.5]\n[sample]\nsamples = 250000\n"
      "alpha = { uniform = [0.05, 0.5] }\n");
  EXPECT_EQ(ok.JobCount(), 1000000u);
}

TEST(SampleParseTest, SobolHasAtMost32Keys) {
  // A task of 40 real parameters p0 … p39.
  TaskSchema wide{"wide", "test task", {}, nullptr};
  for (int i = 0; i < 40; ++i)
    wide.params.push_back(RealParam("p" + std::to_string(i), 0.5, 0, false, 1, false, "test"));
  const TaskLookup find = [&](const std::string& name) { return name == "wide" ? &wide : nullptr; };
  std::string text =
      "name = \"w\"\ntask = \"wide\"\nseeds = 1\nepisodes = 1\n[sample]\nsamples = 2\n";
  for (int i = 0; i < 32; ++i) text += "p" + std::to_string(i) + " = { uniform = [0.1, 0.9] }\n";
  auto ok = ParseSweepSpec(text, find);
  ASSERT_TRUE(ok.ok()) << ok.status().message();
  EXPECT_EQ(ExpandSweep(*ok, find)->size(), 2u);
  text += "p32 = { uniform = [0.1, 0.9] }\n";
  auto bad = ParseSweepSpec(text, find);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().message(),
            "sample: 33 sampled parameters exceed 32, the dimensions of "
            "the Sobol sampler (use sampler = \"random\")");
  // Keys after the sampled ones are still [sample]'s: the random sampler takes any number.
  auto random = ParseSweepSpec(text + "sampler = \"random\"\n", find);
  ASSERT_TRUE(random.ok()) << random.status().message();
  EXPECT_EQ(SamplePoints(*random).size(), 2u);
}

TEST(SampleValueTest, MapsUnitIntervalToEachDistribution) {
  SampledParam u{"alpha", SampledParam::Dist::kUniform, 0.1, 0.5, {}};
  EXPECT_EQ(SampleValue(u, 0.0), ParamValue(0.1));
  EXPECT_EQ(SampleValue(u, 0.5), ParamValue(0.1 + 0.5 * 0.4));
  SampledParam lg{"C", SampledParam::Dist::kLogUniform, 0.1, 10, {}};
  EXPECT_NEAR(std::get<double>(SampleValue(lg, 0.5)), 1.0, 1e-15);
  EXPECT_NEAR(std::get<double>(SampleValue(lg, 0.25)), std::sqrt(0.1), 1e-15);
  EXPECT_LE(std::get<double>(SampleValue(lg, 1.0 - 0x1.0p-53)), 10.0);
  EXPECT_GE(std::get<double>(SampleValue(lg, 0.0)), 0.1);
  SampledParam in{"init", SampledParam::Dist::kInt, 1, 5, {}};
  EXPECT_EQ(SampleValue(in, 0.0), ParamValue(int64_t{1}));
  EXPECT_EQ(SampleValue(in, 0.199), ParamValue(int64_t{1}));
  EXPECT_EQ(SampleValue(in, 0.2), ParamValue(int64_t{2}));
  EXPECT_EQ(SampleValue(in, 1.0 - 0x1.0p-53), ParamValue(int64_t{5}));
  SampledParam ch{"variant",
                  SampledParam::Dist::kChoice,
                  0,
                  0,
                  {std::string("a"), std::string("b"), std::string("c")}};
  EXPECT_EQ(SampleValue(ch, 0.0), ParamValue(std::string("a")));
  EXPECT_EQ(SampleValue(ch, 0.34), ParamValue(std::string("b")));
  EXPECT_EQ(SampleValue(ch, 1.0 - 0x1.0p-53), ParamValue(std::string("c")));
}

TEST(SamplePointsTest, AreAPureFunctionOfTheSpecAndInRange) {
  for (const char* sampler : {"sobol", "random"}) {
    const std::string tail =
        std::string("[sample]\nsamples = 64\nsampler = \"") + sampler +
        "\"\nalpha = { uniform = [0.05, 0.5] }\nC = { loguniform = [0.1, 10] }\n";
    const SweepSpec a = MustParse(tail), b = MustParse("# another text\n" + tail);
    const auto pa = SamplePoints(a), pb = SamplePoints(b);
    ASSERT_EQ(pa.size(), 64u) << sampler;
    EXPECT_EQ(pa, pb);
    for (const auto& p : pa) {
      EXPECT_GE(std::get<double>(p[0]), 0.05);
      EXPECT_LE(std::get<double>(p[0]), 0.5);
      EXPECT_GE(std::get<double>(p[1]), 0.1);
      EXPECT_LE(std::get<double>(p[1]), 10.0);
    }
    // Another seed, other points.
    const SweepSpec c = MustParse(tail + "sample_seed = 1\n");
    EXPECT_NE(SamplePoints(c), pa) << sampler;
  }
}

TEST(SamplePointsTest, SobolPointsStratifyEachKey) {
  // 64 scrambled Sobol points: one in each 1/64 of alpha's range.
  const SweepSpec s = MustParse(
      "[sample]\nsamples = 64\nalpha = { uniform = [0.0625, 0.5625] }\n"
      "gamma = { uniform = [0.0, 0.5] }\n");
  std::set<int> bins_a, bins_g;
  for (const auto& p : SamplePoints(s)) {
    bins_a.insert(static_cast<int>((std::get<double>(p[0]) - 0.0625) * 2 * 64));
    bins_g.insert(static_cast<int>(std::get<double>(p[1]) * 2 * 64));
  }
  EXPECT_EQ(bins_a.size(), 64u);
  EXPECT_EQ(bins_g.size(), 64u);
}

TEST(SamplePointsTest, MoreSamplesKeepTheEarlierPoints) {
  for (const char* sampler : {"sobol", "random"}) {
    const std::string keys = std::string("sampler = \"") + sampler +
                             "\"\nalpha = { uniform = [0.05, 0.5] }\ninit = { int = [1, 1000] }\n";
    const auto few = SamplePoints(MustParse("[sample]\nsamples = 10\n" + keys));
    const auto many = SamplePoints(MustParse("[sample]\nsamples = 37\n" + keys));
    ASSERT_EQ(few.size(), 10u);
    ASSERT_EQ(many.size(), 37u);
    for (size_t i = 0; i < few.size(); ++i) EXPECT_EQ(few[i], many[i]) << sampler << " " << i;
  }
}

TEST(SamplePointsTest, EqualPointsAreDroppedAfterDrawing) {
  // init ∈ {1, 2} and a choice of two: at most 4 distinct points of 16 draws.
  const SweepSpec s = MustParse(
      "[sample]\nsamples = 16\ninit = { int = [1, 2] }\n"
      "variant = { choice = [\"plain\", \"hole\"] }\n");
  const auto points = SamplePoints(s);
  EXPECT_EQ(points.size(), 4u);
  EXPECT_EQ(std::set<std::vector<ParamValue>>(points.begin(), points.end()).size(), 4u);
  const auto jobs = Expand(s);
  EXPECT_EQ(jobs.size(), 4u * 2u);  // × 2 seeds
  std::set<std::string> ids;
  for (const auto& j : jobs) ids.insert(j.id);
  EXPECT_EQ(ids.size(), jobs.size());
}

TEST(SampleExpandTest, GridCellsTimesSamplePointsTimesSeeds) {
  const SweepSpec s = MustParse(
      "[grid]\nlambda = [0.0, 0.5]\n[sample]\nsamples = 3\n"
      "alpha = { uniform = [0.05, 0.5] }\n");
  const auto points = SamplePoints(s);
  ASSERT_EQ(points.size(), 3u);
  const auto jobs = Expand(s);
  ASSERT_EQ(jobs.size(), 2u * 3u * 2u);
  size_t i = 0;
  for (double lambda : {0.0, 0.5})
    for (size_t p = 0; p < 3; ++p)
      for (uint64_t seed : {0u, 1u}) {
        SCOPED_TRACE(i);
        const SweepJob& j = jobs[i++];
        EXPECT_EQ(j.job.params.Real("lambda"), lambda);
        EXPECT_EQ(ParamValue(j.job.params.Real("alpha")), points[p][0]);
        EXPECT_EQ(j.job.seed, seed);
        EXPECT_EQ(j.cell,
                  (std::map<std::string, ParamValue>{{"lambda", lambda}, {"alpha", points[p][0]}}));
        EXPECT_EQ(j.id, JobId(j.job));
      }
  EXPECT_EQ(CellKeys(s), (std::vector<std::string>{"lambda", "alpha"}));
}

TEST(SampleExpandTest, IdsAreStableAndMoreSamplesOnlyAddJobs) {
  const std::string keys = "alpha = { uniform = [0.05, 0.5] }\nC = { loguniform = [0.1, 10] }\n";
  const auto few = Expand(MustParse("[sample]\nsamples = 5\n" + keys));
  const auto again =
      Expand(MustParse("[sample]\nC = { loguniform = [0.1, 10] }\n"
                       "samples = 5\nalpha = { uniform = [0.05, 0.5] }\n"));
  const auto many = Expand(MustParse("[sample]\nsamples = 9\n" + keys));
  std::set<std::string> ids_many;
  for (const auto& j : many) ids_many.insert(j.id);
  for (const auto& j : few) EXPECT_TRUE(ids_many.count(j.id)) << j.id;
  // The key order of [sample] is the coordinates' order: another order, other points.
  std::set<std::string> ids_again;
  for (const auto& j : again) ids_again.insert(j.id);
  EXPECT_NE(ids_again, std::set<std::string>(ids_many.begin(), ids_many.end()));
  // A frozen id: sampled values enter the id with every bit, so an id computed here must
  // never change across hosts or builds.
  ASSERT_FALSE(few.empty());
  EXPECT_EQ(few[0].id, "98a777788056c61095d2d81b74f01c49")
      << ParamValueToString(few[0].cell.at("alpha")) << " "
      << ParamValueToString(few[0].cell.at("C"));
}

TEST(SampleExpandTest, ACrossFieldRuleBrokenByAPointNamesIt) {
  // The camera must be below the walls (1.5 m): every point above is refused, naming it.
  auto spec = ParseSweepSpec(
      "name = \"r\"\ntask = \"room3d\"\nseeds = 1\nepisodes = 1\n[params]\nwall_height = "
      "1.5\nflag_height = 1.0\n"
      "[sample]\nsamples = 8\neye_height = { uniform = [1.0, 1.75] }\n",
      FindTask, TaskNames());
  ASSERT_TRUE(spec.ok()) << spec.status().message();  // the first point (lo) is fine
  auto jobs = ExpandSweep(*spec, FindTask);
  ASSERT_FALSE(jobs.ok());
  EXPECT_THAT(
      jobs.status().message(),
      ::testing::MatchesRegex("sample point [0-9] \\(eye_height=1\\.[5-7][0-9]*\\): .*eye_height, "
                              "wall_height: the camera .*"));
}

TEST(SampleExampleTest, ExamplesSampledTomlParsesAndExpands) {
  auto spec =
      LoadSweepSpec(std::string(DPW_SOURCE_DIR) + "/examples/sampled.toml", FindTask, TaskNames());
  ASSERT_TRUE(spec.ok()) << spec.status().message();
  auto jobs = ExpandSweep(*spec, FindTask);
  ASSERT_TRUE(jobs.ok()) << jobs.status().message();
  EXPECT_EQ(jobs->size(), 2u * 8u * 4u);
  EXPECT_EQ(CellKeys(*spec), (std::vector<std::string>{"lambda", "alpha"}));
}

}  // namespace
}  // namespace dpw
