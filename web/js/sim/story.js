// The words the widget writes about its run: the story line above the grid (the preset's or
// the world's, and where the run departs from it) and a curve mark's label. Pure
// functions of the core's tables and a snapshot.

/**
 * The story above the grid: the preset's, or a built-in world's for its recommended run,
 * while the run has the world, features and estimator that story is about (and, for a
 * world's, its step size and cut: the story gives that run's figures); otherwise what the
 * estimator is and where the run departs. A story is never shown for a run it is not about
 * (the true gradient's "climbs to optimal" on the cliff, where it stays at -101).
 */
export function storyText(core, view) {
  const c = core;
  const p = view.preset ? c.preset(view.preset) : c.world(view.world ?? '');
  const world = `${c.label('world')}: ${view.world ? c.choiceLabel('world', view.world) : 'a world of its own'}`;
  const features = `${c.label('features')}: ${c.choiceLabel('features', view.features)}`;
  const describe = c.critics.find((x) => x.name === view.settings.critic)?.describe ?? '';
  if (!p) return `A run of its own. ${describe} ${world}; ${features} (${view.parameters} parameters).`;
  const changed = [];
  if ((view.world ?? '') !== p.world) changed.push(world);
  if (view.features !== p.features) changed.push(features);
  if (view.settings.critic !== p.settings.critic) changed.unshift(`${c.label('critic')}: ${c.choiceLabel('critic', view.settings.critic)}`);
  if (!view.preset) {
    for (const k of ['alpha', 'horizon']) {
      if (view.settings[k] !== p.settings[k]) changed.push(`${c.label(k)}: ${view.settings[k]}`);
    }
  }
  const from = view.preset ? 'the preset' : 'the world\u2019s recommended run';
  return changed.length ? `${describe} This run departs from ${from}: ${changed.join('; ')}.` : p.story;
}

/** The words for a change mark of the curve: "Critic \u2192 Natural gradient", "Reset". */
export function markLabel(core, m) {
  if (m.kind === 'reset') return 'Reset: \u03b8 back to 0';
  const knob = core.knob(m.knob);
  const value = knob?.kind === 'choice' ? core.choiceLabel(m.knob, m.value) : m.value;
  return `${core.label(m.knob)} \u2192 ${value}`;
}

/** "the link" -> "The link". */
export function sentence(text) {
  return text.charAt(0).toUpperCase() + text.slice(1);
}
