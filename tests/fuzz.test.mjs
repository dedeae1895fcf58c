// A seeded browser fuzz of the binding and its facade (issue 12): thousands of calls of every
// export and method of the raw module (/pkg/pglab_wasm.js) and of web/js/model.js, with
// hostile values (numbers such as NaN, -0 and 2^53 + 1, strings of every length up to 4 MiB
// and past it, Symbols, BigInts, functions, Proxies, arrays with a huge length, objects whose
// getters, valueOf, toString or Symbol.toPrimitive free handles, make new ones or call back
// into the module), on live, freed and twice-freed handles. It must hold that:
//   - no call traps the instance (no WebAssembly.RuntimeError, no "recursive use", no panic:
//     the panic hook's console error fails the test),
//   - the facade never leaks the glue's "null pointer passed to rust": a freed or replaced
//     handle says "this simulation was freed",
//   - the instance is usable afterwards: a fresh run equals, bit for bit, one computed before,
//   - every handle the fuzzer was not given is unchanged (its snapshot, as JSON, is equal),
//   - wasm memory is bounded, and a second round of the same calls does not grow it further,
//   - the same seed gives the same outcomes (the second round's digest equals the first's).
//
//   PGLAB_FUZZ_SEED=7 node --test tests/fuzz.test.mjs      (after scripts/build.sh)
//
// The raw glue is fuzzed with the handles it made itself: it trusts a handle's writable
// `__wbg_ptr`, so a forged raw handle is out of its reach (the facade keeps raw handles in a
// private field, so page code never holds one; a forged facade handle is refused). A second
// test pins what the glue does today (a freed handle: "null pointer passed to rust", not a
// trap; a forged pointer: a trap) against what the facade says.

import assert from 'node:assert/strict';
import { test } from 'node:test';

import { openPage } from './helpers/browser.mjs';
import { browserSuite } from './helpers/suite.mjs';

const SEED = Number(process.env.PGLAB_FUZZ_SEED ?? 20_240_612);
const CALLS = Number(process.env.PGLAB_FUZZ_CALLS ?? 3000);
/** Most wasm memory the fuzzing may leave behind (the module starts near 1 MiB). */
const MEMORY_LIMIT = 96 << 20;

const suite = browserSuite();

/** Runs inside the page: one round of `calls` fuzz calls from `seed`. */
async function fuzzRound({ seed, calls, round }) {
  const raw = await import('/pkg/pglab_wasm.js');
  // The raw glue by its address is a module of its own, with an instance of its own (the
  // page's is bundled into the facade, out of page code's reach): the raw calls go there.
  const wasm = await raw.default({ module_or_path: '/pkg/pglab_wasm_bg.wasm' });
  const facade = await import('/js/model.js');
  const core = await facade.loadCore();
  const { FREED } = facade;

  // A small seeded generator (mulberry32): the same seed, the same calls.
  let state = seed >>> 0;
  const rnd = () => {
    state = (state + 0x6d2b79f5) >>> 0;
    let t = state;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
  const pick = (xs) => xs[Math.floor(rnd() * xs.length)];

  // The run every check compares against, and the handles the fuzzer is never given.
  const reference = () => {
    const a = new raw.Simulation('reinforce');
    a.step(40);
    a.set('critic', 'compatible');
    a.step(10);
    const b = core.fromRecipe(core.readLink('preset=natural-gradient&steps=30&changes=10:alpha=5').recipe);
    const out = { a: Array.from(a.theta()), aSnap: JSON.stringify(a.snapshot()), b: Array.from(b.theta()), bSnap: JSON.stringify(b.snapshot()) };
    a.free();
    b.free();
    return out;
  };
  const before = reference();
  const bystanders = [];
  if (round === 0 || !window.__fuzzBystanders) {
    const r1 = new raw.Simulation('true-gradient');
    r1.step(25);
    const f1 = core.simulation('reinforce', 99);
    f1.step(12);
    f1.selectCell(2, 3);
    const f2 = core.startReplay(core.readLink('preset=reinforce&steps=60&changes=20:baseline=off').recipe);
    f2.replay(25); // a replay left half done
    const m = core.model();
    m.load('few-features');
    m.step(7);
    window.__fuzzBystanders = { r1, f1, f2, m };
  }
  const by = window.__fuzzBystanders;
  const seen = () => JSON.stringify([by.r1.snapshot(), by.f1.snapshot(), by.f2.snapshot(), by.f2.replayRemaining(), by.m.sim.snapshot(), Array.from(by.m.theta())]);
  const bystandersBefore = seen();
  bystanders.push(by.r1, by.f1, by.f2);

  // The pools the fuzzer works on: raw handles, facade handles, models.
  const raws = [];
  const sims = [];
  const models = [];
  const newRaw = () => {
    const s = new raw.Simulation(pick(['true-gradient', 'reinforce', 'stochastic-optimum', 'few-features']));
    raws.push(s);
    return s;
  };
  const newSim = () => {
    const s = core.simulation(pick(['true-gradient', 'reinforce', 'incompatible-critic', 'natural-gradient']));
    sims.push(s);
    return s;
  };
  const newModel = () => {
    const m = core.model();
    if (rnd() < 0.9) m.load(pick(['reinforce', 'true-gradient', 'shrinking-steps']));
    models.push(m);
    return m;
  };
  for (let i = 0; i < 3; i++) {
    newRaw();
    newSim();
    newModel();
  }
  // A pool entry, often one that is freed.
  const anyRaw = () => (raws.length ? pick(raws) : newRaw());
  const anySim = () => (sims.length ? pick(sims) : newSim());
  const anyModel = () => (models.length ? pick(models) : newModel());
  const forget = (pool, x) => {
    const i = pool.indexOf(x);
    if (i >= 0 && pool.length > 6) pool.splice(i, 1);
  };

  // What a hostile callback does when the binding (or the facade) runs it.
  let reentries = 0;
  const reenter = () => {
    reentries += 1;
    const k = Math.floor(rnd() * 8);
    try {
      if (k === 0) anyRaw().free();
      else if (k === 1) anySim().free();
      else if (k === 2) anyModel().destroy();
      else if (k === 3) newRaw();
      else if (k === 4) newSim().step(1);
      else if (k === 5) raw.knobs();
      else if (k === 6) raw.readLink('?changes=1:constructor=1', ['x'], 5);
      else anyModel().load('reinforce');
    } catch {
      // Reentry may fail (e.g. on a freed handle): that is the point, not a finding.
    }
  };

  // Hostile values. Big strings are made once per round.
  const big = {};
  const bigString = (n, ch = 'a') => (big[`${ch}${n}`] ??= ch.repeat(n));
  const json = (() => {
    const s = new raw.Simulation('reinforce');
    s.step(5);
    s.set('critic', 'true');
    s.step(3);
    s.reset();
    s.step(2);
    const r = s.recipe();
    s.free();
    return r;
  })();
  const NUMBERS = [0, -0, 1, -1, 2, 3, 5, 0.5, 1.5, -1.5, NaN, Infinity, -Infinity, 2 ** 53, 2 ** 53 + 1, -(2 ** 53), 2 ** 31, 2 ** 32, 2 ** 32 + 1, 1e6 + 1, 1e7, 1e308, 5e-324, Number.MAX_VALUE, Number.MIN_SAFE_INTEGER, 1e-7, 4, 20, 100, 10001, 0.1];
  const NAMES = ['reinforce', 'true-gradient', 'no-such', 'critic', 'alpha', 'episodes', 'horizon', 'seed', 'world', 'features', 'baseline', 'schedule', 'tau', 'critic_features', 'gamma', 'sampled', 'true', 'compatible', 'incompatible', 'natural', 'unweighted', 'shrinking', 'constant', 'corridor', 'classic', 'rowcol', 'tabular', 'coords', 'aliased', 'on', 'off', 'constructor', '__proto__', 'toString', 'hasOwnProperty', ''];
  const TEXTS = [
    '{',
    '[1]',
    '{"rows":0,"cols":4}',
    '{"rows":2,"cols":2,"terminals":[{"cell":[0,1],"reward":1}]}',
    '{"steps":3}',
    '{"preset":"reinforce","steps":5}',
    '{"preset":"reinforce","steps":2000000}',
    '{"changes":[{"step":1,"gamma":0.5}],"steps":3}',
    '{"__proto__":{"steps":3}}',
    json,
    json.replace('"steps":10', '"steps":9'),
    'preset=reinforce&steps=5&changes=1:k=3;2:reset',
    '?changes=1:constructor=1',
    'preset=__proto__&constructor=1&toString=2',
    '%',
    '%E0%A4%A',
    '#%',
    'steps=1e3&alpha=0x10&seed=9007199254740993',
    '\uD800',
    '\uDFFF\uD800',
    '\u0000',
    'a'.repeat(63),
    'a'.repeat(64),
    'a'.repeat(65),
  ];
  const LONG = [
    () => bigString(4096),
    () => bigString(1 << 16),
    () => bigString(1 << 20),
    () => bigString((1 << 20) + 1, '&'),
    () => bigString((4 << 20) - 1),
    () => bigString(4 << 20, '\u00e9'),
    () => bigString((4 << 20) + 1),
    () => bigString(3_000_000, '\u20ac'),
  ];
  const reentrantArray = () => {
    const a = ['controls', 'x'];
    Object.defineProperty(a, 0, {
      get() {
        reenter();
        return 'controls';
      },
    });
    return a;
  };
  const trap = (target) =>
    new Proxy(target, {
      get(t, p, r) {
        reenter();
        return Reflect.get(t, p, r);
      },
      has(t, p) {
        reenter();
        return Reflect.has(t, p);
      },
      getPrototypeOf(t) {
        reenter();
        return Reflect.getPrototypeOf(t);
      },
      ownKeys(t) {
        reenter();
        return Reflect.ownKeys(t);
      },
      getOwnPropertyDescriptor(t, p) {
        reenter();
        return Reflect.getOwnPropertyDescriptor(t, p);
      },
    });
  const huge = [];
  huge.length = 2 ** 32 - 1;
  const OBJECTS = [
    () => null,
    () => undefined,
    () => true,
    () => false,
    () => Symbol('pglab'),
    () => 10n,
    () => 2n ** 64n,
    () => ({}),
    () => [],
    () => ['critic'],
    () => ['a', 1, null],
    () => huge,
    () => ({ length: 1e8 }),
    () => Object.create(null),
    () => new Date(0),
    () => new Uint8Array(16),
    () => new Float64Array(100),
    () => () => 1,
    () => class {},
    () => ({ valueOf: () => (reenter(), 3) }),
    () => ({ toString: () => (reenter(), 'critic') }),
    () => ({ [Symbol.toPrimitive]: () => (reenter(), 'reinforce') }),
    () => ({
      get length() {
        reenter();
        return 2;
      },
      0: 'a',
      1: 'b',
    }),
    reentrantArray,
    () => trap({}),
    () => trap(['controls']),
    () => trap(anySim()),
    () => anySim(),
    () => anyRaw(),
    () => anyModel(),
    () => Object.create(facade.Simulation.prototype),
    () => ({ __wbg_ptr: 8 }),
    () => bystanders[Math.floor(rnd() * bystanders.length)],
  ];
  const value = () => {
    const r = rnd();
    if (r < 0.3) return pick(NUMBERS);
    if (r < 0.5) return pick(NAMES);
    if (r < 0.62) return pick(TEXTS);
    if (r < 0.66) return pick(LONG)();
    return pick(OBJECTS)();
  };
  // A count of steps: hostile, or small (so a valid one costs little).
  const steps = () => {
    const v = value();
    return typeof v === 'number' && Number.isInteger(v) && v > 8 && v <= 1e6 ? 3 : v;
  };

  const RAW_METHODS = {
    step: () => [steps()],
    stepPartial: () => [steps()],
    cancelStep: () => [],
    replay: () => [steps()],
    replayPartial: () => [steps()],
    replayRemaining: () => [],
    set: () => [value(), value()],
    reset: () => [],
    selectCell: () => [value(), value()],
    clearSelection: () => [],
    restartWith: () => [value(), value()],
    link: () => [],
    recipe: () => [],
    snapshot: () => [value()],
    theta: () => [],
    stepCount: () => [],
    clock: () => [],
    worldJson: () => [],
    seek: () => [steps()],
    continueHere: () => [],
    undo: () => [],
    maxThetaDiff: () => [pick([value(), anyRaw(), bystanders[0]])],
    free: () => [],
  };
  const FACADE_METHODS = { ...RAW_METHODS, maxThetaDiff: () => [pick([value(), anySim(), bystanders[1], bystanders[2]])] };
  const MODEL_METHODS = {
    load: () => [value()],
    loadRecipe: () => [value()],
    startReplay: () => [value()],
    replace: () => [value()],
    set: () => [value(), value()],
    step: () => [steps()],
    stepPartial: () => [steps()],
    cancelStep: () => [],
    replay: () => [steps()],
    replayPartial: () => [steps()],
    reset: () => [],
    seek: () => [steps()],
    continueHere: () => [],
    undo: () => [],
    select: () => [pick([value(), [1, 2], [9, 9], [-1, 0], trap([1, 1])])],
    link: () => [],
    recipe: () => [],
    worldJson: () => [],
    theta: () => [],
    maxThetaDiff: () => [pick([value(), anyModel(), by.m])],
    view: () => [],
    destroy: () => [],
  };

  const outcomes = [];
  const findings = [];
  const note = (what, outcome) => {
    outcomes.push(`${what}:${outcome}`);
  };
  const bad = (what, e) => {
    const msg = e instanceof Error ? `${e.name}: ${e.message}` : `non-Error thrown: ${String(e)}`;
    findings.push(`${what}: ${msg}`);
  };
  const isTrap = (e) => e instanceof WebAssembly.RuntimeError || /unreachable|memory access out of bounds|recursive use|already borrowed|already mutably borrowed/i.test(e instanceof Error ? e.message : String(e));

  /** Call `f`; record the outcome; flag traps, and glue errors from the facade. */
  const call = (what, f, { facadeCall = false, freedBefore = false } = {}) => {
    let outcome;
    try {
      const r = f();
      outcome = typeof r === 'string' ? `returned:${r.length > 80 ? 'long' : r}` : 'ok';
      if (facadeCall && freedBefore && !what.endsWith('.free') && what.startsWith('sim.')) findings.push(`${what} on a freed handle did not throw`);
    } catch (e) {
      outcome = `threw:${e instanceof Error ? e.message.slice(0, 80) : typeof e}`;
      if (isTrap(e)) bad(what, e);
      if (facadeCall && /null pointer|expected instance of/.test(e?.message ?? '')) bad(`${what} (the glue's error through the facade)`, e);
      if (facadeCall && !(e instanceof Error)) bad(what, e);
      if (facadeCall && freedBefore && what.startsWith('sim.') && e?.message !== FREED) bad(`${what} on a freed handle`, e);
    }
    note(what, outcome);
  };

  // Free, then call, then free again, explicitly, before the random part.
  {
    const r = new raw.Simulation('reinforce');
    r.free();
    call('raw.after-free.step', () => r.step(1));
    call('raw.after-free.free', () => r.free());
    const s = core.simulation('reinforce');
    s.free();
    call('sim.after-free.free', () => s.free(), { facadeCall: true });
    for (const m of Object.keys(FACADE_METHODS)) if (m !== 'free') call(`sim.${m}`, () => s[m](...FACADE_METHODS[m]()), { facadeCall: true, freedBefore: true });
    call('sim.newSample', () => s.newSample(), { facadeCall: true, freedBefore: true });
    const live = core.simulation('reinforce');
    call('sim.maxThetaDiff(freed)', () => live.maxThetaDiff(s), { facadeCall: true });
    call('sim.newSample(live)', () => live.newSample(), { facadeCall: true });
    live.free();
    const m = core.model();
    m.load('reinforce');
    const held = m.sim;
    m.load('true-gradient'); // replaces, and frees, the handle held above
    call('sim.step(replaced)', () => held.step(1), { facadeCall: true, freedBefore: true });
    m.destroy();
    m.destroy();
    for (const k of ['step', 'set', 'reset', 'replay', 'load', 'select']) {
      const out = m[k](1, 2);
      if (out !== FREED) findings.push(`model.${k} after destroy returned ${out}`);
    }
  }

  const memoryBefore = wasm.memory.buffer.byteLength;
  for (let i = 0; i < calls; i++) {
    const r = rnd();
    if (r < 0.06) {
      const k = Math.floor(rnd() * 10);
      const a = [value(), value(), value()];
      const f = [
        ['raw.readCompare', () => raw.readCompare(...a)],
        ['raw.compareLink', () => raw.compareLink(...a)],
        ['raw.setupQuery', () => raw.setupQuery(...a)],
        ['raw.checkWorld', () => raw.checkWorld(...a)],
        ['raw.presets', () => raw.presets(...a)],
        ['raw.knobs', () => raw.knobs(...a)],
        ['raw.readLink', () => raw.readLink(...a)],
        ['raw.new', () => raws.push(new raw.Simulation(a[0], a[1]))],
        ['raw.fromRecipe', () => raws.push(raw.Simulation.fromRecipe(a[0]))],
        ['raw.startReplay', () => raws.push(raw.Simulation.startReplay(a[0]))],
      ][k];
      call(f[0], f[1]);
    } else if (r < 0.12) {
      const k = Math.floor(rnd() * 11);
      const a = [value(), value(), value()];
      const f = [
        ['core.readCompare', () => core.readCompare(a[0])],
        ['core.checkWorld', () => core.checkWorld(a[0])],
        ['core.readLink', () => core.readLink(...a)],
        ['core.simulation', () => sims.push(core.simulation(a[0], a[1]))],
        ['core.fromRecipe', () => sims.push(core.fromRecipe(a[0]))],
        ['core.startReplay', () => sims.push(core.startReplay(a[0]))],
        ['core.knob', () => core.knob(a[0])],
        ['core.label', () => core.label(a[0])],
        ['core.choiceLabel', () => core.choiceLabel(a[0], a[1])],
        ['core.preset', () => core.preset(a[0])],
        ['core.model', () => models.push(core.model())],
      ][k];
      call(f[0], f[1], { facadeCall: true });
    } else if (r < 0.45) {
      const s = anyRaw();
      const m = pick(Object.keys(RAW_METHODS));
      const args = RAW_METHODS[m]();
      call(`raw.${m}`, () => {
        const out = s[m](...args);
        if (m === 'restartWith') raws.push(out);
        return typeof out === 'string' ? 'text' : out;
      });
      if (m === 'free') forget(raws, s);
    } else if (r < 0.75) {
      const s = anySim();
      const m = pick(Object.keys(FACADE_METHODS));
      const args = FACADE_METHODS[m]();
      const freedBefore = s.freed;
      call(
        `sim.${m}`,
        () => {
          const out = s[m](...args);
          if (m === 'restartWith') sims.push(out);
          return typeof out === 'string' ? 'text' : out;
        },
        { facadeCall: true, freedBefore },
      );
      if (m === 'free') forget(sims, s);
    } else if (r < 0.97) {
      const mo = anyModel();
      const m = pick(Object.keys(MODEL_METHODS));
      const args = MODEL_METHODS[m]();
      call(
        `model.${m}`,
        () => {
          const out = mo[m](...args);
          return typeof out === 'string' && out.length > 200 ? 'text' : out;
        },
        { facadeCall: true },
      );
      if (m === 'destroy') forget(models, mo);
    } else {
      // A facade method called on something that is not a facade handle.
      const m = pick(Object.keys(FACADE_METHODS));
      let self = value();
      if (bystanders.includes(self)) self = {};
      call(`foreign.${m}`, () => facade.Simulation.prototype[m].call(self, value()), { facadeCall: true });
    }
  }
  const memoryAfter = wasm.memory.buffer.byteLength;

  // Clean up this round's handles (freed ones say so and are skipped).
  for (const s of raws) {
    try {
      s.free();
    } catch {
      // freed already
    }
  }
  for (const s of sims) s.free();
  for (const m of models) m.destroy();

  const after = reference();
  const same = (x, y) => x.length === y.length && x.every((v, i) => Object.is(v, y[i]));
  // A digest of every outcome, to compare rounds.
  let h = 2166136261;
  for (const o of outcomes) for (let i = 0; i < o.length; i++) h = Math.imul(h ^ o.charCodeAt(i), 16777619) >>> 0;
  const kinds = {};
  for (const o of outcomes) {
    const k = o.split(':')[0];
    kinds[k] = (kinds[k] ?? 0) + 1;
  }
  return {
    findings,
    calls: outcomes.length,
    kinds,
    reentries,
    digest: h,
    threw: outcomes.filter((o) => o.includes(':threw:')).length,
    referenceEqual: same(before.a, after.a) && same(before.b, after.b) && before.aSnap === after.aSnap && before.bSnap === after.bSnap,
    referenceMoved: before.a.some((x) => Math.abs(x) > 1e-3) && before.b.some((x) => Math.abs(x) > 1e-3),
    bystandersEqual: seen() === bystandersBefore,
    memoryBefore,
    memoryAfter,
  };
}

test(`seeded fuzz (seed ${SEED}, ${CALLS} calls a round) of every export and facade method: no trap, no leak, nothing else touched`, { timeout: 600_000 }, async () => {
  const { context, page, problems } = await openPage(suite.browser, suite.server.origin, { viewport: { width: 1280, height: 800 } }, { handle: true });
  try {
    await page.goto(`${suite.server.origin}/embed.html?preset=reinforce&steps=9`);
    await page.locator('.pg-grid .pg-cell').first().waitFor({ timeout: 60_000 });
    // The link's 9 steps are replayed between frames: the widget is compared once they are in.
    await page.waitForFunction(() => window.pglab.widget.model.stepCount === 9 && window.pglab.widget.model.replayLeft === 0);
    const widgetBefore = await page.evaluate(() => JSON.stringify(window.pglab.widget.model.sim.snapshot()));

    const one = await page.evaluate(fuzzRound, { seed: SEED, calls: CALLS, round: 0 });
    if (process.env.PGLAB_FUZZ_VERBOSE) console.log(JSON.stringify({ ...one, findings: one.findings.slice(0, 20) }, null, 1));
    const two = await page.evaluate(fuzzRound, { seed: SEED, calls: CALLS, round: 1 });
    for (const [i, r] of [one, two].entries()) {
      assert.deepEqual(r.findings, [], `round ${i + 1}: traps or glue errors`);
      assert.ok(r.calls >= CALLS, `round ${i + 1} made ${r.calls} calls`);
      assert.ok(r.threw > r.calls / 5, `round ${i + 1}: hostile calls are refused (${r.threw} of ${r.calls} threw)`);
      assert.ok(r.reentries > 0, 'hostile callbacks ran (and re-entered the module)');
      assert.ok(r.referenceMoved, 'the reference runs are real runs');
      assert.equal(r.referenceEqual, true, `round ${i + 1}: a fresh run after the fuzzing equals the one before, bit for bit`);
      assert.equal(r.bystandersEqual, true, `round ${i + 1}: the handles the fuzzer was not given are unchanged`);
      assert.ok(r.memoryAfter <= MEMORY_LIMIT, `round ${i + 1}: wasm memory ${r.memoryAfter} bytes`);
      for (const k of ['raw.step', 'raw.set', 'raw.free', 'raw.readLink', 'raw.fromRecipe', 'raw.startReplay', 'sim.step', 'sim.maxThetaDiff', 'sim.restartWith', 'core.readLink', 'model.set', 'model.select', 'foreign.step']) {
        assert.ok(r.kinds[k] > 0, `round ${i + 1} called ${k}`);
      }
    }
    // The same seed gives the same calls and outcomes; a second round does not grow memory.
    assert.equal(two.digest, one.digest, 'the same seed, the same outcomes');
    assert.ok(two.memoryAfter <= one.memoryAfter + (1 << 20), `memory grew from ${one.memoryAfter} to ${two.memoryAfter} bytes in the second round`);

    // The page's own widget was never given to the fuzzer: unchanged, and it still steps.
    assert.equal(await page.evaluate(() => JSON.stringify(window.pglab.widget.model.sim.snapshot())), widgetBefore);
    await page.getByRole('button', { name: 'Step', exact: true }).click();
    await page.waitForFunction(() => window.pglab.widget.model.stepCount === 10);
    assert.deepEqual(problems, [], 'no console error (a panic prints one), page error or failed request');
  } finally {
    await context.close();
  }
});

test('what the raw glue does with a freed or forged handle, and what the facade says instead', async () => {
  const { context, page, problems } = await openPage(suite.browser, suite.server.origin);
  try {
    await page.goto(`${suite.server.origin}/embed.html`);
    await page.locator('.pg-grid .pg-cell').first().waitFor({ timeout: 60_000 });
    const r = await page.evaluate(async () => {
      const raw = await import('/pkg/pglab_wasm.js');
      // The raw glue by its address: a module of its own (the page's is bundled into the facade).
      await raw.default({ module_or_path: '/pkg/pglab_wasm_bg.wasm' });
      const core = await (await import('/js/model.js')).loadCore();
      const err = (f) => {
        try {
          f();
          return 'no error';
        } catch (e) {
          return `${e.constructor.name}: ${e.message}`;
        }
      };
      const a = new raw.Simulation('reinforce');
      const b = new raw.Simulation('reinforce');
      a.free();
      const s = core.simulation('reinforce');
      const t = core.simulation('reinforce');
      s.free();
      const out = {
        // wasm-bindgen 0.2: free() zeroes the handle's pointer; every later call passes 0.
        rawStep: err(() => a.step(1)),
        rawFreeTwice: err(() => a.free()),
        rawDiffFreed: err(() => b.maxThetaDiff(a)),
        rawDiffObject: err(() => b.maxThetaDiff({})),
        facadeStep: err(() => s.step(1)),
        facadeFreeTwice: err(() => s.free()),
        facadeDiffFreed: err(() => t.maxThetaDiff(s)),
        facadeDiffRaw: err(() => t.maxThetaDiff(b)),
        facadeForeignThis: err(() => Object.getPrototypeOf(t).step.call(Object.create(Object.getPrototypeOf(t)), 1)),
        facadeNew: err(() => new (Object.getPrototypeOf(t).constructor)(Symbol('x'), b)),
      };
      // The glue trusts a handle's writable __wbg_ptr: a forged one reaches wasm memory. This is
      // why page code never holds a raw handle (the facade keeps it in a private field).
      const forged = Object.create(raw.Simulation.prototype);
      forged.__wbg_ptr = 3;
      out.rawForged = err(() => forged.step(1));
      out.bStillSteps = err(() => b.step(2));
      b.free();
      t.free();
      return out;
    });
    assert.equal(r.rawStep, 'Error: null pointer passed to rust');
    assert.equal(r.rawFreeTwice, 'Error: null pointer passed to rust');
    assert.equal(r.rawDiffFreed, 'Error: null pointer passed to rust');
    assert.equal(r.rawDiffObject, 'Error: expected instance of Simulation');
    assert.equal(r.facadeStep, 'Error: this simulation was freed');
    assert.equal(r.facadeFreeTwice, 'no error');
    assert.equal(r.facadeDiffFreed, 'Error: the other simulation was freed');
    assert.equal(r.facadeDiffRaw, 'TypeError: maxThetaDiff takes another pglab simulation');
    assert.match(r.facadeForeignThis, /^TypeError: not a pglab simulation$/);
    assert.match(r.facadeNew, /^TypeError: simulations come from the core/);
    assert.match(r.rawForged, /^RuntimeError: /, 'a forged raw handle traps (the glue\'s limit, kept out of page code by the facade)');
    assert.equal(r.bStillSteps, 'no error');
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});
