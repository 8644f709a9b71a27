#!/bin/sh
# The irradiance cache: radtrace with -aa > 0 against rtrace with its cache,
# the same ladder of settings, error against time on the 64 sensors of a
# room (render.sh's table; the reference is tests/data/SCENE.ref).
#   scripts/bench/render-cache.sh [SCENE]      (default: testroom)
# Needs a release build: cargo build --release -p radtrace.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
ladder="-ab 8 -ad 128 -as 64 -aa 0.3
-ab 8 -ad 256 -as 128 -aa 0.2
-ab 8 -ad 512 -as 256 -aa 0.15
-ab 8 -ad 1024 -as 512 -aa 0.1"
RTRACE_SETTINGS=${RTRACE_SETTINGS:-$ladder} \
RADTRACE_SETTINGS=${RADTRACE_SETTINGS:-$ladder} \
    exec "$here/render.sh" "${1:-testroom}"
