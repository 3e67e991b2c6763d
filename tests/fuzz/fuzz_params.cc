// Fuzz target: parameter parsing, text → value: run-one's options (CLI11 and
// worker/job/job_options.cc, then MakeJob) and typed values through ParamDef::Check.
#include <fuzzer/FuzzedDataProvider.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "common/job.h"
#include "common/job_id.h"
#include "common/learner_params.h"
#include "envs/task_registry.h"
#include "tests/fuzz/fuzz_check.h"
#include "worker/job/job_options.h"

namespace {

using dpw::fuzz::Check;

// Every parameter definition of every task, learner and evaluation ones included.
const std::vector<dpw::ParamDef>& AllDefs() {
  static const std::vector<dpw::ParamDef> defs = [] {
    std::vector<dpw::ParamDef> d;
    for (const auto& name : dpw::TaskNames())
      for (auto& def : dpw::JobParamDefs(*dpw::FindTask(name))) d.push_back(def);
    return d;
  }();
  return defs;
}

// Returns a value text: often a number near a boundary, else any bytes.
std::string ValueText(FuzzedDataProvider& p) {
  static const char* const kEdges[] = {"0",     "1",      "-1",     "1e-320", "1e308", "-0",
                                       "nan",   "inf",    "0x10",   "1e-20",  "100",   "0.999",
                                       "1e400", "-1e400", "0.0005", "1000",   "plain", "on"};
  switch (p.ConsumeIntegralInRange(0, 3)) {
    case 0:
      return kEdges[p.ConsumeIntegralInRange<size_t>(0, std::size(kEdges) - 1)];
    case 1:
      return std::to_string(p.ConsumeFloatingPoint<double>());
    default:
      return p.ConsumeRandomLengthString(64);
  }
}

// Aborts unless every real of `job` reads back bit-identically from its canonical text.
void CheckRoundTrip(const dpw::Job& job) {
  for (const auto& [name, v] : job.params.values()) {
    if (const auto* d = std::get_if<double>(&v)) {
      const std::string text = dpw::ParamValueToString(v);
      const double back = std::strtod(text.c_str(), nullptr);
      Check(std::memcmp(&back, d, sizeof back) == 0, "real round trip", name + "=" + text);
    }
  }
}

void FuzzOptions(FuzzedDataProvider& p) {
  const auto tasks = dpw::TaskNames();
  std::vector<std::string> args = {
      "--task",
      p.ConsumeBool() ? tasks[p.ConsumeIntegralInRange<size_t>(0, tasks.size() - 1)]
                      : p.ConsumeRandomLengthString(16),
      "--seed",
      ValueText(p),
      "--episodes",
      p.ConsumeBool() ? "1" : ValueText(p)};
  const int n = p.ConsumeIntegralInRange(0, 12);
  for (int i = 0; i < n; ++i) {
    const auto& def = AllDefs()[p.ConsumeIntegralInRange<size_t>(0, AllDefs().size() - 1)];
    std::string opt = "--" + def.name;
    std::replace(opt.begin(), opt.end(), '_', '-');
    args.push_back(opt);
    args.push_back(ValueText(p));
  }
  // One app for every input (building one costs more than a parse): cleared between.
  static CLI::App& app = *new CLI::App;
  static dpw::JobOptions& options = *new dpw::JobOptions;
  static const bool added = (options.AddTo(&app, 1, "episodes"), true);
  (void)added;
  app.clear();
  options.Reset();
  std::reverse(args.begin(), args.end());  // CLI11 takes them last first
  try {
    app.parse(args);
  } catch (const CLI::Error&) {
    return;  // CLI11's own errors (unknown option, missing value)
  }
  auto job = options.Build();
  if (!job.ok()) {
    dpw::fuzz::CheckMessage(job.status().message());
    return;
  }
  CheckRoundTrip(*job);
  Check(dpw::JobId(*job) == dpw::JobId(*job), "job id is a function of the job");
  Check(job->params.Real("C") > 0 && job->params.Real("C") <= 100, "C in range");
}

void FuzzValues(FuzzedDataProvider& p) {
  const auto& def = AllDefs()[p.ConsumeIntegralInRange<size_t>(0, AllDefs().size() - 1)];
  dpw::ParamValue v;
  switch (p.ConsumeIntegralInRange(0, 2)) {
    case 0:
      v = p.ConsumeIntegral<int64_t>();
      break;
    case 1:
      v = p.ConsumeFloatingPoint<double>();
      break;
    default:
      v = p.ConsumeRandomLengthString(256);
      break;
  }
  auto checked = def.Check(v);
  if (!checked.ok()) {
    dpw::fuzz::CheckMessage(checked.status().message());
    return;
  }
  if (const auto* d = std::get_if<double>(&*checked)) {
    Check(*d == *d, "a checked real is a number");
    Check(*d >= def.lo && *d <= def.hi, "a checked real is in range", def.name);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider p(data, size);
  if (p.ConsumeBool())
    FuzzOptions(p);
  else
    FuzzValues(p);
  return 0;
}
