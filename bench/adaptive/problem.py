"""The tuning problem of bench/bench_adaptive.sh: one Treasure Hunt variant, a grid of
learner parameters (the cells), the fixed parameters, and the seeds each arm and
repetition uses. Pure: it writes spec text and command lines, it runs nothing."""

import itertools
import json

# The default problem: Treasure Hunt with the hole, λ × λ' × C × init = 4 × 4 × 2 × 2 = 64
# cells of 300 episodes (docs/benchmarks.md "Adaptive sweeps against the peers" says how
# close its top cells are).
DEFAULT_GRID = (
    ("lambda", (0.25, 0.3333333333333333, 0.4, 0.5)),
    ("lambda_action", (0.25, 0.3333333333333333, 0.4, 0.5)),
    ("C", (1.0, 2.0)),
    ("init", (1, 5)),
)
DEFAULT_FIXED = (("variant", "hole"), ("alpha", 0.15), ("gamma", 0.85))
DEFAULT_EPISODES = 300
# A job's value: the mean train return of its last WINDOW episodes (`results --last 20`).
WINDOW = 20
# Seeds: the truth's are 0 .. S-1; repetition r of every arm draws from
# REP_SEED_BASE + r * REP_SEED_STRIDE onwards, so no arm sees a truth seed and no two
# repetitions share one (the arms of one repetition share theirs: common random numbers).
REP_SEED_BASE = 1_000_000
REP_SEED_STRIDE = 100_000


class Problem:
    """A grid over one task's parameters with fixed ones and an episode count."""

    def __init__(self, grid=DEFAULT_GRID, fixed=DEFAULT_FIXED, episodes=DEFAULT_EPISODES,
                 task="treasure_hunt", name="adaptive-peers"):
        self.grid = tuple((k, tuple(v)) for k, v in grid)
        self.fixed = tuple(fixed)
        self.episodes = episodes
        self.task = task
        self.name = name

    def keys(self) -> list:
        """The grid's keys, in the spec's order."""
        return [k for k, _ in self.grid]

    def cells(self) -> list:
        """Every cell as a tuple of value indices, row-major (the spec's expansion order)."""
        return list(itertools.product(*(range(len(v)) for _, v in self.grid)))

    def values(self, cell) -> dict:
        """The cell's parameter values, key → value."""
        return {k: v[i] for (k, v), i in zip(self.grid, cell)}

    def label(self, cell) -> str:
        """A short text of the cell: `lambda=0.5 lambda_action=0.25 C=1 init=5`."""
        return " ".join(f"{k}={_short(v)}" for k, v in self.values(cell).items())

    def cell_of(self, params: dict):
        """The cell whose grid values `params` holds (numbers compared to 1e-9, other values
        as text); ValueError when a key is missing or a value is not one of the grid's."""
        idx = []
        for key, vals in self.grid:
            if key not in params:
                raise ValueError(f"no value for grid key {key}")
            idx.append(_index_of(key, vals, params[key]))
        return tuple(idx)

    def spec_text(self, name: str, seeds: list) -> str:
        """The sweep spec of the whole grid over `seeds` (a list of seed numbers)."""
        lines = [f"name = {json.dumps(name)}", f"task = {json.dumps(self.task)}",
                 f"seeds = {json.dumps(list(seeds))}", f"episodes = {self.episodes}",
                 "", "[params]"]
        lines += [f"{k} = {json.dumps(v)}" for k, v in self.fixed]
        lines += ["", "[grid]"]
        lines += [f"{k} = {json.dumps(list(v))}" for k, v in self.grid]
        return "\n".join(lines) + "\n"

    def run_one_args(self, episodes=None) -> list:
        """run-one's options for the task, the fixed parameters and the episodes (no seed,
        no grid value)."""
        args = ["--task", self.task, "--episodes", str(episodes or self.episodes)]
        for k, v in self.fixed:
            args += [_option(k), str(v)]
        return args

    def cell_args(self, cell) -> list:
        """run-one's options for the cell's grid values."""
        out = []
        for k, v in self.values(cell).items():
            out += [_option(k), repr(v) if isinstance(v, float) else str(v)]
        return out


def rep_seeds(rep: int, count: int, offset: int = 0) -> list:
    """`count` seeds of repetition `rep` (0 first) from its `offset`-th on; ValueError when
    they would run into the next repetition's."""
    if offset + count > REP_SEED_STRIDE:
        raise ValueError(f"repetition {rep}: {offset + count} seeds exceed {REP_SEED_STRIDE}")
    base = REP_SEED_BASE + rep * REP_SEED_STRIDE + offset
    return list(range(base, base + count))


def _option(key: str) -> str:
    return "--" + key.replace("_", "-")


def _short(v) -> str:
    return f"{v:.4g}" if isinstance(v, float) else str(v)


def _index_of(key, vals, value) -> int:
    for i, v in enumerate(vals):
        if isinstance(v, (int, float)) and not isinstance(v, bool):
            try:
                if abs(float(value) - v) <= 1e-9:
                    return i
            except (TypeError, ValueError):
                continue
        elif str(value) == str(v):
            return i
    raise ValueError(f"{key} = {value!r} is not one of the grid's values {list(vals)}")
