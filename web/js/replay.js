// A replay run in chunks (a link, a run file, an element's `steps`): the core's
// startReplay/replay, paced so a frame never spends more than FRAME_MS on it. A chunk never
// runs past a change of settings in the run description: what a step costs after a change
// (more episodes, a longer horizon) is measured afresh, from one step.

import { FRAME_MS, Pacer } from './pacing.js';

/** The steps (clock values) where a run description changes its settings, in order. */
function changeSteps(json) {
  try {
    const steps = (JSON.parse(json).changes ?? []).map((c) => c.step).filter((s) => Number.isSafeInteger(s) && s > 0);
    return [...new Set(steps)].sort((a, b) => a - b);
  } catch {
    return [];
  }
}

export class ReplayRun {
  /** `model` has just begun replaying `json` (SimModel.startReplay). */
  constructor(model, json) {
    this.model = model;
    this.total = model.sim.clock() + model.replayLeft;
    this.changes = changeSteps(json);
    this.next = 0;
    this.pacer = new Pacer();
    /** Milliseconds spent replaying so far (measured, not wall time). */
    this.workMs = 0;
    /** The message of a refused step, if one ended the replay. */
    this.error = null;
  }

  /** Steps replayed so far (the run's clock). */
  get step() {
    return this.model.sim ? this.model.sim.clock() : 0;
  }

  get left() {
    return this.model.replayLeft;
  }

  get done() {
    return this.error !== null || this.left === 0;
  }

  /** Replay for up to `ms` (at least one step); returns the steps taken. */
  run(ms = FRAME_MS) {
    const sim = this.model.sim;
    let boundary;
    const cap = (n) => {
      const clock = sim.clock();
      while (this.next < this.changes.length && this.changes[this.next] <= clock) this.next += 1;
      boundary = this.changes[this.next];
      return boundary === undefined ? n : Math.max(1, Math.min(n, boundary - clock));
    };
    const work = (n) => {
      const before = sim.clock();
      const err = this.model.replay(n);
      const after = sim.clock();
      if (err) this.error = err;
      return { taken: after - before, stop: this.done, unknown: after === boundary };
    };
    const { steps, ms: spent } = this.pacer.slice(ms, work, cap);
    this.workMs += spent;
    return steps;
  }

  /** Milliseconds the rest would take at the last measured cost (null before any). */
  estimateMs() {
    return this.pacer.perStep === null ? null : this.left * this.pacer.perStep;
  }
}
