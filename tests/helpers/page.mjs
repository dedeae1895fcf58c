// Pages for a browser test file and what the tests read from them: opening a page in a fresh
// context (closed after each test, which fails on any problem helpers/browser.mjs records),
// the widget's readouts, buttons and controls by their accessible names, waiting on a
// condition, and the run's state from the page's debugging handle.

import assert from 'node:assert/strict';
import { afterEach } from 'node:test';

import { openPage } from './browser.mjs';
import { num } from './reference.mjs';
import { replayDone } from './replay.mjs';

/**
 * The live widget's grid: the page's built picture of its first screen (`.pg-picture`,
 * scripts/prerender-first-screen.mjs) has a grid too, which shows before the widget mounts.
 */
export const LIVE_GRID = '.pg:not(.pg-picture) .pg-grid .pg-cell';

/**
 * Whether the first element matching `selector` intersects the viewport (or, `whole`, lies
 * wholly inside it), and its box as "left,top widthxheight".
 */
export const onScreen = (page, selector, whole = false) => page.locator(selector).first().evaluate((el, whole) => {
  const r = el.getBoundingClientRect();
  const seen = r.width > 0 && r.height > 0 && (whole
    ? r.top >= 0 && r.left >= 0 && r.bottom <= innerHeight && r.right <= innerWidth
    : r.bottom > 0 && r.right > 0 && r.top < innerHeight && r.left < innerWidth);
  return { seen, box: `${Math.round(r.left)},${Math.round(r.top)} ${Math.round(r.width)}x${Math.round(r.height)}` };
}, whole);

/**
 * The `open(path, options)` of a test file of `suite` (helpers/suite.mjs): open `path` in a
 * fresh context and wait for the selector `ready` (null: do not wait). Options, each
 * defaulting to `defaults`' and then to the value shown: `ready` (LIVE_GRID),
 * `handle` (false; true asks the page for `window.pglab`), `replay` (false; true also waits
 * for a link's replay to end, continuing it when the budget stops it), `init` (a function run
 * in every document before its scripts, e.g. to record frames from the start), `hold` (null; a
 * URL glob whose requests wait until `page.release()`); anything else
 * is a context option (the viewport is 1280 x 800 unless given). Every context opened is
 * closed after each test, and the test fails on a console error, a CSP violation, a failed
 * request or one outside the origin in any of them; `open.close(page)` closes one sooner.
 */
export function pageOpener(suite, defaults = {}) {
  let sessions = [];
  afterEach(async () => {
    const open = sessions;
    sessions = [];
    const problems = [];
    for (const s of open) {
      await s.context.close();
      problems.push(...s.problems);
    }
    assert.deepEqual(problems, [], 'console errors, CSP violations, failed requests or requests outside the origin');
  });
  async function open(path = '/', options = {}) {
    const { ready = LIVE_GRID, handle = false, replay = false, init = null, hold = null, ...context } = { ...defaults, ...options };
    const s = await openPage(suite.browser, suite.server.origin, { viewport: { width: 1280, height: 800 }, ...context }, { handle });
    sessions.push(s);
    if (init) await s.context.addInitScript(init);
    if (hold) {
      // Requests matching `hold` wait until `page.release()`: the page as a slow machine shows it.
      let release;
      const released = new Promise((r) => {
        release = r;
      });
      s.page.release = release;
      await s.page.route(hold, async (route) => {
        await released;
        await route.continue();
      });
    }
    // Held requests would keep "load" from firing.
    await s.page.goto(`${suite.server.origin}${path}`, hold ? { waitUntil: 'domcontentloaded' } : {});
    if (ready) {
      // Generous: the machine is shared, and a link may replay hundreds of steps first.
      await s.page.locator(ready).first().waitFor({ timeout: 60_000 });
      if (replay) await replayDone(s.page);
    }
    return s.page;
  }
  /** Close `page`'s context now (a test that opens many pages) and return its problems. */
  open.close = async (page) => {
    const i = sessions.findIndex((s) => s.page === page);
    assert.ok(i >= 0, 'a page this opener opened and has not closed');
    const [s] = sessions.splice(i, 1);
    await s.context.close();
    return s.problems;
  };
  return open;
}

/** A readout's text inside `scope` (a page or a locator; locators pierce shadow roots). */
export const readout = (scope, name) => scope.getByLabel(name, { exact: true }).textContent();
/** A button inside `scope` by its exact name. */
export const button = (scope, name) => scope.getByRole('button', { name, exact: true });
/** A labelled control (select, input) inside `scope` by its exact label. */
export const control = (scope, name) => scope.getByLabel(name, { exact: true });

/** Poll `fn` every 25 ms until it returns something truthy (returned); fail after `timeout` ms (generous: the machine is shared). */
export async function waitFor(fn, what, timeout = 20_000) {
  const t0 = Date.now();
  for (;;) {
    const v = await fn();
    if (v) return v;
    if (Date.now() - t0 > timeout) throw new Error(`timed out waiting for ${what}`);
    await new Promise((r) => setTimeout(r, 25));
  }
}

/** Click the button `name` inside `scope` `n` times and wait for the step count to grow by n. */
export async function clickSteps(scope, name, n, timeout = 15_000) {
  const steps = async () => num(await readout(scope, 'Step count'));
  const start = await steps();
  for (let i = 0; i < n; i++) await button(scope, name).click();
  await waitFor(async () => (await steps()) === start + n, `step ${start + n}`, timeout);
}

/**
 * The run of the page's main widget (or an embed page's), from the debugging handle (open
 * with `handle: true`): the snapshot's numbers that a link must reproduce, and theta.
 */
export function runState(page) {
  return page.evaluate(() => {
    const w = window.pglab.widget;
    const v = w.model.sim.snapshot();
    return { step: v.step, clock: v.clock, ret: v.ret, alignment: v.alignment, criticError: v.criticError, settings: v.settings, world: v.world, features: v.features, theta: Array.from(w.model.theta()) };
  });
}

/** Add `<pglab-sim>` elements to the page's <main> by script: `[[id, {attribute: value}], ...]`. */
export function addElements(page, elements) {
  return page.evaluate((list) => {
    for (const [id, attrs] of list) {
      const el = document.createElement('pglab-sim');
      el.id = id;
      for (const [k, v] of Object.entries(attrs)) el.setAttribute(k, v);
      document.querySelector('main').append(el);
    }
  }, elements);
}
