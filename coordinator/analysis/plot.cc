#include "coordinator/analysis/plot.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <set>

#include "common/partial_file.h"
#include "coordinator/analysis/grid_keys.h"
#include "coordinator/analysis/text_format.h"

namespace dpw {
namespace {

// Okabe–Ito colours (distinguishable with colour-blindness), by λ index.
constexpr const char* kColours[] = {"#0072b2", "#d55e00", "#009e73", "#cc79a7",
                                    "#e69f00", "#56b4e9", "#000000", "#f0e442"};
constexpr int kPanelWidth = 640, kPanelHeight = 400, kTitleHeight = 70;

// `s` as a gnuplot single-quoted string (no escapes; a quote is doubled).
std::string Quote1(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

// `s` as a gnuplot double-quoted string ("\n" for line breaks).
std::string Quote2(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\')
      q += std::string("\\") + c;
    else if (c == '\n')
      q += "\\n";
    else
      q += c;
  }
  return q + "\"";
}

// `%.17g`: data survive the round trip exactly.
std::string Exact(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// The sweeps of a figure: "fig1" or "a, b".
std::string Title(const PlotOptions& o) {
  if (o.sweeps.empty()) return o.sweep;
  std::string t;
  for (const auto& s : o.sweeps) t += (t.empty() ? "" : ", ") + s;
  return t;
}

std::string ExactValue(const ParamValue& v) {
  if (const auto* d = std::get_if<double>(&v)) return Exact(*d);
  return ParamValueToString(v);
}

bool HasBand(const CellCurve& c) {
  return std::any_of(c.points.begin(), c.points.end(), [](const CurvePoint& p) { return p.n > 1; });
}

// Returns the smallest and largest n over every point.
std::pair<int64_t, int64_t> SeedRange(const std::vector<CellCurve>& curves) {
  int64_t lo = 0, hi = 0;
  bool first = true;
  for (const auto& c : curves)
    for (const auto& p : c.points) {
      lo = first ? p.n : std::min(lo, p.n);
      hi = first ? p.n : std::max(hi, p.n);
      first = false;
    }
  return {lo, hi};
}

// Returns the path of `program` (looked up on PATH unless it has a '/'), or "".
std::string FindProgram(const std::string& program) {
  if (program.find('/') != std::string::npos)
    return access(program.c_str(), X_OK) == 0 ? program : "";
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  size_t start = 0;
  while (start <= dirs.size()) {
    size_t end = dirs.find(':', start);
    if (end == std::string::npos) end = dirs.size();
    std::string dir = dirs.substr(start, end - start);
    if (dir.empty()) dir = ".";
    const std::string candidate = dir + "/" + program;
    struct stat st;
    if (stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) &&
        access(candidate.c_str(), X_OK) == 0)
      return candidate;
    start = end + 1;
  }
  return "";
}

Status WriteFile(const std::string& path, const std::string& text) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return Status::IoError("cannot write " + path + ": " + std::strerror(errno));
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  if (std::fclose(f) != 0 || !ok) {
    std::remove(path.c_str());
    return Status::IoError("writing " + path + " failed");
  }
  return Status::Ok();
}

// Runs `argv` (argv[0] a path) in folder `dir` with stdin from /dev/null; returns its
// exit status (128 + signal), its stdout and stderr together in `*output`.
StatusOr<int> RunIn(const std::string& dir, const std::vector<std::string>& argv,
                    std::string* output) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0)
    return Status::IoError(std::string("pipe: ") + std::strerror(errno));
  std::vector<char*> cargv;
  for (const auto& a : argv) cargv.push_back(const_cast<char*>(a.c_str()));
  cargv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) {
    close(fds[0]);
    close(fds[1]);
    return Status::IoError(std::string("fork: ") + std::strerror(errno));
  }
  if (pid == 0) {  // the child: only async-signal-safe calls until exec
    const int devnull = open("/dev/null", O_RDONLY);
    if (devnull >= 0) dup2(devnull, STDIN_FILENO);
    dup2(fds[1], STDOUT_FILENO);
    dup2(fds[1], STDERR_FILENO);
    if (chdir(dir.c_str()) != 0) _exit(126);
    execv(cargv[0], cargv.data());
    _exit(127);
  }
  close(fds[1]);
  char buf[4096];
  for (;;) {
    const ssize_t n = read(fds[0], buf, sizeof buf);
    if (n > 0) {
      if (output->size() < (1u << 20)) output->append(buf, static_cast<size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      break;
    }
  }
  close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return Status::IoError(std::string("waitpid: ") + std::strerror(errno));
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

// The last non-empty line of `text`, trimmed.
std::string LastLine(const std::string& text) {
  size_t end = text.size();
  while (end > 0) {
    while (end > 0 && (text[end - 1] == '\n' || text[end - 1] == ' ' || text[end - 1] == '\r'))
      --end;
    size_t start = text.rfind('\n', end == 0 ? 0 : end - 1);
    start = start == std::string::npos ? 0 : start + 1;
    std::string line = text.substr(start, end - start);
    if (line.find_first_not_of(" \t^") != std::string::npos) return line;
    end = start;
  }
  return "";
}

}  // namespace

ParamValue CurveValue(const CellCurve& c, const std::string& key) {
  if (auto it = c.cell.find(key); it != c.cell.end()) return it->second;
  if (auto it = c.params.find(key); it != c.params.end()) return it->second;
  if (key == kSweepKey) return c.sweep;
  if (key == "lambda") return c.lambda;
  return std::string();
}

PlotLayout LayoutPlot(const std::vector<CellCurve>& curves, const std::string& by) {
  PlotLayout layout;
  layout.by = by;
  std::vector<std::map<std::string, ParamValue>> keyed;
  std::vector<const std::map<std::string, ParamValue>*> cells;
  for (const auto& c : curves) {
    cells.push_back(&c.cell);
    keyed.push_back({{by, CurveValue(c, by)}});
  }
  std::vector<const std::map<std::string, ParamValue>*> value_maps;
  for (const auto& k : keyed) value_maps.push_back(&k);
  layout.values = KeyLevels(value_maps, by);
  layout.dims = OuterToInnerKeys(cells, {by});
  // Each key's values in order of first appearance ("" for a cell without the key).
  std::vector<std::vector<std::string>> values(layout.dims.size());
  for (const auto& c : curves)
    for (size_t d = 0; d < layout.dims.size(); ++d) {
      const std::string v = CellValueText(c.cell, layout.dims[d]);
      if (std::find(values[d].begin(), values[d].end(), v) == values[d].end())
        values[d].push_back(v);
    }
  // Panels keyed by their value indices, in row-major order.
  std::map<std::vector<size_t>, std::vector<size_t>> by_panel;
  for (size_t i = 0; i < curves.size(); ++i) {
    std::vector<size_t> key;
    for (size_t d = 0; d < layout.dims.size(); ++d) {
      const std::string v = CellValueText(curves[i].cell, layout.dims[d]);
      key.push_back(static_cast<size_t>(std::find(values[d].begin(), values[d].end(), v) -
                                        values[d].begin()));
    }
    by_panel[key].push_back(i);
  }
  for (auto& [key, members] : by_panel) {
    PlotLayout::Panel p;
    for (size_t d = 0; d < key.size(); ++d) {
      if (!p.title.empty()) p.title += ", ";
      p.title += layout.dims[d] + " = " + values[d][key[d]];
    }
    auto rank = [&](size_t i) {
      const ParamValue v = CurveValue(curves[i], by);
      return std::find(layout.values.begin(), layout.values.end(), v) - layout.values.begin();
    };
    std::stable_sort(members.begin(), members.end(),
                     [&](size_t a, size_t b) { return rank(a) < rank(b); });
    p.curves = members;
    layout.panels.push_back(std::move(p));
  }
  const int n = static_cast<int>(layout.panels.size());
  size_t full = 1;
  for (const auto& v : values) full *= v.size();
  if (layout.dims.size() >= 2 && static_cast<size_t>(n) == full) {
    layout.cols = static_cast<int>(values.back().size());
  } else if (n <= 4) {
    layout.cols = std::max(1, n);
  } else {
    layout.cols = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  }
  layout.rows = std::max(1, (n + layout.cols - 1) / layout.cols);
  return layout;
}

PlotFiles RenderPlot(const std::vector<CellCurve>& curves, const PlotLayout& layout,
                     const PlotOptions& options, const std::string& data_name,
                     const std::string& figure_name) {
  const bool test = options.metric == Metric::kTest;
  const bool svg =
      figure_name.size() >= 4 && figure_name.compare(figure_name.size() - 4, 4, ".svg") == 0;
  PlotFiles f;
  // The data: one block per panel × λ, blocks two blank lines apart (gnuplot's index).
  const std::string& by = layout.by;
  f.data = "# " + data_name + ": generated by dpw-coordinator plot from " + Title(options) + " (" +
           (test ? "test_return" : "train_return") + "); one block per panel and " + by +
           "\n# columns: episode mean mean-ci95 mean+ci95 n "
           "(ci95 = t95(n-1) * sd / sqrt(n), Student t; 0 when n = 1)\n";
  std::string plots;
  int block = 0;
  for (size_t pi = 0; pi < layout.panels.size(); ++pi) {
    const auto& panel = layout.panels[pi];
    std::string clauses;
    for (size_t ci : panel.curves) {
      const CellCurve& c = curves[ci];
      if (block > 0) f.data += "\n\n";
      f.data += "# block " + std::to_string(block) + ": " +
                (panel.title.empty() ? std::string() : panel.title + ", ") + by + " = " +
                ExactValue(CurveValue(c, by)) + "\n";
      for (const auto& p : c.points)
        f.data += std::to_string(p.episode) + " " + Exact(p.mean) + " " + Exact(p.mean - p.ci95) +
                  " " + Exact(p.mean + p.ci95) + " " + std::to_string(p.n) + "\n";
      const ParamValue value = CurveValue(c, by);
      const size_t li = static_cast<size_t>(
          std::find(layout.values.begin(), layout.values.end(), value) - layout.values.begin());
      const std::string colour = kColours[li % (sizeof kColours / sizeof kColours[0])];
      const std::string src = "datafile index " + std::to_string(block);
      if (HasBand(c))
        clauses += (clauses.empty() ? "" : ", \\\n     ") + src +
                   " using 1:3:4 with filledcurves lc rgb '" + colour + "' notitle";
      clauses += (clauses.empty() ? "" : ", \\\n     ") + src + " using 1:2 with " +
                 (test ? "linespoints pt 7 ps 0.5" : "lines") + " lw 1.5 lc rgb '" + colour +
                 "' title " + Quote1(KeyLabel(by) + " = " + CellValueText(value));
      ++block;
    }
    plots += "\n# panel " + std::to_string(pi + 1) + "\nset title " + Quote1(panel.title) +
             "\nplot " + clauses + "\n";
  }

  const auto [lo, hi] = SeedRange(curves);
  const std::string seeds = lo == hi ? std::to_string(hi) + (hi == 1 ? " seed" : " seeds")
                                     : std::to_string(lo) + "–" + std::to_string(hi) + " seeds";
  std::string title = Title(options) + ": mean " +
                      (test ? "test return (greedy evaluation)" : "cumulated reward per episode") +
                      (hi > 1 ? " ± 95% CI" : "") + ", " + seeds;
  if (!options.description.empty()) title += "\n" + options.description;
  const int width = layout.cols * kPanelWidth;
  const int height = layout.rows * kPanelHeight + kTitleHeight;
  const std::string terminal = svg ? "set terminal svg size " + std::to_string(width) + "," +
                                         std::to_string(height) +
                                         " dynamic font 'sans,10' background rgb 'white'"
                                   : "set terminal pngcairo size " + std::to_string(width) + "," +
                                         std::to_string(height) + " font 'sans,10'";
  f.script = "# " + figure_name.substr(0, figure_name.rfind('.')) +
             ".gp: generated by dpw-coordinator plot (" + Title(options) + ", metric " +
             (test ? "test" : "train") + (options.db.empty() ? "" : ", DB " + options.db) +
             ").\n# Data: " + data_name + ", one block (index) per panel and " + by +
             ": episode, mean, mean - ci95, mean + ci95, n.\n"
             "# Restyle at will and rerun from this folder: gnuplot " +
             figure_name.substr(0, figure_name.rfind('.')) +
             ".gp\n"
             "if (!exists(\"datafile\")) datafile = " +
             Quote1(data_name) + "\nif (!exists(\"outfile\")) outfile = " + Quote1(figure_name) +
             "\nset encoding utf8\n" + terminal +
             "\nset termoption noenhanced\nset output outfile\n"
             "set style fill transparent solid 0.2 noborder\nset grid\n"
             "set key outside right top vertical samplen 2\n"
             "set xlabel 'episode'\nset ylabel " +
             Quote1(test ? "test return" : "cumulated reward") + "\nset multiplot layout " +
             std::to_string(layout.rows) + "," + std::to_string(layout.cols) + " rowsfirst title " +
             Quote2(title) + " font ',12'\n" + plots + "\nunset multiplot\nunset output\n";
  return f;
}

namespace {

// The final-return panels of `sweeps` against sampled key `key`: one per combination of
// the varied keys that are not sampled, each cell with a done job a point. Empty when a
// value of `key` is not a number (a sampled choice: plotted as lines instead).
StatusOr<std::vector<FinalPanel>> FinalPanels(ResultsReader& store,
                                              const std::vector<std::string>& sweeps,
                                              const std::string& key, const PlotOptions& options) {
  std::vector<CellResult> cells;
  for (const auto& sweep : sweeps) {
    auto c = store.CellResults(sweep, options.window);
    if (!c.ok()) return c.status();
    const size_t before = cells.size();
    for (auto& r : *c)
      if (r.seeds_done > 0) cells.push_back(std::move(r));
    if (cells.size() == before)
      return Status::NotFound("sweep '" + sweep + "' has no done jobs yet");
  }
  const bool several = sweeps.size() > 1;
  std::vector<std::map<std::string, ParamValue>> keyed;
  for (const auto& c : cells) keyed.push_back(several ? WithSweep(c.params, c.sweep) : c.params);
  std::vector<const std::map<std::string, ParamValue>*> ptrs, grid;
  for (const auto& k : keyed) ptrs.push_back(&k);
  for (const auto& c : cells) grid.push_back(&c.cell);
  std::vector<std::string> dims;
  for (const auto& k : VariedKeys(ptrs, grid, options.keys.spec))
    if (std::find(options.keys.sampled.begin(), options.keys.sampled.end(), k) ==
        options.keys.sampled.end())
      dims.push_back(k);
  std::vector<FinalPanel> panels;
  std::vector<std::string> titles;
  for (size_t i = 0; i < cells.size(); ++i) {
    auto it = keyed[i].find(key);
    if (it == keyed[i].end()) continue;
    if (std::holds_alternative<std::string>(it->second)) return std::vector<FinalPanel>();
    std::string title;
    for (const auto& d : dims)
      title += (title.empty() ? "" : ", ") + d + " = " + CellValueText(keyed[i], d);
    auto at = std::find(titles.begin(), titles.end(), title);
    if (at == titles.end()) {
      titles.push_back(title);
      panels.push_back({title, {}});
      at = titles.end() - 1;
    }
    FinalPanel::Point p;
    p.x = std::holds_alternative<int64_t>(it->second)
              ? static_cast<double>(std::get<int64_t>(it->second))
              : std::get<double>(it->second);
    p.mean = cells[i].mean;
    p.ci95 = cells[i].ci95;
    p.n = cells[i].seeds_done;
    panels[static_cast<size_t>(at - titles.begin())].points.push_back(p);
  }
  for (auto& p : panels)
    std::stable_sort(p.points.begin(), p.points.end(),
                     [](const auto& a, const auto& b) { return a.x < b.x; });
  return panels;
}

}  // namespace

PlotFiles RenderFinalPlot(const std::vector<FinalPanel>& panels, const std::string& key,
                          const PlotOptions& options, const std::string& data_name,
                          const std::string& figure_name) {
  const bool svg =
      figure_name.size() >= 4 && figure_name.compare(figure_name.size() - 4, 4, ".svg") == 0;
  PlotFiles f;
  f.data = "# " + data_name + ": generated by dpw-coordinator plot from " + Title(options) +
           " (final return against " + key + "); one block per panel\n# columns: " + key +
           " mean mean-ci95 mean+ci95 n (mean over each cell's done seeds of each job's mean "
           "train return over its last " +
           std::to_string(options.window) + " episodes; ci95 = t95(n-1) * sd / sqrt(n))\n";
  std::string plots;
  int64_t lo = 0, hi = 0;
  bool first = true;
  for (size_t pi = 0; pi < panels.size(); ++pi) {
    if (pi > 0) f.data += "\n\n";
    f.data += "# block " + std::to_string(pi) + ": " + panels[pi].title + "\n";
    for (const auto& p : panels[pi].points) {
      f.data += Exact(p.x) + " " + Exact(p.mean) + " " + Exact(p.mean - p.ci95) + " " +
                Exact(p.mean + p.ci95) + " " + std::to_string(p.n) + "\n";
      lo = first ? p.n : std::min(lo, p.n);
      hi = first ? p.n : std::max(hi, p.n);
      first = false;
    }
    const std::string src = "datafile index " + std::to_string(pi);
    plots += "\n# panel " + std::to_string(pi + 1) + "\nset title " + Quote1(panels[pi].title) +
             "\nplot " + src + " using 1:2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '" + kColours[0] +
             "' title 'mean ± 95% CI'\n";
  }
  const int n = static_cast<int>(panels.size());
  const int cols =
      n <= 4 ? std::max(1, n) : static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  const int rows = std::max(1, (n + cols - 1) / cols);
  const std::string seeds = lo == hi ? std::to_string(hi) + (hi == 1 ? " seed" : " seeds")
                                     : std::to_string(lo) + "–" + std::to_string(hi) + " seeds";
  std::string title = Title(options) + ": final return (mean of each job's last " +
                      std::to_string(options.window) + " episodes) against " + key +
                      (hi > 1 ? " ± 95% CI" : "") + ", " + seeds + " per point";
  if (!options.description.empty()) title += "\n" + options.description;
  const int width = cols * kPanelWidth, height = rows * kPanelHeight + kTitleHeight;
  const std::string size = std::to_string(width) + "," + std::to_string(height);
  const std::string terminal =
      svg ? "set terminal svg size " + size + " dynamic font 'sans,10' background rgb 'white'"
          : "set terminal pngcairo size " + size + " font 'sans,10'";
  const std::string stem = figure_name.substr(0, figure_name.rfind('.'));
  f.script = "# " + stem + ".gp: generated by dpw-coordinator plot (" + Title(options) +
             ", final return against " + key + (options.db.empty() ? "" : ", DB " + options.db) +
             ").\n# Data: " + data_name + ", one block (index) per panel: " + key +
             ", mean, mean - ci95, mean + ci95, n.\n# Restyle at will and rerun from this folder: "
             "gnuplot " +
             stem + ".gp\nif (!exists(\"datafile\")) datafile = " + Quote1(data_name) +
             "\nif (!exists(\"outfile\")) outfile = " + Quote1(figure_name) +
             "\nset encoding utf8\n" + terminal +
             "\nset termoption noenhanced\nset output outfile\nset grid\nset offsets graph 0.05, "
             "graph 0.05, graph 0.05, graph 0.05\nset key outside right top vertical samplen 2\n"
             "set xlabel " +
             Quote1(key) + "\nset ylabel 'final return'\nset multiplot layout " +
             std::to_string(rows) + "," + std::to_string(cols) + " rowsfirst title " +
             Quote2(title) + " font ',12'\n" + plots + "\nunset multiplot\nunset output\n";
  return f;
}

namespace {

// Where a figure goes: its folder, its file name and that name without its extension.
struct PlotTarget {
  std::string dir, name, stem;
};

// The folder and names of --out `out`: a .png or .svg in a folder that exists.
StatusOr<PlotTarget> TargetOf(const std::string& out) {
  PlotTarget t;
  const size_t slash = out.rfind('/');
  t.dir = slash == std::string::npos ? "." : slash == 0 ? "/" : out.substr(0, slash);
  t.name = slash == std::string::npos ? out : out.substr(slash + 1);
  const size_t dot = t.name.rfind('.');
  const std::string ext = dot == std::string::npos ? "" : t.name.substr(dot);
  if (dot == 0 || (ext != ".png" && ext != ".svg"))
    return Status::InvalidArgument("--out: '" + out + "' must end in .png or .svg");
  struct stat st;
  if (stat(t.dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    return Status::InvalidArgument("--out: folder '" + t.dir + "' does not exist");
  t.stem = t.name.substr(0, dot);
  return t;
}

// Keeps in each curve's cell only the keys that vary across `curves` (the sweep too, with
// several sweeps): those make the cells. Fails when --by names a key that does not vary;
// notes it when the default, λ, does not.
Status KeepVariedKeys(const std::vector<std::string>& sweeps, const std::string& by,
                      const PlotOptions& options, std::vector<CellCurve>* curves) {
  const bool several = sweeps.size() > 1;
  std::vector<std::map<std::string, ParamValue>> keyed;
  for (const auto& c : *curves)
    keyed.push_back(several ? WithSweep(c.params.empty() ? c.cell : c.params, c.sweep)
                            : (c.params.empty() ? c.cell : c.params));
  std::vector<const std::map<std::string, ParamValue>*> ptrs, grid;
  for (const auto& k : keyed) ptrs.push_back(&k);
  for (const auto& c : *curves) grid.push_back(&c.cell);
  const std::vector<std::string> varied = VariedKeys(ptrs, grid, options.keys.spec);
  if (std::find(varied.begin(), varied.end(), by) == varied.end()) {
    std::string list;
    for (const auto& v : varied) list += (list.empty() ? "" : ", ") + v;
    const std::string where = SweepsText(sweeps);
    if (!options.by.empty())
      return Status::InvalidArgument("--by " + by + ": " + by + " does not vary in " + where +
                                     (list.empty() ? "" : "; plot by one of: " + list));
    if (!list.empty())
      std::fprintf(
          stderr,
          "note: λ does not vary in %s; plot --by KEY (one of: %s) draws a line per value\n",
          where.c_str(), list.c_str());
  }
  for (size_t i = 0; i < curves->size(); ++i) {
    std::map<std::string, ParamValue> cell;
    for (const auto& k : varied)
      if (auto it = keyed[i].find(k); it != keyed[i].end()) cell.emplace(k, it->second);
    (*curves)[i].cell = std::move(cell);
  }
  return Status::Ok();
}

// Writes `files` under temporary names in the figure's folder, runs `gnuplot` there on
// them and renames the data, the script and the figure once it drew one.
Status Draw(const std::string& gnuplot, const PlotTarget& t, const PlotFiles& files) {
  auto in_dir = [&](const std::string& n) { return t.dir + "/" + n; };
  PartialFile data(in_dir(t.stem + ".dat")), script(in_dir(t.stem + ".gp")), figure(in_dir(t.name));
  Status s = WriteFile(data.temp(), files.data);
  if (s.ok()) s = WriteFile(script.temp(), files.script);
  if (!s.ok()) return s;
  std::string output;
  auto rc =
      RunIn(t.dir,
            {gnuplot, "-e",
             "datafile = " + Quote1(data.temp_name()) + "; outfile = " + Quote1(figure.temp_name()),
             script.temp_name()},
            &output);
  if (!rc.ok() || *rc != 0) {
    if (!rc.ok()) return rc.status();
    std::string why = LastLine(output);
    if (*rc == 127 && why.empty()) why = "cannot execute " + gnuplot;
    return Status::Internal(gnuplot + " failed (exit status " + std::to_string(*rc) + ") on " +
                            t.stem + ".gp" + (why.empty() ? "" : ": " + why));
  }
  struct stat st;
  if (stat(figure.temp().c_str(), &st) != 0 || st.st_size == 0)
    return Status::Internal(gnuplot + " wrote no figure (" + LastLine(output) + ")");
  if (!output.empty()) {
    // Warnings of a successful run (e.g. an empty data block), passed on.
    std::fprintf(stderr, "warning: gnuplot: %s\n", LastLine(output).c_str());
  }
  for (PartialFile* f : {&data, &script, &figure}) {
    if (Status c = f->Commit(); !c.ok()) return c;
  }
  return Status::Ok();
}

}  // namespace

Status WritePlot(ResultsReader& store, const PlotOptions& options) {
  auto target = TargetOf(options.out);
  if (!target.ok()) return target.status();
  const std::string gnuplot = FindProgram(options.gnuplot);
  if (gnuplot.empty())
    return Status::IoError(options.gnuplot +
                           " not found on PATH; install gnuplot (Debian: apt-get install "
                           "gnuplot-nox) to draw plots");

  const std::vector<std::string> sweeps =
      options.sweeps.empty() ? std::vector<std::string>{options.sweep} : options.sweeps;
  const std::string by = options.by.empty() ? "lambda" : options.by;
  const bool sampled = std::find(options.keys.sampled.begin(), options.keys.sampled.end(), by) !=
                       options.keys.sampled.end();
  const std::string data_name = target->stem + ".dat";
  PlotFiles files;
  if (sampled) {
    auto panels = FinalPanels(store, sweeps, by, options);
    if (!panels.ok()) return panels.status();
    if (!panels->empty()) files = RenderFinalPlot(*panels, by, options, data_name, target->name);
  }
  if (files.script.empty()) {
    std::vector<CellCurve> curves;
    for (const auto& sweep : sweeps) {
      auto c = store.CellCurves(sweep, options.metric);
      if (!c.ok()) return c.status();
      if (c->empty()) {
        auto progress = store.Progress(sweep);
        if (!progress.ok()) return progress.status();
        if (progress->done == 0)
          return Status::NotFound("sweep '" + sweep + "' has no done jobs yet");
        return Status::NotFound("sweep '" + sweep +
                                "' has no test returns (set eval_every in the spec's [params] to "
                                "record them, or plot --metric train)");
      }
      for (auto& cc : *c) curves.push_back(std::move(cc));
    }
    if (Status s = KeepVariedKeys(sweeps, by, options, &curves); !s.ok()) return s;
    const PlotLayout layout = LayoutPlot(curves, by);
    files = RenderPlot(curves, layout, options, data_name, target->name);
  }
  return Draw(gnuplot, *target, files);
}

}  // namespace dpw
