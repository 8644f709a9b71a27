#!/bin/sh
# The 2 % target: radtrace (release) on all 64 sensors of the test room and
# the sunlit room against the checked-in rtrace references. Prints the RMS
# relative difference per scene; exits 1 if any exceeds 2 %.
#   scripts/bench/render-check.sh [radtrace options]   (default: -ab 8 -ad 4096)
# Needs: cargo build --release -p radtrace
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
py=$root/.venv/lib/python3.11/site-packages/pyradiance
export RAYPATH=".:$py/lib:$root/libraries"
radtrace=${RADTRACE:-${CARGO_TARGET_DIR:-$root/target}/release/radtrace}
opts=${*:-"-ab 8 -ad 4096"}
cd "$root/crates/radtrace/tests/data"
status=0
for scene in testroom sunroom; do
    start=$(date +%s.%N)
    "$radtrace" -h --lux $opts "$scene.rad" < "$scene.pts" > "/tmp/render-check-$$.txt"
    end=$(date +%s.%N)
    grep -v '^#' "$scene.ref" | paste "/tmp/render-check-$$.txt" - |
        awk -v s="$scene" -v t="$(echo "$end - $start" | bc)" -v o="$opts" '
            {d=($1-$2)/$2; q+=d*d; n++; if (d<0) d=-d; if (d>m) m=d}
            END {r=sqrt(q/n); printf "%s: radtrace %s: RMS %.2f %%, max %.2f %%, %.1f s\n", s, o, 100*r, 100*m, t; exit (r > 0.02)}' ||
        status=1
done
rm -f "/tmp/render-check-$$.txt"
exit $status
