#include "coordinator/analysis/failure_list.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "tests/coordinator/store_test_util.h"

namespace dpw {
namespace {

FailedJob Job() {
  FailedJob f;
  f.id = "1a2b3c4d5e6f708192a3b4c5d6e7f809";
  f.seed = 3;
  f.cell = {{"variant", std::string("hole")}, {"lambda", 0.5}, {"alpha", 0.125}};
  f.attempts = 3;
  f.error = "no progress for 0.2 s (job timeout)";
  return f;
}

TEST(FailureLineTest, CellKeysInSpecOrderThenSeedErrorIdAttempts) {
  EXPECT_EQ(FailureLine(Job(), {"lambda", "variant", "alpha"}),
            "lambda=0.5 variant=hole alpha=0.125 seed=3: no progress for 0.2 s (job timeout) "
            "(job 1a2b3c4d…, 3 attempts)");
  // Keys the order does not name come after, by name.
  EXPECT_EQ(FailureLine(Job(), {"variant"}),
            "variant=hole alpha=0.125 lambda=0.5 seed=3: no progress for 0.2 s (job timeout) "
            "(job 1a2b3c4d…, 3 attempts)");
  FailedJob one = Job();
  one.cell.clear();
  one.attempts = 1;
  one.error = "bad\nline";
  const std::string line = FailureLine(one, {});
  EXPECT_EQ(line.find('\n'), std::string::npos) << line;
  EXPECT_EQ(line.rfind("seed=3: bad", 0), 0u) << line;
  EXPECT_NE(line.find("(job 1a2b3c4d…, 1 attempt)"), std::string::npos) << line;
}

TEST(FailureLineTest, WriteFailuresListsAtMostTheLimit) {
  store_test::TempDir dir;
  auto store = store_test::OpenOrDie(dir.File("r.db"));
  ASSERT_TRUE(store->PutSweep(store_test::MakeSweep("s", 3)).ok());
  std::vector<NewJob> jobs;
  for (int seed = 0; seed < 3; ++seed)
    jobs.push_back(store_test::MakeNewJob({{"lambda", 0.5}}, seed, 4));
  ASSERT_TRUE(store->AddSweepJobs("s", jobs).ok());
  for (const auto& j : jobs) {
    ASSERT_TRUE(store->JobAssigned(j.id, 1, "w").ok());
    ASSERT_TRUE(store->JobFailed(j.id, 1, "boom").ok());
  }
  ASSERT_TRUE(store->Flush().ok());
  char* buf = nullptr;
  size_t len = 0;
  std::FILE* out = open_memstream(&buf, &len);
  int64_t n = 0;
  ASSERT_TRUE(WriteFailures(*store, "s", {"lambda"}, 2, out, &n).ok());
  std::fclose(out);
  const std::string text(buf, len);
  std::free(buf);
  EXPECT_EQ(n, 3);
  EXPECT_EQ(text.rfind("3 job(s) failed:\n  lambda=0.5 seed=0: boom (job ", 0), 0u) << text;
  EXPECT_NE(text.find("\n  lambda=0.5 seed=1: boom (job "), std::string::npos) << text;
  EXPECT_EQ(text.find("seed=2"), std::string::npos) << text;
  EXPECT_NE(text.find("  … and 1 more\n"), std::string::npos) << text;
}

}  // namespace
}  // namespace dpw
