#!/usr/bin/env python3
"""ctest: the Python reader's statistics (python/dpwsweep/stats.py) equal the C++ module's
(coordinator/stats/) on one shared DB, to the last printed digit.

Runs two small real sweeps with the build's coordinator and local workers on loopback
(Treasure Hunt 3 λ × 2 init × 5 seeds with evaluations; one seed per cell), then holds
every number of `results` and `compare` (`--format json` and `--format csv`) equal to the
reader's `cells()` and `compare()` on the same DB: the CLI prints each double in its
shortest round-trip form, so a printed number equals the reader's exactly or not at all.
Also holds stats.t95 (the Python quantile) equal to the DB's t95 table (StudentT95).

Usage: stats_mirror_test.py COORDINATOR_BIN   ($PYTHONPATH holds python/, $DPW_WORKER the
worker)
"""

import csv
import io
import json
import math
import os
import shutil
import sqlite3
import unittest

import cli_sweeps
import dpwsweep
from dpwsweep import stats

COORDINATOR = cli_sweeps.coordinator_from_argv()

SPECS = {
    "th": """
name = "th"
task = "treasure_hunt"
seeds = 5
episodes = 30
[params]
alpha = 0.15
gamma = 0.85
eval_every = 5
eval_episodes = 3
[grid]
lambda = [0.0, 0.25, 0.5]
init = [1, 5]
""",
    "one": """
name = "one"
task = "treasure_hunt"
seeds = [7]
episodes = 10
[grid]
lambda = [0.0, 0.5]
""",
}

# `results` windows, and the `compare` invocations: (sweep, CLI args, reader kwargs).
WINDOWS = (20, 3, 1)
COMPARISONS = [
    ("th", [], {}),
    ("th", ["--last", "3"], {"last": 3}),
    ("th", ["--metric", "test"], {"metric": "test"}),
    ("th", ["--metric", "test", "--last", "3"], {"metric": "test", "last": 3}),
    ("th", ["--at-episode", "12"], {"at_episode": 12}),
    ("th", ["--by", "init"], {"by": "init"}),
    ("one", [], {}),
]
# The numbers of each: (CLI column, reader column).
RESULT_NUMBERS = [("final_mean", "final_mean"), ("final_stddev", "final_stddev"),
                  ("final_ci95", "final_ci95"), ("test_mean", "test_mean"),
                  ("test_stddev", "test_stddev"), ("test_ci95", "test_ci95")]
COMPARE_NUMBERS = ["mean_a", "mean_b", "sd_a", "sd_b", "diff", "ci95", "ci_low", "ci_high",
                   "df", "p"]

state = {}


def run_cli(*args) -> str:
    return cli_sweeps.run_cli(COORDINATOR, *args)


def setUpModule():
    domain = str(1 + (os.getpid() + 100) % 200)
    d, db = cli_sweeps.run_sweeps(COORDINATOR, SPECS, "pystats", domain)
    state["dir"], state["db"] = d, db


def tearDownModule():
    shutil.rmtree(state.get("dir", ""), ignore_errors=True)


def printed(text: str):
    """Returns a number as the CLI printed it (JSON or CSV text): None for null/empty."""
    if text is None or text == "":
        return None
    return float(text)


def cli_json(*args):
    # Numbers kept as their printed text, to be compared digit for digit.
    return json.loads(run_cli(*args, "--format", "json"), parse_float=str, parse_int=str)


def cli_csv(*args):
    return list(csv.DictReader(io.StringIO(run_cli(*args, "--format", "csv"))))


class StatsMirror(unittest.TestCase):

    def setUp(self):
        self.db = dpwsweep.open(state["db"], pandas=False)

    def tearDown(self):
        self.db.close()

    def assertPrinted(self, cli_text, value, what):
        """The CLI's printed number `cli_text` is the reader's `value` (None for NaN/null)."""
        want = printed(cli_text)
        got = None if value is None or (isinstance(value, float) and math.isnan(value)) \
            else value
        if want is None or got is None:
            self.assertEqual((want is None), (got is None), f"{what}: CLI {cli_text!r}, "
                             f"reader {value!r}")
            return
        # The CLI prints the shortest text that reads back as its double: equal doubles
        # print equal digits (repr is Python's shortest form).
        self.assertEqual(float(got), want, f"{what}: CLI {cli_text}, reader {value!r}")
        self.assertEqual(repr(float(got)), repr(want), what)

    def test_t95_is_the_db_table(self):
        con = sqlite3.connect(state["db"])
        table = dict(con.execute("SELECT df, t FROM t95"))
        con.close()
        self.assertEqual(len(table), stats.T95_MAX_DF)
        for df in list(range(1, 60)) + [99, 250, 999, 1000]:
            self.assertEqual(stats.t95(df), table[df], f"df {df}")
        self.assertEqual(stats.t95_factor(stats.T95_MAX_DF + 1, table), stats.Z975)

    def test_cells_equal_results_json_and_csv(self):
        checked = 0
        for sweep in SPECS:
            for last in WINDOWS:
                args = ("results", "--db", state["db"], "--sweep", sweep, "--last", str(last))
                cli = cli_json(*args)["cells"]
                rows = cli_csv(*args)
                got = self.db.cells(sweep, last=last)
                self.assertEqual(len(got), len(cli), f"{sweep} last={last}")
                self.assertEqual(len(rows), len(cli), f"{sweep} last={last} csv")
                for g, c, r in zip(got, cli, rows):
                    self.assertEqual(str(g["seeds_done"]), c["seeds_done"])
                    self.assertEqual(g["lambda"], float(r["lambda"]))
                    self.assertEqual(g["lambda"], float(c["lambda"]))
                    for cli_key, key in RESULT_NUMBERS:
                        what = f"{sweep} last={last} λ={g['lambda']} {key}"
                        self.assertPrinted(c[cli_key], g[key], what + " (json)")
                        self.assertPrinted(r[cli_key], g[key], what + " (csv)")
                        checked += g[key] is not None
        # Non-trivial: spreads (n > 1, stddev > 0) and single seeds (stddev 0) were seen.
        self.assertGreater(checked, 100)
        th = self.db.cells("th")
        self.assertTrue(all(r["final_stddev"] > 0 and r["final_ci95"] > 0 for r in th))
        one = self.db.cells("one")
        self.assertEqual([(r["final_stddev"], r["final_ci95"]) for r in one],
                         [(0.0, 0.0), (0.0, 0.0)])

    def test_compare_equals_compare_json_and_csv(self):
        for sweep, args, kwargs in COMPARISONS:
            cmd = ("compare", "--db", state["db"], "--sweep", sweep, *args)
            cli = cli_json(*cmd)
            rows = cli_csv(*cmd)
            got = self.db.compare(sweep, **kwargs)
            what = f"compare {sweep} {' '.join(args)}"
            self.assertEqual(len(got), len(cli["pairs"]), what)
            self.assertEqual(len(rows), len(cli["pairs"]), what + " csv")
            for g, c, r in zip(got, cli["pairs"], rows):
                self.assertEqual(g["verdict"], c["verdict"], what)
                self.assertEqual(g["verdict"], r["verdict"], what)
                self.assertEqual((str(g["n_a"]), str(g["n_b"])), (c["n_a"], c["n_b"]), what)
                for key in COMPARE_NUMBERS:
                    self.assertPrinted(c[key], g[key], f"{what}: {key} (json)")
                    self.assertPrinted(r[key], g[key], f"{what}: {key} (csv)")
        # Non-trivial: real tests with spread ran (p strictly inside (0, 1)).
        ps = [r["p"] for r in self.db.compare("th") if r["p"] is not None]
        self.assertTrue(any(0.0 < p < 1.0 for p in ps), ps)


if __name__ == "__main__":
    unittest.main()
