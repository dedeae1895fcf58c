// The phone's pinned bar: while the simulation is scrolled out of view on a narrow screen, a
// bar at the foot of the screen keeps the alignment light, the return J, the step and Play, so
// a reader of the article can run the simulation and watch it without scrolling back. It is
// an element of its own (the tour's pinned simulation is the tour's), shown only while the
// widget is out of view and the screen is narrow (styles/pglab.css), and it reads the same
// snapshot and page state as every other view. Its numbers are named apart from the
// readouts' ("Pinned alignment"), so each readout keeps one accessible name on the page.

import { h, setAttr, setText } from '../dom.js';
import { count, fixed } from '../format.js';
import { lampColour } from '../views/readouts.js';

export function createPinBar({ onToggle }) {
  const lamp = h('span', { class: 'pg-pin-lamp', 'aria-hidden': 'true' });
  const align = h('output', { class: 'pg-pin-val', 'aria-label': 'Pinned alignment' }, '\u2014');
  const ret = h('output', { class: 'pg-pin-val', 'aria-label': 'Pinned return' }, '\u2014');
  const steps = h('output', { class: 'pg-pin-val', 'aria-label': 'Pinned step count' }, '0');
  const play = h('button', { type: 'button', class: 'pg-btn pg-primary pg-pin-play', 'aria-label': 'Play the simulation', onclick: onToggle }, 'Play');
  const el = h(
    'div',
    { class: 'pg-pinbar', role: 'region', 'aria-label': 'The simulation, pinned', hidden: true },
    h('span', { class: 'pg-pin-item' }, lamp, h('span', { class: 'pg-pin-k' }, 'align'), align),
    h('span', { class: 'pg-pin-item' }, h('span', { class: 'pg-pin-k' }, 'J'), ret),
    h('span', { class: 'pg-pin-item' }, h('span', { class: 'pg-pin-k' }, 'step'), steps),
    play,
  );
  let colour = '';
  return {
    el,
    /** Show or hide the bar (the widget is out of view, or back). */
    pin(on) {
      if (el.hidden !== !on) el.hidden = !on;
    },
    update(view, page) {
      if (el.hidden) return;
      setText(align, fixed(view.alignment, 2));
      const c = lampColour(view.alignment, view.lastCritic) ?? 'var(--pg-lamp-off)';
      if (c !== colour) {
        lamp.style.setProperty('--pg-lamp', c);
        colour = c;
      }
      setText(ret, fixed(view.ret, 4));
      setText(steps, count(view.step));
      setText(play, page.showPlaying ? 'Pause' : 'Play');
      setAttr(play, 'aria-label', page.showPlaying ? 'Pause the simulation' : 'Play the simulation');
      setAttr(play, 'data-playing', page.showPlaying);
    },
  };
}
