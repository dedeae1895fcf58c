// The controls. Each reports an intent through `send(action)`; `update(state, view)` keeps
// them in step with the state object. Accessible names are fixed (tests and people find the
// controls by them): Preset, Play/Pause, Step, Reset, New sample, Critic, Value baseline,
// Episodes, Step size, Speed.

import { h, setAttr, setText, uniqueId } from '../dom.js';
import { alphaText } from '../format.js';
import { ALPHA_MAX, ALPHA_MIN, ALPHA_STEP, CRITICS, EPISODES_MAX, SPEEDS } from '../state.js';

function field(labelText, control, extra) {
  const id = uniqueId('pg-f');
  control.id = id;
  return h('div', { class: 'pg-field' }, h('label', { for: id }, labelText), control, extra);
}

export function speedText(index) {
  const v = SPEEDS[index - 1];
  return v === Infinity ? 'full speed' : `${v} step${v === 1 ? '' : 's'}/s`;
}

export function createControls({ presets, send, minimal = false, presetMenu = !minimal, copyLink = false }) {
  const preset = h(
    'select',
    { class: 'pg-select', onchange: () => send({ type: 'preset', value: preset.value }) },
    presets.map((p) => h('option', { value: p.name }, p.title)),
  );
  const play = h('button', { type: 'button', class: 'pg-btn pg-primary', onclick: () => send({ type: 'toggle' }) }, 'Play');
  const step = h('button', { type: 'button', class: 'pg-btn', onclick: () => send({ type: 'step' }) }, 'Step');
  const reset = h('button', { type: 'button', class: 'pg-btn', onclick: () => send({ type: 'reset' }) }, 'Reset');
  const sample = h('button', { type: 'button', class: 'pg-btn', onclick: () => send({ type: 'newSample' }) }, 'New sample');

  const critic = h(
    'select',
    { class: 'pg-select', onchange: () => send({ type: 'critic', value: critic.value }) },
    CRITICS.map((c) => h('option', { value: c.value }, c.label)),
  );
  const samplingNote = uniqueId('pg-note');
  const baseline = h('input', {
    type: 'checkbox',
    'aria-describedby': samplingNote,
    onchange: () => send({ type: 'baseline', value: baseline.checked }),
  });
  const episodes = h('input', {
    type: 'number',
    class: 'pg-number',
    min: 1,
    max: EPISODES_MAX,
    step: 1,
    inputmode: 'numeric',
    'aria-describedby': samplingNote,
    onchange: () => {
      const k = Number(episodes.value);
      send({ type: 'episodes', value: k });
    },
  });
  const alpha = h('input', {
    type: 'range',
    min: ALPHA_MIN,
    max: ALPHA_MAX,
    step: ALPHA_STEP,
    oninput: () => send({ type: 'alpha', value: Number(alpha.value) }),
  });
  const alphaOut = h('span', { class: 'pg-val', 'aria-hidden': 'true' });
  const speed = h('input', {
    type: 'range',
    min: 1,
    max: SPEEDS.length,
    step: 1,
    oninput: () => send({ type: 'speed', value: Number(speed.value) }),
  });
  const speedOut = h('span', { class: 'pg-val', 'aria-hidden': 'true' });
  const seed = h('span', { class: 'pg-seed' });
  const copied = h('span', { class: 'pg-copied', role: 'status', 'aria-live': 'polite' });
  const copy = copyLink
    ? h('button', { type: 'button', class: 'pg-btn pg-copy', onclick: () => send({ type: 'copyLink' }) }, 'Copy link')
    : null;

  const baselineId = uniqueId('pg-f');
  baseline.id = baselineId;
  const transport = h('div', { class: 'pg-transport' }, play, step, reset, minimal ? null : sample);
  const bar = h(
    'div',
    { class: 'pg-toolbar' },
    presetMenu ? h('div', { class: 'pg-field pg-preset' }, (() => {
      const id = uniqueId('pg-f');
      preset.id = id;
      return [h('label', { for: id }, 'Preset'), preset];
    })()) : null,
    transport,
    minimal ? null : h('span', { class: 'pg-seed-note', title: 'The seed of the sampled episodes' }, 'episode seed ', seed),
    copy ? h('span', { class: 'pg-share' }, copy, copied) : null,
  );

  const settings = minimal
    ? null
    : h(
        'div',
        { class: 'pg-settings' },
        field('Critic', critic),
        h(
          'div',
          { class: 'pg-field pg-sampling' },
          h(
            'div',
            { class: 'pg-inline' },
            h('label', { class: 'pg-check', for: baselineId }, baseline, h('span', null, 'Value baseline')),
            h('span', { class: 'pg-episodes' }, (() => {
              const id = uniqueId('pg-f');
              episodes.id = id;
              return [h('label', { for: id }, 'Episodes'), episodes];
            })()),
          ),
          h('p', { class: 'pg-help', id: samplingNote }, 'Used by sampled returns: subtract V(s), and episodes per step.'),
        ),
        field('Step size', alpha, alphaOut),
        field('Speed', speed, speedOut),
      );

  function update(state) {
    if (preset.value !== state.preset) preset.value = state.preset;
    setText(play, state.playing ? 'Pause' : 'Play');
    setAttr(play, 'data-playing', state.playing);
    if (critic.value !== state.critic) critic.value = state.critic;
    baseline.checked = state.baseline;
    if (episodes.getRootNode().activeElement !== episodes) episodes.value = String(state.episodes);
    if (Number(alpha.value) !== state.alpha) alpha.value = String(state.alpha);
    setText(alphaOut, `\u03b1 = ${alphaText(state.alpha)}`);
    setAttr(alpha, 'aria-valuetext', alphaText(state.alpha));
    if (Number(speed.value) !== state.speed) speed.value = String(state.speed);
    setText(speedOut, speedText(state.speed));
    setAttr(speed, 'aria-valuetext', speedText(state.speed));
    setText(seed, String(state.seed));
    const sampled = state.critic === 'sampled';
    settings?.classList.toggle('pg-not-sampled', !sampled);
  }

  /** After "Copy link": the link on the button (data-link) and a short word beside it. */
  function linked(link, note) {
    if (!copy) return;
    copy.dataset.link = link;
    setText(copied, note);
  }

  return { bar, settings, update, linked };
}
