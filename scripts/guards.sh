#!/usr/bin/env bash
# Guards for what was once measured by hand (test.sh runs them):
#   guards.sh patches  every [patch.crates-io] entry of Cargo.toml is what Cargo.lock resolves
#                      (cargo silently ignores a patch whose version no longer matches)
#   guards.sh wasm     the gzipped WASM bundle stays under the limit (1.5 MB)
set -euo pipefail
cd "$(dirname "$0")/.."
case "${1:-}" in
  patches)
    python3 - <<'PY'
import sys, tomllib
manifest = tomllib.load(open("Cargo.toml", "rb"))
lock = tomllib.load(open("Cargo.lock", "rb"))
patches = manifest.get("patch", {}).get("crates-io", {})
bad = []
if lock.get("patch", {}).get("unused"):
    bad.append(f"Cargo.lock lists unused patches: {lock['patch']['unused']}")
for name, spec in patches.items():
    pkgs = [p for p in lock["package"] if p["name"] == name]
    local = [p for p in pkgs if "source" not in p]
    if not local:
        bad.append(f"patch `{name}` ({spec.get('path')}) is not used: Cargo.lock resolves "
                   f"{[p.get('source', 'path') + ' ' + p['version'] for p in pkgs]}")
    elif len(pkgs) > len(local):
        bad.append(f"patch `{name}` is used, but a registry copy is built beside it: "
                   f"{[p['version'] for p in pkgs if 'source' in p]}")
if bad:
    sys.exit("guards: " + "\n  ".join(bad))
print(f"guards: {len(patches)} patches in use: {', '.join(patches)}")
PY
    ;;
  wasm)
    wasm="${UNIRLHF_SITE_ROOT:-target/site}/pkg/unirlhf_bg.wasm"
    limit=1500000
    size=$(gzip -9 -c "$wasm" | wc -c)
    if [ "$size" -gt "$limit" ]; then
      echo "guards: $wasm is $size bytes gzipped, over the $limit-byte limit" >&2
      exit 1
    fi
    echo "guards: WASM $size bytes gzipped (limit $limit)"
    ;;
  *)
    echo "usage: guards.sh patches|wasm" >&2
    exit 2
    ;;
esac
