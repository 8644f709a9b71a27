#!/bin/sh
# Makes the converged rtrace references the render crate's comparison tests
# read (crates/radtrace/tests/data/*.ref). Slow (minutes): run once, check in.
#   scripts/bench/render-reference.sh [scene...]     (default: testroom sunroom)
#   RTRACE_OPTS='-ab 6 ...' sets the rtrace options.
# Each .ref holds the exact command on its '#' lines, then one illuminance in
# lux per sensor of SCENE.pts.
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
py=$root/.venv/lib/python3.11/site-packages/pyradiance
export PATH="$py/bin:$PATH"
export RAYPATH=".:$py/lib"
data=$root/crates/radtrace/tests/data
# No irradiance cache (-aa 0): rtrace's unbiased estimate, with -ad 131072
# hemisphere samples at the first bounce (a standard error of about 0.6 %
# per sensor for the test room), paths below. The cached alternative
# (-ab 8 -ad 4096 -as 2048 -aa 0.05 -ar 512) did not finish in 45 minutes
# on the shared 2-core machine, and carries the cache's interpolation bias.
opts=${RTRACE_OPTS:-"-ab 8 -ad 131072 -aa 0 -lw 1e-7 -dt 0"}
cd "$data"
for scene in ${*:-testroom sunroom}; do
    oct=$(mktemp)
    oconv "$scene.rad" > "$oct"
    start=$(date +%s)
    rtrace -h -I $opts "$oct" < "$scene.pts" |
        rcalc -e '$1=179*(.265*$1+.67*$2+.065*$3)' > "$scene.ref.tmp"
    end=$(date +%s)
    {
        echo "# oconv $scene.rad > $scene.oct"
        echo "# rtrace -h -I $opts $scene.oct < $scene.pts | rcalc -e '\$1=179*(.265*\$1+.67*\$2+.065*\$3)'"
        echo "# pyradiance 1.3.1 binaries, RAYPATH=.:pyradiance/lib, $((end - start)) s wall"
        cat "$scene.ref.tmp"
    } > "$scene.ref"
    rm -f "$scene.ref.tmp" "$oct"
    echo "$scene.ref: $((end - start)) s"
done
