#!/usr/bin/env bash
# Makes sure a PostgreSQL server answers for the PostgreSQL tests and prints the line that
# points them at it (`export UNIRLHF_TEST_PG=...`; test.sh evals it). The tests FAIL without one,
# so when none answers at $UNIRLHF_TEST_PG (default postgres://postgres@127.0.0.1:5432) this
# starts a throwaway cluster (Debian's `postgresql`, installed if missing) on a free port, with
# trust auth, in a temporary folder. Messages go to stderr.
set -euo pipefail
url="${UNIRLHF_TEST_PG:-postgres://postgres@127.0.0.1:5432}"
if command -v psql >/dev/null 2>&1 && psql "$url/postgres" -Atqc 'SELECT 1' >/dev/null 2>&1; then
  echo "export UNIRLHF_TEST_PG=$url"
  exit 0
fi
echo "test-postgres: no server answers at $url; starting a throwaway cluster" >&2
if ! ls /usr/lib/postgresql/*/bin/initdb >/dev/null 2>&1; then
  echo "test-postgres: apt-get install postgresql" >&2
  apt-get update -qq >&2
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq postgresql >/dev/null
fi
bin="$(ls -d /usr/lib/postgresql/*/bin | sort -V | tail -1)"
dir="$(mktemp -d /tmp/unirlhf-pg.XXXXXX)"
port="$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')"
as_pg=()
if [ "$(id -u)" = 0 ]; then
  # initdb refuses to run as root.
  id postgres >/dev/null 2>&1 || useradd --system --no-create-home postgres
  chown postgres "$dir"
  as_pg=(runuser -u postgres --)
fi
"${as_pg[@]}" "$bin/initdb" -D "$dir/data" -U postgres -A trust >"$dir/initdb.log" 2>&1 \
  || { cat "$dir/initdb.log" >&2; exit 1; }
"${as_pg[@]}" "$bin/pg_ctl" -D "$dir/data" -l "$dir/server.log" -w \
  -o "-p $port -k $dir -c listen_addresses=127.0.0.1 -c max_connections=300 -c fsync=off" start >&2 \
  || { cat "$dir/server.log" >&2; exit 1; }
echo "test-postgres: PostgreSQL on 127.0.0.1:$port (data in $dir)" >&2
echo "export UNIRLHF_TEST_PG=postgres://postgres@127.0.0.1:$port"
