// embed.html: one simulation, full-bleed, configured by the address (the permalink parameters
// plus controls=minimal|full). Bad parameters become a notice inside the widget.

import { mountSimulation } from '../js/widget.js';

const host = document.querySelector('[data-pglab-embed]');
const q = new URLSearchParams(location.search);

mountSimulation(host, {
  controls: q.get('controls') === 'full' ? 'full' : 'minimal',
  query: location.search,
  knownKeys: ['controls'],
  linkBase: new URL('../', import.meta.url).href,
})
  .then((widget) => {
    // The tests' handle, as on the main page: only when window.__PGLAB_TEST__ was set first.
    if (window.__PGLAB_TEST__ === true) window.pglab = Object.freeze({ widget });
  })
  .catch((e) => {
    host.classList.add('pg-failed');
    host.textContent = `The simulation could not start: ${e instanceof Error ? e.message : e}`;
    throw e;
  });
