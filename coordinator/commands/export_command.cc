// `dpw-coordinator export`: every curve row of one or more sweeps in long format.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>
#include <string>

#include "common/partial_file.h"
#include "coordinator/analysis/report.h"
#include "coordinator/commands/commands.h"

namespace dpw::cli {
namespace {

struct ExportFlags {
  DbFlags db;
  std::string format;
  std::string out;
};

int RunExport(ExportFlags& a) {
  auto fmt = ParseFormat(a.format.empty() ? "csv" : a.format, false);
  if (!fmt.ok()) return Fail(fmt.status().message());
  auto store = OpenForSweeps(&a.db);
  if (!store.ok()) return Fail(store.status().message());
  std::FILE* out = stdout;
  std::optional<PartialFile> part;  // never a half-written file under the final name
  if (!a.out.empty()) {
    part.emplace(a.out);
    out = std::fopen(part->temp().c_str(), "w");
    if (!out) return Fail("--out: cannot write " + part->temp() + ": " + std::strerror(errno));
  }
  ReportOptions o;
  o.sweeps = a.db.sweeps;
  o.keys = KeysOf(**store, o.sweeps);
  Status s = WriteExport(**store, o, *fmt, out);
  if (part) {
    if (std::fclose(out) != 0 && s.ok()) s = Status::IoError("writing " + part->temp() + " failed");
    if (s.ok()) s = part->Commit();
  }
  return s.ok() ? kExitOk : Fail(s.message(), kExitFailedJobs);
}

}  // namespace

Command AddExportCommand(CLI::App& app) {
  auto f = std::make_shared<ExportFlags>();
  auto* c = app.add_subcommand(
      "export",
      "Every curve row of one or more sweeps in long format, with the sweep and every parameter");
  AddDbFlags(c, &f->db, SweepOption::kManyRequired);
  c->add_option("--format", f->format, "csv | json (default csv)");
  c->add_option("--out", f->out, "output file (default: stdout)");
  return {c, [f] { return RunExport(*f); }};
}

}  // namespace dpw::cli
