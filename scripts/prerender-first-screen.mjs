#!/usr/bin/env node
// Write the simulation's first screen into the built page as a still picture, drawn by the
// page itself: `node scripts/prerender-first-screen.mjs dist` (scripts/build.sh runs it last).
//
// Why: the live grid needs the wasm compiled, the page's module run and a thousand elements
// laid out; on a slow machine that is 600-800 ms after navigation, and until then the first
// screen was an empty box. The picture is the widget's own markup at step 0 of the default
// preset (the numbers are the core's, from the same wasm), cut to what the first screen
// shows: the toolbar, the grid and its legend, the readouts and the return curve. Its parts
// sit where the live widget's do, and the widget replaces it when it mounts (replaceChildren),
// so nothing on the first screen moves. It is inert and hidden from assistive technology:
// a picture, not controls. A page opened from a link (any query) hides it (boot.js sets
// `pg-linked` on <html>): the link names another run, which the widget then draws.
//
// The markup leaves out what a picture must not repeat: ids (renamed, with the references to
// them), label and ARIA references, tab stops, form names. Its two style attributes, which
// the page's Content-Security-Policy would refuse, become rules appended to styles/lab.css.

import { readFileSync, writeFileSync } from 'node:fs';
import { resolve } from 'node:path';

import { launch } from '../tests/helpers/browser.mjs';
import { serveStatic } from '../tests/helpers/server.mjs';

/** The comment in web/index.html's simulation host that the picture replaces. */
const MARKER = '<!-- FIRST-SCREEN -->';

const dist = resolve(process.argv[2] ?? 'dist');
const pagePath = `${dist}/index.html`;
const page0 = readFileSync(pagePath, 'utf8');
if (page0.split(MARKER).length !== 2) {
  console.error(`prerender-first-screen: ${pagePath} must hold ${MARKER} exactly once (in the simulation's host)`);
  process.exit(1);
}

/** Runs in the page: the mounted widget's first-screen parts as `{html, styles}`. */
function picture() {
  const live = document.querySelector('[data-pglab-sim] > .pg');
  if (!live) throw new Error('no widget in [data-pglab-sim]');
  const root = live.cloneNode(true);
  // A clone copies attributes, not the state a script set: carry the choices over.
  const liveFields = live.querySelectorAll('select, input');
  root.querySelectorAll('select, input').forEach((el, i) => {
    const from = liveFields[i];
    if (el instanceof HTMLSelectElement) {
      for (const [k, o] of [...el.options].entries()) o.toggleAttribute('selected', k === from.selectedIndex);
    } else if (el.type === 'checkbox' || el.type === 'radio') el.toggleAttribute('checked', from.checked);
    else el.setAttribute('value', from.value);
  });
  // Below the first screen, or hidden: left out. The step overlay (.pg-step) is empty at step 0.
  const drop = '[hidden], .pg-step, .pg-spread, .pg-settings, .pg-inspector, .pg-log-panel, .pg-editor, .pg-keys, .pg-status';
  for (const el of root.querySelectorAll(drop)) el.remove();
  const styles = [];
  for (const el of [root, ...root.querySelectorAll('*')]) {
    if (el.id) el.id = `pg-picture-${el.id}`;
    for (const name of ['for', 'tabindex', 'name', 'form', 'list', 'aria-labelledby', 'aria-describedby', 'aria-controls', 'aria-owns', 'aria-activedescendant']) el.removeAttribute(name);
    for (const a of [...el.attributes]) {
      if (a.value.includes('url(#')) el.setAttribute(a.name, a.value.replaceAll('url(#', 'url(#pg-picture-'));
    }
    const style = el.getAttribute('style');
    if (style) {
      el.removeAttribute('style');
      el.setAttribute('data-picture-style', String(styles.length));
      styles.push(style);
    }
  }
  // Its last element: the parser may pause inside the picture, and a part drawn before the
  // rest is parsed would take another place (on a phone the toolbar goes under the grid), so
  // the picture shows only once this is in (styles/pglab.css).
  const end = document.createElement('span');
  end.className = 'pg-picture-end';
  end.hidden = true;
  root.append(end);
  root.classList.add('pg-picture');
  root.setAttribute('inert', '');
  root.setAttribute('aria-hidden', 'true');
  return { html: root.outerHTML, styles };
}

const server = await serveStatic(dist);
const browser = await launch();
let shot;
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(`${server.origin}/`);
  await page.waitForFunction(() => performance.getEntriesByName('pglab:first-grid-painted').length > 0, null, { timeout: 120_000 });
  if (errors.length) throw new Error(`the page failed: ${errors.join('; ')}`);
  shot = await page.evaluate(picture);
} finally {
  await browser.close();
  await server.close();
}

writeFileSync(pagePath, page0.replace(MARKER, shot.html));
const rules = shot.styles.map((style, i) => {
  const decls = style.split(';').map((d) => d.trim()).filter(Boolean).map((d) => `${d} !important`);
  return `[data-picture-style="${i}"]{${decls.join(';')}}`;
});
const css = `${dist}/styles/lab.css`;
writeFileSync(css, `${readFileSync(css, 'utf8')}\n/* the first screen's picture (scripts/prerender-first-screen.mjs) */\n${rules.join('\n')}\n`);
const elements = (shot.html.match(/<[a-z]/g) ?? []).length;
console.log(`prerender-first-screen: ${pagePath}: a picture of ${elements} elements (${shot.html.length} bytes), ${rules.length} style rules`);
