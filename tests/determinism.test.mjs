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

/**
 * A k x k perfect maze carved here by a depth-first search with its own generator (a linear
 * congruential one, not the core's): rooms at even rows and columns, the goal in the far
 * room, a trap in the middle one, the start a dozen moves from the goal, gamma 0.99. Big
 * enough for the sparse solve, and a tree, so the solver takes its minimum-degree order.
 */
function jsMaze(k, seed) {
  let x = seed >>> 0;
  const next = (n) => {
    x = (Math.imul(x, 1664525) + 1013904223) >>> 0;
    return x % n;
  };
  const rooms = Math.ceil(k / 2);
  const open = new Array(k * k).fill(false);
  const seen = new Array(rooms * rooms).fill(false);
  const stack = [[0, 0]];
  seen[0] = open[0] = true;
  while (stack.length) {
    const [r, c] = stack[stack.length - 1];
    const nbrs = [[r - 1, c], [r + 1, c], [r, c - 1], [r, c + 1]].filter(([a, b]) => a >= 0 && b >= 0 && a < rooms && b < rooms && !seen[a * rooms + b]);
    if (!nbrs.length) {
      stack.pop();
      continue;
    }
    const [a, b] = nbrs[next(nbrs.length)];
    seen[a * rooms + b] = true;
    open[2 * a * k + 2 * b] = true;
    open[(r + a) * k + (c + b)] = true;
    stack.push([a, b]);
  }
  const far = 2 * (rooms - 1);
  const mid = 2 * Math.floor(rooms / 2);
  // The start a dozen moves from the goal along the maze (breadth first from the goal), so
  // a few steps of ascent already move J; from the far corner they would not.
  const dist = new Array(k * k).fill(-1);
  const queue = [far * k + far];
  dist[far * k + far] = 0;
  let start = 0;
  while (queue.length) {
    const s = queue.shift();
    if (dist[s] === 12) start = start || s;
    const [r, c] = [Math.floor(s / k), s % k];
    for (const [a, b] of [[r - 1, c], [r + 1, c], [r, c - 1], [r, c + 1]]) {
      const t = a * k + b;
      if (a >= 0 && b >= 0 && a < k && b < k && open[t] && dist[t] < 0) {
        dist[t] = dist[s] + 1;
        queue.push(t);
      }
    }
  }
  const walls = [];
  for (let s = 0; s < k * k; s++) {
    const cell = [Math.floor(s / k), s % k];
    const special = (cell[0] === far && cell[1] === far) || (cell[0] === mid && cell[1] === mid);
    if (!open[s] && !special) walls.push(cell);
  }
  return {
    rows: k,
    cols: k,
    start: [Math.floor(start / k), start % k],
    gamma: 0.99,
    step_reward: -0.01,
    terminals: [
      { at: [far, far], reward: 1, name: 'goal' },
      { at: [mid, mid], reward: -1, name: 'trap' },
    ],
    walls,
    swapped: [],
  };
}

test('a 50 x 50 maze at gamma 0.99: wasm and native agree to the bit after 20 steps', async () => {
  const maze = jsMaze(50, 2026);
  assert.ok(maze.walls.length > 1000, 'a maze, mostly walls');
  const query = `world=${encodeURIComponent(JSON.stringify(maze))}&alpha=20&steps=20`;
  const b = await (await page()).evaluate(async (q) => {
    const mod = await import('/pkg/pglab_wasm.js');
    await mod.default({ module_or_path: '/pkg/pglab_wasm_bg.wasm' });
    const { recipe, notices } = mod.readLink(q, [], 100000);
    const sim = mod.Simulation.fromRecipe(recipe);
    const snap = sim.snapshot();
    const out = { theta: Array.from(sim.theta()), ret: snap.ret, notices, clock: sim.clock(), rows: snap.rows };
    sim.free();
    return out;
  }, query);
  assert.deepEqual(b.notices, []);
  assert.equal(b.rows, 50);
  assert.equal(b.clock, 20);
  const n = cliLink(query);
  assert.equal(n.lines.length, 21);
  assert.equal(b.theta.length, 50 * 50 * 4);
  assert.deepEqual(bitDiff(b.theta, n.theta), [], 'theta differs');
  assert.ok(Object.is(b.ret, n.ret), `J ${b.ret} vs native ${n.ret}`);
  // A real run: theta has moved and J has changed from its first value.
  assert.ok(n.theta.some((x) => Math.abs(x) > 1e-3));
  assert.notEqual(n.lines[0].return, n.lines[20].return);
});

test('no console error or off-origin request while doing so', () => {
  assert.deepEqual(session.problems, []);
});
