#!/usr/bin/env bash
# Builds the libFuzzer request target with clang (ASan + UBSan) and runs it for a given time,
# seeded from examples/, the diagnose and recorder-file seeds (scripts/fuzz-seeds.py) and
# tests/testdata/fuzz/ (crash reproducers kept as regression inputs).
#   scripts/fuzz.sh [SECONDS=600] [JOBS=1]
# Findings land in build/fuzz/findings/ (crash-*, leak-*, timeout-*); copy each fixed one into
# tests/testdata/fuzz/regressions/ so ctest replays it (tests/api/fuzz_regression_test.cc).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-600}
jobs=${2:-1}
bash scripts/install-deps.sh
cmake -S . -B build/fuzz -DSRBLAB_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DSRBLAB_BUILD_TESTS=OFF -DSRBLAB_BUILD_BENCH=OFF >/dev/null
cmake --build build/fuzz --target srblab_request_fuzzer -j"$(nproc)"
corpus=build/fuzz/corpus
mkdir -p "$corpus" build/fuzz/findings
python3 scripts/fuzz-seeds.py "$corpus"
cp -n tests/testdata/fuzz/regressions/* tests/testdata/fuzz/seeds/* "$corpus"/ 2>/dev/null || true
parallel=()
# With -jobs libFuzzer writes each worker's log to fuzz-N.log in the current folder.
((jobs > 1)) && parallel=(-jobs="$jobs" -workers="$jobs")
cd build/fuzz
ASAN_OPTIONS=detect_leaks=1 fuzz/srblab_request_fuzzer corpus "${parallel[@]}" \
  -max_total_time="$seconds" -max_len=65536 -timeout=20 -rss_limit_mb=4096 \
  -artifact_prefix=findings/ -print_final_stats=1
