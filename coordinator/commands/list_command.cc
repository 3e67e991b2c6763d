// `dpw-coordinator list`: every sweep of a DB with its task, state, counts, tags and
// description, as a table, CSV or JSON.
#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "coordinator/analysis/text_format.h"
#include "coordinator/commands/commands.h"
#include "coordinator/commands/lifecycle.h"

namespace dpw::cli {
namespace {

struct ListFlags {
  DbFlags db;
  std::string format = "table";
  std::string tag;
};

// One sweep's line of the list. Value type.
struct Row {
  SweepRecord rec;
  SweepProgress p;
  std::string state, description;
};

// Returns the width of the terminal on stdout, or 0 when it is not one.
size_t TerminalWidth() {
  if (!isatty(STDOUT_FILENO)) return 0;
  winsize ws{};
  if (ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) != 0 || ws.ws_col == 0) return 100;
  return ws.ws_col;
}

// Returns `s` cut to `n` ≥ 1 characters (UTF-8 aware), "…" marking the cut; `n` 0: as it is.
std::string Cut(const std::string& s, size_t n) {
  auto starts = [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; };
  size_t chars = 0;
  for (const char c : s) chars += starts(c) ? 1 : 0;
  if (n == 0 || chars <= n) return s;
  size_t i = 0, seen = 0;
  for (; i < s.size(); ++i) {
    if (!starts(s[i])) continue;
    if (seen == n - 1) break;
    ++seen;
  }
  return s.substr(0, i) + "…";
}

// Returns the description shown: the spec's, then the note, on one line.
std::string About(const Row& r) {
  std::string t = r.description;
  if (!r.rec.note.empty()) t += (t.empty() ? "note: " : " — note: ") + r.rec.note;
  std::replace(t.begin(), t.end(), '\n', ' ');
  return t;
}

std::string Table(const std::vector<Row>& rows) {
  const std::vector<std::string> head = {"name",    "task", "state", "done/failed/total",
                                         "created", "tags"};
  std::vector<std::vector<std::string>> cells;
  for (const auto& r : rows)
    cells.push_back({r.rec.name, r.rec.task, r.state,
                     std::to_string(r.p.done) + "/" + std::to_string(r.p.failed) + "/" +
                         std::to_string(r.p.pending + r.p.running + r.p.done + r.p.failed),
                     ShortTime(r.rec.created_at), JoinTags(r.rec.tags, ",")});
  std::vector<size_t> width(head.size());
  for (size_t k = 0; k < head.size(); ++k) {
    width[k] = head[k].size();
    for (const auto& c : cells) width[k] = std::max(width[k], c[k].size());
  }
  size_t used = 0;
  for (size_t w : width) used += w + 2;
  const size_t term = TerminalWidth();
  const size_t room = term == 0 ? 60 : term > used + 12 ? term - used : 12;
  auto line = [&](const std::vector<std::string>& c, const std::string& last) {
    std::string s;
    for (size_t k = 0; k < c.size(); ++k) s += c[k] + std::string(width[k] - c[k].size() + 2, ' ');
    return s + last + "\n";
  };
  std::string out = line(head, "description");
  for (size_t i = 0; i < rows.size(); ++i) out += line(cells[i], Cut(About(rows[i]), room));
  if (rows.empty()) out += "(no sweeps)\n";
  return out;
}

std::string Csv(const std::vector<Row>& rows) {
  std::string out =
      "name,task,state,done,failed,running,pending,total,created_at,finished_at,tags,"
      "description,note\n";
  for (const auto& r : rows) {
    const SweepProgress& p = r.p;
    out += CsvField(r.rec.name) + "," + CsvField(r.rec.task) + "," + r.state + "," +
           std::to_string(p.done) + "," + std::to_string(p.failed) + "," +
           std::to_string(p.running) + "," + std::to_string(p.pending) + "," +
           std::to_string(p.pending + p.running + p.done + p.failed) + "," + r.rec.created_at +
           "," + r.rec.finished_at + "," + CsvField(JoinTags(r.rec.tags, " ")) + "," +
           CsvField(r.description) + "," + CsvField(r.rec.note) + "\n";
  }
  return out;
}

std::string Json(const std::vector<Row>& rows) {
  nlohmann::json arr = nlohmann::json::array();
  for (const auto& r : rows) {
    const SweepProgress& p = r.p;
    arr.push_back({{"name", r.rec.name},
                   {"task", r.rec.task},
                   {"state", r.state},
                   {"done", p.done},
                   {"failed", p.failed},
                   {"running", p.running},
                   {"pending", p.pending},
                   {"total", p.pending + p.running + p.done + p.failed},
                   {"created_at", r.rec.created_at},
                   {"finished_at", r.rec.finished_at.empty() ? nlohmann::json()
                                                             : nlohmann::json(r.rec.finished_at)},
                   {"tags", r.rec.tags},
                   {"description", r.description},
                   {"note", r.rec.note}});
  }
  return arr.dump(1) + "\n";
}

int RunList(ListFlags& a) {
  if (a.format != "table" && a.format != "csv" && a.format != "json")
    return Fail("--format: unknown format '" + a.format + "' (table, csv or json)");
  auto store = ResultsReader::Open(a.db.db);
  if (!store.ok()) return Fail(store.status().message());
  auto sweeps = (*store)->ListSweeps();
  if (!sweeps.ok()) return Fail(sweeps.status().message(), kExitFailedJobs);
  auto counts = (*store)->ProgressOfAll();
  if (!counts.ok()) return Fail(counts.status().message(), kExitFailedJobs);
  std::map<std::string, SweepProgress> progress = std::move(counts).value();
  std::vector<Row> rows;
  for (auto& rec : *sweeps) {
    if (!a.tag.empty() && std::find(rec.tags.begin(), rec.tags.end(), a.tag) == rec.tags.end())
      continue;
    Row r;
    r.p = progress[rec.name];
    r.state = ShownState(rec);
    LoadedSweep loaded = ParseStoredSweep(std::move(rec));
    r.description = Description(loaded);
    r.rec = std::move(loaded.record);
    rows.push_back(std::move(r));
  }
  const std::string text = a.format == "csv"    ? Csv(rows)
                           : a.format == "json" ? Json(rows)
                                                : Table(rows);
  Status s = WriteAll(stdout, text);
  return s.ok() ? kExitOk : Fail(s.message(), kExitFailedJobs);
}

}  // namespace

Command AddListCommand(CLI::App& app) {
  auto f = std::make_shared<ListFlags>();
  auto* c = app.add_subcommand("list",
                               "Every sweep in the DB: name, task, state, done/failed/total, "
                               "created, tags, description");
  AddDbFlags(c, &f->db, SweepOption::kNone);
  c->add_option("--format", f->format, "table | csv | json")->capture_default_str();
  c->add_option("--tag", f->tag, "only the sweeps with this tag");
  return {c, [f] { return RunList(*f); }};
}

}  // namespace dpw::cli
