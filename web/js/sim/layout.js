// The widget's DOM, built once: its views (each `update(view, page)` from the core's
// snapshot and the page state) and where they sit. The grid is built again only when the
// world changes (the board does that itself); every frame only updates attributes and text.

import { h } from '../dom.js';
import { createEmbedPanel } from '../embed-code.js';
import { SHORTCUTS } from '../keys.js';
import { createBoard } from '../views/board.js';
import { createControls } from '../views/controls.js';
import { createCurve } from '../views/curve.js';
import { createEditor } from '../views/editor.js';
import { createInspector } from '../views/inspector.js';
import { createLog } from '../views/log.js';
import { createProgress } from '../views/progress.js';
import { createReadouts } from '../views/readouts.js';
import { createSpreadPanel } from '../views/spread.js';
import { createTimeline } from '../views/timeline.js';
import { embedCode } from './saving.js';
import { attachTip } from '../views/tip.js';
import { createPinBar } from './pinbar.js';

/** The key list ("?"): every shortcut, shown while the page state's `keysOpen`. */
function createKeyList() {
  const el = h(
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
  return {
    el,
    update(_view, page) {
      if (el.hidden !== !page.keysOpen) el.hidden = !page.keysOpen;
    },
  };
}

/** The error line (the page state's `status`; hidden when there is none). */
function createStatus() {
  const el = h('p', { class: 'pg-status', role: 'alert', hidden: true });
  return {
    el,
    update(_view, page) {
      if (el.textContent !== page.status) el.textContent = page.status;
      if (el.hidden !== !page.status) el.hidden = !page.status;
    },
  };
}

/** What a permalink got wrong (the page state's `notices`), politely, with Dismiss. */
function createNotice({ lead, onDismiss }) {
  const text = h('span', { class: 'pg-notice-text' });
  const el = h(
    'div',
    { class: 'pg-notice', role: 'status', hidden: true },
    text,
    h('button', { type: 'button', class: 'pg-btn pg-dismiss', onclick: onDismiss }, 'Dismiss'),
  );
  return {
    el,
    text,
    update(_view, page) {
      const list = page.notices;
      const want = list.length ? `${lead}: ${list.join('; ')}.` : '';
      if (text.textContent !== want) text.textContent = want;
      if (el.hidden !== (list.length === 0)) el.hidden = list.length === 0;
    },
  };
}

/**
 * Build the views of widget `w` (`send` is its dispatch) for `options` (the widget's: see
 * SimulationWidget). Returns the views by name; `arrange` puts them in a root.
 */
export function buildViews(w, options, send) {
  const { core } = w;
  const minimal = options.controls === 'minimal';
  const controls = createControls({
    core,
    send,
    minimal,
    presetMenu: options.presetMenu ?? !minimal,
    copyLink: Boolean(options.copyLink),
    knobs: options.knobs ?? [],
    glossary: options.glossary ?? null,
  });
  // "Show an episode" (views/episode.js) on the full widget's grid.
  const grid = createBoard({ onSelect: (cell) => send({ type: 'select', value: cell }), onEpisode: minimal ? null : () => send({ type: 'showEpisode' }) });
  const curve = createCurve({
    onLogSteps: (on) => send({ type: 'logSteps', value: on }),
    markLabel: (m) => w.markLabel(m),
    onSeek: minimal ? null : (k) => send({ type: 'seek', value: k }),
  });
  const timeline = createTimeline({
    onSeek: (k) => send({ type: 'seek', value: k }),
    onContinue: () => send({ type: 'continueHere' }),
    onLatest: () => send({ type: 'seek', value: w.lastView?.runClock ?? 0 }),
    onUndo: () => send({ type: 'undo' }),
  });
  // The spread of estimates (options.spread: the page's widget, not an embed's).
  const spread = options.spread
    ? createSpreadPanel({
        getRun: () => (w.model.sim && w.lastView ? { recipe: w.model.recipe(), theta: w.model.theta(), view: w.lastView, generation: w.model.generation } : null),
        onBand: () => w.render(),
      })
    : null;
  // The world editor (the page's widget: an embed has no toolbar room for it).
  const editor =
    options.copyLink && !minimal
      ? createEditor({
          core,
          onWorld: (json) => send({ type: 'set', name: 'world', value: json }),
          onFail: (message) => w.log.add({ step: w.model.stepCount, kind: 'error', message }),
          onSave: (blob) => w.save(blob, 'json', 'pglab-world.json'),
        })
      : null;
  // "Copy embed code" beside Copy link, its panel under the toolbar.
  const embed = options.copyLink ? createEmbedPanel({ code: () => embedCode(w) }) : null;
  if (embed) (controls.tools?.querySelector('.pg-copy') ?? controls.bar.querySelector('.pg-copy'))?.after(embed.button);
  return {
    minimal,
    controls,
    embed,
    grid,
    curve,
    timeline,
    keys: createKeyList(),
    readouts: createReadouts({ core }),
    spread,
    editor,
    inspector: createInspector(),
    log: createLog(),
    story: h('p', { class: 'pg-story' }),
    status: createStatus(),
    progress: createProgress({
      onStop: () => send({ type: 'stopReplay' }),
      onContinue: () => send({ type: 'continueReplay' }),
      onDismiss: () => send({ type: 'dismissReplay' }),
    }),
    notice: createNotice({ lead: options.noticeLead ?? 'Some of this link was not used, so those settings keep their defaults', onDismiss: () => w.showNotices([]) }),
    // On a phone, while the article scrolls, a bar pinned to the screen's foot keeps the light,
    // J, the step and Play (the page's widget: options.pinBar).
    pinBar: options.pinBar && !minimal ? createPinBar({ onToggle: () => send({ type: 'toggle' }) }) : null,
    glossary: options.glossary ?? null,
  };
}

/** The readouts' and the curve's words, one tooltip each (their cards take no focus: an "i" button does). */
const READOUT_HELP = [
  ['Alignment', 'How well the step just taken points uphill: the cosine between it and the exact gradient. 1.00 is straight uphill, 0 sideways, below 0 downhill. The light shows it in colour, green for uphill.', null],
  ['Critic error', 'How far the critic\u2019s guess f_w of each move\u2019s advantage was from the true advantage A in the last step, as a share of A\u2019s size, counting each state and move as often as the policy meets it. 0% is exact; a wrong critic can still give the exact gradient (Theorem 2). A dash: this estimator has no critic.', ['advantage', 'advantage']],
  ['Return', 'J(\u03b8): the return the policy expects from the start cell, discounted and computed exactly (no sampling). The line under it compares it with the best return there is.', null],
  ['Step count', 'Steps of gradient ascent taken since the start or the last reset, and the estimator and step size of the last one.', null],
];

/** Tooltips for the readout cards, the curve and the strip, each with an "i" button to reach it. */
function tipReadouts(v) {
  const link = (entry) => (v.glossary === null || v.glossary === undefined ? null : entry ? { href: `${v.glossary}#term-${entry[0]}`, term: entry[1] } : null);
  for (const [name, text, entry] of READOUT_HELP) {
    const out = v.readouts.el.querySelector(`[aria-label="${name}"]`);
    const card = out?.closest('.pg-card');
    if (!card) continue;
    const key = card.querySelector('.pg-k');
    const tip = attachTip(card, { text, glossary: link(entry), describe: [], trigger: key?.textContent ?? name });
    (key ?? card).append(tip.button);
  }
}

/** The curve's figure: its heading and what it shows, with one tooltip for the curve and one for the strip. */
function curveFigure(v) {
  const head = h('h3', { class: 'pg-h' }, 'Return per step');
  const fig = h(
    'figure',
    { class: 'pg-panel pg-curve' },
    h('figcaption', { class: 'pg-panel-head' }, head, h('span', { class: 'pg-where' }, 'J(\u03b8) from the start cell')),
    v.curve.el,
    v.minimal ? null : v.timeline.el,
  );
  const curveTip = attachTip(fig.querySelector('.pg-panel-head'), {
    text: 'The return J(\u03b8) after every step. The dashed line is the best return J*; a flag marks each change of a setting (hover it); click the curve to look back at that step.',
    describe: [],
    trigger: 'the return curve',
  });
  head.append(curveTip.button);
  const downhill = v.curve.el.querySelector('.pg-downhill-count');
  const foot = downhill?.parentElement;
  if (foot) {
    const spot = h('span', { class: 'pg-tip-spot pg-strip-spot' });
    downhill.replaceWith(spot);
    spot.append(downhill);
    const stripTip = attachTip(spot, {
      text: 'The strip under the curve is the alignment of every step; red below the zero line marks a step that went downhill. The count says how many did, of all the steps taken.',
      describe: [downhill],
      trigger: 'the alignment strip',
    });
    spot.append(stripTip.button);
  }
  return fig;
}

/**
 * Put the views in the widget's root. The full widget is an instrument: the bar of knobs on
 * top, the grid (its legend and the step's key right under it, then its story) beside the light, the readouts and the curve, the
 * share and export buttons under those, then the inspector, the log and the spread panel;
 * "More settings" opens over the instruments (absolutely placed: nothing moves). A minimal
 * widget: its bar and few settings, the grid, the readouts and the curve.
 */
export function arrange(v) {
  const { minimal } = v;
  tipReadouts(v);
  // "More settings" hangs from the bar (absolutely placed under it), right after its button
  // in the focus order.
  if (!minimal && v.controls.settings) v.controls.bar.append(v.controls.settings);
  const root = h(
    'div',
    { class: `pg${minimal ? ' pg-minimal' : ' pg-full'}` },
    v.progress.el,
    v.notice.el,
    v.controls.bar,
    v.embed?.panel ?? null,
    // A minimal widget's few settings sit under its toolbar, in reach of Play.
    minimal ? v.controls.settings : null,
    v.keys.el,
    h(
      'div',
      { class: 'pg-main' },
      h('div', { class: 'pg-stage' }, v.editor?.el ?? null, v.grid.el, v.grid.legend, v.grid.episode?.el ?? null, minimal ? null : v.story),
      h('div', { class: 'pg-side' }, v.readouts.el, curveFigure(v), minimal ? null : v.controls.tools, v.spread?.el ?? null),
      minimal ? null : v.inspector.el,
      minimal ? null : v.log.el,
    ),
    v.pinBar?.el ?? null,
    v.status.el,
  );
  return root;
}
