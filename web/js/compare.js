// The side-by-side view: two to four simulations, each a minimal widget with its own preset
// and transport, plus shared "Step together" / "Play together" controls and a live readout
// of the largest difference between the panels' thetas (Theorem 2 made visible: the true
// gradient and a compatible critic stay at rounding level for thousands of steps). Thetas
// compare only when the panels are at one step and have the same number of parameters.

import { createAnimator } from './animation.js';
import { h, setAttr, setText } from './dom.js';
import { loadCore } from './model.js';
import { SimulationWidget } from './widget.js';

export const MIN_PANELS = 2;
export const MAX_PANELS = 4;
/** Steps per second while playing together (pacing only). */
const TOGETHER_RATE = 30;

/** Load the core (once per page) and mount a compare view into `container`. */
export async function mountCompare(container, { presets = ['true-gradient', 'compatible-critic'] } = {}) {
  const core = await loadCore();
  return new CompareView(container, core, presets);
}

/** `x` for the difference readout: 0, 3.6e-15, 0.0123. */
export function diffText(x) {
  if (!Number.isFinite(x)) return '\u2014';
  if (x === 0) return '0';
  return x < 1e-3 ? x.toExponential(1).replace('-', '\u2212') : x.toPrecision(3);
}

export class CompareView {
  constructor(container, core, presets) {
    this.core = core;
    this.panels = [];
    this.playing = false;
    this.carry = 0;
    this.pendingDiff = 0;

    this.stepBtn = h('button', { type: 'button', class: 'pg-btn', onclick: () => this.stepTogether(1) }, 'Step together');
    this.playBtn = h('button', { type: 'button', class: 'pg-btn pg-primary', onclick: () => (this.playing ? this.pause() : this.play()) }, 'Play together');
    this.resetBtn = h('button', { type: 'button', class: 'pg-btn', onclick: () => this.resetAll() }, 'Reset all');
    this.addBtn = h('button', { type: 'button', class: 'pg-btn', onclick: () => this.add(this.nextPreset()) }, 'Add panel');
    this.diff = h('output', { 'aria-label': 'Largest theta difference', 'aria-live': 'off' }, '\u2014');
    this.diffSub = h('span', { class: 'cmp-diff-sub' });
    this.diffBox = h('div', { class: 'cmp-diff' }, h('span', { class: 'cmp-diff-k', 'aria-hidden': 'true' }, 'Largest \u03b8 difference'), this.diff, this.diffSub);
    this.grid = h('div', { class: 'cmp-panels' });
    this.root = h(
      'div',
      { class: 'cmp' },
      h('div', { class: 'cmp-bar', role: 'group', 'aria-label': 'Compare controls' }, this.stepBtn, this.playBtn, this.resetBtn, this.addBtn, this.diffBox),
      this.grid,
    );
    container.replaceChildren(this.root);
    this.animator = createAnimator((dt) => this.tick(dt));
    this.setPresets(presets);
  }

  /** Replace every panel with one per preset key (2 to 4), all at step 0. */
  setPresets(keys) {
    this.pause();
    for (const p of this.panels.splice(0)) p.widget.destroy();
    this.grid.replaceChildren();
    for (const k of keys.slice(0, MAX_PANELS)) this.add(k);
    while (this.panels.length < MIN_PANELS) this.add(this.nextPreset());
    this.update();
  }

  nextPreset() {
    const names = this.core.presets.map((p) => p.name);
    return names.find((n) => !this.panels.some((p) => p.widget.preset === n)) ?? names[0];
  }

  add(preset) {
    if (this.panels.length >= MAX_PANELS) return;
    const title = h('h3', null);
    const remove = h('button', { type: 'button', class: 'pg-btn', onclick: () => this.remove(panel) });
    const host = h('div');
    const el = h('section', { class: 'cmp-panel' }, h('div', { class: 'cmp-panel-head' }, title, remove), host);
    this.grid.append(el);
    const widget = new SimulationWidget(host, this.core, { preset, controls: 'minimal', presetMenu: true });
    const panel = { el, title, remove, widget };
    widget.onChange(() => this.scheduleUpdate());
    this.panels.push(panel);
    this.update();
    return panel;
  }

  remove(panel) {
    if (this.panels.length <= MIN_PANELS) return;
    const i = this.panels.indexOf(panel);
    if (i < 0) return;
    this.panels.splice(i, 1);
    panel.widget.destroy();
    panel.el.remove();
    this.update();
  }

  /**
   * n steps on every panel (each on its frame budget: cheap steps are taken at once, dear
   * ones over frames), then one readout; a Promise of the panels' results (null when taken).
   */
  stepTogether(n) {
    const all = Promise.all(this.panels.map((p) => p.widget.advance(n)));
    this.update();
    return all.then((results) => {
      this.update();
      return results;
    });
  }

  /** True while a panel still has steps to take. */
  get stepping() {
    return this.panels.some((p) => p.widget.stepping);
  }

  resetAll() {
    for (const p of this.panels) p.widget.dispatch({ type: 'reset' });
    this.update();
  }

  play() {
    // The panels' own loops stop, so one clock steps them all in lockstep.
    for (const p of this.panels) if (p.widget.state.playing) p.widget.pause();
    this.playing = true;
    this.carry = 0;
    this.animator.start();
    this.update();
  }

  pause() {
    this.playing = false;
    this.animator.pause();
    this.update();
  }

  tick(dt) {
    if (!this.playing) return false;
    this.carry += (TOGETHER_RATE * dt) / 1000;
    // Lockstep: no new steps while a panel is still taking the last ones.
    if (this.stepping) {
      this.carry = Math.min(this.carry, 1);
      return this.playing;
    }
    const n = Math.min(Math.floor(this.carry), Math.ceil(TOGETHER_RATE / 10));
    this.carry = Math.min(this.carry - n, 1);
    if (n > 0) this.stepTogether(n);
    return this.playing;
  }

  scheduleUpdate() {
    if (this.pendingDiff) return;
    this.pendingDiff = requestAnimationFrame(() => {
      this.pendingDiff = 0;
      this.update();
    });
  }

  /**
   * The readout: max |theta_i - theta_j| over all pairs, when every panel is at the same step
   * count (all presets, and every reset, start from theta = 0) and has the same number of
   * parameters K (a theta of 100 entries is no measure of one of 40); otherwise "not comparable".
   */
  comparison() {
    const steps = this.panels.map((p) => p.widget.stepCount);
    if (new Set(steps).size > 1) return { comparable: false, why: `the panels are at steps ${steps.join(', ')}` };
    const thetas = this.panels.map((p) => p.widget.model.theta());
    const sizes = thetas.map((t) => t.length);
    if (new Set(sizes).size > 1) return { comparable: false, why: `the panels have ${sizes.join(', ')} parameters` };
    let best = 0;
    let pair = null;
    for (let i = 0; i < this.panels.length; i++) {
      for (let j = i + 1; j < this.panels.length; j++) {
        const d = this.panels[i].widget.model.maxThetaDiff(this.panels[j].widget.model);
        if (d === null) continue;
        if (pair === null || d > best) {
          best = d;
          pair = [i + 1, j + 1];
        }
      }
    }
    // The scale of theta, so a difference can be read against it.
    let scale = 0;
    for (const t of thetas) for (const x of t) scale = Math.max(scale, Math.abs(x));
    return { comparable: true, steps, value: best, pair, scale };
  }

  update() {
    const n = this.panels.length;
    this.panels.forEach((p, i) => {
      const t = this.core.preset(p.widget.preset)?.title ?? 'a run of its own';
      setText(p.title, `Panel ${i + 1}`);
      setAttr(p.el, 'aria-label', `Panel ${i + 1}: ${t}`);
      setText(p.remove, 'Remove');
      setAttr(p.remove, 'aria-label', `Remove panel ${i + 1}`);
      p.remove.disabled = n <= MIN_PANELS;
    });
    this.addBtn.disabled = n >= MAX_PANELS;
    setText(this.playBtn, this.playing ? 'Pause together' : 'Play together');
    setAttr(this.playBtn, 'data-playing', this.playing);
    const c = this.comparison();
    if (c.comparable) {
      setText(this.diff, diffText(c.value));
      setAttr(this.diff, 'data-value', String(c.value));
      setAttr(this.diffBox, 'data-state', 'comparable');
      setText(this.diffSub, c.pair ? `panels ${c.pair[0]} and ${c.pair[1]} at step ${c.steps[0]}; largest |\u03b8| ${c.scale === 0 ? "0" : c.scale.toPrecision(3)}` : '');
    } else {
      setText(this.diff, 'not comparable');
      setAttr(this.diff, 'data-value', '');
      setAttr(this.diffBox, 'data-state', 'apart');
      setText(this.diffSub, c.why);
    }
  }

  destroy() {
    this.pause();
    if (this.pendingDiff) cancelAnimationFrame(this.pendingDiff);
    for (const p of this.panels.splice(0)) p.widget.destroy();
    this.root.remove();
  }
}
