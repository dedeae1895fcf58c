// Reading aids for the article, applied by scripts/render-article.mjs at build time:
//
//   figures    <figure class="figure" data-figure="NAME"> ... {{slot}} ... </figure>
//              gets its SVG (scripts/article-figures.mjs, drawn from the CLI's numbers), a
//              "Figure N" label and id="figure-NAME"; each {{slot}} in it becomes the number,
//              as <span class="fig-num" data-slot="slot">. Runs before the math, so a caption
//              may hold TeX, but a {{slot}} must stand outside it (a <span> inside TeX is not TeX).
//   citations  [@key] or [@key1; @key2] becomes [n] linked to <li id="ref-key"> of the
//              reference list (n is its place in the list), each with an id; the reference gets
//              "↩" links back to every place that cites it.
//   glossary   [[term]] or [[term|shown text]] becomes a link to <dt id="term-TERM"> of the
//              glossary (<dl class="glossary">), described (aria-describedby) by a tooltip that
//              holds the <dd>'s definition: shown on hover and on keyboard focus, read by
//              screen readers as the link's description.
//   contents   a <nav id="contents"> listing every h2 of the page and the h3s of the article,
//              put first in the AFTER region (article.css makes it a sticky sidebar on wide
//              screens and a collapsible block on narrow ones).
// Each throws AidError (a RenderError in the renderer) with the file and what is wrong.

export class AidError extends Error {}

function lineOf(text, offset) {
  let line = 1;
  for (let i = 0; i < offset && i < text.length; i++) if (text.charCodeAt(i) === 10) line++;
  return line;
}
function stripTags(html) {
  return html.replace(/<math[\s\S]*?<\/math>/g, (m) => m.replace(/<[^>]*>/g, '')).replace(/<[^>]*>/g, '').replace(/\s+/g, ' ').trim();
}
const escAttr = (s) => s.replace(/&/g, '&amp;').replace(/"/g, '&quot;').replace(/</g, '&lt;');

/** Expand the figures of one fragment. `draw(name)` returns { svg, slots } (cached by the caller). */
export function expandFigures(src, file, draw, counter) {
  return src.replace(/<figure\b([^>]*)\bdata-figure="([^"]+)"([^>]*)>([\s\S]*?)<\/figure>/g, (whole, pre, name, post, inner, offset) => {
    const at = `${file}:${lineOf(src, offset)}`;
    let fig;
    try {
      fig = draw(name);
    } catch (err) {
      throw new AidError(`${at}: figure "${name}": ${err.message.split('\n')[0]}`);
    }
    if (!/<figcaption\b/.test(inner)) throw new AidError(`${at}: figure "${name}" has no <figcaption>`);
    const used = new Set();
    const caption = inner.replace(/\{\{\s*([a-zA-Z0-9]+)\s*\}\}/g, (_, slot) => {
      if (!(slot in fig.slots)) throw new AidError(`${at}: figure "${name}" has no number {{${slot}}} (it has ${Object.keys(fig.slots).join(', ')})`);
      used.add(slot);
      return `<span class="fig-num" data-slot="${slot}">${fig.slots[slot]}</span>`;
    });
    counter.n += 1;
    const n = counter.n;
    const labelled = caption.replace(/<figcaption\b([^>]*)>/, (t, a) => `<figcaption${a} id="figure-${name}-caption"><span class="fig-n">Figure ${n}.</span> `);
    return `<figure${pre}id="figure-${name}" data-figure="${name}"${post} aria-labelledby="figure-${name}-caption">\n<div class="fig-art">${fig.svg}</div>\n${labelled.trim()}\n</figure>`;
  });
}

/** The reference list: key -> { n, html } from <li id="ref-KEY"> inside <ol class="reference-list">. */
function references(html) {
  const list = html.match(/<ol class="reference-list">([\s\S]*?)<\/ol>/);
  if (!list) return null;
  const refs = new Map();
  let n = 0;
  for (const m of list[1].matchAll(/<li\b([^>]*)>/g)) {
    n += 1;
    const id = (m[1].match(/\sid="ref-([^"]+)"/) || [])[1];
    if (!id) throw new AidError(`reference ${n} has no id="ref-KEY"`);
    refs.set(id, { n, cites: [] });
  }
  return refs;
}

/** Link every [@key] in `regions` (name -> html) to the reference list; add the back-links. */
export function linkCitations(regions, used) {
  let refs = null;
  let home = null;
  for (const [name, html] of Object.entries(regions)) {
    const r = references(html);
    if (r) {
      if (refs) throw new AidError('two reference lists');
      refs = r;
      home = name;
    }
  }
  const pattern = /\[@([a-z0-9-]+(?:;\s*@[a-z0-9-]+)*)\]/gi;
  const out = { ...regions };
  for (const [name, html] of Object.entries(regions)) {
    out[name] = html.replace(pattern, (_, list) => {
      if (!refs) throw new AidError(`a citation [@${list}] but no <ol class="reference-list">`);
      const links = list.split(';').map((k) => {
        const key = k.trim().replace(/^@/, '');
        const ref = refs.get(key);
        if (!ref) throw new AidError(`citation [@${key}] names no reference (known: ${[...refs.keys()].join(', ')})`);
        const id = `cite-${key}-${ref.cites.length + 1}`;
        if (used.has(id)) throw new AidError(`id "${id}" is taken`);
        used.add(id);
        ref.cites.push(id);
        return `<a class="cite" id="${id}" href="#ref-${key}" aria-label="Reference ${ref.n}">${ref.n}</a>`;
      });
      return `<span class="cites">[${links.join(', ')}]</span>`;
    });
  }
  if (refs) {
    out[home] = out[home].replace(/(<li\b[^>]*\sid="ref-([^"]+)"[^>]*>)([\s\S]*?)<\/li>/g, (whole, open, key, body) => {
      const ref = refs.get(key);
      if (!ref.cites.length) return whole;
      const backs = ref.cites
        .map((id, i) => `<a class="ref-back" href="#${id}" aria-label="Back to citation ${i + 1} of reference ${ref.n}">↩${ref.cites.length > 1 ? `<sup>${i + 1}</sup>` : ''}</a>`)
        .join(' ');
      return `${open}${body} ${backs}</li>`;
    });
  }
  return { regions: out, refs };
}

/** Expand every [[term]] in `regions` into a link described by its glossary definition. */
export function linkGlossary(regions, used) {
  const defs = new Map();
  for (const html of Object.values(regions)) {
    const dl = html.match(/<dl class="glossary"[^>]*>([\s\S]*?)<\/dl>/);
    if (!dl) continue;
    for (const m of dl[1].matchAll(/<dt\b[^>]*\sid="term-([^"]+)"[^>]*>([\s\S]*?)<\/dt>\s*<dd\b[^>]*>([\s\S]*?)<\/dd>/g)) {
      defs.set(m[1], { title: stripTags(m[2]), html: m[3].trim(), count: 0 });
    }
  }
  const out = {};
  for (const [name, html] of Object.entries(regions)) {
    out[name] = html.replace(/\[\[([a-z-]+)(?:\|([^\]]+))?\]\]/g, (_, key, shown) => {
      const def = defs.get(key);
      if (!def) throw new AidError(`glossary term [[${key}]] has no <dt id="term-${key}"> in a <dl class="glossary"> (known: ${[...defs.keys()].join(', ')})`);
      def.count += 1;
      const tip = `gloss-${key}-${def.count}`;
      if (used.has(tip)) throw new AidError(`id "${tip}" is taken`);
      used.add(tip);
      // The definition's ids (if any) must not repeat on the page: drop them in the copy.
      const body = def.html.replace(/\sid="[^"]*"/g, '');
      return `<span class="gloss"><a class="gloss-term" href="#term-${key}" aria-describedby="${tip}">${shown ?? key.replace(/-/g, ' ')}</a><span class="gloss-tip" role="tooltip" id="${tip}"><span class="gloss-tip-title">${def.title}:</span> ${body}</span></span>`;
    });
  }
  return { regions: out, terms: defs };
}

/**
 * The table of contents of a rendered page: every <h2 id> in <main>, and under each the <h3 id>s
 * of the article regions until the next h2. Headings inside the nav itself are skipped.
 */
export function tableOfContents(page) {
  const main = page.match(/<main\b[^>]*>([\s\S]*)<\/main>/);
  const body = main ? main[1] : page;
  const items = [];
  const inArticle = (offset) => {
    const before = body.slice(0, offset);
    const open = before.lastIndexOf(':BEGIN -->');
    const close = before.lastIndexOf(':END -->');
    return open > close;
  };
  for (const m of body.matchAll(/<h([23])\b[^>]*\sid="([^"]+)"[^>]*>([\s\S]*?)<\/h\1>/g)) {
    const [, level, id, inner] = m;
    const label = stripTags(inner.replace(/<a class="heading-anchor"[\s\S]*?<\/a>/, ''));
    if (level === '2') items.push({ id, label, children: [] });
    else if (inArticle(m.index) && items.length) items[items.length - 1].children.push({ id, label });
  }
  const li = (it) => `<li><a href="#${escAttr(it.id)}">${it.label}</a>${it.children && it.children.length ? `<ol>${it.children.map(li).join('')}</ol>` : ''}</li>`;
  return {
    items,
    html: `<nav class="toc" id="contents" aria-labelledby="contents-title">\n<details class="toc-details">\n<summary class="toc-summary"><span class="toc-title" id="contents-title">Contents</span></summary>\n<ol class="toc-list">${items.map(li).join('')}</ol>\n</details>\n</nav>`,
  };
}
