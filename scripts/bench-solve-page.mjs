#!/usr/bin/env node
// One exact step (true gradient: estimate, update, exact solve of V and d) on open fields and
// perfect mazes of 20 x 20, 50 x 50 and 100 x 100, natively and in the page's wasm module in
// headless Chromium, on the identical runs: `examples/bench_solve.rs --steps DIR` times the
// native step and writes each run's recipe, which the page then opens and steps.
//
//   bash scripts/build.sh && node scripts/bench-solve-page.mjs [--budget SECONDS] [--root DIR] [--json]
//
// Medians of repeated steps (a run keeps stepping, as a playing page does; in the page, per
// step of batches of at least 5 ms, since its clock is coarse). A benchmark, not a
// test: nothing here fails on a slow machine.

import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync } from 'node:fs';
import { loadavg, tmpdir } from 'node:os';
import { join } from 'node:path';

import { launch } from '../tests/helpers/browser.mjs';
import { DIST, serveStatic } from '../tests/helpers/server.mjs';

const budgetArg = process.argv.indexOf('--budget');
const budget = budgetArg > 0 ? Number(process.argv[budgetArg + 1]) : 1;
const TARGET_MS = { 20: 0.15, 50: 2, 100: 10 };

const dir = mkdtempSync(join(tmpdir(), 'pglab-steps-'));
const load0 = loadavg()[0];
const nativeLines = execFileSync(
  'cargo',
  ['run', '--quiet', '--release', '-p', 'pglab-core', '--example', 'bench_solve', '--', '--steps', dir],
  { encoding: 'utf8' },
)
  .trim()
  .split('\n')
  .map((l) => JSON.parse(l));

const rootArg = process.argv.indexOf('--root');
const server = await serveStatic(rootArg > 0 ? process.argv[rootArg + 1] : DIST);
const browser = await launch();
const page = await browser.newPage();
await page.goto(`${server.origin}/embed.html`);
const rows = [];
for (const n of nativeLines) {
  const recipe = readFileSync(n.recipe, 'utf8');
  const ms = await page.evaluate(
    async ({ recipe, budget }) => {
      const mod = await import('/pkg/pglab_wasm.js');
      await mod.default({ module_or_path: '/pkg/pglab_wasm_bg.wasm' });
      const sim = mod.Simulation.fromRecipe(recipe);
      for (let i = 0; i < 5; i++) sim.step(1); // let V8 tier the module up
      // The page's clock is coarse (0.1 ms), so steps are timed in batches of at least 5 ms.
      let batch = 1;
      for (;;) {
        const t = performance.now();
        sim.step(batch);
        if (performance.now() - t >= 5) break;
        batch *= 2;
      }
      const times = [];
      const t0 = performance.now();
      while (times.length < 7 || (performance.now() - t0 < budget * 1000 && times.length < 2000)) {
        const t = performance.now();
        sim.step(batch);
        times.push((performance.now() - t) / batch);
      }
      sim.free();
      times.sort((a, b) => a - b);
      return times[times.length >> 1];
    },
    { recipe, budget },
  );
  const side = Number(n.world.match(/(\d+)x/)[1]);
  rows.push({ world: n.world, live: n.live, native_ms: n.step_ms, page_ms: ms, target_ms: TARGET_MS[side] });
}
await browser.close();
await server.close();

if (process.argv.includes('--json')) {
  console.log(JSON.stringify({ load: [load0, loadavg()[0]], rows }));
} else {
  console.log(`one true-gradient step, medians over ~${budget} s; load average ${load0.toFixed(1)} -> ${loadavg()[0].toFixed(1)} on this machine`);
  console.log('world           live n  native ms   page ms   page/native  target');
  for (const r of rows) {
    const ok = (x) => (x < r.target_ms ? 'ok' : 'MISS');
    console.log(
      `${r.world.padEnd(15)} ${String(r.live).padStart(6)} ${r.native_ms.toFixed(3).padStart(10)} ${r.page_ms.toFixed(3).padStart(9)} ${(r.page_ms / r.native_ms).toFixed(2).padStart(12)}x  < ${r.target_ms} (${ok(r.native_ms)}, ${ok(r.page_ms)})`,
    );
  }
}
