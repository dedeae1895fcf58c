// The explainer article: scripts/render-article.mjs on a stand-in page (no browser needed).
//   node --test tests/article.test.mjs
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, writeFileSync, readFileSync, cpSync, existsSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { execFileSync } from 'node:child_process';
import { buildCli, cli, PGLAB } from './helpers/reference.mjs';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const RENDER = path.join(ROOT, 'scripts', 'render-article.mjs');
const SRC = path.join(ROOT, 'web', 'article');

// The real preset keys and titles, read from the core (so a renamed preset fails here).
const PRESET_RS = readFileSync(path.join(ROOT, 'crates', 'pglab-core', 'src', 'settings', 'preset.rs'), 'utf8');
function presetKeys() {
  const m = PRESET_RS.match(/PRESET_NAMES:\s*\[&str;\s*\d+\]\s*=\s*\[([\s\S]*?)\]/);
  assert.ok(m, 'PRESET_NAMES found in crates/pglab-core/src/settings/preset.rs');
  return [...m[1].matchAll(/"([^"]+)"/g)].map((x) => x[1]);
}
function presetTitles() {
  const titles = new Map();
  for (const m of PRESET_RS.matchAll(/classic\(\s*"([^"]+)",\s*"([^"]+)"/g)) titles.set(m[1], m[2]);
  for (const m of PRESET_RS.matchAll(/name:\s*"([^"]+)",\s*title:\s*"([^"]+)"/g)) titles.set(m[1], m[2]);
  return titles;
}
const PRESETS = presetKeys();
const TITLES = presetTitles();
// The estimator names the core accepts, and the lists article.js validates tour buttons with.
const CORE_CRITICS = [...readFileSync(path.join(ROOT, 'crates', 'pglab-core', 'src', 'estimators', 'mod.rs'), 'utf8').matchAll(/Critic::\w+ => "(\w+)"/g)].map((m) => m[1]);
const ARTICLE_JS = readFileSync(path.join(SRC, 'article.js'), 'utf8');
function jsList(name) {
  const m = ARTICLE_JS.match(new RegExp(`const ${name} = \\[([\\s\\S]*?)\\];`));
  assert.ok(m, `article.js declares ${name}`);
  return [...m[1].matchAll(/'([^']+)'/g)].map((x) => x[1]);
}
const CRITICS = jsList('CRITICS');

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
  const count = (src) => {
    const display = src.match(/\$\$[\s\S]*?\$\$/g) || [];
    const inline = src.replace(/\$\$[\s\S]*?\$\$/g, '').replace(/\\\$/g, '').match(/\$[^$]+\$/g) || [];
    return display.length + inline.length;
  };
  const sources = ['before.html', 'tour.html', 'after.html'].map((f) => readFileSync(path.join(SRC, f), 'utf8').replace(/<!--[\s\S]*?-->/g, ''));
  for (const src of sources) expected += count(src);
  // Each glossary term used in the text, [[term]] or [[term|text]], carries a copy of its
  // definition (the tooltip), formulas and all.
  const all = sources.join('\n');
  for (const m of all.matchAll(/<dt id="term-([a-z-]+)">[\s\S]*?<\/dt>\s*<dd>([\s\S]*?)<\/dd>/g)) {
    const uses = all.split(`[[${m[1]}`).length - 1;
    expected += uses * count(m[2]);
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
    for (const k of keys) assert.ok(['data-tour-preset', 'data-tour-advance', 'data-tour-critic', 'data-tour-baseline', 'data-tour-compare', 'data-tour-select', 'data-tour-speed', 'data-tour-until', 'data-tour-play', 'data-tour-cite'].includes(k), `known attribute ${k}`);
    assert.ok(keys.some((k) => k !== 'data-tour-play'), 'at least one action besides play');
    // Every step sets up its own run (a preset or a compare pair) and pauses at a named step.
    assert.ok('data-tour-preset' in at || 'data-tour-compare' in at, `${label}: sets up its run`);
    assert.match(at['data-tour-until'] ?? '', /^\d+$/, `${label}: pauses at a step`);
    if ('data-tour-speed' in at) assert.ok(Number(at['data-tour-speed']) >= 1 && Number(at['data-tour-speed']) <= 10, `${label}: speed`);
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
  // the tour's story: incompatible stalls, switch to compatible, step the exact pair together
  // (the tabular identity), few features (Theorem 2 with a wrong critic), wrong weights and the
  // natural gradient beside it, the corridor's stochastic optimum, REINFORCE baseline off then on
  for (const k of ['true-gradient', 'incompatible-critic', 'few-features', 'stochastic-optimum', 'reinforce']) {
    assert.ok(seen.presets.has(k), `the tour loads ${k}`);
  }
  assert.ok(seen.critics.has('compatible'));
  for (const pair of ['true-gradient,compatible-critic', 'few-features,unweighted-critic', 'few-features,natural-gradient']) {
    assert.ok(seen.compare.includes(pair), `the tour compares ${pair}`);
  }
  assert.deepEqual([...seen.baseline].sort(), ['off', 'on']);
  // a label that quotes a preset's title quotes the title of a preset the button loads
  for (const [, a, label] of tour) {
    const at = attrs(a);
    const loads = [at['data-tour-preset'], ...(at['data-tour-compare'] ?? '').split(',')].filter(Boolean);
    for (const [, quoted] of label.matchAll(/\u201c([^\u201d]+)\u201d/g)) {
      assert.ok(loads.some((k) => TITLES.get(k) === quoted), `"${quoted}" is the title of ${loads.join(' or ')} (${loads.map((k) => TITLES.get(k)).join(', ')})`);
    }
  }
});

test('article.js knows exactly the core\'s presets, and only critics the core has', () => {
  assert.ok(PRESETS.length >= 9, `${PRESETS.length} presets in PRESET_NAMES`);
  assert.deepEqual(jsList('PRESETS'), PRESETS, 'article.js PRESETS = PRESET_NAMES, in order');
  assert.ok(CORE_CRITICS.length >= 6, `critics read from estimators.rs: ${CORE_CRITICS}`);
  for (const c of CRITICS) assert.ok(CORE_CRITICS.includes(c), `critic ${c} exists in the core`);
  for (const k of PRESETS) assert.ok(TITLES.has(k), `title of ${k} read from preset.rs`);
});

test('every preset is named in the article by its title, and every named title is a preset', () => {
  const text = textOutsideMath(article()).replace(/&nbsp;/g, ' ').replace(/\s+/g, ' ');
  for (const [k, title] of TITLES) assert.ok(text.includes(title), `the article names ${k} as "${title}"`);
  // Preset names in running text are set in <em>; any <em> that looks like a preset title must be one.
  const titles = [...TITLES.values()];
  const ems = [...article().matchAll(/<em>([^<]+)<\/em>/g)].map((m) => m[1].replace(/&nbsp;/g, ' '));
  const lookalike = /^(Few features|Natural gradient|The best policy|Step sizes|Compatible features|Follow the|Swap in|An incompatible|Sampled returns)/;
  for (const em of ems.filter((e) => lookalike.test(e))) assert.ok(titles.includes(em), `<em>${em}</em> is a preset title`);
});

test('the levels and "How it works" carry the function-approximation story', () => {
  const levels = Object.fromEntries([...page.matchAll(/<section class="level" id="([^"]+)"[^>]*>([\s\S]*?)<\/section>/g)].map((m) => [m[1], m[2]]));
  const plain = (html) => textOutsideMath(html).replace(/&nbsp;/g, ' ').replace(/\s+/g, ' ');
  // lower levels: real numbers
  assert.match(plain(levels['level-child']), /6 times out of 10/);
  assert.match(plain(levels['level-high-school']), /78%/);
  assert.match(plain(levels['level-high-school']), /58\.6%/);
  // the corridor's closed form is derived where the algebra fits
  assert.match(levels['level-college'], /<h4 id="college-corridor"/);
  assert.match(levels['level-college'], /<h4 id="college-features"/);
  // the tabular case as the special case, the tied class, the weighting, Theorem 3's schedule
  for (const id of ['phd-tabular', 'phd-tied-class', 'phd-weighting']) assert.match(levels['level-phd'], new RegExp(`<h4 id="${id}"`));
  assert.match(plain(levels['level-phd']), /Step sizes that shrink/);
  assert.match(plain(levels['level-peer']), /Natural gradient/);
  const after = region(page, 'AFTER');
  assert.match(after, /<h3 id="the-natural-gradient"/);
  const how = plain(after.slice(after.indexOf('id="how-it-works"')));
  assert.match(how, /The tabular case is the special case/);
  assert.match(how, /best tied policy/);
});

// ---------------------------------------------------------------- the figures the article cites
// Each claim pairs a phrase that must be in the article with what the core (the native `pglab`
// binary) computes: change either and this fails. J* = 0.9^7 on the classic world.
const J_STAR = 0.9 ** 7;
const firstAt = (lines, frac) => lines.find((r) => r.return >= frac * J_STAR)?.step ?? null;
const near = (x, want, tol, what) => assert.ok(Math.abs(x - want) <= tol, `${what}: ${x}, expected ${want} +- ${tol}`);

/**
 * The best return of the policies with pi(up) = pi(down) and pi(left) = pi(right) in every cell
 * of the classic world, computed apart from the core: an MDP over two lumped moves (each a fair
 * coin between its pair), solved by value iteration.
 */
function bestTiedReturn() {
  const [R, C, g] = [5, 5, 0.9];
  const moves = [[-1, 0], [0, 1], [1, 0], [0, -1]];
  const end = (r, c) => (r === 0 && c === 4 ? 1 : r === 1 && c === 3 ? -1 : null);
  let V = Array.from({ length: R }, () => Array(C).fill(0));
  for (let it = 0; it < 10000; it++) {
    const q = (r, c, [dr, dc]) => {
      let [nr, nc] = [r + dr, c + dc];
      if (nr < 0 || nr >= R || nc < 0 || nc >= C) [nr, nc] = [r, c];
      return end(nr, nc) ?? g * V[nr][nc];
    };
    const W = V.map((row, r) => row.map((_, c) => {
      if (end(r, c) !== null) return 0;
      const [u, ri, d, l] = moves.map((m) => q(r, c, m));
      return Math.max((u + d) / 2, (l + ri) / 2);
    }));
    const diff = Math.max(...W.flat().map((x, i) => Math.abs(x - V.flat()[i])));
    V = W;
    if (diff < 1e-15) break;
  }
  return V[4][0];
}

test('the figures the article cites are what the core computes', () => {
  buildCli();
  // The sources' text, TeX kept, tags and comments dropped, white space collapsed.
  // Formulas are set aside while tags go, since TeX may hold a "<" ($j<k$).
  const math = [];
  const text = ['before.html', 'tour.html', 'after.html']
    .map((f) => readFileSync(path.join(SRC, f), 'utf8'))
    .join(' ')
    .replace(/<!--[\s\S]*?-->/g, ' ')
    .replace(/\$\$[\s\S]*?\$\$|\$[^$]*\$/g, (m) => `\u0000${math.push(m) - 1}\u0000`)
    .replace(/<[^>]*>/g, '')
    .replace(/\u0000(\d+)\u0000/g, (_, i) => math[i])
    .replace(/&nbsp;/g, ' ')
    .replace(/\s+/g, ' ');
  const cites = (phrase) => assert.ok(text.includes(phrase), `the article says "${phrase}"`);

  // The exact gradient: 0.35 by step 20, 99% of J* at step 143 (tabular, alpha 20).
  const tg = cli('--preset', 'true-gradient', '--steps', '200');
  cites('passes 0.35 by step 20');
  cites('at step 143');
  assert.ok(tg[20].return > 0.35 && tg[19].return < 0.35, `J(theta_20) = ${tg[20].return}`);
  assert.equal(firstAt(tg, 0.99), 143);

  // The tabular compatible critic is exact: relative error below 1e-11 for 2,000 steps.
  const cc = cli('--preset', 'compatible-critic', '--steps', '2000');
  cites('below $10^{-11}$ for 2,000 steps');
  cites('stays below $10^{-11}$ for 2,000 steps');
  assert.ok(Math.max(...cc.map((r) => r.critic_error)) < 1e-11);
  assert.ok(cc[0].critic_error < 1e-14);
  assert.equal(firstAt(cc, 0.99), 143);

  // The incompatible critic: alignment from 0.47, plateau at the best tied policy, 0.0680.
  const tied = bestTiedReturn();
  near(tied, 0.068, 5e-5, 'best tied return (value iteration)');
  cites('returns 0.0680');
  cites('0.06775 at step 2,000 and 0.06798 at step 20,000');
  const inc = cli('--preset', 'incompatible-critic', '--steps', '20000');
  near(inc[0].alignment, 0.47, 0.005, 'incompatible alignment at step 0');
  near(inc[2000].return, 0.06775, 5e-6, 'J(theta_2000)');
  near(inc[20000 - 1].return, 0.06798, 1e-5, 'J near step 20,000');
  assert.ok(inc.every((r) => r.return < tied + 1e-12), 'never above the best tied policy');
  assert.ok(tied - inc.at(-1).return < 5e-5, 'climbs to the best tied policy');
  // Before it sinks, the alignment rises: its largest value, 0.64, is at step 6, and from
  // there it falls at every step; below 0.06 by step 100.
  cites('The alignment starts near 0.47 and rises to 0.64 at step 6 before it sinks: it is below 0.06 by step 100');
  cites('It starts at 0.47, rises to 0.64 at step 6 and then decays toward zero');
  cites('after rising to 0.64, decays toward zero');
  const peak = inc.slice(0, 2000).reduce((m, r) => (r.alignment > m.alignment ? r : m));
  assert.equal(peak.step, 6, 'the incompatible alignment peaks at step 6');
  near(peak.alignment, 0.64, 0.005, 'the largest incompatible alignment');
  for (let k = 7; k < 2000; k++) assert.ok(inc[k].alignment < inc[k - 1].alignment, `alignment falls at step ${k}`);
  assert.ok(inc[100].alignment < 0.06, `alignment at step 100: ${inc[100].alignment}`);
  // The tied policy is not stuck: from the start it reaches the goal 999 times in 1,000, in
  // about 40 moves (the shortest path has 8), computed from the policy the run holds at step
  // 2,000 (absorption probabilities and expected moves, by iteration).
  cites('A mixed-up robot still finds the cookie almost every time, 999 times out of 1,000, but it zig-zags so much on the way, about 40 steps instead of 8');
  {
    const pol = cli('--preset', 'incompatible-critic', '--steps', '2001', '--trace').at(-1).policy;
    const moves = [[-1, 0], [0, 1], [1, 0], [0, -1]];
    const end = (r, c) => (r === 0 && c === 4 ? 1 : r === 1 && c === 3 ? 0 : null);
    let [goal, len] = [Array(25).fill(0), Array(25).fill(0)];
    for (let it = 0; it < 100000; it++) {
      const [g2, l2] = [Array(25).fill(0), Array(25).fill(0)];
      for (let r = 0; r < 5; r++) for (let c = 0; c < 5; c++) {
        if (end(r, c) !== null) continue;
        moves.forEach(([dr, dc], a) => {
          let [nr, nc] = [r + dr, c + dc];
          if (nr < 0 || nr > 4 || nc < 0 || nc > 4) [nr, nc] = [r, c];
          const p = pol[r * 5 + c][a];
          const e = end(nr, nc);
          g2[r * 5 + c] += p * (e ?? goal[nr * 5 + nc]);
          l2[r * 5 + c] += p * (1 + (e === null ? len[nr * 5 + nc] : 0));
        });
      }
      const diff = Math.max(...g2.map((x, i) => Math.abs(x - goal[i])), ...l2.map((x, i) => Math.abs(x - len[i])));
      [goal, len] = [g2, l2];
      if (diff < 1e-12) break;
    }
    assert.equal(Math.round(goal[20] * 1000), 999, `P(goal) from the start under the tied policy: ${goal[20]}`);
    near(len[20], 40, 0.5, 'expected moves from the start under the tied policy');
  }
  // ... because its step is the projection of g* onto the tied directions: up and down get
  // the same step, and their sum is g*'s sum (likewise left and right); |g_hat| at step 400.
  cites('to rounding, $10^{-16}$ or less');
  cites('$\\|\\hat g\\|$ falls to $4\\times10^{-4}$ by step 400, while $\\|g^*\\|\\approx 0.046$ stays');
  const incTrace = cli('--preset', 'incompatible-critic', '--steps', '401', '--trace');
  for (const r of incTrace) {
    for (let s = 0; s < 25; s++) {
      const [g, e] = [r.grad[s], r.estimate[s]];
      assert.equal(e[0], e[2], `step ${r.step} cell ${s}: up and down tied`);
      assert.equal(e[1], e[3], `step ${r.step} cell ${s}: left and right tied`);
      assert.ok(Math.abs(e[0] + e[2] - g[0] - g[2]) <= 1e-16 && Math.abs(e[1] + e[3] - g[1] - g[3]) <= 1e-16, `step ${r.step} cell ${s}: pair sums`);
    }
  }
  near(Math.hypot(...incTrace[400].estimate.flat()), 4e-4, 0.5e-4, '|g_hat| at step 400');
  near(Math.hypot(...incTrace[400].grad.flat()), 0.046, 0.0005, '|g*| at step 400');

  // Repair in flight: for every switch in the first 100 steps, 0.44 comes 23 to 32 steps after
  // it (25 or fewer exactly from a switch at step 32 on) and 99% 144 to 166 steps after it;
  // 124 steps after a switch at step 200, 107 after one at step 10,000.
  cites('passes 0.44 some 23 to 32 steps after a switch in the first 100 steps (within 25 steps only for a switch at step 32 or later), and reaches 99% of the optimum 144 to 166 steps after it');
  cites('99% comes 124 steps after a switch at step 200, and 107 steps after one at step 10,000');
  const repair = (at) => {
    const run = cli('--link', `preset=incompatible-critic&steps=${at + 200}&changes=${at}:critic=compatible`);
    return [0.44, 0.99 * J_STAR].map((level) => run.find((r) => r.step >= at && r.return >= level).step - at);
  };
  const early = Array.from({ length: 100 }, (_, i) => [i + 1, ...repair(i + 1)]);
  const span = (j) => [Math.min(...early.map((r) => r[j])), Math.max(...early.map((r) => r[j]))];
  assert.deepEqual(span(1), [23, 32], 'steps to 0.44 after a switch at steps 1-100');
  assert.deepEqual(span(2), [144, 166], 'steps to 99% after a switch at steps 1-100');
  assert.deepEqual(early.filter((r) => r[1] <= 25).map((r) => r[0]), early.map((r) => r[0]).filter((at) => at >= 32), 'within 25 steps from a switch at step 32 on');
  assert.equal(repair(200)[1], 124);
  assert.equal(repair(10000)[1], 107);

  // The global-convergence theorems for the tabular softmax need steps of at most
  // (1 - gamma)^3 / 8; the presets step with alpha = 20 from one start cell.
  cites('step sizes of at most $(1-\\gamma)^3/8$, which is $1.25\\times10^{-4}$ at $\\gamma = 0.9$. This simulation starts every episode in one cell and steps with $\\alpha = 20$, so the convergence it shows is observed, not guaranteed');
  cites('The climbs this lab shows, from one start cell with $\\alpha = 20$, are observed, not guaranteed');
  const world = JSON.parse(execFileSync(PGLAB, ['world', '--world', 'classic'], { encoding: 'utf8' }));
  assert.equal(world.gamma, 0.9);
  near((1 - world.gamma) ** 3 / 8, 1.25e-4, 1e-12, '(1 - gamma)^3 / 8');
  assert.deepEqual([world.start, world.terminals.length], [[4, 0], 2], 'one start cell');
  for (const k of ['true-gradient', 'compatible-critic', 'incompatible-critic']) assert.equal(cli('--preset', k, '--steps', '1')[0].step_size, 20, `${k}: alpha`);

  // Few features: critic error 0.76 at theta = 0, 0.78 to 0.79 from step 50; step exact to
  // 1e-11; near 0 for ~30 steps, 0.45 by step 40, 99% at step 66.
  cites('the Critic error reads about 78%: its values miss 78% of the advantage');
  cites('is 0.76 at $\\theta = 0$ and between 0.78 and 0.79 from step 50 to step 2,000');
  cites('99% of the optimum arrives at step 66');
  const ff = cli('--preset', 'few-features', '--steps', '500', '--trace');
  near(ff[0].critic_error, 0.76, 0.005, 'few-features critic error at theta = 0');
  let worst = 0;
  for (const r of ff) {
    const [g, e] = [r.grad.flat(), r.estimate.flat()];
    const num = Math.hypot(...g.map((x, i) => x - e[i]));
    worst = Math.max(worst, num / Math.hypot(...g));
    assert.ok(1 - r.alignment < 1e-14, `step ${r.step}: alignment ${r.alignment}`);
  }
  assert.ok(worst < 1e-11, `few-features step vs g*: ${worst} relative`);
  const ff2 = cli('--preset', 'few-features', '--steps', '2000');
  for (const r of ff2.slice(50)) assert.ok(r.critic_error > 0.775 && r.critic_error < 0.79, `step ${r.step}: critic error ${r.critic_error}`);
  assert.ok(ff2.slice(1, 30).every((r) => Math.abs(r.return) < 0.01), 'near 0 for ~30 steps');
  assert.ok(ff2[40].return > 0.45);
  assert.equal(firstAt(ff2, 0.99), 66);
  assert.equal(firstAt(ff2, 0.999), 355);
  assert.equal(firstAt(ff2, 0.9999), null);

  // Wrong weights: exact at step 0, five downhill steps before 80, 0.24 at step 80, then a
  // step at -0.87 and within 1e-4 of 0 for good, critic error up to about 3.
  cites('five of its first 80 steps point downhill');
  cites('reaches 0.24 at step 80');
  cites('a step with alignment $-0.86$ throws it back to 0');
  const uw = cli('--preset', 'unweighted-critic', '--steps', '2000');
  near(uw[0].alignment, 1, 1e-12, 'unweighted alignment at the uniform policy');
  assert.equal(uw.slice(0, 80).filter((r) => r.alignment < 0).length, 5);
  near(uw[80].return, 0.24, 0.005, 'unweighted J(theta_80)');
  near(uw[80].alignment, -0.86, 0.005, 'unweighted alignment of step 80');
  assert.ok(uw.slice(81).every((r) => Math.abs(r.return) < 1e-4));
  cites('passes 100% at step 42 (its fit is then worse than guessing zero), peaks at 156% at step 80 and is still 106% at step 2,000');
  assert.equal(uw.findIndex((r) => r.critic_error > 1), 42, 'unweighted critic error first past 100%');
  const uwPeak = uw.reduce((m, r) => (r.critic_error > m.critic_error ? r : m));
  assert.equal(uwPeak.step, 80);
  near(uwPeak.critic_error, 1.56, 0.005, 'unweighted critic error at its peak');
  near(uw.at(-1).critic_error, 1.06, 0.005, 'unweighted critic error at step 2,000');

  // The natural gradient: alignment 0.76 at the start, 0.09 to 0.53 over steps 10 to 50;
  // 0.99, 0.999, 0.9999 of J* at steps 63, 106, 152.
  cites('reaches 0.99, 0.999 and 0.9999 of $J^*$ at steps 63, 106 and 152');
  const ng = cli('--preset', 'natural-gradient', '--steps', '600');
  near(ng[0].alignment, 0.76, 0.005, 'natural alignment at step 0');
  // It rises first: 0.96 at step 3, the highest of the first 100 steps; then 0.08 to 0.53 over
  // steps 10 to 152 (the climb to 0.9999 of J*).
  cites('0.96 at step 3');
  near(ng[3].alignment, 0.96, 0.005, 'natural alignment at step 3');
  assert.equal(ng.slice(0, 100).reduce((b, r, k) => (r.alignment > ng[b].alignment ? k : b), 0), 3, 'step 3 is the highest of the first 100');
  const climb = ng.slice(10, 153).map((r) => r.alignment);
  assert.ok(Math.min(...climb) >= 0.075 && Math.min(...climb) < 0.085 && Math.max(...climb) <= 0.535, `natural alignment over steps 10-152: ${Math.min(...climb)}..${Math.max(...climb)}`);
  const mid = ng.slice(10, 51).map((r) => r.alignment);
  assert.ok(Math.min(...mid) >= 0.085 && Math.max(...mid) <= 0.535, `natural alignment over steps 10-50: ${Math.min(...mid)}..${Math.max(...mid)}`);
  assert.ok(ng.slice(0, 500).every((r) => r.alignment > 0), 'natural steps are uphill');
  assert.deepEqual([0.99, 0.999, 0.9999].map((f) => firstAt(ng, f)), [63, 106, 152]);
  assert.ok(J_STAR - ng[550].return < 1e-12, 'J* to twelve digits by step 550');

  // The corridor: -24 at the start, -12.45 after 10 steps, -11.662 after 2,000, right share
  // 0.5858 = 2 - sqrt 2 to four digits; the class optimum -(6 + 4 sqrt 2).
  const pStar = 2 - Math.SQRT2;
  const jStar = -(6 + 4 * Math.SQRT2);
  const J = (p) => (-2 * (2 - p)) / (p * (1 - p));
  near(J(pStar), jStar, 1e-12, 'J(p*) in closed form');
  near(-2 * Math.SQRT2 / (3 * Math.SQRT2 - 4), jStar, 1e-12, 'the two closed forms');
  assert.ok(J(pStar - 1e-4) < J(pStar) && J(pStar + 1e-4) < J(pStar), 'p* is the maximum');
  cites('the return is $-12.45$ after 10 steps and $-11.662$ after 2,000');
  cites('is $-12.45$ after 10 steps and creeps');
  cites('right has 58.56% and left 41.40%');
  const so = cli('--preset', 'stochastic-optimum', '--steps', '2001', '--trace');
  near(so[0].return, -24, 1e-9, 'uniform policy in the corridor');
  near(so[10].return, -12.45, 0.005, 'corridor J(theta_10)');
  near(so[2000].return, -11.662, 0.0005, 'corridor J(theta_2000)');
  const [, right, , left] = so[2000].policy[0];
  near(right, 0.5856, 5e-5, 'right');
  near(left, 0.414, 5e-5, 'left');
  near(right / (right + left), pStar, 5e-5, 'right share vs 2 - sqrt 2');
  assert.ok(so.every((r) => r.return <= jStar + 1e-9), 'never above the class optimum');
  // ... and with the compatible critic: error 0.96 to 1.00, the same steps.
  const soc = cli('--preset', 'stochastic-optimum', '--critic', 'compatible', '--steps', '2001');
  for (const r of soc) assert.ok(r.critic_error >= 0.96 && r.critic_error <= 1.0 + 1e-12, `corridor compatible error ${r.critic_error}`);
  near(soc[2000].return, so[2000].return, 1e-9, 'compatible = exact in the corridor');

  // Theorem 3's schedule: J ~ 4e-6 after the first step, 0.01 at step 427, 99% at 524;
  // a constant alpha = 40 at 184; J = 0.4779 at step 3,000.
  cites('does not pass 0.01 until step 427');
  cites('99% of $J^*$ at step 524, where a constant $\\alpha = 40$ from the same start gets there at step 184');
  const sh = cli('--preset', 'shrinking-steps', '--steps', '3000');
  near(sh[1].return, 4e-6, 1e-6, 'shrinking J(theta_1)');
  assert.equal(sh.find((r) => r.return > 0.01).step, 427);
  assert.equal(firstAt(sh, 0.99), 524);
  near(sh[0].step_size, 40, 0, 'alpha_0');
  near(sh[100].step_size, 20, 1e-12, 'alpha_100');
  near(sh.at(-1).return, 0.4779, 0.0001, 'shrinking J at step 3,000');
  // The theorem's conclusion (the gradient vanishes) against what is only observed (the climb).
  cites('Its gradient goes to zero, as the theorem says. That it also climbs to the optimum, with alignment 1.00 throughout and $J = 0.4779$ at step 3,000, is observed rather than promised');
  cites('Its climb to the optimum (observed: the theorem promises only that the gradient vanishes)');
  assert.ok(sh.at(-1).grad_norm < sh[0].grad_norm / 100, `|g*| from ${sh[0].grad_norm} to ${sh.at(-1).grad_norm}`);
  for (let k = 1000; k < sh.length; k += 500) assert.ok(sh[k].grad_norm < sh[k - 500].grad_norm, `|g*| falls by step ${k}`);
  assert.ok(sh.every((r) => 1 - r.alignment < 1e-12));
  assert.equal(firstAt(cli('--preset', 'few-features', '--alpha', '40', '--steps', '300'), 0.99), 184);

  // REINFORCE: 59 downhill steps in the first 300 with the baseline off, 2 with it on.
  cites('59 steps have negative alignment');
  cites('only 2 are downhill');
  const downhill = (b) => cli('--preset', 'reinforce', '--baseline', b, '--steps', '300').filter((r) => r.alignment < 0).length;
  assert.equal(downhill('off'), 59);
  assert.equal(downhill('on'), 2);

  // The actor-critics learned from samples: median alignment 0.28 over the first 100 steps,
  // 0.99 J* at step 78; the natural one at step 30.
  cites('the median alignment over its first 100 steps is only 0.28, yet it reaches 99% of $J^*$ at step 78');
  cites('and gets there at step 30');
  const ac = cli('--preset', 'actor-critic', '--steps', '300');
  const al = ac.slice(0, 100).map((r) => r.alignment).sort((a, b) => a - b);
  near((al[49] + al[50]) / 2, 0.28, 0.005, 'actor-critic median alignment, steps 0-99');
  assert.equal(firstAt(ac, 0.99), 78);
  assert.equal(firstAt(cli('--preset', 'actor-critic-natural', '--steps', '300'), 0.99), 30);

  // The motivation: SARSA on the aliased corridor holds -84.3 (mostly right), its policy
  // changes 156 times in 3,000 episodes among J = -84.3, -162.2 and -240, while the class
  // optimum (closed form: right with 2 - sqrt 2) is -11.66.
  cites('after 3,000 episodes its $J$ is $-84.3$');
  cites('its policy changes 156 times, and $J$ jumps between $-84.3$, $-162.2$ and $-240$');
  cites('Going mostly right gives $J = -84.3$, mostly left $-162.2$, and mostly into a wall $-240$');
  const vm = cli('--preset', 'value-methods', '--steps', '3000');
  assert.equal(vm.length, 3000);
  assert.equal(vm.at(-1).return.toFixed(1), '-84.3');
  assert.equal(vm.filter((r, k) => k > 0 && r.return !== vm[k - 1].return).length, 156);
  const held = [...new Set(vm.slice(1).map((r) => r.return.toFixed(1)))].sort();
  assert.deepEqual(held, ['-162.2', '-240.0', '-84.3']);
  // Closed form of the corridor (right goes left in the second cell): mostly right, mostly
  // left and mostly up (a wall: stay) at epsilon = 0.1, and the class optimum.
  const corridorJ = (pr, pl) => {
    const st = 1 - pr - pl;
    // V0 = -1 + pr V1 + (pl + st) V0;  V1 = -1 + pr V0 + pl V2 + st V1;  V2 = -1 + pl V1 + st V2
    const a = [[pr, -pr, 0], [-pr, 1 - st, -pl], [0, -pl, 1 - st]];
    const b = [-1, -1, -1];
    for (let i = 0; i < 3; i++) for (let j = i + 1; j < 3; j++) {
      const f = a[j][i] / a[i][i];
      for (let k = i; k < 3; k++) a[j][k] -= f * a[i][k];
      b[j] -= f * b[i];
    }
    const v = [0, 0, 0];
    for (let i = 2; i >= 0; i--) v[i] = (b[i] - a[i].slice(i + 1).reduce((s, x, k) => s + x * v[i + 1 + k], 0)) / a[i][i];
    return v[0];
  };
  assert.equal(corridorJ(0.925, 0.025).toFixed(1), '-84.3');
  assert.equal(corridorJ(0.025, 0.925).toFixed(1), '-162.2');
  assert.equal(corridorJ(0.025, 0.025).toFixed(1), '-240.0');
  const pOpt = 2 - Math.SQRT2;
  assert.equal(corridorJ(pOpt, 1 - pOpt).toFixed(2), '-11.66');
  cites('has $J = -11.66$');
  cites('it reaches 99% of $J^*$ on the classic grid by step 78');
});

test('the README\'s compatible-critic row gives its horizon, and the core agrees', () => {
  buildCli();
  const readme = readFileSync(path.join(ROOT, 'docs/page.md'), 'utf8');
  assert.ok(readme.includes('| theta within 1e-9 of `true-gradient` for 698 steps (1e-8 for 2,000) |'), 'the README states the horizon');
  // Line k of a trace holds theta_k, the parameters after k steps.
  const theta = (k) => cli('--preset', k, '--steps', '2001', '--trace').map((r) => r.theta.flat());
  const [tg, cc] = [theta('true-gradient'), theta('compatible-critic')];
  const gap = tg.map((t, k) => Math.max(...t.map((x, i) => Math.abs(x - cc[k][i]))));
  assert.ok(gap.slice(0, 699).every((d) => d <= 1e-9), `within 1e-9 through theta_698: ${Math.max(...gap.slice(0, 699))}`);
  assert.ok(gap[699] > 1e-9, `theta_699 differs by more than 1e-9: ${gap[699]}`);
  assert.ok(gap.every((d) => d <= 1e-8), `within 1e-8 through theta_2000: ${Math.max(...gap)}`);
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
