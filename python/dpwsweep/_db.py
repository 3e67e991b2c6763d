"""A dpwsweep results DB opened read-only: sweeps, jobs, curves, cells and comparisons."""

import contextlib
import errno
import itertools
import json
import math
import os
import re
import sqlite3
import urllib.parse
from typing import Any, Dict, Iterable, List, Optional, Sequence, Union

from . import _compare, _sql
from . import stats as _stats
from ._table import Table, build_repeated, jobs_last_id, load_pandas

try:
    import tomllib as _toml
except ImportError:  # Python < 3.11: the description and grid order fall back
    _toml = None

# PRAGMA application_id of a dpwsweep results DB ("DPWS").
APPLICATION_ID = 0x44505753
# The newest store schema (PRAGMA user_version) this reader knows; it reads 1 to it.
SCHEMA_VERSION = 7  # v6 added attempt_failures, v7 sweep_counts and sweep_worker_done, which the reader does not read
OLDEST_SCHEMA_VERSION = 1

Sweeps = Union[None, str, Sequence[str]]

# The columns of a curve row after the job's: `export`'s.
_CURVE_COLUMNS = ("episode", "train_return", "test_return", "steps", "n_states", "n_actions")


class DbError(Exception):
    """The file is not a dpwsweep results DB this package can read (the message says why)."""


def _params_order(grid: List[str], seen: Iterable[str]) -> List[str]:
    # The grid keys in the spec's order, then every other parameter by name.
    seen = set(seen)
    return [k for k in grid if k in seen] + sorted(seen - set(grid))


class _Constant:
    """The parameters that every one of a set of jobs has with the same value."""

    def __init__(self):
        self.values: Optional[Dict[str, Any]] = None

    def add(self, params: Dict[str, Any]) -> None:
        if self.values is None:
            self.values = dict(params)
            return
        for k, v in self.values.items():
            if v is not None and params.get(k) != v:
                self.values[k] = None


class Database:
    """A results DB opened read-only (see dpwsweep.open). Every query reads one consistent
    snapshot, so a sweep that runs meanwhile is seen as of the query's start. Not
    thread-safe; use one Database per thread."""

    def __init__(self, path, *, pandas: Optional[bool] = None, immutable: bool = False):
        self.path = os.fspath(path)
        self._pd = load_pandas(pandas)
        if not os.path.exists(self.path):
            raise FileNotFoundError(errno.ENOENT, "no such dpwsweep results DB", self.path)
        if os.path.isdir(self.path):
            raise IsADirectoryError(errno.EISDIR, "a directory, not a dpwsweep results DB",
                                    self.path)
        if os.path.getsize(self.path) == 0:
            raise DbError(f"{self.path}: empty file, not a dpwsweep results DB")
        self.snapshot = immutable
        self._depth = 0
        self._con = self._connect(immutable)
        try:
            try:
                self._check()
            except sqlite3.OperationalError as e:
                if immutable or not self._cannot_make_shm():
                    raise DbError(f"{self.path}: cannot read it ({e})") from None
                if _size(self.path + "-wal") > 0:
                    raise DbError(f"{self.path}: cannot read it in a directory this process "
                                  f"cannot write: its write-ahead log {self.path}-wal has no "
                                  f"{self.path}-shm; copy the DB and its -wal to a writable "
                                  "directory") from None
                # A WAL DB on a read-only file system without its -shm and with no WAL
                # content to miss: read the file as an immutable snapshot (as the CLI does).
                self._con.close()
                self._con = self._connect(True)
                self.snapshot = True
                self._check()
        except BaseException:
            self._con.close()
            raise

    def _connect(self, immutable: bool) -> sqlite3.Connection:
        uri = "file:" + urllib.parse.quote(os.path.abspath(self.path)) + "?mode=ro"
        if immutable:
            uri += "&immutable=1"
        return sqlite3.connect(uri, uri=True, timeout=10.0, isolation_level=None)

    def _cannot_make_shm(self) -> bool:
        directory = os.path.dirname(os.path.abspath(self.path))
        return _size(self.path + "-shm") < 0 and not os.access(directory, os.W_OK)

    def _check(self) -> None:
        try:
            app = self._con.execute("PRAGMA application_id").fetchone()[0]
            version = self._con.execute("PRAGMA user_version").fetchone()[0]
            self._con.execute("PRAGMA query_only = ON")
        except sqlite3.OperationalError:
            raise
        except sqlite3.DatabaseError as e:
            raise DbError(f"{self.path}: not a dpwsweep results DB ({e})") from None
        if app != APPLICATION_ID:
            raise DbError(f"{self.path}: not a dpwsweep results DB (application_id "
                          f"{app:#x}, not {APPLICATION_ID:#x})")
        if version > SCHEMA_VERSION:
            raise DbError(f"{self.path}: schema version {version} is newer than this reader's "
                          f"({SCHEMA_VERSION}); upgrade the dpwsweep Python package")
        if version < OLDEST_SCHEMA_VERSION:
            raise DbError(f"{self.path}: schema version {version} is older than this reader "
                          f"reads ({OLDEST_SCHEMA_VERSION}); open it with dpw-coordinator once")
        self.schema_version = version
        self._t95 = dict(self._con.execute("SELECT df, t FROM t95"))

    # --- plumbing ---

    def close(self) -> None:
        """Closes the connection; the Database is unusable afterwards."""
        self._con.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __repr__(self) -> str:
        return f"dpwsweep.Database({self.path!r}, schema v{self.schema_version})"

    @contextlib.contextmanager
    def _snapshot(self):
        # One read transaction around a whole query (nested calls join the outer one).
        if self._depth == 0:
            self._con.execute("BEGIN")
        self._depth += 1
        try:
            yield
        finally:
            self._depth -= 1
            if self._depth == 0:
                self._con.execute("COMMIT")

    def _names(self, sweep: Sweeps) -> List[str]:
        known = [r[0] for r in self._con.execute(_sql.SWEEP_NAMES)]
        if sweep is None:
            return known
        names = [sweep] if isinstance(sweep, str) else list(sweep)
        for n in names:
            if n not in known:
                raise ValueError(f"{self.path}: no sweep named '{n}' (sweeps: "
                                 f"{', '.join(known) if known else 'none'})")
        return names

    def _spec(self, name: str) -> Dict[str, Any]:
        row = self._con.execute(_sql.SWEEP_SPEC, (name,)).fetchone()
        return _parse_spec(row[0]) if row else {}

    def _grid(self, names: List[str], cells: Iterable[Dict[str, Any]]) -> List[str]:
        # The grid keys: those of the specs' [grid] tables in order, then any other cell key.
        keys: List[str] = []
        for n in names:
            for k in self._spec(n).get("grid", {}):
                if k not in keys:
                    keys.append(k)
        extra = set()
        for c in cells:
            extra.update(k for k in c if k not in keys)
        return keys + sorted(extra)

    def _members(self, name: str, last: int) -> List[Dict[str, Any]]:
        rows = []
        parsed: Dict[str, Dict[str, Any]] = {}

        def load(text):
            if text not in parsed:
                parsed[text] = json.loads(text)
            return parsed[text]

        for r in self._con.execute(_sql.MEMBERS, {"sweep": name, "last": last}):
            rows.append({
                "position": r[0], "job_id": r[1], "seed": r[2], "cell": load(r[3]),
                "params": load(r[4]), "episodes": r[5], "state": r[6], "attempts": r[7],
                "failures": r[8], "error": r[9], "worker": r[10], "cpu_seconds": r[11],
                "episodes_stored": r[12], "final_mean": r[13], "final_test": r[14],
                "n_states": r[15], "n_actions": r[16]
            })
        return rows

    def _table(self, lead: List[str], params: List[str], tail: List[str]) -> Table:
        return Table(lead + params + tail)

    # --- the queries ---

    def sweeps(self):
        """Returns one row per sweep, oldest first: name, task, state, n_jobs, done, failed,
        running, pending, cpu_seconds (Σ over done jobs), created_at, finished_at (ISO-8601
        UTC text; None while unfinished), description (from the stored spec)."""
        with self._snapshot():
            t = Table(["name", "task", "state", "n_jobs", "done", "failed", "running", "pending",
                       "cpu_seconds", "created_at", "finished_at", "description"])
            for r in self._con.execute(_sql.SWEEPS):
                t.add({"name": r[0], "task": r[1], "state": r[3], "n_jobs": r[4],
                       "done": r[7], "failed": r[8], "running": r[9], "pending": r[10],
                       "cpu_seconds": r[11], "created_at": r[5], "finished_at": r[6],
                       "description": _parse_spec(r[2]).get("description")})
            return t.build(self._pd)

    def spec(self, sweep: str) -> str:
        """Returns the spec text (TOML) of `sweep` as it was given."""
        with self._snapshot():
            self._names(sweep)
            return self._con.execute(_sql.SWEEP_SPEC, (sweep,)).fetchone()[0]

    def grid(self, sweep: Sweeps = None) -> List[str]:
        """Returns the grid keys of `sweep` (a name, a list of names, or None for every
        sweep): the keys of the specs' [grid] tables, in the specs' order."""
        with self._snapshot():
            names = self._names(sweep)
            cells = []
            for n in names:
                cells += [json.loads(c) for (c,) in self._con.execute(_sql.CELLS, (n,))]
            return self._grid(names, cells)

    def jobs(self, sweep: Sweeps = None, *, last: int = 20):
        """Returns one row per member job of `sweep` (a name, a list, None: every sweep), in
        membership order: sweep, job_id, seed, every parameter (grid keys first), episodes,
        state, attempts, failures, error, worker, cpu_seconds, episodes_stored, final_mean
        (mean train return of the last min(last, episodes) episodes; done jobs only),
        final_test (the last test return; done jobs only), n_states, n_actions (at the
        last stored episode)."""
        _check_window("last", last)
        with self._snapshot():
            names = self._names(sweep)
            members = {n: self._members(n, last) for n in names}
            params = self._param_columns(names, members)
            t = self._table(["sweep", "job_id", "seed"], params, [
                "episodes", "state", "attempts", "failures", "error", "worker", "cpu_seconds",
                "episodes_stored", "final_mean", "final_test", "n_states", "n_actions"])
            for n in names:
                for m in members[n]:
                    row = {"sweep": n}
                    row.update(m["params"])
                    row.update({k: v for k, v in m.items()
                                if k not in ("position", "cell", "params")})
                    t.add(row)
            return t.build(self._pd)

    def _param_columns(self, names, members) -> List[str]:
        seen = set()
        cells = []
        for n in names:
            for m in members[n]:
                seen.update(m["params"])
                cells.append(m["cell"])
        return _params_order(self._grid(names, cells), seen)

    def curves(self, sweep: Sweeps = None, by: Union[None, str, Sequence[str]] = None, *,
               metric: str = "train"):
        """Returns the curves of `sweep`'s done jobs.

        by None: long format, one row per job and episode (`export`'s rows and order):
        sweep, job_id, seed, every parameter, episode, train_return, test_return (None
        where no evaluation ran), steps, n_states, n_actions.

        by a key or a list of keys (parameters, or "seed"): the mean curve of each group of
        jobs with equal values of those keys (groups per sweep, in first appearance order;
        episodes ascending): sweep, the keys, the other parameters that every job of the
        group shares, episode, n, mean, stddev, ci95 of `metric` ("train": train_return;
        "test": test_return where recorded, episodes with none left out). The rule of the
        curve_stats view (stats.view_stats, summed in membership order): stddev the
        one-pass sample standard deviation (exactly 0 when every value is equal), stddev
        and ci95 None unless n > 1, ci95 = t95(n − 1) · stddev / √n with the DB's t95 table
        (z = 1.96… beyond it). by = every grid key gives curve_stats' numbers.
        """
        if metric not in ("train", "test"):
            raise ValueError(f"metric: unknown metric '{metric}' (train or test)")
        keys = None if by is None else ([by] if isinstance(by, str) else list(by))
        with self._snapshot():
            names = self._names(sweep)
            members = {n: self._members(n, 1) for n in names}
            params = self._param_columns(names, members)
            if keys is None:
                return self._long_curves(names, members, params)
            known = set(params) | {"seed"}
            for k in keys:
                if k not in known:
                    grid = ", ".join(self._grid(names, []))
                    raise ValueError(f"by: '{k}' is not a parameter of sweep(s) "
                                     f"{', '.join(names)} (grid: {grid})")
            return self._mean_curves(names, members, params, keys, metric)

    def _long_curves(self, names, members, params):
        # Per job its constants (one row of `jobs`) and its number of curve rows; the curve
        # columns themselves as plain lists: build_repeated expands the jobs without a
        # Python object per row and column.
        jobs = self._table(["sweep", "job_id", "seed"], params, [])
        counts: List[int] = []
        curve: Dict[str, list] = {c: [] for c in _CURVE_COLUMNS}
        for n in names:
            by_id = {m["job_id"]: m for m in members[n]}
            cur = self._con.execute(_sql.CURVE_ROWS, {"sweep": n})
            while True:
                chunk = cur.fetchmany(65536)
                if not chunk:
                    break
                columns = list(zip(*chunk))
                for c, values in zip(_CURVE_COLUMNS, columns[1:]):
                    curve[c].extend(values)
                for job_id, run in itertools.groupby(columns[0]):
                    k = sum(1 for _ in run)
                    if jobs_last_id(jobs) == (n, job_id):
                        counts[-1] += k
                        continue
                    m = by_id[job_id]
                    row = {"sweep": n, "job_id": job_id, "seed": m["seed"]}
                    row.update(m["params"])
                    jobs.add(row)
                    counts.append(k)
        return build_repeated(self._pd, jobs, counts, curve)

    def _mean_curves(self, names, members, params, keys, metric):
        value_at = 2 if metric == "train" else 3
        t = self._table(["sweep"] + keys, [p for p in params if p not in keys],
                        ["episode", "n", "mean", "stddev", "ci95"])
        for n in names:
            group_of: Dict[str, tuple] = {}  # job id → its group's values of `keys`
            groups: Dict[tuple, Dict[int, List[float]]] = {}
            shared: Dict[tuple, _Constant] = {}
            for m in members[n]:
                if m["state"] != "done":
                    continue
                values = dict(m["params"], seed=m["seed"])
                g = tuple(values.get(k) for k in keys)
                group_of[m["job_id"]] = g
                shared.setdefault(g, _Constant()).add(m["params"])
            for r in self._con.execute(_sql.CURVE_ROWS, {"sweep": n}):
                x = r[value_at]
                if x is not None:
                    groups.setdefault(group_of[r[0]], {}).setdefault(r[1], []).append(x)
            for g, by_episode in groups.items():
                constant = {k: v for k, v in shared[g].values.items() if k not in keys}
                for episode in sorted(by_episode):
                    cnt, mean, sd, ci = _stats.view_stats(by_episode[episode], self._t95)
                    row = {"sweep": n}
                    row.update(zip(keys, g))
                    row.update(constant)
                    row.update({"episode": episode, "n": cnt, "mean": mean, "stddev": sd,
                                "ci95": ci})
                    t.add(row)
        t.drop_empty(params)
        return t.build(self._pd)

    def cells(self, sweep: Sweeps = None, *, last: int = 20):
        """Returns one row per parameter cell of `sweep`, in first-membership order, with
        `results --format json`'s numbers: sweep, every parameter (the cell's jobs share
        them but the seed), n_jobs, seeds_done, final_mean, final_stddev, final_ci95 (over
        done jobs of each job's mean train return of its last min(last, episodes)
        episodes; stddev and ci95 0 with one seed, None with none), n_test, test_mean,
        test_stddev, test_ci95 (the same for each job's last test return)."""
        _check_window("last", last)
        with self._snapshot():
            names = self._names(sweep)
            members = {n: self._members(n, last) for n in names}
            params = self._param_columns(names, members)
            t = self._table(["sweep"], params, [
                "n_jobs", "seeds_done", "final_mean", "final_stddev", "final_ci95", "n_test",
                "test_mean", "test_stddev", "test_ci95"])
            for n in names:
                cells: Dict[str, list] = {}
                for m in members[n]:
                    cells.setdefault(json.dumps(m["cell"], sort_keys=True), []).append(m)
                for jobs in cells.values():
                    # Summed in the order SQLite's cell_final sums them: by job id.
                    by_id = sorted(jobs, key=lambda m: m["job_id"])
                    x = [m["final_mean"] for m in by_id if m["final_mean"] is not None]
                    y = [m["final_test"] for m in by_id if m["final_test"] is not None]
                    mean, sd, ci = _cell_stats(x, self._t95)
                    mean_t, sd_t, ci_t = _cell_stats(y, self._t95)
                    row = {"sweep": n}
                    row.update(jobs[0]["params"])
                    row.update({"n_jobs": len(jobs), "seeds_done": len(x), "final_mean": mean,
                                "final_stddev": sd, "final_ci95": ci, "n_test": len(y),
                                "test_mean": mean_t, "test_stddev": sd_t, "test_ci95": ci_t})
                    t.add(row)
            return t.build(self._pd)

    def compare(self, sweep: Sweeps = None, by: str = "lambda", *, last: Optional[int] = None,
                metric: str = "train", at_episode: Optional[int] = None):
        """Returns `compare --format json`'s pairs: within each group of cells with equal
        grid values other than `by`, every pair value_a < value_b of `by`, tested by
        Welch's two-sided t-test of mean(b) − mean(a) on one number per done job: the
        mean train return of its last `last` episodes (default 20), with metric="test"
        the mean of its last `last` test returns (default 1), or with `at_episode` the
        return at that episode. Columns: sweep, the group's grid values, the other
        parameters its jobs share, {by}_a, {by}_b, n_a, n_b, mean_a, mean_b, sd_a, sd_b,
        diff, ci95, ci_low, ci_high, df, p, better_{by} (None unless p < 0.05), verdict.
        A single sweep with nothing to compare raises ValueError with the CLI's message;
        of several, those with nothing to compare are left out (ValueError when all are)."""
        if metric not in ("train", "test"):
            raise ValueError(f"metric: unknown metric '{metric}' (train or test)")
        if at_episode is not None and last is not None:
            raise ValueError("last and at_episode exclude each other")
        if at_episode is not None:
            if not isinstance(at_episode, int) or at_episode < 0:
                raise ValueError(f"at_episode: must be an integer >= 0, got {at_episode!r}")
            n = at_episode
        else:
            n = last if last is not None else (1 if metric == "test" else 20)
            _check_window("last", n)
        with self._snapshot():
            names = self._names(sweep)
            single = isinstance(sweep, str)
            pairs_of: Dict[str, list] = {}
            errors = []
            for name in names:
                try:
                    pairs_of[name] = self._pairs(name, by, metric, at_episode, n)
                except ValueError as e:
                    if single:
                        raise
                    errors.append(str(e))
            if not pairs_of:
                raise ValueError("; ".join(errors) if errors else f"{self.path}: no sweeps")
            grid = self._grid(list(pairs_of), [p.cell for ps in pairs_of.values() for p in ps])
            seen = set()
            for ps in pairs_of.values():
                for p in ps:
                    for m in p.members:
                        seen.update(m)
            params = [k for k in _params_order(grid, seen) if k != by]
            t = self._table(["sweep"], params, [
                f"{by}_a", f"{by}_b", "n_a", "n_b", "mean_a", "mean_b", "sd_a", "sd_b",
                "diff", "ci95", "ci_low", "ci_high", "df", "p", f"better_{by}", "verdict"])
            for name, ps in pairs_of.items():
                for p in ps:
                    shared = _Constant()
                    for m in p.members:
                        shared.add(m)
                    row = {"sweep": name}
                    row.update({k: v for k, v in shared.values.items() if k != by})
                    row.update(p.cell)
                    w = p.welch
                    row.update({
                        f"{by}_a": p.value_a, f"{by}_b": p.value_b, "n_a": p.a.n, "n_b": p.b.n,
                        "mean_a": p.a.mean, "mean_b": p.b.mean,
                        "sd_a": _finite(_stats.sample_stddev(p.a)),
                        "sd_b": _finite(_stats.sample_stddev(p.b)),
                        "diff": w.diff,
                        "ci95": _finite(w.ci95) if w.valid else None,
                        "ci_low": _finite(w.diff - w.ci95) if w.valid else None,
                        "ci_high": _finite(w.diff + w.ci95) if w.valid else None,
                        "df": _finite(w.df) if w.valid else None,
                        "p": _finite(w.p) if w.valid else None,
                        f"better_{by}": p.better, "verdict": p.verdict})
                    t.add(row)
            t.drop_empty([k for k in params if k not in grid])
            return t.build(self._pd)

    def _pairs(self, name, by, metric, at_episode, n):
        values = []
        parsed: Dict[str, Dict[str, Any]] = {}
        for r in self._con.execute(_sql.job_values(metric, at_episode), {"sweep": name, "n": n}):
            for text in (r[2], r[3]):
                if text not in parsed:
                    parsed[text] = json.loads(text)
            values.append((parsed[r[2]], parsed[r[3]], r[4]))
        test = metric == "test"
        if not values:
            raise ValueError(f"sweep '{name}' has no done jobs yet")
        if all(v is None for _, _, v in values):
            what = "test return" if test else "train return"
            if at_episode is not None:
                why = ("evaluations run every eval_every episodes" if test else
                       "episodes count from 0")
                raise ValueError(f"sweep '{name}' has no {what} at episode {at_episode} ({why})")
            raise ValueError(f"sweep '{name}' has " + (
                "no test returns (set eval_every in the spec to record them)"
                if test else "no curve rows"))
        if not any(by in p for _, p, _ in values):
            raise ValueError(f"by: '{by}' is not a parameter of sweep '{name}'")
        pairs = _compare.compare(values, by)
        if not pairs:
            label = _compare.label_of(by)
            raise ValueError(f"sweep '{name}': no cell has two {label} values to compare "
                             f"({label} must be a [grid] key of the sweep)")
        return pairs


def _size(path: str) -> int:
    """Returns the size of the file at `path`, -1 when there is none."""
    try:
        return os.path.getsize(path)
    except OSError:
        return -1


def _finite(v: float) -> Optional[float]:
    return v if math.isfinite(v) else None


def _check_window(name: str, v) -> None:
    if not isinstance(v, int) or isinstance(v, bool) or v < 1:
        raise ValueError(f"{name}: must be an integer >= 1, got {v!r}")


def _cell_stats(x: List[float], t95: Dict[int, float]):
    """Returns (mean, stddev, ci95) of a cell's job values, summed in their order, as
    `results` gives them (ResultsStore::CellResults: stats.view_stats, the cell_final
    view's numbers): stddev and ci95 0 with one value, None with none."""
    s = _stats.view_stats(x, t95)
    if s.n == 1:
        return s.mean, 0.0, 0.0
    return s.mean, s.stddev, s.ci95


def _parse_spec(text: str) -> Dict[str, Any]:
    """Returns the spec's TOML as a dict ({} when it cannot be parsed); without tomllib
    only its description."""
    if _toml is not None:
        try:
            return _toml.loads(text)
        except Exception:  # a spec this reader cannot parse: no description, no grid order
            return {}
    m = re.search(r'^\s*description\s*=\s*"((?:[^"\\]|\\.)*)"', text, re.M)
    return {"description": json.loads('"' + m.group(1) + '"')} if m else {}
