// The simulation widget: mount it into any container, as many times as you like on one page.
// The core owns every setting of the run; the widget keeps only the page's own state
// (playing, speed, the inspected cell). A control sends an action, the model changes, then
// one render(view) from the core's snapshot. The DOM and SVG are built once (the grid again
// when the world changes); render only updates attributes and text.
//
// Work is paced by its measured cost (pacing.js, stepping.js): Play, Step, the `steps` action
// and `advance(n)` take as many whole steps in a frame as fit FRAME_MS, and a step that alone
// costs more than that (or whose cost is not known yet) is spread over frames in slices of
// whole episodes, with its progress shown ("Sampling episode 3 200 of 10 000") and the Step
// button marked busy; Pause (during Play), Cancel step or any change of the run drops a step
// under way, which the log says, and the run is exactly as before it. A replay (a link, a
// run file, an element's `steps`) is paced the same way (replay.js), with a progress bar that
// names the step and, for a step spread over frames, its episode, and Stop; it stops where it
// is after REPLAY_BUDGET_MS of measured work, or at once when its first frame says the whole
// would take longer; Continue goes on (a step under way included).

import { createAnimator } from './animation.js';
import { h } from './dom.js';
import { imageOf } from './export-image.js';
import { count, duration, stepCost } from './format.js';
import { bindKeys, SHORTCUTS } from './keys.js';
import { loadCore } from './model.js';
import { FRAME_MS, FrameBudget, REPLAY_BUDGET_MS } from './pacing.js';
import { ReplayRun } from './replay.js';
import { Stepper } from './stepping.js';
import { createState, PAGE_REPLAY_CAP, setSpeed, SPEEDS } from './state.js';
import { createBoard } from './views/board.js';
import { createControls } from './views/controls.js';
import { createCurve } from './views/curve.js';
import { createEditor } from './views/editor.js';
import { createInspector } from './views/inspector.js';
import { createLog } from './views/log.js';
import { createProgress } from './views/progress.js';
import { createReadouts } from './views/readouts.js';
import { createSpreadPanel } from './views/spread.js';
import { createTimeline } from './views/timeline.js';

/** Render-time samples kept for `stats()`. */
const STATS_KEEP = 600;
/** A link longer than this, or with more recorded changes, is offered as a file instead. */
export const MAX_LINK_CHARS = 8000;
export const MAX_LINK_CHANGES = 1000;
/** The largest run file "Open run" reads (the core reads at most 4 MiB of text). */
const MAX_RUN_FILE_BYTES = 4 << 20;
/** Actions that leave the run as it is (they do not end a replay). */
const KEEPS_RUN = new Set([
  'select',
  'speed',
  'copyLink',
  'downloadRun',
  'downloadCsv',
  'downloadImage',
  'logSteps',
  'keys',
  'stopReplay',
  'continueReplay',
  'dismissReplay',
  'pause',
  'cancelStep',
]);
/** Actions that go on with a step under way (the others drop it first). */
const KEEPS_STEP = new Set([...KEEPS_RUN, 'toggle', 'play', 'step', 'steps']);
/** Most steps one `steps` action or `advance(n)` asks for (the binding's limit a call). */
const MAX_STEPS_ASKED = 1_000_000;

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
   * state) and `pauseOffscreen` (true by default: Play takes no steps while the widget is
   * scrolled out of view, and goes on when it is back).
   */
  constructor(container, core, options = {}) {
    this.container = container;
    this.core = core;
    this.model = core.model();
    this.state = createState(options);
    this.renderTimes = [];
    this.listeners = new Set();
    this.stepCarry = 0;
    this.stepper = new Stepper(this.model); // what a step costs, measured; a step under way
    /** Steps asked for (Step, `steps`, `advance`) and not taken yet, and who waits for them. */
    this.owed = 0;
    this.stepsTaken = 0;
    this.waiters = [];
    /** The replay under way or stopped short: {run, source, budgetMs, status, why}, or null. */
    this.replay = null;
    this.source = options.source ?? 'the link';
    this.tooLong = null; // {generation, length, changes} once this run's link is too long
    this.destroyed = false;
    this.lastView = null;
    this.noticeLead = options.noticeLead ?? 'Some of this link was not used, so those settings keep their defaults';

    const minimal = options.controls === 'minimal';
    this.minimal = minimal;
    const send = (action) => this.dispatch(action);
    this.linkBase = options.linkBase ?? null;
    this.controls = createControls({
      core,
      send,
      minimal,
      presetMenu: options.presetMenu ?? !minimal,
      copyLink: Boolean(options.copyLink),
      knobs: options.knobs ?? [],
    });
    this.transport = options.transport ?? null;
    this.linkExtra = options.linkExtra ?? null;
    this.grid = createBoard({ onSelect: (cell) => send({ type: 'select', value: cell }) });
    this.curve = createCurve({ onLogSteps: (on) => send({ type: 'logSteps', value: on }), markLabel: (m) => this.markLabel(m), onSeek: minimal ? null : (k) => send({ type: 'seek', value: k }) });
    this.timeline = createTimeline({
      onSeek: (k) => send({ type: 'seek', value: k }),
      onContinue: () => send({ type: 'continueHere' }),
      onLatest: () => send({ type: 'seek', value: this.lastView?.runClock ?? 0 }),
      onUndo: () => send({ type: 'undo' }),
    });
    /** The change of world or features that began this run (a new run: the core cannot know). */
    this.runMark = null;
    this.keysList = h(
      'aside',
      { class: 'pg-keys', hidden: true, 'aria-label': 'Keyboard shortcuts' },
      h('h3', { class: 'pg-h' }, 'Keys'),
      h(
        'dl',
        null,
        SHORTCUTS.flatMap((k) => [h('dt', null, h('kbd', null, k.name)), h('dd', null, k.does)]),
      ),
      h('p', { class: 'pg-hint' }, 'While the focus is in the simulation and not in a field. Escape closes this list.'),
    );
    this.readouts = createReadouts({ core });
    // The spread of estimates (options.spread: the page's widget, not an embed's).
    this.spread = options.spread
      ? createSpreadPanel({
          getRun: () => (this.model.sim && this.lastView ? { recipe: this.model.recipe(), theta: this.model.theta(), view: this.lastView, generation: this.model.generation } : null),
          onBand: () => this.render(),
        })
      : null;
    // The world editor (the page's widget: an embed has no toolbar room for it).
    this.editor =
      options.copyLink && !minimal
        ? createEditor({
            core,
            onWorld: (json) => send({ type: 'set', name: 'world', value: json }),
            onFail: (message) => this.log.add({ step: this.model.stepCount, kind: 'error', message }),
            onSave: (blob) => this.save(blob, 'json', 'pglab-world.json'),
          })
        : null;
    this.editorGeneration = -1;
    this.inspector = createInspector();
    this.log = createLog();
    this.story = h('p', { class: 'pg-story' });
    this.status = h('p', { class: 'pg-status', role: 'alert', hidden: true });
    this.progress = createProgress({
      onStop: () => send({ type: 'stopReplay' }),
      onContinue: () => send({ type: 'continueReplay' }),
      onDismiss: () => send({ type: 'dismissReplay' }),
    });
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
      this.progress.el,
      this.notice,
      this.controls.bar,
      // A minimal widget's few settings sit under its toolbar, in reach of Play.
      minimal ? this.controls.settings : null,
      this.keysList,
      minimal ? null : this.story,
      h(
        'div',
        { class: 'pg-main' },
        h('div', { class: 'pg-stage' }, this.editor?.el ?? null, this.grid.el, this.grid.legend),
        h(
          'div',
          { class: 'pg-side' },
          this.readouts.el,
          h(
            'figure',
            { class: 'pg-panel pg-curve' },
            h('figcaption', { class: 'pg-panel-head' }, h('h3', { class: 'pg-h' }, 'Return per step'), h('span', { class: 'pg-where' }, 'J(\u03b8) from the start cell')),
            this.curve.el,
            minimal ? null : this.timeline.el,
          ),
          this.spread?.el ?? null,
          minimal ? null : this.controls.settings,
        ),
        minimal ? null : this.inspector.el,
        minimal ? null : this.log.el,
      ),
      this.status,
    );
    if (this.editor) {
      const stage = this.root.querySelector('.pg-stage');
      this.controls.bar.querySelector('.pg-transport').after(h('span', { class: 'pg-edit' }, this.editor.toggle));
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

    this.animator = createAnimator((dt) => this.tick(dt));
    /** Full speed's stepping time a frame, fitted to this machine as it plays (pacing.js). */
    this.fullSpeed = new FrameBudget();
    this.replayAnimator = createAnimator(() => this.replayTick());
    // Out of view, Play stands still (the button still says Pause): nobody watches the steps,
    // and the page's other work gets the frames. Steps asked for (Step, a link) go on.
    this.inView = true;
    this.viewWatch =
      options.pauseOffscreen !== false && typeof IntersectionObserver === 'function'
        ? new IntersectionObserver((entries) => {
            const seen = entries[entries.length - 1].isIntersecting;
            if (seen === this.inView) return;
            this.inView = seen;
            this.root.dataset.offscreen = String(!seen);
            if (seen && this.state.playing) {
              this.stepCarry = 0;
              this.animator.start();
            }
          })
        : null;
    this.viewWatch?.observe(this.root);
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
   * Start afresh from a permalink query (the compare view's panel setups): a new run at the
   * step the query names (0 when none), replayed as a link is. Returns `{error, notices}`:
   * what the core's codec could not use, and why nothing was loaded (then the run stays).
   */
  restart(query) {
    if (this.destroyed) return { error: 'this simulation was removed', notices: [] };
    const link = this.core.readLink(query, [], PAGE_REPLAY_CAP);
    if (!link.recipe) return { error: 'the setup names no run', notices: link.notices };
    this.endReplay();
    const error = this.beginReplay(link.recipe);
    if (error) this.fail(error);
    else this.clearStatus();
    this.render();
    for (const fn of this.listeners) fn(this.state);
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
    this.afterLoad();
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

  /**
   * Begin replaying a run description (JSON text): the first frame's worth now (a short
   * replay is then done before anything is drawn), the rest between frames. `budget: false`
   * replays to the end however long it takes (Stop still stops it). Returns an error
   * message, and then the old run stays.
   */
  beginReplay(json, { source = this.source, budget = true } = {}) {
    if (this.stepping) this.dropSteps({ type: 'replay' });
    const err = this.model.startReplay(json);
    if (err) return err;
    this.afterLoad();
    this.runReplay(json, { source, budget });
    return null;
  }

  /** Replay what the model's handle has begun (a run description, or an undo's rest). */
  runReplay(json, { source, budget }) {
    this.stepper.reset();
    const run = new ReplayRun(this.model, json);
    this.replay = { run, source, budgetMs: budget ? REPLAY_BUDGET_MS : Infinity, status: 'running', why: null, estimated: false };
    run.run(FRAME_MS);
    if (run.done) {
      this.finishReplay();
      return;
    }
    this.showReplay();
  }

  /**
   * One frame of the replay under way. After the first (the slice before it also compiled
   * the module's code, so its cost says little), the estimate of the whole at the cheapest
   * cost a step has shown (so one chunk that stalled on a busy machine does not count as the
   * rule): a replay that would take longer than the budget even so stops at once and says so.
   * Steps that grow dear later are stopped by the measured budget.
   */
  replayTick() {
    const r = this.replay;
    if (this.destroyed || !r || r.status !== 'running') return false;
    r.run.run(FRAME_MS);
    if (r.run.done) {
      this.finishReplay();
      return false;
    }
    const estimate = r.estimated ? null : r.run.estimateMs(r.run.cheapestStepMs);
    r.estimated = true;
    if (estimate !== null && r.run.workMs + estimate > r.budgetMs) {
      this.stopReplay('estimate');
      return false;
    }
    if (r.run.workMs > r.budgetMs) {
      this.stopReplay('budget');
      return false;
    }
    this.progress.running(r.run.step, r.run.total, r.run.pending);
    this.render();
    return true;
  }

  /** Show the replay under way: progress, Stop, every other control disabled. */
  showReplay() {
    const r = this.replay;
    if (this.state.playing) {
      this.state.playing = false;
      this.animator.pause();
    }
    this.controls.setBusy(true);
    this.root.dataset.replay = 'running';
    this.progress.running(r.run.step, r.run.total, r.run.pending);
    this.replayAnimator.start();
  }

  /** The replay reached its end (or a refused step ended it, which `fail` reports). */
  finishReplay() {
    const r = this.replay;
    this.replay = null;
    this.replayAnimator.pause();
    this.progress.hide();
    this.controls.setBusy(false);
    delete this.root.dataset.replay;
    if (r?.run.error) this.fail(`the replay stopped at step ${count(r.run.step)} of ${count(r.run.total)}: ${r.run.error}`);
    this.render();
    for (const fn of this.listeners) fn(this.state);
  }

  /**
   * Stop the replay where it is (`why`: 'user', 'budget' or 'estimate') and say so; the run is
   * then the first steps of its description, and Continue replays the rest.
   */
  stopReplay(why) {
    const r = this.replay;
    if (!r || r.status !== 'running') return;
    r.status = 'stopped';
    r.why = why;
    this.replayAnimator.pause();
    this.controls.setBusy(false);
    this.root.dataset.replay = 'stopped';
    const { step, total } = r.run;
    // The cost a step is taken at: the cheapest shown when that is what stopped it, else the last.
    const per = why === 'estimate' ? r.run.cheapestStepMs : r.run.perStepMs;
    const est = r.run.estimateMs(per);
    const rest = est === null ? '' : ` The rest would take about ${duration(est)}.`;
    const steps = step === 0 ? 'the start' : step === 1 ? 'the first step' : `the first ${count(step)} steps`;
    const prefix = `this run is ${steps} of ${r.source}.`;
    let text;
    if (why === 'estimate') {
      text = `${sentence(r.source)} asks for ${count(total)} steps at about ${stepCost(per)} each: about ${duration(r.run.workMs + est)} of work, more than the ${duration(r.budgetMs)} a replay may take. It stopped at step ${count(step)}; ${prefix}`;
    } else if (why === 'budget') {
      text = `The replay stopped at step ${count(step)} of ${count(total)} after ${duration(r.run.workMs)} of work; ${prefix}${rest}`;
    } else {
      text = `The replay stopped at step ${count(step)} of ${count(total)}; ${prefix}${rest}`;
    }
    this.progress.stopped(text, true);
    this.render();
    for (const fn of this.listeners) fn(this.state);
  }

  /** Go on with a stopped replay, to its end (Stop still stops it). */
  continueReplay() {
    const r = this.replay;
    if (!r || r.status !== 'stopped' || this.model.replayLeft === 0) return;
    r.status = 'running';
    r.budgetMs = Infinity;
    r.run.stepper.reset();
    this.showReplay();
  }

  /**
   * Forget the replay (the run keeps the steps it replayed): the box goes, and the binding
   * ends the replay itself at the next step, setting or reset. A step the replay had under
   * way stays in the core: it is this run's next step, bit for bit, so a Step carries it on
   * and a change drops it.
   */
  endReplay() {
    if (!this.replay) return;
    this.replay = null;
    this.replayAnimator.pause();
    this.progress.hide();
    this.controls.setBusy(false);
    delete this.root.dataset.replay;
  }

  /** True while a replay runs (not when it stopped short). */
  get replaying() {
    return this.replay?.status === 'running';
  }

  /** A new handle: select the same cell if this world has it, else its start. */
  afterLoad() {
    const v = this.model.layout();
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
    const extra = this.linkExtra?.() ?? '';
    return `${base.href}?${this.query()}${extra ? `&${extra}` : ''}`;
  }

  /**
   * Whether this run's link can be shared: `{ok: true, query}`, or `{ok: false, length,
   * changes}` when it is longer than MAX_LINK_CHARS or records more than MAX_LINK_CHANGES
   * changes. A run's link only grows, so once too long it is not built again for this run.
   */
  linkState() {
    if (this.tooLong?.generation === this.model.generation) return this.tooLong;
    const query = this.query();
    let changes = 0;
    if (query.length <= MAX_LINK_CHARS) {
      try {
        changes = JSON.parse(this.model.recipe() ?? '{}').changes?.length ?? 0;
      } catch {
        changes = 0;
      }
      if (changes <= MAX_LINK_CHANGES) return { ok: true, query };
    }
    this.tooLong = { ok: false, generation: this.model.generation, length: query.length, changes, step: this.model.sim?.clock() ?? 0 };
    return this.tooLong;
  }

  /** Say that the link is too long (`where`: 'copy' or 'address') and offer the file. */
  linkTooLong(state, where) {
    const size = state.length > MAX_LINK_CHARS ? `${count(state.length)} characters` : `${count(state.changes)} changes`;
    const text =
      where === 'address'
        ? `The address bar stopped following this run: its link is too long (${size}). Download run saves all of it.`
        : `This run is too long for a link (${size}). Download run saves it as a file.`;
    this.controls.shareNote(text, { offerDownload: true });
  }

  /** Save the run description as a .json file (`pglab run --recipe FILE` replays it). */
  downloadRun() {
    const json = this.model.recipe();
    if (!json) return;
    this.save(new Blob([json], { type: 'application/json' }), 'json');
  }

  /**
   * Save every step as CSV: the core replays the run's description (the running run keeps
   * only a decimated curve), so the rows are the steps taken, bit for bit, as `pglab run
   * --recipe FILE --csv` writes them. Past 100,000 steps the core refuses, and says so.
   */
  downloadCsv() {
    const out = this.model.csv();
    if (out.error) return this.fail(`Download CSV: ${out.error}`);
    this.save(new Blob([out.csv], { type: 'text/csv' }), 'csv');
  }

  /** Save a PNG of the grid, the return curve and the alignment strip, at 2x. */
  async downloadImage() {
    const view = this.lastView;
    if (!view) return;
    const cs = getComputedStyle(this.root);
    const title = view.preset ? this.core.preset(view.preset)?.title : 'A run of its own';
    const caption = `pglab \u00b7 ${title} \u00b7 ${this.core.choiceLabel('critic', view.lastCritic)} \u00b7 step ${count(view.step)} \u00b7 J = ${view.ret.toFixed(4)}`;
    try {
      const png = await imageOf([[this.grid.image], this.curve.svgs()], {
        caption,
        background: cs.getPropertyValue('--panel').trim() || '#fff',
        ink: cs.getPropertyValue('--ink').trim() || '#000',
        font: cs.getPropertyValue('--sans').trim() || 'sans-serif',
      });
      if (!this.destroyed) this.save(png, 'png');
    } catch (e) {
      this.fail(`Download image: ${e instanceof Error ? e.message : e}`);
    }
  }

  /** Hand `blob` to the browser as a download named after the run. */
  save(blob, ext, name = `pglab-${this.preset ?? 'run'}-step-${this.model.sim?.clock() ?? 0}.${ext}`) {
    const url = URL.createObjectURL(blob);
    const a = h('a', { href: url, download: name, hidden: true });
    this.root.append(a);
    a.click();
    a.remove();
    setTimeout(() => URL.revokeObjectURL(url), 60_000);
  }

  /** The words for a change mark of the curve: "Critic \u2192 Natural gradient", "Reset". */
  markLabel(m) {
    if (m.kind === 'reset') return 'Reset: \u03b8 back to 0';
    const knob = this.core.knob(m.knob);
    const value = knob?.kind === 'choice' ? this.core.choiceLabel(m.knob, m.value) : m.value;
    return `${this.core.label(m.knob)} \u2192 ${value}`;
  }

  /** Open a run file (a File or Blob of the core's JSON) through the budgeted replay. */
  async openRun(file) {
    if (!(file instanceof Blob)) return this.fail('Open run takes a file');
    if (file.size > MAX_RUN_FILE_BYTES) {
      this.fail(`that file is ${count(file.size)} bytes; a run file is at most ${count(MAX_RUN_FILE_BYTES)}`);
      return this.render();
    }
    let text;
    try {
      text = await file.text();
    } catch (e) {
      return this.fail(`that file could not be read: ${e instanceof Error ? e.message : e}`);
    }
    if (this.destroyed) return;
    this.endReplay();
    if (this.state.playing) this.apply({ type: 'pause' });
    const err = this.beginReplay(text, { source: 'the run file' });
    if (err) this.fail(`that file is not a run pglab can replay: ${err}`);
    else this.clearStatus();
    this.render();
    for (const fn of this.listeners) fn(this.state);
  }

  /** Put the permalink on the clipboard (or, failing that, show where to find it). */
  async copyLink() {
    const state = this.linkState();
    if (!state.ok) {
      this.linkTooLong(state, 'copy');
      for (const fn of this.listeners) fn(this.state, { copied: null });
      return;
    }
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
    const describe = c.critics.find((x) => x.name === view.settings.critic)?.describe ?? '';
    if (!p) return `A run of its own. ${describe} ${world}; ${features} (${view.parameters} parameters).`;
    const changed = [];
    if ((view.world ?? '') !== p.world) changed.push(world);
    if (view.features !== p.features) changed.push(features);
    // The preset's story is about its own estimator: with another one, say what this one is.
    const critic = view.settings.critic !== p.settings.critic;
    if (critic) changed.unshift(`${c.label('critic')}: ${c.choiceLabel('critic', view.settings.critic)}`);
    const lead = critic ? describe : p.story;
    return changed.length ? `${lead} This run departs from the preset: ${changed.join('; ')}.` : lead;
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
    for (const fn of this.listeners) fn(this.state);
    return out;
  }

  apply(action) {
    const st = this.state;
    const v = action.value;
    let err = null;
    // Anything that changes the run ends a replay (its controls are disabled meanwhile, but
    // a script or the article's tour may still ask), keeping the steps replayed so far; and
    // a step may cost anything afterwards, so its cost is measured again.
    if (!KEEPS_STEP.has(action.type)) this.dropSteps(action);
    if (!KEEPS_RUN.has(action.type)) {
      this.endReplay();
      this.stepper.reset();
      st.until = null;
    }
    switch (action.type) {
      case 'preset':
        this.loadPreset(v);
        break;
      case 'toggle':
        if (this.transport) return this.apply({ type: this.transport.playing() ? 'pause' : 'play' });
        return this.apply({ type: st.playing ? 'pause' : 'play' });
      case 'play':
        if (this.transport) {
          this.transport.play();
          break;
        }
        // `until`: Play stops by itself at that step (the article's tour pauses at the moment
        // its text describes); a plain Play runs on.
        st.playing = true;
        st.until = Number.isInteger(action.until) && action.until > this.model.stepCount ? action.until : null;
        this.stepCarry = 0;
        this.animator.start();
        break;
      case 'pause':
        if (this.transport) {
          this.transport.pause();
          break;
        }
        st.playing = false;
        st.until = null;
        this.controls.paced('');
        // Play's own step under way goes with it; steps asked for by Step go on.
        if (this.owed === 0) {
          this.dropSteps({ type: 'pause' });
          this.animator.pause();
        }
        break;
      case 'step':
        // One step at a time from the button: a click while one is under way does nothing.
        if (this.owed === 0) return this.requestSteps(1);
        return Promise.resolve(null);
      case 'steps':
        return this.requestSteps(v);
      case 'cancelStep':
        this.dropSteps({ type: 'cancelStep' });
        break;
      case 'reset':
        err = this.model.reset();
        break;
      case 'seek':
        // Going back pauses Play: its next step would continue from the step shown.
        if (st.playing) {
          st.playing = false;
          this.animator.pause();
          this.controls.paced('');
        }
        if (!this.replaying) err = this.model.seek(v);
        break;
      case 'continueHere':
        err = this.model.continueHere();
        break;
      case 'undo':
        // The rest after the checkpoint is replayed like a link: in chunks, with Stop.
        err = this.model.undo();
        if (!err && this.model.replayLeft > 0) this.runReplay(this.model.recipe(), { source: 'the run without its last change', budget: false });
        break;
      case 'newSample':
        err = this.model.newSample();
        break;
      case 'set': {
        // A knob of the table; world and features start a new run (a new handle), whose
        // curve and log begin with the change that made it (the new run cannot know it).
        const generation = this.model.generation;
        const from = this.lastView ? this.lastView[action.name] : null;
        err = this.model.set(action.name, v);
        if (!err && this.model.generation !== generation) {
          this.afterLoad();
          const shown = (x) => (typeof x === 'string' && !x.startsWith('{') ? this.core.choiceLabel(action.name, x) : 'a world of its own');
          const label = `${this.core.label(action.name)}: ${shown(from)} \u2192 ${shown(v)} (a new run from \u03b8 = 0)`;
          const value = typeof v === 'string' ? v.slice(0, 40) : String(v);
          this.runMark = { generation: this.model.generation, clock: 0, kind: 'set', knob: action.name, value, label, logged: false };
        }
        break;
      }
      case 'logSteps':
        st.logSteps = Boolean(v);
        break;
      case 'keys':
        st.keysOpen = v === undefined ? !st.keysOpen : Boolean(v);
        break;
      case 'downloadCsv':
        this.downloadCsv();
        break;
      case 'downloadImage':
        this.downloadImage();
        break;
      case 'speed':
        setSpeed(st, v);
        break;
      case 'copyLink':
        this.copyLink();
        break;
      case 'downloadRun':
        this.downloadRun();
        break;
      case 'openRun':
        this.openRun(v);
        break;
      case 'stopReplay':
        this.stopReplay('user');
        break;
      case 'continueReplay':
        this.continueReplay();
        break;
      case 'dismissReplay':
        if (this.replay?.status === 'stopped') this.endReplay();
        break;
      case 'select':
        err = this.model.select(v);
        if (!err) st.selected = v;
        break;
      default:
        err = `unknown action ${action.type}`;
    }
    if (err) this.fail(err);
    else if (!KEEPS_RUN.has(action.type) && action.type !== 'openRun') this.clearStatus();
  }

  /**
   * Ask for `n` more steps: a frame's worth now, the rest between frames (stepping.js).
   * Returns a Promise of null when they are taken, or of the message when they are not.
   */
  requestSteps(n) {
    if (!(Number.isInteger(n) && n >= 0 && n <= MAX_STEPS_ASKED)) {
      const err = `the number of steps must be a whole number from 0 to ${count(MAX_STEPS_ASKED)}`;
      this.fail(err);
      return Promise.resolve(err);
    }
    if (!this.model.sim) return Promise.resolve(this.model.step(n));
    this.clearStatus();
    this.owed += n;
    const target = this.stepsTaken + this.owed;
    const done = new Promise((resolve) => this.waiters.push({ target, resolve }));
    this.stepFrame(FRAME_MS, 0);
    if (this.owed > 0 || this.stepper.pending) this.animator.start();
    this.showStepping();
    return done;
  }

  /**
   * One frame's stepping: the steps owed plus `playWant` for Play, within `ms`. Returns the
   * steps taken for Play (those beyond the owed ones).
   */
  stepFrame(ms, playWant) {
    const want = this.owed + playWant;
    if (want <= 0 && !this.stepper.pending) return 0;
    const { taken, error } = this.stepper.work(ms, want);
    const forOwed = Math.min(taken, this.owed);
    this.owed -= forOwed;
    this.stepsTaken += taken;
    this.settleWaiters(null);
    if (error) this.fail(error);
    return taken - forOwed;
  }

  /** Resolve the waiters whose steps are all taken; with `message`, every one (dropped). */
  settleWaiters(message) {
    const keep = [];
    for (const w of this.waiters) {
      if (message !== null) w.resolve(message);
      else if (this.stepsTaken >= w.target) w.resolve(null);
      else keep.push(w);
    }
    this.waiters = keep;
  }

  /**
   * Drop the step under way and the steps owed, because of `action` (a change of the run,
   * Pause, Cancel step): the run is exactly as before that step, and the log says so.
   */
  dropSteps(action) {
    const was = this.stepper.pending ? this.stepper.cancel() : null;
    const owed = this.owed;
    this.owed = 0;
    const why = action.type === 'pause' ? 'Pause' : action.type === 'cancelStep' ? 'Cancel step' : 'a change of the run';
    if (was) {
      const left = owed > 1 ? ` (and ${count(owed - 1)} more asked for)` : '';
      this.log.add({ step: this.model.stepCount, kind: 'dropped', message: `${why} dropped the step under way at episode ${count(was.episodes)} of ${count(was.of)}${left}; the run is as it was before it.` });
    }
    this.settleWaiters(`${owed} step${owed === 1 ? ' was' : 's were'} not taken: ${why} came first`);
    this.showStepping();
  }

  /** The Step button and the progress of a step under way (hidden when there is none). */
  showStepping() {
    const p = this.stepper.pending;
    this.controls.stepping(p ? { episodes: p.episodes, of: p.of, cancel: this.owed > 0 && !this.state.playing } : null, this.owed > 0);
  }

  /** True while steps are asked for or a step is under way. */
  get stepping() {
    return this.owed > 0 || this.stepper.pending !== null;
  }

  /** Show an error, pause, keep the last good state (the model never applied the bad value). */
  fail(message) {
    if (this.state.playing) {
      this.state.playing = false;
      this.animator.pause();
      this.controls.paced('');
    }
    this.status.textContent = message;
    this.status.hidden = false;
    this.log.add({ step: this.model.stepCount, kind: 'error', message });
    // Steps still asked for are not taken (a refused step already left the run as before it).
    if (this.stepper.pending) this.stepper.cancel();
    const owed = this.owed;
    this.owed = 0;
    if (owed > 0 || this.waiters.length) this.settleWaiters(message);
    this.showStepping();
  }

  clearStatus() {
    this.status.textContent = '';
    this.status.hidden = true;
  }

  /**
   * One animation frame of stepping: the steps owed (Step, `steps`, `advance`) and, during
   * Play, the steps its speed asks for, as many as fit the frame's time at the measured cost
   * of a step (at full speed, as many as fit), then one render. A step that alone costs more
   * than a frame goes on over several frames, with its progress shown.
   */
  tick(dt) {
    if (this.destroyed) return false;
    const st = this.state;
    let playWant = 0;
    let rate = Infinity;
    if (st.playing && !this.inView) {
      // Scrolled away: no steps for Play (the observer starts the loop again).
      this.stepCarry = 0;
      if (!this.stepping) return false;
    }
    if (st.playing && this.inView) {
      rate = SPEEDS[st.speed - 1];
      if (rate === Infinity) playWant = Infinity;
      else {
        this.stepCarry += (rate * dt) / 1000;
        // Never more than a tenth of a second's worth at once (no bursts after a stall).
        playWant = Math.min(Math.floor(this.stepCarry), Math.ceil(rate / 10));
      }
      if (st.until !== null) playWant = Math.max(0, Math.min(playWant, st.until - this.model.stepCount));
    }
    const fast = st.playing && this.inView && rate === Infinity && this.owed === 0;
    // At full speed, stepping stops when the frame's share is spent, so every frame is drawn.
    if (fast) this.fullSpeed.observe(dt);
    const forPlay = this.stepFrame(fast ? this.fullSpeed.ms : FRAME_MS, playWant);
    if (st.playing && this.inView && rate !== Infinity) this.stepCarry = Math.min(this.stepCarry - forPlay, 1);
    if (st.playing && st.until !== null && this.model.stepCount >= st.until && !this.stepper.pending) {
      st.playing = false;
      st.until = null;
      this.animator.pause();
    }
    const per = this.stepper.pacer.perStep;
    const dear = st.playing && per !== null && per > FRAME_MS;
    this.controls.paced(dear ? `A step takes about ${stepCost(per)} at these settings, longer than a frame: Play spreads each step over several frames.` : '');
    this.showStepping();
    this.render();
    for (const fn of this.listeners) fn(this.state);
    return st.playing || this.stepping;
  }

  /**
   * Take `n` steps on the frame budget and draw (the compare view steps its panels this way):
   * a Promise of null once they are taken, or of the message when they are not.
   */
  advance(n) {
    if (this.destroyed) return Promise.resolve('this simulation was removed');
    const done = this.requestSteps(n);
    this.render();
    for (const fn of this.listeners) fn(this.state);
    return done;
  }

  /**
   * n steps as `advance` takes them, but not drawn: the caller draws (`render`), as the side
   * by side does to spread its panels' drawing over frames. Steps too dear for this frame go
   * on over the next ones, and those draw themselves as they land.
   */
  stepOnly(n) {
    if (this.destroyed) return Promise.resolve('this simulation was removed');
    return this.requestSteps(n);
  }

  /** Steps taken since the start or the last reset. */
  get stepCount() {
    return this.model.stepCount;
  }

  /** Draw everything from one snapshot. */
  render() {
    if (!this.model.sim) return;
    const t0 = performance.now();
    // A large world's grid reads the step's typed arrays, not an object per cell.
    const view = this.model.view(this.grid.wants(this.model.layout()));
    this.controls.update(view, this.transport ? { ...this.state, playing: this.transport.playing() } : this.state);
    this.grid.update(view);
    this.readouts.update(view);
    const mark = this.runMark?.generation === this.model.generation ? this.runMark : null;
    const band = this.spread?.bandFor(view, this.model.generation) ?? null;
    this.curve.update(view, { logSteps: this.state.logSteps, extraMarks: mark ? [mark] : [], band });
    // A minimal widget shows no inspector, timeline or log: nothing to draw for them (a frame
    // of two or more side-by-side panels stays within its budget).
    if (!this.minimal) {
      this.inspector.update(view);
      this.timeline.update(view, this.replaying);
      this.log.update(view);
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
    this.keysList.hidden = !this.state.keysOpen;
    // The story follows the preset, the estimator and the run's world and features.
    const storyKey = `${view.preset}|${view.settings.critic}|${view.world}|${view.features}`;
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
    this.animator.destroy();
    this.viewWatch?.disconnect();
    this.unbindKeys();
    this.settleWaiters('this simulation was removed');
    this.replayAnimator.destroy();
    this.replay = null;
    this.curve.destroy();
    this.grid.destroy();
    this.spread?.destroy();
    this.model.destroy();
    this.root.remove();
    this.listeners.clear();
  }
}

/** "the link" -> "The link". */
function sentence(text) {
  return text.charAt(0).toUpperCase() + text.slice(1);
}
