// The grid's legend, shared by the SVG grid (grid.js) and the canvas grid (canvas-grid.js):
// what the arrows and the shading mean, then only what this world has (its terminals,
// swapped cells, walls, a step reward).

import { h } from '../dom.js';
import { rewardText, terminalText } from '../format.js';
import { LEAD_MARGIN, LEAD_MIN } from './favour.js';

/** A terminal's look by the sign of its reward: goal (star), trap (cross), end (ring). */
export function terminalKind(reward) {
  return reward > 0 ? 'goal' : reward < 0 ? 'trap' : 'end';
}

/**
 * The legend's items: `terminals` ([{name, reward}]), `swapped` and `walls` (whether the
 * world has any), `stepReward`, `shadeMax` (the element that shows the shading's top d),
 * `arrows` (an extra sentence or element about where arrows are drawn, or null).
 */
export function legendItems({ terminals, swapped, walls, stepReward, shadeMax, arrows = null }) {
  const sw = (cls) => h('span', { class: `pg-sw ${cls}`, 'aria-hidden': 'true' });
  const sym = (cls, text) => h('span', { class: `pg-sw-sym ${cls}`, 'aria-hidden': 'true' }, text);
  const pct = (x) => `${Math.round(100 * x)}%`;
  // Each item's words twice: the sentence, and the few words a phone's two columns hold
  // (the stylesheet shows one of them; the symbols carry the rest).
  const say = (long, short) => [h('span', { class: 'pg-leg-long' }, long), h('span', { class: 'pg-leg-short' }, short)];
  const ramp = h('span', { class: 'pg-ramp', 'aria-hidden': 'true' }, [0, 1, 2, 3, 4].map((i) => h('span', { class: `pg-ramp-${i}` })));
  const items = [
    h('li', null, sw('pg-sw-arrow'), ...say('arrow length = probability of that move', 'length = probability')),
    h('li', null, sw('pg-sw-fav'), ...say(`a clear favourite (above ${pct(LEAD_MIN)}, ${pct(LEAD_MARGIN)} ahead)`, 'clear favourite')),
    h('li', null, sw('pg-sw-tie'), ...say(`tied leaders (within ${pct(LEAD_MARGIN)})`, 'tied leaders')),
    arrows ? h('li', { class: 'pg-arrows-note' }, arrows) : null,
    h('li', { class: 'pg-shade-key' }, ...say('visits d(s): 0', 'd(s): 0'), ramp, shadeMax),
  ].filter(Boolean);
  const seen = new Set();
  for (const t of terminals) {
    const text = terminalText(t);
    if (seen.has(text)) continue;
    seen.add(text);
    const look = terminalKind(t.reward);
    items.push(h('li', null, sym(`pg-sym-${look}`, look === 'goal' ? '\u2605' : look === 'trap' ? '\u2715' : '\u25ce'), ...say(`${text}, ends the episode`, text)));
  }
  if (swapped) items.push(h('li', null, sym('pg-sym-swap', '\u21c4'), ...say('moves reversed (up \u2194 down, left \u2194 right)', 'moves reversed')));
  if (walls) items.push(h('li', null, sw('pg-sw-wall'), 'wall'));
  if (stepReward) items.push(h('li', null, `every move pays ${rewardText(stepReward)}`));
  return items;
}
