// Shared set-up of the integration tests: a temporary folder, a spec, real coordinator
// and worker processes on a loopback-only DDS domain of the test's own, and checks of the
// resulting DB against in-process runs of the same jobs.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "tests/support/subprocess.h"

namespace dpw::testing {

// Returns the one integer of `sql` on the DB at `db_path`, opened read-only, or -1 on
// any error (no such file yet, no row): usable while polling a DB being written.
int64_t QueryInt(const std::string& db_path, const std::string& sql);

class SweepFixture : public ::testing::Test {
 protected:
  void SetUp() override;
  void TearDown() override;

  // Writes `toml` as the spec file and returns its path.
  std::string WriteSpec(const std::string& toml, const std::string& name = "spec.toml");
  // The environment of every child: a loopback-only Cyclone config.
  std::map<std::string, std::string> Env() const;
  // Starts dpw-coordinator with `args` (the DB and --verbose are added, and the test's
  // domain for sweep and resume).
  std::unique_ptr<ChildProcess> Coordinator(std::vector<std::string> args);
  // Starts a dpw-worker serving `service` with one slot.
  std::unique_ptr<ChildProcess> Worker(const std::string& service, int slots = 1);
  // Runs dpw-coordinator `args` (DB, domain added) to completion.
  ProcessResult RunCoordinator(std::vector<std::string> args,
                               std::chrono::milliseconds timeout = std::chrono::seconds(180));
  // Checks that every job of the spec is done in the DB with a complete curve equal, bit
  // for bit, to RunJob's for the same job.
  void ExpectCompleteAndIdentical(const std::string& spec_path);
  // Returns the total failures recorded over the sweep's jobs.
  int64_t TotalFailures(const std::string& sweep);
  // Returns the sum of the CPU seconds recorded for the sweep's done jobs.
  double JobCpuSeconds(const std::string& sweep);
  // Returns the distinct workers that finished jobs of the sweep.
  std::vector<std::string> WorkersThatDidJobs(const std::string& sweep);

  std::string dir_, db_;
  int domain_ = 0;
  std::string service_;
};

}  // namespace dpw::testing
