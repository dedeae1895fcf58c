// The first grid waits for the page's script: the build bundles it into one module
// (scripts/build.sh), so before the grid is drawn the page fetches that module and the wasm
// glue, and no chain of thirty imports (each found only once the one importing it arrived,
// each contending with the parser). Read from the browser's own resource timing.

import assert from 'node:assert/strict';
import { test } from 'node:test';

import { pageOpener } from './helpers/page.mjs';
import { browserSuite } from './helpers/suite.mjs';

const suite = browserSuite();
const open = pageOpener(suite);

test('before the first grid the page loads its script as one module, beside the wasm glue and the article\'s', async () => {
  const page = await open('/');
  await page.waitForFunction(() => performance.getEntriesByName('pglab:first-grid').length > 0);
  const r = await page.evaluate(() => {
    const grid = performance.getEntriesByName('pglab:first-grid')[0].startTime;
    const scripts = performance
      .getEntriesByType('resource')
      .filter((e) => e.startTime < grid && /\.m?js$/.test(new URL(e.name).pathname))
      .map((e) => new URL(e.name).pathname)
      .sort();
    return { scripts, modules: [...document.querySelectorAll('link[rel=modulepreload]')].map((l) => l.getAttribute('href')) };
  });
  assert.deepEqual(r.scripts, ['/article/article.js', '/js/main.js', '/pkg/pglab_wasm.js']);
  assert.deepEqual(r.modules.sort(), ['js/main.js', 'pkg/pglab_wasm.js'], 'both preloaded');
  // The side-by-side view is in the bundle too: opening it fetches no module.
  const before = await page.evaluate(() => performance.getEntriesByType('resource').length);
  await page.locator('[data-compare-open]').first().click();
  await page.locator('.cmp-panel .pg-grid .pg-cell').first().waitFor();
  const fetched = await page.evaluate((n) => performance.getEntriesByType('resource').slice(n).map((e) => new URL(e.name).pathname).filter((p) => /\.m?js$/.test(p)), before);
  assert.deepEqual(fetched, [], 'no module fetched to open the side by side');
});
