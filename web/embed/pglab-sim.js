// <pglab-sim>: a pglab simulation for any page, from this one ES module.
//
//   <script type="module" src="https://YOUR-HOST/embed/pglab-sim.js"></script>
//   <pglab-sim preset="incompatible-critic" controls="minimal"></pglab-sim>
//
// Attributes (all optional; a bad value shows a message inside the element, never an
// exception): preset (true-gradient | compatible-critic | incompatible-critic | reinforce),
// controls (minimal | full), seed, critic (true | compatible | incompatible | sampled),
// baseline (on | off), alpha, episodes, steps (take this many steps at once on load), and
// link (a permalink query such as "preset=reinforce&steps=40", which wins over the others).
//
// Every element owns its own wasm Simulation handle; the page loads the wasm module once. The
// element draws into a shadow root with its own copy of the stylesheet, so the host page's
// CSS neither breaks it nor is touched by it. Removing the element stops its animation loop
// and frees its handle. `element.widget` is the SimulationWidget (dispatch, play, pause, ...).

import { mountSimulation } from '../js/widget.js';

const SHEET = new URL('../styles/pglab.css', import.meta.url).href;
const ATTRS = ['preset', 'controls', 'seed', 'critic', 'baseline', 'alpha', 'episodes', 'steps', 'link'];

/** The widget options an element's attributes ask for. */
export function optionsFrom(el) {
  const get = (name) => (el.hasAttribute(name) ? el.getAttribute(name).trim() : undefined);
  const number = (name) => {
    const t = get(name);
    return t === undefined || t === '' ? undefined : Number(t);
  };
  const baseline = get('baseline');
  return {
    preset: get('preset') || 'true-gradient',
    controls: get('controls') === 'full' ? 'full' : 'minimal',
    seed: number('seed'),
    critic: get('critic'),
    baseline: baseline === undefined ? undefined : baseline === 'on' ? true : baseline === 'off' ? false : baseline,
    alpha: number('alpha'),
    episodes: number('episodes'),
    steps: number('steps'),
    query: get('link'),
  };
}

export class PglabSimElement extends HTMLElement {
  static get observedAttributes() {
    return ATTRS;
  }

  constructor() {
    super();
    this.widget = null;
    this.mounting = 0; // bumps on every (re)mount and disconnect; a late mount checks it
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
    this.mount();
  }

  disconnectedCallback() {
    this.mounting += 1;
    this.widget?.destroy();
    this.widget = null;
  }

  attributeChangedCallback(_name, before, after) {
    if (before !== after && this.isConnected && this.shadowRoot) this.mount();
  }

  mount() {
    const ticket = ++this.mounting;
    this.widget?.destroy();
    this.widget = null;
    const opts = optionsFrom(this);
    // Values the widget would silently skip are reported instead.
    const problems = [];
    if (opts.seed !== undefined && !(Number.isInteger(opts.seed) && opts.seed >= 0)) {
      problems.push(`seed="${this.getAttribute('seed')}" is not a whole number`);
      opts.seed = undefined;
    }
    if (typeof opts.baseline === 'string') {
      problems.push(`baseline="${opts.baseline}" should be on or off`);
      opts.baseline = undefined;
    }
    this.ready = mountSimulation(this.box, opts).then(
      (widget) => {
        if (ticket !== this.mounting) {
          widget.destroy();
          return null;
        }
        this.widget = widget;
        if (problems.length) widget.showNotices(problems);
        this.dispatchEvent(new CustomEvent('pglab-ready', { detail: { widget } }));
        return widget;
      },
      (e) => {
        this.box.textContent = `The simulation could not start: ${e instanceof Error ? e.message : e}`;
        this.box.className = 'pg-failed';
        return null;
      },
    );
  }
}

if (!customElements.get('pglab-sim')) customElements.define('pglab-sim', PglabSimElement);
