#!/usr/bin/env bash
# The Release suite under load, to show that no test races the clock: ctest runs the whole
# suite 3 times (--repeat until-fail:3, two tests at a time) while stress-ng keeps two CPU hogs
# busy beside it on the same cores. Every test must pass every time: a test that waits on an
# event passes however slow the machine is. Run by hand (about 3 times the suite's time), not in
# CI; docs/RELIABILITY.md "The suite under load" has the figures.
#   bash scripts/stress-suite.sh            # builds build/test (Release) first, like test.sh
#   SRBLAB_STRESS_REPEAT=5 bash scripts/stress-suite.sh
#   bash scripts/stress-suite.sh -R Jobs    # extra arguments go to ctest
# stress-ng (Debian's) is installed through scripts/install-deps.sh --stress if it is missing.
set -euo pipefail
cd "$(dirname "$0")/.."
repeat=${SRBLAB_STRESS_REPEAT:-3}
hogs=2  # stress-ng --cpu workers: as many as this machine's two cores

command -v stress-ng >/dev/null || bash scripts/install-deps.sh --stress
bash scripts/install-deps.sh

launcher=()
if command -v ccache >/dev/null; then
  export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
echo "== Release build"
cmake -S . -B build/test -DCMAKE_BUILD_TYPE=Release -DSRBLAB_WERROR=ON "${launcher[@]}" >/dev/null
cmake --build build/test -j"$(nproc)"

# The hogs run until this script ends, whichever way it ends.
stress-ng --cpu "$hogs" --quiet &
hog=$!
trap 'kill "$hog" 2>/dev/null || true; wait "$hog" 2>/dev/null || true' EXIT

echo "== the Release suite $repeat times beside stress-ng --cpu $hogs"
start=$(date +%s)
status=0
ctest --test-dir build/test --output-on-failure -j2 --repeat until-fail:"$repeat" "$@" || status=$?
echo "stress-suite: $repeat runs of the suite beside stress-ng --cpu $hogs, $(($(date +%s) - start)) s," \
  "ctest exit status $status"
exit "$status"
