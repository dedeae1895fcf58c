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

import { existsSync, readFileSync, writeFileSync } from 'node:fs';
import { resolve } from 'node:path';

import { CHROMIUM, launch } from '../tests/helpers/browser.mjs';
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

/**
 * Runs in the page, inside picture(): draw the grid's arrows (`clone`'s copies of `live`'s) as
 * one path per look (class and opacity) instead of four elements a cell, and put each hub, a
 * circle, in its cell directly (at step 0 on the classic world: 92 arrows and 23 groups become
 * one path). The picture is the same, its edges within 4/255 of the live grid's: the
 * rasterizer rounds a transformed shape a little differently. Each arrow is mapped into the
 * grid's coordinates with its element's transform; one with other commands than M, L, H, V
 * and Z, or a transform that is not a rotation and a shift, leaves the grid as it is.
 */
function lightenGrid(live, clone) {
  if (!live || !clone) return;
  // How many numbers each path command takes (absolute commands only).
  const ARGUMENTS = { M: 2, L: 2, H: 1, V: 1, Z: 0 };
  const sel = '.pg-cell .pg-arrow';
  const shapes = [...live.querySelectorAll(sel)];
  const copies = [...clone.querySelectorAll(sel)];
  if (!shapes.length || shapes.length !== copies.length) return;
  const toGrid = live.getScreenCTM().inverse();
  const f = (v) => String(Math.round(v * 1000) / 1000);
  const groups = new Map();
  for (const el of shapes) {
    const m = toGrid.multiply(el.getScreenCTM());
    if (Math.abs(m.a * m.a + m.b * m.b - 1) > 1e-6 || Math.abs(m.a - m.d) > 1e-6 || Math.abs(m.b + m.c) > 1e-6) return;
    const at = (x, y) => `${f(m.a * x + m.c * y + m.e)} ${f(m.b * x + m.d * y + m.f)}`;
    const commands = (el.getAttribute('d') ?? '').match(/[A-Za-z][^A-Za-z]*/g) ?? [];
    let x = 0;
    let y = 0;
    let d = '';
    for (const c of commands) {
      const n = c.slice(1).trim().split(/[\s,]+/).filter(Boolean).map(Number);
      const op = c[0];
      if (op === 'M' || op === 'L') [x, y] = n;
      else if (op === 'H') [x] = n;
      else if (op === 'V') [y] = n;
      else if (op !== 'Z') return;
      if (n.some((v) => !Number.isFinite(v)) || n.length !== ARGUMENTS[op]) return;
      d += op === 'Z' ? 'Z' : `${op === 'M' ? 'M' : 'L'}${at(x, y)}`;
    }
    const look = [...el.attributes].filter((a) => !['d', 'transform'].includes(a.name)).map((a) => `${a.name}=${a.value}`).join(' ');
    if (!groups.has(look)) groups.set(look, { from: el, d: [] });
    groups.get(look).d.push(d);
  }
  for (const el of copies) el.remove();
  // A hub stays a circle (drawn as arcs its edge would differ), placed in its cell directly.
  for (const hub of clone.querySelectorAll('.pg-cell > g[transform] > .pg-hub:only-child')) {
    const g = hub.parentElement;
    const m = /^translate\(([-\d.]+)[ ,]+([-\d.]+)\)$/.exec(g.getAttribute('transform'));
    if (!m || hub.hasAttribute('cx') || hub.hasAttribute('cy')) continue;
    hub.setAttribute('cx', m[1]);
    hub.setAttribute('cy', m[2]);
    g.replaceWith(hub);
  }
  for (const { from, d } of groups.values()) {
    const path = document.createElementNS('http://www.w3.org/2000/svg', 'path');
    for (const a of from.attributes) if (!['d', 'transform'].includes(a.name)) path.setAttribute(a.name, a.value);
    path.setAttribute('d', d.join(''));
    clone.append(path);
  }
}

/**
 * Runs in the page: the mounted widget's first-screen parts as `{html, styles}`. It is sent as
 * source text, so lightenGrid() comes with it as an argument.
 */
function picture(lightenGrid) {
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
  lightenGrid(live.querySelector('.pg-grid'), root.querySelector('.pg-grid'));
  // Below the first screen, or hidden: left out. The step overlay (.pg-step) is empty at step 0,
  // as is Show an episode's path (.pg-walk) until it is asked for,
  // and an unselected cell's selection ring has no stroke.
  const drop = '[hidden], .pg-step, .pg-walk, .pg-spread, .pg-settings, .pg-inspector, .pg-log-panel, .pg-editor, .pg-keys, .pg-status, .pg-cell:not(.pg-selected) > .pg-sel';
  for (const el of root.querySelectorAll(drop)) el.remove();
  const styles = [];
  for (const el of [root, ...root.querySelectorAll('*')]) {
    if (el.id) el.id = `pg-picture-${el.id}`;
    // Element Timing names the picture's grid apart from the live one (the bench times both).
    if (el.getAttribute('elementtiming') === 'pglab-grid') el.setAttribute('elementtiming', 'pglab-picture-grid');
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

if (!existsSync(CHROMIUM)) {
  console.error(`prerender-first-screen: the picture is drawn by the built page in Chromium, and there is none at ${CHROMIUM}: run scripts/setup.sh (it installs Debian's chromium), or set PGLAB_CHROMIUM to another`);
  process.exit(1);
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
  shot = await page.evaluate(`(${picture})(${lightenGrid})`);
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
