// Browser tests of the simulation page (SPEC 7, issue 3): headless Debian Chromium through
// playwright-core, against dist/ served on a free 127.0.0.1 port. Expected numbers come from
// the native `pglab` command line, so the page is checked against a second build of the core.
//
//   node --test --test-concurrency=1 tests/      (scripts/test.sh builds dist/ first)

import assert from 'node:assert/strict';
import { afterEach, describe, test } from 'node:test';

import { fullPageShot, openPage } from './helpers/browser.mjs';
import { cli, fix, num } from './helpers/reference.mjs';
import { ARTIFACTS, browserSuite } from './helpers/suite.mjs';

const TITLES = {
  'true-gradient': 'Follow the true gradient',
  'compatible-critic': 'Swap in a compatible critic',
  'incompatible-critic': 'An incompatible critic biases it',
  reinforce: 'Sampled returns (REINFORCE)',
};

const suite = browserSuite();

let session; // { context, page, problems } of the current test

afterEach(async () => {
  if (!session) return;
  const { problems, context } = session;
  session = null;
  await context.close();
  assert.deepEqual(problems, [], 'console errors, failed requests or requests outside the origin');
});

/** Open the page; `handle: true` asks it for its `window.pglab` handle. */
async function open({ handle = false, ...options } = {}) {
  session = await openPage(suite.browser, suite.server.origin, { viewport: { width: 1280, height: 800 }, ...options }, { handle });
  const { page } = session;
  await page.goto(`${suite.server.origin}/`);
  await page.locator('.pg-grid .pg-cell').first().waitFor();
  return page;
}

const readout = (page, name) => page.getByLabel(name, { exact: true }).textContent();
const button = (page, name) => page.getByRole('button', { name, exact: true });

async function choosePreset(page, name) {
  await page.getByLabel('Preset', { exact: true }).selectOption({ label: TITLES[name] });
  await waitForStep(page, (n) => n === 0);
}

async function steps(page, n) {
  const start = num(await readout(page, 'Step count'));
  for (let i = 0; i < n; i++) await button(page, 'Step').click();
  await waitForStep(page, (k) => k === start + n);
}

async function waitForStep(page, ok, timeout = 10_000) {
  const t0 = Date.now();
  for (;;) {
    const k = num(await readout(page, 'Step count'));
    if (ok(k)) return k;
    if (Date.now() - t0 > timeout) throw new Error(`step count stuck at ${k}`);
    await page.waitForTimeout(25);
  }
}

/** Move a range input the way a person would (Playwright cannot `fill` a range). */
async function setRange(page, name, value) {
  await page.getByLabel(name, { exact: true }).evaluate((el, v) => {
    el.value = String(v);
    el.dispatchEvent(new Event('input', { bubbles: true }));
  }, value);
}

async function logText(page) {
  return page.getByRole('list', { name: 'Event log' }).textContent();
}

describe('the simulation page', () => {
  test('loads with no console error, draws the grid, and names every control', async () => {
    const page = await open();
    assert.equal(await page.locator('#simulation').count(), 1);
    assert.equal(await page.getByRole('group', { name: 'Gridworld' }).count(), 1);
    assert.equal(await page.locator('.pg-grid .pg-cell').count(), 25);
    // Four arrows on each of the 23 live cells; goal and trap carry text, not colour alone.
    assert.equal(await page.locator('.pg-grid .pg-arrow').count(), 23 * 4);
    assert.match(await page.locator('.pg-goal').textContent(), /goal \+1/);
    assert.match(await page.locator('.pg-trap').textContent(), /trap \u22121/);
    for (const name of ['Play', 'Step', 'Reset', 'New sample']) assert.equal(await button(page, name).count(), 1, name);
    assert.equal(await page.getByRole('combobox', { name: 'Preset', exact: true }).count(), 1);
    assert.equal(await page.getByRole('combobox', { name: 'Critic', exact: true }).count(), 1);
    assert.equal(await page.getByRole('checkbox', { name: 'Value baseline', exact: true }).count(), 1);
    assert.equal(await page.getByRole('slider', { name: 'Step size', exact: true }).count(), 1);
    assert.equal(await page.getByRole('slider', { name: 'Speed', exact: true }).count(), 1);
    assert.equal(await page.getByLabel('Cell inspector', { exact: true }).count(), 1);
    assert.equal(await page.getByLabel('Event log', { exact: true }).count(), 1);
    const options = await page.getByLabel('Preset', { exact: true }).locator('option').allTextContents();
    assert.deepEqual(options, Object.values(TITLES));
    // Before any step: J of the uniform policy, no alignment yet, and the load in the log.
    assert.equal(await readout(page, 'Return'), fix(cli('--preset', 'true-gradient', '--steps', '1')[0].return, 4).replace('-', '\u2212'));
    assert.equal(await readout(page, 'Alignment'), '\u2014');
    assert.equal(await readout(page, 'Step count'), '0');
    assert.match(await logText(page), /Loaded \u201cFollow the true gradient\u201d/);
    const mark = await page.evaluate(() => performance.getEntriesByName('pglab:first-grid').length);
    assert.equal(mark, 1);
    // The debugging handle is there only when a test asks for it.
    assert.equal(await page.evaluate(() => 'pglab' in window), false);
  });

  for (const name of Object.keys(TITLES)) {
    test(`${name}: the readouts match the native core, step by step`, async () => {
      const page = await open();
      await choosePreset(page, name);
      const ref = cli('--preset', name, '--steps', '7');
      const seen = [];
      for (let k = 1; k <= 6; k++) {
        await steps(page, 1);
        const a = await readout(page, 'Alignment');
        seen.push(a);
        // After k steps: the alignment of step k-1 and the return J(theta_k).
        assert.equal(a, fix(ref[k - 1].alignment, 2), `alignment after ${k} steps`);
        assert.equal(num(await readout(page, 'Return')), Number(fix(ref[k].return, 4)), `return after ${k} steps`);
      }
      if (name === 'true-gradient' || name === 'compatible-critic') assert.ok(seen.every((a) => a === '1.00'), seen.join());
      if (name === 'incompatible-critic') assert.ok(seen.every((a) => num(a) < 1), seen.join());
      if (name === 'reinforce') assert.ok(new Set(seen).size > 2, `REINFORCE alignment should jitter: ${seen}`);
    });
  }

  test('true-gradient: the return rises and the favoured arrows turn clay', async () => {
    const page = await open();
    const r0 = num(await readout(page, 'Return'));
    await steps(page, 25);
    const r1 = num(await readout(page, 'Return'));
    assert.ok(r1 > r0 + 0.3, `return ${r0} -> ${r1}`);
    assert.ok((await page.locator('.pg-arrow.pg-fav').count()) >= 15);
    assert.ok((await page.locator('.pg-line').getAttribute('d')).length > 50, 'the return curve is drawn');
    // Hover to read a point of the curve.
    await page.locator('.pg-hit').scrollIntoViewIfNeeded();
    const plot = await page.locator('.pg-hit').boundingBox();
    await page.mouse.move(plot.x + plot.width * 0.3, plot.y + plot.height / 2);
    assert.match(await page.locator('.pg-tip').textContent(), /^step \d+ {2}\u00b7 {2}J = \u2212?\d\.\d{4}$/);
    assert.equal(await page.locator('.pg-opt-label').textContent(), 'optimal J* = 0.478');
    // The compatible critic moves identically (Theorem 2).
    await choosePreset(page, 'compatible-critic');
    await steps(page, 25);
    assert.equal(num(await readout(page, 'Return')), r1);
  });

  test('switching the critic while playing changes the alignment and logs it', async () => {
    const page = await open();
    await choosePreset(page, 'incompatible-critic');
    await button(page, 'Play').click();
    const k0 = await waitForStep(page, (k) => k >= 3);
    assert.ok(num(await readout(page, 'Alignment')) < 0.99);
    await page.getByLabel('Critic', { exact: true }).selectOption('compatible');
    assert.equal(await button(page, 'Pause').count(), 1, 'still playing after the switch');
    await waitForStep(page, (k) => k >= k0 + 4);
    await button(page, 'Pause').click();
    assert.equal(await readout(page, 'Alignment'), '1.00');
    assert.match(await logText(page), /critic: incompatible \u2192 compatible/);
  });

  test('a clicked cell shows probabilities that sum to 1, and d and V', async () => {
    const page = await open();
    await steps(page, 10);
    await page.getByRole('button', { name: 'Cell (2, 1)' }).click();
    const inspector = page.getByLabel('Cell inspector', { exact: true });
    assert.match(await inspector.textContent(), /\(2, 1\)/);
    const values = await inspector.locator('[data-field="prob"]').evaluateAll((els) => els.map((e) => Number(e.dataset.value)));
    assert.equal(values.length, 4);
    assert.ok(values.every((p) => p > 0 && p < 1), String(values));
    assert.ok(Math.abs(values.reduce((a, b) => a + b, 0) - 1) < 1e-12, String(values));
    const shown = (await inspector.locator('[data-field="prob"]').allTextContents()).map(num);
    assert.ok(Math.abs(shown.reduce((a, b) => a + b, 0) - 1) <= 0.002, String(shown));
    const adv = await inspector.locator('[data-field="adv"]').evaluateAll((els) => els.map((e) => Number(e.dataset.value)));
    // The advantages average to zero under the policy: sum_a pi(a|s) A(s,a) = 0.
    assert.ok(Math.abs(values.reduce((s, p, a) => s + p * adv[a], 0)) < 1e-12);
    assert.ok(Number.isFinite(num(await inspector.locator('[data-field="d"]').textContent())));
    assert.ok(Number.isFinite(num(await inspector.locator('[data-field="v"]').textContent())));
    // The keyboard reaches the same inspector: arrow keys move, Enter selects.
    await page.getByRole('button', { name: 'Cell (2, 1)' }).focus();
    await page.keyboard.press('ArrowUp');
    await page.keyboard.press('ArrowRight');
    assert.match(await inspector.textContent(), /\(1, 2\)/);
    await page.keyboard.press('ArrowRight');
    assert.match(await inspector.textContent(), /trap/);
  });

  test('"New sample" changes a sampled run; a preset replays identically', async () => {
    const page = await open();
    const run = async () => {
      await steps(page, 8);
      return [await readout(page, 'Return'), await readout(page, 'Alignment')];
    };
    await choosePreset(page, 'reinforce');
    const first = await run();
    await button(page, 'Reset').click();
    await waitForStep(page, (k) => k === 0);
    assert.deepEqual(await run(), first, 'Reset replays the same episodes');
    await choosePreset(page, 'true-gradient');
    await choosePreset(page, 'reinforce');
    assert.deepEqual(await run(), first, 'reloading the preset replays it');
    await button(page, 'Reset').click();
    await button(page, 'New sample').click();
    assert.match(await logText(page), /New sample: seed \d+/);
    const other = await run();
    assert.notDeepEqual(other, first, 'a new sample draws other episodes');
  });

  test('Play and Pause', async () => {
    const page = await open();
    await button(page, 'Play').click();
    assert.equal(await button(page, 'Pause').count(), 1);
    await waitForStep(page, (k) => k >= 5);
    await button(page, 'Pause').click();
    assert.equal(await button(page, 'Play').count(), 1);
    const k = num(await readout(page, 'Step count'));
    await page.waitForTimeout(400);
    assert.equal(num(await readout(page, 'Step count')), k, 'no steps while paused');
    // Full speed still steps and renders (pacing only; the trajectory is the same).
    await setRange(page, 'Speed', 10);
    await button(page, 'Play').click();
    await waitForStep(page, (n) => n >= k + 200);
    await button(page, 'Pause').click();
    assert.match(await logText(page), /Reached optimal/);
  });

  test('the article\'s "Try it" buttons drive the simulation', async (t) => {
    const page = await open();
    const load = page.locator('button[data-tour-preset="incompatible-critic"]').first();
    if ((await load.count()) === 0) {
      t.skip('no article rendered into dist/');
      return;
    }
    await load.click();
    assert.equal(await page.getByLabel('Preset', { exact: true }).inputValue(), 'incompatible-critic');
    assert.equal(await button(page, 'Pause').count(), 1, 'the tour step starts playback');
    const k0 = await waitForStep(page, (k) => k >= 2);
    await page.locator('button[data-tour-critic="compatible"]').first().click();
    await waitForStep(page, (k) => k >= k0 + 3);
    await button(page, 'Pause').click();
    assert.equal(await page.getByLabel('Critic', { exact: true }).inputValue(), 'compatible');
    assert.equal(await readout(page, 'Alignment'), '1.00');
    assert.match(await logText(page), /critic: incompatible \u2192 compatible/);
  });

  test('bad input is refused with a message and the run keeps its last good state', async () => {
    const page = await open({ handle: true });
    await steps(page, 3);
    const result = await page.evaluate(() => {
      const { model } = window.pglab.widget;
      const sim = model.sim;
      const calls = {
        'step(-1)': () => sim.step(-1),
        'step(NaN)': () => sim.step(NaN),
        'step(1.5)': () => sim.step(1.5),
        'step(1e12)': () => sim.step(1e12),
        'setAlpha(NaN)': () => sim.setAlpha(NaN),
        'setAlpha(-1)': () => sim.setAlpha(-1),
        'setEpisodes(0)': () => sim.setEpisodes(0),
        'setCritic(x)': () => sim.setCritic('oracle'),
        'selectCell(9,0)': () => sim.selectCell(9, 0),
        'selectCell(-1,0)': () => sim.selectCell(-1, 0),
        'setSeed(-3)': () => sim.setSeed(-3),
        'snapshot(-1)': () => sim.snapshot(-1),
        'new Simulation(x)': () => new model.core.Simulation('no-such-preset'),
      };
      const errors = {};
      for (const [k, f] of Object.entries(calls)) {
        try {
          f();
          errors[k] = null;
        } catch (e) {
          errors[k] = e instanceof Error ? e.message : String(e);
        }
      }
      const v = sim.snapshot();
      const numbers = [v.ret, v.optimal, v.alignment, ...v.cells.flatMap((c) => [...c.probs, ...c.adv, c.v, c.d])];
      return { errors, step: v.step, finite: numbers.every(Number.isFinite) };
    });
    for (const [k, msg] of Object.entries(result.errors)) assert.ok(msg && msg.length > 10, `${k} should throw a clear error, got ${msg}`);
    assert.match(result.errors['step(-1)'], /whole number/);
    assert.match(result.errors['setCritic(x)'], /oracle/);
    assert.equal(result.step, 3);
    assert.ok(result.finite);
    // The instance still works, and the page's own controls still step it.
    await steps(page, 1);
    assert.equal(await readout(page, 'Step count'), '4');
    // A bad value through the widget shows a message and changes nothing.
    await page.evaluate(() => window.pglab.widget.dispatch({ type: 'alpha', value: Number.NaN }));
    assert.match(await page.locator('.pg-status').textContent(), /alpha/);
    assert.equal(await page.getByLabel('Step size', { exact: true }).inputValue(), '20');
    // The message may quote the bad value; the readouts never show it.
    assert.ok(!/NaN/.test(await page.locator('.pg-main').textContent()));
    assert.ok(!/NaN/.test(await page.getByLabel('Cell inspector', { exact: true }).textContent()));
  });

  for (const [width, height] of [
    [1280, 800],
    [390, 844],
  ]) {
    for (const scheme of ['light', 'dark']) {
      test(`screenshot ${width}x${height} ${scheme}`, async () => {
        const page = await open({ viewport: { width, height }, colorScheme: scheme, deviceScaleFactor: 2 });
        await steps(page, 30);
        await page.getByRole('button', { name: 'Cell (3, 1)' }).click();
        // Nothing may stick out sideways on a phone.
        const overflow = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
        assert.ok(overflow <= 0, `the page scrolls sideways by ${overflow}px`);
        await fullPageShot(page, `${ARTIFACTS}page-${width}x${height}-${scheme}.png`);
        await page.locator('#simulation').screenshot({ path: `${ARTIFACTS}simulation-${width}x${height}-${scheme}.png` });
      });
    }
  }
});
