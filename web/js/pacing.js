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
