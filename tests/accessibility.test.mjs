// Accessibility audit with axe-core (injected from node_modules, so nothing leaves the origin):
// the main page in light and dark schemes, with the side-by-side view open, the corridor and
// the few-features run with a cell inspected, the side-by-side view from a link (four panels,
// stepped, its charts hovered), the minimal embed, the embedding example and the iframe page must
// have no serious or critical violation; so must a heavy link's replay box, stopped and running,
// the world editor showing a world that cannot run, and the 100 x 100 field on the canvas grid.
//
//   node --test tests/accessibility.test.mjs      (after scripts/build.sh)

import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { test } from 'node:test';

import { showDeferred } from './helpers/browser.mjs';
import { LIVE_GRID, pageOpener } from './helpers/page.mjs';
import { browserSuite } from './helpers/suite.mjs';

const AXE = readFileSync(createRequire(import.meta.url).resolve('axe-core/axe.min.js'), 'utf8');
const suite = browserSuite();
const openAt = pageOpener(suite);
/** Open `path` and wait for the selector `ready` (a link's replay is not waited for). */
const open = (path, ready, options = {}) => openAt(path, { ready, ...options });

/** Serious and critical violations on the page as it stands, one line each. */
async function audit(page) {
  // Deferred sections (content-visibility: auto) are audited too.
  await showDeferred(page);
  // Evaluated, not added as an inline <script>, which the page's Content-Security-Policy refuses.
  await page.evaluate(`${AXE}\n;undefined`);
  return page.evaluate(async () => {
    // No 'cssom' preload: axe would parse shadow-root stylesheets through a <style> element,
    // which the page's Content-Security-Policy refuses, and only the experimental rule
    // css-orientation-lock (off by default) reads it.
    const r = await globalThis.axe.run(document, { resultTypes: ['violations'], preload: { assets: ['media'] } });
    return r.violations
      .filter((v) => v.impact === 'serious' || v.impact === 'critical')
      .map((v) => `${v.id} (${v.impact}): ${v.nodes.slice(0, 3).map((n) => n.target.join(' ')).join(', ')}`);
  });
}

for (const colorScheme of ['light', 'dark']) {
  test(`the main page, stepped, with the side-by-side view open (${colorScheme})`, async () => {
    const page = await open('/', LIVE_GRID, { colorScheme });
    await page.locator('#simulation').getByRole('button', { name: 'Step', exact: true }).click();
    await page.getByRole('button', { name: 'Open the side-by-side view' }).click();
    await page.locator('.cmp .cmp-panel .pg-grid').nth(1).waitFor();
    assert.deepEqual(await audit(page), []);
  });
}

for (const colorScheme of ['light', 'dark']) {
  test(`the corridor and the few-features run, inspected (${colorScheme})`, async () => {
    const page = await open('/?preset=stochastic-optimum&steps=40', LIVE_GRID, { colorScheme });
    await page.getByRole('button', { name: 'Cell (0, 1), moves reversed here' }).click();
    assert.deepEqual(await audit(page), []);
    await page.locator('#simulation').getByLabel('Preset', { exact: true }).selectOption('few-features');
    await page.locator('#simulation').getByRole('button', { name: 'Step', exact: true }).click();
    await page.getByRole('button', { name: 'Cell (2, 2)' }).click();
    assert.deepEqual(await audit(page), []);
  });
}

for (const colorScheme of ['light', 'dark']) {
  test(`the side-by-side view from a link: four panels stepped, the charts hovered (${colorScheme})`, async () => {
    const page = await open('/?compare=true-gradient,compatible-critic~features:rowcol,reinforce~baseline:off,value-methods', '.cmp .cmp-panel .pg-grid', { colorScheme });
    await page.locator('.cmp .cmp-panel .pg-grid').nth(3).waitFor();
    const cmp = page.locator('.cmp');
    for (let i = 0; i < 6; i++) await cmp.getByRole('button', { name: 'Step together', exact: true }).click();
    const chart = cmp.locator('.cmp-chart-svg');
    await chart.scrollIntoViewIfNeeded();
    const box = await chart.boundingBox();
    await page.mouse.move(box.x + box.width * 0.3, box.y + box.height / 2);
    await cmp.locator('.cmp-tip:not([hidden])').waitFor();
    assert.deepEqual(await audit(page), []);
  });

  test(`the minimal embed with its title and Critic menu (${colorScheme})`, async () => {
    const page = await open('/embed.html?preset=incompatible-critic&controls=minimal&steps=3', '.pg-grid .pg-cell', { colorScheme });
    await page.getByLabel('Gradient estimate', { exact: true }).selectOption('compatible');
    assert.deepEqual(await audit(page), []);
  });
}

test('the embedding example and the iframe page', async () => {
  const page = await open('/examples/', '#demo-reinforce .pg-grid .pg-cell');
  assert.deepEqual(await audit(page), []);
  const embed = await page.context().newPage();
  await embed.goto(`${suite.server.origin}/embed.html?preset=reinforce&controls=full`);
  await embed.locator('.pg-grid .pg-cell').first().waitFor();
  assert.deepEqual(await audit(embed), []);
});

for (const colorScheme of ['light', 'dark']) {
  test(`a heavy link: the replay stopped with its reason, then running with progress and Stop (${colorScheme})`, async () => {
    const page = await open('/?preset=reinforce&k=1000&steps=10000', '.pg-replay[data-state="stopped"]', { colorScheme });
    assert.deepEqual(await audit(page), []);
    await page.getByRole('button', { name: 'Continue replay', exact: true }).click();
    await page.locator('.pg-replay[data-state="running"]').waitFor();
    assert.deepEqual(await audit(page), []);
    await page.getByRole('button', { name: 'Stop', exact: true }).click();
    await page.locator('.pg-replay[data-state="stopped"]').waitFor();
  });
}

for (const colorScheme of ['light', 'dark']) {
  test(`the spread of estimates, sampled and with the seed band (${colorScheme})`, async () => {
    const page = await open('/?preset=reinforce&steps=20', LIVE_GRID, { colorScheme });
    const panel = page.locator('.pg-spread');
    await panel.getByRole('button', { name: 'Sample the estimator', exact: true }).click();
    await panel.locator('.pg-hists:not([hidden])').waitFor({ timeout: 60_000 });
    await panel.getByRole('button', { name: 'Several seeds', exact: true }).click();
    await page.locator('.pg-curve-svg .pg-band[visibility="visible"]').waitFor({ timeout: 60_000 });
    assert.deepEqual(await audit(page), []);
  });
}

for (const colorScheme of ['light', 'dark']) {
  test(`the world editor, with a world that cannot run (${colorScheme})`, async () => {
    const page = await open('/', LIVE_GRID, { colorScheme });
    await page.getByRole('button', { name: 'Edit world', exact: true }).click();
    const gamma = page.getByLabel('Gamma', { exact: true });
    await gamma.fill('1');
    await gamma.press('Enter');
    for (const [row, col] of [[0, 1], [1, 0]]) {
      const cell = page.locator(`.pg-ed-grid [data-row="${row}"][data-col="${col}"]`);
      await cell.scrollIntoViewIfNeeded();
      const box = await cell.boundingBox();
      await page.mouse.click(box.x + box.width / 2, box.y + box.height / 2);
    }
    await page.locator('.pg-ed-problem').waitFor({ state: 'visible' });
    assert.deepEqual(await audit(page), []);
  });
}

for (const colorScheme of ['light', 'dark']) {
  test(`the 100 x 100 field on the canvas grid, zoomed in, a cell chosen by the keys (${colorScheme})`, async () => {
    const page = await open('/?world=field', '.pg-canvas-grid canvas', { colorScheme });
    await page.getByRole('button', { name: 'Zoom in', exact: true }).click();
    await page.locator('.pg-cv-view').focus();
    await page.keyboard.press('ArrowUp');
    await page.getByLabel('Cell inspector', { exact: true }).getByText('(98, 0)').waitFor();
    assert.deepEqual(await audit(page), []);
  });
}
