// `results` and `export`: the sweep and every parameter (fixed and varied) as columns in
// the task schema's order, several sweeps in one report, exports that concatenate, and
// the final-window text that follows the real window.
#include "coordinator/analysis/report.h"

#include <gtest/gtest.h>
#include <stdio.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/coordinator/synthetic_sweep.h"

namespace dpw {
namespace {

using store_test::AddGridSweep;
using store_test::GridSweep;
using store_test::OpenOrDie;
using store_test::TempDir;

// What the command layer passes: treasure_hunt's parameters in its schema's order.
SweepKeys TreasureHuntKeys() {
  SweepKeys k;
  for (const auto& d : JobParamDefs(*FindTask("treasure_hunt"))) k.params.push_back(d.name);
  return k;
}

std::string Join(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ",") + n;
  return s;
}

class ReportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    store_ = OpenOrDie(dir_.File("results.db"));
    GridSweep hole;
    hole.name = "hole";
    hole.grid = {{"lambda", {0.0, 0.5}}};
    hole.fixed = {{"variant", std::string("hole")}, {"C", 2.0}};
    hole.episodes = 15;
    AddGridSweep(*store_, hole);
    GridSweep plain;
    plain.name = "plain";
    plain.grid = {{"init", {int64_t{1}, int64_t{5}}}};
    plain.episodes = 30;
    AddGridSweep(*store_, plain);
  }
  std::string Export(const std::vector<std::string>& sweeps, ReportFormat f) {
    ReportOptions o;
    o.sweeps = sweeps;
    o.keys = TreasureHuntKeys();
    return Capture([&](FILE* out) { return WriteExport(*store_, o, f, out); });
  }
  std::string Results(const std::vector<std::string>& sweeps, ReportFormat f) {
    ReportOptions o;
    o.sweeps = sweeps;
    o.keys = TreasureHuntKeys();
    return Capture([&](FILE* out) { return WriteResults(*store_, o, f, out); });
  }
  template <class F>
  std::string Capture(F&& write) {
    char* buf = nullptr;
    size_t size = 0;
    FILE* f = open_memstream(&buf, &size);
    Status s = write(f);
    std::fclose(f);
    std::string out(buf, size);
    free(buf);
    EXPECT_TRUE(s.ok()) << s.message();
    return out;
  }
  TempDir dir_;
  std::unique_ptr<ResultsWriter> store_;
};

TEST_F(ReportTest, ExportHasTheSweepAndEveryParameterInSchemaOrder) {
  const std::string params = Join(TreasureHuntKeys().params);
  EXPECT_EQ(params.rfind("C,lambda,lambda_action,alpha,gamma,init,q_init,state_rule,eval_every,"
                         "eval_episodes,variant,room_size,",
                         0),
            0u)
      << params;
  const std::string hole = Export({"hole"}, ReportFormat::kCsv);
  const std::string header = "sweep,job_id,seed," + params +
                             ",episode,train_return,test_return,steps,n_states,n_actions\n";
  EXPECT_EQ(hole.rfind(header, 0), 0u) << hole.substr(0, 400);
  // The fixed values are there: variant hole, C 2, the defaults.
  std::istringstream lines(hole);
  std::string line;
  std::getline(lines, line);
  std::getline(lines, line);
  EXPECT_EQ(line.rfind("hole,", 0), 0u) << line;
  EXPECT_NE(line.find(",2,0,0,0.15,0.85,1,0,global,0,10,hole,15,"), std::string::npos) << line;
  EXPECT_EQ(std::count(hole.begin(), hole.end(), '\n'), 1 + 2 * 3 * 15);

  // Two exports of one task have one header: they concatenate.
  const std::string plain = Export({"plain"}, ReportFormat::kCsv);
  EXPECT_EQ(plain.rfind(header, 0), 0u);
  // Both at once: the same rows as the two exports, one header.
  const std::string both = Export({"hole", "plain"}, ReportFormat::kCsv);
  EXPECT_EQ(both, hole + plain.substr(header.size()));

  const auto json = nlohmann::json::parse(Export({"hole", "plain"}, ReportFormat::kJson));
  ASSERT_EQ(json.size(), 2u * 3 * 15 + 2u * 3 * 30);
  EXPECT_EQ(json[0]["sweep"], "hole");
  EXPECT_EQ(json[0]["variant"], "hole");
  EXPECT_EQ(json[0]["C"], 2.0);
  EXPECT_EQ(json.back()["sweep"], "plain");
  EXPECT_EQ(json.back()["init"], 5);
  EXPECT_EQ(json.back()["variant"], "plain");
}

TEST_F(ReportTest, ResultsHaveEveryParameterAndTheRealWindow) {
  const std::string csv = Results({"hole", "plain"}, ReportFormat::kCsv);
  const std::string header = "sweep," + Join(TreasureHuntKeys().params) +
                             ",seeds_done,final_window,final_mean,final_stddev,final_ci95,"
                             "test_n,test_mean,test_stddev,test_ci95\n";
  EXPECT_EQ(csv.rfind(header, 0), 0u) << csv.substr(0, 400);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 4);
  EXPECT_NE(csv.find("\nhole,2,0,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\nplain,1,0,"), std::string::npos) << csv;
  // final_window: min(20, episodes).
  EXPECT_NE(csv.find(",3,15,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",3,20,"), std::string::npos) << csv;

  const auto json = nlohmann::json::parse(Results({"hole"}, ReportFormat::kJson));
  EXPECT_EQ(json["sweep"], "hole");
  ASSERT_EQ(json["cells"].size(), 2u);
  EXPECT_EQ(json["cells"][0]["variant"], "hole");
  EXPECT_EQ(json["cells"][1]["lambda"], 0.5);
  EXPECT_EQ(json["cells"][0]["seeds_done"], 3);
  EXPECT_TRUE(json["cells"][0]["test_mean"].is_null());
  // Mean over episodes 0..14 of e + seed, seeds 0..2: 7 + 1.
  EXPECT_DOUBLE_EQ(json["cells"][0]["final_mean"].get<double>(), 8.0);

  const std::string table = Results({"hole"}, ReportFormat::kTable);
  EXPECT_EQ(table.rfind("sweep hole: final return = each job's mean train return over the last "
                        "15 episodes (all of them); mean ± 95% CI",
                        0),
            0u)
      << table;
  EXPECT_NE(table.find("\nfixed: C=2, alpha=0.15, gamma=0.85, init=1, "), std::string::npos)
      << table;
  EXPECT_NE(table.find("variant=hole"), std::string::npos) << table;
  EXPECT_NE(table.find("\nlambda  seeds  final return\n0           3   8.00 ± "), std::string::npos)
      << table;
  const std::string both = Results({"hole", "plain"}, ReportFormat::kTable);
  EXPECT_NE(both.find("\nsweep  C  init  variant  lambda  seeds"), std::string::npos) << both;
  EXPECT_EQ(both.find("fixed: C="), std::string::npos) << both;
}

}  // namespace
}  // namespace dpw
