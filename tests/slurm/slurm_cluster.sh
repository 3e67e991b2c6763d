# shellcheck shell=bash
# Sourced by slurm_test.sh: a private Slurm cluster on this machine, as root, with every
# file under one folder (the machine's /etc/munge and /etc/slurm are not used).
#   slurm_up DIR          one node, this host (NodeAddr 127.0.0.1, 2 CPUs)
#   slurm_up_netns DIR N  N nodes dpwn1..dpwnN (1 CPU each), each slurmd in a network
#                         namespace of its own (10.0.0.I on a bridge of the test's own)
#                         and a UTS namespace with that host name; slurmctld in dpwn1's
#   in_cluster CMD…       runs a Slurm client command where slurmctld can be reached
#   slurm_down            cancels the jobs, stops every daemon by its pid file, deletes
#                         the namespaces
# Both start munged (its own key and socket), write DIR/slurm.conf (state, spool, pid
# and log files under DIR, ports of their own), export SLURM_CONF and wait (deadline)
# for every node to be idle. DIR's parents must be open to others (munged runs as user
# munge).

# Prints why a Slurm cluster cannot run here (empty when it can).
slurm_missing() {
  [ "$(id -u)" = 0 ] || { echo "needs root (slurmd runs as root)"; return; }
  local b
  for b in munged mungekey slurmctld slurmd sbatch squeue scontrol scancel sinfo; do
    command -v "$b" > /dev/null || [ -x "/usr/sbin/$b" ] ||
      { echo "$b not installed (Debian: slurmctld slurmd slurm-client munge)"; return; }
  done
  id munge > /dev/null 2>&1 || { echo "no user munge (Debian package munge)"; return; }
}

# Prints a TCP port that nothing listens on, starting the search at $1.
free_port() {
  local p=$1
  while ss -Hltn "sport = :$p" | grep -q .; do p=$((p + 1)); done
  echo "$p"
}

SLURM_DIR=
SLURM_NETNS=()  # the namespaces slurm_up_netns made, the bridge's first

in_cluster() {
  if [ ${#SLURM_NETNS[@]} -gt 1 ]; then
    nsenter --net="/run/netns/${SLURM_NETNS[1]}" "$@"
  else
    "$@"
  fi
}

# Starts munged with a new key under $1/munge and its socket in $1/munge-run.
start_munged() {
  local dir=$1
  mkdir -p "$dir/munge" "$dir/munge-run" "$dir/state" "$dir/log"
  chmod 755 "$dir"
  runuser -u munge -- test -x "$dir" ||
    { echo "user munge cannot enter $dir (a parent folder is closed to others)" >&2; return 1; }
  chown munge:munge "$dir/munge" "$dir/munge-run"
  chmod 700 "$dir/munge"
  chmod 755 "$dir/munge-run"  # munged wants its socket's folder open to all (execute)
  runuser -u munge -- mungekey --create --keyfile "$dir/munge/munge.key" ||
    { echo "mungekey failed" >&2; return 1; }
  runuser -u munge -- munged --socket "$dir/munge-run/munge.socket" \
    --key-file "$dir/munge/munge.key" --pid-file "$dir/munge-run/munged.pid" \
    --log-file "$dir/munge/munged.log" --seed-file "$dir/munge/munged.seed" ||
    { cat "$dir/munge/munged.log" >&2; return 1; }
}

# Writes $1/slurm.conf: controller "$2" ("NAME(ADDR)"), ports $3 and $4, then the
# NodeName lines on stdin.
write_slurm_conf() {
  local dir=$1
  cat > "$dir/slurm.conf" << EOC
ClusterName=dpwtest
SlurmctldHost=$2
SlurmctldPort=$3
SlurmdPort=$4
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge-run/munge.socket
CredType=cred/munge
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
KillWait=5
MinJobAge=600
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool-%n
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd-%n.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd-%n.log
$(cat)
PartitionName=dpw Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOC
  export SLURM_CONF=$dir/slurm.conf
}

# Waits (30 s) until sinfo shows $1 nodes, all idle.
wait_idle() {
  local deadline=$((SECONDS + 30)) states=
  while [ $SECONDS -lt $deadline ]; do
    states=$(in_cluster sinfo -h -N -o %T 2> /dev/null | sort | uniq -c | tr -s ' ')
    [ "$states" = " $1 idle" ] && return 0
    sleep 0.2
  done
  echo "the nodes are not idle after 30 s (sinfo: '$states')" >&2
  tail -n 20 "$SLURM_DIR"/log/*.log >&2
  return 1
}

slurm_up() {
  local dir=$1 host ctld_port slurmd_port
  PATH=$PATH:/usr/sbin
  SLURM_DIR=$dir
  host=$(hostname -s)
  start_munged "$dir" || return 1
  mkdir -p "$dir/spool-$host"
  ctld_port=$(free_port $((16800 + $$ % 500 * 4)))
  slurmd_port=$(free_port $((ctld_port + 1)))
  write_slurm_conf "$dir" "$host(127.0.0.1)" "$ctld_port" "$slurmd_port" \
    <<< "NodeName=$host NodeAddr=127.0.0.1 CPUs=2 RealMemory=8000 State=UNKNOWN"
  slurmctld -f "$SLURM_CONF" || { cat "$dir/log/slurmctld.log" >&2; return 1; }
  slurmd -f "$SLURM_CONF" || { cat "$dir/log/slurmd-$host.log" >&2; return 1; }
  wait_idle 1
}

# Deletes namespaces of earlier runs whose test process is gone (a SIGKILLed run).
remove_stale_netns() {
  local ns pid
  for ns in $(ip netns list | awk '{ print $1 }' | grep '^dpwsl[0-9]*[a-z]' || true); do
    pid=${ns#dpwsl}
    pid=${pid%%[a-z]*}
    kill -0 "$pid" 2> /dev/null || ip netns del "$ns" 2> /dev/null || true
  done
}

slurm_up_netns() {
  local dir=$1 n=$2 i ns base nodes=
  PATH=$PATH:/usr/sbin
  SLURM_DIR=$dir
  remove_stale_netns
  base=dpwsl$$
  ip netns add "${base}br" || { echo "ip netns add failed" >&2; return 1; }
  SLURM_NETNS=("${base}br")
  ip -n "${base}br" link set lo up
  ip -n "${base}br" link add br0 type bridge
  ip -n "${base}br" link set br0 up
  for i in $(seq "$n"); do
    ns=${base}n$i
    ip netns add "$ns" || return 1
    SLURM_NETNS+=("$ns")
    ip -n "${base}br" link add "p$i" type veth peer name eth0 netns "$ns" &&
      ip -n "${base}br" link set "p$i" master br0 up &&
      ip -n "$ns" link set lo up &&
      ip -n "$ns" addr add "10.0.0.$i/24" dev eth0 &&
      ip -n "$ns" link set eth0 up || return 1
    nodes+="NodeName=dpwn$i NodeAddr=10.0.0.$i CPUs=1 RealMemory=4000 State=UNKNOWN"$'\n'
    mkdir -p "$dir/spool-dpwn$i"
  done
  start_munged "$dir" || return 1
  # Fresh network namespaces: every port is free there.
  write_slurm_conf "$dir" "$(hostname -s)(10.0.0.1)" 16817 16818 <<< "${nodes%$'\n'}"
  in_cluster slurmctld -f "$SLURM_CONF" || { cat "$dir/log/slurmctld.log" >&2; return 1; }
  # nsenter, not `ip netns exec`: that one remounts /sys, hiding the cgroups slurmd wants.
  for i in $(seq "$n"); do
    nsenter --net="/run/netns/${base}n$i" unshare --uts \
      bash -c "hostname dpwn$i && exec slurmd -f '$SLURM_CONF'" ||
      { cat "$dir/log/slurmd-dpwn$i.log" >&2; return 1; }
  done
  wait_idle "$n"
}

# Stops the daemons of the pid files "$@" (SIGTERM to all, then SIGKILL to those left
# after 15 s).
stop_by_pid_files() {
  local f pid pids=() deadline
  for f in "$@"; do
    [ -s "$f" ] || continue
    pid=$(cat "$f")
    kill -TERM "$pid" 2> /dev/null && pids+=("$pid")
  done
  deadline=$((SECONDS + 15))
  for pid in "${pids[@]}"; do
    while kill -0 "$pid" 2> /dev/null && [ $SECONDS -lt $deadline ]; do sleep 0.1; done
    kill -KILL "$pid" 2> /dev/null || true
  done
}

# Cancels this cluster's jobs (their steps' processes outlive slurmd), then stops the
# slurmds, slurmctld and munged (those slurm_up* started), then deletes the namespaces.
slurm_down() {
  local dir=$SLURM_DIR ns
  [ -n "$dir" ] || return 0
  if [ -s "$dir/slurmctld.pid" ] && [ -n "$(in_cluster squeue -h -o %i 2> /dev/null)" ]; then
    in_cluster scancel --user="$(id -un)" 2> /dev/null || true
    local wait_until=$((SECONDS + 20))
    while [ -n "$(in_cluster squeue -h -o %i 2> /dev/null)" ] && [ $SECONDS -lt $wait_until ]; do
      sleep 0.2
    done
  fi
  stop_by_pid_files "$dir"/slurmd-*.pid "$dir/slurmctld.pid"
  stop_by_pid_files "$dir/munge-run/munged.pid"
  for ns in "${SLURM_NETNS[@]}"; do ip netns del "$ns" 2> /dev/null || true; done
  SLURM_NETNS=()
  SLURM_DIR=
}
