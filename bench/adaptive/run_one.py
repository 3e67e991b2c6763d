"""Jobs through `dpw-worker run-one` (docs/run-one.md) for the Python arms: one process
per job, its CSV curve read from stdout, its value the mean train return of its last
WINDOW episodes; several jobs at once on a small thread pool (each thread waits on its
process)."""

import concurrent.futures
import subprocess

from scoring import mean_of_last


class RunOneError(RuntimeError):
    """run-one exited non-zero or printed no curve."""


def train_returns(csv_text: str) -> list:
    """The train_return column of a run-one CSV curve (header line first)."""
    lines = csv_text.strip().splitlines()
    if not lines or not lines[0].startswith("episode,train_return"):
        raise RunOneError(f"not a run-one curve: {csv_text[:80]!r}")
    return [float(line.split(",")[1]) for line in lines[1:]]


def run_job(worker: str, args: list, seed: int) -> list:
    """Runs one job (`worker run-one ARGS --seed SEED -q`) and returns its train returns."""
    cmd = [worker, "run-one", *args, "--seed", str(seed), "-q"]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RunOneError(f"{' '.join(cmd)} exited {r.returncode}: {r.stderr.strip()}")
    return train_returns(r.stdout)


class JobPool:
    """Runs jobs `parallel` at a time and counts the episodes they ran."""

    def __init__(self, worker: str, parallel: int, window: int):
        self.worker = worker
        self.window = window
        self.episodes = 0
        self.jobs = 0
        self._pool = concurrent.futures.ThreadPoolExecutor(max_workers=parallel)

    def values(self, args: list, seeds: list) -> list:
        """The value (mean of the last `window` train returns) of the job ARGS on each seed,
        in the seeds' order."""
        curves = list(self._pool.map(lambda s: run_job(self.worker, args, s), seeds))
        for c in curves:
            self.episodes += len(c)
            self.jobs += 1
        return [mean_of_last(c, self.window) for c in curves]

    def close(self):
        """Waits for running jobs and stops the threads."""
        self._pool.shutdown(wait=True)
