// A replay run in chunks (a link, a run file, an element's `steps`), paced as stepping.js
// paces the run's own steps: cheap steps whole with the core's `replay(n)`, as many to a
// frame as fit FRAME_MS; a step dearer than a frame (or of unknown cost) in slices of whole
// episodes with `replayPartial`, so a replay of steps that take seconds each still draws
// every frame. The slices are bit for bit the steps taken whole. A chunk never runs past a
// change of settings in the run description: what a step costs after a change (more
// episodes, a longer horizon) is measured afresh.

import { FRAME_MS } from './pacing.js';
import { Stepper } from './stepping.js';

/** The steps (clock values) where a run description changes its settings, in order. */
function changeSteps(json) {
  try {
    const steps = (JSON.parse(json).changes ?? []).map((c) => c.step).filter((s) => Number.isSafeInteger(s) && s > 0);
    return [...new Set(steps)].sort((a, b) => a - b);
  } catch {
    return [];
  }
}

/** How a replay takes its steps (see stepping.js's RUN_STEPS), with its changes at `changes`. */
function replaySteps(changes) {
  let next = 0;
  return {
    within: (model, n, maxTransitions) => model.replayWithin(n, maxTransitions),
    partial: (model, maxTransitions) => model.replayPartial(maxTransitions),
    /** The first change after `clock` (the clock only moves forward in a replay). */
    nextChange(clock) {
      while (next < changes.length && changes[next] <= clock) next += 1;
      return changes[next] ?? Infinity;
    },
  };
}

export class ReplayRun {
  /** `model` has just begun replaying `json` (SimModel.startReplay). */
  constructor(model, json) {
    this.model = model;
    this.total = model.sim.clock() + model.replayLeft;
    this.stepper = new Stepper(model, replaySteps(changeSteps(json)));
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

  /** The step under way, `{episodes, of}`, or null (steps are whole or cheap). */
  get pending() {
    return this.stepper.pending;
  }

  /** Milliseconds a step costs, as far as measured (null before anything is). */
  get perStepMs() {
    return this.stepper.perStepMs;
  }

  /** The lowest cost a step has shown, kept across the run's changes (null before any). */
  get cheapestStepMs() {
    return this.stepper.cheapestStepMs;
  }

  /** Replay for about `ms` (at least one call into the core); returns the steps completed. */
  run(ms = FRAME_MS) {
    const t0 = performance.now();
    const { taken, error } = this.stepper.work(ms, this.left);
    this.workMs += performance.now() - t0;
    if (error) this.error = error;
    return taken;
  }

  /** Milliseconds the rest would take at `per` ms a step (null when no cost is known yet). */
  estimateMs(per) {
    if (per == null) return null;
    return Math.max(this.left * per - (this.pending?.workMs ?? 0), 0);
  }
}
