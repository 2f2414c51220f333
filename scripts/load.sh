#!/usr/bin/env bash
# Load figures on this machine: starts the release server on a fresh SQLite file, runs
# `unirlhf loadtest` against it and prints the server's own latency histogram for the hot routes.
# usage: scripts/load.sh ANNOTATORS SECONDS THINK_MS   (build first: cargo build --release -p server)
# Extra server environment: EXTRA="UNIRLHF_LEASE_SECS=60 ..." scripts/load.sh 100 20 0
set -euo pipefail
cd "$(dirname "$0")/.."
BIN="${BIN:-$PWD/target/release/unirlhf}"
PORT="${PORT:-38111}"
URL="http://127.0.0.1:$PORT"
D="$(mktemp -d)"
if curl -s "$URL/readyz" >/dev/null; then echo "port $PORT is busy" >&2; exit 1; fi
env ${EXTRA:-} DATABASE_URL="sqlite://$D/load.db?mode=rwc" UNIRLHF_ADMIN_PASSWORD=admin-password-1 \
  "$BIN" serve --addr "127.0.0.1:$PORT" >"$D/server.log" 2>&1 &
SP=$!
trap 'kill $SP 2>/dev/null; wait $SP 2>/dev/null; rm -rf "$D"' EXIT
for _ in $(seq 1 100); do curl -sf "$URL/readyz" >/dev/null && break; sleep 0.3; done
H=(-H "origin: $URL" -H 'content-type: application/json')
curl -sf -c "$D/jar" "${H[@]}" -d '{"name":"admin","password":"admin-password-1"}' \
  "$URL/api/v1/auth/login" >/dev/null
TOK=$(curl -sf -b "$D/jar" "${H[@]}" -d '{"name":"load"}' "$URL/api/v1/tokens" \
  | python3 -c 'import sys, json; print(json.load(sys.stdin)["token"])')
"$BIN" loadtest --url "$URL" --annotators "$1" --seconds "$2" --think-ms "$3" --queries 100000 \
  --token "$TOK" | tail -8
echo "server side (histogram bucket bounds, seconds):"
curl -sf -H "authorization: Bearer $TOK" "$URL/metrics" | python3 -c '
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
