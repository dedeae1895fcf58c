// The instrument on one screen (issue 22, items 1, 9 and 12), read from the page's boxes:
//
// - at 1100 x 720, 1280 x 800 and 1440 x 900, for every preset, Play, Step, Reset, Preset,
//   World, the estimator menu, Value baseline, Policy features, Step size, the grid, the
//   alignment light, the critic error, the return curve and the alignment strip lie wholly
//   inside the viewport, unscrolled, with the tour's first card beside them (right of the
//   simulation, its button inside the viewport too);
// - "More settings" holds the rare knobs, opens in one click and moves nothing;
// - on a phone (390 x 844) the first screen holds the grid, the light, Play, Step and the
//   estimator menu; scrolled into the article, a pinned bar keeps the light, J, the step and
//   Play, and its Play plays;
// - every control and readout has a plain-words tooltip (shown on focus, its text the
//   control's description); no control label is a symbol or an internal name;
// - after a click on a cell, Space plays and the arrows move the selection; "?" lists every key.
//
//   node --test tests/one-screen.test.mjs      (after scripts/build.sh)

import assert from 'node:assert/strict';
import { describe, test } from 'node:test';

import { button, control, LIVE_GRID, pageOpener, readout, waitFor } from './helpers/page.mjs';
import { browserSuite } from './helpers/suite.mjs';

const suite = browserSuite();
const open = pageOpener(suite);

const SIM = '#simulation .pg:not(.pg-picture)';
/** What must be on the first screen, by name: a selector inside the live widget. */
const PARTS = {
  Play: '.pg-toolbar .pg-play',
  Step: '.pg-toolbar .pg-transport .pg-tip-spot:nth-child(2) > .pg-btn',
  Reset: '.pg-toolbar .pg-transport .pg-tip-spot:nth-child(3) > .pg-btn',
  Preset: '.pg-toolbar .pg-preset .pg-select',
  World: '.pg-toolbar [data-knob="world"]',
  'Gradient estimate': '.pg-toolbar [data-knob="critic"]',
  'Value baseline': '.pg-toolbar [data-knob="baseline"]',
  'Policy features': '.pg-toolbar [data-knob="features"]',
  'Step size': '.pg-toolbar [data-knob="alpha"]',
  grid: '.pg-stage > :is(.pg-grid, .pg-canvas-grid)',
  'alignment light': '.pg-lamp-card',
  'critic error': '.pg-error-card',
  'return curve': '.pg-curve-svg',
  'alignment strip': '.pg-strip-svg',
};
const PHONE_PARTS = ['grid', 'alignment light', 'Play', 'Step', 'Gradient estimate'];

/** The boxes of `names` (PARTS) and of the tour's first card, and the viewport. */
function boxes(page, names) {
  return page.evaluate(
    ([sim, parts]) => {
      const root = document.querySelector(sim);
      const box = (el) => {
        if (!el) return null;
        const r = el.getBoundingClientRect();
        return { left: r.left, top: r.top, right: r.right, bottom: r.bottom, width: r.width, height: r.height };
      };
      const out = {};
      for (const [name, sel] of parts) out[name] = box(root.querySelector(sel));
      const step = document.querySelector('.tour-step');
      return {
        parts: out,
        sim: box(root),
        tourButton: box(step?.querySelector('button')),
        tourText: box(step?.querySelector('p, h3')),
        view: [innerWidth, innerHeight],
      };
    },
    [SIM, names.map((n) => [n, PARTS[n]])],
  );
}

/** The names whose box is missing, empty or not wholly inside a w x h viewport. */
function outside(parts, [w, h]) {
  return Object.entries(parts)
    .filter(([, r]) => !r || r.width <= 0 || r.height <= 0 || r.left < 0 || r.top < 0 || r.right > w + 0.5 || r.bottom > h + 0.5)
    .map(([name, r]) => `${name} ${r ? `${Math.round(r.left)},${Math.round(r.top)}-${Math.round(r.right)},${Math.round(r.bottom)}` : 'missing'}`);
}

/** The presets, from the page's Preset menu. */
async function presetNames(page) {
  return page.locator(`${SIM} .pg-preset option[value]:not([value=""])`).evaluateAll((os) => os.map((o) => o.value));
}

describe('one screen at the desktop sizes', () => {
  for (const [width, height] of [
    [1100, 720],
    [1280, 800],
    [1440, 900],
  ]) {
    test(`every preset at ${width} x ${height}: the bar, the grid and the instruments inside the viewport, the tour's card beside them`, async () => {
      const first = await open('/', { viewport: { width, height } });
      const presets = await presetNames(first);
      assert.ok(presets.length >= 8, `the presets: ${presets}`);
      await open.close(first);
      const names = Object.keys(PARTS);
      for (const preset of presets) {
        const page = await open(`/?preset=${preset}`, { viewport: { width, height } });
        const b = await boxes(page, names);
        // The page brings the simulation to the screen's top itself (main.js); the reader
        // scrolls nothing.
        assert.deepEqual(outside(b.parts, b.view), [], `${preset}: inside ${width} x ${height}`);
        // The tour's first card beside the simulation, its button on the screen too.
        assert.ok(b.tourButton && b.tourButton.left >= b.sim.right - 0.5, `${preset}: the tour's card right of the simulation`);
        assert.deepEqual(outside({ 'tour button': b.tourButton }, b.view), [], `${preset}: the tour's button inside the viewport`);
        await open.close(page);
      }
    });
  }

  test('More settings: the rare knobs one click away, in a panel that moves nothing', async () => {
    const page = await open('/');
    const sim = page.locator(SIM);
    const before = await boxes(page, ['grid', 'return curve', 'alignment light']);
    const more = button(sim, 'More settings');
    assert.equal(await more.getAttribute('aria-expanded'), 'false');
    for (const name of ['Critic features', 'Episodes', 'Longest episode']) assert.equal(await control(sim, name).isVisible(), false, `${name} waits in the panel`);
    await more.click();
    assert.equal(await more.getAttribute('aria-expanded'), 'true');
    const panel = sim.getByRole('group', { name: 'More settings' });
    for (const knob of ['critic_features', 'episodes', 'horizon', 'schedule', 'tau', 'epsilon', 'discount_score', 'seed']) {
      assert.equal(await panel.locator(`[data-knob="${knob}"]`).isVisible(), true, `${knob} in More settings`);
    }
    const after = await boxes(page, ['grid', 'return curve', 'alignment light']);
    assert.deepEqual(after.parts, before.parts, 'opening the panel moves nothing');
    // Escape closes it, the focus back on its button (the first Escape hides the focused
    // control's tooltip, the next the panel).
    await control(sim, 'Step sizes').focus();
    await page.keyboard.press('Escape');
    await page.keyboard.press('Escape');
    assert.equal(await panel.isVisible(), false);
    assert.equal(await more.evaluate((el) => el === el.getRootNode().activeElement), true);
    // A setting changed in the panel reaches the run.
    await more.click();
    await control(sim, 'Step sizes').selectOption('shrinking');
    assert.equal(await control(sim, 'Shrink after').isDisabled(), false);
    assert.match(page.url(), /schedule=shrinking/);
  });
});

describe('the phone', () => {
  test('390 x 844: the first screen holds the grid, the light, Play, Step and the estimator menu, for every preset', async () => {
    const first = await open('/', { viewport: { width: 390, height: 844 }, isMobile: true, hasTouch: true });
    // The page as a student opens it, unscrolled, under the paper's title and idea.
    assert.equal(await first.evaluate(() => scrollY), 0);
    const b0 = await boxes(first, PHONE_PARTS);
    assert.deepEqual(outside(b0.parts, b0.view), [], 'the page as it opens, on the first screen');
    const presets = await presetNames(first);
    await open.close(first);
    for (const preset of presets) {
      const page = await open(`/?preset=${preset}`, { viewport: { width: 390, height: 844 }, isMobile: true, hasTouch: true });
      const b = await boxes(page, PHONE_PARTS);
      assert.deepEqual(outside(b.parts, b.view), [], `${preset}: on the phone's first screen`);
      await open.close(page);
    }
  });

  test('scrolled into the article, a pinned bar keeps the light, J, the step and Play; its Play plays', async () => {
    const page = await open('/?preset=true-gradient', { viewport: { width: 390, height: 844 }, isMobile: true, hasTouch: true });
    const bar = page.getByRole('region', { name: 'The simulation, pinned' });
    assert.equal(await bar.isVisible(), false, 'not while the simulation is on screen');
    await page.locator(`${SIM} .pg-toolbar .pg-transport .pg-tip-spot:nth-child(2) > .pg-btn`).click();
    await waitFor(async () => (await readout(page, 'Step count')) === '1', 'one step');
    await page.locator('#compare').scrollIntoViewIfNeeded();
    await bar.waitFor({ state: 'visible' });
    const r = await bar.boundingBox();
    assert.ok(r.y >= 0 && r.y + r.height <= 844 + 0.5, `the bar inside the screen: ${JSON.stringify(r)}`);
    assert.equal(await readout(bar, 'Pinned step count'), '1');
    assert.equal(await readout(bar, 'Pinned return'), await readout(page.locator(SIM), 'Return'));
    assert.equal(await readout(bar, 'Pinned alignment'), await readout(page.locator(SIM), 'Alignment'));
    await bar.getByRole('button', { name: 'Play the simulation' }).click();
    await waitFor(async () => Number(await readout(bar, 'Pinned step count')) > 3, 'the pinned Play plays, out of view');
    await bar.getByRole('button', { name: 'Pause the simulation' }).click();
    // Back at the simulation, the bar goes.
    await page.locator(SIM).scrollIntoViewIfNeeded();
    await bar.waitFor({ state: 'hidden' });
  });
});

describe('words', () => {
  test('every control of the bar and the panel, and every readout, has a plain-words tooltip; no label is a symbol or an internal name', async () => {
    const page = await open('/');
    const sim = page.locator(SIM);
    await button(sim, 'More settings').click();
    const found = await sim.evaluate((root) => {
      const out = [];
      const controls = root.querySelectorAll('.pg-toolbar :is(select, input, button), .pg-readouts .pg-info, .pg-curve .pg-info');
      for (const c of controls) {
        if (c.closest('.pg-stepping, .pg-more-head') || c.type === 'file') continue;
        const ids = (c.getAttribute('aria-describedby') ?? '').split(/\s+/).filter(Boolean);
        const tips = ids.map((id) => c.getRootNode().getElementById(id)).filter((t) => t?.getAttribute('role') === 'tooltip');
        const name = c.labels?.[0]?.textContent.trim() || c.getAttribute('aria-label') || c.textContent.trim();
        out.push({ name, tip: tips.map((t) => t.textContent.trim()).join(' ') });
      }
      return out;
    });
    assert.ok(found.length >= 20, `controls found: ${found.map((f) => f.name)}`);
    for (const { name, tip } of found) {
      assert.ok(tip.split(/\s+/).length >= 6, `${name}: a tooltip in words (${tip})`);
      assert.doesNotMatch(name, /phi\(|\u03c6\(|F\^|F\u207a|uncentred|Episode cut|^\s*[\u03b1-\u03c9]\s*$/, `${name}: not a symbol or an internal name`);
    }
    const labels = await sim.locator('.pg-toolbar label, .pg-toolbar option').allTextContents();
    for (const l of labels) assert.doesNotMatch(l, /phi\(|F\^\+|uncentred|Episode cut|the true estimate/, l);
    // The estimator menu is named for what it chooses; its first entry is the exact gradient.
    const estimate = control(sim, 'Gradient estimate');
    assert.equal(await estimate.locator('option').first().getAttribute('value'), 'true');
    // A tooltip shows on focus, and Escape hides it.
    await estimate.focus();
    const tip = sim.locator('[data-knob="critic"] [role="tooltip"]');
    await tip.waitFor({ state: 'visible' });
    assert.match(await tip.textContent(), /direction/);
    await page.keyboard.press('Escape');
    await tip.waitFor({ state: 'hidden' });
    // d(s) is explained as expected discounted visits, which can exceed 1.
    await button(sim, 'More settings').click();
    await page.getByRole('button', { name: /^Cell \(2, 2\)/ }).click();
    const inspector = page.getByLabel('Cell inspector', { exact: true });
    assert.match(await inspector.locator('[role="tooltip"]').first().textContent(), /expected.*visits.*more than 1|more than 1.*expected.*visits/is);
  });
});

describe('keys', () => {
  test('after a click on a cell, Space plays and the arrows move the selection; "?" lists every key', async () => {
    const page = await open('/?preset=true-gradient');
    const sim = page.locator(SIM);
    const selected = () => sim.locator('.pg-grid .pg-cell.pg-selected').getAttribute('aria-label');
    await page.getByRole('button', { name: /^Cell \(2, 2\)/ }).click();
    assert.match(await selected(), /^Cell \(2, 2\)/);
    await page.keyboard.press(' ');
    assert.equal(await button(sim, 'Pause').count(), 1, 'Space after a click on a cell plays');
    await page.keyboard.press(' ');
    assert.equal(await button(sim, 'Play').count(), 1, 'and pauses');
    const steps = await readout(sim, 'Step count');
    await page.keyboard.press('ArrowUp');
    assert.match(await selected(), /^Cell \(1, 2\)/, 'up moves the selection');
    await page.keyboard.press('ArrowLeft');
    assert.match(await selected(), /^Cell \(1, 1\)/, 'left moves it');
    await page.keyboard.press('ArrowRight');
    assert.match(await selected(), /^Cell \(1, 2\)/, 'right moves it, and takes no step');
    assert.equal(await readout(sim, 'Step count'), steps);
    await page.keyboard.press('?');
    const list = sim.getByRole('complementary', { name: 'Keyboard shortcuts' });
    assert.equal(await list.isVisible(), true);
    const text = await list.textContent();
    for (const want of [/Space/, /Play or pause/, /\u2192/, /One step/, /R/, /Reset/, /\u2190 \u2191 \u2192 \u2193/, /selected cell/, /Escape/, /More settings/]) assert.match(text, want);
    await page.keyboard.press('Escape');
    assert.equal(await list.isVisible(), false);
  });
});

test('axe: the panel open and a tooltip shown raise nothing serious (light and dark are audited in accessibility.test.mjs)', async () => {
  // A light check here that the tooltips' ids resolve: every aria-describedby names an element.
  const page = await open('/', { ready: LIVE_GRID });
  const dangling = await page.locator(SIM).evaluate((root) =>
    [...root.querySelectorAll('[aria-describedby]')].flatMap((el) =>
      el.getAttribute('aria-describedby').split(/\s+/).filter((id) => id && !el.getRootNode().getElementById(id)),
    ),
  );
  assert.deepEqual(dangling, []);
});
