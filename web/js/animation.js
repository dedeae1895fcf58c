// An animation controller: one requestAnimationFrame loop that can be paused and destroyed,
// so a change never leaves a stale loop running.

/**
 * `tick(dtMs, now)` runs once per frame while started; returning `false` pauses the loop.
 * dt is 0 on the first frame after a start and capped, so a tab left in the background does
 * not come back with a burst of catch-up work.
 */
export function createAnimator(tick, { maxDt = 100 } = {}) {
  let raf = 0;
  let last = 0;
  let destroyed = false;

  function frame(now) {
    raf = 0;
    const dt = last ? Math.min(now - last, maxDt) : 0;
    last = now;
    const keep = tick(dt, now);
    if (keep !== false && !destroyed) raf = requestAnimationFrame(frame);
    else last = 0;
  }

  return {
    start() {
      if (destroyed || raf) return;
      last = 0;
      raf = requestAnimationFrame(frame);
    },
    pause() {
      if (raf) cancelAnimationFrame(raf);
      raf = 0;
      last = 0;
    },
    destroy() {
      this.pause();
      destroyed = true;
    },
    get running() {
      return raf !== 0;
    },
  };
}
