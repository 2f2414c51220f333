#!/usr/bin/env bash
# Sets up a fresh machine and runs every test: formatting, clippy, the Rust unit and API tests
# (SQLite and PostgreSQL), and the browser end-to-end tests in headless Chromium.
set -euo pipefail
cd "$(dirname "$0")/.."
bash .ci/install-tools.sh
python3 -c "import h5py, numpy, minari, PIL, mujoco, gymnasium" 2>/dev/null \
  || pip install --quiet h5py numpy pillow "minari[hdf5]" "gymnasium[mujoco]"
# The PostgreSQL tests fail without a server: use the machine's, or start a throwaway one.
eval "$(bash scripts/test-postgres.sh)"

cargo fmt --all -- --check
bash scripts/guards.sh patches
# The app crate is built once for the server (ssr) and once for the browser (hydrate, WASM);
# the two feature sets must never meet in one cargo invocation.
cargo clippy -p migrations -p server --all-targets -- -D warnings
cargo clippy -p app --features ssr --all-targets -- -D warnings
cargo clippy -p frontend --target wasm32-unknown-unknown -- -D warnings
cargo test -p migrations -p server
cargo test -p app --features ssr
bash scripts/build-site.sh
bash scripts/guards.sh wasm
cargo build -p server
# The benchmark command still runs end to end (a tiny workload; the figures are not judged).
target/debug/unirlhf bench --pairs 8 --relabel-steps 2000
target/debug/unirlhf policy bench --steps 10 --warmup 2
(cd end2end && node --test tests/)
