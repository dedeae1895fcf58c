// What only the page knows (STYLE 13): playing or not (and the step Play stops at), the playback speed, the inspected
// cell, whether the curve's step axis is logarithmic and whether the key list is open. Every setting of the run lives in the core and is read from its snapshot; links are
// the core's too (model.js). Nothing here restates a knob.

/** Playback speeds in steps per second; the last is "as fast as a frame allows". */
export const SPEEDS = [1, 2, 4, 8, 15, 30, 60, 120, 240, Infinity];
export const DEFAULT_SPEED = 6; // 30 steps per second: the climb of true-gradient takes ~5 s

/** Most steps a link (or an element's `steps`) may ask the page to replay at once. */
export const PAGE_REPLAY_CAP = 100_000;

const isSpeed = (v) => Number.isInteger(v) && v >= 1 && v <= SPEEDS.length;

/**
 * A fresh page state. `selected` is the inspected `[row, col]`, or null for the world's
 * start cell (resolved when a run loads).
 */
export function createState({ speed } = {}) {
  return {
    playing: false,
    until: null, // the step at which Play stops by itself, or null
    speed: isSpeed(speed) ? speed : DEFAULT_SPEED,
    selected: null,
    logSteps: false,
    keysOpen: false,
  };
}

/** Set the speed when it is one of SPEEDS' positions (1-based); returns whether it was. */
export function setSpeed(state, v) {
  if (!isSpeed(v)) return false;
  state.speed = v;
  return true;
}
