// `dpw-coordinator dashboard`: serve a results DB's live web page and JSON API.
#include <spdlog/spdlog.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <memory>
#include <string>

#include "common/logging.h"
#include "coordinator/commands/commands.h"
#include "coordinator/dashboard/server.h"

namespace dpw::cli {
namespace {

std::atomic<bool> g_dashboard_stop{false};
extern "C" void OnDashboardSignal(int) { g_dashboard_stop.store(true); }

struct DashboardFlags {
  DbFlags db;
  dashboard::ServerOptions server;
};

int RunDashboard(DashboardFlags& a) {
  SetUpLogging("dpw-coordinator", a.db.quiet, a.db.verbose);
  // The same checks and errors as `results`: a missing, foreign or damaged DB fails now.
  if (auto store = ResultsReader::Open(a.db.db); !store.ok()) return Fail(store.status().message());
  a.server.db = a.db.db;
  a.server.keys_of = KeysOf;
  auto server = dashboard::Server::Start(a.server);
  if (!server.ok()) return Fail(server.status().message(), kExitFailedJobs);
  std::signal(SIGINT, OnDashboardSignal);
  std::signal(SIGTERM, OnDashboardSignal);
  std::fprintf(stdout, "dashboard of %s: %s\n", a.db.db.c_str(), (*server)->url().c_str());
  std::fflush(stdout);
  sigset_t none;
  sigemptyset(&none);
  while (!g_dashboard_stop.load()) sigsuspend(&none);  // woken by SIGINT/SIGTERM only
  (*server)->Stop();
  return kExitOk;
}

// Adds --bind, --port and --token, bound to `*s`.
void AddDashboardServerFlags(CLI::App* c, dashboard::ServerOptions* s) {
  c->add_option("--bind", s->bind, "address to listen on; any other than loopback requires a token")
      ->capture_default_str();
  c->add_option("--port", s->port, "TCP port (0: any free port)")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  c->add_option("--token", s->token,
                "token every request must carry (default: none on loopback, a random one "
                "printed in the URL otherwise)")
      ->envname("DPW_DASHBOARD_TOKEN");
}

}  // namespace

Command AddDashboardCommand(CLI::App& app) {
  auto f = std::make_shared<DashboardFlags>();
  auto* c = app.add_subcommand("dashboard",
                               "Serve a live web page of a DB's sweeps: progress, curves, results, "
                               "comparisons (read-only; docs/dashboard.md)");
  AddDbFlags(c, &f->db, SweepOption::kNone);
  AddDashboardServerFlags(c, &f->server);
  return {c, [f] { return RunDashboard(*f); }};
}

}  // namespace dpw::cli
