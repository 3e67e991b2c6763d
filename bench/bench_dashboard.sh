#!/usr/bin/env bash
# The dashboard's costs on the DB of examples/fig1.toml (500 seeds: 4 000 jobs, 1.2 M
# curve rows): the sweep page's curve data per request (a fresh server's first answer, and
# the cached answer), the whole page drawn in headless Chromium (navigation to the last
# chart, as the page itself records it), and how much 20 clients polling the API slow a
# fig1 sweep (alternated runs with and without them; every run serves --dashboard).
# Usage: bench/bench_dashboard.sh [BUILD_DIR] [--runs N] [--seeds N] [--clients N]
set -euo pipefail
# shellcheck source=bench/lib.sh
source "$(dirname "$0")/lib.sh"
runs=3
seeds=500
clients=20
bench_parse_args seeds=--seeds clients=--clients -- "$@"
bench_programs
bench_need chromium "chromium is not installed"
tmp=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$tmp"' EXIT
bench_machine_line
bench_fig1_spec "$tmp/fig1.toml" "$seeds"
sweep=$(sed -n 's/^name *= *"\(.*\)"/\1/p' "$tmp/fig1.toml")

# Starts `dashboard` on the DB $1 and sets $url.
start_dashboard() {
  "$coord" dashboard --db "$1" --port 0 > "$tmp/dash.out" 2>&1 &
  dash_pid=$!
  for _ in $(seq 200); do grep -q "http://" "$tmp/dash.out" && break; sleep 0.05; done
  url=$(grep -o "http://[^ ]*" "$tmp/dash.out")
}

echo "bench_dashboard: building the fig1 DB ($seeds seeds); load: $(bench_load)"
"$coord" sweep "$tmp/fig1.toml" --db "$tmp/fig1.db" -q > /dev/null
rows=$(sqlite3 "$tmp/fig1.db" "SELECT count(*) FROM curve_rows")
echo "  $(sqlite3 "$tmp/fig1.db" "SELECT count(*) FROM jobs") jobs, $rows curve rows"

# The server's CPU time (user + system, all its threads) in ms, from /proc (10 ms ticks).
server_cpu_ms() { awk -v t="$(getconf CLK_TCK)" '{print ($14 + $15) * 1000 / t}' "/proc/$dash_pid/stat"; }
first=() first_cpu=()
for _ in $(seq "$runs"); do
  start_dashboard "$tmp/fig1.db"
  c0=$(server_cpu_ms)
  first+=("$(curl -s -o /dev/null -w '%{time_total}' "${url}api/sweeps/$sweep/curves")")
  first_cpu+=("$(awk -v a="$c0" -v b="$(server_cpu_ms)" 'BEGIN {print b - a}')")
  kill "$dash_pid"; wait "$dash_pid" 2>/dev/null || true
done
start_dashboard "$tmp/fig1.db"
cached=()
for _ in $(seq 10); do
  cached+=("$(curl -s -o /dev/null -w '%{time_total}' "${url}api/sweeps/$sweep/curves")")
done
# The results table: computed for the first request, then the shared answer.
cells_first=$(curl -s -o /dev/null -w '%{time_total}' "${url}api/sweeps/$sweep/cells")
cells=()
for _ in $(seq 5); do
  cells+=("$(curl -s -o /dev/null -w '%{time_total}' "${url}api/sweeps/$sweep/cells")")
done
drawn=()
for _ in $(seq "$runs"); do
  chromium --headless --no-sandbox --disable-gpu --user-data-dir="$tmp/chromium" \
    --virtual-time-budget=20000 --dump-dom "${url}sweep/$sweep" 2>/dev/null > "$tmp/dom.html"
  drawn+=("$(grep -o 'data-drawn-ms="[0-9]*"' "$tmp/dom.html" | grep -o '[0-9]*' || echo nan)")
done
kill "$dash_pid"; wait "$dash_pid" 2>/dev/null || true
printf 'curve data, first answer of a fresh server: %.0f ms (median of %d; server CPU %s ms)\n' \
  "$(printf '%s\n' "${first[@]}" | bench_median | awk '{print $1 * 1000}')" "$runs" \
  "$(printf '%s\n' "${first_cpu[@]}" | bench_median)"
printf 'curve data, cached answer: %.1f ms (median of 10)\n' \
  "$(printf '%s\n' "${cached[@]}" | bench_median | awk '{print $1 * 1000}')"
printf 'results per cell: %.0f ms computed, %.1f ms cached (median of 5)\n' \
  "$(awk -v a="$cells_first" 'BEGIN {print a * 1000}')" \
  "$(printf '%s\n' "${cells[@]}" | bench_median | awk '{print $1 * 1000}')"
printf 'page drawn in headless Chromium: %s ms from navigation (median of %d; runs: %s)\n' \
  "$(printf '%s\n' "${drawn[@]}" | bench_median)" "$runs" "${drawn[*]}"

# Pollers: each client asks what an open sweep page asks (coordinator/dashboard/web/
# dashboard.js) — the sweep's summary every second; every fifth second its curves, cells,
# comparison by lambda, failed jobs and workers — each on a connection of its own.
cat > "$tmp/poll.py" <<'EOF'
import sys, threading, time, urllib.request
base, sweep, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
stop = threading.Event()
def client(k):
    i = k  # staggered
    while not stop.is_set():
        paths = ["api/sweeps/" + sweep]
        if i % 5 == 0:
            paths += ["api/sweeps/%s/%s" % (sweep, p) for p in (
                "curves?metric=train", "cells", "compare?metric=train&by=lambda",
                "jobs?state=failed&limit=200", "workers")]
        for p in paths:
            try:
                urllib.request.urlopen(base + p, timeout=10).read()
            except Exception:
                pass
        i += 1
        stop.wait(1.0)
for k in range(n):
    threading.Thread(target=client, args=(k,), daemon=True).start()
sys.stdin.read()
stop.set()
EOF
port=$(( 20000 + RANDOM % 20000 ))
with=() without=() with_cpu=() without_cpu=()
for r in $(seq "$runs"); do
  for mode in without with; do
    rm -f "$tmp/run.db"*
    poller=""
    if [ "$mode" = with ]; then
      mkfifo "$tmp/fifo.$r"
      python3 "$tmp/poll.py" "http://127.0.0.1:$port/" "$sweep" "$clients" < "$tmp/fifo.$r" &
      poller=$!
      exec 9> "$tmp/fifo.$r"
    fi
    t0=$(bench_now)
    # CPU seconds of the sweep: the coordinator (with its dashboard) and its local workers.
    TIMEFORMAT='%U %S'
    { time "$coord" sweep "$tmp/fig1.toml" --db "$tmp/run.db" --dashboard "$port" -q \
        > /dev/null 2> "$tmp/sweep.err"; } 2> "$tmp/cpu"
    wall=$(bench_seconds_since "$t0")
    client_cpu=""
    if [ -n "$poller" ]; then
      client_cpu=", the pollers' own CPU $(awk -v t="$(getconf CLK_TCK)" \
        '{printf "%.1f s", ($14 + $15) / t}' "/proc/$poller/stat")"
      exec 9>&-; wait "$poller" || true; rm -f "$tmp/fifo.$r"
    fi
    cpu=$(awk '{print $1 + $2}' "$tmp/cpu")
    echo "  fig1 sweep $mode $clients pollers: $wall s, CPU $cpu s$client_cpu" \
      "(load $(cut -d" " -f1 /proc/loadavg))"
    if [ "$mode" = with ]; then with+=("$wall"); with_cpu+=("$cpu"); else
      without+=("$wall"); without_cpu+=("$cpu"); fi
  done
done
w=$(printf '%s\n' "${with[@]}" | bench_median)
wo=$(printf '%s\n' "${without[@]}" | bench_median)
printf 'fig1 sweep: %.2f s without pollers, %.2f s with %d (medians of %d): %+.1f %%\n' \
  "$wo" "$w" "$clients" "$runs" "$(awk -v a="$w" -v b="$wo" 'BEGIN {print (a / b - 1) * 100}')"
cw=$(printf '%s\n' "${with_cpu[@]}" | bench_median)
cwo=$(printf '%s\n' "${without_cpu[@]}" | bench_median)
printf 'fig1 sweep CPU (coordinator with its dashboard, and workers): %.1f s without, %.1f s with: %+.1f %%\n' \
  "$cwo" "$cw" "$(awk -v a="$cw" -v b="$cwo" 'BEGIN {print (a / b - 1) * 100}')"
