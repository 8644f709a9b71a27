#!/bin/bash
# Time radcal against real rcalc evaluating skybright.cal's skybr on the same
# directions (text in, text out), then radcal's evaluation alone.
# CPU seconds (user+sys) are reported beside wall time, because the shared
# build machine is often loaded.
# Usage: scripts/bench/radcal.sh [N]   (N directions, default 1000000)
set -eu
N=${1:-1000000}
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
RAD=$ROOT/.venv/lib/python3.11/site-packages/pyradiance
export RAYPATH=.:$RAD/lib
export CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-/work/target-radcal}
cargo build -q --release -p radcal --example skybright_eval
BIN=$CARGO_TARGET_DIR/release/examples/skybright_eval
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
awk -v n="$N" 'BEGIN { srand(7); for (i = 0; i < n; i++) { z = 0.02 + 0.97*rand(); a = 6.2831853*rand(); r = sqrt(1-z*z); printf "%.9f %.9f %.9f\n", r*cos(a), r*sin(a), z } }' > "$TMP/dirs"
TIMEFORMAT='%R %U %S'
{ time "$RAD/bin/rcalc" -f rayinit.cal -f skybright.cal \
  -e 'A1=1;A2=14.06;A3=25.74;A4=0.8441;A5=0.373648;A6=0.380788;A7=0.845806;' \
  -e 'Dx=$1;Dy=$2;Dz=$3;$1=skybr' < "$TMP/dirs" > "$TMP/rcalc.out"; } 2> "$TMP/t1"
{ time "$BIN" < "$TMP/dirs" > "$TMP/radcal.out"; } 2> "$TMP/t2"
paste "$TMP/rcalc.out" "$TMP/radcal.out" | awk '{ d = ($1 - $2) / ($1 > 1e-9 ? $1 : 1e-9); if (d < 0) d = -d; if (d > m) m = d } END { printf "max relative difference rcalc vs radcal: %.2e\n", m }'
read -r rw ru rs < "$TMP/t1"
read -r ow ou os < "$TMP/t2"
awk -v n="$N" -v rw="$rw" -v rc="$(echo "$ru + $rs" | bc)" -v ow="$ow" -v oc="$(echo "$ou + $os" | bc)" 'BEGIN {
  printf "%d directions, text in and out:\n  rcalc  wall %.2f s, cpu %.2f s\n  radcal wall %.2f s, cpu %.2f s\n  cpu ratio rcalc/radcal %.2f\n", n, rw, rc, ow, oc, rc / oc }'
{ time "$BIN" --eval-only "$N"; } 2> "$TMP/t3"
read -r ew eu es < "$TMP/t3"
awk -v n="$N" -v c="$(echo "$eu + $es" | bc)" 'BEGIN { printf "evaluation only: %.0f ns cpu per skybr\n", c * 1e9 / n }'
