"""The harness's arithmetic (bench/bench_adaptive.sh): a truth over cells and how a pick
scores against it, and the medians and counts of the per-arm tables. Pure functions of
their inputs, Python 3 standard library only (scoring_test.py checks them on synthetic
truths)."""

import math
import statistics


class Truth:
    """The reference answer: each cell's mean and 95% CI half-width over many seeds.

    cells: dict cell → (mean, ci95, stddev, seeds); a cell is any hashable label (the
    harness uses the tuple of grid value indices). Higher means are better."""

    def __init__(self, cells: dict):
        if not cells:
            raise ValueError("a truth needs at least one cell")
        for cell, (mean, ci95, _sd, _n) in cells.items():
            if not math.isfinite(mean):
                raise ValueError(f"cell {cell!r}: mean {mean} is not finite")
            if ci95 is not None and not ci95 >= 0:
                raise ValueError(f"cell {cell!r}: CI half-width {ci95} is not >= 0")
        self.cells = dict(cells)
        # Best first; equal means in the cells' own order (stable sort over sorted labels).
        self.order = sorted(sorted(self.cells), key=lambda c: -self.cells[c][0])

    def mean(self, cell) -> float:
        """The cell's mean; KeyError for a cell the truth does not have."""
        return self.cells[cell][0]

    def best(self):
        """The cell with the highest mean (equal means: the lowest label)."""
        return self.order[0]

    def best_ci95(self) -> float:
        """The best cell's 95% CI half-width (0 when it has none, e.g. one seed)."""
        ci = self.cells[self.best()][1]
        return ci if ci is not None else 0.0

    def top(self, k: int) -> list:
        """The k best cells, best first."""
        return self.order[:k]

    def rank(self, cell) -> int:
        """1 + the number of cells with a strictly higher mean: cells tied with the best
        all rank 1."""
        m = self.mean(cell)
        return 1 + sum(1 for c in self.cells if self.cells[c][0] > m)

    def regret(self, cell) -> float:
        """The best mean minus the cell's mean (>= 0)."""
        return self.mean(self.best()) - self.mean(cell)

    def within_best_ci(self, cell) -> bool:
        """Whether the cell's regret is at most the best cell's 95% CI half-width."""
        return self.regret(cell) <= self.best_ci95()

    def near_best(self, width: float) -> list:
        """The cells whose regret is at most `width`, best first."""
        return [c for c in self.order if self.regret(c) <= width]


def score_pick(truth: Truth, cell) -> dict:
    """How a pick does on the truth: its true mean, rank, regret and whether it is within
    the best's CI half-width; a pick of None (the arm gave none) scores None everywhere."""
    if cell is None:
        return {"truth_mean": None, "rank": None, "regret": None, "within_ci": None}
    return {"truth_mean": truth.mean(cell), "rank": truth.rank(cell),
            "regret": truth.regret(cell), "within_ci": truth.within_best_ci(cell)}


def median_or_none(values) -> float:
    """The median of the values that are not None; None when none is left."""
    kept = [v for v in values if v is not None]
    return statistics.median(kept) if kept else None


def summarise(runs: list) -> dict:
    """One arm's row of the summary table over its repetitions' scored runs (dicts with
    rank, regret, within_ci, episodes, wall_s): medians, and counts of picks that are the
    best (rank 1), in the top 3 and within the best's CI, out of the runs that gave a pick."""
    picked = [r for r in runs if r.get("rank") is not None]
    return {
        "reps": len(runs),
        "picked": len(picked),
        "median_regret": median_or_none(r.get("regret") for r in runs),
        "median_rank": median_or_none(r.get("rank") for r in runs),
        "best": sum(1 for r in picked if r["rank"] == 1),
        "top3": sum(1 for r in picked if r["rank"] <= 3),
        "within_ci": sum(1 for r in picked if r["within_ci"]),
        "median_episodes": median_or_none(r.get("episodes") for r in runs),
        "median_wall_s": median_or_none(r.get("wall_s") for r in runs),
    }


def mean_of_last(values: list, window: int) -> float:
    """The mean of the last min(window, len(values)) values: a job's final return, as
    `results --last W` computes it (docs/analysis.md)."""
    if not values:
        raise ValueError("no episode")
    tail = values[-window:]
    return sum(tail) / len(tail)
