// Debian's Chromium through playwright-core (never `playwright install`), and what tests and the
// bench read from its pages (an Element Timing entry's presentation time).

import { chromium } from 'playwright-core';

export const CHROMIUM = process.env.PGLAB_CHROMIUM ?? '/usr/bin/chromium';

/**
 * Whether the tests write their screenshots into tests/artifacts/ (`PGLAB_SHOTS=1`): for a
 * person to look at; nothing compares them, so the suite skips the capture by default (a
 * 1,600 px element at 2x took 20-30 s). The tests' assertions run either way.
 */
export const SHOTS = process.env.PGLAB_SHOTS === '1';

/** `target.screenshot(options)` (a page or a locator) when SHOTS is on. */
export async function shot(target, options) {
  if (SHOTS) await target.screenshot(options);
}

export function launch() {
  return chromium.launch({
    executablePath: CHROMIUM,
    args: [
      '--headless',
      '--no-sandbox',
      '--disable-gpu',
      '--disable-quic',
      '--no-first-run',
      '--disable-background-networking',
      '--disable-component-update',
      '--disable-sync',
    ],
  });
}

/**
 * Runs in every document of a context (each page and each iframe) before its own scripts:
 * turns every Content-Security-Policy violation into a console error, which openPage records.
 * Chromium logs most violations itself, but not in a form one can count on; this names the
 * directive and the document. The event is composed and bubbles, so a violation inside a
 * shadow root reaches the document too.
 */
function reportPolicyViolations() {
  const report = console.error.bind(console);
  document.addEventListener(
    'securitypolicyviolation',
    (e) => {
      const where = `${e.sourceFile || e.documentURI}:${e.lineNumber}:${e.columnNumber}`;
      const sample = e.sample ? ` "${e.sample}"` : '';
      report(`CSP violation: ${e.effectiveDirective} refused ${e.blockedURI || 'inline'} at ${where}${sample}`);
    },
    true,
  );
}

/** Set before the page's scripts run: main.js and embed.js then expose `window.pglab`. */
function askForHandle() {
  window.__PGLAB_TEST__ = true;
}

/**
 * A page that records every console error, page error, Content-Security-Policy violation,
 * failed request and request outside `origin` (and the origins in `allow`) into `problems`.
 * With `handle: true` the page exposes its debugging handle `window.pglab` (web/js/main.js);
 * without, it has none.
 */
export async function openPage(browser, origin, contextOptions = {}, { handle = false, allow = [] } = {}) {
  const context = await browser.newContext(contextOptions);
  // A loaded shared machine can take over 30 s (Playwright's default) to fire "load".
  context.setDefaultNavigationTimeout(120_000);
  await context.addInitScript(reportPolicyViolations);
  if (handle) await context.addInitScript(askForHandle);
  const page = await context.newPage();
  const problems = [];
  page.on('console', (m) => {
    if (m.type() === 'error' || m.type() === 'warning') problems.push(`console ${m.type()}: ${m.text()}`);
  });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  page.on('requestfailed', (r) => problems.push(`request failed: ${r.url()} ${r.failure()?.errorText ?? ''}`));
  page.on('request', (r) => {
    const u = r.url();
    const ours = [origin, ...allow].some((o) => u.startsWith(`${o}/`));
    if (!ours && !u.startsWith('data:') && !u.startsWith('blob:')) problems.push(`request outside the origin: ${u}`);
  });
  return { context, page, problems };
}

/**
 * Draw the sections the page defers (`content-visibility: auto`) until `undo()` is called.
 * A constructed stylesheet, not a <style> element, which the page's Content-Security-Policy
 * would refuse.
 */
export async function showDeferred(page) {
  const sheet = await page.evaluateHandle(() => {
    const s = new CSSStyleSheet();
    s.replaceSync('* { content-visibility: visible !important; }');
    document.adoptedStyleSheets = [...document.adoptedStyleSheets, s];
    return s;
  });
  return {
    undo: async () => {
      await sheet.evaluate((s) => {
        document.adoptedStyleSheets = document.adoptedStyleSheets.filter((x) => x !== s);
      });
      await sheet.dispose();
    },
  };
}

/**
 * A full-page screenshot with every section drawn: the page defers sections far below the
 * viewport (`content-visibility: auto`), which a full-page capture would otherwise show blank.
 */
export async function fullPageShot(page, path) {
  if (!SHOTS) return;
  const shown = await showDeferred(page);
  // A tall page at 2x takes a while to capture on a loaded machine (a minute seen at load 10).
  await page.screenshot({ path, fullPage: true, timeout: 180_000 });
  await shown.undo();
}

/**
 * The renderTime of the page's Element Timing entry named `identifier` (the frame that first
 * showed that element reached the screen), once it comes; NaN after `timeout` ms without it.
 */
export const presentedAt = (page, identifier, timeout = 10_000) => page.evaluate(([id, timeout]) => new Promise((done) => {
  const stop = setTimeout(() => done(NaN), timeout);
  new PerformanceObserver((list, observer) => {
    const entry = list.getEntries().find((e) => e.identifier === id);
    if (!entry) return;
    clearTimeout(stop);
    observer.disconnect();
    done(entry.renderTime);
  }).observe({ type: 'element', buffered: true });
}), [identifier, timeout]);
