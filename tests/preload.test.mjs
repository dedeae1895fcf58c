// The first grid waits for the page's script: the build bundles it into one module
// (scripts/build.sh), so before the grid is drawn the page fetches that module (the wasm glue
// inside it), and no chain of thirty imports (each found only once the one importing it arrived,
// each contending with the parser). The wasm is compiled from the head (js/boot.js), fetched
// once, and a host that serves it with another type still runs the page. Read from the
// browser's own resource timing and requests.

import assert from 'node:assert/strict';
import { test } from 'node:test';

import { pageOpener } from './helpers/page.mjs';
import { browserSuite } from './helpers/suite.mjs';

const suite = browserSuite();
const open = pageOpener(suite);

test('before the first grid the page loads its script as one module, the wasm glue inside, beside the article\'s', async () => {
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
  assert.deepEqual(r.scripts, ['/article/article.js', '/js/boot.js', '/js/main.js'], 'the wasm glue is inside main.js');
  assert.deepEqual(r.modules, ['js/main.js'], 'preloaded');
  // The side-by-side view is in the bundle too: opening it fetches no module.
  const before = await page.evaluate(() => performance.getEntriesByType('resource').length);
  await page.locator('[data-compare-open]').first().click();
  await page.locator('.cmp-panel .pg-grid .pg-cell').first().waitFor();
  const fetched = await page.evaluate((n) => performance.getEntriesByType('resource').slice(n).map((e) => new URL(e.name).pathname).filter((p) => /\.m?js$/.test(p)), before);
  assert.deepEqual(fetched, [], 'no module fetched to open the side by side');
});

const WASM = '/pkg/pglab_wasm_bg.wasm';

test('the wasm is compiled from the head (boot.js) and fetched once: the page runs that module', async () => {
  const page = await open('/', { ready: null });
  const asked = [];
  page.on('request', (r) => {
    if (new URL(r.url()).pathname === WASM) asked.push(r.url());
  });
  await page.reload();
  await page.locator('.pg-grid .pg-cell').first().waitFor({ timeout: 60_000 });
  const r = await page.evaluate(async () => ({
    compiled: (await window.__pglabWasm) instanceof WebAssembly.Module,
    exports: WebAssembly.Module.exports(await window.__pglabWasm).length,
    fetched: performance.getEntriesByType('resource').filter((e) => new URL(e.name).pathname === '/pkg/pglab_wasm_bg.wasm').length,
  }));
  assert.ok(r.compiled, 'boot.js compiled a module');
  assert.ok(r.exports > 20, `the core's module (${r.exports} exports)`);
  assert.equal(asked.length, 1, `one request for the wasm: ${asked}`);
  assert.equal(r.fetched, 1, 'one fetch in the resource timing');
});

test('a host that serves the wasm with another type: boot.js gives way and the page still runs', async () => {
  const page = await open('/', { ready: null });
  await page.route(`**${WASM}`, async (route) => {
    const res = await route.fetch();
    await route.fulfill({ response: res, headers: { ...res.headers(), 'content-type': 'application/octet-stream' } });
  });
  await page.reload();
  await page.locator('.pg-grid .pg-cell').first().waitFor({ timeout: 60_000 });
  const early = await page.evaluate(() => window.__pglabWasm.then(() => 'compiled', (e) => `refused: ${e.message}`));
  assert.match(early, /^refused/, 'compileStreaming refuses a wasm of another type');
  // The step works: the core is loaded.
  await page.getByRole('button', { name: 'Step', exact: true }).click();
  await page.locator('[data-pglab-sim] .pg[data-step="1"]').waitFor({ timeout: 30_000 });
  // What the console heard: only the glue's own note that it compiles from the bytes.
  const problems = await open.close(page);
  assert.ok(problems.every((p) => /console warning: .*application\/wasm/i.test(p)), `only the glue's MIME note: ${problems.join(' | ')}`);
});
