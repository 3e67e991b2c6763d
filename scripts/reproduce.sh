#!/usr/bin/env bash
# Reproduces the paper's figures: runs examples/fig1.toml … fig4.toml (Treasure Hunt) and
# examples/fig6.toml (the 3-D room, when that spec and the room3d task exist) with local
# workers into one results DB, then for each sweep draws FIG.png (train return; test
# return for fig6) with its FIG.dat and FIG.gp, FIG.trend.txt (compare --trend: each
# cell's early against late returns), and writes FIG.compare.txt (every λ pair
# per cell, Welch's t-test) beside it.
#
# Usage: scripts/reproduce.sh [--small] [--out DIR] [--db FILE] [--build DIR]
#                             [--local-workers N]
#   --small          scaled-down specs (10 seeds, 100 episodes; fig6 20 episodes),
#                    generated into DIR/specs/ with "-small" names: well under a minute
#   --out DIR        where the figures go (default docs/figures, or out/reproduce-small
#                    with --small)
#   --db FILE        the results DB (default: out/reproduce/results.db, or DIR/results.db
#                    with --small or --out); reruns reuse every job already done
#   --build DIR      the build folder with the binaries (default build; built if missing)
# Paths given are relative to the current folder; the defaults are in the repository.
#   --local-workers  dpw-worker processes (default: one per core)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)

small=0 out="" db="" build=$root/build workers=()
while [ $# -gt 0 ]; do
  case $1 in
    --small) small=1 ;;
    --out) out=${2:?--out needs a folder}; shift ;;
    --db) db=${2:?--db needs a file}; shift ;;
    --build) build=${2:?--build needs a folder}; shift ;;
    --local-workers) workers=(--local-workers "${2:?--local-workers needs a number}"); shift ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "error: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done
# Paths given are relative to the current folder, the defaults to the repository.
[ -n "$out" ] && out=$(realpath -m "$out")
[ -n "$db" ] && db=$(realpath -m "$db")
build=$(realpath -m "$build")
cd "$root"
if [ -z "$out" ]; then
  if [ $small = 1 ]; then out=$root/out/reproduce-small; else out=$root/docs/figures; fi
fi
if [ -z "$db" ]; then
  if [ $small = 1 ] || [ "$out" != "$root/docs/figures" ]; then
    db=$out/results.db
  else
    db=$root/out/reproduce/results.db
  fi
fi

coordinator=$build/coordinator/dpw-coordinator
worker=$build/worker/dpw-worker
if [ ! -x "$coordinator" ] || [ ! -x "$worker" ]; then
  bash scripts/build.sh "$build"
fi
mkdir -p "$out" "$(dirname "$db")"

# The spec of each figure and the metric its plot shows.
figures=(fig1:train fig2:train fig3:train fig4:train fig6:test)

# Prints spec $1 scaled down: 10 seeds, $2 episodes, evaluations every $2/10 episodes
# (2 test episodes each) where the spec evaluates, and "-small" appended to its name.
# Top-level `key = value` lines only; a list (a [grid] key) is left as it is.
scale_down() {
  local every=$(( $2 / 10 > 0 ? $2 / 10 : 1 ))
  sed -E \
    -e 's/^(name[[:space:]]*=[[:space:]]*")([^"]*)"/\1\2-small"/' \
    -e 's/^(seeds[[:space:]]*=[[:space:]]*)[^[].*$/\110/' \
    -e "s/^(episodes[[:space:]]*=[[:space:]]*)[0-9].*\$/\\1$2/" \
    -e "s/^(eval_every[[:space:]]*=[[:space:]]*)[0-9].*\$/\\1$every/" \
    -e 's/^(eval_episodes[[:space:]]*=[[:space:]]*)[0-9].*$/\12/' \
    "$1"
}

done_figs=()
for entry in "${figures[@]}"; do
  fig=${entry%%:*} metric=${entry#*:}
  spec=examples/$fig.toml
  if [ ! -f "$spec" ]; then
    echo "reproduce: skipping $fig: $spec does not exist yet"
    continue
  fi
  task=$(sed -nE 's/^task[[:space:]]*=[[:space:]]*"([^"]*)".*/\1/p' "$spec" | head -n 1)
  if ! "$worker" run-one --task "$task" --seed 0 --episodes 1 --quiet > /dev/null 2>&1; then
    echo "reproduce: skipping $fig: task '$task' is not in this build"
    continue
  fi
  if [ $small = 1 ]; then
    mkdir -p "$out/specs"
    episodes=100
    [ "$fig" = fig6 ] && episodes=20
    scale_down "$spec" $episodes > "$out/specs/$fig.toml"
    spec=$out/specs/$fig.toml
  fi
  name=$(sed -nE 's/^name[[:space:]]*=[[:space:]]*"([^"]*)".*/\1/p' "$spec" | head -n 1)
  echo "reproduce: $fig: sweep $name ($spec) into $db"
  "$coordinator" sweep "$spec" --db "$db" --quiet "${workers[@]}"
  "$coordinator" plot --db "$db" --sweep "$name" --out "$out/$fig.png" --metric "$metric"
  for format in txt csv; do
    f=$out/$fig.compare.$format
    rc=0
    "$coordinator" compare --db "$db" --sweep "$name" --metric "$metric" \
      --format "${format/txt/table}" > "$f.partial" 2> "$f.err" || rc=$?
    if [ $rc -ne 0 ] && grep -q 'no cell has two λ values' "$f.err"; then
      # One λ (the paper's Figure 6): nothing to compare, and the file says so.
      [ $format = txt ] && echo "reproduce: $fig: $(sed "s/^error: //" "$f.err")"
      sed 's/^error: /nothing to compare: /' "$f.err" > "$f.partial"
    elif [ $rc -ne 0 ]; then
      cat "$f.err" >&2
      rm -f "$f.partial" "$f.err"
      exit 1
    fi
    rm -f "$f.err"
    mv "$f.partial" "$f"
  done
  # Does each cell's return rise with learning? (each job's first values against its last)
  "$coordinator" compare --db "$db" --sweep "$name" --metric "$metric" --trend \
    > "$out/$fig.trend.txt.partial"
  mv "$out/$fig.trend.txt.partial" "$out/$fig.trend.txt"
  done_figs+=("$fig")
done

if [ ${#done_figs[@]} -eq 0 ]; then
  echo "error: no figure could be reproduced" >&2
  exit 1
fi
echo "reproduce: ${done_figs[*]} done; in $out: FIG.png (with FIG.dat, FIG.gp), FIG.compare.txt and .csv; DB $db"
