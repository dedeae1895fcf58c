// The alignment light and the numeric readouts: the critic's error beside the alignment (a
// critic far from A can still take the exact step: Theorem 2), the return, the step count.

import { h, s, setAttr, setText, uniqueId } from '../dom.js';
import { count, fixed, percent, valueText } from '../format.js';

/**
 * The estimators whose step leaves g*'s direction by design: the natural gradient F^-1 g*
 * (exact or from samples) is the steepest ascent in the policy's own geometry, and for a
 * positive definite F it is uphill whenever its cosine with g* is above 0.
 */
export const NATURAL = new Set(['natural', 'sampled-natural']);

/**
 * The lamp's colour for a cosine: red at or below 0, amber near 0.5, green at 1. For a
 * natural gradient (`critic` in NATURAL) any uphill step is green (yellow-green just above
 * 0): a cosine below 1 is its design, not a warning.
 */
export function lampColour(cos, critic) {
  if (cos === null || !Number.isFinite(cos)) return null;
  const c = NATURAL.has(critic) && cos > 0 ? 0.75 + 0.25 * Math.min(1, cos) : cos;
  const t = Math.max(0, Math.min(1, c));
  const hue = t < 0.5 ? 8 + (t / 0.5) * 34 : 42 + ((t - 0.5) / 0.5) * 100;
  return `hsl(${hue.toFixed(0)} 72% 48%)`;
}

/** Past this a readout shows "diverged" (as it does for a value that is not finite). */
export const DIVERGED = 1e12;
/** From this on a readout shows scientific notation, so it fits its card. */
export const SCIENTIFIC = 1e6;

/**
 * A readout's text that always fits its card: `plain(x)` below 1e6 in magnitude, three
 * significant digits and a power of ten ("4.18e7") up to 1e12, "diverged" past that or when
 * `x` is a number that is not finite; a dash for no value (null or undefined).
 */
export function boundedText(x, plain) {
  if (x === null || x === undefined || typeof x !== 'number') return '\u2014';
  if (!Number.isFinite(x) || Math.abs(x) > DIVERGED) return 'diverged';
  if (Math.abs(x) < SCIENTIFIC) return plain(x);
  const [m, e] = x.toExponential(2).split('e');
  return `${m.replace('-', '\u2212')}e${Number(e)}`;
}

function isDiverged(x) {
  return typeof x === 'number' && (!Number.isFinite(x) || Math.abs(x) > DIVERGED);
}

/**
 * The return card's second line: the share of the reference line it is measured against,
 * named ("of J*", or "of the best for these features" when the class cannot reach J*); a
 * share reads only when that line is above 0, otherwise the line's value plainly.
 */
export function referenceText(view) {
  const best = view.classBest;
  const useBest = best && !best.reachesOptimal && Number.isFinite(best.value);
  const line = useBest ? best.value : view.optimal;
  const name = useBest ? (best.bound ? 'of the bound for these features' : 'of the best for these features') : 'of optimal J*';
  if (line > 0) return `${boundedText((100 * view.ret) / line, (x) => fixed(x, 1))}% ${name}`;
  return useBest ? `best for these features ${boundedText(line, (x) => fixed(x, 3))}` : `optimal J* = ${boundedText(line, (x) => fixed(x, 3))}`;
}

/** What the alignment means: for most estimators, and for a natural gradient. */
export const ALIGN_TEXT = {
  plain: 'Cosine between the step just taken and the exact gradient: 1.00 is straight uphill.',
  natural:
    'Cosine between the step just taken and the exact gradient g*. A natural gradient turns away from g* by design (F\u207b\u00b9g*, steepest in the policy\u2019s own geometry), so below 1.00 is expected: above 0 it still climbs, and the light stays green.',
};

export function createReadouts({ core }) {
  const glowId = uniqueId('pg-glow');
  const explainId = uniqueId('pg-explain');
  const lampSvg = s(
    'svg',
    { class: 'pg-lamp', viewBox: '0 0 40 40', 'aria-hidden': 'true' },
    s(
      'defs',
      null,
      s(
        'radialGradient',
        { id: glowId, cx: '38%', cy: '34%', r: '70%' },
        s('stop', { offset: '0%', 'stop-color': '#fff', 'stop-opacity': '0.85' }),
        s('stop', { offset: '45%', 'stop-color': '#fff', 'stop-opacity': '0' }),
      ),
    ),
    s('circle', { class: 'pg-lamp-halo', cx: 20, cy: 20, r: 19 }),
    s('circle', { class: 'pg-lamp-bulb', cx: 20, cy: 20, r: 13 }),
    s('circle', { cx: 20, cy: 20, r: 13, fill: `url(#${glowId})` }),
  );
  const explain = h('p', { class: 'pg-explain', id: explainId }, ALIGN_TEXT.plain);
  const alignment = h('output', { class: 'pg-big', 'aria-label': 'Alignment', 'aria-live': 'off', 'aria-describedby': explainId }, '\u2014');
  const lamp = h(
    'div',
    { class: 'pg-card pg-lamp-card' },
    lampSvg,
    h(
      'div',
      { class: 'pg-lamp-text' },
      h('div', { class: 'pg-k' }, 'Alignment'),
      alignment,
      explain,
    ),
  );

  const errExplainId = uniqueId('pg-explain');
  const criticError = h('output', { class: 'pg-big', 'aria-label': 'Critic error', 'aria-live': 'off', 'aria-describedby': errExplainId }, '\u2014');
  const errSub = h('div', { class: 'pg-note' });
  const errCard = h(
    'div',
    { class: 'pg-card pg-error-card' },
    h('div', { class: 'pg-k' }, 'Critic error'),
    criticError,
    errSub,
    h(
      'p',
      { class: 'pg-explain', id: errExplainId },
      'How far the critic\u2019s values f_w were from the true advantage A in the last step, relative to the larger of the two (each move counted by d(s) \u03c0(a|s)): 0% is exact, 100% no better than guessing 0, at most 200%.',
    ),
  );

  const ret = h('output', { class: 'pg-big', 'aria-label': 'Return', 'aria-live': 'off' }, '\u2014');
  const retSub = h('div', { class: 'pg-sub' });
  const steps = h('output', { class: 'pg-big', 'aria-label': 'Step count', 'aria-live': 'off' }, '0');
  const stepsSub = h('div', { class: 'pg-sub' });
  const retCard = h('div', { class: 'pg-card' }, h('div', { class: 'pg-k' }, 'Return J(\u03b8)'), ret, retSub);
  const stepCard = h('div', { class: 'pg-card' }, h('div', { class: 'pg-k' }, 'Steps'), steps, stepsSub);
  const el = h('div', { class: 'pg-readouts' }, lamp, errCard, retCard, stepCard);

  let lastColour = '';
  // The step at which each readout first diverged in this run (cleared when the run goes back).
  const divergedAt = { alignment: null, criticError: null, ret: null };
  function track(key, x, step) {
    const at = divergedAt[key];
    if (at !== null && step < at) divergedAt[key] = null;
    if (isDiverged(x) && divergedAt[key] === null) divergedAt[key] = step;
    if (!isDiverged(x) && divergedAt[key] !== null && step <= divergedAt[key]) divergedAt[key] = null;
    return isDiverged(x) ? `diverged at step ${count(divergedAt[key])}` : '';
  }
  function update(view) {
    // The alignment and the critic error are of the last step taken (step - 1); J of the
    // current theta (step).
    const taken = Math.max(0, (view.step ?? 0) - 1);
    const a = view.alignment;
    setText(alignment, boundedText(a, (x) => fixed(x, 2)));
    const alignDiverged = track('alignment', a, taken);
    const colour = lampColour(a, view.lastCritic) ?? 'var(--pg-lamp-off)';
    setText(explain, NATURAL.has(view.lastCritic) ? ALIGN_TEXT.natural : ALIGN_TEXT.plain);
    if (colour !== lastColour) {
      lamp.style.setProperty('--pg-lamp', colour);
      lastColour = colour;
    }
    lamp.classList.toggle('pg-lamp-on', a !== null && Number.isFinite(a));
    setText(criticError, boundedText(view.criticError, percent));
    setText(errSub, track('criticError', view.criticError, taken));
    errCard.classList.toggle('pg-none', view.criticError === null || view.criticError === undefined);
    setAttr(criticError, 'data-value', view.criticError ?? '');
    setText(ret, boundedText(view.ret, (x) => fixed(x, 4)));
    const retDiverged = track('ret', view.ret, view.step ?? 0);
    setText(retSub, retDiverged || referenceText(view));
    retCard.classList.toggle('pg-reached', Boolean(view.reachedOptimal));
    setText(steps, count(view.step));
    setText(stepsSub, `${core.choiceLabel('critic', view.lastCritic)}, \u03b1 ${valueText(view.stepSize)}`);
    setAttr(lamp, 'data-critic', view.lastCritic);
    setAttr(lamp, 'data-diverged', alignDiverged);
  }

  return { el, update };
}
