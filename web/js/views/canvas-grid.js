// The gridworld on a canvas, for worlds too large for an SVG element per cell (board.js
// picks it). It draws what the SVG grid draws, from the world's layout (read once per run)
// and the step's typed arrays (`fields`: pi and A 4 a cell, d and V 1 a cell, copies):
//
//   - every cell's background and visitation shading at once, as a one-pixel-per-cell image
//     scaled up without smoothing (10,000 cells cost one drawImage, not 10,000 fills);
//   - grid lines, terminal and start marks, swapped cells, the selected cell on top;
//   - policy arrows (length by probability, the favoured-move rule of favour.js) only where
//     a cell is at least ARROW_MIN_PX on screen: smaller arrows are noise, so zoom in;
//   - row and column numbers in the margins, every k-th where they would crowd.
//
// Above ZOOM_ABOVE cells a side (or where the full view's cells are too small for arrows) it
// zooms and pans: the - / + / Fit buttons, Ctrl + wheel (a
// trackpad's pinch sends that), a two-finger pinch, drag to pan, + - 0 keys. The canvas is
// one focusable element (role "application"): the arrow keys move the selection, as on the
// SVG grid, and a live region says the world's size, its start and the selected cell's
// values for screen readers. Colours come from the page's CSS variables (light and dark),
// read again when the colour scheme changes; the backing store follows devicePixelRatio.
//
// "Show the step" is not drawn here (its per-move arrows need a cell far larger than these
// worlds' cells are at full view); its checkbox is disabled with the reason, and the
// inspector shows g* and g-hat for the selected cell.

import { h, setText, uniqueId } from '../dom.js';
import { fixed, signed, terminalText } from '../format.js';
import { cellAfterKey } from './cell-keys.js';
import { favoured } from './favour.js';
import { legendItems, terminalKind } from './legend.js';

/** Arrows are drawn only where a cell is at least this many CSS pixels. */
export const ARROW_MIN_PX = 14;
/** Zoom and pan for worlds with more than this many rows or columns. */
export const ZOOM_ABOVE = 30;
/** The deepest zoom: a cell this many CSS pixels (or the fit, if larger). */
const MAX_CELL_PX = 72;
/** Each press of + or - zooms by this factor. */
const ZOOM_STEP = 1.6;
/** Margins for the row and column numbers, CSS pixels. */
const MARGIN_LEFT = 26;
const MARGIN_TOP = 18;
/** A pointer that moves less than this between down and up is a click, not a drag. */
const DRAG_PX = 4;
/** The tallest the grid gets, as a share of its width (a 100 x 5 world stays on screen). */
const MAX_TALL = 1.4;
/** The colours read from CSS variables. */
const COLOURS = ['cell', 'line', 'line-strong', 'visit', 'arrow', 'clay', 'clay-strong', 'goal', 'goal-bg', 'trap', 'trap-bg', 'end', 'end-bg', 'swap', 'ink', 'muted', 'focus', 'curve'];
/** Cell kinds in the kind map. */
const OPEN = 0;
const SWAPPED = 1;
const WALL = 2;
const GOAL = 3;
const TRAP = 4;
const END = 5;
const KIND_NAMES = ['open', 'moves reversed', 'wall', 'terminal', 'terminal', 'terminal'];
const MOVES = ['up', 'right', 'down', 'left'];
/** The reason "Show the step" is off here. */
export const NO_STEP_OVERLAY = 'Show the step draws four step arrows per move in each cell: on a world this large they cannot be read, so it is off here. The cell inspector shows g* and g\u0302 of the selected cell.';

/** `[r, g, b]` of a CSS colour, through a canvas's own parser (any syntax the page uses). */
function rgbOf(probe, css) {
  probe.fillStyle = '#000';
  probe.fillStyle = css || '#000';
  const v = probe.fillStyle;
  if (v.startsWith('#')) return [1, 3, 5].map((i) => parseInt(v.slice(i, i + 2), 16));
  const m = v.match(/[\d.]+/g) ?? ['0', '0', '0'];
  return m.slice(0, 3).map(Number);
}

/** Move a's direction (up, right, down, left) from the +x arrow: [cos, sin] of -90, 0, 90, 180 degrees. */
const TURN = [
  [0, -1],
  [1, 0],
  [0, 1],
  [-1, 0],
];

/**
 * Add to `path` the arrow of move `a` at probability `p` from the centre (cx, cy), `k` CSS
 * pixels per unit of the SVG grid's 100-unit cell: the same outline as grid.js's arrowPath.
 */
function arrow(path, cx, cy, k, a, p) {
  const r0 = 9;
  const len = r0 + 8 + 35 * p;
  const w = 2.2 + 3 * p;
  const hl = 7 + 6 * p;
  const hw = 6 + 5 * p;
  const b = Math.max(r0, len - hl);
  const [cos, sin] = TURN[a];
  const pt = (x, y) => [cx + k * (x * cos - y * sin), cy + k * (x * sin + y * cos)];
  const outline = [pt(r0, -w), pt(b, -w), pt(b, -hw), pt(len, 0), pt(b, hw), pt(b, w), pt(r0, w)];
  path.moveTo(outline[0][0], outline[0][1]);
  for (let i = 1; i < outline.length; i++) path.lineTo(outline[i][0], outline[i][1]);
  path.closePath();
}

const mix = (a, b, t) => [0, 1, 2].map((i) => a[i] + (b[i] - a[i]) * t);
const css = ([r, g, b]) => `rgb(${Math.round(r)} ${Math.round(g)} ${Math.round(b)})`;

export function createCanvasGrid({ onSelect }) {
  const canvas = h('canvas', { class: 'pg-cv-canvas', 'aria-hidden': 'true' });
  const hintId = uniqueId('pg-cv-hint');
  const view = h('div', {
    class: 'pg-cv-view',
    role: 'application',
    tabindex: 0,
    'aria-roledescription': 'grid',
    'aria-describedby': hintId,
  }, canvas);
  const summary = h('p', { class: 'pg-sr pg-cv-summary', 'aria-live': 'polite' });
  const zoomText = h('span', { class: 'pg-cv-zoom-text', 'aria-live': 'off' });
  const zoomOut = h('button', { type: 'button', class: 'pg-btn pg-cv-btn', 'aria-label': 'Zoom out', title: 'Zoom out (-)', onclick: () => zoomBy(1 / ZOOM_STEP) }, '\u2212');
  const zoomIn = h('button', { type: 'button', class: 'pg-btn pg-cv-btn', 'aria-label': 'Zoom in', title: 'Zoom in (+)', onclick: () => zoomBy(ZOOM_STEP) }, '+');
  const fit = h('button', { type: 'button', class: 'pg-btn pg-cv-btn', title: 'Show the whole world (0)', onclick: () => setZoom(1, 0, 0) }, 'Fit');
  const hint = h('p', { class: 'pg-hint pg-cv-hint', id: hintId });
  const bar = h('div', { class: 'pg-cv-bar', role: 'group', 'aria-label': 'Zoom' }, zoomOut, zoomIn, fit, zoomText);
  const el = h('div', { class: 'pg-grid pg-canvas-grid' }, view, bar, hint, summary);

  const shadeMax = h('span', { class: 'pg-ramp-max' });
  const list = h('ul', { class: 'pg-legend', 'aria-label': 'Legend' });
  const toggle = h('input', { type: 'checkbox', class: 'pg-step-toggle', disabled: true, title: NO_STEP_OVERLAY });
  const legend = h('div', { class: 'pg-legend-box' }, h('label', { class: 'pg-check pg-step-check pg-off', title: NO_STEP_OVERLAY }, toggle, 'Show the step'), list);

  const g = canvas.getContext('2d', { alpha: true });
  const probe = document.createElement('canvas').getContext('2d');
  // The layout, as drawn: {rows, cols, kinds (Uint8Array), start index, terminals by index}.
  let world = null;
  let shapeKey = '';
  let lastLayout = null;
  let fields = null; // the last step's arrays (our copies; kept to redraw on a pan or resize)
  let selected = -1;
  let dMax = 0;
  let theme = null;
  // The cell image: one pixel per cell, redrawn each step.
  const image = document.createElement('canvas');
  const ig = image.getContext('2d');
  let pixels = null;
  // Geometry, CSS pixels: the box, the fit's cell size, the zoom and the grid's offset.
  let boxW = 0;
  let boxH = 0;
  let fitCell = 1;
  let zoom = 1;
  let ox = 0;
  let oy = 0;
  let frame = 0;
  let summaryKey = '';
  let episode = null; // the walk of "Show an episode" drawn on top, or null
  const probsAt = [0, 0, 0, 0];

  const cell = () => fitCell * zoom;
  // Above 30 a side; and wherever the full view's cells are too small for arrows (a 24 x 24
  // world on a phone), so that every world's arrows can be seen.
  const zoomable = () => Boolean(world) && (world.rows > ZOOM_ABOVE || world.cols > ZOOM_ABOVE || fitCell < ARROW_MIN_PX);
  const arrowsNote = h('span');
  let wasZoomable = null;

  /** Show or hide the zoom controls and say so, when the world or the box changed it. */
  function syncZoomable() {
    const z = zoomable();
    if (z === wasZoomable) return;
    wasZoomable = z;
    bar.hidden = !z;
    hint.textContent = z
      ? 'Click a cell or use the arrow keys to inspect it. Zoom with the buttons, Ctrl + wheel, a pinch or the + and \u2212 keys (0 fits); drag to pan.'
      : 'Click a cell or use the arrow keys to inspect it.';
    arrowsNote.textContent = `arrows are drawn where a cell is at least ${ARROW_MIN_PX} px${z ? ': zoom in to see them' : ''}`;
    if (!z) setZoom(1, 0, 0);
  }
  const maxZoom = () => Math.max(1, MAX_CELL_PX / fitCell);

  function readTheme() {
    const cs = getComputedStyle(el);
    const t = {};
    for (const name of COLOURS) t[name] = rgbOf(probe, cs.getPropertyValue(`--${name}`).trim());
    t.font = cs.getPropertyValue('--sans').trim() || 'sans-serif';
    // The tie outline: the stronger clay on light, the lighter on dark (as the SVG grid).
    t.dark = t.cell[0] + t.cell[1] + t.cell[2] < 3 * 128;
    // Per kind, the cell's colour before shading (the swapped tint is the SVG hatch's 16%).
    t.base = [t.cell, mix(t.cell, t.swap, 0.16), t['line-strong'], t['goal-bg'], t['trap-bg'], t['end-bg']];
    theme = t;
  }

  /** Build the kind map for a new world. */
  function setWorld(layout) {
    const { rows, cols } = layout;
    const kinds = new Uint8Array(rows * cols);
    const terminals = new Map();
    for (const [r, c] of layout.walls) kinds[r * cols + c] = WALL;
    for (const [r, c] of layout.swapped) kinds[r * cols + c] = SWAPPED;
    for (const t of layout.terminals) {
      const i = t.row * cols + t.col;
      kinds[i] = { goal: GOAL, trap: TRAP, end: END }[terminalKind(t.reward)];
      terminals.set(i, t);
    }
    world = { rows, cols, kinds, terminals, start: layout.start[0] * cols + layout.start[1], name: layout.world };
    image.width = cols;
    image.height = rows;
    pixels = ig.createImageData(cols, rows);
    zoom = 1;
    ox = 0;
    oy = 0;
    view.setAttribute('aria-label', `Gridworld, ${rows} by ${cols} cells`);
    wasZoomable = null;
    list.replaceChildren(
      ...legendItems({
        terminals: layout.terminals,
        swapped: layout.swapped.length > 0,
        walls: layout.walls.length > 0,
        stepReward: layout.stepReward,
        shadeMax,
        arrows: arrowsNote,
      }),
    );
    resize();
  }

  /** Size the canvas to its box and the device's pixels. */
  function resize() {
    if (!world) return;
    const w = view.clientWidth || el.clientWidth || 300;
    const areaW = Math.max(1, w - MARGIN_LEFT);
    fitCell = Math.min(areaW / world.cols, (w * MAX_TALL - MARGIN_TOP) / world.rows);
    const hgt = Math.ceil(MARGIN_TOP + world.rows * fitCell);
    if (Math.abs(view.clientHeight - hgt) > 0.5) view.style.height = `${hgt}px`;
    const dpr = window.devicePixelRatio || 1;
    boxW = w;
    boxH = hgt;
    const pw = Math.round(w * dpr);
    const ph = Math.round(hgt * dpr);
    if (canvas.width !== pw || canvas.height !== ph) {
      canvas.width = pw;
      canvas.height = ph;
      canvas.style.width = `${w}px`;
      canvas.style.height = `${hgt}px`;
    }
    setZoom(zoom, ox, oy);
    syncZoomable();
  }

  /** Zoom to `z` (1 = the whole world) with the grid's origin at (x, y), kept in bounds. */
  function setZoom(z, x, y) {
    if (!world) return;
    zoom = Math.min(Math.max(1, z), maxZoom());
    const areaW = world.cols * fitCell;
    const areaH = world.rows * fitCell;
    ox = Math.min(0, Math.max(areaW - world.cols * cell(), x));
    oy = Math.min(0, Math.max(areaH - world.rows * cell(), y));
    zoomOut.disabled = zoom <= 1;
    zoomIn.disabled = zoom >= maxZoom();
    fit.disabled = zoom <= 1;
    setText(zoomText, `${cell() >= 10 ? Math.round(cell()) : cell().toFixed(1)} px a cell`);
    // Zoomed in, a one-finger drag pans the grid; at the fit it scrolls the page.
    view.style.touchAction = zoom > 1 ? 'none' : 'pan-x pan-y';
    view.classList.toggle('pg-cv-zoomed', zoom > 1);
    schedule();
  }

  /** Zoom by `factor` about the point (px, py) of the grid area (its centre by default). */
  function zoomBy(factor, px = (world?.cols ?? 0) * fitCell * 0.5, py = (world?.rows ?? 0) * fitCell * 0.5) {
    if (!world) return;
    const z = Math.min(Math.max(1, zoom * factor), maxZoom());
    const cx = (px - ox) / cell();
    const cy = (py - oy) / cell();
    const next = fitCell * z;
    setZoom(z, px - cx * next, py - cy * next);
  }

  /** Pan so that cell `i` is on screen (after a key moved the selection there). */
  function reveal(i) {
    if (!world || zoom <= 1) return;
    const c = cell();
    const r = Math.floor(i / world.cols);
    const k = i % world.cols;
    const areaW = world.cols * fitCell;
    const areaH = world.rows * fitCell;
    let x = ox;
    let y = oy;
    if (k * c + x < 0) x = -k * c;
    else if ((k + 1) * c + x > areaW) x = areaW - (k + 1) * c;
    if (r * c + y < 0) y = -r * c;
    else if ((r + 1) * c + y > areaH) y = areaH - (r + 1) * c;
    setZoom(zoom, x, y);
  }

  /** The cell index under the client point (x, y), or -1 outside the grid. */
  function cellAt(clientX, clientY) {
    if (!world) return -1;
    const box = canvas.getBoundingClientRect();
    const x = clientX - box.left - MARGIN_LEFT - ox;
    const y = clientY - box.top - MARGIN_TOP - oy;
    const c = Math.floor(x / cell());
    const r = Math.floor(y / cell());
    if (clientX - box.left < MARGIN_LEFT || clientY - box.top < MARGIN_TOP) return -1;
    if (r < 0 || c < 0 || r >= world.rows || c >= world.cols) return -1;
    return r * world.cols + c;
  }

  function select(i) {
    if (!world || i < 0) return;
    onSelect([Math.floor(i / world.cols), i % world.cols]);
  }

  // ---- pointers: click selects, drag pans, two fingers pinch ----------------------------
  const pointers = new Map(); // id -> {x, y}
  let gesture = null; // {x, y, ox, oy, moved} of one pointer, or {dist, mid, zoom, ox, oy} of two
  const distance = ([a, b]) => Math.hypot(a.x - b.x, a.y - b.y);
  const midpoint = ([a, b]) => ({ x: (a.x + b.x) / 2, y: (a.y + b.y) / 2 });
  /** A client point in the grid area's coordinates. */
  const inArea = (p) => {
    const box = canvas.getBoundingClientRect();
    return { x: p.x - box.left - MARGIN_LEFT, y: p.y - box.top - MARGIN_TOP };
  };
  function startGesture() {
    const ps = [...pointers.values()];
    if (ps.length === 1) gesture = { x: ps[0].x, y: ps[0].y, ox, oy, moved: false };
    else if (ps.length === 2) gesture = { dist: distance(ps), mid: inArea(midpoint(ps)), zoom, ox, oy, moved: true };
    else gesture = null;
  }
  view.addEventListener('pointerdown', (e) => {
    if (e.button !== 0 && e.pointerType === 'mouse') return;
    pointers.set(e.pointerId, { x: e.clientX, y: e.clientY });
    view.setPointerCapture?.(e.pointerId);
    startGesture();
  });
  view.addEventListener('pointermove', (e) => {
    if (!pointers.has(e.pointerId) || !gesture) return;
    pointers.set(e.pointerId, { x: e.clientX, y: e.clientY });
    const ps = [...pointers.values()];
    if (ps.length === 2 && gesture.dist && zoomable()) {
      const z = gesture.zoom * (distance(ps) / Math.max(1, gesture.dist));
      const m = gesture.mid;
      const cx = (m.x - gesture.ox) / (fitCell * gesture.zoom);
      const cy = (m.y - gesture.oy) / (fitCell * gesture.zoom);
      const zz = Math.min(Math.max(1, z), maxZoom());
      const now = inArea(midpoint(ps));
      setZoom(zz, now.x - cx * fitCell * zz, now.y - cy * fitCell * zz);
    } else if (ps.length === 1 && gesture.x !== undefined) {
      const dx = e.clientX - gesture.x;
      const dy = e.clientY - gesture.y;
      if (!gesture.moved && Math.hypot(dx, dy) >= DRAG_PX) gesture.moved = true;
      if (gesture.moved && zoom > 1) setZoom(zoom, gesture.ox + dx, gesture.oy + dy);
    }
  });
  const release = (e, click) => {
    if (!pointers.has(e.pointerId)) return;
    const wasClick = click && pointers.size === 1 && gesture && !gesture.moved;
    pointers.delete(e.pointerId);
    if (wasClick) select(cellAt(e.clientX, e.clientY));
    // A pinch that loses a finger ends; the other finger does not start a click.
    if (pointers.size === 1) {
      startGesture();
      if (gesture) gesture.moved = true;
    } else if (pointers.size === 0) gesture = null;
  };
  view.addEventListener('pointerup', (e) => release(e, true));
  view.addEventListener('pointercancel', (e) => release(e, false));
  // Ctrl + wheel zooms (a trackpad pinch arrives so); a plain wheel scrolls the page on.
  view.addEventListener(
    'wheel',
    (e) => {
      if (!zoomable() || !(e.ctrlKey || e.metaKey)) return;
      e.preventDefault();
      const p = inArea({ x: e.clientX, y: e.clientY });
      zoomBy(Math.exp(-e.deltaY * 0.01), p.x, p.y);
    },
    { passive: false },
  );

  // ---- keys: arrows move the selection, + - 0 zoom ---------------------------------------
  view.addEventListener('keydown', (e) => {
    if (!world || e.altKey || e.ctrlKey || e.metaKey) return;
    const { rows, cols } = world;
    const at = selected >= 0 ? selected : world.start;
    const next = cellAfterKey(e.key, at, rows, cols);
    if (next !== null) {
      e.preventDefault();
      reveal(next);
      select(next);
    } else if (zoomable() && (e.key === '+' || e.key === '=')) {
      e.preventDefault();
      zoomBy(ZOOM_STEP, ...centreOf(at));
    } else if (zoomable() && (e.key === '-' || e.key === '_')) {
      e.preventDefault();
      zoomBy(1 / ZOOM_STEP, ...centreOf(at));
    } else if (zoomable() && e.key === '0') {
      e.preventDefault();
      setZoom(1, 0, 0);
    }
  });
  /** The centre of cell `i` in the grid area, to zoom about the selection. */
  const centreOf = (i) => [ox + ((i % world.cols) + 0.5) * cell(), oy + (Math.floor(i / world.cols) + 0.5) * cell()];
  view.addEventListener('focus', () => schedule());
  view.addEventListener('blur', () => schedule());

  const resizer = typeof ResizeObserver === 'function' ? new ResizeObserver(() => resize()) : null;
  resizer?.observe(view);
  const scheme = window.matchMedia?.('(prefers-color-scheme: dark)');
  const onScheme = () => {
    readTheme();
    schedule();
  };
  scheme?.addEventListener?.('change', onScheme);

  // ---- drawing ---------------------------------------------------------------------------

  /** Draw on the next frame (a pan or a zoom between renders); a render draws at once. */
  function schedule() {
    if (frame) return;
    frame = requestAnimationFrame(() => {
      frame = 0;
      draw();
    });
  }

  /** One pixel per cell: the kind's colour, shaded by d(s) / max d as the SVG grid shades. */
  function paintCells() {
    const { kinds } = world;
    const data = pixels.data;
    const d = fields?.d;
    const visit = theme.visit;
    for (let i = 0; i < kinds.length; i++) {
      const k = kinds[i];
      const base = theme.base[k];
      let op = 0;
      if (k === OPEN || k === SWAPPED) {
        const t = dMax > 0 && d ? Math.sqrt(Math.max(0, d[i]) / dMax) : 0;
        op = Number.isFinite(t) ? 0.04 + 0.62 * t : 0;
      }
      const p = i * 4;
      data[p] = base[0] + (visit[0] - base[0]) * op;
      data[p + 1] = base[1] + (visit[1] - base[1]) * op;
      data[p + 2] = base[2] + (visit[2] - base[2]) * op;
      data[p + 3] = 255;
    }
    ig.putImageData(pixels, 0, 0);
  }

  function draw() {
    if (!world || !boxW) return;
    if (!theme) readTheme();
    const dpr = canvas.width / boxW;
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.clearRect(0, 0, boxW, boxH);
    paintCells();
    const c = cell();
    const { rows, cols } = world;
    // The visible range of cells.
    const areaW = cols * fitCell;
    const areaH = rows * fitCell;
    const c0 = Math.max(0, Math.floor(-ox / c));
    const c1 = Math.min(cols, Math.ceil((areaW - ox) / c));
    const r0 = Math.max(0, Math.floor(-oy / c));
    const r1 = Math.min(rows, Math.ceil((areaH - oy) / c));
    drawAxes(c, c0, c1, r0, r1);
    g.save();
    g.beginPath();
    g.rect(MARGIN_LEFT, MARGIN_TOP, areaW, areaH);
    g.clip();
    g.translate(MARGIN_LEFT + ox, MARGIN_TOP + oy);
    g.imageSmoothingEnabled = false;
    g.drawImage(image, 0, 0, cols * c, rows * c);
    if (c >= 8) drawLines(c, c0, c1, r0, r1, dpr);
    drawMarks(c, c0, c1, r0, r1);
    if (c >= ARROW_MIN_PX && fields) drawArrows(c, c0, c1, r0, r1);
    drawSelection(c);
    if (episode) drawEpisode(c);
    g.restore();
  }

  /** "Show an episode" (episode.js): the trail to the dot, a ring at the start, the dot. */
  function drawEpisode(c) {
    const { points, shown, head, done } = episode;
    const w = Math.max(1.5, Math.min(5, c * 0.05));
    g.strokeStyle = css(theme.curve);
    g.globalAlpha = 0.75;
    g.lineWidth = w;
    g.lineCap = 'round';
    g.lineJoin = 'round';
    g.beginPath();
    g.moveTo(points[0].x * c, points[0].y * c);
    for (let i = 1; i < shown; i++) g.lineTo(points[i].x * c, points[i].y * c);
    if (!done && head) g.lineTo(head.x * c, head.y * c);
    g.stroke();
    g.globalAlpha = 1;
    const r = Math.max(3, Math.min(11, c * 0.12));
    g.beginPath();
    g.arc(points[0].x * c, points[0].y * c, r * 1.3, 0, 2 * Math.PI);
    g.lineWidth = Math.max(1.5, w * 0.6);
    g.stroke();
    const at = head ?? points[0];
    g.beginPath();
    g.arc(at.x * c, at.y * c, r, 0, 2 * Math.PI);
    g.fillStyle = css(done ? theme.curve : theme['clay-strong']);
    g.fill();
    g.strokeStyle = css(theme.cell);
    g.lineWidth = Math.max(1, r * 0.3);
    g.stroke();
  }

  /** Draw a walk's state (episode.js), or none (null), on the next frame. */
  function drawEpisodeState(state) {
    episode = state;
    el.dataset.episode = state ? (state.done ? 'done' : 'walking') : 'none';
    schedule();
  }

  function drawAxes(c, c0, c1, r0, r1) {
    // Every k-th number, k the first of 1, 2, 5, 10, ... that leaves 26 px between them.
    const steps = [1, 2, 5, 10, 20, 25, 50, 100];
    const k = steps.find((s) => s * c >= 26) ?? 100;
    g.fillStyle = css(theme.muted);
    g.font = `600 11px ${theme.font}`;
    g.textBaseline = 'alphabetic';
    g.save();
    g.beginPath();
    // A little wider than the grid, so the first number is not cut at the corner.
    g.rect(MARGIN_LEFT - 8, 0, boxW - MARGIN_LEFT + 8, MARGIN_TOP);
    g.clip();
    g.textAlign = 'center';
    for (let col = Math.ceil(c0 / k) * k; col < c1; col += k) g.fillText(String(col), MARGIN_LEFT + ox + (col + 0.5) * c, MARGIN_TOP - 5);
    g.restore();
    g.save();
    g.beginPath();
    g.rect(0, MARGIN_TOP - 6, MARGIN_LEFT, boxH - MARGIN_TOP + 6);
    g.clip();
    g.textAlign = 'right';
    for (let row = Math.ceil(r0 / k) * k; row < r1; row += k) g.fillText(String(row), MARGIN_LEFT - 5, MARGIN_TOP + oy + (row + 0.5) * c + 4);
    g.restore();
  }

  function drawLines(c, c0, c1, r0, r1, dpr) {
    g.strokeStyle = css(theme.line);
    g.lineWidth = 1 / dpr;
    g.beginPath();
    for (let col = c0; col <= c1; col++) {
      g.moveTo(col * c, r0 * c);
      g.lineTo(col * c, r1 * c);
    }
    for (let row = r0; row <= r1; row++) {
      g.moveTo(c0 * c, row * c);
      g.lineTo(c1 * c, row * c);
    }
    g.stroke();
  }

  /** A box of side `s` at (x, y), moved inside the grid (a mark on an edge cell stays whole). */
  function inside(x, y, s) {
    const c = cell();
    return [Math.min(Math.max(x, 0), world.cols * c - s), Math.min(Math.max(y, 0), world.rows * c - s)];
  }

  /** Terminals (outlined at any size, their symbol once it fits), swapped cells, the start. */
  function drawMarks(c, c0, c1, r0, r1) {
    const { cols, kinds } = world;
    const visible = (i) => {
      const r = Math.floor(i / cols);
      const k = i % cols;
      return r >= r0 - 1 && r <= r1 && k >= c0 - 1 && k <= c1;
    };
    for (const [i, t] of world.terminals) {
      if (!visible(i)) continue;
      const x = (i % cols) * c;
      const y = Math.floor(i / cols) * c;
      const look = terminalKind(t.reward);
      const ink = css(theme[look]);
      // Never smaller than 8 px, so a goal on a 100 x 100 world shows at the full view.
      const s = Math.max(c, 8);
      const [lx, ly] = inside(x + c / 2 - s / 2, y + c / 2 - s / 2, s);
      g.strokeStyle = ink;
      g.lineWidth = Math.max(1.5, c * 0.06);
      g.strokeRect(lx + g.lineWidth / 2, ly + g.lineWidth / 2, s - g.lineWidth, s - g.lineWidth);
      if (c < 12) continue;
      const cx = x + c / 2;
      const cy = y + c * (c >= 44 ? 0.43 : 0.5);
      const R = c * 0.21;
      g.fillStyle = ink;
      if (look === 'goal') {
        g.beginPath();
        for (let p = 0; p < 10; p++) {
          const rad = p % 2 === 0 ? R : R * 0.43;
          const a = -Math.PI / 2 + (p * Math.PI) / 5;
          g.lineTo(cx + rad * Math.cos(a), cy + rad * Math.sin(a));
        }
        g.closePath();
        g.fill();
      } else if (look === 'trap') {
        g.lineWidth = Math.max(1.5, c * 0.06);
        g.lineCap = 'round';
        g.beginPath();
        g.moveTo(cx - R * 0.7, cy - R * 0.7);
        g.lineTo(cx + R * 0.7, cy + R * 0.7);
        g.moveTo(cx + R * 0.7, cy - R * 0.7);
        g.lineTo(cx - R * 0.7, cy + R * 0.7);
        g.stroke();
      } else {
        g.lineWidth = Math.max(1.5, c * 0.05);
        g.beginPath();
        g.arc(cx, cy, R * 0.76, 0, 2 * Math.PI);
        g.stroke();
      }
      if (c >= 44) {
        g.fillStyle = css(theme.ink);
        g.font = `600 ${Math.round(c * 0.13)}px ${theme.font}`;
        g.textAlign = 'center';
        g.fillText(terminalText(t), cx, y + c * 0.84);
      }
    }
    if (c >= 8) {
      g.strokeStyle = css(theme.swap);
      g.fillStyle = css(theme.swap);
      g.lineWidth = Math.max(1, c * 0.02);
      g.setLineDash([Math.max(2, c * 0.07), Math.max(2, c * 0.05)]);
      for (let r = r0; r < r1; r++) {
        for (let k = c0; k < c1; k++) {
          if (kinds[r * cols + k] !== SWAPPED) continue;
          g.strokeRect(k * c + c * 0.06, r * c + c * 0.06, c * 0.88, c * 0.88);
          if (c >= 28) {
            g.font = `700 ${Math.round(c * 0.2)}px ${theme.font}`;
            g.textAlign = 'right';
            g.fillText('\u21c4', k * c + c * 0.91, r * c + c * 0.21);
          }
        }
      }
      g.setLineDash([]);
    }
    const sx = (world.start % cols) * c;
    const sy = Math.floor(world.start / cols) * c;
    g.strokeStyle = css(theme.ink);
    g.fillStyle = css(theme.muted);
    if (c >= 40) {
      g.font = `600 ${Math.round(c * 0.11)}px ${theme.font}`;
      g.textAlign = 'left';
      g.fillText('start', sx + c * 0.06, sy + c * 0.16);
    } else {
      // A ring around the start cell, 14 px across at least (around the selection's 9 px box).
      g.lineWidth = 1.5;
      g.beginPath();
      g.arc(sx + c / 2, sy + c / 2, Math.max(7, c * 0.46), 0, 2 * Math.PI);
      g.stroke();
    }
  }

  /** Four arrows per visible live cell, batched into few paths (one per fill). */
  function drawArrows(c, c0, c1, r0, r1) {
    const { cols, kinds } = world;
    const pi = fields.pi;
    const k = c / 100;
    const plain = new Map(); // alpha (in 20ths) -> Path2D
    const fav = new Path2D();
    const tie = new Path2D();
    const hub = new Path2D();
    for (let r = r0; r < r1; r++) {
      for (let col = c0; col < c1; col++) {
        const i = r * cols + col;
        if (kinds[i] !== OPEN && kinds[i] !== SWAPPED) continue;
        for (let a = 0; a < 4; a++) probsAt[a] = pi[i * 4 + a];
        const { leader, tied } = favoured(probsAt);
        const cx = (col + 0.5) * c;
        const cy = (r + 0.5) * c;
        for (let a = 0; a < 4; a++) {
          const p = Number.isFinite(probsAt[a]) ? Math.min(1, Math.max(0, probsAt[a])) : 0;
          let path;
          if (a === leader) path = fav;
          else if (tied.includes(a)) path = tie;
          else {
            const alpha = Math.round(20 * (0.35 + 0.65 * Math.min(1, p * 3)));
            path = plain.get(alpha);
            if (!path) plain.set(alpha, (path = new Path2D()));
          }
          arrow(path, cx, cy, k, a, p);
        }
        hub.moveTo(cx + 3.2 * k, cy);
        hub.arc(cx, cy, 3.2 * k, 0, 2 * Math.PI);
      }
    }
    g.fillStyle = css(theme.arrow);
    for (const [alpha, path] of plain) {
      g.globalAlpha = alpha / 20;
      g.fill(path);
    }
    g.globalAlpha = 1;
    g.fill(hub);
    g.fillStyle = css(theme.clay);
    g.fill(fav);
    g.fillStyle = css(theme.cell);
    g.fill(tie);
    g.strokeStyle = css(theme.dark ? theme.clay : theme['clay-strong']);
    g.lineWidth = 2.2 * k;
    g.stroke(tie);
  }

  function drawSelection(c) {
    if (selected < 0) return;
    const x = (selected % world.cols) * c;
    const y = Math.floor(selected / world.cols) * c;
    const focused = document.activeElement === view || el.getRootNode().activeElement === view;
    g.strokeStyle = css(focused ? theme.focus : theme.ink);
    const w = Math.max(2, Math.min(3, c * 0.06));
    g.lineWidth = w;
    // Never smaller than 9 px, so the selection shows at the full view of a large world.
    const s = Math.max(c, 9);
    const [lx, ly] = inside(x + c / 2 - s / 2, y + c / 2 - s / 2, s);
    g.strokeRect(lx + w / 2, ly + w / 2, s - w, s - w);
  }

  // ---- the screen reader's summary ----------------------------------------------------------

  function describe() {
    const { rows, cols } = world;
    const at = (i) => `(${Math.floor(i / cols)}, ${i % cols})`;
    const head = `${rows} by ${cols} cells, start ${at(world.start)}.`;
    if (selected < 0 || !fields) return head;
    const kind = world.kinds[selected];
    const t = world.terminals.get(selected);
    const what = t ? `terminal ${terminalText(t)}` : KIND_NAMES[kind];
    if (kind !== OPEN && kind !== SWAPPED) return `${head} Selected cell ${at(selected)}: ${what}.`;
    for (let a = 0; a < 4; a++) probsAt[a] = fields.pi[selected * 4 + a];
    const { leader, tied } = favoured(probsAt);
    const favours = leader >= 0 ? `favours ${MOVES[leader]} (${fixed(probsAt[leader], 2)})` : tied.length ? `ties ${tied.map((a) => MOVES[a]).join(' and ')}` : 'no clear favourite';
    return `${head} Selected cell ${at(selected)}: ${what}, visits d(s) ${fixed(fields.d[selected], 3)}, value V(s) ${signed(fields.v[selected], 4)}, ${favours}.`;
  }

  /**
   * Draw the run's view (`view.layout`, `view.fields`, `view.selected`, `view.dMax`). The
   * summary is spoken when the selection or the world changes, not at every step: a live
   * region that changed 30 times a second would drown everything else out.
   */
  function update(v) {
    const layout = v.layout;
    // The model hands the same layout object for as long as the run lasts; a new one is
    // compared by content (a new run on the same world keeps its zoom and pan).
    if (layout !== lastLayout) {
      lastLayout = layout;
      const key = `${layout.rows}x${layout.cols}@${layout.start}|${layout.walls.join(';')}|${layout.swapped.join(';')}|${layout.terminals.map((t) => `${t.row},${t.col},${t.reward},${t.name}`).join(';')}`;
      if (key !== shapeKey) {
        shapeKey = key;
        setWorld(layout);
      }
    }
    fields = v.fields;
    selected = v.selected ?? -1;
    dMax = Number.isFinite(v.dMax) ? v.dMax : 0;
    setText(shadeMax, fixed(dMax, dMax >= 10 ? 1 : dMax >= 1 ? 2 : 3));
    const said = `${shapeKey}|${selected}`;
    if (said !== summaryKey) {
      summaryKey = said;
      setText(summary, describe());
    }
    if (frame) {
      cancelAnimationFrame(frame);
      frame = 0;
    }
    if (!boxW) resize();
    draw();
  }

  function destroy() {
    resizer?.disconnect();
    scheme?.removeEventListener?.('change', onScheme);
    if (frame) cancelAnimationFrame(frame);
  }

  /** For tests and the image export: where cell (row, col)'s centre is, in client pixels. */
  function cellCentre(row, col) {
    const box = canvas.getBoundingClientRect();
    return { x: box.left + MARGIN_LEFT + ox + (col + 0.5) * cell(), y: box.top + MARGIN_TOP + oy + (row + 0.5) * cell(), cell: cell(), zoom };
  }

  return { el, legend, canvas, update, destroy, cellCentre, zoomBy, setZoom, drawEpisode: drawEpisodeState };
}
