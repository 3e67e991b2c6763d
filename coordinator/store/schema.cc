#include "coordinator/store/schema.h"

#include <algorithm>
#include <cstdio>

#include "common/job.h"
#include "common/learner_params.h"
#include "coordinator/stats/student_t.h"
#include "coordinator/store/results_store.h"
#include "envs/task_registry.h"

namespace dpw::store {
namespace {

// Joins `cols` as "<prefix>c AS c, ..." or with an aggregate "MIN(c) AS c".
std::string ColumnList(const std::vector<std::string>& cols, const std::string& prefix,
                       const std::string& fn = "") {
  std::string s;
  for (const auto& c : cols) {
    if (!s.empty()) s += ", ";
    s += fn.empty() ? prefix + c + " AS " + c : fn + "(" + prefix + c + ") AS " + c;
  }
  return s;
}

// Fills the (empty) t95 table: df 1..kT95MaxDf and StudentT95(df), the factor of
// Ci95Expr (stats::T95Factor).
Status FillT95(const Db& db) {
  auto ins = db.Prepare("INSERT INTO t95(df, t) VALUES (?1, ?2)");
  if (!ins.ok()) return ins.status();
  for (int df = 1; df <= stats::kT95MaxDf; ++df) {
    Status st = ins.value().BindInt(1, df);
    if (st.ok()) st = ins.value().BindDouble(2, stats::StudentT95(df));
    if (st.ok()) st = ins.value().Run();
    if (!st.ok()) return st;
  }
  return Status::Ok();
}

// SQL of the 95% half-width from columns `n` and `sd`: NULL unless n > 1 (for n > 1,
// stats::Ci95HalfWidth).
std::string Ci95Expr(const std::string& n, const std::string& sd) {
  char z[40];
  std::snprintf(z, sizeof z, "%.16g", stats::kZ975);
  return "CASE WHEN " + n + " > 1 THEN COALESCE((SELECT t95.t FROM t95 WHERE t95.df = " + n +
         " - 1), " + z + ") * " + sd + " / sqrt(" + n + ") END";
}

// SQL of the sample standard deviation of `x` in an aggregate: NULL unless more than
// one value; exactly 0 when every value is equal. One pass (Σx² − (Σx)²/n), so that a
// filter on the grouping columns reaches the indexes; the cancellation error is
// ~1e-16·mean²/variance relative, negligible for returns. For n > 1, stats::OnePassStddev.
std::string StddevExpr(const std::string& x) {
  const std::string n = "COUNT(" + x + ")";
  return "CASE WHEN " + n + " > 1 THEN CASE WHEN MIN(" + x + ") = MAX(" + x +
         ") THEN 0.0 ELSE sqrt(MAX(0.0, (SUM(" + x + " * " + x + ") - SUM(" + x + ") * SUM(" + x +
         ") / " + n + ") / (" + n + " - 1))) END END";
}

// Each statistics view is an aggregate over sweep_jobs ⋈ jobs (⋈ curve) wrapped in a
// projection adding the ci95 columns; SQLite flattens it, so "WHERE sweep = ..." searches
// sweep_jobs by its index.
std::string CurveStatsSelectV1() {
  const auto& cols = CellParamColumns();
  return "SELECT sweep, cell, episode, " + ColumnList(cols, "") + ", n, mean, stddev, " +
         Ci95Expr("n", "stddev") + " AS ci95, n_test, mean_test, " +
         Ci95Expr("n_test", "stddev_test") +
         " AS ci95_test FROM (SELECT sj.sweep AS sweep, sj.cell AS cell, c.episode AS episode, " +
         ColumnList(cols, "j.", "MIN") +
         ", COUNT(c.train_return) AS n, AVG(c.train_return) AS mean, " +
         StddevExpr("c.train_return") +
         " AS stddev, COUNT(c.test_return) AS n_test, AVG(c.test_return) AS mean_test, " +
         StddevExpr("c.test_return") +
         " AS stddev_test FROM sweep_jobs AS sj JOIN jobs AS j ON j.id = sj.job_id "
         "JOIN curve_rows AS c ON c.job = j.key WHERE j.state = 'done' "
         "GROUP BY sj.sweep, sj.cell, c.episode)";
}

std::string JobFinalSelectV1() {
  return "SELECT j.id AS job_id, j.seed AS seed, j.episodes AS episodes, " + FinalMeanExpr("20") +
         " AS final_mean, " + FinalTestExpr() +
         " AS final_test, l.n_states AS n_states, l.n_actions AS n_actions, j.state AS state, "
         "j.cpu_seconds AS cpu_seconds FROM jobs AS j LEFT JOIN curve_rows AS l ON l.job = j.key "
         "AND l.episode = (SELECT MAX(le.episode) FROM curve_rows AS le WHERE le.job = j.key)";
}

// The cell_final view of schemas 1 to 4.
std::string CellFinalSelectV1(const std::string& window) {
  const std::string sweep;
  const auto& cols = CellParamColumns();
  return "SELECT sweep, cell, first_position, " + ColumnList(cols, "") +
         ", seeds_done, mean, stddev, " + Ci95Expr("seeds_done", "stddev") +
         " AS ci95, n_test, mean_test, " + Ci95Expr("n_test", "stddev_test") +
         " AS ci95_test FROM (SELECT sweep, cell, MIN(position) AS first_position, " +
         ColumnList(cols, "", "MIN") + ", COUNT(x) AS seeds_done, AVG(x) AS mean, " +
         StddevExpr("x") + " AS stddev, COUNT(y) AS n_test, AVG(y) AS mean_test, " +
         StddevExpr("y") +
         " AS stddev_test FROM (SELECT sj.sweep AS sweep, sj.cell AS cell, sj.position AS "
         "position, " +
         ColumnList(cols, "j.") + ", CASE WHEN j.state = 'done' THEN " + FinalMeanExpr(window) +
         " END AS x, CASE WHEN j.state = 'done' THEN " + FinalTestExpr() +
         " END AS y FROM sweep_jobs AS sj JOIN jobs AS j ON j.id = sj.job_id " +
         (sweep.empty() ? std::string() : "WHERE sj.sweep = " + sweep + " ") +
         // One row per member already: grouping keeps SQLite from flattening this
         // subquery into the next, which would evaluate x and y once per use.
         "GROUP BY sj.sweep, sj.job_id) GROUP BY sweep, cell)";
}

// Schema v1 (docs/design.md §8). The names are a user contract: README queries use them.
const char kSchemaV1[] = R"sql(
CREATE TABLE sweeps(
  name TEXT PRIMARY KEY NOT NULL,
  task TEXT NOT NULL,
  spec TEXT NOT NULL,
  n_jobs INTEGER NOT NULL,
  state TEXT NOT NULL CHECK (state IN ('running', 'done', 'failed', 'interrupted')),
  created_at TEXT NOT NULL,
  finished_at TEXT
);
CREATE TABLE jobs(
  key INTEGER PRIMARY KEY,  -- compact key of the curve rows
  id TEXT NOT NULL UNIQUE,
  task TEXT NOT NULL,
  seed INTEGER NOT NULL,
  episodes INTEGER NOT NULL,
  lambda REAL,
  lambda_action REAL,
  C REAL,
  alpha REAL,
  gamma REAL,
  init INTEGER,
  q_init REAL,
  state_rule TEXT,
  variant TEXT,
  max_steps INTEGER,
  eval_every INTEGER,
  eval_episodes INTEGER,
  params TEXT NOT NULL,
  state TEXT NOT NULL DEFAULT 'pending'
    CHECK (state IN ('pending', 'running', 'done', 'failed')),
  attempts INTEGER NOT NULL DEFAULT 0,
  failures INTEGER NOT NULL DEFAULT 0,
  worker TEXT,
  assigned_at TEXT,
  finished_at TEXT,
  cpu_seconds REAL,
  error TEXT,
  digest TEXT
);
CREATE INDEX jobs_by_state ON jobs(state);
CREATE TABLE sweep_jobs(
  sweep TEXT NOT NULL REFERENCES sweeps(name),
  job_id TEXT NOT NULL REFERENCES jobs(id),
  position INTEGER NOT NULL,
  cell TEXT NOT NULL,
  PRIMARY KEY (sweep, job_id)
);
CREATE UNIQUE INDEX sweep_jobs_by_position ON sweep_jobs(sweep, position);
CREATE INDEX sweep_jobs_by_job ON sweep_jobs(job_id);
-- The long-format curves, keyed by the job's integer key (appends stay near the end of
-- the B-tree and keys compare as integers); users read them through the view `curve`.
CREATE TABLE curve_rows(
  job INTEGER NOT NULL REFERENCES jobs(key),
  episode INTEGER NOT NULL,
  train_return REAL NOT NULL,
  test_return REAL,
  steps INTEGER NOT NULL,
  n_states INTEGER NOT NULL,
  n_actions INTEGER NOT NULL,
  PRIMARY KEY (job, episode)
) WITHOUT ROWID;
CREATE VIEW curve AS
  SELECT j.id AS job_id, r.episode AS episode, r.train_return AS train_return,
         r.test_return AS test_return, r.steps AS steps, r.n_states AS n_states,
         r.n_actions AS n_actions
  FROM curve_rows AS r JOIN jobs AS j ON j.key = r.job;
CREATE TABLE workers(
  id TEXT PRIMARY KEY NOT NULL,
  host TEXT,
  pid INTEGER,
  slots INTEGER,
  version TEXT,
  jobs_done INTEGER,
  first_seen TEXT,
  last_seen TEXT
);
CREATE TABLE t95(
  df INTEGER PRIMARY KEY,
  t REAL NOT NULL
);
)sql";

Status CreateSchemaV1(const Db& db) {
  Status st = db.Exec(kSchemaV1);
  if (!st.ok()) return st;
  if (!(st = FillT95(db)).ok()) return st;
  st = db.Exec("CREATE VIEW curve_stats AS " + CurveStatsSelectV1() + ";");
  if (!st.ok()) return st;
  st = db.Exec("CREATE VIEW job_final AS " + JobFinalSelectV1() + ";");
  if (!st.ok()) return st;
  return db.Exec("CREATE VIEW cell_final AS " + CellFinalSelectV1("20") + ";");
}

// Schema v2: the coordinator running a sweep, for `status` (ResultsStore::ClaimSweep);
// why a worker was set aside (ResultsStore::WorkerSetAside).
Status AddCoordinatorColumns(const Db& db) {
  return db.Exec(
      "ALTER TABLE sweeps ADD COLUMN coordinator_host TEXT; "
      "ALTER TABLE sweeps ADD COLUMN coordinator_pid INTEGER; "
      "ALTER TABLE sweeps ADD COLUMN heartbeat_at TEXT; "
      "ALTER TABLE workers ADD COLUMN set_aside TEXT;");
}

// Schema v3: each unfinished job's latest checkpoint (ResultsStore::SaveCheckpoint): the
// worker's opaque record, the episode it resumes at (rows before it are stored) and the
// digest state of those rows.
Status AddCheckpoints(const Db& db) {
  return db.Exec(
      "CREATE TABLE checkpoints("
      "  job INTEGER PRIMARY KEY REFERENCES jobs(key),"
      "  next_episode INTEGER NOT NULL CHECK (next_episode > 0),"
      "  digest_state TEXT NOT NULL,"
      "  record BLOB NOT NULL,"
      "  created_at TEXT NOT NULL"
      ");");
}

// Schema v4, the sweep lifecycle and a status to trust: a sweep's note and tags
// (ResultsStore::SetSweepNote, AddSweepTags), when its latest run claimed it (the rate
// of `status`), when a job's current attempt started on its worker (queued vs running),
// and which sweep a worker serves now. workers.jobs_done is recounted from the jobs
// table: before v4 it held the worker's own report, which lagged behind.
Status AddLifecycle(const Db& db) {
  return db.Exec(
      "ALTER TABLE sweeps ADD COLUMN note TEXT; "
      "ALTER TABLE sweeps ADD COLUMN claimed_at TEXT; "
      "ALTER TABLE jobs ADD COLUMN started_at TEXT; "
      "ALTER TABLE workers ADD COLUMN sweep TEXT; "
      "CREATE TABLE sweep_tags("
      "  sweep TEXT NOT NULL REFERENCES sweeps(name),"
      "  tag TEXT NOT NULL,"
      "  PRIMARY KEY (sweep, tag)"
      ") WITHOUT ROWID; "
      "UPDATE workers SET jobs_done = (SELECT count(*) FROM jobs AS j WHERE j.worker = "
      "workers.id AND j.state = 'done');");
}

// Schema v6: every failed attempt of a job (ResultsStore::JobRetry, JobFailed), kept
// when `--retry-failed` gives the job fresh attempts.
Status AddAttemptFailures(const Db& db) {
  return db.Exec(
      "CREATE TABLE attempt_failures("
      "  job INTEGER REFERENCES jobs(key),"
      "  attempt INTEGER,"
      "  worker TEXT,"
      "  error TEXT,"
      "  at TEXT,"
      "  PRIMARY KEY (job, attempt)"
      ");");
}

// Schema v7: the counts of each sweep's jobs by state, their CPU seconds and stored curve
// rows (sweep_counts), and how many of its jobs each worker did (sweep_worker_done), kept
// by the writer in the transaction of every change (store_counts.cc), so that `status`,
// `list` and the dashboard read a row instead of scanning a sweep's members; filled here
// from the jobs once.
Status AddSweepCounts(const Db& db) {
  Status st = db.Exec(
      "CREATE TABLE sweep_counts("
      "  sweep TEXT PRIMARY KEY NOT NULL REFERENCES sweeps(name),"
      "  pending INTEGER NOT NULL DEFAULT 0,"
      "  running INTEGER NOT NULL DEFAULT 0,"
      "  done INTEGER NOT NULL DEFAULT 0,"
      "  failed INTEGER NOT NULL DEFAULT 0,"
      "  cpu_seconds REAL NOT NULL DEFAULT 0,"
      "  episodes INTEGER NOT NULL DEFAULT 0,"
      "  done_at_claim INTEGER NOT NULL DEFAULT 0"
      ") WITHOUT ROWID; "
      "CREATE TABLE sweep_worker_done("
      "  sweep TEXT NOT NULL REFERENCES sweeps(name),"
      "  worker TEXT NOT NULL,"
      "  done INTEGER NOT NULL,"
      "  PRIMARY KEY (sweep, worker)"
      ") WITHOUT ROWID; "
      "INSERT INTO sweep_counts(sweep) SELECT name FROM sweeps;");
  if (!st.ok()) return st;
  return RecountSweeps(db, nullptr);
}

// SQL of parameter `name` of the job row aliased `r`: its jobs column where it has one,
// else its value in the params JSON (an integer, real or text, NULL when the task has no
// such parameter).
std::string ParamExpr(const std::string& r, const std::string& name) {
  const auto& cols = ParamColumns();
  if (std::find(cols.begin(), cols.end(), name) != cols.end()) return r + "." + name;
  return "json_extract(" + r + ".params, '$." + name + "')";
}

// ", <param of r> AS name, ..." for every ViewParamColumns().
std::string ViewParams(const std::string& r) {
  std::string s;
  for (const auto& c : ViewParamColumns()) s += ", " + ParamExpr(r, c) + " AS " + c;
  return s;
}

std::string CurveViewSelect() {
  return "SELECT j.id AS job_id, r.episode AS episode, r.train_return AS train_return, "
         "r.test_return AS test_return, r.steps AS steps, r.n_states AS n_states, r.n_actions AS "
         "n_actions, j.task AS task, j.seed AS seed" +
         ViewParams("j") + " FROM curve_rows AS r JOIN jobs AS j ON j.key = r.job";
}

std::string JobFinalSelect() {
  return "SELECT j.id AS job_id, j.seed AS seed, j.episodes AS episodes, " + FinalMeanExpr("20") +
         " AS final_mean, " + FinalTestExpr() +
         " AS final_test, l.n_states AS n_states, l.n_actions AS n_actions, j.state AS state, "
         "j.cpu_seconds AS cpu_seconds, j.task AS task" +
         ViewParams("j") +
         " FROM jobs AS j LEFT JOIN curve_rows AS l ON l.job = j.key "
         "AND l.episode = (SELECT MAX(le.episode) FROM curve_rows AS le WHERE le.job = j.key)";
}

// The views that carry ViewParamColumns().
constexpr const char* kParamViews[] = {"curve", "curve_stats", "job_final", "cell_final"};

// Drops the four views and creates them with this build's columns.
Status CreateViews(const Db& db) {
  Status st = db.Exec(
      "DROP VIEW IF EXISTS curve; DROP VIEW IF EXISTS curve_stats; "
      "DROP VIEW IF EXISTS job_final; DROP VIEW IF EXISTS cell_final;");
  if (!st.ok()) return st;
  if (!(st = db.Exec("CREATE VIEW curve AS " + CurveViewSelect() + ";")).ok()) return st;
  if (!(st = db.Exec("CREATE VIEW curve_stats AS " + CurveStatsSelect("") + ";")).ok()) return st;
  if (!(st = db.Exec("CREATE VIEW job_final AS " + JobFinalSelect() + ";")).ok()) return st;
  return db.Exec("CREATE VIEW cell_final AS " + CellFinalSelect("20", "") + ";");
}

// Schema v5: the statistics views and `curve` carry every parameter of every task as a
// column (and the task), `cell_final` and `curve_stats` the standard deviation of the test
// returns too (`stddev_test`), and `cell_final` the cell's `episodes` and `params` JSON;
// the t95 table is refilled from StudentT95 (the exact quantile).
Status RecreateViewsV5(const Db& db) {
  Status st = db.Exec("DELETE FROM t95;");
  if (!st.ok()) return st;
  if (!(st = FillT95(db)).ok()) return st;
  return CreateViews(db);
}

// Returns whether view `view` lacks a column of ViewParamColumns() (or does not exist).
StatusOr<bool> ViewLacksParams(const Db& db, const std::string& view) {
  auto cols = db.Prepare("SELECT name FROM pragma_table_info(?1)");
  if (!cols.ok()) return cols.status();
  if (Status st = cols.value().BindText(1, view); !st.ok()) return st;
  std::vector<std::string> have;
  for (;;) {
    auto row = cols.value().Step();
    if (!row.ok()) return row.status();
    if (!*row) break;
    have.push_back(cols.value().Text(0));
  }
  for (const auto& c : ViewParamColumns())
    if (std::find(have.begin(), have.end(), c) == have.end()) return true;
  return false;
}

}  // namespace

const std::vector<std::string>& ParamColumns() {
  static const std::vector<std::string> cols = {
      "lambda", "lambda_action", "C",       "alpha",     "gamma",      "init",
      "q_init", "state_rule",    "variant", "max_steps", "eval_every", "eval_episodes"};
  return cols;
}

const std::vector<std::string>& CellParamColumns() {
  static const std::vector<std::string> cols = {"lambda",  "lambda_action", "C",      "alpha",
                                                "gamma",   "init",          "q_init", "state_rule",
                                                "variant", "max_steps"};
  return cols;
}

std::string FinalMeanExpr(const std::string& window) {
  return "(SELECT AVG(fm.train_return) FROM curve_rows AS fm WHERE fm.job = j.key AND fm.episode > "
         "(SELECT MAX(le.episode) FROM curve_rows AS le WHERE le.job = j.key) - MIN(" +
         window + ", j.episodes))";
}

std::string FinalTestExpr() {
  return "(SELECT ft.test_return FROM curve_rows AS ft WHERE ft.job = j.key AND ft.test_return "
         "IS NOT NULL ORDER BY ft.episode DESC LIMIT 1)";
}

const std::vector<std::pair<std::string, std::vector<std::string>>>& TaskParamColumns() {
  // From the task registry, in view order (treasure_hunt, room3d, then any other task).
  static const std::vector<std::pair<std::string, std::vector<std::string>>> tasks = [] {
    std::vector<std::pair<std::string, std::vector<std::string>>> t;
    for (const TaskRegistration* task : TasksInViewOrder()) {
      const TaskSchema& schema = task->schema();
      std::vector<std::string> names;
      for (const auto& d : schema.params) names.push_back(d.name);
      t.emplace_back(schema.name, std::move(names));
    }
    return t;
  }();
  return tasks;
}

const std::vector<std::string>& ViewParamColumns() {
  static const std::vector<std::string> cols = [] {
    std::vector<std::string> c;
    auto add = [&](const std::string& n) {
      if (std::find(c.begin(), c.end(), n) == c.end()) c.push_back(n);
    };
    for (const auto& d : LearnerParamDefs()) add(d.name);
    for (const auto& d : EvaluationParamDefs()) add(d.name);
    for (const auto& [task, names] : TaskParamColumns())
      for (const auto& n : names) add(n);
    return c;
  }();
  return cols;
}

std::string CurveStatsSelect(const std::string& sweep) {
  return "SELECT a.sweep AS sweep, a.cell AS cell, a.episode AS episode, a.n AS n, a.mean AS "
         "mean, a.stddev AS stddev, " +
         Ci95Expr("a.n", "a.stddev") +
         " AS ci95, a.n_test AS n_test, a.mean_test AS mean_test, a.stddev_test AS stddev_test, " +
         Ci95Expr("a.n_test", "a.stddev_test") + " AS ci95_test, r.task AS task" + ViewParams("r") +
         " FROM (SELECT sj.sweep AS sweep, sj.cell AS cell, c.episode AS episode, MIN(j.key) AS "
         "rep, COUNT(c.train_return) AS n, AVG(c.train_return) AS mean, " +
         StddevExpr("c.train_return") +
         " AS stddev, COUNT(c.test_return) AS n_test, AVG(c.test_return) AS mean_test, " +
         StddevExpr("c.test_return") +
         " AS stddev_test FROM sweep_jobs AS sj JOIN jobs AS j ON j.id = sj.job_id "
         "JOIN curve_rows AS c ON c.job = j.key WHERE j.state = 'done' " +
         (sweep.empty() ? std::string() : "AND sj.sweep = " + sweep + " ") +
         "GROUP BY sj.sweep, sj.cell, c.episode) AS a JOIN jobs AS r ON r.key = a.rep";
}

std::string CellFinalSelect(const std::string& window, const std::string& sweep) {
  return "SELECT a.sweep AS sweep, a.cell AS cell, a.first_position AS first_position, "
         "a.seeds_done AS seeds_done, a.mean AS mean, a.stddev AS stddev, " +
         Ci95Expr("a.seeds_done", "a.stddev") +
         " AS ci95, a.n_test AS n_test, a.mean_test AS mean_test, a.stddev_test AS stddev_test, " +
         Ci95Expr("a.n_test", "a.stddev_test") +
         " AS ci95_test, r.task AS task, a.episodes AS episodes, r.params AS params" +
         ViewParams("r") +
         " FROM (SELECT sweep, cell, MIN(position) AS first_position, MIN(jkey) AS rep, "
         "MAX(episodes) AS episodes, COUNT(x) AS seeds_done, AVG(x) AS mean, " +
         StddevExpr("x") + " AS stddev, COUNT(y) AS n_test, AVG(y) AS mean_test, " +
         StddevExpr("y") +
         " AS stddev_test FROM (SELECT sj.sweep AS sweep, sj.cell AS cell, sj.position AS "
         "position, j.key AS jkey, j.episodes AS episodes, CASE WHEN j.state = 'done' THEN " +
         FinalMeanExpr(window) + " END AS x, CASE WHEN j.state = 'done' THEN " + FinalTestExpr() +
         " END AS y FROM sweep_jobs AS sj JOIN jobs AS j ON j.id = sj.job_id " +
         (sweep.empty() ? std::string() : "WHERE sj.sweep = " + sweep + " ") +
         // One row per member already: grouping keeps SQLite from flattening this
         // subquery into the next, which would evaluate x and y once per use.
         "GROUP BY sj.sweep, sj.job_id) GROUP BY sweep, cell) AS a JOIN jobs AS r ON r.key = a.rep";
}

Status RecreateStaleViews(const Db& db) {
  for (const char* view : kParamViews) {
    auto lacks = ViewLacksParams(db, view);
    if (!lacks.ok()) return lacks.status();
    if (*lacks) return CreateViews(db);
  }
  return Status::Ok();
}

Status RecountSweeps(const Db& db, const std::string* sweep) {
  const std::string only = sweep ? " WHERE sweep = ?1" : "";
  const std::string member = sweep ? " AND sj.sweep = ?1" : "";
  const std::string steps[] = {
      "INSERT OR IGNORE INTO sweep_counts(sweep) SELECT name FROM sweeps" +
          std::string(sweep ? " WHERE name = ?1" : ""),
      // A done job's rows are its episodes 0..n−1: the last one's key counts them.
      "UPDATE sweep_counts SET (pending, running, done, failed, cpu_seconds, episodes, "
      "done_at_claim) = (SELECT COALESCE(SUM(j.state = 'pending'), 0), "
      "COALESCE(SUM(j.state = 'running'), 0), COALESCE(SUM(j.state = 'done'), 0), "
      "COALESCE(SUM(j.state = 'failed'), 0), "
      "COALESCE(SUM(CASE WHEN j.state = 'done' THEN j.cpu_seconds END), 0.0), "
      "COALESCE(SUM(CASE WHEN j.state = 'done' THEN (SELECT MAX(c.episode) + 1 FROM curve_rows "
      "AS c WHERE c.job = j.key) ELSE (SELECT count(*) FROM curve_rows AS c WHERE c.job = j.key) "
      "END), 0), "
      // Done before the latest claim: what Activity's done_this_run does not count.
      "COALESCE(SUM(j.state = 'done' AND NOT COALESCE(j.finished_at >= (SELECT w.claimed_at "
      "FROM sweeps AS w WHERE w.name = sj.sweep), 0)), 0) "
      "FROM sweep_jobs AS sj JOIN jobs AS j ON j.id = sj.job_id WHERE sj.sweep = "
      "sweep_counts.sweep)" +
          only,
      "DELETE FROM sweep_worker_done" + only,
      "INSERT INTO sweep_worker_done(sweep, worker, done) SELECT sj.sweep, j.worker, count(*) "
      "FROM sweep_jobs AS sj JOIN jobs AS j ON j.id = sj.job_id WHERE j.state = 'done' AND "
      "j.worker IS NOT NULL" +
          member + " GROUP BY sj.sweep, j.worker",
  };
  for (const auto& sql : steps) {
    auto s = db.Prepare(sql);
    if (!s.ok()) return s.status();
    if (sweep) {
      if (Status st = s.value().BindText(1, *sweep); !st.ok()) return st;
    }
    if (Status st = s.value().Run(); !st.ok()) return st;
  }
  return Status::Ok();
}

const std::vector<MigrationStep>& SchemaMigrations() {
  static const std::vector<MigrationStep> steps = {
      CreateSchemaV1,         // 0 → 1: a new DB
      AddCoordinatorColumns,  // 1 → 2
      AddCheckpoints,         // 2 → 3
      AddLifecycle,           // 3 → 4
      RecreateViewsV5,        // 4 → 5
      AddAttemptFailures,     // 5 → 6
      AddSweepCounts,         // 6 → 7
  };
  static_assert(kStoreSchemaVersion == 7, "add the migration step of the new version");
  return steps;
}

Status RunMigrations(const Db& db, int from, const std::vector<MigrationStep>& steps) {
  if (from < 0 || static_cast<size_t>(from) > steps.size())
    return Status::Internal(db.path() + ": no migration from schema version " +
                            std::to_string(from));
  for (size_t k = static_cast<size_t>(from); k < steps.size(); ++k) {
    Status st = steps[k](db);
    if (!st.ok()) return st;
    st = db.Exec("PRAGMA user_version = " + std::to_string(k + 1));
    if (!st.ok()) return st;
  }
  return Status::Ok();
}

}  // namespace dpw::store
