#!/usr/bin/env python3
"""How often the order of a sweep's cells at an early episode differs from their final order.

The honest limits of successive halving (issue 21, docs/adaptive.md "Halving's limits"):
reads each done job's training curve from a results DB, groups the jobs into cells (the
`cell` column of sweep_jobs) and, for each rung (an episode count), compares the cells'
order at the rung with their final order:

  metric at rung R   mean over the cell's seeds of the mean train_return over episodes
                     [R - w, R), w = min(W, R) (episode 0 first);
  final metric       the same over the last W episodes of the full run.

Per rung it reports
  (a) the fraction of cell pairs whose order at the rung differs from their final order
      (orders with halving's tie rule: equal metrics to the earlier cell), and the same
      among the pairs whose final metrics differ clearly (by more than 2 standard errors
      of the difference over seeds);
  (b) Kendall's tau-b between the rung's and the final metrics;
  (c) successive halving with eta from that rung, as the core does it
      (coordinator/adaptive/halving.h: rungs r, r*eta, ... below the episodes, then the
      episodes; at each rung but the last the top ceil(n/eta) go on; one window
      min(W, r) at every rung): whether the final best survives the first cut and reaches
      the end, and the final rank of the cell it would pick (the best by the final metric
      among those that reach the end) with its final gap to the best in standard errors;
  (d) the same for the final top K (K = 3): how many survive the first cut and how many
      reach the end.

Python 3 standard library only.
"""

import argparse
import json
import math
import sqlite3
import statistics
import sys
from fractions import Fraction

DEFAULT_FRACTIONS = "1/27,1/9,1/3"

EPILOG = """columns of the table:
  rung          the rung in episodes (its fraction of the episodes)
  w             the window at the rung, min(W, rung)
  pairs differ  cell pairs ordered differently at the rung than at the end
  clear pairs differ
                the same among the pairs whose final metrics differ by > 2 SE
  tau-b         Kendall's tau-b, metrics at the rung against final metrics
  rung best     final rank of the cell that is best at the rung
  best@cut      halving from the rung keeps the final best after its first cut
  best@end      ... to the end (else the rung that drops it)
  pick          final rank of the best cell reaching the end (its final gap
                below the final best, in standard errors over seeds)
  topK@cut      cells of the final top K kept after the first cut
  top@end       ... reaching the end
  survivors     cells alive after each of halving's rungs
  cost          episodes halving runs over those of the full sweep"""


class Cell:
    """One cell: its index in the expansion, its label and each seed's return prefix sums."""

    def __init__(self, index, label):
        self.index = index
        self.label = label
        self.prefix = []  # per job: prefix sums of train_return, prefix[k] = sum of [0, k)

    def window_means(self, end, window):
        """Per seed: the mean train_return over episodes [end - window, end)."""
        return [(p[end] - p[end - window]) / window for p in self.prefix]

    def metric(self, end, window):
        """The mean over seeds of window_means(end, window)."""
        means = self.window_means(end, window)
        return sum(means) / len(means)


def load_cells(db_path, sweep):
    """Returns (cells by index, episodes) of the done jobs of `sweep` in `db_path`."""
    con = sqlite3.connect("file:%s?mode=ro" % db_path, uri=True)
    try:
        rows = con.execute(
            "SELECT sj.cell, sj.position, j.key FROM sweep_jobs AS sj JOIN jobs AS j "
            "ON j.id = sj.job_id WHERE sj.sweep = ? AND j.state = 'done' "
            "ORDER BY sj.position", (sweep,)).fetchall()
        if not rows:
            raise SystemExit("no done job in sweep %r of %s" % (sweep, db_path))
        # Cell index: order of the cell's first position in the expansion (the core's index).
        first = {}
        for cell, position, _ in rows:
            first.setdefault(cell, position)
        order = sorted(first, key=lambda c: first[c])
        cells = {label: Cell(i, label) for i, label in enumerate(order)}
        lengths = set()
        cur = con.execute(
            "SELECT sj.cell, r.job, r.episode, r.train_return FROM sweep_jobs AS sj "
            "JOIN jobs AS j ON j.id = sj.job_id JOIN curve_rows AS r ON r.job = j.key "
            "WHERE sj.sweep = ? AND j.state = 'done' ORDER BY sj.position, r.episode",
            (sweep,))
        job, prefix = None, None
        for cell, key, episode, ret in cur:
            if key != job:
                if prefix is not None:
                    lengths.add(len(prefix) - 1)
                job, prefix = key, [0.0]
                cells[cell].prefix.append(prefix)
            if episode != len(prefix) - 1:
                raise SystemExit("job key %d: episode %d out of sequence" % (key, episode))
            prefix.append(prefix[-1] + ret)
        if prefix is not None:
            lengths.add(len(prefix) - 1)
    finally:
        con.close()
    n_jobs = sum(len(c.prefix) for c in cells.values())
    if n_jobs != len(rows):
        raise SystemExit("%d done jobs have no curve rows" % (len(rows) - n_jobs))
    if len(lengths) != 1:
        raise SystemExit("done jobs have curves of different lengths: %s" % sorted(lengths))
    return sorted(cells.values(), key=lambda c: c.index), lengths.pop()


def strict_ranks(values):
    """Rank (1 = best) of each position: highest first, equal values to the lower position."""
    order = sorted(range(len(values)), key=lambda i: (-values[i], i))
    ranks = [0] * len(values)
    for k, i in enumerate(order):
        ranks[i] = k + 1
    return ranks


def kendall_tau_b(x, y):
    """Kendall's tau-b of two equal-length sequences (None when either is constant)."""
    concordant = discordant = ties_x = ties_y = 0
    n = len(x)
    for i in range(n):
        for j in range(i + 1, n):
            dx, dy = x[i] - x[j], y[i] - y[j]
            if dx == 0 and dy == 0:
                continue
            if dx == 0:
                ties_x += 1
            elif dy == 0:
                ties_y += 1
            elif (dx > 0) == (dy > 0):
                concordant += 1
            else:
                discordant += 1
    denom = math.sqrt((concordant + discordant + ties_x) * (concordant + discordant + ties_y))
    return None if denom == 0 else (concordant - discordant) / denom


def halving_rungs(r, eta, episodes):
    """The core's HalvingRungs: r, r*eta, ... while below episodes, then episodes."""
    rungs, rung = [], r
    while rung < episodes:
        rungs.append(rung)
        rung *= eta
    rungs.append(episodes)
    return rungs


def run_halving(cells, r, eta, window, episodes):
    """[(rung, indices into cells that survive it)] for every rung but the last (the last
    entry's cells reach the end); one window at every rung, as the core."""
    alive = list(range(len(cells)))
    cuts = []
    for rung in halving_rungs(r, eta, episodes)[:-1]:
        metrics = [cells[i].metric(rung, window) for i in alive]
        ranks = strict_ranks(metrics)  # alive is by ascending cell index: ties to the lower
        keep = -(-len(alive) // eta)
        alive = [i for i, k in zip(alive, ranks) if k <= keep]
        cuts.append((rung, alive))
    return cuts


def final_stats(cells, episodes, window):
    """Per cell: (final metric, squared standard error over seeds; inf with one seed)."""
    stats = []
    for c in cells:
        per_seed = c.window_means(episodes, window)
        se2 = statistics.variance(per_seed) / len(per_seed) if len(per_seed) > 1 else math.inf
        stats.append((sum(per_seed) / len(per_seed), se2))
    return stats


def gap_se(stats, i, j):
    """(final metric of i - of j) in standard errors of the difference: 0 when i == j, None
    with one seed (no standard error)."""
    if i == j:
        return 0.0
    (mi, si), (mj, sj) = stats[i], stats[j]
    if math.isinf(si + sj):
        return None
    return (mi - mj) / math.sqrt(si + sj) if si + sj > 0 else math.copysign(math.inf, mi - mj)


def clear_pairs(stats):
    """Pairs (i, j), i < j, whose final metrics differ by more than 2 standard errors."""
    n = len(stats)
    gaps = {(i, j): gap_se(stats, i, j) for i in range(n) for j in range(i + 1, n)}
    return {p for p, g in gaps.items() if g is not None and abs(g) > 2}


def analyse_rung(cells, rung, args, episodes, final, final_ranks, stats):
    """One row of the table: the order at `rung` against the final order."""
    w = min(args.window, rung)
    at = [c.metric(rung, w) for c in cells]
    ranks = strict_ranks(at)
    n = len(cells)
    pairs = [(i, j) for i in range(n) for j in range(i + 1, n)]
    clear = clear_pairs(stats)
    flips = {(i, j) for i, j in pairs if (ranks[i] < ranks[j]) != (final_ranks[i] < final_ranks[j])}
    row = {"rung": rung, "fraction": rung / episodes, "window": w, "pairs": len(pairs),
           "pairs_differ": len(flips), "clear_pairs": len(clear),
           "clear_pairs_differ": len(flips & clear),
           "kendall_tau_b": kendall_tau_b(at, final),
           "final_rank_of_rung_best": final_ranks[ranks.index(1)]}
    top = [i for i in range(n) if final_ranks[i] <= args.top]
    if rung * args.eta > episodes:
        row["halving"] = None  # fewer than two rungs: the core refuses it
        return row
    cuts = run_halving(cells, rung, args.eta, w, episodes)
    first, end = cuts[0][1], cuts[-1][1]
    best = final_ranks.index(1)
    end_ranks = sorted(final_ranks[i] for i in end)
    # Episodes halving runs, over those of the full sweep: every cell up to r, then the
    # survivors of each rung up to the next.
    rungs = halving_rungs(rung, args.eta, episodes)
    spent = n * rungs[0] + sum(len(a) * (nxt - r) for (r, a), nxt in zip(cuts, rungs[1:]))
    row["halving"] = {
        "eta": args.eta, "window": w, "rungs": rungs, "episodes_fraction": spent / (n * episodes),
        "survivors": [len(a) for _, a in cuts],
        "best_in_first_cut": best in first, "best_reaches_end": best in end,
        "best_dropped_at": next((r for r, a in cuts if best not in a), None),
        "final_rank_of_pick": end_ranks[0],
        "pick_gap_se": gap_se(stats, best, final_ranks.index(end_ranks[0])),
        "final_ranks_reaching_end": end_ranks,
        "top": args.top, "top_in_first_cut": sum(i in first for i in top),
        "top_reaching_end": sum(i in end for i in top)}
    return row


def analyse(cells, episodes, args):
    """The report of one sweep: the rows of every rung."""
    if args.window > episodes:
        raise SystemExit("--window %d exceeds the %d episodes" % (args.window, episodes))
    final = [c.metric(episodes, args.window) for c in cells]
    final_ranks = strict_ranks(final)
    stats = final_stats(cells, episodes, args.window)
    rungs = rung_list(args, episodes)
    rows = [analyse_rung(cells, r, args, episodes, final, final_ranks, stats) for r in rungs]
    return {"sweep": args.sweep, "db": args.db, "cells": len(cells),
            "seeds_per_cell": sorted({len(c.prefix) for c in cells}), "episodes": episodes,
            "window": args.window, "eta": args.eta, "top": args.top,
            "final_best": cells[final_ranks.index(1)].label,
            "final": [{"cell": c.index, "label": c.label, "metric": m, "rank": k}
                      for c, m, k in zip(cells, final, final_ranks)],
            "rows": rows}


def rung_list(args, episodes):
    """The rungs: --rungs as given, else floor(f * episodes) (at least 1) per fraction."""
    if args.rungs:
        rungs = [int(x) for x in args.rungs.split(",")]
    else:
        rungs = [max(1, int(Fraction(f) * episodes)) for f in args.fractions.split(",")]
    for r in rungs:
        if not 1 <= r < episodes:
            raise SystemExit("rung %d outside [1, %d)" % (r, episodes))
    return rungs


def pct(k, n):
    return "none" if n == 0 else "%.1f%% (%d/%d)" % (100.0 * k / n, k, n)


def yes(b):
    return "yes" if b else "NO"


def print_table(rep):
    print("sweep %s: %d cells, seeds per cell %s, %d episodes, W = %d, eta = %d; final best %s"
          % (rep["sweep"], rep["cells"], ",".join(map(str, rep["seeds_per_cell"])),
             rep["episodes"], rep["window"], rep["eta"], rep["final_best"]))
    head = ["rung", "w", "pairs differ", "clear pairs differ", "tau-b", "rung best",
            "best@cut", "best@end", "pick", "top%d@cut" % rep["top"],
            "top@end", "survivors", "cost"]
    lines = [head]
    for row in rep["rows"]:
        h = row["halving"]
        tau = row["kendall_tau_b"]
        line = ["%d (%.3f)" % (row["rung"], row["fraction"]), str(row["window"]),
                pct(row["pairs_differ"], row["pairs"]),
                pct(row["clear_pairs_differ"], row["clear_pairs"]),
                "-" if tau is None else "%.3f" % tau, "#%d" % row["final_rank_of_rung_best"]]
        if h is None:
            line += ["-"] * 7
        else:
            at = h["best_dropped_at"]
            line += [yes(h["best_in_first_cut"]), "yes" if at is None else "NO (at %d)" % at,
                     "#%d (%s SE)" % (h["final_rank_of_pick"], "?" if h["pick_gap_se"] is None
                                       else "%.1f" % h["pick_gap_se"]),
                     "%d/%d" % (h["top_in_first_cut"], h["top"]),
                     "%d/%d" % (h["top_reaching_end"], h["top"]),
                     "->".join(map(str, [rep["cells"]] + h["survivors"])),
                     "%.0f%%" % (100 * h["episodes_fraction"])]
        lines.append(line)
    widths = [max(len(l[k]) for l in lines) for k in range(len(head))]
    for l in lines:
        print("  ".join(s.ljust(w) for s, w in zip(l, widths)).rstrip())


def parse_args(argv):
    p = argparse.ArgumentParser(
        description=__doc__.split("\n\n")[0],
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("db", help="results DB (SQLite) of dpw-coordinator")
    p.add_argument("sweep", nargs="?", help="sweep name (default: the DB's only sweep)")
    p.add_argument("--fractions", default=DEFAULT_FRACTIONS,
                   help="rungs as fractions of the episodes, floored (default %s)"
                   % DEFAULT_FRACTIONS)
    p.add_argument("--rungs", help="explicit rungs in episodes, comma-separated (overrides "
                   "--fractions)")
    p.add_argument("--window", "-W", type=int, default=20,
                   help="W: episodes averaged before a rung and at the end (default 20)")
    p.add_argument("--eta", type=int, default=3, help="halving's reduction factor (default 3)")
    p.add_argument("--top", type=int, default=3, help="K of the final top K (default 3)")
    p.add_argument("--json", action="store_true", help="print the report as JSON")
    args = p.parse_args(argv)
    if args.window < 1 or args.eta < 2 or args.top < 1:
        p.error("need --window >= 1, --eta >= 2, --top >= 1")
    return args


def default_sweep(db_path):
    con = sqlite3.connect("file:%s?mode=ro" % db_path, uri=True)
    try:
        names = [r[0] for r in con.execute("SELECT name FROM sweeps ORDER BY name")]
    finally:
        con.close()
    if len(names) != 1:
        raise SystemExit("%s holds %d sweeps (%s): name one" % (db_path, len(names),
                                                               ", ".join(names)))
    return names[0]


def main(argv=None):
    args = parse_args(sys.argv[1:] if argv is None else argv)
    if args.sweep is None:
        args.sweep = default_sweep(args.db)
    cells, episodes = load_cells(args.db, args.sweep)
    rep = analyse(cells, episodes, args)
    if args.json:
        json.dump(rep, sys.stdout, indent=1)
        print()
    else:
        print_table(rep)
    return 0


if __name__ == "__main__":
    sys.exit(main())
