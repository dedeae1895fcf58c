// Browser tests of issue 22 item 11, embedding that works anywhere: a host page on one origin
// embeds pglab served from another (dist/ by scripts/serve.py, as scripts/serve.sh serves it,
// on a second port), under a Content-Security-Policy of its own that allows exactly what
// docs/embedding.md says a host needs. The element renders and steps as `pglab` does, bit for
// bit; with its module blocked the host's fallback content shows, styled by the page's rule;
// with the wasm blocked the element says why; the iframe takes its height from the frame's
// messages through the page's two host lines.
//
//   bash scripts/build.sh && node --test tests/embed.test.mjs

import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { after, before, describe, test } from 'node:test';

import { launch, openPage } from './helpers/browser.mjs';
import { button, clickSteps, control, readout, waitFor } from './helpers/page.mjs';
import { bitDiff, buildCli, cli, cliLink, fix, ROOT } from './helpers/reference.mjs';
import { replayDone } from './helpers/replay.mjs';
import { DIST, serveStatic } from './helpers/server.mjs';

/** docs/embedding.md's text between its "## Embedding" heading and the next heading. */
function readmeEmbedding() {
  const text = readFileSync(join(ROOT, 'docs/embedding.md'), 'utf8');
  const from = text.indexOf('\n## Embedding\n');
  assert.ok(from >= 0, 'the README has an Embedding section');
  const to = text.indexOf('\n## ', from + 5);
  return text.slice(from, to);
}

/** The fenced blocks of a language in `text`, in order. */
function blocks(text, lang) {
  return [...text.matchAll(new RegExp('```' + lang + '\\n([\\s\\S]*?)```', 'g'))].map((m) => m[1]);
}

/** Serve dist/ with scripts/serve.py on a free port: `{origin, close()}`. */
function servePy() {
  const child = spawn('python3', [join(ROOT, 'scripts/serve.py'), '--port', '0', '--directory', DIST], { stdio: ['ignore', 'pipe', 'ignore'] });
  return new Promise((ok, fail) => {
    let out = '';
    child.once('error', fail);
    child.once('exit', (code) => fail(new Error(`serve.py ended (${code}): ${out}`)));
    child.stdout.on('data', (chunk) => {
      out += chunk;
      const m = /at (http:\/\/127\.0\.0\.1:\d+)\//.exec(out);
      if (!m) return;
      child.removeAllListeners('exit');
      ok({
        origin: m[1],
        close: () =>
          new Promise((done) => {
            child.once('exit', () => done());
            child.kill();
          }),
      });
    });
  });
}

const LINK = 'preset=reinforce&steps=3';
const FRAME_QUERY = 'preset=true-gradient&controls=minimal';

const suite = { browser: null, dist: null, host: null, dir: null };
before(async () => {
  buildCli();
  suite.dist = await servePy();
  const d = suite.dist.origin;
  const readme = readmeEmbedding();
  // The host's policy: its own origin, and pglab's where docs/embedding.md says a host needs it.
  assert.match(readme, /for the element, pglab's origin in\s+`script-src` \(with `'wasm-unsafe-eval'`\), `style-src` and `connect-src`; for the iframe, in\s+`frame-src`/);
  const csp = `default-src 'self'; script-src 'self' ${d} 'wasm-unsafe-eval'; style-src 'self' ${d}; connect-src ${d}; frame-src ${d}; img-src 'self' data:; object-src 'none'; base-uri 'none'`;
  const [fallbackRule] = blocks(readme, 'css');
  const [resizeLines] = blocks(readme, 'js');
  assert.ok(fallbackRule?.includes('pglab-sim:not(:defined)'), 'the README styles the fallback');
  assert.ok(resizeLines?.includes('pglab-height'), "the README has the host's lines for the iframe");
  assert.equal(resizeLines.trim().split('\n').length, 2, 'two lines');
  const dir = mkdtempSync(join(tmpdir(), 'pglab-host-'));
  suite.dir = dir;
  writeFileSync(join(dir, 'host.css'), `body { margin: 0; font: 16px Georgia, serif; }\n${fallbackRule}`);
  writeFileSync(join(dir, 'host.js'), resizeLines);
  writeFileSync(
    join(dir, 'index.html'),
    `<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta http-equiv="Content-Security-Policy" content="${csp}">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>Another site</title>
<link rel="icon" href="data:,">
<link rel="stylesheet" href="host.css">
<script type="module" src="${d}/embed/pglab-sim.js"></script>
<script src="host.js"></script>
</head>
<body>
<main>
<h1>Another site</h1>
<!-- A host element whose id is the early module's global (DOM clobbering, issue 28 item 4):
     the element must ignore it. -->
<div id="__pglabWasm" hidden></div>
<pglab-sim id="sim" link="${LINK}" controls="minimal">
  <p class="fallback">A pglab simulation loads here. If this stays, its script could not be loaded from ${d}.</p>
</pglab-sim>
<iframe id="frame" src="${d}/embed.html?${FRAME_QUERY}" title="pglab simulation" width="100%" height="300"></iframe>
</main>
</body>
</html>
`,
  );
  suite.host = await serveStatic(dir);
  suite.browser = await launch();
});
after(async () => {
  await suite.browser?.close();
  await suite.host?.close();
  await suite.dist?.close();
});

/** Open the host page; `route(page)` runs first (to block a request). */
async function openHost({ viewport = { width: 1280, height: 800 }, route = null } = {}) {
  const s = await openPage(suite.browser, suite.host.origin, { viewport }, { allow: [suite.dist.origin] });
  if (route) await route(s.page);
  await s.page.goto(`${suite.host.origin}/`);
  return s;
}

describe('an embed on a second origin', () => {
  test('serve.py sends every file of the embed with Access-Control-Allow-Origin: *, and .wasm as application/wasm', async () => {
    for (const path of ['/embed/pglab-sim.js', '/js/widget.js', '/js/model.js', '/pkg/pglab_wasm.js', '/pkg/pglab_wasm_bg.wasm', '/styles/pglab.css', '/styles/pglab-sim.css', '/embed.html']) {
      const r = await fetch(`${suite.dist.origin}${path}`);
      assert.equal(r.status, 200, path);
      assert.equal(r.headers.get('access-control-allow-origin'), '*', path);
      if (path.endsWith('.wasm')) assert.equal(r.headers.get('content-type'), 'application/wasm');
      await r.arrayBuffer();
    }
  });

  test('the element renders and steps as pglab does, bit for bit, under the host\'s own policy', async () => {
    const { context, page, problems } = await openHost();
    try {
      const sim = page.locator('#sim');
      await sim.locator('.pg-grid .pg-cell').first().waitFor({ timeout: 60_000 });
      await replayDone(sim);
      assert.equal(await readout(sim, 'Step count'), '3');
      assert.equal(await page.locator('#sim .fallback').isVisible(), false, 'the fallback goes once the element runs');
      await clickSteps(sim, 'Step', 2);
      const ref = cli('--link', LINK, '--steps', '3');
      assert.equal(await readout(sim, 'Return'), fix(ref[5].return, 4));
      const run = await page.evaluate(() => {
        const w = document.getElementById('sim').widget;
        return { query: w.query(), theta: Array.from(w.model.theta()) };
      });
      const native = cliLink(run.query);
      assert.deepEqual(bitDiff(run.theta, native.theta), [], 'theta equals the CLI replay of the element\'s link');
      assert.equal(native.lines.length, 6, 'the link holds the 5 steps');
      await button(sim, 'Play').click();
      await waitFor(async () => Number(await readout(sim, 'Step count')) >= 8, 'the element to play');
      await button(sim, 'Pause').click();
    } finally {
      await context.close();
    }
    assert.deepEqual(problems, []);
  });

  test("with its module blocked, the host's fallback shows, styled by the README's rule", async () => {
    const blocked = `${suite.dist.origin}/embed/pglab-sim.js`;
    const { context, page, problems } = await openHost({ route: (p) => p.route(blocked, (r) => r.abort()) });
    try {
      const fallback = page.locator('#sim .fallback');
      await waitFor(() => problems.some((p) => p.startsWith(`request failed: ${blocked}`)), 'the blocked request');
      assert.equal(await page.evaluate(() => customElements.get('pglab-sim')), undefined);
      assert.equal(await fallback.isVisible(), true);
      assert.match(await fallback.textContent(), /could not be loaded/);
      const look = await page.locator('#sim').evaluate((el) => ({ display: getComputedStyle(el).display, border: getComputedStyle(el).borderTopStyle }));
      assert.deepEqual(look, { display: 'block', border: 'dashed' });
      // The iframe is a page of its own: it still runs.
      await page.frameLocator('#frame').locator('.pg-grid .pg-cell').first().waitFor({ timeout: 60_000 });
    } finally {
      await context.close();
    }
    // The one refused request, and the browser's words for it; nothing else.
    assert.deepEqual(problems.filter((p) => !p.includes(blocked) && !/console error: Failed to load resource/.test(p)), []);
  });

  test('with its wasm blocked, the element says why in words', async () => {
    const blocked = `${suite.dist.origin}/pkg/pglab_wasm_bg.wasm`;
    // Blocked for the element only (the host page's own request); the iframe, a page of its
    // own, loads it and runs.
    const { context, page, problems } = await openHost({ route: (p) => p.route(blocked, (r) => (r.request().frame() === p.mainFrame() ? r.abort() : r.continue())) });
    try {
      const failed = page.locator('#sim .pg-failed');
      await failed.waitFor({ timeout: 60_000 });
      const text = await failed.textContent();
      assert.match(text, /^This pglab simulation could not start: its WebAssembly module could not be loaded or run from /);
      assert.ok(text.includes(suite.dist.origin), text);
      assert.match(text, /Access-Control-Allow-Origin/);
      assert.equal(await failed.getAttribute('role'), 'alert');
      assert.equal(await page.locator('#sim .fallback').isVisible(), false, 'the element is defined: its own message shows');
      const box = await failed.boundingBox();
      assert.ok(box && box.height > 20 && box.width > 200, `the message has room: ${JSON.stringify(box)}`);
    } finally {
      await context.close();
    }
    assert.deepEqual(problems.filter((p) => !p.includes('pglab_wasm_bg.wasm') && !/console error: Failed to load resource/.test(p)), []);
  });
});

describe('the iframe sizes itself', () => {
  for (const width of [360, 760, 1280]) {
    test(`at ${width} px the frame is as tall as its page, the whole curve inside`, async () => {
      const { context, page, problems } = await openHost({ viewport: { width, height: 800 } });
      try {
        const frameEl = page.locator('#frame');
        const frame = page.frameLocator('#frame');
        await frame.locator('.pg-grid .pg-cell').first().waitFor({ timeout: 60_000 });
        const inner = page.frames().find((f) => f.url().startsWith(`${suite.dist.origin}/embed.html`));
        assert.ok(inner, 'the frame');
        const contentHeight = () => inner.evaluate(() => Math.ceil(document.documentElement.getBoundingClientRect().height));
        // The element above can push the frame below the fold before it first posts (at 1280
        // px the host's own simulation is tall), and Chromium lays out an off-screen
        // cross-origin frame only once it is in view: look at it, as a reader scrolling to it.
        await frameEl.scrollIntoViewIfNeeded();
        await waitFor(async () => Math.abs((await frameEl.evaluate((f) => f.clientHeight)) - (await contentHeight())) <= 1, 'the frame to take its page\'s height');
        const h = await contentHeight();
        assert.ok(h > 300, `taller than the 300 px it started at: ${h}`);
        // No scrolling inside the frame: the page fits it, the curve and the foot included.
        const fits = await inner.evaluate(() => ({
          scroll: document.documentElement.scrollHeight - innerHeight,
          curve: document.querySelector('.pg-curve').getBoundingClientRect().bottom <= innerHeight,
          foot: document.querySelector('.embed-foot').getBoundingClientRect().bottom <= innerHeight,
          sideways: document.documentElement.scrollWidth - innerWidth,
        }));
        assert.ok(fits.scroll <= 1, `the frame scrolls by ${fits.scroll}px`);
        assert.ok(fits.curve && fits.foot, JSON.stringify(fits));
        assert.ok(fits.sideways <= 0, `sideways by ${fits.sideways}px`);
        // Stepping changes nothing of the size that matters; a wider page, a new height.
        await clickSteps(frame.locator('body'), 'Step', 1);
        assert.equal(await readout(frame.locator('body'), 'Alignment'), '1.00');
      } finally {
        await context.close();
      }
      assert.deepEqual(problems, []);
    });
  }

  test('the frame follows its page when the host narrows it', async () => {
    const { context, page, problems } = await openHost({ viewport: { width: 1280, height: 800 } });
    try {
      const frameEl = page.locator('#frame');
      await page.frameLocator('#frame').locator('.pg-grid .pg-cell').first().waitFor({ timeout: 60_000 });
      const inner = page.frames().find((f) => f.url().startsWith(`${suite.dist.origin}/embed.html`));
      const settled = async () => {
        let last = -1;
        await waitFor(async () => {
          // Kept in view: the element above may still grow and push the frame off screen,
          // where Chromium neither lays it out nor lets it post its height.
          await frameEl.scrollIntoViewIfNeeded();
          const fh = await frameEl.evaluate((f) => f.clientHeight);
          const ch = await inner.evaluate(() => Math.ceil(document.documentElement.getBoundingClientRect().height));
          const ok = Math.abs(fh - ch) <= 1 && fh === last;
          last = fh;
          return ok;
        }, 'the frame height to settle');
        return last;
      };
      const wide = await settled();
      await page.setViewportSize({ width: 400, height: 800 });
      // Chromium does not render a cross-origin frame while it is off screen (its layout and
      // ResizeObserver wait): narrowed, the element above pushes the frame down, and it posts
      // its new height once it is scrolled into view, as a reader scrolling to it would see.
      await frameEl.scrollIntoViewIfNeeded();
      const narrow = await settled();
      assert.notEqual(narrow, wide, 'a narrow frame stacks its parts: another height');
    } finally {
      await context.close();
    }
    assert.deepEqual(problems, []);
  });
});

describe('Copy embed code', () => {
  test('the element and the iframe it gives rebuild the run on another site, bit for bit', async () => {
    const d = suite.dist.origin;
    // The page, on pglab's own origin: a run with steps and a change of its own.
    const own = await openPage(suite.browser, d, { viewport: { width: 1280, height: 800 } }, { handle: true });
    let code;
    let theta;
    try {
      await own.page.goto(`${d}/?preset=reinforce&steps=4`);
      await own.page.locator('.pg:not(.pg-picture) .pg-grid .pg-cell').first().waitFor({ timeout: 60_000 });
      await replayDone(own.page);
      await control(own.page, 'Value baseline').click();
      await clickSteps(own.page, 'Step', 3);
      await button(own.page, 'Copy embed code').click();
      code = {
        element: await own.page.getByLabel('Element', { exact: true }).inputValue(),
        iframe: await own.page.getByLabel('Iframe', { exact: true }).inputValue(),
      };
      theta = await own.page.evaluate(() => Array.from(window.pglab.widget.model.theta()));
      assert.equal(await own.page.evaluate(() => window.pglab.widget.stepCount), 7);
    } finally {
      await own.context.close();
    }
    assert.deepEqual(own.problems, []);
    assert.ok(code.element.includes(`${d}/embed/pglab-sim.js`) && code.element.includes('<pglab-sim '), code.element);
    assert.ok(code.iframe.includes(`${d}/embed.html?`) && code.iframe.includes('pglab-height'), code.iframe);
    // An ordinary host page (no policy of its own, so the iframe's two lines may be inline)
    // with the code pasted as it is.
    writeFileSync(join(suite.dir, 'pasted.html'), `<!doctype html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n<title>Pasted</title>\n<link rel="icon" href="data:,">\n</head>\n<body>\n<main>\n${code.element}\n${code.iframe}\n</main>\n</body>\n</html>\n`);
    const s = await openPage(suite.browser, suite.host.origin, { viewport: { width: 1280, height: 800 } }, { handle: true, allow: [d] });
    try {
      await s.page.goto(`${suite.host.origin}/pasted.html`);
      const sim = s.page.locator('pglab-sim');
      await sim.locator('.pg-grid .pg-cell').first().waitFor({ timeout: 60_000 });
      await replayDone(sim);
      const fromElement = await s.page.evaluate(() => Array.from(document.querySelector('pglab-sim').widget.model.theta()));
      assert.deepEqual(bitDiff(fromElement, theta), [], "the element's theta is the page's");
      const frame = s.page.frameLocator('iframe');
      await frame.locator('.pg-grid .pg-cell').first().waitFor({ timeout: 60_000 });
      await replayDone(frame.locator('body'));
      const inner = s.page.frames().find((f) => f.url().startsWith(`${d}/embed.html`));
      const fromFrame = await inner.evaluate(() => Array.from(window.pglab.widget.model.theta()));
      assert.deepEqual(bitDiff(fromFrame, theta), [], "the iframe's theta is the page's");
      assert.equal(await readout(frame.locator('body'), 'Step count'), '7');
      // The pasted lines size the frame to its page.
      await s.page.locator('iframe').scrollIntoViewIfNeeded();
      await waitFor(async () => {
        const fh = await s.page.locator('iframe').evaluate((f) => f.clientHeight);
        const ch = await inner.evaluate(() => Math.ceil(document.documentElement.getBoundingClientRect().height));
        return Math.abs(fh - ch) <= 1;
      }, 'the pasted frame to take its height');
    } finally {
      await s.context.close();
    }
    assert.deepEqual(s.problems, []);
  });

  test("a host's inherited CSS (rtl, uppercase, letter spacing, a 40 px root font) does not reach the element: the same height within 2%, its text as on a plain host", async () => {
    const d = suite.dist.origin;
    const page = (name, css) => {
      writeFileSync(join(suite.dir, `${name}.css`), css);
      writeFileSync(join(suite.dir, `${name}.html`), `<!doctype html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n<title>${name}</title>\n<link rel="icon" href="data:,">\n<link rel="stylesheet" href="${name}.css">\n<script type="module" src="${d}/embed/pglab-sim.js"></script>\n</head>\n<body>\n<main>\n<pglab-sim link="${LINK}" controls="minimal"></pglab-sim>\n</main>\n</body>\n</html>\n`);
    };
    page('plain', 'body { margin: 0; }');
    page('loud', 'html { font-size: 40px; direction: rtl; text-transform: uppercase; letter-spacing: 4px; word-spacing: 12px; line-height: 3; font-style: italic; font-weight: 700; white-space: pre; text-indent: 30px; cursor: wait; } body { margin: 0; font: 30px/2 Georgia, serif; text-align: right; }');
    const measure = async (name) => {
      const s = await openPage(suite.browser, suite.host.origin, { viewport: { width: 1280, height: 800 } }, { allow: [d] });
      try {
        await s.page.goto(`${suite.host.origin}/${name}.html`);
        const sim = s.page.locator('pglab-sim');
        await sim.locator('.pg-grid .pg-cell').first().waitFor({ timeout: 60_000 });
        await replayDone(sim);
        const out = await s.page.evaluate(() => {
          const el = document.querySelector('pglab-sim');
          const play = [...el.shadowRoot.querySelectorAll('button')].find((b) => b.textContent.trim() === 'Play');
          const cs = getComputedStyle(play);
          return {
            height: el.getBoundingClientRect().height,
            play: { direction: cs.direction, textTransform: cs.textTransform, letterSpacing: cs.letterSpacing, fontSize: cs.fontSize, fontStyle: cs.fontStyle, text: play.getBoundingClientRect().width },
          };
        });
        assert.deepEqual(s.problems, []);
        return out;
      } finally {
        await s.context.close();
      }
    };
    const plain = await measure('plain');
    const loud = await measure('loud');
    assert.ok(plain.height > 300, `the element is drawn (${plain.height} px)`);
    assert.ok(Math.abs(loud.height - plain.height) <= 0.02 * plain.height, `height ${loud.height} px on the loud host, ${plain.height} px on a plain one`);
    assert.deepEqual(loud.play, plain.play, "the Play button's text is styled as on a plain host");
    assert.deepEqual([loud.play.direction, loud.play.textTransform, loud.play.letterSpacing, loud.play.fontStyle], ['ltr', 'none', 'normal', 'normal']);
  });
});
