#!/usr/bin/env node
// Render the explainer article into a built page.
//
//   node scripts/render-article.mjs DIST [--src DIR] [--pglab CLI] [--quiet]
//
// Reads DIST/index.html and fills its article regions with the fragments in web/article/
// (or --src DIR): TeX between $...$ (inline) and $$...$$ (display) becomes MathML via temml,
// headings get ids and visible "#" anchor links, and HTML comments in the sources are dropped.
// Figures, citations, glossary terms and the table of contents are scripts/article-aids.mjs's
// (see there for their syntax); the figures are drawn from the native CLI (--pglab, else
// $PGLAB_CLI, else target/release/pglab), so the numbers in them are the core's.
//
// Marker contract (each marker is an HTML comment on a line of its own in DIST/index.html):
//   <!-- ARTICLE:BEFORE -->  required: title, one-line idea, executive summary, the six reading
//                            levels and, unless ARTICLE:TOUR is present, the "Try it" tour last,
//                            so that the tour sits right above the simulation.
//   <!-- ARTICLE:TOUR -->    optional: where the "Try it" tour goes, if the page wants it apart.
//   <!-- ARTICLE:AFTER -->   required: "How it works", the assessment and the references.
// Each marker line is replaced by <!-- ARTICLE:NAME:BEGIN --> ... <!-- ARTICLE:NAME:END -->;
// on a later run the text between BEGIN and END is replaced again, so the script is idempotent.
// It also copies article.css and article.js to DIST/article/ and, if the page does not already
// reference them, adds <link rel="stylesheet" href="article/article.css"> and
// <script type="module" src="article/article.js"> to the head. Nothing loads from outside the
// origin: the math is plain MathML, rendered natively by the browser.
//
// The page runs under a Content-Security-Policy without 'unsafe-inline', which refuses style
// attributes: the few inline styles temml writes become classes (STYLE_CLASSES, with their
// rules in article.css), and no style attribute, <style> element or inline script may remain.
//
// Failures are loud: a missing marker, a formula temml cannot parse, an unbalanced $, math in
// an attribute, an id that clashes, an inline style temml writes that has no class yet, or
// anything inline the policy refuses print "render-article: FILE:LINE: ..." and exit 1.

import { readFileSync, writeFileSync, renameSync, mkdirSync, copyFileSync, existsSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import temml from 'temml';
import { drawFigures } from './article-figures.mjs';
import { AidError, expandFigures, linkCitations, linkGlossary, tableOfContents } from './article-aids.mjs';

const HERE = path.dirname(fileURLToPath(import.meta.url));
const DEFAULT_SRC = path.resolve(HERE, '..', 'web', 'article');
/** The native CLI the figures are drawn from (scripts/build.sh builds it first). */
const DEFAULT_CLI = process.env.PGLAB_CLI || path.resolve(HERE, '..', 'target', 'release', 'pglab');

/** Source fragments, in order, for each region. */
export const FRAGMENTS = { BEFORE: ['before.html'], TOUR: ['tour.html'], AFTER: ['after.html'] };
/** Static files copied next to the page. */
export const ASSETS = ['article.css', 'article.js'];

/** Notation shared by every formula. */
const MACROS = {
  '\\E': '\\mathbb{E}',
  '\\dd': '\\partial',
};

/**
 * The inline styles temml writes, each as the class that replaces it; the rules are in
 * article.css. Keys are the declarations with white space removed.
 */
export const STYLE_CLASSES = {
  'display:blockmath;': 'tml-style-block', // <math display="block">
  'math-depth:0;': 'tml-style-depth0', // accents such as \hat, \bar
  'padding-left:0em;padding-right:0em;': 'tml-style-pad0', // the outer cells of aligned
};

export class RenderError extends Error {}

function lineOf(text, offset) {
  let line = 1;
  for (let i = 0; i < offset && i < text.length; i++) if (text.charCodeAt(i) === 10) line++;
  return line;
}

/**
 * Replace each style attribute in temml's `mathml` by its class in STYLE_CLASSES. An inline
 * style with no class throws: `what()` names the formula.
 */
export function stylesToClasses(mathml, what) {
  return mathml.replace(/<[a-zA-Z][^>]*>/g, (tag) => {
    const style = tag.match(/\sstyle="([^"]*)"/);
    if (!style) return tag;
    const key = style[1].replace(/\s+/g, '');
    const cls = STYLE_CLASSES[key];
    if (!cls) {
      throw new RenderError(`${what()}: temml writes style="${style[1]}", which the page's Content-Security-Policy refuses (add a class for it to STYLE_CLASSES and article.css)`);
    }
    const bare = tag.replace(style[0], '');
    return /\sclass="/.test(bare) ? bare.replace(/\sclass="([^"]*)"/, (_, c) => ` class="${c} ${cls}"`) : bare.replace(/^<[a-zA-Z]+/, (t) => `${t} class="${cls}"`);
  });
}

/**
 * Throw if `html` holds anything inline that a Content-Security-Policy without
 * 'unsafe-inline' refuses: a style attribute, a <style> element, an inline script or an
 * on* event handler attribute. Comments are skipped. `file` is only used in messages.
 */
export function assertNothingInline(html, file) {
  const tags = /<!--[\s\S]*?-->|<([a-zA-Z][a-zA-Z0-9-]*)((?:[\s/][^>]*)?)>/g;
  for (let m; (m = tags.exec(html)); ) {
    const [whole, name, attrs = ''] = m;
    if (!name) continue;
    const at = () => `${file}:${lineOf(html, m.index)}`;
    const tag = name.toLowerCase();
    if (tag === 'style') throw new RenderError(`${at()}: a <style> element, which the page's Content-Security-Policy refuses (use a stylesheet)`);
    if (tag === 'script' && !/\ssrc=/i.test(attrs) && !/\stype="application\/(ld\+)?json"/i.test(attrs)) {
      throw new RenderError(`${at()}: an inline <script>, which the page's Content-Security-Policy refuses (use a file)`);
    }
    const attr = attrs.replace(/"[^"]*"|'[^']*'/g, '""').match(/\s(style|on[a-z]+)\s*=/i);
    if (attr) {
      throw new RenderError(`${at()}: an inline ${attr[1]} attribute, which the page's Content-Security-Policy refuses: ${whole.slice(0, 120)}`);
    }
  }
}

function decodeEntities(tex) {
  return tex
    .replace(/&lt;/g, '<')
    .replace(/&gt;/g, '>')
    .replace(/&nbsp;/g, ' ')
    .replace(/&amp;/g, '&');
}

function stripTags(html) {
  return html.replace(/<math[\s\S]*?<\/math>/g, ' ').replace(/<[^>]*>/g, '').replace(/&[a-z#0-9]+;/gi, ' ');
}

function slugify(text) {
  const slug = stripTags(text)
    .toLowerCase()
    .normalize('NFKD')
    .replace(/[\u0300-\u036f]/g, '')
    .replace(/[^a-z0-9]+/g, '-')
    .replace(/^-+|-+$/g, '');
  return slug || 'section';
}

/**
 * Render the math of one fragment. `file` is only used in messages.
 * Protected elements (pre, code, script, style) and comments are left alone or dropped.
 */
export function renderMath(src, file) {
  const where = (offset) => `${file}:${lineOf(src, offset)}`;
  const token =
    /<!--[\s\S]*?-->|<(pre|code|script|style|textarea)\b[\s\S]*?<\/\1\s*>|\$\$([\s\S]*?)\$\$|\\\$|\$((?:\\[\s\S]|[^$\\])*?)\$|\$/g;
  let out = '';
  let last = 0;
  let count = 0;
  for (let m; (m = token.exec(src)); ) {
    out += src.slice(last, m.index);
    last = token.lastIndex;
    const [whole, protectedTag, display, inline] = m;
    if (whole.startsWith('<!--')) {
      out += '\n'.repeat((whole.match(/\n/g) || []).length); // keep the line count honest
      continue;
    }
    if (protectedTag) {
      out += whole;
      continue;
    }
    if (whole === '\\$') {
      out += '&#36;';
      continue;
    }
    if (whole === '$') throw new RenderError(`${where(m.index)}: unbalanced $ (no closing delimiter)`);
    const displayMode = display !== undefined;
    const tex = displayMode ? display : inline;
    if (!tex.trim()) throw new RenderError(`${where(m.index)}: empty formula ${JSON.stringify(whole)}`);
    if (!displayMode && /\n[ \t]*\n/.test(tex)) {
      throw new RenderError(`${where(m.index)}: unbalanced $ (inline formula spans a blank line): ${JSON.stringify(whole.slice(0, 60))}`);
    }
    // `out` holds everything before this formula with earlier formulas already rendered, so a
    // '<' written inside TeX cannot confuse this test.
    if (out.lastIndexOf('<') > out.lastIndexOf('>')) {
      throw new RenderError(`${where(m.index)}: math inside a tag or attribute: ${JSON.stringify(whole)}`);
    }
    let mathml;
    try {
      mathml = temml.renderToString(decodeEntities(tex).trim(), {
        displayMode,
        wrap: 'none',
        throwOnError: true,
        macros: { ...MACROS },
        strict: false,
      });
    } catch (err) {
      const msg = String(err && err.message ? err.message : err).split('\n')[0].trim();
      throw new RenderError(`${where(m.index)}: bad TeX ${whole.replace(/\s+/g, ' ')} (${msg})`);
    }
    mathml = stylesToClasses(mathml, () => `${where(m.index)}: ${whole.replace(/\s+/g, ' ').slice(0, 80)}`);
    count++;
    if (displayMode) {
      out += `<span class="math-display">${mathml}</span>`;
      continue;
    }
    // No orphaned punctuation: a line may break between an inline formula and the comma or
    // bracket beside it, so those go into one unbreakable span with the formula.
    const after = src.slice(last).match(/^[,.;:!?)\]\u2019\u201d]+/);
    const before = out.match(/[(\[\u2018\u201c]+$/);
    if (after || before) {
      if (after) {
        last += after[0].length;
        token.lastIndex = last;
      }
      if (before) out = out.slice(0, -before[0].length);
      out += `<span class="math-punct">${before ? before[0] : ''}${mathml}${after ? after[0] : ''}</span>`;
    } else {
      out += mathml;
    }
  }
  out += src.slice(last);
  return { html: out, count };
}

/** Give every h1-h4 an id (kept if given) and a visible anchor link; return the ids. */
export function anchorHeadings(html, file, used) {
  const ids = [];
  const result = html.replace(/<h([1-4])(\s[^>]*)?>([\s\S]*?)<\/h\1>/g, (whole, level, attrs = '', inner) => {
    let id = (attrs.match(/\sid="([^"]+)"/) || [])[1];
    if (id) {
      if (used.has(id)) throw new RenderError(`${file}: duplicate id "${id}" on an h${level}`);
    } else {
      const base = slugify(inner);
      id = base;
      for (let n = 2; used.has(id); n++) id = `${base}-${n}`;
      attrs = ` id="${id}"${attrs}`;
    }
    used.add(id);
    ids.push(id);
    if (inner.includes('class="heading-anchor"')) return whole;
    const label = stripTags(inner).replace(/\s+/g, ' ').trim().replace(/"/g, '&quot;');
    return `<h${level}${attrs}>${inner} <a class="heading-anchor" href="#${id}" aria-label="Link to “${label}”">#</a></h${level}>`;
  });
  return { html: result, ids };
}

function collectIds(html) {
  const ids = [];
  for (const m of html.matchAll(/\sid="([^"]+)"/g)) ids.push(m[1]);
  return ids;
}

/** Render every region from the source directory. Returns {BEFORE, TOUR, AFTER, formulas}. */
export function renderRegions(srcDir, { withTour, cli = DEFAULT_CLI }) {
  const used = new Set();
  const regions = {};
  let formulas = 0;
  // Figures are drawn once each, on first use, from the CLI's output (scripts/article-figures.mjs).
  const drawn = new Map();
  const draw = (name) => {
    if (!drawn.has(name)) {
      if (!existsSync(cli)) throw new Error(`the CLI ${cli} is not built (cargo build --release -p pglab-cli, or set PGLAB_CLI)`);
      drawn.set(name, drawFigures(cli, [name])[name]);
    }
    return drawn.get(name);
  };
  const figureCount = { n: 0 };
  for (const [name, files] of Object.entries(FRAGMENTS)) {
    const parts = [];
    for (const f of files) {
      const file = path.join(srcDir, f);
      if (!existsSync(file)) throw new RenderError(`${file}: source fragment not found`);
      let source;
      try {
        source = expandFigures(readFileSync(file, 'utf8'), file, draw, figureCount);
      } catch (err) {
        if (err instanceof AidError) throw new RenderError(err.message);
        throw err;
      }
      const { html, count } = renderMath(source, file);
      assertNothingInline(html, file);
      formulas += count;
      const prior = new Set(used);
      const anchored = anchorHeadings(html, file, used);
      const seen = new Set();
      for (const id of collectIds(anchored.html)) {
        if (seen.has(id) || (prior.has(id) && !anchored.ids.includes(id))) {
          throw new RenderError(`${file}: duplicate id "${id}"`);
        }
        seen.add(id);
        used.add(id);
      }
      parts.push(anchored.html.replace(/\n{3,}/g, '\n\n').trim());
    }
    regions[name] = parts.join('\n');
  }
  try {
    Object.assign(regions, linkCitations(regions, used).regions);
    Object.assign(regions, linkGlossary(regions, used).regions);
  } catch (err) {
    if (err instanceof AidError) throw new RenderError(`${srcDir}: ${err.message}`);
    throw err;
  }
  const wrap = (name, body) => `<div class="article article-${name.toLowerCase()}">\n${body}\n</div>`;
  const out = { formulas, ids: used, figures: figureCount.n };
  if (withTour) {
    out.BEFORE = wrap('BEFORE', regions.BEFORE);
    out.TOUR = wrap('TOUR', regions.TOUR);
  } else {
    out.BEFORE = wrap('BEFORE', `${regions.BEFORE}\n${regions.TOUR}`);
  }
  out.AFTER = wrap('AFTER', regions.AFTER);
  return out;
}

function markerRe(name) {
  return new RegExp(`^([ \\t]*)<!--\\s*ARTICLE:${name}\\s*-->[ \\t]*$`, 'm');
}
function regionRe(name) {
  return new RegExp(`<!-- ARTICLE:${name}:BEGIN -->[\\s\\S]*?<!-- ARTICLE:${name}:END -->`);
}
function hasRegion(page, name) {
  return markerRe(name).test(page) || regionRe(name).test(page);
}

function fillRegion(page, name, body, pagePath) {
  const block = `<!-- ARTICLE:${name}:BEGIN -->\n${body}\n<!-- ARTICLE:${name}:END -->`;
  const marker = markerRe(name);
  const bare = page.match(new RegExp(`<!--\\s*ARTICLE:${name}\\s*-->`, 'g')) || [];
  if (bare.length > 1) throw new RenderError(`${pagePath}: marker <!-- ARTICLE:${name} --> appears ${bare.length} times`);
  if (marker.test(page)) return page.replace(marker, (_, indent) => indent + block);
  const region = regionRe(name);
  if (region.test(page)) return page.replace(region, () => block);
  if (bare.length) throw new RenderError(`${pagePath}: marker <!-- ARTICLE:${name} --> must be on a line of its own`);
  throw new RenderError(`${pagePath}: marker <!-- ARTICLE:${name} --> not found (expected a line "<!-- ARTICLE:${name} -->")`);
}

function injectHead(page) {
  const tags = [];
  if (!/href="(\.\/)?article\/article\.css"/.test(page)) tags.push('<link rel="stylesheet" href="article/article.css">');
  if (!/src="(\.\/)?article\/article\.js"/.test(page)) tags.push('<script type="module" src="article/article.js"></script>');
  if (!tags.length) return page;
  const text = tags.join('\n');
  if (/<\/head>/i.test(page)) return page.replace(/<\/head>/i, `${text}\n</head>`);
  if (/<\/title>/i.test(page)) return page.replace(/<\/title>/i, (t) => `${t}\n${text}`);
  if (/<body[\s>]/i.test(page)) return page.replace(/<body[\s>]/i, (t) => `${text}\n${t}`);
  return page.replace(/<!-- ARTICLE:BEFORE:BEGIN -->/, (t) => `${text}\n${t}`);
}

/** Render into DIST. Returns a summary; throws RenderError on any problem. */
export function render(dist, { src = DEFAULT_SRC, cli = DEFAULT_CLI } = {}) {
  const pagePath = path.join(dist, 'index.html');
  if (!existsSync(pagePath)) throw new RenderError(`${pagePath}: not found (run the build first)`);
  let page = readFileSync(pagePath, 'utf8');
  assertNothingInline(page, pagePath);
  for (const name of ['BEFORE', 'AFTER']) {
    if (!hasRegion(page, name)) fillRegion(page, name, '', pagePath); // throws the precise message
  }
  const withTour = hasRegion(page, 'TOUR');
  const regions = renderRegions(src, { withTour, cli });

  // Ids in the article must not clash with ids elsewhere on the page.
  let rest = page;
  for (const name of ['BEFORE', 'TOUR', 'AFTER']) rest = rest.replace(regionRe(name), '').replace(markerRe(name), '');
  for (const id of collectIds(rest)) {
    if (regions.ids.has(id)) throw new RenderError(`${pagePath}: id "${id}" is used by the page and by the article`);
  }

  for (const name of ['BEFORE', 'TOUR', 'AFTER']) {
    if (name === 'TOUR' && !withTour) continue;
    page = fillRegion(page, name, regions[name], pagePath);
  }
  // The contents come last, from the page as filled: they list the page's own sections too.
  if (regions.ids.has('contents')) throw new RenderError(`${src}: id "contents" is the table of contents' own`);
  const toc = tableOfContents(page);
  page = page.replace('<div class="article article-after">\n', (t) => `${t}${toc.html}\n`);
  page = injectHead(page);
  // The shell and each fragment were checked; this holds the renderer itself to it.
  assertNothingInline(page, `${pagePath} (as rendered)`);

  const assetDir = path.join(dist, 'article');
  mkdirSync(assetDir, { recursive: true });
  for (const asset of ASSETS) {
    const from = path.join(src, asset);
    const to = path.join(assetDir, asset);
    if (!existsSync(from)) throw new RenderError(`${from}: asset not found`);
    if (path.resolve(from) !== path.resolve(to)) copyFileSync(from, to);
  }

  const tmp = `${pagePath}.tmp-${process.pid}`;
  writeFileSync(tmp, page);
  renameSync(tmp, pagePath);
  return { page: pagePath, formulas: regions.formulas, headings: regions.ids.size, figures: regions.figures, contents: toc.items.length, tour: withTour ? 'TOUR' : 'BEFORE' };
}

function main(argv) {
  const args = argv.slice(2);
  let dist;
  let src = DEFAULT_SRC;
  let quiet = false;
  let cli = DEFAULT_CLI;
  for (let i = 0; i < args.length; i++) {
    const a = args[i];
    if (a === '--src') src = path.resolve(args[++i] ?? '');
    else if (a === '--pglab') cli = path.resolve(args[++i] ?? '');
    else if (a === '--quiet') quiet = true;
    else if (a === '-h' || a === '--help') {
      console.log('usage: node scripts/render-article.mjs DIST [--src DIR] [--pglab CLI] [--quiet]');
      return 0;
    } else if (a.startsWith('-')) {
      console.error(`render-article: unknown option ${a} (accepts --src DIR, --pglab CLI, --quiet)`);
      return 2;
    } else if (dist === undefined) dist = a;
    else {
      console.error(`render-article: unexpected argument ${a}`);
      return 2;
    }
  }
  if (dist === undefined) {
    console.error('usage: node scripts/render-article.mjs DIST [--src DIR] [--pglab CLI] [--quiet]');
    return 2;
  }
  try {
    const t0 = process.hrtime.bigint();
    const r = render(path.resolve(dist), { src, cli });
    const ms = Number(process.hrtime.bigint() - t0) / 1e6;
    if (!quiet) {
      console.log(`render-article: ${r.page}: ${r.formulas} formulas, ${r.figures} figures, ${r.headings} ids, ${r.contents} contents entries, tour in ${r.tour} (${ms.toFixed(0)} ms)`);
    }
    return 0;
  } catch (err) {
    if (err instanceof RenderError) {
      console.error(`render-article: ${err.message}`);
      return 1;
    }
    throw err;
  }
}

if (process.argv[1] && path.resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  process.exitCode = main(process.argv);
}
