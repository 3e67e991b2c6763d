#!/usr/bin/env bash
# The test command: installs what is missing, builds with warnings as errors, runs the
# whole ctest suite; then runs each libFuzzer target 20 s (scripts/fuzz.sh); then the
# suite again under AddressSanitizer + UndefinedBehaviorSanitizer.
# Usage: scripts/test.sh [--no-sanitize] [--no-fuzz]
set -euo pipefail
cd "$(dirname "$0")/.."
sanitize=1
fuzz=1
for a in "$@"; do
  case "$a" in
    --no-sanitize) sanitize=0 ;;
    --no-fuzz) fuzz=0 ;;
    -h|--help) sed -n '2,5p' "$0"; exit 0 ;;
    *) echo "error: unknown option $a" >&2; exit 2 ;;
  esac
done
start=$(date +%s)
stage_start=$start
stage() {  # prints how long the stage that just ended took
  local now; now=$(date +%s)
  echo "test.sh: $1 took $(( now - stage_start )) s"
  stage_start=$now
}
bash scripts/install-deps.sh
stage "install-deps"
bash scripts/build.sh build-ci -DDPW_WERROR=ON
stage "the -Werror build"
ctest --test-dir build-ci -j "$(nproc)" --output-on-failure
stage "the suite"
if [ "$fuzz" = 1 ]; then
  bash scripts/fuzz.sh 20
  stage "fuzzing"
fi
if [ "$sanitize" = 1 ]; then
  # clang, the code under test at -O1 with line tables only (the sanitizers' usual setting;
  # stack traces still name file and line), the tests' own code at -O0: under ASan clang
  # compiles in two thirds of GCC's time, and -O0 in a fifth of -O1's. The heavy tests,
  # which run once in the build above, are not built here (-DDPW_HEAVY_TESTS=OFF): the
  # lossy-links sweeps, the network-namespace hosts, the long-job checkpoint sweeps, many
  # workers, the browser, Slurm, the Python reader, the small reproduction, the lifecycle
  # and grow/retry scenarios (the CLI's code they drive runs under the sanitizers through
  # the unit tests and sweep_test).
  CC=clang CXX=clang++ bash scripts/build.sh build-asan -DDPW_WERROR=ON -DDPW_SANITIZE=ON \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDPW_HEAVY_TESTS=OFF -DDPW_BUILD_BENCH=OFF \
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only -DNDEBUG" \
    "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only -DNDEBUG"
  stage "the sanitizer build"
  # Within executables that are built here: the hostile peer's long insecure sweeps and
  # sixteen local workers run once, above.
  heavy='^hostile_peer_test\.HostilePeerTest\.(AnInsecure|TwoSweeps)|SixteenLocalWorkers'
  # A failed test runs once more (its output stays in the log): LeakSanitizer's own tracer
  # crashed once at a room3d render's exit ("Tracer caught signal 11", llvmpipe threads).
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir build-asan -j "$(nproc)" --output-on-failure -E "$heavy" --repeat until-pass:2
  stage "the sanitizer suite"
fi
echo "test.sh: all tests passed in $(( $(date +%s) - start )) s"
