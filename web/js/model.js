// The one facade over the WebAssembly binding (STYLE 16): nothing else on the page imports
// pkg/. It loads the module once per page, reads the core's tables (presets, knobs), reads
// links with the core's codec, and owns the `Simulation` handles. It holds no math: every
// number comes from the core's snapshot. A call that can fail returns an error message
// instead of throwing, and the handle keeps its last good state.

let ready = null;

function message(e) {
  return e instanceof Error ? e.message : String(e);
}

/** The core (a `Core`), loaded once per page and shared by every widget. */
export function loadCore() {
  if (!ready) {
    ready = import('../pkg/pglab_wasm.js').then(async (mod) => {
      await mod.default({ module_or_path: new URL('../pkg/pglab_wasm_bg.wasm', import.meta.url) });
      return new Core(mod);
    });
    // A failed load may be retried (e.g. after a network blip).
    ready.catch(() => {
      ready = null;
    });
  }
  return ready;
}

/** The stateless part of the module: its tables and its link codec. */
export class Core {
  constructor(mod) {
    this.mod = mod;
    /** [{name, title, story, world, features, settings}], in menu order. */
    this.presets = mod.presets();
    /** The knob table: [{name, key, label, help, live, kind, choices, slider, ...}]. */
    this.knobs = mod.knobs();
    this.byName = new Map(this.knobs.map((k) => [k.name, k]));
  }

  preset(name) {
    return this.presets.find((p) => p.name === name) ?? null;
  }

  /** A row of the knob table by name, or null. */
  knob(name) {
    return this.byName.get(name) ?? null;
  }

  /** A knob's label on the page (its name when the table has no such knob). */
  label(name) {
    return this.knob(name)?.label ?? name;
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
    try {
      return this.mod.readLink(String(query ?? ''), knownKeys, maxSteps);
    } catch (e) {
      return { recipe: null, notices: [message(e)] };
    }
  }

  /** A model with no run loaded yet. */
  model() {
    return new SimModel(this);
  }
}

/** One run: a `Simulation` handle and the bookkeeping to read it cheaply. */
export class SimModel {
  constructor(core) {
    this.core = core;
    this.sim = null;
    this.eventsSeen = 0;
    this.generation = 0; // bumps whenever a new handle replaces the old one
    this.lastGeneration = -1;
  }

  /** Load a preset; on error the old run stays. */
  load(name) {
    return this.replace(() => new this.core.mod.Simulation(String(name)));
  }

  /** Rebuild a run from its description (JSON text); on error the old run stays. */
  loadRecipe(json) {
    return this.replace(() => this.core.mod.Simulation.fromRecipe(json));
  }

  /** Swap in the handle `make()` builds, freeing the old one; a throw keeps the old run. */
  replace(make) {
    try {
      const next = make();
      this.sim?.free();
      this.sim = next;
      this.eventsSeen = 0;
      this.generation += 1;
      return null;
    } catch (e) {
      return message(e);
    }
  }

  /** Call `fn(sim)`; a thrown error becomes the returned message. */
  attempt(fn) {
    if (!this.sim) return 'no simulation loaded';
    try {
      fn(this.sim);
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
      if (!this.sim) return 'no simulation loaded';
      const sim = this.sim;
      return this.replace(() => sim.restartWith(name, value));
    }
    return this.attempt((sim) => sim.set(name, value));
  }

  step(n = 1) {
    return this.attempt((sim) => sim.step(n));
  }
  reset() {
    return this.attempt((sim) => sim.reset());
  }
  newSample() {
    return this.attempt((sim) => sim.newSample());
  }
  /** Select `[row, col]` for the inspector, or clear the selection with null. */
  select(cell) {
    return this.attempt((sim) => (cell ? sim.selectCell(cell[0], cell[1]) : sim.clearSelection()));
  }

  /** The permalink query of the run (no '?'), or "" when nothing is loaded. */
  link() {
    return this.sim ? this.sim.link() : '';
  }

  /** The run description as the core's JSON text, or null. */
  recipe() {
    return this.sim ? this.sim.recipe() : null;
  }

  /** theta, a Float64Array copy (empty when nothing is loaded). */
  theta() {
    return this.sim ? this.sim.theta() : new Float64Array(0);
  }

  /** The largest |theta_a - theta_b| against another model, or null when K differs. */
  maxThetaDiff(other) {
    if (!this.sim || !other?.sim) return null;
    try {
      return this.sim.maxThetaDiff(other.sim);
    } catch {
      return null;
    }
  }

  get stepCount() {
    return this.sim ? this.sim.stepCount() : 0;
  }

  /**
   * The view model for one render: the core's snapshot with only the events not yet seen,
   * plus `eventsRestart` when a new handle replaced the old one (the log starts over and the
   * world may have changed).
   */
  view() {
    const restart = this.lastGeneration !== this.generation;
    const v = this.sim.snapshot(restart ? 0 : this.eventsSeen);
    this.lastGeneration = this.generation;
    this.eventsSeen = v.eventsTotal;
    v.eventsRestart = restart;
    return v;
  }

  destroy() {
    this.sim?.free();
    this.sim = null;
  }
}
