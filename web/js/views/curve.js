// The return curve J(theta_k) against the step k, with the optimal level J* drawn and
// labelled, and a hover read-out. The SVG's coordinate system is its size in CSS pixels
// (kept in step by a ResizeObserver), so lines and text stay crisp at any density.

import { h, s, setAttr, setText, uniqueId } from '../dom.js';
import { count, fixed } from '../format.js';

const M = { top: 16, right: 14, bottom: 26, left: 44 };
const NICE = [1, 1.5, 2, 2.5, 3, 4, 5, 6, 8, 10];

function niceCeil(x) {
  const e = 10 ** Math.floor(Math.log10(x));
  return NICE.find((n) => n * e >= x - 1e-9) * e;
}

function ticks(lo, hi, approx) {
  const raw = (hi - lo) / approx;
  const e = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 2.5, 5, 10].find((n) => n * e >= raw) * e;
  const out = [];
  for (let v = Math.ceil(lo / step - 1e-9) * step; v <= hi + 1e-9; v += step) out.push(Math.abs(v) < 1e-12 ? 0 : v);
  return out;
}

export function createCurve() {
  const fillId = uniqueId('pg-fill');
  const svg = s('svg', { class: 'pg-curve-svg', role: 'img', 'aria-label': 'Return per step, with the optimal level' });
  const gradient = s(
    'linearGradient',
    { id: fillId, x1: 0, y1: 0, x2: 0, y2: 1 },
    s('stop', { offset: '0%', class: 'pg-fill-top' }),
    s('stop', { offset: '100%', class: 'pg-fill-bottom' }),
  );
  const gridY = s('g', { class: 'pg-axis pg-axis-y' });
  const gridX = s('g', { class: 'pg-axis pg-axis-x' });
  const optLine = s('line', { class: 'pg-opt-line' });
  const optLabel = s('text', { class: 'pg-opt-label', 'text-anchor': 'end' });
  const area = s('path', { class: 'pg-area', fill: `url(#${fillId})` });
  const line = s('path', { class: 'pg-line' });
  const head = s('circle', { class: 'pg-head', r: 3.5 });
  const empty = s('text', { class: 'pg-empty', 'text-anchor': 'middle' }, 'Press Play or Step and the curve starts here.');
  const hoverLine = s('line', { class: 'pg-hover-line' });
  const hoverDot = s('circle', { class: 'pg-hover-dot', r: 4 });
  const hover = s('g', { class: 'pg-hover', visibility: 'hidden' }, hoverLine, hoverDot);
  const hit = s('rect', { class: 'pg-hit' });
  svg.append(s('defs', null, gradient), gridY, gridX, optLine, optLabel, area, line, head, empty, hover, hit);

  const tip = h('div', { class: 'pg-tip', hidden: true, 'aria-hidden': 'true' });
  const el = h('div', { class: 'pg-curve-box' }, svg, tip);

  let width = 0;
  let height = 0;
  let last = null; // the last view
  let pts = []; // [step, J] drawn
  let scale = null;
  let axesKey = '';

  function layout(w, hgt) {
    if (!(w > 0 && hgt > 0)) return;
    width = Math.max(120, Math.round(w));
    height = Math.max(100, Math.round(hgt));
    svg.setAttribute('viewBox', `0 0 ${width} ${height}`);
    axesKey = '';
    if (last) update(last);
  }

  // The size arrives after layout and before paint, so the first frame is drawn at the right
  // size without forcing a synchronous layout.
  const ro =
    typeof ResizeObserver === 'function'
      ? new ResizeObserver((entries) => {
          const box = entries[entries.length - 1].contentRect;
          layout(box.width, box.height);
        })
      : null;
  ro?.observe(svg);

  function update(view) {
    last = view;
    if (!width && !ro) {
      const r = svg.getBoundingClientRect();
      layout(r.width, r.height);
    }
    if (!width) return;
    const h = view.history;
    pts = h.steps.map((k, i) => [k, h.returns[i]]);
    // The current state is the curve's newest point: J(theta_n) after n steps.
    if (view.step > 0 && (!pts.length || pts[pts.length - 1][0] < view.step)) pts.push([view.step, view.ret]);
    pts = pts.filter((p) => Number.isFinite(p[1]));

    const xMax = niceCeil(Math.max(50, view.step));
    // J*, the current J and everything drawn, with 0 when it is near; a little headroom.
    let lo = Math.min(view.optimal, view.ret);
    let hi = Math.max(view.optimal, view.ret);
    for (const p of pts) {
      if (p[1] < lo) lo = p[1];
      if (p[1] > hi) hi = p[1];
    }
    if (lo > 0 || (hi >= 0 && lo > -0.1 * (hi - lo))) lo = Math.min(lo, -0.1 * Math.max(hi, 0.5));
    const span = Math.max(hi - lo, 1e-9);
    const unit = 10 ** Math.floor(Math.log10(span)) / 10;
    const yLo = Math.floor((lo - 0.02 * span) / unit) * unit;
    const yHi = Math.max(hi + 0.08 * span, view.optimal > 0 ? 0.5 : -Infinity);
    const iw = width - M.left - M.right;
    const ih = height - M.top - M.bottom;
    const x = (k) => M.left + (k / xMax) * iw;
    const y = (j) => M.top + (1 - (j - yLo) / (yHi - yLo)) * ih;
    scale = { x, y, xMax };

    const key = `${width}|${height}|${xMax}|${yLo}|${yHi}|${view.optimal}`;
    if (key !== axesKey) {
      axesKey = key;
      drawAxes(x, y, xMax, yLo, yHi, view.optimal);
      setAttr(hit, 'x', M.left);
      setAttr(hit, 'y', M.top);
      setAttr(hit, 'width', iw);
      setAttr(hit, 'height', ih);
      setAttr(empty, 'x', M.left + iw / 2);
      setAttr(empty, 'y', M.top + ih * 0.62);
    }

    if (pts.length) {
      let d = '';
      for (let i = 0; i < pts.length; i++) d += `${i ? 'L' : 'M'}${x(pts[i][0]).toFixed(1)} ${y(pts[i][1]).toFixed(1)}`;
      line.setAttribute('d', d);
      // The area fills down to 0 when 0 is on the plot, otherwise to the bottom.
      const base = y(yLo <= 0 && 0 <= yHi ? 0 : yLo).toFixed(1);
      area.setAttribute('d', `${d}L${x(pts[pts.length - 1][0]).toFixed(1)} ${base}L${x(pts[0][0]).toFixed(1)} ${base}Z`);
      const lastP = pts[pts.length - 1];
      setAttr(head, 'cx', x(lastP[0]).toFixed(1));
      setAttr(head, 'cy', y(lastP[1]).toFixed(1));
      setAttr(head, 'visibility', 'visible');
      setAttr(empty, 'visibility', 'hidden');
    } else {
      line.setAttribute('d', '');
      area.setAttribute('d', '');
      setAttr(head, 'visibility', 'hidden');
      setAttr(empty, 'visibility', 'visible');
    }
    if (hovering !== null) showHover(hovering);
  }

  function drawAxes(x, y, xMax, yLo, yHi, optimal) {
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
    for (const v of ticks(0, xMax, Math.max(2, Math.round((width - M.left) / 90)))) {
      gridX.append(
        s('line', { x1: x(v), x2: x(v), y1: height - M.bottom, y2: height - M.bottom + 4 }),
        s('text', { x: x(v), y: height - M.bottom + 17, 'text-anchor': 'middle' }, count(v)),
      );
    }
    gridX.append(
      s('line', { x1: M.left, x2: width - M.right, y1: height - M.bottom, y2: height - M.bottom, class: 'pg-base' }),
    );
    const yo = y(optimal);
    optLine.setAttribute('x1', M.left);
    optLine.setAttribute('x2', width - M.right);
    optLine.setAttribute('y1', yo);
    optLine.setAttribute('y2', yo);
    optLabel.setAttribute('x', width - M.right - 2);
    optLabel.setAttribute('y', yo - 6);
    setText(optLabel, `optimal J* = ${fixed(optimal, 3)}`);
  }

  // Hover (or touch) to read a point: the nearest drawn step to the pointer.
  let hovering = null;
  function showHover(px) {
    if (!scale || !pts.length) return hideHover();
    const k = ((px - M.left) / (width - M.left - M.right)) * scale.xMax;
    let lo = 0;
    let hi = pts.length - 1;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (pts[mid][0] < k) lo = mid;
      else hi = mid;
    }
    const p = Math.abs(pts[lo][0] - k) <= Math.abs(pts[hi][0] - k) ? pts[lo] : pts[hi];
    const cx = scale.x(p[0]);
    const cy = scale.y(p[1]);
    setAttr(hoverLine, 'x1', cx);
    setAttr(hoverLine, 'x2', cx);
    setAttr(hoverLine, 'y1', M.top);
    setAttr(hoverLine, 'y2', height - M.bottom);
    setAttr(hoverDot, 'cx', cx);
    setAttr(hoverDot, 'cy', cy);
    hover.setAttribute('visibility', 'visible');
    tip.hidden = false;
    setText(tip, `step ${count(p[0])}  \u00b7  J = ${fixed(p[1], 4)}`);
    const tw = tip.offsetWidth;
    const left = Math.min(width - tw - 4, Math.max(4, cx - tw / 2));
    tip.style.transform = `translate(${left}px, ${Math.max(0, cy - 38)}px)`;
  }
  function hideHover() {
    hovering = null;
    hover.setAttribute('visibility', 'hidden');
    tip.hidden = true;
  }
  hit.addEventListener('pointermove', (e) => {
    const r = svg.getBoundingClientRect();
    hovering = e.clientX - r.left;
    showHover(hovering);
  });
  hit.addEventListener('pointerleave', hideHover);

  return {
    el,
    update,
    destroy() {
      ro?.disconnect();
    },
  };
}
