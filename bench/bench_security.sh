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
cd "$(dirname "$0")/.."
build=build
runs=3
fig1_seeds=500
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs=$2; shift 2 ;;
    --fig1-seeds) fig1_seeds=$2; shift 2 ;;
    -h|--help) sed -n '2,8p' "$0"; exit 0 ;;
    *) build=$1; shift ;;
  esac
done
coord=$build/coordinator/dpw-coordinator
[ -x "$coord" ] || { echo "error: $coord not built (bash scripts/build.sh $build)" >&2; exit 2; }
cores=$(nproc)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# Loopback only, and a local sweep (secure by default): no CYCLONEDDS_URI.
unset CYCLONEDDS_URI DPW_SECURITY

# CPU seconds (user + system) of this shell's waited-for children, from `times` output in
# FILE (`times` must run in this shell itself: a subshell does not see them).
children_cpu() {
  awk 'NR == 2 { t = 0; for (i = 1; i <= 2; ++i) { split($i, p, "m"); t += p[1] * 60 + p[2] } print t }' "$1"
}

median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }

# run_sweep SPEC MODE → prints wall seconds; the DB is $work/db, the log $work/log.
# MODE: secure (the default) or insecure (--insecure).
run_sweep() {
  rm -f "$work"/db*
  local t0 t1 flag=()
  [ "$2" = insecure ] && flag=(--insecure)
  t0=$(date +%s.%N)
  "$coord" sweep "$1" --db "$work/db" --local-workers 2 --verbose --domain 78 "${flag[@]}" \
    >/dev/null 2>"$work/log"
  t1=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }'
}

cat > "$work/tiny.toml" <<TOML
name = "tiny-jobs"
task = "treasure_hunt"
seeds = 10000
episodes = 1
[params]
lambda = 0.5
TOML
sed -e "s/^seeds *= *500/seeds = $fig1_seeds/" examples/fig1.toml > "$work/fig1.toml"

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
    cpu_us[$mode]+="$(awk -v a="$(children_cpu "$work/times0")" -v b="$(children_cpu "$work/times1")" \
      'BEGIN { print (b - a) / 10000 * 1e6 }') "
    if [ "$mode" = secure ]; then
      setup+=("$(sed -n 's/.*throw-away CA and identities in .* (\([0-9.]*\) ms).*/\1/p' "$work/log")")
    fi
  done
done
for mode in secure insecure; do
  printf 'per-job overhead, %s: 10000 one-episode jobs: %.0f jobs/s (runs: %s); CPU of coordinator + workers: %.0f µs/job (runs: %s)\n' \
    "$mode" "$(printf '%s\n' ${tiny[$mode]} | median)" "$(printf '%.0f ' ${tiny[$mode]})" \
    "$(printf '%s\n' ${cpu_us[$mode]} | median)" "$(printf '%.0f ' ${cpu_us[$mode]})"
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
    "$fig1_seeds" $((fig1_seeds * 8)) "$(printf '%s\n' ${eff[$mode]} | median)" \
    "$(printf '%.3f ' ${eff[$mode]})"
done
printf 'throw-away CA + 2 identities + signed documents: %.1f ms (median of %d; runs: %s)\n' \
  "$(printf '%s\n' "${setup[@]}" | median)" "${#setup[@]}" "$(printf '%s ' "${setup[@]}")"
