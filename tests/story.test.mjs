// Browser tests of issue 9's scrolling, touch and reading aids: End reaches the end of the
// page in one press (the article is laid out at its real size, not at a placeholder's guess),
// nothing on the first screen moves while the page loads, every touch target on a phone is at
// least 44 x 44 px, the six reading-level tabs share one row at 390 px, and the headings' "#"
// anchors stay hidden until their heading is hovered or the anchor has the focus.
//
//   bash scripts/build.sh && node --test --test-concurrency=1 tests/story.test.mjs

import assert from 'node:assert/strict';
import { describe, test } from 'node:test';

import { shot } from './helpers/browser.mjs';
import { button, pageOpener, waitFor } from './helpers/page.mjs';
import { ARTIFACTS, browserSuite } from './helpers/suite.mjs';

const suite = browserSuite();
const open = pageOpener(suite);

const DESKTOP = { width: 1280, height: 800 };
const PHONE = { width: 390, height: 844 };
const MIN = 44;

const atBottom = (page) => page.evaluate(() => {
  const el = document.documentElement;
  return { y: scrollY, inner: innerHeight, height: el.scrollHeight, bottom: scrollY + innerHeight >= el.scrollHeight - 2 };
});

/** Wait until the scroll position has not changed for 300 ms (a smooth scroll has ended).
 * On a loaded machine a key's smooth scroll can start late, so first give it up to 10 s to
 * reach the bottom (one press still: nothing presses again). */
async function settled(page) {
  await waitFor(async () => (await atBottom(page)).bottom, 'the scroll to reach the bottom', 10_000).catch(() => {});
  let last = -1;
  let since = Date.now();
  await waitFor(async () => {
    const y = await page.evaluate(() => scrollY);
    if (y !== last) {
      last = y;
      since = Date.now();
    }
    return Date.now() - since > 300;
  }, 'the scroll to settle');
}

/** The layout shifts the page records from its first paint (buffered), summed. */
const recordShifts = () => {
  window.__shifts = [];
  new PerformanceObserver((list) => {
    for (const e of list.getEntries()) if (!e.hadRecentInput) window.__shifts.push(e.value);
  }).observe({ type: 'layout-shift', buffered: true });
};

describe('scrolling', () => {
  for (const viewport of [DESKTOP, PHONE]) {
    test(`End reaches the end of the page in one press at ${viewport.width} x ${viewport.height}`, async () => {
      const page = await open('/', { viewport });
      // Pressed as soon as the grid is there, the way a reader might: the page lays itself out
      // before the key's scroll.
      await page.keyboard.press('End');
      await settled(page);
      const first = await atBottom(page);
      assert.ok(first.bottom, `one End: scrollY ${first.y} + ${first.inner} < ${first.height}`);
      // And the page does not grow under the reader afterwards.
      await page.waitForTimeout(1500);
      const later = await atBottom(page);
      assert.ok(later.bottom, `1.5 s later: scrollY ${later.y} + ${later.inner} < ${later.height} (was ${first.height})`);
      // Once laid out, from the top again: still one press.
      await page.evaluate(() => scrollTo(0, 0));
      await page.keyboard.press('End');
      await settled(page);
      const again = await atBottom(page);
      assert.ok(again.bottom, `End from the top: scrollY ${again.y} + ${again.inner} < ${again.height}`);
    });

    test(`nothing on the first screen moves while the page loads at ${viewport.width} x ${viewport.height}`, async () => {
      const page = await open('/', { viewport, init: recordShifts });
      await waitFor(() => page.evaluate(() => document.documentElement.classList.contains('pg-laid-out')), 'the article to be laid out');
      await page.waitForTimeout(500);
      const shifts = await page.evaluate(() => window.__shifts);
      const cls = shifts.reduce((s, v) => s + v, 0);
      assert.ok(cls < 0.01, `cumulative layout shift ${cls} (${shifts.length} shifts)`);
      assert.equal(await page.evaluate(() => scrollY), 0, 'the page stays at the top');
    });
  }

  test('a link to a heading lands on it once the page is laid out', async () => {
    const page = await open('/#assessment');
    await waitFor(() => page.evaluate(() => document.documentElement.classList.contains('pg-laid-out')), 'the article to be laid out');
    await page.waitForTimeout(800);
    const top = await page.evaluate(() => document.getElementById('assessment').getBoundingClientRect().top);
    assert.ok(top >= -2 && top < 80, `#assessment at ${top} px from the top of the viewport`);
  });
});

describe('touch targets on a phone', () => {
  /** The box a tap lands on: a checkbox's label (it toggles the box), else the element itself. */
  const hitBoxes = (page, selector) => page.locator(selector).evaluateAll((els) => els
    .filter((el) => el.getClientRects().length > 0)
    .map((el) => {
      const hit = el.type === 'checkbox' ? (el.closest('label') ?? (el.id && document.querySelector(`label[for="${el.id}"]`)) ?? el) : el;
      const r = hit.getBoundingClientRect();
      const name = el.getAttribute('aria-label') || (el.closest('label, .pg-field')?.textContent ?? el.textContent).trim().replace(/\s+/g, ' ').slice(0, 40);
      return { name, width: r.width, height: r.height };
    }));
  const assertBig = (boxes, what) => {
    assert.ok(boxes.length > 0, `some ${what} to measure`);
    const small = boxes.filter((b) => b.width < MIN - 0.5 || b.height < MIN - 0.5);
    assert.deepEqual(small.map((b) => `${b.name}: ${b.width.toFixed(1)} x ${b.height.toFixed(1)}`), [], `${what} at least ${MIN} x ${MIN} px`);
  };

  test('the checkboxes, sliders, buttons and tabs are at least 44 x 44 px at 390 x 844', async () => {
    const page = await open('/', { viewport: PHONE });
    const sim = '#simulation';
    // The rare knobs (the schedule's tau, the speed) are measured too, in More settings.
    await button(page.locator(sim), 'More settings').click();
    const boxes = {
      checkboxes: await hitBoxes(page, `${sim} input[type="checkbox"]`),
      sliders: await hitBoxes(page, `${sim} input[type="range"]`),
      buttons: await hitBoxes(page, `${sim} button:not([role="tab"])`),
      'level tabs': await hitBoxes(page, '.level-tabs [role="tab"]'),
    };
    assert.ok(boxes.checkboxes.length >= 3, `${boxes.checkboxes.length} checkboxes`);
    assert.ok(boxes.sliders.length >= 3, `${boxes.sliders.length} sliders`);
    for (const [what, list] of Object.entries(boxes)) assertBig(list, what);
    await shot(page, { path: `${ARTIFACTS}story-390-first-screen.png` });
  });

  test('side by side, the Remove buttons and each panel\'s controls are at least 44 x 44 px', async () => {
    const page = await open('/', { viewport: PHONE });
    await button(page, 'Open the side-by-side view').click();
    const cmp = page.locator('.cmp');
    await cmp.waitFor();
    await waitFor(async () => (await cmp.locator('.cmp-panel').count()) >= 2, 'the panels');
    const remove = await hitBoxes(page, '.cmp-panel-head button');
    assert.ok(remove.length >= 2 && remove.every((b) => /^Remove/.test(b.name)), `Remove buttons: ${remove.map((b) => b.name)}`);
    assertBig(remove, 'Remove buttons');
    assertBig(await hitBoxes(page, '.cmp button, .cmp input[type="checkbox"], .cmp input[type="range"]'), 'side-by-side controls');
    await page.locator('.cmp-panel').first().scrollIntoViewIfNeeded();
    await shot(page, { path: `${ARTIFACTS}story-390-side-by-side.png` });
  });
});

describe('reading aids', () => {
  test('the six reading-level tabs share one row at 390 px, inside the page', async () => {
    const page = await open('/', { viewport: PHONE });
    const tabs = page.locator('.level-tabs [role="tab"]');
    await tabs.first().waitFor();
    const { boxes, list } = await page.locator('.level-tabs').evaluate((el) => ({
      list: el.getBoundingClientRect().toJSON(),
      boxes: [...el.querySelectorAll('[role="tab"]')].map((t) => ({ name: t.textContent, ...t.getBoundingClientRect().toJSON() })),
    }));
    assert.equal(boxes.length, 6);
    const tops = boxes.map((b) => Math.round(b.top));
    assert.ok(Math.max(...tops) - Math.min(...tops) <= 1, `one row: tops ${tops}`);
    for (let i = 1; i < boxes.length; i++) assert.ok(boxes[i].left >= boxes[i - 1].right - 1, `${boxes[i].name} after ${boxes[i - 1].name}`);
    assert.ok(boxes[0].left >= list.left - 1 && boxes.at(-1).right <= list.right + 1, `inside the tab list: ${boxes[0].left}..${boxes.at(-1).right} in ${list.left}..${list.right}`);
    assert.ok(list.right <= PHONE.width, `the list fits the viewport: right edge ${list.right}`);
    // No label is broken inside a word: a tab's text takes two lines at most, and only if it
    // has a space or a hyphen to wrap at.
    for (const b of boxes) {
      const lines = await tabs.filter({ hasText: b.name }).evaluate((t) => {
        const range = document.createRange();
        range.selectNodeContents(t);
        return new Set([...range.getClientRects()].map((r) => Math.round(r.top))).size;
      });
      assert.ok(lines <= (/[ -]/.test(b.name) ? 2 : 1), `"${b.name}" on ${lines} lines`);
    }
    await tabs.first().scrollIntoViewIfNeeded();
    await shot(page, { path: `${ARTIFACTS}story-390-level-tabs.png` });
  });

  test('heading anchors are hidden until their heading is hovered or the anchor is focused', async () => {
    const page = await open('/');
    const anchors = page.locator('.article .heading-anchor');
    assert.ok((await anchors.count()) > 30);
    const opacity = (loc) => loc.evaluate((el) => Number(getComputedStyle(el).opacity));
    // At rest every anchor is transparent.
    const resting = await anchors.evaluateAll((els) => els.map((el) => Number(getComputedStyle(el).opacity)));
    assert.deepEqual([...new Set(resting)], [0], 'every anchor at opacity 0');
    for (const id of ['executive-summary', 'how-it-works', 'the-natural-gradient']) {
      const heading = page.locator(`#${id}`);
      const anchor = heading.locator('.heading-anchor');
      await heading.scrollIntoViewIfNeeded();
      await heading.hover();
      await waitFor(async () => (await opacity(anchor)) === 1, `#${id}'s anchor on hover`);
      await page.mouse.move(1, 1);
      await waitFor(async () => (await opacity(anchor)) === 0, `#${id}'s anchor hidden again`);
    }
    // The keyboard: Tab onto an anchor shows it.
    const anchor = page.locator('#assessment .heading-anchor');
    await anchor.focus();
    await waitFor(async () => (await opacity(anchor)) === 1, 'a focused anchor');
    await anchor.blur();
    await waitFor(async () => (await opacity(anchor)) === 0, 'the anchor hidden after blur');
  });
});
