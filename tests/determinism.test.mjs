// Native and browser runs are bit-identical: the wasm core in Chromium and the native `pglab`
// binary, given the same preset and seed (or the same link), reach exactly the same theta and
// return (every bit: the binary writes shortest round-trip numbers, which parse back exactly).
//
//   node --test tests/determinism.test.mjs      (after scripts/build.sh)

import assert from 'node:assert/strict';
import { test } from 'node:test';

import { openPage } from './helpers/browser.mjs';
import { bitDiff, cli, cliLink } from './helpers/reference.mjs';
import { browserSuite } from './helpers/suite.mjs';

const STEPS = 60;

/** The presets of SPEC 6 and issues 7 and 11 (the native binary's list is checked against it). */
const PRESETS = [
  'true-gradient',
  'compatible-critic',
  'incompatible-critic',
  'reinforce',
  'few-features',
  'natural-gradient',
  'stochastic-optimum',
  'shrinking-steps',
  'unweighted-critic',
  'actor-critic',
  'actor-critic-natural',
  'value-methods',
];

/** theta_N and J(theta_N) from the native binary: `--trace` prints theta_k at step k. */
function native(preset, seed) {
  const args = ['--preset', preset, '--steps', String(STEPS + 1), '--trace'];
  if (seed !== undefined) args.push('--seed', String(seed));
  const last = cli(...args)[STEPS];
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

/** The same run inside the page's wasm module (the raw binding, as the page loads it). */
async function inBrowser(preset, seed) {
  return (await page()).evaluate(
    async ({ preset, seed, steps }) => {
      const mod = await import('/pkg/pglab_wasm.js');
      await mod.default({ module_or_path: '/pkg/pglab_wasm_bg.wasm' });
      const sim = new mod.Simulation(preset, seed);
      sim.step(steps);
      const out = { theta: Array.from(sim.theta()), ret: sim.snapshot().ret, world: sim.snapshot().world, presets: mod.presets().map((p) => p.name) };
      sim.free();
      return out;
    },
    { preset, seed, steps: STEPS },
  );
}

test('the page and the native binary know the same presets', async () => {
  const b = await inBrowser('true-gradient');
  assert.deepEqual(b.presets, PRESETS);
  // The native binary refuses an unknown preset and names the ones it knows.
  assert.throws(() => cli('--preset', 'no-such', '--steps', '1'), (e) => PRESETS.every((p) => String(e.stderr).includes(p)));
});

for (const [preset, seed] of [...PRESETS.map((p) => [p, undefined]), ['reinforce', 987654321]]) {
  test(`${preset}${seed === undefined ? '' : ` seed ${seed}`}: wasm and native agree to the bit after ${STEPS} steps`, async () => {
    const n = native(preset, seed);
    const b = await inBrowser(preset, seed);
    assert.equal(b.theta.length, n.theta.length);
    assert.deepEqual(bitDiff(b.theta, n.theta), [], 'theta differs');
    assert.ok(Object.is(b.ret, n.ret), `return ${b.ret} vs native ${n.ret}`);
    // A real run, not a trivial one: theta has moved.
    assert.ok(n.theta.some((x) => Math.abs(x) > 1e-3));
    if (preset === 'stochastic-optimum') assert.equal(b.world, 'corridor');
  });
}

// Links that switch through every estimator (sampled with K = 3 and an episode cut, with and
// without the baseline), an incompatible critic on another basis, both schedules and a reset.
const LINKS = {
  'the classic world, coordinate features': {
    query:
      'features=coords&alpha=5&k=3&h=40&steps=70&changes=10:critic=unweighted;15:critic=compatible;20:critic=incompatible;25:cf=rowcol;28:critic=natural;35:schedule=shrinking;35:tau=5;45:reset;50:critic=sampled;60:baseline=off',
    critics: ['compatible', 'incompatible', 'natural', 'sampled', 'true', 'unweighted'],
    k: 12,
  },
  'the corridor, coordinate features': {
    query:
      'world=corridor&features=coords&alpha=0.1&k=3&h=40&steps=60&changes=10:critic=compatible;20:critic=incompatible;24:cf=aliased;27:critic=natural;32:schedule=shrinking;32:tau=5;40:reset;45:critic=sampled;52:baseline=off',
    critics: ['compatible', 'incompatible', 'natural', 'sampled', 'true'],
    k: 12,
  },
  // The value-based learners, with an epsilon change, a reset, the gradient, and a learner
  // again taking the gradient's theta as its action values.
  'the aliased corridor, learners and the gradient': {
    query:
      'world=corridor&features=aliased&alpha=0.1&eps=0.2&h=300&steps=80&changes=15:critic=q-learning;30:eps=0.05;40:critic=sarsa;60:reset;60:critic=true;70:critic=sarsa',
    critics: ['q-learning', 'sarsa', 'true'],
    k: 4,
  },
};

for (const [what, { query, critics, k }] of Object.entries(LINKS)) {
  test(`${what}, through every estimator, both schedules and a reset: wasm and native agree to the bit`, async () => {
    const b = await (await page()).evaluate(async (q) => {
      const mod = await import('/pkg/pglab_wasm.js');
      await mod.default({ module_or_path: '/pkg/pglab_wasm_bg.wasm' });
      const { recipe, notices } = mod.readLink(q, [], 100000);
      const sim = mod.Simulation.fromRecipe(recipe);
      const out = { theta: Array.from(sim.theta()), ret: sim.snapshot().ret, notices, clock: sim.clock() };
      sim.free();
      return out;
    }, query);
    assert.deepEqual(b.notices, []);
    const n = cliLink(query);
    assert.equal(b.clock, n.lines.length - 1, 'one native line per replayed step, then one');
    assert.deepEqual([...new Set(n.lines.map((l) => l.critic))].sort(), critics);
    assert.equal(b.theta.length, k);
    assert.deepEqual(bitDiff(b.theta, n.theta), []);
    assert.ok(Object.is(b.ret, n.ret));
    assert.ok(n.theta.some((x) => Math.abs(x) > 1e-3));
  });
}

test('no console error or off-origin request while doing so', () => {
  assert.deepEqual(session.problems, []);
});
