#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz (clang, -fsanitize=fuzzer,address,undefined,
# in build-fuzz) and runs each for SECONDS (default 30) from a copy of its committed seed
# corpus (the corpus in the tree never grows). Prints per target the executions and the
# crashes; exits non-zero on any crash, leak, timeout or out-of-memory, and prints the path
# of the input that caused it (under build-fuzz/fuzz-artifacts/).
# Usage: scripts/fuzz.sh [SECONDS] [TARGET...]   (targets: spec params assignment intake)
set -euo pipefail
cd "$(dirname "$0")/.."
secs=${1:-30}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(spec params assignment intake)
dir=${DPW_FUZZ_BUILD_DIR:-build-fuzz}
start=$(date +%s)
if [ ! -f "$dir/CMakeCache.txt" ]; then
  gen=()
  command -v ninja >/dev/null && gen=(-G Ninja)
  launcher=()
  command -v ccache >/dev/null &&
    launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  CC=clang CXX=clang++ cmake -S . -B "$dir" "${gen[@]}" "${launcher[@]}" \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only" \
    "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only" -DDPW_FUZZ=ON -DDPW_BUILD_TESTS=OFF -DDPW_BUILD_BENCH=OFF \
    >/dev/null
fi
cmake --build "$dir" -j "$(nproc)" --target fuzz_targets
built=$(date +%s)
artifacts=$PWD/$dir/fuzz-artifacts
mkdir -p "$artifacts"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# Allocation stacks are not needed to report a crash and cost most of the time per input.
export ASAN_OPTIONS=${ASAN_OPTIONS:-malloc_context_size=0:max_malloc_fill_size=0:quarantine_size_mb=8:detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
failed=0
for t in "${targets[@]}"; do
  bin=$dir/tests/fuzz/fuzz_$t
  [ -x "$bin" ] || { echo "error: no fuzz target '$t'" >&2; exit 2; }
  mkdir -p "$work/$t"
  cp tests/fuzz/corpus/"$t"/* "$work/$t"/
  log=$dir/fuzz-$t.log
  rc=0
  "$bin" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$artifacts/$t-" "$work/$t" >"$log" 2>&1 || rc=$?
  execs=$(awk '/stat::number_of_executed_units/ {print $2}' "$log" | tail -n 1)
  crash=$(sed -n 's/.*Test unit written to \(.*\)$/\1/p' "$log" | tail -n 1)
  if [ "$rc" != 0 ] || [ -n "$crash" ]; then
    failed=1
    echo "fuzz_$t: ${execs:-?} executions in ${secs} s, 1 crash (exit $rc): ${crash:-see $log}"
    grep -m 3 -E "ERROR|runtime error|invariant" "$log" | sed 's/^/  /' || true
  else
    echo "fuzz_$t: ${execs:-?} executions in ${secs} s, 0 crashes"
  fi
done
echo "fuzz.sh: build $((built - start)) s, runs $(($(date +%s) - built)) s"
exit "$failed"
