// `dpw-coordinator delete NAME`: removes a sweep with the jobs and curves no other sweep
// holds, in one transaction; asks first on a terminal unless --yes.
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "coordinator/analysis/status_report.h"
#include "coordinator/commands/commands.h"
#include "coordinator/commands/lifecycle.h"

namespace dpw::cli {
namespace {

struct DeleteFlags {
  DbFlags db;
  bool yes = false;
};

// Returns an error when `rec` is being run by a coordinator that may still be alive.
Status RefuseIfRunning(const SweepRecord& rec) {
  if (!RunningNow(rec)) return Status::Ok();
  return Status::InvalidArgument(
      "sweep '" + rec.name + "' is running (coordinator " +
      (rec.coordinator_host.empty() ? std::string("?") : rec.coordinator_host) + " pid " +
      std::to_string(rec.coordinator_pid) + "); stop it first (SIGINT), then delete it");
}

// Returns "24 jobs, 2880 curve rows" (and the kept shared jobs) for `f`.
std::string What(const SweepFootprint& f) {
  std::string s =
      std::to_string(f.own_jobs) + " jobs, " + std::to_string(f.curve_rows) + " curve rows";
  if (f.jobs > f.own_jobs)
    s += "; " + std::to_string(f.jobs - f.own_jobs) + " jobs shared with other sweeps are kept";
  return s;
}

int RunDelete(DeleteFlags& a) {
  auto store = OpenToWrite(&a.db);
  if (!store.ok()) return Fail(store.status().message());
  auto rec = (*store)->GetSweep(a.db.sweep);
  if (!rec.ok() || !*rec) return Fail("cannot read sweep " + a.db.sweep, kExitFailedJobs);
  if (Status s = RefuseIfRunning(**rec); !s.ok()) return Fail(s.message(), kExitFailedJobs);
  if (!a.yes) {
    if (!isatty(STDIN_FILENO))
      return Fail("delete " + a.db.sweep +
                  ": no terminal to confirm on; give --yes to delete without asking");
    auto f = (*store)->Footprint(a.db.sweep);
    if (!f.ok()) return Fail(f.status().message(), kExitFailedJobs);
    std::fprintf(stderr, "delete sweep %s (%s)? [y/N] ", a.db.sweep.c_str(), What(*f).c_str());
    std::fflush(stderr);
    std::string answer;
    std::getline(std::cin, answer);
    if (answer != "y" && answer != "Y" && answer != "yes") {
      std::fprintf(stderr, "not deleted\n");
      return kExitFailedJobs;
    }
  }
  auto removed = (*store)->DeleteSweep(a.db.sweep, RefuseIfRunning);
  if (!removed.ok()) return Fail(removed.status().message(), kExitFailedJobs);
  std::printf("deleted sweep %s: %s\n", a.db.sweep.c_str(), What(*removed).c_str());
  return kExitOk;
}

}  // namespace

Command AddDeleteCommand(CLI::App& app) {
  auto f = std::make_shared<DeleteFlags>();
  auto* c = app.add_subcommand("delete",
                               "Delete a sweep with its jobs and curves that no other sweep "
                               "holds (asks first; refused while the sweep runs)");
  AddSweepArgument(c, &f->db);
  c->add_flag("--yes,-y", f->yes, "do not ask (needed without a terminal)");
  return {c, [f] { return RunDelete(*f); }};
}

}  // namespace dpw::cli
