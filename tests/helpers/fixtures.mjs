// The corpus of fixtures/ (docs/testing.md, "The fixture corpus"): the page links of
// fixtures/links.txt, the run descriptions of fixtures/recipes/ and the world files of
// fixtures/worlds/, with the outcomes fixtures/expected.json recorded for each. Shared by
// scripts/fixtures.sh, which records them, and tests/fixtures.test.mjs, which checks the page.

import { readdirSync, readFileSync } from 'node:fs';

import { ROOT } from './reference.mjs';

export const FIXTURES = `${ROOT}fixtures/`;
export const RECIPES = `${FIXTURES}recipes/`;
export const WORLDS = `${FIXTURES}worlds/`;
export const EXPECTED = `${FIXTURES}expected.json`;

/** The links of links.txt with their line numbers (blank lines and `#` comments skipped). */
export function readLinks() {
  return readFileSync(`${FIXTURES}links.txt`, 'utf8')
    .split('\n')
    .map((text, i) => ({ line: i + 1, link: text.trim() }))
    .filter(({ link }) => link !== '' && !link.startsWith('#'));
}

/** The `.json` files of a fixture directory, sorted by name. */
export const jsonFiles = (dir) => readdirSync(dir).filter((f) => f.endsWith('.json')).sort();

/** How many panels a link's side-by-side part names (the core's count: non-empty, at most 4). */
export function panelCount(link) {
  const part = link.replace(/^\?/, '').split('&').find((p) => p.startsWith('compare='));
  return part ? Math.min(4, part.slice('compare='.length).split(',').filter(Boolean).length) : 0;
}

/**
 * theta as fixtures/expected.json records it: its length and the 64-bit FNV-1a hash of its
 * numbers' little-endian IEEE 754 bytes, in order, as 16 hex digits (every bit counts).
 */
export function thetaHash(theta) {
  const view = new DataView(new ArrayBuffer(8 * theta.length));
  theta.forEach((x, i) => view.setFloat64(8 * i, x, true));
  const bytes = new Uint8Array(view.buffer);
  let h = 0xcbf29ce484222325n;
  for (const b of bytes) h = ((h ^ BigInt(b)) * 0x100000001b3n) & 0xffffffffffffffffn;
  return { len: theta.length, fnv1a64: h.toString(16).padStart(16, '0') };
}

/** fixtures/expected.json, parsed. */
export const readExpected = () => JSON.parse(readFileSync(EXPECTED, 'utf8'));
