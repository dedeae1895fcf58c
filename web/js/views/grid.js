// The gridworld: four arrows per live cell (length by probability, the favoured one in
// clay), green shading by discounted visitation, goal and trap marked with symbols.
// Built once for a world's shape; `update(view)` only touches attributes that changed.

import { s, setAttr, uniqueId } from '../dom.js';

const CELL = 100;
const ANGLE = [-90, 0, 90, 180];
const R0 = 9; // arrows start this far from the centre
const REACH = 35; // extra length at probability 1

/** An arrow along +x from the cell centre, for probability p. */
function arrowPath(p) {
  const len = R0 + 8 + REACH * p; // tip distance
  const w = 2.2 + 3 * p; // half shaft width
  const hl = 7 + 6 * p; // head length
  const hw = 6 + 5 * p; // head half width
  const b = Math.max(R0, len - hl);
  return `M${R0} ${-w}H${b.toFixed(2)}V${-hw}L${len.toFixed(2)} 0L${b.toFixed(2)} ${hw}V${w}H${R0}Z`;
}

export function createGrid({ onSelect }) {
  const hatch = uniqueId('pg-hatch');
  const svg = s('svg', {
    class: 'pg-grid',
    role: 'group',
    'aria-label': 'Gridworld',
    focusable: 'false',
  });
  let cells = []; // per state: { g, bg, arrows, sel, kind, row, col, lastP }
  let shape = '';
  let focusIndex = 0;
  let cols = 0;

  function build(view) {
    cols = view.cols;
    svg.replaceChildren();
    svg.setAttribute('viewBox', `-4 -4 ${view.cols * CELL + 8} ${view.rows * CELL + 8}`);
    svg.append(
      s(
        'defs',
        null,
        s(
          'pattern',
          { id: hatch, width: 10, height: 10, patternUnits: 'userSpaceOnUse', patternTransform: 'rotate(45)' },
          s('rect', { width: 4, height: 10, class: 'pg-hatch' }),
        ),
      ),
    );
    cells = view.cells.map((c, i) => {
      const g = s('g', {
        class: `pg-cell pg-${c.kind}`,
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
      if (c.kind === 'goal') {
        g.append(
          s('path', { class: 'pg-goal-star', d: starPath(50, 43, 21, 9), 'aria-hidden': 'true' }),
          s('text', { class: 'pg-mark-text', x: 50, y: 84 }, 'goal +1'),
        );
      } else if (c.kind === 'trap') {
        g.append(
          s('rect', { class: 'pg-trap-hatch', x: 1.5, y: 1.5, width: CELL - 3, height: CELL - 3, rx: 7, fill: `url(#${hatch})` }),
          s('path', { class: 'pg-trap-x', d: 'M36 27L64 55M64 27L36 55' }),
          s('text', { class: 'pg-mark-text', x: 50, y: 84 }, 'trap \u22121'),
        );
      } else if (c.kind === 'wall') {
        g.append(s('rect', { class: 'pg-wall', x: 6, y: 6, width: CELL - 12, height: CELL - 12, rx: 4 }));
      } else {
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
        g.classList.add('pg-start');
        g.append(s('text', { class: 'pg-start-text', x: 9, y: 19 }, 'start'));
      }
      const sel = s('rect', { class: 'pg-sel', x: 3, y: 3, width: CELL - 6, height: CELL - 6, rx: 6 });
      g.append(sel);
      g.addEventListener('click', () => choose(i, false));
      svg.append(g);
      return { g, shade, arrows, sel, kind: c.kind, row: c.row, col: c.col, lastP: [-1, -1, -1, -1], lastFav: -1, lastShade: '' };
    });
    shape = `${view.rows}x${view.cols}`;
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

  // Arrow keys move between cells (one tab stop for the whole grid); Enter or Space selects.
  svg.addEventListener('keydown', (e) => {
    const rows = cells.length / cols;
    let r = Math.floor(focusIndex / cols);
    let c = focusIndex % cols;
    if (e.key === 'ArrowUp') r = Math.max(0, r - 1);
    else if (e.key === 'ArrowDown') r = Math.min(rows - 1, r + 1);
    else if (e.key === 'ArrowLeft') c = Math.max(0, c - 1);
    else if (e.key === 'ArrowRight') c = Math.min(cols - 1, c + 1);
    else if (e.key === 'Home') c = 0;
    else if (e.key === 'End') c = cols - 1;
    else if (e.key === 'Enter' || e.key === ' ') {
      e.preventDefault();
      choose(focusIndex, true);
      return;
    } else return;
    e.preventDefault();
    choose(r * cols + c, true);
  });

  function update(view) {
    if (shape !== `${view.rows}x${view.cols}`) build(view);
    let dMax = 0;
    for (const c of view.cells) if (c.kind === 'open' && c.d > dMax) dMax = c.d;
    const selected = view.selected ?? -1;
    view.cells.forEach((c, i) => {
      const cell = cells[i];
      // Greener = visited more: opacity by the square root of d / max d, so the path reads.
      const t = dMax > 0 && c.kind === 'open' ? Math.sqrt(Math.max(0, c.d) / dMax) : 0;
      const op = Number.isFinite(t) ? (0.04 + 0.62 * t).toFixed(3) : '0';
      if (op !== cell.lastShade) {
        cell.shade.setAttribute('fill-opacity', c.kind === 'open' ? op : '0');
        cell.lastShade = op;
      }
      if (cell.arrows.length === 4 && c.probs.length === 4) {
        let fav = 0;
        for (let a = 1; a < 4; a++) if (c.probs[a] > c.probs[fav]) fav = a;
        // A favourite only when it stands out (the uniform start has none).
        const second = Math.max(...c.probs.filter((_, a) => a !== fav));
        if (!(c.probs[fav] - second > 1e-3)) fav = -1;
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
          if (cell.lastFav >= 0) cell.arrows[cell.lastFav].classList.remove('pg-fav');
          if (fav >= 0) cell.arrows[fav].classList.add('pg-fav');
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
  }

  return { el: svg, update };
}

function cellLabel(c, view) {
  const where = `Cell (${c.row}, ${c.col})`;
  // The goal and trap names contain their visible text ("goal +1"), as assistive tech expects.
  if (c.kind === 'goal') return `${where}, goal +1`;
  if (c.kind === 'trap') return `${where}, trap \u22121`;
  if (c.kind === 'wall') return `${where}, wall`;
  if (c.row === view.start[0] && c.col === view.start[1]) return `${where}, start`;
  return where;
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

