#!/usr/bin/env bash
# The main command: installs what is missing, builds, and runs the quickstart sweep
# (examples/quickstart.toml: every Treasure Hunt variant, λ ∈ {0, 0.25, 1/3, 0.5},
# init ∈ {1, 5}, 20 seeds) with local workers on loopback DDS, then prints the results
# and where the DB and the plot are.
# Usage: scripts/quickstart.sh [OUT_DIR]   (default: out/quickstart)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/quickstart}
bash scripts/install-deps.sh
bash scripts/build.sh build
mkdir -p "$out"
db=$out/results.db
build/coordinator/dpw-coordinator sweep examples/quickstart.toml --db "$db"

# A first look at the curves (mean over seeds, init 1, one panel per variant) from the
# DB's curve_stats view.
if command -v gnuplot >/dev/null && command -v sqlite3 >/dev/null; then
  for v in plain noise hole hole_noise; do
    sqlite3 -separator ' ' "$db" "SELECT lambda, episode, mean FROM curve_stats
      WHERE sweep = 'quickstart' AND variant = '$v' AND init = 1 ORDER BY lambda, episode" |
      awk 'NR > 1 && $1 != last { printf "\n\n" } { print; last = $1 }' > "$out/mean_$v.dat"
  done
  cat > "$out/plot.gp" <<GP
set terminal pngcairo size 1200,800
set output '$out/quickstart.png'
set multiplot layout 2,2 title 'Treasure Hunt, init 1: mean return over 20 seeds'
set xlabel 'episode'; set ylabel 'mean cumulated reward'; set key bottom right
do for [v in "plain noise hole hole_noise"] {
  set title v noenhanced
  plot for [i=0:3] '$out/mean_'.v.'.dat' index i using 2:3 with lines \
    title sprintf('λ = %.3g', word("0 0.25 0.3333 0.5", i+1) + 0)
}
unset multiplot
GP
  gnuplot "$out/plot.gp"
  echo "quickstart: plot $out/quickstart.png (gnuplot script $out/plot.gp)"
fi
echo "quickstart: results DB $db — try:"
echo "  build/coordinator/dpw-coordinator results --db $db"
echo "  sqlite3 $db \"SELECT variant, init, lambda, seeds_done, round(mean, 1), round(ci95, 1) FROM cell_final\""
