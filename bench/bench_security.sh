#!/usr/bin/env bash
# dpw-bench-security: the cost of DDS Security (authentication, access control, every
# message encrypted: docs/security.md) on a local sweep, secure (the default: throw-away
# credentials) against --insecure, the two alternated run by run, each the median of N:
#   1. per-job overhead: 10 000 one-episode jobs, 2 local workers → jobs/s, and the CPU
#      time of coordinator + workers per job (less sensitive than wall time to other load)
#   2. scheduling efficiency on fig1.toml with a subset of seeds: Σ job CPU ÷ (cores × wall)
#   3. the time the coordinator takes to make the throw-away CA and identities (ms)
# Usage: bench/bench_security.sh [BUILD_DIR] [--runs N] [--fig1-seeds S]
set -euo pipefail
# shellcheck source=bench/lib.sh
source "$(dirname "$0")/lib.sh"
runs=3
fig1_seeds=500
bench_parse_args fig1_seeds=--fig1-seeds -- "$@"
bench_programs
cores=$(nproc)
bench_work_dir
# Loopback only, and a local sweep (secure by default): no CYCLONEDDS_URI.
bench_loopback_only DPW_SECURITY
bench_machine_line

# run_sweep SPEC MODE → prints wall seconds; the DB is $work/db, the log $work/log.
# MODE: secure (the default) or insecure (--insecure).
run_sweep() {
  rm -f "$work"/db*
  local t0 flag=()
  [ "$2" = insecure ] && flag=(--insecure)
  t0=$(bench_now)
  "$coord" sweep "$1" --db "$work/db" --local-workers 2 --verbose --domain 78 "${flag[@]}" \
    >/dev/null 2>"$work/log"
  bench_seconds_since "$t0"
}

bench_tiny_spec "$work/tiny.toml"
bench_fig1_spec "$work/fig1.toml" "$fig1_seeds"

echo "# dpw-bench-security on $cores cores, $runs runs each (median), secure and --insecure alternated"
declare -A tiny eff cpu_us
setup=()
for i in $(seq "$runs"); do
  for mode in secure insecure; do
    times > "$work/times0"
    run_sweep "$work/tiny.toml" "$mode" > "$work/wall"
    times > "$work/times1"
    w=$(cat "$work/wall")
    tiny[$mode]+="$(awk -v w="$w" 'BEGIN { print 10000 / w }') "
    cpu_us[$mode]+="$(awk -v a="$(bench_children_cpu "$work/times0")" -v b="$(bench_children_cpu "$work/times1")" \
      'BEGIN { print (b - a) / 10000 * 1e6 }') "
    if [ "$mode" = secure ]; then
      setup+=("$(sed -n 's/.*throw-away CA and identities in .* (\([0-9.]*\) ms).*/\1/p' "$work/log")")
    fi
  done
done
for mode in secure insecure; do
  printf 'per-job overhead, %s: 10000 one-episode jobs: %.0f jobs/s (runs: %s); CPU of coordinator + workers: %.0f µs/job (runs: %s)\n' \
    "$mode" "$(printf '%s\n' ${tiny[$mode]} | bench_median)" "$(printf '%.0f ' ${tiny[$mode]})" \
    "$(printf '%s\n' ${cpu_us[$mode]} | bench_median)" "$(printf '%.0f ' ${cpu_us[$mode]})"
done
for i in $(seq "$runs"); do
  for mode in secure insecure; do
    w=$(run_sweep "$work/fig1.toml" "$mode")
    cpu=$(sqlite3 "$work/db" "SELECT SUM(cpu_seconds) FROM jobs WHERE state = 'done'")
    eff[$mode]+="$(awk -v c="$cpu" -v n="$cores" -v w="$w" 'BEGIN { print c / (n * w) }') "
    if [ "$mode" = secure ]; then
      setup+=("$(sed -n 's/.*throw-away CA and identities in .* (\([0-9.]*\) ms).*/\1/p' "$work/log")")
    fi
  done
done
for mode in secure insecure; do
  printf 'scheduling efficiency, %s: fig1.toml with %d seeds (%d jobs): %.3f (runs: %s)\n' "$mode" \
    "$fig1_seeds" $((fig1_seeds * 8)) "$(printf '%s\n' ${eff[$mode]} | bench_median)" \
    "$(printf '%.3f ' ${eff[$mode]})"
done
printf 'throw-away CA + 2 identities + signed documents: %.1f ms (median of %d; runs: %s)\n' \
  "$(printf '%s\n' "${setup[@]}" | bench_median)" "${#setup[@]}" "$(printf '%s ' "${setup[@]}")"
