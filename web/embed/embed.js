// embed.html: one simulation, full-bleed, configured by the address (the permalink parameters
// plus controls=minimal|full). Bad parameters become a notice inside the widget. Above it, the
// preset's title from the core (with "(modified)" once the run departs from the preset), and
// with minimal controls the Critic menu too, so a demo can show its repair: the incompatible
// critic's stall, then the compatible critic's climb.
//
// In a frame, the page posts its height to the host whenever it changes (one message,
// `{type: 'pglab-height', height}` in CSS pixels), so the host's two lines in docs/embedding.md
// ("Embedding") size the iframe to fit at any width. Only the height crosses: the message
// carries nothing of the run. The page sizes itself by its content, never by the frame's
// height (no vh units), so the frame following it cannot grow without end. Chromium does not
// render a cross-origin frame while it is off screen, so a frame the host's layout moved
// out of view posts its new height when it comes back into view.

import { h } from '../js/dom.js';
import { departs } from '../js/views/controls.js';
import { mountSimulation } from '../js/widget.js';

const host = document.querySelector('[data-pglab-embed]');

/** The height last posted to the host (none yet). */
let postedHeight = -1;

/** Tell the host page this page's height, when it changed. */
function postHeight() {
  if (window.parent === window) return;
  const height = Math.ceil(document.documentElement.getBoundingClientRect().height);
  if (height === postedHeight) return;
  postedHeight = height;
  window.parent.postMessage({ type: 'pglab-height', height }, '*');
}
new ResizeObserver(postHeight).observe(document.documentElement);
const q = new URLSearchParams(location.search);
const full = q.get('controls') === 'full';

const titleText = h('span', { class: 'embed-title-text' });
const modified = h('span', { class: 'embed-modified', hidden: true }, ' (modified)');
const title = h('h1', { class: 'embed-title' }, titleText, modified);

/** The title of the run shown: its preset's, as the core names it. */
function showTitle(widget) {
  const view = widget.lastView;
  const p = view?.preset ? widget.core.preset(view.preset) : null;
  const text = p ? p.title : 'A run of its own';
  if (titleText.textContent !== text) titleText.textContent = text;
  const changed = Boolean(p && view && departs(p, view));
  if (modified.hidden === changed) modified.hidden = !changed;
}

mountSimulation(host, {
  controls: full ? 'full' : 'minimal',
  knobs: full ? [] : ['critic'],
  query: location.search,
  knownKeys: ['controls'],
  linkBase: new URL('../', import.meta.url).href,
})
  .then((widget) => {
    host.before(title);
    showTitle(widget);
    widget.onChange(() => showTitle(widget));
    // The tests' handle, as on the main page: only when window.__PGLAB_TEST__ was set first.
    if (window.__PGLAB_TEST__ === true) window.pglab = Object.freeze({ widget });
  })
  .catch((e) => {
    host.classList.add('pg-failed');
    host.textContent = `The simulation could not start: ${e instanceof Error ? e.message : e}`;
    throw e;
  });
