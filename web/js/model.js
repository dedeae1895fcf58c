// The model: one wasm `Simulation` handle and the bookkeeping to read it cheaply. It holds no
// math; every number comes from the core's snapshot. Every call that can fail returns an
// error message instead of throwing, and the handle keeps its last good state.

function message(e) {
  return e instanceof Error ? e.message : String(e);
}

export class SimModel {
  /** `core` is the initialised wasm module. */
  constructor(core) {
    this.core = core;
    this.sim = null;
    this.eventsSeen = 0;
    this.generation = 0; // bumps when a new handle replaces the old one
    this.presets = core.presets();
  }

  preset(name) {
    return this.presets.find((p) => p.name === name) ?? null;
  }

  /** Load a preset (optionally with a seed); on error the old run stays. */
  load(name, seed) {
    return this.replace(() => new this.core.Simulation(name, seed ?? undefined));
  }

  /** Rebuild a run from a recipe (a permalink); on error the old run stays. */
  loadRecipe(recipe) {
    return this.replace(() => this.core.Simulation.fromRecipe(recipe));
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

  /** What fixes the current run (for permalinks), or null. */
  recipe() {
    if (!this.sim) return null;
    try {
      return this.sim.recipe();
    } catch {
      return null;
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

  step(n = 1) {
    return this.attempt((sim) => sim.step(n));
  }
  setCritic(name) {
    return this.attempt((sim) => sim.setCritic(name));
  }
  setBaseline(on) {
    return this.attempt((sim) => sim.setBaseline(Boolean(on)));
  }
  setAlpha(a) {
    return this.attempt((sim) => sim.setAlpha(a));
  }
  setEpisodes(k) {
    return this.attempt((sim) => sim.setEpisodes(k));
  }
  setSeed(seed) {
    return this.attempt((sim) => sim.setSeed(seed));
  }
  reset() {
    return this.attempt((sim) => sim.reset());
  }
  newSample() {
    return this.attempt((sim) => sim.newSample());
  }
  select(cell) {
    return this.attempt((sim) => (cell ? sim.selectCell(cell[0], cell[1]) : sim.clearSelection()));
  }

  get stepCount() {
    return this.sim ? this.sim.stepCount() : 0;
  }

  /**
   * The view model for one render: the core's snapshot with only the events not yet seen,
   * plus `eventsRestart` when a new handle replaced the old one (the log starts over).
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
