"""The arms that run whole grids with our coordinator: the truth (every cell on many seeds)
and the plain grid (every cell on budget ÷ cells seeds, pick = best mean). Each is one
`dpw-coordinator sweep SPEC --db DB --local-workers 2 -q`, then `results --format json`."""

import json
import os
import subprocess
import time

from scoring import Truth


def run_grid(coord: str, problem, name: str, seeds: list, work: str, fresh: bool,
             local_workers: int = 2) -> dict:
    """Runs the grid over `seeds` as sweep `name` into WORK/NAME.db (a new DB when `fresh`;
    else jobs already done there are not run again) and returns {"cells": cell → (mean, ci95, stddev, seeds),
    "wall_s", "jobs"}; RuntimeError when a command fails or a cell misses a seed."""
    spec = os.path.join(work, name + ".toml")
    db = os.path.join(work, name + ".db")
    if fresh:
        for suffix in ("", "-wal", "-shm"):
            if os.path.exists(db + suffix):
                os.remove(db + suffix)
    with open(spec, "w") as f:
        f.write(problem.spec_text(name, seeds))
    t0 = time.monotonic()
    _run([coord, "sweep", spec, "--db", db, "--local-workers", str(local_workers), "-q"])
    wall = time.monotonic() - t0
    doc = json.loads(_run([coord, "results", "--db", db, "--sweep", name, "--format", "json"]))
    cells = {}
    for row in doc["cells"]:
        cell = problem.cell_of(row)
        if row["seeds_done"] != len(seeds):
            raise RuntimeError(f"{name}: {problem.label(cell)} has {row['seeds_done']} of "
                               f"{len(seeds)} seeds done")
        cells[cell] = (row["final_mean"], row["final_ci95"], row["final_stddev"],
                       row["seeds_done"])
    if len(cells) != len(problem.cells()):
        raise RuntimeError(f"{name}: {len(cells)} cells in the results, "
                           f"{len(problem.cells())} in the grid")
    return {"cells": cells, "wall_s": wall, "jobs": len(cells) * len(seeds)}


def truth_arm(coord: str, problem, seeds_truth: int, work: str) -> tuple:
    """The truth: the grid on seeds 0 .. seeds_truth - 1 (a DB left in `work` by an earlier
    run is reused: only its missing jobs run, and the wall time is this run's). Returns
    (Truth, run dict)."""
    run = run_grid(coord, problem, f"{problem.name}-truth", list(range(seeds_truth)), work,
                   fresh=False)
    return Truth(run["cells"]), run


def plain_grid_arm(coord: str, problem, seeds: list, work: str, rep: int) -> dict:
    """The plain grid on `seeds`, pick = the cell with the best mean (equal means: the
    first cell). Returns the arm's result: pick, estimate, episodes, wall_s."""
    run = run_grid(coord, problem, f"{problem.name}-grid-rep{rep}", seeds, work, fresh=True)
    pick = Truth(run["cells"]).best()
    return {"pick": pick, "estimate": run["cells"][pick][0],
            "episodes": run["jobs"] * problem.episodes, "wall_s": run["wall_s"],
            "detail": {"seeds_per_cell": len(seeds), "jobs": run["jobs"]}}


def _run(cmd: list) -> str:
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} exited {r.returncode}: {r.stderr.strip()}")
    return r.stdout
