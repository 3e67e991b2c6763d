"""Tuning methods side by side on one Treasure Hunt grid, scored on a many-seed truth.

bench/bench_adaptive.sh is the entry point; docs/benchmarks.md "Adaptive sweeps against the
peers" describes it.

Arms: truth (the full grid on many seeds, once), plain grid, irace, Optuna TPE, Optuna TPE
with a SuccessiveHalvingPruner, and ours (not available yet). Each arm but the truth runs
R repetitions on seeds of its repetition's own (never the truth's), within a budget of
F × the full grid's jobs, and is scored on the truth: its pick's true mean and rank, the
regret against the truth's best, whether that is within the best's 95% CI half-width, the
episodes it ran and its wall time. Run it with Debian's /usr/bin/python3 (Optuna)."""

import argparse
import importlib.util
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

import arm_grid
import arm_irace
import arm_optuna
import arm_ours
import report
from problem import WINDOW, Problem, rep_seeds
from run_one import JobPool

ARMS = ("grid", "irace", "tpe", "sha", "ours")


def parse_args(argv):
    p = argparse.ArgumentParser(prog="bench_adaptive.sh", description=__doc__.split("\n")[0])
    p.add_argument("--build", default="build", help="build folder (default build)")
    p.add_argument("--reps", type=int, default=10, help="repetitions per arm (default 10)")
    p.add_argument("--budget-fraction", type=float, default=0.2,
                   help="budget per arm and repetition, as a fraction of the full grid's "
                        "jobs at --seeds-truth seeds (default 0.2)")
    p.add_argument("--seeds-truth", type=int, default=100, help="the truth's seeds (100)")
    p.add_argument("--k", type=int, default=5, help="seeds per Optuna trial (default 5)")
    p.add_argument("--irace-instances", type=int, default=100,
                   help="job seeds irace may use as instances (default 100)")
    p.add_argument("--eta", type=int, default=3, help="the pruner's reduction factor (3)")
    p.add_argument("--cuts", type=int, default=2,
                   help="the pruner's rungs before the end: episodes ÷ eta^cuts, …, "
                        "episodes ÷ eta (default 2: 33 and 100 of 300)")
    p.add_argument("--episodes", type=int, default=None, help="episodes per job (300)")
    p.add_argument("--arms", default=",".join(ARMS), help="arms to run (default all: "
                   + ",".join(ARMS) + ")")
    p.add_argument("--quick", action="store_true",
                   help="a small run: 2 repetitions, 20 truth seeds, 100 episodes, k = 2")
    p.add_argument("--work", help="keep the DBs and files here (a rerun reuses the truth's "
                   "DB, the arms start afresh); default a temporary folder, removed")
    p.add_argument("--json", action="store_true", help="one JSON document on stdout")
    p.add_argument("--json-out", help="also write the JSON document to this file")
    p.add_argument("--selftest", action="store_true",
                   help="check the harness's arithmetic (no build, R or Optuna needed)")
    a = p.parse_args(argv)
    if a.quick:
        a.reps, a.seeds_truth, a.k = min(a.reps, 2), min(a.seeds_truth, 20), 2
        a.episodes = a.episodes or 100
    a.arms = [x for x in a.arms.split(",") if x]
    bad = [x for x in a.arms if x not in ARMS]
    if bad or a.reps < 1 or a.seeds_truth < 2 or not 0 < a.budget_fraction <= 1 or a.k < 1:
        p.error(f"bad option (arms {bad}, reps >= 1, seeds-truth >= 2, budget fraction "
                "in (0, 1], k >= 1)")
    return a


def run_arm(arm, a, problem, rep, budget, work, coord, worker):
    """One arm's result on repetition `rep` (a dict with pick, estimate, episodes, wall_s)."""
    seed = 1000 + rep
    if arm == "grid":
        n = max(1, budget // len(problem.cells()))
        return arm_grid.plain_grid_arm(coord, problem, rep_seeds(rep, n), work, rep)
    if arm == "irace":
        return arm_irace.irace_arm(worker, problem, rep_seeds(rep, a.irace_instances), budget,
                                   seed, os.path.join(work, f"irace-rep{rep}"), WINDOW)
    if arm == "ours":
        return arm_ours.ours_arm(coord, problem, rep, budget, work)
    pool = JobPool(worker, 2, WINDOW)
    try:
        if arm == "tpe":
            return arm_optuna.tpe_arm(pool, problem, rep, budget, a.k, seed, time.monotonic)
        return arm_optuna.sha_arm(pool, problem, rep, budget, a.k, seed, a.eta, a.cuts,
                                  time.monotonic)
    finally:
        pool.close()


def run_reps(a, problem, truth, budget, work, coord, worker):
    """Every arm on every repetition: arm → list of scored runs."""
    runs = {arm: [] for arm in a.arms}
    for rep in range(a.reps):
        for arm in a.arms:
            try:
                result = run_arm(arm, a, problem, rep, budget, work, coord, worker)
                runs[arm].append(report.scored(arm, rep, result, truth, problem))
            except arm_ours.NotAvailable as e:
                runs[arm].append(report.unscored(arm, rep, str(e)))
            except Exception as e:  # one arm's failure is reported, the others go on
                runs[arm].append(report.unscored(arm, rep, f"failed: {e}"))
            print(report.progress_line(runs[arm][-1]), file=sys.stderr, flush=True)
    return runs


def missing_peers(arms) -> list:
    """What the chosen arms need that is not installed (irace in R, Optuna here)."""
    missing = []
    if "irace" in arms:
        ok = shutil.which("Rscript") and subprocess.run(
            ["Rscript", "-e", "suppressMessages(library(irace))"], capture_output=True
        ).returncode == 0
        if not ok:
            missing.append("irace (R package; apt-get install --no-install-recommends "
                           "r-cran-irace)")
    if ("tpe" in arms or "sha" in arms) and importlib.util.find_spec("optuna") is None:
        missing.append(f"optuna for {sys.executable} (apt-get install "
                       "--no-install-recommends python3-optuna; run with /usr/bin/python3)")
    return missing


def main(argv):
    a = parse_args(argv)
    if a.selftest:
        import scoring_test
        return scoring_test.main()
    coord = os.path.join(a.build, "coordinator", "dpw-coordinator")
    worker = os.path.join(a.build, "worker", "dpw-worker")
    for b in (coord, worker):
        if not os.access(b, os.X_OK):
            print(f"error: {b} not built", file=sys.stderr)
            return 2
    missing = missing_peers(a.arms)
    if missing:
        for m in missing:
            print(f"error: not installed: {m}; or leave its arm out with --arms",
                  file=sys.stderr)
        return 2
    problem = Problem(episodes=a.episodes) if a.episodes else Problem()
    work = a.work or tempfile.mkdtemp(prefix="dpw-bench-adaptive-")
    os.makedirs(work, exist_ok=True)
    try:
        truth, truth_run = arm_grid.truth_arm(coord, problem, a.seeds_truth, work)
        budget = round(a.budget_fraction * truth_run["jobs"])
        print(f"truth: {truth_run['jobs']} jobs in {truth_run['wall_s']:.1f} s; budget "
              f"{budget} jobs per arm and repetition", file=sys.stderr, flush=True)
        runs = run_reps(a, problem, truth, budget, work, coord, worker)
    finally:
        if not a.work:
            shutil.rmtree(work, ignore_errors=True)
    doc = report.document(a, problem, truth, truth_run, budget, runs)
    if a.json_out:
        with open(a.json_out, "w") as f:
            json.dump(doc, f, indent=1)
    if a.json:
        json.dump(doc, sys.stdout, indent=1)
        print()
    else:
        print(report.text(doc))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
