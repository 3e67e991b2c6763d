#!/usr/bin/env bash
# dpw-bench-adaptive: tuning methods side by side on one Treasure Hunt grid (issue 21):
# the truth (the full grid on --seeds-truth seeds with our coordinator, once), then per
# repetition, each within --budget-fraction of the full grid's jobs on seeds of its own:
#   grid   the plain grid at budget ÷ cells seeds per cell, pick = the best mean
#   irace  irace 3.5 (Rscript), run-one as its target runner, seeds as instances
#   tpe    Optuna 3.1 TPE, k seeds per trial, budget ÷ k trials
#   sha    Optuna TPE with a SuccessiveHalvingPruner at episode rungs
#   ours   our adaptive sweep: not available yet (docs/adaptive.md §6)
# Each pick is scored on the truth: its true mean, rank, regret against the truth's best,
# whether within the best's 95% CI half-width, episodes run, wall time; tables per arm
# (medians over repetitions, counts) or --json. Needs dpw-coordinator and dpw-worker
# built, and for the peers: apt-get install --no-install-recommends r-cran-irace python3-optuna
# Usage: bench/bench_adaptive.sh [BUILD_DIR] [--reps 10] [--budget-fraction 0.2]
#          [--seeds-truth 100] [--k 5] [--irace-instances 100] [--eta 3] [--cuts 2]
#          [--arms grid,irace,tpe,sha,ours] [--quick] [--work DIR] [--json] [--json-out FILE]
#          [--selftest]
#   (bench/adaptive/bench_adaptive.py --help says what each option does)
set -euo pipefail
# shellcheck source=bench/lib.sh
source "$(dirname "$0")/lib.sh"
case "${1:-}" in -h|--help) awk 'NR > 1 { if (!/^#/) exit; print }' "$0"; exit 0 ;; esac
if [ $# -gt 0 ] && [ "${1#-}" = "$1" ]; then build=$1; shift; fi
# Debian's python3: Optuna is python3-optuna, importable by /usr/bin/python3 only.
py=/usr/bin/python3
[ -x "$py" ] || py=$(command -v python3)
for a in "$@"; do
  [ "$a" = --selftest ] && exec "$py" bench/adaptive/bench_adaptive.py --selftest
done
bench_programs worker
bench_loopback_only
bench_machine_line
exec "$py" bench/adaptive/bench_adaptive.py --build "$build" "$@"
