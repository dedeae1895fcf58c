// The cell inspector: the selected cell's four move probabilities and advantages A(s, a),
// beside them the critic's estimate f_w(s, a) of A (when the step uses a critic), and d and V.

import { h, setAttr, setText } from '../dom.js';
import { fixed, rewardText, signed, terminalText } from '../format.js';

const MOVES = [
  ['up', '\u2191'],
  ['right', '\u2192'],
  ['down', '\u2193'],
  ['left', '\u2190'],
];

/** A bar centred at 0 for x in [-scale, scale]. */
function centredBar(fill, x, scale) {
  const frac = scale > 0 && Number.isFinite(x) ? Math.max(-1, Math.min(1, x / scale)) : 0;
  fill.style.width = `${(50 * Math.abs(frac)).toFixed(1)}%`;
  fill.style.left = frac < 0 ? `${(50 - 50 * Math.abs(frac)).toFixed(1)}%` : '50%';
  fill.classList.toggle('pg-neg', frac < 0);
}

export function createInspector() {
  const title = h('h3', { class: 'pg-h' }, 'Cell inspector');
  const where = h('span', { class: 'pg-where' });
  const facts = h('dl', { class: 'pg-facts' });
  const dVal = h('dd', { 'data-field': 'd' });
  const vVal = h('dd', { 'data-field': 'v' });
  facts.append(h('div', null, h('dt', null, 'visits d(s)'), dVal), h('div', null, h('dt', null, 'value V(s)'), vVal));
  const rows = MOVES.map(([name, glyph]) => {
    const prob = h('td', { class: 'pg-num', 'data-field': 'prob' });
    const probBar = h('span', { class: 'pg-bar-fill' });
    const adv = h('td', { class: 'pg-num', 'data-field': 'adv' });
    const advBar = h('span', { class: 'pg-dbar-fill' });
    const fw = h('td', { class: 'pg-num pg-fw', 'data-field': 'fw' });
    const fwBar = h('span', { class: 'pg-dbar-fill pg-fw-fill' });
    const tr = h(
      'tr',
      { 'data-move': name },
      h('th', { scope: 'row' }, h('span', { class: 'pg-glyph', 'aria-hidden': 'true' }, glyph), ` ${name}`),
      prob,
      h('td', { class: 'pg-barcell', 'aria-hidden': 'true' }, h('span', { class: 'pg-bar' }, probBar)),
      adv,
      h('td', { class: 'pg-barcell', 'aria-hidden': 'true' }, h('span', { class: 'pg-dbar' }, advBar)),
      fw,
      h('td', { class: 'pg-barcell pg-fw', 'aria-hidden': 'true' }, h('span', { class: 'pg-dbar' }, fwBar)),
    );
    return { tr, prob, probBar, adv, advBar, fw, fwBar };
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
        h('th', { scope: 'col', class: 'pg-num pg-fw', title: 'The critic\u2019s estimate of A(s,a)' }, 'f_w(s,a)'),
        h('th', { scope: 'col', class: 'pg-fw', 'aria-hidden': 'true' }),
      ),
    ),
    h('tbody', null, rows.map((r) => r.tr)),
  );
  const fwNote = h('p', { class: 'pg-note pg-fw-note' }, 'f_w is the critic\u2019s estimate of A (centred, as the step uses it); the bars of A and f_w share one scale.');
  const note = h('p', { class: 'pg-note' });
  const hint = h('p', { class: 'pg-hint' }, 'Click a cell, or tab into the grid and use the arrow keys.');
  const el = h('section', { class: 'pg-panel pg-inspector', 'aria-label': 'Cell inspector' }, h('div', { class: 'pg-panel-head' }, title, where), facts, table, fwNote, note, hint);

  function update(view) {
    const c = view.selected === null || view.selected === undefined ? null : view.cells[view.selected];
    el.classList.toggle('pg-none', !c);
    if (!c) {
      setText(where, '');
      return;
    }
    const isStart = c.row === view.start[0] && c.col === view.start[1];
    const kind = c.kind === 'terminal' ? terminalText(c) : c.kind === 'swapped' ? 'moves reversed' : c.kind === 'wall' ? 'wall' : '';
    setText(where, `(${c.row}, ${c.col})${[isStart ? 'start' : '', kind].filter(Boolean).map((t) => ` \u00b7 ${t}`).join('')}`);
    const live = c.probs.length === 4;
    const fw = live && Array.isArray(view.selectedFw) && view.selectedFw.length === 4 ? view.selectedFw : null;
    el.classList.toggle('pg-terminal', !live);
    // No critic (the true gradient, sampled returns): no f_w column.
    el.classList.toggle('pg-no-fw', !fw);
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
    let scale = 0;
    if (live) for (const x of [...c.adv, ...(fw ?? [])]) if (Number.isFinite(x)) scale = Math.max(scale, Math.abs(x));
    rows.forEach((r, a) => {
      const p = live ? c.probs[a] : NaN;
      const A = live ? c.adv[a] : NaN;
      const f = fw ? fw[a] : NaN;
      setText(r.prob, live ? fixed(p, 3) : '\u2014');
      setAttr(r.prob, 'data-value', live ? String(p) : '');
      setText(r.adv, live ? signed(A, 4) : '\u2014');
      setAttr(r.adv, 'data-value', live ? String(A) : '');
      setText(r.fw, fw ? signed(f, 4) : '\u2014');
      setAttr(r.fw, 'data-value', fw ? String(f) : '');
      r.probBar.style.width = `${live && Number.isFinite(p) ? (100 * p).toFixed(1) : 0}%`;
      centredBar(r.advBar, A, scale);
      centredBar(r.fwBar, f, scale);
      r.tr.classList.toggle('pg-fav-row', a === fav);
    });
    if (c.kind === 'terminal') {
      const r = c.reward ?? 0;
      setText(note, r === 0 ? 'Entering this cell ends the episode (no reward of its own), so it has no moves.' : `Entering this cell ${r > 0 ? 'pays' : 'costs'} ${rewardText(r)} and ends the episode, so it has no moves.`);
    } else if (c.kind === 'wall') setText(note, 'A wall: the agent cannot stand here.');
    else if (c.kind === 'swapped') setText(note, 'Moves are reversed here: up goes down, right goes left. A move with positive advantage beats the cell\u2019s average; the gradient turns it up.');
    else setText(note, 'A move with positive advantage beats the cell\u2019s average; the gradient turns it up.');
  }

  return { el, update };
}

