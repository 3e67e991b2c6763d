#!/usr/bin/env bash
# The main command: installs what is missing, builds, and runs the quickstart sweep
# (examples/quickstart.toml: every Treasure Hunt variant, λ ∈ {0, 0.25, 1/3, 0.5},
# init ∈ {1, 5}, 20 seeds) with local workers on loopback DDS, then prints the results
# and where the DB and the plot are, and the dashboard command.
# Usage: scripts/quickstart.sh [OUT_DIR]   (default: out/quickstart)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/quickstart}
bash scripts/install-deps.sh
bash scripts/build.sh build
mkdir -p "$out"
db=$out/results.db
build/coordinator/dpw-coordinator sweep examples/quickstart.toml --db "$db"

# A first look at the curves: mean ± 95% CI per λ, one panel per variant × init; the data
# (quickstart.dat) and the gnuplot script (quickstart.gp) stay beside the PNG.
build/coordinator/dpw-coordinator plot --db "$db" --sweep quickstart --out "$out/quickstart.png"
echo "quickstart: results DB $db — try:"
echo "  build/coordinator/dpw-coordinator results --db $db"
echo "  build/coordinator/dpw-coordinator compare --db $db --sweep quickstart"
echo "  sqlite3 $db \"SELECT variant, init, lambda, seeds_done, round(mean, 1), round(ci95, 1) FROM cell_final\""
echo "quickstart: plot $out/quickstart.png; watch it in a browser (Ctrl-C to stop):"
echo "  build/coordinator/dpw-coordinator dashboard --db $db    # then open http://127.0.0.1:8765/"
