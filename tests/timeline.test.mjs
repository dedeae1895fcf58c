// Browser tests of the timeline (issue 8, item 7): the scrub bar and the curve take the page
// back to any step, whose return, alignment, theta and policy are those of the native
// `pglab run --steps k+1`; "Continue from here" (or a step while an earlier step is shown)
// then stepping equals the CLI replaying the link with the later changes dropped; "Undo"
// equals the CLI replaying the link without the last change. Expected numbers come from the
// `pglab` command line (a second build of the core, another process), never from the page.

import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { describe, test } from 'node:test';

import { shot } from './helpers/browser.mjs';
import { button, clickSteps, pageOpener, readout, runState, waitFor } from './helpers/page.mjs';
import { bitDiff, cli, cliLink, fix, flat, num } from './helpers/reference.mjs';
import { replayDone } from './helpers/replay.mjs';
import { ARTIFACTS, browserSuite } from './helpers/suite.mjs';

const AXE = readFileSync(createRequire(import.meta.url).resolve('axe-core/axe.min.js'), 'utf8');
const suite = browserSuite();
const open = pageOpener(suite, { handle: true, replay: true });

/** A REINFORCE run (the generator matters) with edits of each kind, a reset among them. */
const LINK = 'preset=reinforce&steps=100&changes=12:baseline=off;40:alpha=3;60:reset;80:seed=7';

/** Move the scrub bar to clock `k` as a drag does (Playwright cannot `fill` a range). */
async function scrubTo(page, k) {
  await page.getByRole('slider', { name: 'Timeline', exact: true }).evaluate((el, v) => {
    el.value = String(v);
    el.dispatchEvent(new Event('input', { bubbles: true }));
  }, k);
}

/** Click the curve `fraction` of the way along its step axis; the step the cursor goes to. */
async function clickCurve(page, fraction) {
  const hit = page.locator('.pg-curve-svg .pg-hit');
  const box = await hit.boundingBox();
  await hit.click({ position: { x: box.width * fraction, y: box.height / 2 } });
  const k = await waitFor(async () => {
    const v = await page.locator('.pg-cursor').getAttribute('data-step');
    return v ? Number(v) : null;
  }, 'the cursor');
  return { hit, box, k };
}

/** Serious and critical axe violations of the page as it stands (as tests/accessibility.test.mjs audits). */
async function audit(page) {
  await page.evaluate(`${AXE}\n;undefined`);
  return page.evaluate(async () => {
    const r = await globalThis.axe.run(document.querySelector('#simulation'), { resultTypes: ['violations'], preload: { assets: ['media'] } });
    return r.violations
      .filter((v) => v.impact === 'serious' || v.impact === 'critical')
      .map((v) => `${v.id} (${v.impact}): ${v.nodes.slice(0, 3).map((n) => n.target.join(' ')).join(', ')}`);
  });
}

const where = (page) => page.getByLabel('Timeline position', { exact: true }).textContent();
const logText = (page) => page.getByRole('list', { name: 'Event log' }).textContent();

/** The page's state (the step shown) against line `k` of a trace (and `k - 1` for the alignment). */
async function assertShows(page, lines, k, what) {
  const st = await runState(page);
  const line = lines[k];
  assert.equal(st.clock, k, `${what}: the clock shown`);
  assert.ok(Object.is(st.ret, line.return), `${what}: J = ${st.ret}, the CLI says ${line.return}`);
  const align = k === 0 ? null : lines[k - 1].alignment;
  assert.ok(Object.is(st.alignment, align), `${what}: alignment ${st.alignment}, the CLI says ${align}`);
  assert.deepEqual(bitDiff(st.theta, flat(line.theta)), [], `${what}: theta bit for bit`);
  // The readouts, the grid and the inspector show that step too.
  assert.equal(await readout(page, 'Return'), fix(line.return, 4), `${what}: the Return readout`);
  assert.equal(await readout(page, 'Alignment'), align === null ? '\u2014' : fix(align, 2), `${what}: the Alignment readout`);
  const probs = await page.evaluate(() => window.pglab.widget.model.sim.snapshot().cells.map((c) => c.probs));
  const expect = line.policy.map((p, s) => (probs[s].length ? p : []));
  assert.deepEqual(probs, expect, `${what}: the grid's policy`);
  const shown = await page
    .getByLabel('Cell inspector', { exact: true })
    .locator('[data-field="prob"]')
    .evaluateAll((els) => els.map((e) => Number(e.dataset.value)));
  // The inspector shows the start cell (row 4, column 0 of the classic world: state 20).
  assert.deepEqual(shown, line.policy[20], `${what}: the inspector's pi`);
}

describe('the timeline', () => {
  test('going back to step k shows what pglab run --steps k+1 prints for step k', async () => {
    const page = await open('/?preset=reinforce&steps=120');
    const lines = cli('--preset', 'reinforce', '--steps', '121', '--trace');
    assert.equal(await where(page), 'At the latest step, 120');
    assert.ok(await button(page, 'Continue from here').isDisabled(), 'nothing to continue from at the end');
    for (const k of [0, 1, 31, 32, 33, 77, 119]) {
      await scrubTo(page, k);
      await waitFor(async () => (await where(page)) === `Viewing step ${k} of 120`, `viewing step ${k}`);
      await assertShows(page, lines, k, `scrubbed to ${k}`);
    }
    // The run itself did not move: the link and the latest step are the run's.
    const link = await page.evaluate(() => window.pglab.widget.query());
    assert.match(link, /steps=120/);
    await button(page, 'Latest').click();
    await waitFor(async () => (await where(page)) === 'At the latest step, 120', 'back at the end');
    await assertShows(page, lines, 120, 'latest');

    // The arrow keys move a focused scrub bar a step.
    const scrub = page.getByRole('slider', { name: 'Timeline', exact: true });
    await scrub.focus();
    await page.keyboard.press('ArrowLeft');
    await page.keyboard.press('ArrowLeft');
    await waitFor(async () => (await where(page)) === 'Viewing step 118 of 120', 'two steps back by key');
    await assertShows(page, lines, 118, 'two steps back by key');
    await page.keyboard.press('Home');
    await waitFor(async () => (await where(page)) === 'Viewing step 0 of 120', 'Home');
  });

  test('a click on the curve goes back to the step under it, and a drag follows the pointer', async () => {
    const page = await open('/?preset=true-gradient&steps=200');
    const lines = cli('--preset', 'true-gradient', '--steps', '201', '--trace');
    // The step axis runs to a round 200 here: a quarter of the way is about step 50.
    const { hit, box, k } = await clickCurve(page, 1 / 4);
    assert.ok(Math.abs(k - 50) <= 2, `a click a quarter of the way went to step ${k}`);
    assert.equal(await where(page), `Viewing step ${k} of 200`);
    await assertShows(page, lines, k, `clicked to ${k}`);
    // Drag to three quarters.
    await page.mouse.move(box.x + box.width / 4, box.y + box.height / 2);
    await page.mouse.down();
    await page.mouse.move(box.x + (3 * box.width) / 4, box.y + box.height / 2, { steps: 5 });
    await page.mouse.up();
    const k2 = await waitFor(async () => {
      const v = Number(await page.locator('.pg-cursor').getAttribute('data-step'));
      return Math.abs(v - 150) <= 2 ? v : null;
    }, 'the cursor after the drag');
    await waitFor(async () => (await where(page)) === `Viewing step ${k2} of 200`, 'the indicator after the drag');
    await assertShows(page, lines, k2, `dragged to ${k2}`);
  });

  test('after a reset the curve goes on at the run\'s step: the old curve drawn fainter, a click on it goes back there', async () => {
    const page = await open(`/?${LINK}`);
    const g = await page.evaluate(() => {
      const root = document.querySelector('#simulation');
      const xy = (d) => d.split(/[ML]/).filter(Boolean).map((p) => p.trim().split(' ').map(Number));
      const hit = root.querySelector('.pg-curve-svg .pg-hit');
      return {
        old: xy(root.querySelector('.pg-line-old').getAttribute('d')),
        now: xy(root.querySelector('.pg-line').getAttribute('d')),
        reset: Number(root.querySelector('.pg-mark-line.pg-mark-reset').getAttribute('x1')),
        head: Number(root.querySelector('.pg-head').getAttribute('cx')),
        left: Number(hit.getAttribute('x')),
        width: Number(hit.getAttribute('width')),
        titles: [...root.querySelectorAll('.pg-curve-svg .pg-axis-title')].map((t) => t.textContent),
      };
    });
    // The axis runs to step 100 (a round number already): step k is at left + k / 100 of the width.
    const at = (k) => g.left + (k * g.width) / 100;
    assert.ok(g.titles.includes('step of the run (k starts again at each reset)'), `axis titles ${g.titles}`);
    assert.ok(Math.abs(g.old[0][0] - at(0)) < 0.11, 'the old curve starts at step 0');
    assert.ok(Math.abs(g.reset - at(60)) < 0.11, 'the reset is marked at step 60');
    assert.ok(g.old[g.old.length - 1][0] < g.reset, 'the old curve ends before the reset');
    assert.ok(Math.abs(g.now[0][0] - g.reset) < 0.11, 'the new curve begins at the reset');
    assert.ok(Math.abs(g.head - at(100)) < 0.11, 'the head at step 100');
    // The new curve starts from theta = 0 again: at the reset the tip reads the preset's
    // first J, at k = 0, and it is drawn at the height of the old curve's first point.
    const fresh = cli('--preset', 'reinforce', '--steps', '1', '--trace');
    const hit = page.locator('.pg-curve-svg .pg-hit');
    await hit.hover({ position: { x: g.reset - g.left, y: 10 } });
    // (Its alignment is not the preset's: the baseline is off and the step size 3 by then.)
    const tip = await page.locator('#simulation .pg-tip').textContent();
    assert.ok(tip.startsWith(`step 60 (k = 0)  \u00b7  J = ${fix(fresh[0].return, 4)}  \u00b7  alignment`), tip);
    assert.ok(Math.abs(g.now[0][1] - g.old[0][1]) < 0.11, 'the new curve starts at the old one\'s height');
    // A click a quarter of the way, on the old curve, goes to about step 25 of the run.
    const { k } = await clickCurve(page, 1 / 4);
    assert.ok(Math.abs(k - 25) <= 2, `a click a quarter of the way went to step ${k}`);
    assert.equal(await where(page), `Viewing step ${k} of 100`);
    const ref = cliLink(`preset=reinforce&steps=${k}&changes=12:baseline=off`);
    const st = await runState(page);
    assert.equal(st.clock, k);
    assert.deepEqual(bitDiff(st.theta, ref.theta), [], 'theta of that step, bit for bit');
    assert.ok(Object.is(st.ret, ref.ret), `J ${st.ret}, the CLI says ${ref.ret}`);
    // The scrub bar at 70 puts the cursor at step 70 of the same axis.
    await scrubTo(page, 70);
    await waitFor(async () => (await page.locator('.pg-cursor').getAttribute('data-step')) === '70', 'the cursor at 70');
    const cx = Number(await page.locator('.pg-cursor-line').first().getAttribute('x1'));
    assert.ok(Math.abs(cx - at(70)) < 0.11, `the cursor at x ${cx}, step 70 is at ${at(70)}`);
  });

  test('Continue from here drops what came after, and stepping on equals the CLI replaying the truncated link', async () => {
    const page = await open(`/?${LINK}`);
    assert.equal(num(await readout(page, 'Step count')), 40, 'the link replayed: 40 steps since the reset at 60');
    await scrubTo(page, 50);
    await waitFor(async () => (await where(page)) === 'Viewing step 50 of 100', 'viewing step 50');
    await button(page, 'Continue from here').click();
    await waitFor(async () => (await where(page)) === 'At the latest step, 50', 'the run ends at 50');
    assert.match(await logText(page), /Continued from step 50: the 50 later steps and 2 later changes were dropped/);
    assert.ok(await button(page, 'Continue from here').isDisabled());
    // Then 7 steps and a change of the step size, then 5 more.
    await clickSteps(page, 'Step', 7);
    await page.evaluate(() => window.pglab.widget.dispatch({ type: 'set', name: 'alpha', value: 2.5 }));
    await clickSteps(page, 'Step', 5);
    const expected = 'preset=reinforce&steps=62&changes=12:baseline=off;40:alpha=3;57:alpha=2.5';
    const ref = cliLink(expected);
    const st = await runState(page);
    assert.equal(st.clock, 62);
    assert.ok(Object.is(st.ret, ref.ret), `J ${st.ret}, the CLI says ${ref.ret}`);
    assert.deepEqual(bitDiff(st.theta, ref.theta), [], 'theta bit for bit');
    const prev = ref.lines[ref.lines.length - 2];
    assert.ok(Object.is(st.alignment, prev.alignment), `alignment ${st.alignment}, the CLI says ${prev.alignment}`);
    // The run's link is that run's (the CLI replays the page's link to the same state).
    const link = await page.evaluate(() => window.pglab.widget.query());
    assert.deepEqual(bitDiff(cliLink(link).theta, ref.theta), [], "the page's link replays to the same theta");
  });

  test('a step while an earlier step is shown continues from it, and the note says so first', async () => {
    const page = await open(`/?${LINK}`);
    await scrubTo(page, 30);
    await waitFor(async () => (await where(page)) === 'Viewing step 30 of 100', 'viewing step 30');
    const note = await page.locator('.pg-tl-note').textContent();
    assert.match(note, /continue from step 30/);
    assert.match(note, /70 later steps/);
    await button(page, 'Step').click();
    await waitFor(async () => (await where(page)) === 'At the latest step, 31', 'stepped on from 30');
    assert.match(await logText(page), /Continued from step 30: the 70 later steps and 3 later changes were dropped/);
    const ref = cliLink('preset=reinforce&steps=31&changes=12:baseline=off');
    const st = await runState(page);
    assert.deepEqual(bitDiff(st.theta, ref.theta), [], 'theta bit for bit');
    assert.ok(Object.is(st.ret, ref.ret));
  });

  test('Undo takes back the last change: the run equals the CLI replaying the link without it', async () => {
    const page = await open(`/?${LINK}`);
    await button(page, 'Undo').click();
    await replayDone(page);
    await waitFor(async () => /Undo: Episode seed \(at step 80\) reverted/.test(await logText(page)), 'the log says what was undone');
    let ref = cliLink('preset=reinforce&steps=100&changes=12:baseline=off;40:alpha=3;60:reset');
    let st = await runState(page);
    assert.equal(st.clock, 100);
    assert.deepEqual(bitDiff(st.theta, ref.theta), [], 'theta after undoing the seed');
    assert.ok(Object.is(st.ret, ref.ret));
    await button(page, 'Undo').click();
    await replayDone(page);
    await waitFor(async () => /Undo: the reset \(at step 60\) reverted/.test(await logText(page)), 'the reset undone');
    ref = cliLink('preset=reinforce&steps=100&changes=12:baseline=off;40:alpha=3');
    st = await runState(page);
    assert.deepEqual(bitDiff(st.theta, ref.theta), [], 'theta after undoing the reset');
    assert.equal(num(await readout(page, 'Step count')), 100, 'no reset: 100 steps on the curve');
    await button(page, 'Undo').click();
    await replayDone(page);
    await button(page, 'Undo').click();
    await replayDone(page);
    await waitFor(async () => button(page, 'Undo').isDisabled(), 'nothing left to undo');
    ref = cli('--preset', 'reinforce', '--steps', '101', '--trace');
    st = await runState(page);
    assert.deepEqual(bitDiff(st.theta, flat(ref[100].theta)), [], 'theta of the plain preset');
  });

  test('Undo after Continue: theta, J and the link equal to those before Continue', async () => {
    // Issue 22 item 7: undo after Continue reverted the critic switch at step 60 instead, the
    // 100 dropped steps were lost, and the address lost both changes.
    const before = 'preset=incompatible-critic&steps=200&changes=60:critic=compatible;130:alpha=3';
    const page = await open(`/?${before}`);
    const ref = cliLink(before);
    const link = () => page.evaluate(() => window.pglab.widget.query());
    const address = () => page.evaluate(() => location.search.slice(1));
    assert.equal(await link(), before, 'the run\'s link is the one it was opened with');
    await scrubTo(page, 100);
    await waitFor(async () => (await where(page)) === 'Viewing step 100 of 200', 'viewing step 100');
    await button(page, 'Continue from here').click();
    await waitFor(async () => (await where(page)) === 'At the latest step, 100', 'the run ends at 100');
    assert.equal(await link(), 'preset=incompatible-critic&steps=100&changes=60:critic=compatible', 'the link after Continue');
    await waitFor(async () => (await address()) === (await link()), 'the address follows the Continue');
    const logged = await page.getByRole('list', { name: 'Event log' }).locator('li').count();
    await button(page, 'Undo').click();
    await replayDone(page);
    await waitFor(async () => (await where(page)) === 'At the latest step, 200', 'back at step 200');
    // One log line, with what came back.
    assert.match(await logText(page), /Undo: Continue from step 100 reverted: the 100 later steps and 1 later change are back/);
    assert.equal(await page.getByRole('list', { name: 'Event log' }).locator('li').count(), logged + 1, 'one line for the undo');
    const st = await runState(page);
    assert.equal(st.clock, 200);
    assert.deepEqual(bitDiff(st.theta, ref.theta), [], 'theta before Continue (the CLI replaying the link), bit for bit');
    assert.ok(Object.is(st.ret, ref.ret), `J ${st.ret}, the CLI says ${ref.ret}`);
    assert.equal(st.settings.critic, 'compatible', 'the critic switch at 60 is still there');
    assert.equal(st.settings.alpha, 3, 'and the step size from 130');
    assert.equal(await link(), before, 'the link before Continue');
    await waitFor(async () => (await address()) === before, 'the address before Continue');
    // Undo again takes back the step size at 130, as it would have before the Continue.
    await button(page, 'Undo').click();
    await replayDone(page);
    await waitFor(async () => /Undo: Step size \(at step 130\) reverted/.test(await logText(page)), 'the step size undone next');
    const ref2 = cliLink('preset=incompatible-critic&steps=200&changes=60:critic=compatible');
    assert.deepEqual(bitDiff((await runState(page)).theta, ref2.theta), [], 'theta without the step size change');
  });

  test('a long undo replays between frames, with its progress, to what the CLI replays', async () => {
    const page = await open('/?preset=few-features&steps=3000&changes=10:alpha=5');
    // Watch the widget's replay state from before the click.
    await page.evaluate(() => {
      const root = window.pglab.widget.root;
      window.__replays = [];
      new MutationObserver(() => window.__replays.push(root.dataset.replay ?? null)).observe(root, { attributes: true, attributeFilter: ['data-replay'] });
    });
    await button(page, 'Undo').click();
    await replayDone(page);
    await waitFor(async () => /Undo: Step size \(at step 10\) reverted/.test(await logText(page)), 'the log line');
    const states = await page.evaluate(() => window.__replays);
    assert.ok(states.includes('running'), `the undo's replay ran over frames (${states.join(', ')})`);
    const ref = cli('--preset', 'few-features', '--steps', '3001', '--trace');
    const st = await runState(page);
    assert.equal(st.clock, 3000);
    assert.deepEqual(bitDiff(st.theta, flat(ref[3000].theta)), [], 'theta of the run without the change');
    assert.ok(Object.is(st.ret, ref[3000].return));
    assert.ok(await button(page, 'Undo').isDisabled(), 'nothing left to undo');
  });

  test('screenshots with an earlier step shown, wide and narrow, light and dark; no serious axe violation', async () => {
    for (const [w, hgt] of [
      [1280, 800],
      [390, 844],
    ]) {
      for (const scheme of ['light', 'dark']) {
        const page = await open(`/?${LINK}`, { viewport: { width: w, height: hgt }, colorScheme: scheme });
        await scrubTo(page, 70);
        await waitFor(async () => (await where(page)) === 'Viewing step 70 of 100', 'viewing step 70');
        await page.locator('.pg-curve').scrollIntoViewIfNeeded();
        await shot(page, { path: `${ARTIFACTS}timeline-${w}x${hgt}-${scheme}.png` });
        assert.deepEqual(await audit(page), [], `axe at ${w}x${hgt}, ${scheme}`);
        await open.close(page);
      }
    }
  });
});
