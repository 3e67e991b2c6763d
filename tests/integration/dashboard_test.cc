// The dashboard in a real browser: a real sweep with --dashboard on loopback, the page
// loaded by headless Chromium, its DOM after the scripts ran compared with the CLI's
// numbers, the charts drawn (pixels of the plot colours in a screenshot), live counts
// rising while the sweep runs, and the 401/404/400 answers of the API.
#include <gtest/gtest.h>
#include <httplib.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <regex>
#include <string>
#include <vector>

#include "tests/integration/sweep_fixture.h"

namespace dpw::testing {
namespace {

using std::chrono::seconds;

constexpr char kChromium[] = "/usr/bin/chromium";

class DashboardTest : public SweepFixture {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(kChromium))
      GTEST_SKIP() << "no " << kChromium << ": the browser tests need Debian's chromium "
                   << "(scripts/install-deps.sh installs it)";
    SweepFixture::SetUp();
  }

  std::vector<std::string> Browser(const std::vector<std::string>& extra) const {
    std::vector<std::string> argv = {kChromium,
                                     "--headless",
                                     "--no-sandbox",
                                     "--disable-gpu",
                                     "--no-first-run",
                                     "--user-data-dir=" + dir_ + "/chromium",
                                     "--virtual-time-budget=15000"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return argv;
  }

  // Returns the page's DOM once its scripts ran.
  std::string DumpDom(const std::string& url) {
    auto r = RunProcess(Browser({"--dump-dom", url}), {{"HOME", dir_}}, seconds(90));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.out;
  }

  // Writes a screenshot of the page to `png`.
  void Screenshot(const std::string& url, const std::string& png) {
    auto r = RunProcess(Browser({"--window-size=1280,1000", "--screenshot=" + png, url}),
                        {{"HOME", dir_}}, seconds(90));
    EXPECT_EQ(r.exit_code, 0) << r.err;
  }
};

// Returns the text of the element with id `id` in `dom` (the first text node).
std::string ById(const std::string& dom, const std::string& id) {
  std::smatch m;
  const std::regex re("id=\"" + id + "\"[^>]*>([^<]*)<");
  return std::regex_search(dom, m, re) ? m[1].str() : std::string("<missing #" + id + ">");
}

int64_t Count(const std::string& dom, const std::string& id) {
  const std::string t = ById(dom, id);
  return t.empty() || !std::isdigit(static_cast<unsigned char>(t[0])) ? -1 : std::stoll(t);
}

// Returns the data-value of every cell of column `key` of table `table`, in order.
std::vector<double> Column(const std::string& dom, const std::string& table,
                           const std::string& key) {
  std::vector<double> out;
  const size_t at = dom.find("<table id=\"" + table + "\"");
  if (at == std::string::npos) return out;
  const std::string t = dom.substr(at, dom.find("</table>", at) - at);
  const std::regex re("data-key=\"" + key + "\" data-value=\"([^\"]+)\"");
  for (auto it = std::sregex_iterator(t.begin(), t.end(), re); it != std::sregex_iterator(); ++it)
    out.push_back(std::stod((*it)[1].str()));
  return out;
}

// Pixels of `png` within 40 of colour (r, g, b) in every channel.
int PixelsNear(const std::string& png, int r, int g, int b) {
  const cv::Mat img = cv::imread(png, cv::IMREAD_COLOR);
  if (img.empty()) return -1;
  int n = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      n += std::abs(p[2] - r) < 40 && std::abs(p[1] - g) < 40 && std::abs(p[0] - b) < 40;
    }
  return n;
}

// The part of `url` after "http://HOST:PORT".
struct Url {
  std::string host;
  int port = 0;
  std::string query;  // "?token=…" or ""
};
Url ParseUrl(const std::string& url) {
  std::smatch m;
  Url u;
  if (std::regex_search(url, m,
                        std::regex(R"(http://([0-9.]+):([0-9]+)/(\?token=[0-9a-zA-Z]+)?)"))) {
    u.host = m[1].str();
    u.port = std::stoi(m[2].str());
    u.query = m[3].str();
  }
  return u;
}

// Waits until `pred` holds, polling the API; false at the deadline.
template <typename F>
bool WaitFor(F&& pred, seconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (pred()) return true;
    // The sweep's progress is the event; the API is the only way to observe it.
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return pred();
}

TEST_F(DashboardTest, LiveSweepInTheBrowserMatchesTheCli) {
  // 600 jobs on one worker: 300 fast ones (λ = 0.5), then 300 slow ones (λ = 0 with one
  // state and action never reaches the treasure: every episode runs to the 20 000-step
  // cap): the sweep outlasts two page loads on any machine; it is interrupted once they
  // are done and both cells have done jobs.
  const std::string spec = WriteSpec(
      "name = \"live\"\ntask = \"treasure_hunt\"\nseeds = 300\nepisodes = 400\n"
      "[params]\nmax_steps = 20000\n[grid]\nlambda = [0.5, 0.0]\n");
  auto coord = Coordinator({"sweep", spec, "--local-workers", "1", "--dashboard", "0"});
  ASSERT_TRUE(coord->WaitForStdout("\n", seconds(60))) << coord->output().err;
  const std::string out = coord->output().out;
  ASSERT_EQ(out.rfind("dashboard: http://127.0.0.1:", 0), 0u) << out;
  const std::string url = out.substr(11, out.find('\n') - 11);
  const Url u = ParseUrl(url);
  ASSERT_GT(u.port, 0) << url;
  EXPECT_EQ(u.query, "") << "no token on loopback";
  httplib::Client http(u.host, u.port);
  auto done = [&]() -> int64_t {
    auto r = http.Get("/api/sweeps/live");
    if (!r || r->status != 200) return -1;
    return nlohmann::json::parse(r->body)["jobs"].value("done", int64_t{-1});
  };
  ASSERT_TRUE(WaitFor([&] { return done() >= 1; }, seconds(120)));

  const std::string dom1 = DumpDom(url + "sweep/live");
  EXPECT_EQ(ById(dom1, "sweep-name"), "live");
  EXPECT_EQ(Count(dom1, "count-total"), 600);
  const int64_t d1 = Count(dom1, "count-done");
  ASSERT_GE(d1, 1) << dom1;
  EXPECT_EQ(ById(dom1, "live"), "live") << "the page polls while the sweep runs";
  ASSERT_TRUE(WaitFor([&] { return done() > d1; }, seconds(120)));
  const std::string dom2 = DumpDom(url + "sweep/live");
  EXPECT_GT(Count(dom2, "count-done"), d1) << "live counts rise while the sweep runs";

  // Bad requests: JSON errors with the right status.
  auto r404 = http.Get("/api/sweeps/nope");
  ASSERT_TRUE(r404);
  EXPECT_EQ(r404->status, 404);
  EXPECT_NE(r404->body.find("no sweep named 'nope'"), std::string::npos) << r404->body;
  auto r400 = http.Get("/api/sweeps/live/cells?lats=3");
  ASSERT_TRUE(r400);
  EXPECT_EQ(r400->status, 400);
  EXPECT_NE(r400->body.find("'lats'"), std::string::npos) << r400->body;
  auto bad_last = http.Get("/api/sweeps/live/cells?last=-2");
  ASSERT_TRUE(bad_last);
  EXPECT_EQ(bad_last->status, 400);
  auto file = http.Get("/static/..%2F..%2Fetc%2Fpasswd");
  ASSERT_TRUE(file);
  EXPECT_EQ(file->status, 404);

  // Interrupted once both cells have a few done jobs: the sweep ends (exit 130), its DB
  // consistent.
  ASSERT_TRUE(WaitFor([&] { return done() >= 303; }, seconds(120)));
  coord->Signal(SIGINT);
  auto finished = coord->Wait(seconds(60));
  ASSERT_EQ(finished.exit_code, 130) << finished.err;
  EXPECT_EQ(finished.out.find("dashboard: ", 1), std::string::npos) << "the URL is printed once";

  // The DB afterwards, served by `dashboard` with a token.
  auto dash = Coordinator({"dashboard", "--port", "0", "--token", "s3cret"});
  ASSERT_TRUE(dash->WaitForStdout("\n", seconds(30))) << dash->output().err;
  const std::string durl = dash->output().out.substr(dash->output().out.find("http://"));
  const Url du = ParseUrl(durl);
  ASSERT_EQ(du.query, "?token=s3cret") << durl;
  httplib::Client h2(du.host, du.port);
  auto no_token = h2.Get("/api/sweeps");
  ASSERT_TRUE(no_token);
  EXPECT_EQ(no_token->status, 401);
  auto page_no_token = h2.Get("/");
  ASSERT_TRUE(page_no_token);
  EXPECT_EQ(page_no_token->status, 401);
  auto wrong = h2.Get("/api/sweeps", {{"Authorization", "Bearer s3cre7"}});
  ASSERT_TRUE(wrong);
  EXPECT_EQ(wrong->status, 401);
  auto bearer = h2.Get("/api/sweeps", {{"Authorization", "Bearer s3cret"}});
  ASSERT_TRUE(bearer);
  EXPECT_EQ(bearer->status, 200);

  const std::string base = "http://" + du.host + ":" + std::to_string(du.port) + "/";
  const std::string dom = DumpDom(base + "sweep/live?token=s3cret");
  auto status = RunCoordinator({"status", "--sweep", "live", "--format", "json"});
  ASSERT_EQ(status.exit_code, 0) << status.err;
  const int64_t done_in_db = nlohmann::json::parse(status.out)["jobs"]["done"].get<int64_t>();
  EXPECT_GT(done_in_db, d1);
  EXPECT_EQ(Count(dom, "count-done"), done_in_db) << dom;
  EXPECT_EQ(ById(dom, "live"), "") << "quiet once the sweep is over";
  auto results = RunCoordinator({"results", "--sweep", "live", "--format", "json"});
  ASSERT_EQ(results.exit_code, 0) << results.err;
  const auto cells = nlohmann::json::parse(results.out)["cells"];
  const auto means = Column(dom, "cells", "final_mean");
  const auto cis = Column(dom, "cells", "final_ci95");
  const auto seeds = Column(dom, "cells", "seeds_done");
  ASSERT_EQ(means.size(), cells.size()) << dom;
  ASSERT_EQ(cis.size(), cells.size());
  for (size_t i = 0; i < cells.size(); ++i) {
    EXPECT_DOUBLE_EQ(means[i], cells[i]["final_mean"].get<double>()) << i;
    EXPECT_DOUBLE_EQ(cis[i], cells[i]["final_ci95"].get<double>()) << i;
    EXPECT_EQ(seeds[i], cells[i]["seeds_done"].get<double>()) << i;
  }
  auto compare = RunCoordinator({"compare", "--sweep", "live", "--format", "json"});
  ASSERT_EQ(compare.exit_code, 0) << compare.err;
  const auto pairs = nlohmann::json::parse(compare.out)["pairs"];
  const auto mean_b = Column(dom, "compare", "mean_b");
  ASSERT_EQ(mean_b.size(), pairs.size()) << dom;
  for (size_t i = 0; i < pairs.size(); ++i)
    EXPECT_DOUBLE_EQ(mean_b[i], pairs[i]["mean_b"].get<double>());

  // The charts are drawn: the first two plot colours cover many pixels.
  const std::string png = dir_ + "/live.png";
  Screenshot(base + "sweep/live?token=s3cret", png);
  EXPECT_GT(PixelsNear(png, 0x00, 0x72, 0xb2), 300) << png;
  EXPECT_GT(PixelsNear(png, 0xd5, 0x5e, 0x00), 300) << png;
  dash->Signal(SIGTERM);
  EXPECT_EQ(dash->Wait(seconds(10)).exit_code, 0);
}

TEST_F(DashboardTest, AMissingOrForeignDbFailsAtStartLikeResults) {
  const std::string foreign = dir_ + "/foreign.db";
  std::ofstream(foreign) << "not a database at all, just text that is long enough\n";
  for (const std::string& db : {dir_ + "/missing.db", foreign}) {
    auto results = RunProcess({DPW_COORDINATOR_BIN, "results", "--db", db}, Env(), seconds(30));
    auto dash = RunProcess({DPW_COORDINATOR_BIN, "dashboard", "--db", db, "--port", "0"}, Env(),
                           seconds(30));
    EXPECT_EQ(dash.exit_code, 2) << dash.err;
    EXPECT_EQ(dash.err, results.err) << db;
  }
}

}  // namespace
}  // namespace dpw::testing
