#!/usr/bin/env bash
# irace's target runner for bench/bench_adaptive.sh (irace 3.5's call convention):
#   irace_runner.sh CONFIG_ID INSTANCE_ID SEED INSTANCE SWITCHES...
# The instance is a job seed (its file name; irace prefixes the instances folder) and the
# switches are the configuration (--lambda=0.5 ...). Runs that one job with
#   $DPW_WORKER run-one $DPW_RUN_ONE_ARGS --seed INSTANCE SWITCHES... -q
# and prints its cost, −(mean train return of the last $DPW_WINDOW episodes) (irace
# minimises), on stdout; irace's own SEED is not used (the job is deterministic in its
# seed). Appends "INSTANCE episodes value SWITCHES" to $DPW_IRACE_LOG (the jobs run).
set -euo pipefail
[ $# -ge 4 ] || { echo "usage: $0 CONFIG_ID INSTANCE_ID SEED INSTANCE SWITCHES..." >&2; exit 2; }
shift 3
seed=$(basename "$1")
shift
# shellcheck disable=SC2086  # DPW_RUN_ONE_ARGS: the fixed options, split on spaces
read -r episodes value < <("$DPW_WORKER" run-one $DPW_RUN_ONE_ARGS --seed "$seed" -q "$@" |
  awk -F, -v w="${DPW_WINDOW:-20}" '
    NR == 1 { if ($1 != "episode" || $2 != "train_return") exit 3; next }
    { r[n++] = $2 }
    END { if (n == 0) exit 3; k = n < w ? n : w; s = 0
          for (i = n - k; i < n; ++i) s += r[i]
          printf "%d %.17g\n", n, s / k }')
[ -n "${value:-}" ] || { echo "error: run-one gave no curve (seed $seed $*)" >&2; exit 1; }
echo "$seed $episodes $value $*" >> "${DPW_IRACE_LOG:-/dev/null}"
awk -v v="$value" 'BEGIN { printf "%.17g\n", -v }'
