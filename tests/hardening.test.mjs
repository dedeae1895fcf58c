// Browser tests of issue 12's page side: hostile addresses and a seeded address fuzz, heavy
// links replayed on a work budget (between frames, with progress and Stop, stopping where the
// budget runs out: the run is then exactly that prefix of the link), the page answering a
// click within 1 s while a replay runs, Play paced by the measured cost of a step, and runs
// too long for a link saved as a file that the command line replays to the same theta.
//
//   bash scripts/build.sh && node --test tests/hardening.test.mjs
//   PGLAB_URL_FUZZ_SEED=5 node --test tests/hardening.test.mjs     (another fuzz seed)

import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { describe, test } from 'node:test';

import { shot, SHOTS } from './helpers/browser.mjs';
import { addElements, button, pageOpener, readout, runState, waitFor } from './helpers/page.mjs';
import { bitDiff, cli, cliLink, cliRecipe, flat, num } from './helpers/reference.mjs';
import { replayDone } from './helpers/replay.mjs';
import { ARTIFACTS, browserSuite } from './helpers/suite.mjs';

const suite = browserSuite();
const URL_FUZZ_SEED = Number(process.env.PGLAB_URL_FUZZ_SEED ?? 424_242);
/**
 * Queries mounted as widgets inside one page, and how many of them are also real page loads.
 * The codec itself is fuzzed natively with 400 queries of the same kinds a run
 * (crates/pglab-core/tests/tests/links.rs); here, the page's own path from an address to a
 * running widget.
 */
const URL_FUZZ_QUERIES = 80;
const URL_FUZZ_LOADS = 8;
/**
 * The page must answer a click within this long while a replay runs (issue 12). A frame of
 * a replay takes at most ~8 ms, or one step when a single step costs more (~0.1 s at
 * K = 10000 on this machine): the bound leaves room for a loaded, shared machine.
 */
const CLICK_MS = 1000;
/**
 * A heavy step taken in slices has no frame gap (and no task) near the step's own length; one
 * taken whole has a gap of a full step. Half a step tells the two apart with room for the
 * stalls of a loaded, shared machine: a quarter failed once there (a 450 ms gap, with a 215 ms
 * task of the machine's, against a 1.66 s step).
 */
const SLICE_OF_STEP = 0.5;

const open = pageOpener(suite, { handle: true });

/** The step a stopped replay's message names ("... stopped at step 1 234 ..."). */
function stoppedAt(text) {
  const m = /stopped at step ([\d\u2009]+)/.exec(text);
  assert.ok(m, `the message names the step: ${text}`);
  return num(m[1]);
}

/** A link with its `steps` replaced: the prefix a replay stopped at. */
function prefix(query, steps) {
  const q = new URLSearchParams(query);
  q.set('steps', String(steps));
  return `?${q}`;
}

/**
 * Record, in the page, how long each click waited: from the input event's creation (its
 * timeStamp, when the browser received it) to its handler running on the main thread.
 */
async function recordClickDelays(page) {
  await page.evaluate(() => {
    window.__clickDelays = [];
    document.addEventListener(
      'click',
      (e) => window.__clickDelays.push({ ms: performance.now() - e.timeStamp, on: e.composedPath()[0]?.textContent?.trim() ?? '' }),
      true,
    );
  });
}

/** Click the centre of `locator` as a person would: straight at the screen (no waiting). */
async function clickNow(page, locator) {
  const b = await locator.boundingBox();
  assert.ok(b, 'the button is on screen');
  await page.mouse.click(b.x + b.width / 2, b.y + b.height / 2);
}

describe('hostile addresses', () => {
  test('/?changes=1:constructor=1 starts, steps, and names the change it ignored', async () => {
    const page = await open('/?changes=1:constructor=1');
    const text = await page.locator('#simulation .pg-notice').textContent();
    assert.match(text, /ignored the change 1:constructor=1/);
    await button(page.locator('#simulation'), 'Step').click();
    await waitFor(async () => (await readout(page, 'Step count')) === '1', 'a step');
  });

  test('/#% starts and steps', async () => {
    const page = await open('/#%');
    await button(page.locator('#simulation'), 'Step').click();
    await waitFor(async () => (await readout(page, 'Step count')) === '1', 'a step');
  });

  test('a 1.5 MB address and a 3 MB element link are refused with a notice; the page starts and steps', async () => {
    const long = `preset=reinforce&steps=3&changes=${'1:reset;'.repeat(190_000)}`;
    assert.ok(long.length > 1.5e6);
    const page = await open(`/?${long}`);
    assert.match(await page.locator('#simulation .pg-notice').textContent(), /the link is 1\d{6} characters long; links longer than 1048576 are not read/);
    await button(page.locator('#simulation'), 'Step').click();
    await waitFor(async () => (await readout(page, 'Step count')) === '1', 'a step');
    // Too long for an address (Chromium stops at 2 MB), but not for an attribute.
    const ex = await open('/examples/', { ready: '#demo-incompatible .pg-grid .pg-cell' });
    await ex.evaluate(() => {
      const el = document.createElement('pglab-sim');
      el.id = 'x-huge';
      el.setAttribute('link', `preset=reinforce&steps=3&changes=${'1:alpha=5;'.repeat(300_000)}`);
      document.querySelector('main').append(el);
    });
    const el = ex.locator('#x-huge');
    await el.locator('.pg-grid .pg-cell').first().waitFor();
    assert.match(await el.locator('.pg-notice').textContent(), /the link is 3\d{6} characters long/);
    await button(el, 'Step').click();
    await waitFor(async () => (await readout(el, 'Step count')) === '1', 'the element steps');
  });

  test(`a seeded fuzz of ${URL_FUZZ_QUERIES} addresses (seed ${URL_FUZZ_SEED}): every one starts and steps, and the notice names what was ignored`, { timeout: 300_000 }, async () => {
    const queries = fuzzQueries(URL_FUZZ_SEED, URL_FUZZ_QUERIES);
    const page = await open('/embed.html?controls=minimal');
    // Each query mounted as the page mounts its link (widget.js with the core's codec).
    const results = await page.evaluate(async (list) => {
      const { mountSimulation } = await import('/js/widget.js');
      const out = [];
      for (const { query } of list) {
        const host = document.createElement('div');
        document.body.append(host);
        const r = { query };
        try {
          const w = await mountSimulation(host, { query, controls: 'full' });
          if (w.replaying) w.dispatch({ type: 'stopReplay' });
          r.cells = host.querySelectorAll('.pg-grid .pg-cell').length;
          r.notice = w.notice.hidden ? '' : w.noticeText.textContent;
          const k = w.stepCount;
          w.dispatch({ type: 'step' });
          r.stepped = w.stepCount === k + 1;
          r.status = w.status.hidden ? '' : w.status.textContent;
          w.destroy();
        } catch (e) {
          r.error = e instanceof Error ? `${e.name}: ${e.message}` : String(e);
        }
        host.remove();
        out.push(r);
      }
      return out;
    }, queries);
    const wrong = [];
    for (const [i, r] of results.entries()) {
      const q = queries[i];
      if (r.error) wrong.push(`${q.query}: threw ${r.error}`);
      else if (!(r.cells > 0)) wrong.push(`${q.query}: no grid`);
      else if (!r.stepped) wrong.push(`${q.query}: did not step (${r.status})`);
      for (const bit of q.expect) if (!r.notice?.includes(bit)) wrong.push(`${q.query}: the notice does not name "${bit}": ${r.notice}`);
      if (q.expect.length === 0 && r.notice) wrong.push(`${q.query}: a good link with a notice: ${r.notice}`);
    }
    assert.deepEqual(wrong, []);
    assert.ok(queries.filter((q) => q.expect.length).length > URL_FUZZ_QUERIES / 3, 'most queries carry something to ignore');
    // Some of them as real page loads, on the main page and on embed.html.
    const loads = [];
    for (let i = 0; i < URL_FUZZ_LOADS; i++) {
      const q = queries[Math.floor((i * queries.length) / URL_FUZZ_LOADS)];
      const path = i % 2 ? '/embed.html' : '/';
      const p = await open(`${path}?${q.query}`, { handle: false });
      await replayDone(p);
      const scope = path === '/' ? p.locator('#simulation') : p;
      const notice = (await scope.locator('.pg-notice').isVisible()) ? await scope.locator('.pg-notice').textContent() : '';
      for (const bit of q.expect) if (!notice.includes(bit)) loads.push(`${path}?${q.query}: the notice does not name "${bit}"`);
      const k = num(await readout(scope, 'Step count'));
      await button(scope, 'Step').click();
      await waitFor(async () => num(await readout(scope, 'Step count')) === k + 1, `a step on ${path}?${q.query}`);
      assert.deepEqual(await open.close(p), [], `${path}?${q.query}`);
    }
    assert.deepEqual(loads, []);
  });
});

describe('heavy replays', () => {
  const HEAVY = 'preset=reinforce&k=10000&steps=100000';

  test(`?${HEAVY}: stops at once, says where and why; the run is that prefix; Continue runs with Stop answering within 1 s`, { timeout: 180_000 }, async (t) => {
    const page = await open(`/?${HEAVY}`, { ready: '.pg-replay[data-state="stopped"]' });
    const sim = page.locator('#simulation');
    const box = sim.locator('.pg-replay');
    const text = await box.textContent();
    assert.match(text, /The link asks for 100\u2009000 steps at about [\d.]+\s(ms|s) each: about [\d\u2009]+\s(min|h|days) of work, more than the 5\ss a replay may take/);
    const at = stoppedAt(text);
    // A step of K = 10 000 may be dearer than a frame: the first frames may not finish one.
    assert.ok(at >= 0 && at < 100, `stopped early, at step ${at}`);
    assert.equal(num(await readout(sim, 'Step count')), at);
    // Exactly the first `at` steps of the link, as the native binary computes them.
    const state = await runState(page);
    assert.equal(state.clock, at);
    const native = cliLink(prefix(HEAVY, at));
    assert.deepEqual(bitDiff(state.theta, native.theta), []);
    // The other controls are usable again; the replay can go on.
    assert.equal(await button(sim, 'Play').isDisabled(), false);
    await recordClickDelays(page);
    // A control of the measure: a main thread held for 1.5 s shows as a click that waited.
    const spot = await box.locator('.pg-replay-text').boundingBox();
    await page.evaluate(() => {
      setTimeout(() => {
        const until = performance.now() + 1500;
        while (performance.now() < until);
      }, 0);
    });
    await page.mouse.click(spot.x + 4, spot.y + 4);
    await waitFor(() => page.evaluate(() => window.__clickDelays.length === 1), 'the control click');
    const control = await page.evaluate(() => window.__clickDelays[0].ms);
    assert.ok(control > CLICK_MS, `the measure sees a blocked thread (${control} ms)`);

    await button(box, 'Continue replay').click();
    await waitFor(async () => (await box.getAttribute('data-state')) === 'running', 'the replay to run');
    assert.equal(await button(sim, 'Play').isDisabled(), true, 'other controls are disabled while replaying');
    assert.equal(await button(sim, 'Step').isDisabled(), true);
    const running = await sim.locator('.pg-replay-text').textContent();
    assert.match(running, /^Replaying step [\d\u2009]+ of 100\u2009000(, episode [\d\u2009]+ of 10\u2009000)?$/);
    await page.waitForTimeout(1500);
    const before = await runState(page);
    assert.ok(before.clock > at, 'the replay goes on between frames');
    // Dismissing the link's notices is not possible here (none); the Stop button answers.
    await clickNow(page, button(box, 'Stop'));
    await waitFor(async () => (await box.getAttribute('data-state')) === 'stopped', 'Stop to stop the replay');
    const stop = (await page.evaluate(() => window.__clickDelays)).filter((d) => d.on === 'Stop');
    assert.equal(stop.length, 1);
    assert.ok(stop[0].ms < CLICK_MS, `Stop answered after ${stop[0].ms} ms`);
    t.diagnostic(`stopped at once at step ${at}; the control click waited ${Math.round(control)} ms; Stop answered after ${Math.round(stop[0].ms)} ms`);
    const stopped = await box.textContent();
    assert.match(stopped, /The replay stopped at step [\d\u2009]+ of 100\u2009000; this run is the first [\d\u2009]+ steps of the link/);
    const at2 = stoppedAt(stopped);
    const after = await runState(page);
    assert.equal(after.clock, at2);
    assert.deepEqual(bitDiff(after.theta, cliLink(prefix(HEAVY, at2)).theta), []);
    // Stepping goes on from there (the replay is over); Dismiss hides the box.
    await button(box, 'Dismiss').click();
    assert.equal(await box.isHidden(), true);
  });

  test('a replay whose steps grow dear midway stops after 5 s of measured work, and is that prefix', { timeout: 180_000 }, async (t) => {
    // Exact true-gradient steps at first (a few microseconds each, so the first frame's estimate
    // of all 20 000 is well under the budget even on a machine ten times slower), then sampled
    // returns with K = 10 000 episodes a step from step 3000 (milliseconds each): the measured
    // budget, not the estimate, stops it.
    const link = 'preset=reinforce&critic=true&steps=20000&changes=3000:critic=sampled;3000:k=10000';
    const page = await open(`/embed.html?${link}`, { ready: '.pg-replay[data-state]' });
    const box = page.locator('.pg-replay');
    await waitFor(async () => (await box.getAttribute('data-state')) === 'stopped', 'the budget to stop the replay', 60_000);
    const text = await box.textContent();
    assert.match(text, /The replay stopped at step [\d\u2009]+ of 20\u2009000 after [56]\ss of work; this run is the first [\d\u2009]+ steps of the link\. The rest would take about/);
    const at = stoppedAt(text);
    assert.ok(at > 3000 && at < 20_000, `stopped after the change, at ${at}`);
    t.diagnostic(`stopped by the budget at step ${at}`);
    const state = await runState(page);
    assert.equal(state.clock, at);
    assert.deepEqual(bitDiff(state.theta, cliLink(prefix(link, at)).theta), []);
  });

  test('a link whose steps grow dear after cheap ones (issue 28 item 3), loaded 3 times: no task over 250 ms, Stop answered within 100 ms, and the run is that prefix', { timeout: 180_000 }, async (t) => {
    // 20 cheap steps of one episode (the module's code warm), then K = 1000 and alpha 1000:
    // the first such step samples 1000 episodes of about two moves (a millisecond), and the
    // policy then stays put for thousands of moves, so each later step samples up to
    // 1000 x 10 000 transitions (0.3 s or more). Steps taken whole after the cheap one froze
    // the page 0.8-3.2 s (the issue's link, without the warm steps, in 7 of 11 loads).
    const world = '{"rows":1,"cols":3,"start":[0,1],"gamma":0.99,"step_reward":0,"terminals":[{"at":[0,0],"reward":-1,"name":"a"},{"at":[0,2],"reward":-1,"name":"b"}],"walls":[],"swapped":[]}';
    const link = `world=${encodeURIComponent(world)}&critic=sampled&k=1&h=10000&alpha=1&steps=200&changes=20:k=1000;20:alpha=1000`;
    // Every task of the page's life is watched, from before its first script.
    const init = () => {
      window.__longTasks = [];
      new PerformanceObserver((list) => window.__longTasks.push(...list.getEntries().map((e) => e.duration))).observe({ type: 'longtask' });
    };
    const seen = [];
    for (let load = 0; load < 3; load++) {
      const page = await open(`/embed.html?${link}`, { ready: '.pg-replay[data-state]', init });
      const box = page.locator('.pg-replay');
      await recordClickDelays(page);
      await page.waitForTimeout(2500);
      assert.equal(await box.getAttribute('data-state'), 'running', 'the replay is still under way');
      await clickNow(page, button(box, 'Stop'));
      await waitFor(async () => (await box.getAttribute('data-state')) === 'stopped', 'Stop to stop the replay');
      const { longTasks, stop } = await page.evaluate(() => ({ longTasks: window.__longTasks.slice(), stop: window.__clickDelays.filter((d) => d.on === 'Stop').map((d) => d.ms) }));
      const at = stoppedAt(await box.textContent());
      const longest = Math.max(0, ...longTasks);
      seen.push(`load ${load + 1}: stopped at step ${at}; long tasks ${longTasks.map((x) => x.toFixed(0)).join(', ') || 'none'}; Stop waited ${stop.map((x) => x.toFixed(0)).join(', ')} ms`);
      assert.ok(longest < 250, `load ${load + 1}: the longest task took ${longest.toFixed(0)} ms`);
      assert.equal(stop.length, 1);
      assert.ok(stop[0] < 100, `load ${load + 1}: Stop waited ${stop[0].toFixed(0)} ms`);
      assert.ok(at >= 21, `the replay got past the cheap steps (${at})`);
      const state = await runState(page);
      assert.equal(state.clock, at);
      assert.deepEqual(bitDiff(state.theta, cliLink(prefix(link, at)).theta), [], 'the run is the first steps of the link, as pglab run takes them');
      if (load === 0) {
        // A control of the measure: a task of 400 ms is seen.
        await page.evaluate(() => setTimeout(() => {
          const until = performance.now() + 400;
          while (performance.now() < until);
        }, 0));
        await waitFor(() => page.evaluate((n) => window.__longTasks.length > n && window.__longTasks[n] >= 400, longTasks.length), 'the control task to be seen');
      }
      await open.close(page);
    }
    t.diagnostic(seen.join('; '));
  });

  test('<pglab-sim steps="1000000"> is capped and replayed on the same budget as a link; so is a heavy element', { timeout: 120_000 }, async () => {
    const page = await open('/examples/', { ready: '#demo-incompatible .pg-grid .pg-cell' });
    await addElements(page, [
      ['x-million', { steps: '1000000' }],
      ['x-heavy', { preset: 'reinforce', episodes: '10000', steps: '100000' }],
    ]);
    const million = page.locator('#x-million');
    await million.locator('.pg-grid .pg-cell').first().waitFor();
    assert.match(await million.locator('.pg-notice').textContent(), /steps=1000000 is more than this page replays at once; it stopped at 100000/);
    await replayDone(million);
    assert.equal(await readout(million, 'Step count'), '100\u2009000');
    const heavy = page.locator('#x-heavy');
    const box = heavy.locator('.pg-replay');
    await waitFor(async () => (await box.getAttribute('data-state')) === 'stopped', 'the heavy element to stop');
    assert.match(await box.textContent(), /^The run this element describes asks for 100\u2009000 steps/);
    const at = stoppedAt(await box.textContent());
    assert.equal(num(await readout(heavy, 'Step count')), at);
  });

  test('Play at K = 10000 spreads each step over frames with a note, and Pause answers within 1 s', { timeout: 120_000 }, async (t) => {
    const page = await open('/embed.html?preset=reinforce&k=10000&controls=full');
    await recordClickDelays(page);
    await page.getByLabel('Speed', { exact: true }).evaluate((el) => {
      el.value = el.max;
      el.dispatchEvent(new Event('input', { bubbles: true }));
    });
    await button(page, 'Play').click();
    const pace = page.locator('.pg-pace');
    await waitFor(async () => /longer than a frame: Play spreads each step over several frames/.test(await pace.textContent()), 'the note');
    const paceNote = await pace.textContent();
    assert.match(paceNote, /^A step takes about [\d.]+\s(ms|s) at these settings/);
    await waitFor(async () => num(await readout(page, 'Step count')) >= 3, 'a few steps');
    await clickNow(page, button(page, 'Pause'));
    await waitFor(async () => (await button(page, 'Play').count()) === 1, 'Pause to pause');
    const delays = await page.evaluate(() => window.__clickDelays);
    const pause = delays.find((d) => d.on === 'Pause');
    assert.ok(pause && pause.ms < CLICK_MS, `Pause answered after ${pause?.ms} ms`);
    t.diagnostic(`${paceNote} Pause answered after ${Math.round(pause.ms)} ms`);
    assert.equal(await pace.textContent(), '', 'the note goes with the pause');
    // Back to cheap settings: Play takes many steps a frame again, with no note.
    await page.getByLabel('Episodes', { exact: true }).evaluate((el) => {
      el.value = '4';
      el.dispatchEvent(new Event('input', { bubbles: true }));
      el.dispatchEvent(new Event('change', { bubbles: true }));
    });
    const k = num(await readout(page, 'Step count'));
    await button(page, 'Play').click();
    await waitFor(async () => num(await readout(page, 'Step count')) > k + 500, 'fast play');
    await button(page, 'Pause').click();
    assert.equal(await pace.textContent(), '');
  });
});

describe('a step dearer than a frame', () => {
  // Every episode runs to the cut: the goal is behind a wall, so a step of K = 1000 episodes
  // simulates 10^7 transitions (seconds in the page). Baseline off, so the returns (-1 a
  // step) give an estimate that depends on every draw.
  const WALLED = { rows: 1, cols: 4, start: [0, 0], gamma: 0.9, step_reward: -1, terminals: [{ at: [0, 3], reward: 1, name: 'goal' }], walls: [[0, 2]], swapped: [] };
  const HEAVY_STEP = `preset=reinforce&world=${encodeURIComponent(JSON.stringify(WALLED))}&baseline=off&k=1000&h=10000`;

  /**
   * theta after `n` steps of the link, natively: theta_{n-1} + alpha_{n-1} g_hat_{n-1} from the
   * trace of step n - 1 (what the core computes; cliLink would take a step more, ~10 s here).
   */
  function nativeAfter(n) {
    const lines = cli('--link', `${HEAVY_STEP}&steps=${n - 1}`, '--steps', '1', '--trace');
    const line = lines[lines.length - 1];
    assert.equal(line.step, n - 1);
    const theta = flat(line.theta);
    const g = flat(line.estimate);
    return theta.map((x, i) => x + line.step_size * g[i]);
  }

  test('one Step is spread over frames (no frame near the step\'s length), a click answers within 1 s, and theta is the native one bit for bit; a step under way drops cleanly', { timeout: 180_000 }, async (t) => {
    const page = await open(`/embed.html?${HEAVY_STEP}&controls=full`);
    await recordClickDelays(page);
    const supported = await page.evaluate(() => {
      const w = window.pglab.widget;
      const rec = (window.__frames = { times: [], long: [], clicks: [], done: null });
      const long = PerformanceObserver.supportedEntryTypes.includes('longtask');
      if (long) new PerformanceObserver((list) => rec.long.push(...list.getEntries().map((e) => ({ start: e.startTime, ms: e.duration })))).observe({ type: 'longtask' });
      document.addEventListener('click', (e) => rec.clicks.push(e.timeStamp), true);
      const frame = (now) => {
        rec.times.push(now);
        if (rec.clicks.length && !w.stepping && w.stepCount >= 1) rec.done = now;
        else requestAnimationFrame(frame);
      };
      requestAnimationFrame(frame);
      return long;
    });
    const step = button(page, 'Step');
    await clickNow(page, step);
    const bar = page.locator('.pg-stepping');
    await waitFor(async () => /^Sampling episode [\d\u2009]+ of 1\u2009000/.test((await bar.isVisible()) ? await bar.textContent() : ''), 'the step\'s progress');
    assert.equal(await step.getAttribute('aria-busy'), 'true', 'the Step button says a step is under way');
    assert.equal(num(await readout(page, 'Step count')), 0, 'the run shows the state before the step');
    // A control that keeps the run (the inspector's cell) answers while the step goes on.
    await clickNow(page, page.locator('.pg-grid .pg-cell').nth(1));
    await waitFor(() => page.evaluate(() => window.__clickDelays.length === 2), 'the cell click');
    await waitFor(() => page.evaluate(() => window.__frames.done !== null), 'the step to finish', 120_000);
    const rec = await page.evaluate(() => window.__frames);
    const clicked = await page.evaluate(() => window.__clickDelays);
    assert.ok(clicked[1].ms < CLICK_MS, `the cell click waited ${clicked[1].ms} ms`);
    const [t0] = rec.clicks;
    const stepMs = rec.done - t0;
    const gaps = [];
    for (let i = 1; i < rec.times.length; i++) if (rec.times[i] > t0 && rec.times[i - 1] < rec.done) gaps.push(rec.times[i] - rec.times[i - 1]);
    const maxGap = Math.max(...gaps);
    const longest = Math.max(0, ...rec.long.filter((l) => l.start + l.ms > t0 && l.start < rec.done).map((l) => l.ms));
    t.diagnostic(`one step took ${Math.round(stepMs)} ms over ${gaps.length} frames; longest frame gap ${maxGap.toFixed(1)} ms; longest long task ${supported ? `${Math.round(longest)} ms` : 'not observable'}; the cell click waited ${Math.round(clicked[1].ms)} ms`);
    // Ratios, not timings: a step taken in one go would be one frame (and one task) as long as the step.
    assert.ok(stepMs > 500, `the step is heavy enough to test (${stepMs} ms)`);
    assert.ok(gaps.length >= 10, `the step spans frames (${gaps.length})`);
    assert.ok(maxGap < SLICE_OF_STEP * stepMs, `the longest frame gap ${maxGap} ms against a step of ${stepMs} ms`);
    assert.ok(longest < SLICE_OF_STEP * stepMs, `the longest task ${longest} ms against a step of ${stepMs} ms`);
    assert.equal(num(await readout(page, 'Step count')), 1);
    assert.equal(await bar.isVisible(), false);
    assert.equal(await step.getAttribute('aria-busy'), null);
    const one = await runState(page);
    assert.deepEqual(bitDiff(one.theta, nativeAfter(1)), [], 'theta after one step, sliced over frames, equals the native whole step');
    assert.ok(one.theta.some((x) => x !== 0), 'the step moved theta');

    // A step asked for by a script: a Promise, under way after the call returns; Cancel step
    // drops it (the promise says so, the log too) and the run is exactly as before it.
    const asked = await page.evaluate(() => {
      const w = window.pglab.widget;
      window.__asked = w.dispatch({ type: 'steps', value: 1 });
      return { promise: window.__asked instanceof Promise, steps: w.stepCount, stepping: w.stepping };
    });
    assert.deepEqual(asked, { promise: true, steps: 1, stepping: true });
    await waitFor(async () => (await bar.isVisible()) && (await button(bar, 'Cancel step').isVisible()), 'Cancel step');
    await clickNow(page, button(bar, 'Cancel step'));
    assert.match(await page.evaluate(() => window.__asked), /^1 step was not taken: Cancel step came first$/);
    await waitFor(async () => !(await bar.isVisible()), 'the progress to go');
    assert.match(await page.locator('.pg-log').first().textContent(), /Cancel step dropped the step under way at episode [\d\u2009]+ of 1\u2009000; the run is as it was before it\./);
    const after = await runState(page);
    assert.equal(after.clock, 1);
    assert.deepEqual(bitDiff(after.theta, one.theta), []);
    // The link is the run's: one step, as the CLI replays it.
    assert.match(await page.evaluate(() => window.pglab.widget.query()), /steps=1/);
  });

  /**
   * Runs in the page before its scripts: from the first frame of a running replay to its end,
   * the frame gaps while it runs (a stopped replay does no work), the long tasks, and every
   * progress text seen.
   */
  function recordReplayFrames() {
    const rec = (window.__replay = { gaps: [], long: [], texts: [], start: null, end: null, longtask: false });
    if (PerformanceObserver.supportedEntryTypes.includes('longtask')) {
      rec.longtask = true;
      new PerformanceObserver((list) => rec.long.push(...list.getEntries().map((e) => ({ start: e.startTime, ms: e.duration })))).observe({ type: 'longtask' });
    }
    let prev = null;
    const frame = (now) => {
      const w = window.pglab?.widget;
      if (prev !== null) rec.gaps.push(now - prev);
      prev = w?.replaying ? now : null;
      if (w?.replaying) {
        rec.start ??= now;
        const text = w.root.querySelector('.pg-replay-text').textContent;
        if (rec.texts.at(-1) !== text) rec.texts.push(text);
      }
      if (rec.start !== null && !w.replay) rec.end = now;
      else requestAnimationFrame(frame);
    };
    requestAnimationFrame(frame);
  }

  test('a link of such steps replays in slices too (no frame near a step\'s length), Stop answers within 1 s, and theta is the native one bit for bit', { timeout: 240_000 }, async (t) => {
    const STEPS = 3;
    const page = await open(`/embed.html?${HEAVY_STEP}&steps=${STEPS}&controls=full`, { ready: '.pg-replay[data-state]', init: recordReplayFrames });
    await recordClickDelays(page);
    const box = page.locator('.pg-replay');
    const state = () => box.getAttribute('data-state');
    // Its first frames may say the whole is over the 5 s budget: it stops, and Continue goes on.
    if ((await state()) === 'stopped') {
      assert.match(await box.textContent(), /^The link asks for 3 steps at about [\d.]+\s(ms|s) each/);
      await button(box, 'Continue replay').click();
    }
    // Stop, in the middle of a step: it answers at once, and Continue carries that step on.
    const text = box.locator('.pg-replay-text');
    await waitFor(async () => /^Replaying step 1 of 3, episode [\d\u2009]+ of 1\u2009000$/.test(await text.textContent()), 'the first step under way');
    await clickNow(page, button(box, 'Stop'));
    await waitFor(async () => (await state()) === 'stopped', 'Stop to stop the replay');
    const stop = (await page.evaluate(() => window.__clickDelays)).filter((d) => d.on === 'Stop');
    assert.equal(stop.length, 1);
    assert.ok(stop[0].ms < CLICK_MS, `Stop answered after ${stop[0].ms} ms`);
    assert.match(await box.textContent(), /^The replay stopped at step [0-2] of 3; this run is the (start|first step|first 2 steps) of the link\./);
    await button(box, 'Continue replay').click();
    await waitFor(() => page.evaluate(() => window.__replay.end !== null), 'the replay to end', 180_000);
    assert.equal(await box.isHidden(), true);

    const rec = await page.evaluate(() => window.__replay);
    const runMs = rec.gaps.reduce((a, b) => a + b, 0);
    const stepMs = runMs / STEPS;
    const maxGap = Math.max(...rec.gaps);
    const longest = Math.max(0, ...rec.long.filter((l) => l.start + l.ms > rec.start && l.start < rec.end).map((l) => l.ms));
    const episodes = rec.texts.filter((x) => /, episode /.test(x));
    t.diagnostic(`${STEPS} steps replayed in ${Math.round(runMs)} ms of running frames (${Math.round(stepMs)} ms a step) over ${rec.gaps.length} frames; longest frame gap ${maxGap.toFixed(1)} ms; longest long task ${rec.longtask ? `${Math.round(longest)} ms` : 'not observable'}; Stop answered after ${Math.round(stop[0].ms)} ms; ${episodes.length} progress texts with an episode`);
    // Ratios, not timings: a replay taking each step whole would have a frame (and a task) as
    // long as a step.
    assert.ok(stepMs > 500, `the steps are heavy enough to test (${stepMs} ms)`);
    assert.ok(rec.gaps.length >= 10 * STEPS, `the replay spans frames (${rec.gaps.length})`);
    assert.ok(maxGap < SLICE_OF_STEP * stepMs, `the longest frame gap ${maxGap} ms against a step of ${stepMs} ms`);
    assert.ok(longest < SLICE_OF_STEP * stepMs, `the longest task ${longest} ms against a step of ${stepMs} ms`);
    // Every step was under way over frames, and said so.
    for (let k = 1; k <= STEPS; k++) assert.ok(episodes.some((x) => x.startsWith(`Replaying step ${k} of 3, episode`)), `step ${k}: ${rec.texts.join(' | ')}`);
    const end = await runState(page);
    assert.equal(end.clock, STEPS);
    assert.deepEqual(bitDiff(end.theta, nativeAfter(STEPS)), [], 'theta after the sliced replay equals the native replay bit for bit');
    assert.match(await page.evaluate(() => window.pglab.widget.query()), new RegExp(`steps=${STEPS}`));
  });

  test('Step, the steps action and advance() of cheap steps are done when they return', async () => {
    const page = await open('/embed.html?preset=reinforce&controls=full');
    const out = await page.evaluate(async () => {
      const w = window.pglab.widget;
      w.dispatch({ type: 'step' });
      const a = w.stepCount;
      const p = w.dispatch({ type: 'steps', value: 5 });
      const b = w.stepCount;
      const q = w.advance(3);
      return { a, b, c: w.stepCount, p: await p, q: await q, bad: await w.dispatch({ type: 'steps', value: 1.5 }), d: w.stepCount };
    });
    assert.deepEqual(out, { a: 1, b: 6, c: 9, p: null, q: null, bad: 'the number of steps must be a whole number from 0 to 1\u2009000\u2009000', d: 9 });
    const state = await runState(page);
    assert.deepEqual(bitDiff(state.theta, cliLink('preset=reinforce&steps=9').theta), []);
  });
});

describe('runs too long for a link', () => {
  test('past 1,000 changes and 8,000 characters: Copy link says so, the address stops following, Download run replays natively and in Open run to the same theta', { timeout: 180_000 }, async () => {
    const page = await open('/', { permissions: ['clipboard-read', 'clipboard-write'] });
    const sim = page.locator('#simulation');
    await sim.getByLabel('Preset', { exact: true }).selectOption('reinforce');
    await waitFor(() => page.evaluate(() => location.search.startsWith('?preset=reinforce')), 'the address to follow');
    // 1,100 settings, one a step, as a person dragging a slider while stepping would make.
    await page.evaluate(() => {
      const w = window.pglab.widget;
      for (let i = 0; i < 1100; i++) {
        w.dispatch({ type: 'set', name: 'alpha', value: i % 2 ? 4 : 6 });
        w.dispatch({ type: 'step' });
      }
    });
    const note = sim.locator('.pg-copied');
    await waitFor(async () => /address bar stopped following this run: its link is too long \([\d\u2009]+ characters\)/.test(await note.textContent()), 'the address note');
    const address = await page.evaluate(() => location.search);
    assert.ok(address.length < 8000, `the address stayed short: ${address.length}`);
    assert.equal(await button(sim, 'Download run').isVisible(), true);
    await page.evaluate(() => navigator.clipboard.writeText('untouched'));
    await button(sim, 'Copy link').click();
    await waitFor(async () => /^This run is too long for a link \([\d\u2009]+ characters\)\. Download run saves it as a file\.$/.test(await note.textContent()), 'the copy note');
    assert.equal(await page.evaluate(() => navigator.clipboard.readText()), 'untouched', 'nothing too long was copied');

    const [download] = await Promise.all([page.waitForEvent('download'), button(sim, 'Download run').click()]);
    assert.match(download.suggestedFilename(), /^pglab-reinforce-step-1100\.json$/);
    const file = await download.path();
    const json = readFileSync(file, 'utf8');
    const recipe = JSON.parse(json);
    assert.equal(recipe.changes.length, 1099, 'every change but the first (at step 0, a starting setting)');
    assert.equal(recipe.steps, 1100);
    const state = await runState(page);
    assert.equal(state.clock, 1100);
    const native = cliRecipe(json);
    assert.deepEqual(bitDiff(state.theta, native.theta), [], 'pglab run --recipe FILE reaches the same theta');
    assert.ok(Object.is(state.ret, native.ret));

    // Open run: a fresh page replays the file through the same budgeted path.
    const other = await open('/');
    const [chooser] = await Promise.all([other.waitForEvent('filechooser'), button(other.locator('#simulation'), 'Open run').click()]);
    await chooser.setFiles(file);
    await waitFor(async () => num(await readout(other, 'Step count')) === 1100, 'the file to replay');
    await replayDone(other);
    const opened = await runState(other);
    assert.deepEqual(bitDiff(opened.theta, state.theta), []);
    // A file that is not a run is refused and the run stays.
    await Promise.all([other.waitForEvent('filechooser').then((c) => c.setFiles({ name: 'x.json', mimeType: 'application/json', buffer: Buffer.from('{"colour": "red"}') })), button(other.locator('#simulation'), 'Open run').click()]);
    await waitFor(async () => /that file is not a run pglab can replay: .*colour/.test(await other.locator('#simulation .pg-status').textContent()), 'the refusal');
    assert.equal(num(await readout(other, 'Step count')), 1100);
  });
});

/**
 * Seeded random queries from a grammar of our keys and hostile values, each with the bits its
 * notice must contain. Keys appear at most once (a repeated key is a notice of its own).
 */
function fuzzQueries(seed, n) {
  let s = seed >>> 0;
  const rnd = () => {
    s = (s + 0x6d2b79f5) >>> 0;
    let t = s;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
  const pick = (xs) => xs[Math.floor(rnd() * xs.length)];
  const GOOD = {
    preset: ['true-gradient', 'reinforce', 'few-features', 'stochastic-optimum', 'natural-gradient'],
    critic: ['true', 'compatible', 'incompatible', 'sampled', 'natural', 'unweighted'],
    alpha: ['0.5', '2', '5', '20'],
    k: ['1', '3', '8'],
    h: ['10', '200'],
    seed: ['0', '7', '123456789'],
    baseline: ['on', 'off'],
    schedule: ['constant', 'shrinking'],
    tau: ['5', '100'],
    cf: ['axes', 'rowcol'],
  };
  const BAD = {
    preset: ['nope', '__proto__', 'constructor', 'toString'],
    critic: ['oracle', 'TRUE', '', 'constructor'],
    alpha: ['abc', '-1', '0', 'NaN', 'Infinity', '1e999', '0x10', ''],
    k: ['0', '1.5', '10001', '-3', '0x8'],
    h: ['0', '10001', '1e2'],
    seed: ['-4', '9007199254740993', '1.5', '0x10'],
    baseline: ['maybe', '1', 'yes'],
    schedule: ['sometimes'],
    tau: ['1e400', '-5'],
    cf: ['0x10', 'pixels'],
    features: ['pixels', '__proto__'],
    steps: ['-1', '1.5', '1e3', '0x10', '1000001'],
  };
  // Not 'controls': embed.html reads it itself.
  const UNKNOWN = ['constructor', '__proto__', 'toString', 'hasOwnProperty', 'valueOf', 'prototype', 'colour', 'x', 'PRESET', 'Preset'];
  const MALFORMED = ['x=%E0%A4%A', 'alpha=%zz', '%=1', 'k=%'];
  const out = [];
  for (let i = 0; i < n; i++) {
    const parts = [];
    const expect = [];
    const used = new Set();
    const put = (k, v) => {
      used.add(k);
      parts.push(`${encodeURIComponent(k)}=${encodeURIComponent(v)}`);
    };
    let steps = null;
    if (rnd() < 0.5) {
      steps = Math.floor(rnd() * 300);
      put('steps', String(steps));
    }
    const m = Math.floor(rnd() * 6);
    for (let j = 0; j < m; j++) {
      const kind = pick(['good', 'good', 'bad', 'bad', 'unknown', 'malformed', 'changes']);
      if (kind === 'good') {
        const k = pick(Object.keys(GOOD));
        if (!used.has(k)) put(k, pick(GOOD[k]));
      } else if (kind === 'bad') {
        const k = pick(Object.keys(BAD));
        if (used.has(k)) continue;
        const v = pick(BAD[k]);
        put(k, v);
        if (k === 'steps') steps = null;
        expect.push(k === 'world' ? 'ignored world' : `ignored ${k}=${v}`);
      } else if (kind === 'unknown') {
        const k = pick(UNKNOWN);
        if (used.has(k)) continue;
        put(k, 'v');
        expect.push(`ignored ${k}=v: not a setting of a pglab run`);
      } else if (kind === 'malformed') {
        const p = pick(MALFORMED);
        const k = p.split('=')[0];
        if (used.has(k) || used.has('malformed')) continue;
        used.add(k);
        used.add('malformed');
        parts.push(p);
        expect.push('it is not valid percent-encoding');
      } else if (!used.has('changes') && !(used.has('steps') && steps === null)) {
        if (steps === null) {
          steps = 300;
          put('steps', '300');
        }
        const items = [];
        let at = 0;
        for (let c = 1 + Math.floor(rnd() * 4); c > 0; c--) {
          at = Math.min(steps, at + Math.floor(rnd() * 40));
          const item = pick([`${at}:critic=compatible`, `${at}:reset`, `${at}:alpha=5`, `${at}:constructor=1`, `${at}:__proto__=x`, 'oops', `${at}:k=abc`, `${at}:world=corridor`]);
          items.push(item);
          if (/constructor|__proto__|oops|k=abc|world/.test(item)) expect.push(`ignored the change ${item}`);
        }
        used.add('changes');
        parts.push(`changes=${items.join(';')}`);
      }
    }
    out.push({ query: parts.join('&'), expect });
  }
  return out;
}

describe('the replay box on screen', () => {
  // What a visitor sees of a heavy link: stopped at once with the reason, then replaying with
  // progress and Stop, on a desktop and a phone, light and dark.
  for (const [width, height] of [
    [1280, 800],
    [390, 844],
  ]) {
    for (const scheme of ['light', 'dark']) {
      test(`a heavy link's replay box ${width}x${height} ${scheme}`, async () => {
        const page = await open('/?preset=reinforce&k=1000&steps=10000', { viewport: { width, height }, colorScheme: scheme, deviceScaleFactor: SHOTS ? 2 : 1, ready: '.pg-replay[data-state="stopped"]' });
        const sim = page.locator('#simulation');
        const box = sim.locator('.pg-replay');
        await box.scrollIntoViewIfNeeded();
        const top = async () => {
          const b = await sim.boundingBox();
          return { x: 0, y: Math.max(0, b.y), width, height: Math.min(width < 500 ? 620 : 420, height) };
        };
        await shot(page, { path: `${ARTIFACTS}replay-stopped-${width}x${height}-${scheme}.png`, clip: await top() });
        await button(box, 'Continue replay').click();
        await waitFor(async () => (await box.getAttribute('data-state')) === 'running', 'the replay to run');
        await page.waitForTimeout(1000);
        const overflow = await page.evaluate(() => document.documentElement.scrollWidth - innerWidth);
        assert.ok(overflow <= 0, `the page scrolls sideways by ${overflow}px`);
        // The bar, the text and Stop sit inside the box.
        const inside = await box.evaluate((el) => {
          const r = el.getBoundingClientRect();
          return [...el.querySelectorAll('.pg-replay-text, .pg-replay-bar, .pg-replay-stop')].every((c) => {
            const q = c.getBoundingClientRect();
            return q.width > 0 && q.left >= r.left && q.right <= r.right && q.top >= r.top && q.bottom <= r.bottom;
          });
        });
        assert.ok(inside, 'the progress, its text and Stop fit the box');
        await shot(page, { path: `${ARTIFACTS}replay-running-${width}x${height}-${scheme}.png`, clip: await top() });
        await button(box, 'Stop').click();
        await waitFor(async () => (await box.getAttribute('data-state')) === 'stopped', 'Stop');
      });
    }
  }
});
