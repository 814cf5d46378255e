#!/usr/bin/env bash
# Installs what is missing, builds everything with warnings as errors and runs the whole ctest
# suite twice: a Release build, then the same suite built with AddressSanitizer and
# UndefinedBehaviorSanitizer. This is the README's test command and what CI runs (.ci/run).
#   SRBLAB_SKIP_SANITIZE=1 bash scripts/test.sh   # Release suite only (a quicker local check)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
jobs=$(nproc)
# ccache (scripts/install-deps.sh) keeps the objects of earlier runs; with the clone's root as its
# base directory a later clone at the same path compiles only what changed. A cold cache costs a
# few percent over a plain build.
launcher=()
if command -v ccache >/dev/null; then
  export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi

echo "== Release build and tests"
cmake -S . -B build/test -DCMAKE_BUILD_TYPE=Release -DSRBLAB_WERROR=ON "${launcher[@]}" >/dev/null
cmake --build build/test -j"$jobs"
ctest --test-dir build/test --output-on-failure -j"$jobs"

if [[ "${SRBLAB_SKIP_SANITIZE:-0}" != 1 ]]; then
  echo "== ASan + UBSan build and tests"
  # -O1 keeps sanitized tests fast; -g1 (line tables) gives reports their file:line at a fraction
  # of full debug info's compile time; benchmarks are not built (timings mean nothing there).
  cmake -S . -B build/asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
    -DSRBLAB_WERROR=ON -DSRBLAB_SANITIZE=ON -DSRBLAB_BUILD_BENCH=OFF "${launcher[@]}" >/dev/null
  cmake --build build/asan -j"$jobs"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build/asan --output-on-failure -j"$jobs"
fi
