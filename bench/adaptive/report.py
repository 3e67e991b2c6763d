"""What bench_adaptive.py prints: each run scored on the truth, the truth's summary (how
close its top cells are), the per-arm tables and the JSON document."""

from scoring import score_pick, summarise

TOP = 5


def scored(arm, rep, result, truth, problem) -> dict:
    """One arm's run on one repetition, scored on the truth."""
    pick = result["pick"]
    return {"arm": arm, "rep": rep, "status": "ok",
            "pick": problem.values(pick) if pick is not None else None,
            "pick_label": problem.label(pick) if pick is not None else None,
            "estimate": result.get("estimate"), **score_pick(truth, pick),
            "episodes": result["episodes"], "jobs_equivalent":
            result["episodes"] / problem.episodes, "wall_s": result["wall_s"],
            "detail": result.get("detail", {})}


def unscored(arm, rep, why) -> dict:
    """A run that gave no pick (the arm is not available, or it failed), and why."""
    return {"arm": arm, "rep": rep, "status": why, "pick": None, "pick_label": None,
            "estimate": None, **score_pick(None, None), "episodes": None,
            "jobs_equivalent": None, "wall_s": None, "detail": {}}


def progress_line(run) -> str:
    """One stderr line per finished run."""
    if run["pick"] is None:
        return f"{run['arm']} rep {run['rep']}: {run['status']}"
    return (f"{run['arm']} rep {run['rep']}: {run['pick_label']} rank {run['rank']} regret "
            f"{run['regret']:.2f} ({run['episodes']} episodes, {run['wall_s']:.1f} s)")


def truth_summary(truth, problem, run) -> dict:
    """The truth's best, top cells and how close they are: gaps to the best in its CI
    half-width and in the per-job standard deviation of the best cell."""
    best = truth.best()
    mean, ci95, sd, n = truth.cells[best]
    top = []
    for c in truth.top(TOP):
        m, ci, s, _ = truth.cells[c]
        gap = truth.regret(c)
        top.append({"cell": problem.values(c), "label": problem.label(c), "mean": m,
                    "ci95": ci, "stddev": s, "gap": gap,
                    "gap_per_job_sd": gap / sd if sd else None})
    return {"seeds": n, "jobs": run["jobs"], "wall_s": run["wall_s"], "cells": len(truth.cells),
            "best": top[0], "top": top, "best_ci95": ci95, "best_stddev": sd,
            "cells_within_best_ci": len(truth.near_best(truth.best_ci95())),
            "cells_within_0.1_sd": len(truth.near_best(0.1 * sd)),
            "cells_within_0.25_sd": len(truth.near_best(0.25 * sd)),
            "all": [{"label": problem.label(c), "rank": truth.rank(c),
                     "mean": truth.cells[c][0], "ci95": truth.cells[c][1]}
                    for c in truth.order]}


def document(a, problem, truth, truth_run, budget, runs) -> dict:
    """The whole result as one JSON-ready dict."""
    return {"problem": {"task": problem.task, "fixed": dict(problem.fixed),
                        "grid": {k: list(v) for k, v in problem.grid},
                        "episodes": problem.episodes, "cells": len(problem.cells())},
            "options": {"reps": a.reps, "budget_fraction": a.budget_fraction,
                        "seeds_truth": a.seeds_truth, "k": a.k, "eta": a.eta,
                        "cuts": a.cuts, "irace_instances": a.irace_instances,
                        "arms": a.arms},
            "budget_jobs": budget, "truth": truth_summary(truth, problem, truth_run),
            "arms": {arm: {"summary": summarise(rs), "runs": rs} for arm, rs in runs.items()}}


def _f(v, fmt="{:.2f}"):
    return "-" if v is None else fmt.format(v)


def _truth_text(doc) -> list:
    t = doc["truth"]
    out = [f"truth: {t['cells']} cells x {t['seeds']} seeds = {t['jobs']} jobs of "
           f"{doc['problem']['episodes']} episodes ({t['wall_s']:.1f} s); budget "
           f"{doc['budget_jobs']} jobs per arm and repetition",
           f"best {t['best']['label']}: {t['best']['mean']:.2f} ± {_f(t['best_ci95'])} "
           f"(per-job sd {_f(t['best_stddev'])}); cells within the best's CI: "
           f"{t['cells_within_best_ci']}, within 0.1 sd: {t['cells_within_0.1_sd']}, "
           f"within 0.25 sd: {t['cells_within_0.25_sd']}",
           f"{'#':>2}  {'cell':<44} {'mean':>8} {'ci95':>7} {'gap':>7} {'gap/sd':>7}"]
    for i, c in enumerate(t["top"], 1):
        out.append(f"{i:>2}  {c['label']:<44} {c['mean']:>8.2f} {_f(c['ci95']):>7} "
                   f"{c['gap']:>7.2f} {_f(c['gap_per_job_sd'], '{:.3f}'):>7}")
    return out


def _arm_text(arm, entry) -> list:
    out = [f"arm {arm}:", f"{'rep':>3}  {'pick':<44} {'true mean':>9} {'rank':>4} "
           f"{'regret':>7} {'in CI':>5} {'episodes':>9} {'wall s':>7}"]
    for r in entry["runs"]:
        if r["pick"] is None:
            out.append(f"{r['rep']:>3}  {r['status']}")
            continue
        out.append(f"{r['rep']:>3}  {r['pick_label']:<44} {r['truth_mean']:>9.2f} "
                   f"{r['rank']:>4} {r['regret']:>7.2f} {'yes' if r['within_ci'] else 'no':>5} "
                   f"{r['episodes']:>9} {r['wall_s']:>7.1f}")
    return out


def text(doc) -> str:
    """The tables: the truth, each arm's runs, and one summary line per arm."""
    out = _truth_text(doc) + [""]
    for arm, entry in doc["arms"].items():
        out += _arm_text(arm, entry) + [""]
    out.append(f"{'arm':<6} {'reps':>4} {'picked':>6} {'med regret':>10} {'med rank':>8} "
               f"{'best':>4} {'top3':>4} {'in CI':>5} {'med episodes':>12} {'med wall s':>10}")
    for arm, entry in doc["arms"].items():
        s = entry["summary"]
        if s["picked"] == 0:
            out.append(f"{arm:<6} {s['reps']:>4}  {entry['runs'][0]['status']}")
            continue
        out.append(f"{arm:<6} {s['reps']:>4} {s['picked']:>6} {_f(s['median_regret']):>10} "
                   f"{_f(s['median_rank'], '{:g}'):>8} {s['best']:>4} {s['top3']:>4} "
                   f"{s['within_ci']:>5} {_f(s['median_episodes'], '{:.0f}'):>12} "
                   f"{_f(s['median_wall_s'], '{:.1f}'):>10}")
    return "\n".join(out)
