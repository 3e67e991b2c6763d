// Lossy links: every participant (the coordinator and its local workers) drops a share of
// its outgoing packets (Cyclone's Internal/Test/XmitLossiness; this kernel has no netem).
// The sweep completes with a DB identical, row for row and bit for bit, to an
// undisturbed run's.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <chrono>
#include <cstdio>
#include <string>

#include "idl/protocol.h"
#include "tests/integration/sweep_fixture.h"

namespace dpw::testing {
namespace {

// The loopback configuration of the fixture, dropping `per_mille` of outgoing packets.
std::string LossyConfig(int per_mille) {
  std::string xml = dds::LoopbackConfig(64);
  const size_t at = xml.find("</Internal>");
  EXPECT_NE(at, std::string::npos) << xml;
  xml.insert(at, "<Test><XmitLossiness>" + std::to_string(per_mille) + "</XmitLossiness></Test>");
  return xml;
}

// Returns the single integer of `sql` on `db` with `other` attached as "b".
int64_t QueryInt(const std::string& db, const std::string& other, const std::string& sql) {
  sqlite3* h = nullptr;
  EXPECT_EQ(sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  const std::string attach = "ATTACH '" + other + "' AS b";
  EXPECT_EQ(sqlite3_exec(h, attach.c_str(), nullptr, nullptr, nullptr), SQLITE_OK)
      << sqlite3_errmsg(h);
  sqlite3_stmt* s = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(h, sql.c_str(), -1, &s, nullptr), SQLITE_OK) << sqlite3_errmsg(h);
  int64_t v = -1;
  if (s && sqlite3_step(s) == SQLITE_ROW) v = sqlite3_column_int64(s, 0);
  sqlite3_finalize(s);
  sqlite3_close_v2(h);
  return v;
}

class LossyLinksTest : public SweepFixture {
 protected:
  void RunWithLoss(int per_mille) {
    const std::string spec = WriteSpec(
        "name = \"lossy\"\ntask = \"treasure_hunt\"\nseeds = 6\nepisodes = 150\n"
        "[grid]\nlambda = [0.0, 0.5]\ninit = [1, 5]\n");
    const std::string lossy_db = db_;
    db_ = dir_ + "/clean.db";
    auto clean = RunCoordinator({"sweep", spec, "--local-workers", "2"});
    ASSERT_EQ(clean.exit_code, 0) << clean.err;
    db_ = lossy_db;
    const auto t0 = std::chrono::steady_clock::now();
    auto lossy = RunCoordinator(
        {"sweep", spec, "--local-workers", "2", "--dds-config", LossyConfig(per_mille)},
        std::chrono::seconds(240));
    const double took =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_EQ(lossy.exit_code, 0) << lossy.err;
    std::fprintf(stderr, "%d per mille loss: %.1f s\n", per_mille, took);
    EXPECT_NE(lossy.out.find("24 of 24 jobs done (24 this run)"), std::string::npos) << lossy.out;
    EXPECT_EQ(TotalFailures("lossy"), 0);
    ExpectCompleteAndIdentical(spec);
    // The same rows as the undisturbed run's DB, both ways, and every job's digest.
    const std::string clean_db = dir_ + "/clean.db";
    EXPECT_EQ(QueryInt(db_, clean_db, "SELECT count(*) FROM curve"), 24 * 150);
    EXPECT_EQ(QueryInt(db_, clean_db, "SELECT count(*) FROM b.curve"), 24 * 150);
    EXPECT_EQ(QueryInt(db_, clean_db,
                       "SELECT count(*) FROM (SELECT * FROM curve EXCEPT SELECT * FROM b.curve)"),
              0);
    EXPECT_EQ(QueryInt(db_, clean_db,
                       "SELECT count(*) FROM (SELECT * FROM b.curve EXCEPT SELECT * FROM curve)"),
              0);
    EXPECT_EQ(QueryInt(db_, clean_db,
                       "SELECT count(*) FROM jobs AS a JOIN b.jobs AS c ON c.id = a.id WHERE "
                       "a.state = 'done' AND c.state = 'done' AND a.digest = c.digest"),
              24);
  }
};

TEST_F(LossyLinksTest, TwentyPercentLossGivesTheUndisturbedResults) { RunWithLoss(200); }

TEST_F(LossyLinksTest, FiftyPercentLossGivesTheUndisturbedResults) { RunWithLoss(500); }

}  // namespace
}  // namespace dpw::testing
