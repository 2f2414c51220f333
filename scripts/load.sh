#!/usr/bin/env bash
# Load figures on this machine: starts the release server on a fresh store, runs
# `unirlhf loadtest` against it and prints the server's own latency histogram for the hot routes.
# usage: scripts/load.sh ANNOTATORS SECONDS THINK_MS   (build first: cargo build --release -p server)
# STORE=postgres: a fresh PostgreSQL database (at $PG, default postgres://postgres@127.0.0.1:5432;
#   `eval "$(bash scripts/test-postgres.sh)"` starts one) instead of a SQLite file.
# REPLICAS=N (PostgreSQL): N servers on one database, ports PORT.., and one client that spreads
#   its annotators over them.
# REPLICA_CPUS=F (root, Linux cgroups v1 or v2): each server gets at most F of one core, as if each
#   ran on its own small machine; on a 2-core box one uncapped server already saturates the
#   cores it shares with PostgreSQL, so this is how growth with replicas can be seen here.
# Extra server environment: EXTRA="UNIRLHF_LEASE_SECS=60 ..." scripts/load.sh 100 20 0
set -euo pipefail
cd "$(dirname "$0")/.."
BIN="${BIN:-$PWD/target/release/unirlhf}"
PORT="${PORT:-38111}"
STORE="${STORE:-sqlite}"
REPLICAS="${REPLICAS:-1}"
PG="${PG:-${UNIRLHF_TEST_PG:-postgres://postgres@127.0.0.1:5432}}"
URL="http://127.0.0.1:$PORT"
D="$(mktemp -d)"
PIDS=()
DBNAME=""
CAPS=()
cleanup() {
  for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${PIDS[@]}"; do wait "$p" 2>/dev/null || true; done
  for c in "${CAPS[@]}"; do rmdir "$c" 2>/dev/null || true; done
  if [ -n "$DBNAME" ]; then psql "$PG/postgres" -qc "DROP DATABASE IF EXISTS $DBNAME" >/dev/null || true; fi
  rm -rf "$D"
}
trap cleanup EXIT
# Puts process $1 in a new cgroup allowed $REPLICA_CPUS of one core.
cap_cpu() {
  local quota c
  quota=$(python3 -c "import sys; print(int(float(sys.argv[1]) * 100000))" "$REPLICA_CPUS")
  if [ -f /sys/fs/cgroup/cgroup.controllers ]; then
    c="/sys/fs/cgroup/unirlhf_load_$$_$2"
    mkdir "$c" && echo "$quota 100000" >"$c/cpu.max"
  elif [ -d /sys/fs/cgroup/cpu ]; then
    c="/sys/fs/cgroup/cpu/unirlhf_load_$$_$2"
    mkdir "$c" && echo 100000 >"$c/cpu.cfs_period_us" && echo "$quota" >"$c/cpu.cfs_quota_us"
  else
    echo "REPLICA_CPUS: no writable cgroup cpu controller under /sys/fs/cgroup" >&2; exit 1
  fi
  CAPS+=("$c")
  echo "$1" >"$c/cgroup.procs"
}
case "$STORE" in
  sqlite)
    [ "$REPLICAS" = 1 ] || { echo "REPLICAS needs STORE=postgres (SQLite is one process)" >&2; exit 1; }
    DB="sqlite://$D/load.db?mode=rwc" ;;
  postgres)
    DBNAME="unirlhf_load_$$"
    psql "$PG/postgres" -qc "CREATE DATABASE $DBNAME" >/dev/null
    DB="$PG/$DBNAME" ;;
  *) echo "STORE is sqlite or postgres" >&2; exit 1 ;;
esac
URLS=()
for i in $(seq 0 $((REPLICAS - 1))); do
  port=$((PORT + i))
  if curl -s "http://127.0.0.1:$port/readyz" >/dev/null; then echo "port $port is busy" >&2; exit 1; fi
  env ${EXTRA:-} DATABASE_URL="$DB" UNIRLHF_ADMIN_PASSWORD=admin-password-1 \
    "$BIN" serve --addr "127.0.0.1:$port" >"$D/server-$i.log" 2>&1 &
  PIDS+=($!)
  [ -z "${REPLICA_CPUS:-}" ] || cap_cpu "$!" "$i"
  URLS+=("http://127.0.0.1:$port")
done
for u in "${URLS[@]}"; do
  for _ in $(seq 1 100); do curl -sf "$u/readyz" >/dev/null && break; sleep 0.3; done
done
H=(-H "origin: $URL" -H 'content-type: application/json')
curl -sf -c "$D/jar" "${H[@]}" -d '{"name":"admin","password":"admin-password-1"}' \
  "$URL/api/v1/auth/login" >/dev/null
TOK=$(curl -sf -b "$D/jar" "${H[@]}" -d '{"name":"load"}' "$URL/api/v1/tokens" \
  | python3 -c 'import sys, json; print(json.load(sys.stdin)["token"])')
MORE=()
for u in "${URLS[@]:1}"; do MORE+=(--replica "$u"); done
echo "store: $STORE, servers: ${#URLS[@]}${REPLICA_CPUS:+, each capped at $REPLICA_CPUS of a core}"
"$BIN" loadtest --url "$URL" "${MORE[@]}" --annotators "$1" --seconds "$2" --think-ms "$3" \
  --queries 100000 --token "$TOK" | tail -8
for u in "${URLS[@]}"; do
echo "server $u (histogram bucket bounds, seconds):"
curl -sf -H "authorization: Bearer $TOK" "$u/metrics" | python3 -c '
import collections, re, sys
b = collections.defaultdict(dict)
for line in sys.stdin:
    m = re.match(r"unirlhf_http_request_duration_seconds_bucket\{(.*)\} (\S+)", line)
    if m:
        lab = dict(re.findall(r"(\w+)=\"([^\"]*)\"", m.group(1)))
        le = float("inf") if lab["le"] == "+Inf" else float(lab["le"])
        b[(lab["method"], lab["route"])][le] = float(m.group(2))
for (method, route), v in sorted(b.items()):
    tot = v[float("inf")]
    if tot < 100:
        continue
    q = lambda p: min(le for le, c in v.items() if c >= p * tot)
    print(f"{method} {route}: {int(tot)} p50<={q(.5)} p99<={q(.99)} share<=25ms {v[0.025] / tot:.2f}")
'
done
