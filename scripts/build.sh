#!/usr/bin/env bash
# Build the static site into dist/: the wasm module (optimised by wasm-opt), its JS glue and
# the page. Any static host can serve dist/ as it is.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh

cargo build --quiet --release -p pglab-wasm --target wasm32-unknown-unknown
# The article's figures are drawn from the native CLI's output (scripts/article-figures.mjs).
cargo build --quiet --release -p pglab-cli
rm -rf dist
mkdir -p dist/pkg
wasm-bindgen --target web --no-typescript --out-dir dist/pkg \
  target/wasm32-unknown-unknown/release/pglab_wasm.wasm
node_modules/.bin/wasm-opt -Oz --enable-simd --enable-bulk-memory --enable-nontrapping-float-to-int \
  --enable-sign-ext --enable-mutable-globals --enable-reference-types --enable-multivalue \
  dist/pkg/pglab_wasm_bg.wasm -o dist/pkg/pglab_wasm_bg.wasm
cp -r web/. dist/
# The page's script as one minified module (its imports inlined; compare.js, imported when
# the side-by-side view opens, too): the first grid waits for one request, not thirty, and
# the parser is not starved while they stream in. The sources stay in dist/js/ beside it
# (the spread worker and the embed load them as they are); the stylesheets are minified in
# place.
esbuild() { node_modules/.bin/esbuild --log-level=warning "$@"; }
esbuild dist/pkg/pglab_wasm.js --minify --keep-names --format=esm --outfile=dist/pkg/pglab_wasm.js --allow-overwrite
# The wasm glue is bundled into the facade (js/model.js, and so into js/main.js): its raw
# classes live in that module's scope, never exported to the page, so page code (a host page,
# the console) cannot reach the page's wasm instance but through the facade. Importing
# pkg/pglab_wasm.js by its address gives a module of its own, with its own instance once
# initialised. The spread worker, in a realm of its own, still imports pkg/ as it is.
esbuild dist/js/model.js --bundle --format=esm --minify --keep-names --outfile=dist/js/model.js --allow-overwrite
esbuild dist/js/main.js --bundle --format=esm --minify --keep-names --outfile=dist/js/main.js --allow-overwrite
# The <pglab-sim> element's copy of the widget's sheet: inside a shadow root a rem is the host
# page's root font size, so every rem becomes px at 16 px (the :host rule's font size).
sed -E 's/([0-9]*\.?[0-9]+)rem\b/calc(\1 * 16px)/g' dist/styles/pglab.css > dist/styles/pglab-sim.css
if grep -qE '[0-9.]rem\b' dist/styles/pglab-sim.css; then echo 'pglab-sim.css still has rem units' >&2; exit 1; fi
for css in dist/styles/pglab.css dist/styles/pglab-sim.css dist/styles/lab.css dist/article/article.css; do
  esbuild "$css" --minify --outfile="$css" --allow-overwrite
done
# The article's text face, straight from its npm package (web/fonts/README.md); the math face
# is a committed subset, already in web/fonts/.
for face in 400-normal 400-italic 700-normal; do
  cp "node_modules/@fontsource/stix-two-text/files/stix-two-text-latin-$face.woff2" "dist/fonts/stix-two-text-$face.woff2"
done
if [ -f scripts/render-article.mjs ]; then
  node scripts/render-article.mjs dist
  # The article's source fragments are inputs, not pages: only the rendered page ships.
  rm -f dist/article/before.html dist/article/tour.html dist/article/after.html
fi
# The first screen as a still picture in the page, drawn by the built page itself: it shows
# before the wasm and the page's module are ready, and the widget replaces it.
node scripts/prerender-first-screen.mjs dist
printf 'built dist/ (wasm %s bytes)\n' "$(wc -c < dist/pkg/pglab_wasm_bg.wasm)"
