#include "tests/integration/sweep_fixture.h"

#include <sqlite3.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>

#include "coordinator/spec/sweep_spec.h"
#include "coordinator/store/results_writer.h"
#include "envs/task_registry.h"
#include "idl/protocol.h"
#include "worker/job/job_runner.h"

namespace dpw::testing {

void SweepFixture::SetUp() {
  char tmpl[] = "/tmp/dpw-it-XXXXXX";
  ASSERT_NE(mkdtemp(tmpl), nullptr);
  dir_ = tmpl;
  db_ = dir_ + "/results.db";
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string name = std::string(info->test_suite_name()) + "." + info->name();
  // A domain of the test's own: concurrently running tests never see each other.
  domain_ = 1 + static_cast<int>(std::hash<std::string>{}(name) % 200);
  service_ = "it-" + std::to_string(getpid());
}

void SweepFixture::TearDown() {
  if (!HasFailure()) {
    std::filesystem::remove_all(dir_);
  } else {
    std::fprintf(stderr, "kept %s for inspection\n", dir_.c_str());
  }
}

std::string SweepFixture::WriteSpec(const std::string& toml, const std::string& name) {
  const std::string path = dir_ + "/" + name;
  std::ofstream(path) << toml;
  return path;
}

std::map<std::string, std::string> SweepFixture::Env() const {
  return {{"CYCLONEDDS_URI", dds::LoopbackConfig(64)}};
}

std::unique_ptr<ChildProcess> SweepFixture::Coordinator(std::vector<std::string> args) {
  const bool runs = !args.empty() && (args[0] == "sweep" || args[0] == "resume");
  args.insert(args.begin(), DPW_COORDINATOR_BIN);
  args.insert(args.end(), {"--db", db_, "--verbose"});
  if (runs) args.insert(args.end(), {"--domain", std::to_string(domain_)});
  return std::make_unique<ChildProcess>(args, Env());
}

std::unique_ptr<ChildProcess> SweepFixture::Worker(const std::string& service, int slots) {
  return std::make_unique<ChildProcess>(
      std::vector<std::string>{DPW_WORKER_BIN, "--slots", std::to_string(slots), "--service",
                               service, "--domain", std::to_string(domain_)},
      Env());
}

ProcessResult SweepFixture::RunCoordinator(std::vector<std::string> args,
                                           std::chrono::milliseconds timeout) {
  return Coordinator(std::move(args))->Wait(timeout);
}

void SweepFixture::ExpectCompleteAndIdentical(const std::string& spec_path) {
  auto spec = LoadSweepSpec(spec_path, FindTask, TaskNames());
  ASSERT_TRUE(spec.ok()) << spec.status().message();
  auto jobs = ExpandSweep(*spec, FindTask);
  ASSERT_TRUE(jobs.ok());
  auto store = ResultsReader::Open(db_);
  ASSERT_TRUE(store.ok()) << store.status().message();
  std::map<std::string, std::vector<EpisodeStats>> got;
  Status st = (*store)->ExportCurves(spec->name, [&](const ExportRow& r) {
    got[r.job_id].push_back(r.stats);
    return Status::Ok();
  });
  ASSERT_TRUE(st.ok()) << st.message();
  auto stored = (*store)->LoadSweepJobs(spec->name, FindTask);
  ASSERT_TRUE(stored.ok());
  ASSERT_EQ(stored->size(), jobs->size());
  for (const auto& j : *stored) EXPECT_EQ(j.state, JobState::kDone) << j.id << " " << j.error;
  ASSERT_EQ(got.size(), jobs->size()) << "jobs with curves";
  for (const auto& sj : *jobs) {
    std::vector<EpisodeStats> want;
    auto s = RunJob(sj.job, [&](const EpisodeStats& e) { want.push_back(e); });
    ASSERT_TRUE(s.ok());
    const auto& rows = got[sj.id];
    ASSERT_EQ(rows.size(), want.size()) << sj.id;
    for (size_t i = 0; i < rows.size(); ++i) {
      ASSERT_EQ(rows[i].episode, want[i].episode);
      ASSERT_EQ(std::memcmp(&rows[i].train_return, &want[i].train_return, sizeof(double)), 0)
          << sj.id << " episode " << i;
      ASSERT_EQ(rows[i].has_test(), want[i].has_test());
      if (want[i].has_test()) {
        ASSERT_EQ(rows[i].test_return, want[i].test_return);
      }
      ASSERT_EQ(rows[i].steps, want[i].steps);
      ASSERT_EQ(rows[i].n_states, want[i].n_states);
      ASSERT_EQ(rows[i].n_actions, want[i].n_actions);
    }
    EXPECT_EQ(DigestOf(rows), s->digest);
  }
}

namespace {

// Runs a one-column integer query on the DB (read-only) and returns the values.
std::vector<std::string> Query(const std::string& db, const std::string& sql) {
  sqlite3* h = nullptr;
  std::vector<std::string> out;
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(h);
    ADD_FAILURE() << "cannot open " << db;
    return out;
  }
  sqlite3_stmt* st = nullptr;
  if (sqlite3_prepare_v2(h, sql.c_str(), -1, &st, nullptr) != SQLITE_OK) {
    ADD_FAILURE() << sqlite3_errmsg(h);
  } else {
    while (sqlite3_step(st) == SQLITE_ROW) {
      const unsigned char* t = sqlite3_column_text(st, 0);
      out.push_back(t ? reinterpret_cast<const char*>(t) : "");
    }
  }
  sqlite3_finalize(st);
  sqlite3_close(h);
  return out;
}

}  // namespace

int64_t QueryInt(const std::string& db_path, const std::string& sql) {
  sqlite3* db = nullptr;
  int64_t v = -1;
  if (sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr) == SQLITE_OK &&
        sqlite3_step(s) == SQLITE_ROW)
      v = sqlite3_column_int64(s, 0);
    sqlite3_finalize(s);
  }
  sqlite3_close_v2(db);
  return v;
}

int64_t SweepFixture::TotalFailures(const std::string& sweep) {
  const auto v = Query(db_, "SELECT COALESCE(SUM(j.failures), 0) FROM jobs j JOIN sweep_jobs s ON "
                            "s.job_id = j.id WHERE s.sweep = '" + sweep + "'");
  return v.empty() ? -1 : std::atoll(v[0].c_str());
}

double SweepFixture::JobCpuSeconds(const std::string& sweep) {
  const auto v = Query(db_,
                       "SELECT COALESCE(SUM(j.cpu_seconds), 0) FROM jobs j JOIN sweep_jobs s ON "
                       "s.job_id = j.id WHERE s.sweep = '" +
                           sweep + "' AND j.state = 'done'");
  return v.empty() ? -1 : std::atof(v[0].c_str());
}

std::vector<std::string> SweepFixture::WorkersThatDidJobs(const std::string& sweep) {
  return Query(db_, "SELECT DISTINCT j.worker FROM jobs j JOIN sweep_jobs s ON s.job_id = j.id "
                    "WHERE s.sweep = '" + sweep + "' AND j.state = 'done'");
}

}  // namespace dpw::testing
