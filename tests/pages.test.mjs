// Browser tests of issues 4 and 7: the tour buttons, the side-by-side view, permalinks (round
// trip, bad parameters, replays through resets and run-level changes) and embedding (the
// <pglab-sim> element and embed.html). Expected numbers come from the native `pglab` command
// line (which reads the same links and run descriptions), or from a second browser page.
//
//   bash scripts/build.sh && node --test --test-concurrency=1 tests/

import assert from 'node:assert/strict';
import { describe, test } from 'node:test';

import { fullPageShot, shot } from './helpers/browser.mjs';
import { addElements, button, clickSteps, pageOpener, readout, runState, waitFor } from './helpers/page.mjs';
import { bitDiff, cli, cliLink, cliRecipe, fix, num } from './helpers/reference.mjs';
import { replayDone } from './helpers/replay.mjs';
import { ARTIFACTS, browserSuite } from './helpers/suite.mjs';

const suite = browserSuite();
// A link replays between frames (a short one before the first frame): open waits for its end.
const open = pageOpener(suite, { replay: true });

describe('the tour', () => {
  test('every "Try it" button is answered, in the article\'s order', async () => {
    // Played 8 times faster than the steps' speeds (state.js's PACE): it pauses where it would.
    const page = await open('/', { init: () => { window.pglabPace = 8; } });
    const buttons = page.locator('.tour-step button');
    const n = await buttons.count();
    assert.ok(n > 0, 'the tour has steps');
    const status = page.locator('.tour-status');
    const preset = page.locator('#simulation').getByLabel('Preset', { exact: true });
    for (let i = 0; i < n; i++) {
      const b = buttons.nth(i);
      const d = await b.evaluate((el) => ({ ...el.dataset }));
      // One step is shown at a time: the first by its button, each later one by Next.
      if (i === 0) await b.click();
      else await button(page, 'Next').click();
      assert.match(await status.textContent(), /^Done: /, `button ${i + 1} was handled`);
      assert.equal(await b.evaluate((el) => el.closest('.tour-step').getAttribute('aria-current')), 'step');
      if (d.tourCompare) {
        // The tour's own side-by-side view, in the lab beside the step: nothing scrolls to it.
        const cmp = page.locator('.lab-compare .cmp');
        await cmp.waitFor();
        const keys = d.tourCompare.split(',');
        await waitFor(async () => (await cmp.locator('.cmp-panel').count()) === keys.length, 'the compare panels');
        for (let j = 0; j < keys.length; j++) {
          assert.equal(await cmp.locator('.cmp-panel').nth(j).getByLabel('Preset', { exact: true }).inputValue(), keys[j]);
        }
        assert.equal(await page.locator('#simulation').isVisible(), false, 'the panels take the simulation\'s place');
        const at = Number(d.tourUntil);
        const steps = async (j) => num(await cmp.locator('.cmp-panel').nth(j).getByLabel('Step count', { exact: true }).textContent());
        await waitFor(async () => (await steps(0)) === at && (await steps(1)) === at, `the panels at step ${at}`, 60_000);
        if (keys.join() === 'true-gradient,compatible-critic') {
          const diff = Number(await cmp.getByLabel('Largest theta difference', { exact: true }).getAttribute('data-value'));
          assert.ok(diff <= 1e-9, `true against compatible: ${diff}`);
        }
        continue;
      }
      assert.equal(await page.locator('#simulation').isVisible(), true, 'the simulation is back for a step of its own');
      if (d.tourPreset) assert.equal(await preset.inputValue(), d.tourPreset);
      if (d.tourCritic) assert.equal(await page.locator('#simulation').getByLabel('Gradient estimate', { exact: true }).inputValue(), d.tourCritic);
      if (d.tourBaseline) assert.equal(await page.locator('#simulation').getByLabel('Value baseline', { exact: true }).isChecked(), d.tourBaseline === 'on');
      if (d.tourSpeed) assert.equal(await page.locator('#simulation').getByLabel('Speed', { exact: true }).inputValue(), d.tourSpeed);
      // It plays, then pauses by itself at the step it names.
      const sim = page.locator('#simulation');
      await waitFor(async () => num(await sim.getByLabel('Step count', { exact: true }).textContent()) === Number(d.tourUntil), `step ${d.tourUntil}`, 60_000);
      await waitFor(async () => (await button(sim, 'Play').count()) === 1, `button ${i + 1} pauses at step ${d.tourUntil}`);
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
      // Step 2 loads the incompatible critic: Next reaches it (one step is shown at a time).
      await button(page, 'Next').click();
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
    await clickSteps(panels.nth(0), 'Step', 0); // sanity: readable
    for (let i = 0; i < 200; i++) await button(cmp, 'Step together').click();
    const ref = cli('--preset', 'true-gradient', '--steps', '201');
    for (let j = 0; j < 2; j++) {
      const p = panels.nth(j);
      assert.equal(await readout(p, 'Step count'), '200', `panel ${j + 1} is at step 200`);
      assert.equal(await readout(p, 'Return'), fix(ref[200].return, 4), `panel ${j + 1} return`);
      assert.equal(await readout(p, 'Alignment'), '1.00');
    }
    const d = Number(await diff.getAttribute('data-value'));
    assert.ok(Number.isFinite(d) && d >= 0 && d <= 1e-9, `largest theta difference ${d}`);
    // The readout agrees with a direct comparison of the two thetas.
    const direct = await page.evaluate(async () => {
      const v = await window.pglab.compare();
      const [a, b] = v.panels.map((p) => p.widget.model.theta());
      return Math.max(...a.map((x, i) => Math.abs(x - b[i])));
    });
    assert.equal(d, direct);
    // The native true-gradient run at step 200 is the panels' theta to the bit.
    const nativeTheta = cli('--preset', 'true-gradient', '--steps', '201', '--trace')[200].theta.flat();
    const panelTheta = await page.evaluate(async () => Array.from((await window.pglab.compare()).panels[0].widget.model.theta()));
    assert.deepEqual(bitDiff(panelTheta, nativeTheta), []);

    // A third panel joins at step 200 (replayed there): the incompatible critic is far off.
    await button(cmp, 'Add panel').click();
    await waitFor(async () => (await panels.count()) === 3, 'a third panel');
    assert.equal(await panels.nth(2).getByLabel('Preset', { exact: true }).inputValue(), 'incompatible-critic');
    await waitFor(async () => (await readout(panels.nth(2), 'Step count')) === '200', 'the third panel at step 200');
    await waitFor(async () => Number(await diff.getAttribute('data-value')) > 1e-3, 'a real gap at step 200');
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
    // Forty parameters against a hundred: no theta difference to read, whatever the steps.
    await panels.nth(1).getByLabel('Preset', { exact: true }).selectOption('few-features');
    await button(cmp, 'Reset all').click();
    await waitFor(async () => (await diff.textContent()) === 'not comparable', 'not comparable at different K');
    assert.equal(await cmp.locator('.cmp-diff-sub').textContent(), 'the panels have 100, 40 parameters');
    // Two runs over the same 40 features compare again: constant against shrinking steps.
    await panels.nth(0).getByLabel('Preset', { exact: true }).selectOption('shrinking-steps');
    await waitFor(async () => (await diff.getAttribute('data-value')) === '0', 'comparable at step 0');
    for (let i = 0; i < 5; i++) await button(cmp, 'Step together').click();
    assert.ok(Number(await diff.getAttribute('data-value')) > 1e-3, 'alpha 40 shrinking against alpha 20 constant');
    assert.match(await cmp.locator('.cmp-diff-sub').textContent(), /^panels 1 and 2 at step 5/);
  });

  test('SARSA beside the gradient on the corridor: each panel is its native run, the learner far below the mix', async () => {
    const page = await open('/');
    await button(page, 'SARSA beside the gradient, on the corridor').click();
    const cmp = page.locator('.cmp');
    await cmp.locator('.cmp-panel .pg-grid').nth(1).waitFor();
    const panels = cmp.locator('.cmp-panel');
    assert.equal(await panels.count(), 2);
    assert.equal(await panels.nth(0).getByLabel('Preset', { exact: true }).inputValue(), 'value-methods');
    assert.equal(await panels.nth(1).getByLabel('Preset', { exact: true }).inputValue(), 'stochastic-optimum');
    for (let i = 0; i < 60; i++) await button(cmp, 'Step together').click();
    const sarsa = cli('--preset', 'value-methods', '--steps', '61');
    const gradient = cli('--preset', 'stochastic-optimum', '--steps', '61');
    assert.equal(await readout(panels.nth(0), 'Return'), fix(sarsa[60].return, 4));
    assert.equal(await readout(panels.nth(1), 'Return'), fix(gradient[60].return, 4));
    assert.equal(await readout(panels.nth(0), 'Alignment'), '\u2014', 'a learner has no gradient to align with');
    // The class optimum is -11.66 (right with 2 - sqrt 2); the learner stays below -80.
    assert.ok(sarsa[60].return < -80 && gradient[60].return > -12.5, `${sarsa[60].return} vs ${gradient[60].return}`);
  });
});

/** Copy the link and return it (and check the button and the address bar hold it too). */
async function copyLink(page, sim) {
  await button(sim, 'Copy link').click();
  await waitFor(async () => (await sim.locator('.pg-copied').textContent()) === 'Link copied', '"Link copied"');
  const link = await page.evaluate(() => navigator.clipboard.readText());
  assert.equal(await button(sim, 'Copy link').getAttribute('data-link'), link);
  // The address bar follows the state (throttled).
  await waitFor(() => page.evaluate((l) => location.href === l, link), 'the address bar to hold the link');
  return link;
}

describe('permalinks', () => {
  test('open, step, switch mid-run, copy, reopen: the same state, bit for bit', async () => {
    const page = await open('/', { handle: true, permissions: ['clipboard-read', 'clipboard-write'] });
    const sim = page.locator('#simulation');
    await sim.getByLabel('Preset', { exact: true }).selectOption('reinforce');
    await clickSteps(sim, 'Step', 12);
    await sim.getByLabel('Value baseline', { exact: true }).uncheck();
    await clickSteps(sim, 'Step', 6);
    await button(sim, 'More settings').click();
    await button(sim, 'New sample').click();
    await button(sim, 'More settings').click();
    await sim.getByLabel('Gradient estimate', { exact: true }).selectOption('compatible');
    await clickSteps(sim, 'Step', 5);
    await sim.getByLabel('Gradient estimate', { exact: true }).selectOption('sampled');
    await clickSteps(sim, 'Step', 4);
    const before = await runState(page);
    assert.equal(before.step, 27);

    const link = await copyLink(page, sim);
    const url = new URL(link);
    assert.equal(url.origin + url.pathname, `${suite.server.origin}/`);
    const q = url.searchParams;
    assert.equal(q.get('preset'), 'reinforce');
    assert.equal(q.get('steps'), '27');
    assert.match(q.get('changes'), new RegExp(`^12:baseline=off;18:seed=${before.settings.seed};18:critic=compatible;23:critic=sampled$`));

    const again = await open(url.pathname + url.search, { handle: true });
    await waitFor(async () => (await readout(again, 'Step count')) === '27', 'the replay');
    const after = await runState(again);
    assert.deepEqual(after, before);
    assert.deepEqual(bitDiff(after.theta, before.theta), []);
    for (const name of ['Step count', 'Return', 'Alignment']) {
      assert.equal(await readout(again.locator('#simulation'), name), await readout(sim, name), name);
    }
    assert.equal(await again.locator('.pg-notice').isHidden(), true, 'a good link shows no notice');
    // The native binary replays the same link to the same bits.
    const native = cliLink(url.search);
    assert.deepEqual(bitDiff(after.theta, native.theta), []);
    assert.ok(Object.is(after.ret, native.ret));
    // Both go on identically.
    await clickSteps(sim, 'Step', 3);
    await clickSteps(again.locator('#simulation'), 'Step', 3);
    assert.deepEqual(await runState(again), await runState(page));
  });

  test('features, critic changes and a reset: a fresh page and the native CLI replay the link bit for bit', async () => {
    const page = await open('/', { handle: true, permissions: ['clipboard-read', 'clipboard-write'] });
    const sim = page.locator('#simulation');
    await clickSteps(sim, 'Step', 2); // dropped: choosing features starts a new run
    await sim.getByLabel('Policy features', { exact: true }).selectOption('rowcol');
    await waitFor(async () => (await readout(sim, 'Step count')) === '0', 'a new run');
    await clickSteps(sim, 'Step', 6);
    await sim.getByLabel('Gradient estimate', { exact: true }).selectOption('compatible');
    await clickSteps(sim, 'Step', 5);
    await button(sim, 'Reset').click();
    await clickSteps(sim, 'Step', 4);
    await sim.getByLabel('Gradient estimate', { exact: true }).selectOption('natural');
    await sim.getByLabel('Step size', { exact: true }).evaluate((el) => {
      // One drag: several positions, then the release; one change in the link.
      for (const v of [60, 70, 80]) {
        el.value = String(v);
        el.dispatchEvent(new Event('input', { bubbles: true }));
      }
      el.dispatchEvent(new Event('change', { bubbles: true }));
    });
    await clickSteps(sim, 'Step', 7);
    const before = await runState(page);
    assert.equal(before.step, 11);
    assert.equal(before.clock, 22);
    assert.equal(before.theta.length, 40);
    assert.equal(before.features, 'rowcol');

    const link = await copyLink(page, sim);
    const q = new URL(link).searchParams;
    assert.equal(q.get('features'), 'rowcol');
    assert.equal(q.get('steps'), '22');
    const changes = q.get('changes').split(';');
    assert.deepEqual(changes.slice(0, 3), ['6:critic=compatible', '11:reset', '15:critic=natural']);
    assert.equal(changes.length, 4, `one alpha change for the whole drag: ${changes}`);
    assert.match(changes[3], /^15:alpha=[\d.]+$/);

    const again = await open(new URL(link).pathname + new URL(link).search, { handle: true });
    await waitFor(async () => (await readout(again, 'Step count')) === '11', 'the replay');
    const after = await runState(again);
    assert.deepEqual(bitDiff(after.theta, before.theta), []);
    assert.deepEqual(after, before);
    assert.equal(await again.getByLabel('Policy features', { exact: true }).inputValue(), 'rowcol');
    assert.equal(await again.getByLabel('Gradient estimate', { exact: true }).inputValue(), 'natural');
    // The native binary, reading the same query with the same codec, ends on the same bits.
    const native = cliLink(new URL(link).search);
    assert.deepEqual(bitDiff(after.theta, native.theta), []);
    assert.ok(Object.is(after.ret, native.ret), `return ${after.ret} vs native ${native.ret}`);
    assert.equal(native.lines.length, 23, 'one line per replayed step, then one');
    assert.ok(after.theta.some((x) => Math.abs(x) > 1e-3), 'a real run: theta has moved');
  });

  test('a link rebuilds the state the command line computes', async () => {
    const ref = cli('--preset', 'true-gradient', '--steps', '144');
    const page = await open('/?preset=true-gradient&steps=143');
    assert.equal(await readout(page, 'Step count'), '143');
    assert.equal(await readout(page, 'Return'), fix(ref[143].return, 4));
    assert.equal(await readout(page, 'Alignment'), fix(ref[142].alignment, 2));
    assert.match(await page.getByRole('list', { name: 'Event log' }).textContent(), /Reached optimal/);
    const ref2 = cli('--preset', 'reinforce', '--baseline', 'off', '--alpha', '2.5', '--episodes', '8', '--seed', '99', '--steps', '21');
    const page2 = await open('/?preset=reinforce&baseline=off&alpha=2.5&k=8&seed=99&steps=20');
    assert.equal(await readout(page2, 'Return'), fix(ref2[20].return, 4));
    assert.equal(await readout(page2, 'Alignment'), fix(ref2[19].alignment, 2));
    // The corridor from its world and features alone (no preset).
    const ref3 = cli('--world', 'corridor', '--features', 'aliased', '--alpha', '0.1', '--steps', '31');
    const page3 = await open('/?world=corridor&features=aliased&alpha=0.1&steps=30');
    assert.equal(await page3.locator('.pg-grid .pg-cell').count(), 4);
    assert.equal(await readout(page3, 'Return'), fix(ref3[30].return, 4));
    assert.equal(await page3.getByLabel('Preset', { exact: true }).inputValue(), '', 'a run of its own');
    // The corridor's recommended run (world=corridor alone would be the defaults): its story.
    assert.match(await page3.locator('.pg-story').textContent(), /best mix of right and left/);
  });

  test('bad or unknown parameters fall back to defaults with a visible notice', async () => {
    const page = await open(
      '/?preset=no-such&alpha=abc&k=0&seed=-4&baseline=maybe&features=pixels&cf=0x10&tau=1e400&steps=12&colour=red&x=%E0%A4%A&changes=3:critic=oracle;oops;5:alpha=10;4:k=2;40:seed=1;6:world=corridor',
      { handle: true },
    );
    const notice = page.locator('#simulation .pg-notice');
    assert.equal(await notice.isVisible(), true);
    const text = await notice.textContent();
    for (const bit of [
      'ignored preset=no-such',
      'ignored alpha=abc: alpha must be a number from 0.1 to 1000',
      'ignored k=0',
      'ignored seed=-4',
      'ignored baseline=maybe: baseline must be on or off',
      'ignored features=pixels',
      'ignored cf=0x10',
      'ignored tau=1e400',
      'ignored colour=red: not a setting of a pglab run',
      'it is not valid percent-encoding',
      'ignored the change 3:critic=oracle',
      'ignored the change oops',
      'ignored the change 4:k=2: changes must come in step order',
      'ignored the change 40:seed=1: it comes after the last step (12)',
      'ignored the change 6:world=corridor',
    ]) {
      assert.ok(text.includes(bit), `the notice mentions "${bit}": ${text}`);
    }
    // Defaults for what was wrong, the rest as asked: alpha 20 until step 5, then 10.
    const sim = page.locator('#simulation');
    assert.equal(await readout(page, 'Step count'), '12');
    assert.equal(await sim.getByLabel('Step size', { exact: true }).getAttribute('aria-valuetext'), '10');
    assert.equal(await sim.getByLabel('Policy features', { exact: true }).inputValue(), 'tabular');
    // The same run from a clean run description (the JSON codec, not the link's) natively.
    const native = cliRecipe('{"changes": [{"step": 5, "alpha": 10}], "steps": 12}');
    const state = await runState(page);
    assert.deepEqual(bitDiff(state.theta, native.theta), []);
    assert.notEqual(cli('--preset', 'true-gradient', '--steps', '13')[12].return, state.ret, 'the change at step 5 mattered');
    // The page still works, and Dismiss hides the notice.
    await clickSteps(sim, 'Step', 1);
    await button(notice, 'Dismiss').click();
    assert.equal(await notice.isHidden(), true);
    for (const part of ['.pg-stage', '.pg-readouts', '.pg-curve', '.pg-inspector']) assert.ok(!/NaN/.test(await sim.locator(part).textContent()), part);
  });

  test('an over-long replay is cut short with a notice; the wasm refuses bad run descriptions clearly', async () => {
    const page = await open('/?preset=true-gradient&steps=250000', { ready: '.pg-notice:not([hidden])', handle: true });
    assert.match(await page.locator('.pg-notice').textContent(), /steps=250000 is more than this page replays at once; it stopped at 100000/);
    await replayDone(page);
    assert.equal(await readout(page, 'Step count'), '100\u2009000');
    const errors = await page.evaluate(async () => {
      const raw = await import('/pkg/pglab_wasm.js');
      // The raw glue by its address: a module of its own (the page's is bundled into the facade).
      await raw.default({ module_or_path: '/pkg/pglab_wasm_bg.wasm' });
      const cases = {
        notText: 42,
        notJson: '{"preset":',
        notAnObject: '[1]',
        badPreset: '{"preset": "x"}',
        badCritic: '{"start": {"critic": "oracle"}}',
        badAlpha: '{"start": {"alpha": -1}}',
        fractionalSteps: '{"steps": 1.5}',
        tooManySteps: '{"steps": 2000000}',
        lateChange: '{"changes": [{"step": 9, "alpha": 2}], "steps": 3}',
        unorderedChanges: '{"changes": [{"step": 2, "alpha": 2}, {"step": 1, "alpha": 3}], "steps": 3}',
        badKind: '{"changes": [{"step": 1, "gamma": 0.5}], "steps": 3}',
        badValue: '{"changes": [{"step": 1, "baseline": 3}], "steps": 3}',
        badWorld: '{"world": {"rows": 0, "cols": 4}}',
        badFeatures: '{"features": "pixels"}',
        unknownKey: '{"colour": "red"}',
      };
      const out = {};
      for (const [k, r] of Object.entries(cases)) {
        try {
          raw.Simulation.fromRecipe(r).free();
          out[k] = null;
        } catch (e) {
          out[k] = e.message;
        }
      }
      return out;
    });
    for (const [k, msg] of Object.entries(errors)) assert.ok(msg && msg.length > 15, `${k}: ${msg}`);
    assert.match(errors.badPreset, /unknown preset 'x'/);
    assert.match(errors.badCritic, /start\.critic.*oracle/);
    assert.match(errors.tooManySteps, /steps/);
    assert.match(errors.unorderedChanges, /increasing order/);
    assert.match(errors.badKind, /gamma/);
    assert.match(errors.badWorld, /world/);
    assert.match(errors.badFeatures, /pixels/);
    assert.match(errors.unknownKey, /colour/);
    // The page's own run is untouched.
    assert.equal(await page.evaluate(() => window.pglab.widget.model.stepCount), 100000);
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
    assert.equal(await readout(a, 'Return'), fix(refA[0].return, 4));
    await clickSteps(a, 'Step', 4);
    assert.equal(await readout(b, 'Step count'), '0', 'stepping one leaves the other alone');
    assert.equal(await readout(b, 'Alignment'), '\u2014');
    assert.equal(await readout(b, 'Return'), fix(refB[0].return, 4));
    assert.equal(await readout(a, 'Alignment'), fix(refA[3].alignment, 2));
    assert.ok(num(await readout(a, 'Alignment')) < 1);
    assert.equal(await readout(a, 'Return'), fix(refA[4].return, 4));
    await clickSteps(b, 'Step', 2);
    assert.equal(await readout(b, 'Alignment'), fix(refB[1].alignment, 2));
    assert.equal(await readout(b, 'Return'), fix(refB[2].return, 4));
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
    await clickSteps(frame.locator('body'), 'Step', 2);
    assert.equal(await readout(frame.locator('body'), 'Return'), fix(refT[2].return, 4));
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

  test('an element made by script: attributes go through the link codec, bad ones are named', async () => {
    const page = await open('/examples/', { ready: '#demo-incompatible .pg-grid .pg-cell' });
    const ref = cli('--preset', 'compatible-critic', '--steps', '11');
    const refCorridor = cli('--preset', 'stochastic-optimum', '--features', 'rowcol', '--critic', 'compatible', '--steps', '9');
    await addElements(page, [
      ['x-good', { preset: 'compatible-critic', steps: '10', controls: 'full' }],
      ['x-bad', { preset: 'nope', seed: '0x10', baseline: 'maybe', episodes: 'abc', alpha: '1e999' }],
      ['x-big', { seed: '9007199254740993', steps: '123456' }],
      ['x-world', { world: 'corridor', features: 'rowcol', critic: 'compatible', alpha: '0.1', steps: '8', preset: 'stochastic-optimum' }],
      ['x-link', { link: 'preset=incompatible-critic&steps=3&changes=2:critic=true', critic: 'sampled' }],
    ]);
    const good = page.locator('#x-good');
    await good.locator('.pg-grid .pg-cell').first().waitFor();
    await replayDone(good);
    assert.equal(await readout(good, 'Step count'), '10');
    assert.equal(await readout(good, 'Return'), fix(ref[10].return, 4));
    assert.equal(await good.getByLabel('Gradient estimate', { exact: true }).count(), 1, 'controls="full" has the settings');
    const bad = page.locator('#x-bad');
    await bad.locator('.pg-grid .pg-cell').first().waitFor();
    const badText = await bad.locator('.pg-notice').textContent();
    for (const bit of ["ignored preset=nope: unknown preset 'nope'", 'ignored seed=0x10', 'ignored baseline=maybe', 'ignored k=abc: episodes must be', 'ignored alpha=1e999']) {
      assert.ok(badText.includes(bit), `the notice mentions "${bit}": ${badText}`);
    }
    assert.match(badText, /^Some of this element\u2019s attributes were not used/);
    // No silent rounding above 2^53, and the page's replay cap.
    const big = page.locator('#x-big');
    await big.locator('.pg-grid .pg-cell').first().waitFor({ timeout: 60_000 });
    const bigText = await big.locator('.pg-notice').textContent();
    assert.ok(bigText.includes('ignored seed=9007199254740993'), bigText);
    assert.ok(bigText.includes('steps=123456 is more than this page replays at once; it stopped at 100000'), bigText);
    await replayDone(big);
    assert.equal(await readout(big, 'Step count'), '100\u2009000');
    const world = page.locator('#x-world');
    await world.locator('.pg-grid .pg-cell').first().waitFor();
    await replayDone(world);
    assert.equal(await world.locator('.pg-grid .pg-cell').count(), 4);
    assert.equal(await readout(world, 'Return'), fix(refCorridor[8].return, 4));
    const linked = page.locator('#x-link');
    await linked.locator('.pg-grid .pg-cell').first().waitFor();
    await replayDone(linked);
    assert.equal(await readout(linked, 'Step count'), '3');
    assert.equal(await readout(linked, 'Alignment'), '1.00', 'the link wins, and its change at step 2 took effect');
    // Changing an attribute rebuilds the element's run; an unrelated one does not.
    await page.evaluate(() => document.getElementById('x-good').setAttribute('steps', '2'));
    await waitFor(async () => (await readout(good, 'Step count')) === '2', 'the element to rebuild');
    await clickSteps(good, 'Step', 1);
    await page.evaluate(() => document.getElementById('x-good').setAttribute('class', 'demo'));
    await page.waitForTimeout(200);
    assert.equal(await readout(good, 'Step count'), '3', 'a class change keeps the run');
    await page.evaluate(() => document.getElementById('x-good').setAttribute('critic', 'natural'));
    await waitFor(async () => (await good.getByLabel('Gradient estimate', { exact: true }).inputValue()) === 'natural', 'a knob attribute to rebuild');
  });

  test('embed.html reads permalink parameters and reports bad ones', async () => {
    const page = await open('/embed.html?preset=reinforce&controls=minimal&steps=5&alpha=zero');
    const ref = cli('--preset', 'reinforce', '--steps', '6');
    assert.equal(await readout(page, 'Step count'), '5');
    assert.equal(await readout(page, 'Return'), fix(ref[5].return, 4));
    const notice = await page.locator('.pg-notice').textContent();
    assert.match(notice, /ignored alpha=zero/);
    assert.doesNotMatch(notice, /controls/, 'the page reads controls itself');
    // Minimal controls: Play, Step, Reset and the Critic menu, no other setting.
    assert.equal(await page.getByLabel('Gradient estimate', { exact: true }).count(), 1, 'minimal controls keep the Critic menu');
    assert.deepEqual(await page.locator('.pg-settings [data-knob]').evaluateAll((fs) => fs.map((f) => f.dataset.knob)), ['critic']);
    assert.equal(await page.getByLabel('Step size', { exact: true }).count(), 0, 'minimal controls');
    assert.equal(await page.evaluate(() => 'pglab' in window), false, 'no debugging handle unless asked for');
    const overflow = await page.evaluate(() => document.documentElement.scrollWidth - innerWidth);
    assert.ok(overflow <= 0);
    const corridor = await open('/embed.html?preset=stochastic-optimum&controls=full&steps=3');
    assert.equal(await corridor.locator('.pg-grid .pg-cell').count(), 4);
    assert.equal(await corridor.getByLabel('World', { exact: true }).inputValue(), 'corridor');
  });
});

describe('no sideways scroll', () => {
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
      await shot(page.locator('#compare'), { path: `${ARTIFACTS}compare-${width}x${height}.png` });
      await fullPageShot(page, `${ARTIFACTS}article-${width}x${height}.png`);
      const ex = await open('/examples/', { viewport: { width, height }, ready: '#demo-reinforce .pg-grid .pg-cell' });
      await ex.frameLocator('#demo-frame').locator('.pg-grid .pg-cell').first().waitFor();
      const exOverflow = await ex.evaluate(() => document.documentElement.scrollWidth - innerWidth);
      assert.ok(exOverflow <= 0, `the examples page scrolls sideways by ${exOverflow}px`);
      await fullPageShot(ex, `${ARTIFACTS}examples-${width}x${height}.png`);
    });
  }
});
