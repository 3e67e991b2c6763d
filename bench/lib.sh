# bench/lib.sh: what the bench scripts (bench/*.sh) share, sourced by each of them:
# options and the build folder, the programs they run, the median, the loopback DDS
# configuration, the specs they all run, wall and CPU clocks, the machine/date line.
# Usage, at the top of a script:  source "$(dirname "$0")/lib.sh"  (it cds to the repo root)
# shellcheck shell=bash

cd "$(dirname "${BASH_SOURCE[0]}")/.." || exit 2
build=build

# bench_parse_args SPEC... -- ARGS...: parses a script's command line. Each SPEC is
# VAR=--option (it takes a value, stored in VAR) or VAR=--option! (a flag: VAR=1);
# `--runs N` (runs) is always known, and -h/--help prints the script's opening comment;
# a word not starting with - is the build folder (build). An unknown option is an error
# (exit 2).
bench_parse_args() {
  local spec name opt found
  local specs=(runs=--runs)
  while [ "$1" != -- ]; do specs+=("$1"); shift; done
  shift
  while [ $# -gt 0 ]; do
    case "$1" in -h|--help) awk 'NR > 1 { if (!/^#/) exit; print }' "$0"; exit 0 ;; esac
    found=0
    for spec in "${specs[@]}"; do
      name=${spec%%=*} opt=${spec#*=}
      [ "$1" = "${opt%!}" ] || continue
      found=1
      if [ "$opt" != "${opt%!}" ]; then
        printf -v "$name" 1; shift
      else
        [ $# -ge 2 ] || { echo "error: $1 needs a value (see --help)" >&2; exit 2; }
        printf -v "$name" '%s' "$2"; shift 2
      fi
      break
    done
    [ "$found" = 1 ] && continue
    case "$1" in
      -*) echo "error: unknown option $1 (see --help)" >&2; exit 2 ;;
      *) build=$1; shift ;;
    esac
  done
}

# bench_programs: sets coord and worker to the build's two programs and fails (exit 2)
# unless coord (and, with the argument `worker`, worker too) is built.
bench_programs() {
  coord=$build/coordinator/dpw-coordinator
  worker=$build/worker/dpw-worker
  local b need=("$coord")
  [ "${1:-}" = worker ] && need+=("$worker")
  for b in "${need[@]}"; do
    [ -x "$b" ] || { echo "error: $b not built (bash scripts/build.sh $build)" >&2; exit 2; }
  done
}

# bench_work_dir: makes a temporary folder, work, removed when the script exits.
bench_work_dir() {
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
}

# bench_need COMMAND WHY: fails (exit 2) saying WHY unless COMMAND is installed.
bench_need() {
  command -v "$1" >/dev/null || { echo "error: $2" >&2; exit 2; }
}

# bench_loopback_only [VAR...]: unsets CYCLONEDDS_URI (and each VAR), so that the
# coordinator and its workers use dpwsweep's own loopback configuration in a partition
# private to the run, whatever the caller's environment says.
bench_loopback_only() {
  unset CYCLONEDDS_URI "$@"
}

# bench_loopback_dds_config [LOSS]: dpwsweep's loopback configuration (idl/dds_config.cc
# LoopbackConfig), with every participant dropping LOSS per mille of its outgoing packets
# (Cyclone's Internal/Test/XmitLossiness) when LOSS is given.
bench_loopback_dds_config() {
  local test=""
  [ -n "${1:-}" ] && test="<Test><XmitLossiness>$1</XmitLossiness></Test>"
  printf '%s' "<CycloneDDS><Domain Id=\"any\"><General><Interfaces><NetworkInterface name=\"lo\"/>" \
    "</Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery>" \
    "<LeaseDuration>3 s</LeaseDuration><ParticipantIndex>auto</ParticipantIndex>" \
    "<MaxAutoParticipantIndex>32</MaxAutoParticipantIndex><Peers><Peer address=\"127.0.0.1\"/>" \
    "</Peers></Discovery><Internal><Watermarks><WhcHigh>64 MB</WhcHigh></Watermarks>" \
    "$test</Internal></Domain></CycloneDDS>"
}

# bench_median: the median of the numbers on stdin, one a line ("nan" lines left out;
# "nan" when none is left).
bench_median() {
  { grep -v nan || true; } | sort -g | awk '{ v[NR] = $1 } END {
    if (NR == 0) print "nan"; else print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'
}

# bench_now: the wall clock in seconds (nanosecond resolution).
bench_now() {
  date +%s.%N
}

# bench_seconds_since T0: the seconds from T0 (a bench_now) until now.
bench_seconds_since() {
  awk -v a="$1" -v b="$(bench_now)" 'BEGIN { print b - a }'
}

# bench_children_cpu FILE: CPU seconds (user + system) of this shell's waited-for children,
# from `times` output in FILE (`times` must run in the script's shell itself: a subshell
# does not see them).
bench_children_cpu() {
  awk 'NR == 2 { t = 0; for (i = 1; i <= 2; ++i) { split($i, p, "m"); t += p[1] * 60 + p[2] } print t }' "$1"
}

# bench_tiny_spec FILE [SEEDS]: writes the spec of SEEDS (10 000) one-episode Treasure Hunt
# jobs, the per-job overhead's sweep "tiny-jobs".
bench_tiny_spec() {
  cat > "$1" <<TOML
name = "tiny-jobs"
task = "treasure_hunt"
seeds = ${2:-10000}
episodes = 1
[params]
lambda = 0.5
TOML
}

# bench_fig1_spec FILE SEEDS: writes examples/fig1.toml with SEEDS seeds instead of 500.
bench_fig1_spec() {
  sed -e "s/^seeds *=.*/seeds = $2/" examples/fig1.toml > "$1"
}

# bench_load: the load averages over 1, 5 and 15 minutes ("0.52 0.61 0.70").
bench_load() {
  cut -d' ' -f1-3 /proc/loadavg
}

# bench_machine_line: one line saying where and when the figures were measured (host,
# cores, CPU model, UTC date, load), on stderr, to note beside them (docs/benchmarks.md).
bench_machine_line() {
  local cpu
  cpu=$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -1)
  echo "# $(basename "$0") on $(hostname), $(nproc) cores (${cpu:-unknown CPU}), $(date -u '+%Y-%m-%d %H:%M UTC'), load $(bench_load)" >&2
}
