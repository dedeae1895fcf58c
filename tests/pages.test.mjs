// Browser tests of issue 4: the tour buttons, the side-by-side view, permalinks (round trip
// and bad parameters) and embedding (the <pglab-sim> element and embed.html). Expected numbers
// come from the native `pglab` command line, or from a second run in another browser page.
//
//   bash scripts/build.sh && node --test --test-concurrency=1 tests/

import assert from 'node:assert/strict';
import { afterEach, describe, test } from 'node:test';

import { fullPageShot, openPage } from './helpers/browser.mjs';
import { cli, fix, num } from './helpers/reference.mjs';
import { ARTIFACTS, browserSuite } from './helpers/suite.mjs';

const suite = browserSuite();

let sessions = [];

afterEach(async () => {
  const open = sessions;
  sessions = [];
  const problems = [];
  for (const s of open) {
    await s.context.close();
    problems.push(...s.problems);
  }
  assert.deepEqual(problems, [], 'console errors, failed requests or requests outside the origin');
});

/**
 * Open `path` in a fresh context and wait for `ready` (a selector); `handle: true` asks the
 * page for its `window.pglab` handle.
 */
async function open(path = '/', { ready = '.pg-grid .pg-cell', handle = false, ...options } = {}) {
  const s = await openPage(suite.browser, suite.server.origin, { viewport: { width: 1280, height: 800 }, ...options }, { handle });
  sessions.push(s);
  await s.page.goto(`${suite.server.origin}${path}`);
  if (ready) await s.page.locator(ready).first().waitFor();
  return s.page;
}

/** Readouts and buttons inside `scope` (a page or a locator; locators pierce shadow roots). */
const readout = (scope, name) => scope.getByLabel(name, { exact: true }).textContent();
const button = (scope, name) => scope.getByRole('button', { name, exact: true });

async function waitFor(fn, what, timeout = 10_000) {
  const t0 = Date.now();
  for (;;) {
    const v = await fn();
    if (v) return v;
    if (Date.now() - t0 > timeout) throw new Error(`timed out waiting for ${what}`);
    await new Promise((r) => setTimeout(r, 25));
  }
}

async function stepTimes(scope, name, n) {
  const start = num(await readout(scope, 'Step count'));
  for (let i = 0; i < n; i++) await button(scope, name).click();
  await waitFor(async () => num(await readout(scope, 'Step count')) === start + n, `step ${start + n}`);
}

describe('the tour', () => {
  test('every "Try it" button is answered, in the article\'s order', async () => {
    const page = await open();
    const buttons = page.locator('.tour button');
    const n = await buttons.count();
    assert.equal(n, 6, 'six tour steps');
    const status = page.locator('.tour-status');
    const preset = page.locator('#simulation').getByLabel('Preset', { exact: true });
    for (let i = 0; i < n; i++) {
      const b = buttons.nth(i);
      const d = await b.evaluate((el) => ({ ...el.dataset }));
      await b.click();
      assert.match(await status.textContent(), /^Done: /, `button ${i + 1} was handled`);
      assert.equal(await b.evaluate((el) => el.closest('.tour-step').getAttribute('aria-current')), 'step');
      if (d.tourCompare) {
        const cmp = page.locator('.cmp');
        await cmp.waitFor();
        const keys = d.tourCompare.split(',');
        await waitFor(async () => (await cmp.locator('.cmp-panel').count()) === keys.length, 'the compare panels');
        for (let j = 0; j < keys.length; j++) {
          assert.equal(await cmp.locator('.cmp-panel').nth(j).getByLabel('Preset', { exact: true }).inputValue(), keys[j]);
        }
        assert.equal(await button(cmp, 'Pause together').count(), 1, 'the compare view plays');
        // Scrolled to the compare section.
        await waitFor(() => page.evaluate(() => Math.abs(document.getElementById('compare').getBoundingClientRect().top) < 40), 'the scroll to the compare view');
        await button(cmp, 'Pause together').click();
        const k = num(await cmp.locator('.cmp-panel').first().getByLabel('Step count', { exact: true }).textContent());
        assert.ok(k > 0, 'the panels stepped while playing together');
        const diff = Number(await cmp.getByLabel('Largest theta difference', { exact: true }).getAttribute('data-value'));
        assert.ok(diff <= 1e-9, `true against compatible: ${diff}`);
        continue;
      }
      if (d.tourPreset) assert.equal(await preset.inputValue(), d.tourPreset);
      if (d.tourCritic) assert.equal(await page.locator('#simulation').getByLabel('Critic', { exact: true }).inputValue(), d.tourCritic);
      if (d.tourBaseline) assert.equal(await page.locator('#simulation').getByLabel('Value baseline', { exact: true }).isChecked(), d.tourBaseline === 'on');
      if (d.tourPlay === 'true') assert.equal(await button(page.locator('#simulation'), 'Pause').count(), 1, `button ${i + 1} plays`);
    }
  });
});

describe('the address fragment', () => {
  for (const hash of ['#%', '#%E0%A4%A']) {
    test(`a malformed fragment (${hash}) still selects a reading level, and the tour works`, async () => {
      const page = await open(`/${hash}`);
      assert.equal(await page.evaluate(() => location.hash), hash, 'the fragment reached the page as written');
      const tabs = page.getByRole('tablist', { name: 'Reading level' });
      await tabs.waitFor({ state: 'attached' });
      assert.equal(await tabs.getByRole('tab', { selected: true }).count(), 1, 'one level selected');
      assert.equal(await page.locator('section.level:not([hidden])').count(), 1, 'one level shown');
      const load = page.locator('.tour button[data-tour-preset="incompatible-critic"]').first();
      await load.click();
      assert.match(await page.locator('.tour-status').textContent(), /^Done: /);
      assert.equal(await page.locator('#simulation').getByLabel('Preset', { exact: true }).inputValue(), 'incompatible-critic');
    });
  }

  test('a fragment naming a heading inside a level selects that level', async () => {
    const page = await open('/');
    const panels = page.locator('section.level');
    const last = await panels.last().getAttribute('id');
    const heading = await panels.last().locator('h3').getAttribute('id');
    await page.evaluate((id) => {
      location.hash = id;
    }, heading);
    await waitFor(async () => !(await panels.last().isHidden()), `#${heading} to show its level`);
    assert.equal(await page.getByRole('tab', { selected: true }).getAttribute('aria-controls'), last);
  });
});

describe('the side-by-side view', () => {
  test('is not built until opened (the first grid does not wait for it)', async () => {
    const page = await open();
    assert.equal(await page.locator('.cmp').count(), 0);
    const loaded = await page.evaluate(() => performance.getEntriesByType('resource').some((r) => r.name.endsWith('/js/compare.js')));
    assert.equal(loaded, false, 'compare.js is loaded lazily');
  });

  test('true gradient against compatible critic, stepped 200 times together: thetas equal to 1e-9', async () => {
    const page = await open('/', { handle: true });
    await button(page, 'Open the side-by-side view').click();
    const cmp = page.locator('.cmp');
    await cmp.locator('.cmp-panel .pg-grid').nth(1).waitFor();
    const panels = cmp.locator('.cmp-panel');
    assert.equal(await panels.count(), 2);
    assert.equal(await panels.nth(0).getByLabel('Preset', { exact: true }).inputValue(), 'true-gradient');
    assert.equal(await panels.nth(1).getByLabel('Preset', { exact: true }).inputValue(), 'compatible-critic');
    const diff = cmp.getByLabel('Largest theta difference', { exact: true });
    await stepTimes(panels.nth(0), 'Step', 0); // sanity: readable
    for (let i = 0; i < 200; i++) await button(cmp, 'Step together').click();
    const ref = cli('--preset', 'true-gradient', '--steps', '201');
    for (let j = 0; j < 2; j++) {
      const p = panels.nth(j);
      assert.equal(await readout(p, 'Step count'), '200', `panel ${j + 1} is at step 200`);
      assert.equal(num(await readout(p, 'Return')), Number(fix(ref[200].return, 4)), `panel ${j + 1} return`);
      assert.equal(await readout(p, 'Alignment'), '1.00');
    }
    const d = Number(await diff.getAttribute('data-value'));
    assert.ok(Number.isFinite(d) && d >= 0 && d <= 1e-9, `largest theta difference ${d}`);
    // The readout agrees with a direct comparison of the two thetas.
    const direct = await page.evaluate(async () => {
      const v = await window.pglab.compare();
      const [a, b] = v.panels.map((p) => p.widget.model.sim.theta());
      return Math.max(...a.map((x, i) => Math.abs(x - b[i])));
    });
    assert.equal(d, direct);

    // A third panel at step 0 is not comparable; Reset all makes it so again.
    await button(cmp, 'Add panel').click();
    await waitFor(async () => (await panels.count()) === 3, 'a third panel');
    assert.equal(await panels.nth(2).getByLabel('Preset', { exact: true }).inputValue(), 'incompatible-critic');
    await waitFor(async () => (await diff.textContent()) === 'not comparable', 'not comparable');
    assert.equal(await diff.getAttribute('data-value'), '');
    await button(cmp, 'Reset all').click();
    assert.equal(await diff.getAttribute('data-value'), '0');
    for (let i = 0; i < 5; i++) await button(cmp, 'Step together').click();
    // The incompatible critic moves differently: now a real gap, between panel 3 and another.
    assert.ok(Number(await diff.getAttribute('data-value')) > 1e-3);
    assert.match(await cmp.locator('.cmp-diff-sub').textContent(), /panels \d and 3 at step 5/);
    // Four at most, two at least.
    await button(cmp, 'Add panel').click();
    await waitFor(async () => (await panels.count()) === 4, 'a fourth panel');
    assert.equal(await button(cmp, 'Add panel').isDisabled(), true);
    await button(cmp, 'Remove panel 3').click();
    await button(cmp, 'Remove panel 3').click();
    await waitFor(async () => (await panels.count()) === 2, 'two panels');
    assert.equal(await button(cmp, 'Remove panel 1').isDisabled(), true);
    // Each panel has its own controls: stepping one alone makes them not comparable.
    await button(panels.nth(0), 'Step').click();
    await waitFor(async () => (await diff.textContent()) === 'not comparable', 'not comparable after a lone step');
    assert.match(await cmp.locator('.cmp-diff-sub').textContent(), /steps 6, 5/);
    // Play together keeps them in lockstep.
    await button(panels.nth(1), 'Step').click();
    await button(cmp, 'Play together').click();
    await waitFor(async () => num(await readout(panels.nth(0), 'Step count')) >= 12, 'playing together');
    await button(cmp, 'Pause together').click();
    await waitFor(async () => (await readout(panels.nth(0), 'Step count')) === (await readout(panels.nth(1), 'Step count')), 'lockstep');
    assert.ok(Number(await diff.getAttribute('data-value')) <= 1e-9);
  });
});

/** The run's numbers that a permalink must reproduce. */
async function runState(page) {
  return page.evaluate(() => {
    const w = window.pglab.widget;
    const v = w.model.sim.snapshot();
    return { step: v.step, ret: v.ret, alignment: v.alignment, critic: v.critic, baseline: v.baseline, seed: v.seed, theta: Array.from(w.model.sim.theta()) };
  });
}

describe('permalinks', () => {
  test('open, step, switch mid-run, copy, reopen: the same state, bit for bit', async () => {
    const page = await open('/', { handle: true, permissions: ['clipboard-read', 'clipboard-write'] });
    const sim = page.locator('#simulation');
    await sim.getByLabel('Preset', { exact: true }).selectOption('reinforce');
    await stepTimes(sim, 'Step', 12);
    await sim.getByLabel('Value baseline', { exact: true }).uncheck();
    await stepTimes(sim, 'Step', 6);
    await button(sim, 'New sample').click();
    await sim.getByLabel('Critic', { exact: true }).selectOption('compatible');
    await stepTimes(sim, 'Step', 5);
    await sim.getByLabel('Critic', { exact: true }).selectOption('sampled');
    await stepTimes(sim, 'Step', 4);
    const before = await runState(page);
    assert.equal(before.step, 27);

    await button(sim, 'Copy link').click();
    await waitFor(async () => (await sim.locator('.pg-copied').textContent()) === 'Link copied', '"Link copied"');
    const link = await page.evaluate(() => navigator.clipboard.readText());
    assert.equal(await button(sim, 'Copy link').getAttribute('data-link'), link);
    const url = new URL(link);
    assert.equal(url.origin + url.pathname, `${suite.server.origin}/`);
    const q = url.searchParams;
    assert.equal(q.get('preset'), 'reinforce');
    assert.equal(q.get('critic'), 'sampled');
    assert.equal(q.get('baseline'), 'on');
    assert.equal(q.get('steps'), '27');
    assert.match(q.get('changes'), new RegExp(`^12:baseline=off;18:seed=${before.seed};18:critic=compatible;23:critic=sampled$`));
    // The address bar follows the state (throttled).
    await waitFor(() => page.evaluate((l) => location.href === l, link), 'the address bar to hold the link');

    const again = await open(url.pathname + url.search, { handle: true });
    await waitFor(async () => (await readout(again, 'Step count')) === '27', 'the replay');
    const after = await runState(again);
    assert.deepEqual(after, before);
    for (const name of ['Step count', 'Return', 'Alignment']) {
      assert.equal(await readout(again.locator('#simulation'), name), await readout(sim, name), name);
    }
    assert.equal(await again.locator('.pg-notice').isHidden(), true, 'a good link shows no notice');
    // Both go on identically.
    await stepTimes(sim, 'Step', 3);
    await stepTimes(again.locator('#simulation'), 'Step', 3);
    assert.deepEqual(await runState(again), await runState(page));
  });

  test('a link rebuilds the state the command line computes', async () => {
    const ref = cli('--preset', 'true-gradient', '--steps', '144');
    const page = await open('/?preset=true-gradient&steps=143');
    assert.equal(await readout(page, 'Step count'), '143');
    assert.equal(num(await readout(page, 'Return')), Number(fix(ref[143].return, 4)));
    assert.equal(await readout(page, 'Alignment'), fix(ref[142].alignment, 2));
    assert.match(await page.getByRole('list', { name: 'Event log' }).textContent(), /Reached optimal/);
    const ref2 = cli('--preset', 'reinforce', '--baseline', 'off', '--alpha', '2.5', '--episodes', '8', '--seed', '99', '--steps', '21');
    const page2 = await open('/?preset=reinforce&baseline=off&alpha=2.5&k=8&seed=99&steps=20');
    assert.equal(num(await readout(page2, 'Return')), Number(fix(ref2[20].return, 4)));
    assert.equal(await readout(page2, 'Alignment'), fix(ref2[19].alignment, 2));
  });

  test('bad or unknown parameters fall back to defaults with a visible notice', async () => {
    const page = await open('/?preset=no-such&alpha=abc&k=0&seed=-4&baseline=maybe&steps=12&colour=red&changes=3:critic=oracle;oops;5:alpha=10;4:k=2;40:seed=1', { handle: true });
    const notice = page.locator('#simulation .pg-notice');
    assert.equal(await notice.isVisible(), true);
    const text = await notice.textContent();
    for (const bit of [
      'ignored preset=no-such',
      'ignored alpha=abc: expected a number greater than 0',
      'ignored k=0',
      'ignored seed=-4',
      'ignored baseline=maybe: expected on or off',
      'ignored colour=red: not a setting this page knows',
      'ignored the change 3:critic=oracle',
      'ignored the change oops',
      'ignored the change 4:k=2: changes must come in step order',
      'ignored the change 40:seed=1: it comes after the last step (12)',
    ]) {
      assert.ok(text.includes(bit), `the notice mentions "${bit}": ${text}`);
    }
    // Defaults for what was wrong, the rest as asked: true-gradient, alpha 20 until step 5, then 10.
    const sim = page.locator('#simulation');
    assert.equal(await sim.getByLabel('Preset', { exact: true }).inputValue(), 'true-gradient');
    assert.equal(await readout(page, 'Step count'), '12');
    assert.equal(await sim.getByLabel('Step size', { exact: true }).inputValue(), '10');
    const ref5 = cli('--preset', 'true-gradient', '--steps', '6');
    const direct = await page.evaluate(() => {
      const { core } = window.pglab.widget.model;
      const a = core.Simulation.fromRecipe({ preset: 'true-gradient', start: { critic: 'true', baseline: true, alpha: 20, episodes: 1, seed: 1 }, changes: [{ step: 5, kind: 'alpha', value: 10 }], steps: 12 });
      const ret = a.snapshot().ret;
      a.free();
      return ret;
    });
    assert.equal(await page.evaluate(() => window.pglab.widget.model.sim.snapshot().ret), direct);
    assert.notEqual(ref5[5].return, direct);
    // The page still works, and Dismiss hides the notice.
    await stepTimes(sim, 'Step', 1);
    await button(notice, 'Dismiss').click();
    assert.equal(await notice.isHidden(), true);
    assert.ok(!/NaN/.test(await sim.locator('.pg-main').textContent()));
  });

  test('an over-long replay is cut short with a notice; the wasm refuses bad recipes clearly', async () => {
    const page = await open('/?preset=true-gradient&steps=250000', { ready: '.pg-notice:not([hidden])', handle: true });
    assert.match(await page.locator('.pg-notice').textContent(), /steps=250000 is more than this page replays at once; it stopped at 100000/);
    assert.equal(await readout(page, 'Step count'), '100\u2009000');
    const errors = await page.evaluate(() => {
      const { core } = window.pglab.widget.model;
      const start = { critic: 'true', baseline: true, alpha: 20, episodes: 1, seed: 1 };
      const cases = {
        notAnObject: 42,
        badPreset: { preset: 'x', start, changes: [], steps: 1 },
        badCritic: { preset: null, start: { ...start, critic: 'oracle' }, changes: [], steps: 1 },
        badAlpha: { preset: null, start: { ...start, alpha: -1 }, changes: [], steps: 1 },
        fractionalSteps: { preset: null, start, changes: [], steps: 1.5 },
        tooManySteps: { preset: null, start, changes: [], steps: 2e6 },
        lateChange: { preset: null, start, changes: [{ step: 9, kind: 'alpha', value: 2 }], steps: 3 },
        unorderedChanges: { preset: null, start, changes: [{ step: 2, kind: 'alpha', value: 2 }, { step: 1, kind: 'alpha', value: 3 }], steps: 3 },
        badKind: { preset: null, start, changes: [{ step: 1, kind: 'gamma', value: 0.5 }], steps: 3 },
        badValue: { preset: null, start, changes: [{ step: 1, kind: 'baseline', value: 3 }], steps: 3 },
      };
      const out = {};
      for (const [k, r] of Object.entries(cases)) {
        try {
          core.Simulation.fromRecipe(r).free();
          out[k] = null;
        } catch (e) {
          out[k] = e.message;
        }
      }
      return out;
    });
    for (const [k, msg] of Object.entries(errors)) assert.match(msg ?? '', /^recipe: .{10,}/, `${k}: ${msg}`);
    assert.match(errors.badPreset, /unknown preset "x"/);
    assert.match(errors.badCritic, /oracle/);
    assert.match(errors.tooManySteps, /steps/);
    assert.match(errors.unorderedChanges, /increasing order/);
    assert.match(errors.badKind, /gamma/);
    // The page's own run is untouched.
    assert.equal(await page.evaluate(() => window.pglab.widget.model.sim.stepCount()), 100000);
  });
});

describe('embedding', () => {
  test('the example page: two <pglab-sim> elements step independently, and an iframe', async () => {
    const page = await open('/examples/', { ready: null });
    const a = page.locator('#demo-incompatible');
    const b = page.locator('#demo-reinforce');
    await a.locator('.pg-grid .pg-cell').first().waitFor();
    await b.locator('.pg-grid .pg-cell').first().waitFor();
    const refA = cli('--preset', 'incompatible-critic', '--steps', '5');
    const refB = cli('--preset', 'reinforce', '--steps', '3');
    assert.equal(num(await readout(a, 'Return')), Number(fix(refA[0].return, 4)));
    await stepTimes(a, 'Step', 4);
    assert.equal(await readout(b, 'Step count'), '0', 'stepping one leaves the other alone');
    assert.equal(await readout(b, 'Alignment'), '\u2014');
    assert.equal(num(await readout(b, 'Return')), Number(fix(refB[0].return, 4)));
    assert.equal(await readout(a, 'Alignment'), fix(refA[3].alignment, 2));
    assert.ok(num(await readout(a, 'Alignment')) < 1);
    assert.equal(num(await readout(a, 'Return')), Number(fix(refA[4].return, 4)));
    await stepTimes(b, 'Step', 2);
    assert.equal(await readout(b, 'Alignment'), fix(refB[1].alignment, 2));
    assert.equal(num(await readout(b, 'Return')), Number(fix(refB[2].return, 4)));
    assert.equal(await readout(a, 'Step count'), '4');
    // Play one; the other stays still.
    await button(b, 'Play').click();
    await waitFor(async () => num(await readout(b, 'Step count')) >= 6, 'the reinforce element to play');
    await button(b, 'Pause').click();
    assert.equal(await readout(a, 'Step count'), '4');
    // The host page's careless button rule does not reach inside.
    assert.equal(await button(a, 'Step').evaluate((el) => getComputedStyle(el).textTransform), 'none');
    assert.equal(await page.evaluate(() => getComputedStyle(document.querySelector('pre')).fontFamily.includes('Comic')), false);
    // One wasm download for the page (the iframe is a page of its own).
    const wasm = await page.evaluate(() => performance.getEntriesByType('resource').filter((r) => r.name.endsWith('.wasm')).length);
    assert.equal(wasm, 1);
    // The iframe shows its own simulation from embed.html.
    const frame = page.frameLocator('#demo-frame');
    await frame.locator('.pg-grid .pg-cell').first().waitFor();
    const refT = cli('--preset', 'true-gradient', '--steps', '3');
    await stepTimes(frame.locator('body'), 'Step', 2);
    assert.equal(num(await readout(frame.locator('body'), 'Return')), Number(fix(refT[2].return, 4)));
    assert.equal(await readout(frame.locator('body'), 'Alignment'), '1.00');
    // Removing an element stops it and frees its handle.
    const freed = await page.evaluate(() => {
      const el = document.getElementById('demo-reinforce');
      const w = el.widget;
      el.remove();
      return { destroyed: w.destroyed, sim: w.model.sim, running: w.animator.running };
    });
    assert.deepEqual(freed, { destroyed: true, sim: null, running: false });
  });

  test('an element made by script, with attributes, and with bad attributes', async () => {
    const page = await open('/examples/', { ready: '#demo-incompatible .pg-grid .pg-cell' });
    const ref = cli('--preset', 'compatible-critic', '--steps', '11');
    await page.evaluate(() => {
      for (const [id, attrs] of [
        ['x-good', { preset: 'compatible-critic', steps: '10', controls: 'full' }],
        ['x-bad', { preset: 'nope', seed: 'abc', baseline: 'maybe' }],
        ['x-link', { link: 'preset=incompatible-critic&steps=3&changes=2:critic=true' }],
      ]) {
        const el = document.createElement('pglab-sim');
        el.id = id;
        for (const [k, v] of Object.entries(attrs)) el.setAttribute(k, v);
        document.querySelector('main').append(el);
      }
    });
    const good = page.locator('#x-good');
    await good.locator('.pg-grid .pg-cell').first().waitFor();
    assert.equal(await readout(good, 'Step count'), '10');
    assert.equal(num(await readout(good, 'Return')), Number(fix(ref[10].return, 4)));
    assert.equal(await good.getByLabel('Critic', { exact: true }).count(), 1, 'controls="full" has the settings');
    const bad = page.locator('#x-bad');
    await bad.locator('.pg-grid .pg-cell').first().waitFor();
    assert.match(await bad.locator('.pg-status').textContent(), /nope/);
    assert.match(await bad.locator('.pg-notice').textContent(), /seed="abc"/);
    assert.match(await bad.locator('.pg-notice').textContent(), /baseline="maybe"/);
    const linked = page.locator('#x-link');
    await linked.locator('.pg-grid .pg-cell').first().waitFor();
    assert.equal(await readout(linked, 'Step count'), '3');
    assert.equal(await readout(linked, 'Alignment'), '1.00', 'the change at step 2 took effect');
    // Changing an attribute rebuilds the element's run.
    await page.evaluate(() => document.getElementById('x-good').setAttribute('steps', '2'));
    await waitFor(async () => (await readout(good, 'Step count')) === '2', 'the element to rebuild');
  });

  test('embed.html reads permalink parameters and reports bad ones', async () => {
    const page = await open('/embed.html?preset=reinforce&controls=minimal&steps=5&alpha=zero');
    const ref = cli('--preset', 'reinforce', '--steps', '6');
    assert.equal(await readout(page, 'Step count'), '5');
    assert.equal(num(await readout(page, 'Return')), Number(fix(ref[5].return, 4)));
    assert.match(await page.locator('.pg-notice').textContent(), /ignored alpha=zero/);
    assert.equal(await page.getByLabel('Critic', { exact: true }).count(), 0, 'minimal controls');
    assert.equal(await page.evaluate(() => 'pglab' in window), false, 'no debugging handle unless asked for');
    const overflow = await page.evaluate(() => document.documentElement.scrollWidth - innerWidth);
    assert.ok(overflow <= 0);
  });
});

describe('screenshots', () => {
  for (const [width, height] of [
    [1280, 800],
    [390, 844],
  ]) {
    test(`the page, the compare view and the examples at ${width}x${height}`, async () => {
      const page = await open('/', { viewport: { width, height }, deviceScaleFactor: 1 });
      await page.locator('#simulation').getByRole('button', { name: 'Step', exact: true }).click();
      await button(page, 'Open the side-by-side view').click();
      const cmp = page.locator('.cmp');
      await cmp.locator('.cmp-panel .pg-grid').nth(1).waitFor();
      for (let i = 0; i < 30; i++) await button(cmp, 'Step together').click();
      const overflow = await page.evaluate(() => document.documentElement.scrollWidth - innerWidth);
      assert.ok(overflow <= 0, `the page scrolls sideways by ${overflow}px`);
      await page.locator('#compare').screenshot({ path: `${ARTIFACTS}compare-${width}x${height}.png` });
      await fullPageShot(page, `${ARTIFACTS}article-${width}x${height}.png`);
      const ex = await open('/examples/', { viewport: { width, height }, ready: '#demo-reinforce .pg-grid .pg-cell' });
      await ex.frameLocator('#demo-frame').locator('.pg-grid .pg-cell').first().waitFor();
      const exOverflow = await ex.evaluate(() => document.documentElement.scrollWidth - innerWidth);
      assert.ok(exOverflow <= 0, `the examples page scrolls sideways by ${exOverflow}px`);
      await fullPageShot(ex, `${ARTIFACTS}examples-${width}x${height}.png`);
    });
  }
});
