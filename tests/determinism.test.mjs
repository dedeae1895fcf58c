// Native and browser runs are bit-identical: the wasm core in Chromium and the native `pglab`
// binary, given the same preset and seed, reach exactly the same theta and return (every
// bit: JSON numbers from serde_json round-trip exactly into JS numbers).
//
//   node --test tests/determinism.test.mjs      (after scripts/build.sh)

import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { test } from 'node:test';

import { openPage } from './helpers/browser.mjs';
import { ROOT } from './helpers/reference.mjs';
import { browserSuite } from './helpers/suite.mjs';

const STEPS = 60;

/** theta_N and J(theta_N) from the native binary: `--trace` prints theta_k at step k. */
function native(preset, seed) {
  const args = ['run', '--preset', preset, '--steps', String(STEPS + 1), '--trace'];
  if (seed !== undefined) args.push('--seed', String(seed));
  const lines = execFileSync(`${ROOT}target/debug/pglab`, args, { encoding: 'utf8' }).trim().split('\n');
  const last = JSON.parse(lines[STEPS]);
  return { theta: last.theta.flat(), ret: last.return };
}

const suite = browserSuite();
let session; // one page for every run, opened by the first

async function page() {
  if (!session) {
    session = await openPage(suite.browser, suite.server.origin);
    await session.page.goto(`${suite.server.origin}/index.html`);
  }
  return session.page;
}

/** The same run inside the page's wasm module. */
async function inBrowser(preset, seed) {
  return (await page()).evaluate(
    async ({ preset, seed, steps }) => {
      const mod = await import('/pkg/pglab_wasm.js');
      await mod.default({ module_or_path: '/pkg/pglab_wasm_bg.wasm' });
      const sim = new mod.Simulation(preset, seed);
      sim.step(steps);
      const out = { theta: Array.from(sim.theta()), ret: sim.snapshot().ret };
      sim.free();
      return out;
    },
    { preset, seed, steps: STEPS },
  );
}

for (const [preset, seed] of [
  ['true-gradient', undefined],
  ['compatible-critic', undefined],
  ['incompatible-critic', undefined],
  ['reinforce', undefined],
  ['reinforce', 987654321],
]) {
  test(`${preset}${seed === undefined ? '' : ` seed ${seed}`}: wasm and native agree to the bit after ${STEPS} steps`, async () => {
    const n = native(preset, seed);
    const b = await inBrowser(preset, seed);
    assert.equal(b.theta.length, 100);
    const differing = b.theta.map((x, i) => (Object.is(x, n.theta[i]) ? -1 : i)).filter((i) => i >= 0);
    assert.deepEqual(differing, [], `theta differs at ${differing.length} entries`);
    assert.ok(Object.is(b.ret, n.ret), `return ${b.ret} vs native ${n.ret}`);
    // A real run, not a trivial one: theta has moved.
    assert.ok(n.theta.some((x) => Math.abs(x) > 1e-3));
  });
}

test('no console error or off-origin request while doing so', () => {
  assert.deepEqual(session.problems, []);
});
