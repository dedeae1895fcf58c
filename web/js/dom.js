// Small DOM helpers: build elements once, then update attributes. No state lives here
// except a counter for ids that stay unique when several widgets share a page.

const SVG_NS = 'http://www.w3.org/2000/svg';

let idCounter = 0;

/** A page-unique id, e.g. for `aria-describedby` or an SVG gradient. */
export function uniqueId(prefix = 'pg') {
  idCounter += 1;
  return `${prefix}-${idCounter}`;
}

function build(el, attrs, children) {
  for (const [k, v] of Object.entries(attrs ?? {})) {
    if (v === undefined || v === null || v === false) continue;
    if (k === 'class') el.setAttribute('class', v);
    else if (k === 'text') el.textContent = v;
    else if (k.startsWith('on') && typeof v === 'function') el.addEventListener(k.slice(2), v);
    else el.setAttribute(k, v === true ? '' : String(v));
  }
  for (const c of children.flat()) {
    if (c === null || c === undefined || c === false) continue;
    el.append(c instanceof Node ? c : document.createTextNode(String(c)));
  }
  return el;
}

/** An HTML element: `h('button', { class: 'x', onclick: f }, 'Step')`. */
export function h(tag, attrs, ...children) {
  return build(document.createElement(tag), attrs, children);
}

/** An SVG element, same signature as `h`. */
export function s(tag, attrs, ...children) {
  return build(document.createElementNS(SVG_NS, tag), attrs, children);
}

/** Set an attribute only when it changes (cheap per-frame updates). */
export function setAttr(el, name, value) {
  const v = String(value);
  if (el.getAttribute(name) !== v) el.setAttribute(name, v);
}

/** Set text only when it changes. */
export function setText(el, text) {
  if (el.textContent !== text) el.textContent = text;
}
