// What every dpw-coordinator command shares: exit codes, error lines, the DB and sweep
// options, and the parsing of --format and --metric.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "common/status.h"
#include "coordinator/analysis/grid_keys.h"
#include "coordinator/analysis/report.h"
#include "coordinator/store/results_reader.h"
#include "coordinator/store/results_writer.h"

namespace dpw::cli {

// Exit codes of every command.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailedJobs = 1;  // the sweep ended with failed jobs, or a runtime error
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitInterrupted = 130;

// A registered subcommand: its CLI11 app, and what runs it once parsed (the exit code).
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

// Prints "error: MSG" on stderr; returns `code`.
int Fail(const std::string& msg, int code = kExitBadInput);

// The options naming a DB and one of its sweeps, and the logging flags.
struct DbFlags {
  std::string db = "results.db";
  std::string sweep;  // empty: the newest sweep of the DB (where optional)
  std::vector<std::string> sweeps;  // kMany*: every --sweep given (sweep: the first)
  bool quiet = false, verbose = false;
};

// Whether a command takes --sweep: not, once (optional or required) or repeatedly.
enum class SweepOption { kNone, kOptional, kRequired, kManyOptional, kManyRequired };
// Adds --db, --sweep (unless kNone) and --quiet/--verbose to `c`, bound to `*f`.
void AddDbFlags(CLI::App* c, DbFlags* f, SweepOption sweep);

// Adds the required positional NAME (a sweep name) to `c`, bound to `f->sweep`, with
// --db and --quiet/--verbose.
void AddSweepArgument(CLI::App* c, DbFlags* f);

// Opens `f->db` read-only and resolves `f->sweep` (the newest sweep when empty); NotFound
// naming the DB when it has no such sweep (or none at all).
StatusOr<std::unique_ptr<ResultsReader>> OpenForSweep(DbFlags* f);

// Opens `f->db`, which must be a results DB already, for writing (ResultsWriter::
// OpenExisting) and resolves `f->sweep` as OpenForSweep does.
StatusOr<std::unique_ptr<ResultsWriter>> OpenToWrite(DbFlags* f);

// Opens `f->db` as OpenForSweep does and resolves every name of `f->sweeps` (the newest
// sweep when none is given), setting `f->sweep` to the first; NotFound naming a missing one.
StatusOr<std::unique_ptr<ResultsReader>> OpenForSweeps(DbFlags* f);

// Returns the key orders of `sweeps` from their stored specs and tasks' schemas (the
// analysis library links no envs): every parameter in schema order, the [grid] and
// [sample] keys in file order, the sampled keys. A spec this build cannot parse adds none.
SweepKeys KeysOf(ResultsReader& store, const std::vector<std::string>& sweeps);
// Returns the key orders of `sweeps` as the overload above does, from their parsed specs.
SweepKeys KeysOfLoaded(const std::vector<LoadedSweep>& sweeps);
// Returns the sweeps of `names` with their specs parsed (LoadSweep), leaving out any it
// cannot read.
std::vector<LoadedSweep> LoadSweeps(ResultsReader& store, const std::vector<std::string>& names);

// Returns the --format value `f` (table only when `table_ok`); InvalidArgument otherwise.
StatusOr<ReportFormat> ParseFormat(const std::string& f, bool table_ok);
// Returns the --metric value `m` (train or test); InvalidArgument otherwise.
StatusOr<Metric> ParseMetric(const std::string& m);
// The exit code of a failed report: bad input (option, nothing to compare) or runtime.
int ExitCodeOf(const Status& s);
// Returns the description of `sweep` from its parsed spec ("" when it does not parse).
std::string Description(const LoadedSweep& sweep);

}  // namespace dpw::cli
