// Browser tests of "The spread of estimates" (issue 8, item 4): Sample the estimator draws M
// REINFORCE estimates at the current theta in a Web Worker, with and without the value
// baseline, and Several seeds replays the run with ten seeds for a median and quartile band
// on the return curve. Every expected number comes from the native command line (`pglab
// estimate`, whose raw estimates this file also summarises itself, and `pglab run`), never
// from the page.

import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { test } from 'node:test';

import { shot } from './helpers/browser.mjs';
import { button, control, pageOpener, runState, waitFor } from './helpers/page.mjs';
import { cli, cliLink, fix, PGLAB } from './helpers/reference.mjs';
import { ARTIFACTS, browserSuite } from './helpers/suite.mjs';

const suite = browserSuite();
const open = pageOpener(suite, { handle: true, replay: true });

/** `pglab estimate ARGS` as parsed JSON lines. */
function estimate(args) {
  const out = execFileSync(PGLAB, ['estimate', ...args], { encoding: 'utf8', maxBuffer: 1 << 28 });
  return out.trim().split('\n').map((l) => JSON.parse(l));
}

/** A theta file in the trace layout (tabular: rows*cols arrays of 4). */
function thetaFile(theta) {
  const dir = mkdtempSync(join(tmpdir(), 'pglab-spread-'));
  const file = join(dir, 'theta.json');
  writeFileSync(file, JSON.stringify({ theta }));
  return file;
}

const dot = (a, b) => a.reduce((s, x, i) => s + x * b[i], 0);
const close = (a, b, tol) => Math.abs(a - b) <= tol * (1 + Math.max(Math.abs(a), Math.abs(b)));

/** The summary of raw estimates against g*, computed here: alignments, their mean, total variance. */
function summarise(estimates, grad) {
  const gn = Math.sqrt(dot(grad, grad));
  const alignments = estimates.map((g) => {
    const n = Math.sqrt(dot(g, g));
    return n > 0 && gn > 0 ? dot(g, grad) / (n * gn) : NaN;
  });
  const defined = alignments.filter(Number.isFinite);
  const m = estimates.length;
  // The trace of the covariance (divisor M), as E|g|^2 - |E g|^2.
  const mean = grad.map((_, j) => estimates.reduce((s, g) => s + g[j], 0) / m);
  const variance = estimates.reduce((s, g) => s + dot(g, g), 0) / m - dot(mean, mean);
  return { alignments, mean: defined.reduce((s, a) => s + a, 0) / defined.length, undefined: m - defined.length, variance };
}

/** What the page shows for one histogram ('with the baseline' or 'without a baseline'). */
async function histogram(page, label) {
  const mean = page.getByLabel(`Mean alignment ${label}`, { exact: true });
  const variance = page.getByLabel(`Total variance ${label}`, { exact: true });
  const fig = page.locator('.pg-hist').filter({ has: mean });
  return {
    mean: Number(await mean.getAttribute('data-value')),
    meanText: await mean.textContent(),
    variance: Number(await variance.getAttribute('data-value')),
    samples: Number(await fig.getAttribute('data-samples')),
    bins: await fig.locator('.pg-hist-bar').evaluateAll((rs) => rs.map((r) => [Number(r.dataset.bin), Number(r.dataset.count)])),
  };
}

async function sampleOnPage(page, m) {
  const panel = page.locator('.pg-spread');
  const before = await panel.getAttribute('data-sampled-ms');
  if (m !== undefined) await control(panel, 'Estimates M').fill(String(m));
  await button(panel, 'Sample the estimator').click();
  await waitFor(async () => (await panel.getAttribute('data-sampled-ms')) !== before && !(await page.evaluate(() => window.pglab.widget.spread.busy)), 'the sampling to finish', 60_000);
}

/**
 * Sample on the page at the end of `query` and check both histograms against `pglab
 * estimate` at the theta the native replay of the same link reaches, with the run's K, H and
 * seed (`args`); the CLI's own summary is checked against this file's from its raw lines.
 */
async function checkAgainstCli(query, m, args) {
  const page = await open(`/?${query}`);
  const state = await runState(page);
  const ref = cliLink(query);
  const theta = ref.lines[ref.lines.length - 1].theta;
  const file = thetaFile(theta);
  await sampleOnPage(page, m);
  const grad = estimate(['--critic', 'true', '--samples', '1', '--theta', file])[0].flat();
  for (const [label, baseline] of [
    ['with the baseline', 'on'],
    ['without a baseline', 'off'],
  ]) {
    const lines = estimate(['--critic', 'sampled', '--baseline', baseline, ...args, '--samples', String(m), '--theta', file, '--summary']);
    const { summary } = lines.pop();
    const raw = lines.map((g) => g.flat());
    assert.equal(raw.length, m);
    const mine = summarise(raw, grad);
    // The CLI's summary is what its estimates give.
    assert.ok(close(summary.mean_alignment, mine.mean, 1e-12), `${label}: CLI mean alignment ${summary.mean_alignment} vs ${mine.mean}`);
    assert.ok(close(summary.total_variance, mine.variance, 1e-9), `${label}: CLI total variance ${summary.total_variance} vs ${mine.variance}`);
    assert.equal(summary.undefined_alignments, mine.undefined);
    // The page's, at the same theta and seed.
    const shown = await histogram(page, label);
    assert.equal(shown.samples, m, label);
    assert.ok(close(shown.mean, summary.mean_alignment, 1e-12), `${label}: page mean alignment ${shown.mean} vs CLI ${summary.mean_alignment}`);
    assert.ok(close(shown.variance, summary.total_variance, 1e-12), `${label}: page total variance ${shown.variance} vs CLI ${summary.total_variance}`);
    assert.equal(shown.meanText, fix(summary.mean_alignment, 3));
    // The bars are the test's own binning of the CLI's alignments (20 bins over [-1, 1]).
    const counts = new Array(20).fill(0);
    for (const a of mine.alignments) if (Number.isFinite(a)) counts[Math.min(19, Math.floor(((a + 1) / 2) * 20))] += 1;
    assert.deepEqual(shown.bins, counts.map((c, i) => [i, c]).filter(([, c]) => c > 0), `${label}: the bars`);
  }
  assert.ok(state.step > 0);
  return page;
}

test('the histograms agree with pglab estimate at the same theta and seed (REINFORCE preset, step 20, M = 200)', async () => {
  const page = await checkAgainstCli('preset=reinforce&steps=20', 200, ['--episodes', '4', '--seed', '7']);
  // The run's settings are the ones given to the CLI.
  const { settings } = await runState(page);
  assert.deepEqual([settings.episodes, settings.seed, settings.critic], [4, 7, 'sampled']);
  // The baseline lowers the variance here, and the panel says by how much.
  const on = await histogram(page, 'with the baseline');
  const off = await histogram(page, 'without a baseline');
  assert.ok(on.variance < off.variance, `${on.variance} vs ${off.variance}`);
  assert.match(await page.locator('.pg-spread-compare').textContent(), /The baseline removes \d+% of the total variance here\./);
});

test('the settings a link ends with: K and the seed changed mid-run, a true-gradient critic, M = 50', async () => {
  // The run's estimator does not matter: the panel samples REINFORCE with the run's K, H, seed.
  await checkAgainstCli('preset=reinforce&steps=30&changes=12:k=2;18:seed=3141;25:critic=true', 50, ['--episodes', '2', '--seed', '3141']);
});

test('the page stays responsive while sampling (frames keep coming), and Cancel stops it', async () => {
  // 2 x 1,500 estimates of 40 episodes: long enough (a second or more) to watch the frames.
  const page = await open('/?preset=reinforce&k=40&steps=5');
  await page.evaluate(() => {
    window.__frames = [];
    const tick = (t) => {
      window.__frames.push(t);
      if (!window.__stopFrames) requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  });
  const panel = page.locator('.pg-spread');
  await control(panel, 'Estimates M').fill('1500');
  const t0 = await page.evaluate(() => performance.now());
  await button(panel, 'Sample the estimator').click();
  // Progress shows while it works.
  await panel.locator('.pg-spread-progress:not([hidden])').waitFor({ timeout: 20_000 });
  await waitFor(() => page.evaluate(() => window.pglab.widget.spread.result !== null), 'the sampling to finish', 120_000);
  const { frames, t1 } = await page.evaluate(() => {
    window.__stopFrames = true;
    return { frames: window.__frames.slice(), t1: performance.now() };
  });
  const during = frames.filter((t) => t >= t0 && t <= t1);
  const span = t1 - t0;
  const gaps = during.slice(1).map((t, i) => t - during[i]);
  const maxGap = Math.max(...gaps);
  assert.ok(span > 300, `the sampling took ${span.toFixed(0)} ms: too short to measure frames`);
  // A page blocked by the sampling would show one gap as long as the sampling. Generous
  // bounds (the machine is shared): frames at least every 250 ms, on average every 50 ms.
  assert.ok(maxGap < Math.max(250, span / 4), `a frame gap of ${maxGap.toFixed(0)} ms during ${span.toFixed(0)} ms of sampling`);
  assert.ok(during.length >= span / 50, `${during.length} frames in ${span.toFixed(0)} ms`);
  assert.equal((await histogram(page, 'with the baseline')).samples, 1500);

  // Cancel: the worker stops, the last histograms stay, the page says so.
  await control(panel, 'Estimates M').fill('10000');
  await button(panel, 'Sample the estimator').click();
  await panel.locator('.pg-spread-progress:not([hidden])').waitFor();
  await button(panel, 'Cancel').click();
  await panel.getByText('Cancelled.', { exact: true }).waitFor();
  assert.equal(await panel.locator('.pg-spread-progress').isHidden(), true);
  assert.equal((await histogram(page, 'with the baseline')).samples, 1500);
  // A bad M is refused with its reason; nothing is sampled.
  await control(panel, 'Estimates M').fill('0');
  await button(panel, 'Sample the estimator').click();
  await panel.getByText('Estimates M must be a whole number from 1 to 10\u2009000.', { exact: true }).waitFor();
  assert.equal(await control(panel, 'Estimates M').getAttribute('aria-invalid'), 'true');
});

/** Quantile by linear interpolation at p (n - 1) of sorted values. */
function quantile(sorted, p) {
  const pos = p * (sorted.length - 1);
  const lo = Math.floor(pos);
  const hi = Math.min(lo + 1, sorted.length - 1);
  return sorted[lo] + (pos - lo) * (sorted[hi] - sorted[lo]);
}

test('Several seeds: the median and quartiles of J over ten seeds agree with ten native runs', async () => {
  const page = await open('/?preset=reinforce&steps=40');
  const panel = page.locator('.pg-spread');
  await button(panel, 'Several seeds').click();
  await page.locator('.pg-curve-svg .pg-band[visibility="visible"]').waitFor({ timeout: 60_000 });
  const band = page.locator('.pg-curve-svg .pg-band');
  assert.equal(await band.getAttribute('data-seeds'), '10');
  assert.equal(await band.getAttribute('data-steps'), '40');
  assert.ok((await band.locator('.pg-band-iqr').getAttribute('d')).length > 100);
  const shown = await page.evaluate(() => {
    const b = window.pglab.widget.spread.band;
    return { lower: Array.from(b.lower), median: Array.from(b.median), upper: Array.from(b.upper), start: b.start };
  });
  assert.equal(shown.start, 0);
  // Ten native runs of the preset, seeds 7 to 16: line k's return is J before step k.
  const runs = Array.from({ length: 10 }, (_, i) => cli('--preset', 'reinforce', '--seed', String(7 + i), '--steps', '41').map((l) => l.return));
  for (let k = 0; k <= 40; k++) {
    const col = runs.map((r) => r[k]).sort((a, b) => a - b);
    for (const [name, p] of [
      ['lower', 0.25],
      ['median', 0.5],
      ['upper', 0.75],
    ]) {
      assert.ok(close(shown[name][k], quantile(col, p), 1e-12), `step ${k} ${name}: ${shown[name][k]} vs ${quantile(col, p)}`);
    }
  }
  // The seeds differ, so the band has width; and a step on hides nothing (the band's steps stay).
  assert.ok(shown.upper[40] > shown.lower[40]);
  await button(page.locator('#simulation'), 'Step').click();
  await waitFor(async () => (await runState(page)).step === 41, 'step 41');
  assert.equal(await band.getAttribute('visibility'), 'visible');
  // A reset starts a new curve: the band is for the old one and goes.
  await button(page.locator('#simulation'), 'Reset').click();
  await waitFor(async () => (await band.getAttribute('visibility')) === 'hidden', 'the band to go after a reset');
});

for (const [width, height] of [
  [1280, 800],
  [390, 844],
]) {
  for (const colorScheme of ['light', 'dark']) {
    test(`the panel with its histograms and the band lays out at ${width}x${height} ${colorScheme}`, async () => {
      const page = await open('/?preset=reinforce&steps=60', { viewport: { width, height }, colorScheme });
      const panel = page.locator('.pg-spread');
      await sampleOnPage(page);
      await button(panel, 'Several seeds').click();
      await page.locator('.pg-curve-svg .pg-band[visibility="visible"]').waitFor({ timeout: 60_000 });
      // The two histograms side by side at desktop width, one above the other on a phone.
      const boxes = await page.locator('.pg-hist').evaluateAll((fs) => fs.map((f) => f.getBoundingClientRect().toJSON()));
      // Side by side where the panel has room for two (two of 230 px and the 14 px gap, as
      // pglab.css's .pg-hists asks; on the page the tour takes a column at desktop width).
      const room = await page.locator('.pg-hists').evaluate((el) => el.clientWidth);
      if (room >= 2 * 230 + 14) assert.ok(Math.abs(boxes[0].top - boxes[1].top) < 1 && boxes[1].left > boxes[0].right - 1, 'side by side');
      else assert.ok(boxes[1].top >= boxes[0].bottom - 1, 'stacked');
      // Nothing overflows the panel.
      const over = await panel.evaluate((el) => el.scrollWidth - el.clientWidth);
      assert.ok(over <= 0, `the panel overflows by ${over}px`);
      await page.locator('.pg-curve').scrollIntoViewIfNeeded();
      await shot(page, { path: `${ARTIFACTS}spread-${width}x${height}-${colorScheme}.png`, fullPage: false });
      await shot(panel, { path: `${ARTIFACTS}spread-panel-${width}x${height}-${colorScheme}.png` });
    });
  }
}
