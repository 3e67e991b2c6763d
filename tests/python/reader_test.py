#!/usr/bin/env python3
"""ctest: the Python reader (python/dpwsweep) against dpw-coordinator on real sweeps.

Runs three small sweeps (Treasure Hunt 3 λ × 2 init × 4 seeds with evaluations, a tiny
3-D room 2 λ × 2 shaping × 3 seeds, and one with a single seed per cell) with the build's
coordinator and local workers on loopback, then checks every query of the reader, with
pandas and without, against `results`, `compare` and `export --format json` and against
the DB's own views; and that bad files are refused with clear errors.

Usage: reader_test.py COORDINATOR_BIN   ($PYTHONPATH holds python/, $DPW_WORKER the worker)
"""

import hashlib
import importlib.util
import json
import math
import os
import re
import shutil
import signal
import sqlite3
import subprocess
import sys
import tempfile
import threading
import unittest

import cli_sweeps
import dpwsweep

COORDINATOR = cli_sweeps.coordinator_from_argv()

SPECS = {
    "th": """
name = "th"
task = "treasure_hunt"
description = "Treasure Hunt, 3 λ × 2 init"
seeds = 4
episodes = 30
[params]
alpha = 0.15
gamma = 0.85
eval_every = 10
eval_episodes = 3
[grid]
lambda = [0.0, 0.25, 0.5]
init = [1, 5]
""",
    "r3": """
name = "r3"
task = "room3d"
seeds = 3
episodes = 4
[params]
width = 16
height = 12
max_steps = 30
eval_every = 2
eval_episodes = 2
[grid]
shaping = ["on", "off"]
lambda = [0.0, 0.5]
""",
    "one": """
name = "one"
task = "treasure_hunt"
seeds = [7]
episodes = 10
[params]
variant = "noise"
[grid]
lambda = [0.0, 0.5]
""",
}

# Started without workers and interrupted: λ = 0 and 0.5 at init 1 are th's jobs (the same
# ids, reused: done), λ = 0.75 is new (pending).
PARTIAL = ("mix", """
name = "mix"
task = "treasure_hunt"
seeds = 4
episodes = 30
[params]
alpha = 0.15
gamma = 0.85
eval_every = 10
eval_episodes = 3
init = 1
[grid]
lambda = [0.0, 0.5, 0.75]
""")
SWEEPS = [*SPECS, PARTIAL[0]]

# The CLI invocations whose JSON the reader must reproduce: (sweep, extra args, kwargs).
COMPARISONS = [
    ("th", [], {}),
    ("th", ["--last", "5"], {"last": 5}),
    ("th", ["--metric", "test"], {"metric": "test"}),
    ("th", ["--metric", "test", "--last", "2"], {"metric": "test", "last": 2}),
    ("th", ["--at-episode", "7"], {"at_episode": 7}),
    ("r3", [], {}),
    ("r3", ["--metric", "test"], {"metric": "test"}),
    ("one", [], {}),
    ("mix", [], {}),
    ("th", ["--by", "init"], {"by": "init"}),
    ("r3", ["--by", "shaping"], {"by": "shaping"}),
]

state = {}


def run_cli(*args) -> str:
    return cli_sweeps.run_cli(COORDINATOR, *args)


def run_interrupted(spec, d, db, domain):
    """Runs sweep `spec` (name, text) with no workers and interrupts it (SIGINT) once it
    has stored its jobs: its jobs not done before stay pending."""
    path = os.path.join(d, spec[0] + ".toml")
    with open(path, "w") as f:
        f.write(spec[1])
    p = subprocess.Popen([COORDINATOR, "sweep", path, "--db", db, "--local-workers", "0",
                          "--domain", domain, "--service", f"py-idle-{os.getpid()}"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    watchdog = threading.Timer(60, p.kill)  # the deadline of the whole run
    watchdog.start()
    try:
        seen = []
        for line in p.stderr:  # "sweep mix: 12 jobs (…) in …" once the jobs are stored
            seen.append(line)
            if f"sweep {spec[0]}: " in line and " jobs (" in line:
                p.send_signal(signal.SIGINT)
                break
        p.communicate()
    finally:
        watchdog.cancel()
    if not any(" jobs (" in line for line in seen):
        raise AssertionError(f"sweep {spec[0]} without workers: {''.join(seen)}")


def setUpModule():
    domain = str(1 + os.getpid() % 200)
    d, db = cli_sweeps.run_sweeps(COORDINATOR, SPECS, "py", domain)
    state["dir"], state["db"] = d, db
    run_interrupted(PARTIAL, d, db, domain)
    state["results"] = {(s, last): json.loads(run_cli("results", "--db", db, "--sweep", s,
                                                      "--format", "json", "--last", str(last)))
                        for s in SWEEPS for last in (20, 3)}
    state["compare"] = [json.loads(run_cli("compare", "--db", db, "--sweep", s, *args,
                                           "--format", "json")) for s, args, _ in COMPARISONS]
    state["export"] = {s: json.loads(run_cli("export", "--db", db, "--sweep", s,
                                             "--format", "json")) for s in SWEEPS}
    with open(db, "rb") as f:
        state["sha"] = hashlib.sha256(f.read()).hexdigest()


def close(a, b, rel=1e-9) -> bool:
    """True when a and b are both missing (None/NaN) or equal to `rel` relative."""
    a_none = a is None or (isinstance(a, float) and math.isnan(a))
    b_none = b is None or (isinstance(b, float) and math.isnan(b))
    if a_none or b_none:
        return a_none and b_none
    if isinstance(a, str) or isinstance(b, str):
        return a == b
    return a == b or abs(a - b) <= rel * max(abs(a), abs(b))


class ReaderChecks:
    """The checks, run once with DataFrames and once with lists of dicts."""

    use_pandas = None  # set by the subclasses

    def setUp(self):
        self.db = dpwsweep.open(state["db"], pandas=self.use_pandas)

    def tearDown(self):
        self.db.close()

    def rows(self, result):
        """Returns a query's result as a list of dicts (None for NaN), either way."""
        if self.use_pandas:
            import pandas
            self.assertIsInstance(result, pandas.DataFrame)
            out = result.astype(object).where(result.notna(), None).to_dict("records")
            return out
        self.assertIsInstance(result, list)
        return result

    def assertClose(self, a, b, what):
        self.assertTrue(close(a, b), f"{what}: {a!r} != {b!r}")

    def test_sweeps(self):
        rows = self.rows(self.db.sweeps())
        self.assertEqual([r["name"] for r in rows], ["th", "r3", "one", "mix"])
        by = {r["name"]: r for r in rows}
        self.assertEqual(by["th"]["task"], "treasure_hunt")
        self.assertEqual(by["r3"]["task"], "room3d")
        self.assertEqual(by["th"]["description"], "Treasure Hunt, 3 λ × 2 init")
        self.assertIsNone(by["r3"]["description"])
        for name, n in (("th", 24), ("r3", 12), ("one", 2)):
            self.assertEqual(by[name]["n_jobs"], n)
            self.assertEqual(by[name]["done"], n)
            self.assertEqual(by[name]["failed"], 0)
            self.assertEqual(by[name]["state"], "done")
            self.assertIsNotNone(by[name]["finished_at"])
        mix = by["mix"]
        self.assertEqual((mix["state"], mix["n_jobs"], mix["done"], mix["pending"],
                          mix["finished_at"] is None), ("interrupted", 12, 8, 4, False))
        self.assertIn('name = "th"', self.db.spec("th"))
        self.assertEqual(self.db.grid("th"), ["lambda", "init"])
        self.assertEqual(self.db.grid("r3"), ["shaping", "lambda"])

    def test_jobs_carry_every_parameter(self):
        con = sqlite3.connect(state["db"])
        stored = {r[0]: (json.loads(r[1]), r[2], r[3]) for r in con.execute(
            "SELECT j.id, j.params, j.seed, f.final_mean FROM jobs AS j "
            "JOIN job_final AS f ON f.job_id = j.id")}
        con.close()
        for sweep, n in (("th", 24), ("r3", 12)):
            rows = self.rows(self.db.jobs(sweep))
            self.assertEqual(len(rows), n)
            for r in rows:
                params, seed, final_mean = stored[r["job_id"]]
                self.assertEqual(r["sweep"], sweep)
                self.assertEqual(r["seed"], seed)
                self.assertEqual(r["state"], "done")
                for k, v in params.items():
                    self.assertEqual(r[k], v, f"{sweep} {r['job_id']} {k}")
                self.assertClose(r["final_mean"], final_mean, "final_mean vs job_final")
                self.assertGreater(r["cpu_seconds"], 0)
        self.assertEqual(sorted({r["seed"] for r in self.rows(self.db.jobs("th"))}),
                         [0, 1, 2, 3])
        # Several sweeps: the union of the columns, None where a task has no such key.
        both = self.rows(self.db.jobs(["th", "r3"]))
        self.assertEqual(len(both), 36)
        self.assertIsNone(both[0]["shaping"])
        self.assertEqual(both[-1]["width"], 16)
        self.assertIsNone(both[-1]["variant"])
        self.assertEqual(len(self.rows(self.db.jobs())), 38 + 12)
        pending = [r for r in self.rows(self.db.jobs("mix")) if r["lambda"] == 0.75]
        self.assertEqual(len(pending), 4)
        for r in pending:
            self.assertEqual((r["state"], r["final_mean"], r["episodes_stored"]),
                             ("pending", None, 0))
        keys = list(both[0])
        self.assertEqual(keys[:5], ["sweep", "job_id", "seed", "lambda", "init"])

    def test_cells_equal_results_json(self):
        for (sweep, last), cli in state["results"].items():
            got = self.rows(self.db.cells(sweep, last=last))
            self.assertEqual(len(got), len(cli["cells"]), sweep)
            varied = [k for k in cli["varied"] if k != "sweep"]
            for g, c in zip(got, cli["cells"]):
                cell = {k: c[k] for k in varied}
                for k, v in cell.items():
                    self.assertEqual(g[k], v, f"{sweep} cell {k}")
                self.assertEqual(g["seeds_done"], c["seeds_done"])
                for k in ("final_mean", "final_stddev", "final_ci95", "test_mean",
                          "test_ci95"):
                    if k in c:
                        self.assertClose(g[k], c[k], f"{sweep} last={last} {cell} {k}")
                self.assertEqual(g["sweep"], sweep)
        mix = self.rows(self.db.cells("mix"))
        self.assertEqual([(r["lambda"], r["n_jobs"], r["seeds_done"]) for r in mix],
                         [(0.0, 4, 4), (0.5, 4, 4), (0.75, 4, 0)])
        self.assertIsNone(mix[2]["final_mean"])
        one = self.rows(self.db.cells("one"))
        self.assertEqual([(r["seeds_done"], r["final_stddev"], r["final_ci95"]) for r in one],
                         [(1, 0.0, 0.0), (1, 0.0, 0.0)])
        self.assertEqual(one[0]["variant"], "noise")

    def test_compare_equals_compare_json(self):
        for (sweep, _, kwargs), cli in zip(COMPARISONS, state["compare"]):
            got = self.rows(self.db.compare(sweep, **kwargs))
            what = f"compare {sweep} {kwargs}"
            self.assertEqual(len(got), len(cli["pairs"]), what)
            by = cli["by"]
            for g, c in zip(got, cli["pairs"]):
                cell = {k: c[k] for k in cli["cell_keys"]}
                for k, v in cell.items():
                    self.assertEqual(g[k], v, f"{what}: cell {k}")
                for k in (by + "_a", by + "_b", "n_a", "n_b", "mean_a", "mean_b", "sd_a",
                          "sd_b", "diff", "ci95", "df", "p", "better_" + by):
                    self.assertClose(g[k], c[k], f"{what} {cell} {k}")
                self.assertEqual(g["verdict"], c["verdict"], what)
                self.assertEqual(g["sweep"], sweep)
        verdicts = [r["verdict"] for r in self.rows(self.db.compare("one"))]
        self.assertEqual(verdicts, ["too few seeds to test (1 and 1 values; need at least 2 each)"])

    def test_compare_by_any_key(self):
        cells = {(r["lambda"], r["init"]): r for r in self.rows(self.db.cells("th"))}
        rows = self.rows(self.db.compare("th", by="init"))
        self.assertEqual([(r["lambda"], r["init_a"], r["init_b"]) for r in rows],
                         [(0.0, 1, 5), (0.25, 1, 5), (0.5, 1, 5)])
        for r in rows:
            self.assertClose(r["mean_a"], cells[(r["lambda"], 1)]["final_mean"], "mean_a")
            self.assertClose(r["mean_b"], cells[(r["lambda"], 5)]["final_mean"], "mean_b")
            self.assertClose(r["diff"], r["mean_b"] - r["mean_a"], "diff")
            self.assertTrue(0.0 <= r["p"] <= 1.0)
            self.assertTrue(r["verdict"].startswith(("init=", "no significant difference (init=5"
                                                     " − init=1")), r["verdict"])
            self.assertNotIn("init", r)
        # λ' follows λ, so it is shared within a λ group but not within an init group.
        self.assertIn("lambda_action", rows[0])
        by_lambda = self.rows(self.db.compare("th"))
        self.assertNotIn("lambda_action", by_lambda[0])
        shaping = self.rows(self.db.compare("r3", by="shaping"))
        self.assertEqual([(r["lambda"], r["shaping_a"], r["shaping_b"]) for r in shaping],
                         [(0.0, "on", "off"), (0.5, "on", "off")])  # the spec's order, as the CLI
        self.assertEqual(len(self.rows(self.db.compare(["th", "r3", "one"]))), 6 + 2 + 1)

    def test_curves_long_equal_export(self):
        for sweep, cli in state["export"].items():
            got = self.rows(self.db.curves(sweep))
            self.assertEqual(len(got), len(cli), sweep)
            # Today's fields of an export row: the identity, the grid values, the stats.
            keys = ["job_id", "seed", *self.db.grid(sweep), "episode", "train_return",
                    "test_return", "steps", "n_states", "n_actions"]
            for g, c in zip(got, cli):
                for k in keys:
                    self.assertClose(g[k], c[k], f"{sweep} {c['job_id']} {c['episode']} {k}")
                self.assertEqual(g["sweep"], sweep)
        r3 = self.rows(self.db.curves("r3"))
        self.assertEqual(r3[0]["width"], 16)
        self.assertIn(r3[0]["shaping"], ("on", "off"))

    def test_curves_by_grid_equal_curve_stats(self):
        con = sqlite3.connect(state["db"])
        for sweep in SWEEPS:
            grid = self.db.grid(sweep)
            view = {}
            for cell, ep, n, mean, sd, ci, nt, mt, ct in con.execute(
                    "SELECT cell, episode, n, mean, stddev, ci95, n_test, mean_test, ci95_test "
                    "FROM curve_stats WHERE sweep = ?", (sweep,)):
                c = json.loads(cell)
                view[tuple(c[k] for k in grid) + (ep,)] = (n, mean, sd, ci, nt, mt, ct)
            train = self.rows(self.db.curves(sweep, by=grid))
            self.assertEqual(len(train), len(view), sweep)
            for r in train:
                n, mean, sd, ci, _, _, _ = view[tuple(r[k] for k in grid) + (r["episode"],)]
                self.assertEqual(r["n"], n)
                for k, v in (("mean", mean), ("stddev", sd), ("ci95", ci)):
                    self.assertClose(r[k], v, f"{sweep} {r['episode']} {k}")
            test = self.rows(self.db.curves(sweep, by=grid, metric="test"))
            self.assertEqual(len(test), sum(1 for v in view.values() if v[4] > 0), sweep)
            for r in test:
                _, _, _, _, nt, mt, ct = view[tuple(r[k] for k in grid) + (r["episode"],)]
                self.assertEqual(r["n"], nt)
                self.assertClose(r["mean"], mt, f"{sweep} test mean")
                self.assertClose(r["ci95"], ct, f"{sweep} test ci95")
        con.close()
        # Pooled over init: 8 jobs per λ and episode.
        pooled = self.rows(self.db.curves("th", by="lambda"))
        self.assertEqual(len(pooled), 3 * 30)
        self.assertEqual({r["n"] for r in pooled}, {8})
        self.assertNotIn("init", pooled[0])
        self.assertEqual(pooled[0]["alpha"], 0.15)
        one = self.rows(self.db.curves("one", by="lambda"))
        self.assertEqual({(r["n"], r["stddev"], r["ci95"]) for r in one}, {(1, None, None)})

    def test_bad_arguments(self):
        with self.assertRaisesRegex(ValueError, "no sweep named 'nope'"):
            self.db.cells("nope")
        with self.assertRaisesRegex(ValueError, "no cell has two init values"):
            self.db.compare("r3", by="init")
        with self.assertRaisesRegex(ValueError, "'speed' is not a parameter"):
            self.db.curves("th", by="speed")
        with self.assertRaisesRegex(ValueError, "no train return at episode 99"):
            self.db.compare("th", at_episode=99)
        with self.assertRaisesRegex(ValueError, "unknown metric"):
            self.db.compare("th", metric="best")
        with self.assertRaisesRegex(ValueError, "exclude each other"):
            self.db.compare("th", last=3, at_episode=2)
        with self.assertRaisesRegex(ValueError, "last: must be an integer >= 1"):
            self.db.cells("th", last=0)


class WithPandas(ReaderChecks, unittest.TestCase):
    use_pandas = True

    @classmethod
    def setUpClass(cls):
        if importlib.util.find_spec("pandas") is None:
            print(f"reader_test: pandas is not importable by {sys.executable}: the DataFrame "
                  "half is skipped (Debian: apt-get install python3-pandas)", file=sys.stderr)
            raise unittest.SkipTest("pandas is not installed")

    def test_dataframe_types(self):
        df = self.db.cells("th")
        self.assertEqual(df["final_mean"].dtype.kind, "f")
        self.assertEqual(df["seeds_done"].dtype.kind, "i")
        self.assertEqual(list(df.columns[:3]), ["sweep", "lambda", "init"])
        means = self.db.curves("th", by="lambda").groupby("lambda")["mean"].mean()
        self.assertEqual(list(means.index), [0.0, 0.25, 0.5])


class WithoutPandas(ReaderChecks, unittest.TestCase):
    use_pandas = False

    def test_environment_forces_lists(self):
        os.environ["DPWSWEEP_NO_PANDAS"] = "1"
        try:
            with dpwsweep.open(state["db"]) as db:
                self.assertIsInstance(db.sweeps(), list)
        finally:
            del os.environ["DPWSWEEP_NO_PANDAS"]


class BadFiles(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="dpw-py-bad-")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def path(self, name):
        return os.path.join(self.dir, name)

    def test_missing_file(self):
        p = self.path("absent.db")
        with self.assertRaises(FileNotFoundError) as e:
            dpwsweep.open(p)
        self.assertIn(p, str(e.exception))
        self.assertFalse(os.path.exists(p), "opening a missing file created it")

    def test_foreign_sqlite(self):
        p = self.path("other.db")
        con = sqlite3.connect(p)
        con.execute("CREATE TABLE t(x)")
        con.commit()
        con.close()
        with self.assertRaisesRegex(dpwsweep.DbError, "other.db: not a dpwsweep results DB"):
            dpwsweep.open(p)

    def test_text_and_empty_files(self):
        p = self.path("notes.txt")
        with open(p, "w") as f:
            f.write("lambda,mean\n0.5,900\n" * 100)
        with self.assertRaisesRegex(dpwsweep.DbError, "notes.txt: not a dpwsweep results DB"):
            dpwsweep.open(p)
        e = self.path("empty.db")
        open(e, "w").close()
        with self.assertRaisesRegex(dpwsweep.DbError, "empty file"):
            dpwsweep.open(e)

    def test_newer_schema(self):
        p = self.path("newer.db")
        shutil.copy(state["db"], p)
        con = sqlite3.connect(p)
        con.execute("PRAGMA user_version = 99")
        con.commit()
        con.close()
        with self.assertRaisesRegex(dpwsweep.DbError, "schema version 99 is newer than this "
                                    f"reader's \\({dpwsweep.SCHEMA_VERSION}\\)"):
            dpwsweep.open(p)

    def test_never_writes(self):
        db = dpwsweep.open(state["db"], pandas=False)
        with self.assertRaises(sqlite3.OperationalError):
            db._con.execute("DELETE FROM t95")
        db.close()
        with dpwsweep.open(state["db"], pandas=False, immutable=True) as snap:
            self.assertEqual(len(snap.cells("th")), 6)
        with open(state["db"], "rb") as f:
            self.assertEqual(hashlib.sha256(f.read()).hexdigest(), state["sha"],
                             "the DB changed while only the reader read it")


class SchemaVersion(unittest.TestCase):
    def test_reader_knows_the_stores_schema(self):
        header = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                              "coordinator", "store", "store_types.h")
        with open(header) as f:
            m = re.search(r"kStoreSchemaVersion = (\d+);", f.read())
        self.assertIsNotNone(m, f"no kStoreSchemaVersion in {header}")
        self.assertEqual(
            dpwsweep.SCHEMA_VERSION, int(m.group(1)),
            "the store's schema changed: check what python/dpwsweep reads (python/dpwsweep/"
            "_sql.py) and set SCHEMA_VERSION in python/dpwsweep/_db.py")


class ReadOnlyFileSystem(unittest.TestCase):
    """A DB on a read-only file system (a read-only bind mount in a mount namespace of the
    test's own: needs root and unshare)."""

    SCRIPT = """
import dpwsweep, sys
try:
    db = dpwsweep.open(sys.argv[1], pandas=False)
    print("snapshot", db.snapshot, len(db.cells("th")))
except dpwsweep.DbError as e:
    print("DbError", e)
"""

    def setUp(self):
        if os.geteuid() != 0 or shutil.which("unshare") is None:
            print("reader_test: not root or no unshare: the read-only file system test is "
                  "skipped", file=sys.stderr)
            self.skipTest("needs root and unshare")
        self.dir = tempfile.mkdtemp(prefix="dpw-py-ro-")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def read_only(self, path):
        """Returns what SCRIPT prints for `path` with its folder mounted read-only."""
        d = os.path.dirname(path)
        cmd = (f"mount --bind {d} {d} && mount -o remount,bind,ro {d} && "
               f"{sys.executable} -c '{self.SCRIPT}' {path}")
        r = subprocess.run(["unshare", "-m", "sh", "-c", cmd], capture_output=True, text=True,
                           timeout=60)
        if r.returncode != 0 and "mount" in r.stderr:
            self.skipTest(f"cannot mount read-only here: {r.stderr.strip()}")
        self.assertEqual(r.returncode, 0, r.stderr)
        return r.stdout.strip()

    def test_without_wal_content_reads_a_snapshot(self):
        os.mkdir(os.path.join(self.dir, "a"))
        p = os.path.join(self.dir, "a", "results.db")
        shutil.copy(state["db"], p)
        self.assertEqual(self.read_only(p), "snapshot True 6")

    def test_with_wal_content_says_what_to_do(self):
        os.mkdir(os.path.join(self.dir, "b"))
        work = os.path.join(self.dir, "work.db")
        shutil.copy(state["db"], work)
        con = sqlite3.connect(work)
        con.execute("PRAGMA journal_mode = WAL")
        con.execute("INSERT INTO workers(id) VALUES ('py-test')")
        con.commit()
        p = os.path.join(self.dir, "b", "results.db")
        shutil.copy(work, p)
        shutil.copy(work + "-wal", p + "-wal")  # while `con` holds it: the WAL has content
        con.close()
        self.assertGreater(os.path.getsize(p + "-wal"), 0)
        out = self.read_only(p)
        self.assertIn("has no " + p + "-shm; copy the DB and its -wal to a writable", out)


if __name__ == "__main__":
    print(f"reader_test: python {sys.version.split()[0]} at {sys.executable}, dpwsweep from "
          f"{os.path.dirname(dpwsweep.__file__)}", file=sys.stderr)
    ok = unittest.main(verbosity=2, exit=False).result.wasSuccessful()
    if "dir" in state:
        if ok:
            shutil.rmtree(state["dir"], ignore_errors=True)
        else:
            print(f"kept {state['dir']} for inspection", file=sys.stderr)
    sys.exit(0 if ok else 1)
