// The article's figures: small inline SVGs drawn at build time from the core's own numbers.
//
// Each figure runs the native CLI (`pglab run ... --trace`, `pglab estimate ...`, JSON lines)
// and returns { svg, slots }: the SVG markup, and the caption's numbers formatted as the page
// prints them. Nothing here is typed in by hand: change the core and the figures and their
// captions change with it (tests/figures.test.mjs runs the CLI itself and compares).
//
// The SVGs carry no style attribute (the page's Content-Security-Policy refuses them): colours
// are classes whose rules, light and dark, are in web/article/article.css. Every mark that
// stands for a number carries it in data-value (and data-step / data-key), so a test can read
// the figure back; curves carry their plot box and scales in data-* attributes on the <svg>.

import { execFileSync } from 'node:child_process';
import { mkdtempSync, writeFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';

/** The four actions, in the core's order. */
const ACTIONS = ['up', 'right', 'down', 'left'];
const DIRS = [[0, -1], [1, 0], [0, 1], [-1, 0]]; // (dx, dy) on screen, y down

/** Run the CLI; return its stdout's JSON lines. */
function lines(cli, args) {
  const out = execFileSync(cli, args, { encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'], maxBuffer: 1 << 28 });
  return out.trim().split('\n').filter(Boolean).map((l) => JSON.parse(l));
}

/** x to d decimals as the page prints it: the typographic minus, never "-0.00". */
export function fix(x, d) {
  const t = x.toFixed(d);
  if (/^-0\.?0*$/.test(t)) return t.slice(1);
  return t.replace('-', '\u2212');
}
/** A fraction as a percentage to d decimals: 0.7636 -> "76.4%" (d = 1). */
export const pct = (x, d = 0) => `${fix(100 * x, d)}%`;
/** A whole number with thousands separators as the article writes them: 2000 -> "2,000". */
export const whole = (n) => String(n).replace(/\B(?=(\d{3})+(?!\d))/g, ',');

const r2 = (x) => Math.round(x * 100) / 100; // SVG coordinates to 0.01 px
const esc = (s) => String(s).replace(/&/g, '&amp;').replace(/</g, '&lt;').replace(/"/g, '&quot;');

function svgOpen(id, w, h, title, extra = '') {
  return `<svg class="fig-svg" id="${id}-svg" viewBox="0 0 ${w} ${h}" width="${w}" height="${h}" role="img" aria-labelledby="${id}-title"${extra}><title id="${id}-title">${esc(title)}</title>`;
}
function text(x, y, s, cls = 'fig-label', anchor = 'middle') {
  return `<text class="${cls}" x="${r2(x)}" y="${r2(y)}" text-anchor="${anchor}">${esc(s)}</text>`;
}

/**
 * A line chart: `series` is [{ key, cls, label, points: [[x, y], ...] }]. The plot box and
 * both scales go into data-* attributes of the <svg>, so a test can map each point back.
 * `yLog` plots log10(y).
 */
function lineChart(id, title, { series, x0, x1, y0, y1, yLog = false, xLabel, yLabel, yTicks, xTicks, hlines = [], legend = [0, 0] }) {
  const W = 560;
  const H = 260;
  const box = { left: 62, right: W - 14, top: 14, bottom: H - 44 };
  const f = (y) => (yLog ? Math.log10(y) : y);
  const X = (x) => box.left + ((x - x0) / (x1 - x0)) * (box.right - box.left);
  const Y = (y) => box.bottom - ((f(y) - f(y0)) / (f(y1) - f(y0))) * (box.bottom - box.top);
  const data = ` data-x0="${x0}" data-x1="${x1}" data-y0="${y0}" data-y1="${y1}" data-y-log="${yLog}" data-box="${box.left} ${box.top} ${box.right} ${box.bottom}"`;
  let s = svgOpen(id, W, H, title, data);
  for (const t of yTicks) {
    s += `<line class="fig-grid" x1="${box.left}" x2="${box.right}" y1="${r2(Y(t.v))}" y2="${r2(Y(t.v))}"/>`;
    s += text(box.left - 6, Y(t.v) + 4, t.label, 'fig-tick', 'end');
  }
  for (const t of xTicks) s += text(X(t), box.bottom + 16, whole(t), 'fig-tick');
  s += `<line class="fig-axis" x1="${box.left}" x2="${box.right}" y1="${box.bottom}" y2="${box.bottom}"/>`;
  for (const h of hlines) {
    s += `<line class="fig-ref ${h.cls}" x1="${box.left}" x2="${box.right}" y1="${r2(Y(h.v))}" y2="${r2(Y(h.v))}"/>`;
    s += text(box.right - 4, Y(h.v) - 5, h.label, `fig-note ${h.cls}`, 'end');
  }
  s += text((box.left + box.right) / 2, H - 8, xLabel, 'fig-tick');
  s += `<text class="fig-tick" transform="translate(14 ${r2((box.top + box.bottom) / 2)}) rotate(-90)" text-anchor="middle">${esc(yLabel)}</text>`;
  series.forEach((ser, i) => {
    const pts = ser.points.map(([x, y]) => `${r2(X(x))},${r2(Y(y))}`).join(' ');
    s += `<polyline class="fig-line ${ser.cls}" data-series="${ser.key}" fill="none" points="${pts}"/>`;
    // The legend: a short stroke and the label, top left, one row per series.
    // `legend` is where it goes, in px from the plot's top-left corner: somewhere the curves are not.
    const lx = box.left + legend[0];
    const ly = box.top + legend[1] + 12 + i * 20;
    s += `<line class="fig-line ${ser.cls}" x1="${lx + 10}" x2="${lx + 30}" y1="${ly - 5}" y2="${ly - 5}"/>`;
    s += text(lx + 36, ly, ser.label, 'fig-label', 'start');
  });
  return `${s}</svg>`;
}

/** Which state index a (row, col) is: the trace lists cells row by row. */
const cellIndex = (world, [r, c]) => r * world.cols + c;

// ---------------------------------------------------------------------------------- figures

/** Theorem 1 on the tabular grid at step 0: each cell's four arrows are g*_sa = d pi A. */
function gradientFigure(cli) {
  const world = lines(cli, ['world', '--world', 'classic'])[0];
  const [line] = lines(cli, ['run', '--preset', 'true-gradient', '--steps', '1', '--trace']);
  const grad = line.grad; // rows*cols arrays of 4
  const max = Math.max(...grad.flat().map(Math.abs));
  const cell = 64;
  const pad = 6;
  const W = world.cols * cell + 2 * pad;
  const H = world.rows * cell + 2 * pad;
  const terminals = new Map(world.terminals.map((t) => [cellIndex(world, t.at), t]));
  let s = svgOpen('fig-gradient', W, H, 'The exact gradient at the uniform policy, four arrows per cell', ` data-max="${max}"`);
  let best = { v: -Infinity };
  let worst = { v: Infinity, i: 0, a: 0 };
  for (let r = 0; r < world.rows; r++) {
    for (let c = 0; c < world.cols; c++) {
      const i = r * world.cols + c;
      const x = pad + c * cell;
      const y = pad + r * cell;
      const t = terminals.get(i);
      const start = r === world.start[0] && c === world.start[1];
      s += `<rect class="fig-cell${t ? ` fig-cell-${t.reward > 0 ? 'goal' : 'trap'}` : ''}${start ? ' fig-cell-start' : ''}" x="${x + 1}" y="${y + 1}" width="${cell - 2}" height="${cell - 2}" rx="4"/>`;
      if (t) {
        s += text(x + cell / 2, y + cell / 2 + 4, `${t.name} ${t.reward > 0 ? '+' : '\u2212'}${Math.abs(t.reward)}`, 'fig-cell-label');
        continue;
      }
      const cx = x + cell / 2;
      const cy = y + cell / 2;
      grad[i].forEach((g, a) => {
        // Length by |g| against the largest entry on the grid; clay uphill, slate downhill.
        const len = 4 + ((cell / 2 - 8) * Math.abs(g)) / max;
        const [dx, dy] = DIRS[a];
        const cls = g >= 0 ? 'fig-pos' : 'fig-neg';
        s += `<line class="fig-arrow ${cls}" data-cell="${i}" data-action="${ACTIONS[a]}" data-value="${g}" x1="${r2(cx)}" y1="${r2(cy)}" x2="${r2(cx + dx * len)}" y2="${r2(cy + dy * len)}"/>`;
        if (g > best.v) best = { v: g, i, a };
        if (g < worst.v) worst = { v: g, i, a };
      });
      s += `<circle class="fig-dot" cx="${r2(cx)}" cy="${r2(cy)}" r="2.2"/>`;
    }
  }
  s += '</svg>';
  const row = Math.floor(best.i / world.cols);
  const col = best.i % world.cols;
  const startG = grad[cellIndex(world, world.start)];
  return {
    svg: s,
    slots: {
      best: fix(best.v, 5),
      bestAction: ACTIONS[best.a],
      bestCell: `(${row},\u00a0${col})`,
      worst: fix(worst.v, 5),
      worstAction: ACTIONS[worst.a],
      worstCell: `(${Math.floor(worst.i / world.cols)},\u00a0${worst.i % world.cols})`,
      norm: fix(line.grad_norm, 4),
      startUp: fix(startG[0], 5),
      startRight: fix(startG[1], 5),
      ret: fix(line.return, 4),
    },
  };
}

/** The score of a tabular softmax in one cell: psi(s, a) = e_a - pi(s, .), from the core's pi. */
function scoreFigure(cli) {
  const STEP = 5;
  const CELL = 3; // (0, 3): left of the goal, above the trap
  const run = lines(cli, ['run', '--preset', 'true-gradient', '--steps', String(STEP + 1), '--trace']);
  const pi = run[STEP].policy[CELL];
  const W = 560;
  const H = 230;
  const base = 150; // the zero line of the score bars
  const scale = 120; // px per unit
  let s = svgOpen('fig-score', W, H, `The policy and its score in cell (0, 3) after ${STEP} steps`);
  // Left: pi(s, .) as four bars; right: psi(s, right) = e_right - pi.
  s += text(130, 18, `\u03c0(s,\u2009\u00b7) after ${STEP} steps`, 'fig-label');
  s += text(410, 18, 'score \u03c8(s,\u2009right) = e\u2009\u2212\u2009\u03c0(s,\u2009\u00b7)', 'fig-label');
  const barW = 40;
  pi.forEach((p, a) => {
    const x = 30 + a * 52;
    const h = scale * p;
    s += `<rect class="fig-bar fig-b" data-key="pi-${ACTIONS[a]}" data-value="${p}" x="${x}" y="${r2(base - h)}" width="${barW}" height="${r2(h)}"/>`;
    s += text(x + barW / 2, base - h - 5, fix(p, 3), 'fig-tick');
    s += text(x + barW / 2, base + 62, ACTIONS[a], 'fig-tick');
  });
  s += `<line class="fig-axis" x1="24" x2="236" y1="${base}" y2="${base}"/>`;
  const psi = pi.map((p, a) => (a === 1 ? 1 : 0) - p);
  psi.forEach((v, a) => {
    const x = 310 + a * 52;
    const h = scale * Math.abs(v);
    const y = v >= 0 ? base - h : base;
    s += `<rect class="fig-bar ${v >= 0 ? 'fig-a' : 'fig-neg-fill'}" data-key="psi-${ACTIONS[a]}" data-value="${v}" x="${x}" y="${r2(y)}" width="${barW}" height="${r2(h)}"/>`;
    s += text(x + barW / 2, v >= 0 ? y - 5 : y + h + 13, fix(v, 3), 'fig-tick');
    s += text(x + barW / 2, base + 62, ACTIONS[a], 'fig-tick');
  });
  s += `<line class="fig-axis" x1="304" x2="516" y1="${base}" y2="${base}"/>`;
  s += '</svg>';
  // The score averages to zero under pi: sum_a pi(s,a) psi(s,a) = pi - pi = 0, for each component.
  return {
    svg: s,
    slots: {
      step: String(STEP),
      piRight: fix(pi[1], 3),
      piUp: fix(pi[0], 3),
      piDown: fix(pi[2], 3),
      piLeft: fix(pi[3], 3),
      psiRight: fix(psi[1], 3),
    },
  };
}

/** Few features: the critic's error stays high while the step stays the exact gradient. */
function criticFigure(cli) {
  const N = 500;
  const run = lines(cli, ['run', '--preset', 'few-features', '--steps', String(N)]);
  const errs = run.map((l) => l.critic_error);
  const aligns = run.map((l) => l.alignment);
  const svg = lineChart('fig-critic', 'Critic error and alignment over 500 steps of Few features, exact gradient', {
    series: [
      { key: 'critic_error', cls: 'fig-a', label: 'critic error', points: run.map((l) => [l.step, l.critic_error]) },
      { key: 'alignment', cls: 'fig-b', label: 'alignment cos(\u011d, g*)', points: run.map((l) => [l.step, l.alignment]) },
    ],
    x0: 0,
    x1: N - 1,
    y0: 0,
    y1: 1.1,
    xLabel: 'step k',
    yLabel: 'error, alignment',
    yTicks: [0, 0.25, 0.5, 0.75, 1].map((v) => ({ v, label: fix(v, 2) })),
    xTicks: [0, 100, 200, 300, 400],
    legend: [120, 100],
  });
  const mean = errs.reduce((a, b) => a + b, 0) / errs.length;
  return {
    svg,
    slots: {
      steps: whole(N),
      errMin: pct(Math.min(...errs)),
      errMax: pct(Math.max(...errs)),
      errMean: pct(mean),
      alignMin: fix(Math.min(...aligns), 2),
      alignDev: sci(Math.max(...aligns.map((a) => Math.abs(1 - a)))),
    },
  };
}
/** A small positive number as one significant digit times a power of ten: 3.3e-16 -> "3×10⁻¹⁶". */
export function sci(x) {
  if (x === 0) return '0';
  const [m, e] = x.toExponential(0).split('e');
  return `${m}\u00d710${e.startsWith('-') ? '\u207b' : ''}${sup(e.replace(/^[-+]/, ''))}`;
}
function sup(digits) {
  const map = { 0: '\u2070', 1: '\u00b9', 2: '\u00b2', 3: '\u00b3', 4: '\u2074', 5: '\u2075', 6: '\u2076', 7: '\u2077', 8: '\u2078', 9: '\u2079' };
  return [...digits].map((d) => map[d]).join('');
}

/**
 * The baseline: 1,000 single-episode REINFORCE estimates at one theta, with and without
 * b = V. Each estimate is projected on the true gradient (1 = the exact gradient's length);
 * the histograms show the same centre and a very different spread.
 */
function baselineFigure(cli) {
  const STEP = 30;
  const M = 1000;
  const dir = mkdtempSync(path.join(tmpdir(), 'pglab-fig-'));
  try {
    const [state] = lines(cli, ['run', '--preset', 'true-gradient', '--steps', String(STEP + 1), '--trace']).slice(STEP);
    const file = path.join(dir, 'theta.json');
    writeFileSync(file, JSON.stringify(state.theta));
    const g = state.grad.flat();
    const gg = g.reduce((a, x) => a + x * x, 0);
    const side = (b) => {
      const out = lines(cli, ['estimate', '--critic', 'sampled', '--baseline', b, '--episodes', '1', '--samples', String(M), '--theta', file, '--summary']);
      const summary = out.pop().summary;
      const proj = out.map((e) => e.flat().reduce((a, x, i) => a + x * g[i], 0) / gg);
      const mean = proj.reduce((a, x) => a + x, 0) / M;
      const sd = Math.sqrt(proj.reduce((a, x) => a + (x - mean) ** 2, 0) / M);
      return { summary, proj, mean, sd };
    };
    const off = side('off');
    const on = side('on');
    const W = 560;
    const H = 250;
    const lo = -16;
    const hi = 20;
    const bins = 72;
    const left = 96;
    const right = W - 14;
    const X = (v) => left + ((v - lo) / (hi - lo)) * (right - left);
    const rowH = 78;
    let s = svgOpen('fig-baseline', W, H, 'Spread of 1,000 REINFORCE estimates with and without a baseline', ` data-lo="${lo}" data-hi="${hi}" data-bins="${bins}"`);
    [
      { key: 'off', label: 'no baseline', d: off, cls: 'fig-a', y: 20 },
      { key: 'on', label: 'baseline V(s)', d: on, cls: 'fig-b', y: 20 + rowH + 18 },
    ].forEach((row) => {
      const counts = new Array(bins).fill(0);
      let outside = 0;
      for (const v of row.d.proj) {
        const k = Math.floor(((v - lo) / (hi - lo)) * bins);
        if (k >= 0 && k < bins) counts[k]++;
        else outside++;
      }
      const peak = Math.max(...counts);
      const bw = (right - left) / bins;
      const base = row.y + rowH;
      counts.forEach((n, k) => {
        if (!n) return;
        const h = (rowH - 6) * (n / peak);
        s += `<rect class="fig-bar ${row.cls}" data-row="${row.key}" data-bin="${k}" data-value="${n}" x="${r2(left + k * bw + 0.5)}" y="${r2(base - h)}" width="${r2(bw - 1)}" height="${r2(h)}"/>`;
      });
      s += `<line class="fig-axis" x1="${left}" x2="${right}" y1="${base}" y2="${base}"/>`;
      s += text(left - 8, row.y + rowH / 2, row.label, 'fig-label', 'end');
      s += text(left - 8, row.y + rowH / 2 + 16, `sd ${fix(row.d.sd, 2)}`, 'fig-tick', 'end');
      s += `<g data-row="${row.key}" data-outside="${outside}"></g>`;
    });
    // The exact gradient's own projection, 1, and zero.
    const yTop = 14;
    const yBot = 20 + 2 * rowH + 18;
    s += `<line class="fig-ref fig-b" x1="${r2(X(1))}" x2="${r2(X(1))}" y1="${yTop}" y2="${yBot}"/>`;
    s += `<line class="fig-grid" x1="${r2(X(0))}" x2="${r2(X(0))}" y1="${yTop}" y2="${yBot}"/>`;
    for (const t of [-16, -12, -8, -4, 0, 4, 8, 12, 16, 20]) s += text(X(t), yBot + 16, fix(t, 0), 'fig-tick');
    s += text(X(1) + 4, yTop + 8, 'g*', 'fig-note', 'start');
    s += text((left + right) / 2, H - 4, 'each estimate \u011d projected on g*, in units of |g*|', 'fig-tick');
    s += '</svg>';
    return {
      svg: s,
      slots: {
        samples: whole(M),
        step: String(STEP),
        varOff: fix(off.summary.total_variance, 3),
        varOn: fix(on.summary.total_variance, 4),
        ratio: fix(off.summary.total_variance / on.summary.total_variance, 0),
        sdOff: fix(off.sd, 2),
        sdOn: fix(on.sd, 2),
        meanOff: fix(off.mean, 2),
        meanOn: fix(on.mean, 2),
        alignOff: fix(off.summary.mean_alignment, 3),
        alignOn: fix(on.summary.mean_alignment, 3),
      },
    };
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
}

/**
 * The corridor: J as a function of p, the share of "right" among the moves that go anywhere
 * (closed form, up and down at 0: J(p) = -2(2 - p)/(p(1 - p))), and the run's policies (p_k, J_k)
 * climbing toward its top at p* = 2 - sqrt 2.
 */
function stochasticFigure(cli) {
  const N = 2000;
  const run = lines(cli, ['run', '--preset', 'stochastic-optimum', '--steps', String(N + 1), '--trace']);
  const p = (l) => l.policy[0][1] / (l.policy[0][1] + l.policy[0][3]);
  const J = (x) => (-2 * (2 - x)) / (x * (1 - x));
  const curve = [];
  for (let i = 1; i < 200; i++) {
    const x = 0.02 + (0.96 * i) / 200;
    if (J(x) >= -60) curve.push([x, J(x)]);
  }
  const marks = [0, 5, 20, 50, 100, 200, 500, N];
  const pts = marks.map((k) => [p(run[k]), run[k].return, k]);
  const W = 560;
  const H = 260;
  const box = { left: 62, right: W - 14, top: 14, bottom: H - 44 };
  const x0 = 0;
  const x1 = 1;
  const y0 = -60;
  const y1 = 0;
  const X = (x) => box.left + ((x - x0) / (x1 - x0)) * (box.right - box.left);
  const Y = (y) => box.bottom - ((y - y0) / (y1 - y0)) * (box.bottom - box.top);
  let s = svgOpen('fig-stochastic', W, H, 'The corridor: return against the probability of going right, and the gradient climbing to the top', ` data-x0="${x0}" data-x1="${x1}" data-y0="${y0}" data-y1="${y1}" data-box="${box.left} ${box.top} ${box.right} ${box.bottom}"`);
  for (const v of [0, -20, -40, -60]) {
    s += `<line class="fig-grid" x1="${box.left}" x2="${box.right}" y1="${r2(Y(v))}" y2="${r2(Y(v))}"/>`;
    s += text(box.left - 6, Y(v) + 4, fix(v, 0), 'fig-tick', 'end');
  }
  for (const v of [0, 0.25, 0.5, 0.75, 1]) s += text(X(v), box.bottom + 16, fix(v, 2), 'fig-tick');
  s += `<line class="fig-axis" x1="${box.left}" x2="${box.right}" y1="${box.bottom}" y2="${box.bottom}"/>`;
  s += `<polyline class="fig-line fig-b" data-series="closed-form" fill="none" points="${curve.map(([x, y]) => `${r2(X(x))},${r2(Y(y))}`).join(' ')}"/>`;
  const ps = 2 - Math.SQRT2;
  s += `<line class="fig-ref fig-b" x1="${r2(X(ps))}" x2="${r2(X(ps))}" y1="${box.top}" y2="${box.bottom}"/>`;
  s += text(X(ps) + 5, box.bottom - 8, 'p* = 2 \u2212 \u221a2', 'fig-note', 'start');
  s += `<polyline class="fig-line fig-a fig-thin" fill="none" points="${pts.map(([x, y]) => `${r2(X(x))},${r2(Y(Math.max(y, y0)))}`).join(' ')}"/>`;
  for (const [x, y, k] of pts) {
    s += `<circle class="fig-point fig-a" data-step="${k}" data-p="${x}" data-value="${y}" cx="${r2(X(x))}" cy="${r2(Y(Math.max(y, y0)))}" r="4"/>`;
  }
  const lastK = marks[marks.length - 1];
  s += text(X(pts[0][0]) + 7, Y(pts[0][1]) + 4, 'step 0', 'fig-tick', 'start');
  s += text(X(0.14), Y(-40), 'J(p), closed form', 'fig-label', 'start');
  s += text(X(0.14), Y(-40) + 18, `the gradient, steps 0 to ${whole(N)}`, 'fig-label fig-a-text', 'start');
  s += text((box.left + box.right) / 2, H - 8, 'p = share of right among right and left', 'fig-tick');
  s += `<text class="fig-tick" transform="translate(14 ${r2((box.top + box.bottom) / 2)}) rotate(-90)" text-anchor="middle">return J</text>`;
  s += '</svg>';
  const last = run[lastK];
  return {
    svg: s,
    slots: {
      steps: whole(lastK),
      right: pct(last.policy[0][1], 1),
      left: pct(last.policy[0][3], 1),
      ret: fix(last.return, 2),
      start: fix(run[0].return, 0),
      optimum: fix(J(ps), 2),
      pstar: fix(ps, 3),
    },
  };
}

/** Natural against ordinary gradient on the same 40 features: the gap to J*, log scale. */
function naturalFigure(cli) {
  const N = 600;
  const jstar = lines(cli, ['world', '--world', 'classic'])[0].optimal_return;
  const nat = lines(cli, ['run', '--preset', 'natural-gradient', '--steps', String(N)]);
  const ord = lines(cli, ['run', '--preset', 'few-features', '--steps', String(N)]);
  const gap = (l) => Math.max((jstar - l.return) / jstar, 1e-9);
  const first = (run, share) => run.find((l) => l.return >= share * jstar)?.step;
  const svg = lineChart('fig-natural', 'Gap to the optimum, natural against ordinary gradient, log scale', {
    series: [
      { key: 'natural', cls: 'fig-a', label: 'natural gradient, \u03b1 = 1', points: nat.map((l) => [l.step, gap(l)]) },
      { key: 'ordinary', cls: 'fig-b', label: 'ordinary gradient, \u03b1 = 20', points: ord.map((l) => [l.step, gap(l)]) },
    ],
    x0: 0,
    x1: N - 1,
    y0: 1e-9,
    y1: 10,
    yLog: true,
    xLabel: 'step k',
    yLabel: '(J* \u2212 J) / J*',
    yTicks: [1, 1e-2, 1e-4, 1e-6, 1e-8].map((v) => ({ v, label: v === 1 ? '1' : `10\u207b${sup(String(-Math.log10(v)))}` })),
    xTicks: [0, 100, 200, 300, 400, 500],
    legend: [250, 90],
  });
  const at = 152;
  return {
    svg,
    slots: {
      steps: whole(N),
      nat99: String(first(nat, 0.99)),
      ord99: String(first(ord, 0.99)),
      nat9999: String(first(nat, 0.9999)),
      at: String(at),
      ordAt: pct(ord[at].return / jstar, 1),
      natEnd: pct(nat[N - 1].return / jstar, 2),
      ordEnd: pct(ord[N - 1].return / jstar, 2),
    },
  };
}

/** Every figure the article may place, by name (`<figure data-figure="NAME">`). */
export const FIGURES = {
  gradient: gradientFigure,
  score: scoreFigure,
  critic: criticFigure,
  baseline: baselineFigure,
  stochastic: stochasticFigure,
  natural: naturalFigure,
};

/** Draw the named figures with the CLI at `cli`; returns name -> { svg, slots }. */
export function drawFigures(cli, names = Object.keys(FIGURES)) {
  const out = {};
  for (const name of names) {
    if (!FIGURES[name]) throw new Error(`no figure named "${name}" (known: ${Object.keys(FIGURES).join(', ')})`);
    out[name] = FIGURES[name](cli);
  }
  return out;
}
