// <pglab-sim>: a pglab simulation for any page, from this one ES module.
//
//   <script type="module" src="https://YOUR-HOST/embed/pglab-sim.js"></script>
//   <pglab-sim preset="incompatible-critic" controls="minimal"></pglab-sim>
//
// Attributes (all optional): preset, controls (minimal: Play, Step, Reset and the Critic
// menu; full: every setting), steps (take this many steps
// on load, at most 100000, replayed between frames with a progress bar and Stop, and cut
// short with a message after 5 s of work, as a link is), any setting of the core's knob table by its name (world,
// features, critic, critic_features, baseline (on | off), alpha, schedule, tau, episodes,
// horizon, seed), and link (a permalink query such as "preset=reinforce&steps=40", which wins
// over the others). The attributes become one permalink query, read by the core's own link
// codec: a value is accepted exactly when the same value in a link would be, and a bad one
// shows a notice inside the element, never an exception.
//
// Every element owns its own wasm Simulation handle; the page loads the wasm module once. The
// element draws into a shadow root with its own copy of the stylesheet, sealed from its host
// (`:host { all: initial; direction: ltr }`, no rem units), so the host page's CSS neither
// breaks it nor is touched by it. Removing the element stops its animation loop
// and frees its handle. `element.widget` is the SimulationWidget (dispatch, play, pause, ...).
//
// When something fails: until this module has loaded, the element is not defined, and what
// the host page wrote inside the tag shows (style it with `pglab-sim:not(:defined)`; the shadow
// root hides it once the element runs); when the wasm module or its glue cannot be loaded or
// run, the element says so itself (`failureText`).

import { loadCore } from '../js/model.js';
import { SimulationWidget } from '../js/widget.js';

// The page's stylesheet with rem as px (scripts/build.sh): a rem is the host's root font size.
const SHEET = new URL('../styles/pglab-sim.css', import.meta.url).href;
/** Attributes the element reads besides the knobs of the core's table. */
const OWN = ['preset', 'controls', 'steps', 'link'];

/** The permalink query an element's attributes describe (its `link` when it has one). */
export function queryFrom(el, core) {
  const get = (name) => (el.hasAttribute(name) ? el.getAttribute(name).trim() : undefined);
  const link = get('link');
  if (link !== undefined) return link;
  const parts = [];
  const put = (key, value) => {
    if (value !== undefined) parts.push(`${encodeURIComponent(key)}=${encodeURIComponent(value)}`);
  };
  put('preset', get('preset'));
  for (const knob of core.knobs) put(knob.key, get(knob.name));
  put('steps', get('steps'));
  return parts.join('&');
}

/**
 * What the element says when the wasm module or its glue cannot be loaded or run: where from,
 * the two usual causes on another site's page, and the browser's own words.
 */
export function failureText(e) {
  const from = new URL('../', import.meta.url).origin;
  const said = e instanceof Error ? e.message : String(e);
  return (
    `This pglab simulation could not start: its WebAssembly module could not be loaded or run from ${from}. ` +
    'On a page of another site, the site serving pglab must send its files with Access-Control-Allow-Origin, ' +
    "and this page's Content-Security-Policy, if it has one, must allow that site (see docs/embedding.md in pglab's sources). " +
    `The browser said: ${said}`
  );
}

/** Does a change of this attribute change the run? */
function readsAttribute(core, name) {
  return OWN.includes(name) || Boolean(core?.knob(name));
}

export class PglabSimElement extends HTMLElement {
  constructor() {
    super();
    this.widget = null;
    this.core = null;
    this.mounting = 0; // bumps on every (re)mount and disconnect; a late mount checks it
    // Every attribute is watched, so the knob table (not a list here) says which matter.
    this.watcher = new MutationObserver((records) => {
      if (this.isConnected && records.some((r) => readsAttribute(this.core, r.attributeName))) this.mount();
    });
  }

  connectedCallback() {
    if (!this.shadowRoot) {
      const root = this.attachShadow({ mode: 'open' });
      const sheet = document.createElement('link');
      sheet.rel = 'stylesheet';
      sheet.href = SHEET;
      this.box = document.createElement('div');
      this.box.className = 'pglab-embed';
      root.append(sheet, this.box);
    }
    this.watcher.observe(this, { attributes: true });
    this.mount();
  }

  disconnectedCallback() {
    this.watcher.disconnect();
    this.mounting += 1;
    this.widget?.destroy();
    this.widget = null;
  }

  mount() {
    const ticket = ++this.mounting;
    this.widget?.destroy();
    this.widget = null;
    this.ready = loadCore().then(
      (core) => {
        this.core = core;
        if (ticket !== this.mounting) return null;
        const full = this.getAttribute('controls')?.trim() === 'full';
        const widget = new SimulationWidget(this.box, core, {
          controls: full ? 'full' : 'minimal',
          // Minimal controls keep the Critic menu: a demo's repair is one choice away.
          knobs: full ? [] : ['critic'],
          query: queryFrom(this, core),
          source: this.hasAttribute('link') ? 'this element\u2019s link' : 'the run this element describes',
          noticeLead: this.hasAttribute('link')
            ? 'Some of this element\u2019s link was not used, so those settings keep their defaults'
            : 'Some of this element\u2019s attributes were not used, so those settings keep their defaults',
        });
        this.widget = widget;
        this.dispatchEvent(new CustomEvent('pglab-ready', { detail: { widget } }));
        return widget;
      },
      (e) => {
        if (ticket !== this.mounting) return null;
        this.box.textContent = failureText(e);
        this.box.className = 'pg-failed';
        this.box.setAttribute('role', 'alert');
        return null;
      },
    );
  }
}

if (!customElements.get('pglab-sim')) customElements.define('pglab-sim', PglabSimElement);
