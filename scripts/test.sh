#!/usr/bin/env bash
# The one test command: installs what is missing, builds, and runs every suite.
#   formatting, clippy (-D warnings), docs (-D warnings), the core on wasm32, cargo tests,
#   the static site build, and the browser tests in headless Chromium.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh

# Each step says when it starts (seconds since the start of the script), so a slow phase shows.
step() { printf '\n== [%ss] %s\n' "$SECONDS" "$*"; }

step "cargo fmt --check"
cargo fmt --all --check
step "cargo clippy (all targets, -D warnings)"
cargo clippy --quiet --workspace --all-targets -- -D warnings
step "the core builds for wasm32 (pure: no I/O, no OS entropy); clippy on the wasm layer there"
cargo check --quiet -p pglab-core --target wasm32-unknown-unknown
cargo clippy --quiet -p pglab-wasm --target wasm32-unknown-unknown -- -D warnings
step "cargo doc (-D warnings)"
RUSTDOCFLAGS="-D warnings" cargo doc --quiet --workspace --no-deps
step "cargo test (the ci-test profile: optimised, no LTO)"
cargo test --workspace --profile ci-test
step "build the site"
bash scripts/build.sh
if [ -d tests ] && ls tests/*.test.mjs >/dev/null 2>&1; then
  step "browser tests (headless Chromium)"
  node --test --test-concurrency=1 tests/
fi
echo
echo "pglab: all suites passed in ${SECONDS}s"
