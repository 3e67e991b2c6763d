// The dashboard's Api over a real results DB: the curves it serves are the numbers `plot`
// draws (the curve_stats view) and MeanCurves gives; answers are computed once for every
// client and again when another connection commits to the DB.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "coordinator/dashboard/api.h"
#include "tests/coordinator/synthetic_sweep.h"

namespace dpw::dashboard {
namespace {

using nlohmann::json;
using store_test::SyntheticSweep;
using store_test::TempDir;

std::unique_ptr<ResultsWriter> OpenFresh(const std::string& path) {
  auto s = ResultsWriter::Open(path);
  EXPECT_TRUE(s.ok()) << s.status().message();
  return s.ok() ? std::move(s).value() : nullptr;
}

void ExpectCurvesOf(ResultsReader& store, Api& api, const std::string& sweep, Metric metric) {
  const std::string name = metric == Metric::kTest ? "test" : "train";
  const Reply r = api.Handle("/api/sweeps/" + sweep + "/curves", {{"metric", name}});
  ASSERT_EQ(r.status, 200) << r.body;
  const json j = json::parse(r.body);
  EXPECT_EQ(j["metric"], name);
  auto view = store.CellCurves(sweep, metric);  // what `plot` draws
  auto fast = store.MeanCurves(sweep, metric);
  ASSERT_TRUE(view.ok() && fast.ok());
  ASSERT_EQ(j["cells"].size(), view->size());
  for (size_t c = 0; c < view->size(); ++c) {
    const json& cell = j["cells"][c];
    const CellCurve& v = (*view)[c];
    const CellCurve& f = (*fast)[c];
    ASSERT_EQ(cell["episode"].size(), v.points.size()) << c;
    for (size_t i = 0; i < v.points.size(); ++i) {
      EXPECT_EQ(cell["episode"][i].get<int64_t>(), v.points[i].episode);
      EXPECT_EQ(cell["n"][i].get<int64_t>(), v.points[i].n);
      const double mean = cell["mean"][i].get<double>();
      const double ci95 = cell["ci95"][i].get<double>();
      EXPECT_NEAR(mean, v.points[i].mean, 1e-12 * (1 + std::fabs(v.points[i].mean)));
      EXPECT_NEAR(ci95, v.points[i].ci95, 1e-9 * (1 + std::fabs(v.points[i].ci95)));
      EXPECT_EQ(mean, f.points[i].mean) << "the JSON round-trips MeanCurves' doubles";
      EXPECT_EQ(ci95, f.points[i].ci95);
    }
  }
}

TEST(DashboardApiTest, CurvesAreThePlotsNumbers) {
  TempDir dir;
  const std::string path = dir.File("r.db");
  auto store = OpenFresh(path);
  ASSERT_TRUE(store);
  SyntheticSweep sw;
  sw.seeds = 7;
  sw.eval_every = 4;
  sw.value = [](double lambda, int64_t init, int64_t seed, int64_t e) {
    return std::sin(0.3 * e + seed) * 100 + lambda * e + init;
  };
  AddSyntheticSweep(*store, sw);
  Api api(path, nullptr);
  ExpectCurvesOf(*store, api, sw.name, Metric::kTrain);
  ExpectCurvesOf(*store, api, sw.name, Metric::kTest);
}

TEST(DashboardApiTest, OneComputationForAllClientsUntilTheDbChanges) {
  TempDir dir;
  const std::string path = dir.File("r.db");
  auto store = OpenFresh(path);
  ASSERT_TRUE(store);
  SyntheticSweep a;
  a.name = "a";
  AddSyntheticSweep(*store, a);
  ASSERT_TRUE(store->SetSweepState("a", "done").ok());
  ASSERT_TRUE(store->Flush().ok());
  ReplyCache::Clock::time_point t{};
  Api api(path, nullptr, [&t] { return t; });
  const Reply first = api.Handle("/api/sweeps", {});
  ASSERT_EQ(first.status, 200) << first.body;
  for (int client = 0; client < 20; ++client)
    EXPECT_EQ(api.Handle("/api/sweeps", {}).body, first.body);
  EXPECT_EQ(api.computations(), 1);
  t += std::chrono::seconds(10);
  EXPECT_EQ(api.Handle("/api/sweeps", {}).body, first.body);
  EXPECT_EQ(api.computations(), 1) << "no sweep runs and nothing was committed";
  // Another connection commits: the next request after a second recomputes.
  SyntheticSweep b;
  b.name = "b";
  b.episodes = 21;
  AddSyntheticSweep(*store, b);
  ASSERT_TRUE(store->SetSweepState("b", "done").ok());
  ASSERT_TRUE(store->Flush().ok());
  EXPECT_EQ(api.Handle("/api/sweeps", {}).body, first.body) << "younger than a second";
  t += std::chrono::seconds(1);
  const json now = json::parse(api.Handle("/api/sweeps", {}).body);
  EXPECT_EQ(api.computations(), 2);
  ASSERT_EQ(now["sweeps"].size(), 2u);
  EXPECT_EQ(now["sweeps"][1]["name"], "b");
  // Other queries are other answers; a bad one is answered (and kept) like any other.
  EXPECT_EQ(api.Handle("/api/sweeps/a/cells", {{"last", "5"}}).status, 200);
  EXPECT_EQ(api.Handle("/api/sweeps/a/cells", {{"lats", "5"}}).status, 400);
  EXPECT_EQ(api.Handle("/api/sweeps/a/cells", {{"lats", "5"}}).status, 400);
  EXPECT_EQ(api.computations(), 4);
  EXPECT_EQ(api.Handle("/api/sweeps/nope", {}).status, 404);
  // A sweep marked running: its `running` flag depends on its coordinator's process, so
  // the list is computed again after a second even with nothing committed.
  ASSERT_TRUE(store->SetSweepState("b", "running").ok());
  ASSERT_TRUE(store->Flush().ok());
  t += std::chrono::seconds(1);
  const int64_t before = api.computations();
  api.Handle("/api/sweeps", {});
  t += std::chrono::seconds(1);
  api.Handle("/api/sweeps", {});
  EXPECT_EQ(api.computations(), before + 2);
}

// Finishes `job` of sweep "r": `episodes` curve rows, then done.
void FinishJob(ResultsWriter& store, const std::string& job, int64_t episodes) {
  std::vector<EpisodeStats> rows;
  for (int64_t e = 0; e < episodes; ++e) rows.push_back(store_test::Ep(e, 1.0, NAN));
  ASSERT_TRUE(store.JobAssigned(job, 1, "w").ok());
  ASSERT_TRUE(store.AppendCurve(job, rows.data(), rows.size()).ok());
  ASSERT_TRUE(store.JobDone(job, 1, 0.5).ok());
  ASSERT_TRUE(store.Flush().ok());
}

TEST(DashboardApiTest, ARunningSweepsSummaryCountsJobsEverySecondAndRowsEveryFive) {
  TempDir dir;
  const std::string path = dir.File("r.db");
  auto store = OpenFresh(path);
  ASSERT_TRUE(store);
  SyntheticSweep r;
  r.name = "r";
  r.done = false;
  AddSyntheticSweep(*store, r);
  ASSERT_TRUE(store->SetSweepState("r", "running").ok());
  ASSERT_TRUE(store->Flush().ok());
  auto jobs = store->ListJobs("r", JobState::kPending, 100);
  ASSERT_TRUE(jobs.ok() && jobs->size() == 12u);
  ReplyCache::Clock::time_point t{};
  Api api(path, nullptr, [&t] { return t; });
  auto summary = [&] {
    const Reply rep = api.Handle("/api/sweeps/r", {});
    EXPECT_EQ(rep.status, 200) << rep.body;
    return json::parse(rep.body);
  };
  json s = summary();
  EXPECT_EQ(s["jobs"]["done"], 0);
  EXPECT_EQ(s["jobs"]["pending"], 12);
  EXPECT_EQ(s["curve_rows"], 0);
  FinishJob(*store, (*jobs)[0].id, 20);
  t += std::chrono::seconds(1);
  s = summary();
  EXPECT_EQ(s["jobs"]["done"], 1) << "the job counts: read every second";
  EXPECT_EQ(s["jobs"]["pending"], 11);
  EXPECT_EQ(s["curve_rows"], 0) << "the stored rows: read 1 s ago";
  EXPECT_EQ(s["cpu_seconds"], 0.0);
  t += std::chrono::seconds(3);
  EXPECT_EQ(summary()["curve_rows"], 0) << "read 4 s ago";
  t += std::chrono::seconds(1);
  s = summary();
  EXPECT_EQ(s["curve_rows"], 20) << "5 s after they were read";
  EXPECT_EQ(s["cpu_seconds"], 0.5);
  // A sweep that does not run is read whole every time.
  FinishJob(*store, (*jobs)[1].id, 20);
  ASSERT_TRUE(store->SetSweepState("r", "done").ok());
  ASSERT_TRUE(store->Flush().ok());
  t += std::chrono::seconds(1);
  s = summary();
  EXPECT_EQ(s["jobs"]["done"], 2);
  EXPECT_EQ(s["curve_rows"], 40);
  EXPECT_EQ(s["cpu_seconds"], 1.0);
}

}  // namespace
}  // namespace dpw::dashboard
