// The Content-Security-Policy: every page in dist/ declares it, and a violation (which every
// browser test counts as a problem, see helpers/browser.mjs) is caught in the page, inside a
// shadow root and inside an iframe. The violations here are made by the test, never shipped.
//
//   bash scripts/build.sh && node --test tests/policy.test.mjs

import assert from 'node:assert/strict';
import { readdirSync, readFileSync } from 'node:fs';
import { join, relative } from 'node:path';
import { test } from 'node:test';

import { openPage } from './helpers/browser.mjs';
import { waitFor } from './helpers/page.mjs';
import { DIST } from './helpers/server.mjs';
import { browserSuite } from './helpers/suite.mjs';

const POLICY =
  "default-src 'self'; script-src 'self' 'wasm-unsafe-eval'; worker-src 'self'; style-src 'self'; img-src 'self' data:; object-src 'none'; base-uri 'none'";

const suite = browserSuite();

function htmlFiles(dir) {
  return readdirSync(dir, { withFileTypes: true }).flatMap((e) =>
    e.isDirectory() ? htmlFiles(join(dir, e.name)) : e.name.endsWith('.html') ? [join(dir, e.name)] : [],
  );
}

test('every page in dist/ declares the policy before anything it loads', () => {
  const pages = htmlFiles(DIST).map((f) => relative(DIST, f)).sort();
  assert.deepEqual(pages, ['embed.html', 'examples/index.html', 'index.html']);
  for (const page of pages) {
    const html = readFileSync(join(DIST, page), 'utf8');
    const head = html.slice(0, html.indexOf('</head>'));
    const metas = [...head.matchAll(/<meta http-equiv="Content-Security-Policy" content="([^"]*)">/g)];
    assert.equal(metas.length, 1, `${page}: one policy`);
    assert.equal(metas[0][1], POLICY, page);
    // A meta policy covers only what comes after it: nothing may load before it.
    assert.doesNotMatch(head.slice(0, metas[0].index), /<(link|script|style)\b/, `${page}: something loads before the policy`);
    // Nothing inline that the policy would refuse.
    const tags = html.replace(/<!--[\s\S]*?-->/g, '').match(/<[a-zA-Z][^>]*>/g);
    for (const tag of tags) {
      assert.doesNotMatch(tag.replace(/"[^"]*"/g, '""'), /\s(style|on[a-z]+)\s*=/i, `${page}: ${tag.slice(0, 100)}`);
      if (/^<script\b/i.test(tag)) assert.match(tag, /\ssrc=/, `${page}: an inline script`);
      assert.doesNotMatch(tag, /^<style\b/i, `${page}: a <style> element`);
    }
  }
});

test('a violation is reported in the page, inside a shadow root and inside an iframe', async () => {
  const { context, page, problems } = await openPage(suite.browser, suite.server.origin, { viewport: { width: 1280, height: 800 } });
  try {
    await page.goto(`${suite.server.origin}/examples/`);
    await page.locator('#demo-incompatible .pg-grid .pg-cell').first().waitFor();
    await page.frameLocator('#demo-frame').locator('.pg-grid .pg-cell').first().waitFor();
    assert.deepEqual(problems, [], 'the shipped pages run clean');

    /**
     * Run `fn` in the page: the listener of helpers/browser.mjs must report one violation of
     * `directive`, and nothing else may go wrong (Chromium may add its own console message).
     */
    const violate = async (what, directive, fn) => {
      const before = problems.length;
      const ours = new RegExp(`^console error: CSP violation: ${directive} refused inline at `);
      await page.evaluate(fn);
      await waitFor(() => problems.slice(before).some((p) => ours.test(p)), `the ${what} violation to be reported`);
      await page.waitForTimeout(50); // let anything else arrive
      const added = problems.slice(before);
      assert.equal(added.filter((p) => ours.test(p)).length, 1, `${what}: ${added.join(' | ')}`);
      for (const p of added) assert.match(p, /CSP violation|Content Security Policy/, `${what}: ${p}`);
      return added.find((p) => ours.test(p));
    };

    await violate('page', 'style-src-attr', () => document.querySelector('h1').setAttribute('style', 'color: red'));
    assert.notEqual(await page.evaluate(() => getComputedStyle(document.querySelector('h1')).color), 'rgb(255, 0, 0)', 'the style was refused');
    await violate('shadow root', 'style-src-attr', () =>
      document.getElementById('demo-incompatible').shadowRoot.querySelector('.pglab-embed').setAttribute('style', 'outline: 3px solid red'),
    );
    await violate('inline style element', 'style-src-elem', () => {
      const style = document.createElement('style');
      style.textContent = 'h1 { color: red; }';
      document.head.append(style);
    });
    await violate('inline script', 'script-src-elem', () => {
      const script = document.createElement('script');
      script.textContent = 'window.inlineScriptRan = true;';
      document.body.append(script);
    });
    assert.equal(await page.evaluate(() => window.inlineScriptRan), undefined, 'the script was refused');
    const inFrame = await violate('iframe', 'style-src-attr', () =>
      document.getElementById('demo-frame').contentDocument.body.setAttribute('style', 'color: red'),
    );
    assert.match(inFrame, /\/embed\.html\?/, 'reported from the iframe document');
  } finally {
    await context.close();
  }
});
