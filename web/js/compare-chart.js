// The side-by-side view's shared instruments: one return chart and one alignment chart with
// every panel on the same axes, each panel its own colour (a colour-blind-safe palette, one
// set for light and one for dark, in styles/pglab.css) and a legend. Lines nest: panel 1 is
// drawn widest and each later panel narrower on top, so two identical runs draw one line
// whose edges show both colours, and the legend names the panels whose curves coincide.
// Hovering (or touching) a step shows every panel's value at that step, linked across the
// two charts. The legend names each panel by what sets it apart (compare.js's panelLabels),
// under a line naming what all of them share, and is drawn into the exported image too.
//
// Series come from the panels' snapshots (the core's decimated history, the same steps for
// runs of the same length), so identical runs give identical path data, bit for bit.

import { h, s, setAttr, setText } from './dom.js';
import { count, fixed } from './format.js';
import { drawGrid, drawStripFrame, nearestIndex, stepAxis, wireHover } from './views/curve.js';

const M = { top: 14, right: 14, bottom: 36, left: 52 };
const STRIP = { top: 8, bottom: 8 };
/** Stroke widths by panel: the first widest, so later ones sit inside it when they coincide. */
const WIDTHS = [6, 4, 2.5, 1.5];

/**
 * A series: `{panel, label, steps, returns, alignments}` (arrays of one length; an alignment
 * may be null), plus `optimal` (J*), the run's own. Returns `{el, update(series), destroy}`.
 */
export function createOverlay() {
  const svg = s('svg', { class: 'cmp-chart-svg', role: 'img', 'aria-label': 'Return per step, every panel on one chart' });
  const gridY = s('g', { class: 'pg-axis pg-axis-y' });
  const gridX = s('g', { class: 'pg-axis pg-axis-x' });
  const titleY = s('text', { class: 'pg-axis-title', 'text-anchor': 'middle' }, 'return J(\u03b8)');
  const titleX = s('text', { class: 'pg-axis-title', 'text-anchor': 'middle' }, 'step k');
  const optimal = s('g', { class: 'cmp-optimal' });
  const lines = s('g', { class: 'cmp-lines' });
  const hoverLine = s('line', { class: 'pg-hover-line', visibility: 'hidden' });
  const dots = s('g', { class: 'cmp-dots', visibility: 'hidden' });
  const hit = s('rect', { class: 'pg-hit' });
  svg.append(gridY, gridX, titleY, titleX, optimal, lines, hoverLine, dots, hit);

  const strip = s('svg', { class: 'cmp-strip-svg', role: 'img', 'aria-label': 'Alignment per step, every panel on one chart; below zero the step went downhill' });
  const stripAxis = s('g', { class: 'pg-axis pg-axis-y' });
  const belowBand = s('rect', { class: 'pg-below-band' });
  const stripTitle = s('text', { class: 'pg-axis-title', 'text-anchor': 'middle' }, 'alignment');
  const stripLines = s('g', { class: 'cmp-lines' });
  const stripHover = s('line', { class: 'pg-hover-line', visibility: 'hidden' });
  const stripHit = s('rect', { class: 'pg-strip-hit' });
  strip.append(belowBand, stripAxis, stripTitle, stripLines, stripHover, stripHit);

  const commonLine = h('p', { class: 'cmp-common' });
  const legend = h('ul', { class: 'cmp-legend', 'aria-label': 'Panels on the charts' });
  const same = h('p', { class: 'cmp-same', role: 'status' });
  // The values at the step hovered: a list beside the charts (read by the tests, too).
  const tip = h('div', { class: 'cmp-tip', hidden: true, 'aria-hidden': 'true' });
  const el = h(
    'figure',
    { class: 'cmp-chart' },
    h('figcaption', { class: 'pg-panel-head' }, h('h3', { class: 'pg-h' }, 'Return and alignment, every panel'), h('span', { class: 'pg-where' }, 'J(\u03b8) from the start cell; cos(\u011d, g*) per step')),
    h('div', { class: 'cmp-chart-box' }, svg, h('div', { class: 'pg-strip-box' }, strip), tip),
    commonLine,
    legend,
    same,
  );

  let width = 0;
  let height = 0;
  let stripHeight = 0;
  let series = [];
  let scale = null;
  let axesKey = '';
  let legendKey = '';
  let hovering = null; // the pointer's x in the chart, while over it

  const ro =
    typeof ResizeObserver === 'function'
      ? new ResizeObserver((entries) => {
          for (const e of entries) {
            if (e.target === svg) {
              width = Math.max(120, Math.round(e.contentRect.width));
              height = Math.max(100, Math.round(e.contentRect.height));
            } else stripHeight = Math.max(30, Math.round(e.contentRect.height));
          }
          axesKey = '';
          draw();
        })
      : null;
  ro?.observe(svg);
  ro?.observe(strip);

  /** Draw `list` (one series per panel, in panel order). */
  function update(list) {
    series = list;
    drawLegend();
    draw();
  }

  function draw() {
    if (!width || !series.length) return;
    const sh = stripHeight || 72;
    const end = Math.max(0, ...series.map((r) => (r.steps.length ? r.steps[r.steps.length - 1] : 0)));
    const iw = width - M.left - M.right;
    const ih = height - M.top - M.bottom;
    const axis = stepAxis(end, false, M.left, iw);
    let lo = Infinity;
    let hi = -Infinity;
    for (const r of series) {
      for (const j of [r.optimal, ...r.returns]) {
        if (!Number.isFinite(j)) continue;
        if (j < lo) lo = j;
        if (j > hi) hi = j;
      }
    }
    if (!Number.isFinite(lo)) [lo, hi] = [-1, 1];
    if (lo > 0 || (hi >= 0 && lo > -0.1 * (hi - lo))) lo = Math.min(lo, -0.1 * Math.max(hi, 0.5));
    // A flat start (every run at J*, or one point) still gets a readable range.
    const span = Math.max(hi - lo, 0.01 * Math.max(1, Math.abs(hi)));
    const unit = 10 ** Math.floor(Math.log10(span)) / 10;
    const yLo = Math.floor((lo - 0.02 * span) / unit) * unit;
    const yHi = hi + 0.08 * span;
    const y = (j) => M.top + (1 - (j - yLo) / (yHi - yLo)) * ih;
    const sy = (a) => STRIP.top + ((1 - a) / 2) * (sh - STRIP.top - STRIP.bottom);
    scale = { x: axis.x, y, sy, max: axis.max, end };
    const optima = [...new Set(series.map((r) => r.optimal).filter(Number.isFinite))];
    const key = `${width}|${height}|${sh}|${axis.max}|${yLo}|${yHi}|${optima.join(',')}`;
    if (key !== axesKey) {
      axesKey = key;
      drawAxes(axis, yLo, yHi, sh, optima);
    }
    drawLines(lines, series.map((r) => returnPath(r)), 'cmp-series');
    drawLines(stripLines, series.map((r) => alignmentPath(r)), 'cmp-align');
    if (hovering !== null) showHover(hovering);
  }

  /** One path per panel in `g`, its data `ds[i]` (the same elements from frame to frame). */
  function drawLines(g, ds, cls) {
    while (g.children.length > ds.length) g.lastChild.remove();
    while (g.children.length < ds.length) g.append(s('path', { class: cls }));
    ds.forEach((d, i) => {
      const p = g.children[i];
      const r = series[i];
      setAttr(p, 'class', `${cls} cmp-c${r.panel}`);
      setAttr(p, 'data-panel', r.panel);
      setAttr(p, 'stroke-width', WIDTHS[i] ?? 1);
      if (p.getAttribute('d') !== d) p.setAttribute('d', d);
    });
  }

  /**
   * The return line: one vertex per pixel column (the column's last J), so a frame's work is
   * bounded by the width whatever the run's length.
   */
  function returnPath(r) {
    let d = '';
    let col = null;
    for (let i = 0; i < r.steps.length; i++) {
      const j = r.returns[i];
      if (!Number.isFinite(j)) continue;
      const px = Math.round(scale.x(r.steps[i]) * 2) / 2;
      if (col !== null && px === col.x) {
        col.j = j;
        continue;
      }
      if (col !== null) d += `${d ? 'L' : 'M'}${col.x} ${scale.y(col.j).toFixed(1)}`;
      col = { x: px, j };
    }
    if (col !== null) d += `${d ? 'L' : 'M'}${col.x} ${scale.y(col.j).toFixed(1)}`;
    return d;
  }

  /** The alignment line: each column's range (its highest, then its lowest value). */
  function alignmentPath(r) {
    let d = '';
    let col = null;
    const flush = () => {
      d += `${d ? 'L' : 'M'}${col.x} ${scale.sy(col.hi).toFixed(1)}`;
      if (col.lo !== col.hi) d += `L${col.x} ${scale.sy(col.lo).toFixed(1)}`;
    };
    for (let i = 0; i < r.steps.length; i++) {
      const a = r.alignments[i];
      if (typeof a !== 'number' || !Number.isFinite(a)) continue;
      const px = Math.round(scale.x(r.steps[i]) * 2) / 2;
      if (col !== null && px === col.x) {
        col.lo = Math.min(col.lo, a);
        col.hi = Math.max(col.hi, a);
        continue;
      }
      if (col !== null) flush();
      col = { x: px, lo: a, hi: a };
    }
    if (col !== null) flush();
    return d;
  }

  function drawAxes(axis, yLo, yHi, sh, optima) {
    svg.setAttribute('viewBox', `0 0 ${width} ${height}`);
    drawGrid({ gridY, gridX }, axis, scale.y, yLo, yHi, M, width, height);
    setAttr(titleY, 'transform', `translate(13 ${(M.top + (height - M.top - M.bottom) / 2).toFixed(1)}) rotate(-90)`);
    setAttr(titleX, 'x', (M.left + (width - M.right)) / 2);
    setAttr(titleX, 'y', height - 4);
    // J* of each world on the chart (panels on one world share one line).
    optimal.replaceChildren();
    for (const [i, o] of optima.entries()) {
      const yo = scale.y(o);
      optimal.append(
        s('line', { class: 'pg-opt-line', x1: M.left, x2: width - M.right, y1: yo, y2: yo }),
        s('text', { class: 'pg-opt-label', x: width - M.right - 2, y: yo - 6 - 13 * i, 'text-anchor': 'end' }, `optimal J* = ${fixed(o, 3)}`),
      );
    }
    for (const r of [hit, stripHit]) {
      setAttr(r, 'x', M.left);
      setAttr(r, 'width', width - M.left - M.right);
    }
    setAttr(hit, 'y', M.top);
    setAttr(hit, 'height', height - M.top - M.bottom);
    setAttr(stripHit, 'y', 0);
    setAttr(stripHit, 'height', sh);

    drawStripFrame({ strip, stripAxis, belowBand, stripTitle }, scale, M, width, sh);
  }

  /** The legend, and which panels draw the same return curve (their path data equal). */
  function drawLegend() {
    const key = series.map((r) => `${r.panel}:${r.label}`).join('|');
    if (key !== legendKey) {
      legendKey = key;
      legend.replaceChildren(
        ...series.map((r) =>
          h(
            'li',
            { class: `cmp-key cmp-c${r.panel}`, 'data-panel': r.panel },
            h('span', { class: 'cmp-swatch', 'aria-hidden': 'true' }),
            h('span', null, `Panel ${r.panel}: ${r.label}`),
          ),
        ),
      );
    }
  }

  /** After a draw: the groups of panels whose return curves coincide ("" when none). */
  function coincide() {
    const byPath = new Map();
    for (const p of lines.children) {
      const d = p.getAttribute('d');
      if (!d) continue;
      byPath.set(d, [...(byPath.get(d) ?? []), Number(p.dataset.panel)]);
    }
    const groups = [...byPath.values()].filter((g) => g.length > 1);
    const list = (g) => (g.length === 2 ? `${g[0]} and ${g[1]}` : `${g.slice(0, -1).join(', ')} and ${g[g.length - 1]}`);
    return groups.map((g) => `Panels ${list(g)} draw the same return curve: one line, in their colours.`).join(' ');
  }

  /** The hover at pointer x `px`: the nearest drawn step, every panel's value there. */
  function showHover(px) {
    const longest = series.reduce((a, r) => (r.steps.length > (a?.steps.length ?? -1) ? r : a), null);
    if (!scale || !longest?.steps.length) return hideHover();
    const k = nearestStep(longest.steps, (st) => scale.x(st), px);
    const cx = scale.x(k);
    for (const [l, y1, y2] of [
      [hoverLine, M.top, height - M.bottom],
      [stripHover, 0, stripHeight || 72],
    ]) {
      setAttr(l, 'x1', cx);
      setAttr(l, 'x2', cx);
      setAttr(l, 'y1', y1);
      setAttr(l, 'y2', y2);
      setAttr(l, 'visibility', 'visible');
    }
    const rows = [];
    const marks = [];
    for (const r of series) {
      const i = r.steps.indexOf(k);
      const j = i >= 0 ? r.returns[i] : null;
      const a = i >= 0 ? r.alignments[i] : null;
      rows.push({ panel: r.panel, j, a });
      if (Number.isFinite(j)) marks.push(s('circle', { class: `cmp-dot cmp-c${r.panel}`, r: 3.5, cx, cy: scale.y(j) }));
    }
    dots.replaceChildren(...marks);
    setAttr(dots, 'visibility', 'visible');
    tip.hidden = false;
    setAttr(tip, 'data-step', k);
    tip.replaceChildren(
      h('strong', null, `step ${count(k)}`),
      ...rows.map((row) =>
        h(
          'span',
          { class: `cmp-tip-row cmp-c${row.panel}`, 'data-panel': row.panel, 'data-return': Number.isFinite(row.j) ? row.j : '', 'data-alignment': typeof row.a === 'number' ? row.a : '' },
          h('span', { class: 'cmp-swatch', 'aria-hidden': 'true' }),
          `Panel ${row.panel}: J = ${fixed(row.j, 4)}${typeof row.a === 'number' ? `, alignment ${fixed(row.a, 2)}` : ''}`,
        ),
      ),
    );
    const tw = tip.offsetWidth;
    const left = Math.min(width - tw - 4, Math.max(4, cx + 12 + tw > width ? cx - tw - 12 : cx + 12));
    tip.style.transform = `translate(${Math.max(0, left).toFixed(0)}px, ${M.top}px)`;
  }

  function hideHover() {
    hovering = null;
    for (const l of [hoverLine, stripHover]) setAttr(l, 'visibility', 'hidden');
    setAttr(dots, 'visibility', 'hidden');
    tip.hidden = true;
  }

  wireHover(
    [
      [hit, svg],
      [stripHit, strip],
    ],
    (px) => {
      hovering = px;
      showHover(px);
    },
    hideHover,
  );

  return {
    el,
    update(list) {
      update(list);
      setText(same, coincide());
    },
    /** Name what every panel shares ("" when the panels run different presets). */
    setCommon(text) {
      setText(commonLine, text ? `All panels: ${text}` : '');
    },
    /** What every panel shares, as setCommon was given it. */
    common: () => commonLine.textContent.replace(/^All panels: /, ''),
    /** The charts' SVGs, top to bottom (for an image). */
    svgs: () => [svg, strip],
    /** The legend as the image draws it: `[{text, color}]`, each panel's line colour. */
    legendRows: () =>
      [...legend.children].map((li) => ({
        text: li.textContent,
        color: getComputedStyle(li.querySelector('.cmp-swatch')).backgroundColor,
      })),
    /** The x in the chart of step `k` (for a test's pointer, and a script's). */
    xOf: (k) => (scale ? scale.x(k) : null),
    destroy() {
      ro?.disconnect();
    },
  };
}

/** The step in `steps` (sorted) whose x is nearest `px`. */
function nearestStep(steps, xOf, px) {
  return steps[nearestIndex(steps.length, (i) => xOf(steps[i]), px)];
}
