#include "common/job_id.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "envs/task_registry.h"

namespace dpw {
namespace {

const TaskSchema& Schema() {
  const TaskSchema* t = FindTask("treasure_hunt");
  EXPECT_NE(t, nullptr);
  return *t;
}

Job Make(const std::map<std::string, ParamValue>& given, int64_t seed = 1, int64_t episodes = 300) {
  auto job = MakeJob(Schema(), given, seed, episodes);
  EXPECT_TRUE(job.ok()) << job.status().message();
  return job.value();
}

// Returns a valid value of `def` that differs from its default.
ParamValue OtherValidValue(const ParamDef& def) {
  if (def.kind == ParamKind::kChoice) {
    const auto& d = std::get<std::string>(def.default_value);
    return def.choices.front() == d ? def.choices.back() : def.choices.front();
  }
  if (def.kind == ParamKind::kInt) return std::get<int64_t>(def.default_value) + 1;
  const double d = std::get<double>(def.default_value);
  for (const double v : {d + 0.5, d / 2, 0.5}) {
    if (v != d && def.Check(v).ok()) return v;
  }
  ADD_FAILURE() << def.name << ": no other valid value";
  return d;
}

bool IsLowerHex32(const std::string& s) {
  if (s.size() != 32) return false;
  for (char c : s)
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  return true;
}

TEST(Fnv1a128Test, KnownValues) {
  EXPECT_EQ(Fnv1a128Hex(""), "6c62272e07bb014262b821756295c58d");
  EXPECT_EQ(Fnv1a128Hex("a"), "d228cb696f1a8caf78912b704e4a8964");
  EXPECT_NE(Fnv1a128Hex("ab"), Fnv1a128Hex("ba"));
}

TEST(CanonicalJobEncodingTest, HeaderThenParamsInNameOrder) {
  const std::string enc = CanonicalJobEncoding(Make({{"lambda", 0.5}}));
  EXPECT_EQ(enc.rfind("task=treasure_hunt\nseed=1\nepisodes=300\nC=1\n", 0), 0u) << enc;
  EXPECT_NE(enc.find("\nlambda=0.5\n"), std::string::npos) << enc;
  EXPECT_NE(enc.find("\nlambda_action=0.5\n"), std::string::npos) << enc;
  EXPECT_NE(enc.find("\ninit=1\n"), std::string::npos) << enc;
  EXPECT_NE(enc.find("\nvariant=plain\n"), std::string::npos) << enc;
  EXPECT_EQ(enc.back(), '\n');
  // One line per parameter after the three header lines.
  const size_t lines = static_cast<size_t>(std::count(enc.begin(), enc.end(), '\n'));
  EXPECT_EQ(lines, 3 + JobParamDefs(Schema()).size());
}

TEST(CanonicalJobEncodingTest, EscapesSeparatorsInStrings) {
  Job a = Make({});
  Job b = a;
  a.task = "x\nseed=2";
  b.task = "x";
  const std::string enc = CanonicalJobEncoding(a);
  EXPECT_EQ(enc.rfind("task=x%0Aseed%3D2\nseed=1\n", 0), 0u) << enc;
  EXPECT_NE(JobId(a), JobId(b));
  Job c = a;
  c.task = "100%";
  EXPECT_EQ(CanonicalJobEncoding(c).rfind("task=100%25\n", 0), 0u);
}

TEST(JobIdTest, PinnedEncodingAndIdIndependentOfSchemas) {
  // Pins the encoding and the hash: changing either changes every stored id.
  const std::vector<ParamDef> defs = {
      RealParam("x", 0.1, -1e308, false, 1e308, false, ""),
      IntParam("n", 3, 0, 10, ""),
      ChoiceParam("mode", "a=b", {"a=b", "c"}, ""),
  };
  auto params = ParamSet::Build(defs, {});
  ASSERT_TRUE(params.ok());
  Job job;
  job.task = "t";
  job.params = params.value();
  job.seed = 5;
  job.episodes = 20;
  EXPECT_EQ(CanonicalJobEncoding(job),
            "task=t\nseed=5\nepisodes=20\nmode=a%3Db\nn=3\nx=0.10000000000000001\n");
  EXPECT_EQ(JobId(job), Fnv1a128Hex(CanonicalJobEncoding(job)));
  EXPECT_EQ(JobId(job), "a494b48f72094f49648ad88760348909");
}

TEST(JobIdTest, PinnedValueForTreasureHuntJob) {
  // Also changes when the treasure_hunt schema gains or changes a parameter default.
  const Job job = Make({{"lambda", 0.25}, {"variant", std::string("hole")}}, 7, 300);
  EXPECT_EQ(JobId(job), "6a2f35746fb919d8ad354972a58b4261");
}

TEST(JobIdTest, IsThirtyTwoLowercaseHexDigits) {
  EXPECT_TRUE(IsLowerHex32(JobId(Make({}))));
  EXPECT_TRUE(IsLowerHex32(JobId(Make({{"variant", std::string("noise")}}, 12345, 1))));
}

TEST(JobIdTest, EqualForEquivalentJobs) {
  const std::string id = JobId(Make({{"alpha", 0.5}, {"lambda", 0.25}}));
  EXPECT_EQ(JobId(Make({{"lambda", 0.25}, {"alpha", 0.5}})), id);
  EXPECT_EQ(JobId(Make({{"alpha", 0.50}, {"lambda", 0.250}})), id);
  EXPECT_EQ(JobId(Make({{"alpha", 0.5}, {"lambda", 0.25}, {"lambda_action", 0.25}})), id);
  // C is real: an integer 1 is the real 1, which is also its default.
  EXPECT_EQ(JobId(Make({{"C", int64_t{1}}})), JobId(Make({})));
  EXPECT_EQ(JobId(Make({{"C", 1.0}})), JobId(Make({})));
  // An integer parameter given as an integral real is the same integer.
  EXPECT_EQ(JobId(Make({{"init", 5.0}})), JobId(Make({{"init", int64_t{5}}})));
}

TEST(JobIdTest, DiffersWhenAnythingDiffers) {
  const Job base = Make({});
  const std::string id = JobId(base);
  EXPECT_NE(JobId(Make({}, 2)), id);
  EXPECT_NE(JobId(Make({}, 1, 301)), id);
  Job other_task = base;
  other_task.task = "treasure_hunt2";
  EXPECT_NE(JobId(other_task), id);
  // Every single parameter changed to a different valid value changes the id.
  std::set<std::string> ids = {id};
  for (const ParamDef& def : JobParamDefs(Schema())) {
    const ParamValue v = OtherValidValue(def);
    const Job changed = Make({{def.name, v}});
    ASSERT_NE(CanonicalJobEncoding(changed), CanonicalJobEncoding(base)) << def.name;
    EXPECT_TRUE(ids.insert(JobId(changed)).second) << def.name;
  }
}

TEST(JobIdTest, StableAcrossCalls) {
  const Job job = Make({{"gamma", 0.9}}, 42, 1000);
  EXPECT_EQ(JobId(job), JobId(job));
  EXPECT_EQ(JobId(job), JobId(Make({{"gamma", 0.9}}, 42, 1000)));
}

}  // namespace
}  // namespace dpw
