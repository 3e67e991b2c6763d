"""The Optuna arms (Optuna 3.1, Debian's python3-optuna: run under /usr/bin/python3):
TPE over the grid's values with k seeds per trial, and the same with a
SuccessiveHalvingPruner that sees the running value at episode rungs.

Seeds: trial t of repetition r runs seeds rep_seeds(r, k, t * k) — fresh seeds per trial,
so a configuration TPE proposes again is measured again on other seeds. The pick is
Optuna's own answer, `study.best_trial` (the best single trial among the complete ones)."""

import statistics

from problem import rep_seeds


def _optuna():
    import optuna  # imported here: the self-test and the other arms do not need it
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    return optuna


def _suggest_cell(trial, problem):
    params = {k: trial.suggest_categorical(k, list(v)) for k, v in problem.grid}
    return problem.cell_of(params)


def _result(study, problem, pool, wall_s, detail):
    complete = [t for t in study.trials if t.state.name == "COMPLETE"]
    pick = problem.cell_of(study.best_trial.params) if complete else None
    return {"pick": pick, "estimate": study.best_value if complete else None,
            "episodes": pool.episodes, "wall_s": wall_s, "detail": detail}


def tpe_arm(pool, problem, rep: int, budget_jobs: int, k: int, sampler_seed: int,
            clock) -> dict:
    """TPE with n_trials = budget_jobs // k, each trial the mean value of its cell over k
    seeds (the k jobs run on `pool`). `clock` is time.monotonic (passed for the tests)."""
    optuna = _optuna()
    study = optuna.create_study(direction="maximize",
                                sampler=optuna.samplers.TPESampler(seed=sampler_seed))

    def objective(trial):
        cell = _suggest_cell(trial, problem)
        seeds = rep_seeds(rep, k, trial.number * k)
        return statistics.fmean(pool.values(problem.run_one_args() + problem.cell_args(cell),
                                            seeds))

    t0 = clock()
    n_trials = budget_jobs // k
    study.optimize(objective, n_trials=n_trials)
    return _result(study, problem, pool, clock() - t0,
                   {"trials": n_trials, "k": k, "distinct_cells":
                    len({problem.cell_of(t.params) for t in study.trials})})


def halving_rungs(episodes: int, eta: int, cuts: int) -> list:
    """The episode counts at which a trial reports: episodes ÷ η^cuts, …, episodes ÷ η
    (rounded down), then episodes; e.g. 33, 100, 300 for (300, 3, 2). The pruner's
    min_resource is the first: its rung j starts at min_resource·η^j (33, 99, 297 here),
    so each report falls in its own rung. ValueError when a rung would be below 1 episode
    or two rungs would coincide."""
    rungs = [episodes // eta**j for j in range(cuts, 0, -1)] + [episodes]
    if rungs[0] < 1 or len(set(rungs)) != len(rungs):
        raise ValueError(f"{cuts} cuts with eta {eta} need more than {episodes} episodes")
    return rungs


def sha_arm(pool, problem, rep: int, budget_jobs: int, k: int, sampler_seed: int,
            eta: int, cuts: int, clock) -> dict:
    """TPE with optuna.pruners.SuccessiveHalvingPruner(min_resource = the first of
    halving_rungs(episodes, eta, cuts), reduction_factor = eta): each trial runs
    its cell on k seeds with --episodes = each rung in turn (a fresh run per rung: run-one
    cannot extend a job, so the episodes of earlier rungs are run again and counted),
    reports the mean value at the rung (step = the rung's episodes) and stops when pruned.
    Trials go on until the episodes run reach budget_jobs × episodes (the last trial may
    pass it)."""
    optuna = _optuna()
    rungs = halving_rungs(problem.episodes, eta, cuts)
    study = optuna.create_study(
        direction="maximize", sampler=optuna.samplers.TPESampler(seed=sampler_seed),
        pruner=optuna.pruners.SuccessiveHalvingPruner(
            min_resource=rungs[0], reduction_factor=eta, min_early_stopping_rate=0))
    budget_episodes = budget_jobs * problem.episodes

    def objective(trial):
        cell = _suggest_cell(trial, problem)
        seeds = rep_seeds(rep, k, trial.number * k)
        for rung in rungs:
            value = statistics.fmean(pool.values(
                problem.run_one_args(rung) + problem.cell_args(cell), seeds))
            trial.report(value, rung)
            if rung != rungs[-1] and trial.should_prune():
                raise optuna.TrialPruned()
        return value

    def stop_at_budget(study, _trial):
        if pool.episodes >= budget_episodes:
            study.stop()

    t0 = clock()
    study.optimize(objective, n_trials=budget_episodes, callbacks=[stop_at_budget])
    pruned = sum(1 for t in study.trials if t.state.name == "PRUNED")
    return _result(study, problem, pool, clock() - t0,
                   {"trials": len(study.trials), "pruned": pruned, "k": k, "rungs": rungs})
