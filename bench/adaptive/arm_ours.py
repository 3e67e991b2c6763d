"""The slot for our own adaptive sweep (issue 21): not available yet.

Only the pure decision core exists (coordinator/adaptive/, docs/adaptive.md §6 "Not built
yet"): no spec key turns racing or halving on, so there is nothing to run. When the
`[adaptive.racing]` / `[adaptive.halving]` spec section and the scheduler's part are
wired, fill `ours_arm` in like arm_grid.plain_grid_arm:

  1. write the spec with problem.spec_text(name, seeds) plus the adaptive section
     (e.g. racing with max_seeds = budget ÷ cells × a factor, so that the jobs actually
     run stay within the budget), over rep_seeds(rep, max_seeds);
  2. run `dpw-coordinator sweep SPEC --db DB --local-workers 2 -q`;
  3. pick = the best surviving cell by mean (from `results --format json`, once it marks
     eliminated cells), episodes = the episodes actually run (the sum of the done jobs'
     curve lengths, e.g. from `export` or `status`), wall_s = the sweep's wall time;
  4. return the same dict as the other arms: pick, estimate, episodes, wall_s, detail.

Until then the harness lists the arm with "not available yet" and scores nothing."""

NOT_AVAILABLE = ("not available yet: our adaptive sweep is not wired into the coordinator "
                 "(docs/adaptive.md §6)")


class NotAvailable(Exception):
    """The arm cannot run in this build."""


def ours_arm(coord: str, problem, rep: int, budget_jobs: int, work: str) -> dict:
    """Our adaptive sweep on repetition `rep`'s seeds within `budget_jobs` jobs; raises
    NotAvailable (nothing to run yet)."""
    raise NotAvailable(NOT_AVAILABLE)
