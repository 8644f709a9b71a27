#!/bin/sh
# Speed/accuracy of radtrace against real rtrace on the same scene and
# machine: for each setting, wall and CPU seconds and the RMS relative error
# of the 64 sensors against the converged reference (tests/data/SCENE.ref,
# made by scripts/bench/render-reference.sh).
#   scripts/bench/render.sh [SCENE]          (default: testroom)
# Settings can be overridden: RTRACE_SETTINGS / RADTRACE_SETTINGS, one per
# line. Needs a release build: cargo build --release -p radtrace.
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
py=$root/.venv/lib/python3.11/site-packages/pyradiance
export PATH="$py/bin:$PATH"
export RAYPATH=".:$py/lib"
scene=${1:-testroom}
data=$root/crates/radtrace/tests/data
radtrace=${RADTRACE:-${CARGO_TARGET_DIR:-$root/target}/release/radtrace}
ref=$data/$scene.ref
[ -f "$ref" ] || { echo "render.sh: $ref missing: run scripts/bench/render-reference.sh" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$data"
oconv "$scene.rad" > "$tmp/scene.oct"
grep -v '^#' "$ref" > "$tmp/ref"

rms() { # file of lux values -> RMS relative difference from the reference
    paste "$1" "$tmp/ref" | awk '{d=($1-$2)/$2; s+=d*d; n++} END {printf "%.4f", sqrt(s/n)}'
}
timed() { # command... ; prints "wall cpu" seconds
    /usr/bin/time -f "%e %U" -o "$tmp/time" "$@"
    tr '\n' ' ' < "$tmp/time"
}

echo "# $scene: $(grep -vc '^#' "$scene.pts") sensors, $(nproc) cores, $(date -u +%Y-%m-%d)"
echo "| renderer | settings | wall s | cpu s | RMS rel. error |"
echo "| --- | --- | --- | --- | --- |"
: "${RTRACE_SETTINGS:=-ab 5 -ad 256 -as 128 -aa 0.2
-ab 5 -ad 512 -as 256 -aa 0.15
-ab 5 -ad 1024 -as 512 -aa 0.1
-ab 8 -ad 1024 -as 512 -aa 0.1}"
echo "$RTRACE_SETTINGS" | while read -r opts; do
    [ -n "$opts" ] || continue
    t=$(timed sh -c "rtrace -h -I $opts '$tmp/scene.oct' < '$scene.pts' | rcalc -e '\$1=179*(.265*\$1+.67*\$2+.065*\$3)' > '$tmp/out'")
    set -- $t
    echo "| rtrace | $opts | $1 | $2 | $(rms "$tmp/out") |"
done
: "${RADTRACE_SETTINGS:=-ab 8 -ad 256
-ab 8 -ad 1024
-ab 8 -ad 4096
-ab 8 -ad 16384
-ab 8 -ad 4096 --no-portals}"
echo "$RADTRACE_SETTINGS" | while read -r opts; do
    [ -n "$opts" ] || continue
    t=$(timed sh -c "'$radtrace' -h --lux $opts '$scene.rad' < '$scene.pts' > '$tmp/out'")
    set -- $t
    echo "| radtrace | $opts | $1 | $2 | $(rms "$tmp/out") |"
done
