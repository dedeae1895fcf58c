// "Show the step": the last step drawn on the grid, for grid.js.
//
// Per live cell and move, two arrows on one line beside that move's probability arrow (a
// pinwheel: each move's line is offset clockwise, so the four never cross): the exact g* as
// a ghost (an outline, faintly filled) and the estimate g_hat as a solid arrow. What is drawn per move is
// the core's per-pair reading of a parameter-space vector, phi(s, a) . g: how much the step
// turns that move's logit theta . phi(s, a), per unit step size (for tabular features, g's
// own (s, a) component, which for g* is d(s) pi(a|s) A(s, a)). An arrow pointing out turns
// the move up, one pointing in (head at the hub) turns it down; one length scale for the
// whole grid (the longest arrow is the largest |value|), so cells compare; a cell's arrows
// fade with its visitation d(s). Where g_hat turns a move the other way from g* it is drawn
// in the trap colour, so a biased critic or a noisy sample shows at a glance.
//
// For sampled returns, the first episodes behind the step as lines through the cells they
// visited, each slightly offset so they separate, and the episodes of the few steps before
// it fading out.

import { h, s } from '../dom.js';
import { fixed } from '../format.js';

const ANGLE = [-90, 0, 90, 180];
// The largest |value| fills half a cell: from S0 out to S0 + SMAX = 48 of the 50 from the
// centre to the cell's edge (a third of a cell read as "tiny triangles").
const S0 = 6; // step arrows start this far out along the move's ray
const OFF = 14; // and this far to its clockwise side
const SMAX = 42; // the drawn length of the largest |value|
const HALF = 3; // shaft half width
const HEAD_W = 6.5; // head half width
const HEAD_L = 8; // head length
const AGES = [0.55, 0.28, 0.14, 0.06]; // episode line opacity by age in steps
// Below this share of the scale two values count as agreeing in sign (both about zero).
const SIGN_FLOOR = 0.02;

/** A step arrow `len` long, pointing out for sign >= 0 and in otherwise ('' when too short to see). */
export function stepPath(len, sign) {
  if (!(len >= 0.25)) return '';
  const hl = Math.min(HEAD_L, len);
  const a = S0;
  const b = S0 + len;
  const f = (x) => x.toFixed(2);
  const [y0, y1, h0, h1] = [OFF - HALF, OFF + HALF, OFF - HEAD_W, OFF + HEAD_W].map(f);
  if (sign >= 0) return `M${f(a)} ${y0}H${f(b - hl)}V${h0}L${f(b)} ${OFF}L${f(b - hl)} ${h1}V${y1}H${f(a)}Z`;
  return `M${f(b)} ${y0}H${f(a + hl)}V${h0}L${f(a)} ${OFF}L${f(a + hl)} ${h1}V${y1}H${f(b)}Z`;
}

export function createStepLayer() {
  const sw = (cls) => h('span', { class: `pg-sw ${cls}`, 'aria-hidden': 'true' });
  const estimateText = h('span');
  const scaleText = h('span');
  const episodesText = h('span');
  const statusText = h('li', { class: 'pg-step-status' });
  const episodesItem = h('li', null, sw('pg-sw-episode'), episodesText);
  const key = h(
    'ul',
    { class: 'pg-legend pg-step-key', 'aria-label': 'Key to the step' },
    statusText,
    h('li', { title: 'g*, the exact gradient of J(\u03b8) (Theorem 1), as a ghost outline' }, sw('pg-sw-gstar'), 'g*, exact'),
    h('li', { title: 'g\u0302, the estimate the step followed, solid' }, sw('pg-sw-ghat'), estimateText),
    h('li', { title: 'where g\u0302 turns a move the other way from g*' }, sw('pg-sw-against'), 'g\u0302 the other way'),
    h('li', { class: 'pg-step-def' }, h('span', null, 'per move \u03c6(s,a)\u00b7g: out turns the move up, in down; longest = ', scaleText, '; faint where d(s) is small')),
    episodesItem,
  );
  let steps = []; // per state: null or { g, ghost[4], solid[4], last: {...} }
  let episodes = null; // the <g> of episode lines, one <path> per age
  let gens = []; // [{clock, d, n, of}], newest first
  let cols = 1;
  let lastKey = null;

  function build(view, svg, cells) {
    cols = view.cols;
    gens = [];
    lastKey = null;
    steps = cells.map((cell, i) => {
      if (cell.arrows.length !== 4) return null;
      const g = s('g', { class: 'pg-step', transform: 'translate(50 50)', 'aria-hidden': 'true' });
      const ghost = [];
      const solid = [];
      for (let a = 0; a < 4; a++) {
        const rot = `rotate(${ANGLE[a]})`;
        const gs = s('path', { class: 'pg-gstar', transform: rot, d: '', 'data-move': a });
        const gh = s('path', { class: 'pg-ghat', transform: rot, d: '', 'data-move': a });
        ghost.push(gs);
        solid.push(gh);
      }
      // The solid estimate under the ghost's outline, so a match reads as a filled outline.
      g.append(...solid, ...ghost);
      cell.g.insertBefore(g, cell.sel);
      return { g, ghost, solid, i, opacity: '', star: [NaN, NaN, NaN, NaN], hat: [NaN, NaN, NaN, NaN], against: [false, false, false, false], scale: NaN };
    });
    episodes = s('g', { class: 'pg-episodes', 'aria-hidden': 'true' }, AGES.map((op, age) => s('path', { class: 'pg-episode', 'stroke-opacity': op, d: '', 'data-age': age })));
    svg.append(episodes);
  }

  /** Draw one value as the arrow of `el` (cached: only a changed value touches the DOM). */
  function draw(el, x, scale) {
    const len = scale > 0 && Number.isFinite(x) ? (SMAX * Math.abs(x)) / scale : 0;
    const d = stepPath(len, x);
    // Parsing a path is the dear part of a frame: only a changed shape is set.
    if (el.getAttribute('d') !== d) el.setAttribute('d', d);
    el.setAttribute('data-value', String(x));
  }

  function update(view, on) {
    if (!on || !episodes) return;
    const last = view.lastStep;
    const scale = last ? last.scale : 0;
    let dMax = 0;
    for (const c of view.cells) if (c.probs.length === 4 && c.d > dMax) dMax = c.d;
    view.cells.forEach((c, i) => {
      const st = steps[i];
      if (!st) return;
      const star = c.gStar ?? [];
      const hat = c.gHat ?? [];
      const t = dMax > 0 ? Math.sqrt(Math.max(0, c.d) / dMax) : 0;
      const op = (0.15 + 0.85 * (Number.isFinite(t) ? t : 0)).toFixed(2);
      if (op !== st.opacity) {
        st.g.setAttribute('opacity', op);
        st.opacity = op;
      }
      const fresh = scale !== st.scale;
      st.scale = scale;
      for (let a = 0; a < 4; a++) {
        const x = star.length === 4 ? star[a] : 0;
        const y = hat.length === 4 ? hat[a] : 0;
        if (!fresh && Object.is(x, st.star[a]) && Object.is(y, st.hat[a])) continue;
        const floor = SIGN_FLOOR * scale;
        const against = Math.abs(x) > floor && Math.abs(y) > floor && Math.sign(x) !== Math.sign(y);
        draw(st.ghost[a], x, scale);
        draw(st.solid[a], y, scale);
        if (against !== st.against[a]) {
          st.solid[a].classList.toggle('pg-against', against);
          st.against[a] = against;
        }
        st.star[a] = x;
        st.hat[a] = y;
      }
    });
    drawEpisodes(view, last);
    const k = last ? `${last.step}|${last.critic}|${last.scale}|${last.episodes.length}|${last.of}` : '';
    if (k !== lastKey) {
      lastKey = k;
      statusText.textContent = last ? `the step from step ${last.step} (critic: ${last.critic})` : 'take a step to see it';
      estimateText.textContent = last ? `g\u0302, ${last.critic}` : 'g\u0302, the estimate';
      scaleText.textContent = fixed(scale, scale >= 0.01 ? 4 : 6);
      episodesItem.hidden = !(last && last.of > 0);
      if (last && last.of > 0) {
        const n = last.episodes.length;
        episodesText.textContent = `${n === last.of ? `the ${n}` : `the first ${n} of ${last.of}`} episode${last.of === 1 ? '' : 's'} behind the step (earlier steps\u2019 fading)`;
      }
    }
  }

  /** The sampled episodes of the last few steps, newest strongest. */
  function drawEpisodes(view, last) {
    const clock = view.clock;
    if (!last) gens = [];
    else if (!gens.length || gens[0].clock !== clock) {
      // Older generations age by the steps taken since (many steps a frame: gone at once).
      gens = gens.filter((g) => g.clock < clock && clock - g.clock < AGES.length);
      gens.unshift({ clock, d: episodePath(last.episodes), n: last.episodes.length, of: last.of });
      gens.length = Math.min(gens.length, AGES.length);
    }
    const paths = episodes.children;
    for (let age = 0; age < AGES.length; age++) {
      const g = gens.find((x) => clock - x.clock === age);
      const el = paths[age];
      const d = g ? g.d : '';
      if (el.getAttribute('d') !== d) el.setAttribute('d', d);
      el.setAttribute('data-episodes', g ? String(g.n) : '0');
    }
  }

  /** One subpath per episode through its cells' centres, each offset a little. */
  function episodePath(list) {
    let d = '';
    list.forEach((cells, i) => {
      const dx = (((i * 37) % 13) - 6) * 1.5;
      const dy = (((i * 53) % 11) - 5) * 1.5;
      cells.forEach((c, t) => {
        const x = (c % cols) * 100 + 50 + dx;
        const y = Math.floor(c / cols) * 100 + 50 + dy;
        d += `${t ? 'L' : 'M'}${x.toFixed(1)} ${y.toFixed(1)}`;
      });
    });
    return d;
  }

  return { key, build, update };
}
