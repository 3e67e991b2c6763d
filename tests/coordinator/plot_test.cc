// `plot`: layout, the generated files, real gnuplot runs (PNG header, SVG series), and
// that every error leaves no file behind.
#include "coordinator/analysis/plot.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "coordinator/stats/student_t.h"
#include "tests/coordinator/synthetic_sweep.h"

namespace dpw {
namespace {

using store_test::AddSyntheticSweep;
using store_test::OpenOrDie;
using store_test::ReadBytes;
using store_test::SyntheticSweep;
using store_test::TempDir;

std::vector<std::string> Files(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

uint32_t BigEndian32(const std::string& b, size_t at) {
  return (static_cast<uint32_t>(static_cast<unsigned char>(b[at])) << 24) |
         (static_cast<uint32_t>(static_cast<unsigned char>(b[at + 1])) << 16) |
         (static_cast<uint32_t>(static_cast<unsigned char>(b[at + 2])) << 8) |
         static_cast<uint32_t>(static_cast<unsigned char>(b[at + 3]));
}

size_t Count(const std::string& text, const std::string& needle) {
  size_t n = 0;
  for (size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

CellCurve Curve(std::map<std::string, ParamValue> cell, double lambda) {
  CellCurve c;
  c.cell = std::move(cell);
  c.lambda = lambda;
  c.points.push_back({0, 1, 1.0, 0.0, 0.0});
  return c;
}

class PlotTest : public ::testing::Test {
 protected:
  void SetUp() override {
    db_ = dir_.File("results.db");
    store_ = OpenOrDie(db_);
  }
  PlotOptions Options(const std::string& figure, const std::string& sweep = "synthetic") {
    PlotOptions o;
    o.out = dir_.File(figure);
    o.sweep = sweep;
    o.db = db_;
    return o;
  }
  TempDir dir_;
  std::string db_;
  std::unique_ptr<ResultsStore> store_;
};

TEST(LayoutPlot, QuickstartGridIsVariantRowsByInitColumns) {
  // Cells as the quickstart spec expands them: variant, lambda, init (innermost).
  std::vector<CellCurve> curves;
  for (const char* v : {"plain", "noise", "hole", "hole_noise"})
    for (double l : {0.0, 0.25, 0.5})
      for (int64_t i : {1, 5})
        curves.push_back(Curve({{"variant", std::string(v)}, {"lambda", l}, {"init", i}}, l));
  const PlotLayout layout = LayoutPlot(curves);
  EXPECT_EQ(layout.dims, (std::vector<std::string>{"variant", "init"}));
  EXPECT_EQ(layout.rows, 4);
  EXPECT_EQ(layout.cols, 2);
  ASSERT_EQ(layout.panels.size(), 8u);
  EXPECT_EQ(layout.panels[0].title, "variant = plain, init = 1");
  EXPECT_EQ(layout.panels[1].title, "variant = plain, init = 5");
  EXPECT_EQ(layout.panels[7].title, "variant = hole_noise, init = 5");
  EXPECT_EQ(layout.values, (std::vector<ParamValue>{0.0, 0.25, 0.5}));
  for (const auto& p : layout.panels) {
    ASSERT_EQ(p.curves.size(), 3u);
    EXPECT_LT(curves[p.curves[0]].lambda, curves[p.curves[1]].lambda);
  }
}

TEST(LayoutPlot, OneKeySideBySideThenSquare) {
  std::vector<CellCurve> two, five;
  for (int64_t i : {1, 5}) two.push_back(Curve({{"init", i}, {"lambda", 0.5}}, 0.5));
  PlotLayout l = LayoutPlot(two);
  EXPECT_EQ(l.rows, 1);
  EXPECT_EQ(l.cols, 2);
  for (int64_t i = 1; i <= 5; ++i) five.push_back(Curve({{"init", i}}, 0.0));
  l = LayoutPlot(five);
  EXPECT_EQ(l.rows, 2);
  EXPECT_EQ(l.cols, 3);
  EXPECT_EQ(l.panels.size(), 5u);
  // Only λ: one untitled panel.
  l = LayoutPlot({Curve({{"lambda", 0.0}}, 0.0), Curve({{"lambda", 0.5}}, 0.5)});
  ASSERT_EQ(l.panels.size(), 1u);
  EXPECT_EQ(l.panels[0].title, "");
  EXPECT_EQ(l.panels[0].curves.size(), 2u);
}

TEST_F(PlotTest, PngHasTheLayoutSizeAndFilesStayBeside) {
  AddSyntheticSweep(*store_, SyntheticSweep{});
  ASSERT_TRUE(store_->Flush().ok());
  Status s = WritePlot(*store_, Options("fig.png"));
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(Files(dir_.File("")),
            (std::vector<std::string>{"fig.dat", "fig.gp", "fig.png", "results.db",
                                      "results.db-shm", "results.db-wal"}));
  const std::string png = ReadBytes(dir_.File("fig.png"));
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  EXPECT_EQ(BigEndian32(png, 16), 2u * 640u);  // init 1 | init 5
  EXPECT_EQ(BigEndian32(png, 20), 400u + 70u);
  // 2 panels × 2 λ blocks of 20 episodes; 4 bands and 4 lines.
  const std::string data = ReadBytes(dir_.File("fig.dat"));
  EXPECT_EQ(Count(data, "# block "), 4u);
  const std::string gp = ReadBytes(dir_.File("fig.gp"));
  EXPECT_EQ(Count(gp, "with filledcurves"), 4u);
  EXPECT_EQ(Count(gp, "title 'λ = 0.5'"), 2u);
  EXPECT_NE(gp.find("set multiplot layout 1,2"), std::string::npos);
  EXPECT_NE(gp.find("set title 'init = 5'"), std::string::npos);
  EXPECT_NE(gp.find("synthetic: mean cumulated reward per episode ± 95% CI, 3 seeds"),
            std::string::npos);
  // Episode 19 of λ = 0.5, init 1: seeds give 285 + 1 + {0, 0.5, 1}: mean 286.5, sd 0.5,
  // ci95 = t95(2) · 0.5 / √3.
  const double ci = stats::StudentT95(2) * 0.5 / std::sqrt(3.0);
  std::smatch m;
  const std::regex row("\n19 286.5 ([0-9.e+-]+) ([0-9.e+-]+) 3\n");
  ASSERT_TRUE(std::regex_search(data, m, row)) << data;
  EXPECT_NEAR(std::stod(m[1]), 286.5 - ci, 1e-9);
  EXPECT_NEAR(std::stod(m[2]), 286.5 + ci, 1e-9);
}

TEST_F(PlotTest, RerunningTheKeptScriptRedrawsTheFigure) {
  AddSyntheticSweep(*store_, SyntheticSweep{});
  ASSERT_TRUE(WritePlot(*store_, Options("fig.png")).ok());
  std::filesystem::remove(dir_.File("fig.png"));
  const std::string cmd = "cd '" + dir_.File("") + "' && gnuplot fig.gp 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(ReadBytes(dir_.File("fig.png")).substr(1, 3), "PNG");
}

TEST_F(PlotTest, SvgHasOneSeriesPerLambdaInEveryPanel) {
  SyntheticSweep sw;
  sw.lambdas = {0.0, 0.25, 0.5};
  AddSyntheticSweep(*store_, sw);
  Status s = WritePlot(*store_, Options("fig.svg"));
  ASSERT_TRUE(s.ok()) << s.message();
  const std::string svg = ReadBytes(dir_.File("fig.svg"));
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  // gnuplot groups each plotted element as <g id="gnuplot_plot_K…">, K counting per
  // panel: 2 panels × 3 λ × (band + line) = 12, of which the 6 lines have titles.
  const std::regex group("<g id=\"gnuplot_plot_[0-9]+[a-z]*\"");
  const auto groups =
      std::distance(std::sregex_iterator(svg.begin(), svg.end(), group), std::sregex_iterator());
  EXPECT_EQ(groups, 12);
  for (const char* l : {"λ = 0<", "λ = 0.25<", "λ = 0.5<"}) EXPECT_EQ(Count(svg, l), 2u) << l;
  EXPECT_EQ(Count(svg, "init = 1<"), 1u);
  EXPECT_EQ(Count(svg, "init = 5<"), 1u);
}

TEST_F(PlotTest, OneLambdaOneSeedPlotsWithoutBand) {
  SyntheticSweep sw;
  sw.lambdas = {0.5};
  sw.inits = {};
  sw.seeds = 1;
  AddSyntheticSweep(*store_, sw);
  Status s = WritePlot(*store_, Options("one.png"));
  ASSERT_TRUE(s.ok()) << s.message();
  const std::string gp = ReadBytes(dir_.File("one.gp"));
  EXPECT_EQ(Count(gp, "filledcurves"), 0u);
  EXPECT_EQ(Count(gp, "title 'λ = 0.5'"), 1u);
  EXPECT_NE(gp.find("per episode, 1 seed"), std::string::npos);
  const std::string png = ReadBytes(dir_.File("one.png"));
  EXPECT_EQ(BigEndian32(png, 16), 640u);
}

TEST_F(PlotTest, TestMetricPlotsTheEvaluationEpisodesOnly) {
  SyntheticSweep sw;
  sw.eval_every = 5;
  AddSyntheticSweep(*store_, sw);
  PlotOptions o = Options("test.png");
  o.metric = Metric::kTest;
  Status s = WritePlot(*store_, o);
  ASSERT_TRUE(s.ok()) << s.message();
  const std::string data = ReadBytes(dir_.File("test.dat"));
  EXPECT_NE(data.find("\n4 "), std::string::npos);
  EXPECT_NE(data.find("\n19 "), std::string::npos);
  EXPECT_EQ(data.find("\n3 "), std::string::npos);
  EXPECT_NE(ReadBytes(dir_.File("test.gp")).find("linespoints"), std::string::npos);
}

TEST_F(PlotTest, ErrorsLeaveNoFileBehind) {
  SyntheticSweep sw;
  AddSyntheticSweep(*store_, sw);
  SyntheticSweep empty;
  empty.name = "empty";
  empty.episodes = 7;  // other jobs than the done ones (the same job is shared)
  empty.done = false;
  AddSyntheticSweep(*store_, empty);
  const auto before = Files(dir_.File(""));

  Status s = WritePlot(*store_, Options("e.png", "empty"));
  EXPECT_EQ(s.code(), Status::Code::kNotFound);
  EXPECT_NE(s.message().find("no done jobs"), std::string::npos) << s.message();

  s = WritePlot(*store_, Options("u.png", "unknown"));
  EXPECT_EQ(s.code(), Status::Code::kNotFound);
  EXPECT_NE(s.message().find("no sweep named 'unknown'"), std::string::npos) << s.message();

  PlotOptions o = Options("t.png");
  o.metric = Metric::kTest;
  s = WritePlot(*store_, o);
  EXPECT_NE(s.message().find("no test returns"), std::string::npos) << s.message();

  s = WritePlot(*store_, Options("fig.pdf"));
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(s.message().find("must end in .png or .svg"), std::string::npos);

  o = Options("nowhere/fig.png");
  s = WritePlot(*store_, o);
  EXPECT_NE(s.message().find("does not exist"), std::string::npos) << s.message();

  o = Options("g.png");
  o.gnuplot = "no-such-gnuplot-program";
  s = WritePlot(*store_, o);
  EXPECT_EQ(s.code(), Status::Code::kIoError);
  EXPECT_NE(s.message().find("no-such-gnuplot-program not found on PATH"), std::string::npos);

  o.gnuplot = "false";  // runs and fails
  s = WritePlot(*store_, o);
  EXPECT_EQ(s.code(), Status::Code::kInternal);
  EXPECT_NE(s.message().find("failed (exit status 1)"), std::string::npos) << s.message();

  EXPECT_EQ(Files(dir_.File("")), before);
}

TEST_F(PlotTest, AFailedRedrawKeepsThePreviousFigure) {
  AddSyntheticSweep(*store_, SyntheticSweep{});
  ASSERT_TRUE(WritePlot(*store_, Options("fig.png")).ok());
  const std::string png = ReadBytes(dir_.File("fig.png"));
  PlotOptions o = Options("fig.png");
  o.gnuplot = "false";
  EXPECT_FALSE(WritePlot(*store_, o).ok());
  EXPECT_EQ(ReadBytes(dir_.File("fig.png")), png);
  EXPECT_EQ(Files(dir_.File("")).size(), 6u);  // fig.{dat,gp,png}, the DB and its WAL files
}

}  // namespace
}  // namespace dpw

namespace dpw {
namespace {

using store_test::AddGridSweep;
using store_test::GridSweep;

// α × variant: train return 100·α + episode (+ 1 with the hole), the same for every seed.
GridSweep AlphaSweep(std::vector<ParamValue> alphas = {0.1, 0.5}) {
  GridSweep sw;
  sw.name = "alpha";
  sw.grid = {{"alpha", std::move(alphas)},
             {"variant", {std::string("plain"), std::string("hole")}}};
  sw.value = [](const std::map<std::string, ParamValue>& p, int64_t, int64_t e) {
    return 100.0 * std::get<double>(p.at("alpha")) + static_cast<double>(e) +
           (std::get<std::string>(p.at("variant")) == "hole" ? 1.0 : 0.0);
  };
  return sw;
}

TEST_F(PlotTest, ByAnyKeyDrawsALinePerValueAndPanelsForTheOthers) {
  AddGridSweep(*store_, AlphaSweep());
  PlotOptions o = Options("alpha.png", "alpha");
  o.by = "alpha";
  Status s = WritePlot(*store_, o);
  ASSERT_TRUE(s.ok()) << s.message();
  const std::string gp = ReadBytes(dir_.File("alpha.gp"));
  EXPECT_EQ(Count(gp, "title 'alpha = 0.1'"), 2u) << gp;
  EXPECT_EQ(Count(gp, "title 'alpha = 0.5'"), 2u);
  EXPECT_NE(gp.find("set title 'variant = plain'"), std::string::npos);
  EXPECT_NE(gp.find("set title 'variant = hole'"), std::string::npos);
  const std::string data = ReadBytes(dir_.File("alpha.dat"));
  EXPECT_NE(data.find("# block 0: variant = plain, alpha = 0.10000000000000001\n"),
            std::string::npos)
      << data;
  EXPECT_NE(data.find("\n9 59 59 59 3\n"), std::string::npos) << data;  // α 0.5, episode 9

  // By default (λ) an α sweep still plots, one panel per α and variant.
  o = Options("default.png", "alpha");
  ASSERT_TRUE(WritePlot(*store_, o).ok());
  EXPECT_EQ(Count(ReadBytes(dir_.File("default.gp")), "set title 'alpha = "), 4u);
  // An explicit key that does not vary is an error naming those that do.
  o = Options("gamma.png", "alpha");
  o.by = "gamma";
  s = WritePlot(*store_, o);
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(s.message(),
            "--by gamma: gamma does not vary in sweep alpha; plot by one of: alpha, variant");
}

TEST_F(PlotTest, BySweepOverlaysSeveralSweeps) {
  GridSweep a = AlphaSweep(), b = AlphaSweep();
  b.name = "beta";
  b.first_seed = 10;
  AddGridSweep(*store_, a);
  AddGridSweep(*store_, b);
  PlotOptions o = Options("both.svg");
  o.sweeps = {"alpha", "beta"};
  o.by = "sweep";
  Status s = WritePlot(*store_, o);
  ASSERT_TRUE(s.ok()) << s.message();
  const std::string gp = ReadBytes(dir_.File("both.gp"));
  EXPECT_EQ(Count(gp, "title 'sweep = alpha'"), 4u);
  EXPECT_EQ(Count(gp, "title 'sweep = beta'"), 4u);
  EXPECT_NE(gp.find("set multiplot layout 2,2"), std::string::npos) << gp;
  EXPECT_NE(gp.find("alpha, beta: mean cumulated reward"), std::string::npos);
}

TEST_F(PlotTest, ByASampledKeyDrawsTheFinalReturnAgainstIt) {
  AddGridSweep(*store_, AlphaSweep({0.4, 0.1, 0.2}));
  PlotOptions o = Options("final.png", "alpha");
  o.by = "alpha";
  o.keys.sampled = {"alpha"};
  o.window = 5;  // episodes 5..9: mean 7
  Status s = WritePlot(*store_, o);
  ASSERT_TRUE(s.ok()) << s.message();
  const std::string data = ReadBytes(dir_.File("final.dat"));
  // One block per variant, points by ascending α: 100·α + 7 (+ 1 with the hole), ci 0.
  EXPECT_NE(data.find("# block 0: variant = plain\n0.10000000000000001 17 17 17 3\n"
                      "0.20000000000000001 27 27 27 3\n0.40000000000000002 47 47 47 3\n"),
            std::string::npos)
      << data;
  EXPECT_NE(data.find("# block 1: variant = hole\n0.10000000000000001 18 18 18 3\n"),
            std::string::npos)
      << data;
  const std::string gp = ReadBytes(dir_.File("final.gp"));
  EXPECT_EQ(Count(gp, "with yerrorbars"), 2u);
  EXPECT_NE(gp.find("set xlabel 'alpha'"), std::string::npos);
  EXPECT_NE(gp.find("final return (mean of each job's last 5 episodes) against alpha"),
            std::string::npos);
  EXPECT_EQ(ReadBytes(dir_.File("final.png")).substr(1, 3), "PNG");
}

}  // namespace
}  // namespace dpw
