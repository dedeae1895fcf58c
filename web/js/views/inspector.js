// The cell inspector: for the selected cell and each move what the estimators see and what
// the last step did there. Columns: pi(a|s), Q(s, a), A(s, a), the critic's f_w(s, a) (when
// the step uses a critic), and g* and g_hat of the last step read per move (phi(s, a) . g,
// as "Show the step" draws them); then d(s) and V(s), and a small picture of which moves
// share a feature of the critic here. Every bar is on one scale for the whole grid (the
// core sends the largest |Q|, |A| or |f_w| and |g| over all cells), so cells compare.

import { h, s, setAttr, setText } from '../dom.js';
import { fixed, rewardText, signed, terminalText } from '../format.js';
import { favoured } from './favour.js';
import { attachTip } from './tip.js';

const MOVES = [
  ['up', '\u2191'],
  ['right', '\u2192'],
  ['down', '\u2193'],
  ['left', '\u2190'],
];
/** d(s) below this share of the grid's largest d counts as never visited. */
const NEGLIGIBLE_D = 1e-3;
/** Colours for shared critic components (a component no other move uses stays neutral). */
const SHARE_COLOURS = 4;

/** A bar centred at 0 for x in [-scale, scale]. */
function centredBar(fill, x, scale) {
  const frac = scale > 0 && Number.isFinite(x) ? Math.max(-1, Math.min(1, x / scale)) : 0;
  fill.style.width = `${(50 * Math.abs(frac)).toFixed(1)}%`;
  fill.style.left = frac < 0 ? `${(50 - 50 * Math.abs(frac)).toFixed(1)}%` : '50%';
  fill.classList.toggle('pg-neg', frac < 0);
}

/** A number cell with its bar below: `{td, bar}`. */
function valueCell(field, cls = '') {
  const fill = h('span', { class: `${field === 'prob' ? 'pg-bar-fill' : 'pg-dbar-fill'} pg-fill-${field}` });
  const text = h('span', { class: 'pg-val-text' });
  const td = h('td', { class: `pg-num ${cls}`.trim(), 'data-field': field }, text, h('span', { class: field === 'prob' ? 'pg-bar' : 'pg-dbar', 'aria-hidden': 'true' }, fill));
  return { td, text, fill };
}

export function createInspector() {
  const title = h('h3', { class: 'pg-h' }, 'Cell inspector');
  const where = h('span', { class: 'pg-where' });
  const facts = h('dl', { class: 'pg-facts' });
  const dVal = h('dd', { 'data-field': 'd' });
  const vVal = h('dd', { 'data-field': 'v' });
  // d(s) is a count, not a share: its tip says so (it can exceed 1).
  const dFact = h('div', null, h('dt', null, 'visits d(s)'), dVal);
  const vFact = h('div', null, h('dt', null, 'value V(s)'), vVal);
  facts.append(dFact, vFact);
  const dTip = attachTip(dFact.querySelector('dt'), {
    text: 'Expected discounted visits: how often an episode from the start is expected to be in this cell, a visit t moves in counting \u03b3^t. A count, not a probability: a cell the policy passes through again and again has more than 1.',
    describe: [],
    trigger: 'visits d(s)',
  });
  dTip.el.before(dTip.button);
  const vTip = attachTip(vFact.querySelector('dt'), {
    text: 'The return the policy expects from this cell on, discounted: the average of Q(s, a) over its moves, weighed by \u03c0(a|s).',
    describe: [],
    trigger: 'value V(s)',
  });
  vTip.el.before(vTip.button);
  const rows = MOVES.map(([name, glyph]) => {
    const cols = {
      prob: valueCell('prob'),
      q: valueCell('q'),
      adv: valueCell('adv'),
      fw: valueCell('fw', 'pg-fw'),
      gstar: valueCell('gstar', 'pg-gcol'),
      ghat: valueCell('ghat', 'pg-gcol'),
    };
    const tr = h(
      'tr',
      { 'data-move': name },
      h('th', { scope: 'row' }, h('span', { class: 'pg-glyph', 'aria-hidden': 'true' }, glyph), h('span', { class: 'pg-move-name' }, ` ${name}`)),
      Object.values(cols).map((c) => c.td),
    );
    return { tr, cols };
  });
  const head = (text, { class: cls = '', ...rest } = {}) => h('th', { scope: 'col', ...rest, class: `pg-num ${cls}`.trim() }, text);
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
        head('\u03c0(a|s)', { title: 'The probability of the move' }),
        head('Q(s,a)', { title: 'The expected discounted return after the move' }),
        head('A(s,a)', { title: 'Q(s,a) \u2212 V(s): how much better than the cell\u2019s average' }),
        head('f_w(s,a)', { class: 'pg-fw', title: 'The critic\u2019s estimate of A(s,a)' }),
        head('g*', { class: 'pg-gcol', title: 'The exact gradient of the last step, per move: \u03c6(s,a)\u00b7g*' }),
        head('g\u0302', { class: 'pg-gcol', title: 'The estimate the last step took, per move: \u03c6(s,a)\u00b7g\u0302' }),
      ),
    ),
    h('tbody', null, rows.map((r) => r.tr)),
  );
  // A narrow column scrolls the table sideways: the keyboard can reach the scroller too.
  const scroller = h('div', { class: 'pg-moves-scroll', tabindex: 0, role: 'region', 'aria-label': 'Moves of the inspected cell' }, table);
  const fwNote = h('p', { class: 'pg-note pg-fw-note' }, 'f_w is the critic\u2019s estimate of A (centred, as the step uses it); A and f_w share one bar scale.');
  const gNote = h('p', { class: 'pg-note pg-g-note' });
  // Which moves share a feature of the critic at this cell: the same colour, the same feature.
  const picture = s('svg', { class: 'pg-features-pic', viewBox: '-40 -40 80 80', 'aria-hidden': 'true', focusable: 'false' });
  const featureText = h('p', { class: 'pg-note pg-features-text' });
  const features = h('div', { class: 'pg-features pg-fw' }, picture, featureText);
  const note = h('p', { class: 'pg-note pg-turn-note' });
  const hint = h('p', { class: 'pg-hint' }, 'Click a cell, or tab into the grid and use the arrow keys.');
  const el = h('section', { class: 'pg-panel pg-inspector', 'aria-label': 'Cell inspector' }, h('div', { class: 'pg-panel-head' }, title, where), facts, scroller, fwNote, gNote, features, note, hint);
  let pictureKey = null;

  function update(view) {
    // The selected cell's own object: the snapshot carries it even when it leaves out the rest.
    const c = view.cell ?? null;
    el.classList.toggle('pg-none', !c);
    if (!c) {
      setText(where, '');
      return;
    }
    const isStart = c.row === view.start[0] && c.col === view.start[1];
    const kind = c.kind === 'terminal' ? terminalText(c) : c.kind === 'swapped' ? 'moves reversed' : c.kind === 'wall' ? 'wall' : '';
    setText(where, `(${c.row}, ${c.col})${[isStart ? 'start' : '', kind].filter(Boolean).map((t) => ` \u00b7 ${t}`).join('')}`);
    const live = c.probs.length === 4;
    const fw = live && Array.isArray(c.fw) && c.fw.length === 4 ? c.fw : null;
    const last = view.lastStep ?? null;
    const gs = live && last && c.gStar?.length === 4 ? c.gStar : null;
    const gh = live && last && c.gHat?.length === 4 ? c.gHat : null;
    el.classList.toggle('pg-terminal', !live);
    // No critic (the true gradient, sampled returns): no f_w column and no features picture.
    el.classList.toggle('pg-no-fw', !fw);
    setText(dVal, live ? fixed(c.d, 3) : '0');
    setAttr(dVal, 'data-value', live ? String(c.d) : '');
    setText(vVal, live ? signed(c.v, 4) : '0');
    setAttr(vVal, 'data-value', live ? String(c.v) : '');
    const { leader, tied } = live ? favoured(c.probs) : { leader: -1, tied: [] };
    const sc = view.scales ?? { q: 0, adv: 0 };
    const gScale = last ? last.scale : 0;
    const show = (col, x, ok, digits, scale) => {
      setText(col.text, ok ? signed(x, digits) : '\u2014');
      setAttr(col.td, 'data-value', ok ? String(x) : '');
      centredBar(col.fill, ok ? x : NaN, scale);
    };
    rows.forEach((r, a) => {
      const p = live ? c.probs[a] : NaN;
      setText(r.cols.prob.text, live ? fixed(p, 3) : '\u2014');
      setAttr(r.cols.prob.td, 'data-value', live ? String(p) : '');
      r.cols.prob.fill.style.width = `${live && Number.isFinite(p) ? (100 * p).toFixed(1) : 0}%`;
      show(r.cols.q, live ? c.q[a] : NaN, live, 3, sc.q);
      show(r.cols.adv, live ? c.adv[a] : NaN, live, 4, sc.adv);
      show(r.cols.fw, fw ? fw[a] : NaN, Boolean(fw), 4, sc.adv);
      show(r.cols.gstar, gs ? gs[a] : NaN, Boolean(gs), 4, gScale);
      show(r.cols.ghat, gh ? gh[a] : NaN, Boolean(gh), 4, gScale);
      r.tr.classList.toggle('pg-fav-row', a === leader);
      r.tr.classList.toggle('pg-tie-row', tied.includes(a));
    });
    setText(gNote, last ? `g* and g\u0302: the step from step ${last.step} (${last.critic}) per move, \u03c6(s,a)\u00b7g, the change of that move\u2019s logit per unit step size; their bars share the grid\u2019s scale.` : 'g* and g\u0302 appear after the first step.');
    drawFeatures(fw ? view.criticFeatures : null);
    const unvisited = live && !(c.d > NEGLIGIBLE_D * view.dMax);
    const turn = unvisited
      ? `This cell is almost never visited (d = ${fixed(c.d, 6)}), so the gradient hardly moves it, whatever A says.`
      : 'A move with positive advantage beats the cell\u2019s average; the gradient turns it up.';
    if (c.kind === 'terminal') {
      const r = c.reward ?? 0;
      setText(note, r === 0 ? 'Entering this cell ends the episode (no reward of its own), so it has no moves.' : `Entering this cell ${r > 0 ? 'pays' : 'costs'} ${rewardText(r)} and ends the episode, so it has no moves.`);
    } else if (c.kind === 'wall') setText(note, 'A wall: the agent cannot stand here.');
    else if (c.kind === 'swapped') setText(note, `Moves are reversed here: up goes down, right goes left. ${turn}`);
    else setText(note, turn);
  }

  /**
   * Draw which moves share a feature of the critic here: four arms, at each arm's end one
   * dot per feature the move's x(s, a) uses; a feature two moves use has the same colour at
   * both, a feature of one move alone is grey.
   */
  function drawFeatures(cf) {
    const key = cf ? JSON.stringify(cf) : '';
    if (key === pictureKey) return;
    pictureKey = key;
    picture.replaceChildren();
    if (!cf) {
      featureText.textContent = '';
      return;
    }
    const users = new Map(); // component -> moves using it
    cf.moves.forEach((list, a) => list.forEach((i) => users.set(i, [...(users.get(i) ?? []), a])));
    const colour = new Map();
    for (const [i, moves] of users) if (moves.length > 1) colour.set(i, colour.size % SHARE_COLOURS);
    const dirs = [
      [0, -1],
      [1, 0],
      [0, 1],
      [-1, 0],
    ];
    picture.append(s('circle', { class: 'pg-fp-hub', r: 3 }));
    cf.moves.forEach((list, a) => {
      const [dx, dy] = dirs[a];
      picture.append(s('line', { class: 'pg-fp-arm', x1: 0, y1: 0, x2: dx * 20, y2: dy * 20 }));
      list.forEach((i, k) => {
        // Dots side by side across the arm's end.
        const off = (k - (list.length - 1) / 2) * 9;
        const cx = dx * 27 + (dy !== 0 ? off : 0);
        const cy = dy * 27 + (dx !== 0 ? off : 0);
        const shared = colour.has(i);
        picture.append(s('circle', { class: shared ? `pg-fp-dot pg-fp-c${colour.get(i)}` : 'pg-fp-dot pg-fp-own', cx, cy, r: 4, 'data-component': i }));
      });
    });
    featureText.textContent = featureSentence(cf, users);
  }

  return { el, update };
}

/** What the picture says, in words: which moves the critic cannot tell apart here. */
function featureSentence(cf, users) {
  const name = (a) => MOVES[a][0];
  const what =
    cf.basis === 'score'
      ? `The critic\u2019s features here: the compatible features \u03c8 = \u03c6 \u2212 E\u03c0[\u03c6], built from the policy\u2019s (${cf.features}) \u03c6(s,a) drawn here.`
      : `The critic\u2019s features here (${cf.basis}, not the score).`;
  const same = [];
  for (let a = 0; a < 4; a++) {
    for (let b = a + 1; b < 4; b++) {
      if (cf.moves[a].length && cf.moves[a].join() === cf.moves[b].join()) same.push(`${name(a)} from ${name(b)}`);
    }
  }
  if (same.length) return `${what} Same colour, same feature: it cannot tell ${same.join(', nor ')} here.`;
  const shared = [...users.values()].filter((m) => m.length > 1);
  if (shared.length) return `${what} Same colour, same feature: ${shared.map((m) => m.map(name).join(' and ')).join('; ')} share one.`;
  return `${what} No two moves share a feature at this cell (grey: a move\u2019s own).`;
}
