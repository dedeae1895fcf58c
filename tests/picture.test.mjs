// Browser tests of the first screen's picture (scripts/prerender-first-screen.mjs): the built
// page holds a still copy of the widget's first screen, which shows before the page's module
// runs. Here the module is held back (its request waits) to see the page as a slow machine
// shows it first: the picture's grid, lamp and curve lie where the live widget's then do,
// its numbers are the native core's for step 0, it is inert and hidden from assistive
// technology, and a link (which names another run) hides it. Released, the widget replaces
// it and nothing moves.
//
//   bash scripts/build.sh && node --test --test-concurrency=1 tests/picture.test.mjs

import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { describe, test } from 'node:test';
import { fileURLToPath } from 'node:url';

import { presentedAt, shot } from './helpers/browser.mjs';
import { onScreen, pageOpener, waitFor } from './helpers/page.mjs';
import { cli, fix } from './helpers/reference.mjs';
import { ARTIFACTS, browserSuite } from './helpers/suite.mjs';

const suite = browserSuite();
const open = pageOpener(suite);

const DESKTOP = { width: 1280, height: 800 };
const PHONE = { width: 390, height: 844 };

/** Boxes (rounded to 0.1 px) of the parts in `scope` (the picture or the live widget). */
const boxes = (page, scope, parts) => page.evaluate(([scope, parts]) => parts.map((p) => {
  const el = document.querySelector(`${scope} ${p}`);
  if (!el) return null;
  const r = el.getBoundingClientRect();
  return [r.left, r.top, r.width, r.height].map((v) => Math.round(v * 10) / 10);
}), [scope, parts]);

const PARTS = ['.pg-grid', '.pg-lamp', '.pg-curve-svg', '.pg-readouts', '.pg-toolbar'];

/** The largest difference of a colour channel between two PNG screenshots of one size (decoded in `page`), and how many pixels differ. */
const pixelDiff = (page, a, b) => page.evaluate(async ([a, b]) => {
  const load = (src) => new Promise((done, fail) => {
    const img = new Image();
    img.onload = () => done(img);
    img.onerror = () => fail(new Error('an undecodable screenshot'));
    img.src = src;
  });
  const pixels = (img) => {
    const c = new OffscreenCanvas(img.width, img.height);
    const g = c.getContext('2d');
    g.drawImage(img, 0, 0);
    return g.getImageData(0, 0, img.width, img.height).data;
  };
  const [ia, ib] = await Promise.all([load(a), load(b)]);
  if (ia.width !== ib.width || ia.height !== ib.height) return { size: false, max: 255, pixels: -1 };
  const [da, db] = [pixels(ia), pixels(ib)];
  let max = 0;
  let differ = 0;
  for (let i = 0; i < da.length; i += 4) {
    const d = Math.max(Math.abs(da[i] - db[i]), Math.abs(da[i + 1] - db[i + 1]), Math.abs(da[i + 2] - db[i + 2]));
    if (d) differ++;
    max = Math.max(max, d);
  }
  return { size: true, max, pixels: differ };
}, [a, b].map((png) => `data:image/png;base64,${png.toString('base64')}`));

describe('the first screen\'s picture', () => {
  for (const viewport of [DESKTOP, PHONE]) {
    test(`at ${viewport.width} x ${viewport.height} it shows the step-0 run where the widget then draws it`, async () => {
      const page = await open('/', { viewport, ready: null, hold: '**/js/main.js' });
      await page.locator('.pg-picture .pg-grid').waitFor();
      // The module is held, so what shows is the picture alone.
      assert.equal(await page.locator('[data-pglab-sim] .pg-grid').count(), 1, 'one grid: the picture\'s');
      const pic = await page.evaluate(() => {
        const root = document.querySelector('.pg-picture');
        const visible = getComputedStyle(root).visibility;
        return {
          inert: root.inert,
          hidden: root.getAttribute('aria-hidden'),
          visible,
          focusable: root.querySelectorAll('[tabindex], [id]:not([id^="pg-picture-"])').length,
          ret: [...root.querySelectorAll('.pg-card')].find((c) => /Return/.test(c.textContent))?.querySelector('.pg-big')?.textContent,
          steps: [...root.querySelectorAll('.pg-card')].find((c) => /Steps/.test(c.textContent))?.querySelector('.pg-big')?.textContent,
          preset: root.querySelector('.pg-preset select')?.selectedOptions[0]?.textContent,
        };
      });
      assert.equal(pic.inert, true, 'the picture is inert');
      assert.equal(pic.hidden, 'true', 'the picture is hidden from assistive technology');
      assert.equal(pic.visible, 'visible');
      const grid = await onScreen(page, '.pg-picture .pg-grid', true);
      assert.ok(grid.seen, `the picture's grid lies wholly in the first screen (${grid.box})`);
      // The bench's time for the picture on screen is its Element Timing entry's: presented
      // by the frame that found it whole (boot.js's mark is that frame's rAF) or later.
      const shown = await presentedAt(page, 'pglab-picture-grid');
      const found = await page.evaluate(() => performance.getEntriesByName('pglab:first-picture')[0]?.startTime);
      assert.ok(shown >= found, `the picture's grid was presented (${shown} ms) no sooner than the frame that found it (${found} ms)`);
      assert.equal(pic.focusable, 0, 'no tab stops and no ids of the widget\'s own');
      assert.equal(pic.steps, '0');
      assert.equal(pic.ret, fix(cli('--preset', 'true-gradient', '--steps', '1')[0].return, 4), 'J(theta_0) as the native core computes it');
      const before = await boxes(page, '.pg-picture', PARTS);
      await shot(page, { path: `${ARTIFACTS}picture-${viewport.width}.png` });
      const cellsBefore = await page.locator('.pg-picture .pg-cell').evaluateAll((cells) => cells.map((c) => c.outerHTML));
      const gridBefore = await page.locator('.pg-picture .pg-grid').screenshot({ animations: 'disabled' });
      page.release();
      await page.locator('[data-pglab-sim] > .pg:not(.pg-picture) .pg-grid .pg-cell').first().waitFor({ timeout: 60_000 });
      assert.equal(await page.locator('.pg-picture').count(), 0, 'the widget replaced the picture');
      const live = await presentedAt(page, 'pglab-grid');
      const drawn = await page.evaluate(() => performance.getEntriesByName('pglab:first-grid')[0]?.startTime);
      assert.ok(live >= drawn, `the live grid was presented (${live} ms) after it was drawn (${drawn} ms)`);
      const after = await boxes(page, '[data-pglab-sim] > .pg', PARTS);
      assert.deepEqual(after, before, `the live parts (${PARTS.join(', ')}) lie where the picture's did`);
      // The live grid draws what the picture did, pixel for pixel (the picture draws the arrows
      // and hubs as one path each), and its cells are the picture's: the same kinds, shading,
      // labels and selection (less the arrows and hubs, the empty step overlay and the rings
      // that show nothing, which the picture leaves out, merges or moves).
      const gridAfter = await page.locator('[data-pglab-sim] .pg-grid').screenshot({ animations: 'disabled' });
      const diff = await pixelDiff(page, gridBefore, gridAfter);
      // A missing or misplaced arrow differs by 100 and more; the rasterizer's rounding of a
      // transformed shape (the live arrows) against the same shape mapped beforehand, by 4.
      assert.ok(diff.size && diff.max <= 8, `the live grid's pixels are the picture's, within 8/255 (${JSON.stringify(diff)})`);
      const cellsAfter = await page.locator('[data-pglab-sim] .pg-cell').evaluateAll((cells) => cells.map((c) => c.outerHTML));
      // Ids (and the url(#id) references to them) are each widget's own.
      const bare = (html) => html
        .replace(/<g class="pg-step"[\s\S]*?<\/g>/g, '')
        .replace(/<g transform="translate\(50 50\)">[\s\S]*?<\/g>/g, '')
        .replace(/<rect class="pg-sel"[^>]*><\/rect>/g, '')
        .replace(/<circle class="pg-hub"[^>]*><\/circle>/g, '')
        .replace(/ (tabindex|id)="[^"]*"/g, '')
        .replace(/url\(#[^)]*\)/g, 'url(#)');
      assert.deepEqual(cellsAfter.map(bare), cellsBefore.map(bare), 'the cells\' kinds, shading and labels');
      const rings = (cells) => cells.filter((html) => html.includes('pg-selected')).map((html) => html.includes('class="pg-sel"'));
      assert.deepEqual(rings(cellsBefore), rings(cellsAfter), 'the selected cell keeps its ring');
    });
  }

  test('a link hides the picture (it names another run) and keeps its room', async () => {
    const page = await open('/?preset=reinforce&steps=3', { viewport: DESKTOP, ready: null, hold: '**/js/main.js' });
    await page.locator('.pg-picture .pg-grid').waitFor({ state: 'attached' });
    const seen = await page.evaluate(() => {
      const root = document.querySelector('.pg-picture');
      return { visibility: getComputedStyle(root).visibility, height: root.getBoundingClientRect().height };
    });
    assert.equal(seen.visibility, 'hidden');
    assert.ok(seen.height > 400, `the picture still holds the layout (${seen.height} px)`);
    page.release();
    await waitFor(() => page.evaluate(() => !document.querySelector('.pg-picture') && Boolean(document.querySelector('[data-pglab-sim] .pg-grid'))), 'the widget to mount');
  });
});

test('the build step fails loudly, and leaves the page as it was, without its one marker', () => {
  const script = fileURLToPath(new URL('../scripts/prerender-first-screen.mjs', import.meta.url));
  for (const html of ['<main><div data-pglab-sim></div></main>', '<!-- FIRST-SCREEN --><!-- FIRST-SCREEN -->']) {
    const dir = mkdtempSync(path.join(tmpdir(), 'pglab-picture-'));
    writeFileSync(path.join(dir, 'index.html'), html);
    const r = spawnSync(process.execPath, [script, dir], { encoding: 'utf8' });
    assert.equal(r.status, 1, r.stderr);
    assert.match(r.stderr, /must hold <!-- FIRST-SCREEN --> exactly once/);
    assert.equal(readFileSync(path.join(dir, 'index.html'), 'utf8'), html, 'page untouched');
    rmSync(dir, { recursive: true, force: true });
  }
});
