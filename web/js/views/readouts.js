// The alignment light and the numeric readouts (return, step count).

import { h, s, setAttr, setText, uniqueId } from '../dom.js';
import { count, fixed } from '../format.js';

/** The lamp's colour for a cosine: red at or below 0, amber near 0.5, green at 1. */
export function lampColour(cos) {
  if (cos === null || !Number.isFinite(cos)) return null;
  const t = Math.max(0, Math.min(1, cos));
  const hue = t < 0.5 ? 8 + (t / 0.5) * 34 : 42 + ((t - 0.5) / 0.5) * 100;
  return `hsl(${hue.toFixed(0)} 72% 48%)`;
}

export function createReadouts() {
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

  const ret = h('output', { class: 'pg-big', 'aria-label': 'Return', 'aria-live': 'off' }, '\u2014');
  const retSub = h('div', { class: 'pg-sub' });
  const steps = h('output', { class: 'pg-big', 'aria-label': 'Step count', 'aria-live': 'off' }, '0');
  const stepsSub = h('div', { class: 'pg-sub' });
  const retCard = h('div', { class: 'pg-card' }, h('div', { class: 'pg-k' }, 'Return J(\u03b8)'), ret, retSub);
  const stepCard = h('div', { class: 'pg-card' }, h('div', { class: 'pg-k' }, 'Steps'), steps, stepsSub);
  const el = h('div', { class: 'pg-readouts' }, lamp, retCard, stepCard);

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
    setText(ret, fixed(view.ret, 4));
    const pct = view.optimal > 0 ? (100 * view.ret) / view.optimal : NaN;
    setText(retSub, Number.isFinite(pct) ? `${fixed(pct, 1)}% of optimal` : '');
    retCard.classList.toggle('pg-reached', Boolean(view.reachedOptimal));
    setText(steps, count(view.step));
    setText(stepsSub, `with ${criticShort(view.lastCritic)}`);
    setAttr(lamp, 'data-critic', view.lastCritic);
  }

  return { el, update };
}

function criticShort(c) {
  return (
    { true: 'the true gradient', compatible: 'a compatible critic', incompatible: 'an incompatible critic', sampled: 'sampled returns' }[c] ??
    c
  );
}
