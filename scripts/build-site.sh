#!/usr/bin/env bash
# Builds the browser side into target/site: the hydrate WASM (cargo + wasm-bindgen, no
# cargo-leptos, nothing downloaded), the CSS and the public files. The server serves that folder.
set -euo pipefail
cd "$(dirname "$0")/.."
SITE="${UNIRLHF_SITE_ROOT:-target/site}"
cargo build -p frontend --lib --target wasm32-unknown-unknown --profile wasm-release
mkdir -p "$SITE/pkg"
wasm-bindgen --target web --no-typescript --remove-name-section --remove-producers-section \
  --out-dir "$SITE/pkg" --out-name unirlhf target/wasm32-unknown-unknown/wasm-release/frontend.wasm
# No wasm-opt: on this build (opt-level z, fat LTO) binaryen 132's -Oz/-Os shrink the raw file but
# grow the gzipped one (1.45 → 1.52 MB), and gzip is what browsers download.
cp style/main.css "$SITE/pkg/unirlhf.css"
if [ -d public ]; then cp -r public/. "$SITE/"; fi
echo "site built in $SITE ($(du -h "$SITE/pkg/unirlhf_bg.wasm" | cut -f1) wasm," \
  "$(gzip -9 -c "$SITE/pkg/unirlhf_bg.wasm" | wc -c) bytes gzipped)"
