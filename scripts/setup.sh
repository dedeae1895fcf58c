#!/usr/bin/env bash
# Install whatever is missing to build and test pglab; quick and silent when all is present.
#   - the wasm32-unknown-unknown Rust target
#   - wasm-bindgen-cli at exactly the wasm-bindgen version in Cargo.lock
#   - Debian's Chromium (for the browser tests)
#   - the npm packages of package-lock.json (playwright-core, binaryen's wasm-opt, esbuild, temml, axe-core, the STIX Two fonts)
set -euo pipefail
cd "$(dirname "$0")/.."

say() { printf 'setup: %s\n' "$*" >&2; }

if ! rustup target list --installed 2>/dev/null | grep -qx wasm32-unknown-unknown; then
  say "adding the wasm32-unknown-unknown target"
  rustup target add wasm32-unknown-unknown
fi

# The CLI must match the crate exactly, or the generated glue does not fit the module.
want=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/[^0-9.]/, "", $0); print; exit }' Cargo.lock)
if [ -z "$want" ]; then
  say "cannot find wasm-bindgen in Cargo.lock; run 'cargo generate-lockfile' first"
  exit 1
fi
have=$(wasm-bindgen --version 2>/dev/null | awk '{print $2}' || true)
if [ "$have" != "$want" ]; then
  say "installing wasm-bindgen-cli $want (found '${have:-none}'); this takes a few minutes"
  # No --locked: the CLI's own lock file names a crate version this registry may lack.
  cargo install wasm-bindgen-cli --version "$want"
fi

if [ "${PGLAB_SKIP_BROWSER:-0}" != 1 ] && [ ! -x /usr/bin/chromium ]; then
  say "installing Debian's chromium"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq chromium >/dev/null
fi

if [ ! -x node_modules/.bin/wasm-opt ] || [ ! -x node_modules/.bin/esbuild ] || [ ! -d node_modules/playwright-core ] || [ ! -d node_modules/temml ] || [ ! -d node_modules/axe-core ] \
   || [ ! -d node_modules/@fontsource/stix-two-text ] || [ ! -d node_modules/@fontsource/stix-two-math ] \
   || [ package-lock.json -nt node_modules/.package-lock.json ]; then
  say "installing npm packages"
  npm ci --no-audit --no-fund --loglevel=error
fi
