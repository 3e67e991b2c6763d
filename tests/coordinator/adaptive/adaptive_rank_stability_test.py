#!/usr/bin/env python3
"""Tests of bench/adaptive_rank_stability.py on tiny synthetic results DBs.

Usage: adaptive_rank_stability_test.py [PATH/TO/adaptive_rank_stability.py]
(default: the script beside this repository's bench/). Python 3 standard library only.
"""

import contextlib
import importlib.util
import io
import json
import math
import os
import sqlite3
import sys
import tempfile
import unittest

SCRIPT = None  # set in __main__


def load_script():
    spec = importlib.util.spec_from_file_location("adaptive_rank_stability", SCRIPT)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


# The columns of coordinator/store/schema.cc that the script reads (a subset of the tables).
SCHEMA = """
CREATE TABLE sweeps(name TEXT PRIMARY KEY NOT NULL);
CREATE TABLE jobs(key INTEGER PRIMARY KEY, id TEXT NOT NULL UNIQUE, state TEXT NOT NULL);
CREATE TABLE sweep_jobs(sweep TEXT NOT NULL, job_id TEXT NOT NULL, position INTEGER NOT NULL,
                        cell TEXT NOT NULL, PRIMARY KEY (sweep, job_id));
CREATE TABLE curve_rows(job INTEGER NOT NULL, episode INTEGER NOT NULL,
                        train_return REAL NOT NULL, PRIMARY KEY (job, episode)) WITHOUT ROWID;
"""


def make_db(path, sweep, cells, failed=()):
    """cells: [(label, [curve per seed])] in expansion order; failed: [(label, curve)]."""
    con = sqlite3.connect(path)
    con.executescript(SCHEMA)
    con.execute("INSERT INTO sweeps(name) VALUES (?)", (sweep,))
    jobs = [(label, curve, "done") for label, curves in cells for curve in curves]
    jobs += [(label, curve, "failed") for label, curve in failed]
    for position, (label, curve, state) in enumerate(jobs):
        key = position + 1
        con.execute("INSERT INTO jobs(key, id, state) VALUES (?, ?, ?)", (key, "j%d" % key, state))
        con.execute("INSERT INTO sweep_jobs VALUES (?, ?, ?, ?)", (sweep, "j%d" % key, position,
                                                                   label))
        con.executemany("INSERT INTO curve_rows VALUES (?, ?, ?)",
                        [(key, e, r) for e, r in enumerate(curve)])
    con.commit()
    con.close()


def flip_curves(episodes, flip):
    """Cell a: 1 before episode `flip`, 0 from it; cell b: the opposite."""
    a = [1.0 if e < flip else 0.0 for e in range(episodes)]
    return a, [1.0 - x for x in a]


class RankStabilityTest(unittest.TestCase):

    def setUp(self):
        self.mod = load_script()
        self.tmp = tempfile.TemporaryDirectory()

    def tearDown(self):
        self.tmp.cleanup()

    def report(self, cells, argv, failed=()):
        path = os.path.join(self.tmp.name, "r%d.db" % len(os.listdir(self.tmp.name)))
        make_db(path, "s", cells, failed)
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            self.assertEqual(self.mod.main([path, "s", "--json"] + argv), 0)
        return json.loads(out.getvalue())

    def test_two_cells_flip_at_a_known_episode(self):
        # a leads before episode 10, b after. W = 5: the window [R-5, R) holds more 1s of a
        # than of b up to R = 12 ([7, 12): a 3/5, b 2/5) and fewer from R = 13 (a 2/5).
        a, b = flip_curves(45, 10)
        rep = self.report([("a", [a, a]), ("b", [b, b])],
                          ["--window", "5", "--rungs", "5,12,13,15"])
        rows = {r["rung"]: r for r in rep["rows"]}
        self.assertEqual(rep["final_best"], "b")
        self.assertEqual([c["rank"] for c in rep["final"]], [2, 1])
        for rung, differ, tau in ((5, 1, -1.0), (12, 1, -1.0), (13, 0, 1.0), (15, 0, 1.0)):
            self.assertEqual(rows[rung]["pairs"], 1)
            self.assertEqual(rows[rung]["pairs_differ"], differ, rung)
            self.assertAlmostEqual(rows[rung]["kendall_tau_b"], tau)
        # Two seeds with equal values: SE 0, the final difference 1 is clear.
        self.assertEqual(rows[5]["clear_pairs"], 1)
        self.assertEqual(rows[5]["clear_pairs_differ"], 1)
        # Halving from 5 (rungs 5, 15, 45): keeps a at 5, so the pick is the final #2.
        h = rows[5]["halving"]
        self.assertEqual(h["rungs"], [5, 15, 45])
        self.assertEqual(h["survivors"], [1, 1])
        self.assertFalse(h["best_in_first_cut"])
        self.assertFalse(h["best_reaches_end"])
        self.assertEqual(h["best_dropped_at"], 5)
        self.assertEqual(h["final_rank_of_pick"], 2)
        # From 15 (rungs 15, 45): keeps b, the final best.
        h = rows[15]["halving"]
        self.assertEqual(h["rungs"], [15, 45])
        self.assertTrue(h["best_reaches_end"])
        self.assertIsNone(h["best_dropped_at"])
        self.assertEqual(h["final_rank_of_pick"], 1)

    def test_window_shrinks_to_the_rung_and_metric_is_mean_of_seed_means(self):
        # Seed curves e and 2e, so the metric is checked by hand.
        s1 = [float(e) for e in range(30)]
        s2 = [2.0 * e for e in range(30)]
        mod = self.mod
        path = os.path.join(self.tmp.name, "m.db")
        make_db(path, "s", [("x", [s1, s2]), ("y", [s2, s2])])
        cells, episodes = mod.load_cells(path, "s")
        self.assertEqual(episodes, 30)
        self.assertEqual([c.index for c in cells], [0, 1])
        # [25, 30): mean 27 for s1, 54 for s2 -> 40.5.
        self.assertAlmostEqual(cells[0].metric(30, 5), 40.5)
        # Rung 3 with W = 20: window 3, episodes 0, 1, 2 -> 1 and 2 -> 1.5.
        rep = self.report([("x", [s1, s2]), ("y", [s2, s2])], ["--rungs", "3"])
        self.assertEqual(rep["rows"][0]["window"], 3)
        self.assertAlmostEqual(cells[0].metric(3, 3), 1.5)

    def test_nine_cells_reversed_order(self):
        # Cell i returns i before episode 10, -i from it: every pair flips; halving with
        # eta = 3 from rung 3 (rungs 3, 9, 27) keeps 8, 7, 6 then 8, the final last.
        cells = [("c%d" % i, [[float(i) if e < 10 else -float(i) for e in range(27)]])
                 for i in range(9)]
        rep = self.report(cells, ["--window", "3", "--rungs", "3"])
        row = rep["rows"][0]
        self.assertEqual(row["pairs"], 36)
        self.assertEqual(row["pairs_differ"], 36)
        self.assertAlmostEqual(row["kendall_tau_b"], -1.0)
        self.assertEqual(row["final_rank_of_rung_best"], 9)
        self.assertEqual(row["clear_pairs"], 0)  # one seed: no standard error
        h = row["halving"]
        self.assertEqual(h["survivors"], [3, 1])
        self.assertEqual(h["final_ranks_reaching_end"], [9])
        self.assertIsNone(h["pick_gap_se"])  # one seed: no standard error
        self.assertEqual(h["top_in_first_cut"], 0)
        self.assertEqual(h["top_reaching_end"], 0)
        # 9 cells to 3, 3 to 9, 1 to 27: (27 + 18 + 18) / (9 * 27).
        self.assertAlmostEqual(h["episodes_fraction"], 63 / 243)

    def test_ties_go_to_the_earlier_cell_and_failed_jobs_are_ignored(self):
        same = [1.0] * 30
        # A failed job of cell b with large returns must not count.
        rep = self.report([("a", [same]), ("b", [same])], ["--rungs", "10"],
                          failed=[("b", [100.0] * 30)])
        row = rep["rows"][0]
        self.assertEqual(rep["final_best"], "a")
        self.assertEqual(rep["seeds_per_cell"], [1])
        self.assertEqual(row["pairs_differ"], 0)
        self.assertIsNone(row["kendall_tau_b"])  # both orders constant
        self.assertTrue(row["halving"]["best_reaches_end"])

    def test_halving_refused_below_two_rungs_and_fractions_floor(self):
        a, b = flip_curves(30, 10)
        rep = self.report([("a", [a]), ("b", [b])], ["--fractions", "1/27,1/9,1/2"])
        self.assertEqual([r["rung"] for r in rep["rows"]], [1, 3, 15])
        self.assertIsNotNone(rep["rows"][1]["halving"])
        self.assertIsNone(rep["rows"][2]["halving"])  # 15 · 3 > 30

    def test_pick_gap_in_standard_errors(self):
        # a leads before episode 10, b after; final values per seed a: 1, 3 (mean 2, SE^2 1),
        # b: 4, 6 (mean 5, SE^2 1). Halving from 5 picks a: 3 / sqrt(2) SE below b.
        def curve(early, late):
            return [early if e < 10 else late for e in range(45)]
        rep = self.report([("a", [curve(10.0, 1.0), curve(10.0, 3.0)]),
                           ("b", [curve(0.0, 4.0), curve(0.0, 6.0)])],
                          ["--window", "5", "--rungs", "5,15"])
        first, later = rep["rows"]
        self.assertEqual(first["halving"]["final_rank_of_pick"], 2)
        self.assertAlmostEqual(first["halving"]["pick_gap_se"], 3 / math.sqrt(2))
        self.assertEqual(first["clear_pairs"], 1)  # 2.12 SE > 2
        self.assertEqual(later["halving"]["pick_gap_se"], 0.0)

    def test_kendall_tau_b(self):
        tau = self.mod.kendall_tau_b
        self.assertAlmostEqual(tau([1, 2, 3, 4], [1, 3, 2, 4]), 4 / 6)
        self.assertAlmostEqual(tau([1, 1, 2], [1, 2, 3]), 2 / math.sqrt(6))
        self.assertIsNone(tau([1, 1], [2, 3]))

    def test_table_prints(self):
        a, b = flip_curves(45, 10)
        path = os.path.join(self.tmp.name, "t.db")
        make_db(path, "s", [("a", [a]), ("b", [b])])
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            self.mod.main([path, "--window", "5", "--rungs", "5"])
        text = out.getvalue()
        self.assertIn("sweep s: 2 cells", text)
        self.assertIn("100.0% (1/1)", text)


if __name__ == "__main__":
    here = os.path.dirname(os.path.abspath(__file__))
    default = os.path.join(here, "..", "..", "..", "bench", "adaptive_rank_stability.py")
    SCRIPT = sys.argv.pop(1) if len(sys.argv) > 1 and sys.argv[1].endswith(".py") else default
    unittest.main()
