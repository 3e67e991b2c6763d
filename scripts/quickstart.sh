#!/usr/bin/env bash
# The main command: installs what is missing, builds, and runs a small λ comparison on
# Treasure Hunt (plain, init 1, 300 episodes, 20 seeds per λ) with dpw-worker run-one,
# then prints where the curves and the plot are.
# Usage: scripts/quickstart.sh [OUT_DIR]   (default: out/quickstart)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/quickstart}
bash scripts/install-deps.sh
bash scripts/build.sh build
mkdir -p "$out"
worker=build/worker/dpw-worker
seeds=20
echo "quickstart: λ ∈ {0, 0.25, 1/3, 0.5} × $seeds seeds, treasure_hunt plain, 300 episodes"
printf '%-8s %s\n' lambda "mean return of the last 20 episodes (over $seeds seeds)"
for lambda in 0 0.25 0.3333333333333333 0.5; do
  for seed in $(seq 0 $((seeds - 1))); do
    "$worker" run-one --task treasure_hunt --variant plain --lambda "$lambda" --init 1 \
      --seed "$seed" --episodes 300 -q > "$out/lambda_${lambda}_seed_${seed}.csv"
  done
  # Mean curve over seeds: episode, mean train_return.
  awk -F, 'FNR > 1 { s[$1] += $2; n[$1]++ } END { for (e in s) print e, s[e] / n[e] }' \
    "$out"/lambda_"${lambda}"_seed_*.csv | sort -n > "$out/mean_lambda_${lambda}.dat"
  printf '%-8.4g %.1f\n' "$lambda" "$(awk '$1 >= 280 { s += $2; n++ } END { print s / n }' "$out/mean_lambda_${lambda}.dat")"
done
if command -v gnuplot >/dev/null; then
  cat > "$out/plot.gp" <<GP
set terminal pngcairo size 900,600
set output '$out/quickstart.png'
set title 'Treasure Hunt (plain, init 1): mean return over $seeds seeds'
set xlabel 'episode'; set ylabel 'mean cumulated reward'; set key bottom right
plot for [l in "0 0.25 0.3333333333333333 0.5"] '$out/mean_lambda_'.l.'.dat' with lines title 'λ = '.l
GP
  gnuplot "$out/plot.gp"
fi
echo "quickstart: curves in $out/*.csv, mean curves in $out/mean_lambda_*.dat, plot $out/quickstart.png"
