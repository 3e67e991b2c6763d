"""The irace arm (irace 3.5, Debian's r-cran-irace): one race over the grid with
`irace_runner.sh` (a run-one job per experiment) as its target runner, job seeds as its
instances, maxExperiments = the budget in jobs, parallel = 2, deterministic (a job is a
function of its seed). The grid's keys are ordinal parameters with the grid's values
(categorical for a key whose values are not numbers). The pick is irace's best elite."""

import os
import shutil
import subprocess
import time

HERE = os.path.dirname(os.path.abspath(__file__))


def parameters_text(problem) -> str:
    """irace's parameter file: NAME "--name=" o|c (values...)."""
    lines = []
    for key, values in problem.grid:
        numeric = all(isinstance(v, (int, float)) for v in values)
        kind = "o" if numeric else "c"
        vals = sorted(values) if numeric else values
        opt = "--" + key.replace("_", "-") + "="
        lines.append(f'{key} "{opt}" {kind} ({", ".join(repr(v) for v in vals)})')
    return "\n".join(lines) + "\n"


def scenario_text(d: str, budget_jobs: int, seed: int, parallel: int) -> str:
    """irace's scenario file for a race in folder `d`."""
    return "\n".join([
        f'targetRunner = "{os.path.join(HERE, "irace_runner.sh")}"',
        f'trainInstancesDir = "{os.path.join(d, "instances")}"',
        f'trainInstancesFile = "{os.path.join(d, "instances.txt")}"',
        f'execDir = "{d}"', f'logFile = "{os.path.join(d, "irace.Rdata")}"',
        f"maxExperiments = {budget_jobs}", f"parallel = {parallel}",
        "deterministic = 1", f"seed = {seed}", ""])


def irace_arm(worker: str, problem, seeds: list, budget_jobs: int, seed: int, d: str,
              window: int, parallel: int = 2) -> dict:
    """Runs irace in folder `d` (made here) with `seeds` as its instances; returns the arm's
    result (pick, episodes = the episodes of the jobs the runner ran, wall_s). An earlier
    race's files in `d` are removed first."""
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(os.path.join(d, "instances"), exist_ok=True)
    for s in seeds:
        open(os.path.join(d, "instances", str(s)), "w").close()
    files = {"instances.txt": "".join(f"{s}\n" for s in seeds),
             "parameters.txt": parameters_text(problem),
             "scenario.txt": scenario_text(d, budget_jobs, seed, parallel)}
    for name, text in files.items():
        with open(os.path.join(d, name), "w") as f:
            f.write(text)
    log = os.path.join(d, "jobs.log")
    env = dict(os.environ, DPW_WORKER=os.path.abspath(worker), DPW_IRACE_LOG=log,
               DPW_WINDOW=str(window), DPW_RUN_ONE_ARGS=" ".join(problem.run_one_args()))
    out = os.path.join(d, "best.txt")
    t0 = time.monotonic()
    with open(os.path.join(d, "irace.out"), "w") as o:
        r = subprocess.run(["Rscript", os.path.join(HERE, "irace_arm.R"),
                            os.path.join(d, "scenario.txt"), os.path.join(d, "parameters.txt"),
                            out], stdout=o, stderr=subprocess.STDOUT, env=env)
    wall = time.monotonic() - t0
    if r.returncode != 0:
        raise RuntimeError(f"irace exited {r.returncode}: see {os.path.join(d, 'irace.out')}")
    with open(out) as f:
        best = dict(line.strip().split("=", 1) for line in f if "=" in line)
    with open(log) as f:
        jobs = [line.split() for line in f if line.strip()]
    pick = problem.cell_of(best)
    cells = [_cell_of_switches(problem, j[3:]) for j in jobs]
    on_pick = [float(j[2]) for j, c in zip(jobs, cells) if c == pick]
    return {"pick": pick, "estimate": sum(on_pick) / len(on_pick) if on_pick else None,
            "episodes": sum(int(j[1]) for j in jobs), "wall_s": wall,
            "detail": {"experiments": int(best["experiments"]), "jobs_run": len(jobs),
                       "instances": len(seeds), "distinct_cells": len(set(cells)),
                       "jobs_on_pick": len(on_pick)}}


def _cell_of_switches(problem, switches: list):
    """The cell of a runner log line's switches (--lambda-action=0.25 ...)."""
    params = {}
    for s in switches:
        key, _, value = s[2:].partition("=")
        params[key.replace("-", "_")] = value
    return problem.cell_of(params)
