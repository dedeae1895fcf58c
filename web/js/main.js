// The page's entry point: mount one simulation widget into the simulation section and let
// the article's "Try it" buttons drive it (the 'pglab-tour' events of web/article/tour.html).

import { mountSimulation } from './widget.js';

const host = document.querySelector('[data-pglab-sim]');
const section = host.closest('section') ?? host;

/** Apply one tour step to the widget; false when it asks for something this page lacks. */
function runTour(widget, detail) {
  if (detail.compare) return false; // the side-by-side view arrives with the compare issue
  if (detail.preset) widget.dispatch({ type: 'preset', value: detail.preset });
  if (detail.critic) widget.dispatch({ type: 'critic', value: detail.critic });
  if (typeof detail.baseline === 'boolean') widget.dispatch({ type: 'baseline', value: detail.baseline });
  if (detail.play === true) widget.play();
  if (detail.play === false) widget.pause();
  const still = matchMedia('(prefers-reduced-motion: reduce)').matches;
  section.scrollIntoView({ behavior: still ? 'auto' : 'smooth', block: 'start' });
  return true;
}

mountSimulation(host, { preset: host.dataset.preset || 'true-gradient' })
  .then((widget) => {
    // A deliberate handle for debugging and for scripts/bench-page.mjs; nothing reads it.
    window.pglab = Object.freeze({ widget });
    document.addEventListener('pglab-tour', (e) => {
      if (e.detail && runTour(widget, e.detail)) e.preventDefault();
    });
  })
  .catch((e) => {
    host.classList.add('pg-failed');
    host.textContent = `The simulation could not start: ${e instanceof Error ? e.message : e}`;
    throw e;
  });
