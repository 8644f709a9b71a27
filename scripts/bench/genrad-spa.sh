#!/bin/sh
# Accuracy and cost of genrad's solar positions (the thesis's IES equations
# and our NREL SPA) against pvlib's SPA over a year, hourly, at seven sites.
# Prints markdown tables (see docs/benchmarks.md) and pvlib's own
# time per position on stderr.
#
#   scripts/bench/genrad-spa.sh            (from the workspace root)
#
# Needs pvlib in .venv: .venv/bin/pip install pvlib==0.16.1
set -eu
cd "$(dirname "$0")/../.."
PY=${PYTHON:-.venv/bin/python}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$PY" scripts/bench/genrad-spa.py --full "$tmp/ref.csv"
export CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-target}
cargo run -q --release -p genrad --example spa_bench -- "$tmp/ref.csv"

# The cost of writing a sky: genrad --emit (our port plus its hemisphere
# check) against the real generator on the same input, 200 runs each.
cargo build -q --release -p genrad --bin genrad
G="$CARGO_TARGET_DIR/release/genrad"
RB=${RADIANCE_BIN:-.venv/lib/python3.11/site-packages/pyradiance/bin}
export RAYPATH=".:$RB/../lib"
runs() { # label, command...
    label=$1; shift
    t0=$(date +%s.%N)
    i=0; while [ $i -lt 200 ]; do "$@" > /dev/null; i=$((i + 1)); done
    t1=$(date +%s.%N)
    echo "$label $(echo "($t1 - $t0) * 5" | bc -l)"
}
echo
echo "| command | ms per run |"
echo "|---|---:|"
a=$(runs x "$RB/gensky" -ang 57.707 -135.591 -R 841.474 -B 101.689 | cut -d' ' -f2)
b=$(runs x "$G" 3 4 11 -t 2.75 --emit | cut -d' ' -f2)
c=$(runs x "$RB/gendaylit" -ang 57.707 -135.591 -W 995.439 101.689 -O 0 | cut -d' ' -f2)
d=$(runs x "$G" 3 4 11 -t 2.75 -O 0 --emit | cut -d' ' -f2)
e=$(runs x "$G" 3 4 11 -t 2.75 -O 0 --emit --exact-norm | cut -d' ' -f2)
printf '| gensky -ang 57.707 -135.591 -R 841.474 -B 101.689 | %.2f |\n' "$a"
printf '| genrad 3 4 11 -t 2.75 --emit | %.2f (%.1fx gensky) |\n' "$b" "$(echo "$b / $a" | bc -l)"
printf '| gendaylit -ang 57.707 -135.591 -W 995.439 101.689 -O 0 | %.2f |\n' "$c"
printf '| genrad 3 4 11 -t 2.75 -O 0 --emit | %.2f (%.1fx gendaylit) |\n' "$d" "$(echo "$d / $c" | bc -l)"
printf '| genrad 3 4 11 -t 2.75 -O 0 --emit --exact-norm | %.2f (%.1fx gendaylit) |\n' "$e" "$(echo "$e / $c" | bc -l)"
