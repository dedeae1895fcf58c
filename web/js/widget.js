// The simulation widget: mount it into any container, as many times as you like on one page.
// The core owns every setting of the run, and the run's handle the inspected cell; the widget
// keeps only the page's own state (state.js: playing, speed, a replay or a step under way, the
// notes it shows), one object that every view reads. A control sends an action, the reducer
// (sim/actions.js) changes the page state and the model, then one render(view) from the
// core's snapshot. The parts:
//
// - sim/layout.js: the DOM, built once (the views and where they sit);
// - sim/actions.js: the action reducer;
// - sim/frames.js: the frame loop (Play, Step, `steps`, `advance`, paced by measured cost);
// - sim/replaying.js: replays of links and run files, with their progress, Stop and Continue;
// - sim/saving.js: the permalink, Copy link, downloads and Open run;
// - sim/story.js: the story line and the curve marks' words.

import { classBestOf, classBestSearching } from './class-best.js';
import { h } from './dom.js';
import { bindKeys } from './keys.js';
import { loadCore } from './model.js';
import { apply } from './sim/actions.js';
import { FrameLoop } from './sim/frames.js';
import { arrange, buildViews } from './sim/layout.js';
import { Replays } from './sim/replaying.js';
import * as saving from './sim/saving.js';
import { markLabel, storyText } from './sim/story.js';
import { Stepper } from './stepping.js';
import { createState, PAGE_REPLAY_CAP } from './state.js';

export { MAX_LINK_CHANGES, MAX_LINK_CHARS } from './sim/saving.js';

/** Render-time samples kept for `stats()`. */
const STATS_KEEP = 600;
/** Screens this narrow pin a bar with the light, J, the step and Play while the widget is away. */
const PIN_BELOW = '(max-width: 720px)';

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
   * (show the Preset menu even when minimal), `copyLink` (a "Copy link" button, with
   * "Download run" for a run too long for a link and "Open run" for a file; `linkBase` is
   * the address the link starts with, by default this page's; `linkExtra()` more of the
   * query to append, e.g. the page's side-by-side setup), `source` (what the query is called
   * in the replay's messages: "the link" by default), `knobs` (with minimal controls, the few
   * settings to show anyway), `transport` (`{playing(), play(), pause()}`: Play, Pause and
   * Space drive someone else's clock, the compare view's, and the Play button shows its
   * state), `pauseOffscreen` (true by default: Play takes no steps while the widget is
   * scrolled out of view, and goes on when it is back), `pinBar` (on a narrow screen, a bar
   * pinned to the screen's foot keeps the light, J, the step and Play while the widget is
   * scrolled away; Play then goes on) and `glossary` (the address of a page with the
   * glossary's `#term-...` entries: the tooltips link there).
   */
  constructor(container, core, options = {}) {
    this.container = container;
    this.core = core;
    this.model = core.model();
    /** The page state (state.js): every view reads it. */
    this.state = createState(options);
    this.renderTimes = [];
    this.listeners = new Set();
    this.stepper = new Stepper(this.model); // what a step costs, measured; a step under way
    this.source = options.source ?? 'the link';
    this.tooLong = null; // {generation, length, changes} once this run's link is too long
    this.destroyed = false;
    this.lastView = null;
    /** Draw again when a class best found off the page's thread lands (class-best.js). */
    this.redrawBest = () => {
      if (!this.destroyed) this.render();
    };
    this.minimal = options.controls === 'minimal';
    this.linkBase = options.linkBase ?? null;
    this.transport = options.transport ?? null;
    this.linkExtra = options.linkExtra ?? null;
    /** The change of world or features that began this run (a new run: the core cannot know). */
    this.runMark = null;
    /** Paths "Show an episode" has drawn: the next is path k of the core's episode seeds. */
    this.episodesShown = 0;

    const send = (action) => this.dispatch(action);
    const v = buildViews(this, options, send);
    this.views = v;
    this.controls = v.controls;
    this.grid = v.grid;
    this.curve = v.curve;
    this.timeline = v.timeline;
    this.readouts = v.readouts;
    this.spread = v.spread;
    this.editor = v.editor;
    this.inspector = v.inspector;
    this.log = v.log;
    this.story = v.story;
    this.progress = v.progress;
    /** The error line and the notice box (elements; their text is the page state's). */
    this.status = v.status.el;
    this.notice = v.notice.el;
    this.noticeText = v.notice.text;
    this.root = arrange(v);
    this.editorGeneration = -1;
    if (this.editor) {
      const stage = this.root.querySelector('.pg-stage');
      // Edit world heads the share and export buttons, under the instruments.
      (this.controls.tools ?? this.controls.bar).prepend(h('span', { class: 'pg-edit' }, this.editor.toggle));
      this.editor.connect({
        onToggle: (open) => {
          stage.classList.toggle('pg-editing', open);
          this.editorGeneration = this.model.generation;
        },
        readRun: () => this.model.worldJson(),
      });
    }
    container.replaceChildren(this.root);
    // Focus anywhere in the widget (a click on the curve, the grid, a panel) keeps the keys
    // here; -1 so it is not an extra tab stop.
    this.root.tabIndex = -1;
    this.unbindKeys = bindKeys(this.root, send);

    this.frames = new FrameLoop(this, { pauseOffscreen: options.pauseOffscreen !== false });
    this.replays = new Replays(this, this.progress);
    this.frames.observe(this.root);
    const link = options.query ? core.readLink(options.query, options.knownKeys ?? [], PAGE_REPLAY_CAP) : null;
    /** True when the run was rebuilt from a permalink query. */
    this.fromLink = Boolean(link?.recipe);
    if (link?.notices.length) this.showNotices(link.notices);
    if (link?.recipe) this.loadRecipe(link.recipe, options.preset);
    else this.loadPreset(options.preset ?? core.presets[0].name);
    this.render();
    if (!performance.getEntriesByName('pglab:first-grid').length) {
      // Drawn into the DOM; and, one frame later, painted on screen.
      performance.mark('pglab:first-grid');
      requestAnimationFrame(() => requestAnimationFrame(() => performance.mark('pglab:first-grid-painted')));
    }
  }

  /**
   * Whether the widget is watched, given whether its root is in view: on a narrow screen its
   * pinned bar (options.pinBar) shows it while it is scrolled away, so Play goes on.
   */
  seen(inView) {
    const pin = this.views.pinBar;
    const pinned = Boolean(pin) && !inView && matchMedia(PIN_BELOW).matches;
    pin?.pin(pinned);
    if (pinned && this.lastView) pin.update(this.lastView, this.state);
    return inView || pinned;
  }

  /** Open or close "More settings" (the full widget's panel); returns whether it is open. */
  moreSettings(open = true) {
    return this.controls.more(open);
  }

  /** The frame loop's animator (Play and the steps asked for). */
  get animator() {
    return this.frames.animator;
  }

  /** The replay under way or stopped short (`{run, source, budgetMs, status, why}`), or null. */
  get replay() {
    return this.replays.current;
  }

  /** True while a replay runs (not when it stopped short). */
  get replaying() {
    return this.replays.running;
  }

  /** True while steps are asked for or a step is under way. */
  get stepping() {
    return this.frames.stepping;
  }

  /** Tell the listeners the state changed (`extra`: e.g. `{copied}` after Copy link). */
  notify(extra) {
    for (const fn of this.listeners) {
      if (extra === undefined) fn(this.state);
      else fn(this.state, extra);
    }
  }

  /**
   * Start afresh from a permalink query (the compare view's panel setups): a new run at the
   * step the query names (0 when none), replayed as a link is. Returns `{error, notices}`:
   * what the core's codec could not use, and why nothing was loaded (then the run stays).
   */
  restart(query) {
    if (this.destroyed) return { error: 'this simulation was removed', notices: [] };
    const link = this.core.readLink(query, [], PAGE_REPLAY_CAP);
    if (!link.recipe) return { error: 'the setup names no run', notices: link.notices };
    this.replays.end();
    const error = this.beginReplay(link.recipe);
    if (error) this.fail(error);
    else this.clearStatus();
    this.render();
    this.notify();
    return { error, notices: link.notices };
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
  }

  /**
   * Rebuild a run from its description (JSON text) by a budgeted replay; on error, `fallback`
   * (a preset) afresh.
   */
  loadRecipe(json, fallback) {
    const err = this.beginReplay(json);
    if (err) {
      this.loadPreset(fallback ?? this.core.presets[0].name);
      this.fail(`${this.source} could not be replayed, so the preset starts afresh: ${err}`);
    }
  }

  /** Begin replaying a run description (see Replays.begin); returns an error message or null. */
  beginReplay(json, options) {
    return this.replays.begin(json, options);
  }

  /** Show polite notices (e.g. what a link got wrong); an empty list hides them. */
  showNotices(list) {
    this.state.notices = list.slice();
    this.views.notice.update(null, this.state);
  }

  /** The notices shown (what a link got wrong). */
  get notices() {
    return this.state.notices;
  }

  /** The permalink query of the current run ("" when nothing is loaded): the core's. */
  query() {
    return this.model.link();
  }

  /** The full permalink of the current run. */
  permalink() {
    return saving.permalink(this);
  }

  /** Whether this run's link can be shared (see saving.linkState). */
  linkState() {
    return saving.linkState(this);
  }

  /** Say that the link is too long (`where`: 'copy' or 'address') and offer the file. */
  linkTooLong(state, where) {
    saving.linkTooLong(this, state, where);
  }

  /** The note beside the share buttons ('' for none), and the link copied when there is one. */
  shareNote(note, link = this.state.share.link) {
    this.state.share = { link, note };
    if (this.lastView) this.controls.update(this.lastView, this.state);
  }

  /** Hand `blob` to the browser as a download named after the run. */
  save(blob, ext, name) {
    saving.save(this, blob, ext, name);
  }

  /** The words for a change mark of the curve. */
  markLabel(m) {
    return markLabel(this.core, m);
  }

  /** The preset the run was loaded from (null for a run of its own). */
  get preset() {
    return this.lastView?.preset ?? null;
  }

  /** The story above the grid. */
  storyText(view) {
    return storyText(this.core, view);
  }

  /**
   * One control change: state, model, then one render. `step` and `steps` return a Promise
   * that resolves when the steps are taken (null) or could not be (the message: a refused
   * step, or a change of the run that dropped them); the first frame's worth is taken at once,
   * so cheap steps are done when dispatch returns.
   */
  dispatch(action) {
    if (this.destroyed) return undefined;
    const out = this.apply(action);
    this.render();
    this.notify();
    return out;
  }

  /** Apply one action without drawing (sim/actions.js). */
  apply(action) {
    return apply(this, action);
  }

  /**
   * Ask for `n` more steps: a frame's worth now, the rest between frames. Returns a Promise
   * of null when they are taken, or of the message when they are not.
   */
  requestSteps(n) {
    return this.frames.request(n);
  }

  /** Show an error, pause, keep the last good state (the model never applied the bad value). */
  fail(message) {
    if (this.state.playing) {
      this.state.playing = false;
      this.frames.animator.pause();
      this.state.paced = '';
    }
    this.state.status = message;
    this.views.status.update(null, this.state);
    this.log.add({ step: this.model.stepCount, kind: 'error', message });
    // Steps still asked for are not taken.
    this.frames.abandon(message);
  }

  clearStatus() {
    this.state.status = '';
    this.views.status.update(null, this.state);
  }

  /**
   * Take `n` steps on the frame budget and draw (the compare view steps its panels this way):
   * a Promise of null once they are taken, or of the message when they are not.
   */
  advance(n) {
    if (this.destroyed) return Promise.resolve('this simulation was removed');
    const done = this.frames.request(n);
    this.render();
    this.notify();
    return done;
  }

  /**
   * n steps as `advance` takes them, but not drawn: the caller draws (`render`), as the side
   * by side does to spread its panels' drawing over frames. Steps too dear for this frame go
   * on over the next ones, and those draw themselves as they land.
   */
  stepOnly(n) {
    if (this.destroyed) return Promise.resolve('this simulation was removed');
    return this.frames.request(n);
  }

  /** Steps taken since the start or the last reset. */
  get stepCount() {
    return this.model.stepCount;
  }

  /** Draw everything from one snapshot and the page state. */
  render() {
    if (!this.model.sim) return;
    const t0 = performance.now();
    const page = this.state;
    page.showPlaying = this.transport ? this.transport.playing() : page.playing;
    // A large world's grid reads the step's typed arrays, not an object per cell.
    const view = this.model.view(this.grid.wants(this.model.layout()));
    // A large world's class best comes from the worker, and draws again when it lands.
    view.classBest = classBestOf(view, () => this.model.recipe(), this.redrawBest);
    view.classBestSearching = classBestSearching(view);
    this.controls.update(view, page);
    this.grid.update(view, page);
    this.readouts.update(view, page);
    const mark = this.runMark?.generation === this.model.generation ? this.runMark : null;
    const band = this.spread?.bandFor(view, this.model.generation) ?? null;
    this.curve.update(view, { logSteps: page.logSteps, extraMarks: mark ? [mark] : [], band });
    // A minimal widget shows no inspector, timeline or log: nothing to draw for them (a frame
    // of two or more side-by-side panels stays within its budget).
    if (!this.minimal) {
      this.inspector.update(view, page);
      this.timeline.update(view, page.replay === 'running');
      this.log.update(view, page);
    }
    // A new run while the editor is open (a preset, the World menu, a run file): the draft
    // follows its world, unless it is the editor's own.
    if (this.editor?.open && this.editorGeneration !== this.model.generation) {
      this.editorGeneration = this.model.generation;
      this.editor.sync();
    }
    if (mark && !mark.logged) {
      mark.logged = true;
      this.log.add({ step: 0, kind: 'changed', message: mark.label });
    }
    this.views.keys.update(view, page);
    this.views.pinBar?.update(view, page);
    this.views.status.update(view, page);
    this.views.notice.update(view, page);
    // The story follows the preset, the estimator and the run's world and features.
    const storyKey = `${view.preset}|${view.settings.critic}|${view.world}|${view.features}|${view.settings.alpha}|${view.settings.horizon}`;
    if (view.eventsRestart || storyKey !== this.storyKey) {
      this.storyKey = storyKey;
      this.story.textContent = this.storyText(view);
    }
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
    this.frames.destroy();
    this.unbindKeys();
    this.replays.destroy();
    this.curve.destroy();
    this.grid.destroy();
    this.spread?.destroy();
    this.model.destroy();
    this.root.remove();
    this.listeners.clear();
  }
}
