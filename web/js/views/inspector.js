// The cell inspector: the selected cell's four move probabilities and advantages, d and V.

import { h, setAttr, setText } from '../dom.js';
import { fixed, signed } from '../format.js';

const MOVES = [
  ['up', '\u2191'],
  ['right', '\u2192'],
  ['down', '\u2193'],
  ['left', '\u2190'],
];

export function createInspector() {
  const title = h('h3', { class: 'pg-h' }, 'Cell inspector');
  const where = h('span', { class: 'pg-where' });
  const facts = h('dl', { class: 'pg-facts' });
  const dVal = h('dd', { 'data-field': 'd' });
  const vVal = h('dd', { 'data-field': 'v' });
  facts.append(
    h('div', null, h('dt', null, 'visits d(s)'), dVal),
    h('div', null, h('dt', null, 'value V(s)'), vVal),
  );
  const rows = MOVES.map(([name, glyph]) => {
    const prob = h('td', { class: 'pg-num', 'data-field': 'prob' });
    const probBar = h('span', { class: 'pg-bar-fill' });
    const adv = h('td', { class: 'pg-num', 'data-field': 'adv' });
    const advBar = h('span', { class: 'pg-dbar-fill' });
    const tr = h(
      'tr',
      { 'data-move': name },
      h('th', { scope: 'row' }, h('span', { class: 'pg-glyph', 'aria-hidden': 'true' }, glyph), ` ${name}`),
      prob,
      h('td', { class: 'pg-barcell', 'aria-hidden': 'true' }, h('span', { class: 'pg-bar' }, probBar)),
      adv,
      h('td', { class: 'pg-barcell', 'aria-hidden': 'true' }, h('span', { class: 'pg-dbar' }, advBar)),
    );
    return { tr, prob, probBar, adv, advBar };
  });
  const table = h(
    'table',
    { class: 'pg-moves' },
    h(
      'thead',
      null,
      h(
        'tr',
        null,
        h('th', { scope: 'col' }, 'Move'),
        h('th', { scope: 'col', class: 'pg-num' }, '\u03c0(a|s)'),
        h('th', { scope: 'col', 'aria-hidden': 'true' }),
        h('th', { scope: 'col', class: 'pg-num' }, 'A(s,a)'),
        h('th', { scope: 'col', 'aria-hidden': 'true' }),
      ),
    ),
    h('tbody', null, rows.map((r) => r.tr)),
  );
  const note = h('p', { class: 'pg-note' });
  const hint = h('p', { class: 'pg-hint' }, 'Click a cell, or tab into the grid and use the arrow keys.');
  const el = h('section', { class: 'pg-panel pg-inspector', 'aria-label': 'Cell inspector' }, h('div', { class: 'pg-panel-head' }, title, where), facts, table, note, hint);

  function update(view) {
    const c = view.selected === null || view.selected === undefined ? null : view.cells[view.selected];
    el.classList.toggle('pg-none', !c);
    if (!c) {
      setText(where, '');
      return;
    }
    const isStart = c.row === view.start[0] && c.col === view.start[1];
    setText(where, `(${c.row}, ${c.col})${isStart ? ' \u00b7 start' : c.kind === 'open' ? '' : ` \u00b7 ${c.kind}`}`);
    const live = c.probs.length === 4;
    el.classList.toggle('pg-terminal', !live);
    setText(dVal, live ? fixed(c.d, 3) : '0');
    setText(vVal, live ? signed(c.v, 4) : '0');
    // The favoured move, as on the grid: only when it stands out from the runner-up.
    let fav = -1;
    if (live) {
      fav = 0;
      for (let a = 1; a < 4; a++) if (c.probs[a] > c.probs[fav]) fav = a;
      const second = Math.max(...c.probs.filter((_, a) => a !== fav));
      if (!(c.probs[fav] - second > 1e-3)) fav = -1;
    }
    let aMax = 0;
    if (live) for (const x of c.adv) aMax = Math.max(aMax, Math.abs(x));
    rows.forEach((r, a) => {
      const p = live ? c.probs[a] : NaN;
      const A = live ? c.adv[a] : NaN;
      setText(r.prob, live ? fixed(p, 3) : '\u2014');
      setAttr(r.prob, 'data-value', live ? String(p) : '');
      setText(r.adv, live ? signed(A, 4) : '\u2014');
      setAttr(r.adv, 'data-value', live ? String(A) : '');
      r.probBar.style.width = `${live && Number.isFinite(p) ? (100 * p).toFixed(1) : 0}%`;
      const frac = live && aMax > 0 && Number.isFinite(A) ? A / aMax : 0;
      r.advBar.style.width = `${(50 * Math.abs(frac)).toFixed(1)}%`;
      r.advBar.style.left = frac < 0 ? `${(50 - 50 * Math.abs(frac)).toFixed(1)}%` : '50%';
      r.advBar.classList.toggle('pg-neg', frac < 0);
      r.tr.classList.toggle('pg-fav-row', a === fav);
    });
    if (c.kind === 'goal') setText(note, 'Entering this cell pays +1 and ends the episode, so it has no moves.');
    else if (c.kind === 'trap') setText(note, 'Entering this cell costs \u22121 and ends the episode, so it has no moves.');
    else if (c.kind === 'wall') setText(note, 'A wall: the agent cannot stand here.');
    else setText(note, 'A move with positive advantage beats the cell\u2019s average; the gradient turns it up.');
  }

  return { el, update };
}
