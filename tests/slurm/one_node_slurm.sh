# shellcheck shell=bash
# Sourced by slurm_test.sh: a private one-node Slurm cluster on this machine, as root.
# slurm_up DIR starts munged (its own key and socket), slurmctld and slurmd with state,
# spool, pid and log files under DIR and ports of their own, exports SLURM_CONF, and
# waits (deadline) for the node to be idle; slurm_down stops each daemon by its pid file.
# DIR's parents must be open to others (munged runs as user munge).
# Nothing outside DIR is written; the machine's /etc/munge and /etc/slurm are not used.

# Prints why a one-node Slurm cannot run here (empty when it can).
slurm_missing() {
  [ "$(id -u)" = 0 ] || { echo "needs root (slurmd runs as root)"; return; }
  local b
  for b in munged mungekey slurmctld slurmd sbatch squeue scontrol scancel; do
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

slurm_up() {
  local dir=$1 host conf
  PATH=$PATH:/usr/sbin
  host=$(hostname -s)
  SLURM_DIR=$dir
  mkdir -p "$dir/munge" "$dir/munge-run" "$dir/state" "$dir/spool" "$dir/log"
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
  local ctld_port slurmd_port
  ctld_port=$(free_port $((16800 + $$ % 500 * 4)))
  slurmd_port=$(free_port $((ctld_port + 1)))
  conf=$dir/slurm.conf
  cat > "$conf" << EOF
ClusterName=dpwtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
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
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
NodeName=$host NodeAddr=127.0.0.1 CPUs=2 RealMemory=8000 State=UNKNOWN
PartitionName=dpw Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
  export SLURM_CONF=$conf
  slurmctld -f "$conf" || { cat "$dir/log/slurmctld.log" >&2; return 1; }
  slurmd -f "$conf" || { cat "$dir/log/slurmd.log" >&2; return 1; }
  local deadline=$((SECONDS + 30)) state=
  while [ $SECONDS -lt $deadline ]; do
    state=$(sinfo -h -N -o %T 2> /dev/null | head -n 1)
    [ "$state" = idle ] && return 0
    sleep 0.2
  done
  echo "the node is not idle after 30 s (state: '$state')" >&2
  tail -n 20 "$dir/log/slurmctld.log" "$dir/log/slurmd.log" >&2
  return 1
}

# Cancels this cluster's jobs (their steps' processes outlive slurmd), then stops slurmd,
# slurmctld and munged (those slurm_up started), each by its pid file.
slurm_down() {
  local dir=${SLURM_DIR:-}
  [ -n "$dir" ] || return 0
  local f pid
  if [ -s "$dir/slurmctld.pid" ] && [ -n "$(squeue -h -o %i 2> /dev/null)" ]; then
    scancel --user="$(id -un)" 2> /dev/null || true
    local wait_until=$((SECONDS + 20))
    while [ -n "$(squeue -h -o %i 2> /dev/null)" ] && [ $SECONDS -lt $wait_until ]; do sleep 0.2; done
  fi
  for f in "$dir/slurmd.pid" "$dir/slurmctld.pid" "$dir/munge-run/munged.pid"; do
    [ -s "$f" ] || continue
    pid=$(cat "$f")
    kill -TERM "$pid" 2> /dev/null || continue
    local deadline=$((SECONDS + 15))
    while kill -0 "$pid" 2> /dev/null && [ $SECONDS -lt $deadline ]; do sleep 0.1; done
    kill -KILL "$pid" 2> /dev/null || true
  done
}
