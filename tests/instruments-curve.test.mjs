// Browser tests of the run's instruments (issue 8, items 3, 6, 8, 9 and 11): the alignment
// history and its downhill count, the return curve's change marks and log axis, the CSV, run
// and image exports, controls that tell the truth, and the keyboard. Expected figures come
// from the native `pglab` command line, never from the page itself.

import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, test } from 'node:test';

import { shot } from './helpers/browser.mjs';
import { button, control, pageOpener, readout, waitFor } from './helpers/page.mjs';
import { cli, num, PGLAB } from './helpers/reference.mjs';
import { ARTIFACTS, browserSuite } from './helpers/suite.mjs';

const suite = browserSuite();
const opener = pageOpener(suite, { replay: true, acceptDownloads: true });

/** The page at `path`, replayed: its simulation. */
const open = async (path = '/', options = {}) => (await opener(path, options)).locator('#simulation');

async function stepTimes(sim, n) {
  const start = num(await readout(sim, 'Step count'));
  for (let i = 0; i < n; i++) await button(sim, 'Step').click();
  await waitFor(async () => num(await readout(sim, 'Step count')) === start + n, `${n} steps`);
}

/** Click a Download button and return the file's text (or bytes with `binary`). */
async function download(sim, name, { binary = false } = {}) {
  const page = sim.page();
  if (!(await button(sim, name).isVisible())) await sim.locator('.pg-saves > summary').click();
  const [file] = await Promise.all([page.waitForEvent('download'), button(sim, name).click()]);
  const bytes = readFileSync(await file.path());
  return { name: file.suggestedFilename(), body: binary ? bytes : bytes.toString('utf8') };
}

function tempFile(name, text) {
  const dir = mkdtempSync(join(tmpdir(), 'pglab-instruments-'));
  const file = join(dir, name);
  writeFileSync(file, text);
  return file;
}

/** The CSV's rows as objects with the line's names: numbers parsed, empty fields null. */
function parseCsv(text) {
  const [head, ...rows] = text.trim().split('\n');
  const keys = head.split(',');
  return rows.map((r) =>
    Object.fromEntries(
      r.split(',').map((v, i) => {
        const k = keys[i];
        if (k === 'critic') return [k, v];
        return [k, v === '' ? null : Number(v)];
      }),
    ),
  );
}

/** The run's link (Copy link puts it on the button), its `changes` as [{step, key, value}]. */
async function linkChanges(sim) {
  await button(sim, 'Copy link').click();
  const link = await sim.locator('.pg-copy').getAttribute('data-link');
  const changes = new URL(link).searchParams.get('changes');
  if (!changes) return [];
  return changes.split(';').map((c) => {
    const [step, kv] = c.split(':');
    const [key, value] = kv.split('=');
    return { step: Number(step), key, value };
  });
}

const logLines = (sim) => sim.getByRole('list', { name: 'Event log' }).locator('li .pg-ev-msg').allTextContents();

describe('exports', () => {
  test('Download CSV and Download run replay through the CLI to the same figures, bit for bit', { timeout: 120_000 }, async () => {
    const sim = await open('/');
    await control(sim, 'Preset').selectOption('reinforce');
    await stepTimes(sim, 9);
    await control(sim, 'Value baseline').uncheck();
    await stepTimes(sim, 6);
    await control(sim, 'Gradient estimate').selectOption('compatible');
    await stepTimes(sim, 4);
    await button(sim, 'Reset').click();
    await control(sim, 'Gradient estimate').selectOption('sampled');
    await stepTimes(sim, 5);

    const run = await download(sim, 'Download run');
    assert.match(run.name, /^pglab-reinforce-step-24\.json$/);
    const recipe = JSON.parse(run.body);
    assert.equal(recipe.steps, 24);
    const file = tempFile('run.json', run.body);
    const lines = execFileSync(PGLAB, ['run', '--recipe', file], { encoding: 'utf8' }).trim().split('\n').map((l) => JSON.parse(l));
    assert.equal(lines.length, 24);

    const csv = await download(sim, 'Download CSV');
    assert.match(csv.name, /\.csv$/);
    const rows = parseCsv(csv.body);
    assert.equal(rows.length, 24, 'one row per step, across the reset');
    for (let i = 0; i < rows.length; i++) {
      for (const k of ['step', 'return', 'alignment', 'grad_norm', 'critic', 'critic_error', 'step_size']) {
        assert.ok(Object.is(rows[i][k], lines[i][k]), `row ${i} ${k}: ${rows[i][k]} against ${lines[i][k]}`);
      }
    }
    assert.equal(rows[19].step, 0, 'the reset restarts the step count');
    assert.ok(rows[16].critic === 'compatible' && rows[16].critic_error !== null && rows[0].critic_error === null);
    // The same text as the command line's CSV of the same file.
    assert.equal(csv.body, execFileSync(PGLAB, ['run', '--recipe', file, '--csv'], { encoding: 'utf8' }));
    // The page's last figures are the replay's: the return after the last step.
    const next = execFileSync(PGLAB, ['run', '--recipe', file, '--steps', '1'], { encoding: 'utf8' }).trim().split('\n').map((l) => JSON.parse(l));
    assert.equal(await readout(sim, 'Return'), next[24].return.toFixed(4).replace('-', '\u2212'));
  });

  test('Download image is a PNG of the grid and the curve at 2x', async () => {
    const sim = await open('/?preset=true-gradient&steps=40');
    const sizes = await sim.evaluate((root) => {
      const r = (sel) => root.querySelector(sel).getBoundingClientRect();
      return { grid: r('.pg-grid'), curve: r('.pg-curve-svg'), strip: r('.pg-strip-svg') };
    });
    const png = await download(sim, 'Download image', { binary: true });
    assert.match(png.name, /\.png$/);
    assert.deepEqual([...png.body.subarray(0, 8)], [137, 80, 78, 71, 13, 10, 26, 10], 'a PNG signature');
    const width = png.body.readUInt32BE(16);
    const height = png.body.readUInt32BE(20);
    assert.ok(width >= 2 * (sizes.grid.width + sizes.curve.width), `width ${width}`);
    assert.ok(height >= 2 * Math.max(sizes.grid.height, sizes.curve.height + sizes.strip.height), `height ${height}`);
    assert.ok(width <= 2 * (sizes.grid.width + sizes.curve.width + 100), `width ${width}`);
  });
});

describe('the curve and the alignment history', () => {
  test('the downhill count equals the steps with alignment < 0 of pglab run; the lamp has no lag', async () => {
    const sim = await open('/?preset=reinforce&baseline=off&steps=300');
    const lines = cli('--preset', 'reinforce', '--baseline', 'off', '--steps', '300');
    const want = lines.filter((l) => l.alignment !== null && l.alignment < 0).length;
    assert.ok(want > 20, `a noisy run has downhill steps: ${want}`);
    const out = control(sim, 'Steps downhill');
    assert.equal(await out.textContent(), `steps downhill: ${want} of 300`);
    // The shaded area exists where the strip goes below zero.
    assert.ok((await sim.locator('.pg-downhill').getAttribute('d')).length > 100);
    // The lamp: its colour is the number's colour, with no transition to lag behind it.
    const lamp = await sim.evaluate(async (root) => {
      const { lampColour } = await import('/js/views/readouts.js');
      const bulb = root.querySelector('.pg-lamp-bulb');
      const text = root.querySelector('[aria-label="Alignment"]').textContent.replace('\u2212', '-');
      return { transition: getComputedStyle(bulb).transitionDuration, colour: getComputedStyle(root.querySelector('.pg-lamp-card')).getPropertyValue('--pg-lamp').trim(), want: lampColour(Number(text)), text };
    });
    assert.equal(lamp.transition, '0s');
    assert.equal(Number(lamp.text), Number(lines[299].alignment.toFixed(2)));
    assert.equal(lamp.colour, lamp.want);
  });

  test("the natural gradient's light is green while it climbs, and says why its cosine is below 1", async () => {
    // pglab run --preset natural-gradient: J climbs from -0.051 to 0.472 by step 60 while the
    // cosine of its step with g* falls to 0.08 (F^-1 g* turns away from g* by design).
    const lines = cli('--preset', 'natural-gradient', '--steps', '60');
    assert.ok(lines[59].return > 0.47 && lines[59].alignment < 0.1, JSON.stringify(lines[59]));
    const sim = await open('/?preset=natural-gradient&steps=60');
    const lamp = await sim.evaluate((root) => ({
      colour: getComputedStyle(root.querySelector('.pg-lamp-card')).getPropertyValue('--pg-lamp').trim(),
      text: root.querySelector('[aria-label="Alignment"]').textContent,
      explain: root.querySelector('.pg-lamp-card .pg-explain').textContent,
    }));
    assert.equal(Number(lamp.text), Number(lines[59].alignment.toFixed(2)));
    const hue = Number(/^hsl\((\d+)/.exec(lamp.colour)?.[1]);
    assert.ok(hue >= 90, `a climbing natural gradient is lit green (hue >= 90), not as a warning: ${lamp.colour}`);
    assert.match(lamp.explain, /by design/);
    // The same cosine from the true gradient's menu entry would be a warning: red-amber.
    const plain = await sim.evaluate(async (root) => (await import('/js/views/readouts.js')).lampColour(0.08, 'true'));
    assert.ok(Number(/^hsl\((\d+)/.exec(plain)[1]) < 30, plain);
  });

  test('change marks sit at the steps of the run description, labelled on hover and focus', async () => {
    const sim = await open('/?preset=reinforce&steps=40&changes=10:baseline=off;20:critic=compatible;25:alpha=8;25:k=3');
    const marks = sim.locator('.pg-mark');
    assert.deepEqual(await marks.evaluateAll((ms) => ms.map((m) => Number(m.dataset.step))), [10, 20, 25]);
    const labels = await marks.evaluateAll((ms) => ms.map((m) => m.getAttribute('aria-label')));
    assert.equal(labels[0], 'Change at step 10: Value baseline \u2192 off');
    assert.equal(labels[1], 'Change at step 20: Gradient estimate \u2192 Compatible critic');
    assert.equal(labels[2], 'Change at step 25: Step size \u2192 8; Episodes \u2192 3');
    await marks.nth(1).focus();
    const tip = sim.locator('.pg-tip');
    assert.equal(await tip.isVisible(), true);
    assert.equal(await tip.textContent(), 'step 20: Gradient estimate \u2192 Compatible critic');
    await marks.nth(0).hover();
    assert.equal(await tip.textContent(), 'step 10: Value baseline \u2192 off');
    // The marks' lines are at the same x as the curve's points of those steps.
    const xs = await sim.evaluate((root) => {
      const d = root.querySelector('.pg-line').getAttribute('d');
      const pts = d.slice(1).split('L').map((p) => p.split(' ').map(Number));
      return { lines: [...root.querySelectorAll('.pg-mark-line')].map((l) => Number(l.getAttribute('x1'))), pts };
    });
    for (const [i, k] of [10, 20, 25].entries()) assert.ok(Math.abs(xs.lines[i] - xs.pts[k][0]) < 0.11, `mark ${k}`);
    // A reset begins a new curve to the right of the old one, on the run's step axis: the
    // old marks stay with the old curve and the reset is marked at step 40, where it came.
    await button(sim, 'Reset').click();
    await stepTimes(sim, 3);
    assert.deepEqual(await marks.evaluateAll((ms) => ms.map((m) => m.getAttribute('aria-label'))), [
      'Change at step 10: Value baseline \u2192 off',
      'Change at step 20: Gradient estimate \u2192 Compatible critic',
      'Change at step 25: Step size \u2192 8; Episodes \u2192 3',
      'Change at step 40: Reset: \u03b8 back to 0',
    ]);
    // A new world begins a new run: its mark and its log line say which.
    await control(sim, 'World').selectOption('corridor');
    await waitFor(async () => (await marks.count()) === 1 && (await marks.first().getAttribute('data-step')) === '0', 'the world mark');
    assert.match(await marks.first().getAttribute('aria-label'), /World: Classic 5 x 5 \u2192 Short corridor/);
    assert.match((await logLines(sim))[0], /^World: Classic 5 x 5 \u2192 Short corridor/);
  });

  test('a run of 3,000 changes: the snapshot carries the latest 120 marks and their count, and the curve draws those', async () => {
    // Step size 5 and 6 in turn, one change at each of steps 1 to 3,000.
    const changes = Array.from({ length: 3000 }, (_, i) => `${i + 1}:alpha=${i % 2 ? 6 : 5}`).join(';');
    const sim = await open(`/?preset=true-gradient&steps=3000&changes=${changes}`, { handle: true });
    const v = await sim.page().evaluate(() => {
      const view = window.pglab.widget.model.view({ cells: false });
      return { n: view.marks.length, total: view.marksTotal, first: view.marks[0], last: view.marks.at(-1) };
    });
    assert.equal(v.total, 3000);
    assert.equal(v.n, 120);
    // The latest 120, oldest first: steps 2,881 to 3,000 (the run's clock is 3,000).
    assert.equal(v.first.clock, 2881);
    assert.equal(v.last.clock, 3000);
    assert.equal(v.last.value, '6');
    const steps = await sim.locator('.pg-mark').evaluateAll((ms) => ms.map((m) => Number(m.dataset.step)));
    assert.deepEqual(steps, Array.from({ length: 120 }, (_, i) => 2881 + i));
  });

  test("shrinking steps: the curve's hover reads alpha_k, the native run's step size at that step", async () => {
    const lines = cli('--preset', 'shrinking-steps', '--steps', '300');
    const sim = await open('/?preset=shrinking-steps&steps=300');
    const hit = sim.locator('.pg-curve-svg .pg-hit');
    const box = await hit.boundingBox();
    for (const at of [0.3, 0.7]) {
      await hit.hover({ position: { x: box.width * at, y: box.height / 2 } });
      const tip = await sim.locator('.pg-tip').textContent();
      const k = num(tip.match(/^step ([\d\u2009]+)/)[1]);
      const alpha = Number(tip.match(/\u03b1_k = ([\d.]+)/)?.[1]);
      assert.ok(k > 0 && k < 300, tip);
      assert.equal(alpha, Number(lines[k].step_size.toFixed(2)), `${tip} vs pglab run's step_size ${lines[k].step_size} at step ${k}`);
    }
    // A constant step size adds nothing to the hover.
    const plain = await open('/?preset=true-gradient&steps=30');
    const h2 = plain.locator('.pg-curve-svg .pg-hit');
    const b2 = await h2.boundingBox();
    await h2.hover({ position: { x: b2.width / 2, y: b2.height / 2 } });
    assert.doesNotMatch(await plain.locator('.pg-tip').textContent(), /\u03b1_k/);
  });

  test('a log step axis keeps the early climb of a 20,000-step run; axis titles and J* are drawn', { timeout: 120_000 }, async () => {
    const sim = await open('/?preset=true-gradient&steps=20000');
    const texts = await sim.locator('.pg-curve-svg .pg-axis-title').allTextContents();
    assert.deepEqual(texts, ['return J(\u03b8)', 'step k']);
    assert.match(await sim.locator('.pg-opt-label').textContent(), /^optimal J\* = 0\.478$/);
    // The step under the pointer a third of the way along the axis: on a linear axis far past
    // the climb (0.99 J* at step 143), on a log axis inside it.
    const stepAtThird = async () => {
      const hit = sim.locator('.pg-curve-svg .pg-hit');
      const box = await hit.boundingBox();
      await hit.hover({ position: { x: box.width / 3, y: box.height / 2 } });
      return num((await sim.locator('.pg-tip').textContent()).match(/^step ([\d\u2009]+)/)[1]);
    };
    const linear = await stepAtThird();
    assert.ok(linear > 5000, `linear: step ${linear} a third of the way`);
    await sim.getByLabel('Log step axis').check();
    assert.equal(await sim.locator('.pg-curve-svg .pg-axis-title').nth(1).textContent(), 'step k (log scale, from 0)');
    const log = await stepAtThird();
    assert.ok(log >= 10 && log < 143, `log: step ${log} a third of the way`);
    // The early steps are there to draw: the core keeps every step below 32.
    const xs = await sim.locator('.pg-line').evaluate((p) => p.getAttribute('d').slice(1).split('L').map((q) => Number(q.split(' ')[0])));
    assert.ok(xs.every((x, i) => i === 0 || x >= xs[i - 1]), 'x never goes back along the path');
    const left = xs.filter((x) => x < xs[0] + (xs[xs.length - 1] - xs[0]) / 3).length;
    assert.ok(left >= 20, `points in the first third on the log axis: ${left}`);
  });
});

describe('controls that tell the truth', () => {
  test('knobs that do nothing are disabled with their reason; New sample only where sampling happens', async () => {
    const sim = await open('/');
    const reason = /Used only when Gradient estimate is \u201cSampled returns \(REINFORCE\)\u201d/;
    for (const name of ['Value baseline', 'Episodes', 'Longest episode']) {
      const c = control(sim, name);
      assert.equal(await c.isDisabled(), true, name);
      const ids = (await c.getAttribute('aria-describedby')).split(' ');
      const text = (await Promise.all(ids.map((id) => sim.locator(`[id="${id}"]`).textContent()))).join(' ');
      assert.match(text, reason, `${name}'s description`);
    }
    assert.equal(await button(sim, 'New sample').count(), 0);
    await control(sim, 'Gradient estimate').selectOption('sampled');
    for (const name of ['Value baseline', 'Episodes', 'Longest episode']) assert.equal(await control(sim, name).isDisabled(), false, name);
    // New sample sits with the seed in More settings.
    await button(sim, 'More settings').click();
    assert.equal(await button(sim, 'New sample').isVisible(), true);
    // The seed in short, its full value on hover; the log has it whole.
    await button(sim, 'New sample').click();
    const seed = sim.locator('.pg-seed');
    const full = await seed.getAttribute('title');
    assert.match(full, /^\d+$/);
    assert.equal(await seed.textContent(), full.length > 6 ? `${full.slice(0, 4)}\u2026` : full);
    assert.match((await logLines(sim))[0], new RegExp(`New sample: seed ${full}$`));
  });

  test('the preset says "(modified)" and the story follows the estimator; Play and Pause keep one width', async () => {
    const sim = await open('/');
    await control(sim, 'Preset').selectOption('reinforce');
    const selected = () => control(sim, 'Preset').locator('option:checked').textContent();
    assert.equal(await selected(), 'Sampled returns (REINFORCE)');
    await control(sim, 'Value baseline').uncheck();
    assert.equal(await selected(), 'Sampled returns (REINFORCE) (modified)');
    await control(sim, 'Value baseline').check();
    assert.equal(await selected(), 'Sampled returns (REINFORCE)');
    const story = sim.locator('.pg-story');
    const before = await story.textContent();
    await control(sim, 'Gradient estimate').selectOption('natural');
    assert.equal(await selected(), 'Sampled returns (REINFORCE) (modified)');
    const after = await story.textContent();
    assert.notEqual(after, before);
    assert.match(after, /natural gradient/);
    assert.match(after, /departs from the preset: Gradient estimate: Natural gradient/);
    const play = sim.locator('.pg-play');
    const w0 = (await play.boundingBox()).width;
    await play.click();
    assert.equal(await play.textContent(), 'Pause');
    const w1 = (await play.boundingBox()).width;
    await play.click();
    assert.equal(w1, w0);
  });

  test('a slider drag and a key-repeat are one change each, in the log and in the link', async () => {
    const sim = await open('/');
    await control(sim, 'Preset').selectOption('few-features');
    await stepTimes(sim, 3);
    const alpha = control(sim, 'Step size');
    const page = sim.page();
    // A drag across a third of the slider while playing: the run goes on under it.
    await button(sim, 'Play').click();
    await alpha.scrollIntoViewIfNeeded();
    const box = await alpha.boundingBox();
    const y = box.y + box.height / 2;
    await page.mouse.move(box.x + box.width * 0.6, y);
    await page.mouse.down();
    for (let i = 1; i <= 12; i++) await page.mouse.move(box.x + box.width * (0.6 + i * 0.025), y);
    await page.mouse.up();
    await button(sim, 'Pause').click();
    const after = Number(await alpha.getAttribute('data-value'));
    let changes = (await linkChanges(sim)).filter((c) => c.key === 'alpha');
    assert.equal(changes.length, 1, `one change for the drag: ${JSON.stringify(changes)}`);
    assert.equal(Number(changes[0].value), after);
    assert.equal(await alpha.getAttribute('aria-valuetext'), String(after));
    let lines = (await logLines(sim)).filter((l) => l.startsWith('Step size:'));
    assert.deepEqual(lines, [`Step size: 20 \u2192 ${after}`]);
    // Held keys: many keydowns, one keyup: one change, logged once, from the value before.
    await stepTimes(sim, 2);
    await alpha.focus();
    for (let i = 0; i < 8; i++) await page.keyboard.down('ArrowLeft');
    await page.keyboard.up('ArrowLeft');
    const held = Number(await alpha.getAttribute('data-value'));
    assert.ok(held < after, `${held} < ${after}`);
    changes = (await linkChanges(sim)).filter((c) => c.key === 'alpha');
    assert.equal(changes.length, 2, JSON.stringify(changes));
    assert.equal(Number(changes[1].value), held);
    lines = (await logLines(sim)).filter((l) => l.startsWith('Step size:'));
    assert.deepEqual(lines, [`Step size: ${after} \u2192 ${held}`, `Step size: 20 \u2192 ${after}`]);
    // Separate presses at one step are one change too (the core coalesces them), one line.
    await page.keyboard.press('ArrowRight');
    await page.keyboard.press('ArrowRight');
    const pressed = Number(await alpha.getAttribute('data-value'));
    changes = (await linkChanges(sim)).filter((c) => c.key === 'alpha');
    assert.equal(changes.length, 2, JSON.stringify(changes));
    assert.equal(Number(changes[1].value), pressed);
    lines = (await logLines(sim)).filter((l) => l.startsWith('Step size:'));
    assert.deepEqual(lines, [`Step size: ${after} \u2192 ${pressed}`, `Step size: 20 \u2192 ${after}`]);
    // The slider spans what a link accepts: 0.1 to 1000.
    await alpha.press('Home');
    assert.equal(await alpha.getAttribute('data-value'), '0.1');
    await alpha.press('End');
    assert.equal(await alpha.getAttribute('data-value'), '1000');
  });
});

describe('the keyboard', () => {
  test('Space plays and pauses, the right arrow steps, R resets, ? lists the keys; never while typing', async () => {
    const sim = await open('/?preset=reinforce');
    const page = sim.page();
    const count = async () => num(await readout(sim, 'Step count'));
    // Outside the simulation the keys do nothing.
    await page.keyboard.press('ArrowRight');
    assert.equal(await count(), 0);
    await sim.locator('.pg-curve').click({ position: { x: 5, y: 5 } });
    await page.keyboard.press('ArrowRight');
    await page.keyboard.press('ArrowRight');
    await waitFor(async () => (await count()) === 2, 'two steps');
    await page.keyboard.press(' ');
    assert.equal(await button(sim, 'Pause').count(), 1, 'Space plays');
    await page.keyboard.press(' ');
    assert.equal(await button(sim, 'Play').count(), 1, 'Space pauses');
    assert.ok((await count()) >= 2);
    await page.keyboard.press('r');
    await waitFor(async () => (await count()) === 0, 'R resets');
    const list = sim.getByRole('complementary', { name: 'Keyboard shortcuts' });
    assert.equal(await list.isVisible(), false);
    await page.keyboard.press('?');
    assert.equal(await list.isVisible(), true);
    assert.match(await list.textContent(), /Space.*Play or pause.*\u2192.*One step.*R.*Reset/);
    await page.keyboard.press('Escape');
    assert.equal(await list.isVisible(), false);
    // Typing in a field: the keys are the field's.
    await stepTimes(sim, 1);
    const cut = control(sim, 'Longest episode');
    await button(sim, 'More settings').click();
    await cut.focus();
    await page.keyboard.type(' r?');
    await page.keyboard.press('ArrowRight');
    assert.equal(await count(), 1);
    assert.equal(await button(sim, 'Play').count(), 1);
    assert.equal(await list.isVisible(), false);
    // A menu keeps its arrows; a button keeps Space (it presses the button: Step).
    await control(sim, 'Gradient estimate').focus();
    await page.keyboard.press('r');
    assert.equal(await count(), 1);
    await button(sim, 'Step').focus();
    await page.keyboard.press(' ');
    await waitFor(async () => (await count()) === 2, 'Space on Step steps');
    assert.equal(await button(sim, 'Play').count(), 1, 'and does not play');
  });
});

describe('no sideways scroll', () => {
  for (const colorScheme of ['light', 'dark']) {
    for (const [width, height] of [
      [1280, 800],
      [390, 844],
    ]) {
      test(`the instruments at ${width}x${height} (${colorScheme})`, async () => {
        const sim = await open('/?preset=reinforce&baseline=off&steps=120&changes=40:critic=compatible;80:critic=sampled;90:alpha=8', { viewport: { width, height }, deviceScaleFactor: 1, colorScheme });
        const overflow = await sim.page().evaluate(() => document.documentElement.scrollWidth - innerWidth);
        assert.ok(overflow <= 0, `the page scrolls sideways by ${overflow}px`);
        await sim.locator('.pg-saves > summary').click();
        await sim.locator('.pg-mark').nth(1).hover();
        await shot(sim, { path: `${ARTIFACTS}instruments-${width}x${height}-${colorScheme}.png` });
      });
    }
  }
});
