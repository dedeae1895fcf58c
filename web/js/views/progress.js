// The replay box: while a replay runs, "Replaying step X of N" (with the episode of a step
// spread over frames: "Replaying step 2 of 3, episode 400 of 1 000"), a progress bar and Stop;
// once it stopped short, why and where, with Continue and Dismiss. Hidden otherwise.

import { h, setAttr, setText } from '../dom.js';
import { count } from '../format.js';

export function createProgress({ onStop, onContinue, onDismiss }) {
  const text = h('span', { class: 'pg-replay-text' });
  const bar = h('progress', { class: 'pg-replay-bar', max: 1, value: 0 });
  const stop = h('button', { type: 'button', class: 'pg-btn pg-replay-stop', onclick: onStop }, 'Stop');
  const more = h('button', { type: 'button', class: 'pg-btn pg-replay-continue', onclick: onContinue }, 'Continue replay');
  const dismiss = h('button', { type: 'button', class: 'pg-btn pg-dismiss', onclick: onDismiss }, 'Dismiss');
  // The box is announced when it appears and when the replay stops, not on every frame.
  const said = h('span', { class: 'pg-sr', role: 'status' });
  const el = h('div', { class: 'pg-replay', role: 'group', 'aria-label': 'Replay', hidden: true }, text, bar, stop, more, dismiss, said);
  setAttr(bar, 'aria-label', 'Replay progress');

  /** Does the box hold the focus (then a button that goes away hands it to one that stays)? */
  const focused = () => el.contains(el.getRootNode().activeElement);

  /**
   * Show the replay under way: `step` of `total` steps replayed and, when a step dearer than
   * a frame is under way (`pending`: {episodes, of}), that step and its episode.
   */
  function running(step, total, pending = null) {
    const first = el.hidden || el.dataset.state !== 'running';
    const keep = first && focused();
    el.hidden = false;
    el.dataset.state = 'running';
    const where = pending
      ? `step ${count(step + 1)} of ${count(total)}, episode ${count(pending.episodes)} of ${count(pending.of)}`
      : `step ${count(step)} of ${count(total)}`;
    setText(text, `Replaying ${where}`);
    const max = Math.max(total, 1);
    if (Number(bar.max) !== max) bar.max = max;
    bar.value = pending ? step + pending.episodes / Math.max(pending.of, 1) : step;
    setAttr(bar, 'aria-valuetext', where);
    bar.hidden = false;
    stop.hidden = false;
    more.hidden = true;
    dismiss.hidden = true;
    if (first) setText(said, `Replaying ${count(total)} steps`);
    if (keep) stop.focus();
  }

  /** Show why the replay stopped short (`canContinue`: the rest can still be replayed). */
  function stopped(message, canContinue) {
    const keep = focused();
    el.hidden = false;
    el.dataset.state = 'stopped';
    setText(text, message);
    bar.hidden = true;
    stop.hidden = true;
    more.hidden = !canContinue;
    dismiss.hidden = false;
    setText(said, message);
    if (keep) (canContinue ? more : dismiss).focus();
  }

  function hide() {
    el.hidden = true;
    delete el.dataset.state;
    setText(said, '');
  }

  return { el, running, stopped, hide, stop };
}
