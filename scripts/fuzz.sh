#!/bin/sh
# Builds the libFuzzer target with clang and runs it for the given number of
# seconds (default 60) on a scratch copy of the seed corpus, so the grown
# corpus and any crash artifacts stay out of the source tree.
# Usage: scripts/fuzz.sh [seconds]
set -eu
seconds=${1:-60}
root=$(cd "$(dirname "$0")/.." && pwd)
build="$root/build-fuzz"
CXX=${CXX:-clang++} cmake -S "$root" -B "$build" -DSDLC_FUZZ=ON -DSDLC_TESTS=OFF -DSDLC_BENCH=OFF \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" -j"${JOBS:-2}" --target fuzz_parser
work="$build/fuzz-run"
mkdir -p "$work/corpus" "$work/artifacts"
cp "$root"/fuzz/corpus/* "$work/corpus/"
cd "$work"
exec "$build/fuzz/fuzz_parser" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
  -artifact_prefix="$work/artifacts/" "$work/corpus"
