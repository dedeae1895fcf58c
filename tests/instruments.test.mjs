// Browser tests of the grid's instruments (issue 8, items 1, 2, 5 and 10): "Show the step"
// (g* and g_hat per move, drawn to one scale), the cell inspector's numbers, the sampled
// episodes behind a step, and favoured moves that mean something. Every expected number
// comes from the native `pglab run --trace` or from an evaluation written here (V, Q, A and
// d by plain iteration from the CLI's policy), never from the page.

import assert from 'node:assert/strict';
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, test } from 'node:test';

import { shot } from './helpers/browser.mjs';
import { pageOpener } from './helpers/page.mjs';
import { cli } from './helpers/reference.mjs';
import { ARTIFACTS, browserSuite } from './helpers/suite.mjs';

const suite = browserSuite();
const opener = pageOpener(suite, { replay: true, deviceScaleFactor: 1 });

/** The page at `/?query`, replayed; `viewport` and `colorScheme` as a context's. */
const open = (query, { viewport = { width: 1280, height: 800 }, colorScheme = 'light' } = {}) => opener(`/?${query}`, { viewport, colorScheme });

const showStep = (page) => page.getByRole('checkbox', { name: 'Show the step', exact: true }).check();
const stepCount = async (page) => Number((await page.getByLabel('Step count', { exact: true }).textContent()).replace(/\D/g, ''));

/** The drawing's constants (web/js/views/step.js): where a step arrow starts, its longest length. */
const S0 = 6;
const SMAX = 42;

/** Every drawn step arrow: {row, col, move, kind ('gstar' | 'ghat'), value, width, tip, against}. */
function stepArrows(page) {
  return page.locator('.pg-grid').evaluate((svg) =>
    [...svg.querySelectorAll('.pg-cell')].flatMap((g) =>
      [...g.querySelectorAll('.pg-gstar, .pg-ghat')].map((p) => {
        const d = p.getAttribute('d');
        // The tip is the one vertex on the arrow's axis (y = 14): "L<x> 14L".
        const tip = d ? Number(/L([\d.]+) 14L/.exec(d)[1]) : null;
        return {
          row: Number(g.dataset.row),
          col: Number(g.dataset.col),
          move: Number(p.dataset.move),
          kind: p.classList.contains('pg-gstar') ? 'gstar' : 'ghat',
          value: Number(p.dataset.value),
          width: p.getBBox().width,
          tip,
          against: p.classList.contains('pg-against'),
        };
      }),
    ),
  );
}

/**
 * Check the drawn arrows against per-pair values from the trace: `expect(kind, row, col, a)`.
 * Lengths are SMAX * |x| / max |x| over both vectors (one scale for the grid); the head
 * points out for x > 0 and in for x < 0; an estimate opposing g* (both above 2% of the
 * scale) is marked.
 */
function checkArrows(arrows, expect) {
  let scale = 0;
  for (const a of arrows) scale = Math.max(scale, Math.abs(expect(a.kind, a.row, a.col, a.move)));
  assert.ok(scale > 0, 'the step is not zero');
  let drawn = 0;
  let against = 0;
  for (const a of arrows) {
    const x = expect(a.kind, a.row, a.col, a.move);
    const where = `${a.kind} at (${a.row}, ${a.col}) move ${a.move}`;
    assert.ok(Math.abs(a.value - x) <= 1e-15 + 1e-12 * Math.abs(x), `${where}: ${a.value} vs ${x}`);
    const len = (SMAX * Math.abs(x)) / scale;
    if (len < 0.25) {
      assert.equal(a.width, 0, `${where} is too short to draw`);
      continue;
    }
    drawn++;
    assert.ok(Math.abs(a.width - len) < 0.02, `${where}: drawn ${a.width}, expected ${len}`);
    assert.ok(Math.abs(a.tip - (x > 0 ? S0 + len : S0)) < 0.02, `${where}: the head points ${x > 0 ? 'out' : 'in'}`);
    if (a.kind === 'ghat') {
      const y = expect('gstar', a.row, a.col, a.move);
      const opposed = Math.abs(x) > 0.02 * scale && Math.abs(y) > 0.02 * scale && Math.sign(x) !== Math.sign(y);
      assert.equal(a.against, opposed, `${where}: marked against g* = ${y}`);
      against += opposed;
    }
  }
  // The longest arrow fills half a cell (a cell is 100 units, its centre 50 from the edge):
  // it reaches at least 44 units out and stays inside the cell.
  const reach = Math.max(...arrows.filter((a) => a.width > 0).map((a) => S0 + a.width));
  assert.ok(reach >= 44 && reach <= 50, `the longest arrow reaches ${reach} of the 50 units to the cell's edge`);
  return { drawn, against };
}

/** V, Q, A and d of a policy by plain iteration (gamma < 1) on a world file without swapped cells. */
function evaluate(world, policy) {
  const { rows, cols, gamma } = world;
  const n = rows * cols;
  const key = (r, c) => r * cols + c;
  const terminal = new Map(world.terminals.map((t) => [key(...t.at), t.reward]));
  const wall = new Set(world.walls.map((w) => key(...w)));
  const live = (s) => !terminal.has(s) && !wall.has(s);
  const moves = [
    [-1, 0],
    [0, 1],
    [1, 0],
    [0, -1],
  ];
  const next = (s, a) => {
    const r = Math.floor(s / cols) + moves[a][0];
    const c = (s % cols) + moves[a][1];
    if (r < 0 || r >= rows || c < 0 || c >= cols || wall.has(key(r, c))) return s;
    return key(r, c);
  };
  const reward = (s, a) => world.step_reward + (terminal.get(next(s, a)) ?? 0);
  let v = new Array(n).fill(0);
  let d = new Array(n).fill(0);
  const start = key(...world.start);
  for (let it = 0; it < 2000; it++) {
    const v2 = new Array(n).fill(0);
    const d2 = new Array(n).fill(0);
    d2[start] = 1;
    for (let s = 0; s < n; s++) {
      if (!live(s)) continue;
      for (let a = 0; a < 4; a++) {
        const t = next(s, a);
        const p = policy[s][a];
        v2[s] += p * (reward(s, a) + (live(t) ? gamma * v[t] : 0));
        if (live(t)) d2[t] += gamma * p * d[s];
      }
    }
    v = v2;
    d = d2;
  }
  const q = (s, a) => reward(s, a) + (live(next(s, a)) ? gamma * v[next(s, a)] : 0);
  return { v, d, q, live };
}

const CLASSIC = { rows: 5, cols: 5, start: [4, 0], gamma: 0.9, step_reward: 0, terminals: [{ at: [0, 4], reward: 1, name: 'goal' }, { at: [1, 3], reward: -1, name: 'trap' }], walls: [], swapped: [] };
/** Symmetric about the anti-diagonal, so up and right are tied at the start and at (1, 1); (0, 0) is walled in, never visited. */
const TIES = { rows: 3, cols: 3, start: [2, 0], gamma: 0.9, step_reward: 0, terminals: [{ at: [0, 2], reward: 1, name: 'goal' }], walls: [], swapped: [] };
const POCKET = { ...TIES, rows: 4, cols: 4, start: [3, 0], terminals: [{ at: [0, 3], reward: 1, name: 'goal' }], walls: [[0, 1], [1, 0]] };

describe('the step on the grid', () => {
  test('tabular: g* and the incompatible estimate drawn to one scale, as the trace has them', async () => {
    const page = await open('preset=incompatible-critic&steps=5');
    await showStep(page);
    const trace = cli('--preset', 'incompatible-critic', '--steps', '5', '--trace');
    // The page is after 5 steps; the last step is the trace's line of step 4.
    const last = trace[4];
    assert.equal(last.step, 4);
    const vec = { gstar: last.grad, ghat: last.estimate };
    const arrows = await stepArrows(page);
    assert.equal(arrows.length, 23 * 4 * 2);
    const { drawn, against } = checkArrows(arrows, (kind, r, c, a) => vec[kind][r * 5 + c][a]);
    assert.ok(drawn > 40, `${drawn} arrows drawn`);
    assert.ok(against > 0, 'the biased critic turns some moves the wrong way, marked');
    await assertLegend(page, /the step from step 4 \(critic: incompatible\)/);
    // The key sits right under the grid, the two on a 1280 x 800 screen as it opens, together.
    const grid = await page.locator('#simulation .pg-grid').boundingBox();
    const key = await page.getByRole('list', { name: 'Key to the step', exact: true }).boundingBox();
    const below = key.y - (grid.y + grid.height);
    assert.ok(grid.y >= 0 && below >= 0 && below < 60 && key.y + key.height <= 800, `grid ${JSON.stringify(grid)}, key ${JSON.stringify(key)}`);
  });

  test('rowcol: per move phi(s, a) . g of the trace, for the unweighted critic', async () => {
    const page = await open('preset=few-features&critic=unweighted&steps=4');
    await showStep(page);
    const last = cli('--preset', 'few-features', '--critic', 'unweighted', '--steps', '4', '--trace')[3];
    assert.equal(last.grad.length, 40);
    // phi(s, a) has a 1 at a (rows + cols) + row and at a (rows + cols) + rows + col.
    const perPair = (g, r, c, a) => g[a * 10 + r] + g[a * 10 + 5 + c];
    const vec = { gstar: last.grad, ghat: last.estimate };
    const { drawn } = checkArrows(await stepArrows(page), (kind, r, c, a) => perPair(vec[kind], r, c, a));
    assert.ok(drawn > 40, `${drawn} arrows drawn`);
  });

  test('before the first step there is nothing to draw, and the legend says so', async () => {
    const page = await open('preset=true-gradient');
    await showStep(page);
    const arrows = await stepArrows(page);
    assert.ok(arrows.every((a) => a.width === 0));
    await assertLegend(page, /take a step to see it/);
  });
});

async function assertLegend(page, re) {
  assert.match(await page.getByRole('list', { name: 'Key to the step', exact: true }).textContent(), re);
}

describe("the selected cell's numbers", () => {
  test("the start cell's pi(a|s) beside its arrows at step 10 are the softmax of pglab's theta there (they lean into the walls)", async () => {
    const line = cli('--preset', 'true-gradient', '--steps', '11', '--trace')[10];
    assert.equal(line.step, 10);
    // Tabular features: the start cell (4, 0) is state 20, its four logits theta[20].
    const logits = line.theta[20];
    const z = logits.reduce((a, x) => a + Math.exp(x), 0);
    const pi = logits.map((x) => Math.exp(x) / z);
    // Down and left bump into the edge (stay put), and they are the likelier moves here.
    assert.ok(pi[2] > pi[0] + 0.03 && pi[3] > pi[1] + 0.03, String(pi));
    const page = await open('preset=true-gradient&steps=10');
    const sim = page.locator('#simulation');
    await sim.getByRole('button', { name: /^Cell \(4, 0\)/ }).click();
    const shown = await sim.locator('.pg-probs .pg-prob-text').evaluateAll((ts) => ts.map((t) => ({ move: Number(t.dataset.move), text: t.textContent })));
    assert.deepEqual(shown, pi.map((p, a) => ({ move: a, text: p.toFixed(2) })));
    // They sit in the selected cell, each on its own side of the hub.
    const boxes = await sim.evaluate((root) => {
      const cell = root.querySelector('.pg-cell.pg-selected').getBoundingClientRect();
      return { cell: [cell.left, cell.top, cell.right, cell.bottom], texts: [...root.querySelectorAll('.pg-prob-text')].map((t) => { const r = t.getBoundingClientRect(); return [r.left, r.top, r.right, r.bottom]; }) };
    });
    const [l, t, r, b] = boxes.cell;
    for (const [x0, y0, x1, y1] of boxes.texts) assert.ok(x0 >= l - 1 && x1 <= r + 1 && y0 >= t - 1 && y1 <= b + 1, `a number outside its cell: ${[x0, y0, x1, y1]} in ${boxes.cell}`);
    const [up, right, down, left] = boxes.texts;
    assert.ok(up[3] < down[1] && left[2] < right[0], 'up above down, left of right, apart');
  });
});

describe('the sampled episodes behind a step', () => {
  const episodes = (page) =>
    page.locator('.pg-episode').evaluateAll((els) => els.map((e) => ({ age: Number(e.dataset.age), n: Number(e.dataset.episodes), subpaths: (e.getAttribute('d').match(/M/g) ?? []).length, d: e.getAttribute('d') })));

  test('REINFORCE draws its K episodes from the start, older steps fading; exact estimators none', async () => {
    const page = await open('preset=reinforce&steps=3');
    await showStep(page);
    let e = await episodes(page);
    // K = 4 episodes, all kept (at most 32 are), each a subpath starting at the start cell (4, 0).
    assert.equal(e[0].n, 4);
    assert.equal(e[0].subpaths, 4);
    for (const [, x, y] of e[0].d.matchAll(/M([\d.]+) ([\d.]+)/g)) {
      assert.ok(Math.abs(Number(x) - 50) <= 10 && Math.abs(Number(y) - 450) <= 10, `an episode starts at ${x}, ${y}`);
    }
    assert.match(await page.getByRole('list', { name: 'Key to the step', exact: true }).textContent(), /the 4 episodes behind the step/);
    await page.getByRole('button', { name: 'Step', exact: true }).click();
    await page.waitForFunction(() => document.querySelector('.pg-episode[data-age="1"]')?.getAttribute('d'));
    e = await episodes(page);
    assert.equal(e[0].n, 4, 'the new step');
    assert.equal(e[1].n, 4, 'the one before, fainter');
    const [o0, o1] = await page.locator('.pg-episode').evaluateAll((els) => els.slice(0, 2).map((x) => Number(x.getAttribute('stroke-opacity'))));
    assert.ok(o1 < o0);
    // An exact estimator samples nothing.
    await page.getByLabel('Gradient estimate', { exact: true }).selectOption('true');
    await page.getByRole('button', { name: 'Step', exact: true }).click();
    await page.waitForFunction(() => document.querySelector('.pg-episode[data-age="0"]')?.dataset.episodes === '0');
    e = await episodes(page);
    assert.equal(e[0].subpaths, 0);
    assert.ok(e.every((x) => x.n === 0 || x.age > 0));
  });

  test('true-gradient draws no episodes', async () => {
    const page = await open('preset=true-gradient&steps=3');
    await showStep(page);
    assert.ok((await episodes(page)).every((x) => x.n === 0 && x.subpaths === 0));
  });
});

describe('the cell inspector', () => {
  /** The inspector's column `field` as exact numbers from data-value (null for a dash). */
  const column = (page, field) =>
    page
      .getByLabel('Cell inspector', { exact: true })
      .locator(`td[data-field="${field}"]`)
      .evaluateAll((els) => els.map((e) => (e.dataset.value === '' ? null : Number(e.dataset.value))));
  const fact = async (page, field) => Number(await page.getByLabel('Cell inspector', { exact: true }).locator(`dd[data-field="${field}"]`).getAttribute('data-value'));

  test('pi, Q, A, d, V from an evaluation of the CLI policy; g* and g_hat from the trace', async () => {
    const page = await open('preset=incompatible-critic&steps=5');
    const trace = cli('--preset', 'incompatible-critic', '--steps', '6', '--trace');
    const now = trace[5]; // the state the page shows
    const ev = evaluate(CLASSIC, now.policy);
    for (const [r, c] of [
      [3, 1],
      [4, 0],
      [1, 2],
    ]) {
      await page.getByRole('button', { name: new RegExp(`^Cell \\(${r}, ${c}\\)`) }).click();
      const s = r * 5 + c;
      assert.deepEqual(await column(page, 'prob'), now.policy[s]);
      const close = (got, want, what) => got.forEach((x, a) => assert.ok(Math.abs(x - want[a]) < 1e-10, `${what}(${r}, ${c}) move ${a}: ${x} vs ${want[a]}`));
      const q = [0, 1, 2, 3].map((a) => ev.q(s, a));
      close(await column(page, 'q'), q, 'Q');
      close(await column(page, 'adv'), q.map((x) => x - ev.v[s]), 'A');
      assert.ok(Math.abs((await fact(page, 'd')) - ev.d[s]) < 1e-10, 'd');
      assert.ok(Math.abs((await fact(page, 'v')) - ev.v[s]) < 1e-10, 'V');
      close(await column(page, 'gstar'), trace[4].grad[s], 'g*');
      close(await column(page, 'ghat'), trace[4].estimate[s], 'g_hat');
      assert.ok((await column(page, 'fw')).every((x) => x !== null), 'the incompatible critic has f_w');
    }
    // The axes critic at the selected cell: up and down share a feature, right and left another.
    const dots = await page.locator('.pg-features-pic .pg-fp-dot').evaluateAll((els) => els.map((e) => e.dataset.component));
    assert.equal(dots.length, 4);
    assert.equal(dots[0], dots[2]);
    assert.equal(dots[1], dots[3]);
    assert.notEqual(dots[0], dots[1]);
    assert.match(await page.locator('.pg-features-text').textContent(), /cannot tell up from down, nor right from left/);
    // The legend's shading scale is the largest d, as evaluated here.
    const dMax = Math.max(...ev.d.filter((_, s) => ev.live(s)));
    assert.equal(await page.locator('.pg-ramp-max').textContent(), dMax.toFixed(2));
  });

  test('without a critic there is no f_w; a cell never visited says the gradient hardly moves it', async () => {
    const world = encodeURIComponent(JSON.stringify(POCKET));
    const page = await open(`preset=true-gradient&world=${world}&steps=3`);
    assert.ok((await column(page, 'fw')).every((x) => x === null));
    assert.equal(await page.locator('.pg-features').isVisible(), false);
    await page.getByRole('button', { name: 'Cell (0, 0)', exact: true }).click();
    assert.equal(await fact(page, 'd'), 0);
    assert.match(await page.locator('.pg-turn-note').textContent(), /almost never visited/);
    await page.getByRole('button', { name: 'Cell (2, 1)', exact: true }).click();
    assert.match(await page.locator('.pg-turn-note').textContent(), /the gradient turns it up/);
  });
});

describe('favoured moves', () => {
  /** The rule written again: a leader above 0.4 and 0.1 ahead of the runner-up; else leaders within 0.1 of a top above 0.4 tie. */
  function rule(p) {
    const top = Math.max(...p);
    if (!(top > 0.4)) return { fav: [], tie: [] };
    const near = p.map((x, a) => (top - x < 0.1 - 1e-9 ? a : -1)).filter((a) => a >= 0);
    return near.length === 1 ? { fav: near, tie: [] } : { fav: [], tie: near };
  }
  const marks = (page) =>
    page.locator('.pg-grid .pg-cell').evaluateAll((gs) =>
      gs.map((g) => {
        const arrows = [...g.querySelectorAll('.pg-arrow')];
        return { fav: arrows.flatMap((a, i) => (a.classList.contains('pg-fav') ? [i] : [])), tie: arrows.flatMap((a, i) => (a.classList.contains('pg-tie') ? [i] : [])) };
      }),
    );

  test('a clear leader in clay, ties as ties, nothing at the uniform start', async () => {
    const world = encodeURIComponent(JSON.stringify(TIES));
    let page = await open(`preset=true-gradient&world=${world}`);
    assert.ok((await marks(page)).every((m) => m.fav.length === 0 && m.tie.length === 0), 'uniform: no favourite');
    assert.deepEqual(await opener.close(page), []);
    page = await open(`preset=true-gradient&world=${world}&steps=12`);
    const policy = policyAt(TIES, 12);
    const got = await marks(page);
    got.forEach((m, s) => assert.deepEqual(m, policy[s].some((x) => x > 0) ? rule(policy[s]) : { fav: [], tie: [] }, `cell ${s}: ${policy[s]}`));
    // The constructed ties: up and right at the start (2, 0) and at (1, 1).
    assert.deepEqual(got[6], { fav: [], tie: [0, 1] });
    assert.deepEqual(got[4], { fav: [], tie: [0, 1] });
    assert.ok(got.some((m) => m.fav.length === 1), 'and clear leaders elsewhere');
    assert.match(await page.getByRole('list', { name: 'Legend', exact: true }).textContent(), /a clear favourite \(above 40%, 10% ahead\).*tied leaders \(within 10%\)/);
  });

  test('row and column numbers; the start label covers no arrow', async () => {
    const page = await open('preset=true-gradient&steps=40');
    await showStep(page);
    assert.deepEqual(await page.locator('.pg-axis-text').allTextContents(), ['0', '1', '2', '3', '4', '0', '1', '2', '3', '4']);
    const overlaps = await page.locator('.pg-start').evaluate((g) => {
      const label = g.querySelector('.pg-start-text').getBoundingClientRect();
      return [...g.querySelectorAll('.pg-arrow, .pg-gstar, .pg-ghat')]
        .map((el) => el.getBoundingClientRect())
        .filter((r) => r.width > 0 && r.left < label.right && label.left < r.right && r.top < label.bottom && label.top < r.bottom).length;
    });
    assert.equal(overlaps, 0);
  });
});

/** The policy of the true-gradient preset on `world` after `steps` steps, from the CLI. */
function policyAt(world, steps) {
  return cli('--preset', 'true-gradient', '--world', writeWorld(world), '--steps', String(steps + 1), '--trace')[steps].policy;
}

function writeWorld(world) {
  const file = join(mkdtempSync(join(tmpdir(), 'pglab-world-')), 'world.json');
  writeFileSync(file, JSON.stringify(world));
  return file;
}

describe('the instruments on screen', () => {
  for (const [width, height] of [
    [1280, 800],
    [390, 844],
  ]) {
    for (const colorScheme of ['light', 'dark']) {
      test(`${width}x${height} ${colorScheme}: the step and the episodes shown`, async () => {
        for (const preset of ['incompatible-critic', 'reinforce']) {
          const page = await open(`preset=${preset}&steps=6`, { viewport: { width, height }, colorScheme });
          await showStep(page);
          assert.equal(await stepCount(page), 6);
          const overflow = await page.evaluate(() => document.documentElement.scrollWidth - innerWidth);
          assert.ok(overflow <= 0, `the page scrolls sideways by ${overflow}px`);
          // The widget, not .pg-main: on a phone the page orders the main area's parts itself (lab.css).
          await shot(page.locator('#simulation .pg'), { path: `${ARTIFACTS}instruments-${preset}-${width}x${height}-${colorScheme}.png` });
          assert.deepEqual(await opener.close(page), []);
        }
      });
    }
  }
});
