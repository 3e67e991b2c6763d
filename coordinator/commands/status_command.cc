// `dpw-coordinator status`: a sweep's jobs by state, its latest run's rate and ETA, its
// workers; once, or redrawn every second until the sweep stops running (--watch).
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>

#include "coordinator/analysis/status_report.h"
#include "coordinator/analysis/text_format.h"
#include "coordinator/commands/commands.h"

namespace dpw::cli {
namespace {

struct StatusFlags {
  DbFlags db;
  std::string format = "text";
  bool watch = false;
};

// Prints `sweep`'s report once; sets `*running` to whether it is running now.
int PrintOnce(ResultsReader& store, const StatusFlags& a, bool clear, bool* running) {
  auto rec = store.GetSweep(a.db.sweep);
  if (!rec.ok()) return Fail(rec.status().message(), kExitFailedJobs);
  if (!*rec) return Fail(a.db.db + ": no sweep named '" + a.db.sweep + "'", kExitFailedJobs);
  auto r = ReadStatusReport(store, **rec);
  if (!r.ok()) return Fail(r.status().message(), kExitFailedJobs);
  *running = r->alive && !r->snapshot;
  std::string text;
  if (a.format == "json") {
    text = StatusJson(*r, a.watch ? -1 : 1) + "\n";  // --watch: one object per line
  } else {
    text = StatusText(*r);
    if (clear)
      text = "\033[H\033[2J" + text;  // redraw in place on a terminal
    else if (a.watch)
      text += "\n";  // else one block per second
  }
  Status s = WriteAll(stdout, text);
  std::fflush(stdout);
  return s.ok() ? kExitOk : Fail(s.message(), kExitFailedJobs);
}

int RunStatus(StatusFlags& a) {
  if (a.format != "text" && a.format != "json")
    return Fail("--format: unknown format '" + a.format + "' (text or json)");
  auto store = OpenForSweep(&a.db);
  if (!store.ok()) return Fail(store.status().message());
  const bool clear = a.watch && a.format == "text" && isatty(STDOUT_FILENO);
  auto next = std::chrono::steady_clock::now();
  for (;;) {
    bool running = false;
    if (int rc = PrintOnce(**store, a, clear, &running); rc != kExitOk) return rc;
    if (!a.watch || !running) return kExitOk;
    next += std::chrono::seconds(1);
    std::this_thread::sleep_until(next);  // the redraw period, not a synchronisation
  }
}

}  // namespace

Command AddStatusCommand(CLI::App& app) {
  auto f = std::make_shared<StatusFlags>();
  auto* c = app.add_subcommand(
      "status",
      "A sweep's jobs by state (running, queued on workers, pending, done, failed), "
      "its latest run's rate and ETA, and its live workers");
  AddDbFlags(c, &f->db, SweepOption::kOptional);
  c->add_option("--format", f->format, "text | json (one object; docs/commands.md)")
      ->capture_default_str();
  c->add_flag("--watch,-w", f->watch,
              "redraw every second until the sweep is no longer running, then exit 0 "
              "(on a terminal in place, else one report per second; JSON: one object a line)");
  return {c, [f] { return RunStatus(*f); }};
}

}  // namespace dpw::cli
