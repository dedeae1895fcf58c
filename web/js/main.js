// The page's entry point: mount one simulation widget into the simulation section.

import { mountSimulation } from './widget.js';

const host = document.querySelector('[data-pglab-sim]');

mountSimulation(host, { preset: host.dataset.preset || 'true-gradient' })
  .then((widget) => {
    // A deliberate handle for debugging and for scripts/bench-page.mjs; nothing reads it.
    window.pglab = Object.freeze({ widget });
  })
  .catch((e) => {
    host.classList.add('pg-failed');
    host.textContent = `The simulation could not start: ${e instanceof Error ? e.message : e}`;
    throw e;
  });
