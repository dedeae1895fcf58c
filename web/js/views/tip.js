// Plain-words help as a tooltip (item 9 of issue 22): a short box under a control or readout,
// shown while the pointer is over its host or the focus is inside it, and hidden on Escape,
// when the pointer leaves or the focus goes elsewhere. Its text is the accessible
// description of the control it explains (aria-describedby), so a screen reader reads it on
// focus whether or not it is shown. A readout, which takes no focus, gets a small "i" button
// as its trigger (a tap on a phone shows the tip, a second hides it). Where the page has a
// glossary (the article's), the tip ends with a link to the entry.
//
// The box is placed under its host and moved sideways to stay inside the widget's root and
// the viewport; it never moves anything else (it is absolutely positioned).

import { h, setText, uniqueId } from '../dom.js';

/** How long the pointer rests on a host before its tip shows (ms): passing over the bar shows none. */
const HOVER_MS = 250;
/** Escape on a host, or a tip shown elsewhere, hides this one: one tip at a time per document. */
let shown = null;

/**
 * A tip for `host` (the element whose hover and focus show it), explaining with `text`; the
 * tip is appended to `host`. `describe`: the controls it describes (aria-describedby), by
 * default every select, input and button inside `host`. `glossary`: `{href, term}` for a link
 * to the glossary's entry, or null. `trigger`: add an "i" button named `About NAME` (for a
 * readout). Returns `{el, setText(text), show(), hide()}`.
 */
export function attachTip(host, { text, glossary = null, describe = null, trigger = null }) {
  const id = uniqueId('pg-tip');
  const words = h('span', { class: 'pg-tip-words' }, text);
  const more = glossary ? h('a', { class: 'pg-tip-more', href: glossary.href }, `Glossary: ${glossary.term}`) : null;
  // A tip without a link takes no pointer events: shown over a neighbouring control (the
  // Step button's over Value baseline), it must not swallow the click meant for it.
  const el = h('span', { class: more ? 'pg-tipbox' : 'pg-tipbox pg-tip-passive', role: 'tooltip', id, hidden: true }, words, more ? ' ' : null, more);
  host.classList.add('pg-has-tip');
  let button = null;
  if (trigger) {
    button = h('button', { type: 'button', class: 'pg-info', 'aria-label': `About ${trigger}`, 'aria-describedby': id }, 'i');
    button.addEventListener('click', () => (el.hidden ? show() : hide()));
  }
  const targets = describe ?? [...host.querySelectorAll('select, input, button, output')];
  for (const t of targets) {
    const was = t.getAttribute('aria-describedby');
    if (!(was ?? '').split(/\s+/).includes(id)) t.setAttribute('aria-describedby', was ? `${was} ${id}` : id);
  }
  host.append(el);

  let timer = 0;
  function place() {
    el.style.removeProperty('--pg-tip-dx');
    const root = host.closest('.pg') ?? document.documentElement;
    const r = el.getBoundingClientRect();
    const box = root.getBoundingClientRect();
    const left = Math.max(box.left + 4, 4);
    const right = Math.min(box.right - 4, window.innerWidth - 4);
    let dx = 0;
    if (r.right > right) dx = right - r.right;
    if (r.left + dx < left) dx = left - r.left;
    if (dx) el.style.setProperty('--pg-tip-dx', `${Math.round(dx)}px`);
  }
  function show() {
    clearTimeout(timer);
    if (!el.hidden) return;
    if (shown && shown !== api) shown.hide();
    el.hidden = false;
    shown = api;
    place();
  }
  function hide() {
    clearTimeout(timer);
    if (el.hidden) return;
    el.hidden = true;
    if (shown === api) shown = null;
  }
  host.addEventListener('pointerenter', (e) => {
    if (e.pointerType === 'touch') return;
    clearTimeout(timer);
    timer = setTimeout(show, HOVER_MS);
  });
  host.addEventListener('pointerleave', () => {
    if (!host.contains(host.getRootNode().activeElement)) hide();
    else clearTimeout(timer);
  });
  host.addEventListener('focusin', show);
  host.addEventListener('focusout', (e) => {
    if (!host.contains(e.relatedTarget)) hide();
  });
  host.addEventListener('keydown', (e) => {
    if (e.key === 'Escape' && !el.hidden) {
      hide();
      e.stopPropagation();
    }
  });
  const api = {
    el,
    id,
    button,
    /** Change the words (e.g. a control that does nothing now says why). */
    setText(t) {
      setText(words, t);
    },
    show,
    hide,
  };
  return api;
}
