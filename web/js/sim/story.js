// The words the widget writes about its run: the story line above the grid (the preset's,
// and where the run departs from its world and features) and a curve mark's label. Pure
// functions of the core's tables and a snapshot.

/** The story above the grid: the preset's, and where the run departs from its world and features. */
export function storyText(core, view) {
  const c = core;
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
