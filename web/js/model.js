// The one facade over the WebAssembly binding (STYLE 16): nothing else on the page imports
// pkg/. It loads the module once per page, reads the core's tables (presets, knobs), reads
// links with the core's codec, and owns the `Simulation` handles. It holds no math: every
// number comes from the core's snapshot.
//
// Handles: the raw wasm-bindgen handle lives in a private field of a facade `Simulation`,
// so no other code can keep it past `free()`, forge one (the generated glue trusts a plain
// `__wbg_ptr` property), or pass another object where a handle belongs. A call on a freed
// or replaced handle throws "this simulation was freed"; never the glue's null-pointer error.
// Arguments reach the binding only as plain values (`plain`: numbers, strings, booleans, null,
// undefined; lists copied out first), so no trap, getter or `valueOf` of the caller's runs, or
// throws, inside a wasm call; the binding checks their type again, without coercion, and reads
// anything else through catching imports. An exception that unwound through wasm would leave a
// handle borrowed and the module's stack moved: a broken handle, then a broken module.
//
// `SimModel` is one run for a widget: it swaps handles (freeing the old one) and turns every
// failure into a returned message, so the run keeps its last good state.

let ready = null;

/** What a call on a freed (or replaced) handle says. */
export const FREED = 'this simulation was freed';

/**
 * An argument for the binding, refused here if it is not a plain value: a number, a string, a
 * boolean, null or undefined pass as they are (the binding checks their type itself, without
 * coercion); an object, a function or a Proxy is refused without being touched, so no trap,
 * getter or `valueOf` of the caller's can run, or throw, inside a wasm call.
 */
function plain(what, x) {
  const t = typeof x;
  if (x === null || (t !== 'object' && t !== 'function')) return x;
  throw new TypeError(`${what} must be a number, a string or a boolean, not ${t === 'function' ? 'a function' : 'an object'}`);
}

/**
 * A list of names copied out of `xs` into a fresh array (undefined or null: none), inside a
 * try: an accessor or a Proxy trap of the caller's runs here, never inside a wasm call. At most
 * 65 entries are copied (the binding reads 64 and refuses more); entries stay as they are.
 */
function copiedNames(what, xs) {
  if (xs === undefined || xs === null) return [];
  try {
    if (!Array.isArray(xs)) throw new TypeError();
    return Array.prototype.slice.call(xs, 0, 65).map((x) => plain(what, x));
  } catch {
    throw new TypeError(`${what} must be an array of strings`);
  }
}

/**
 * A seed from the browser's entropy, drawn here (in a try: a host page may have replaced
 * `crypto`), so no read of it runs inside a wasm call. Throws when there is none.
 */
function entropy() {
  try {
    const word = new Uint32Array(1);
    globalThis.crypto.getRandomValues(word);
    return word[0];
  } catch (e) {
    throw new Error(`no entropy for a new sample: ${message(e)}`);
  }
}

function message(e) {
  return e instanceof Error ? e.message : String(e);
}

/** The core (a `Core`), loaded once per page and shared by every widget. */
export function loadCore() {
  if (!ready) {
    ready = import('../pkg/pglab_wasm.js').then(async (mod) => {
      // Compiled since the page's head (js/boot.js), or fetched and compiled here. Only
      // boot.js's own property counts: on a host page an element with id or name
      // __pglabWasm is reachable as that global too (DOM clobbering), and is ignored.
      const own = Object.getOwnPropertyDescriptor(globalThis, '__pglabWasm')?.value;
      const early = own instanceof Promise ? await own.catch(() => null) : null;
      const compiled = early instanceof WebAssembly.Module ? early : null;
      await mod.default({ module_or_path: compiled ?? new URL('../pkg/pglab_wasm_bg.wasm', import.meta.url) });
      return new Core(mod, MINT);
    });
    // A failed load may be retried (e.g. after a network blip).
    ready.catch(() => {
      ready = null;
    });
  }
  return ready;
}

/** Only this module makes handles and cores (the constructors check for it). */
const MINT = Symbol('pglab facade');

/**
 * A simulation handle of the facade. Every method is the binding's, on a live handle; a
 * freed one throws `FREED`. Methods that make a run (`restartWith`) return a new handle.
 */
export class Simulation {
  #raw;

  constructor(mint, raw) {
    if (mint !== MINT) throw new TypeError('simulations come from the core: core.simulation(preset), core.fromRecipe(json) or core.startReplay(json)');
    this.#raw = raw;
  }

  /** The raw handle of `s`, checking that `s` is one of ours and still live. */
  static #live(s) {
    if (typeof s !== 'object' || s === null || !(#raw in s)) throw new TypeError('not a pglab simulation');
    if (!s.#raw) throw new Error(FREED);
    return s.#raw;
  }

  /** Is `x` a handle of this facade (live or freed)? Runs no code of `x` (no Proxy trap). */
  static is(x) {
    return typeof x === 'object' && x !== null && #raw in x;
  }

  /** True once freed (or replaced by its model). */
  get freed() {
    return !this.#raw;
  }

  step(n) {
    return Simulation.#live(this).step(plain('the number of steps', n));
  }
  /**
   * Work on one step for about `maxTransitions` sampled transitions: `{done, episodes, of,
   * transitions}` (see the binding's `stepPartial`; the step equals `step(1)` bit for bit).
   */
  stepPartial(maxTransitions) {
    return Simulation.#live(this).stepPartial(plain('the number of transitions', maxTransitions));
  }
  /**
   * Up to `n` steps within about `maxTransitions` sampled transitions in all: `{taken,
   * transitions, done, episodes, of}`, `done` false when the budget ended inside a step (left
   * under way for `stepPartial`); the steps equal `step(n)`'s bit for bit.
   */
  stepWithin(n, maxTransitions) {
    return Simulation.#live(this).stepWithin(plain('the number of steps', n), plain('the number of transitions', maxTransitions));
  }
  /** Drop the step `stepPartial` began (the run is as before it); true when there was one. */
  cancelStep() {
    return Simulation.#live(this).cancelStep();
  }
  /** Take up to `n` more steps of a replay (see `core.startReplay`); returns the steps left. */
  replay(n) {
    return Simulation.#live(this).replay(plain('the number of steps', n));
  }
  /**
   * Work on the replay for about `maxTransitions` transitions, at most one step a call:
   * `{done, episodes, of, transitions, left}` (see the binding's `replayPartial`; the replay
   * equals `replay(n)` bit for bit).
   */
  replayPartial(maxTransitions) {
    return Simulation.#live(this).replayPartial(plain('the number of transitions', maxTransitions));
  }
  /** Up to `n` replay steps within about `maxTransitions` transitions, as `stepWithin`: `{..., left}`. */
  replayWithin(n, maxTransitions) {
    return Simulation.#live(this).replayWithin(plain('the number of steps', n), plain('the number of transitions', maxTransitions));
  }
  replayRemaining() {
    return Simulation.#live(this).replayRemaining();
  }
  set(name, value) {
    return Simulation.#live(this).set(plain('the setting', name), plain('its value', value));
  }
  reset() {
    return Simulation.#live(this).reset();
  }
  /** A fresh seed for the episode stream, from the browser's entropy; returns the seed. */
  newSample() {
    return Simulation.#live(this).newSample(entropy());
  }
  selectCell(row, col) {
    return Simulation.#live(this).selectCell(plain('row', row), plain('column', col));
  }
  clearSelection() {
    return Simulation.#live(this).clearSelection();
  }
  /** The selected cell's index (row-major), or undefined when none is: the handle owns it. */
  selectedIndex() {
    return Simulation.#live(this).selectedIndex();
  }
  /** A new run from theta = 0 with this run's settings and `name` (world, features) set. */
  restartWith(name, value) {
    return new Simulation(MINT, Simulation.#live(this).restartWith(plain('the setting', name), plain('its value', value)));
  }
  /** "Show an episode": path `k` from the start under the policy shown (the binding's `episode`); the run is untouched. */
  episode(k) {
    return Simulation.#live(this).episode(plain("the episode's number", k));
  }
  /** Show the run as it stood at clock `k` (the run's own clock: the run again); see the binding's `seek`. */
  seek(k) {
    return Simulation.#live(this).seek(plain('the step', k));
  }
  /** Make the step shown the run's end, dropping what came after; false at the end already. */
  continueHere() {
    return Simulation.#live(this).continueHere();
  }
  /** Take back the run's last change; the rest is a replay (`replay(n)`, `replayPartial`); false when there is none. */
  undo() {
    return Simulation.#live(this).undo();
  }
  link() {
    return Simulation.#live(this).link();
  }
  recipe() {
    return Simulation.#live(this).recipe();
  }
  /** The run's world as the file format's JSON text (`pglab world --world FILE` reads it). */
  worldJson() {
    return Simulation.#live(this).worldJson();
  }
  /** The run as CSV text, one row per step, replayed in the core (at most 100,000 steps). */
  csv() {
    return Simulation.#live(this).csv();
  }
  /** The view model; `withCells` false leaves out the object per cell (see `fields`). */
  snapshot(eventsAfter, withCells) {
    return Simulation.#live(this).snapshot(plain('eventsAfter', eventsAfter), plain('withCells', withCells));
  }
  /** What changes only with the world: `{rows, cols, start, terminals, walls, swapped, ...}`. */
  layout() {
    return Simulation.#live(this).layout();
  }
  /** The kept curves before the run's last resets: `[{begun, steps, returns, alignments}]`. */
  earlierCurves() {
    return Simulation.#live(this).earlierCurves();
  }
  /** Every cell's pi, A (4 a cell), d and V as fresh Float64Array copies: `{pi, adv, d, v}`. */
  fields() {
    return Simulation.#live(this).fields();
  }
  theta() {
    return Simulation.#live(this).theta();
  }
  stepCount() {
    return Simulation.#live(this).stepCount();
  }
  clock() {
    return Simulation.#live(this).clock();
  }

  /** The largest |theta_this - theta_other| against another live simulation of ours. */
  maxThetaDiff(other) {
    const raw = Simulation.#live(this);
    if (typeof other !== 'object' || other === null || !(#raw in other)) throw new TypeError('maxThetaDiff takes another pglab simulation');
    if (!other.#raw) throw new Error(`the other ${FREED.slice(5)}`);
    return raw.maxThetaDiff(other.#raw);
  }

  /** Free the wasm memory; later calls throw `FREED`. Freeing twice does nothing. */
  free() {
    if (typeof this !== 'object' || this === null || !(#raw in this)) throw new TypeError('not a pglab simulation');
    const raw = this.#raw;
    this.#raw = null;
    raw?.free();
  }
}

/** The stateless part of the module: its tables, its link codec, and new handles. */
export class Core {
  #mod;

  constructor(mod, mint) {
    if (mint !== MINT) throw new TypeError('the core comes from loadCore()');
    this.#mod = mod;
    /** [{name, title, story, world, features, settings}], in menu order. */
    this.presets = mod.presets();
    /** The built-in worlds and their recommended runs: [{name, title, purpose, story, world,
     * features, settings}], in menu order (choosing one starts its run). */
    this.worlds = mod.worlds();
    /** The knob table: [{name, key, label, help, live, kind, choices, slider, when, ...}]. */
    this.knobs = mod.knobs();
    /** The estimators with what each is: [{name, describe}]. */
    this.critics = mod.critics();
    this.byName = new Map(this.knobs.map((k) => [k.name, k]));
  }

  preset(name) {
    return this.presets.find((p) => p.name === name) ?? null;
  }

  /** A built-in world's row of `worlds` by name, or null. */
  world(name) {
    return this.worlds.find((w) => w.name === name) ?? null;
  }

  /** A row of the knob table by name, or null. */
  knob(name) {
    return this.byName.get(name) ?? null;
  }

  /** A knob's label on the page (its name when the table has no such knob). */
  label(name) {
    return this.knob(name)?.label ?? String(name);
  }

  /** The label of a choice of a knob (the value itself when the table has no such choice). */
  choiceLabel(name, value) {
    return this.knob(name)?.choices.find((c) => c.value === value)?.label ?? String(value);
  }

  /**
   * Read a permalink query with the core's codec: `{recipe, notices}`, `recipe` the run
   * description (JSON text) or null when the query names no run. Never throws.
   */
  readLink(query, knownKeys = [], maxSteps = undefined) {
    if (typeof query !== 'string') return { recipe: null, notices: ['the link must be text'] };
    try {
      return this.#mod.readLink(query, copiedNames('known keys', knownKeys), plain('maxSteps', maxSteps));
    } catch (e) {
      return { recipe: null, notices: [message(e)] };
    }
  }

  /**
   * Read a link's side-by-side part with the core's codec: `{setups: [{preset, knobs}],
   * notices}` (at most four setups; `knobs` as `[key, value]` pairs), or null when the query
   * has none. Never throws.
   */
  readCompare(query) {
    if (typeof query !== 'string') return null;
    try {
      return this.#mod.readCompare(query);
    } catch (e) {
      return { setups: [], notices: [message(e)] };
    }
  }

  /** The `compare=...` part of a link for these setups (the core's codec). */
  compareLink(setups) {
    return this.#mod.compareLink(JSON.stringify(setups.map(({ preset, knobs }) => ({ preset, knobs }))));
  }

  /** One setup's run as a link of its own: `preset=P&KEY=VALUE...` (the core's codec). */
  setupQuery(setup) {
    return this.#mod.setupQuery(JSON.stringify({ preset: setup.preset, knobs: setup.knobs }));
  }

  /**
   * Check a world file's text without starting a run: `{ok, message, cell, world}`, `world`
   * the core's text of a world that can run, else `message` (why not) and `cell` (the
   * `[row, col]` it is about, or null). Never throws.
   */
  checkWorld(json) {
    if (typeof json !== 'string') return { ok: false, message: 'a world file is text', cell: null, world: null };
    try {
      return this.#mod.checkWorld(json);
    } catch (e) {
      return { ok: false, message: message(e), cell: null, world: null };
    }
  }

  /** A new run of the named preset (`seed` optional). Throws on a bad name or seed. */
  simulation(preset, seed = undefined) {
    return new Simulation(MINT, new this.#mod.Simulation(plain('preset', preset), plain('seed', seed)));
  }

  /** A run rebuilt from its description (JSON text), all steps taken. Throws on a bad one. */
  fromRecipe(json) {
    return new Simulation(MINT, this.#mod.Simulation.fromRecipe(plain('the run description', json)));
  }

  /** A run at the start of its description, to be replayed with `replay(n)` in chunks. */
  startReplay(json) {
    return new Simulation(MINT, this.#mod.Simulation.startReplay(plain('the run description', json)));
  }

  /** A model with no run loaded yet. */
  model() {
    return new SimModel(this);
  }
}

/** One run: a `Simulation` handle and the bookkeeping to read it cheaply. */
export class SimModel {
  #sim = null;
  #destroyed = false;
  /** `{generation, layout}`: the layout of the handle of that generation. */
  #layout = null;
  /** The run's earlier curves (before its resets), read again when their key changes. */
  #earlier = null;

  constructor(core) {
    this.core = core;
    this.eventsSeen = 0;
    this.generation = 0; // bumps whenever a new handle replaces the old one
    this.lastGeneration = -1;
  }

  /** The current handle (a facade `Simulation`), or null before a load and after destroy. */
  get sim() {
    return this.#sim;
  }

  /** Why nothing can be done, or null when a run is loaded. */
  #why() {
    if (this.#destroyed) return FREED;
    return this.#sim ? null : 'no simulation loaded';
  }

  /** Load a preset; on error the old run stays. */
  load(name) {
    return this.replace(() => this.core.simulation(name));
  }

  /** Rebuild a run from its description (JSON text); on error the old run stays. */
  loadRecipe(json) {
    return this.replace(() => this.core.fromRecipe(json));
  }

  /** Begin replaying a run description; take its steps with `replay(n)`. */
  startReplay(json) {
    return this.replace(() => this.core.startReplay(json));
  }

  /** Swap in the handle `make()` builds, freeing the old one; a throw keeps the old run. */
  replace(make) {
    if (this.#destroyed) return FREED;
    let next;
    try {
      next = make();
    } catch (e) {
      return message(e);
    }
    if (!Simulation.is(next)) return 'a model holds only simulations made by the core';
    if (this.#destroyed) {
      // make() ran code that destroyed this model: do not bring it back.
      next.free();
      return FREED;
    }
    const was = this.selectedCell();
    this.#sim?.free();
    this.#sim = next;
    this.eventsSeen = 0;
    this.generation += 1;
    // The handle owns the inspected cell: a new one selects the same cell if its world has
    // it, else its start.
    const l = this.layout();
    const cell = was && was[0] < l.rows && was[1] < l.cols ? was : l.start;
    this.select([cell[0], cell[1]]);
    return null;
  }

  /** The inspected cell as `[row, col]`, or null when none is (read from the handle). */
  selectedCell() {
    if (!this.#sim || this.#sim.freed) return null;
    let i;
    try {
      i = this.#sim.selectedIndex();
    } catch {
      return null;
    }
    if (i === undefined || i === null) return null;
    const cols = this.layout().cols;
    return [Math.floor(i / cols), i % cols];
  }

  /** Call `fn(sim)`; a thrown error becomes the returned message. */
  attempt(fn) {
    const why = this.#why();
    if (why) return why;
    try {
      fn(this.#sim);
      return null;
    } catch (e) {
      return message(e);
    }
  }

  /**
   * Turn a knob of the table. A live knob changes the run from the next step; a run-level
   * one (world, features: they fix the number of parameters) starts a new run from theta = 0
   * with the current settings. Values go to the core as they are (a choice as a string, a
   * switch as a boolean, a number as a number); the core checks them.
   */
  set(name, value) {
    const knob = this.core.knob(name);
    if (knob && !knob.live) {
      const why = this.#why();
      if (why) return why;
      const sim = this.#sim;
      return this.replace(() => sim.restartWith(name, value));
    }
    return this.attempt((sim) => sim.set(name, value));
  }

  step(n = 1) {
    return this.attempt((sim) => sim.step(n));
  }

  /**
   * Work on one step for about `maxTransitions` transitions (see `Simulation.stepPartial`):
   * `{done, episodes, of, transitions}`, or the message of why not (a string: nothing
   * loaded, a bad argument, or a refused step, after which the run is as before the step).
   */
  stepPartial(maxTransitions) {
    return this.#progress((sim) => sim.stepPartial(maxTransitions));
  }

  /**
   * Work on the replay under way for about `maxTransitions` transitions (see
   * `Simulation.replayPartial`): `{done, episodes, of, transitions, left}`, or the message of
   * why not, as `stepPartial` says it.
   */
  replayPartial(maxTransitions) {
    return this.#progress((sim) => sim.replayPartial(maxTransitions));
  }

  /**
   * Up to `n` steps within about `maxTransitions` transitions (see `Simulation.stepWithin`):
   * `{taken, transitions, done, episodes, of}`, or the message of why not (a string; a refused
   * step keeps the steps before it).
   */
  stepWithin(n, maxTransitions) {
    return this.#progress((sim) => sim.stepWithin(n, maxTransitions));
  }

  /** The same for the replay under way (see `Simulation.replayWithin`): `{..., left}`. */
  replayWithin(n, maxTransitions) {
    return this.#progress((sim) => sim.replayWithin(n, maxTransitions));
  }

  /** `fn(sim)`'s progress object, or the message of why there is none (a string). */
  #progress(fn) {
    const why = this.#why();
    if (why) return why;
    try {
      return fn(this.#sim);
    } catch (e) {
      return message(e);
    }
  }

  /**
   * "Show an episode": the `k`-th path shown of this run (see `Simulation.episode`): `{seed,
   * horizon, moves, cells, actions, rewards, return, end, terminal}`, or the message of why
   * not (a string). Changes nothing in the run.
   */
  episode(k) {
    return this.#progress((sim) => sim.episode(k));
  }

  /** Drop the step under way, if any; true when there was one. */
  cancelStep() {
    if (!this.#sim) return false;
    try {
      return this.#sim.cancelStep();
    } catch {
      return false;
    }
  }
  reset() {
    return this.attempt((sim) => sim.reset());
  }
  newSample() {
    return this.attempt((sim) => sim.newSample());
  }
  /** Show the run at clock `k` (the timeline); the message of why not, or null. */
  seek(k) {
    return this.attempt((sim) => sim.seek(k));
  }
  /** "Continue from here" (see `Simulation.continueHere`). */
  continueHere() {
    return this.attempt((sim) => sim.continueHere());
  }
  /** "Undo" (see `Simulation.undo`). */
  undo() {
    return this.attempt((sim) => sim.undo());
  }

  /** Take up to `n` steps of the replay under way (nothing when none is). */
  replay(n) {
    return this.attempt((sim) => sim.replay(n));
  }

  /** Steps the replay under way still has to take (0 when none is). */
  get replayLeft() {
    return this.#sim ? this.#sim.replayRemaining() : 0;
  }

  /** Select `[row, col]` for the inspector, or clear the selection with null. */
  select(cell) {
    let row;
    let col;
    try {
      // Read the cell before the handle: a getter on it runs no code while the handle is in use.
      if (cell !== null && cell !== undefined) [row, col] = [cell[0], cell[1]];
    } catch (e) {
      return message(e);
    }
    return this.attempt((sim) => (cell !== null && cell !== undefined ? sim.selectCell(row, col) : sim.clearSelection()));
  }

  /** The permalink query of the run (no '?'), or "" when nothing is loaded. */
  link() {
    return this.#sim ? this.#sim.link() : '';
  }

  /** The run's world as the file format's JSON text, or null. */
  worldJson() {
    return this.#sim ? this.#sim.worldJson() : null;
  }

  /** The run description as the core's JSON text, or null. */
  recipe() {
    return this.#sim ? this.#sim.recipe() : null;
  }

  /** The run as CSV: `{csv}` (text, one row per step), or `{error}` (the message). */
  csv() {
    const why = this.#why();
    if (why) return { error: why };
    try {
      return { csv: this.#sim.csv() };
    } catch (e) {
      return { error: message(e) };
    }
  }

  /** theta, a Float64Array copy (empty when nothing is loaded). */
  theta() {
    return this.#sim ? this.#sim.theta() : new Float64Array(0);
  }

  /**
   * The largest |theta_a - theta_b| against another model, or null when there is nothing to
   * compare (a model without a run, not a model, or a different number of parameters).
   */
  maxThetaDiff(other) {
    if (typeof other !== 'object' || other === null || !(#sim in other)) return null;
    if (!this.#sim || !other.#sim) return null;
    try {
      return this.#sim.maxThetaDiff(other.#sim);
    } catch {
      return null;
    }
  }

  get stepCount() {
    return this.#sim ? this.#sim.stepCount() : 0;
  }

  /**
   * The run's world layout (`Simulation.layout`), read once per handle: a world changes only
   * with a new one. Throws when nothing is loaded.
   */
  layout() {
    const why = this.#why();
    if (why) throw new Error(why);
    if (this.#layout?.generation !== this.generation) this.#layout = { generation: this.generation, layout: this.#sim.layout() };
    return this.#layout.layout;
  }

  /**
   * The view model for one render: the core's snapshot with only the events not yet seen,
   * plus `eventsRestart` when a new handle replaced the old one (the log starts over and the
   * world may have changed), and `layout` (the world's, `layout()`). For a grid drawn from
   * arrays, `{cells: false, fields: true}` leaves out the object per cell and adds `fields`,
   * this step's typed arrays (`Simulation.fields`): copies, good until the next call.
   */
  view({ cells = true, fields = false } = {}) {
    const why = this.#why();
    if (why) throw new Error(why);
    const restart = this.lastGeneration !== this.generation;
    const layout = this.layout();
    const v = this.#sim.snapshot(restart ? 0 : this.eventsSeen, cells);
    this.lastGeneration = this.generation;
    this.eventsSeen = v.eventsTotal;
    v.eventsRestart = restart;
    v.layout = layout;
    v.fields = fields ? this.#sim.fields() : null;
    const key = `${this.generation}|${v.curvesKey}`;
    if (this.#earlier?.key !== key) this.#earlier = { key, curves: v.curvesKey ? this.#sim.earlierCurves() : [] };
    v.earlier = this.#earlier.curves;
    return v;
  }

  /** Free the handle; every later call says `FREED`. */
  destroy() {
    this.#destroyed = true;
    this.#sim?.free();
    this.#sim = null;
  }
}
