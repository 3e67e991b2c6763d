#!/usr/bin/env bash
#SBATCH --job-name=dpwsweep
#SBATCH --output=dpwsweep-%j.out
# A dpwsweep sweep on one Slurm allocation: the coordinator in this batch step on the
# first node, one dpw-worker per node (one srun step) with one slot per allocated CPU,
# DDS by unicast between the allocation's nodes (no multicast), DDS Security by default,
# the results DB in the submit directory. If the DB already holds the spec's sweep, it
# is resumed: submit the same command again after an allocation ended early.
#
# Usage: sbatch [SBATCH OPTIONS] scripts/slurm/sweep.sbatch SPEC [DB]
#   SPEC  sweep spec (TOML), or $DPW_SPEC; none: resume the sweep $DPW_SWEEP of DB
#   DB    results DB, or $DPW_DB; default: results.db in the submit directory
# Environment (all optional; sbatch passes the submitting shell's environment on):
#   DPW_BIN           folder with dpw-coordinator and dpw-worker (default: from PATH)
#   DPW_INTERFACE     network interface (name or address) for DDS on every node
#                     (default: the interface of the route to another node of the job)
#   DPW_PEERS         space-separated addresses or names for unicast discovery
#                     (default: each node's NodeAddr as `scontrol show node` gives it)
#   DPW_DOMAIN        DDS domain id (default 0)
#   DPW_SERVICE       service (DDS partition) (default: slurm-JOBID, or the PKI's)
#   DPW_INSECURE=1    no DDS Security (anyone on the nodes' network can read and join)
#   DPW_PKI           DDS Security folder (default: DB.pki), made on first use
#   DPW_SLOTS         job slots per worker (default: the CPUs of the job on its node)
#   DPW_COORDINATOR_ARGS, DPW_WORKER_ARGS   more options for either (word-split)
# See docs/deploy.md, section "Slurm".
set -euo pipefail

say() { echo "sweep.sbatch: $*"; }
die() {
  echo "sweep.sbatch: error: $*" >&2
  exit 2
}

[ -n "${SLURM_JOB_ID:-}" ] || die "not inside a Slurm job: submit this script with sbatch"
spec=${1:-${DPW_SPEC:-}}
db=${2:-${DPW_DB:-${SLURM_SUBMIT_DIR:-$PWD}/results.db}}
case $db in /*) ;; *) db=$PWD/$db ;; esac

bin_of() {
  if [ -n "${DPW_BIN:-}" ]; then echo "$DPW_BIN/$1"; else command -v "$1" || echo "$1"; fi
}
coordinator=$(bin_of dpw-coordinator)
worker=$(bin_of dpw-worker)
[ -x "$coordinator" ] || die "dpw-coordinator not found (put it on PATH or set DPW_BIN)"
[ -x "$worker" ] || die "dpw-worker not found (put it on PATH or set DPW_BIN)"

# One job per DB at a time (the lock file lives beside the DB, on its file system).
exec 9> "$db.lock" || die "cannot write $db.lock (is the DB's folder writable?)"
lock=0
flock -n -E 75 9 || lock=$?
case $lock in
  0) ;;
  75) die "another job is running a sweep of $db (lock $db.lock)" ;;
  *) say "warning: cannot lock $db.lock (a file system without locks?): going on unlocked" ;;
esac

# The sweep: the spec's top-level `name`; if the DB holds it, resume it.
sweep=${DPW_SWEEP:-}
if [ -n "$spec" ]; then
  [ -f "$spec" ] || die "no spec file $spec"
  sweep=$(awk '/^[[:space:]]*\[/ { exit }
               match($0, /^[[:space:]]*name[[:space:]]*=[[:space:]]*["'"'"']/) {
                 v = substr($0, RLENGTH + 1); q = substr($0, RLENGTH, 1)
                 print substr(v, 1, index(v, q) - 1); exit }' "$spec")
fi
mode=sweep
if [ -n "$sweep" ] && [ -f "$db" ] &&
  status=$("$coordinator" status --db "$db" --sweep "$sweep" -q 2> /dev/null); then
  mode=resume
  # Nothing left to do (a job queued behind the one that finished it): report, exit.
  if head -n 1 <<< "$status" | grep -q "^sweep $sweep (.*): done$"; then
    say "$db: sweep $sweep is done already"
    echo "$status"
    exit 0
  fi
elif [ -z "$spec" ]; then
  die "no SPEC given and no sweep '${sweep}' in $db (give a spec, or DPW_SWEEP with a DB that has it)"
fi

# The nodes, and the addresses every process discovers by unicast.
mapfile -t nodes < <(scontrol show hostnames "$SLURM_JOB_NODELIST")
[ "${#nodes[@]}" -gt 0 ] || die "no nodes in SLURM_JOB_NODELIST='${SLURM_JOB_NODELIST:-}'"
if [ -n "${DPW_PEERS:-}" ]; then
  read -r -a peers <<< "$DPW_PEERS"
else
  peers=()
  for n in "${nodes[@]}"; do
    a=$(scontrol show node -o "$n" | sed -n 's/.*[[:space:]]NodeAddr=\([^[:space:]]*\).*/\1/p')
    peers+=("${a:-$n}")
  done
fi

# Prints "INTERFACE PEER..." for DDS on this host: DPW_INTERFACE if set, else the
# interface of the route to the first peer that is not this host. When every peer is
# this host (a one-node job), DDS stays on loopback: "lo 127.0.0.1".
dpw_network() {
  local p ip route iface='' remote=0
  for p in "$@"; do
    ip=$(getent ahostsv4 "$p" | awk 'NR == 1 { print $1 }')
    [ -n "$ip" ] || { echo "cannot resolve peer $p" >&2; return 1; }
    route=$(ip -o route get "$ip") || return 1
    case $route in local\ *) continue ;; esac
    iface=$(sed -n 's/.* dev \([^[:space:]]*\).*/\1/p' <<< "$route")
    remote=1
    break
  done
  if [ -n "${DPW_INTERFACE:-}" ]; then
    echo "$DPW_INTERFACE $*"
  elif [ "$remote" = 1 ]; then
    echo "$iface $*"
  else
    echo "lo 127.0.0.1"
  fi
}

# DDS Security (default): one CA per DB, a bundle per node name, made here on first use
# and read by each node's worker from this (shared) folder.
domain=${DPW_DOMAIN:-0}
common=(--domain "$domain")
coord_extra=()
if [ "${DPW_INSECURE:-0}" = 1 ]; then
  unset DPW_SECURITY
  common+=(--service "${DPW_SERVICE:-slurm-$SLURM_JOB_ID}")
  coord_extra+=(--insecure)
  worker_security=
  say "DDS Security off (DPW_INSECURE=1): anyone on the nodes' network can read and join"
else
  pki=${DPW_PKI:-$db.pki}
  case $pki in /*) ;; *) pki=$PWD/$pki ;; esac
  if [ ! -d "$pki" ]; then
    args=()
    for n in "${nodes[@]}"; do args+=(--worker "$n"); done
    "$coordinator" security create "$pki" --service "${DPW_SERVICE:-slurm-$SLURM_JOB_ID}" \
      "${args[@]}" > /dev/null || die "security create $pki failed"
    say "DDS Security: made $pki (CA, coordinator, ${#nodes[@]} worker bundles)"
  fi
  for n in "${nodes[@]}"; do
    [ -d "$pki/worker-$n" ] || "$coordinator" security add-worker "$pki" "$n" > /dev/null ||
      die "security add-worker $pki $n failed"
  done
  [ -z "${DPW_SERVICE:-}" ] || common+=(--service "$DPW_SERVICE")
  coord_extra+=(--security "$pki/coordinator")
  worker_security=$pki
fi

net=$(dpw_network "${peers[@]}") || die "cannot choose a network interface for ${peers[*]}"
read -r iface net_peers <<< "$net"
[ -n "$iface" ] || die "no route to the peers ${peers[*]}: set DPW_INTERFACE"
if [ "${#nodes[@]}" -gt 1 ] && [ "$iface" = lo ] && [ -z "${DPW_INTERFACE:-}" ]; then
  die "the route to the other nodes is on loopback (NodeAddr of this node?): set DPW_INTERFACE"
fi
peer_args=()
for p in $net_peers; do peer_args+=(--peer "$p"); done
say "job $SLURM_JOB_ID: ${#nodes[@]} node(s) ${nodes[*]}; DDS domain $domain on $iface, peers $net_peers"

# The workers: one task per node, all of the job's CPUs on it (Slurm's default for a
# step without --exact), one slot per CPU. Each task picks its own interface.
# shellcheck disable=SC2016  # expanded by the task's shell, on its node
worker_task='set -eu
net=$(dpw_network $DPW_SLURM_PEERS)
read -r iface net_peers <<< "$net"
slots=${DPW_SLOTS:-${SLURM_CPUS_ON_NODE:-1}}
set -- --slots "$slots" --interface "$iface"
for p in $net_peers; do set -- "$@" --peer "$p"; done
[ -z "$DPW_SLURM_PKI" ] || set -- "$@" --security "$DPW_SLURM_PKI/worker-$SLURMD_NODENAME"
echo "sweep.sbatch: worker on $SLURMD_NODENAME: $slots slots, DDS on $iface"
exec "$DPW_SLURM_WORKER" $DPW_SLURM_COMMON "$@" ${DPW_WORKER_ARGS:-}'
export DPW_SLURM_PEERS="${peers[*]}" DPW_SLURM_PKI="$worker_security" \
  DPW_SLURM_WORKER="$worker" DPW_SLURM_COMMON="${common[*]}"

# Sends SIGTERM to the workers' tasks: each reports its running jobs interrupted and
# exits. (SIGTERM to srun itself would kill the step with SIGKILL at once.)
stop_workers() {
  local step
  step=$(squeue -h -s -j "$SLURM_JOB_ID" -o '%i %j' 2> /dev/null | awk '$2 == "dpw-workers" { print $1 }')
  if [ -n "$step" ]; then scancel --signal=TERM "$step" 2> /dev/null || true; fi
}
# scancel, the time limit or a preemption: Slurm signals every process of the job; pass
# it on (also when only this shell is signalled, --signal=B:TERM), so that the
# coordinator marks the sweep interrupted and the workers stop.
coord=
stopping=0
trap 'stopping=1; [ -z "$coord" ] || kill -TERM "$coord" 2> /dev/null || true; stop_workers' TERM INT

srun --job-name=dpw-workers --nodes="${#nodes[@]}" --ntasks="${#nodes[@]}" --ntasks-per-node=1 \
  --kill-on-bad-exit=0 bash -c "$(declare -f dpw_network); $worker_task" &
workers=$!

# The coordinator, here on the first node, beside its worker (it needs little CPU).
if [ "$mode" = resume ]; then
  say "$db holds sweep $sweep: resuming it"
  cmd=("$coordinator" resume --db "$db" --sweep "$sweep")
else
  cmd=("$coordinator" sweep "$spec" --db "$db")
fi
# shellcheck disable=SC2206  # DPW_COORDINATOR_ARGS is split into words on purpose
cmd+=(--local-workers 0 --interface "$iface" "${peer_args[@]}" "${common[@]}"
  "${coord_extra[@]}" ${DPW_COORDINATOR_ARGS:-})
"${cmd[@]}" &
coord=$!

# Until the coordinator exits. Should every worker exit first (a bad option, a missing
# binary or bundle on the nodes), nothing could run the jobs: stop the coordinator.
rc=0
workers_alive=1
while :; do
  ended=
  status=0
  wait -n -p ended "$coord" "$workers" || status=$?
  if [ "$ended" = "$coord" ]; then
    rc=$status
    break
  elif [ "$ended" = "$workers" ]; then
    workers_alive=0
    [ "$stopping" = 1 ] ||
      say "error: the workers' step ended (status $status) while the sweep runs; stopping it"
    kill -TERM "$coord" 2> /dev/null || true
    wait "$coord" || rc=$?
    break
  fi  # else a trapped signal interrupted the wait: wait again
done
# The workers serve until stopped: the sweep is over, stop them (within a minute, else
# their step is killed).
if [ "$workers_alive" = 1 ]; then
  stop_workers
  deadline=$((SECONDS + 60))
  while kill -0 "$workers" 2> /dev/null && [ "$SECONDS" -lt "$deadline" ]; do sleep 0.2; done
  kill -TERM "$workers" 2> /dev/null || true
  wait "$workers" 2> /dev/null || true
fi
say "coordinator exited with status $rc"
exit "$rc"
