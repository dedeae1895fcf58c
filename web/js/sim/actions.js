// The widget's action reducer: one intent from a control, a key, the tour or a script
// (`{type, value}`) changes the page state and the run. The widget renders once after it
// (`dispatch`). Anything that changes the run ends a replay (its controls are disabled
// meanwhile, but a script or the article's tour may still ask), keeping the steps replayed so
// far, and drops a step under way; a step may cost anything afterwards, so its cost is
// measured again.

import { logText as episodeLog } from '../views/episode.js';
import * as saving from './saving.js';
import { setSpeed } from '../state.js';

/** Actions that leave the run as it is (they do not end a replay). */
export const KEEPS_RUN = new Set([
  'select',
  'speed',
  'copyLink',
  'downloadRun',
  'downloadCsv',
  'downloadImage',
  'logSteps',
  'keys',
  'stopReplay',
  'continueReplay',
  'dismissReplay',
  'pause',
  'cancelStep',
  'showEpisode',
]);
/** Actions that go on with a step under way (the others drop it first). */
export const KEEPS_STEP = new Set([...KEEPS_RUN, 'toggle', 'play', 'step', 'steps']);

/** Stop Play where it is (the clock stands still; a step asked for by Step goes on). */
function halt(w) {
  const st = w.state;
  st.playing = false;
  w.frames.animator.pause();
  st.paced = '';
}

/**
 * "Show an episode": walk the next path from the start under the policy of the step shown on
 * the grid (the core's, with a generator of its own seeded episode_seed(run seed, k), k the
 * paths shown so far: the run is not touched) and log its seed. The message of why not, or null.
 */
function showEpisode(w) {
  const k = w.episodesShown;
  const ep = w.model.episode(k);
  if (typeof ep === 'string') return ep;
  w.episodesShown = k + 1;
  const step = w.model.stepCount;
  w.grid.showEpisode(ep, step);
  w.log.add({ step, kind: 'episode', message: episodeLog(ep, k) });
  return null;
}

/**
 * Apply `action` to widget `w`. `step` and `steps` return a Promise of null when the steps
 * are taken, or of the message when they are not; the rest return nothing.
 */
export function apply(w, action) {
  const st = w.state;
  const v = action.value;
  let err = null;
  if (!KEEPS_STEP.has(action.type)) w.frames.drop(action);
  if (!KEEPS_RUN.has(action.type)) {
    w.replays.end();
    w.stepper.reset();
    st.until = null;
  }
  switch (action.type) {
    case 'preset':
      w.loadPreset(v);
      break;
    case 'toggle':
      if (w.transport) return apply(w, { type: w.transport.playing() ? 'pause' : 'play' });
      return apply(w, { type: st.playing ? 'pause' : 'play' });
    case 'play':
      if (w.transport) {
        w.transport.play();
        break;
      }
      // `until`: Play stops by itself at that step (the article's tour pauses at the moment
      // its text describes); a plain Play runs on.
      st.playing = true;
      st.until = Number.isInteger(action.until) && action.until > w.model.stepCount ? action.until : null;
      w.frames.start();
      break;
    case 'pause':
      if (w.transport) {
        w.transport.pause();
        break;
      }
      st.playing = false;
      st.until = null;
      st.paced = '';
      // Play's own step under way goes with it; steps asked for by Step go on.
      if (w.frames.owed === 0) {
        w.frames.drop({ type: 'pause' });
        w.frames.animator.pause();
      }
      break;
    case 'step':
      // One step at a time from the button: a click while one is under way does nothing.
      if (w.frames.owed === 0) return w.frames.request(1);
      return Promise.resolve(null);
    case 'steps':
      return w.frames.request(v);
    case 'cancelStep':
      w.frames.drop({ type: 'cancelStep' });
      break;
    case 'reset':
      err = w.model.reset();
      break;
    case 'seek':
      // Going back pauses Play: its next step would continue from the step shown.
      if (st.playing) halt(w);
      if (!w.replaying) err = w.model.seek(v);
      break;
    case 'continueHere':
      err = w.model.continueHere();
      break;
    case 'undo':
      // The rest after the checkpoint is replayed like a link: in chunks, with Stop.
      err = w.model.undo();
      if (!err && w.model.replayLeft > 0) w.replays.run(w.model.recipe(), { source: 'the run without its last change', budget: false });
      break;
    case 'newSample':
      err = w.model.newSample();
      break;
    case 'set': {
      // A knob of the table; world and features start a new run (a new handle), whose
      // curve and log begin with the change that made it (the new run cannot know it).
      const generation = w.model.generation;
      const from = w.lastView ? w.lastView[action.name] : null;
      err = w.model.set(action.name, v);
      if (!err && w.model.generation !== generation) {
        const shown = (x) => (typeof x === 'string' && !x.startsWith('{') ? w.core.choiceLabel(action.name, x) : 'a world of its own');
        const label = `${w.core.label(action.name)}: ${shown(from)} \u2192 ${shown(v)} (a new run from \u03b8 = 0)`;
        const value = typeof v === 'string' ? v.slice(0, 40) : String(v);
        w.runMark = { generation: w.model.generation, clock: 0, kind: 'set', knob: action.name, value, label, logged: false };
      }
      break;
    }
    case 'logSteps':
      st.logSteps = Boolean(v);
      break;
    case 'keys':
      st.keysOpen = v === undefined ? !st.keysOpen : Boolean(v);
      break;
    case 'downloadCsv':
      saving.downloadCsv(w);
      break;
    case 'downloadImage':
      saving.downloadImage(w);
      break;
    case 'speed':
      setSpeed(st, v);
      break;
    case 'copyLink':
      saving.copyLink(w);
      break;
    case 'downloadRun':
      saving.downloadRun(w);
      break;
    case 'openRun':
      saving.openRun(w, v);
      break;
    case 'stopReplay':
      w.replays.stop('user');
      break;
    case 'continueReplay':
      w.replays.resume();
      break;
    case 'dismissReplay':
      if (w.replays.current?.status === 'stopped') w.replays.end();
      break;
    case 'showEpisode':
      err = showEpisode(w);
      break;
    case 'select':
      // The run's handle owns the selected cell (the inspector reads it from the snapshot).
      err = w.model.select(v);
      break;
    default:
      err = `unknown action ${action.type}`;
  }
  if (err) w.fail(err);
  else if (!KEEPS_RUN.has(action.type) && action.type !== 'openRun') w.clearStatus();
  return undefined;
}
