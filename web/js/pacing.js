// Work sized from measured cost, so the page stays responsive whatever the settings: a frame
// takes as many steps as fit its time slice, judged from what the last chunk cost. The clock
// of a page without cross-origin isolation ticks in 0.1 ms, so a chunk that reads as "no
// time at all" counts as one tick: the estimate is then an upper bound, never too low, and
// chunks grow from one step by at most GROWTH a time.

/** The longest a frame may spend stepping (a replay, or Play): room left to draw at 60 fps. */
export const FRAME_MS = 8;
/** Measured work a replay may take before it stops and says where (a link, a file, an element). */
export const REPLAY_BUDGET_MS = 5000;
/** The clock's resolution assumed when a chunk reads as taking no time. */
const TICK_MS = 0.1;
/** A chunk is at most this many times the last one (costs can climb as a policy changes). */
const GROWTH = 8;
/** The largest chunk (one call into the core). */
const MAX_CHUNK = 100_000;

export class Pacer {
  constructor() {
    /**
     * The lowest cost per step any chunk has shown (ms), kept across resets: a lower bound
     * on what a step can cost here, which one chunk that stalled (a busy machine, the
     * module's code compiling) does not raise. Null before any.
     */
    this.cheapest = null;
    this.reset();
  }

  /** Forget the measured cost (the settings changed: a step may now cost anything). */
  reset() {
    /** Milliseconds per step, from the last chunk (an upper bound); null before any. */
    this.perStep = null;
    this.lastChunk = 0;
  }

  /** How many steps fit in `ms` (at least one: a step is never refused for its cost). */
  fit(ms) {
    if (this.perStep === null) return 1;
    const n = Math.floor(ms / this.perStep);
    return Math.max(1, Math.min(n, MAX_CHUNK, Math.max(1, this.lastChunk) * GROWTH));
  }

  /** Record that `n` steps took `ms`. */
  record(n, ms) {
    if (n <= 0) return;
    this.perStep = Math.max(ms, TICK_MS) / n;
    this.lastChunk = n;
    this.cheapest = Math.min(this.cheapest ?? Infinity, this.perStep);
  }
}

/** A frame is late when it comes this many display intervals after the one before. */
const LATE = 1.5;
/** The display's interval is taken as at most a 60 Hz screen's, at least a 240 Hz one's. */
const MAX_INTERVAL_MS = 1000 / 60;
const MIN_INTERVAL_MS = 1000 / 240;
/** Two late frames this close together mean the frame is full; one alone is noise. */
const LATE_AGAIN = 10;

/**
 * The stepping time of a frame at full speed, fitted to the machine as it plays: it grows a
 * little while frames come at the display's rate and shrinks when they come late (two late
 * frames close together: the steps, the drawing and the browser's own work no longer fit a
 * frame; one alone is a collection or another program), so full speed takes as many steps as
 * still leave every frame drawn. The display's interval is the shortest gap seen between
 * frames. The budget never goes below `min`: where the drawing alone misses frames, fewer
 * steps would not bring them back, only slow the run.
 */
export class FrameBudget {
  constructor({ start = 5, min = 2.5, max = FRAME_MS, grow = 0.01, shrink = 0.8 } = {}) {
    Object.assign(this, { min, max, grow, shrink });
    /** Milliseconds of stepping the next frame may take. */
    this.ms = start;
    /** The display's frame interval as far as seen (ms). */
    this.interval = MAX_INTERVAL_MS;
    /** Frames since the last late one. */
    this.sinceLate = Infinity;
  }

  /** The frame now begun came `dt` ms after the one before (0: the first frame of a play). */
  observe(dt) {
    if (!(dt > 0)) return;
    this.interval = Math.max(MIN_INTERVAL_MS, Math.min(this.interval, dt));
    if (dt > LATE * this.interval) {
      if (this.sinceLate < LATE_AGAIN) this.ms = Math.max(this.min, this.ms * this.shrink);
      this.sinceLate = 0;
    } else {
      this.sinceLate += 1;
      this.ms = Math.min(this.max, this.ms + this.grow);
    }
  }
}
