// ResultsReader::LoadSweep: a sweep's row with its stored spec parsed once, by the task
// registry; a stored spec that no longer parses keeps its record and says why.
#include <gtest/gtest.h>

#include <string>

#include "coordinator/spec/sweep_spec.h"
#include "coordinator/store/results_reader.h"
#include "coordinator/store/results_writer.h"
#include "envs/task_registry.h"
#include "tests/coordinator/store_test_util.h"

namespace dpw {
namespace {

using store_test::MakeSweep;
using store_test::OpenOrDie;
using store_test::OpenReaderOrDie;
using store_test::TempDir;

constexpr char kSpec[] =
    "name = \"a\"\ntask = \"treasure_hunt\"\nseeds = 2\nepisodes = 10\n"
    "description = \"two lambdas\"\n\n[grid]\nlambda = [0.25, 0.5]\n";

TEST(StoreLoadSweep, ParsesTheStoredSpecAsTheRegistryDoes) {
  TempDir dir;
  const std::string path = dir.File("r.db");
  {
    auto w = OpenOrDie(path);
    ASSERT_NE(w, nullptr);
    ASSERT_TRUE(w->PutSweep(MakeSweep("a", 4, kSpec)).ok());
  }
  auto r = OpenReaderOrDie(path);
  ASSERT_NE(r, nullptr);
  auto loaded = r->LoadSweep("a");
  ASSERT_TRUE(loaded.ok()) << loaded.status().message();
  ASSERT_TRUE(loaded->has_value());
  const LoadedSweep& s = **loaded;
  EXPECT_EQ(s.record.name, "a");
  EXPECT_EQ(s.record.spec, kSpec);
  ASSERT_TRUE(s.spec.ok()) << s.spec.status().message();
  auto direct = ParseSweepSpec(kSpec, FindTask, TaskNames());
  ASSERT_TRUE(direct.ok());
  EXPECT_EQ(s.spec->description, "two lambdas");
  EXPECT_EQ(s.spec->grid, direct->grid);
  EXPECT_EQ(s.spec->seeds, direct->seeds);
  EXPECT_EQ(s.spec->JobCount(), 4u);
}

TEST(StoreLoadSweep, UnknownSweepIsNulloptAndABadSpecKeepsItsRecord) {
  TempDir dir;
  const std::string path = dir.File("r.db");
  auto w = OpenOrDie(path);
  ASSERT_NE(w, nullptr);
  ASSERT_TRUE(w->PutSweep(MakeSweep("old", 1, "name = \"old\"\ntask = \"gone\"\n")).ok());
  auto none = w->LoadSweep("nope");
  ASSERT_TRUE(none.ok());
  EXPECT_FALSE(none->has_value());
  auto old = w->LoadSweep("old");
  ASSERT_TRUE(old.ok()) << old.status().message();
  ASSERT_TRUE(old->has_value());
  EXPECT_EQ((*old)->record.name, "old");
  ASSERT_FALSE((*old)->spec.ok());
  const Status want = ParseSweepSpec((*old)->record.spec, FindTask, TaskNames()).status();
  EXPECT_EQ((*old)->spec.status().code(), want.code());
  EXPECT_EQ((*old)->spec.status().message(), want.message());
  // ParseStoredSweep, for records read by ListSweeps, gives the same.
  auto all = w->ListSweeps();
  ASSERT_TRUE(all.ok());
  ASSERT_EQ(all->size(), 1u);
  const LoadedSweep listed = ParseStoredSweep((*all)[0]);
  EXPECT_EQ(listed.spec.status().message(), want.message());
}

}  // namespace
}  // namespace dpw
