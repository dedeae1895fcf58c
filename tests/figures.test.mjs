// The article's figures, fonts and reading aids, in the built page:
//   - each figure's caption numbers and SVG marks are the core's, computed here again by the
//     CLI (target/release/pglab, a second build of the core) and formatted independently;
//   - every formula is set in the shipped STIX Two Math, which has a glyph for each character
//     the formulas use, and no displayed formula at 390 px overflows without a scroll cue;
//   - the table of contents reaches every section, citations link to the references and back,
//     and each glossary term's definition is shown on keyboard focus and is its description.
//
//   node --test --test-concurrency=1 tests/figures.test.mjs      (after scripts/build.sh)

import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { test } from 'node:test';

import { showDeferred } from './helpers/browser.mjs';
import { pageOpener } from './helpers/page.mjs';
import { cli, cliWorld, fix, PGLAB } from './helpers/reference.mjs';
import { browserSuite } from './helpers/suite.mjs';

const suite = browserSuite();
const open = pageOpener(suite);

/** The article laid out in full (as after a reader's first key), every section drawn. */
async function article(options = {}) {
  const page = await open('/', options);
  await page.evaluate(() => document.documentElement.classList.add('pg-laid-out'));
  await showDeferred(page);
  return page;
}

/** A figure's caption numbers (slot -> text) and its marks' data attributes. */
function readFigure(page, name) {
  return page.evaluate((name) => {
    const fig = document.getElementById(`figure-${name}`);
    if (!fig) return null;
    const slots = {};
    for (const s of fig.querySelectorAll('figcaption .fig-num')) slots[s.dataset.slot] = s.textContent;
    const marks = [...fig.querySelectorAll('svg [data-value]')].map((el) => ({ ...el.dataset, tag: el.tagName }));
    const svg = fig.querySelector('svg');
    const lines = Object.fromEntries([...fig.querySelectorAll('polyline[data-series]')].map((p) => [p.dataset.series, p.getAttribute('points')]));
    return { slots, marks, lines, data: { ...svg.dataset }, caption: fig.querySelector('figcaption').textContent };
  }, name);
}

const pct = (x, d = 0) => `${fix(100 * x, d)}%`;
const whole = (n) => n.toLocaleString('en-US');

/** Map a polyline's points back to data through the chart's box and scales (data-* on the svg). */
function unplot(fig, series) {
  const [left, top, right, bottom] = fig.data.box.split(' ').map(Number);
  const [x0, x1, y0, y1] = ['x0', 'x1', 'y0', 'y1'].map((k) => Number(fig.data[k]));
  const log = fig.data.yLog === 'true';
  const f = (y) => (log ? Math.log10(y) : y);
  return fig.lines[series].split(' ').map((pair) => {
    const [px, py] = pair.split(',').map(Number);
    const x = x0 + ((px - left) / (right - left)) * (x1 - x0);
    const fy = f(y0) + ((bottom - py) / (bottom - top)) * (f(y1) - f(y0));
    return [x, fy];
  });
}

test('each figure quotes and draws the numbers the core computes for its state', async () => {
  const page = await article();

  // Theorem 1 at step 0: each arrow is one entry of g*, exactly as the trace prints it.
  const g0 = cli('--preset', 'true-gradient', '--steps', '1', '--trace')[0];
  const grad = await readFigure(page, 'gradient');
  assert.ok(grad, 'the gradient figure is on the page');
  const world = cliWorld('--world', 'classic');
  const live = g0.grad.map((_, i) => i).filter((i) => !world.terminals.some((t) => t.at[0] * world.cols + t.at[1] === i));
  assert.equal(grad.marks.length, live.length * 4, 'four arrows per non-terminal cell');
  for (const m of grad.marks) assert.equal(Number(m.value), g0.grad[Number(m.cell)][['up', 'right', 'down', 'left'].indexOf(m.action)], `arrow ${m.cell} ${m.action}`);
  const entries = live.flatMap((i) => g0.grad[i].map((v, a) => ({ v, i, a })));
  const best = entries.reduce((b, e) => (e.v > b.v ? e : b));
  assert.equal(grad.slots.best, fix(best.v, 5));
  assert.equal(grad.slots.bestAction, ['up', 'right', 'down', 'left'][best.a]);
  assert.equal(grad.slots.bestCell, `(${Math.floor(best.i / 5)},\u00a0${best.i % 5})`);
  // The largest entry of all is downhill (the article once called the largest uphill one the largest).
  const worst = entries.reduce((b, e) => (Math.abs(e.v) > Math.abs(b.v) ? e : b));
  assert.ok(worst.v < 0 && Math.abs(worst.v) > best.v, 'the largest entry in size points downhill');
  assert.equal(grad.slots.worst, fix(worst.v, 5));
  assert.equal(grad.slots.worstAction, ['up', 'right', 'down', 'left'][worst.a]);
  assert.equal(grad.slots.worstCell, `(${Math.floor(worst.i / 5)},\u00a0${worst.i % 5})`);
  assert.equal(grad.slots.norm, fix(Math.hypot(...g0.grad.flat()), 4));
  assert.equal(grad.slots.ret, fix(g0.return, 4));
  const start = g0.grad[world.start[0] * world.cols + world.start[1]];
  assert.deepEqual([grad.slots.startUp, grad.slots.startRight], [fix(start[0], 5), fix(start[1], 5)]);

  // The score in cell (0, 3) after 5 steps: psi(right) = e_right - pi, from the core's pi.
  const pi = cli('--preset', 'true-gradient', '--steps', '6', '--trace')[5].policy[3];
  const score = await readFigure(page, 'score');
  assert.deepEqual(
    [score.slots.piUp, score.slots.piRight, score.slots.piDown, score.slots.piLeft, score.slots.psiRight],
    [fix(pi[0], 3), fix(pi[1], 3), fix(pi[2], 3), fix(pi[3], 3), fix(1 - pi[1], 3)],
  );
  const bar = (k) => Number(score.marks.find((m) => m.key === k).value);
  ['up', 'right', 'down', 'left'].forEach((a, i) => {
    assert.equal(bar(`pi-${a}`), pi[i], `pi bar ${a}`);
    assert.ok(Math.abs(bar(`psi-${a}`) - ((a === 'right' ? 1 : 0) - pi[i])) < 1e-15, `psi bar ${a}`);
  });

  // Few features: the critic's error range and the alignment curve, read back from the plot.
  const ff = cli('--preset', 'few-features', '--steps', '500');
  const critic = await readFigure(page, 'critic');
  const errs = ff.map((l) => l.critic_error);
  assert.equal(critic.slots.errMin, pct(Math.min(...errs)));
  assert.equal(critic.slots.errMax, pct(Math.max(...errs)));
  assert.equal(critic.slots.errMean, pct(errs.reduce((a, b) => a + b, 0) / errs.length));
  assert.equal(critic.slots.steps, '500');
  const dev = Math.max(...ff.map((l) => Math.abs(1 - l.alignment)));
  assert.ok(dev < 1e-12, `alignment stays at 1 (off by ${dev})`);
  assert.match(critic.slots.alignDev, new RegExp(`^${dev.toExponential(0).split('e')[0]}\u00d710\u207b`));
  for (const [series, key] of [['critic_error', 'critic_error'], ['alignment', 'alignment']]) {
    const pts = unplot(critic, series);
    assert.equal(pts.length, ff.length, `${series}: one point per step`);
    // 0.01 px of rounding on a 202 px plot of 1.1 units.
    pts.forEach(([x, y], k) => {
      assert.ok(Math.abs(x - k) < 0.02, `${series} step ${k}: x`);
      assert.ok(Math.abs(y - ff[k][key]) < 1e-4, `${series} step ${k}: ${y} against ${ff[k][key]}`);
    });
  }

  // The baseline: the CLI's own summaries at the same theta, with and without it.
  const state = cli('--preset', 'true-gradient', '--steps', '31', '--trace')[30];
  const dir = mkdtempSync(join(tmpdir(), 'pglab-figtest-'));
  writeFileSync(join(dir, 'theta.json'), JSON.stringify(state.theta));
  const summary = (b) => {
    const out = execFileSync(PGLAB, ['estimate', '--critic', 'sampled', '--baseline', b, '--episodes', '1', '--samples', '1000', '--theta', join(dir, 'theta.json'), '--summary'], { encoding: 'utf8', maxBuffer: 1 << 28 });
    return JSON.parse(out.trim().split('\n').at(-1)).summary;
  };
  const off = summary('off');
  const on = summary('on');
  const base = await readFigure(page, 'baseline');
  assert.equal(base.slots.varOff, fix(off.total_variance, 3));
  assert.equal(base.slots.varOn, fix(on.total_variance, 4));
  assert.equal(base.slots.alignOff, fix(off.mean_alignment, 3));
  assert.equal(base.slots.alignOn, fix(on.mean_alignment, 3));
  assert.equal(base.slots.ratio, fix(off.total_variance / on.total_variance, 0));
  assert.ok(on.total_variance < off.total_variance / 5, 'the baseline cuts the variance several times over');
  // Every estimate is in a histogram bar or counted outside the drawn range.
  for (const row of ['off', 'on']) {
    const inBars = base.marks.filter((m) => m.row === row).reduce((a, m) => a + Number(m.value), 0);
    const outside = await page.evaluate((row) => Number(document.querySelector(`#figure-baseline g[data-row="${row}"]`).dataset.outside), row);
    assert.equal(inBars + outside, 1000, `${row}: 1,000 estimates`);
  }

  // The tour's baseline step: at step 300 of the REINFORCE preset (K = 4, the baseline on)
  // the estimates vary about 20 times less with the baseline; at theta = 0, 1.2 times less.
  const rf = cli('--preset', 'reinforce', '--steps', '301', '--trace');
  const ratio = (k) => {
    writeFileSync(join(dir, `rf${k}.json`), JSON.stringify(rf[k].theta));
    const v = (b) => JSON.parse(execFileSync(PGLAB, ['estimate', '--critic', 'sampled', '--baseline', b, '--episodes', '4', '--seed', '11', '--samples', '4000', '--theta', join(dir, `rf${k}.json`), '--summary'], { encoding: 'utf8', maxBuffer: 1 << 28 }).trim().split('\n').at(-1)).summary.total_variance;
    return v('off') / v('on');
  };
  const [atStart, atEnd] = [ratio(0), ratio(300)];
  assert.equal(fix(atStart, 1), '1.2', `at theta = 0 the baseline divides the variance by ${atStart}`);
  assert.ok(atEnd > 17 && atEnd < 23, `at step 300 the baseline divides the variance by ${atEnd} ("about 20")`);
  const tourText = await page.evaluate(() => document.querySelector('.tour').textContent.replace(/\s+/g, ' '));
  assert.ok(tourText.includes('about 20 times less with it than without') && tourText.includes('only 1.2 times less'), 'the tour says so');

  // The corridor: the run's policy and return after 2,000 steps, and the closed-form top.
  const so = cli('--preset', 'stochastic-optimum', '--steps', '2001', '--trace');
  const last = so[2000];
  const sto = await readFigure(page, 'stochastic');
  assert.equal(sto.slots.right, pct(last.policy[0][1], 1));
  assert.equal(sto.slots.left, pct(last.policy[0][3], 1));
  assert.equal(sto.slots.ret, fix(last.return, 2));
  assert.equal(sto.slots.start, fix(so[0].return, 0));
  assert.equal(sto.slots.optimum, fix(-(6 + 4 * Math.SQRT2), 2));
  assert.equal(sto.slots.pstar, fix(2 - Math.SQRT2, 3));
  for (const m of sto.marks) assert.equal(Number(m.value), so[Number(m.step)].return, `corridor dot at step ${m.step}`);
  assert.ok(sto.marks.some((m) => m.step === '2000'), 'the last dot is step 2,000');

  // The natural gradient against the ordinary one: steps to 99% and 99.99% of J*.
  const jstar = world.optimal_return;
  const nat = cli('--preset', 'natural-gradient', '--steps', '600');
  const ord = cli('--preset', 'few-features', '--steps', '600');
  const first = (run, share) => String(run.find((l) => l.return >= share * jstar).step);
  const natural = await readFigure(page, 'natural');
  assert.equal(natural.slots.nat99, first(nat, 0.99));
  assert.equal(natural.slots.ord99, first(ord, 0.99));
  assert.equal(natural.slots.nat9999, first(nat, 0.9999));
  assert.equal(natural.slots.ordAt, pct(ord[152].return / jstar, 1));
  assert.equal(natural.slots.ordEnd, pct(ord[599].return / jstar, 2));
  const gap = unplot(natural, 'ordinary');
  gap.forEach(([, lg], k) => assert.ok(Math.abs(10 ** lg - (jstar - ord[k].return) / jstar) / ((jstar - ord[k].return) / jstar) < 0.01, `ordinary gap at step ${k}`));

  // The article's own text agrees with the figures it sits beside.
  const text = await page.locator('#the-natural-gradient').evaluate((h) => h.parentElement.textContent);
  assert.match(text, new RegExp(`99% of J\\S* at step ${natural.slots.nat99}`));
  assert.equal(whole(2000), sto.slots.steps);
});

test('every figure has an accessible name and a numbered caption', async () => {
  const page = await article();
  const figs = await page.evaluate(() =>
    [...document.querySelectorAll('figure.figure')].map((f) => ({
      name: f.dataset.figure,
      caption: f.querySelector('figcaption')?.textContent ?? '',
      labelled: document.getElementById(f.getAttribute('aria-labelledby'))?.tagName,
      svgTitle: f.querySelector('svg > title')?.textContent ?? '',
    })),
  );
  assert.deepEqual(figs.map((f) => f.name).sort(), ['baseline', 'critic', 'gradient', 'natural', 'score', 'stochastic']);
  figs.forEach((f, i) => {
    assert.ok(f.caption.startsWith(`Figure ${i + 1}. `), `${f.name}: numbered ${i + 1}`);
    assert.equal(f.labelled, 'FIGCAPTION', `${f.name}: labelled by its caption`);
    assert.ok(f.svgTitle.length > 10, `${f.name}: the drawing has a title`);
    assert.doesNotMatch(f.caption, /\{\{|\}\}|NaN|undefined/, `${f.name}: every number filled in`);
  });
});

test('every formula is set in the shipped STIX Two Math, which has each glyph it needs', async () => {
  const page = await article();
  await page.locator('#theorem-1 math').first().scrollIntoViewIfNeeded();
  const r = await page.evaluate(async () => {
    await document.fonts.ready;
    const maths = [...document.querySelectorAll('.article math')];
    const families = new Set(maths.map((m) => getComputedStyle(m).fontFamily.split(',')[0].trim().replace(/"/g, '')));
    const faces = [...document.fonts].filter((f) => f.family.replace(/"/g, '') === 'STIX Two Math');
    await Promise.all(faces.map((f) => f.load()));
    // A character the font lacks falls back: its width then depends on the fallback family.
    const chars = new Set();
    for (const m of maths) for (const c of m.textContent) if (c.trim() && !/[\u2061-\u2063]/.test(c)) chars.add(c);
    const probe = document.createElement('span');
    document.body.append(probe);
    const width = (c, fallback) => {
      probe.style.font = `40px "STIX Two Math", ${fallback}`;
      probe.textContent = c.repeat(4);
      return probe.getBoundingClientRect().width;
    };
    const missing = [...chars].filter((c) => Math.abs(width(c, 'monospace') - width(c, 'cursive')) > 0.01);
    probe.remove();
    return { count: maths.length, families: [...families], faces: faces.map((f) => f.status), chars: chars.size, missing };
  });
  assert.ok(r.count > 500, `the article's formulas (${r.count})`);
  assert.deepEqual(r.families, ['STIX Two Math']);
  assert.deepEqual(r.faces, ['loaded'], 'one STIX Two Math face, loaded from the site');
  assert.ok(r.chars > 60, `characters checked (${r.chars})`);
  assert.deepEqual(r.missing, [], 'characters the subset lacks');
  const body = await page.locator('.article-after p').first().evaluate((p) => getComputedStyle(p).fontFamily);
  assert.match(body, /^"?STIX Two Text"?,/);
});

test('on a phone no displayed formula overflows without a scroll cue, and no punctuation is orphaned', async () => {
  const page = await article({ viewport: { width: 390, height: 844 }, isMobile: true, hasTouch: true });
  const r = await page.evaluate(() => {
    // Every reading level at once: each has the same column as when its tab is chosen.
    for (const level of document.querySelectorAll('.article .level[hidden]')) level.hidden = false;
    const boxes = [...document.querySelectorAll('.article .math-display')];
    const wide = [];
    const bad = [];
    for (const b of boxes) {
      if (b.offsetParent === null) continue; // in a reading level not shown
      const cs = getComputedStyle(b);
      const overflow = b.scrollWidth > b.clientWidth + 1;
      if (overflow) {
        wide.push(b.textContent.slice(0, 30));
        if (cs.overflowX !== 'auto' || !/radial-gradient/.test(cs.backgroundImage)) bad.push(b.textContent.slice(0, 40));
      }
      // Nothing sticks out of the column: the box itself scrolls.
      if (b.getBoundingClientRect().right > document.documentElement.clientWidth + 0.5) bad.push(`box past the edge: ${b.textContent.slice(0, 40)}`);
    }
    // Inline math followed by punctuation sits in one unbreakable span.
    const orphans = [...document.querySelectorAll('.article math:not([display="block"])')].filter((m) => {
      const next = m.nextSibling;
      return next && next.nodeType === 3 && /^[,.;:)]/.test(next.textContent) && getComputedStyle(m.parentElement).whiteSpace !== 'nowrap';
    }).length;
    return { total: boxes.length, shown: boxes.filter((b) => b.offsetParent !== null).length, wide, bad, orphans };
  });
  assert.equal(r.shown, r.total, `displayed formulas shown (${r.shown} of ${r.total})`);
  assert.ok(r.total > 30, `displayed formulas (${r.total})`);
  assert.ok(r.wide.length > 0, 'some formula is wider than a phone (else this checks nothing)');
  assert.deepEqual(r.bad, []);
  assert.equal(r.orphans, 0, 'inline formulas whose punctuation may wrap alone');
});

test('the contents reach every section; citations link to the references and back', async () => {
  // Wide enough for the contents' sidebar (at 82em), which is open there.
  const page = await article({ viewport: { width: 1440, height: 900 } });
  const links = await page.locator('nav.toc a').evaluateAll((as) => as.map((a) => a.getAttribute('href')));
  assert.ok(links.length >= 20, `contents entries (${links.length})`);
  for (const id of ['#simulation-title', '#executive-summary', '#how-it-works', '#glossary', '#references', '#for-a-phd-candidate']) assert.ok(links.includes(id), `contents lists ${id}`);
  for (const href of links) {
    await page.locator(`nav.toc a[href="${href}"]`).click();
    // A reading level opens on the hash change, a task after the click: wait for it (the
    // assertions below say what did not happen).
    await page
      .waitForFunction(
        (id) => {
          const el = document.getElementById(id);
          const top = el?.getBoundingClientRect().top ?? -1e9;
          return location.hash === `#${id}` && el.checkVisibility() && top >= -2 && top < 200;
        },
        href.slice(1),
        { timeout: 5000 },
      )
      .catch(() => null);
    const where = await page.evaluate((id) => {
      const el = document.getElementById(id);
      const box = el.getBoundingClientRect();
      return { top: box.top, shown: box.height > 0 && el.checkVisibility(), hash: location.hash };
    }, href.slice(1));
    assert.equal(where.hash, href);
    assert.ok(where.shown, `${href} is shown`);
    assert.ok(where.top >= -2 && where.top < 200, `${href} scrolled to the top (${where.top})`);
  }

  const cites = await page.evaluate(() =>
    [...document.querySelectorAll('.article a.cite')].map((a) => {
      const ref = document.querySelector(a.getAttribute('href'));
      const n = ref ? [...ref.parentElement.children].indexOf(ref) + 1 : 0;
      const back = ref ? [...ref.querySelectorAll('a.ref-back')].map((b) => b.getAttribute('href')) : [];
      return { id: a.id, text: a.textContent, inList: !!ref && ref.closest('ol.reference-list') !== null, n, back };
    }),
  );
  assert.ok(cites.length >= 20, `citations (${cites.length})`);
  for (const c of cites) {
    assert.ok(c.inList, `${c.id} links to a reference in the list`);
    assert.equal(c.text, String(c.n), `${c.id} shows its reference's number`);
    assert.ok(c.back.includes(`#${c.id}`), `${c.id}: its reference links back`);
  }
  const backs = await page.evaluate(() => [...document.querySelectorAll('a.ref-back')].map((b) => !!document.querySelector(`a.cite${b.getAttribute('href')}`)));
  assert.ok(backs.length && backs.every(Boolean), 'every back-link reaches a citation');
  // Back from the reference list to a citation inside a reading level that is not shown.
  const hidden = await page.evaluate(() => [...document.querySelectorAll('.level a.cite')].find((a) => !a.checkVisibility())?.id);
  assert.ok(hidden, 'a citation in a hidden reading level');
  await page.locator(`a.ref-back[href="#${hidden}"]`).click();
  assert.ok(await page.locator(`#${hidden}`).isVisible(), 'the back-link opens its level');
});

test('each glossary term shows its definition on keyboard focus, as its description', async () => {
  const page = await article();
  const terms = await page.locator('.article a.gloss-term').count();
  const defs = await page.evaluate(() => Object.fromEntries([...document.querySelectorAll('dl.glossary dt')].map((dt) => [dt.id, dt.nextElementSibling.textContent.trim()])));
  assert.deepEqual(Object.keys(defs).sort(), ['term-advantage', 'term-baseline', 'term-compatible', 'term-natural-gradient', 'term-score', 'term-visitation']);
  const seen = new Set();
  for (let i = 0; i < terms; i++) {
    const term = page.locator('.article a.gloss-term').nth(i);
    if (!(await term.isVisible())) continue; // in a reading level not shown
    // Reach it with the keyboard: focus it, step back with Shift+Tab, then forward with Tab.
    await term.focus();
    await page.keyboard.press('Shift+Tab');
    await page.keyboard.press('Tab');
    const r = await term.evaluate((a) => {
      const tip = document.getElementById(a.getAttribute('aria-describedby'));
      return { focused: document.activeElement === a, key: a.getAttribute('href').slice(1), tip: tip && tip.textContent, shown: tip && tip.checkVisibility(), role: tip && tip.getAttribute('role') };
    });
    assert.ok(r.focused, `term ${i} takes the keyboard focus`);
    assert.ok(r.shown, `term ${i} (${r.key}): its definition shows on focus`);
    assert.equal(r.role, 'tooltip');
    assert.ok(r.tip.endsWith(defs[r.key]), `term ${i} (${r.key}): the tooltip is the glossary's definition`);
    await page.keyboard.press('Escape');
    assert.equal(await page.evaluate((id) => document.getElementById(id).checkVisibility(), await term.getAttribute('aria-describedby')), false, `term ${i}: Escape hides it`);
    seen.add(r.key);
  }
  assert.deepEqual([...seen].sort(), Object.keys(defs).sort(), 'every glossary term is used and checked at least once');
});

test('on a touch screen the first tap on a glossary term shows its definition in place, the second follows the link', async () => {
  const page = await article({ viewport: { width: 390, height: 844 }, hasTouch: true, isMobile: true });
  const term = page.locator('.article a.gloss-term').filter({ visible: true }).first();
  await term.scrollIntoViewIfNeeded();
  const tipId = await term.getAttribute('aria-describedby');
  const href = await term.getAttribute('href');
  const state = () => page.evaluate((id) => ({ shown: document.getElementById(id).checkVisibility(), hash: location.hash, y: Math.round(scrollY) }), tipId);
  const before = await state();
  assert.equal(before.shown, false, 'no definition before the tap');
  await term.tap();
  const first = await state();
  assert.equal(first.shown, true, 'the first tap shows the definition');
  assert.notEqual(first.hash, href, 'and does not follow the link');
  assert.ok(Math.abs(first.y - before.y) <= 2, `the page stays where it was (${before.y} -> ${first.y})`);
  // A tap elsewhere closes it; the next tap opens it again and the one after follows the link.
  await page.locator('.article p').filter({ visible: true }).first().tap({ position: { x: 4, y: 4 } });
  assert.equal((await state()).shown, false, 'a tap elsewhere closes it');
  await term.tap();
  assert.equal((await state()).shown, true);
  await term.tap();
  assert.equal((await state()).hash, href, 'the second tap follows the link to the glossary');
});
