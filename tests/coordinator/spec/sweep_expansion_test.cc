// SweepExpansion: job i computed from its index is the job ExpandSweep's order puts there,
// with the id JobId gives it, for grids, sample points and seed lists.
#include "coordinator/spec/sweep_expansion.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "common/job_id.h"
#include "coordinator/spec/sweep_sample.h"
#include "coordinator/spec/sweep_spec.h"
#include "envs/task_registry.h"

namespace dpw {
namespace {

using ::testing::HasSubstr;

SweepSpec MustParse(const std::string& text) {
  auto spec = ParseSweepSpec(text, FindTask, TaskNames());
  EXPECT_TRUE(spec.ok()) << spec.status().message();
  return spec.ok() ? *spec : SweepSpec{};
}

// The expansion as nested loops over grid cells (row-major, last key fastest), sample
// points and seeds, each job made and hashed on its own: the reference.
std::vector<SweepJob> Reference(const SweepSpec& spec) {
  const TaskSchema* schema = FindTask(spec.task);
  std::vector<std::vector<ParamValue>> points = SamplePoints(spec);
  if (spec.sample.empty()) points.assign(1, {});
  std::vector<SweepJob> out;
  std::vector<size_t> index(spec.grid.size(), 0);
  for (;;) {
    for (const auto& point : points) {
      std::map<std::string, ParamValue> cell;
      for (size_t k = 0; k < spec.grid.size(); ++k)
        cell[spec.grid[k].first] = spec.grid[k].second[index[k]];
      for (size_t k = 0; k < spec.sample.size(); ++k) cell[spec.sample[k].key] = point[k];
      for (const uint64_t seed : spec.seeds) {
        std::map<std::string, ParamValue> given = spec.params;
        for (const auto& [k, v] : cell) given[k] = v;
        auto job = MakeJob(*schema, given, static_cast<int64_t>(seed), spec.episodes);
        EXPECT_TRUE(job.ok());
        out.push_back({JobId(*job), *job, cell});
      }
    }
    size_t k = spec.grid.size();
    while (k > 0 && ++index[k - 1] == spec.grid[k - 1].second.size()) index[--k] = 0;
    if (k == 0) break;
  }
  return out;
}

void ExpectSameAsReference(const std::string& text) {
  const SweepSpec spec = MustParse(text);
  const std::vector<SweepJob> ref = Reference(spec);
  auto e = SweepExpansion::Make(spec, FindTask);
  ASSERT_TRUE(e.ok()) << e.status().message();
  ASSERT_EQ(e->size(), ref.size());
  auto listed = ExpandSweep(spec, FindTask);
  ASSERT_TRUE(listed.ok());
  ASSERT_EQ(listed->size(), ref.size());
  for (uint64_t i = 0; i < ref.size(); ++i) {
    SCOPED_TRACE("job " + std::to_string(i));
    EXPECT_EQ(e->IdAt(i), ref[i].id);
    const Job job = e->JobAt(i);
    EXPECT_EQ(JobId(job), ref[i].id);
    EXPECT_EQ(job.seed, ref[i].job.seed);
    EXPECT_EQ(job.params.values(), ref[i].job.params.values());
    EXPECT_EQ(e->Cell(i / e->seeds()), ref[i].cell);
    EXPECT_EQ((*listed)[i].id, ref[i].id);
    EXPECT_EQ((*listed)[i].cell, ref[i].cell);
    EXPECT_EQ(JobId((*listed)[i].job), ref[i].id);
  }
}

TEST(SweepExpansionTest, GridCellsAndSeedsInExpandSweepOrder) {
  ExpectSameAsReference(R"(name = "g"
task = "treasure_hunt"
seeds = 3
episodes = 5
[params]
C = 2.0
[grid]
lambda = [0.0, 0.25, 0.5]
variant = ["plain", "hole"]
init = [1, 5]
)");
}

TEST(SweepExpansionTest, SamplePointsAndSeedListsAndIndicesInReverseOrder) {
  const std::string text = R"(name = "s"
task = "treasure_hunt"
seeds = [7, 3, 11]
episodes = 4
[grid]
variant = ["plain", "noise"]
[sample]
samples = 6
alpha = { uniform = [0.05, 0.5] }
init = { int = [1, 2] }
)";
  ExpectSameAsReference(text);
  // Random access (the cached cell changes every call) gives the same jobs.
  const SweepSpec spec = MustParse(text);
  const std::vector<SweepJob> ref = Reference(spec);
  auto e = SweepExpansion::Make(spec, FindTask);
  ASSERT_TRUE(e.ok());
  for (uint64_t i = ref.size(); i-- > 0;) EXPECT_EQ(e->IdAt(i), ref[i].id);
}

TEST(SweepExpansionTest, NoGridOneCell) {
  ExpectSameAsReference(R"(name = "n"
task = "treasure_hunt"
seeds = 4
episodes = 2
)");
}

TEST(SweepExpansionTest, CellIdsMatchJobIdForAnySeed) {
  const SweepSpec spec = MustParse(R"(name = "n"
task = "treasure_hunt"
seeds = 1
episodes = 2
[params]
variant = "hole_noise"
)");
  auto e = SweepExpansion::Make(spec, FindTask);
  ASSERT_TRUE(e.ok());
  Job job = e->CellJob(0);
  const CellJobIds ids(job);
  for (const uint64_t seed : {0ull, 1ull, 9ull, 10ull, 123456789ull, 18446744073709551615ull}) {
    job.seed = seed;
    EXPECT_EQ(ids.Id(seed), JobId(job)) << seed;
  }
}

TEST(SweepExpansionTest, IndexFindsEveryJobByIdAndNothingElse) {
  const SweepSpec spec = MustParse(R"(name = "g"
task = "treasure_hunt"
seeds = 5
episodes = 3
[grid]
lambda = [0.0, 0.5]
variant = ["plain", "hole", "noise"]
)");
  auto e = SweepExpansion::Make(spec, FindTask);
  ASSERT_TRUE(e.ok());
  const SweepJobIndex index(*e);
  ASSERT_EQ(index.size(), 30u);
  for (uint64_t i = 0; i < e->size(); ++i) EXPECT_EQ(index.Find(e->IdAt(i)), i);
  Job other = e->JobAt(0);
  other.seed = 5;  // not a seed of the spec
  EXPECT_EQ(index.Find(JobId(other)), std::nullopt);
  EXPECT_EQ(index.Find("not an id"), std::nullopt);
  EXPECT_EQ(index.Find(std::string(32, 'G')), std::nullopt);
}

TEST(SweepExpansionTest, UnknownTaskFails) {
  SweepSpec spec = MustParse(R"(name = "n"
task = "treasure_hunt"
seeds = 1
episodes = 2
)");
  spec.task = "nope";
  auto e = SweepExpansion::Make(spec, FindTask);
  ASSERT_FALSE(e.ok());
  EXPECT_THAT(e.status().message(), HasSubstr("unknown task"));
}

}  // namespace
}  // namespace dpw
