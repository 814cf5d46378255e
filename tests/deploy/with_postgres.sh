#!/usr/bin/env bash
# Runs a command next to a throwaway PostgreSQL server: initdb in a fresh temp dir, a free
# loopback port, listen_addresses=127.0.0.1, the unix socket in the temp dir. Exports
# SRBLAB_TEST_POSTGRES=postgresql://srblab@127.0.0.1:PORT/srblab_test, runs the command, and
# always stops the server and removes the directory (exit, error, SIGTERM from a ctest timeout).
#   tests/deploy/with_postgres.sh COMMAND [ARGS...]
# Debian 12's postgresql package (15). initdb refuses to run as root: as root, the server runs as
# the `postgres` user. Durability is off (fsync, synchronous_commit): it is a test database.
set -euo pipefail

PG_BIN=${SRBLAB_PG_BIN:-/usr/lib/postgresql/15/bin}
if [[ ! -x "$PG_BIN/initdb" || ! -x "$PG_BIN/pg_ctl" ]]; then
  echo "with_postgres: no initdb/pg_ctl in $PG_BIN (apt-get install postgresql)" >&2
  exit 1
fi
if (($# == 0)); then
  echo "usage: $0 COMMAND [ARGS...]" >&2
  exit 2
fi

tmp=$(mktemp -d "${TMPDIR:-/tmp}/srblab-pg-XXXXXX")
as_pg=()
if [[ $(id -u) -eq 0 ]]; then
  chown postgres: "$tmp"
  as_pg=(runuser -u postgres --)
fi
child=""

cleanup() {
  local rc=$?
  trap - EXIT INT TERM HUP
  if [[ -n "$child" ]] && kill -0 "$child" 2>/dev/null; then
    kill "$child" 2>/dev/null || true
    wait "$child" 2>/dev/null || true
  fi
  if [[ -f "$tmp/data/postmaster.pid" ]]; then
    "${as_pg[@]}" "$PG_BIN/pg_ctl" -D "$tmp/data" -m immediate -w -t 30 stop >/dev/null 2>&1 || true
  fi
  rm -rf "$tmp"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 143' TERM
trap 'exit 130' INT
trap 'exit 129' HUP

free_port() {
  python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

"${as_pg[@]}" "$PG_BIN/initdb" -D "$tmp/data" -U srblab -A trust -E UTF8 --no-sync \
  >"$tmp/initdb.log" 2>&1 || { cat "$tmp/initdb.log" >&2; exit 1; }

# A port picked free may be taken before the server binds it: try a few.
started=0
for _ in 1 2 3; do
  port=$(free_port)
  if "${as_pg[@]}" "$PG_BIN/pg_ctl" -D "$tmp/data" -l "$tmp/server.log" -w -t 120 \
       -o "-c listen_addresses=127.0.0.1 -p $port -k $tmp -c fsync=off \
           -c synchronous_commit=off -c full_page_writes=off -c max_connections=200" \
       start >/dev/null 2>&1; then
    started=1
    break
  fi
done
if ((started == 0)); then
  echo "with_postgres: the server did not start:" >&2
  cat "$tmp/server.log" >&2 || true
  exit 1
fi

"$PG_BIN/createdb" -h 127.0.0.1 -p "$port" -U srblab srblab_test
export SRBLAB_TEST_POSTGRES="postgresql://srblab@127.0.0.1:$port/srblab_test"
echo "with_postgres: PostgreSQL $("$PG_BIN/postgres" --version | awk '{print $3}') on 127.0.0.1:$port"

# In the background so that a signal reaches the trap at once, not after the command ends.
set +e
"$@" &
child=$!
wait "$child"
rc=$?
child=""
exit "$rc"
