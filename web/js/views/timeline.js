// The timeline under the return curve: a scrub bar over every step of the run (the arrow
// keys move it a step, Page Up / Down further, Home and End to the ends), where it stands
// ("Viewing step 40 of 300" or "At the latest step"), "Continue from here", which makes the
// step shown the end of the run (the later steps and changes are dropped; the core's log
// says so), "Latest", back to the run's end, and "Undo", which takes back the run's last
// change (a Continue too: the core keeps what it dropped and replays back to it). While an
// earlier step is shown, Step, Play, Reset or a setting continue from it: the note says so
// before anything is dropped.

import { h, setAttr, setText, uniqueId } from '../dom.js';
import { count } from '../format.js';

export function createTimeline({ onSeek, onContinue, onLatest, onUndo }) {
  const noteId = uniqueId('pg-tl-note');
  const scrub = h('input', {
    type: 'range',
    class: 'pg-scrub',
    min: 0,
    max: 0,
    step: 1,
    value: 0,
    'aria-label': 'Timeline',
    'aria-describedby': noteId,
    oninput: () => onSeek(Number(scrub.value)),
  });
  const where = h('output', { class: 'pg-tl-where', 'aria-label': 'Timeline position', 'aria-live': 'polite' }, 'At the latest step, 0');
  const note = h('p', { class: 'pg-tl-note', id: noteId }, 'Drag the bar, click the curve or use the arrow keys to go back to any step.');
  const cont = h('button', { type: 'button', class: 'pg-btn pg-tl-continue', disabled: true, onclick: () => onContinue() }, 'Continue from here');
  const latest = h('button', { type: 'button', class: 'pg-btn pg-tl-latest', disabled: true, onclick: () => onLatest() }, 'Latest');
  const undo = h('button', { type: 'button', class: 'pg-btn pg-tl-undo', disabled: true, onclick: () => onUndo() }, 'Undo');
  const el = h(
    'div',
    { class: 'pg-timeline', role: 'group', 'aria-label': 'Timeline' },
    scrub,
    h('div', { class: 'pg-tl-row' }, where, h('div', { class: 'pg-tl-buttons' }, cont, latest, undo)),
    note,
  );

  /** Draw from a snapshot; `busy` while a replay runs (nothing to scrub yet). */
  function update(view, busy = false) {
    const n = view.runClock;
    const k = view.viewing ?? n;
    const past = view.viewing !== null && view.viewing !== undefined;
    setAttr(scrub, 'max', n);
    if (Number(scrub.value) !== k) scrub.value = String(k);
    setAttr(scrub, 'aria-valuetext', `step ${count(k)} of ${count(n)}`);
    scrub.disabled = busy || n === 0;
    setText(where, past ? `Viewing step ${count(k)} of ${count(n)}` : `At the latest step, ${count(n)}`);
    setAttr(where, 'data-viewing', past ? k : '');
    el.classList.toggle('pg-tl-past', past);
    cont.disabled = busy || !past;
    latest.disabled = busy || !past;
    undo.disabled = busy || !view.undoable;
    setText(
      note,
      past
        ? `Step, Play, Reset or a setting continue from step ${count(k)}, as Continue from here does: the ${count(n - k)} later steps and the changes after them are dropped. Latest goes back to step ${count(n)}.`
        : 'Drag the bar, click the curve or use the arrow keys to go back to any step. Undo takes back the last change.',
    );
  }

  return { el, update };
}
