// The event log: newest first, appended from the events each snapshot has not shown yet. An
// event the core marks `merges` (the same setting changed again at the same step: one slider
// drag or key-repeat) replaces the line it follows, so one drag is one line, as it is one
// change of the run's description and its link.

import { h } from '../dom.js';
import { count } from '../format.js';

const KEEP = 200;

const ICON = { loaded: '\u25b8', optimal: '\u2605', changed: '\u21c4', reset: '\u21ba', 'new-sample': '\u2684', error: '!', dropped: '\u2715', branched: '\u2442', undone: '\u21b6', episode: '\u21dd' };

export function createLog() {
  const list = h('ol', { class: 'pg-log', 'aria-label': 'Event log', reversed: true });
  const empty = h('p', { class: 'pg-hint' }, 'Control changes, resets, new samples and reaching optimal are written here.');
  const el = h(
    'section',
    { class: 'pg-panel pg-log-panel' },
    h('div', { class: 'pg-panel-head' }, h('h3', { class: 'pg-h' }, 'Event log')),
    list,
    empty,
  );

  function add({ step, kind, message, setting = null, merges = false }) {
    const key = kind === 'changed' && setting ? `${step}|${setting}` : null;
    const top = list.firstElementChild;
    if (merges && key && top?.dataset.merge === key) {
      top.querySelector('.pg-ev-msg').textContent = message;
      return;
    }
    const li = h(
      'li',
      { class: `pg-ev pg-ev-${kind}`, 'data-kind': kind, 'data-merge': key },
      h('span', { class: 'pg-ev-icon', 'aria-hidden': 'true' }, ICON[kind] ?? '\u2022'),
      h('span', { class: 'pg-ev-step' }, `step ${count(step)}`),
      h('span', { class: 'pg-ev-msg' }, message),
    );
    list.prepend(li);
    while (list.childElementCount > KEEP) list.lastElementChild.remove();
  }

  function update(view) {
    if (view.eventsRestart) list.replaceChildren();
    for (const e of view.events) add(e);
    empty.hidden = list.childElementCount > 0;
  }

  return { el, update, add };
}
