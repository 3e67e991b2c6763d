#!/usr/bin/env bash
# dpw-bench-bigspec: how the coordinator copes with big specs. For each size N a spec of
# 100 cells (lambda × alpha, 10 × 10) × N/100 seeds of one-episode Treasure Hunt jobs
# (max_steps 10) runs with `sweep --local-workers 2` on a fresh DB; the table gives:
#   start   seconds from launch to the log line "sweep NAME: assigning …" (first assignment)
#   rss     the coordinator's peak resident memory (MB, from wait4)
#   db0     DB + WAL size (MB) when assignment starts (before any result)
#   done    jobs done when SIGINT came (--run-for seconds after the start)
#   exit    seconds from SIGINT to the coordinator's exit
#   status, results, list   wall seconds of each command on that DB afterwards
#   total   the total `status` prints (must be N: the progress line stays truthful)
# A new sweep's jobs are recorded while it runs, so that DB holds a prefix of them; then
# `resume --local-workers 0` records the rest ("recorded in"), the three commands run on
# the complete DB, and a second `resume` gives the start of a sweep stored whole.
# Usage: bench/bench_bigspec.sh [BUILD_DIR] [--sizes 10000,100000,1000000] [--runs N]
#                               [--run-for S] [--timeout S]
#   (DPW_BENCH_SWEEP_ARGS="--insecure" measures sweeps without DDS Security)
set -euo pipefail
# shellcheck source=bench/lib.sh
source "$(dirname "$0")/lib.sh"
sizes=10000,100000,1000000
runs=1
run_for=2
timeout=300
bench_parse_args sizes=--sizes run_for=--run-for timeout=--timeout -- "$@"
bench_programs
bench_need python3 "python3 is needed"
bench_work_dir
bench_loopback_only  # dpwsweep's own loopback configuration, a private partition
bench_machine_line

echo "# dpw-bench-bigspec on $(nproc) cores, $runs run(s) per size (median), load: $(uptime | sed 's/.*load average: //')"
# shellcheck disable=SC2086  # DPW_BENCH_SWEEP_ARGS: extra options, e.g. --insecure
python3 - "$coord" "$work" "$sizes" "$runs" "$run_for" "$timeout" ${DPW_BENCH_SWEEP_ARGS:-} <<'PY'
import os, re, signal, statistics, subprocess, sys, threading, time

coord, work, sizes, runs, run_for, timeout = sys.argv[1:7]
extra = sys.argv[7:]
sizes = [int(s) for s in sizes.split(",")]
runs, run_for, timeout = int(runs), float(run_for), float(timeout)
CELLS = 100

def spec(n):
    seeds = max(1, n // CELLS)
    lam = ", ".join(str(0.05 * i) for i in range(10))
    alpha = ", ".join(str(0.05 + 0.05 * i) for i in range(10))
    path = os.path.join(work, "big%d.toml" % n)
    with open(path, "w") as f:
        f.write('name = "big-%d"\ntask = "treasure_hunt"\nseeds = %d\nepisodes = 1\n'
                '[params]\nmax_steps = 10\n[grid]\nlambda = [%s]\nalpha = [%s]\n'
                % (n, seeds, lam, alpha))
    return path, seeds * CELLS

def db_size(db):
    return sum(os.path.getsize(db + s) for s in ("", "-wal") if os.path.exists(db + s))

def timed(args):
    t0 = time.monotonic()
    p = subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    return time.monotonic() - t0, p

def one(n):
    path, n = spec(n)
    db = os.path.join(work, "db%d" % n)
    for s in ("", "-wal", "-shm"):
        if os.path.exists(db + s): os.remove(db + s)
    t0 = time.monotonic()
    p = subprocess.Popen([coord, "sweep", path, "--db", db, "--local-workers", "2"] + extra,
                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    r = {"n": n}
    started = threading.Event()
    lines = []
    def read():
        for line in p.stderr:
            lines.append(line)
            if " assigning " in line and "start" not in r:
                r["start"] = time.monotonic() - t0
                r["db0"] = db_size(db) / 1e6
                started.set()
        started.set()
    th = threading.Thread(target=read, daemon=True)
    th.start()
    if not started.wait(timeout) or "start" not in r:
        p.kill()
        os.wait4(p.pid, 0)
        sys.stderr.write("".join(lines[-5:]))
        r["error"] = "no assignment within %g s" % timeout
        return r
    time.sleep(run_for)
    t1 = time.monotonic()
    # os.kill, not p.send_signal, which reaps a sweep that finished already (and its
    # rusage with it).
    os.kill(p.pid, signal.SIGINT)
    _, status, usage = os.wait4(p.pid, 0)
    r["exit"] = time.monotonic() - t1
    p.returncode = status
    th.join(5)
    r["rss"] = usage.ru_maxrss / 1024.0
    m = [re.search(r"interrupted: (\d+) of (\d+) jobs done", l) for l in lines]
    m = [x for x in m if x]
    # No "interrupted" line: the sweep finished within --run-for.
    r["done"] = int(m[-1].group(1)) if m else n if os.WIFEXITED(status) and os.WEXITSTATUS(status) == 0 else -1
    for cmd in ("status", "results", "list"):
        args = [coord, cmd, "--db", db] + (["--sweep", "big-%d" % n] if cmd != "list" else [])
        w, q = timed(args)
        r[cmd] = w
        if q.returncode != 0:
            r["error"] = "%s failed: %s" % (cmd, q.stderr.strip()[:200])
        if cmd == "status":
            t = re.search(r"jobs: (\d+) total", q.stdout)
            r["total"] = int(t.group(1)) if t else -1
            r["status_line"] = q.stdout.strip().splitlines()[0] if q.stdout.strip() else ""
    if r["done"] != n:  # else the sweep finished: nothing left to record or resume
        full(r, db, n)
    for s in ("", "-wal", "-shm"):
        if os.path.exists(db + s): os.remove(db + s)
    return r

def until_line(args, needle):
    """Starts args; returns (seconds until a stderr line holds needle, or None) and the
    process's rusage after SIGINT then."""
    t0 = time.monotonic()
    p = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    seen = {}
    ev = threading.Event()
    def read():
        for line in p.stderr:
            if needle in line and "t" not in seen:
                seen["t"] = time.monotonic() - t0
                ev.set()
        ev.set()
    th = threading.Thread(target=read, daemon=True)
    th.start()
    ev.wait(timeout)
    os.kill(p.pid, signal.SIGINT)
    _, _, usage = os.wait4(p.pid, 0)
    th.join(5)
    return seen.get("t"), usage

def full(r, db, n):
    # The whole spec recorded: `resume` without workers records what the run left
    # unrecorded (nothing is assigned), then the commands run on the complete DB, and a
    # second `resume` measures the start of a sweep whose 10^6 rows are all stored.
    name = "big-%d" % n
    t, _ = until_line([coord, "resume", "--db", db, "--sweep", name, "--local-workers", "0"] +
                      extra, "every job recorded")
    r["record"] = t if t is not None else float("nan")
    for cmd in ("status", "results", "list"):
        args = [coord, cmd, "--db", db] + (["--sweep", name] if cmd != "list" else [])
        w, q = timed(args)
        r[cmd + "_full"] = w
        if q.returncode != 0:
            r["error"] = "%s on the complete DB failed: %s" % (cmd, q.stderr.strip()[:200])
        if cmd == "status":
            t = re.search(r"jobs: (\d+) total", q.stdout)
            r["total_full"] = int(t.group(1)) if t else -1
    t, usage = until_line([coord, "resume", "--db", db, "--sweep", name, "--local-workers", "2"] +
                          extra, " assigning ")
    r["restart"] = t if t is not None else float("nan")
    r["rss_restart"] = usage.ru_maxrss / 1024.0
    r["db_full"] = db_size(db) / 1e6

cols = ["start", "rss", "db0", "done", "exit", "status", "results", "list", "total"]
print("%9s " % "jobs" + " ".join("%8s" % c for c in cols))
for n in sizes:
    rs = [one(n) for _ in range(runs)]
    bad = [x for x in rs if "error" in x]
    if bad:
        print("%9d error: %s" % (n, bad[0]["error"]))
        continue
    med = {c: statistics.median(x[c] for x in rs) for c in cols}
    fmt = {"start": "%8.2f", "rss": "%8.0f", "db0": "%8.1f", "done": "%8d", "exit": "%8.2f",
           "status": "%8.2f", "results": "%8.2f", "list": "%8.2f", "total": "%8d"}
    print("%9d " % rs[0]["n"] + " ".join(fmt[c] % med[c] for c in cols), flush=True)
    if runs > 1:
        print("          runs: start %s, rss %s" % (
            " ".join("%.2f" % x["start"] for x in rs), " ".join("%.0f" % x["rss"] for x in rs)))
    print("          status: %s" % rs[0]["status_line"][:150], flush=True)
    fc = ["record", "db_full", "status_full", "results_full", "list_full", "total_full",
          "restart", "rss_restart"]
    if any(c not in x for x in rs for c in fc):
        continue
    fm = {c: statistics.median(x[c] for x in rs) for c in fc}
    print("          complete DB: recorded in %.2f s by resume, %.0f MB; status %.2f s, results "
          "%.2f s, list %.2f s, total %d; resume starts assigning after %.2f s at %.0f MB peak"
          % tuple(fm[c] for c in fc), flush=True)
PY
