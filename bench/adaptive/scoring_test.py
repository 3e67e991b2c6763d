"""Unit test of the harness's arithmetic on synthetic truths (no build, R or Optuna):
rank, regret, the CI check, the summary's medians and counts, a job's value, the
problem's cells and seeds. Run: python3 bench/adaptive/scoring_test.py (ctest:
bench_adaptive_selftest), or bench/bench_adaptive.sh --selftest."""

import os
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from arm_irace import parameters_text  # noqa: E402
from arm_optuna import halving_rungs  # noqa: E402
from problem import REP_SEED_BASE, REP_SEED_STRIDE, Problem, rep_seeds  # noqa: E402
from run_one import RunOneError, train_returns  # noqa: E402
from scoring import Truth, mean_of_last, score_pick, summarise  # noqa: E402

# Five cells: "a" best (10 ± 1.5), "b" 0.5 below (inside a's CI), "c" tied with "b",
# "d" 2 below (outside), "e" far below, without a CI (one seed).
SYNTH = {"a": (10.0, 1.5, 4.0, 100), "b": (9.5, 1.0, 4.0, 100), "c": (9.5, 1.2, 4.0, 100),
         "d": (8.0, 1.0, 4.0, 100), "e": (-3.0, None, 0.0, 1)}


class TruthTest(unittest.TestCase):
    def setUp(self):
        self.t = Truth(SYNTH)

    def test_best_and_top(self):
        self.assertEqual(self.t.best(), "a")
        self.assertEqual(self.t.top(3), ["a", "b", "c"])  # b, c tied: label order
        self.assertEqual(self.t.best_ci95(), 1.5)

    def test_rank_counts_strictly_better_cells(self):
        self.assertEqual([self.t.rank(c) for c in "abcde"], [1, 2, 2, 4, 5])

    def test_regret_and_ci(self):
        self.assertEqual(self.t.regret("a"), 0.0)
        self.assertEqual(self.t.regret("d"), 2.0)
        self.assertEqual([self.t.within_best_ci(c) for c in "abcde"],
                         [True, True, True, False, False])
        # On the edge: a regret equal to the half-width is within.
        edge = Truth({"x": (1.0, 0.5, 1.0, 10), "y": (0.5, 0.1, 1.0, 10)})
        self.assertTrue(edge.within_best_ci("y"))

    def test_tied_best_ranks_one_and_no_regret(self):
        t = Truth({(0, 1): (5.0, 1.0, 2.0, 9), (0, 0): (5.0, 1.0, 2.0, 9)})
        self.assertEqual(t.best(), (0, 0))
        self.assertEqual((t.rank((0, 1)), t.regret((0, 1))), (1, 0.0))

    def test_best_without_ci_counts_only_exact(self):
        t = Truth({"x": (1.0, None, 0.0, 1), "y": (0.999, None, 0.0, 1)})
        self.assertEqual(t.best_ci95(), 0.0)
        self.assertFalse(t.within_best_ci("y"))
        self.assertTrue(t.within_best_ci("x"))

    def test_near_best(self):
        self.assertEqual(self.t.near_best(0.5), ["a", "b", "c"])
        self.assertEqual(self.t.near_best(0.0), ["a"])

    def test_bad_truths(self):
        self.assertRaises(ValueError, Truth, {})
        self.assertRaises(ValueError, Truth, {"x": (float("nan"), 1.0, 1.0, 2)})
        self.assertRaises(ValueError, Truth, {"x": (1.0, -1.0, 1.0, 2)})
        self.assertRaises(KeyError, self.t.rank, "zz")

    def test_score_pick(self):
        self.assertEqual(score_pick(self.t, "d"),
                         {"truth_mean": 8.0, "rank": 4, "regret": 2.0, "within_ci": False})
        self.assertEqual(score_pick(self.t, None)["rank"], None)


class SummaryTest(unittest.TestCase):
    def test_medians_and_counts(self):
        t = Truth(SYNTH)
        runs = []
        for pick, episodes, wall in (("a", 100, 1.0), ("b", 300, 3.0), ("d", 200, 2.0),
                                     ("e", 400, 5.0)):
            runs.append({**score_pick(t, pick), "episodes": episodes, "wall_s": wall})
        runs.append({**score_pick(t, None), "episodes": None, "wall_s": None})
        s = summarise(runs)
        self.assertEqual((s["reps"], s["picked"]), (5, 4))
        self.assertEqual(s["median_regret"], (0.5 + 2.0) / 2)  # 0, 0.5, 2, 13
        self.assertEqual(s["median_rank"], 3)  # 1, 2, 4, 5
        self.assertEqual((s["best"], s["top3"], s["within_ci"]), (1, 2, 2))
        self.assertEqual((s["median_episodes"], s["median_wall_s"]), (250, 2.5))

    def test_no_pick_at_all(self):
        s = summarise([{"rank": None, "regret": None, "within_ci": None}])
        self.assertEqual((s["picked"], s["median_regret"], s["best"]), (0, None, 0))


class JobValueTest(unittest.TestCase):
    def test_mean_of_last(self):
        self.assertEqual(mean_of_last(list(range(30)), 20), sum(range(10, 30)) / 20)
        self.assertEqual(mean_of_last([4.0, 6.0], 20), 5.0)  # fewer episodes: all of them
        self.assertRaises(ValueError, mean_of_last, [], 20)

    def test_train_returns(self):
        csv = ("episode,train_return,test_return,steps,n_states,n_actions\n"
               "0,875,,126,5,30\n1,-3.5,,1,1,1\n")
        self.assertEqual(train_returns(csv), [875.0, -3.5])
        self.assertRaises(RunOneError, train_returns, "error: --seed\n")


class ProblemTest(unittest.TestCase):
    def test_cells_and_lookup(self):
        p = Problem()
        cells = p.cells()
        self.assertEqual(len(cells), 64)
        self.assertEqual(cells[1], (0, 0, 0, 1))  # row-major: the last key fastest
        row = {"lambda": 0.3333333333333333, "lambda_action": 0.5, "C": 2, "init": 5,
               "alpha": 0.15}
        self.assertEqual(p.cell_of(row), (1, 3, 1, 1))
        self.assertEqual(p.cell_of({"lambda": "0.25", "lambda_action": "0.4", "C": "1.0",
                                    "init": "1"}), (0, 2, 0, 0))
        self.assertRaises(ValueError, p.cell_of, {**row, "init": 3})
        self.assertRaises(ValueError, p.cell_of, {"lambda": 0.25})

    def test_spec_and_args(self):
        p = Problem()
        spec = p.spec_text("x", [7, 8])
        self.assertIn("seeds = [7, 8]", spec)
        self.assertIn("lambda_action = [0.25, 0.3333333333333333, 0.4, 0.5]", spec)
        self.assertEqual(p.cell_args((1, 0, 1, 1)),
                         ["--lambda", "0.3333333333333333", "--lambda-action", "0.25",
                          "--C", "2.0", "--init", "5"])
        self.assertEqual(p.run_one_args(33)[:4], ["--task", "treasure_hunt", "--episodes", "33"])

    def test_rep_seeds_disjoint(self):
        self.assertEqual(rep_seeds(0, 3), [REP_SEED_BASE, REP_SEED_BASE + 1, REP_SEED_BASE + 2])
        self.assertEqual(rep_seeds(2, 2, 5)[0], REP_SEED_BASE + 2 * REP_SEED_STRIDE + 5)
        self.assertFalse(set(rep_seeds(0, 1000)) & set(rep_seeds(1, 1000)))
        self.assertRaises(ValueError, rep_seeds, 0, REP_SEED_STRIDE + 1)

    def test_halving_rungs(self):
        self.assertEqual(halving_rungs(300, 3, 2), [33, 100, 300])
        self.assertEqual(halving_rungs(100, 2, 1), [50, 100])
        self.assertRaises(ValueError, halving_rungs, 5, 3, 2)  # 0, 1, 5

    def test_irace_parameters(self):
        text = parameters_text(Problem(grid=(("init", (5, 1)), ("variant", ("hole", "noise")))))
        self.assertEqual(text, 'init "--init=" o (1, 5)\n'
                               "variant \"--variant=\" c ('hole', 'noise')\n")


class ReportTest(unittest.TestCase):
    def test_document_and_text(self):
        import argparse
        import report
        p = Problem(grid=(("init", (1, 5)), ("C", (1.0, 2.0))))
        truth = Truth({(0, 0): (10.0, 2.0, 8.0, 100), (0, 1): (9.0, 2.0, 8.0, 100),
                       (1, 0): (4.0, 2.0, 8.0, 100), (1, 1): (11.0, 1.0, 4.0, 100)})
        result = {"pick": (0, 0), "estimate": 12.0, "episodes": 600, "wall_s": 1.5}
        runs = {"grid": [report.scored("grid", 0, result, truth, p)],
                "ours": [report.unscored("ours", 0, "not available yet")]}
        a = argparse.Namespace(reps=1, budget_fraction=0.2, seeds_truth=100, k=5, eta=3,
                               cuts=2, irace_instances=100, arms=["grid", "ours"])
        doc = report.document(a, p, truth, {"jobs": 400, "wall_s": 3.0}, 80, runs)
        g = doc["arms"]["grid"]["runs"][0]
        self.assertEqual((g["rank"], g["regret"], g["within_ci"]), (2, 1.0, True))
        self.assertEqual(g["jobs_equivalent"], 2.0)
        self.assertEqual(doc["truth"]["best"]["label"], "init=5 C=2")
        self.assertEqual(doc["truth"]["cells_within_best_ci"], 2)  # 11 and 10 (gap 1 <= 1)
        self.assertEqual(doc["truth"]["top"][1]["gap_per_job_sd"], 0.25)
        self.assertEqual(doc["arms"]["ours"]["summary"]["picked"], 0)
        text = report.text(doc)
        self.assertIn("not available yet", text)
        self.assertIn("init=1 C=1", text)


def main() -> int:
    """Runs the tests; 0 when all pass."""
    prog = unittest.main(module=__name__, argv=[sys.argv[0]], exit=False)
    return 0 if prog.result.wasSuccessful() else 1


if __name__ == "__main__":
    sys.exit(main())
