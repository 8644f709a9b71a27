#!/bin/sh
# Streaming benchmark of the MOG filters: peak memory must not grow with the
# input. Generates a small (SMALL bytes) and a large (BIG bytes, >= 1 GB)
# MOG stream with the genmog example, runs each streaming filter over both
# in release mode under /usr/bin/time -v, and prints a markdown table of
# wall and CPU time, throughput per CPU second and peak resident memory
# (paste it into docs/benchmarks.md). On a shared machine wall time
# includes waiting for a core; CPU time (user + system) does not.
# Filters not built yet are skipped.
#
#   scripts/bench/mog-stream.sh            # 100 MB and 1.1 GB
#   BIG=300000000 TOOLS="mogcheck mogtri" scripts/bench/mog-stream.sh
#   BASE_BIN=/path/to/old/release scripts/bench/mog-stream.sh
#       adds rows for that directory's filters (an earlier build) on the
#       small input, and checks both builds write the same bytes there
set -eu
cd "$(dirname "$0")/../.."
: "${CARGO_TARGET_DIR:=target}"
export CARGO_TARGET_DIR
SMALL=${SMALL:-100000000}
BIG=${BIG:-1100000000}
TOOLS=${TOOLS:-mogcheck moginfo mogpunch mogtri}
WORK=${WORK:-$(mktemp -d)}
trap 'rm -rf "$WORK"' EXIT

cargo build -q --release -p mog --bins --example genmog
BIN="$CARGO_TARGET_DIR/release"
"$BIN/examples/genmog" --bytes "$SMALL" > "$WORK/small.mog"
"$BIN/examples/genmog" --bytes "$BIG" > "$WORK/big.mog"

echo "| filter | input | bytes | wall s | CPU s | MB per CPU s | peak RSS MiB |"
echo "|---|---|---:|---:|---:|---:|---:|"
run() { # label, binary, size, output file
    f="$WORK/$3.mog"
    bytes=$(wc -c < "$f")
    # mogcheck exits 1 when it finds errors; the run still counts.
    /usr/bin/time -v "$2" "$f" > "$4" 2> "$WORK/time.txt" || true
    wall=$(sed -n 's/.*Elapsed (wall clock) time (h:mm:ss or m:ss): //p' "$WORK/time.txt" |
        awk -F: '{ if (NF == 3) print $1 * 3600 + $2 * 60 + $3; else print $1 * 60 + $2 }')
    user=$(sed -n 's/.*User time (seconds): //p' "$WORK/time.txt")
    sys=$(sed -n 's/.*System time (seconds): //p' "$WORK/time.txt")
    rss=$(sed -n 's/.*Maximum resident set size (kbytes): //p' "$WORK/time.txt")
    awk -v t="$1" -v s="$3" -v b="$bytes" -v w="$wall" -v u="$user" -v y="$sys" -v r="$rss" \
        'BEGIN { c = u + y; printf "| %s | %s | %d | %.1f | %.1f | %.0f | %.1f |\n", t, s, b, w, c, b / 1e6 / c, r / 1024 }'
}
for tool in $TOOLS; do
    [ -x "$BIN/$tool" ] || { echo "| $tool | (not built) | | | | | |"; continue; }
    for size in small big; do
        run "$tool" "$BIN/$tool" "$size" /dev/null
    done
    if [ -n "${BASE_BIN:-}" ] && [ -x "$BASE_BIN/$tool" ]; then
        run "$tool (before)" "$BASE_BIN/$tool" small /dev/null
        "$BASE_BIN/$tool" "$WORK/small.mog" > "$WORK/before.out" 2> /dev/null || true
        "$BIN/$tool" "$WORK/small.mog" > "$WORK/after.out" 2> /dev/null || true
        cmp -s "$WORK/before.out" "$WORK/after.out" || { echo "$tool output differs from BASE_BIN's" >&2; exit 1; }
        rm -f "$WORK/before.out" "$WORK/after.out"
    fi
done
