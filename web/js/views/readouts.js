// The alignment light and the numeric readouts: the critic's error beside the alignment (a
// critic far from A can still take the exact step: Theorem 2), the return, the step count.

import { h, s, setAttr, setText, uniqueId } from '../dom.js';
import { count, fixed, percent, valueText } from '../format.js';

/** The lamp's colour for a cosine: red at or below 0, amber near 0.5, green at 1. */
export function lampColour(cos) {
  if (cos === null || !Number.isFinite(cos)) return null;
  const t = Math.max(0, Math.min(1, cos));
  const hue = t < 0.5 ? 8 + (t / 0.5) * 34 : 42 + ((t - 0.5) / 0.5) * 100;
  return `hsl(${hue.toFixed(0)} 72% 48%)`;
}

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
      h(
        'p',
        { class: 'pg-explain', id: explainId },
        'Cosine between the step just taken and the exact gradient: 1.00 is straight uphill.',
      ),
    ),
  );

  const errExplainId = uniqueId('pg-explain');
  const criticError = h('output', { class: 'pg-big', 'aria-label': 'Critic error', 'aria-live': 'off', 'aria-describedby': errExplainId }, '\u2014');
  const errCard = h(
    'div',
    { class: 'pg-card pg-error-card' },
    h('div', { class: 'pg-k' }, 'Critic error'),
    criticError,
    h('p', { class: 'pg-explain', id: errExplainId }, 'How far the critic\u2019s f_w was from the true advantage A in the last step, weighted by d(s) \u03c0(a|s); 0% is exact.'),
  );

  const ret = h('output', { class: 'pg-big', 'aria-label': 'Return', 'aria-live': 'off' }, '\u2014');
  const retSub = h('div', { class: 'pg-sub' });
  const steps = h('output', { class: 'pg-big', 'aria-label': 'Step count', 'aria-live': 'off' }, '0');
  const stepsSub = h('div', { class: 'pg-sub' });
  const retCard = h('div', { class: 'pg-card' }, h('div', { class: 'pg-k' }, 'Return J(\u03b8)'), ret, retSub);
  const stepCard = h('div', { class: 'pg-card' }, h('div', { class: 'pg-k' }, 'Steps'), steps, stepsSub);
  const el = h('div', { class: 'pg-readouts' }, lamp, errCard, retCard, stepCard);

  let lastColour = '';
  function update(view) {
    const a = view.alignment;
    setText(alignment, fixed(a, 2));
    const colour = lampColour(a) ?? 'var(--pg-lamp-off)';
    if (colour !== lastColour) {
      lamp.style.setProperty('--pg-lamp', colour);
      lastColour = colour;
    }
    lamp.classList.toggle('pg-lamp-on', a !== null && Number.isFinite(a));
    setText(criticError, percent(view.criticError));
    errCard.classList.toggle('pg-none', view.criticError === null || view.criticError === undefined);
    setAttr(criticError, 'data-value', view.criticError ?? '');
    setText(ret, fixed(view.ret, 4));
    // A share of J* reads only when J* > 0; otherwise (a world of costs) J* plainly.
    setText(retSub, view.optimal > 0 ? `${fixed((100 * view.ret) / view.optimal, 1)}% of optimal` : `optimal J* = ${fixed(view.optimal, 3)}`);
    retCard.classList.toggle('pg-reached', Boolean(view.reachedOptimal));
    setText(steps, count(view.step));
    setText(stepsSub, `${core.choiceLabel('critic', view.lastCritic)}, \u03b1 ${valueText(view.stepSize)}`);
    setAttr(lamp, 'data-critic', view.lastCritic);
  }

  return { el, update };
}
