// "Show an episode": one path the agent takes from the start under the current policy, drawn
// on the grid and walked by a dot, as Distill's "The Paths Perspective on Value Learning"
// draws its agents' paths. The path is the core's (`Simulation.episode(k)`: s_0 the start,
// a_t ~ pi(.|s_t) from a generator of its own seeded with episode_seed(run seed, k), s_{t+1}
// = next(s_t, a_t), cut after H moves), so drawing it changes nothing in the run; this module
// only turns its cells into points and animates them.
//
// Geometry, in cell units (a cell is 1 x 1, its centre at (col + 0.5, row + 0.5)): one point
// per cell visited, and a move that stays put (into a wall or an edge) goes out towards the
// side it hit and back (BUMP of the way), so every move of the episode shows. The SVG grid
// scales the points by its cell size; the canvas grid maps them through its zoom.
//
// The walk takes MOVE_MS a move, at most WALK_MS in all (a long path walks faster, several
// moves a frame), and none with prefers-reduced-motion: the whole path at once.

import { h, s, setAttr, setText } from '../dom.js';
import { count, fixed } from '../format.js';

/** A move into a wall or an edge goes this far towards it (cell units) and back. */
export const BUMP = 0.32;
/** The walk's pace: this long a move, unless the whole would take longer than WALK_MS. */
const MOVE_MS = 160;
const WALK_MS = 4000;
/** The SVG trail is split into paths of this many points: only the last one grows. */
const CHUNK = 256;
/** [dx, dy] of moves 0 up, 1 right, 2 down, 3 left. */
const STEP = [
  [0, -1],
  [1, 0],
  [0, 1],
  [-1, 0],
];

/**
 * The points an episode's path goes through, in cell units, and `ends[t]`: the index of the
 * point where move t ends (the cell s_{t+1}).
 */
export function episodePoints(ep) {
  const at = ([row, col]) => ({ x: col + 0.5, y: row + 0.5 });
  const points = [at(ep.cells[0])];
  const ends = [];
  for (let t = 0; t < ep.actions.length; t++) {
    const [r0, c0] = ep.cells[t];
    const [r1, c1] = ep.cells[t + 1];
    if (r0 === r1 && c0 === c1) {
      const [dx, dy] = STEP[ep.actions[t]] ?? [0, 0];
      points.push({ x: c0 + 0.5 + BUMP * dx, y: r0 + 0.5 + BUMP * dy });
    }
    points.push(at(ep.cells[t + 1]));
    ends.push(points.length - 1);
  }
  return { points, ends };
}

/** How the episode ended, in words: "reached goal +1" or "cut after H moves". */
export function endText(ep) {
  if (ep.end === 'terminal' && ep.terminal) {
    const r = ep.terminal.reward;
    return `reached ${ep.terminal.name} (${r > 0 ? '+' : ''}${r})`;
  }
  return `cut after ${count(ep.horizon)} moves (the run's episode cut H)`;
}

/** The log's line for the k-th path shown: where it went, and the seed that draws it again. */
export function logText(ep, k) {
  const moves = `${count(ep.moves)} move${ep.moves === 1 ? '' : 's'}`;
  return `Episode shown (path ${count(k)} of this run, seed ${ep.seed}): ${moves} from the start, ${endText(ep)}, return ${fixed(ep.return, 4)}. The run is unchanged.`;
}

function reducedMotion() {
  return typeof matchMedia === 'function' && matchMedia('(prefers-reduced-motion: reduce)').matches;
}

/**
 * The walk: `start(ep)` computes the path and calls `draw(state)` every frame until the dot
 * reaches its end, `clear()` takes it away (`draw(null)`). `state`: `{ep, points, ends, shown,
 * head, done}` with `shown` the points fully drawn and `head` the dot's place (cell units).
 */
export function createEpisodeWalk(draw) {
  let raf = 0;
  let state = null;
  let t0 = 0;
  let perMove = MOVE_MS;

  function frame(now) {
    raf = 0;
    if (!state) return;
    if (!t0) t0 = now;
    const moves = state.ep.moves;
    const at = Math.min(moves, (now - t0) / perMove);
    place(at);
    draw(state);
    if (!state.done) raf = requestAnimationFrame(frame);
  }

  /** The dot `at` moves along (fractional), and the points drawn up to it. */
  function place(at) {
    const { points, ends, ep } = state;
    if (at >= ep.moves) {
      state.shown = points.length;
      state.head = points[points.length - 1];
      state.done = true;
      return;
    }
    const t = Math.floor(at);
    const from = t === 0 ? 0 : ends[t - 1];
    const to = ends[t];
    // Within move t: along its one or two legs (a bump's out and back) at even speed.
    const legs = to - from;
    const u = (at - t) * legs;
    const leg = Math.min(legs - 1, Math.floor(u));
    const a = points[from + leg];
    const b = points[from + leg + 1];
    const f = u - leg;
    state.shown = from + leg + 1;
    state.head = { x: a.x + (b.x - a.x) * f, y: a.y + (b.y - a.y) * f };
    state.done = false;
  }

  return {
    start(ep) {
      this.clear();
      state = { ep, ...episodePoints(ep), shown: 1, head: null, done: false };
      perMove = ep.moves > 0 ? Math.min(MOVE_MS, WALK_MS / ep.moves) : MOVE_MS;
      t0 = 0;
      if (reducedMotion() || ep.moves === 0) {
        place(ep.moves);
        draw(state);
        return;
      }
      place(0);
      draw(state);
      raf = requestAnimationFrame(frame);
    },
    clear() {
      if (raf) cancelAnimationFrame(raf);
      raf = 0;
      const had = state !== null;
      state = null;
      if (had) draw(null);
    },
  };
}

/**
 * The SVG grid's drawing of a walk (`cell`: the grid's cell size in its units): a trail
 * through the cell centres, a ring at the start, the dot, and the end mark once there.
 * `el` goes on top of the cells; it takes no pointer events.
 */
export function createEpisodeSvg(cell) {
  const el = s('g', { class: 'pg-walk', 'aria-hidden': 'true', 'data-state': 'none' });
  const trail = s('g', { class: 'pg-walk-trail' });
  const start = s('circle', { class: 'pg-walk-start', r: 0.14 * cell });
  const dot = s('circle', { class: 'pg-walk-dot', r: 0.11 * cell });
  el.append(trail, start, dot);
  el.style.display = 'none';
  let chunks = []; // [{path, to, d}]: chunk i draws points i * CHUNK .. to
  let drawnFor = null;

  const xy = (p) => `${(p.x * cell).toFixed(1)} ${(p.y * cell).toFixed(1)}`;

  function draw(state) {
    if (!state) {
      el.style.display = 'none';
      el.dataset.state = 'none';
      trail.replaceChildren();
      chunks = [];
      drawnFor = null;
      return;
    }
    el.style.display = '';
    if (drawnFor !== state) {
      trail.replaceChildren();
      chunks = [];
      drawnFor = state;
      setAttr(start, 'cx', (state.points[0].x * cell).toFixed(1));
      setAttr(start, 'cy', (state.points[0].y * cell).toFixed(1));
      el.dataset.seed = String(state.ep.seed);
      el.dataset.moves = String(state.ep.moves);
    }
    // Points 0..shown-1 drawn, then the leg under way to the dot: paths of CHUNK moves each
    // (chunk i from point i * CHUNK), so a frame rewrites only the newest.
    const pts = state.points;
    const last = Math.max(0, state.shown - 1);
    const need = Math.max(1, Math.ceil(last / CHUNK));
    while (chunks.length < need) {
      const path = s('path', { class: 'pg-walk-line' });
      trail.append(path);
      chunks.push({ path, to: -1, d: '' });
    }
    chunks.forEach((c, i) => {
      const from = i * CHUNK;
      const to = Math.min(last, from + CHUNK);
      const tail = i === need - 1 && !state.done && state.head ? `L${xy(state.head)}` : '';
      if (to !== c.to) {
        let d = `M${xy(pts[from])}`;
        for (let j = from + 1; j <= to; j++) d += `L${xy(pts[j])}`;
        c.to = to;
        c.d = d;
      }
      setAttr(c.path, 'd', c.d + tail);
    });
    const head = state.head ?? pts[0];
    setAttr(dot, 'cx', (head.x * cell).toFixed(1));
    setAttr(dot, 'cy', (head.y * cell).toFixed(1));
    dot.classList.toggle('pg-walk-end', state.done);
    el.dataset.state = state.done ? 'done' : 'walking';
  }

  return { el, draw };
}

/**
 * The button and its caption: `onShow()` asks for the next path, `onHide()` takes it away;
 * `show(ep, step)` says what the path shown did, `hide()` clears the caption.
 */
export function createEpisodeControl({ onShow, onHide }) {
  const button = h('button', { type: 'button', class: 'pg-btn pg-walk-btn', title: 'Draw one episode the agent could take from the start under the current policy, and walk it on the grid. The run is not changed.', onclick: onShow }, 'Show an episode');
  const text = h('span', { class: 'pg-walk-text' });
  const hideBtn = h('button', { type: 'button', class: 'pg-btn pg-walk-hide', onclick: onHide }, 'Hide path');
  const note = h('p', { class: 'pg-walk-note', role: 'status', hidden: true }, text, ' ', hideBtn);
  const el = h('div', { class: 'pg-walk-box' }, button, note);
  return {
    el,
    button,
    show(ep, step) {
      setText(text, `Path at step ${count(step)}, seed ${ep.seed}: ${count(ep.moves)} move${ep.moves === 1 ? '' : 's'}, ${endText(ep)}, return ${fixed(ep.return, 4)}.`);
      note.hidden = false;
    },
    hide() {
      note.hidden = true;
      setText(text, '');
    },
  };
}
