// The results DB schema: the DDL of each version, the migration steps between versions
// and the SQL of the statistics views (docs/design.md §8). Internal to the results store.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "common/status.h"
#include "coordinator/store/sqlite_handle.h"

namespace dpw::store {

// One migration step: turns a DB of schema version k into version k + 1. Runs inside the
// caller's write transaction; must not commit.
using MigrationStep = std::function<Status(const Db&)>;

// Returns this build's steps: element k migrates version k to k + 1, where version 0 is
// a new, empty DB (step 0 creates schema v1). Its size is kStoreSchemaVersion.
const std::vector<MigrationStep>& SchemaMigrations();

// Applies steps[from], steps[from + 1], … in order, setting PRAGMA user_version to k + 1
// after step k. Requires an open write transaction on `db` and 0 <= from <= steps.size().
// Stops at the first failing step and returns its error (the caller rolls back).
Status RunMigrations(const Db& db, int from, const std::vector<MigrationStep>& steps);

// Recreates the views (views only: no table is touched) when one of them lacks a column
// of ViewParamColumns(), as in a DB last written by a build without some registered task.
// Requires a DB of this schema version and an open write transaction.
Status RecreateStaleViews(const Db& db);

// Recomputes the schema-7 counts (sweep_counts, sweep_worker_done) of sweep `*sweep`, or
// of every sweep when null, from its members' rows. Requires an open write transaction.
Status RecountSweeps(const Db& db, const std::string* sweep);

// The parameter columns of the jobs table and the statistics views, in column order.
const std::vector<std::string>& ParamColumns();
// The subset of ParamColumns() that the statistics views carry: every one but the
// evaluation settings.
const std::vector<std::string>& CellParamColumns();

// Returns SQL of the mean train_return of the last min(`window`, episodes) episodes
// stored for the job row aliased `j` (NULL without rows); `window` is SQL text.
std::string FinalMeanExpr(const std::string& window);
// Returns SQL of the last test_return stored for the job row aliased `j` (NULL when none).
std::string FinalTestExpr();

// The env parameters of each registered task (name, then its parameters in its schema's
// order), in the registry's view order (envs/task_registry.h), as the views carry them.
const std::vector<std::pair<std::string, std::vector<std::string>>>& TaskParamColumns();
// The parameter columns of the views (schema 5): the learner's and the evaluation's
// parameters (common/), then every task's env parameters in TaskParamColumns() order, each
// once. A job's value of a parameter its task lacks is NULL.
const std::vector<std::string>& ViewParamColumns();

// Returns the SELECT behind the cell_final view with the final-performance window given
// as SQL text `window` (a literal such as "20", or a parameter such as "?2"), restricted
// to the sweep `sweep` (SQL text, e.g. "?1") unless that is empty. Columns: sweep, cell,
// first_position, seeds_done, mean, stddev, ci95, n_test, mean_test, stddev_test,
// ci95_test, task, episodes (the most of the cell's jobs), params (JSON of every
// parameter), then ViewParamColumns(). (SQLite 3.40 does not push a filter on the view's
// sweep through its two aggregation levels, so a per-sweep query filters inside.)
std::string CellFinalSelect(const std::string& window, const std::string& sweep);
// Returns the SELECT behind the curve_stats view, restricted to the sweep `sweep` (SQL
// text) unless that is empty. Columns: sweep, cell, episode, n, mean, stddev, ci95,
// n_test, mean_test, stddev_test, ci95_test, task, then ViewParamColumns().
std::string CurveStatsSelect(const std::string& sweep);

}  // namespace dpw::store
