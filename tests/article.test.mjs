// The explainer article: scripts/render-article.mjs on a stand-in page (no browser needed).
//   node --test tests/article.test.mjs
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, writeFileSync, readFileSync, cpSync, existsSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const RENDER = path.join(ROOT, 'scripts', 'render-article.mjs');
const SRC = path.join(ROOT, 'web', 'article');

// The real preset keys, read from the core when it is there (so a renamed preset fails here).
function presetKeys() {
  const file = path.join(ROOT, 'crates', 'pglab-core', 'src', 'preset.rs');
  if (existsSync(file)) {
    const m = readFileSync(file, 'utf8').match(/PRESET_NAMES:\s*\[&str;\s*\d+\]\s*=\s*\[([\s\S]*?)\]/);
    if (m) return [...m[1].matchAll(/"([^"]+)"/g)].map((x) => x[1]);
  }
  return ['true-gradient', 'compatible-critic', 'incompatible-critic', 'reinforce'];
}
const PRESETS = presetKeys();
const CRITICS = ['true', 'compatible', 'incompatible', 'sampled'];

const STAND_IN = `<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>stand-in</title>
</head>
<body>
<main>
  <!-- ARTICLE:BEFORE -->
  <section id="simulation">the simulation</section>
  <!-- ARTICLE:AFTER -->
</main>
</body>
</html>
`;

function tempDist(html = STAND_IN) {
  const dir = mkdtempSync(path.join(tmpdir(), 'pglab-article-'));
  writeFileSync(path.join(dir, 'index.html'), html);
  return dir;
}
function run(dist, ...extra) {
  return spawnSync(process.execPath, [RENDER, dist, '--quiet', ...extra], { encoding: 'utf8' });
}
function region(html, name) {
  const m = html.match(new RegExp(`<!-- ARTICLE:${name}:BEGIN -->([\\s\\S]*?)<!-- ARTICLE:${name}:END -->`));
  assert.ok(m, `region ${name} present`);
  return m[1];
}
function attrs(tag) {
  const out = {};
  for (const m of tag.matchAll(/([a-zA-Z_:][-a-zA-Z0-9_:.]*)(?:="([^"]*)")?/g)) out[m[1]] = m[2] ?? '';
  return out;
}
/** Visible text outside <math>, tags removed. */
function textOutsideMath(html) {
  return html
    .replace(/<math[\s\S]*?<\/math>/g, ' ')
    .replace(/<(script|style)[\s\S]*?<\/\1>/g, ' ')
    .replace(/<[^>]*>/g, ' ');
}

const dist = tempDist();
const result = run(dist);
const page = existsSync(path.join(dist, 'index.html')) ? readFileSync(path.join(dist, 'index.html'), 'utf8') : '';
const article = () => region(page, 'BEFORE') + region(page, 'AFTER');

test('the renderer succeeds on the stand-in page', () => {
  assert.equal(result.status, 0, `exit ${result.status}: ${result.stderr}`);
});

test('every marker is replaced by a rendered region', () => {
  assert.doesNotMatch(page, /<!--\s*ARTICLE:(BEFORE|AFTER|TOUR)\s*-->/);
  assert.match(region(page, 'BEFORE'), /<div class="article article-before">/);
  assert.match(region(page, 'AFTER'), /<div class="article article-after">/);
  // the simulation stays between the two regions
  const sim = page.indexOf('id="simulation"');
  assert.ok(page.indexOf('ARTICLE:BEFORE:END') < sim && sim < page.indexOf('ARTICLE:AFTER:BEGIN'));
  // no source comments leak into the page
  assert.doesNotMatch(article(), /<!--/);
});

test('title, one-line idea, executive summary and the other sections are present', () => {
  const before = region(page, 'BEFORE');
  const after = region(page, 'AFTER');
  assert.equal((before.match(/<h1[\s>]/g) || []).length, 1, 'exactly one h1');
  assert.match(before, /<p class="idea">/);
  assert.match(before, /<h2 id="try-it"/);
  // The summary and the reading levels follow the simulation: the first screen is the title,
  // the idea and the simulation, and it is not held up by laying out their math.
  for (const id of ['executive-summary', 'read-at-your-level', 'how-it-works', 'assessment', 'the-problem', 'the-key-idea', 'reinforce', 'limitations']) {
    assert.match(after, new RegExp(`<h[23] id="${id}"`), id);
  }
  for (const n of [1, 2, 3]) assert.match(after, new RegExp(`<div class="theorem" id="theorem-${n}">`), `Theorem ${n}`);
  // the tour sits right above the simulation (end of BEFORE), the levels below it
  assert.ok(before.includes('class="tour"') && !before.includes('class="level"'));
  assert.ok(after.indexOf('id="executive-summary"') < after.indexOf('class="level"'));
  assert.ok(after.indexOf('class="level"') < after.indexOf('id="how-it-works"'));
});

test('six reading levels, each a complete panel with a heading, all readable without JS', () => {
  const levels = [...page.matchAll(/<section class="level"([^>]*)>([\s\S]*?)<\/section>/g)];
  assert.equal(levels.length, 6);
  const expected = [/5-year-old/, /high schooler/i, /college student/i, /industry practitioner/i, /PhD candidate/, /peer researcher/i];
  levels.forEach(([, a, body], i) => {
    const at = attrs(a);
    assert.ok(at.id, 'panel has an id');
    assert.ok(at['data-level-label'], 'panel has a tab label');
    assert.ok(!('hidden' in at), 'panel not hidden in the static HTML');
    const h3 = body.match(/<h3 id="[^"]+">([\s\S]*?)<\/h3>/);
    assert.ok(h3, `panel ${at.id} has an h3`);
    assert.match(h3[1], expected[i]);
    assert.ok(textOutsideMath(body).split(/\s+/).filter(Boolean).length > 250, `${at.id} is a full explanation`);
    // an index link per panel for reading without JS
    assert.match(page, new RegExp(`<a href="#${at.id}">`));
  });
  // lower levels carry a worked example with numbers; upper levels carry the theorems
  assert.match(levels[0][2], /one<\/strong> whole cookie/);
  assert.match(levels[1][2], /worked-example/);
  for (const i of [4, 5]) assert.match(levels[i][2], /compatib/);
  assert.match(levels[4][2], /Theorem 3/);
  assert.match(levels[5][2], /natural gradient/i);
});

test('every formula is rendered to MathML: no $ delimiters or raw TeX left', () => {
  const html = article();
  const maths = html.match(/<math[\s>]/g) || [];
  assert.ok(maths.length > 150, `${maths.length} formulas`);
  const text = textOutsideMath(html);
  assert.ok(!text.includes('$'), `leftover $: ...${text.slice(Math.max(0, text.indexOf('$') - 60), text.indexOf('$') + 60)}...`);
  const tex = text.match(/\\[a-zA-Z]+/);
  assert.equal(tex, null, `raw TeX outside math: ${tex && tex[0]}`);
  // the number of formulas matches the sources
  let expected = 0;
  for (const f of ['before.html', 'tour.html', 'after.html']) {
    const src = readFileSync(path.join(SRC, f), 'utf8').replace(/<!--[\s\S]*?-->/g, '');
    const display = src.match(/\$\$[\s\S]*?\$\$/g) || [];
    const inline = src.replace(/\$\$[\s\S]*?\$\$/g, '').replace(/\\\$/g, '').match(/\$[^$]+\$/g) || [];
    expected += display.length + inline.length;
  }
  assert.equal(maths.length, expected);
  // display math is wrapped so it can scroll sideways on a phone
  const displays = html.match(/<math display="block"/g) || [];
  const wrapped = html.match(/<span class="math-display"><math display="block"/g) || [];
  assert.ok(displays.length > 20);
  assert.equal(wrapped.length, displays.length);
});

test('heading ids are unique across the page and each heading has a # anchor', () => {
  const ids = [...page.matchAll(/\sid="([^"]+)"/g)].map((m) => m[1]);
  const dupes = ids.filter((id, i) => ids.indexOf(id) !== i);
  assert.deepEqual(dupes, []);
  const headings = [...article().matchAll(/<h([1-4])([^>]*)>([\s\S]*?)<\/h\1>/g)];
  assert.ok(headings.length > 30);
  for (const [, level, a, inner] of headings) {
    const id = attrs(a).id;
    assert.ok(id, `h${level} has an id: ${inner.slice(0, 40)}`);
    assert.ok(inner.includes(`<a class="heading-anchor" href="#${id}"`), `anchor for #${id}`);
  }
});

test('every tour button names a known action with a real preset or critic', () => {
  const buttons = [...region(page, 'BEFORE').matchAll(/<button\b([^>]*)>([\s\S]*?)<\/button>/g)];
  const tour = buttons.filter(([, a]) => /data-tour-/.test(a));
  assert.ok(tour.length >= 5);
  const seen = { presets: new Set(), critics: new Set(), baseline: new Set(), compare: [] };
  for (const [, a, label] of tour) {
    const at = attrs(a);
    assert.equal(at.type, 'button');
    assert.ok(label.trim().length > 5, 'button has a readable label');
    const keys = Object.keys(at).filter((k) => k.startsWith('data-tour-'));
    for (const k of keys) assert.ok(['data-tour-preset', 'data-tour-critic', 'data-tour-baseline', 'data-tour-compare', 'data-tour-play'].includes(k), `known attribute ${k}`);
    assert.ok(keys.some((k) => k !== 'data-tour-play'), 'at least one action besides play');
    if ('data-tour-preset' in at) {
      assert.ok(PRESETS.includes(at['data-tour-preset']), `preset ${at['data-tour-preset']}`);
      seen.presets.add(at['data-tour-preset']);
    }
    if ('data-tour-critic' in at) {
      assert.ok(CRITICS.includes(at['data-tour-critic']), `critic ${at['data-tour-critic']}`);
      seen.critics.add(at['data-tour-critic']);
    }
    if ('data-tour-baseline' in at) {
      assert.ok(['on', 'off'].includes(at['data-tour-baseline']));
      seen.baseline.add(at['data-tour-baseline']);
    }
    if ('data-tour-compare' in at) {
      const list = at['data-tour-compare'].split(',');
      assert.ok(list.length >= 2 && list.length <= 4);
      for (const k of list) assert.ok(PRESETS.includes(k), `compare preset ${k}`);
      seen.compare.push(list.join(','));
    }
    if ('data-tour-play' in at) assert.ok(['true', 'false'].includes(at['data-tour-play']));
  }
  // the tour's story: incompatible stalls, switch to compatible, step exact pair together, REINFORCE baseline off then on
  assert.ok(seen.presets.has('incompatible-critic') && seen.presets.has('reinforce'));
  assert.ok(seen.critics.has('compatible'));
  assert.ok(seen.compare.includes('true-gradient,compatible-critic'));
  assert.deepEqual([...seen.baseline].sort(), ['off', 'on']);
});

test('assets are copied and linked, and a second run changes nothing', () => {
  assert.ok(existsSync(path.join(dist, 'article', 'article.css')));
  assert.ok(existsSync(path.join(dist, 'article', 'article.js')));
  assert.match(page, /<link rel="stylesheet" href="article\/article.css">/);
  assert.match(page, /<script type="module" src="article\/article.js"><\/script>/);
  assert.doesNotMatch(page, /https?:\/\/[^"'\s]*\.(css|js|woff2?)/, 'nothing loads from outside the origin');
  const again = run(dist);
  assert.equal(again.status, 0, again.stderr);
  assert.equal(readFileSync(path.join(dist, 'index.html'), 'utf8'), page);
});

test('an optional ARTICLE:TOUR marker moves the tour there', () => {
  const dir = tempDist(STAND_IN.replace('  <section id="simulation">', '  <!-- ARTICLE:TOUR -->\n  <section id="simulation">'));
  const r = run(dir);
  assert.equal(r.status, 0, r.stderr);
  const html = readFileSync(path.join(dir, 'index.html'), 'utf8');
  assert.match(region(html, 'TOUR'), /id="try-it"/);
  assert.doesNotMatch(region(html, 'BEFORE'), /id="try-it"/);
  rmSync(dir, { recursive: true, force: true });
});

test('a broken formula fails loudly, naming the file and the TeX', () => {
  const src = mkdtempSync(path.join(tmpdir(), 'pglab-article-src-'));
  cpSync(SRC, src, { recursive: true });
  const file = path.join(src, 'after.html');
  writeFileSync(file, readFileSync(file, 'utf8').replace('<h3 id="the-problem">', '<p>Broken: $\\frac{a$.</p>\n<h3 id="the-problem">'));
  const dir = tempDist();
  const before = readFileSync(path.join(dir, 'index.html'), 'utf8');
  const r = run(dir, '--src', src);
  assert.notEqual(r.status, 0);
  assert.match(r.stderr, /after\.html:\d+/);
  assert.match(r.stderr, /bad TeX \$\\frac\{a\$/);
  assert.equal(readFileSync(path.join(dir, 'index.html'), 'utf8'), before, 'page untouched on failure');
  // an unbalanced dollar fails too
  writeFileSync(file, readFileSync(path.join(SRC, 'after.html'), 'utf8') + '\n<p>costs $5</p>\n');
  const r2 = run(dir, '--src', src);
  assert.notEqual(r2.status, 0);
  assert.match(r2.stderr, /after\.html:\d+: unbalanced \$/);
  rmSync(src, { recursive: true, force: true });
  rmSync(dir, { recursive: true, force: true });
});

test('no inline style is left: temml\'s become classes that article.css defines', () => {
  const tags = page.replace(/<!--[\s\S]*?-->/g, '').match(/<[a-zA-Z][^>]*>/g);
  const styled = tags.filter((t) => /\sstyle\s*=/i.test(t.replace(/"[^"]*"/g, '""')));
  assert.deepEqual(styled, [], 'the page\'s Content-Security-Policy refuses style attributes');
  assert.doesNotMatch(page, /<style[\s>]/);
  const css = readFileSync(path.join(SRC, 'article.css'), 'utf8');
  for (const cls of ['tml-style-block', 'tml-style-depth0', 'tml-style-pad0']) {
    assert.ok(page.includes(cls), `${cls} is used`);
    assert.match(css, new RegExp(`\\.${cls} \\{`), `article.css styles .${cls}`);
  }
  // Display math keeps its class next to the new one.
  assert.match(page, /<math display="block" class="tml-display tml-style-block">/);
});

test('an inline style the page\'s policy would refuse fails loudly', () => {
  const src = mkdtempSync(path.join(tmpdir(), 'pglab-article-src-'));
  cpSync(SRC, src, { recursive: true });
  const file = path.join(src, 'after.html');
  const original = readFileSync(path.join(SRC, 'after.html'), 'utf8');
  const dir = tempDist();
  // temml writes a style with no class yet (\color becomes style="color:...").
  writeFileSync(file, `${original}\n<p>Red: $\\color{red}{x}$.</p>\n`);
  const r = run(dir, '--src', src);
  assert.notEqual(r.status, 0);
  assert.match(r.stderr, /after\.html:\d+: \$\\color\{red\}\{x\}\$: temml writes style="color:#ff0000;"/);
  // A style attribute, a <style> element or an inline script written in a source fragment.
  for (const [html, what] of [
    ['<p style="color: red">red</p>', /after\.html:\d+: an inline style attribute/],
    ['<p>text</p><style>p { color: red; }</style>', /after\.html:\d+: a <style> element/],
    ['<script>alert(1)</script>', /after\.html:\d+: an inline <script>/],
    ['<button type="button" onclick="go()">Go</button>', /after\.html:\d+: an inline onclick attribute/],
  ]) {
    writeFileSync(file, `${original}\n${html}\n`);
    const bad = run(dir, '--src', src);
    assert.notEqual(bad.status, 0, html);
    assert.match(bad.stderr, what, html);
  }
  // Attribute values that merely mention "style=" are fine.
  writeFileSync(file, `${original}\n<p title="a style=x b onload=y">fine</p>\n`);
  const ok = run(dir, '--src', src);
  assert.equal(ok.status, 0, ok.stderr);
  // An inline style in the page around the article fails too.
  const shell = tempDist(STAND_IN.replace('<section id="simulation">', '<section id="simulation" style="color: red">'));
  const r2 = run(shell);
  assert.notEqual(r2.status, 0);
  assert.match(r2.stderr, /index\.html:\d+: an inline style attribute/);
  for (const d of [src, dir, shell]) rmSync(d, { recursive: true, force: true });
});

test('a missing marker fails loudly, naming the page and the marker', () => {
  const dir = tempDist(STAND_IN.replace('<!-- ARTICLE:AFTER -->', ''));
  const r = run(dir);
  assert.notEqual(r.status, 0);
  assert.match(r.stderr, /index\.html: marker <!-- ARTICLE:AFTER --> not found/);
  rmSync(dir, { recursive: true, force: true });
});

test('cleanup', () => rmSync(dist, { recursive: true, force: true }));
