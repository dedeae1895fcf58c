// The controls, built from the core's knob table (STYLE 14): each knob's label, choices,
// range, slider, help and when it matters (`when`: the knob counts only while another knob
// has one of some values; otherwise its control is disabled, with the reason in the table's
// words in its tooltip and description) come from `core.knobs`, so a knob is added in one
// place.
//
// The full widget lays them out as an instrument (issue 22): one compact bar holds the knobs
// that matter (Play, Step, Reset, Preset, World, the estimator, Value baseline, Policy
// features, Step size) above the picture, and the rest (critic features, episodes and their
// length, the schedule, epsilon, the score's discount, the seed, the speed) wait one click away
// in "More settings", a panel that opens over the instruments without moving them. Each
// control's help is a tooltip (tip.js) shown on hover and keyboard focus, not a paragraph. The controls say what is true: the preset's name gains "(modified)" once a setting
// differs from it, New sample shows only where episodes are sampled, and a slider sends its
// value once per drag or key-repeat (on release), so one gesture is one change of the run. Each control reports an intent through `send(action)`;
// `update(view, page)` keeps them in step with the core's snapshot (the settings) and the
// page state (state.js: playing, speed, a replay running, the step under way, why Play is
// paced, the link copied): while a replay runs they are all disabled. Accessible
// names are the table's labels plus Preset, Play/Pause, Step, Reset, New sample and Speed.

import { h, setAttr, setText, uniqueId } from '../dom.js';
import { count, valueText } from '../format.js';
import { SPEEDS } from '../state.js';
import { attachTip } from './tip.js';

/** The knobs in the bar, in its order: the ones a student turns while the run goes on. */
const IN_BAR = ['world', 'critic', 'baseline', 'features', 'alpha'];
/**
 * "More settings", in panel order: knob names, an inner list being one box of knobs that
 * matter together. Knobs of the table in neither list follow at the end; `seed` is shown as
 * text with New sample (which changes it), `speed` is the page's own control.
 */
const IN_PANEL = ['critic_features', ['episodes', 'horizon'], 'discount_score', 'epsilon', 'schedule', 'tau', 'seed', 'speed'];
/** Shown as text (New sample changes it), not as a control. */
const SEED = 'seed';
/** Ids for the parameter counts (one per simulation on the page). */
let paramsCount = 0;
/** The article's glossary entry for a knob, where it has one (`#term-...`). */
const GLOSSARY = {
  critic: ['compatible', 'compatible critic'],
  critic_features: ['compatible', 'compatible critic'],
  baseline: ['baseline', 'baseline'],
  features: ['score', 'score'],
};
/** The transport's tooltips (the buttons' names say what they are; these say what they do). */
const TRANSPORT_HELP = {
  play: 'Take steps one after another at the chosen speed (Space). Pause stops where the run is.',
  step: 'Take one step of gradient ascent: estimate the gradient, move θ by the step size (→).',
  reset: 'Put θ back to 0, the uniform random policy, keeping every setting (R).',
  preset: 'A ready-made run from the paper’s story: a world, features, an estimator and a step size.',
  more: 'The settings a run rarely needs: the critic’s features, the episodes sampled, the schedule, exploration, the seed and the speed.',
};

/** Positions per decade of a logarithmic slider. */
const LOG_STEPS = 50;

export function speedText(index) {
  const v = SPEEDS[index - 1];
  return v === Infinity ? 'full speed' : `${v} step${v === 1 ? '' : 's'}/s`;
}

/** A logarithmic slider's scale: positions 0..n to values lo..hi, to 3 significant digits. */
function logScale(lo, hi) {
  const a = Math.log10(lo);
  const b = Math.log10(hi);
  const n = Math.round(LOG_STEPS * (b - a));
  return {
    n,
    value: (pos) => Number((10 ** (a + ((b - a) * pos) / n)).toPrecision(3)),
    pos: (v) => Math.max(0, Math.min(n, Math.round(((Math.log10(v) - a) / (b - a)) * n))),
  };
}

/** A seed for the toolbar: up to 6 digits whole, longer ones as their first 4 and an ellipsis. */
export function shortSeed(text) {
  return text.length > 6 ? `${text.slice(0, 4)}\u2026` : text;
}

/** Does the run in `view` depart from preset `p` (its world, features or any setting)? */
export function departs(p, view) {
  if ((view.world ?? '') !== p.world || view.features !== p.features) return true;
  return Object.keys(p.settings).some((k) => p.settings[k] !== view.settings[k]);
}

/** A menu's options, in `<optgroup>`s where the core groups its choices (the critic's
 * estimators apart from the value-based learners). */
function choiceOptions(choices) {
  // A choice's note (what each built-in world is for) is its tooltip.
  const option = (c) => h('option', { value: c.value, title: c.note ?? null }, c.label);
  if (!choices.some((c) => c.group)) return choices.map(option);
  const groups = [];
  for (const c of choices) {
    if (!groups.length || groups[groups.length - 1].label !== c.group) groups.push({ label: c.group, items: [] });
    groups[groups.length - 1].items.push(c);
  }
  return groups.map((g) => h('optgroup', { label: g.label }, g.items.map(option)));
}

/**
 * One knob's control: `{ el, wrap, set(value), tip }`, sending `{type: 'set', name, value}`.
 * Its help is the tooltip `tip` (its text the control's description).
 */
function knobControl(knob, send, { placeholder, glossary } = {}) {
  const id = uniqueId('pg-f');
  const emit = (value) => send({ type: 'set', name: knob.name, value });
  let control;
  let set;
  let body;
  if (knob.kind === 'choice') {
    control = h(
      'select',
      { class: 'pg-select', id, onchange: () => emit(control.value) },
      placeholder ? h('option', { value: '', disabled: true, hidden: true }, placeholder) : null,
      choiceOptions(knob.choices),
    );
    set = (v) => {
      const want = typeof v === 'string' && knob.choices.some((c) => c.value === v) ? v : '';
      if (control.value !== want) control.value = want;
    };
    body = [h('label', { for: id }, knob.label), control];
  } else if (knob.kind === 'switch') {
    control = h('input', { type: 'checkbox', id, onchange: () => emit(control.checked) });
    set = (v) => {
      if (control.checked !== Boolean(v)) control.checked = Boolean(v);
    };
    body = [h('label', { class: 'pg-check', for: id }, control, h('span', null, knob.label))];
  } else if (knob.slider) {
    const [lo, hi, step] = knob.slider;
    const log = step === 0 ? logScale(lo, hi) : null;
    const out = h('span', { class: 'pg-val', 'aria-hidden': 'true' });
    const valueAt = () => (log ? log.value(Number(control.value)) : Number(control.value));
    // A drag or a held key moves the thumb at once (`input`) and sends the value it ends on
    // once: on release for the pointer (`change`), on keyup for keys (Chrome fires `change` at
    // every repeated keydown), or when the slider loses focus. Until then the run's own value
    // does not move the thumb back.
    let pending = null;
    let keying = false;
    const show = (v) => {
      setText(out, valueText(v));
      setAttr(control, 'aria-valuetext', valueText(v));
    };
    const commit = () => {
      if (pending === null) return;
      const v = pending;
      pending = null;
      emit(v);
    };
    control = h('input', {
      type: 'range',
      id,
      min: log ? 0 : lo,
      max: log ? log.n : hi,
      step: log ? 1 : step,
      oninput: () => {
        pending = valueAt();
        show(pending);
      },
      onchange: () => {
        if (!keying) commit();
      },
      onkeydown: () => {
        keying = true;
      },
      onkeyup: () => {
        keying = false;
        commit();
      },
      onblur: () => {
        keying = false;
        commit();
      },
    });
    set = (v) => {
      if (typeof v !== 'number' || pending !== null) return;
      if (valueAt() !== v) control.value = String(log ? log.pos(v) : v);
      show(v);
      control.dataset.value = String(v);
    };
    body = [h('label', { for: id }, knob.label), h('div', { class: 'pg-range' }, control, out)];
  } else {
    control = h('input', {
      type: 'number',
      class: 'pg-number',
      id,
      min: knob.min ?? undefined,
      max: knob.max ?? undefined,
      step: knob.whole ? 1 : 'any',
      inputmode: knob.whole ? 'numeric' : 'decimal',
      onchange: () => emit(control.value.trim() === '' ? Number.NaN : Number(control.value)),
    });
    set = (v) => {
      if (typeof v === 'number' && control.getRootNode().activeElement !== control && Number(control.value) !== v) control.value = String(v);
    };
    body = [h('label', { for: id }, knob.label), control];
  }
  const wrap = h('div', { class: 'pg-field', 'data-knob': knob.name }, body);
  const tip = attachTip(wrap, { text: knob.help, glossary: glossaryLink(glossary, knob.name), describe: [control] });
  return { knob, el: control, wrap, set, tip };
}

/** The glossary link of knob `name` on a page whose glossary is at `base` (null: none). */
function glossaryLink(base, name) {
  if (base === null || base === undefined) return null;
  const entry = GLOSSARY[name];
  return entry ? { href: `${base}#term-${entry[0]}`, term: entry[1] } : { href: `${base}#glossary`, term: 'every term' };
}

/** A labelled field of the page's own (Preset, Speed): its control, label and tooltip. */
function pageField(cls, label, control, help, extra = null) {
  const wrap = h('div', { class: `pg-field ${cls}` }, h('label', { for: control.id }, label), extra ?? control);
  attachTip(wrap, { text: help, describe: [control] });
  return wrap;
}

/**
 * `knobs`: with `minimal`, the few settings to show anyway (knob names, e.g. the compare
 * panels' critic, baseline and features, an embed's critic), each a control of its own in a
 * compact box; without `minimal` every knob is shown (the bar's and the panel's) and `knobs`
 * is not read. `glossary`: where the page's glossary is (an address the `#term-...` entries
 * follow; null: the tips link to none).
 *
 * Returns `{bar, settings, tools, update(view, page), offerDownload()}`: `bar` the toolbar,
 * `settings` the panel of the rest (full) or the few settings' box (minimal), `tools` the
 * share and export buttons (null without `copyLink` and for a minimal widget).
 */
export function createControls({ core, send, minimal = false, presetMenu = !minimal, copyLink = false, knobs: few = [], glossary = null }) {
  const presetId = uniqueId('pg-f');
  const preset = h(
    'select',
    { class: 'pg-select', id: presetId, onchange: () => send({ type: 'preset', value: preset.value }) },
    h('option', { value: '', disabled: true, hidden: true }, 'A run of its own'),
    core.presets.map((p) => h('option', { value: p.name }, p.title)),
  );
  const play = h('button', { type: 'button', class: 'pg-btn pg-primary pg-play', onclick: () => send({ type: 'toggle' }) }, 'Play');
  const step = h('button', { type: 'button', class: 'pg-btn', onclick: () => send({ type: 'step' }) }, 'Step');
  const reset = h('button', { type: 'button', class: 'pg-btn', onclick: () => send({ type: 'reset' }) }, 'Reset');
  const sample = h('button', { type: 'button', class: 'pg-btn pg-sample', onclick: () => send({ type: 'newSample' }) }, 'New sample');
  const transport = h('div', { class: 'pg-transport' }, play, step, reset);
  for (const [b, help] of [[play, TRANSPORT_HELP.play], [step, TRANSPORT_HELP.step], [reset, TRANSPORT_HELP.reset]]) {
    const spot = h('span', { class: 'pg-tip-spot' });
    b.replaceWith(spot);
    spot.append(b);
    attachTip(spot, { text: help, describe: [b] });
  }
  // The seed in short (a new sample's is ten digits); its full value in the abbreviation's title.
  const seed = h('abbr', { class: 'pg-seed' });
  const copied = h('span', { class: 'pg-copied', role: 'status', 'aria-live': 'polite' });
  const copy = copyLink ? h('button', { type: 'button', class: 'pg-btn pg-copy', title: 'Copy this page\u2019s address: it replays this run, step for step, for anyone who opens it.', onclick: () => send({ type: 'copyLink' }) }, 'Copy link') : null;
  // A run whose link is too long to share goes to a file instead (`pglab run --recipe FILE`
  // replays it too), and a file opens here again through the same budgeted replay.
  const download = copyLink ? h('button', { type: 'button', class: 'pg-btn pg-download', title: 'Save the run as a file (its settings, changes and steps): Open run, or pglab run --recipe, replays it bit for bit.', onclick: () => send({ type: 'downloadRun' }) }, 'Download run') : null;
  // The exports: every step as CSV (the core replays the run), the run file, a 2x picture.
  const saves = copyLink
    ? h(
        'details',
        { class: 'pg-saves' },
        h('summary', { class: 'pg-btn' }, 'Download'),
        h(
          'span',
          { class: 'pg-saves-list' },
          h('button', { type: 'button', class: 'pg-btn pg-csv', title: 'Every step of the run as a CSV row: step, return J, alignment, |g*|, estimator, critic error, step size.', onclick: () => send({ type: 'downloadCsv' }) }, 'Download CSV'),
          download,
          h('button', { type: 'button', class: 'pg-btn pg-image', title: 'A PNG of the grid, the readouts and the curve, captioned with the run.', onclick: () => send({ type: 'downloadImage' }) }, 'Download image'),
        ),
      )
    : null;
  const file = copyLink
    ? h('input', {
        type: 'file',
        class: 'pg-file',
        accept: '.json,application/json',
        hidden: true,
        onchange: () => {
          const f = file.files?.[0];
          file.value = '';
          if (f) send({ type: 'openRun', value: f });
        },
      })
    : null;
  const open = copyLink ? h('button', { type: 'button', class: 'pg-btn pg-open', title: 'Load a run file saved with Download run, and replay it.', onclick: () => file.click() }, 'Open run') : null;
  const keys = minimal ? null : h('button', { type: 'button', class: 'pg-btn pg-keys-btn', 'aria-label': 'Keyboard shortcuts', title: 'Keyboard shortcuts (?)', onclick: () => send({ type: 'keys' }) }, '?');
  // Why Play takes fewer steps than asked (a step that costs more than a frame).
  const pace = h('span', { class: 'pg-pace', role: 'status' });
  // A step spread over frames: how far its episodes are, and a way to drop it. Not a live
  // region (it changes every frame); the Step button's aria-busy says a step is under way.
  const stepText = h('span', { class: 'pg-step-text' });
  const stepBar = h('progress', { class: 'pg-step-bar', max: 1, value: 0, 'aria-label': 'Step progress' });
  const stepCancel = h('button', { type: 'button', class: 'pg-btn pg-step-cancel', onclick: () => send({ type: 'cancelStep' }) }, 'Cancel step');
  const stepBox = h('span', { class: 'pg-stepping', hidden: true }, stepText, stepBar, stepCancel);
  const seedKnob = core.knob(SEED);

  const knobs = []; // every knob control, with its `box` (the element greyed when it does not matter)
  let busy = false; // a replay runs: every control is disabled
  let speed = null;
  let speedOut = null;
  let params = null;
  let settings = null;
  let seedNote = null;
  let seedTip = null;
  let moreButton = null;
  let moreTip = null;
  let tools = null;
  const barKnobs = [];
  if (!minimal) {
    // The bar's knobs, then the panel's boxes.
    for (const name of IN_BAR) {
      const knob = core.knob(name);
      if (!knob) continue;
      const c = knobControl(knob, send, { placeholder: name === 'world' ? 'A world of its own' : undefined, glossary });
      c.box = c.wrap;
      if (!knob.live) {
        // Run-level: a change starts afresh; the features say how many parameters they give.
        c.wrap.classList.add('pg-run-level');
        if (name === 'features') {
          // Shown inside the label but not part of the menu's name (a name that would change
          // with every run): the menu is named by the knob alone and described by the count.
          const paramsId = `pg-params-${++paramsCount}`;
          params = h('output', { class: 'pg-params', id: paramsId, 'aria-label': 'Parameters' });
          c.wrap.querySelector('label').append(' ', params);
          c.el.setAttribute('aria-label', knob.label);
          const was = c.el.getAttribute('aria-describedby');
          c.el.setAttribute('aria-describedby', was ? `${was} ${paramsId}` : paramsId);
        }
      }
      knobs.push(c);
      barKnobs.push(c.wrap);
    }
    const placed = new Set([...IN_BAR, ...IN_PANEL.flat()]);
    const order = [...IN_PANEL];
    for (const k of core.knobs) if (!placed.has(k.name)) order.splice(order.indexOf('seed'), 0, k.name);
    const boxes = [];
    for (const entry of order) {
      if (entry === 'speed') {
        const id = uniqueId('pg-f');
        speed = h('input', { type: 'range', id, min: 1, max: SPEEDS.length, step: 1, oninput: () => send({ type: 'speed', value: Number(speed.value) }) });
        speedOut = h('span', { class: 'pg-val', 'aria-hidden': 'true' });
        const wrap = h('div', { class: 'pg-field', 'data-knob': 'speed' }, h('label', { for: id }, 'Speed'), h('div', { class: 'pg-range' }, speed, speedOut));
        attachTip(wrap, { text: 'Steps per second while playing: pacing only, never the mathematics.', describe: [speed] });
        boxes.push(wrap);
        continue;
      }
      if (entry === SEED) {
        if (!seedKnob) continue;
        // The seed as text, and New sample, which draws a new one (only where episodes are sampled).
        seedNote = h('div', { class: 'pg-field pg-seed-note', 'data-knob': SEED }, h('span', { class: 'pg-k' }, seedKnob.label), h('div', { class: 'pg-seed-row' }, seed, sample));
        seedTip = attachTip(seedNote, { text: seedKnob.help, describe: [sample] });
        boxes.push(seedNote);
        continue;
      }
      const names = (Array.isArray(entry) ? entry : [entry]).filter((n) => core.knob(n));
      if (!names.length) continue;
      const group = names.map((n) => knobControl(core.knob(n), send, { glossary }));
      if (group.length === 1) {
        const c = group[0];
        c.box = c.wrap;
        knobs.push(c);
        boxes.push(c.wrap);
        continue;
      }
      // A box of knobs that matter together: one line, greyed together.
      const box = h('div', { class: 'pg-field pg-group', 'data-group': names.join(' ') }, h('div', { class: 'pg-inline' }, group.map((c) => c.wrap)));
      for (const c of group) {
        c.box = box;
        knobs.push(c);
      }
      boxes.push(box);
    }
    const panelId = uniqueId('pg-more');
    const close = h('button', { type: 'button', class: 'pg-btn pg-more-close', onclick: () => closePanel(true) }, 'Close');
    settings = h(
      'div',
      { class: 'pg-settings pg-more', id: panelId, role: 'group', 'aria-label': 'More settings', hidden: true },
      h('div', { class: 'pg-more-head' }, h('h3', { class: 'pg-h' }, 'More settings'), close),
      h('div', { class: 'pg-more-body' }, boxes),
    );
    moreButton = h('button', { type: 'button', class: 'pg-btn pg-more-btn', 'aria-expanded': 'false', 'aria-controls': panelId, onclick: () => (settings.hidden ? openPanel() : closePanel(false)) }, 'More settings');
    const moreSpot = h('span', { class: 'pg-tip-spot pg-more-spot' }, moreButton);
    moreTip = attachTip(moreSpot, { text: TRANSPORT_HELP.more, describe: [moreButton] });
    barKnobs.push(moreSpot);
    // Escape in the panel closes it (the focus goes back to its button); so does a click
    // anywhere outside it.
    settings.addEventListener('keydown', (e) => {
      if (e.key === 'Escape' && !e.defaultPrevented) {
        e.preventDefault();
        closePanel(true);
      }
    });
    tools = copy ? h('div', { class: 'pg-share' }, copy, open, file, saves, keys, copied) : h('div', { class: 'pg-share' }, keys);
  } else if (few.length) {
    // The few settings a minimal widget shows: one control each, its help its tooltip.
    const boxes = [];
    for (const name of few) {
      const knob = core.knob(name);
      if (!knob) continue;
      const c = knobControl(knob, send);
      c.box = c.wrap;
      knobs.push(c);
      boxes.push(c.wrap);
    }
    settings = h('div', { class: 'pg-settings pg-settings-few' }, boxes);
  }

  const onOutside = (e) => {
    if (!settings || settings.hidden) return;
    const path = e.composedPath();
    if (path.includes(settings) || path.includes(moreButton)) return;
    closePanel(false);
  };
  function openPanel() {
    settings.hidden = false;
    // The button's tip would cover the panel's head.
    moreTip?.hide();
    setAttr(moreButton, 'aria-expanded', 'true');
    settings.getRootNode().addEventListener('pointerdown', onOutside, true);
  }
  function closePanel(refocus) {
    if (!settings || settings.hidden) return;
    const had = settings.contains(settings.getRootNode().activeElement);
    settings.hidden = true;
    setAttr(moreButton, 'aria-expanded', 'false');
    settings.getRootNode().removeEventListener('pointerdown', onOutside, true);
    if (refocus || had) moreButton.focus();
  }

  const presetField = presetMenu ? pageField('pg-preset', 'Preset', preset, TRANSPORT_HELP.preset) : null;
  // The full bar starts with the transport, as an instrument's does; a minimal widget (a
  // side-by-side panel, an embed) keeps its Preset menu first, over its own grid.
  const bar = h('div', { class: 'pg-toolbar' }, minimal ? [presetField, transport] : [transport, presetField, ...barKnobs], stepBox, pace);

  /** The value of knob `name` in a snapshot (run-level knobs are fields of their own). */
  const valueIn = (view, name) => (core.knob(name)?.live === false ? view[name] : view.settings[name]);

  /** Null when `knob` matters in `view`, else the note saying when it does. */
  function idleNote(knob, view) {
    const w = knob.when;
    if (!w || w.values.includes(valueIn(view, w.knob))) return null;
    const values = w.values.map((v) => `\u201c${core.choiceLabel(w.knob, v)}\u201d`);
    const list = values.length > 1 ? `${values.slice(0, -1).join(', ')} or ${values[values.length - 1]}` : values[0];
    return `Used only when ${core.label(w.knob)} is ${list}.`;
  }

  /** The preset's option, its title followed by "(modified)" when the run departs from it. */
  let presetKey = '';
  function showPreset(view) {
    const want = view.preset ?? '';
    const key = `${want}|${view.world}|${view.features}|${JSON.stringify(view.settings)}`;
    if (key === presetKey) return;
    presetKey = key;
    if (preset.value !== want) preset.value = want;
    const p = view.preset ? core.preset(view.preset) : null;
    const modified = p !== null && departs(p, view);
    for (const o of preset.options) {
      const title = core.preset(o.value)?.title;
      if (title) setText(o, o.value === want && modified ? `${title} (modified)` : title);
    }
    setAttr(preset, 'data-modified', modified);
  }

  function update(view, state) {
    if (state.busy !== busy) setBusy(state.busy);
    showPreset(view);
    setText(play, state.showPlaying ? 'Pause' : 'Play');
    setAttr(play, 'data-playing', state.showPlaying);
    const full = String(view.settings[SEED] ?? '');
    setText(seed, shortSeed(full));
    setAttr(seed, 'title', full);
    const seedIdle = seedKnob ? idleNote(seedKnob, view) : null;
    // New sample draws a new seed for the episodes: only where episodes are sampled.
    if (!minimal && sample.hidden !== (seedIdle !== null)) sample.hidden = seedIdle !== null;
    if (seedNote && seedNote.dataset.reason !== (seedIdle ?? '')) {
      seedNote.classList.toggle('pg-idle', seedIdle !== null);
      seedNote.dataset.reason = seedIdle ?? '';
      seedTip.setText(seedIdle ? `${seedKnob.help} ${seedIdle}` : seedKnob.help);
    }
    const idleBoxes = new Map();
    for (const c of knobs) {
      // Live knobs are in the snapshot's settings; run-level ones (world, features) are
      // fields of the snapshot under their own names.
      c.set(valueIn(view, c.knob.name));
      const note = idleNote(c.knob, view);
      // A knob that does nothing now is disabled, its reason in its tooltip (shown on hover
      // even though a disabled control takes no focus) and its data-reason.
      // Written only when it changes: render runs every frame.
      if (c.note !== note) {
        c.note = note;
        c.idle = note !== null;
        c.tip.setText(note ? `${c.knob.help} ${note}` : c.knob.help);
        setAttr(c.wrap, 'data-reason', note ?? '');
      }
      if (c.el.disabled !== (busy || c.idle)) c.el.disabled = busy || c.idle;
      // A box of several knobs is idle when any of them is (they matter together).
      if (!idleBoxes.has(c.box) || note !== null) idleBoxes.set(c.box, note);
    }
    for (const [box, note] of idleBoxes) box.classList.toggle('pg-idle', note !== null);
    if (params) setText(params, `(${view.parameters} parameters)`);
    if (speed) {
      if (Number(speed.value) !== state.speed) speed.value = String(state.speed);
      setText(speedOut, speedText(state.speed));
      setAttr(speed, 'aria-valuetext', speedText(state.speed));
    }
    setText(pace, state.paced);
    stepping(state.stepping, state.stepWaiting);
    if (copy) {
      // After "Copy link": the link on the button (data-link) and a short word beside it.
      if (state.share.link && copy.dataset.link !== state.share.link) copy.dataset.link = state.share.link;
      setText(copied, state.share.note);
    }
  }

  /** Open the Download menu (a run too long for a link is offered as a file). */
  function offerDownload() {
    if (saves) saves.open = true;
  }

  /**
   * A step under way (`{episodes, of, cancel}`: show its progress, and Cancel step when
   * `cancel`), or null; `busy`: the Step button's step is not taken yet (a click then does
   * nothing, and says so with aria-disabled and aria-busy, keeping the focus where it is).
   */
  function stepping(p, busy) {
    for (const name of ['aria-disabled', 'aria-busy']) {
      if (busy) setAttr(step, name, 'true');
      else step.removeAttribute(name);
    }
    if (stepBox.hidden !== !p) stepBox.hidden = !p;
    if (!p) return;
    const of = Math.max(p.of, 1);
    const text = `Sampling episode ${count(p.episodes)} of ${count(p.of)}`;
    setText(stepText, text);
    if (Number(stepBar.max) !== of) stepBar.max = of;
    stepBar.value = p.episodes;
    setAttr(stepBar, 'aria-valuetext', text);
    stepCancel.hidden = !p.cancel;
  }

  /**
   * While a replay runs, every control is disabled (the replay's own Stop is not one of
   * these); afterwards, enabled again.
   */
  function setBusy(on) {
    busy = on;
    const idle = new Set(knobs.filter((c) => c.idle).map((c) => c.el));
    for (const el of [bar, settings, tools]) {
      if (!el) continue;
      for (const c of el.querySelectorAll('button, input, select')) {
        if (c === moreButton || c.classList.contains('pg-more-close')) continue;
        c.disabled = busy || idle.has(c);
      }
    }
  }

  return {
    bar,
    settings,
    tools,
    update,
    offerDownload,
    /** Open or close "More settings" (`open`: true, false); returns whether it is open. */
    more(open) {
      if (!settings || minimal) return false;
      if (open) openPanel();
      else closePanel(false);
      return !settings.hidden;
    },
  };
}
