// The gridworld: four arrows per live cell (length by probability, a clear favourite in
// clay, tied leaders outlined), green shading by discounted visitation, terminals marked
// with their name and reward (a star for a reward, a cross for a penalty, a ring for
// neither), walls, cells whose moves are reversed, and row and column numbers. Built once
// per world layout, sized rows x cols, with a legend of what this world has; `update(view)`
// only touches attributes that changed.
//
// "Show the step" draws the last step on top (step.js): per cell and move the exact g* as a
// ghost (outlined, faintly filled) and the estimate g_hat as a solid arrow, and for sampled returns the episodes
// behind it. The numbers are the core's; this module only scales and draws them.

import { h, s, setAttr, uniqueId } from '../dom.js';
import { fixed, terminalText } from '../format.js';
import { cellAfterKey } from './cell-keys.js';
import { favoured } from './favour.js';
import { legendItems, terminalKind } from './legend.js';
import { createEpisodeSvg } from './episode.js';
import { createStepLayer } from './step.js';

const CELL = 100;
const ANGLE = [-90, 0, 90, 180];
const R0 = 9; // arrows start this far from the centre
const REACH = 35; // extra length at probability 1
const MARGIN_LEFT = 22; // room for the row numbers
const MARGIN_TOP = 20; // and the column numbers

/** An arrow along +x from the cell centre, for probability p. */
function arrowPath(p) {
  const len = R0 + 8 + REACH * p; // tip distance
  const w = 2.2 + 3 * p; // half shaft width
  const hl = 7 + 6 * p; // head length
  const hw = 6 + 5 * p; // head half width
  const b = Math.max(R0, len - hl);
  return `M${R0} ${-w}H${b.toFixed(2)}V${-hw}L${len.toFixed(2)} 0L${b.toFixed(2)} ${hw}V${w}H${R0}Z`;
}

/** The layout that decides the drawing (anything that changes only with the world). */
function layoutKey(view) {
  return `${view.rows}x${view.cols}@${view.start}|${view.cells.map((c) => (c.kind === 'terminal' ? `t${c.name}:${c.reward}` : c.kind[0])).join(',')}`;
}

export function createGrid({ onSelect }) {
  const hatch = uniqueId('pg-hatch');
  const swapPattern = uniqueId('pg-swap');
  const svg = s('svg', {
    class: 'pg-grid',
    role: 'group',
    'aria-label': 'Gridworld',
    focusable: 'false',
  });
  const list = h('ul', { class: 'pg-legend', 'aria-label': 'Legend' });
  const shadeMax = h('span', { class: 'pg-ramp-max' });
  const layer = createStepLayer();
  // "Show an episode" on top of everything (board.js walks it; a rebuild keeps it on top).
  const episode = createEpisodeSvg(CELL);
  // The selected cell's pi(a|s) as numbers beside its arrows, so a difference the text names
  // ("lean into the walls": 0.274 against 0.226) is read, not guessed from arrow lengths.
  const probs = createProbLabels();
  const toggle = h('input', { type: 'checkbox', class: 'pg-step-toggle' });
  // The toggle is the page's own state (what to draw), so it lives here, not in the core.
  toggle.addEventListener('change', () => {
    svg.classList.toggle('pg-show-step', toggle.checked);
    layer.key.hidden = !toggle.checked;
    if (lastView) layer.update(lastView, toggle.checked);
  });
  const legend = h(
    'div',
    { class: 'pg-legend-box' },
    h('label', { class: 'pg-check pg-step-check' }, toggle, 'Show the step'),
    // The step's key first, right under the grid it explains; the world's legend after it.
    layer.key,
    list,
  );
  layer.key.hidden = true;
  let cells = []; // per state: { g, shade, arrows, sel, kind, row, col, lastP }
  let shape = '';
  let focusIndex = 0;
  let cols = 0;
  let lastView = null;
  let lastShadeMax = '';

  function build(view) {
    cols = view.cols;
    svg.replaceChildren();
    const w = view.cols * CELL + 4 + MARGIN_LEFT;
    const ht = view.rows * CELL + 4 + MARGIN_TOP;
    svg.setAttribute('viewBox', `${-MARGIN_LEFT} ${-MARGIN_TOP} ${w} ${ht}`);
    // The grid keeps the world's proportions (a 1 x 4 corridor is a strip).
    svg.style.aspectRatio = `${w} / ${ht}`;
    svg.classList.toggle('pg-grid-strip', view.cols >= 3 * view.rows);
    svg.append(
      s(
        'defs',
        null,
        s(
          'pattern',
          { id: hatch, width: 10, height: 10, patternUnits: 'userSpaceOnUse', patternTransform: 'rotate(45)' },
          s('rect', { width: 4, height: 10, class: 'pg-hatch' }),
        ),
        s(
          'pattern',
          { id: swapPattern, width: 14, height: 14, patternUnits: 'userSpaceOnUse', patternTransform: 'rotate(-45)' },
          s('rect', { width: 2, height: 14, class: 'pg-swap-hatch' }),
        ),
      ),
    );
    // Row and column numbers, as the inspector names cells: (row, col), row 0 at the top.
    const axis = s('g', { class: 'pg-axis', 'aria-hidden': 'true' });
    // The first label carries Element Timing's name: its entry's renderTime is when the frame
    // that first shows this grid reached the screen (scripts/bench-page.mjs), which a mark at
    // the next requestAnimationFrame only approximates: that frame can run before the last is
    // rastered and presented (on a loaded machine, 70-135 ms before).
    for (let c = 0; c < view.cols; c++) {
      const timing = c === 0 ? { elementtiming: 'pglab-grid' } : {};
      axis.append(s('text', { class: 'pg-axis-text', x: c * CELL + 50, y: -6, 'text-anchor': 'middle', ...timing }, String(c)));
    }
    for (let r = 0; r < view.rows; r++) axis.append(s('text', { class: 'pg-axis-text', x: -7, y: r * CELL + 55, 'text-anchor': 'end' }, String(r)));
    svg.append(axis);
    if (focusIndex >= view.cells.length) focusIndex = 0;
    cells = view.cells.map((c, i) => {
      const look = c.kind === 'terminal' ? terminalKind(c.reward) : c.kind;
      const g = s('g', {
        class: `pg-cell pg-${look}${c.kind === 'terminal' ? ' pg-terminal-cell' : ''}`,
        transform: `translate(${c.col * CELL} ${c.row * CELL})`,
        role: 'button',
        tabindex: -1,
        'aria-label': cellLabel(c, view),
        'data-row': c.row,
        'data-col': c.col,
      });
      const bg = s('rect', { class: 'pg-cell-bg', x: 1.5, y: 1.5, width: CELL - 3, height: CELL - 3, rx: 7 });
      const shade = s('rect', { class: 'pg-shade', x: 1.5, y: 1.5, width: CELL - 3, height: CELL - 3, rx: 7, 'fill-opacity': 0 });
      g.append(bg, shade);
      const arrows = [];
      if (look === 'goal') {
        g.append(
          s('path', { class: 'pg-goal-star', d: starPath(50, 43, 21, 9), 'aria-hidden': 'true' }),
          s('text', { class: 'pg-mark-text', x: 50, y: 84 }, terminalText(c)),
        );
      } else if (look === 'trap') {
        g.append(
          s('rect', { class: 'pg-trap-hatch', x: 1.5, y: 1.5, width: CELL - 3, height: CELL - 3, rx: 7, fill: `url(#${hatch})` }),
          s('path', { class: 'pg-trap-x', d: 'M36 27L64 55M64 27L36 55' }),
          s('text', { class: 'pg-mark-text', x: 50, y: 84 }, terminalText(c)),
        );
      } else if (look === 'end') {
        g.append(
          s('circle', { class: 'pg-end-ring', cx: 50, cy: 42, r: 16, 'aria-hidden': 'true' }),
          s('circle', { class: 'pg-end-dot', cx: 50, cy: 42, r: 5, 'aria-hidden': 'true' }),
          s('text', { class: 'pg-mark-text', x: 50, y: 84 }, terminalText(c)),
        );
      } else if (c.kind === 'wall') {
        g.append(s('rect', { class: 'pg-wall', x: 6, y: 6, width: CELL - 12, height: CELL - 12, rx: 4 }));
      } else {
        if (c.kind === 'swapped') {
          g.append(
            s('rect', { class: 'pg-swap-bg', x: 1.5, y: 1.5, width: CELL - 3, height: CELL - 3, rx: 7, fill: `url(#${swapPattern})` }),
            s('rect', { class: 'pg-swap-edge', x: 5, y: 5, width: CELL - 10, height: CELL - 10, rx: 5 }),
            s('text', { class: 'pg-swap-text', x: 91, y: 21, 'text-anchor': 'end' }, '\u21c4'),
          );
        }
        const hub = s('g', { transform: 'translate(50 50)' });
        for (let a = 0; a < 4; a++) {
          const path = s('path', { class: 'pg-arrow', transform: `rotate(${ANGLE[a]})`, d: arrowPath(0.25) });
          arrows.push(path);
          hub.append(path);
        }
        hub.append(s('circle', { class: 'pg-hub', r: 3.2 }));
        g.append(hub);
      }
      const isStart = c.row === view.start[0] && c.col === view.start[1];
      if (isStart) {
        // In the top-left corner, which no arrow reaches (the up arrow's head at p = 1 spans
        // x 39..61, the left step arrow runs at y 31..41).
        g.classList.add('pg-start');
        g.append(s('text', { class: 'pg-start-text', x: 6, y: 16 }, 'start'));
      }
      const sel = s('rect', { class: 'pg-sel', x: 3, y: 3, width: CELL - 6, height: CELL - 6, rx: 6 });
      g.append(sel);
      g.addEventListener('click', () => choose(i, false));
      svg.append(g);
      return { g, shade, arrows, sel, kind: c.kind, row: c.row, col: c.col, lastP: [-1, -1, -1, -1], lastFav: '', lastShade: '' };
    });
    layer.build(view, svg, cells);
    svg.append(probs.el);
    svg.append(episode.el);
    buildLegend(view);
  }

  /** The legend lists what this world has: arrows and shading, then its terminals, swapped cells, walls. */
  function buildLegend(view) {
    const items = legendItems({
      terminals: view.cells.filter((c) => c.kind === 'terminal'),
      swapped: view.cells.some((c) => c.kind === 'swapped'),
      walls: view.cells.some((c) => c.kind === 'wall'),
      stepReward: view.stepReward,
      shadeMax,
    });
    list.replaceChildren(...items);
    lastShadeMax = '';
  }

  function choose(i, viaKeys) {
    const c = cells[i];
    if (!c) return;
    setFocus(i, viaKeys);
    onSelect([c.row, c.col]);
  }

  function setFocus(i, move) {
    cells[focusIndex]?.g.setAttribute('tabindex', '-1');
    focusIndex = i;
    cells[i].g.setAttribute('tabindex', '0');
    if (move) cells[i].g.focus();
  }

  // Arrow keys move the selection between cells (one tab stop for the whole grid); Enter
  // selects the cell the focus is on. Space is left to the widget (Play: keys.js).
  svg.addEventListener('keydown', (e) => {
    const next = cellAfterKey(e.key, focusIndex, cells.length / cols, cols);
    if (next === null && e.key !== 'Enter') return;
    e.preventDefault();
    choose(next ?? focusIndex, true);
  });

  function update(view) {
    // The layout changes only with a new run (a new handle); check it then.
    if (view.eventsRestart || !cells.length) {
      const key = layoutKey(view);
      if (key !== shape) {
        build(view);
        shape = key;
      }
    }
    let dMax = 0;
    for (const c of view.cells) if (c.probs.length === 4 && c.d > dMax) dMax = c.d;
    // The shading's scale: the darkest green is the most visited cell's d.
    const maxText = fixed(dMax, dMax >= 10 ? 1 : dMax >= 1 ? 2 : 3);
    if (maxText !== lastShadeMax) {
      shadeMax.textContent = maxText;
      lastShadeMax = maxText;
    }
    const selected = view.selected ?? -1;
    view.cells.forEach((c, i) => {
      const cell = cells[i];
      // Greener = visited more: opacity by the square root of d / max d, so the path reads.
      const live = c.probs.length === 4;
      const t = dMax > 0 && live ? Math.sqrt(Math.max(0, c.d) / dMax) : 0;
      const op = Number.isFinite(t) ? (0.04 + 0.62 * t).toFixed(3) : '0';
      if (op !== cell.lastShade) {
        cell.shade.setAttribute('fill-opacity', live ? op : '0');
        cell.lastShade = op;
      }
      if (cell.arrows.length === 4 && c.probs.length === 4) {
        const { leader, tied } = favoured(c.probs);
        const fav = leader >= 0 ? `f${leader}` : tied.length ? `t${tied.join('')}` : '';
        for (let a = 0; a < 4; a++) {
          const p = Number.isFinite(c.probs[a]) ? Math.min(1, Math.max(0, c.probs[a])) : 0;
          const q = Math.round(p * 400) / 400;
          if (q !== cell.lastP[a]) {
            cell.arrows[a].setAttribute('d', arrowPath(q));
            cell.arrows[a].setAttribute('fill-opacity', (0.35 + 0.65 * Math.min(1, q * 3)).toFixed(2));
            cell.lastP[a] = q;
          }
        }
        if (fav !== cell.lastFav) {
          cell.arrows.forEach((el, a) => {
            el.classList.toggle('pg-fav', a === leader);
            el.classList.toggle('pg-tie', tied.includes(a));
          });
          cell.lastFav = fav;
        }
      }
      const isSel = i === selected;
      if (cell.g.classList.contains('pg-selected') !== isSel) {
        cell.g.classList.toggle('pg-selected', isSel);
        setAttr(cell.g, 'aria-pressed', isSel);
      }
    });
    if (selected >= 0 && selected !== focusIndex && document.activeElement?.closest?.('.pg-grid') !== svg) {
      setFocus(selected, false);
    }
    probs.update(selected >= 0 ? view.cells[selected] : null);
    layer.update(view, toggle.checked);
    lastView = view;
  }

  return { el: svg, legend, update, drawEpisode: episode.draw };
}

/** Where each move's number sits in a cell: up, right, down, left, clear of the hub. */
// Right of the up and down arrows' heads (x 39-61 at p = 1) and below the left and right
// shafts, clear of the "start" corner (x < 38, y < 17).
const PROB_AT = [
  [72, 16, 'middle'],
  [96, 73, 'end'],
  [72, 96, 'middle'],
  [4, 73, 'start'],
];

/** The four pi(a|s) of the selected cell, drawn over it (hidden without a live selection). */
function createProbLabels() {
  const texts = PROB_AT.map(([x, y, anchor], a) => s('text', { class: 'pg-prob-text', x, y, 'text-anchor': anchor, 'data-move': a }));
  const el = s('g', { class: 'pg-probs', 'aria-hidden': 'true', visibility: 'hidden' }, texts);
  let lastKey = '';
  return {
    el,
    update(c) {
      const live = c && c.probs.length === 4;
      const key = live ? `${c.row},${c.col}|${c.probs.map((p) => p.toFixed(2)).join(',')}` : '';
      if (key === lastKey) return;
      lastKey = key;
      el.setAttribute('visibility', live ? 'visible' : 'hidden');
      if (!live) return;
      el.setAttribute('transform', `translate(${c.col * CELL} ${c.row * CELL})`);
      texts.forEach((t, a) => {
        t.textContent = fixed(c.probs[a], 2);
      });
    },
  };
}

function cellLabel(c, view) {
  const where = `Cell (${c.row}, ${c.col})`;
  // A terminal's name contains its visible text ("goal +1"), as assistive tech expects.
  if (c.kind === 'terminal') return `${where}, ${terminalText(c)}`;
  if (c.kind === 'wall') return `${where}, wall`;
  const parts = [where];
  if (c.row === view.start[0] && c.col === view.start[1]) parts.push('start');
  if (c.kind === 'swapped') parts.push('moves reversed here');
  return parts.join(', ');
}

function starPath(cx, cy, R, r) {
  let d = '';
  for (let k = 0; k < 10; k++) {
    const rad = k % 2 === 0 ? R : r;
    const ang = -Math.PI / 2 + (k * Math.PI) / 5;
    d += `${k ? 'L' : 'M'}${(cx + rad * Math.cos(ang)).toFixed(2)} ${(cy + rad * Math.sin(ang)).toFixed(2)}`;
  }
  return `${d}Z`;
}

