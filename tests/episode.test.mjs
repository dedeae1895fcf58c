// Browser tests of issue 22 item 10, "Show an episode": one path from the start under the
// current policy, drawn on the grid and walked by a dot. The path drawn (read back from the
// SVG trail's points, not from any data the page keeps) is the one the native `pglab
// episode --link Q --from k` prints for the run's link (another build of the core, another
// process); the log names its seed; and the run is bit for bit what it was before: theta, J
// and the link.

import assert from 'node:assert/strict';
import { describe, test } from 'node:test';

import { button, clickSteps, pageOpener, runState, waitFor } from './helpers/page.mjs';
import { bitDiff, cliEpisodes } from './helpers/reference.mjs';
import { browserSuite } from './helpers/suite.mjs';

const suite = browserSuite();
const open = pageOpener(suite, { handle: true, replay: true });

/** A run some way along (the policy far from uniform), with the generator in play. */
const LINK = 'preset=reinforce&steps=30';

/**
 * The drawn trail's points in grid units, from its paths' `d` in order (each path after the
 * first starts where the one before ended: that point once).
 */
function pointsOf(ds) {
  return ds.flatMap((d, i) => {
    const pts = [...d.matchAll(/[ML]\s*(-?[\d.]+)[ ,](-?[\d.]+)/g)].map((m) => [Number(m[1]), Number(m[2])]);
    return i === 0 ? pts : pts.slice(1);
  });
}

/**
 * The cells a trail goes through (a cell is 100 units, its centre at (100 col + 50, 100 row
 * + 50)), and its bumps: a point off the centres is a move into a wall or an edge, whose
 * cell is the one it left and comes back to.
 */
function cellsOf(ds) {
  const cells = [];
  const bumps = [];
  const near = (v) => Math.abs(v - 50 - 100 * Math.round((v - 50) / 100)) < 0.05;
  for (const [x, y] of pointsOf(ds)) {
    if (near(x) && near(y)) cells.push([Math.round((y - 50) / 100), Math.round((x - 50) / 100)]);
    else bumps.push([x, y]);
  }
  return { cells, bumps };
}

/** The trail's paths' `d`, in order, once the walk is done. */
async function drawnPath(page) {
  await page.locator('.pg:not(.pg-picture) .pg-walk[data-state="done"]').waitFor({ state: 'attached', timeout: 20_000 });
  return page.locator('.pg:not(.pg-picture) .pg-walk .pg-walk-line').evaluateAll((els) => els.map((e) => e.getAttribute('d')));
}

const bits = (x) => Array.from(new Float64Array([x]));

describe('Show an episode', () => {
  test('draws the core\'s path for its seed, names the seed in the log, and leaves the run bit for bit as it was', async () => {
    const page = await open(`/?${LINK}`);
    const before = await runState(page);
    const link = await page.evaluate(() => window.pglab.widget.query());
    for (const k of [0, 1, 2]) {
      await button(page, 'Show an episode').click();
      const ds = await drawnPath(page);
      const [want] = cliEpisodes(link, k, 1);
      assert.deepEqual(cellsOf(ds).cells, want.cells, `path ${k}: the cells the native core visits`);
      // Each move that stays put shows as a bump towards the side it hit.
      const stays = want.cells.slice(1).filter((c, t) => c[0] === want.cells[t][0] && c[1] === want.cells[t][1]).length;
      const bumps = cellsOf(ds).bumps.length;
      assert.equal(bumps, stays, `path ${k}: one bump per move into a wall or an edge`);
      assert.equal(await page.locator('.pg:not(.pg-picture) .pg-walk').getAttribute('data-seed'), String(want.seed));
      const log = await page.getByRole('list', { name: 'Event log' }).locator('li').first().textContent();
      assert.ok(log.includes(`seed ${want.seed}`) && log.includes(`path ${k} `), log);
      const note = await page.locator('.pg:not(.pg-picture) .pg-walk-note').textContent();
      assert.ok(note.includes(`seed ${want.seed}`) && note.includes(`${want.moves} move`), note);
    }
    const after = await runState(page);
    assert.deepEqual(bitDiff(after.theta, before.theta), [], 'theta');
    assert.deepEqual(bits(after.ret), bits(before.ret), 'J');
    assert.equal(after.clock, before.clock);
    assert.equal(await page.evaluate(() => window.pglab.widget.query()), link, 'the link');
    // The run goes on as it would have: a step after the episodes is the link's next step.
    await clickSteps(page, 'Step', 1);
    const [again] = cliEpisodes(await page.evaluate(() => window.pglab.widget.query()), 0, 1);
    assert.ok(again.cells.length >= 1);
    await button(page, 'Hide path').click();
    assert.equal(await page.locator('.pg:not(.pg-picture) .pg-walk').getAttribute('data-state'), 'none');
  });

  test('the dot walks the path (and with reduced motion the path is drawn at once)', async () => {
    const page = await open(`/?${LINK}`);
    // Find a path long enough to watch: the first of the next few with at least 4 moves.
    const link = await page.evaluate(() => window.pglab.widget.query());
    const paths = cliEpisodes(link, 0, 8);
    const k = paths.findIndex((p) => p.moves >= 4);
    assert.ok(k >= 0, 'a path of 4 moves or more among the first 8');
    for (let i = 0; i < k; i++) {
      await button(page, 'Show an episode').click();
      await drawnPath(page);
    }
    await button(page, 'Show an episode').click();
    const seen = await page.evaluate(
      () =>
        new Promise((done) => {
          const el = document.querySelector('.pg:not(.pg-picture) .pg-walk');
          const states = [];
          const dots = new Set();
          const look = () => {
            states.push(el.dataset.state);
            dots.add(`${el.querySelector('.pg-walk-dot').getAttribute('cx')},${el.querySelector('.pg-walk-dot').getAttribute('cy')}`);
            if (el.dataset.state === 'done') done({ states, dots: dots.size });
            else requestAnimationFrame(look);
          };
          look();
        }),
    );
    assert.equal(seen.states[0], 'walking');
    assert.ok(seen.dots > paths[k].moves, `the dot moved through ${seen.dots} places`);
    assert.deepEqual(cellsOf(await drawnPath(page)).cells, paths[k].cells);

    const still = await open(`/?${LINK}`, { reducedMotion: 'reduce' });
    await button(still, 'Show an episode').click();
    assert.equal(await still.locator('.pg:not(.pg-picture) .pg-walk').getAttribute('data-state'), 'done');
    assert.deepEqual(cellsOf(await drawnPath(still)).cells, paths[0].cells);
  });

  test('on the canvas grid of the 100 x 100 field, the path is drawn through the core\'s cells and goes with Hide path', async () => {
    const page = await open('/?preset=true-gradient&world=field', { ready: '.pg-canvas-grid canvas' });
    const link = await page.evaluate(() => window.pglab.widget.query());
    const [want] = cliEpisodes(link, 0, 1);
    // Midpoints of the first few moves that go somewhere, away from where the path ends.
    const last = want.cells[want.cells.length - 1];
    const far = (c) => Math.abs(c[0] - last[0]) + Math.abs(c[1] - last[1]) > 2;
    const legs = [];
    for (let t = 0; t < want.moves && legs.length < 5; t++) {
      const [a, b] = [want.cells[t], want.cells[t + 1]];
      if ((a[0] !== b[0] || a[1] !== b[1]) && far(a) && far(b) && t > 0) legs.push([a, b]);
    }
    assert.ok(legs.length > 0, 'a move that goes somewhere');
    /** The canvas's colour at the midpoints of `legs`, and the path's colour (--curve). */
    const colours = () =>
      page.evaluate((legs) => {
        const grid = window.pglab.widget.grid.canvasGrid;
        const canvas = grid.canvas;
        const box = canvas.getBoundingClientRect();
        const k = canvas.width / box.width;
        // A copy to read from (reading the page's own canvas again and again makes Chromium warn).
        const copy = document.createElement('canvas');
        copy.width = canvas.width;
        copy.height = canvas.height;
        const g = copy.getContext('2d', { willReadFrequently: true });
        g.drawImage(canvas, 0, 0);
        const at = legs.map(([a, b]) => {
          const p = grid.cellCentre(a[0], a[1]);
          const q = grid.cellCentre(b[0], b[1]);
          const x = Math.round((((p.x + q.x) / 2) - box.left) * k);
          const y = Math.round((((p.y + q.y) / 2) - box.top) * k);
          return Array.from(g.getImageData(x, y, 1, 1).data.slice(0, 3));
        });
        const probe = document.createElement('canvas').getContext('2d', { willReadFrequently: true });
        probe.fillStyle = getComputedStyle(canvas).getPropertyValue('--curve').trim();
        probe.fillRect(0, 0, 1, 1);
        return { at, curve: Array.from(probe.getImageData(0, 0, 1, 1).data.slice(0, 3)) };
      }, legs);
    const dist = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
    const before = await colours();
    await button(page, 'Show an episode').click();
    await page.locator('.pg-canvas-grid[data-episode="done"]').waitFor({ timeout: 30_000 });
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    const drawn = await colours();
    drawn.at.forEach((c, i) => assert.ok(dist(c, drawn.curve) < dist(before.at[i], drawn.curve) - 40, `leg ${i}: ${c} is the path's colour ${drawn.curve}, not the cell's ${before.at[i]}`));
    assert.equal(await page.locator('.pg-walk-note').textContent().then((x) => x.includes(`seed ${want.seed}`)), true);
    await button(page, 'Hide path').click();
    await page.locator('.pg-canvas-grid[data-episode="none"]').waitFor({ timeout: 10_000 });
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    const after = await colours();
    assert.deepEqual(after.at, before.at, 'the cells as they were');
  });
});
