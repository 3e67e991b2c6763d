// `dpw-coordinator show NAME`: one sweep in full — its spec, grid and sample keys with
// their values, jobs by state, the workers that ran its jobs, its note and tags.
#include <cstdio>
#include <memory>
#include <string>

#include "coordinator/spec/sweep_spec.h"
#include "coordinator/analysis/status_report.h"
#include "coordinator/analysis/text_format.h"
#include "coordinator/commands/commands.h"
#include "coordinator/commands/lifecycle.h"

namespace dpw::cli {
namespace {

// Returns `values` as "[a, b, c]".
std::string ValueList(const std::vector<ParamValue>& values) {
  std::string s = "[";
  for (size_t i = 0; i < values.size(); ++i) s += (i ? ", " : "") + CellValueText(values[i]);
  return s + "]";
}

// Returns the seeds as "5 (0..4)" or "3 (7, 9, 11)".
std::string SeedText(const std::vector<uint64_t>& seeds) {
  bool range = true;
  for (size_t i = 0; i < seeds.size(); ++i) range &= seeds[i] == i;
  std::string s = std::to_string(seeds.size()) + " (";
  if (range && !seeds.empty()) return s + "0.." + std::to_string(seeds.size() - 1) + ")";
  for (size_t i = 0; i < seeds.size() && i < 8; ++i)
    s += (i ? ", " : "") + std::to_string(seeds[i]);
  return s + (seeds.size() > 8 ? ", …)" : ")");
}

// Returns the lines describing the parsed spec: seeds, episodes, params, grid, sample.
std::string SpecLines(const SweepSpec& spec) {
  std::string t = "  seeds: " + SeedText(spec.seeds) +
                  "; episodes: " + std::to_string(spec.episodes) +
                  "; max_attempts: " + std::to_string(spec.max_attempts) +
                  "; job_timeout: " + ShortNumber(spec.job_timeout_s) + " s\n";
  if (!spec.params.empty()) {
    t += "  params:";
    for (const auto& [k, v] : spec.params) t += " " + k + " = " + CellValueText(v) + ";";
    t.back() = '\n';
  }
  for (const auto& [k, values] : spec.grid) t += "  grid: " + k + " = " + ValueList(values) + "\n";
  if (!spec.sample.empty()) {
    t += "  sample: " + std::to_string(spec.samples) + " points (" + spec.sampler + ", seed " +
         std::to_string(spec.sample_seed) + ")\n";
    for (const auto& p : spec.sample) {
      switch (p.dist) {
        case SampledParam::Dist::kUniform:
          t += "    " + p.key + " ~ uniform [" + ShortNumber(p.lo) + ", " + ShortNumber(p.hi) +
               "]\n";
          break;
        case SampledParam::Dist::kLogUniform:
          t += "    " + p.key + " ~ loguniform [" + ShortNumber(p.lo) + ", " + ShortNumber(p.hi) +
               "]\n";
          break;
        case SampledParam::Dist::kInt:
          t += "    " + p.key + " ~ int [" + ShortNumber(p.lo) + ", " + ShortNumber(p.hi) + "]\n";
          break;
        case SampledParam::Dist::kChoice:
          t += "    " + p.key + " ~ choice " + ValueList(p.choices) + "\n";
          break;
      }
    }
  }
  return t;
}

int RunShow(DbFlags& a) {
  auto store = OpenForSweep(&a);
  if (!store.ok()) return Fail(store.status().message());
  auto loaded = (*store)->LoadSweep(a.sweep);
  if (!loaded.ok() || !*loaded) return Fail("cannot read sweep " + a.sweep, kExitFailedJobs);
  const SweepRecord& s = (*loaded)->record;
  auto report = ReadStatusReport(**store, s);
  if (!report.ok()) return Fail(report.status().message(), kExitFailedJobs);
  const StatusReport& r = *report;
  const StatusOr<SweepSpec>& spec = (*loaded)->spec;

  std::string t = "sweep " + s.name + " (" + s.task + "): " + r.shown_state + "\n";
  t += "  created " + s.created_at + (s.finished_at.empty() ? "" : ", finished " + s.finished_at) +
       "\n";
  if (spec.ok() && !spec->description.empty()) t += "  description: " + spec->description + "\n";
  if (!s.note.empty()) t += "  note: " + IndentedLines(s.note, "        ") + "\n";
  if (!s.tags.empty()) t += "  tags: " + JoinTags(s.tags, " ") + "\n";
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "  jobs: %lld total, %lld done, %lld running, %lld queued on workers, %lld "
                "pending, %lld failed\n",
                static_cast<long long>(r.total), static_cast<long long>(r.done),
                static_cast<long long>(r.running), static_cast<long long>(r.queued),
                static_cast<long long>(r.pending), static_cast<long long>(r.failed));
  t += buf;
  if (spec.ok())
    t += SpecLines(*spec);
  else
    t += "  (the stored spec no longer parses: " + spec.status().message() + ")\n";
  if (!r.workers.empty()) {
    t += "  workers that ran its jobs:\n";
    for (const auto& w : r.workers) {
      t += "    " + w.worker.id + (w.worker.host.empty() ? "" : " on " + w.worker.host) + ": " +
           std::to_string(w.worker.done) + " done";
      if (w.running + w.queued > 0)
        t += ", " + std::to_string(w.running) + " running, " + std::to_string(w.queued) + " queued";
      if (r.alive && w.worker.serving) t += " (serving it now)";
      if (w.worker.set_aside) t += " (set aside)";
      t += "\n";
    }
  }
  t += "  spec (as stored):\n";
  std::string line;
  for (size_t i = 0; i <= s.spec.size(); ++i) {
    if (i == s.spec.size() || s.spec[i] == '\n') {
      if (i < s.spec.size() || !line.empty()) t += "    " + line + "\n";
      line.clear();
    } else {
      line += s.spec[i];
    }
  }
  Status st = WriteAll(stdout, t);
  return st.ok() ? kExitOk : Fail(st.message(), kExitFailedJobs);
}

}  // namespace

Command AddShowCommand(CLI::App& app) {
  auto f = std::make_shared<DbFlags>();
  auto* c = app.add_subcommand(
      "show", "One sweep in full: its spec, grid values, jobs by state, workers, note and tags");
  AddSweepArgument(c, f.get());
  return {c, [f] { return RunShow(*f); }};
}

}  // namespace dpw::cli
