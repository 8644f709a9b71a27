#!/usr/bin/env bash
# Picture correctness (docs/benchmarks.md, "radpict: pictures against rpict"):
#  (1) illuminance at a desk point summed from a hemispherical fisheye
#      radiance picture (L cos theta d omega over its pixels) against
#      radtrace -I at the same point;
#  (2) a perspective picture against real rpict of the same scene and view
#      at converged settings: relative RMS of luminance over 8 x 8 blocks;
#  (3) with LADDER=1, CPU seconds and block error against the rpict
#      reference for a ladder of radpict and rpict settings.
# Scenes: the thesis's test room and its sunlit variant
# (crates/radtrace/tests/data/{testroom,sunroom}.rad).
#
#   cargo build --release -p radpict -p radtrace && scripts/bench/radpict.sh
#
# Settings can be overridden: X (picture size, default 128), REF (rpict's
# reference settings), OURS (radpict's), SCENES, OUT (keeps the pictures).
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$PWD
BIN=${BIN:-${CARGO_TARGET_DIR:-$root/target}/release}
RADIANCE_BIN=${RADIANCE_BIN:-$root/.venv/lib/python3.11/site-packages/pyradiance/bin}
RADIANCE_LIB=${RADIANCE_LIB:-$root/.venv/lib/python3.11/site-packages/pyradiance/lib}
export PATH=$RADIANCE_BIN:$PATH
export RAYPATH=.:$RADIANCE_LIB
X=${X:-128}
SCENES=${SCENES:-testroom sunroom}
VIEW=${VIEW:--vtv -vp 2 0.4 1.5 -vd 0 1 -0.35 -vu 0 0 1 -vh 75 -vv 60}
REF=${REF:--ab 7 -ad 2048 -as 1024 -aa 0.07 -ar 512 -lw 1e-4}
OURS=${OURS:--ab 7 -ad 512}
OUT=${OUT:-$(mktemp -d)}
mkdir -p "$OUT"
data=$root/crates/radtrace/tests/data
cmp() { python3 "$root/scripts/bench/pictcmp.py" "$@"; }
# CPU seconds (user + system) of a command, its stdout to $1
cpu() {
    local out=$1; shift
    /usr/bin/time -f "%U %S %e" -o "$OUT/time" "$@" > "$out"
    awk '{ printf "%.2f %.2f", $1 + $2, $3 }' "$OUT/time"
}

echo "## (1) fisheye illuminance against radtrace -I (lux), desk point 2 2 0.85"
echo "| scene | fisheye sum | radtrace -I | difference |"
echo "| --- | --- | --- | --- |"
for s in $SCENES; do
    "$BIN/radpict" -vth -vp 2 2 0.85 -vd 0 0 1 -vu 0 1 0 -vh 180 -vv 180 \
        -x 256 -y 256 -ps 1 -pj 1 -ab 2 -ad 64 "$data/$s.rad" > "$OUT/$s-fisheye.hdr"
    e_pic=$(cmp fisheye "$OUT/$s-fisheye.hdr")
    e_pt=$(echo "2 2 0.85 0 0 1" | "$BIN/radtrace" -h --lux -ab 3 -ad 32768 "$data/$s.rad")
    awk -v s="$s" -v a="$e_pic" -v b="$e_pt" \
        'BEGIN { printf "| %s | %.1f | %.1f | %+.2f %% |\n", s, a, b, 100 * (a / b - 1) }'
done

echo
echo "## (2) perspective picture against rpict, ${X} x ${X} asked, 8 x 8 blocks"
echo "view: $VIEW"
echo "| scene | renderer | settings | cpu s | wall s | block RMS | mean |"
echo "| --- | --- | --- | --- | --- | --- | --- |"
for s in $SCENES; do
    oconv "$data/$s.rad" > "$OUT/$s.oct"
    if [ ! -s "$OUT/$s-ref.hdr" ]; then
        t=$(cpu "$OUT/$s-ref.hdr" rpict $VIEW -x "$X" -y "$X" -ps 1 $REF "$OUT/$s.oct")
        echo "| $s | rpict (reference) | $REF -ps 1 | ${t% *} | ${t#* } | - | - |"
    fi
    t=$(cpu "$OUT/$s-ours.hdr" "$BIN/radpict" $VIEW -x "$X" -y "$X" -ps 1 $OURS "$data/$s.rad")
    read -r rms mean n < <(cmp blocks "$OUT/$s-ref.hdr" "$OUT/$s-ours.hdr" 8)
    echo "| $s | radpict | $OURS -ps 1 | ${t% *} | ${t#* } | $rms % | $mean % |"
    if [ "${LADDER:-0}" = 1 ]; then
        for o in "-ab 7 -ad 32" "-ab 7 -ad 64" "-ab 7 -ad 128" "-ab 7 -ad 256"; do
            t=$(cpu "$OUT/$s-l.hdr" "$BIN/radpict" $VIEW -x "$X" -y "$X" -ps 1 $o "$data/$s.rad")
            read -r rms mean n < <(cmp blocks "$OUT/$s-ref.hdr" "$OUT/$s-l.hdr" 8)
            echo "| $s | radpict | $o -ps 1 | ${t% *} | ${t#* } | $rms % | $mean % |"
        done
        for o in "-ab 7 -ad 128 -as 64 -aa 0.3 -ar 64" "-ab 7 -ad 256 -as 128 -aa 0.2 -ar 128" \
                 "-ab 7 -ad 512 -as 256 -aa 0.15 -ar 256"; do
            t=$(cpu "$OUT/$s-l.hdr" rpict $VIEW -x "$X" -y "$X" -ps 1 $o "$OUT/$s.oct")
            read -r rms mean n < <(cmp blocks "$OUT/$s-ref.hdr" "$OUT/$s-l.hdr" 8)
            echo "| $s | rpict | $o -ps 1 | ${t% *} | ${t#* } | $rms % | $mean % |"
        done
    fi
done
echo
echo "pictures in $OUT"
