// The simulation widget: mount it into any container, as many times as you like on one page.
// One state object; a control changes the state, the model, then one render(view). The DOM
// and SVG are built once; render only updates attributes and text.

import { createAnimator } from './animation.js';
import { h } from './dom.js';
import { SimModel } from './model.js';
import { createState, queryToRecipe, recipeToQuery, SPEEDS } from './state.js';
import { loadCore } from './wasm.js';
import { createControls } from './views/controls.js';
import { createCurve } from './views/curve.js';
import { createGrid } from './views/grid.js';
import { createInspector } from './views/inspector.js';
import { createLog } from './views/log.js';
import { createReadouts } from './views/readouts.js';

/** At full speed, stepping stops after this long in a frame, leaving room to draw at 60 fps. */
const FULL_SPEED_BUDGET_MS = 5;
/** Render-time samples kept for `stats()`. */
const STATS_KEEP = 600;

/** Load the core (once per page) and mount a widget into `container`. */
export async function mountSimulation(container, options = {}) {
  const core = await loadCore();
  return new SimulationWidget(container, core, options);
}

export class SimulationWidget {
  /**
   * options: `preset`, `seed`, `critic`, `baseline`, `alpha`, `episodes`, `steps`, `speed`
   * (initial state; invalid values are ignored), `controls` ("full" or "minimal"),
   * `presetMenu` (show the Preset menu even when minimal), `query` (a permalink query string
   * to rebuild: it wins over the other settings; what it gets wrong is shown as a notice),
   * `knownKeys` (query keys the host page reads itself), `copyLink` (a "Copy link" button;
   * `linkBase` is the address the link starts with, by default this page's).
   */
  constructor(container, core, options = {}) {
    this.container = container;
    this.model = new SimModel(core);
    this.state = createState(options);
    this.renderTimes = [];
    this.listeners = new Set();
    this.stepCarry = 0;
    this.destroyed = false;

    const minimal = options.controls === 'minimal';
    const send = (action) => this.dispatch(action);
    this.linkBase = options.linkBase ?? null;
    this.controls = createControls({
      presets: this.model.presets,
      send,
      minimal,
      presetMenu: options.presetMenu ?? !minimal,
      copyLink: Boolean(options.copyLink),
    });
    this.grid = createGrid({ onSelect: (cell) => send({ type: 'select', value: cell }) });
    this.curve = createCurve();
    this.readouts = createReadouts();
    this.inspector = createInspector();
    this.log = createLog();
    this.story = h('p', { class: 'pg-story' });
    this.status = h('p', { class: 'pg-status', role: 'alert', hidden: true });
    this.noticeText = h('span', { class: 'pg-notice-text' });
    this.notice = h(
      'div',
      { class: 'pg-notice', role: 'status', hidden: true },
      this.noticeText,
      h('button', { type: 'button', class: 'pg-btn pg-dismiss', onclick: () => this.showNotices([]) }, 'Dismiss'),
    );

    this.root = h(
      'div',
      { class: `pg${minimal ? ' pg-minimal' : ''}` },
      this.notice,
      this.controls.bar,
      minimal ? null : this.story,
      h(
        'div',
        { class: 'pg-main' },
        h('div', { class: 'pg-stage' }, this.grid.el, legend()),
        h(
          'div',
          { class: 'pg-side' },
          this.readouts.el,
          h(
            'figure',
            { class: 'pg-panel pg-curve' },
            h('figcaption', { class: 'pg-panel-head' }, h('h3', { class: 'pg-h' }, 'Return per step'), h('span', { class: 'pg-where' }, 'J(\u03b8) from the start cell')),
            this.curve.el,
          ),
          this.controls.settings,
        ),
      ),
      minimal ? null : h('div', { class: 'pg-lower' }, this.inspector.el, this.log.el),
      this.status,
    );
    container.replaceChildren(this.root);

    this.animator = createAnimator((dt) => this.tick(dt));
    const link = options.query ? queryToRecipe(options.query, { presets: this.model.presets, fallback: this.state.preset, known: options.knownKeys ?? [] }) : null;
    /** True when the run was rebuilt from a permalink query. */
    this.fromLink = Boolean(link?.recipe);
    if (link?.recipe) this.loadRecipe(link.recipe, options);
    else this.loadPreset(this.state.preset, options);
    if (link?.notices.length) this.showNotices(link.notices);
    this.render();
    if (!performance.getEntriesByName('pglab:first-grid').length) {
      // Drawn into the DOM; and, one frame later, painted on screen.
      performance.mark('pglab:first-grid');
      requestAnimationFrame(() => requestAnimationFrame(() => performance.mark('pglab:first-grid-painted')));
    }
  }

  /** Subscribe to state changes (`fn(state)`), e.g. to write a permalink. Returns unsubscribe. */
  onChange(fn) {
    this.listeners.add(fn);
    return () => this.listeners.delete(fn);
  }

  /** Load a preset and apply any explicit overrides from `init`. */
  loadPreset(name, init = {}) {
    const err = this.model.load(name, init.seed);
    if (err) {
      this.fail(err);
      if (this.model.sim) return;
      // The requested preset failed and nothing is loaded yet: fall back to the first one.
      this.model.load(this.model.presets[0].name);
    }
    const p = this.model.preset(this.model.sim.snapshot(0).preset) ?? this.model.presets[0];
    Object.assign(this.state, {
      preset: p.name,
      critic: p.critic,
      baseline: p.baseline,
      alpha: p.alpha,
      episodes: p.episodes,
      seed: init.seed ?? p.seed,
    });
    this.setStory(p);
    // Explicit overrides (a permalink or an embedding page): applied through the same path
    // as the controls, so they are validated and logged.
    if (init.critic !== undefined) this.apply({ type: 'critic', value: init.critic });
    if (init.baseline !== undefined) this.apply({ type: 'baseline', value: init.baseline });
    if (init.alpha !== undefined) this.apply({ type: 'alpha', value: init.alpha });
    if (init.episodes !== undefined) this.apply({ type: 'episodes', value: init.episodes });
    if (init.steps) this.apply({ type: 'steps', value: init.steps });
    this.model.select(this.state.selected);
  }

  /** Rebuild a run from a recipe (a permalink); on error, the preset's fresh run instead. */
  loadRecipe(recipe, fallback = {}) {
    const err = this.model.loadRecipe(recipe);
    if (err) {
      this.loadPreset(recipe.preset ?? this.state.preset, fallback);
      this.fail(`this link could not be replayed, so the preset starts afresh: ${err}`);
      return;
    }
    const v = this.model.sim.snapshot(0);
    const p = this.model.preset(v.preset) ?? this.model.presets[0];
    Object.assign(this.state, {
      preset: p.name,
      critic: v.critic,
      baseline: v.baseline,
      alpha: v.alpha,
      episodes: v.episodes,
      seed: v.seed,
    });
    this.setStory(p);
    this.model.select(this.state.selected);
  }

  /** Show polite notices (e.g. what a link got wrong); an empty list hides them. */
  showNotices(list) {
    const text = list.length ? `Some of this link was not used, so those settings keep their defaults: ${list.join('; ')}.` : '';
    this.noticeText.textContent = text;
    this.notice.hidden = list.length === 0;
    this.notices = list.slice();
  }

  /** The permalink query of the current run ("" when nothing is loaded). */
  query() {
    const r = this.model.recipe();
    return r ? recipeToQuery(r) : '';
  }

  /** The full permalink of the current run. */
  permalink() {
    const base = new URL(this.linkBase ?? location.href, location.href);
    base.search = this.query();
    return base.href;
  }

  /** Put the permalink on the clipboard (or, failing that, show where to find it). */
  async copyLink() {
    const link = this.permalink();
    this.controls.linked(link, '');
    try {
      if (!navigator.clipboard?.writeText) throw new Error('no clipboard');
      await navigator.clipboard.writeText(link);
      this.controls.linked(link, 'Link copied');
    } catch {
      this.controls.linked(link, 'Copying was blocked; the address bar holds the link');
    }
    for (const fn of this.listeners) fn(this.state, { copied: link });
  }

  setStory(p) {
    this.story.textContent = p.story;
  }

  /** One control change: state, model, then one render. */
  dispatch(action) {
    if (this.destroyed) return;
    this.apply(action);
    this.render();
    for (const fn of this.listeners) fn(this.state);
  }

  apply(action) {
    const st = this.state;
    const v = action.value;
    let err = null;
    switch (action.type) {
      case 'preset':
        this.loadPreset(v);
        break;
      case 'toggle':
        return this.apply({ type: st.playing ? 'pause' : 'play' });
      case 'play':
        st.playing = true;
        this.stepCarry = 0;
        this.animator.start();
        break;
      case 'pause':
        st.playing = false;
        this.animator.pause();
        break;
      case 'step':
        err = this.model.step(1);
        break;
      case 'steps':
        err = this.model.step(v);
        break;
      case 'reset':
        err = this.model.reset();
        break;
      case 'newSample':
        err = this.model.newSample();
        break;
      case 'critic':
        err = this.model.setCritic(v);
        if (!err) st.critic = v;
        break;
      case 'baseline':
        err = this.model.setBaseline(v);
        if (!err) st.baseline = Boolean(v);
        break;
      case 'alpha':
        err = this.model.setAlpha(v);
        if (!err) st.alpha = v;
        break;
      case 'episodes':
        err = this.model.setEpisodes(v);
        if (!err) st.episodes = v;
        break;
      case 'speed':
        if (Number.isInteger(v) && v >= 1 && v <= SPEEDS.length) st.speed = v;
        break;
      case 'copyLink':
        this.copyLink();
        break;
      case 'select':
        err = this.model.select(v);
        if (!err) st.selected = v;
        break;
      default:
        err = `unknown action ${action.type}`;
    }
    if (err) this.fail(err);
    else if (action.type !== 'select' && action.type !== 'speed') this.clearStatus();
  }

  /** Show an error, pause, keep the last good state (the model never applied the bad value). */
  fail(message) {
    if (this.state.playing) {
      this.state.playing = false;
      this.animator.pause();
    }
    this.status.textContent = message;
    this.status.hidden = false;
    this.log.add({ step: this.model.stepCount, kind: 'error', message });
  }

  clearStatus() {
    this.status.textContent = '';
    this.status.hidden = true;
  }

  /** One animation frame: a paced number of steps, then one render. */
  tick(dt) {
    if (!this.state.playing || this.destroyed) return false;
    const rate = SPEEDS[this.state.speed - 1];
    let err = null;
    if (rate === Infinity) {
      // As many steps as fit the budget, in chunks sized from the last chunk's cost.
      const t0 = performance.now();
      let chunk = 4;
      while (!err) {
        const c0 = performance.now();
        err = this.model.step(chunk);
        const now = performance.now();
        const per = (now - c0) / chunk;
        const left = FULL_SPEED_BUDGET_MS - (now - t0);
        if (left <= per) break;
        chunk = Math.max(1, Math.min(256, Math.floor((left / per) * 0.8)));
      }
    } else {
      this.stepCarry += (rate * dt) / 1000;
      // Never more than a tenth of a second's worth at once (no bursts after a stall).
      const n = Math.min(Math.floor(this.stepCarry), Math.ceil(rate / 10));
      this.stepCarry = Math.min(this.stepCarry - n, 1);
      if (n > 0) err = this.model.step(n);
    }
    if (err) this.fail(err);
    this.render();
    for (const fn of this.listeners) fn(this.state);
    return this.state.playing;
  }

  /** Take `n` steps now and draw once (the compare view steps its panels this way). */
  advance(n) {
    if (this.destroyed) return;
    const err = this.model.step(n);
    if (err) this.fail(err);
    this.render();
    for (const fn of this.listeners) fn(this.state);
  }

  /** Steps taken since the start or the last reset. */
  get stepCount() {
    return this.model.stepCount;
  }

  /** Draw everything from one snapshot. */
  render() {
    if (!this.model.sim) return;
    const t0 = performance.now();
    const view = this.model.view();
    this.state.steps = view.step;
    this.state.seed = view.seed;
    this.controls.update(this.state);
    this.grid.update(view);
    this.readouts.update(view);
    this.curve.update(view);
    this.inspector.update(view);
    this.log.update(view);
    this.root.dataset.step = String(view.step);
    const dt = performance.now() - t0;
    this.renderTimes.push(dt);
    if (this.renderTimes.length > STATS_KEEP) this.renderTimes.shift();
    this.lastView = view;
  }

  /** Render times (ms, newest last) for measurement. */
  stats() {
    return { renderMs: this.renderTimes.slice() };
  }

  play() {
    this.dispatch({ type: 'play' });
  }
  pause() {
    this.dispatch({ type: 'pause' });
  }

  /** Stop the loop, free the wasm handle and remove the DOM. */
  destroy() {
    if (this.destroyed) return;
    this.destroyed = true;
    this.animator.destroy();
    this.curve.destroy();
    this.model.destroy();
    this.root.remove();
    this.listeners.clear();
  }
}

function legend() {
  const sw = (cls) => h('span', { class: `pg-sw ${cls}`, 'aria-hidden': 'true' });
  return h(
    'ul',
    { class: 'pg-legend', 'aria-label': 'Legend' },
    h('li', null, sw('pg-sw-arrow'), 'arrow length = probability of that move'),
    h('li', null, sw('pg-sw-fav'), 'the favoured move'),
    h('li', null, sw('pg-sw-shade'), 'greener = visited more (d)'),
    h('li', null, h('span', { class: 'pg-sw-sym pg-sym-goal', 'aria-hidden': 'true' }, '\u2605'), 'goal, +1'),
    h('li', null, h('span', { class: 'pg-sw-sym pg-sym-trap', 'aria-hidden': 'true' }, '\u2715'), 'trap, \u22121'),
  );
}
