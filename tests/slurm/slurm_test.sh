#!/usr/bin/env bash
# ctest slurm_sweep: scripts/slurm/sweep.sbatch on real Slurm clusters that this script
# starts (munged, slurmctld, slurmd in a temporary folder, ports of their own) and stops.
# On a one-node cluster (this host, DDS on loopback):
# 1. A small spec, insecure: sbatch, wait for the job, check the DB and that its results,
#    curves and digests equal a local run's of the same spec. A job whose workers cannot
#    start fails at once.
# 2. A longer spec, DDS Security (the default), with the same command queued twice behind
#    it (--dependency=afterany): status through srun --overlap, a second run of the held
#    DB refused, scancel once a quarter of its jobs are done; the next job resumes and
#    finishes it (results equal a local run's), the last finds it done.
# 3. On a two-node cluster whose slurmds live in network namespaces of the test's own
#    (10.0.0.1-2 on a private bridge): a secure sweep over both nodes' eth0, peers from
#    the node list, a bundle per node, results equal to a local run's.
# DDS stays on loopback or inside those namespaces. Exits 77 (ctest: skipped) with the
# reason when it cannot run: not root, or no Slurm/munge installed.
# Usage: slurm_test.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src=$1 build=$2
# shellcheck source=tests/slurm/slurm_cluster.sh
source "$src/tests/slurm/slurm_cluster.sh"
why=$(slurm_missing)
if [ -n "$why" ]; then
  echo "SKIP: $why"
  exit 77
fi
start=$SECONDS
tmp=$(mktemp -d "${TMPDIR:-/tmp}/dpw_slurm_XXXXXX")
chmod 711 "$tmp"  # munged (user munge) must reach its folder inside
cleanup() {
  slurm_down
  rm -rf "$tmp"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*" >&2
  for f in "$tmp"/submit*/dpwsweep-*.out; do
    [ -f "$f" ] && { echo "--- $f" >&2; cat "$f" >&2; }
  done
  exit 1
}

for b in coordinator/dpw-coordinator worker/dpw-worker; do
  [ -x "$build/$b" ] || fail "$build/$b missing: build it first"
done
mkdir -p "$tmp/bin" "$tmp/submit"
ln -s "$build/coordinator/dpw-coordinator" "$build/worker/dpw-worker" "$tmp/bin/"
coordinator=$tmp/bin/dpw-coordinator
unset CYCLONEDDS_URI DPW_SECURITY DPW_INTERFACE DPW_PEERS DPW_INSECURE DPW_PKI DPW_SERVICE \
  DPW_SLOTS DPW_SPEC DPW_DB DPW_SWEEP DPW_COORDINATOR_ARGS DPW_WORKER_ARGS
export DPW_BIN=$tmp/bin DPW_DOMAIN=207
slurm_up "$tmp/slurm" || fail "could not start the one-node Slurm"
echo "slurm: node $(sinfo -h -N -o '%N %T %c CPUs') after $((SECONDS - start)) s"
sbatch_sweep() { in_cluster sbatch --parsable "$@"; }
script=$src/scripts/slurm/sweep.sbatch
cd "$tmp/submit"

cat > small.toml << 'EOF'
name = "slurm-small"
task = "treasure_hunt"
seeds = 8
episodes = 200
[params]
alpha = 0.15
gamma = 0.85
[grid]
variant = ["plain", "noise"]
lambda = [0.0, 0.5]
EOF
sed -e 's/^name = .*/name = "slurm-long"/' -e 's/^seeds = .*/seeds = 16/' \
  -e 's/^episodes = .*/episodes = 3000/' small.toml > long.toml

# Prints the JobState of job $1.
job_state() { in_cluster scontrol show job -o "$1" | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p'; }
# Waits (deadline $2 s) for job $1 to end; prints its final state.
wait_job() {
  local deadline=$((SECONDS + $2)) s
  while [ $SECONDS -lt $deadline ]; do
    s=$(job_state "$1")
    case $s in PENDING | CONFIGURING | RUNNING | COMPLETING | SUSPENDED | "") ;; *)
      echo "$s"
      return
      ;;
    esac
    sleep 0.2
  done
  echo "TIMEOUT($s)"
}
# Prints the number of done jobs of sweep $2 in DB $1 (0 while it has none).
done_jobs() {
  "$coordinator" status --db "$1" --sweep "$2" 2> /dev/null |
    sed -n 's/.* total, \([0-9]*\) done.*/\1/p' | grep . || echo 0
}
# Fails unless sweep $1 of DB results.db (here) has all $2 jobs done and the same
# results, curves and digests as a local run of spec $3.
ref_domain=208
check_against_local() {
  local sweep=$1 n=$2 spec=$3 db=$PWD/results.db ref=$tmp/ref-$1.db
  "$coordinator" status --db "$db" --sweep "$sweep" | grep -q "jobs: $n total, $n done, 0 running, .*0 pending, 0 failed" ||
    fail "$sweep: not all done: $("$coordinator" status --db "$db" --sweep "$sweep")"
  # A domain per local run: one run's exiting workers (another throw-away CA) stay apart.
  ref_domain=$((ref_domain + 1))
  "$coordinator" sweep "$spec" --db "$ref" --local-workers 2 --domain "$ref_domain" -q ||
    fail "local run of $spec"
  local what
  for what in results export digests; do
    for d in "$db" "$ref"; do
      case $what in
        results) "$coordinator" results --db "$d" --sweep "$sweep" --format json ;;
        export) "$coordinator" export --db "$d" --sweep "$sweep" ;;
        digests) sqlite3 "$d" "SELECT j.id, j.digest FROM jobs j JOIN sweep_jobs s ON s.job_id = j.id
                                WHERE s.sweep = '$sweep' ORDER BY j.id" ;;
      esac > "$d.$what"
    done
    [ -s "$db.$what" ] || fail "$sweep: empty $what"
    cmp -s "$db.$what" "$ref.$what" || fail "$sweep: $what differ from the local run's"
  done
  echo "$sweep: $n of $n jobs done; results, curves and digests equal a local run's"
}

# 1. The small spec, insecure, 2 CPUs: one worker with 2 slots.
job=$(DPW_INSECURE=1 sbatch_sweep -n 2 "$script" small.toml) ||
  fail "sbatch"
state=$(wait_job "$job" 60)
[ "$state" = COMPLETED ] || fail "job $job: $state"
out=dpwsweep-$job.out
grep -q "DDS domain 207 on lo, peers 127.0.0.1" "$out" || fail "$out: not on loopback"
grep -q "worker on $(hostname -s): 2 slots" "$out" || fail "$out: no 2-slot worker"
grep -q "DDS Security off" "$out" || fail "$out: DPW_INSECURE=1 not reported"
grep -q "coordinator exited with status 0" "$out" || fail "$out: coordinator status"
grep -q "worker .* stopped" "$out" || fail "$out: the worker was not stopped by SIGTERM"
[ "$(sqlite3 results.db "SELECT slots, host FROM workers")" = "2|$(hostname)" ] ||
  fail "workers table: $(sqlite3 results.db "SELECT * FROM workers")"
[ ! -e results.db.pki ] || fail "insecure run made a PKI"
check_against_local slurm-small 32 small.toml
# Workers that cannot start (here a bad option) end the job instead of leaving the
# coordinator waiting until the time limit.
job=$(DPW_INSECURE=1 DPW_WORKER_ARGS=--no-such-option sbatch_sweep -n 2 "$script" small.toml \
  bad.db) || fail "sbatch"
state=$(wait_job "$job" 60)
[ "$state" = FAILED ] || fail "job $job with failing workers: $state"
grep -q "error: the workers' step ended (status 2) while the sweep runs" "dpwsweep-$job.out" ||
  fail "dpwsweep-$job.out: no word of the workers' end"
echo "small: $((SECONDS - start)) s"

# 2. The longer spec, secure; cancelled once a quarter is done. The same command, queued
# behind it with --dependency=afterany, starts when it is cancelled and resumes it; a
# third one queued behind that finds the sweep done and only reports it.
job=$(sbatch_sweep -n 2 "$script" long.toml) || fail "sbatch"
job2=$(sbatch_sweep -n 2 --dependency="afterany:$job" "$script" long.toml) || fail "sbatch --dependency"
# The last one by the sweep's name alone (DPW_SWEEP, no spec).
job3=$(DPW_SWEEP=slurm-long sbatch_sweep -n 2 --dependency="afterany:$job2" "$script") ||
  fail "sbatch --dependency"
deadline=$((SECONDS + 60))
while [ "$(done_jobs results.db slurm-long)" -lt 16 ]; do
  [ $SECONDS -lt $deadline ] || fail "job $job: 16 jobs not done in 60 s"
  case $(job_state "$job") in PENDING | CONFIGURING | RUNNING) ;; *) fail "job $job ended early" ;; esac
  sleep 0.2
done
# Watching from outside: status in a step of the job, on its first node (the DB's host).
in_cluster srun --jobid="$job" --overlap -N 1 -n 1 "$coordinator" status --db results.db > status.txt ||
  fail "srun --overlap status"
grep -q "sweep slurm-long (treasure_hunt): running" status.txt || fail "status: $(cat status.txt)"
grep -q "live workers: [1-9]" status.txt || fail "status: $(cat status.txt)"
[ "$(job_state "$job2")" = PENDING ] || fail "job $job2 did not wait for job $job"
# A second run of the same DB while this one holds it stops at once (the DB's lock).
rc=0
SLURM_JOB_ID=0 bash "$script" long.toml > lock.txt 2>&1 || rc=$?
if [ "$rc" != 2 ] || ! grep -q "another job is running a sweep of .*results.db" lock.txt; then
  fail "a second run of the DB: status $rc, $(cat lock.txt)"
fi
in_cluster scancel "$job"
state=$(wait_job "$job" 60)
[ "$state" = CANCELLED ] || fail "job $job after scancel: $state"
cancelled=$(sed -n 's/^sweep slurm-long interrupted: \([0-9]*\) of 64 jobs done.*/\1/p' "dpwsweep-$job.out")
[ -n "$cancelled" ] || fail "no interruption reported"
grep -q "DDS Security: made .*results.db.pki" "dpwsweep-$job.out" || fail "no PKI made"
state=$(wait_job "$job2" 90)
[ "$state" = COMPLETED ] || fail "job $job2: $state"
out=dpwsweep-$job2.out
grep -q "results.db holds sweep slurm-long: resuming it" "$out" || fail "$out: not resumed"
grep -q "DDS Security: made" "$out" && fail "$out: made a second PKI"
if [ "$cancelled" -lt 16 ] || [ "$cancelled" -ge 64 ]; then fail "job $job: $cancelled done"; fi
grep -q "64 of 64 jobs done ($((64 - cancelled)) this run)" "$out" ||
  fail "$out: not the remaining $((64 - cancelled)) jobs this run"
echo "long: job $job cancelled with $cancelled of 64 jobs done; job $job2 resumed and did the rest"
state=$(wait_job "$job3" 60)
[ "$state" = COMPLETED ] || fail "job $job3: $state"
grep -q "sweep slurm-long is done already" "dpwsweep-$job3.out" || fail "job $job3 did not see it done"
grep -q "dpw-workers\|worker on" "dpwsweep-$job3.out" && fail "job $job3 started workers"
check_against_local slurm-long 64 long.toml
echo "one node: $((SECONDS - start)) s"

# 3. Two nodes, each in a network namespace; the submit folder shared, as on a cluster.
slurm_down
if ! ip netns add "dpwsl$$probe" 2> /dev/null; then
  echo "SKIP two nodes: cannot make network namespaces here (ip netns add failed)"
  echo "slurm_test: ok (one node only) in $((SECONDS - start)) s"
  exit 0
fi
ip netns del "dpwsl$$probe"
slurm_up_netns "$tmp/slurm2" 2 || fail "could not start the two-node Slurm"
echo "slurm: nodes $(in_cluster sinfo -h -N -o '%N %T' | tr '\n' ' ')after $((SECONDS - start)) s"
mkdir -p "$tmp/submit2"
cd "$tmp/submit2"
sed -e 's/^name = .*/name = "slurm-two"/' -e 's/^seeds = .*/seeds = 6/' \
  -e 's/^episodes = .*/episodes = 3000/' ../submit/small.toml > two.toml
job=$(sbatch_sweep -N 2 "$script" two.toml) || fail "sbatch -N 2"
state=$(wait_job "$job" 90)
[ "$state" = COMPLETED ] || fail "job $job: $state"
out=dpwsweep-$job.out
grep -q "2 node(s) dpwn1 dpwn2; DDS domain 207 on eth0, peers 10.0.0.1 10.0.0.2" "$out" ||
  fail "$out: not on eth0 with both nodes as peers"
for n in dpwn1 dpwn2; do
  grep -q "worker on $n: 1 slots, DDS on eth0" "$out" || fail "$out: no worker on $n"
  [ -d "results.db.pki/worker-$n" ] || fail "no bundle worker-$n"
done
[ "$(sqlite3 results.db "SELECT group_concat(host) FROM (SELECT host FROM workers ORDER BY host)")" = dpwn1,dpwn2 ] ||
  fail "workers: $(sqlite3 results.db "SELECT * FROM workers")"
[ "$(sqlite3 results.db "SELECT COUNT(DISTINCT worker) FROM jobs WHERE state = 'done'")" = 2 ] ||
  fail "not both workers did jobs: $(sqlite3 results.db "SELECT worker, COUNT(*) FROM jobs GROUP BY worker")"
check_against_local slurm-two 24 two.toml
echo "slurm_test: ok in $((SECONDS - start)) s"
