// "The spread of estimates": Sample the estimator draws M REINFORCE estimates at the current
// theta, with and without the value baseline, in a Web Worker (the page never blocks), and
// shows the histogram of their alignments cos(g_hat, g*) side by side on shared axes, with
// the mean alignment and the total variance under each; Several seeds replays the run with
// ten seeds and hands the median and interquartile band of J to the return curve.
//
// Every number is the core's (pglab_core::spread, as `pglab estimate --summary` prints it):
// the mean alignment over the estimates that have one, and the total variance
// (1 / M) sum |g_hat - mean|^2. The page only bins the alignments for drawing.

import { h, s, setAttr, setText, uniqueId } from '../dom.js';
import { count, fixed, percent, valueText } from '../format.js';
import { createSpreadJobs } from '../spread-client.js';

/** M unless changed, and the most a visitor may ask for. */
export const DEFAULT_SAMPLES = 200;
export const MAX_SAMPLES = 10_000;
/** Seeds of the band. */
export const SEEDS = 10;
/** Histogram bins over [-1, 1]. */
const BINS = 20;
/** The histograms' drawing box (CSS scales it to the panel). */
const W = 280;
const H = 150;
const HM = { top: 10, right: 10, bottom: 34, left: 34 };

/** A histogram of alignments: its SVG and readouts, drawn on axes it is given. */
function createHistogram(label) {
  const bars = s('g', { class: 'pg-hist-bars' });
  const axes = s('g', { class: 'pg-axis' });
  const meanLine = s('line', { class: 'pg-hist-mean', visibility: 'hidden' });
  const title = s('text', { class: 'pg-axis-title', 'text-anchor': 'middle', x: HM.left + (W - HM.left - HM.right) / 2, y: H - 3 }, 'alignment cos(\u011d, g*)');
  const svg = s('svg', { class: 'pg-hist-svg', viewBox: `0 0 ${W} ${H}`, role: 'img', 'aria-label': `Histogram of alignments ${label}: not sampled yet` }, axes, bars, meanLine, title);
  const mean = h('output', { class: 'pg-hist-value', 'aria-label': `Mean alignment ${label}` }, '\u2014');
  const variance = h('output', { class: 'pg-hist-value', 'aria-label': `Total variance ${label}` }, '\u2014');
  const undefinedNote = h('span', { class: 'pg-hist-undef', hidden: true });
  const el = h(
    'figure',
    { class: 'pg-hist' },
    h('figcaption', { class: 'pg-hist-head' }, label.charAt(0).toUpperCase() + label.slice(1)),
    svg,
    h('p', { class: 'pg-hist-read' }, h('span', null, 'mean alignment ', mean), h('span', null, 'total variance ', variance), undefinedNote),
  );
  const x = (a) => HM.left + ((a + 1) / 2) * (W - HM.left - HM.right);

  /** Draw `arm` ({alignments, summary, counts}) with `top` the shared count axis. */
  function draw(arm, top) {
    const y = (c) => H - HM.bottom - (c / top) * (H - HM.top - HM.bottom);
    axes.replaceChildren();
    for (const v of [-1, -0.5, 0, 0.5, 1]) {
      axes.append(
        s('line', { class: 'pg-hist-tick', x1: x(v), x2: x(v), y1: H - HM.bottom, y2: H - HM.bottom + 4 }),
        s('text', { x: x(v), y: H - HM.bottom + 15, 'text-anchor': 'middle' }, fixed(v, v === 0 || Math.abs(v) === 1 ? 0 : 1)),
      );
    }
    for (const c of [0, top / 2, top]) {
      axes.append(
        s('line', { class: c === 0 ? 'pg-hist-base' : 'pg-hist-grid', x1: HM.left, x2: W - HM.right, y1: y(c), y2: y(c) }),
        s('text', { x: HM.left - 5, y: y(c) + 4, 'text-anchor': 'end' }, count(c)),
      );
    }
    bars.replaceChildren();
    const bw = (W - HM.left - HM.right) / BINS;
    arm.counts.forEach((c, i) => {
      if (!c) return;
      bars.append(s('rect', { class: 'pg-hist-bar', x: (HM.left + i * bw + 0.5).toFixed(1), width: (bw - 1).toFixed(1), y: y(c).toFixed(1), height: (H - HM.bottom - y(c)).toFixed(1), 'data-bin': i, 'data-count': c }));
    });
    const [m, meanAlign, undef, variance_] = arm.summary;
    if (Number.isFinite(meanAlign)) {
      setAttr(meanLine, 'x1', x(meanAlign).toFixed(1));
      setAttr(meanLine, 'x2', x(meanAlign).toFixed(1));
      setAttr(meanLine, 'y1', HM.top - 4);
      setAttr(meanLine, 'y2', H - HM.bottom);
      setAttr(meanLine, 'visibility', 'visible');
    } else setAttr(meanLine, 'visibility', 'hidden');
    setText(mean, fixed(meanAlign, 3));
    setText(variance, valueText(variance_));
    setAttr(mean, 'data-value', String(meanAlign));
    setAttr(variance, 'data-value', String(variance_));
    setAttr(el, 'data-samples', m);
    undefinedNote.hidden = !undef;
    setText(undefinedNote, undef ? `${count(undef)} of ${count(m)} estimates are 0 (no alignment)` : '');
    setAttr(svg, 'aria-label', `Histogram of ${count(m)} alignments ${label}: mean ${fixed(meanAlign, 2)}, total variance ${valueText(variance_)}`);
  }
  return { el, draw };
}

/** Bin alignments (NaN: none) into BINS over [-1, 1]; 1 falls in the last bin. */
function bin(alignments) {
  const counts = new Array(BINS).fill(0);
  for (const a of alignments) {
    if (!Number.isFinite(a)) continue;
    counts[Math.min(BINS - 1, Math.max(0, Math.floor(((a + 1) / 2) * BINS)))] += 1;
  }
  return counts;
}

/**
 * `getRun()`: the run now, `{recipe, theta, view, generation}`. `onBand()`: the band changed
 * (redraw the curve).
 */
export function createSpreadPanel({ getRun, onBand }) {
  const jobs = createSpreadJobs();
  const headId = uniqueId('pg-spread');
  const mId = uniqueId('pg-f');
  const samplesInput = h('input', { id: mId, class: 'pg-spread-m', type: 'number', min: 1, max: MAX_SAMPLES, step: 1, value: DEFAULT_SAMPLES, inputmode: 'numeric' });
  const sampleBtn = h('button', { type: 'button', class: 'pg-btn pg-spread-go', onclick: () => sample() }, 'Sample the estimator');
  const seedsBtn = h('button', { type: 'button', class: 'pg-btn', onclick: () => seeds() }, 'Several seeds');
  const clearBtn = h('button', { type: 'button', class: 'pg-btn', hidden: true, onclick: () => clearBand() }, 'Hide band');
  const bandKey = h(
    'span',
    { class: 'pg-band-key', hidden: true },
    h('span', { class: 'pg-key-median', 'aria-hidden': 'true' }),
    'median of J over seeds',
    h('span', { class: 'pg-key-iqr', 'aria-hidden': 'true' }),
    'quartiles',
  );
  const bandNote = h('p', { class: 'pg-note pg-band-note', role: 'status' });
  const cancelBtn = h('button', { type: 'button', class: 'pg-btn', hidden: true, onclick: () => cancel() }, 'Cancel');
  const bar = h('progress', { class: 'pg-spread-bar', max: 1, value: 0, 'aria-label': 'Sampling progress' });
  const progressText = h('span', { class: 'pg-spread-progress-text' });
  const progress = h('div', { class: 'pg-spread-progress', hidden: true }, progressText, bar, cancelBtn);
  const status = h('p', { class: 'pg-note pg-spread-status', role: 'status' });
  const withB = createHistogram('with the baseline');
  const withoutB = createHistogram('without a baseline');
  const hists = h('div', { class: 'pg-hists', hidden: true }, withB.el, withoutB.el);
  const what = h('p', { class: 'pg-note pg-spread-what' }, 'REINFORCE at the current \u03b8, each estimate \u011d set against the exact gradient g*: the value baseline on and off, from the same seed.');
  const compare = h('p', { class: 'pg-spread-compare', hidden: true });
  const el = h(
    'section',
    { class: 'pg-panel pg-spread', 'aria-labelledby': headId },
    h('div', { class: 'pg-panel-head' }, h('h3', { class: 'pg-h', id: headId }, 'The spread of estimates'), h('span', { class: 'pg-where' }, 'in a worker')),
    h('div', { class: 'pg-spread-controls' }, h('label', { class: 'pg-spread-mlabel', for: mId }, 'Estimates M'), samplesInput, sampleBtn),
    h('div', { class: 'pg-spread-controls' }, seedsBtn, clearBtn, bandKey),
    bandNote,
    what,
    progress,
    hists,
    compare,
    status,
  );

  let result = null; // the last sampling: {arms, options, step}
  let band = null; // {generation, start, lower, median, upper, min, max, seeds}
  let bandSerial = 0;

  function busy(on, label) {
    progress.hidden = !on;
    cancelBtn.hidden = !on;
    el.toggleAttribute('aria-busy', on);
    setAttr(bar, 'aria-label', label ?? 'Sampling progress');
    if (on) {
      bar.value = 0;
      setText(progressText, label ?? '');
    }
  }
  function showProgress(what, unit) {
    return (done, of) => {
      bar.max = Math.max(of, 1);
      bar.value = done;
      const t = `${what}: ${count(done)} of ${count(of)} ${unit}`;
      setText(progressText, t);
      setAttr(bar, 'aria-valuetext', t);
    };
  }
  function failed(e) {
    busy(false);
    if (e?.cancelled) setText(status, 'Cancelled.');
    else setText(status, `Could not sample: ${e instanceof Error ? e.message : e}`);
  }

  function readSamples() {
    const m = Number(samplesInput.value);
    if (!Number.isInteger(m) || m < 1 || m > MAX_SAMPLES) {
      setText(status, `Estimates M must be a whole number from 1 to ${count(MAX_SAMPLES)}.`);
      samplesInput.setAttribute('aria-invalid', 'true');
      return null;
    }
    samplesInput.removeAttribute('aria-invalid');
    return m;
  }

  async function sample() {
    const m = readSamples();
    const run = getRun();
    if (m === null || !run) return;
    setText(status, '');
    busy(true, `Sampling ${count(2 * m)} estimates`);
    const t0 = performance.now();
    try {
      const r = await jobs.run({ type: 'sample', recipe: run.recipe, theta: run.theta, samples: m }, showProgress('Sampling', 'estimates'));
      busy(false);
      const ms = performance.now() - t0;
      result = { arms: r.arms.map((a) => ({ ...a, counts: bin(a.alignments) })), options: r.options, step: run.view.step, ms };
      draw();
      el.dataset.sampledMs = ms.toFixed(1);
      setText(status, `Sampled ${count(2 * m)} estimates at step ${count(run.view.step)} in ${ms < 1000 ? `${Math.round(ms)} ms` : `${(ms / 1000).toFixed(1)} s`}.`);
    } catch (e) {
      failed(e);
    }
  }

  function draw() {
    const [on, off] = result.arms;
    const top = niceTop(Math.max(1, ...on.counts, ...off.counts));
    withB.draw(on, top);
    withoutB.draw(off, top);
    hists.hidden = false;
    const [k, hz] = result.options;
    setText(what, `REINFORCE from K = ${count(k)} episode${k === 1 ? '' : 's'} (cut at H = ${count(hz)}) at \u03b8 of step ${count(result.step)}, each estimate \u011d set against the exact gradient g*: the value baseline on and off, from the same seed.`);
    const vOn = on.summary[3];
    const vOff = off.summary[3];
    compare.hidden = false;
    if (vOff > 0 && Number.isFinite(vOn)) {
      const cut = 1 - vOn / vOff;
      setText(compare, cut >= 0 ? `The baseline removes ${percent(cut)} of the total variance here.` : `Here the baseline adds ${percent(-cut)} to the total variance.`);
    } else setText(compare, 'Without a baseline these estimates do not vary: nothing to remove.');
  }

  async function seeds() {
    const run = getRun();
    if (!run) return;
    setText(status, '');
    busy(true, `Replaying ${SEEDS} seeds`);
    try {
      const r = await jobs.run({ type: 'seeds', recipe: run.recipe, count: SEEDS }, showProgress(`Replaying ${SEEDS} seeds`, 'steps'));
      busy(false);
      const n = r.band.length / 3;
      const start = run.view.clock - run.view.step;
      const lower = r.band.subarray(0, n);
      const median = r.band.subarray(n, 2 * n);
      const upper = r.band.subarray(2 * n);
      let min = Infinity;
      let max = -Infinity;
      for (let i = start; i < n; i++) {
        if (lower[i] < min) min = lower[i];
        if (upper[i] > max) max = upper[i];
      }
      const seed = run.view.settings.seed;
      band = { id: ++bandSerial, generation: run.generation, start, lower, median, upper, min, max, seeds: r.count, firstSeed: seed };
      clearBtn.hidden = false;
      bandKey.hidden = false;
      setText(bandNote, `On the return curve: the median of J over ${r.count} seeds (this run's and the next ${r.count - 1}) and the band from the first to the third quartile, to step ${count(run.view.step)}.`);
      onBand?.();
    } catch (e) {
      failed(e);
    }
  }

  function clearBand() {
    band = null;
    clearBtn.hidden = true;
    bandKey.hidden = true;
    setText(bandNote, '');
    onBand?.();
  }

  function cancel() {
    jobs.cancel();
  }

  return {
    el,
    /** The band for the run in `view` (same run, same reset), or null. */
    bandFor(view, generation) {
      if (!band || band.generation !== generation || view.clock - view.step !== band.start) return null;
      return band;
    },
    /** The last sampling (for tests and the benchmark): {arms, options, step, ms}. */
    get result() {
      return result;
    },
    get band() {
      return band;
    },
    get busy() {
      return jobs.busy;
    },
    destroy() {
      jobs.destroy();
    },
  };
}

/** A count axis top: 1, 2, 5, 10, 20, 25, 50, ... at or above `n`. */
function niceTop(n) {
  const e = 10 ** Math.floor(Math.log10(n));
  return [1, 2, 2.5, 5, 10].find((f) => f * e >= n) * e;
}
