// "Copy embed code": the two ways to put the current run on another page (docs/embedding.md,
// "Embedding"), each rebuilding it from its permalink query as the page's link does:
//
//   - the element: the module script and a <pglab-sim link="QUERY"> tag, with fallback
//     content that shows (styled by `pglab-sim:not(:defined)`) if the module cannot load;
//   - the iframe: embed.html?QUERY&controls=minimal, and docs/embedding.md's two host lines that
//     size the frame to its content from the height it posts.
//
// `site` is the address pglab is served from (the directory of embed/ and embed.html); the
// host must serve it with Access-Control-Allow-Origin (scripts/serve.sh does).

import { h, uniqueId } from './dom.js';

/** Text safe inside a double-quoted HTML attribute or an element's content. */
export function escapeHtml(text) {
  return String(text).replace(/&/g, '&amp;').replace(/"/g, '&quot;').replace(/</g, '&lt;').replace(/>/g, '&gt;');
}

/** The two lines a host page needs to size pglab's iframes (docs/embedding.md's, word for word). */
export const RESIZE_LINES = [
  "addEventListener('message', (e) => { if (e.data?.type !== 'pglab-height') return;",
  "  for (const f of document.querySelectorAll('iframe')) if (f.contentWindow === e.source) f.style.height = `${Number(e.data.height)}px`; });",
];

/** `{element, iframe}`: the HTML that rebuilds the run of permalink `query` from `site`. */
export function embedCode({ site, query, title = 'pglab simulation' }) {
  const root = new URL('./', site).href;
  const element = [
    `<script type="module" src="${escapeHtml(`${root}embed/pglab-sim.js`)}"></script>`,
    `<pglab-sim link="${escapeHtml(query)}" controls="minimal">`,
    `  <p>A pglab simulation loads here. If this stays, its script could not be loaded from ${escapeHtml(new URL(root).origin)}.</p>`,
    '</pglab-sim>',
  ].join('\n');
  const src = `${root}embed.html?${query}${query ? '&' : ''}controls=minimal`;
  const iframe = [
    `<iframe src="${escapeHtml(src)}" title="${escapeHtml(title)}" width="100%" height="900"></iframe>`,
    '<script>',
    ...RESIZE_LINES,
    '</script>',
  ].join('\n');
  return { element, iframe };
}

/**
 * The "Copy embed code" button and its panel: both snippets for the run as it is when the
 * panel opens or a Copy is pressed (`code()`: `{element, iframe}`, or `{error}` when the
 * run's link is too long to embed), each in a read-only field with a Copy button.
 */
export function createEmbedPanel({ code }) {
  const status = h('span', { class: 'pg-embed-status', role: 'status', 'aria-live': 'polite' });
  const fields = {};
  const part = (key, label, hint) => {
    const id = uniqueId('pg-embed');
    const area = h('textarea', { id, class: 'pg-embed-text', readonly: true, rows: 4, spellcheck: 'false' });
    const copy = h('button', { type: 'button', class: 'pg-btn pg-embed-copy', 'aria-label': `Copy the ${label.toLowerCase()} code`, onclick: () => copyPart(key) }, 'Copy');
    fields[key] = area;
    return h('div', { class: 'pg-embed-part' }, h('div', { class: 'pg-embed-head' }, h('label', { for: id }, label), copy), area, h('p', { class: 'pg-hint' }, hint));
  };
  const close = h('button', { type: 'button', class: 'pg-btn pg-embed-close', onclick: () => toggle(false) }, 'Close');
  const panel = h(
    'section',
    { class: 'pg-embed-panel', 'aria-label': 'Embed code', hidden: true },
    h('div', { class: 'pg-embed-head' }, h('h3', { class: 'pg-h' }, 'Embed this run'), close),
    part('element', 'Element', 'A module script and a tag: the run in any page. The site serving pglab must send Access-Control-Allow-Origin (scripts/serve.sh does).'),
    part('iframe', 'Iframe', 'For sites that cannot load modules; the two script lines make the frame as tall as its content.'),
    status,
  );
  const button = h('button', { type: 'button', class: 'pg-btn pg-embed-btn', 'aria-expanded': 'false', title: 'HTML for another page that shows this run: a <pglab-sim> element or an iframe.', onclick: () => toggle() }, 'Copy embed code');

  /** Fill the fields with the run's code now; false (and the reason shown) when there is none. */
  function fill() {
    const c = code();
    if (c.error) {
      for (const area of Object.values(fields)) area.value = '';
      status.textContent = c.error;
      return null;
    }
    fields.element.value = c.element;
    fields.iframe.value = c.iframe;
    return c;
  }

  async function copyPart(key) {
    const c = fill();
    if (!c) return;
    try {
      if (!navigator.clipboard?.writeText) throw new Error('no clipboard');
      await navigator.clipboard.writeText(c[key]);
      status.textContent = `${key === 'element' ? 'Element' : 'Iframe'} code copied`;
    } catch {
      fields[key].select();
      status.textContent = 'Copying was blocked: the code is selected, copy it with the keyboard';
    }
  }

  function toggle(open = panel.hidden) {
    panel.hidden = !open;
    button.setAttribute('aria-expanded', String(open));
    status.textContent = '';
    if (open) fill();
  }

  return { button, panel, toggle, fill };
}
