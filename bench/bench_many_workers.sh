#!/usr/bin/env bash
# dpw-bench-many-workers: many one-slot workers, standalone dpw-worker processes, and one
# coordinator. For each N and run (a fresh DB and, unless --insecure, fresh DDS Security
# material shared by all workers):
#   1. N workers start, no coordinator; once every one is serving (its --heartbeat file
#      exists): their CPU over --idle seconds, resident memory per worker (RSS and PSS),
#      packets they send in that time (discovery and lease traffic: nothing else is sent)
#   2. a coordinator runs J one-episode Treasure Hunt jobs (--jobs): seconds from its start
#      until every worker is serving in its view (all N in its DB's workers table), jobs/s
#      over its whole run, its CPU-s per job and its peak RSS
#   3. a coordinator holding one long job (episodes of 10^8 steps, no treasure in reach:
#      no report for seconds) on one worker: CPU of the other N-1 workers and
#      of the coordinator over --idle seconds, and the packets sent
# Prints one table, the median of the runs for each figure.
# Usage: bench/bench_many_workers.sh [BUILD_DIR] [--n "16 64 256"] [--runs R] [--jobs J]
#          [--idle S] [--mode loopback|netns] [--insecure]
#   loopback: every process on the loopback interface of one network namespace made for
#     the run (its traffic is counted apart from the machine's; without root, or without
#     iproute2, the machine's own loopback, whose counters other processes share);
#   (DPW_BENCH_WORKER_ARGS and DPW_BENCH_COORDINATOR_ARGS: more options for each, e.g. to
#   measure an older build whose default participant indices are too few)
#   netns: 8 namespace "hosts" on a bridge (10.0.0.1-8, the coordinator on host 1, the
#     workers round-robin over all 8), unicast discovery to the 8 hosts (--peer). Needs
#     root and iproute2.
set -euo pipefail
# shellcheck source=bench/lib.sh
source "$(dirname "$0")/lib.sh"
ns_list="16 64 256"
runs=3
jobs=10000
idle=10
mode=loopback
insecure=0
bench_parse_args ns_list=--n jobs=--jobs idle=--idle mode=--mode insecure=--insecure! -- "$@"
case "$mode" in loopback|netns) ;; *) echo "error: --mode $mode: must be loopback or netns" >&2; exit 2 ;; esac
bench_programs worker
bench_need sqlite3 "needs the sqlite3 shell (apt-get install sqlite3)"
ip=$(command -v ip || true)
if [ "$mode" = netns ] && { [ -z "$ip" ] || [ "$(id -u)" != 0 ]; }; then
  echo "error: --mode netns needs root and iproute2's ip" >&2; exit 2
fi
hz=$(getconf CLK_TCK)
domain=93
work=$(mktemp -d)
pids=()
namespaces=()
cleanup() {
  for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  for n in "${namespaces[@]}"; do "$ip" netns del "$n" 2>/dev/null || true; done
  rm -rf "$work"
}
trap cleanup EXIT
bench_loopback_only DPW_SECURITY DPW_HEARTBEAT
bench_machine_line
# cpu_ticks PID... → user + system clock ticks of those processes (0 for a gone one)
cpu_ticks() {
  local s=0 p f
  for p in "$@"; do
    if read -r -a f < "/proc/$p/stat" 2>/dev/null; then s=$((s + f[13] + f[14])); fi
  done
  echo "$s"
}
# mem_kb FIELD PID... → the sum of smaps_rollup's FIELD (Rss, Pss) in kB
mem_kb() {
  local field=$1 s=0 p v
  shift
  for p in "$@"; do
    v=$(awk -v f="$field:" '$1 == f { print $2 }' "/proc/$p/smaps_rollup" 2>/dev/null || true)
    s=$((s + ${v:-0}))
  done
  echo "$s"
}

# Hosts: in loopback mode one namespace (or none), in netns mode 8 on a bridge.
hosts=()
addr_of() { echo "10.0.0.$1"; }
tag=dpwbm$$
if [ "$mode" = netns ]; then
  "$ip" netns add "${tag}br"; namespaces+=("${tag}br")
  "$ip" -n "${tag}br" link set lo up
  "$ip" -n "${tag}br" link add br0 type bridge mcast_snooping 0
  "$ip" -n "${tag}br" link set br0 up
  for i in 1 2 3 4 5 6 7 8; do
    h=${tag}h$i
    "$ip" netns add "$h"; namespaces+=("$h")
    "$ip" -n "${tag}br" link add "p$i" type veth peer name eth0 netns "$h"
    "$ip" -n "${tag}br" link set "p$i" master br0 up
    "$ip" -n "$h" link set lo up
    "$ip" -n "$h" addr add "$(addr_of "$i")/24" dev eth0
    "$ip" -n "$h" link set eth0 up
    hosts+=("$h")
  done
elif [ -n "$ip" ] && [ "$(id -u)" = 0 ] && "$ip" netns add "${tag}lo" 2>/dev/null; then
  namespaces+=("${tag}lo")
  "$ip" -n "${tag}lo" link set lo up
  hosts+=("${tag}lo")
else
  hosts+=("")
  echo "# note: on the machine's own loopback: the packet counts include other processes'" >&2
fi
in_host() {  # in_host I CMD... : runs CMD in host I's namespace (0-based)
  local h=${hosts[$1]}
  shift
  if [ -n "$h" ]; then exec "$ip" netns exec "$h" "$@"; else exec "$@"; fi
}
# tx_packets → packets sent by every host's interfaces (lo, eth0) so far
tx_packets() {
  local s=0 h dev v
  for h in "${hosts[@]}"; do
    for dev in lo eth0; do
      if [ -n "$h" ]; then
        v=$("$ip" netns exec "$h" cat "/sys/class/net/$dev/statistics/tx_packets" 2>/dev/null || true)
      else
        v=$(cat "/sys/class/net/$dev/statistics/tx_packets" 2>/dev/null || true)
        [ "$dev" = lo ] || v=0
      fi
      s=$((s + ${v:-0}))
    done
  done
  echo "$s"
}
dds_args() {  # the DDS options of a process of host I
  if [ "$mode" = netns ]; then
    local a=(--interface eth0) i
    for i in 1 2 3 4 5 6 7 8; do a+=(--peer "$(addr_of "$i")"); done
    echo "${a[@]}"
  elif [ "$1" = worker ]; then
    echo --loopback
  fi
}

bench_tiny_spec "$work/tiny.toml" "$jobs"
cat > "$work/hold.toml" <<TOML
name = "hold"
task = "treasure_hunt"
seeds = 1
episodes = 1000
job_timeout = 100000.0
[params]
lambda = 0.0
max_steps = 100000000
treasure_x = 1000000.0
treasure_y = 1000000.0
TOML

# start_workers N → fills $work/wpids; every worker touches $work/hb/I while serving
start_workers() {
  local n=$1 i h
  rm -rf "$work/hb"; mkdir -p "$work/hb"
  : > "$work/wpids"
  for i in $(seq "$n"); do
    h=$(( (i - 1) % ${#hosts[@]} ))
    # shellcheck disable=SC2046  # dds_args: words
    # shellcheck disable=SC2086  # DPW_BENCH_WORKER_ARGS: options
    (in_host "$h" "$worker" --slots 1 --domain "$domain" --quiet "${wsec[@]}" \
       --heartbeat "$work/hb/$i" $(dds_args worker) ${DPW_BENCH_WORKER_ARGS:-}) \
       > /dev/null 2>> "$work/workers.err" &
    echo $! >> "$work/wpids"
    pids+=($!)
  done
}
# wait_for COUNT_CMD N TIMEOUT [PID] → seconds until COUNT_CMD prints N, or "nan" after
# TIMEOUT seconds or once process PID is gone
wait_for() {
  local t0 c
  t0=$(bench_now)
  while :; do
    c=$(eval "$1" 2>/dev/null || echo 0)
    [ "${c:-0}" -ge "$2" ] && { awk -v a="$t0" -v b="$(bench_now)" 'BEGIN { printf "%.2f", b - a }'; return; }
    if [ -n "${4:-}" ] && ! kill -0 "$4" 2>/dev/null; then echo nan; return; fi
    awk -v a="$t0" -v b="$(bench_now)" -v t="$3" 'BEGIN { exit !(b - a > t) }' && { echo nan; return; }
    sleep 0.05
  done
}
stop_all() {
  local p
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do
    for _ in $(seq 100); do kill -0 "$p" 2>/dev/null || break; sleep 0.05; done
    kill -9 "$p" 2>/dev/null || true
  done
  wait 2>/dev/null || true
  pids=()
}

declare -A fig
figures=(up idle_cpu rss pss pkt_idle serve jps cpu_job crss idle_cpu_c ccpu pkt_c)
for n in $ns_list; do
  for f in "${figures[@]}"; do fig[$f]=""; done
  for r in $(seq "$runs"); do
    rm -rf "$work/pki" "$work"/db* "$work/workers.err"
    wsec=(--service bench)
    csec=(--service bench --insecure)
    if [ "$insecure" = 0 ]; then
      "$coord" security create "$work/pki" --service bench --worker w > /dev/null
      wsec=(--security "$work/pki/worker-w")
      csec=(--security "$work/pki/coordinator")
    fi
    # 1. N workers, no coordinator
    t0=$(bench_now)
    start_workers "$n"
    mapfile -t wp < "$work/wpids"
    up=$(wait_for "ls $work/hb | wc -l" "$n" 120)
    sleep 1  # the start-up's last CPU out of the window
    c0=$(cpu_ticks "${wp[@]}"); p0=$(tx_packets)
    sleep "$idle"
    c1=$(cpu_ticks "${wp[@]}"); p1=$(tx_packets)
    fig[up]+="$up "
    fig[idle_cpu]+="$(awk -v a="$c0" -v b="$c1" -v hz="$hz" 'BEGIN { print (b - a) / hz }') "
    fig[rss]+="$(awk -v s="$(mem_kb Rss "${wp[@]}")" -v n="$n" 'BEGIN { print s / n / 1024 }') "
    fig[pss]+="$(awk -v s="$(mem_kb Pss "${wp[@]}")" -v n="$n" 'BEGIN { print s / n / 1024 }') "
    fig[pkt_idle]+="$((p1 - p0)) "
    # 2. a coordinator runs the tiny jobs
    t1=$(bench_now)
    # shellcheck disable=SC2046,SC2086  # dds_args: words; DPW_BENCH_COORDINATOR_ARGS: options
    (in_host 0 /usr/bin/time -f "%U %S %M" -o "$work/ctime" "$coord" sweep "$work/tiny.toml" \
       --db "$work/db" --local-workers 0 --domain "$domain" --quiet "${csec[@]}" \
       $(dds_args coordinator) ${DPW_BENCH_COORDINATOR_ARGS:-}) > "$work/c.out" 2> "$work/c.err" &
    cp=$!
    pids+=("$cp")
    wait "$cp" || { echo "error: the sweep failed (N=$n):" >&2; tail -5 "$work/c.err" >&2; exit 1; }
    t2=$(bench_now)
    # Each worker's first_seen: when the coordinator first heard of it (ms resolution).
    read -r seen last < <(sqlite3 -separator ' ' "$work/db" \
      "SELECT COUNT(*), (julianday(MAX(first_seen)) - 2440587.5) * 86400 FROM workers")
    if [ "$seen" = "$n" ]; then
      fig[serve]+="$(awk -v a="$t1" -v b="$last" 'BEGIN { print b - a }') "
    else
      fig[serve]+="nan "  # the jobs were done before all were seen
      echo "# N=$n run $r: the coordinator saw $seen of $n workers" >&2
    fi
    fig[jps]+="$(awk -v a="$t1" -v b="$t2" -v j="$jobs" 'BEGIN { print j / (b - a) }') "
    read -r cu cs cm < "$work/ctime"
    fig[cpu_job]+="$(awk -v u="$cu" -v s="$cs" -v j="$jobs" 'BEGIN { print (u + s) / j * 1e6 }') "
    fig[crss]+="$((cm / 1024)) "
    done_jobs=$(sqlite3 "$work/db" "SELECT COUNT(*) FROM jobs WHERE state = 'done'")
    [ "$done_jobs" = "$jobs" ] || { echo "error: $done_jobs of $jobs jobs done (N=$n)" >&2; exit 1; }
    # 3. a coordinator holding one long job
    rm -f "$work"/db*
    # shellcheck disable=SC2046
    # shellcheck disable=SC2086
    (in_host 0 "$coord" sweep "$work/hold.toml" --db "$work/db" --local-workers 0 \
       --domain "$domain" --quiet "${csec[@]}" $(dds_args coordinator) \
       ${DPW_BENCH_COORDINATOR_ARGS:-}) > /dev/null 2>&1 &
    cp=$!
    pids+=("$cp")
    wait_for "sqlite3 $work/db 'SELECT COUNT(*) FROM workers'" "$n" 120 "$cp" > /dev/null
    sleep 1
    c0=(); for p in "${wp[@]}"; do c0+=("$(cpu_ticks "$p")"); done
    k0=$(cpu_ticks "$cp"); p0=$(tx_packets)
    sleep "$idle"
    c1=(); for p in "${wp[@]}"; do c1+=("$(cpu_ticks "$p")"); done
    k1=$(cpu_ticks "$cp"); p1=$(tx_packets)
    # the busy worker is the one that used most CPU: left out
    fig[idle_cpu_c]+="$(for i in "${!wp[@]}"; do echo $((c1[i] - c0[i])); done |
      sort -n | awk -v hz="$hz" '{ v[NR] = $1; s += $1 } END { print (s - v[NR]) / hz }') "
    fig[ccpu]+="$(awk -v a="$k0" -v b="$k1" -v hz="$hz" 'BEGIN { print (b - a) / hz }') "
    fig[pkt_c]+="$((p1 - p0)) "
    stop_all
    echo "# N=$n run $r done in $(awk -v a="$t0" -v b="$(bench_now)" 'BEGIN { printf "%.0f", b - a }') s; load $(bench_load)" >&2
  done
  m() { printf '%s\n' ${fig[$1]} | bench_median; }
  rows+=("$(printf '%5d %8.2f %9.2f %8.1f %8.1f %9.0f %9.2f %8.0f %8.0f %8.0f %10.2f %9.2f %9.0f' "$n" \
    "$(m up)" "$(m idle_cpu)" "$(m rss)" "$(m pss)" "$(m pkt_idle)" "$(m serve)" "$(m jps)" \
    "$(m cpu_job)" "$(m crss)" "$(m idle_cpu_c)" "$(m ccpu)" "$(m pkt_c)")")
done
sec=secure; [ "$insecure" = 1 ] && sec="--insecure"
echo "# dpw-bench-many-workers: $mode, $sec, ${#hosts[@]} host(s), $(nproc) cores, $runs run(s) (median), $jobs tiny jobs, idle windows $idle s; load at the end $(bench_load)"
echo "#    N: workers; up: s until all serve (heartbeat); idle: CPU-s of all workers in the window, no coordinator;"
echo "#    RSS/PSS: MB per worker; pkts: packets sent in the window; serve: s from the coordinator's start until"
echo "#    all N are in its DB; jobs/s over its run; us/job: its CPU per job; cRSS: its peak MB; then with a"
echo "#    coordinator holding one job: CPU-s of the N-1 idle workers, of the coordinator, packets sent"
printf '%5s %8s %9s %8s %8s %9s %9s %8s %8s %8s %10s %9s %9s\n' N up idle_cpu RSS PSS pkts \
  serve jobs/s us/job cRSS idle_cpu_c coord_cpu pkts_c
printf '%s\n' "${rows[@]}"
