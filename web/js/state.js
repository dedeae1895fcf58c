// The page state (STYLE 13): what only the page knows, in one object that every view of a
// widget reads (`update(view, page)`, beside the core's snapshot `view`). Every setting of
// the run lives in the core and is read from its snapshot, links are the core's too
// (model.js), and the inspected cell is the run handle's (the binding's selection, read as
// `view.selected` and `model.selectedCell()`): nothing here restates the run.

/** Playback speeds in steps per second; the last is "as fast as a frame allows". */
export const SPEEDS = [1, 2, 4, 8, 15, 30, 60, 120, 240, Infinity];
/**
 * How many times faster than its Speed the page plays: 1, unless a test set `pglabPace` (1 to
 * 100) on the window before the page loaded, so a walk through the tour does not wait out the
 * real playback (docs/testing.md). Where Play stops, and every number on the way, are the same.
 */
export const PACE = (() => {
  const p = Number(globalThis.pglabPace);
  return Number.isFinite(p) && p >= 1 && p <= 100 ? p : 1;
})();
export const DEFAULT_SPEED = 6; // 30 steps per second: the climb of true-gradient takes ~5 s

/** Most steps a link (or an element's `steps`) may ask the page to replay at once. */
export const PAGE_REPLAY_CAP = 100_000;

const isSpeed = (v) => Number.isInteger(v) && v >= 1 && v <= SPEEDS.length;

/**
 * A fresh page state:
 * - `playing`, `until` (the step at which Play stops by itself, or null), `speed` (a
 *   position of SPEEDS, 1-based): the widget's own clock;
 * - `showPlaying`: what the Play button shows (the widget's clock, or the clock it drives:
 *   the side by side's, set at each render);
 * - `logSteps` (the curve's step axis is logarithmic), `keysOpen` (the key list is shown);
 * - `busy`: a replay runs, so every control is disabled; `replay`: the replay's status
 *   ('running', 'stopped') or null;
 * - `stepping`: the step under way, `{episodes, of, cancel}`, or null; `stepWaiting`: the
 *   steps Step asked for are not all taken yet;
 * - `paced`: why Play takes fewer steps than asked ('' for no note);
 * - `share`: after Copy link, `{link, note}` (the link copied, the word beside the button);
 * - `status`: the error shown ('' for none); `notices`: what a link got wrong.
 */
export function createState({ speed } = {}) {
  return {
    playing: false,
    until: null,
    speed: isSpeed(speed) ? speed : DEFAULT_SPEED,
    showPlaying: false,
    logSteps: false,
    keysOpen: false,
    busy: false,
    replay: null,
    stepping: null,
    stepWaiting: false,
    paced: '',
    share: { link: '', note: '' },
    status: '',
    notices: [],
  };
}

/** Set the speed when it is one of SPEEDS' positions (1-based); returns whether it was. */
export function setSpeed(state, v) {
  if (!isSpeed(v)) return false;
  state.speed = v;
  return true;
}
