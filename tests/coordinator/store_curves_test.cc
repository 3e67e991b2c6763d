// ResultsReader::MeanCurves against the curve_stats view (CellCurves): the same cells in
// the same order, the same points, the same numbers up to the order of summation.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "tests/coordinator/synthetic_sweep.h"

namespace dpw::store_test {
namespace {

void ExpectSameCurves(ResultsReader& store, const std::string& sweep, Metric metric) {
  auto view = store.CellCurves(sweep, metric);
  auto fast = store.MeanCurves(sweep, metric);
  ASSERT_TRUE(view.ok()) << view.status().message();
  ASSERT_TRUE(fast.ok()) << fast.status().message();
  ASSERT_EQ(fast->size(), view->size());
  for (size_t c = 0; c < view->size(); ++c) {
    const CellCurve& a = (*view)[c];
    const CellCurve& b = (*fast)[c];
    EXPECT_EQ(b.cell, a.cell) << c;
    EXPECT_EQ(b.lambda, a.lambda) << c;
    ASSERT_EQ(b.points.size(), a.points.size()) << c;
    for (size_t i = 0; i < a.points.size(); ++i) {
      const CurvePoint& p = a.points[i];
      const CurvePoint& q = b.points[i];
      EXPECT_EQ(q.episode, p.episode);
      EXPECT_EQ(q.n, p.n);
      EXPECT_NEAR(q.mean, p.mean, 1e-12 * (1 + std::fabs(p.mean)));
      EXPECT_NEAR(q.stddev, p.stddev, 1e-9 * (1 + std::fabs(p.stddev)));
      EXPECT_NEAR(q.ci95, p.ci95, 1e-9 * (1 + std::fabs(p.ci95)));
    }
  }
}

// A fresh DB in a temporary directory.
std::unique_ptr<ResultsWriter> OpenFresh(const TempDir& dir) {
  auto s = ResultsWriter::Open(dir.File("r.db"));
  EXPECT_TRUE(s.ok()) << s.status().message();
  return s.ok() ? std::move(s).value() : nullptr;
}

TEST(StoreCurvesTest, MeanCurvesEqualTheViewForTrainAndTest) {
  TempDir dir;
  auto store = OpenFresh(dir);
  ASSERT_TRUE(store);
  SyntheticSweep sw;
  sw.seeds = 5;
  sw.eval_every = 4;
  sw.value = [](double lambda, int64_t init, int64_t seed, int64_t e) {
    return std::sin(0.3 * e + seed) * 100 + lambda * e + init;
  };
  AddSyntheticSweep(*store, sw);
  ExpectSameCurves(*store, sw.name, Metric::kTrain);
  ExpectSameCurves(*store, sw.name, Metric::kTest);
}

TEST(StoreCurvesTest, ParallelRangesEqualTheView) {
  // Enough done jobs (520) for MeanCurves to read them in two or more ranges on their own
  // connections wherever the machine has two cores or more.
  TempDir dir;
  auto store = OpenFresh(dir);
  ASSERT_TRUE(store);
  SyntheticSweep sw;
  sw.seeds = 130;
  sw.eval_every = 5;
  sw.value = [](double lambda, int64_t init, int64_t seed, int64_t e) {
    return std::cos(0.7 * e + 3.0 * seed) * 50 + lambda * e * init;
  };
  AddSyntheticSweep(*store, sw);
  ExpectSameCurves(*store, sw.name, Metric::kTrain);
  ExpectSameCurves(*store, sw.name, Metric::kTest);
}

TEST(StoreCurvesTest, OneSeedEqualValuesAndUnfinishedJobs) {
  TempDir dir;
  auto store = OpenFresh(dir);
  ASSERT_TRUE(store);
  SyntheticSweep one;
  one.name = "one";
  one.seeds = 1;
  AddSyntheticSweep(*store, one);
  ExpectSameCurves(*store, "one", Metric::kTrain);
  auto c = store->MeanCurves("one", Metric::kTrain);
  ASSERT_TRUE(c.ok());
  EXPECT_EQ((*c)[0].points[3].ci95, 0.0) << "no band with one seed";
  SyntheticSweep flat;
  flat.name = "flat";
  flat.episodes = 21;  // other jobs than "one"'s
  flat.value = [](double, int64_t, int64_t, int64_t) { return 7.25; };
  AddSyntheticSweep(*store, flat);
  auto f = store->MeanCurves("flat", Metric::kTrain);
  ASSERT_TRUE(f.ok());
  EXPECT_EQ((*f)[0].points[0].stddev, 0.0) << "exactly 0 when every value is equal";
  SyntheticSweep pending;
  pending.name = "pending";
  pending.episodes = 22;
  pending.done = false;
  AddSyntheticSweep(*store, pending);
  auto p = store->MeanCurves("pending", Metric::kTrain);
  ASSERT_TRUE(p.ok());
  EXPECT_TRUE(p->empty());
  EXPECT_EQ(store->MeanCurves("nope", Metric::kTrain).status().code(), Status::Code::kNotFound);
}

}  // namespace
}  // namespace dpw::store_test
