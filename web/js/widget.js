// The simulation widget: mount it into any container, as many times as you like on one page.
// The core owns every setting of the run; the widget keeps only the page's own state
// (playing, speed, the inspected cell). A control sends an action, the model changes, then
// one render(view) from the core's snapshot. The DOM and SVG are built once (the grid again
// when the world changes); render only updates attributes and text.

import { createAnimator } from './animation.js';
import { h } from './dom.js';
import { loadCore } from './model.js';
import { createState, PAGE_REPLAY_CAP, setSpeed, SPEEDS } from './state.js';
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
   * `core` is model.js's Core. options: `preset` (the run to start, when no query names one),
   * `query` (a permalink query to rebuild with the core's codec: what it gets wrong is shown
   * as a notice), `knownKeys` (query keys the host page reads itself), `noticeLead` (the
   * sentence before those notices), `speed`, `controls` ("full" or "minimal"), `presetMenu`
   * (show the Preset menu even when minimal), `copyLink` (a "Copy link" button; `linkBase` is
   * the address the link starts with, by default this page's).
   */
  constructor(container, core, options = {}) {
    this.container = container;
    this.core = core;
    this.model = core.model();
    this.state = createState(options);
    this.renderTimes = [];
    this.listeners = new Set();
    this.stepCarry = 0;
    this.destroyed = false;
    this.lastView = null;
    this.noticeLead = options.noticeLead ?? 'Some of this link was not used, so those settings keep their defaults';

    const minimal = options.controls === 'minimal';
    const send = (action) => this.dispatch(action);
    this.linkBase = options.linkBase ?? null;
    this.controls = createControls({
      core,
      send,
      minimal,
      presetMenu: options.presetMenu ?? !minimal,
      copyLink: Boolean(options.copyLink),
    });
    this.grid = createGrid({ onSelect: (cell) => send({ type: 'select', value: cell }) });
    this.curve = createCurve();
    this.readouts = createReadouts({ core });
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
        h('div', { class: 'pg-stage' }, this.grid.el, this.grid.legend),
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
        minimal ? null : this.inspector.el,
        minimal ? null : this.log.el,
      ),
      this.status,
    );
    container.replaceChildren(this.root);

    this.animator = createAnimator((dt) => this.tick(dt));
    const link = options.query ? core.readLink(options.query, options.knownKeys ?? [], PAGE_REPLAY_CAP) : null;
    /** True when the run was rebuilt from a permalink query. */
    this.fromLink = Boolean(link?.recipe);
    if (link?.recipe) this.loadRecipe(link.recipe, options.preset);
    else this.loadPreset(options.preset ?? core.presets[0].name);
    if (link?.notices.length) this.showNotices(link.notices);
    this.render();
    if (!performance.getEntriesByName('pglab:first-grid').length) {
      // Drawn into the DOM; and, one frame later, painted on screen.
      performance.mark('pglab:first-grid');
      requestAnimationFrame(() => requestAnimationFrame(() => performance.mark('pglab:first-grid-painted')));
    }
  }

  /** Subscribe to changes (`fn(state)`), e.g. to write a permalink. Returns unsubscribe. */
  onChange(fn) {
    this.listeners.add(fn);
    return () => this.listeners.delete(fn);
  }

  /** Load a preset afresh; if it fails and nothing runs yet, the first preset instead. */
  loadPreset(name) {
    const err = this.model.load(name);
    if (err) {
      this.fail(err);
      if (!this.model.sim) this.model.load(this.core.presets[0].name);
    }
    this.afterLoad();
  }

  /** Rebuild a run from its description (JSON text); on error, `fallback` (a preset) afresh. */
  loadRecipe(json, fallback) {
    const err = this.model.loadRecipe(json);
    if (err) {
      this.loadPreset(fallback ?? this.core.presets[0].name);
      this.fail(`this link could not be replayed, so the preset starts afresh: ${err}`);
      return;
    }
    this.afterLoad();
  }

  /** A new handle: select the same cell if this world has it, else its start. */
  afterLoad() {
    const v = this.model.sim.snapshot(0);
    const cell = this.state.selected;
    const fits = cell && cell[0] < v.rows && cell[1] < v.cols;
    this.state.selected = fits ? cell : [v.start[0], v.start[1]];
    this.model.select(this.state.selected);
  }

  /** Show polite notices (e.g. what a link got wrong); an empty list hides them. */
  showNotices(list) {
    const text = list.length ? `${this.noticeLead}: ${list.join('; ')}.` : '';
    this.noticeText.textContent = text;
    this.notice.hidden = list.length === 0;
    this.notices = list.slice();
  }

  /** The permalink query of the current run ("" when nothing is loaded): the core's. */
  query() {
    return this.model.link();
  }

  /** The full permalink of the current run. */
  permalink() {
    const base = new URL(this.linkBase ?? location.href, location.href);
    base.search = '';
    base.hash = '';
    return `${base.href}?${this.query()}`;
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

  /** The preset the run was loaded from (null for a run of its own). */
  get preset() {
    return this.lastView?.preset ?? null;
  }

  /** The story above the grid: the preset's, and where the run departs from its world and features. */
  storyText(view) {
    const c = this.core;
    const p = view.preset ? c.preset(view.preset) : null;
    const world = `${c.label('world')}: ${view.world ? c.choiceLabel('world', view.world) : 'a world of its own'}`;
    const features = `${c.label('features')}: ${c.choiceLabel('features', view.features)}`;
    if (!p) return `A run of its own. ${world}; ${features} (${view.parameters} parameters).`;
    const changed = [];
    if ((view.world ?? '') !== p.world) changed.push(world);
    if (view.features !== p.features) changed.push(features);
    return changed.length ? `${p.story} This run departs from the preset: ${changed.join('; ')}.` : p.story;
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
      case 'set': {
        // A knob of the core's table; world and features start a new run (a new handle).
        const generation = this.model.generation;
        err = this.model.set(action.name, v);
        if (!err && this.model.generation !== generation) this.afterLoad();
        break;
      }
      case 'speed':
        setSpeed(st, v);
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
    this.controls.update(view, this.state);
    this.grid.update(view);
    this.readouts.update(view);
    this.curve.update(view);
    this.inspector.update(view);
    this.log.update(view);
    if (view.eventsRestart || this.lastView?.preset !== view.preset) this.story.textContent = this.storyText(view);
    this.root.dataset.step = String(view.step);
    this.root.dataset.world = view.world ?? 'custom';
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
