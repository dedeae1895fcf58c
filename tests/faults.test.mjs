// Fault injection (issue 28, item 1 and 9): every export of the raw module and every method of
// the facade (web/js/model.js), its models and the element's `widget.dispatch`, called 10,000
// times each with values whose reading throws: revoked Proxies (of an object and of an array),
// Proxies whose every trap throws, objects whose getters, valueOf, toString and
// Symbol.toPrimitive throw, a Proxy of a Float64Array and a Float64Array whose buffer was
// transferred away. An exception that unwound through wasm would leave the handle borrowed
// ("recursive use of an object") and the module's stack pointer moved, until every element
// on the page died ("memory access out of bounds"). It must hold that:
//   - every such call throws a plain Error or TypeError with a message (or returns a notice),
//     never a trap, a "recursive use" or a borrow error,
//   - every handle that was attacked still steps, and a run on it afterwards equals
//     `pglab run` bit for bit; so do a fresh handle and the page's own element,
//   - no console error (a panic prints one).
//
// A second test reads a link of 140,000 distinct keys (932 KB, under the 1 MiB cap; the
// quadratic reader took 20 s): ten times the keys of a peer link in the same run must take
// well under a hundred times as long, with 21 notice lines at most.
//
//   node --test tests/faults.test.mjs      (after scripts/build.sh)

import assert from 'node:assert/strict';
import { test } from 'node:test';

import { openPage } from './helpers/browser.mjs';
import { bitDiff, cliLink } from './helpers/reference.mjs';
import { browserSuite } from './helpers/suite.mjs';

const suite = browserSuite();
const REPEATS = Number(process.env.PGLAB_FAULT_REPEATS ?? 10_000);
/** The run every attacked handle takes afterwards, and its native twin. */
const AFTER = 'preset=reinforce&steps=30';

/** Runs inside the page: every export attacked `repeats` times; then the runs after it. */
async function attack({ repeats, after }) {
  const raw = await import('/pkg/pglab_wasm.js');
  // The raw glue by its address is a module of its own, with an instance of its own (the
  // page's is bundled into the facade, out of page code's reach): the raw calls go there.
  await raw.default({ module_or_path: '/pkg/pglab_wasm_bg.wasm' });
  const facade = await import('/js/model.js');
  const core = await facade.loadCore();

  // Values whose reading throws. A handler whose every trap throws is a Proxy itself.
  const throwingHandler = new Proxy({}, { get: () => () => { throw new Error('a trap threw'); } });
  const revoked = (target) => {
    const r = Proxy.revocable(target, {});
    r.revoke();
    return r.proxy;
  };
  const boom = () => {
    throw new Error('a getter threw');
  };
  const getters = {
    get length() {
      return boom();
    },
    get 0() {
      return boom();
    },
    valueOf: boom,
    toString: boom,
    [Symbol.toPrimitive]: boom,
  };
  const detached = new Float64Array(8);
  structuredClone(detached.buffer, { transfer: [detached.buffer] });
  const HOSTILE = [
    revoked({}),
    revoked([]),
    revoked(new Float64Array(4)),
    new Proxy({}, throwingHandler),
    new Proxy(['reinforce'], throwingHandler),
    new Proxy(new Float64Array(4), throwingHandler),
    new Proxy(new Float64Array(4), {}),
    getters,
    detached,
  ];

  const findings = [];
  const counts = { calls: 0, threw: 0 };
  const isBroken = (e) => e instanceof WebAssembly.RuntimeError || /unreachable|memory access out of bounds|recursive use|borrowed|null pointer/i.test(e?.message ?? '');
  /** Call `f(h)` for `repeats` hostile values `h`; every outcome must be clean. */
  const hammer = (what, f, { times = repeats, mustThrow = true } = {}) => {
    for (let i = 0; i < times; i++) {
      const h = HOSTILE[i % HOSTILE.length];
      counts.calls += 1;
      try {
        f(h);
        if (mustThrow) findings.push(`${what}: a hostile value was taken`);
      } catch (e) {
        counts.threw += 1;
        if (!(e instanceof Error) || !e.message) findings.push(`${what}: threw ${String(e)}`);
        else if (isBroken(e)) findings.push(`${what}: ${e.constructor.name}: ${e.message}`);
      }
      if (findings.length > 20) return;
    }
  };

  const recipe = (() => {
    const s = core.simulation('reinforce');
    s.step(2);
    const r = s.recipe();
    s.free();
    return r;
  })();

  // The raw module: free functions, constructors, and a live handle's every method.
  const rawSim = new raw.Simulation('reinforce');
  const spread = new raw.Spread(recipe, new Float64Array(core.simulation('reinforce').theta().length), true);
  const seeds = new raw.Seeds(recipe, 2);
  const rawCalls = {
    'raw.readLink(query)': (h) => raw.readLink(h),
    'raw.readLink(known)': (h) => raw.readLink('preset=reinforce', h),
    'raw.readLink(maxSteps)': (h) => raw.readLink('preset=reinforce', [], h),
    'raw.readCompare': (h) => raw.readCompare(h),
    'raw.compareLink': (h) => raw.compareLink(h),
    'raw.setupQuery': (h) => raw.setupQuery(h),
    'raw.checkWorld': (h) => raw.checkWorld(h),
    'raw.classBestFor': (h) => raw.classBestFor(h),
    'new raw.Simulation': (h) => new raw.Simulation(h, h),
    'new raw.Simulation(seed)': (h) => new raw.Simulation('reinforce', h),
    'raw.Simulation.fromRecipe': (h) => raw.Simulation.fromRecipe(h),
    'raw.Simulation.startReplay': (h) => raw.Simulation.startReplay(h),
    'new raw.Spread(recipe)': (h) => new raw.Spread(h, new Float64Array(4), true),
    'new raw.Spread(theta)': (h) => new raw.Spread(recipe, h, true),
    'new raw.Spread(baseline)': (h) => new raw.Spread(recipe, new Float64Array(4), h),
    'new raw.Seeds': (h) => new raw.Seeds(h, h),
    'spread.sample': (h) => spread.sample(h),
    'seeds.advance': (h) => seeds.advance(h),
    'raw.step': (h) => rawSim.step(h),
    'raw.stepPartial': (h) => rawSim.stepPartial(h),
    'raw.replay': (h) => rawSim.replay(h),
    'raw.replayPartial': (h) => rawSim.replayPartial(h),
    'raw.set(name)': (h) => rawSim.set(h, 1),
    'raw.set(value)': (h) => rawSim.set('alpha', h),
    'raw.set(choice)': (h) => rawSim.set('critic', h),
    'raw.set(switch)': (h) => rawSim.set('baseline', h),
    'raw.selectCell(row)': (h) => rawSim.selectCell(h, 0),
    'raw.selectCell(col)': (h) => rawSim.selectCell(0, h),
    'raw.restartWith(name)': (h) => rawSim.restartWith(h, 'tabular'),
    'raw.restartWith(value)': (h) => rawSim.restartWith('world', h),
    'raw.snapshot(eventsAfter)': (h) => rawSim.snapshot(h),
    'raw.snapshot(withCells)': (h) => rawSim.snapshot(0, h),
    'raw.episode': (h) => rawSim.episode(h),
    'raw.seek': (h) => rawSim.seek(h),
    'raw.maxThetaDiff': (h) => rawSim.maxThetaDiff(h),
  };
  for (const [what, f] of Object.entries(rawCalls)) hammer(what, f);

  // The facade: the core, a handle, a model.
  const sim = core.simulation('reinforce');
  const model = core.model();
  model.load('reinforce');
  const facadeCalls = {
    'core.simulation': (h) => core.simulation(h),
    'core.simulation(seed)': (h) => core.simulation('reinforce', h),
    'core.fromRecipe': (h) => core.fromRecipe(h),
    'core.startReplay': (h) => core.startReplay(h),
    'sim.step': (h) => sim.step(h),
    'sim.stepPartial': (h) => sim.stepPartial(h),
    'sim.replay': (h) => sim.replay(h),
    'sim.replayPartial': (h) => sim.replayPartial(h),
    'sim.set(name)': (h) => sim.set(h, 1),
    'sim.set(value)': (h) => sim.set('alpha', h),
    'sim.selectCell': (h) => sim.selectCell(h, h),
    'sim.restartWith': (h) => sim.restartWith('features', h),
    'sim.snapshot': (h) => sim.snapshot(h, h),
    'sim.episode': (h) => sim.episode(h),
    'sim.seek': (h) => sim.seek(h),
    'sim.maxThetaDiff': (h) => sim.maxThetaDiff(h),
  };
  for (const [what, f] of Object.entries(facadeCalls)) hammer(what, f);
  // The core's readers never throw: a bad argument is a notice (or "no such part").
  const refused = (what, f, ok) =>
    hammer(what, (h) => {
      if (!ok(f(h))) throw new TypeError('taken');
    }, { mustThrow: false });
  const noRun = (r) => r.recipe === null && r.notices.length === 1;
  refused('core.readLink(query)', (h) => core.readLink(h), noRun);
  refused('core.readLink(known)', (h) => core.readLink('preset=reinforce', h), noRun);
  refused('core.readLink(maxSteps)', (h) => core.readLink('preset=reinforce', [], h), noRun);
  refused('core.readCompare', (h) => core.readCompare(h), (r) => r === null);
  refused('core.checkWorld', (h) => core.checkWorld(h), (r) => r.ok === false);
  // Freed handles and forged ones (the facade keeps the raw handle in a private field, so a
  // copied or forged pointer never reaches the glue).
  const freed = core.simulation('reinforce');
  freed.free();
  const forged = Object.create(facade.Simulation.prototype);
  hammer('sim(freed).step', () => freed.step(1));
  hammer('sim(freed).maxThetaDiff', () => sim.maxThetaDiff(freed));
  hammer('sim(forged).step', () => facade.Simulation.prototype.step.call(forged, 1));
  hammer('sim(proxy).step', (h) => facade.Simulation.prototype.step.call(h, 1));
  // A model turns every failure into a returned message.
  const modelCalls = {
    'model.set': (h) => model.set('alpha', h),
    'model.step': (h) => model.step(h),
    'model.seek': (h) => model.seek(h),
    'model.select': (h) => model.select(h),
    'model.load': (h) => model.load(h),
    'model.loadRecipe': (h) => model.loadRecipe(h),
  };
  for (const [what, f] of Object.entries(modelCalls)) refused(what, f, (r) => typeof r === 'string');

  // The element's documented entry point, with each kind of action and a hostile value:
  // 10,000 dispatches in all (each one draws the element).
  const widget = window.pglab.widget;
  const actions = [
    (h) => ({ type: 'seek', value: h }),
    (h) => ({ type: 'set', name: 'alpha', value: h }),
    (h) => ({ type: 'set', name: 'world', value: h }),
    (h) => ({ type: 'set', name: 'features', value: h }),
    (h) => ({ type: 'set', name: h, value: 1 }),
    (h) => ({ type: 'steps', value: h }),
    (h) => ({ type: 'select', value: h }),
    (h) => ({ type: 'preset', value: h }),
    (h) => ({ type: 'speed', value: h }),
    (h) => ({ type: h }),
  ];
  for (const [i, make] of actions.entries()) {
    hammer(`widget.dispatch #${i}`, (h) => widget.dispatch(make(h)), { times: Math.ceil(repeats / actions.length), mustThrow: false });
  }
  widget.dispatch({ type: 'preset', value: 'reinforce' });

  // After it all: each attacked handle still steps, and its run is the native one.
  rawSim.reset();
  rawSim.step(30);
  sim.reset();
  sim.step(30);
  const fresh = core.fromRecipe(core.readLink(after).recipe);
  model.load('reinforce');
  model.step(30);
  const out = {
    findings,
    counts,
    raw: Array.from(rawSim.theta()),
    sim: Array.from(sim.theta()),
    fresh: Array.from(fresh.theta()),
    model: Array.from(model.theta()),
    spread: spread.sample(3),
  };
  for (const h of [rawSim, spread, seeds, sim, fresh]) h.free();
  model.destroy();
  return out;
}

test(`${REPEATS} calls of every export with values whose reading throws leave every handle working: a run after them equals pglab run bit for bit`, { timeout: 600_000 }, async () => {
  const { context, page, problems } = await openPage(suite.browser, suite.server.origin, { viewport: { width: 1280, height: 800 } }, { handle: true });
  try {
    await page.goto(`${suite.server.origin}/embed.html?preset=reinforce&steps=9`);
    await page.locator('.pg-grid .pg-cell').first().waitFor({ timeout: 60_000 });
    const r = await page.evaluate(attack, { repeats: REPEATS, after: AFTER });
    assert.deepEqual(r.findings, [], 'no trap, borrow error or glue error');
    assert.ok(r.counts.calls >= 60 * REPEATS, `${r.counts.calls} calls`);
    const native = cliLink(AFTER).theta;
    for (const k of ['raw', 'sim', 'fresh', 'model']) {
      assert.equal(r[k].length, native.length, `${k}: K`);
      assert.deepEqual(bitDiff(r[k], native), [], `${k}: theta after 30 steps equals pglab run's, bit for bit`);
    }
    assert.ok(native.some((x) => Math.abs(x) > 1e-3), 'the reference run moved');
    assert.equal(r.spread, 3, 'the attacked Spread still samples');

    // The page's own element was attacked through widget.dispatch, then loaded reinforce
    // again: Step takes its steps, and they are pglab run's.
    for (let i = 1; i <= 3; i++) {
      await page.getByRole('button', { name: 'Step', exact: true }).click();
      await page.waitForFunction((n) => window.pglab.widget.model.stepCount === n, i);
    }
    const element = await page.evaluate(() => Array.from(window.pglab.widget.model.theta()));
    assert.deepEqual(bitDiff(element, cliLink('preset=reinforce&steps=3').theta), [], 'the element after the attack steps as pglab run does');
    assert.deepEqual(problems, [], 'no console error (a panic prints one), page error or failed request');
  } finally {
    await context.close();
  }
});

test('a link of 140,000 distinct keys (under the 1 MiB cap) is read in linear time, with at most 21 notice lines, in the page and in an element', { timeout: 180_000 }, async (t) => {
  const { context, page, problems } = await openPage(suite.browser, suite.server.origin, { viewport: { width: 1280, height: 800 } });
  try {
    await page.goto(`${suite.server.origin}/examples/`);
    await page.locator('#demo-incompatible .pg-grid .pg-cell').first().waitFor({ timeout: 60_000 });
    const r = await page.evaluate(async () => {
      const core = await (await import('/js/model.js')).loadCore();
      const link = (n) => `preset=reinforce&steps=3&${Array.from({ length: n }, (_, i) => `k${i.toString(36)}=`).join('&')}`;
      /** The best of three reads (ms) and the notices. */
      const read = (q) => {
        let best = Infinity;
        let out = null;
        for (let i = 0; i < 3; i++) {
          const t0 = performance.now();
          out = core.readLink(q);
          best = Math.min(best, performance.now() - t0);
        }
        return { ms: best, notices: out.notices, recipe: out.recipe !== null, length: q.length };
      };
      const small = read(link(14_000));
      const big = read(link(140_000));
      // The element's link attribute: the same read, then a run.
      const el = document.createElement('pglab-sim');
      el.id = 'x-keys';
      el.setAttribute('link', link(140_000));
      const t0 = performance.now();
      document.querySelector('main').append(el);
      await el.ready;
      return { small, big, mountMs: performance.now() - t0 };
    });
    t.diagnostic(`14,000 keys (${r.small.length} bytes) ${r.small.ms.toFixed(1)} ms; 140,000 keys (${r.big.length} bytes) ${r.big.ms.toFixed(1)} ms; the element mounted in ${r.mountMs.toFixed(0)} ms`);
    assert.ok(r.big.length > 900_000 && r.big.length < 1 << 20, `${r.big.length} bytes: under the cap, so it is read`);
    assert.equal(r.big.recipe, true, 'the run is read (preset and steps)');
    // Linear: ten times the keys, about ten times the time (quadratic: a hundred times).
    assert.ok(r.big.ms < 30 * Math.max(r.small.ms, 1), `ten times the keys took ${(r.big.ms / r.small.ms).toFixed(1)} times as long`);
    for (const x of [r.small, r.big]) {
      assert.equal(x.notices.length, 21, 'the first 20 notices and a count');
      assert.match(x.notices[20], /and [\d\u2009,]+ more/);
    }
    const el = page.locator('#x-keys');
    await el.locator('.pg-grid .pg-cell').first().waitFor();
    const notice = await el.locator('.pg-notice').textContent();
    assert.ok(notice.length < 4000, `the element's notice is ${notice.length} characters`);
    await el.getByRole('button', { name: 'Step', exact: true }).click();
    await page.waitForFunction(() => document.getElementById('x-keys').widget.model.stepCount === 4);
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});

test("the page's wasm instance is out of page code's reach: the raw glue imported by its address is a module of its own, and breaking it (40,000 calls on a freed raw handle) leaves the page's element stepping as pglab run does", { timeout: 180_000 }, async () => {
  const { context, page, problems } = await openPage(suite.browser, suite.server.origin, { viewport: { width: 1280, height: 800 } }, { handle: true });
  try {
    await page.goto(`${suite.server.origin}/?preset=reinforce`);
    await page.locator('#simulation .pg-grid .pg-cell').first().waitFor({ timeout: 60_000 });
    const r = await page.evaluate(async () => {
      const raw = await import('/pkg/pglab_wasm.js');
      const uninitialised = (() => {
        try {
          raw.presets();
          return false;
        } catch {
          return true;
        }
      })();
      await raw.default({ module_or_path: '/pkg/pglab_wasm_bg.wasm' });
      const a = new raw.Simulation('reinforce');
      a.free();
      // The glue's limit: a freed raw handle, called again and again, moves the stack of its
      // own instance until that instance dies.
      for (let i = 0; i < 40_000; i++) {
        try {
          a.step(1);
        } catch {
          // "null pointer passed to rust", then worse
        }
      }
      let rawBroken = false;
      try {
        new raw.Simulation('reinforce').step(5);
      } catch {
        rawBroken = true;
      }
      const facadeTakesRaw = (() => {
        try {
          window.pglab.widget.model.sim.maxThetaDiff(new raw.Simulation('reinforce'));
          return true;
        } catch {
          return false;
        }
      })();
      return { uninitialised, rawBroken, facadeTakesRaw };
    });
    assert.equal(r.uninitialised, true, 'the raw glue by its address is not the page\'s (it has no instance until initialised)');
    assert.equal(r.facadeTakesRaw, false, 'the facade takes none of its handles');
    for (let i = 1; i <= 3; i++) {
      await page.locator('#simulation').getByRole('button', { name: 'Step', exact: true }).click();
      await page.waitForFunction((n) => window.pglab.widget.model.stepCount === n, i);
    }
    const theta = await page.evaluate(() => Array.from(window.pglab.widget.model.theta()));
    assert.deepEqual(bitDiff(theta, cliLink('preset=reinforce&steps=3').theta), [], "the page's element steps as pglab run does");
    // Whether the raw instance itself died is the glue's business; say what happened.
    if (!r.rawBroken) console.log('(the raw instance survived the freed-handle calls)');
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});

test('refused input does not grow wasm memory: a 3-million-character link, a 10-million-entry theta (issue 28 item 6)', async () => {
  const { context, page, problems } = await openPage(suite.browser, suite.server.origin);
  try {
    await page.goto(`${suite.server.origin}/embed.html`);
    await page.locator('.pg-grid .pg-cell').first().waitFor({ timeout: 60_000 });
    const r = await page.evaluate(async () => {
      const raw = await import('/pkg/pglab_wasm.js');
      const wasm = await raw.default({ module_or_path: '/pkg/pglab_wasm_bg.wasm' });
      const s = new raw.Simulation('reinforce');
      s.step(2);
      const recipe = s.recipe();
      s.free();
      const before = wasm.memory.buffer.byteLength;
      const link = `preset=reinforce&steps=3&changes=${'1:alpha=5;'.repeat(300_000)}`;
      const read = raw.readLink(link, [], 100);
      let theta = null;
      try {
        new raw.Spread(recipe, new Float64Array(1e7), true);
      } catch (e) {
        theta = e.message;
      }
      return { before, after: wasm.memory.buffer.byteLength, linkLength: link.length, notices: read.notices, recipe: read.recipe, theta };
    });
    assert.equal(r.recipe, null);
    assert.deepEqual(r.notices, [`the link is ${r.linkLength} characters long; links longer than 1048576 are not read`]);
    assert.match(r.theta, /^theta has 10000000 entries; at most 131072 are read$/);
    assert.ok(r.after - r.before < 1 << 20, `wasm memory grew by ${r.after - r.before} bytes`);
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});

test("a host whose crypto throws: New sample says there is no entropy, and the run steps on as pglab run does", async () => {
  const { context, page, problems } = await openPage(suite.browser, suite.server.origin, { viewport: { width: 1280, height: 800 } }, { handle: true });
  try {
    await page.goto(`${suite.server.origin}/embed.html?preset=reinforce&controls=full`);
    await page.locator('.pg-grid .pg-cell').first().waitFor({ timeout: 60_000 });
    const r = await page.evaluate(() => {
      const w = window.pglab.widget;
      Object.defineProperty(globalThis, 'crypto', {
        configurable: true,
        get() {
          throw new Error('the host says no');
        },
      });
      const said = [];
      for (let i = 0; i < 1000; i++) said.push(w.model.newSample());
      return { said: [...new Set(said)] };
    });
    assert.deepEqual(r.said, ['no entropy for a new sample: the host says no']);
    for (let i = 1; i <= 3; i++) {
      await page.getByRole('button', { name: 'Step', exact: true }).click();
      await page.waitForFunction((n) => window.pglab.widget.model.stepCount === n, i);
    }
    const theta = await page.evaluate(() => Array.from(window.pglab.widget.model.theta()));
    assert.deepEqual(bitDiff(theta, cliLink('preset=reinforce&steps=3').theta), [], 'the run is untouched and steps as pglab run does');
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});
