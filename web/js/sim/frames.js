// The widget's frame loop: the steps asked for and not taken yet (Step, the `steps` action,
// `advance(n)`), Play's steps at its speed, and one render a frame. Work is paced by its
// measured cost (pacing.js, stepping.js): as many whole steps in a frame as fit FRAME_MS, and
// a step that alone costs more than that (or whose cost is not known yet) is spread over
// frames in slices of whole episodes, with its progress in the page state (`stepping`: the
// Step button marked busy, "Sampling episode 3 200 of 10 000"). Pause (during Play), Cancel
// step or any change of the run drops a step under way, which the log says, and the run is
// exactly as before it. Out of view, Play takes no steps (the button still says Pause),
// unless the widget's pinned bar shows it (a phone's, while the article scrolls).

import { createAnimator } from '../animation.js';
import { count, stepCost } from '../format.js';
import { FRAME_MS, FrameBudget } from '../pacing.js';
import { PACE, SPEEDS } from '../state.js';

/** Most steps one `steps` action or `advance(n)` asks for (the binding's limit a call). */
export const MAX_STEPS_ASKED = 1_000_000;

export class FrameLoop {
  /** `w` is the widget (its model, stepper, page state, log, fail, render and notify). */
  constructor(w, { pauseOffscreen = true } = {}) {
    this.w = w;
    this.stepCarry = 0;
    /** Steps asked for (Step, `steps`, `advance`) and not taken yet, and who waits for them. */
    this.owed = 0;
    this.stepsTaken = 0;
    this.waiters = [];
    this.animator = createAnimator((dt) => this.tick(dt));
    /** Full speed's stepping time a frame, fitted to this machine as it plays (pacing.js). */
    this.fullSpeed = new FrameBudget();
    // Out of view, Play stands still (the button still says Pause): nobody watches the steps,
    // and the page's other work gets the frames. Steps asked for (Step, a link) go on.
    this.inView = true;
    this.viewWatch =
      pauseOffscreen && typeof IntersectionObserver === 'function'
        ? new IntersectionObserver((entries) => {
            // A widget pinned to the screen (the phone's pinned bar) is still watched.
            const seen = w.seen(entries[entries.length - 1].isIntersecting);
            if (seen === this.inView) return;
            this.inView = seen;
            w.root.dataset.offscreen = String(!seen);
            if (seen && w.state.playing) {
              this.stepCarry = 0;
              this.animator.start();
            }
          })
        : null;
  }

  /** Watch whether `el` is in view (Play stands still while it is not). */
  observe(el) {
    this.viewWatch?.observe(el);
  }

  /** Play from now: the carry of a fractional step starts afresh. */
  start() {
    this.stepCarry = 0;
    this.animator.start();
  }

  /**
   * Ask for `n` more steps: a frame's worth now, the rest between frames (stepping.js).
   * Returns a Promise of null when they are taken, or of the message when they are not.
   */
  request(n) {
    const w = this.w;
    if (!(Number.isInteger(n) && n >= 0 && n <= MAX_STEPS_ASKED)) {
      const err = `the number of steps must be a whole number from 0 to ${count(MAX_STEPS_ASKED)}`;
      w.fail(err);
      return Promise.resolve(err);
    }
    if (!w.model.sim) return Promise.resolve(w.model.step(n));
    w.clearStatus();
    this.owed += n;
    const target = this.stepsTaken + this.owed;
    const done = new Promise((resolve) => this.waiters.push({ target, resolve }));
    this.stepFrame(FRAME_MS, 0);
    if (this.owed > 0 || w.stepper.pending) this.animator.start();
    this.showStepping();
    return done;
  }

  /**
   * One frame's stepping: the steps owed plus `playWant` for Play, within `ms`. Returns the
   * steps taken for Play (those beyond the owed ones).
   */
  stepFrame(ms, playWant) {
    const w = this.w;
    const want = this.owed + playWant;
    if (want <= 0 && !w.stepper.pending) return 0;
    const { taken, error } = w.stepper.work(ms, want);
    const forOwed = Math.min(taken, this.owed);
    this.owed -= forOwed;
    this.stepsTaken += taken;
    this.settle(null);
    if (error) w.fail(error);
    return taken - forOwed;
  }

  /** Resolve the waiters whose steps are all taken; with `message`, every one (dropped). */
  settle(message) {
    const keep = [];
    for (const x of this.waiters) {
      if (message !== null) x.resolve(message);
      else if (this.stepsTaken >= x.target) x.resolve(null);
      else keep.push(x);
    }
    this.waiters = keep;
  }

  /**
   * Drop the step under way and the steps owed, because of `action` (a change of the run,
   * Pause, Cancel step): the run is exactly as before that step, and the log says so.
   */
  drop(action) {
    const w = this.w;
    const was = w.stepper.pending ? w.stepper.cancel() : null;
    const owed = this.owed;
    this.owed = 0;
    const why = action.type === 'pause' ? 'Pause' : action.type === 'cancelStep' ? 'Cancel step' : 'a change of the run';
    if (was) {
      const left = owed > 1 ? ` (and ${count(owed - 1)} more asked for)` : '';
      w.log.add({ step: w.model.stepCount, kind: 'dropped', message: `${why} dropped the step under way at episode ${count(was.episodes)} of ${count(was.of)}${left}; the run is as it was before it.` });
    }
    this.settle(`${owed} step${owed === 1 ? ' was' : 's were'} not taken: ${why} came first`);
    this.showStepping();
  }

  /** After a failure: the step under way and the steps still asked for are not taken. */
  abandon(message) {
    const w = this.w;
    // A refused step already left the run as before it.
    if (w.stepper.pending) w.stepper.cancel();
    const owed = this.owed;
    this.owed = 0;
    if (owed > 0 || this.waiters.length) this.settle(message);
    this.showStepping();
  }

  /** The page state's step under way and Step's wait (shown by the controls). */
  showStepping() {
    const w = this.w;
    const p = w.stepper.pending;
    w.state.stepping = p ? { episodes: p.episodes, of: p.of, cancel: this.owed > 0 && !w.state.playing } : null;
    w.state.stepWaiting = this.owed > 0;
  }

  /** True while steps are asked for or a step is under way. */
  get stepping() {
    return this.owed > 0 || this.w.stepper.pending !== null;
  }

  /**
   * One animation frame of stepping: the steps owed (Step, `steps`, `advance`) and, during
   * Play, the steps its speed asks for, as many as fit the frame's time at the measured cost
   * of a step (at full speed, as many as fit), then one render. A step that alone costs more
   * than a frame goes on over several frames, with its progress shown.
   */
  tick(dt) {
    const w = this.w;
    if (w.destroyed) return false;
    const st = w.state;
    let playWant = 0;
    let rate = Infinity;
    if (st.playing && !this.inView) {
      // Scrolled away: no steps for Play (the observer starts the loop again).
      this.stepCarry = 0;
      if (!this.stepping) return false;
    }
    if (st.playing && this.inView) {
      rate = SPEEDS[st.speed - 1] * PACE;
      if (rate === Infinity) playWant = Infinity;
      else {
        this.stepCarry += (rate * dt) / 1000;
        // Never more than a tenth of a second's worth at once (no bursts after a stall).
        playWant = Math.min(Math.floor(this.stepCarry), Math.ceil(rate / 10));
      }
      if (st.until !== null) playWant = Math.max(0, Math.min(playWant, st.until - w.model.stepCount));
    }
    const fast = st.playing && this.inView && rate === Infinity && this.owed === 0;
    // At full speed, stepping stops when the frame's share is spent, so every frame is drawn.
    if (fast) this.fullSpeed.observe(dt);
    const forPlay = this.stepFrame(fast ? this.fullSpeed.ms : FRAME_MS, playWant);
    if (st.playing && this.inView && rate !== Infinity) this.stepCarry = Math.min(this.stepCarry - forPlay, 1);
    if (st.playing && st.until !== null && w.model.stepCount >= st.until && !w.stepper.pending) {
      st.playing = false;
      st.until = null;
      this.animator.pause();
    }
    const per = w.stepper.pacer.perStep;
    const dear = st.playing && per !== null && per > FRAME_MS;
    st.paced = dear ? `A step takes about ${stepCost(per)} at these settings, longer than a frame: Play spreads each step over several frames.` : '';
    this.showStepping();
    w.render();
    w.notify();
    return st.playing || this.stepping;
  }

  destroy() {
    this.animator.destroy();
    this.viewWatch?.disconnect();
    this.settle('this simulation was removed');
  }
}
