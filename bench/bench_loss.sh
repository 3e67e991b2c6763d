#!/usr/bin/env bash
# dpw-bench-loss: the wall time of one small sweep (36 jobs × 200 episodes, 2 local
# workers, loopback DDS) when every participant drops 0 %, 20 % and 50 % of its outgoing
# packets (Cyclone's Internal/Test/XmitLossiness), runs alternated, median of N each, and
# a check that every lossy run's curves equal the undisturbed run's row for row.
# Usage: bench/bench_loss.sh [BUILD_DIR] [--runs N]
set -euo pipefail
# shellcheck source=bench/lib.sh
source "$(dirname "$0")/lib.sh"
runs=3
bench_parse_args -- "$@"
bench_programs
bench_need sqlite3 "the sqlite3 shell is needed (apt-get install sqlite3)"
bench_work_dir
bench_loopback_only
bench_machine_line

cat > "$work/spec.toml" <<TOML
name = "loss"
task = "treasure_hunt"
seeds = 6
episodes = 200
[grid]
lambda = [0.0, 0.25, 0.5]
init = [1, 5]
TOML

# run LOSS → prints wall seconds; the DB is $work/LOSS.db
run() {
  rm -f "$work/$1.db"*
  local t0
  t0=$(bench_now)
  # dpwsweep's loopback configuration plus the loss.
  "$coord" sweep "$work/spec.toml" --db "$work/$1.db" --local-workers 2 --quiet --domain 78 \
    --dds-config "$(bench_loopback_dds_config "$1")" >/dev/null
  bench_seconds_since "$t0"
}

# differing LOSS → rows of the curve and job digests that differ from the 0 % run's
differing() {
  sqlite3 "$work/$1.db" "ATTACH '$work/0.db' AS b;
    SELECT (SELECT count(*) FROM (SELECT * FROM curve EXCEPT SELECT * FROM b.curve))
         + (SELECT count(*) FROM (SELECT * FROM b.curve EXCEPT SELECT * FROM curve))
         + (SELECT count(*) FROM (SELECT id, state, digest FROM jobs
                                  EXCEPT SELECT id, state, digest FROM b.jobs));"
}

losses=(0 200 500)
declare -A times
bad=0
for ((r = 1; r <= runs; ++r)); do
  for loss in "${losses[@]}"; do
    t=$(run "$loss")
    times[$loss]+="$t "
    if [ "$loss" != 0 ]; then
      d=$(differing "$loss")
      [ "$d" = 0 ] || { echo "run $r, loss $loss per mille: $d rows differ from the 0 % run" >&2; bad=1; }
    fi
  done
done
base=$(tr ' ' '\n' <<<"${times[0]}" | grep . | bench_median)
echo "sweep of 36 jobs × 200 episodes, 2 local workers, loopback; median of $runs runs, alternated"
for loss in "${losses[@]}"; do
  m=$(tr ' ' '\n' <<<"${times[$loss]}" | grep . | bench_median)
  awk -v l="$loss" -v m="$m" -v b="$base" -v all="${times[$loss]}" \
    'BEGIN { printf "  %2d %% loss: %6.2f s  (%.1f× the 0 %% time; runs: %s)\n", l / 10, m, m / b, all }'
done
if [ "$bad" = 0 ]; then echo "  every lossy run's curves and digests equal the 0 % run's"; else exit 1; fi
