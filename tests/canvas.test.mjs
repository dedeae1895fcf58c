// Big-world rendering (issue 10, item 3): worlds above 400 cells are drawn on a canvas from
// the world's layout and the step's typed arrays; smaller ones keep the SVG grid. The
// canvas must select the cell under a click (after zoom and pan too), move the selection by
// the keys, say the selection for screen readers, paint what the theme says, and its arrays
// must be the core's numbers: the policy bit for bit the native binary's, V, d and A the
// solutions of the Bellman and flow equations the test writes down itself.
//
//   node --test tests/canvas.test.mjs      (after scripts/build.sh)

import assert from 'node:assert/strict';
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { test } from 'node:test';

import { button, control, LIVE_GRID, pageOpener, waitFor } from './helpers/page.mjs';
import { bitDiff, cli, cliWorld } from './helpers/reference.mjs';
import { browserSuite } from './helpers/suite.mjs';

const suite = browserSuite();
const open = pageOpener(suite, { ready: '.pg-canvas-grid canvas', handle: true, replay: true });

/** The canvas grid's margins for the row and column numbers (canvas-grid.js's layout). */
const MARGIN_LEFT = 26;
const MARGIN_TOP = 18;

/** A 24 x 24 world (576 cells: the canvas, no zoom) with a band of walls and a goal. */
const WALLED = {
  rows: 24,
  cols: 24,
  start: [23, 0],
  gamma: 0.95,
  step_reward: 0,
  terminals: [{ at: [0, 23], reward: 1, name: 'goal' }],
  walls: Array.from({ length: 18 }, (_, c) => [12, c]),
  swapped: [[5, 20]],
};
const walledLink = (steps) => `/?preset=true-gradient&world=${encodeURIComponent(JSON.stringify(WALLED))}&steps=${steps}`;

const where = (page) => page.getByLabel('Cell inspector', { exact: true }).locator('.pg-where').textContent();
const cellOf = async (page) => (await where(page)).match(/^\((\d+), (\d+)\)/).slice(1).map(Number);

/** Where the canvas is, and its cell size at the full view (the grid fills the width left of the row numbers). */
async function geometry(page, cols) {
  const box = await page.locator('.pg-cv-canvas').boundingBox();
  return { box, fit: (box.width - MARGIN_LEFT) / cols };
}

test('the 100 x 100 field is drawn on the canvas, the classic world and the 20 x 20 maze on SVG, and the World menu offers the field', async () => {
  const page = await open('/', { ready: LIVE_GRID });
  assert.equal(await page.locator('.pg-grid .pg-cell').count(), 25);
  assert.equal(await page.locator('.pg-canvas-grid').count(), 0);
  await control(page, 'World').selectOption({ label: 'Maze 20 x 20' });
  await waitFor(async () => (await page.locator('.pg-grid .pg-cell').count()) === 400, 'the maze on SVG');
  await control(page, 'World').selectOption({ label: 'Open field 100 x 100' });
  await page.locator('.pg-canvas-grid canvas').waitFor();
  // One grid and one legend: the canvas took the SVG grid's place.
  assert.equal(await page.locator('.pg-grid').count(), 1);
  assert.equal(await page.locator('.pg-grid .pg-cell').count(), 0);
  assert.equal(await page.locator('.pg-legend-box').count(), 1);
  const cv = page.getByRole('application', { name: 'Gridworld, 100 by 100 cells', exact: true });
  assert.equal(await cv.count(), 1);
  // The inspector keeps the cell selected before (the classic world's start, which the field
  // has too), as on SVG, and the summary says where the start is and what is selected.
  assert.equal(await where(page), '(4, 0)');
  assert.match(await page.locator('.pg-cv-summary').textContent(), /^100 by 100 cells, start \(99, 0\)\. Selected cell \(4, 0\): open, visits d\(s\) /);
  // "Show the step" is not drawn on the canvas, and says why.
  const toggle = page.getByRole('checkbox', { name: 'Show the step' });
  assert.equal(await toggle.isDisabled(), true);
  assert.match(await toggle.getAttribute('title'), /cannot be read/);
  // The permalink names the built-in world and its recommended run (the natural gradient,
  // alpha 30, cut 1000: `pglab run --world field`), every setting that is not a default.
  assert.equal(await page.evaluate(() => window.pglab.widget.model.link()), 'world=field&critic=natural&alpha=30&h=1000&steps=0');
  await control(page, 'World').selectOption({ label: 'Classic 5 x 5' });
  await waitFor(async () => (await page.locator('.pg-grid .pg-cell').count()) === 25, 'the classic world on SVG again');
  assert.equal(await page.locator('.pg-canvas-grid').count(), 0);
  assert.equal(await page.getByRole('checkbox', { name: 'Show the step' }).isDisabled(), false);
});

test('a large world\'s best for its features is found off the page\'s thread, as pglab world finds it, and the return is measured against it', async () => {
  // One distribution for every cell (aliased features) cannot go right under the walls and
  // then up: its best is well below J*. 576 cells: above what the page searches on its thread.
  const page = await open(`/?preset=true-gradient&world=${encodeURIComponent(JSON.stringify(WALLED))}&features=aliased&steps=0`);
  const dir = mkdtempSync(join(tmpdir(), 'pglab-best-'));
  const file = join(dir, 'walled.json');
  writeFileSync(file, JSON.stringify(WALLED));
  const world = cliWorld('--world', file, '--features', 'aliased');
  assert.equal(world.class_best_method, 'best for these features, by ascent from 8 starts');
  // The core's snapshot does not run that ascent on the page's thread: it names the class
  // instead, and the worker finds it.
  const first = await page.evaluate(() => {
    const v = window.pglab.widget.model.view({ cells: false });
    return { best: v.classBest, wanted: v.classBestWanted };
  });
  assert.equal(first.best, null);
  assert.match(first.wanted, /\|Gibbs\(Aliased\)$/);
  const label = page.locator('.pg-best-label');
  await waitFor(async () => (await label.getAttribute('visibility')) === 'visible', 'the class-best line', 60_000);
  const value = Number(await label.getAttribute('data-value'));
  assert.ok(Math.abs(value - world.class_best) < 1e-9, `the page's ${value}, pglab world's ${world.class_best}`);
  assert.match(await label.textContent(), /^best for these features = 0\.046 \(by ascent/);
  // Below J*, above the uniform start, and above every return the run reaches.
  const run = cli('--link', `preset=true-gradient&world=${encodeURIComponent(JSON.stringify(WALLED))}&features=aliased&steps=0`, '--steps', '300');
  assert.ok(run[0].return < value && value < world.optimal_return - 0.01, `J(0) ${run[0].return} < ${value} < J* - 0.01 = ${world.optimal_return - 0.01}`);
  for (const r of run) assert.ok(r.return <= value + 1e-9, `step ${r.step}: J ${r.return} above the class best ${value}`);
  assert.equal(await page.locator('.pg-opt-label').textContent(), `optimal J* = ${world.optimal_return.toFixed(3)}`);
  assert.match(await page.locator('.pg-readouts .pg-sub').first().textContent(), /% of the best for these features$/);
});

test('a click selects the cell under it, at the full view and after zooming and panning; a drag does not select', async () => {
  // Tall enough that the zoom buttons under the grid need no scrolling (a scroll would move the grid).
  const page = await open('/?world=field', { viewport: { width: 1280, height: 1400 } });
  const { box, fit } = await geometry(page, 100);
  const at = (r, c, cell, ox = 0, oy = 0) => [box.x + MARGIN_LEFT + ox + (c + 0.5) * cell, box.y + MARGIN_TOP + oy + (r + 0.5) * cell];
  await page.mouse.click(...at(37, 62, fit));
  await waitFor(async () => (await where(page)) === '(37, 62)', 'cell (37, 62) selected');
  await page.mouse.click(...at(0, 0, fit));
  await waitFor(async () => (await where(page)) === '(0, 0)', 'cell (0, 0) selected');
  // Zoom in twice: 1.6 x 1.6 about the grid's centre.
  await button(page, 'Zoom in').click();
  await button(page, 'Zoom in').click();
  assert.deepEqual(await page.locator('.pg-cv-canvas').boundingBox(), box, 'the grid stayed where it was');
  const z = 1.6 * 1.6;
  const side = 100 * fit;
  const cell = fit * z;
  let ox = side / 2 - (side / 2) * z;
  let oy = ox;
  await page.mouse.click(...at(50, 45, cell, ox, oy));
  await waitFor(async () => (await where(page)) === '(50, 45)', 'cell (50, 45) selected after the zoom');
  // Drag to pan by (60, -40): the picture follows the pointer, and the drag selects nothing.
  const [x0, y0] = at(55, 55, cell, ox, oy);
  await page.mouse.move(x0, y0);
  await page.mouse.down();
  await page.mouse.move(x0 + 30, y0 - 20, { steps: 3 });
  await page.mouse.move(x0 + 60, y0 - 40, { steps: 3 });
  await page.mouse.up();
  assert.equal(await where(page), '(50, 45)');
  ox += 60;
  oy -= 40;
  await page.mouse.click(...at(48, 40, cell, ox, oy));
  await waitFor(async () => (await where(page)) === '(48, 40)', 'cell (48, 40) selected after the pan');
  await page.mouse.click(...at(36, 61, cell, ox, oy));
  await waitFor(async () => (await where(page)) === '(36, 61)', 'cell (36, 61) selected after the pan');
  // Fit goes back to the whole world.
  await button(page, 'Fit').click();
  await page.mouse.click(...at(99, 99, fit));
  await waitFor(async () => (await where(page)) === '(99, 99) \u00b7 near goal +0.5', 'the near goal selected');
});

test('the arrow keys move the selection on the canvas (not the step), + zooms, and the summary follows', async () => {
  const page = await open('/?world=field');
  const view = page.locator('.pg-cv-view');
  await view.focus();
  const steps = await page.evaluate(() => window.pglab.widget.model.stepCount);
  await page.keyboard.press('ArrowUp');
  await page.keyboard.press('ArrowUp');
  await page.keyboard.press('ArrowRight');
  await waitFor(async () => (await where(page)) === '(97, 1)', 'cell (97, 1)');
  // The right arrow moved the selection; it did not take a step.
  assert.equal(await page.evaluate(() => window.pglab.widget.model.stepCount), steps);
  await page.keyboard.press('End');
  await waitFor(async () => (await where(page)) === '(97, 99)', 'cell (97, 99)');
  await page.keyboard.press('ArrowDown');
  await page.keyboard.press('ArrowDown');
  await page.keyboard.press('ArrowDown');
  await waitFor(async () => (await where(page)) === '(99, 99) \u00b7 near goal +0.5', 'the near goal, the bottom edge held');
  assert.equal(await page.locator('.pg-cv-summary').textContent(), '100 by 100 cells, start (99, 0). Selected cell (99, 99): terminal near goal +0.5.');
  await page.keyboard.press('Home');
  await page.keyboard.press('ArrowUp');
  await waitFor(async () => (await where(page)) === '(98, 0)', 'cell (98, 0)');
  const summary = await page.locator('.pg-cv-summary').textContent();
  // The values said are the inspector's, to the digits shown.
  const d = Number(await page.getByLabel('Cell inspector', { exact: true }).locator('dd[data-field="d"]').getAttribute('data-value'));
  assert.match(summary, new RegExp(`^100 by 100 cells, start \\(99, 0\\)\\. Selected cell \\(98, 0\\): open, visits d\\(s\\) ${d.toFixed(3)}, value V\\(s\\) `));
  assert.equal(await page.locator('.pg-cv-summary').getAttribute('aria-live'), 'polite');
  // + zooms about the selection, which stays selected and under the same keys.
  await page.keyboard.press('+');
  await page.keyboard.press('+');
  await page.keyboard.press('+');
  await page.keyboard.press('ArrowUp');
  await waitFor(async () => (await where(page)) === '(97, 0)', 'cell (97, 0) after zooming');
  const { box, fit } = await geometry(page, 100);
  // Zoomed 1.6^3 about the centre of (98, 0), which stays where it was: at (0.5, 98.5) cells
  // of the full view, so the grid's origin moves to (0.5, 98.5) x (fit - cell).
  const cell = fit * 1.6 ** 3;
  const ox = 0.5 * (fit - cell);
  const oy = 98.5 * (fit - cell);
  await page.mouse.click(box.x + MARGIN_LEFT + ox + 2.5 * cell, box.y + MARGIN_TOP + oy + 95.5 * cell);
  await waitFor(async () => (await where(page)) === '(95, 2)', 'cell (95, 2) by a click after the keys zoomed');
});

test('the typed arrays are the core\u2019s: pi bit for bit the native run\u2019s, V, A and d the Bellman and flow equations\u2019 solutions', async () => {
  const steps = 2;
  const page = await open(`/?world=field&steps=${steps}`);
  const world = cliWorld('--world', 'field');
  // Line k of the trace is the state before step k: after 2 steps, line 2's policy.
  const native = cli('--preset', 'true-gradient', '--world', 'field', '--steps', String(steps + 1), '--trace');
  const got = await page.evaluate(() => {
    const w = window.pglab.widget;
    const f = w.model.sim.fields();
    const types = Object.fromEntries(Object.entries(f).map(([k, v]) => [k, v.constructor.name]));
    return { types, pi: Array.from(f.pi), adv: Array.from(f.adv), d: Array.from(f.d), v: Array.from(f.v), layout: w.model.layout(), ret: w.lastView.ret };
  });
  assert.deepEqual(got.types, { pi: 'Float64Array', adv: 'Float64Array', d: 'Float64Array', v: 'Float64Array' });
  const { rows, cols, gamma } = world;
  const n = rows * cols;
  assert.deepEqual([got.pi.length, got.adv.length, got.d.length, got.v.length], [4 * n, 4 * n, n, n]);
  assert.deepEqual(bitDiff(got.pi, native[steps].policy.flat()), []);
  // J is V at the start, as the native run prints it.
  const start = world.start[0] * cols + world.start[1];
  assert.ok(Object.is(got.v[start], native[steps].return), `V(start) ${got.v[start]} is J ${native[steps].return}`);
  // The layout is the world file's.
  assert.deepEqual(
    got.layout.terminals.map((t) => ({ at: [t.row, t.col], reward: t.reward, name: t.name })),
    world.terminals,
  );
  // The field has no walls: a move off the edge stays put; entering a terminal pays its
  // reward and ends the episode.
  const reward = new Map(world.terminals.map((t) => [t.at[0] * cols + t.at[1], t.reward]));
  const next = (s, a) => {
    const r = Math.floor(s / cols);
    const c = s % cols;
    const [dr, dc] = [[-1, 0], [0, 1], [1, 0], [0, -1]][a];
    const r2 = r + dr;
    const c2 = c + dc;
    return r2 < 0 || r2 >= rows || c2 < 0 || c2 >= cols ? s : r2 * cols + c2;
  };
  const flow = new Float64Array(n);
  flow[start] += 1;
  let worstV = 0;
  let worstA = 0;
  for (let s = 0; s < n; s++) {
    if (reward.has(s)) {
      assert.deepEqual([got.v[s], got.d[s], ...got.pi.slice(4 * s, 4 * s + 4)], [0, 0, 0, 0, 0, 0], `terminal ${s} has no values`);
      continue;
    }
    let v = 0;
    for (let a = 0; a < 4; a++) {
      const s2 = next(s, a);
      const q = reward.has(s2) ? reward.get(s2) : world.step_reward + gamma * got.v[s2];
      v += got.pi[4 * s + a] * q;
      worstA = Math.max(worstA, Math.abs(q - got.v[s] - got.adv[4 * s + a]));
      if (!reward.has(s2)) flow[s2] += gamma * got.d[s] * got.pi[4 * s + a];
    }
    worstV = Math.max(worstV, Math.abs(v - got.v[s]));
  }
  let worstD = 0;
  for (let s = 0; s < n; s++) if (!reward.has(s)) worstD = Math.max(worstD, Math.abs(flow[s] - got.d[s]));
  assert.ok(worstV < 1e-12, `V solves V = sum pi (r + gamma V'): worst residual ${worstV}`);
  assert.ok(worstA < 1e-12, `A = r + gamma V' - V: worst ${worstA}`);
  assert.ok(worstD < 1e-9, `d solves d = e_start + gamma P^T d: worst residual ${worstD}`);
});

test('on a world where both exist, the typed arrays equal the snapshot\u2019s cells, and copies stay as they were', async () => {
  const page = await open(walledLink(5));
  const out = await page.evaluate(() => {
    const sim = window.pglab.widget.model.sim;
    const f = sim.fields();
    const snap = sim.snapshot(0, true);
    const lean = sim.snapshot(0, false);
    const before = Array.from(f.pi);
    sim.step(3);
    const after = sim.fields();
    return {
      cells: snap.cells.map((c) => ({ kind: c.kind, probs: c.probs, adv: c.adv, d: c.d, v: c.v })),
      pi: Array.from(f.pi),
      adv: Array.from(f.adv),
      d: Array.from(f.d),
      v: Array.from(f.v),
      leanCells: lean.cells.length,
      leanCell: lean.cell,
      fullCell: snap.cell,
      dMax: lean.dMax,
      kept: before.every((x, i) => Object.is(x, f.pi[i])),
      moved: after.pi.some((x, i) => x !== f.pi[i]),
      badFlag: (() => {
        try {
          sim.snapshot(0, 'yes');
          return null;
        } catch (e) {
          return String(e.message);
        }
      })(),
    };
  });
  assert.equal(out.cells.length, 576);
  let dMax = 0;
  out.cells.forEach((c, s) => {
    const live = c.kind === 'open' || c.kind === 'swapped';
    assert.deepEqual(bitDiff(out.pi.slice(4 * s, 4 * s + 4), live ? c.probs : [0, 0, 0, 0]), [], `pi at ${s}`);
    assert.deepEqual(bitDiff(out.adv.slice(4 * s, 4 * s + 4), live ? c.adv : [0, 0, 0, 0]), [], `A at ${s}`);
    assert.ok(Object.is(out.d[s], c.d) && Object.is(out.v[s], c.v), `d and V at ${s}`);
    if (live) dMax = Math.max(dMax, c.d);
  });
  // Without cells the snapshot still has the selected cell's and the shading's scale.
  assert.equal(out.leanCells, 0);
  assert.deepEqual(out.leanCell, out.fullCell);
  assert.equal(out.fullCell.row, 23);
  assert.ok(Object.is(out.dMax, dMax));
  // A copy, not a view of the module's memory: later steps leave it as it was.
  assert.equal(out.kept, true);
  assert.equal(out.moved, true);
  assert.equal(out.badFlag, 'withCells must be true or false, got "yes"');
});

/** `[r, g, b]` of a #rrggbb colour. */
const hex = (c) => [1, 3, 5].map((i) => parseInt(c.slice(i, i + 2), 16));
const mix = (a, b, t) => a.map((x, i) => x + (b[i] - x) * t);
const near = (got, want, tol, what) => assert.ok(got.every((x, i) => Math.abs(x - want[i]) <= tol), `${what}: painted ${got}, the theme says ${want.map(Math.round)}`);

/** The pixels at the upper-left fifth of cells (clear of arrows, lines and marks), the theme's colours and the cells' d. */
async function paint(page, cells) {
  return page.evaluate((cells) => {
    const canvas = document.querySelector('.pg-cv-canvas');
    const g = canvas.getContext('2d');
    const dpr = canvas.width / canvas.getBoundingClientRect().width;
    const cell = (canvas.getBoundingClientRect().width - 26) / 24;
    // One read of the whole canvas (repeated small reads draw a console warning).
    const all = g.getImageData(0, 0, canvas.width, canvas.height).data;
    const px = cells.map(([r, c]) => {
      const i = 4 * (Math.round((18 + (r + 0.2) * cell) * dpr) * canvas.width + Math.round((26 + (c + 0.2) * cell) * dpr));
      return Array.from(all.slice(i, i + 3));
    });
    const cs = getComputedStyle(document.documentElement);
    const theme = Object.fromEntries(['cell', 'visit', 'line-strong', 'goal-bg'].map((k) => [k, cs.getPropertyValue(`--${k}`).trim()]));
    const sim = window.pglab.widget.model.sim;
    const f = sim.fields();
    return { px, theme, d: cells.map(([r, c]) => f.d[r * 24 + c]), dMax: sim.snapshot(0, false).dMax, cell, zoomBar: document.querySelector('.pg-cv-bar').hidden };
  }, cells);
}

for (const scheme of ['light', 'dark']) {
  test(`the canvas paints walls, open cells and a goal as the ${scheme} theme says`, async () => {
    const page = await open(walledLink(20), { colorScheme: scheme });
    // Let a frame pass, so anything scheduled has been drawn.
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    const cells = [
      [12, 5], // a wall
      [5, 5], // an open cell, visited a little
      [20, 1], // an open cell near the start, visited more
      [0, 23], // the goal
    ];
    const p = await paint(page, cells);
    // Not zoomable (24 x 24 is under 30 a side), and arrows at this size.
    assert.equal(p.zoomBar, true);
    assert.ok(p.cell >= 14, `cells of ${p.cell} px draw arrows`);
    const shade = (d) => 0.04 + 0.62 * Math.sqrt(d / p.dMax);
    near(p.px[0], hex(p.theme['line-strong']), 2, 'the wall');
    near(p.px[1], mix(hex(p.theme.cell), hex(p.theme.visit), shade(p.d[1])), 2, 'the open cell');
    near(p.px[2], mix(hex(p.theme.cell), hex(p.theme.visit), shade(p.d[2])), 2, 'the visited cell');
    near(p.px[3], hex(p.theme['goal-bg']), 2, 'the goal');
    // They differ: the shading shows where the policy goes.
    assert.ok(p.d[2] > p.d[1] * 2, `d near the start ${p.d[2]} is well above ${p.d[1]}`);
    assert.notDeepEqual(p.px[0], p.px[1]);
    assert.notDeepEqual(p.px[1], p.px[2]);
  });
}
