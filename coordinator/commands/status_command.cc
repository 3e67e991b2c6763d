// `dpw-coordinator status`: a sweep's jobs by state, its rate and workers.
#include <cstdio>
#include <memory>

#include "coordinator/analysis/report.h"
#include "coordinator/commands/commands.h"

namespace dpw::cli {
namespace {

int RunStatus(DbFlags& a) {
  auto store = OpenForSweep(&a, ResultsStore::Mode::kReadOnly);
  if (!store.ok()) return Fail(store.status().message());
  auto rec = (*store)->GetSweep(a.sweep);
  if (!rec.ok() || !*rec) return Fail("cannot read sweep " + a.sweep);
  Status s = WriteStatus(**store, **rec, stdout);
  return s.ok() ? kExitOk : Fail(s.message(), kExitFailedJobs);
}

}  // namespace

Command AddStatusCommand(CLI::App& app) {
  auto f = std::make_shared<DbFlags>();
  auto* c = app.add_subcommand("status", "Jobs of a sweep by state");
  AddDbFlags(c, f.get(), SweepOption::kOptional);
  return {c, [f] { return RunStatus(*f); }};
}

}  // namespace dpw::cli
