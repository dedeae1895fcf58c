#!/usr/bin/env bash
# Record fixtures/expected.json from today's release CLI (target/release/pglab): for every
# link of fixtures/links.txt (and every panel of a side-by-side one) and every run
# description of fixtures/recipes/, the run description it reads as (`pglab describe`), the
# length and FNV-1a hash of theta after its replay and J there (the extra line of
# `pglab run ... --steps 1 --trace`, which starts from the replayed state); for every world
# file of fixtures/worlds/, the world as `pglab world --world FILE` prints it and its J*.
#
# Run it ONLY ON PURPOSE: when a fixture is added, or when an outcome is meant to change (a
# change of the math, a new default). The expected file is what the tests hold every later
# build to, bit for bit (crates/pglab-core/tests/tests/fixtures.rs, crates/pglab-cli/tests/
# cli.rs, tests/fixtures.test.mjs); regenerating it to make a failing test pass hides the
# very change the corpus is there to catch. Review `git diff fixtures/expected.json` after.
#
#   bash scripts/fixtures.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --quiet --release -p pglab-cli
node --input-type=module - <<'EOF'
import { execFileSync } from 'node:child_process';
import { writeFileSync } from 'node:fs';

import { EXPECTED, RECIPES, WORLDS, jsonFiles, panelCount, readLinks, thetaHash } from './tests/helpers/fixtures.mjs';
import { PGLAB } from './tests/helpers/reference.mjs';

const pglab = (...args) => execFileSync(PGLAB, args, { encoding: 'utf8', maxBuffer: 1 << 28 });

/** What a replay reads as and where it ends; `args` name it (`--link L [--panel N]`, `--recipe F`). */
function outcome(...args) {
  const recipe = pglab('describe', ...args).trim();
  const last = pglab('run', ...args, '--steps', '1', '--trace').trim().split('\n').pop();
  // J as the CLI wrote it (its shortest round-trip text); theta parsed (exactly: the text is
  // shortest round trip) and hashed.
  const ret = /^\{"step":\d+,"return":(-?\d[^,]*),/.exec(last);
  if (!ret) throw new Error(`pglab run ${args.join(' ')}: no finite return in ${last.slice(0, 200)}`);
  return { recipe, theta: thetaHash(JSON.parse(last).theta.flat()), return: ret[1] };
}

const links = readLinks().map(({ link }) => {
  const entry = { link, ...outcome('--link', link) };
  const n = panelCount(link);
  if (n > 0) entry.panels = Array.from({ length: n }, (_, i) => outcome('--link', link, '--panel', String(i + 1)));
  return entry;
});
const recipes = Object.fromEntries(jsonFiles(RECIPES).map((f) => [f, outcome('--recipe', `${RECIPES}${f}`)]));
const worlds = Object.fromEntries(
  jsonFiles(WORLDS).map((f) => {
    const line = pglab('world', '--world', `${WORLDS}${f}`).trim();
    const m = /^(\{.*),"optimal_return":(-?\d[^,}]*)\}$/.exec(line);
    if (!m) throw new Error(`pglab world --world ${f}: no optimal_return at the end of ${line.slice(0, 200)}`);
    return [f, { world: `${m[1]}}`, optimal_return: m[2] }];
  }),
);
const expected = {
  about: 'Recorded by scripts/fixtures.sh from the release pglab; run it only when an outcome is meant to change (docs/testing.md).',
  links,
  recipes,
  worlds,
};
writeFileSync(EXPECTED, `${JSON.stringify(expected, null, 1)}\n`);
console.log(`fixtures/expected.json: ${links.length} links (${links.filter((l) => l.panels).length} side by side), ${Object.keys(recipes).length} run descriptions, ${Object.keys(worlds).length} world files`);
EOF
