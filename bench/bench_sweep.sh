#!/usr/bin/env bash
# dpw-bench-sweep: end-to-end figures of the sweep service on this machine, each the
# median of several runs, every run a fresh DB with local workers on loopback DDS:
#   1. per-job overhead: 10 000 one-episode jobs, 2 local workers → jobs/s; the same
#      with 16 local workers (every assignment must reach its one worker only)
#   2. ingest: one-step episodes, 20 jobs × 50 000 episodes → curve points/s into the store
#   3. scheduling efficiency on fig1.toml with a subset of seeds: Σ job CPU ÷ (cores × wall),
#      (a) the coordinator and 2 local workers sharing the cores, (b) pinned: the
#      coordinator on CPU 0 and one one-slot worker on CPU 1 (taskset), Σ job CPU ÷ wall
# Usage: bench/bench_sweep.sh [BUILD_DIR] [--runs N] [--fig1-seeds S]
#   (DPW_BENCH_SWEEP_ARGS="--insecure" measures sweeps without DDS Security)
set -euo pipefail
# shellcheck source=bench/lib.sh
source "$(dirname "$0")/lib.sh"
runs=3
fig1_seeds=500
bench_parse_args fig1_seeds=--fig1-seeds -- "$@"
bench_programs
cores=$(nproc)
bench_work_dir
# Loopback only, as a plain `sweep --local-workers 2` does.
bench_loopback_only
bench_machine_line

# run_sweep SPEC [WORKERS] → prints wall seconds; the DB is $work/db
run_sweep() {
  rm -f "$work"/db*
  local t0
  t0=$(bench_now)
  # shellcheck disable=SC2086  # DPW_BENCH_SWEEP_ARGS: extra options, e.g. --insecure
  "$coord" sweep "$1" --db "$work/db" --local-workers "${2:-2}" --quiet --domain 77 \
    ${DPW_BENCH_SWEEP_ARGS:-} >/dev/null
  bench_seconds_since "$t0"
}

bench_tiny_spec "$work/tiny.toml"
cat > "$work/ingest.toml" <<TOML
name = "ingest"
task = "treasure_hunt"
seeds = 20
episodes = 50000
[params]
max_steps = 1
TOML
bench_fig1_spec "$work/fig1.toml" "$fig1_seeds"

echo "# dpw-bench-sweep on $(nproc) cores, $runs runs each (median), 2 local workers"
rates=()
for i in $(seq "$runs"); do
  w=$(run_sweep "$work/tiny.toml")
  rates+=("$(awk -v w="$w" 'BEGIN { print 10000 / w }')")
done
printf 'per-job overhead: 10000 one-episode jobs: %.0f jobs/s (runs: %s)\n' \
  "$(printf '%s\n' "${rates[@]}" | bench_median)" "$(printf '%.0f ' "${rates[@]}")"

rates=()
for i in $(seq "$runs"); do
  w=$(run_sweep "$work/tiny.toml" 16)
  rates+=("$(awk -v w="$w" 'BEGIN { print 10000 / w }')")
done
printf 'per-job overhead, 16 local workers: 10000 one-episode jobs: %.0f jobs/s (runs: %s)\n' \
  "$(printf '%s\n' "${rates[@]}" | bench_median)" "$(printf '%.0f ' "${rates[@]}")"

rates=()
for i in $(seq "$runs"); do
  w=$(run_sweep "$work/ingest.toml")
  rows=$(sqlite3 "$work/db" "SELECT COUNT(*) FROM curve")
  rates+=("$(awk -v r="$rows" -v w="$w" 'BEGIN { print r / w }')")
done
printf 'ingest: %d curve points per run: %.0f points/s (runs: %s)\n' "$rows" \
  "$(printf '%s\n' "${rates[@]}" | bench_median)" "$(printf '%.0f ' "${rates[@]}")"

effs=()
splits=()
for i in $(seq "$runs"); do
  times > "$work/times0"
  w=$(run_sweep "$work/fig1.toml")
  times > "$work/times1"
  c0=$(bench_children_cpu "$work/times0")
  c1=$(bench_children_cpu "$work/times1")
  cpu=$(sqlite3 "$work/db" "SELECT SUM(cpu_seconds) FROM jobs WHERE state = 'done'")
  effs+=("$(awk -v c="$cpu" -v n="$cores" -v w="$w" 'BEGIN { print c / (n * w) }')")
  splits+=("$(awk -v c="$cpu" -v n="$cores" -v w="$w" -v t0="$c0" -v t1="$c1" 'BEGIN {
    t = t1 - t0; printf "%.1f core-s: jobs %.2f, other CPU %.2f, idle %.2f", n * w, c, t - c, n * w - t }')")
done
printf 'scheduling efficiency: fig1.toml with %d seeds (%d jobs): %.3f (runs: %s)\n' "$fig1_seeds" \
  $((fig1_seeds * 8)) "$(printf '%s\n' "${effs[@]}" | bench_median)" "$(printf '%.3f ' "${effs[@]}")"
# Where each run's cores × wall went: the jobs' CPU as the workers report it, every other
# CPU second of the coordinator and its workers (store, DDS, start-up), and idle time.
printf '  run %s\n' "${splits[@]}"

# (b) pinned: one core for the coordinator, one for a worker with one slot. The worker runs
# on its own (started first, stopped after the sweep), so the sweep is secure with a bundle
# made here unless DPW_BENCH_SWEEP_ARGS says --insecure.
if [ "$cores" -lt 2 ] || ! command -v taskset >/dev/null; then
  echo "pinned efficiency: skipped (needs 2 cores and taskset)"
  exit 0
fi
case " ${DPW_BENCH_SWEEP_ARGS:-} " in
  *" --insecure "*) csec=(--insecure --service bench-pinned); wsec=(--service bench-pinned) ;;
  *) "$coord" security create "$work/pki" --worker local >/dev/null
     csec=(--security "$work/pki/coordinator"); wsec=(--security "$work/pki/worker-local") ;;
esac
effs=()
for i in $(seq "$runs"); do
  rm -f "$work"/db*
  taskset -c 1 "$worker" --loopback --slots 1 --domain 77 "${wsec[@]}" 2>"$work/worker.log" &
  wpid=$!
  t0=$(date +%s.%N)
  taskset -c 0 "$coord" sweep "$work/fig1.toml" --db "$work/db" --local-workers 0 --quiet \
    --domain 77 "${csec[@]}" >/dev/null
  t1=$(date +%s.%N)
  kill -TERM "$wpid"
  wait "$wpid" || true
  cpu=$(sqlite3 "$work/db" "SELECT SUM(cpu_seconds) FROM jobs WHERE state = 'done'")
  effs+=("$(awk -v c="$cpu" -v a="$t0" -v b="$t1" 'BEGIN { print c / (b - a) }')")
done
printf 'pinned efficiency (coordinator on CPU 0, one worker on CPU 1): fig1.toml with %d seeds: %.3f (runs: %s)\n' \
  "$fig1_seeds" "$(printf '%s\n' "${effs[@]}" | bench_median)" "$(printf '%.3f ' "${effs[@]}")"
