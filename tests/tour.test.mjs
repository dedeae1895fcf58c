// Browser tests of issue 9 items 1 and 2: the first screen holds the simulation (at 1280 x 800
// the whole grid, alignment lamp and return curve; at 390 x 844 the grid and the lamp), and
// the tour runs beside the simulation: each step, reached with Next, leaves the page's scroll
// position where it was, pauses at the step count its text names, and shows there the
// readouts the native core (`pglab run`) computes for that run; Back runs the step before.
// The tour's layouts pass axe-core in light and dark schemes.
//
//   bash scripts/build.sh && node --test --test-concurrency=1 tests/tour.test.mjs

import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { describe, test } from 'node:test';

import { shot } from './helpers/browser.mjs';
import { onScreen, pageOpener, readout, waitFor } from './helpers/page.mjs';
import { cli, fix, num, pct } from './helpers/reference.mjs';
import { ARTIFACTS, browserSuite } from './helpers/suite.mjs';

const suite = browserSuite();
const open = pageOpener(suite);

const DESKTOP = { width: 1280, height: 800 };
const PHONE = { width: 390, height: 844 };
/** How far the scroll position may move when a step runs (rounding, not a jump). */
const SCROLL_SLACK = 4;

describe('the first screen', () => {
  const cases = [
    [DESKTOP, ['#simulation .pg-grid', '#simulation .pg-lamp', '#simulation .pg-curve-svg']],
    [PHONE, ['#simulation .pg-grid', '#simulation .pg-lamp']],
  ];
  for (const [viewport, parts] of cases) {
    test(`at ${viewport.width} x ${viewport.height} it shows ${parts.map((p) => p.split(' ').at(-1)).join(', ')} without scrolling`, async () => {
      const page = await open('/', { viewport });
      assert.equal(await page.evaluate(() => scrollY), 0);
      for (const part of parts) {
        const { seen, box } = await onScreen(page, part, true);
        assert.ok(seen, `${part} at ${box} is not wholly inside the ${viewport.width} x ${viewport.height} viewport`);
      }
      // The paper's title is the page's one h1, a kicker line; the idea is one sentence.
      const h1 = await page.locator('h1').evaluate((el) => ({ size: parseFloat(getComputedStyle(el).fontSize), text: el.textContent }));
      assert.match(h1.text, /Policy Gradient Methods for Reinforcement Learning with Function Approximation/);
      assert.ok(h1.size <= 16, `the title is a kicker line (font size ${h1.size} px)`);
      const idea = await page.locator('.idea').textContent();
      assert.equal(idea.trim().split(/[.!?](\s|$)/).filter((s) => s && s.trim()).length, 1, `one sentence: ${idea}`);
      await shot(page, { path: `${ARTIFACTS}tour-first-screen-${viewport.width}.png` });
    });
  }
});

test('on wide screens each readout\'s value fits its card (the corridor\'s J of about -11.66 at step 100 000)', async () => {
  for (const width of [1100, 1280]) {
    const page = await open('/?preset=stochastic-optimum&steps=100000', { viewport: { width, height: 800 } });
    await waitFor(async () => (await readout(page.locator('#simulation'), 'Step count')) === '100\u2009000', 'the replay to end', 60_000);
    const boxes = await page.locator('#simulation .pg-readouts .pg-big').evaluateAll((els) => els.map((el) => {
      const card = el.closest('.pg-card').getBoundingClientRect();
      const r = el.getBoundingClientRect();
      const pad = parseFloat(getComputedStyle(el.closest('.pg-card')).paddingRight);
      // The text's own width (an inline box), not the block it sits in.
      const range = document.createRange();
      range.selectNodeContents(el);
      const text = range.getBoundingClientRect();
      return { value: el.textContent, fits: text.right <= card.right - pad + 0.5 && r.left >= card.left, text: Math.round(text.width), room: Math.round(card.width - 2 * pad) };
    }));
    const over = boxes.filter((b) => !b.fits).map((b) => `${b.value}: ${b.text} px in ${b.room} px`);
    assert.deepEqual(over, [], `at ${width} px every readout value fits its card`);
    assert.ok(boxes.some((b) => /^\u221211\.\d{4}$/.test(b.value)), `the corridor's return (about -11.66) is shown (${boxes.map((b) => b.value).join(', ')})`);
  }
});

/** What a step's button asks for (its data-tour-* attributes) and the step its text names. */
async function stepPlan(page, i) {
  return page.locator('.tour-step').nth(i).evaluate((li) => {
    const b = li.querySelector('button');
    const m = li.textContent.replace(/\s+/g, ' ').match(/pauses? at step ([\d,]+)/);
    return { ...b.dataset, named: m ? Number(m[1].replace(/,/g, '')) : null };
  });
}

/** The native run a step describes, as `pglab run` lines (line k: the state before step k). */
function reference(plan, preset, n) {
  if (plan.tourAdvance && plan.tourCritic) {
    // The link's replay prints its steps' lines, then one more step.
    return cli('--link', `preset=${preset}&steps=${n}&changes=${plan.tourAdvance}:critic=${plan.tourCritic}`, '--steps', '1');
  }
  const extra = plan.tourBaseline ? ['--baseline', plan.tourBaseline] : [];
  return cli('--preset', preset, ...extra, '--steps', String(n + 1));
}

/** The readouts after `n` steps of `ref`: the step just taken (n - 1) and J(theta_n). */
function expected(ref, n) {
  const last = ref[n - 1];
  return {
    'Step count': String(n),
    Return: fix(ref[n].return, 4),
    Alignment: last.alignment === null ? '\u2014' : fix(last.alignment, 2),
    'Critic error': last.critic_error === null ? '\u2014' : pct(last.critic_error),
  };
}

async function readAll(scope) {
  const out = {};
  for (const name of ['Step count', 'Return', 'Alignment', 'Critic error']) out[name] = (await readout(scope, name)).trim();
  out['Step count'] = String(num(out['Step count'])); // "2 000" (a thin space) is 2000
  return out;
}

/** Wait until every scope's step count is `n` and has stayed there (paused, not passing by). */
async function pausedAt(page, scopes, n) {
  const counts = async () => Promise.all(scopes.map(async (s) => num(await readout(s, 'Step count'))));
  await waitFor(async () => (await counts()).every((k) => k === n), `every run at step ${n} (${(await counts()).join(', ')})`, 90_000);
  await page.waitForTimeout(600);
  assert.deepEqual(await counts(), scopes.map(() => n), `still at step ${n}: paused`);
}

for (const viewport of [DESKTOP, PHONE]) {
  test(`at ${viewport.width} x ${viewport.height} each tour step pauses where its text says, matching the native core, without moving the page`, async () => {
    // Played 8 times faster than the steps' speeds (state.js's PACE): the same pauses and numbers.
    const page = await open('/', { viewport, init: () => { window.pglabPace = 8; } });
    const n = await page.locator('.tour-step').count();
    assert.equal(n, 10, 'ten steps');
    // Scrolled to the tour, as a reader would, before the first step.
    const first = page.locator('.tour-step').first().locator('button');
    await first.scrollIntoViewIfNeeded();
    for (let i = 0; i < n; i++) {
      const plan = await stepPlan(page, i);
      assert.ok(plan.named, `step ${i + 1}'s text names the step it pauses at`);
      assert.equal(Number(plan.tourUntil), plan.named, `step ${i + 1}: its button pauses where its text says`);
      const y0 = await page.evaluate(() => scrollY);
      // The first step by its own button, the others by Next.
      if (i === 0) await first.click();
      else await page.getByRole('button', { name: 'Next', exact: true }).click();
      assert.match(await page.locator('.tour-where').textContent(), new RegExp(`^Step ${i + 1} of ${n}$`));
      assert.match(await page.locator('.tour-status').textContent(), /^Done: /, `step ${i + 1} was handled`);
      const visible = await page.locator('.tour-step:not([hidden])').evaluateAll((els) => els.map((el) => [...el.parentElement.children].indexOf(el)));
      assert.deepEqual(visible, [i], 'only the current step is shown');

      const keys = plan.tourCompare ? plan.tourCompare.split(',') : [plan.tourPreset];
      const scopes = plan.tourCompare ? keys.map((_, j) => page.locator('.lab-compare .cmp-panel').nth(j)) : [page.locator('#simulation')];
      if (plan.tourCompare) await waitFor(async () => (await page.locator('.lab-compare .cmp-panel').count()) === keys.length, 'the tour\'s compare panels');
      await pausedAt(page, scopes, plan.named);
      const y1 = await page.evaluate(() => scrollY);
      assert.ok(Math.abs(y1 - y0) <= SCROLL_SLACK, `step ${i + 1} moved the page from ${y0} to ${y1}`);
      for (let j = 0; j < keys.length; j++) {
        if (plan.tourCompare) assert.equal(await scopes[j].getByLabel('Preset', { exact: true }).inputValue(), keys[j], `panel ${j + 1}'s preset`);
        assert.deepEqual(await readAll(scopes[j]), expected(reference(plan, keys[j], plan.named), plan.named), `step ${i + 1}, ${keys[j]}`);
      }
      // The simulation (or the panels) and the step are both in view.
      for (const s of scopes) assert.ok((await onScreen(page, `${plan.tourCompare ? '.lab-compare' : '#simulation'} .pg-grid`)).seen, `step ${i + 1}: the grid is in view`);
      assert.ok((await onScreen(page, '.tour-step:not([hidden])')).seen, `step ${i + 1}: its text is in view`);
      // The evidence the step cites, wholly on screen (issue 22 item 5): on a wide screen a
      // side-by-side step's overlaid chart and strip and each panel's readouts; on a phone a
      // step citing the curve shows the pinned curve, its strip and the downhill count, and
      // the step's text starts below the pinned simulation.
      if (plan.tourCompare) {
        // The overlaid chart on a wide screen; on a phone each panel's readouts, compact rows
        // under its grid, are what the step's text cites.
        const parts = viewport === DESKTOP ? ['.lab-compare .cmp-chart-svg', '.lab-compare .cmp-strip-svg'] : [];
        for (const part of parts) {
          const { seen, box } = await onScreen(page, part, true);
          assert.ok(seen, `step ${i + 1}: ${part} at ${box} is not wholly inside 1280 x 800`);
        }
        for (let j = 0; j < keys.length; j++) {
          for (const name of ['Alignment', 'Critic error', 'Return', 'Step count']) {
            const inside = await scopes[j].getByLabel(name, { exact: true }).evaluate((el) => {
              const r = el.getBoundingClientRect();
              const card = el.closest('.pg-card').getBoundingClientRect();
              return r.height > 0 && r.top >= 0 && r.bottom <= innerHeight && r.left >= 0 && r.right <= innerWidth && r.left >= card.left && r.right <= card.right + 0.5;
            });
            assert.ok(inside, `step ${i + 1}: panel ${j + 1}'s ${name} is not wholly on screen at ${viewport.width} x ${viewport.height}`);
          }
        }
      }
      if (plan.tourCite === 'curve') {
        for (const part of ['#simulation .pg-curve-svg', '#simulation .pg-strip-svg', '#simulation .pg-strip-foot']) {
          const { seen, box } = await onScreen(page, part, true);
          assert.ok(seen, `step ${i + 1}: ${part} at ${box} is not wholly inside ${viewport.width} x ${viewport.height}`);
        }
        // The count the step's text gives ("59 steps have negative alignment") is the one shown.
        const shown = await page.locator('#simulation .pg-strip-foot').textContent();
        const said = /(\d+) steps have negative alignment/.exec(await page.locator('.tour-step:not([hidden])').textContent())?.[1];
        assert.ok(said && shown.includes(`steps downhill: ${said} of ${plan.named}`), `step ${i + 1}: the text's ${said} downhill steps vs "${shown}"`);
      }
      if (viewport === PHONE) {
        const covered = await page.evaluate(() => {
          const stage = document.querySelector('.lab-stage').getBoundingClientRect();
          const text = document.querySelector('.tour-step:not([hidden]) p').getBoundingClientRect();
          return { stage: stage.bottom, text: text.top, vh: innerHeight };
        });
        assert.ok(covered.text >= covered.stage && covered.text < covered.vh - 100, `step ${i + 1}: the step's text starts at ${covered.text}, the pinned view ends at ${covered.stage}`);
      }
      if (plan.tourSelect === 'start') {
        const selected = await page.locator('#simulation .pg-grid .pg-selected').evaluate((g) => g.querySelector('.pg-start-text') !== null);
        assert.ok(selected, `step ${i + 1}: the start cell is selected`);
      }
      if (i === 0 || i === 3) await shot(page, { path: `${ARTIFACTS}tour-step${i + 1}-${viewport.width}.png` });
    }
    // Back runs the step before, again from its start.
    await page.getByRole('button', { name: 'Back', exact: true }).click();
    assert.match(await page.locator('.tour-where').textContent(), /^Step 9 of 10$/);
    await pausedAt(page, [page.locator('#simulation')], 300);
    assert.equal(await page.locator('#simulation').getByLabel('Value baseline', { exact: true }).isChecked(), false, 'step 9 has the baseline off');
    // Leaving the tour (a narrow screen's cover) gives the page back where it was.
    if (viewport === PHONE) {
      const y0 = await page.evaluate(() => scrollY);
      await page.getByRole('button', { name: 'Leave the tour', exact: true }).click();
      assert.equal(await page.locator('[data-lab]').getAttribute('data-touring'), null);
      assert.ok(Math.abs((await page.evaluate(() => scrollY)) - y0) <= SCROLL_SLACK, 'leaving the tour keeps the scroll position');
      assert.ok((await onScreen(page, '.tour-step:not([hidden])')).seen, 'the step is where the reader left it');
    }
  });
}

const AXE = readFileSync(createRequire(import.meta.url).resolve('axe-core/axe.min.js'), 'utf8');
/** Serious and critical violations in the top of the page this issue built: the site's head,
 * the article's header and the lab (the simulation and the tour). */
async function audit(page) {
  await page.evaluate(`${AXE}\n;undefined`);
  return page.evaluate(async () => {
    const context = { include: [['.site-head'], ['.article-header'], ['[data-lab]']] };
    const r = await globalThis.axe.run(context, { resultTypes: ['violations'], preload: { assets: ['media'] } });
    return r.violations
      .filter((v) => v.impact === 'serious' || v.impact === 'critical')
      .map((v) => `${v.id} (${v.impact}): ${v.nodes.slice(0, 3).map((n) => n.target.join(' ')).join(', ')}`);
  });
}

for (const colorScheme of ['light', 'dark']) {
  for (const viewport of [DESKTOP, PHONE]) {
    test(`axe: the first screen and a running tour step at ${viewport.width} px (${colorScheme})`, async () => {
      const page = await open('/', { viewport, colorScheme });
      assert.deepEqual(await audit(page), [], 'the first screen');
      await page.locator('.tour-step').first().locator('button').click();
      await pausedAt(page, [page.locator('#simulation')], 10);
      assert.deepEqual(await audit(page), [], 'step 1, paused');
      await page.getByRole('button', { name: 'Next', exact: true }).click();
      await page.getByRole('button', { name: 'Next', exact: true }).click();
      await page.getByRole('button', { name: 'Next', exact: true }).click();
      await pausedAt(page, [0, 1].map((j) => page.locator('.lab-compare .cmp-panel').nth(j)), 150);
      assert.deepEqual(await audit(page), [], 'step 4, side by side');
    });
  }
}
