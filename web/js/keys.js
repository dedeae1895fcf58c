// The simulation's keyboard shortcuts: Space plays or pauses, the right arrow steps, R resets,
// ? shows or hides the list (Escape hides it). They act only while the focus is inside the
// widget, and never where a key already means something: in a field, a menu, a slider or a
// checkbox (typing, choosing, adjusting), on a button for Space and Enter (it presses the
// button), or where a view took the key itself (the grid's arrows move the selected cell
// and call preventDefault). On the grid, which selects the cell its focus is on, Space is the
// widget's: after a click on a cell Space plays, and the arrows move the selection.

/** The shortcuts: key, what it does (for the list), and the action it sends. */
export const SHORTCUTS = [
  { key: ' ', name: 'Space', does: 'Play or pause', action: { type: 'toggle' } },
  { key: 'ArrowRight', name: '\u2192', does: 'One step', action: { type: 'step' } },
  { key: 'r', name: 'R', does: 'Reset \u03b8 to 0', action: { type: 'reset' } },
  { key: '?', name: '?', does: 'Show or hide these keys', action: { type: 'keys' } },
  // Listed, not sent from here: the grid and the panels take these keys themselves.
  { key: null, name: '\u2190 \u2191 \u2192 \u2193', does: 'On the grid (click a cell first): move the selected cell', action: null },
  { key: null, name: 'Home End', does: 'On the grid: the first or last cell of the row', action: null },
  { key: null, name: '+ \u2212', does: 'On a large world\u2019s grid: zoom in or out', action: null },
  { key: null, name: 'Tab', does: 'Move through the controls; each shows its help while it has the focus', action: null },
  { key: null, name: 'Escape', does: 'Close this list, a help tip or More settings', action: null },
];

/** True where a key belongs to the element that has the focus. */
function ownsKey(target, key) {
  if (!(target instanceof Element)) return false;
  if (target.closest('input, textarea, select, [contenteditable]:not([contenteditable="false"])')) return true;
  // A grid cell selects on focus, so Space there is the widget's (Play); Enter stays the cell's.
  if (key === ' ' && target.closest('.pg-grid .pg-cell, .pg-cv-view')) return false;
  if ((key === ' ' || key === 'Enter') && target.closest('button, a[href], summary, [role="button"]')) return true;
  return false;
}

/**
 * Listen on `root` and `send` the shortcut's action; Escape sends `{type: 'keys', value:
 * false}` to close the list. Returns a function that removes the listener.
 */
export function bindKeys(root, send) {
  const onKey = (e) => {
    if (e.defaultPrevented || e.ctrlKey || e.metaKey || e.altKey || e.isComposing) return;
    if (ownsKey(e.target, e.key)) return;
    if (e.key === 'Escape') {
      send({ type: 'keys', value: false });
      return;
    }
    const key = e.key.length === 1 ? e.key.toLowerCase() : e.key;
    const s = SHORTCUTS.find((k) => k.key !== null && k.key === key);
    if (!s) return;
    e.preventDefault();
    send(s.action);
  };
  root.addEventListener('keydown', onKey);
  return () => root.removeEventListener('keydown', onKey);
}
