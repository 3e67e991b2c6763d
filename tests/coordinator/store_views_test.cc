// Schema 5's views: every parameter of every task as a column (room3d's too), the task,
// stddev_test, CellCurves reading the standard deviations from them, the view columns
// kept in step with envs/' schemas, and the migration of an older file.
#include <gtest/gtest.h>

#include <algorithm>

#include "coordinator/store/schema.h"
#include "coordinator/store/sqlite_handle.h"
#include "coordinator/stats/student_t.h"
#include "tests/coordinator/store_test_util.h"

namespace dpw {
namespace {

using store_test::Ep;
using store_test::MakeSweep;
using store_test::OpenOrDie;
using store_test::RawDb;
using store_test::TempDir;

TEST(StoreViewColumns, TheStoreKnowsEveryParameterOfEveryTask) {
  const auto& cols = store::ViewParamColumns();
  for (const auto& name : TaskNames()) {
    const TaskSchema* task = FindTask(name);
    ASSERT_NE(task, nullptr);
    auto listed = std::find_if(store::TaskParamColumns().begin(), store::TaskParamColumns().end(),
                               [&](const auto& t) { return t.first == name; });
    ASSERT_NE(listed, store::TaskParamColumns().end()) << name;
    std::vector<std::string> names;
    for (const auto& d : task->params) names.push_back(d.name);
    EXPECT_EQ(listed->second, names) << name << ": update store::TaskParamColumns()";
    for (const auto& d : JobParamDefs(*task))
      EXPECT_NE(std::find(cols.begin(), cols.end(), d.name), cols.end()) << d.name;
  }
}

class StoreViewsV5 : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = dir_.File("r.db");
    store_ = OpenOrDie(path_);
    // A room3d sweep: shaping on|off, 3 seeds, test returns at episodes 1 and 3.
    SweepRecord s = MakeSweep("room", 6);
    s.task = "room3d";
    ASSERT_TRUE(store_->PutSweep(s).ok());
    for (const char* shaping : {"on", "off"})
      for (int seed = 0; seed < 3; ++seed) {
        std::map<std::string, ParamValue> cell = {{"shaping", std::string(shaping)}};
        auto given = cell;
        given["width"] = int64_t{40};
        given["height"] = int64_t{30};
        given["eval_every"] = int64_t{2};
        auto job = MakeJob(*FindTask("room3d"), given, seed, 4);
        ASSERT_TRUE(job.ok()) << job.status().message();
        NewJob nj;
        nj.job = *job;
        nj.id = JobId(nj.job);
        nj.cell = cell;
        jobs_.push_back(nj);
      }
    ASSERT_TRUE(store_->AddSweepJobs("room", jobs_).ok());
    for (size_t k = 0; k < jobs_.size(); ++k) {
      const double s = static_cast<double>(k);
      std::vector<EpisodeStats> rows = {Ep(0, s), Ep(1, s, 10 * s), Ep(2, s), Ep(3, s, s * s)};
      ASSERT_TRUE(store_->JobAssigned(jobs_[k].id, 1, "w").ok());
      ASSERT_TRUE(store_->AppendCurve(jobs_[k].id, rows.data(), rows.size()).ok());
      ASSERT_TRUE(store_->JobDone(jobs_[k].id, 1, 0.1).ok());
    }
    ASSERT_TRUE(store_->Flush().ok());
  }
  TempDir dir_;
  std::string path_;
  std::unique_ptr<ResultsStore> store_;
  std::vector<NewJob> jobs_;
};

double Sd(std::vector<double> x) {
  double m = 0;
  for (double v : x) m += v / static_cast<double>(x.size());
  double ss = 0;
  for (double v : x) ss += (v - m) * (v - m);
  return std::sqrt(ss / static_cast<double>(x.size() - 1));
}

TEST_F(StoreViewsV5, Room3dParametersAreColumnsOfEveryView) {
  RawDb db(path_);
  auto rows = db.Query(
      "SELECT shaping, width, height, room_size, flag_reward, task, variant, eval_every, "
      "seeds_done, stddev_test, ci95_test, episodes FROM cell_final WHERE sweep = 'room' ORDER BY "
      "first_position");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0][0].text, "on");
  EXPECT_EQ(rows[1][0].text, "off");
  EXPECT_EQ(rows[0][1].num, 40);
  EXPECT_EQ(rows[0][2].num, 30);
  EXPECT_GT(rows[0][3].num, 0);
  EXPECT_FALSE(rows[0][4].null);
  EXPECT_EQ(rows[0][5].text, "room3d");
  EXPECT_TRUE(rows[0][6].null);  // a treasure_hunt parameter
  EXPECT_EQ(rows[0][7].num, 2);
  EXPECT_EQ(rows[0][8].num, 3);
  // Each job's last test return is s²: jobs 0, 1, 2 → 0, 1, 4.
  EXPECT_NEAR(rows[0][9].num, Sd({0, 1, 4}), 1e-12);
  EXPECT_NEAR(rows[0][10].num, stats::StudentT95(2) * Sd({0, 1, 4}) / std::sqrt(3.0), 1e-12);
  EXPECT_EQ(rows[0][11].num, 4);
  EXPECT_EQ(db.One("SELECT count(*) FROM job_final WHERE shaping = 'off'").num, 3);
  EXPECT_EQ(db.One("SELECT count(*) FROM curve WHERE shaping = 'on' AND seed = 1").num, 4);
  EXPECT_EQ(db.One("SELECT task FROM curve LIMIT 1").text, "room3d");
  auto stats = db.Query(
      "SELECT n_test, mean_test, stddev_test, shaping, width FROM curve_stats WHERE sweep = 'room' "
      "AND episode = 1 ORDER BY shaping DESC");
  ASSERT_EQ(stats.size(), 2u);
  EXPECT_EQ(stats[0][3].text, "on");
  EXPECT_EQ(stats[0][0].num, 3);
  EXPECT_NEAR(stats[0][1].num, 10.0, 1e-12);  // 10·{0, 1, 2}
  EXPECT_NEAR(stats[0][2].num, Sd({0, 10, 20}), 1e-12);
  EXPECT_EQ(stats[0][4].num, 40);
}

TEST_F(StoreViewsV5, CellCurvesAndCellResultsTakeTheViewsStandardDeviations) {
  auto curves = store_->CellCurves("room", Metric::kTest);
  ASSERT_TRUE(curves.ok()) << curves.status().message();
  ASSERT_EQ(curves->size(), 2u);
  const CellCurve& on = (*curves)[0];
  EXPECT_EQ(on.sweep, "room");
  EXPECT_EQ(on.params.at("shaping"), ParamValue(std::string("on")));
  EXPECT_EQ(on.params.at("width"), ParamValue(int64_t{40}));
  ASSERT_EQ(on.points.size(), 2u);  // episodes 1 and 3
  EXPECT_NEAR(on.points[0].stddev, Sd({0, 10, 20}), 1e-12);
  EXPECT_NEAR(on.points[1].stddev, Sd({0, 1, 4}), 1e-12);
  RawDb db(path_);
  EXPECT_EQ(on.points[1].stddev,
            db.One("SELECT stddev_test FROM curve_stats WHERE sweep = 'room' AND shaping = 'on' "
                   "AND episode = 3")
                .num);
  auto cells = store_->CellResults("room");
  ASSERT_TRUE(cells.ok());
  ASSERT_EQ(cells->size(), 2u);
  EXPECT_EQ((*cells)[0].n_test, 3);
  EXPECT_NEAR((*cells)[0].stddev_test, Sd({0, 1, 4}), 1e-12);
  EXPECT_EQ((*cells)[0].episodes, 4);
  EXPECT_EQ((*cells)[1].params.at("shaping"), ParamValue(std::string("off")));
  EXPECT_EQ((*cells)[1].params.size(), JobParamDefs(*FindTask("room3d")).size());
}

TEST(StoreMigrationV5, AVersionThreeDbGetsTheNewViewsKeepingItsRows) {
  TempDir dir;
  const std::string path = dir.File("v3.db");
  ASSERT_TRUE(store_test::MakeDbOfVersion(path, 3));
  {
    RawDb raw(path);
    EXPECT_EQ(raw.One("PRAGMA user_version").num, 3);
    EXPECT_FALSE(raw.TryExec("SELECT stddev_test FROM cell_final"));
  }
  {
    auto rw = OpenOrDie(path);
    ASSERT_NE(rw, nullptr);
  }
  RawDb raw(path);
  EXPECT_EQ(raw.One("PRAGMA user_version").num, kStoreSchemaVersion);
  EXPECT_TRUE(raw.TryExec("SELECT stddev_test, shaping, variant, task FROM cell_final"));
  EXPECT_TRUE(raw.TryExec("SELECT shaping, seed, task FROM curve"));
  EXPECT_TRUE(raw.TryExec("SELECT shaping, task FROM job_final"));
  EXPECT_TRUE(raw.TryExec("SELECT stddev_test, room_size FROM curve_stats"));
  EXPECT_EQ(raw.One("SELECT count(*) FROM t95").num, 1000);
  EXPECT_EQ(raw.One("SELECT t FROM t95 WHERE df = 7").num, stats::StudentT95(7));
}

}  // namespace
}  // namespace dpw
