// The return curve J(theta_k) against the step k, with its axis titles, the optimal level J*,
// a mark at every control change on it (a button each: its label on hover and on focus), a
// linear or logarithmic step axis, and under it the alignment history: cos(g_hat, g*) per
// step, the area below zero shaded, with the exact count of steps that went downhill.
//
// The step axis is the run's clock, the timeline's: after a reset the new curve (from
// theta = 0 again) continues to the right of the old one, which the core keeps (the last
// few, views/model.js reads them when they change) and which is drawn fainter, so the scrub
// bar, a click on the curve and the cursor all mean one step.
//
// Everything drawn comes from the core's snapshot: the curve's points (decimated in the core,
// history.rs, which also keeps the early steps a log axis needs), the downhill count (every
// step, not the kept points) and the change marks (the run description's edits since the
// last reset). The SVGs' coordinate systems are their sizes in CSS pixels (a ResizeObserver
// keeps them in step), so lines and text stay crisp at any density.

import { h, s, setAttr, setText, uniqueId } from '../dom.js';
import { count, fixed } from '../format.js';
import { createBandLayer } from './band.js';

// The top margin holds the change marks' buttons (3 to 15 px, styles/pglab.css) above the
// "optimal J*" label, which sits just under the plot's top when J* is the highest value.
const M = { top: 26, right: 14, bottom: 40, left: 52 };
/** Where a change mark's button ends: its line starts there. */
const MARK_BOTTOM = 15;
/** The alignment strip's own height and margins (its left and right are the curve's). */
const STRIP = { top: 8, bottom: 8 };
const NICE = [1, 1.5, 2, 2.5, 3, 4, 5, 6, 8, 10];
/** Marks drawn at most (the latest): beyond this they would be a solid band anyway (the
 * snapshot carries as many: MAX_MARKS in crates/pglab-wasm/src/instruments.rs). */
const MAX_MARKS = 120;

function niceCeil(x) {
  const e = 10 ** Math.floor(Math.log10(x));
  return NICE.find((n) => n * e >= x - 1e-9) * e;
}

/**
 * The alignment strip's frame, shared with the side-by-side chart: gridlines at cos = 1, 0 and
 * -1, the band below zero (a step downhill) and the title's place.
 */
export function drawStripFrame({ strip, stripAxis, belowBand, stripTitle }, scale, M, width, sh) {
  strip.setAttribute('viewBox', `0 0 ${width} ${sh}`);
  stripAxis.replaceChildren();
  for (const v of [1, 0, -1]) {
    stripAxis.append(
      s('line', { x1: M.left, x2: width - M.right, y1: scale.sy(v), y2: scale.sy(v), class: v === 0 ? 'pg-zero' : null }),
      s('text', { x: M.left - 7, y: scale.sy(v) + 4, 'text-anchor': 'end' }, fixed(v, 0)),
    );
  }
  setAttr(belowBand, 'x', M.left);
  setAttr(belowBand, 'width', width - M.left - M.right);
  setAttr(belowBand, 'y', scale.sy(0));
  setAttr(belowBand, 'height', scale.sy(-1) - scale.sy(0));
  setAttr(stripTitle, 'transform', `translate(13 ${(sh / 2).toFixed(1)}) rotate(-90)`);
}

/**
 * Hover wiring shared with the side-by-side chart: for each `[target, box]`, a pointer move
 * over `target` calls `onMove(px)` with the pointer's x in `box`'s pixels; leaving calls `onLeave()`.
 */
export function wireHover(pairs, onMove, onLeave) {
  for (const [target, box] of pairs) {
    target.addEventListener('pointermove', (e) => onMove(e.clientX - box.getBoundingClientRect().left));
    target.addEventListener('pointerleave', onLeave);
  }
}

/** The index in 0..n-1 whose x (`xAt(i)`, increasing with i) is nearest `px`: a binary search. */
export function nearestIndex(n, xAt, px) {
  let lo = 0;
  let hi = n - 1;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (xAt(mid) < px) lo = mid;
    else hi = mid;
  }
  return Math.abs(xAt(lo) - px) <= Math.abs(xAt(hi) - px) ? lo : hi;
}

/**
 * The return chart's gridlines, shared with the side-by-side chart: J ticks across `gridY`
 * (`y(j)` in pixels, the zero line marked), the step axis's ticks and baseline in `gridX`.
 */
export function drawGrid({ gridY, gridX }, axis, y, yLo, yHi, M, width, height) {
  gridY.replaceChildren();
  const ys = ticks(yLo, yHi, 4);
  const gap = ys.length > 1 ? ys[1] - ys[0] : 1;
  const digits = Math.max(0, Math.min(3, -Math.floor(Math.log10(gap) + 1e-9)));
  for (const v of ys) {
    gridY.append(
      s('line', { x1: M.left, x2: width - M.right, y1: y(v), y2: y(v), class: v === 0 ? 'pg-zero' : null }),
      s('text', { x: M.left - 7, y: y(v) + 4, 'text-anchor': 'end' }, fixed(v, digits)),
    );
  }
  gridX.replaceChildren();
  for (const v of axis.ticks) {
    gridX.append(
      s('line', { x1: axis.x(v), x2: axis.x(v), y1: height - M.bottom, y2: height - M.bottom + 4 }),
      s('text', { x: axis.x(v), y: height - M.bottom + 17, 'text-anchor': 'middle' }, count(v)),
    );
  }
  gridX.append(s('line', { x1: M.left, x2: width - M.right, y1: height - M.bottom, y2: height - M.bottom, class: 'pg-base' }));
}

/**
 * Append `hist`'s points (a segment's curve begun at clock `from`) to `out` as [clock, J,
 * alignment, step k, first of a segment after another].
 */
function addSegment(out, hist, from) {
  let first = true;
  for (let i = 0; i < hist.steps.length; i++) {
    if (!Number.isFinite(hist.returns[i])) continue;
    out.push([from + hist.steps[i], hist.returns[i], hist.alignments[i], hist.steps[i], first && out.length > 0]);
    first = false;
  }
}

export function ticks(lo, hi, approx) {
  const raw = (hi - lo) / approx;
  const e = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 2.5, 5, 10].find((n) => n * e >= raw) * e;
  const out = [];
  for (let v = Math.ceil(lo / step - 1e-9) * step; v <= hi + 1e-9; v += step) out.push(Math.abs(v) < 1e-12 ? 0 : v);
  return out;
}

/**
 * The step axis: `x(k)` in pixels, its ticks and its right end. Log scale is over 1 + k, so
 * step 0 (the start) sits at the left edge and the decades are 1, 10, 100, ...
 */
export function stepAxis(lastStep, log, left, width) {
  if (log) {
    const max = niceCeil(Math.max(100, lastStep));
    const span = Math.log10(1 + max);
    const x = (k) => left + (Math.log10(1 + Math.max(0, k)) / span) * width;
    const marks = [0];
    for (let k = 1; k <= max; k *= 10) marks.push(k);
    return { x, ticks: marks, max };
  }
  const max = niceCeil(Math.max(50, lastStep));
  const x = (k) => left + (k / max) * width;
  return { x, ticks: ticks(0, max, Math.max(2, Math.round(width / 90))), max };
}

/**
 * The hover's step size for step `k` of a shrinking schedule, alpha_k = alpha / (1 + k / tau)
 * at the run's alpha and tau ('' for a constant step size, where alpha_k = alpha is in the
 * Steps card already).
 */
export function stepSizeAt(settings, k) {
  if (!settings || settings.schedule !== 'shrinking' || typeof k !== 'number') return '';
  const a = settings.alpha / (1 + k / settings.tau);
  return Number.isFinite(a) ? `  \u00b7  \u03b1_k = ${fixed(a, a >= 1 ? 2 : 4)}` : '';
}

/** How each kind of class best was found, in a few words (the core's `method` is the hover). */
const BEST_HOW = {
  'closed-form': 'closed form',
  ascent: 'by ascent from 8 starts',
  'dynamic-programming': 'best \u03b5-greedy, by dynamic programming',
  'greedy-moves': 'best \u03b5-greedy, 4 greedy moves tried',
  'upper-bound': '\u03b5-greedy, at most',
};

/**
 * The class-best line of a view, or null when the class reaches J* (J*'s line is then the
 * only one) or the core did not find it: `{value, label, method}`.
 */
export function classBestLine(view) {
  const b = view.classBest;
  if (!b || b.reachesOptimal || !Number.isFinite(b.value)) return null;
  const how = BEST_HOW[b.key] ?? b.key;
  return { value: b.value, label: `best for these features = ${fixed(b.value, 3)} (${how})`, method: b.method };
}

/**
 * `onLogSteps(on)`: the log-axis box was toggled. `markLabel(mark)`: the words for a change
 * mark of the snapshot (`{clock, kind, knob, value}`), in the knob table's labels.
 */
export function createCurve({ onLogSteps, markLabel = (m) => m.kind, onSeek = null } = {}) {
  const fillId = uniqueId('pg-fill');
  const svg = s('svg', { class: 'pg-curve-svg', role: 'img', 'aria-label': 'Return per step, with the optimal level and the control changes' });
  const gradient = s(
    'linearGradient',
    { id: fillId, x1: 0, y1: 0, x2: 0, y2: 1 },
    s('stop', { offset: '0%', class: 'pg-fill-top' }),
    s('stop', { offset: '100%', class: 'pg-fill-bottom' }),
  );
  const gridY = s('g', { class: 'pg-axis pg-axis-y' });
  const gridX = s('g', { class: 'pg-axis pg-axis-x' });
  const titleY = s('text', { class: 'pg-axis-title', 'text-anchor': 'middle' }, 'return J(\u03b8)');
  const titleX = s('text', { class: 'pg-axis-title', 'text-anchor': 'middle' }, 'step k');
  const markLines = s('g', { class: 'pg-mark-lines' });
  const optLine = s('line', { class: 'pg-opt-line' });
  const optLabel = s('text', { class: 'pg-opt-label', 'text-anchor': 'end' });
  // The best return of the run's policy class, when it cannot reach J* (the core's class best).
  const bestLine = s('line', { class: 'pg-opt-line pg-best-line', visibility: 'hidden' });
  const bestTitle = s('title');
  const bestText = document.createTextNode('');
  const bestLabel = s('text', { class: 'pg-best-label', 'text-anchor': 'end', visibility: 'hidden' }, bestTitle);
  bestLabel.prepend(bestText);
  const area = s('path', { class: 'pg-area', fill: `url(#${fillId})` });
  const line = s('path', { class: 'pg-line' });
  // The curves before the last resets (the run keeps a few), fainter.
  const oldLine = s('path', { class: 'pg-line-old' });
  const head = s('circle', { class: 'pg-head', r: 3.5 });
  const empty = s('text', { class: 'pg-empty', 'text-anchor': 'middle' }, 'Press Play or Step and the curve starts here.');
  const hoverLine = s('line', { class: 'pg-hover-line' });
  const hoverDot = s('circle', { class: 'pg-hover-dot', r: 4 });
  const hover = s('g', { class: 'pg-hover', visibility: 'hidden' }, hoverLine, hoverDot);
  const hit = s('rect', { class: 'pg-hit' });
  const band = createBandLayer();
  // The timeline's cursor: the step shown while it is an earlier one.
  const cursorLine = s('line', { class: 'pg-cursor-line' });
  const cursorDot = s('circle', { class: 'pg-cursor-dot', r: 4.5 });
  const cursor = s('g', { class: 'pg-cursor', visibility: 'hidden' }, cursorLine, cursorDot);
  svg.append(s('defs', null, gradient), gridY, gridX, titleY, titleX, markLines, optLine, optLabel, bestLine, bestLabel, area, band.el, oldLine, line, head, empty, cursor, hover, hit);

  // The alignment strip: -1 to 1, the zero line, the area below zero shaded.
  const strip = s('svg', { class: 'pg-strip-svg', role: 'img', 'aria-label': 'Alignment per step; below zero the step went downhill' });
  const stripAxis = s('g', { class: 'pg-axis pg-axis-y' });
  // Below zero, tinted: a step there went downhill.
  const belowBand = s('rect', { class: 'pg-below-band' });
  const stripTitle = s('text', { class: 'pg-axis-title', 'text-anchor': 'middle' }, 'alignment');
  const below = s('path', { class: 'pg-downhill' });
  const stripLine = s('path', { class: 'pg-align-line' });
  const stripHover = s('line', { class: 'pg-hover-line', visibility: 'hidden' });
  const stripHit = s('rect', { class: 'pg-strip-hit' });
  const stripCursor = s('line', { class: 'pg-cursor-line', visibility: 'hidden' });
  strip.append(belowBand, stripAxis, stripTitle, below, stripLine, stripCursor, stripHover, stripHit);

  const tip = h('div', { class: 'pg-tip', hidden: true, 'aria-hidden': 'true' });
  const markBox = h('div', { class: 'pg-marks' });
  const downhill = h('output', { class: 'pg-downhill-count', 'aria-label': 'Steps downhill' }, 'steps downhill: 0 of 0');
  const logBox = h('input', { type: 'checkbox', class: 'pg-log-steps', id: uniqueId('pg-f'), onchange: () => onLogSteps?.(logBox.checked) });
  const logLabel = h('label', { class: 'pg-check pg-log-toggle', for: logBox.id }, logBox, h('span', null, 'Log step axis'));
  const foot = h('div', { class: 'pg-strip-foot' }, downhill, logLabel);
  const el = h('div', { class: 'pg-curve-box' }, svg, markBox, h('div', { class: 'pg-strip-box' }, strip), foot, tip);

  let width = 0;
  let height = 0;
  let stripHeight = 0;
  let last = null; // the last view and options
  let lastOpts = {};
  let pts = []; // [clock, J, alignment, step k, first of a segment] drawn
  let earlierPts = { curves: null, begun: -1, pts: [] };
  let scale = null;
  let axesKey = '';
  let marksKey = '';
  let markButtons = [];

  function layout(w, hgt) {
    if (!(w > 0 && hgt > 0)) return;
    width = Math.max(120, Math.round(w));
    height = Math.max(100, Math.round(hgt));
    svg.setAttribute('viewBox', `0 0 ${width} ${height}`);
    axesKey = '';
    marksKey = '';
    if (last) update(last, lastOpts);
  }
  function layoutStrip(hgt) {
    if (!(hgt > 0)) return;
    stripHeight = Math.max(30, Math.round(hgt));
    axesKey = '';
    if (last) update(last, lastOpts);
  }

  // The size arrives after layout and before paint, so the first frame is drawn at the right
  // size without forcing a synchronous layout.
  const ro =
    typeof ResizeObserver === 'function'
      ? new ResizeObserver((entries) => {
          for (const e of entries) {
            if (e.target === svg) layout(e.contentRect.width, e.contentRect.height);
            else layoutStrip(e.contentRect.height);
          }
        })
      : null;
  ro?.observe(svg);
  ro?.observe(strip);

  /**
   * Draw `view`; `opts`: `logSteps` (a log-scale step axis), `extraMarks` (marks the page
   * knows and the run cannot: the change of world or features that started it) and `band`
   * (a seed band, views/band.js).
   */
  function update(view, opts = {}) {
    last = view;
    lastOpts = opts;
    if (logBox.checked !== Boolean(opts.logSteps)) logBox.checked = Boolean(opts.logSteps);
    const since = (view.segmentStart ?? 0) > 0 ? ' since the reset' : '';
    setText(downhill, `steps downhill: ${count(view.downhill ?? 0)} of ${count(view.recorded ?? 0)}${since}`);
    setAttr(downhill, 'data-downhill', view.downhill ?? 0);
    setAttr(downhill, 'data-of', view.recorded ?? 0);
    if (!width && !ro) {
      const r = svg.getBoundingClientRect();
      layout(r.width, r.height);
      layoutStrip(strip.getBoundingClientRect().height);
    }
    if (!width) return;
    // The curve is the run's, to its end, also while the timeline shows an earlier step.
    const past = view.viewing !== null && view.viewing !== undefined;
    const endStep = past ? view.runStep : view.step;
    const endRet = past ? view.runRet : view.ret;
    const begun = view.segmentStart ?? 0;
    const endClock = begun + endStep;
    // [clock, J, alignment, step k of its segment, first of a segment]; the earlier
    // segments' points first (each ends where the reset after it began the next).
    // The earlier segments change only at a reset (the model hands the same array until
    // then): their points are gathered once, not every frame.
    const earlier = view.earlier ?? [];
    if (earlierPts.curves !== earlier || earlierPts.begun !== begun) {
      const out = [];
      for (const c of earlier) if (c.begun < begun) addSegment(out, c, c.begun);
      earlierPts = { curves: earlier, begun, pts: out };
    }
    pts = earlierPts.pts.slice();
    const current = pts.length;
    addSegment(pts, view.history, begun);
    // The current state is the curve's newest point: J(theta_n) after n steps (no step from
    // it yet, so no alignment).
    if ((endStep > 0 || begun > 0) && (pts.length === current || pts[pts.length - 1][0] < endClock) && Number.isFinite(endRet)) {
      pts.push([endClock, endRet, null, endStep, pts.length === current && current > 0]);
    }
    const resets = begun > 0;

    const iw = width - M.left - M.right;
    const ih = height - M.top - M.bottom;
    const axis = stepAxis(endClock, Boolean(opts.logSteps), M.left, iw);
    // J*, the current J and everything drawn, with 0 when it is near; a little headroom.
    const best = classBestLine(view);
    let lo = Math.min(view.optimal, endRet, best?.value ?? Infinity);
    let hi = Math.max(view.optimal, endRet);
    for (const p of pts) {
      if (p[1] < lo) lo = p[1];
      if (p[1] > hi) hi = p[1];
    }
    if (opts.band) {
      lo = Math.min(lo, opts.band.min);
      hi = Math.max(hi, opts.band.max);
    }
    if (lo > 0 || (hi >= 0 && lo > -0.1 * (hi - lo))) lo = Math.min(lo, -0.1 * Math.max(hi, 0.5));
    const span = Math.max(hi - lo, 1e-9);
    const unit = 10 ** Math.floor(Math.log10(span)) / 10;
    const yLo = Math.floor((lo - 0.02 * span) / unit) * unit;
    const yHi = Math.max(hi + 0.08 * span, view.optimal > 0 ? 0.5 : -Infinity);
    const x = axis.x;
    const y = (j) => M.top + (1 - (j - yLo) / (yHi - yLo)) * ih;
    const sh = stripHeight || 64;
    const sy = (a) => STRIP.top + ((1 - a) / 2) * (sh - STRIP.top - STRIP.bottom);
    scale = { x, y, sy, log: Boolean(opts.logSteps), max: axis.max, end: endClock, resets };

    const key = `${width}|${height}|${sh}|${axis.max}|${scale.log}|${yLo}|${yHi}|${view.optimal}|${resets}|${best?.value}|${best?.label}`;
    if (key !== axesKey) {
      axesKey = key;
      marksKey = '';
      drawAxes(axis, y, yLo, yHi, view.optimal, sh, best, Boolean(view.classBestSearching));
      for (const r of [hit, stripHit]) {
        setAttr(r, 'x', M.left);
        setAttr(r, 'width', iw);
      }
      setAttr(hit, 'y', M.top);
      setAttr(hit, 'height', ih);
      setAttr(stripHit, 'y', 0);
      setAttr(stripHit, 'height', sh);
      setAttr(empty, 'x', M.left + iw / 2);
      // The hint stays inside the plot: a narrow one gets the short words.
      setText(empty, iw < 290 ? 'Press Play or Step.' : 'Press Play or Step and the curve starts here.');
      setAttr(empty, 'y', M.top + ih * 0.62);
    }

    if (pts.length) {
      // One pass over pixel columns: more points than columns draw nothing more, so each
      // column gets the curve's last J there and the alignment's range (its lowest value
      // shades the area below zero), which keeps a frame's work bounded by the width.
      let d = '';
      let a = '';
      let b = '';
      // Where the current segment's path begins in `d` (the area fills under it alone).
      let dCurrent = current < pts.length ? 0 : null;
      const zero = sy(0).toFixed(1);
      let col = null; // {x, j, lo, hi} of the column being gathered
      let open = false;
      let lastX = '';
      const flush = () => {
        const px = col.x.toFixed(1);
        if (col.brk) {
          // A reset: the next segment's path starts afresh (no line down to its theta = 0).
          if (open) b += `L${lastX} ${zero}Z`;
          open = false;
        }
        if (col.first) dCurrent = d.length;
        d += `${d && !col.brk ? 'L' : 'M'}${px} ${y(col.j).toFixed(1)}`;
        if (col.lo !== null) {
          const top = sy(col.hi).toFixed(1);
          a += `${open ? 'L' : 'M'}${px} ${top}`;
          if (col.lo !== col.hi) a += `L${px} ${sy(col.lo).toFixed(1)}`;
          b += col.lo < 0 ? `${open ? 'L' : `M${px} ${zero}L`}${px} ${sy(col.lo).toFixed(1)}` : `${open ? 'L' : 'M'}${px} ${zero}`;
          open = true;
          lastX = px;
        } else if (open) {
          b += `L${lastX} ${zero}Z`;
          open = false;
        }
      };
      for (let i = 0; i < pts.length; i++) {
        const p = pts[i];
        const px = x(p[0]);
        const al = typeof p[2] === 'number' ? p[2] : null;
        if (col && !p[4] && i !== current && Math.round(px) === Math.round(col.x) && i < pts.length - 1) {
          col.j = p[1];
          if (al !== null) {
            col.lo = col.lo === null ? al : Math.min(col.lo, al);
            col.hi = col.hi === null ? al : Math.max(col.hi, al);
          }
          continue;
        }
        if (col) flush();
        col = { x: px, j: p[1], lo: al, hi: al, brk: p[4], first: i === current };
      }
      flush();
      if (open) b += `L${lastX} ${zero}Z`;
      if (dCurrent === null) dCurrent = d.length;
      // The earlier segments' part of the line drawn apart, fainter.
      line.setAttribute('d', d.slice(dCurrent));
      oldLine.setAttribute('d', d.slice(0, dCurrent));
      stripLine.setAttribute('d', a);
      below.setAttribute('d', b);
      // The area fills down to 0 when 0 is on the plot, otherwise to the bottom.
      const base = y(yLo <= 0 && 0 <= yHi ? 0 : yLo).toFixed(1);
      const from = pts[Math.min(current, pts.length - 1)][0];
      area.setAttribute('d', dCurrent < d.length ? `${d.slice(dCurrent)}L${x(pts[pts.length - 1][0]).toFixed(1)} ${base}L${x(from).toFixed(1)} ${base}Z` : '');
      const lastP = pts[pts.length - 1];
      setAttr(head, 'cx', x(lastP[0]).toFixed(1));
      setAttr(head, 'cy', y(lastP[1]).toFixed(1));
      setAttr(head, 'visibility', 'visible');
      setAttr(empty, 'visibility', 'hidden');
    } else {
      for (const p of [line, oldLine, area, stripLine, below]) p.setAttribute('d', '');
      setAttr(head, 'visibility', 'hidden');
      setAttr(empty, 'visibility', 'visible');
    }
    // The seed band is over the current segment's steps.
    band.draw(opts.band ?? null, { ...scale, x: (k) => x(begun + k) }, `${key}|${begun}`, endStep);
    drawMarks(view, opts.extraMarks ?? [], endClock);
    drawCursor(view, past);
    if (hovering !== null) showHover(hovering);
  }

  /** The cursor at the step shown (the run's clock), J there exactly. */
  function drawCursor(view, past) {
    const k = past ? view.viewing : -1;
    const on = past && k >= 0 && Number.isFinite(view.ret);
    setAttr(cursor, 'visibility', on ? 'visible' : 'hidden');
    setAttr(stripCursor, 'visibility', on ? 'visible' : 'hidden');
    setAttr(cursor, 'data-step', on ? k : '');
    if (!on) return;
    const cx = scale.x(k).toFixed(1);
    for (const [l, y1, y2] of [
      [cursorLine, M.top, height - M.bottom],
      [stripCursor, 0, stripHeight || 64],
    ]) {
      setAttr(l, 'x1', cx);
      setAttr(l, 'x2', cx);
      setAttr(l, 'y1', y1);
      setAttr(l, 'y2', y2);
    }
    setAttr(cursorDot, 'cx', cx);
    setAttr(cursorDot, 'cy', scale.y(view.ret).toFixed(1));
  }

  /** The step of the curve under pixel `px` (the inverse of the step axis), clamped to the run. */
  function stepAt(px) {
    const iw = width - M.left - M.right;
    const t = Math.max(0, Math.min(1, (px - M.left) / iw));
    const k = scale.log ? 10 ** (t * Math.log10(1 + scale.max)) - 1 : t * scale.max;
    return Math.max(0, Math.min(scale.end, Math.round(k)));
  }

  function drawAxes(axis, y, yLo, yHi, optimal, sh, best, searching) {
    drawGrid({ gridY, gridX }, axis, y, yLo, yHi, M, width, height);
    const midY = M.top + (height - M.top - M.bottom) / 2;
    setAttr(titleY, 'transform', `translate(13 ${midY.toFixed(1)}) rotate(-90)`);
    setAttr(titleX, 'x', (M.left + (width - M.right)) / 2);
    setAttr(titleX, 'y', height - 4);
    const notes = [scale.resets && 'k starts again at each reset', scale.log && 'log scale, from 0'].filter(Boolean);
    const title = scale.resets ? 'step of the run' : 'step k';
    setText(titleX, notes.length ? `${title} (${notes.join('; ')})` : title);
    const yo = y(optimal);
    optLine.setAttribute('x1', M.left);
    optLine.setAttribute('x2', width - M.right);
    optLine.setAttribute('y1', yo);
    optLine.setAttribute('y2', yo);
    optLabel.setAttribute('x', width - M.right - 2);
    optLabel.setAttribute('y', yo - 6);
    // A large world's class best is found off the page's thread, in seconds (class-best.js).
    setText(optLabel, `optimal J* = ${fixed(optimal, 3)}${searching ? ' (finding the best for these features\u2026)' : ''}`);
    const show = best ? 'visible' : 'hidden';
    setAttr(bestLine, 'visibility', show);
    setAttr(bestLabel, 'visibility', show);
    if (best) {
      const yb = y(best.value);
      setAttr(bestLine, 'x1', M.left);
      setAttr(bestLine, 'x2', width - M.right);
      setAttr(bestLine, 'y1', yb);
      setAttr(bestLine, 'y2', yb);
      setAttr(bestLabel, 'x', width - M.right - 2);
      // Under its line when J* is close above it, so the two labels do not overlap.
      setAttr(bestLabel, 'y', yo - yb > -16 && yo - yb < 16 ? yb + 14 : yb - 6);
      setAttr(bestLabel, 'data-value', best.value);
      if (bestText.data !== best.label) bestText.data = best.label;
      setText(bestTitle, best.method);
    }

    drawStripFrame({ strip, stripAxis, belowBand, stripTitle }, scale, M, width, sh);
    setText(stripTitle, sh >= 70 ? 'alignment' : 'cos');
  }

  /** The change marks: a line each in the plot and a button above it (rebuilt when they change). */
  function drawMarks(view, extra, endClock) {
    // Each at the run's clock (a mark the page adds, the world's, is at the run's start).
    // The snapshot carries the latest marks up to the run's clock, and how many there are.
    const all = [...extra, ...(view.marks ?? [])].filter((m) => m.clock <= Math.max(endClock, 0));
    const shown = all.slice(-MAX_MARKS);
    const total = extra.length + (view.marksTotal ?? view.marks?.length ?? 0);
    const key = `${axesKey}|${total}|${shown.map((m) => `${m.clock}:${m.knob}:${m.value}`).join(',')}`;
    if (key === marksKey) return;
    marksKey = key;
    markLines.replaceChildren();
    markButtons = [];
    const buttons = [];
    // Several changes at one step share a line and a button.
    const byStep = new Map();
    for (const m of shown) {
      const list = byStep.get(m.clock) ?? [];
      list.push(m);
      byStep.set(m.clock, list);
    }
    for (const [step, list] of byStep) {
      const px = scale.x(step);
      markLines.append(s('line', { class: list.some((m) => m.kind === 'reset') ? 'pg-mark-line pg-mark-reset' : 'pg-mark-line', x1: px, x2: px, y1: MARK_BOTTOM, y2: height - M.bottom }));
      const text = `step ${count(step)}: ${list.map((m) => m.label ?? markLabel(m)).join('; ')}`;
      const b = h('button', { type: 'button', class: 'pg-mark', 'aria-label': `Change at ${text}`, 'data-step': step, 'data-label': text });
      b.style.transform = `translate(${(px - 6).toFixed(1)}px, 0)`;
      const show = () => showTip(text, px, M.top);
      b.addEventListener('pointerenter', show);
      b.addEventListener('focus', show);
      b.addEventListener('pointerleave', hideTip);
      b.addEventListener('blur', hideTip);
      buttons.push(b);
      markButtons.push({ step, text });
    }
    markBox.replaceChildren(...buttons);
  }

  function showTip(text, cx, cy) {
    tip.hidden = false;
    setText(tip, text);
    const tw = tip.offsetWidth;
    const left = Math.min(width - tw - 4, Math.max(4, cx - tw / 2));
    tip.style.transform = `translate(${left}px, ${Math.max(0, cy - 38)}px)`;
  }
  function hideTip() {
    if (hovering === null) tip.hidden = true;
  }

  // Hover (or touch) to read a point: the nearest drawn step to the pointer.
  let hovering = null;
  function showHover(px) {
    if (!scale || !pts.length) return hideHover();
    const p = pts[nearestIndex(pts.length, (i) => scale.x(pts[i][0]), px)];
    const cx = scale.x(p[0]);
    const cy = scale.y(p[1]);
    setAttr(hoverLine, 'x1', cx);
    setAttr(hoverLine, 'x2', cx);
    setAttr(hoverLine, 'y1', M.top);
    setAttr(hoverLine, 'y2', height - M.bottom);
    setAttr(stripHover, 'x1', cx);
    setAttr(stripHover, 'x2', cx);
    setAttr(stripHover, 'y1', 0);
    setAttr(stripHover, 'y2', stripHeight || 64);
    setAttr(hoverDot, 'cx', cx);
    setAttr(hoverDot, 'cy', cy);
    hover.setAttribute('visibility', 'visible');
    stripHover.setAttribute('visibility', 'visible');
    const al = typeof p[2] === 'number' ? `  \u00b7  alignment ${fixed(p[2], 2)}` : '';
    const since = scale.resets ? ` (k = ${count(p[3])})` : '';
    showTip(`step ${count(p[0])}${since}  \u00b7  J = ${fixed(p[1], 4)}${al}${stepSizeAt(last?.settings, p[3])}`, cx, cy);
  }
  function hideHover() {
    hovering = null;
    hover.setAttribute('visibility', 'hidden');
    stripHover.setAttribute('visibility', 'hidden');
    tip.hidden = true;
  }
  const pairs = [
    [hit, svg],
    [stripHit, strip],
  ];
  wireHover(
    pairs,
    (px) => {
      hovering = px;
      showHover(px);
    },
    hideHover,
  );
  for (const [target, box] of pairs) {
    // Click or drag to go back to a step (the timeline): one seek per frame while dragging.
    let pending = null;
    const seekAt = (e) => {
      if (!scale || !onSeek) return;
      pending = stepAt(e.clientX - box.getBoundingClientRect().left);
      requestAnimationFrame(() => {
        if (pending === null) return;
        const k = pending;
        pending = null;
        onSeek(k);
      });
    };
    target.addEventListener('pointerdown', (e) => {
      if (!onSeek || e.button !== 0) return;
      target.setPointerCapture?.(e.pointerId);
      seekAt(e);
    });
    target.addEventListener('pointermove', (e) => {
      if (target.hasPointerCapture?.(e.pointerId)) seekAt(e);
    });
  }

  return {
    el,
    update,
    /** The SVGs drawn (the curve, then the alignment strip), for an image of them. */
    svgs: () => [svg, strip],
    /** The marks drawn: `[{step, text}]`, oldest first. */
    marks: () => markButtons.slice(),
    destroy() {
      ro?.disconnect();
    },
  };
}
