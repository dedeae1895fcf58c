// Steps on a frame budget, however dear a step is. Cheap steps (a measured cost of at most
// FRAME_MS) are taken whole, as many to a frame as fit (pacing.js), and within a budget of
// sampled transitions (the core's `stepWithin`): a step that grows dear without warning (its
// episodes lengthen as the policy changes) is stopped inside, not after, and carried on in
// slices. A dearer step, or one whose cost is not known yet (the settings just changed), is
// taken cooperatively: the core's `stepPartial` samples whole episodes until a slice has
// simulated about as many transitions as fit the time left, and the step goes on in the next
// frame. The slices draw
// from the core's copy of the generator in episode order, so the step is the same, bit for
// bit, as one taken whole; until it is done the run shows the state before it.
//
// Why not a worker: the run lives in one wasm instance on the main thread (links, the
// element, the inspector all read it); slicing keeps every frame short without a second
// copy of the run to keep in step.

import { FRAME_MS, Pacer } from './pacing.js';

/** The clock's resolution assumed when a slice reads as taking no time. */
const TICK_MS = 0.1;
/** What a transition is assumed to cost before one is measured (a slow machine's wasm). */
const FIRST_GUESS_MS = 4e-4;
/** A slice is at most this many times the transitions of the last one. */
const GROWTH = 8;
/** The largest whole number the binding takes. */
const MAX_TRANSITIONS = Number.MAX_SAFE_INTEGER;

/**
 * How a Stepper takes steps: the run's own next steps. A replay (replay.js) passes its own:
 * `replayWithin`, `replayPartial` and the clock of its next change of settings (a chunk of
 * whole steps never runs past one, and the cost is measured afresh after it).
 */
export const RUN_STEPS = {
  within: (model, n, maxTransitions) => model.stepWithin(n, maxTransitions),
  partial: (model, maxTransitions) => model.stepPartial(maxTransitions),
  nextChange: () => Infinity,
};

export class Stepper {
  /** `model` is a SimModel (model.js); `steps` says how a step is taken (RUN_STEPS). */
  constructor(model, steps = RUN_STEPS) {
    this.model = model;
    this.steps = steps;
    /** Milliseconds per whole step (an upper bound), from the last one taken. */
    this.pacer = new Pacer();
    /** Milliseconds per sampled transition, measured; kept across settings (a machine's cost). */
    this.perTransition = null;
    this.lastSlice = 0;
    /** The step under way: `{episodes, of, workMs}`, or null. */
    this.pending = null;
  }

  /** The settings changed: a step may now cost anything, so its cost is measured again. */
  reset() {
    this.pacer.reset();
  }

  /**
   * Milliseconds a step costs, as far as is known: the last whole step's, or else the step
   * under way's work so far scaled to all its episodes; null before either.
   */
  get perStepMs() {
    if (this.pacer.perStep !== null) return this.pacer.perStep;
    const p = this.pending;
    return p && p.episodes > 0 ? (p.workMs * p.of) / p.episodes : null;
  }

  /**
   * The lowest cost a step has shown (ms): the cheapest chunk's, or the step under way's if
   * it is lower so far; null before either. What a replay's estimate rests on.
   */
  get cheapestStepMs() {
    const c = Math.min(this.pacer.cheapest ?? Infinity, this.perStepMs ?? Infinity);
    return c === Infinity ? null : c;
  }

  /** A step is known to fit a frame: take steps whole. */
  get cheap() {
    const per = this.pacer.perStep;
    return !this.pending && per !== null && per <= FRAME_MS;
  }

  /** A call into the core took `ms` for `transitions` sampled transitions: the cost of one. */
  #measure(ms, transitions) {
    if (transitions <= 0) return;
    this.perTransition = Math.max(ms, TICK_MS) / transitions;
    this.lastSlice = transitions;
  }

  /** Transitions that fit `ms` at the measured cost (at least one: a slice is one episode or more). */
  transitionsFor(ms) {
    const per = this.perTransition ?? FIRST_GUESS_MS;
    let n = Math.floor(ms / per);
    if (this.lastSlice > 0) n = Math.min(n, this.lastSlice * GROWTH);
    return Math.max(1, Math.min(n, MAX_TRANSITIONS));
  }

  /**
   * Spend about `ms` on up to `want` steps (`Infinity`: as many as fit); a step under way is
   * always carried on, even with `want` 0. At least one call into the core is made. Returns
   * `{taken, error}`: the steps completed, and the message of a refused step (the run is then
   * as before it, and the step under way is gone).
   */
  work(ms, want) {
    const t0 = performance.now();
    let taken = 0;
    let error = null;
    for (;;) {
      const left = Math.max(ms - (performance.now() - t0), 0);
      const sim = this.model.sim;
      const before = sim ? sim.clock() : 0;
      const change = this.steps.nextChange(before);
      if (this.cheap) {
        const n = Math.min(this.pacer.fit(left), want - taken, change - before);
        if (n <= 0) break;
        const c0 = performance.now();
        const w = this.steps.within(this.model, n, this.transitionsFor(Math.max(left, TICK_MS)));
        const c1 = performance.now();
        const done = sim && !sim.freed ? sim.clock() - before : 0;
        if (typeof w === 'string') error = w;
        else this.#measure(c1 - c0, w.transitions);
        if (typeof w !== 'string' && !w.done) {
          // The budget ran out inside a step: it was dearer than the ones before. It goes on
          // in slices, and its cost (this call's, an upper bound) is measured afresh.
          this.pending = { episodes: w.episodes, of: w.of, workMs: c1 - c0 };
          this.pacer.reset();
        } else if (done > 0) this.pacer.record(done, c1 - c0);
        // Past a change of settings a step may cost anything: measure it afresh.
        if (before + done === change) this.pacer.reset();
        taken += done;
        if (error || this.pending) break;
        // Another chunk while a step fits in what is left.
        if (ms - (c1 - t0) < (this.pacer.perStep ?? 0)) break;
      } else {
        if (!this.pending && taken >= want) break;
        const c0 = performance.now();
        const p = this.steps.partial(this.model, this.transitionsFor(Math.max(left, TICK_MS)));
        const c1 = performance.now();
        if (typeof p === 'string') {
          error = p;
          this.pending = null;
          break;
        }
        this.#measure(c1 - c0, p.transitions);
        const workMs = (this.pending?.workMs ?? 0) + (c1 - c0);
        if (p.done) {
          this.pending = null;
          // A replay's slice says done with no step when there was none left.
          const done = sim && !sim.freed ? sim.clock() - before : 0;
          if (done > 0) this.pacer.record(done, workMs);
          if (before + done === change) this.pacer.reset();
          taken += done;
          if (done === 0) break;
        } else {
          this.pending = { episodes: p.episodes, of: p.of, workMs };
        }
      }
      if (performance.now() - t0 >= ms) break;
    }
    return { taken, error };
  }

  /** Drop the step under way: its `{episodes, of}`, or null when there was none. */
  cancel() {
    const was = this.pending;
    this.pending = null;
    this.model.cancelStep();
    return was;
  }
}
