#!/usr/bin/env bash
# Runs the Quickstart block of docs/API.md (and checks README.md's copy is identical) exactly as
# written, against a server this script starts itself on a free loopback port with a temporary
# data directory, and checks every answer; then checks that SIGTERM drains and exits 0.
#   scripts/quickstart-check.sh              uses build/server, build/release or build/test
#   SRBLAB_BIN=path/to/srblab scripts/quickstart-check.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)

bin=${SRBLAB_BIN:-}
if [[ -z "$bin" ]]; then
  for candidate in build/server/server/srblab build/release/server/srblab build/test/server/srblab; do
    if [[ -x "$root/$candidate" ]]; then bin="$root/$candidate"; break; fi
  done
fi
[[ -n "$bin" && -x "$bin" ]] || { echo "quickstart-check: build srblab first or set SRBLAB_BIN" >&2; exit 1; }

work=$(mktemp -d)
pid=""
cleanup() {
  if [[ -n "$pid" ]] && kill -0 "$pid" 2>/dev/null; then kill -TERM "$pid"; wait "$pid" || true; fi
  rm -rf "$work"
}
trap cleanup EXIT
fail() {
  echo "quickstart-check: FAIL: $*" >&2
  echo "--- quickstart stderr ---" >&2; cat "$work/qs.err" >&2 || true
  echo "--- server log (tail) ---" >&2; tail -20 "$work/server.log" >&2 || true
  exit 1
}

"$bin" serve --host 127.0.0.1 --port 0 --data-dir "$work/data" >"$work/server.out" 2>"$work/server.log" &
pid=$!
port=""
for _ in $(seq 1 100); do
  port=$(grep -o 'listening on http://127\.0\.0\.1:[0-9]*' "$work/server.out" 2>/dev/null | grep -o '[0-9]*$' || true)
  [[ -n "$port" ]] && break
  kill -0 "$pid" 2>/dev/null || fail "server exited at startup"
  sleep 0.1
done
[[ -n "$port" ]] || fail "server did not print its port"

# The first fenced block under a "Quickstart" heading of a Markdown file.
quickstart_block() {
  awk '/^#+ Quickstart/ { in_section = 1; next }
       in_section && /^#+ / { exit }
       in_section && /^```/ { if (in_block) exit; in_block = 1; next }
       in_block { print }' "$1"
}
quickstart_block "$root/docs/API.md" >"$work/quickstart.sh"
# The README carries a copy (pasted from docs/API.md): it must be the same commands.
if [[ -f "$root/README.md" ]] && grep -q '^#\+ Quickstart' "$root/README.md"; then
  quickstart_block "$root/README.md" >"$work/readme-quickstart.sh"
  diff -u "$work/quickstart.sh" "$work/readme-quickstart.sh" >"$work/readme.diff" ||
    { cat "$work/readme.diff" >&2; fail "README.md's quickstart differs from docs/API.md's"; }
fi
commands=$(grep -c . "$work/quickstart.sh" || true)
[[ "$commands" -ge 5 ]] || fail "no Quickstart block found in docs/API.md"
sed -i "s/127\.0\.0\.1:8080/127.0.0.1:$port/g" "$work/quickstart.sh"
grep -q '127.0.0.1:8080' "$work/quickstart.sh" && fail "address substitution failed"

mkdir "$work/run"
# The block is written for a clone's root (it diagnoses a shipped record by its path there); it
# runs in a scratch folder so that its downloads land there.
ln -s "$root/tests" "$work/run/tests"
(cd "$work/run" && timeout 120 bash -euo pipefail "$work/quickstart.sh" >"$work/qs.out" 2>"$work/qs.err") ||
  fail "the quickstart block failed (exit $?)"

out="$work/qs.out"
is_png() { [[ -s "$1" ]] && [[ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" == "89504e470d0a1a0a" ]]; }
grep -q '"status":"ok"' "$out" || fail "healthz did not answer ok"
grep -q '"bpfo_hz":115\.95' "$out" || fail "frequencies did not give BPFO = 115.95 Hz"
grep -q '"name":"22216-EK"' "$out" || fail "bearing catalog entry missing"
grep -q '"peaks":\[' "$out" || fail "force-profile did not answer its peaks"
grep -q '"run_id":"[0-9a-f]\{24\}"' "$out" || fail "force-profile gave no run_id"
grep -q '"error"' "$out" && fail "an error answer in the quickstart output: $(grep -o '"error":{[^}]*}' "$out" | head -1)"
is_png "$work/run/spectrum.png" || fail "spectrum.png is not a PNG"
is_png "$work/run/force.png" || fail "force.png is not a PNG"
is_png "$work/run/sweep.png" || fail "sweep.png is not a PNG"
csv=$(ls "$work/run"/srblab-force-profile-*-force.csv 2>/dev/null | head -1)
[[ -n "$csv" ]] || fail "force CSV not saved under its Content-Disposition name"
[[ "$(head -1 "$csv")" == "t_s,x_N,y_N,z_N" ]] || fail "force CSV header is $(head -1 "$csv")"
rows=$(($(wc -l <"$csv") - 1))
[[ "$rows" -eq 20000 ]] || fail "force CSV has $rows rows, expected 20000"
awk -F, 'NR > 1 && NF != 4 { bad = 1 } END { exit bad }' "$csv" || fail "force CSV rows are not 4 numeric columns"
grep -q '"runs":\[' "$out" || fail "runs list missing"
grep -q '"summary":"Outer race fault: BPFO family at 107\.6 Hz' "$out" ||
  fail "diagnose did not find CWRU record 130's outer race fault at 107.6 Hz"

# SIGTERM drains and exits 0.
kill -TERM "$pid"
rc=0
wait "$pid" || rc=$?
pid=""
[[ "$rc" -eq 0 ]] || fail "server exited $rc after SIGTERM"
grep -q 'srblab: stopped' "$work/server.log" || fail "server did not log a clean stop"

echo "quickstart-check: OK ($commands commands against 127.0.0.1:$port; PNGs, CSV and SIGTERM drain checked)"
