// ResultsReader::CellResults against the cell_final view's SELECT: the same cells in the
// same order with the same numbers (to 1e-12 relative: the order of summation is free),
// on sweeps with shared, done, failed, running and pending jobs, a done job without rows,
// jobs with and without test returns, windows below and above the jobs' episodes,
// one-seed and equal-value cells, an id of another form than JobId's and memberships of
// no stored job; a sweep read with the whole jobs table and one with a lookup per member.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "coordinator/store/schema.h"
#include "tests/coordinator/store_test_util.h"

namespace dpw::store_test {
namespace {

// Returns the parameter values of the JSON object `text` (as the store writes them).
std::map<std::string, ParamValue> ValuesOf(const std::string& text) {
  std::map<std::string, ParamValue> out;
  const nlohmann::json j = nlohmann::json::parse(text);
  for (const auto& [k, v] : j.items()) {
    if (v.is_number_integer())
      out[k] = v.get<int64_t>();
    else if (v.is_number())
      out[k] = v.get<double>();
    else
      out[k] = v.get<std::string>();
  }
  return out;
}

// Expects `got` within 1e-12 relative of the view's `want`; a NULL of the view is NaN, or
// `if_null` where CellResults reports that instead (0 for the spread of one value).
void ExpectClose(double got, const Cell& want, double if_null, const std::string& what) {
  if (want.null) {
    if (std::isnan(if_null))
      EXPECT_TRUE(std::isnan(got)) << what << ": " << got;
    else
      EXPECT_EQ(got, if_null) << what;
    return;
  }
  EXPECT_LE(std::fabs(got - want.num), 1e-12 * std::fabs(want.num))
      << what << ": " << got << " vs the view's " << want.num;
}

// Checks CellResults(`sweep`, `window`) against the view's SELECT with that window.
// Returns the results (empty on a failure).
std::vector<CellResult> ExpectSameAsView(ResultsReader& store, RawDb& db, const std::string& sweep,
                                         int64_t window) {
  const std::string at = "sweep " + sweep + ", window " + std::to_string(window);
  const std::string cols =
      "cell, first_position, seeds_done, mean, stddev, ci95, n_test, mean_test, stddev_test, "
      "ci95_test, episodes, params";
  Rows view = db.Query("SELECT " + cols + " FROM (" +
                       store::CellFinalSelect(std::to_string(window), "'" + sweep + "'") +
                       ") ORDER BY first_position");
  if (window == 20) {  // the view itself
    Rows v20 = db.Query("SELECT " + cols + " FROM cell_final WHERE sweep = '" + sweep +
                        "' ORDER BY first_position");
    EXPECT_EQ(v20.size(), view.size()) << at;
    for (size_t c = 0; c < std::min(v20.size(), view.size()); ++c)
      for (size_t k = 0; k < view[c].size(); ++k) EXPECT_EQ(v20[c][k].text, view[c][k].text) << at;
  }
  auto got = store.CellResults(sweep, window);
  EXPECT_TRUE(got.ok()) << at << ": " << got.status().message();
  if (!got.ok()) return {};
  EXPECT_EQ(got->size(), view.size()) << at;
  if (got->size() != view.size()) return {};
  const double nan = std::nan("");
  for (size_t c = 0; c < view.size(); ++c) {
    const auto& v = view[c];
    const CellResult& r = (*got)[c];
    const std::string what = at + ", cell " + v[0].text;
    EXPECT_EQ(r.sweep, sweep) << what;
    EXPECT_EQ(r.cell, ValuesOf(v[0].text)) << what;
    EXPECT_EQ(r.seeds_done, static_cast<int64_t>(v[2].num)) << what;
    const double one = r.seeds_done == 1 ? 0.0 : nan;
    ExpectClose(r.mean, v[3], nan, what + " mean");
    ExpectClose(r.stddev, v[4], one, what + " stddev");
    ExpectClose(r.ci95, v[5], one, what + " ci95");
    EXPECT_EQ(r.n_test, static_cast<int64_t>(v[6].num)) << what;
    const double one_test = r.n_test == 1 ? 0.0 : nan;
    ExpectClose(r.mean_test, v[7], nan, what + " mean_test");
    ExpectClose(r.stddev_test, v[8], one_test, what + " stddev_test");
    ExpectClose(r.ci95_test, v[9], one_test, what + " ci95_test");
    EXPECT_EQ(r.episodes, static_cast<int64_t>(v[10].num)) << what;
    EXPECT_EQ(r.params, ValuesOf(v[11].text)) << what;
  }
  return std::move(got).value();
}

enum class End { kDone, kDoneWithoutRows, kFailed, kRunning, kPending };

class StoreCellResults : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = dir_.File("r.db");
    store_ = OpenOrDie(path_);
    ASSERT_NE(store_, nullptr);
  }

  // Runs job `j` to `end` with `episodes` rows of train returns from `train` (a test
  // return every `eval_every`-th episode when > 0).
  void Run(const NewJob& j, End end, int64_t episodes, int64_t eval_every,
           const std::function<double()>& train) {
    if (end == End::kPending) return;
    ASSERT_TRUE(store_->JobAssigned(j.id, 1, "w").ok());
    std::vector<EpisodeStats> rows;
    if (end != End::kDoneWithoutRows) {
      for (int64_t e = 0; e < episodes; ++e) {
        const double v = train();
        const bool eval = eval_every > 0 && (e + 1) % eval_every == 0;
        rows.push_back(Ep(e, v, eval ? v / 2 + 1.0 / 3 : NAN));
      }
      ASSERT_TRUE(store_->AppendCurve(j.id, rows.data(), rows.size()).ok());
    }
    if (end == End::kDone || end == End::kDoneWithoutRows) {
      ASSERT_TRUE(store_->JobDone(j.id, 1, 0.5).ok());
    }
    if (end == End::kFailed) {
      ASSERT_TRUE(store_->JobFailed(j.id, 3, "x").ok());
    }
  }

  TempDir dir_;
  std::string path_;
  std::unique_ptr<ResultsWriter> store_;
};

TEST_F(StoreCellResults, EqualTheViewOnMixedSweeps) {
  std::mt19937_64 rng(20261223);
  std::uniform_real_distribution<double> value(-50.0, 150.0);
  const auto train = [&] { return value(rng); };
  const auto pick = [&]() {
    const int r = static_cast<int>(rng() % 20);
    return r < 11 ? End::kDone : r < 13 ? End::kFailed : r < 16 ? End::kRunning : End::kPending;
  };
  // Sweep "a": λ × init cells of 7 seeds, 12 episodes; test returns in the init 1 cells.
  std::vector<NewJob> a;
  std::vector<std::pair<NewJob, End>> runs;
  std::vector<NewJob> shared;  // the λ = 0.5 jobs, members of "b" too
  for (double lambda : {0.0, 0.5, 0.9})
    for (int64_t init : {int64_t{1}, int64_t{5}})
      for (int64_t seed = 0; seed < 7; ++seed) {
        NewJob j = MakeNewJob({{"lambda", lambda}, {"init", init}}, seed, 12,
                              {{"eval_every", int64_t{init == 1 ? 3 : 0}}});
        a.push_back(j);
        // λ = 0.9, init 5: no job done; one done job without rows elsewhere.
        End end = lambda == 0.9 && init == 5 ? End::kPending : pick();
        if (lambda == 0.0 && init == 5 && seed == 2) end = End::kDoneWithoutRows;
        runs.emplace_back(j, end);
        if (lambda == 0.5) shared.push_back(j);
      }
  // A one-seed cell, and a cell whose final values are all equal.
  const NewJob one =
      MakeNewJob({{"lambda", 0.75}, {"init", int64_t{1}}}, 0, 12, {{"eval_every", int64_t{4}}});
  a.push_back(one);
  std::vector<NewJob> flat;
  for (int64_t seed = 0; seed < 4; ++seed) {
    flat.push_back(MakeNewJob({{"lambda", 0.25}, {"init", int64_t{1}}}, seed, 12,
                              {{"eval_every", int64_t{2}}}));
    a.push_back(flat.back());
  }
  ASSERT_TRUE(store_->PutSweep(MakeSweep("a", static_cast<int64_t>(a.size()))).ok());
  ASSERT_TRUE(store_->AddSweepJobs("a", a).ok());
  for (const auto& [j, end] : runs) {
    const int64_t eval = std::get<int64_t>(j.job.params.values().at("eval_every"));
    Run(j, end, 12, eval, train);
  }
  Run(one, End::kDone, 12, 4, train);
  for (const NewJob& j : flat) Run(j, End::kDone, 12, 2, [] { return 3.25; });

  // Sweep "b": a cell of its own first (later keys), then λ = 0.5 holding a's jobs of both
  // inits (the representative is one of them) and new ones of 30 episodes.
  std::vector<NewJob> b, b_new;
  for (int64_t seed = 0; seed < 3; ++seed) {
    NewJob j = MakeNewJob({{"lambda", 0.95}}, seed, 5, {{"init", int64_t{3}}});
    b.push_back(j);
    b_new.push_back(j);
  }
  for (NewJob j : shared) {
    j.cell = {{"lambda", 0.5}};
    b.push_back(j);
  }
  for (int64_t seed = 7; seed < 10; ++seed) {
    NewJob j =
        MakeNewJob({{"lambda", 0.5}}, seed, 30, {{"init", int64_t{1}}, {"eval_every", int64_t{7}}});
    b.push_back(j);
    b_new.push_back(j);
  }
  ASSERT_TRUE(store_->PutSweep(MakeSweep("b", static_cast<int64_t>(b.size()))).ok());
  ASSERT_TRUE(store_->AddSweepJobs("b", b).ok());
  for (const NewJob& j : b_new) {
    const int64_t episodes = j.job.episodes;
    const auto& params = j.job.params.values();
    const auto it = params.find("eval_every");
    Run(j, End::kDone, episodes, it == params.end() ? 0 : std::get<int64_t>(it->second), train);
  }
  // Sweep "c": few members for the jobs stored, so each member's job is looked up by id.
  NewJob c_own = MakeNewJob({{"lambda", 0.5}}, 11, 12, {{"init", int64_t{5}}});
  ASSERT_TRUE(store_->PutSweep(MakeSweep("c", 4)).ok());
  std::vector<NewJob> c{shared[0], shared[8], c_own};
  for (NewJob& j : c) j.cell = {{"lambda", 0.5}};
  ASSERT_TRUE(store_->AddSweepJobs("c", c).ok());
  int64_t c_done = 2;  // c_own and Odd-job
  for (const auto& [j, end] : runs)
    if ((j.id == shared[0].id || j.id == shared[8].id) && end == End::kDone) ++c_done;
  Run(c_own, End::kDone, 12, 0, train);
  ASSERT_TRUE(store_->Flush().ok());
  {
    // What the API cannot write: a done job whose id is not 32 hex digits (it sorts
    // between the digits and the letters), in "a" and "c", and memberships of a job that
    // is not stored (the view's join leaves them out, and a cell of only those).
    RawDb raw(path_, /*read_only=*/false);
    raw.Exec(
        "INSERT INTO jobs(id, task, seed, episodes, params, state) SELECT 'Odd-job', task, 77, "
        "12, params, 'done' FROM jobs WHERE id = '" +
        a[0].id + "'");
    for (int e = 0; e < 12; ++e)
      raw.Exec("INSERT INTO curve_rows VALUES ((SELECT key FROM jobs WHERE id = 'Odd-job'), " +
               std::to_string(e) + ", " + std::to_string(7.5 * e - 11) + ", " +
               (e % 3 == 2 ? "0.125" : "NULL") + ", 1, 1, 1)");
    raw.Exec(
        "INSERT INTO sweep_jobs VALUES ('a', 'Odd-job', 1000, '{\"init\":1,\"lambda\":0.0}'), "
        "('a', 'no-such-job', 1001, '{\"init\":1,\"lambda\":0.0}'), "
        "('a', 'no-such-job-2', 1002, '{\"init\":9,\"lambda\":0.0}'), "
        "('c', 'Odd-job', 10, '{\"lambda\":0.5}'), "
        "('c', 'no-such-job', 11, '{\"lambda\":0.0}')");
  }

  RawDb db(path_);
  for (int64_t window : {1, 3, 12, 20, 50}) {
    std::vector<CellResult> ra = ExpectSameAsView(*store_, db, "a", window);
    std::vector<CellResult> rb = ExpectSameAsView(*store_, db, "b", window);
    std::vector<CellResult> rc = ExpectSameAsView(*store_, db, "c", window);
    ASSERT_EQ(ra.size(), 8u);
    ASSERT_EQ(rb.size(), 2u);
    ASSERT_EQ(rc.size(), 1u);
    EXPECT_EQ(rc[0].seeds_done, c_done);
    // The cases are there: no done job, one seed, equal values, no test returns.
    const auto find = [&](double lambda, int64_t init) -> const CellResult& {
      for (const CellResult& r : ra)
        if (r.cell == std::map<std::string, ParamValue>{{"init", init}, {"lambda", lambda}})
          return r;
      ADD_FAILURE() << "no cell " << lambda << ", " << init;
      return ra[0];
    };
    EXPECT_EQ(find(0.9, 5).seeds_done, 0);
    EXPECT_EQ(find(0.75, 1).seeds_done, 1);
    EXPECT_EQ(find(0.75, 1).n_test, 1);
    EXPECT_EQ(find(0.25, 1).seeds_done, 4);
    EXPECT_EQ(find(0.25, 1).stddev, 0.0);
    EXPECT_EQ(find(0.25, 1).stddev_test, 0.0);
    EXPECT_GT(find(0.0, 5).seeds_done, 1);
    EXPECT_EQ(find(0.0, 5).n_test, 0);
    EXPECT_GT(find(0.0, 1).n_test, 1);
    EXPECT_EQ(rb[0].cell, (std::map<std::string, ParamValue>{{"lambda", 0.95}}));
    EXPECT_EQ(rb[0].seeds_done, 3);
    EXPECT_EQ(rb[1].episodes, 30);
    EXPECT_EQ(rb[1].params.at("init"), ParamValue(int64_t{1}));  // a's first λ = 0.5 job
  }
  // A read-only connection gives the same.
  auto reader = OpenReaderOrDie(path_);
  ASSERT_NE(reader, nullptr);
  ExpectSameAsView(*reader, db, "b", 20);
  EXPECT_EQ(store_->CellResults("nope").status().code(), Status::Code::kNotFound);
  EXPECT_EQ(store_->CellResults("a", 0).status().code(), Status::Code::kInvalidArgument);
}

}  // namespace
}  // namespace dpw::store_test
