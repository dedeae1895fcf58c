#!/usr/bin/env bash
# Regenerate web/fonts/stix-two-math.woff2, the math font the article ships: STIX Two Math
# from the npm package @fontsource/stix-two-math (OFL-1.1), cut down to the characters
# MathML formulas use (ASCII, Latin-1, Greek, the common operators, arrows and delimiters, and
# the Mathematical Italic, Greek italic and double-struck letters that Chromium maps <mi>x</mi>
# and \mathbb to) with every OpenType feature and the MATH table kept, so sums and fractions
# still get their display sizes, limits and stretchy delimiters. Hinting is dropped (about a
# quarter of the bytes; the browsers that render MathML ignore it on screens of today).
#
# Needs Python's fontTools and brotli (pip install fonttools brotli). The build does not run
# this: the output is committed, so CI needs no Python. Run it after changing the ranges or
# the package version:   bash scripts/subset-math-font.sh
set -euo pipefail
cd "$(dirname "$0")/.."

src=node_modules/@fontsource/stix-two-math/files/stix-two-math-latin-400-normal.woff2
[ -f "$src" ] || { echo "subset-math-font: $src not found (run scripts/setup.sh)" >&2; exit 1; }
command -v pyftsubset >/dev/null || { echo "subset-math-font: pyftsubset not found (pip install fonttools brotli)" >&2; exit 1; }

# Operators, relations, arrows, delimiters and accents past Latin-1 and Greek, one by one.
ops=$(python3 -c '
s = "±×÷−∓∗∘√∝∞∠∧∨∩∪∫∬∮≈≠≡≤≥≪≫≲≳⊂⊃⊆⊇⊕⊗⊤⊥⋅⋯⋮⋱…∈∉∋∑∏∐∂∇∃∀¬→←↔⇒⇐⇔↦↑↓‖′″‴⟨⟩⌊⌋⌈⌉ℝℕℤℚℓℏ∅∼≃≅∣∥\u2061\u2062\u2063ˆˇ˜¯˙ϵϑϕϱϖ"
print(",".join("U+%04X" % ord(c) for c in s))')
ranges="U+0020-007E,U+00A0-00FF,U+0300-030F,U+0391-03C9,U+2000-2027,$ops"
ranges="$ranges,U+1D434-1D467,U+1D6E2-1D71B,U+1D538-1D56B,U+1D7D8-1D7E1" # math italic, Greek italic, double-struck

mkdir -p web/fonts
pyftsubset "$src" --unicodes="$ranges" --layout-features='*' --no-hinting \
  --flavor=woff2 --output-file=web/fonts/stix-two-math.woff2
printf 'web/fonts/stix-two-math.woff2: %s bytes\n' "$(wc -c < web/fonts/stix-two-math.woff2)"
