#!/usr/bin/env node
// Measure the simulation page in headless Chromium and print the figures (no assertions):
//   - wasm size, raw and gzip; the gzipped weight of everything the page loads
//   - time from navigation to the first drawn grid (the 'pglab:first-grid' mark), on localhost;
//     and to the build's picture of the first screen (boot.js's 'pglab:first-picture' marks,
//     scripts/prerender-first-screen.mjs) and the browser's first paint; and when each grid
//     reached the screen (Element Timing's renderTime for its first label, views/grid.js),
//     which the marks at the next requestAnimationFrame only bound from below
//   - steps per second of each estimator inside the page (through web/js/model.js, the facade)
//   - the time to draw one frame (render(): snapshot + DOM/SVG updates), median and p95
//   - frames per second while playing at full speed
//   - the spread of estimates: 200 estimates (with and without the baseline) sampled in the
//     worker, click to histograms, and the frames dropped meanwhile; ten seeds of a run
//   - the timeline: a jump to a random step of a 10,000-step run (and of a 100,000-step one),
//     seek in the core plus one render, median and max
//   - side by side: two panels playing together, the view's work in each frame that has any, p95
//
//   - a big world (issue 10): the 100 x 100 open field opened from the World menu's action
//     (the new run's first render), then played at 30 steps/s for 6 s on the canvas grid:
//     steps per second, requestAnimationFrame gaps and render() times (snapshot without
//     per-cell objects, the typed arrays, the canvas draw), median and p95
//
//   bash scripts/build.sh && node scripts/bench-page.mjs [--json] [--big]
//
// `--big` measures only the big world (a minute instead of several).
//
// Targets (issue 3): under 150 KB gzipped in total, first grid under 300 ms, a frame under
// 4 ms at p95, 60 fps while playing at full speed; issue 8: 200 estimates in under 1 s
// without a dropped frame, a jump of the timeline under 50 ms; issue 9: a frame under 4 ms at
// p95 with two panels playing side by side; issue 10: the 100 x 100 field played at 20
// steps/s or more with a frame (render) p95 under 16 ms.

import { existsSync, readFileSync } from 'node:fs';
import { loadavg } from 'node:os';
import { gzipSync } from 'node:zlib';

import { launch, presentedAt } from '../tests/helpers/browser.mjs';
import { DIST, serveStatic } from '../tests/helpers/server.mjs';

const asJson = process.argv.includes('--json');
const bigOnly = process.argv.includes('--big');
const kb = (n) => `${(n / 1024).toFixed(1)} KB`;
const median = (xs) => quantile(xs, 0.5);
function quantile(xs, q) {
  const s = [...xs].sort((a, b) => a - b);
  if (!s.length) return NaN;
  const i = (s.length - 1) * q;
  const lo = Math.floor(i);
  return s[lo] + (s[Math.min(lo + 1, s.length - 1)] - s[lo]) * (i - lo);
}

if (!existsSync(`${DIST}/index.html`)) {
  console.error('bench-page: dist/ is missing; run scripts/build.sh first');
  process.exit(2);
}

// --root DIR measures another build of the site (e.g. one without the article).
const rootArg = process.argv.indexOf('--root');
/** The build measured: its pages are served and its files' sizes read. */
const ROOT = rootArg > 0 ? process.argv[rootArg + 1] : DIST;
const server = await serveStatic(ROOT);
const browser = await launch();
const results = {};

/**
 * The 100 x 100 field on the page's main widget: open it (the World menu's action, timed to
 * the end of its first render), then Play at 30 steps/s for `seconds`, recording the frames'
 * gaps and the widget's render times. The solve of a step (~15 ms in wasm) is the frame's
 * other cost: a step is dearer than the 8 ms stepping budget, so Play takes one per frame.
 */
/**
 * In the page (an init script): `framesFor(ms)` records requestAnimationFrame's stamps for
 * `ms` and resolves to `{gaps, seconds}`, the gaps between frames (the first two frames,
 * which start the play, left out) and the time recorded.
 */
function installFramesFor() {
  window.framesFor = (ms) =>
    new Promise((done) => {
      const stamps = [];
      const t0 = performance.now();
      const tick = (t) => {
        stamps.push(t);
        if (t - t0 < ms) requestAnimationFrame(tick);
        else done({ gaps: stamps.slice(2).map((s, i) => s - stamps[i + 1]), seconds: (t - t0) / 1000 });
      };
      requestAnimationFrame(tick);
    });
}

async function bigWorld(page, seconds = 6) {
  return page.evaluate(async (seconds) => {
    const w = window.pglab.widget;
    const t0 = performance.now();
    w.dispatch({ type: 'set', name: 'world', value: 'field' });
    const openMs = performance.now() - t0;
    const canvas = w.grid.onCanvas;
    w.dispatch({ type: 'speed', value: 6 }); // 30 steps/s
    const startStep = w.model.stepCount;
    w.renderTimes.length = 0;
    w.play();
    const f = await window.framesFor(seconds * 1000);
    w.pause();
    return { openMs, canvas, gaps: f.gaps, render: w.stats().renderMs, steps: w.model.stepCount - startStep, seconds: f.seconds };
  }, seconds);
}

/** A context whose pages expose the widget handle (main.js, when asked before load) and `framesFor`. */
async function benchContext() {
  const context = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  await context.addInitScript(() => {
    window.__PGLAB_TEST__ = true;
  });
  await context.addInitScript(installFramesFor);
  return context;
}

/** A new page of `context` on the site, once its widget is mounted. */
async function openWidgetPage(context) {
  const page = await context.newPage();
  await page.goto(`${server.origin}/`);
  await page.waitForFunction(() => window.pglab?.widget);
  return page;
}

try {
  if (bigOnly) {
    const context = await benchContext();
    results.big = await bigWorld(await openWidgetPage(context));
    await context.close();
    throw new BigOnly();
  }
  // Sizes: the wasm, and every file the page actually requests, gzipped at level 9.
  const wasm = readFileSync(`${ROOT}/pkg/pglab_wasm_bg.wasm`);
  results.wasmRaw = wasm.length;
  results.wasmGzip = gzipSync(wasm, { level: 9 }).length;

  // First grid: fresh contexts (no cache), median of several loads.
  const firstGrid = [];
  const gridPainted = [];
  // The build's picture of the first screen (scripts/prerender-first-screen.mjs), marked by
  // boot.js, and the browser's own first paint (its presentation time).
  const picture = [];
  const picturePainted = [];
  const browserPaint = [];
  // Presented: Element Timing's renderTime for the grids' first label (views/grid.js), the
  // time the frame that first showed it reached the screen. The rAF marks above only bound it
  // from below: the next frame's rAF can run while the last is still being rastered.
  const gridPresented = [];
  let files = [];
  for (let run = 0; run < 15; run++) {
    const context = await browser.newContext({ viewport: { width: 1280, height: 800 } });
    const page = await context.newPage();
    const urls = [];
    page.on('request', (r) => urls.push(r.url()));
    await page.goto(`${server.origin}/`);
    await page.waitForFunction(() => performance.getEntriesByName('pglab:first-grid-painted').length > 0);
    // The live grid's entry comes once its frame is presented, after the marks.
    const presented = await presentedAt(page, 'pglab-grid', 5000);
    const t = await page.evaluate(() => [
      ...['pglab:first-grid', 'pglab:first-grid-painted', 'pglab:first-picture', 'pglab:first-picture-painted'].map((n) => performance.getEntriesByName(n)[0]?.startTime ?? NaN),
      performance.getEntriesByName('first-paint')[0]?.startTime ?? NaN,
    ]);
    firstGrid.push(t[0]);
    gridPainted.push(t[1]);
    picture.push(t[2]);
    picturePainted.push(t[3]);
    browserPaint.push(t[4]);
    gridPresented.push(presented);
    if (run === 0) files = urls;
    await context.close();
  }
  results.firstGridMs = { median: median(firstGrid), min: Math.min(...firstGrid), max: Math.max(...firstGrid), runs: firstGrid.length };
  results.firstGridPaintedMs = { median: median(gridPainted), min: Math.min(...gridPainted), max: Math.max(...gridPainted) };
  const spread = (xs) => ({ median: median(xs), min: Math.min(...xs), max: Math.max(...xs) });
  // A load whose widget mounted before any frame showed the picture has no picture marks:
  // there the first grid on screen is the live one.
  const shown = picture.filter((t) => !Number.isNaN(t));
  results.firstPictureMs = { ...spread(shown), runs: shown.length };
  results.firstPicturePaintedMs = spread(picturePainted.filter((t) => !Number.isNaN(t)));
  results.firstGridOnScreenMs = spread(picturePainted.map((t, i) => (Number.isNaN(t) ? gridPainted[i] : t)));
  // The picture's own entry rarely comes in these loads (1 of 15 when this was written): the
  // widget replaces the picture before the entry is made, and an element gone by then gets
  // none. So it is timed in loads of its own, with the module's request held back (the
  // module's work then does not compete with the frame; a little optimistic).
  const pictureAlone = [];
  for (let run = 0; run < 15; run++) {
    const context = await browser.newContext({ viewport: { width: 1280, height: 800 } });
    const page = await context.newPage();
    await page.route('**/js/main.js', () => {});
    await page.goto(`${server.origin}/`, { waitUntil: 'commit' });
    pictureAlone.push(await presentedAt(page, 'pglab-picture-grid'));
    await context.close();
  }
  results.firstPaintMs = spread(browserPaint);
  const known = (xs) => xs.filter((t) => !Number.isNaN(t));
  results.gridPresentedMs = { ...spread(known(gridPresented)), runs: known(gridPresented).length };
  results.pictureAlonePresentedMs = { ...spread(known(pictureAlone)), runs: known(pictureAlone).length };

  let total = 0;
  let simOnly = 0;
  const perFile = [];
  for (const u of new Set(files)) {
    const path = decodeURIComponent(new URL(u).pathname);
    const file = `${ROOT}${path.endsWith('/') ? `${path}index.html` : path}`;
    if (!existsSync(file)) continue;
    const gz = gzipSync(readFileSync(file), { level: 9 }).length;
    total += gz;
    if (!path.startsWith('/article/')) simOnly += gz;
    perFile.push([path, gz]);
  }
  results.pageGzip = total;
  results.pageGzipWithoutArticleAssets = simOnly;
  results.files = perFile;

  // In-page figures on one page, through the handle main.js exposes when asked before load.
  const context = await benchContext();
  const page = await openWidgetPage(context);

  // Through the page's facade (web/js/model.js: the one module that touches pkg/), imported
  // as its source module: the same code and wasm as the page's bundle, in an instance of its own.
  results.stepsPerSecond = await page.evaluate(async () => {
    const core = await (await import('/js/model.js')).loadCore();
    const out = {};
    const cases = [
      ['true', 'true-gradient'],
      ['compatible', 'compatible-critic'],
      ['incompatible', 'incompatible-critic'],
      ['sampled (K=4, baseline)', 'reinforce'],
      ['rowcol compatible', 'few-features'],
      ['rowcol natural', 'natural-gradient'],
    ];
    // Warm up every estimator first, so V8 has tiered the wasm up before anything is timed.
    for (const [, preset] of cases) {
      const sim = core.simulation(preset);
      const t0 = performance.now();
      while (performance.now() - t0 < 400) sim.step(20);
      sim.free();
    }
    for (const [label, preset] of cases) {
      const sim = core.simulation(preset);
      let n = 0;
      const t0 = performance.now();
      while (performance.now() - t0 < 600) {
        sim.step(50);
        n += 50;
      }
      out[label] = Math.round(n / ((performance.now() - t0) / 1000));
      sim.free();
    }
    return out;
  });

  // One frame's drawing: step once, then time render() (snapshot + DOM/SVG updates), many times.
  results.renderMs = await page.evaluate(() => {
    const w = window.pglab.widget;
    w.dispatch({ type: 'preset', value: 'reinforce' });
    const times = [];
    for (let i = 0; i < 1500; i++) {
      w.model.step(1);
      const t0 = performance.now();
      w.render();
      times.push(performance.now() - t0);
    }
    return times;
  });

  // The same with "Show the step" on (g* and g_hat per move, REINFORCE's episodes drawn).
  results.renderStepMs = await page.evaluate(() => {
    const w = window.pglab.widget;
    w.dispatch({ type: 'preset', value: 'reinforce' });
    const toggle = w.root.querySelector('.pg-step-toggle');
    if (!toggle) return [NaN]; // a build without the overlay (--root)
    toggle.checked = true;
    toggle.dispatchEvent(new Event('change'));
    const times = [];
    for (let i = 0; i < 1500; i++) {
      w.model.step(1);
      const t0 = performance.now();
      w.render();
      times.push(performance.now() - t0);
    }
    toggle.checked = false;
    toggle.dispatchEvent(new Event('change'));
    return times;
  });

  // Playing at full speed: frame intervals from requestAnimationFrame, render times from the widget.
  const play = await page.evaluate(async () => {
    const w = window.pglab.widget;
    w.dispatch({ type: 'preset', value: 'true-gradient' });
    w.dispatch({ type: 'speed', value: 10 });
    const startStep = w.model.stepCount;
    w.renderTimes.length = 0;
    w.play();
    const f = await window.framesFor(4000);
    w.pause();
    return { gaps: f.gaps, render: w.stats().renderMs, steps: w.model.stepCount - startStep, seconds: f.seconds };
  });
  results.playing = {
    fps: play.gaps.length / (play.gaps.reduce((a, b) => a + b, 0) / 1000),
    frameGapMedianMs: median(play.gaps),
    frameGapP95Ms: quantile(play.gaps, 0.95),
    renderMedianMs: median(play.render),
    renderP95Ms: quantile(play.render, 0.95),
    stepsPerSecond: play.steps / play.seconds,
  };

  // The spread of estimates: "Sample the estimator" (M = 200, default) clicked at step 20 of
  // REINFORCE, timed from the click to the histograms' result, with requestAnimationFrame's
  // gaps meanwhile (a dropped frame: a gap above 1.5 frames of 60 Hz, 25 ms). The first
  // click starts the worker and its wasm; the others reuse it. Then "Several seeds" over a
  // 300-step run.
  results.spread = await page.evaluate(async () => {
    const w = window.pglab.widget;
    if (!w.spread) return null; // a build without the panel (--root)
    w.dispatch({ type: 'preset', value: 'reinforce' });
    w.model.step(20);
    w.render();
    const panel = w.spread.el;
    const click = (name) => [...panel.querySelectorAll('button')].find((b) => b.textContent === name).click();
    const runs = [];
    for (let i = 0; i < 8; i++) {
      const before = w.spread.result;
      const stamps = [];
      const t0 = performance.now();
      click('Sample the estimator');
      const t1 = await new Promise((done) => {
        const tick = (t) => {
          stamps.push(t);
          if (w.spread.result !== before) done(performance.now());
          else requestAnimationFrame(tick);
        };
        requestAnimationFrame(tick);
      });
      const gaps = stamps.slice(1).map((t, k) => t - stamps[k]);
      runs.push({ ms: t1 - t0, workerMs: w.spread.result.ms, frames: stamps.length, maxGap: Math.max(0, ...gaps), dropped: gaps.filter((g) => g > 25).length });
    }
    w.dispatch({ type: 'preset', value: 'reinforce' });
    w.model.step(300);
    w.render();
    const s0 = performance.now();
    click('Several seeds');
    await new Promise((done) => {
      const tick = () => (w.spread.band ? done() : requestAnimationFrame(tick));
      requestAnimationFrame(tick);
    });
    return { runs, seedsMs: performance.now() - s0 };
  });

  // The timeline: jumps to random steps (a fixed sequence) of a long run, each the core's
  // seek (the last checkpoint before the step, then a replay to it) and one render, as a
  // click on the curve or a move of the scrub bar does it. The first run's first 5 jumps warm
  // the code up (as the step figures do) and are not counted.
  results.jumps = await page.evaluate(() => {
    const w = window.pglab.widget;
    const out = [];
    let seed = 12345;
    const next = (n) => {
      seed = (seed * 1103515245 + 12345) % 2147483648;
      return seed % (n + 1);
    };
    let warm = 5;
    for (const [preset, steps, jumps] of [
      ['true-gradient', 10_000, 200],
      ['reinforce', 10_000, 200],
      ['few-features', 10_000, 200],
      ['true-gradient', 100_000, 100],
    ]) {
      w.dispatch({ type: 'preset', value: preset });
      w.model.step(steps);
      w.render();
      const times = [];
      const seeks = [];
      for (; warm > 0; warm--) w.dispatch({ type: 'seek', value: next(steps - 1) });
      for (let i = 0; i < jumps; i++) {
        const k = next(steps - 1);
        const t0 = performance.now();
        w.model.seek(k);
        const t1 = performance.now();
        w.dispatch({ type: 'seek', value: k });
        times.push(performance.now() - t1);
        seeks.push(t1 - t0);
        if (w.lastView.viewing !== k) throw new Error(`the jump to ${k} shows ${w.lastView.viewing}`);
      }
      out.push({ preset, steps, times, seeks });
    }
    return out;
  });
  // Side by side: two panels playing together (true gradient and compatible critic, the
  // view's default) for 4 s at the view's pace; each frame that steps times its whole work
  // (both panels' steps and drawing, the readout, both overlaid charts), and the frame gaps.
  results.compare = await page.evaluate(async () => {
    const w = window.pglab.widget;
    w.pause();
    document.querySelector('[data-compare-open]').click();
    let view = null;
    while (!view) {
      await new Promise((r) => requestAnimationFrame(r));
      view = await window.pglab.compare();
    }
    view.root.scrollIntoView({ block: 'start' });
    view.frameTimes.length = 0;
    view.play();
    const { gaps } = await window.framesFor(4000);
    view.pause();
    return { frameMs: view.stats().frameMs, gaps, steps: view.panels[0].widget.stepCount, panels: view.panels.length };
  });
  // The field on a page of its own: this one's simulation stays paused while the side by
  // side is open (its panels have the stage), so it would take no step.
  const fieldPage = await openWidgetPage(context);
  await page.close();
  results.big = await bigWorld(fieldPage);
  await context.close();
} catch (e) {
  if (!(e instanceof BigOnly)) throw e;
} finally {
  await browser.close();
  await server.close();
}

/** The early way out of the try block for `--big`. */
function BigOnly() {}

/** The big world's figures, as printed and as JSON. */
function bigFigures(b) {
  return {
    canvas: b.canvas,
    openMs: b.openMs,
    stepsPerSecond: b.steps / b.seconds,
    fps: b.gaps.length / (b.gaps.reduce((a, x) => a + x, 0) / 1000),
    renderMedianMs: median(b.render),
    renderP95Ms: quantile(b.render, 0.95),
    frameGapMedianMs: median(b.gaps),
    frameGapP95Ms: quantile(b.gaps, 0.95),
    frames: b.gaps.length,
  };
}

function printBig(b) {
  const f = bigFigures(b);
  console.log(
    `  100 x 100 field (${f.canvas ? 'canvas' : 'SVG'})   opened in ${f.openMs.toFixed(0)} ms; playing at 30 steps/s: ${f.stepsPerSecond.toFixed(1)} steps/s, render ${f.renderMedianMs.toFixed(2)} ms median / ${f.renderP95Ms.toFixed(2)} ms p95, frame gap ${f.frameGapMedianMs.toFixed(1)} / ${f.frameGapP95Ms.toFixed(1)} ms p95, ${f.fps.toFixed(1)} fps (${f.frames} frames)   [target >= 20 steps/s, frame p95 < 16 ms]; load average ${loadavg().map((x) => x.toFixed(1)).join(' ')}`,
  );
}

if (bigOnly) {
  if (asJson) console.log(JSON.stringify({ big: bigFigures(results.big) }, null, 2));
  else printBig(results.big);
  process.exit(0);
}

const r = results;
if (asJson) {
  const stats = (xs) => ({ median: median(xs), p95: quantile(xs, 0.95) });
  const jumps = r.jumps.map((j) => ({ preset: j.preset, steps: j.steps, jumps: j.times.length, median: median(j.times), p95: quantile(j.times, 0.95), max: Math.max(...j.times), seekMedian: median(j.seeks), seekMax: Math.max(...j.seeks) }));
  const compare = { panels: r.compare.panels, steps: r.compare.steps, frames: r.compare.frameMs.length, ...stats(r.compare.frameMs) };
  console.log(JSON.stringify({ ...r, renderMs: stats(r.renderMs), renderStepMs: stats(r.renderStepMs), jumps, compare, big: bigFigures(r.big) }, null, 2));
} else {
  const chromium = await (async () => {
    try {
      const { execFileSync } = await import('node:child_process');
      return execFileSync('/usr/bin/chromium', ['--version'], { encoding: 'utf8', stdio: ['ignore', 'pipe', 'ignore'] }).trim();
    } catch {
      return 'chromium';
    }
  })();
  console.log(`pglab page bench (${chromium}, headless, localhost)`);
  console.log(`  wasm                      ${kb(r.wasmRaw)} raw, ${kb(r.wasmGzip)} gzip`);
  console.log(`  page weight (gzip)        ${kb(r.pageGzip)} total, of which ${kb(r.pageGzipWithoutArticleAssets)} outside article/   [target < 150 KB]`);
  for (const [p, gz] of r.files) console.log(`      ${p.padEnd(28)} ${kb(gz)}`);
  console.log(
    `  navigation -> first grid  ${r.firstGridMs.median.toFixed(0)} ms median in the DOM (${r.firstGridMs.min.toFixed(0)}-${r.firstGridMs.max.toFixed(0)}), ${r.firstGridPaintedMs.median.toFixed(0)} ms painted (${r.firstGridPaintedMs.min.toFixed(0)}-${r.firstGridPaintedMs.max.toFixed(0)}), ${r.firstGridMs.runs} loads (the live widget's)`,
  );
  const range = (x) => `${x.median.toFixed(0)} ms (${x.min.toFixed(0)}-${x.max.toFixed(0)})`;
  console.log(
    `  first screen's picture    in a frame at ${range(r.firstPictureMs)}, painted ${range(r.firstPicturePaintedMs)} (${r.firstPictureMs.runs} of ${r.firstGridMs.runs} loads showed it); the browser's first paint ${range(r.firstPaintMs)}`,
  );
  console.log(`  first grid on screen      ${range(r.firstGridOnScreenMs)} by the next frame's rAF, a lower bound (the picture's, else the live one's)`);
  console.log(`  presented (Element Timing) the live grid ${range(r.gridPresentedMs)} (${r.gridPresentedMs.runs} loads)`);
  console.log(`  the picture presented     ${range(r.pictureAlonePresentedMs)} with the module held back (${r.pictureAlonePresentedMs.runs} loads)   [target < 300 ms]`);
  console.log('  steps per second in the page');
  for (const [k, v] of Object.entries(r.stepsPerSecond)) console.log(`      ${k.padEnd(26)} ${v.toLocaleString('en-US')}`);
  console.log(
    `  render one frame          ${median(r.renderMs).toFixed(3)} ms median, ${quantile(r.renderMs, 0.95).toFixed(3)} ms p95 (${r.renderMs.length} frames, REINFORCE)   [target p95 < 4 ms]`,
  );
  console.log(
    `  ... with Show the step   ${median(r.renderStepMs).toFixed(3)} ms median, ${quantile(r.renderStepMs, 0.95).toFixed(3)} ms p95 (${r.renderStepMs.length} frames, REINFORCE, overlays and episodes on)   [target p95 < 4 ms]`,
  );
  const p = r.playing;
  console.log(
    `  playing at full speed     ${p.fps.toFixed(1)} fps, frame gap ${p.frameGapMedianMs.toFixed(1)} ms median / ${p.frameGapP95Ms.toFixed(1)} ms p95, render ${p.renderMedianMs.toFixed(3)} / ${p.renderP95Ms.toFixed(3)} ms, ${Math.round(p.stepsPerSecond).toLocaleString('en-US')} steps/s   [target 60 fps]`,
  );
  if (r.spread) {
    const [cold, ...warm] = r.spread.runs;
    const ms = warm.map((x) => x.ms);
    console.log(
      `  sample 200 estimates x 2  ${median(ms).toFixed(0)} ms median click to histograms (${Math.min(...ms).toFixed(0)}-${Math.max(...ms).toFixed(0)}, ${warm.length} runs), first ${cold.ms.toFixed(0)} ms with the worker's start; dropped frames ${r.spread.runs.map((x) => x.dropped).join(' ')}, longest frame gap ${Math.max(...r.spread.runs.map((x) => x.maxGap)).toFixed(1)} ms   [target < 1 s, no dropped frame]`,
    );
    console.log(`  several seeds (10 x 300)  ${r.spread.seedsMs.toFixed(0)} ms, REINFORCE K = 4`);
  }
  const c = r.compare;
  console.log(
    `  side by side, ${c.panels} playing   ${median(c.frameMs).toFixed(3)} ms median, ${quantile(c.frameMs, 0.95).toFixed(3)} ms p95 a frame with work (${c.frameMs.length} frames: the panels' steps and drawing, the readout and the charts, spread over frames; ${c.steps} steps); ${(c.gaps.length / (c.gaps.reduce((x, y) => x + y, 0) / 1000)).toFixed(1)} fps   [target p95 < 4 ms]`,
  );
  console.log(`  timeline: jump to a random step, seek + render (the seek alone)   [target < 50 ms]; load average ${loadavg().map((x) => x.toFixed(1)).join(' ')}`);
  for (const j of r.jumps) {
    const f = (xs) => `${median(xs).toFixed(1)} ms median, ${quantile(xs, 0.95).toFixed(1)} p95, ${Math.max(...xs).toFixed(1)} max`;
    console.log(`      ${`${j.preset}, ${j.steps.toLocaleString('en-US')} steps`.padEnd(30)} ${f(j.times)} (${f(j.seeks)}), ${j.times.length} jumps`);
  }
  printBig(r.big);
}
