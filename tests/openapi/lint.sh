#!/usr/bin/env bash
# The OpenAPI document of a live srblab lints clean with an independent linter: Redocly CLI
# (its recommended rules), pinned in tests/openapi/package.json and package-lock.json and
# installed with `npm ci` into LINT_DIR in the build tree on the first run. Two servers are
# started on free loopback ports (one without a token, one with), each one's /openapi.json is
# linted, and any error or warning fails the test. No npm, or an npm registry that cannot be
# reached, fails it with a message saying so: it never skips.
#   tests/openapi/lint.sh SRBLAB_BINARY LINT_DIR
set -euo pipefail

bin=${1:?usage: lint.sh SRBLAB_BINARY LINT_DIR}
lint_dir=${2:?usage: lint.sh SRBLAB_BINARY LINT_DIR}
here=$(cd "$(dirname "$0")" && pwd)
pinned=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["dependencies"]["@redocly/cli"])' \
  "$here/package.json")

if ! command -v npm >/dev/null || ! command -v node >/dev/null; then
  echo "lint.sh: FAIL: node and npm are missing (scripts/install-deps.sh installs Debian's nodejs and npm)" >&2
  exit 1
fi

redocly="$lint_dir/node_modules/@redocly/cli/bin/cli.js"
installed=""
[[ -f "$lint_dir/node_modules/@redocly/cli/package.json" ]] &&
  installed=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["version"])' \
    "$lint_dir/node_modules/@redocly/cli/package.json")
if [[ "$installed" != "$pinned" ]]; then
  echo "lint.sh: installing @redocly/cli $pinned into $lint_dir (npm ci, registry $(npm config get registry))"
  mkdir -p "$lint_dir"
  cp "$here/package.json" "$here/package-lock.json" "$lint_dir/"
  if ! npm ci --prefix "$lint_dir" --no-audit --no-fund --fetch-timeout=30000 --fetch-retries=1 \
       >"$lint_dir/npm.log" 2>&1; then
    tail -20 "$lint_dir/npm.log" >&2
    echo "lint.sh: FAIL: could not install @redocly/cli $pinned from the npm registry" \
         "$(npm config get registry) (offline? see $lint_dir/npm.log)" >&2
    exit 1
  fi
fi

work=$(mktemp -d "${TMPDIR:-/tmp}/srblab-lint-XXXXXX")
pids=()
cleanup() {
  for pid in "${pids[@]}"; do
    kill -TERM "$pid" 2>/dev/null && wait "$pid" 2>/dev/null || true
  done
  rm -rf "$work"
}
trap cleanup EXIT

# Starts a server with extra flags, writes its /openapi.json to $work/$name.json.
fetch_spec() {
  local name=$1
  shift
  "$bin" serve --host 127.0.0.1 --port 0 --data-dir "$work/$name-data" --quiet "$@" \
    >"$work/$name.out" 2>"$work/$name.err" &
  local pid=$!
  pids+=("$pid")
  local port=""
  for _ in $(seq 1 2400); do  # until it listens or exits (2 min: a bound, not a timing)
    port=$(grep -o 'listening on http://127.0.0.1:[0-9]*' "$work/$name.out" | grep -o '[0-9]*$' || true)
    [[ -n "$port" ]] && break
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.05
  done
  [[ -n "$port" ]] || { echo "lint.sh: the server did not start" >&2; cat "$work/$name.err" >&2; exit 1; }
  curl -sf -H "Authorization: Bearer lint-token" "http://127.0.0.1:$port/openapi.json" \
    -o "$work/$name.json"
}
fetch_spec open
fetch_spec token --token lint-token

# From the temp dir, so that no redocly.yaml of a parent directory changes the rules.
cd "$work"
status=0
for name in open token; do
  REDOCLY_TELEMETRY=off REDOCLY_SUPPRESS_UPDATE_NOTICE=true \
    node "$redocly" lint --extends=recommended --format=json "$work/$name.json" \
    >"$work/$name.lint.json" 2>"$work/$name.lint.err" || true
  python3 - "$name" "$work/$name.lint.json" "$pinned" <<'PY' || status=1
import json, sys
name, path, pinned = sys.argv[1:]
try:
    report = json.load(open(path))
except ValueError:
    print(f"lint.sh: {name}: redocly printed no JSON report")
    sys.exit(1)
totals = report["totals"]
for p in report["problems"]:
    where = p["location"][0].get("pointer", "") if p["location"] else ""
    print(f"  {p['severity']:5} {p['ruleId']:32} {where}: {p['message']}")
print(f"lint.sh: {name}: redocly {report['version']} (pinned {pinned}), recommended rules: "
      f"{totals['errors']} errors, {totals['warnings']} warnings")
sys.exit(0 if report["version"] == pinned and totals["errors"] == 0 and totals["warnings"] == 0 else 1)
PY
done
exit "$status"
