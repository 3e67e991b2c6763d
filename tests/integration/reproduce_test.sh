#!/usr/bin/env bash
# ctest: scripts/reproduce.sh --small into a temporary folder, with the build's binaries;
# checks every figure (PNG signature and size), its .dat and .gp, the compare outputs, and
# the plot/compare command-line contract (--help, one-line errors, exit codes).
# Usage: reproduce_test.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src=$1 build=$2
coordinator=$build/coordinator/dpw-coordinator
tmp=$(mktemp -d "${TMPDIR:-/tmp}/dpw_reproduce_XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# Returns the 4-byte big-endian integer at byte offset $2 of file $1.
be32() { od -An -tu1 -j "$2" -N 4 "$1" | awk '{ print $1 * 16777216 + $2 * 65536 + $3 * 256 + $4 }'; }

bash "$src/scripts/reproduce.sh" --small --out "$tmp/fig" --build "$build" --local-workers 2 \
  > "$tmp/log" 2>&1 || { cat "$tmp/log"; fail "reproduce.sh --small exited $?"; }
cat "$tmp/log"

for fig in fig1 fig2 fig3 fig4; do
  png=$tmp/fig/$fig.png
  [ -s "$png" ] || fail "$png missing"
  [ "$(od -An -tx1 -N 8 "$png" | tr -d ' \n')" = 89504e470d0a1a0a ] || fail "$png: not a PNG"
  [ "$(od -An -c -j 12 -N 4 "$png" | tr -d ' \n')" = IHDR ] || fail "$png: no IHDR"
  # init 1 | init 5: two 640 × 400 panels side by side under a 70-pixel title.
  [ "$(be32 "$png" 16)" = 1280 ] || fail "$png: width $(be32 "$png" 16)"
  [ "$(be32 "$png" 20)" = 470 ] || fail "$png: height $(be32 "$png" 20)"
  grep -q '^# block 7: init = 5, lambda = 0.5$' "$tmp/fig/$fig.dat" || fail "$fig.dat: blocks"
  grep -q "^if (!exists(\"outfile\")) outfile = '$fig.png'" "$tmp/fig/$fig.gp" || fail "$fig.gp"
  txt=$tmp/fig/$fig.compare.txt
  grep -q "^sweep $fig-treasure-hunt-.*-small: mean train return" "$txt" || fail "$txt: header"
  # 2 cells × 6 pairs of the 4 λ, each with a verdict.
  [ "$(grep -cE 'better than|no significant difference|too few seeds' "$txt")" = 12 ] ||
    fail "$txt: $(cat "$txt")"
  [ "$(wc -l < "$tmp/fig/$fig.compare.csv")" = 13 ] || fail "$fig.compare.csv: rows"
  [ -f "$tmp/fig/specs/$fig.toml" ] || fail "specs/$fig.toml missing"
  trend=$tmp/fig/$fig.trend.txt
  grep -q "first 20 episodes (early) against its last 20 episodes (late)" "$trend" ||
    fail "$trend: header"
  # 2 cells × 4 λ, each with a verdict.
  [ "$(grep -cE 'rises|falls|no significant change|too few seeds' "$trend")" = 8 ] ||
    fail "$trend: $(cat "$trend")"
done
# The 3-D room: the test-return plot and its trend (3 λ × shaping on/off).
[ "$(od -An -tx1 -N 8 "$tmp/fig/fig6.png" | tr -d ' \n')" = 89504e470d0a1a0a ] ||
  fail "fig6.png: not a PNG"
grep -q "test return, mean of each job's first 5 test returns" "$tmp/fig/fig6.trend.txt" ||
  fail "fig6.trend.txt: $(cat "$tmp/fig/fig6.trend.txt")"
[ "$(grep -cE 'rises|falls|no significant change|too few seeds' "$tmp/fig/fig6.trend.txt")" = 6 ] ||
  fail "fig6.trend.txt: $(cat "$tmp/fig/fig6.trend.txt")"
grep -q '^seeds *= 10$' "$tmp/fig/specs/fig1.toml" || fail "small spec: seeds"
grep -q '^episodes *= 100$' "$tmp/fig/specs/fig1.toml" || fail "small spec: episodes"
partials=$(find "$tmp/fig" -name '*partial*')
[ -z "$partials" ] || fail "partial files left: $partials"

# The command-line contract of plot and compare.
db=$tmp/fig/results.db
for cmd in plot compare; do
  "$coordinator" $cmd --help > /dev/null || fail "$cmd --help"
done
expect_error() {  # expect_error CODE MESSAGE_PART ARGS...  ($run_env: environment to add)
  local code=$1 part=$2 rc=0
  shift 2
  /usr/bin/env ${run_env:-} "$coordinator" "$@" > "$tmp/out" 2> "$tmp/err" || rc=$?
  [ "$rc" = "$code" ] || fail "$* exited $rc, not $code: $(cat "$tmp/err")"
  [ "$(wc -l < "$tmp/err")" = 1 ] || fail "$*: not one line: $(cat "$tmp/err")"
  grep -q "^error: .*$part" "$tmp/err" || fail "$*: $(cat "$tmp/err")"
}
expect_error 2 "no sweep named 'nope'" plot --db "$db" --sweep nope --out "$tmp/x.png"
expect_error 2 "must end in .png or .svg" plot --db "$db" --sweep fig1-treasure-hunt-plain-small --out "$tmp/x.jpg"
expect_error 2 "no test returns" plot --db "$db" --sweep fig1-treasure-hunt-plain-small --out "$tmp/x.png" --metric test
expect_error 2 "unknown metric" compare --db "$db" --sweep fig1-treasure-hunt-plain-small --metric best
expect_error 2 "excludes" compare --db "$db" --sweep fig1-treasure-hunt-plain-small --last 5 --at-episode 3
expect_error 2 "no train return at episode 100" compare --db "$db" --sweep fig1-treasure-hunt-plain-small --at-episode 100
run_env=PATH=/nonexistent expect_error 1 "gnuplot not found on PATH" plot --db "$db" --sweep fig1-treasure-hunt-plain-small --out "$tmp/x.png"
[ ! -e "$tmp/x.png" ] || fail "a failed plot left $tmp/x.png"
"$coordinator" compare --db "$db" --sweep fig1-treasure-hunt-plain-small --at-episode 99 --format json \
  > "$tmp/out" || fail "compare --at-episode --format json exited $?"
grep -q '"at_episode": 99' "$tmp/out" || fail "compare --at-episode --format json: $(head -c 300 "$tmp/out")"
echo "reproduce_test: ok"
