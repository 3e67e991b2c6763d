// `dpw-coordinator export`: every curve row of one or more sweeps in long format.
#include <cstdio>
#include <memory>
#include <string>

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
  auto store = OpenForSweeps(&a.db, ResultsStore::Mode::kReadOnly);
  if (!store.ok()) return Fail(store.status().message());
  std::FILE* out = stdout;
  std::string tmp;
  if (!a.out.empty()) {
    tmp = a.out + ".partial";  // never leave a half-written file under the final name
    out = std::fopen(tmp.c_str(), "w");
    if (!out) return Fail("--out: cannot write " + tmp);
  }
  ReportOptions o;
  o.sweeps = a.db.sweeps;
  o.keys = KeysOf(**store, o.sweeps);
  Status s = WriteExport(**store, o, *fmt, out);
  if (out != stdout) {
    if (std::fclose(out) != 0 && s.ok()) s = Status::IoError("writing " + tmp + " failed");
    if (s.ok() && std::rename(tmp.c_str(), a.out.c_str()) != 0)
      s = Status::IoError("renaming " + tmp);
    if (!s.ok()) std::remove(tmp.c_str());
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
