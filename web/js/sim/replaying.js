// The widget's replays: a link, a run file, an element's `steps` or the rest of the run after
// an Undo is rebuilt between frames (replay.js), paced as Play is, with a progress box that
// names the step and, for a step spread over frames, its episode, and Stop. It stops where it
// is after REPLAY_BUDGET_MS of measured work, or at once when its first frame says the whole
// would take longer; Continue goes on (a step under way included). While it runs, the page
// state says so (`replay`, `busy`: every control disabled).

import { createAnimator } from '../animation.js';
import { count, duration, stepCost } from '../format.js';
import { FRAME_MS, REPLAY_BUDGET_MS } from '../pacing.js';
import { ReplayRun } from '../replay.js';
import { sentence } from './story.js';

export class Replays {
  /** `w` is the widget; `progress` the replay box (views/progress.js). */
  constructor(w, progress) {
    this.w = w;
    this.progress = progress;
    /** The replay under way or stopped short: {run, source, budgetMs, status, why}, or null. */
    this.current = null;
    this.animator = createAnimator(() => this.tick());
  }

  /** Page state and the root's data-replay attribute follow the replay's status. */
  #show(status) {
    const w = this.w;
    w.state.replay = status;
    w.state.busy = status === 'running';
    if (status) w.root.dataset.replay = status;
    else delete w.root.dataset.replay;
  }

  /**
   * Begin replaying a run description (JSON text): the first frame's worth now (a short
   * replay is then done before anything is drawn), the rest between frames. `budget: false`
   * replays to the end however long it takes (Stop still stops it). Returns an error
   * message, and then the old run stays.
   */
  begin(json, { source = this.w.source, budget = true } = {}) {
    const w = this.w;
    if (w.stepping) w.frames.drop({ type: 'replay' });
    const err = w.model.startReplay(json);
    if (err) return err;
    this.run(json, { source, budget });
    return null;
  }

  /** Replay what the model's handle has begun (a run description, or an undo's rest). */
  run(json, { source, budget }) {
    const w = this.w;
    w.stepper.reset();
    const run = new ReplayRun(w.model, json);
    this.current = { run, source, budgetMs: budget ? REPLAY_BUDGET_MS : Infinity, status: 'running', why: null, estimated: false };
    run.run(FRAME_MS);
    if (run.done) {
      this.finish();
      return;
    }
    this.showRunning();
  }

  /**
   * One frame of the replay under way. After the first (the slice before it also compiled
   * the module's code, so its cost says little), the estimate of the whole at the cheapest
   * cost a step has shown (so one chunk that stalled on a busy machine does not count as the
   * rule): a replay that would take longer than the budget even so stops at once and says so.
   * Steps that grow dear later are stopped by the measured budget.
   */
  tick() {
    const r = this.current;
    if (this.w.destroyed || !r || r.status !== 'running') return false;
    r.run.run(FRAME_MS);
    if (r.run.done) {
      this.finish();
      return false;
    }
    const estimate = r.estimated ? null : r.run.estimateMs(r.run.cheapestStepMs);
    r.estimated = true;
    if (estimate !== null && r.run.workMs + estimate > r.budgetMs) {
      this.stop('estimate');
      return false;
    }
    if (r.run.workMs > r.budgetMs) {
      this.stop('budget');
      return false;
    }
    this.progress.running(r.run.step, r.run.total, r.run.pending);
    this.w.render();
    return true;
  }

  /** Show the replay under way: progress, Stop, every other control disabled. */
  showRunning() {
    const w = this.w;
    const r = this.current;
    if (w.state.playing) {
      w.state.playing = false;
      w.frames.animator.pause();
    }
    this.#show('running');
    this.progress.running(r.run.step, r.run.total, r.run.pending);
    this.animator.start();
  }

  /** The replay reached its end (or a refused step ended it, which `fail` reports). */
  finish() {
    const w = this.w;
    const r = this.current;
    this.current = null;
    this.animator.pause();
    this.progress.hide();
    this.#show(null);
    if (r?.run.error) w.fail(`the replay stopped at step ${count(r.run.step)} of ${count(r.run.total)}: ${r.run.error}`);
    w.render();
    w.notify();
  }

  /**
   * Stop the replay where it is (`why`: 'user', 'budget' or 'estimate') and say so; the run is
   * then the first steps of its description, and Continue replays the rest.
   */
  stop(why) {
    const w = this.w;
    const r = this.current;
    if (!r || r.status !== 'running') return;
    r.status = 'stopped';
    r.why = why;
    this.animator.pause();
    this.#show('stopped');
    const { step, total } = r.run;
    // The cost a step is taken at: the cheapest shown when that is what stopped it, else the last.
    const per = why === 'estimate' ? r.run.cheapestStepMs : r.run.perStepMs;
    const est = r.run.estimateMs(per);
    const rest = est === null ? '' : ` The rest would take about ${duration(est)}.`;
    const steps = step === 0 ? 'the start' : step === 1 ? 'the first step' : `the first ${count(step)} steps`;
    const prefix = `this run is ${steps} of ${r.source}.`;
    let text;
    if (why === 'estimate') {
      text = `${sentence(r.source)} asks for ${count(total)} steps at about ${stepCost(per)} each: about ${duration(r.run.workMs + est)} of work, more than the ${duration(r.budgetMs)} a replay may take. It stopped at step ${count(step)}; ${prefix}`;
    } else if (why === 'budget') {
      text = `The replay stopped at step ${count(step)} of ${count(total)} after ${duration(r.run.workMs)} of work; ${prefix}${rest}`;
    } else {
      text = `The replay stopped at step ${count(step)} of ${count(total)}; ${prefix}${rest}`;
    }
    this.progress.stopped(text, true);
    w.render();
    w.notify();
  }

  /** Go on with a stopped replay, to its end (Stop still stops it). */
  resume() {
    const r = this.current;
    if (!r || r.status !== 'stopped' || this.w.model.replayLeft === 0) return;
    r.status = 'running';
    r.budgetMs = Infinity;
    r.run.stepper.reset();
    this.showRunning();
  }

  /**
   * Forget the replay (the run keeps the steps it replayed): the box goes, and the binding
   * ends the replay itself at the next step, setting or reset. A step the replay had under
   * way stays in the core: it is this run's next step, bit for bit, so a Step carries it on
   * and a change drops it.
   */
  end() {
    if (!this.current) return;
    this.current = null;
    this.animator.pause();
    this.progress.hide();
    this.#show(null);
  }

  /** True while a replay runs (not when it stopped short). */
  get running() {
    return this.current?.status === 'running';
  }

  destroy() {
    this.animator.destroy();
    this.current = null;
  }
}
