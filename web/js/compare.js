// The side-by-side view: two to four simulations, each a minimal widget with its own preset
// and its Critic, Baseline and Policy features, stepped in lockstep by one clock ("Step
// together", "Play together"; a panel's own Play button is that clock too, and shows it), on
// one overlaid return chart and one alignment chart (compare-chart.js), with a live readout
// of the largest difference between the panels' thetas (Theorem 2 made visible: the true
// gradient and a compatible critic stay at rounding level for thousands of steps). Thetas
// compare only between panels at one step whose thetas mean the same thing: the same number
// of parameters, and the same parameterization (a softmax policy's preferences for the
// policy-gradient estimators, action-value weights for the value-based learners).
//
// The panels stay in step: a new run in one panel (its preset, its features) starts every
// panel afresh at step 0, from its setup; Add panel replays the new panel to the others'
// step, or (when they are not at one step) restarts them all, and says which. A panel's
// setup is its preset and the rest of its link, written by the core's own link codec (the
// settings that depart from the preset, the steps and the changes timed during the run);
// the setups are the `compare` part of the page's permalink (the core's codec: `readSetups`, `link()`),
// which follows every change of a panel, and each is rebuilt through the same codec, which
// judges it as it judges any link, so the panels a link opens are those it was copied from,
// bit for bit. The legend and the exported image name each panel by what sets it apart
// (`panelLabels`). While the panels play the page's own simulation pauses (`onPlay`), and
// when the view is scrolled out of sight they stand still until it is back.

import { createAnimator } from './animation.js';
import { createOverlay } from './compare-chart.js';
import { h, setAttr, setText } from './dom.js';
import { imageOf } from './export-image.js';
import { count } from './format.js';
import { loadCore } from './model.js';
import { FRAME_MS } from './pacing.js';
import { SimulationWidget } from './widget.js';

export const MIN_PANELS = 2;
export const MAX_PANELS = 4;
/** Steps per second while playing together (pacing only). */
const TOGETHER_RATE = 30;
/** The most steps one frame takes while playing together (a tenth of a second's). */
const MOST_STEPS = Math.ceil(TOGETHER_RATE / 10);
/** The settings each panel shows (the knob table's names; one it lacks is left out). */
const PANEL_KNOBS = ['critic', 'baseline', 'features'];
/** The permalink key of the setups. */
export const LINK_KEY = 'compare';
/** Frame times kept for `stats()`. */
const STATS_KEEP = 600;
/**
 * Drawing a frame may take while playing together (ms): a step's drawing (each panel, then
 * the charts and the readout) is spread over frames, a part going into a frame only when its
 * last cost still fits (and at least one part a frame), so no frame holds all of it. Two
 * panels' grids and the charts in one frame took 3.8 ms at the median and 8-12 ms at p95 on
 * a busy 2-core machine; at 30 steps a second two frames hold a step's drawing.
 */
const DRAW_BUDGET_MS = 2.5;

/**
 * Load the core (once per page) and mount a compare view into `container`. `setups` (from
 * `readSetups`, with its `notices`) wins over `presets` (preset names); `onPlay()` runs when the panels start to
 * play, `onChange()` when the setups may have changed (the page rewrites its address).
 */
export async function mountCompare(container, { presets = ['true-gradient', 'compatible-critic'], setups = null, notices = [], onPlay = null, onChange = null } = {}) {
  const core = await loadCore();
  return new CompareView(container, core, { setups: setups ?? presets.map((preset) => ({ preset, knobs: [] })), notices, onPlay, onChange });
}

/** `x` for the difference readout: 0, 3.6e-15, 0.0123. */
export function diffText(x) {
  if (!Number.isFinite(x)) return '\u2014';
  if (x === 0) return '0';
  return x < 1e-3 ? x.toExponential(1).replace('-', '\u2212') : x.toPrecision(3);
}

/** A knob's value as link text: on/off for a switch, the number or choice as it is. */
function valueText(knob, v) {
  if (knob.kind === 'switch') return v ? 'on' : 'off';
  return String(v);
}

/**
 * The setup of a run in `view` (a snapshot): `{preset, knobs: [[key, text], ...]}`, its
 * preset and, by their link keys, the settings that depart from the preset's (all of them
 * that differ from the defaults for a run of its own is not a panel's: panels start from
 * presets). A world of its own has no name to write and is left out.
 */
export function setupOf(core, view) {
  const p = view.preset ? core.preset(view.preset) : null;
  const knobs = [];
  for (const knob of core.knobs) {
    const now = knob.live === false ? view[knob.name] : view.settings[knob.name];
    if (now === undefined || now === null) continue;
    const base = !p ? undefined : knob.live === false ? p[knob.name] : p.settings[knob.name];
    if (now === base) continue;
    if (knob.name === 'world' && typeof now === 'string' && now.startsWith('{')) continue;
    knobs.push([knob.key, valueText(knob, now)]);
  }
  return { preset: view.preset ?? '', knobs };
}

/**
 * A panel's link (the core's codec: `preset=reinforce&baseline=off&steps=40&changes=...`) as
 * a setup: its preset, and the rest of its parts in order as `[key, text]`; `steps=0` is left
 * out (a setup without steps starts at step 0).
 */
export function setupOfLink(query) {
  const decode = (x) => {
    try {
      return decodeURIComponent(x);
    } catch {
      return x;
    }
  };
  let preset = '';
  const knobs = [];
  for (const item of query.split('&').filter(Boolean)) {
    const at = item.indexOf('=');
    const k = decode(at < 0 ? item : item.slice(0, at));
    const v = at < 0 ? '' : decode(item.slice(at + 1));
    if (k === 'preset' && !preset) preset = v;
    else if (!(k === 'steps' && v === '0')) knobs.push([k, v]);
  }
  return { preset, knobs };
}

/** A knob's value in plain words for a label: "Value baseline off", "Step size 5", "Natural gradient". */
function knobWords(core, knob, v) {
  if (knob.name === 'world' && typeof v === 'string' && v.startsWith('{')) return 'a world of its own';
  if (knob.kind === 'switch') return `${knob.label} ${v ? 'on' : 'off'}`;
  // The estimator's own name says what it is; any other choice with its menu's name.
  if (knob.kind === 'choice') return knob.name === 'critic' ? core.choiceLabel(knob.name, v) : `${knob.label}: ${core.choiceLabel(knob.name, v)}`;
  return `${knob.label} ${v}`;
}

/**
 * Each panel's name by what sets it apart, from the panels' views (snapshots): `{labels,
 * common}`. When every panel runs one preset, a label is the settings that differ between
 * the panels ("Value baseline on" / "Value baseline off") and `common` names the preset (and
 * the settings all of them changed alike); otherwise a label is the panel's preset title, with
 * the settings that differ from the panels of the same preset and those the panel changed
 * from its preset. Panels set up alike say so ("same setup as panel 1").
 */
export function panelLabels(core, views) {
  const presets = views.map((v) => v.preset ?? '');
  const onePreset = new Set(presets).size === 1;
  const title = (i) => (presets[i] ? core.preset(presets[i])?.title : null) ?? 'A run of its own';
  const valueOf = (v, knob) => (knob.live === false ? v[knob.name] : v.settings?.[knob.name]);
  const baseOf = (i, knob) => {
    const p = presets[i] ? core.preset(presets[i]) : null;
    if (!p) return undefined;
    return knob.live === false ? p[knob.name] : p.settings[knob.name];
  };
  const parts = views.map(() => []);
  const common = [];
  for (const knob of core.knobs) {
    const vals = views.map((v) => valueOf(v, knob));
    if (vals.every((x) => x === undefined || x === null)) continue;
    views.forEach((_, i) => {
      if (vals[i] === undefined || vals[i] === null) return;
      const apart = vals.some((x, j) => presets[j] === presets[i] && x !== vals[i]);
      const departs = baseOf(i, knob) !== undefined && baseOf(i, knob) !== vals[i];
      if (apart || (!onePreset && departs)) parts[i].push(knobWords(core, knob, vals[i]));
    });
    if (onePreset && vals.every((x) => x === vals[0]) && baseOf(0, knob) !== undefined && baseOf(0, knob) !== vals[0]) common.push(knobWords(core, knob, vals[0]));
  }
  const labels = views.map((_, i) => [...(onePreset ? [] : [title(i)]), ...parts[i]].join(', ') || title(i));
  const named = labels.map((l, i) => {
    const twin = labels.findIndex((m, j) => j < i && m === l);
    return twin < 0 ? l : `${l} (same setup as panel ${twin + 1})`;
  });
  return { labels: named, common: onePreset ? [title(0), ...common].join(', ') : '' };
}

/**
 * The setups a query's `compare` part names (`search` with or without its `?`), read by the
 * core's codec (`pglab run --link L --panel N` replays panel N the same way), or null when it
 * has none. What is not well formed is named in `notices`; the core judges the values when
 * each panel's run is read.
 */
export async function readSetups(search) {
  const core = await loadCore();
  return core.readCompare(search);
}

export class CompareView {
  constructor(container, core, { setups, notices = [], onPlay = null, onChange = null }) {
    this.core = core;
    this.panels = [];
    this.playing = false;
    this.carry = 0;
    this.pending = 0;
    this.onPlay = onPlay;
    this.onChangeFn = onChange;
    this.restarting = false;
    this.frameTimes = [];
    /** The requestAnimationFrame stamp of the frame `frameTimes`'s last entry is for. */
    this.workFrame = -1;
    /** The drawing still owed for the last step taken while playing: `{key, draw}`, in order. */
    this.drawQueue = [];
    /** What each part of that drawing cost the last time (ms), by key (a panel's index, 'update'). */
    this.drawCost = new Map();
    /** The panels' views the readout and charts last showed (update() skips a repeat). */
    this.shownViews = [];
    /** Elements of the view in sight (the charts, the panels): none, and Play stands still. */
    this.seen = new Set();

    this.stepBtn = h('button', { type: 'button', class: 'pg-btn', onclick: () => this.stepTogether(1) }, 'Step together');
    this.playBtn = h('button', { type: 'button', class: 'pg-btn pg-primary', onclick: () => (this.playing ? this.pause() : this.play()) }, 'Play together');
    this.resetBtn = h('button', { type: 'button', class: 'pg-btn', onclick: () => this.resetAll() }, 'Reset all');
    this.addBtn = h('button', { type: 'button', class: 'pg-btn', onclick: () => this.addPanel() }, 'Add panel');
    this.imageBtn = h('button', { type: 'button', class: 'pg-btn', onclick: () => this.downloadImage() }, 'Download image');
    this.diff = h('output', { 'aria-label': 'Largest theta difference', 'aria-live': 'off' }, '\u2014');
    this.diffSub = h('span', { class: 'cmp-diff-sub' });
    this.diffBox = h('div', { class: 'cmp-diff' }, h('span', { class: 'cmp-diff-k', 'aria-hidden': 'true' }, 'Largest \u03b8 difference'), this.diff, this.diffSub);
    this.notice = h('p', { class: 'pg-notice cmp-notice', role: 'status', hidden: true });
    /** What Add panel did (replayed the new panel to the others' step, or restarted them all). */
    this.status = h('p', { class: 'cmp-status', role: 'status' });
    this.chart = createOverlay();
    this.grid = h('div', { class: 'cmp-panels' });
    this.root = h(
      'div',
      { class: 'cmp' },
      h('div', { class: 'cmp-bar', role: 'group', 'aria-label': 'Compare controls' }, this.stepBtn, this.playBtn, this.resetBtn, this.addBtn, this.imageBtn, this.diffBox),
      this.notice,
      this.status,
      this.chart.el,
      this.grid,
    );
    container.replaceChildren(this.root);
    this.animator = createAnimator((dt, now) => this.tick(dt, now));
    this.watch =
      typeof IntersectionObserver === 'function'
        ? new IntersectionObserver((entries) => {
            for (const e of entries) {
              if (e.isIntersecting) this.seen.add(e.target);
              else this.seen.delete(e.target);
            }
            this.root.dataset.offscreen = String(!this.inView);
            if (this.inView && this.playing) {
              this.carry = 0;
              this.animator.start();
            }
          })
        : null;
    this.watch?.observe(this.chart.el);
    this.setSetups(setups, notices);
  }

  /** True while some part of the view is on screen (always, without an observer). */
  get inView() {
    return !this.watch || this.seen.size > 0;
  }

  /** Replace every panel with one per preset key (2 to 4), all at step 0. */
  setPresets(keys) {
    this.setSetups(keys.map((preset) => ({ preset, knobs: [] })));
  }

  /**
   * Replace every panel with one per setup (2 to 4, more are dropped, fewer are made up with
   * presets not shown yet), all at step 0. What the core's codec could not use is shown.
   */
  setSetups(setups, notices = []) {
    this.pause();
    setText(this.status, '');
    for (const p of this.panels.splice(0)) this.drop(p);
    this.grid.replaceChildren();
    const told = [...notices];
    for (const st of setups.slice(0, MAX_PANELS)) told.push(...this.add(st).notices.map((n) => `panel ${this.panels.length}: ${n}`));
    while (this.panels.length < MIN_PANELS) this.add({ preset: this.nextPreset(), knobs: [] });
    setText(this.notice, told.length ? `Some of the side-by-side link was not used: ${told.join('; ')}.` : '');
    this.notice.hidden = told.length === 0;
    this.update();
    this.changed();
  }

  nextPreset() {
    const names = this.core.presets.map((p) => p.name);
    return names.find((n) => !this.panels.some((p) => p.widget.preset === n)) ?? names[0];
  }

  /** A panel for `setup`; `{panel, notices}` (a preset it could not show). */
  add(setup) {
    if (this.panels.length >= MAX_PANELS) return { panel: null, notices: [] };
    // Panels start from presets: a name the core does not know gives way to one not shown yet.
    const own = [];
    if (!this.core.preset(setup.preset)) {
      const instead = this.nextPreset();
      own.push(`${setup.preset ? `\u201c${setup.preset.slice(0, 40)}\u201d is not a preset` : 'no preset named'}, so it shows \u201c${this.core.preset(instead).title}\u201d`);
      setup = { ...setup, preset: instead };
    }
    const title = h('h3', null);
    const remove = h('button', { type: 'button', class: 'pg-btn', onclick: () => this.remove(panel) });
    const host = h('div');
    const el = h('section', { class: 'cmp-panel' }, h('div', { class: 'cmp-panel-head' }, h('span', { class: 'cmp-swatch', 'aria-hidden': 'true' }), title, remove), host);
    this.grid.append(el);
    const widget = new SimulationWidget(host, this.core, {
      controls: 'minimal',
      presetMenu: true,
      knobs: PANEL_KNOBS.filter((n) => this.core.knob(n)),
      // One clock for all: a panel's Play is Play together, and says so.
      transport: { playing: () => this.playing, play: () => this.play(), pause: () => this.pause() },
      pauseOffscreen: false,
      query: this.core.setupQuery(setup),
      preset: setup.preset,
      noticeLead: 'Some of this panel\u2019s setup was not used, so those settings keep their defaults',
    });
    // `setup`: what the panel was started from, its link while it replays there.
    const panel = { el, title, remove, widget, generation: widget.model.generation, setup };
    widget.onChange(() => this.panelChanged(panel));
    this.panels.push(panel);
    this.watch?.observe(el);
    this.update();
    this.changed();
    // What the codec did not use is the panel's own notice; a preset given up is said here.
    return { panel, notices: own };
  }

  /**
   * Add panel: a run of a preset not shown yet, beside the others at their step. At step 0 it
   * simply joins; when the panels are at one later step it is replayed there from its setup
   * (its link with those steps); when they are not at one step, every panel restarts at step
   * 0 with it. The status line says which.
   */
  addPanel() {
    if (this.panels.length >= MAX_PANELS) return;
    this.pause();
    const at = [...new Set(this.panels.map((p) => p.widget.stepCount))];
    const preset = this.nextPreset();
    const name = `\u201c${this.core.preset(preset)?.title ?? preset}\u201d`;
    const n = this.panels.length + 1;
    if (at.length === 1 && at[0] > 0) {
      this.add({ preset, knobs: [['steps', String(at[0])]] });
      setText(this.status, `Panel ${n} (${name}) was replayed from step 0 to step ${count(at[0])}, the other panels\u2019 step, so all are at one step.`);
    } else if (at.length > 1) {
      this.add({ preset, knobs: [] });
      this.restartAll();
      setText(this.status, `Panel ${n} (${name}) was added and, as the panels were at steps ${at.map(count).join(', ')}, every panel restarted at step 0.`);
    } else {
      this.add({ preset, knobs: [] });
      setText(this.status, `Panel ${n} (${name}) was added at step 0, with the others.`);
    }
  }

  remove(panel) {
    if (this.panels.length <= MIN_PANELS) return;
    const i = this.panels.indexOf(panel);
    if (i < 0) return;
    this.panels.splice(i, 1);
    this.drop(panel);
    this.update();
    this.changed();
  }

  drop(panel) {
    this.watch?.unobserve(panel.el);
    this.seen.delete(panel.el);
    panel.widget.destroy();
    panel.el.remove();
  }

  /**
   * A panel's run changed. A new run in it (a preset, its features: a new handle at step 0)
   * starts every other panel afresh too, so all stand at step 0 together.
   */
  panelChanged(panel) {
    if (!this.restarting && panel.widget.model.generation !== panel.generation) {
      panel.generation = panel.widget.model.generation;
      this.restartAll([panel]);
    }
    this.scheduleUpdate();
    // Any change (a setting, a step, a reset) is in the panel's link: the page rewrites its
    // address (throttled) from link().
    this.changed();
  }

  /** Every panel but those in `keep` afresh from its setup, at step 0. */
  restartAll(keep = []) {
    this.restarting = true;
    try {
      for (const p of this.panels) {
        if (keep.includes(p) || !p.widget.lastView) continue;
        p.setup = setupOf(this.core, p.widget.lastView);
        p.widget.restart(this.core.setupQuery(p.setup));
        p.generation = p.widget.model.generation;
      }
    } finally {
      this.restarting = false;
    }
    this.update();
    this.changed();
  }

  /**
   * The panels' setups, in order: each panel's own link (the core's), so the panels a setup
   * opens are these runs, bit for bit; while a panel replays to its setup, that setup.
   */
  setups() {
    return this.panels.map((p) => {
      const q = p.widget.replaying || !p.widget.lastView ? '' : p.widget.query();
      return q ? setupOfLink(q) : p.setup;
    });
  }

  /** The `compare=...` part of the page's permalink. */
  link() {
    return this.core.compareLink(this.setups());
  }

  /** Tell the page the setups may have changed (it rewrites its address). */
  changed() {
    this.onChangeFn?.();
  }

  /**
   * n steps on every panel (each on its frame budget: cheap steps are taken at once, dear
   * ones over frames), then one readout; a Promise of the panels' results (null when taken).
   */
  stepTogether(n) {
    const all = Promise.all(this.panels.map((p) => p.widget.advance(n)));
    this.scheduleUpdate();
    return all.then((results) => {
      this.scheduleUpdate();
      return results;
    });
  }

  /** True while a panel still has steps to take. */
  get stepping() {
    return this.panels.some((p) => p.widget.stepping);
  }

  /** True while a panel replays its setup (a link, or Add panel's catching up). */
  get replaying() {
    return this.panels.some((p) => p.widget.replaying);
  }

  /** Every panel afresh from its setup at step 0 (the setups stay as they are). */
  resetAll() {
    this.restartAll();
  }

  play() {
    if (this.playing) return;
    this.playing = true;
    this.carry = 0;
    this.animator.start();
    this.onPlay?.();
    this.showPlaying();
  }

  pause() {
    this.playing = false;
    this.animator.pause();
    // What the last step still owes is drawn now: paused panels show the step they are at.
    while (this.drawQueue.length) this.drawQueue.shift().draw();
    this.showPlaying();
  }

  /** The shared play state on the bar's button and every panel's own. */
  showPlaying() {
    setText(this.playBtn, this.playing ? 'Pause together' : 'Play together');
    setAttr(this.playBtn, 'data-playing', this.playing);
    for (const p of this.panels) p.widget.render();
  }

  tick(dt, now) {
    if (!this.playing) return false;
    // Out of sight: stand still (the observer starts the clock again).
    if (!this.inView) {
      this.carry = 0;
      return false;
    }
    const t0 = performance.now();
    this.carry += (TOGETHER_RATE * dt) / 1000;
    // Lockstep, on screen too: no new steps while a panel is still taking the last ones or
    // the last step is still being drawn.
    if (this.drawQueue.length) {
      // The steps the clock owes meanwhile wait (a tenth of a second's at most), and are
      // taken together next: the rate holds however the drawing is spread.
      this.carry = Math.min(this.carry, MOST_STEPS);
      this.drawSome(t0);
      this.noteWork(now, performance.now() - t0);
      return this.playing;
    }
    if (this.stepping || this.replaying) {
      this.carry = Math.min(this.carry, 1);
      return this.playing;
    }
    const n = Math.min(Math.floor(this.carry), MOST_STEPS);
    this.carry = Math.min(this.carry - n, 1);
    if (n > 0) {
      // Every panel's steps now; their drawing, then the charts and the readout, from this
      // frame on, within the budget (a panel's own slow steps draw it when they are done).
      for (const p of this.panels) p.widget.stepOnly(n);
      if (this.pending) cancelAnimationFrame(this.pending);
      this.pending = 0;
      this.drawQueue = [...this.panels.map((p, i) => ({ key: i, draw: () => this.panels.includes(p) && p.widget.render() })), { key: 'update', draw: () => this.update() }];
      this.drawSome(t0);
      this.noteWork(now, performance.now() - t0);
    }
    return this.playing;
  }

  /**
   * Draw owed parts while the next one's last cost fits in the frame's budget (from `t0`):
   * at least one part a frame.
   */
  drawSome(t0) {
    do {
      const part = this.drawQueue.shift();
      const t = performance.now();
      part.draw();
      this.drawCost.set(part.key, performance.now() - t);
    } while (this.drawQueue.length && performance.now() - t0 + (this.drawCost.get(this.drawQueue[0].key) ?? 0) <= DRAW_BUDGET_MS);
  }

  /** Count `ms` of the view's work in the frame stamped `now` (one entry a frame). */
  noteWork(now, ms) {
    if (now === this.workFrame) {
      this.frameTimes[this.frameTimes.length - 1] += ms;
      return;
    }
    this.workFrame = now;
    this.frameTimes.push(ms);
    if (this.frameTimes.length > STATS_KEEP) this.frameTimes.shift();
  }

  /**
   * The work of each frame that did any while playing together (ms, newest last): the
   * panels' steps, their drawing, the readout and the charts, whichever fell in that frame
   * (the browser's own style and layout work after it is not in it).
   */
  stats() {
    return { frameMs: this.frameTimes.slice(), budgetMs: FRAME_MS };
  }

  scheduleUpdate() {
    // While a step is being drawn its last part is the update: never a chart half drawn.
    if (this.pending || this.drawQueue.length) return;
    this.pending = requestAnimationFrame((now) => {
      this.pending = 0;
      // The panels show what the readout and charts already show (a step whose drawing
      // ended with its update): nothing to redo.
      if (this.shownViews.length === this.panels.length && this.panels.every((p, i) => p.widget.lastView === this.shownViews[i])) return;
      const t0 = performance.now();
      this.update();
      if (this.playing) this.noteWork(now, performance.now() - t0);
    });
  }

  /**
   * What a panel's theta is (`parameterizationOf`): the core groups the Critic menu's choices
   * into the policy-gradient estimators (theta: a softmax policy's preferences theta . phi(s,
   * a)) and the value-based learners (theta: action-value weights w . phi(s, a), acted on
   * epsilon-greedily), and theta's length K is the features'.
   */
  parameterizationOf(p) {
    const critic = p.widget.lastView?.settings?.critic;
    const group = this.core.knob('critic')?.choices.find((c) => c.value === critic)?.group ?? '';
    return { group, learner: /value-based/i.test(group), size: p.widget.model.theta().length };
  }

  /**
   * The readout: max_{i<j} max_k |theta_i[k] - theta_j[k]| over the pairs of panels whose
   * thetas mean the same thing (the same parameterization and number of parameters K: a
   * theta of 100 entries is no measure of one of 40, nor action values of policy preferences),
   * when every panel is at the same step count (all presets, and every reset, start from
   * theta = 0); otherwise "not comparable", and why.
   */
  comparison() {
    const steps = this.panels.map((p) => p.widget.stepCount);
    if (new Set(steps).size > 1) return { comparable: false, why: `the panels are at steps ${steps.join(', ')}` };
    const kinds = this.panels.map((p) => this.parameterizationOf(p));
    const thetas = this.panels.map((p) => p.widget.model.theta());
    const alike = (i, j) => kinds[i].learner === kinds[j].learner && kinds[i].size === kinds[j].size;
    let best = 0;
    let pair = null;
    for (let i = 0; i < this.panels.length; i++) {
      for (let j = i + 1; j < this.panels.length; j++) {
        if (!alike(i, j)) continue;
        const d = this.panels[i].widget.model.maxThetaDiff(this.panels[j].widget.model);
        if (d === null) continue;
        if (pair === null || d > best) {
          best = d;
          pair = [i + 1, j + 1];
        }
      }
    }
    if (pair === null) {
      const learners = kinds.map((k, i) => (k.learner ? i + 1 : 0)).filter(Boolean);
      if (learners.length && learners.length < kinds.length) {
        const which = learners.length === 1 ? `panel ${learners[0]}\u2019s are` : `panels ${learners.join(', ')}\u2019 are`;
        return { comparable: false, why: `${which} action-value weights of a value-based learner, the others\u2019 a policy\u2019s preferences` };
      }
      return { comparable: false, why: `the panels have ${kinds.map((k) => k.size).join(', ')} parameters` };
    }
    // Panels left out of every pair: their thetas are another kind.
    const apart = kinds.map((_, i) => i).filter((i) => !kinds.some((_, j) => j !== i && alike(i, j)));
    // The scale of theta over the panels compared, so a difference can be read against it.
    let scale = 0;
    thetas.forEach((t, i) => {
      if (apart.includes(i)) return;
      for (const x of t) scale = Math.max(scale, Math.abs(x));
    });
    return { comparable: true, steps, value: best, pair, scale, apart: apart.map((i) => i + 1) };
  }

  update() {
    const n = this.panels.length;
    this.shownViews = this.panels.map((p) => p.widget.lastView);
    const series = [];
    const shown = this.panels.filter((p) => p.widget.lastView);
    const { labels, common } = panelLabels(this.core, shown.map((p) => p.widget.lastView));
    this.chart.setCommon(common);
    this.panels.forEach((p, i) => {
      const at = shown.indexOf(p);
      const title = this.core.preset(p.widget.preset)?.title ?? 'a run of its own';
      const t = at < 0 ? title : common ? `${common}: ${labels[at]}` : labels[at];
      setText(p.title, `Panel ${i + 1}`);
      setAttr(p.el, 'aria-label', `Panel ${i + 1}: ${t}`);
      setAttr(p.el, 'data-panel', i + 1);
      p.el.className = `cmp-panel cmp-c${i + 1}`;
      setText(p.remove, 'Remove');
      setAttr(p.remove, 'aria-label', `Remove panel ${i + 1}`);
      p.remove.disabled = n <= MIN_PANELS;
      const v = p.widget.lastView;
      if (v) series.push(seriesOf(v, i + 1, labels[at]));
    });
    this.chart.update(series);
    this.addBtn.disabled = n >= MAX_PANELS;
    setText(this.playBtn, this.playing ? 'Pause together' : 'Play together');
    setAttr(this.playBtn, 'data-playing', this.playing);
    const c = this.comparison();
    if (c.comparable) {
      setText(this.diff, diffText(c.value));
      setAttr(this.diff, 'data-value', String(c.value));
      setAttr(this.diffBox, 'data-state', 'comparable');
      const left = c.apart.length ? `; panel${c.apart.length > 1 ? 's' : ''} ${c.apart.join(', ')} left out (another kind of \u03b8)` : '';
      setText(this.diffSub, `panels ${c.pair[0]} and ${c.pair[1]} at step ${c.steps[0]}; largest |\u03b8| ${c.scale === 0 ? '0' : c.scale.toPrecision(3)}${left}`);
    } else {
      setText(this.diff, 'not comparable');
      setAttr(this.diff, 'data-value', '');
      setAttr(this.diffBox, 'data-state', 'apart');
      setText(this.diffSub, c.why);
    }
  }

  /**
   * Save a PNG of the two charts at 2x, its caption the panels' common setup and step, and
   * under it the legend: each panel's colour and its name by what sets it apart.
   */
  async downloadImage() {
    const cs = getComputedStyle(this.root);
    const steps = [...new Set(this.panels.map((p) => p.widget.stepCount))];
    const common = this.chart.common();
    const caption = `pglab \u00b7 side by side${common ? ` \u00b7 ${common}` : ''} \u00b7 step ${steps.map(count).join(', ')}`;
    try {
      const png = await imageOf([this.chart.svgs()], {
        caption,
        legend: this.chart.legendRows(),
        background: cs.getPropertyValue('--panel').trim() || '#fff',
        ink: cs.getPropertyValue('--ink').trim() || '#000',
        font: cs.getPropertyValue('--sans').trim() || 'sans-serif',
      });
      this.lastImage = { caption, legend: this.chart.legendRows(), bytes: png.size };
      const url = URL.createObjectURL(png);
      const a = h('a', { href: url, download: `pglab-side-by-side-step-${steps[0] ?? 0}.png` });
      document.body.append(a);
      a.click();
      a.remove();
      setTimeout(() => URL.revokeObjectURL(url), 10_000);
    } catch (e) {
      setText(this.status, `Download image: ${e instanceof Error ? e.message : e}`);
    }
  }

  destroy() {
    this.pause();
    this.watch?.disconnect();
    if (this.pending) cancelAnimationFrame(this.pending);
    for (const p of this.panels.splice(0)) p.widget.destroy();
    this.chart.destroy();
    this.root.remove();
  }
}

/**
 * A panel's series for the charts: the run's kept steps with J and the alignment there, and
 * its current state as the newest point (J after the last step; no step from it yet), as the
 * panel's own curve draws them. While its timeline shows an earlier step, still the whole run.
 */
function seriesOf(view, panel, label) {
  const hist = view.history;
  const steps = [];
  const returns = [];
  const alignments = [];
  for (let i = 0; i < hist.steps.length; i++) {
    if (!Number.isFinite(hist.returns[i])) continue;
    steps.push(hist.steps[i]);
    returns.push(hist.returns[i]);
    alignments.push(typeof hist.alignments[i] === 'number' ? hist.alignments[i] : null);
  }
  const past = view.viewing !== null && view.viewing !== undefined;
  const end = past ? view.runStep : view.step;
  const endRet = past ? view.runRet : view.ret;
  // At step 0 the start is the one point (the chart shows where each run begins).
  if ((end > 0 || !steps.length) && (!steps.length || steps[steps.length - 1] < end) && Number.isFinite(endRet)) {
    steps.push(end);
    returns.push(endRet);
    alignments.push(null);
  }
  return { panel, label, steps, returns, alignments, optimal: view.optimal };
}
