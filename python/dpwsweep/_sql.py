"""The SQL this package runs: read-only SELECTs over the tables of store schema v1–v7
(coordinator/store/results_store.h, kStoreSchemaVersion; v6's and v7's tables are not read).

The per-job values are the expressions of coordinator/store/schema.cc (FinalMeanExpr,
FinalTestExpr) and ResultsStore::JobValues, so that they are the CLI's numbers to the bit.
Parameters are read from the JSON columns jobs.params and sweep_jobs.cell, never from the
views, so that the reader does not depend on a view's column list.
"""

# The mean train_return of the last min(:last, episodes) stored episodes of job `j`.
FINAL_MEAN = ("(SELECT AVG(fm.train_return) FROM curve_rows AS fm WHERE fm.job = j.key AND "
              "fm.episode > (SELECT MAX(le.episode) FROM curve_rows AS le WHERE le.job = j.key)"
              " - MIN(:last, j.episodes))")

# The last recorded test_return of job `j` (NULL when none).
FINAL_TEST = ("(SELECT ft.test_return FROM curve_rows AS ft WHERE ft.job = j.key AND "
              "ft.test_return IS NOT NULL ORDER BY ft.episode DESC LIMIT 1)")

SWEEPS = (
    "SELECT s.name, s.task, s.spec, s.state, s.n_jobs, s.created_at, s.finished_at, "
    "COALESCE(SUM(j.state = 'done'), 0), COALESCE(SUM(j.state = 'failed'), 0), "
    "COALESCE(SUM(j.state = 'running'), 0), COALESCE(SUM(j.state = 'pending'), 0), "
    "COALESCE(SUM(CASE WHEN j.state = 'done' THEN j.cpu_seconds END), 0.0) "
    "FROM sweeps AS s LEFT JOIN sweep_jobs AS sj ON sj.sweep = s.name "
    "LEFT JOIN jobs AS j ON j.id = sj.job_id GROUP BY s.name ORDER BY s.created_at, s.rowid")

SWEEP_NAMES = "SELECT name FROM sweeps ORDER BY created_at, rowid"

SWEEP_SPEC = "SELECT spec, task FROM sweeps WHERE name = ?"

CELLS = "SELECT DISTINCT cell FROM sweep_jobs WHERE sweep = ?"

# Every member job of :sweep in membership order, with its final values (done jobs only).
MEMBERS = (
    "SELECT sj.position, j.id, j.seed, sj.cell, j.params, j.episodes, j.state, j.attempts, "
    "j.failures, j.error, j.worker, j.cpu_seconds, "
    "(SELECT COUNT(*) FROM curve_rows AS cn WHERE cn.job = j.key), "
    "CASE WHEN j.state = 'done' THEN " + FINAL_MEAN + " END, "
    "CASE WHEN j.state = 'done' THEN " + FINAL_TEST + " END, "
    "(SELECT l.n_states FROM curve_rows AS l WHERE l.job = j.key ORDER BY l.episode DESC "
    "LIMIT 1), "
    "(SELECT l.n_actions FROM curve_rows AS l WHERE l.job = j.key ORDER BY l.episode DESC "
    "LIMIT 1) "
    "FROM sweep_jobs AS sj JOIN jobs AS j ON j.id = sj.job_id WHERE sj.sweep = :sweep "
    "ORDER BY sj.position")

# Every curve row of :sweep's done jobs, by membership then episode (`export`'s order).
CURVE_ROWS = (
    "SELECT j.id, c.episode, c.train_return, c.test_return, c.steps, c.n_states, c.n_actions "
    "FROM sweep_jobs AS sj JOIN jobs AS j ON j.id = sj.job_id "
    "JOIN curve_rows AS c ON c.job = j.key "
    "WHERE sj.sweep = :sweep AND j.state = 'done' ORDER BY sj.position, c.episode")


def job_value(metric: str, at_episode) -> str:
    """Returns the SQL of one job's compared value (ResultsStore::JobValues): the return at
    episode :n (at_episode given), the mean train_return of the last :n episodes, or the
    mean of the last :n recorded test returns (NULL when fewer)."""
    col = "test_return" if metric == "test" else "train_return"
    if at_episode is not None:
        return f"(SELECT c.{col} FROM curve_rows AS c WHERE c.job = j.key AND c.episode = :n)"
    if metric != "test":
        return FINAL_MEAN.replace(":last", ":n")
    return ("(SELECT AVG(c.test_return) FROM curve_rows AS c WHERE c.job = j.key AND "
            "c.test_return IS NOT NULL AND c.episode >= (SELECT e.episode FROM curve_rows AS e "
            "WHERE e.job = j.key AND e.test_return IS NOT NULL ORDER BY e.episode DESC "
            "LIMIT 1 OFFSET :n - 1))")


def job_values(metric: str, at_episode) -> str:
    """Returns the SELECT of every done job of :sweep with its value, in membership order."""
    return ("SELECT sj.position, j.seed, sj.cell, j.params, " + job_value(metric, at_episode) +
            " FROM sweep_jobs AS sj JOIN jobs AS j ON j.id = sj.job_id "
            "WHERE sj.sweep = :sweep AND j.state = 'done' ORDER BY sj.position")
