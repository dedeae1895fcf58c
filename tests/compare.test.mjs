// Browser tests of issue 9 items 7 and 8: the side-by-side view that compares (one overlaid
// return chart and one alignment chart, one series per panel; identical runs draw identical
// paths; each panel's Critic, Baseline and Policy features; a preset change starts every
// panel at step 0; one clock, shown on every panel's Play; the setups in the permalink; the
// page's simulation paused while the panels play; Play standing still out of view) and the
// embeds (the preset's title from the core, the Critic menu of a minimal embed, no sideways
// scroll at 390 px). Issue 22 item 6: the link follows every panel change and replays to the
// same panels bit for bit, each panel named by what sets it apart (legend and image), the
// theta difference only between thetas of one kind, Add panel at the panels' step. Expected
// numbers come from the native `pglab` command line.
//
//   bash scripts/build.sh && node --test --test-concurrency=1 tests/compare.test.mjs

import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { describe, test } from 'node:test';

import { shot } from './helpers/browser.mjs';
import { button, control, pageOpener, readout, waitFor } from './helpers/page.mjs';
import { bitDiff, cli, cliLink, cliPanel, fix, num } from './helpers/reference.mjs';
import { ARTIFACTS, browserSuite } from './helpers/suite.mjs';

const suite = browserSuite();
const open = pageOpener(suite, { replay: true });

/** Open the side-by-side view from its button; the view's locator and its panels'. */
async function openCompare(page) {
  await button(page, 'Open the side-by-side view').click();
  return compareOf(page);
}

/** The view already on the page (opened, or named by the link), once both grids are drawn. */
async function compareOf(page) {
  const cmp = page.locator('.cmp');
  await cmp.locator('.cmp-panel .pg-grid').nth(1).waitFor({ timeout: 60_000 });
  return { cmp, panels: cmp.locator('.cmp-panel') };
}

const steps = async (scope) => num(await readout(scope, 'Step count'));

/** Every panel's step count. */
async function allSteps(panels) {
  const n = await panels.count();
  const out = [];
  for (let i = 0; i < n; i++) out.push(await steps(panels.nth(i)));
  return out;
}

/** Step together `n` times by the button, then wait until every panel is at `target`. */
async function stepTogether(cmp, panels, n, target) {
  for (let i = 0; i < n; i++) await button(cmp, 'Step together').click();
  await waitFor(async () => (await allSteps(panels)).every((k) => k === target), `every panel at step ${target}`);
}

/** The return chart's path data, one per series, in panel order. */
const returnPaths = (cmp) => cmp.locator('.cmp-chart-svg .cmp-series').evaluateAll((ps) => ps.map((p) => ({ panel: p.dataset.panel, d: p.getAttribute('d') })));
const alignPaths = (cmp) => cmp.locator('.cmp-strip-svg .cmp-align').evaluateAll((ps) => ps.map((p) => ({ panel: p.dataset.panel, d: p.getAttribute('d') })));

/** Let the page draw `n` animation frames (a condition on frames, not on the clock). */
const frames = (page, n) =>
  page.evaluate(
    (count) =>
      new Promise((resolve) => {
        let left = count;
        const next = () => (--left <= 0 ? resolve() : requestAnimationFrame(next));
        requestAnimationFrame(next);
      }),
    n,
  );

describe('the side-by-side view', () => {
  test('one chart for all: a series per panel, identical runs draw identical paths, each panel its native run', async () => {
    const page = await open('/', { handle: true });
    const { cmp, panels } = await openCompare(page);
    // Panel 2 to the same preset as panel 1: a new run there starts both at step 0.
    await stepTogether(cmp, panels, 3, 3);
    await control(panels.nth(1), 'Preset').selectOption('true-gradient');
    await waitFor(async () => (await allSteps(panels)).join() === '0,0', 'both panels at step 0 after a preset change');
    await stepTogether(cmp, panels, 30, 30);
    let paths = await returnPaths(cmp);
    assert.deepEqual(paths.map((p) => p.panel), ['1', '2'], 'one series per panel');
    assert.ok(paths[0].d.length > 100, 'a drawn curve');
    assert.equal(paths[0].d, paths[1].d, 'identical settings draw identical return paths');
    const aligns = await alignPaths(cmp);
    assert.equal(aligns[0].d, aligns[1].d, 'and identical alignment paths');
    assert.match(await cmp.locator('.cmp-same').textContent(), /^Panels 1 and 2 draw the same return curve/);
    // The readouts are the native run's.
    const tg = cli('--preset', 'true-gradient', '--steps', '31');
    for (let j = 0; j < 2; j++) assert.equal(await readout(panels.nth(j), 'Return'), fix(tg[30].return, 4));

    // A third panel (a new run) starts all three afresh; its series differs.
    await button(cmp, 'Add panel').click();
    await waitFor(async () => (await panels.count()) === 3, 'a third panel');
    await control(panels.nth(2), 'Preset').selectOption('incompatible-critic');
    await waitFor(async () => (await allSteps(panels)).join() === '0,0,0', 'all three at step 0');
    await stepTogether(cmp, panels, 20, 20);
    paths = await returnPaths(cmp);
    assert.deepEqual(paths.map((p) => p.panel), ['1', '2', '3']);
    assert.equal(paths[0].d, paths[1].d);
    assert.notEqual(paths[2].d, paths[0].d, 'the incompatible critic draws its own line');
    assert.equal(await cmp.locator('.cmp-legend .cmp-key').count(), 3, 'a legend entry per panel');
    // Each panel's colour differs from the others', and the legend's is the line's.
    const colours = await cmp.locator('.cmp-chart-svg .cmp-series').evaluateAll((ps) => ps.map((p) => getComputedStyle(p).stroke));
    assert.equal(new Set(colours).size, 3, `three colours: ${colours}`);
    const keys = await cmp.locator('.cmp-legend .cmp-swatch').evaluateAll((ss) => ss.map((s) => getComputedStyle(s).backgroundColor));
    assert.deepEqual(keys, colours);
    const ic = cli('--preset', 'incompatible-critic', '--steps', '21');
    assert.equal(await readout(panels.nth(2), 'Return'), fix(ic[20].return, 4));

    // Hover step 7 on the return chart: every panel's J there, and its alignment, as natively.
    const at = await page.evaluate(async () => {
      const v = await window.pglab.compare();
      const svg = document.querySelector('.cmp-chart-svg').getBoundingClientRect();
      return { x: svg.left + v.chart.xOf(7), y: svg.top + svg.height / 2 };
    });
    await page.mouse.move(at.x, at.y);
    const tip = cmp.locator('.cmp-tip');
    await waitFor(async () => (await tip.getAttribute('data-step')) === '7', 'the tip at step 7');
    const rows = await tip.locator('.cmp-tip-row').evaluateAll((rs) => rs.map((r) => ({ panel: r.dataset.panel, j: Number(r.dataset.return), a: Number(r.dataset.alignment), text: r.textContent })));
    assert.deepEqual(
      rows.map((r) => [r.panel, r.j, r.a]),
      [
        ['1', tg[7].return, tg[7].alignment],
        ['2', tg[7].return, tg[7].alignment],
        ['3', ic[7].return, ic[7].alignment],
      ],
    );
    assert.equal(rows[2].text, `Panel 3: J = ${fix(ic[7].return, 4)}, alignment ${fix(ic[7].alignment, 2)}`);
    // The alignment chart's hover is the same step: linked.
    const strip = await cmp.locator('.cmp-strip-svg').boundingBox();
    await page.mouse.move(at.x, strip.y + strip.height / 2);
    await waitFor(async () => (await tip.getAttribute('data-step')) === '7', 'the same step from the alignment chart');
  });

  test("each panel's Critic, Baseline and Policy features: the panels are the native runs with those settings", async () => {
    const page = await open('/');
    const { cmp, panels } = await openCompare(page);
    const [a, b] = [panels.nth(0), panels.nth(1)];
    await control(a, 'Preset').selectOption('reinforce');
    await waitFor(async () => (await control(a, 'Value baseline').isDisabled()) === false, 'the baseline matters for sampled returns');
    await control(a, 'Value baseline').uncheck();
    assert.equal(await control(b, 'Value baseline').isDisabled(), true, 'not for the compatible critic');
    await control(b, 'Gradient estimate').selectOption('natural');
    await control(b, 'Policy features').selectOption('rowcol');
    // Features start a new run in panel 2, so both are at step 0 again.
    await waitFor(async () => (await allSteps(panels)).join() === '0,0', 'both at step 0');
    await stepTogether(cmp, panels, 12, 12);
    const ra = cli('--preset', 'reinforce', '--baseline', 'off', '--steps', '13');
    const rb = cli('--preset', 'compatible-critic', '--critic', 'natural', '--features', 'rowcol', '--steps', '13');
    assert.equal(await readout(a, 'Return'), fix(ra[12].return, 4));
    assert.equal(await readout(b, 'Return'), fix(rb[12].return, 4));
    assert.equal(await readout(a, 'Alignment'), fix(ra[11].alignment, 2));
    // Reset all: each panel afresh from its setup, its settings kept.
    await button(cmp, 'Reset all').click();
    await waitFor(async () => (await allSteps(panels)).join() === '0,0', 'both at step 0 after Reset all');
    assert.equal(await control(a, 'Value baseline').isChecked(), false);
    assert.equal(await control(b, 'Policy features').inputValue(), 'rowcol');
    await stepTogether(cmp, panels, 12, 12);
    assert.equal(await readout(a, 'Return'), fix(ra[12].return, 4));
    assert.equal(await readout(b, 'Return'), fix(rb[12].return, 4));
  });

  test('the setups survive a permalink round trip, and a bad one is named', async () => {
    const page = await open('/');
    const { cmp, panels } = await openCompare(page);
    await button(cmp, 'Add panel').click();
    await waitFor(async () => (await panels.count()) === 3, 'a third panel');
    await control(panels.nth(0), 'Preset').selectOption('reinforce');
    await control(panels.nth(0), 'Value baseline').uncheck();
    await control(panels.nth(1), 'Gradient estimate').selectOption('incompatible');
    await control(panels.nth(2), 'Preset').selectOption('stochastic-optimum');
    await control(panels.nth(2), 'Policy features').selectOption('rowcol');
    const want = async (p) => {
      const out = [];
      for (let i = 0; i < (await p.count()); i++) {
        const x = p.nth(i);
        out.push([await control(x, 'Preset').inputValue(), await control(x, 'Gradient estimate').inputValue(), await control(x, 'Value baseline').isChecked(), await control(x, 'Policy features').inputValue()]);
      }
      return out;
    };
    const before = await want(panels);
    assert.deepEqual(before, [
      ['reinforce', 'sampled', false, 'tabular'],
      ['compatible-critic', 'incompatible', true, 'tabular'],
      ['stochastic-optimum', 'true', true, 'rowcol'],
    ]);
    // The address bar follows (throttled); then the same address in a fresh page.
    const link = await waitFor(async () => {
      const u = page.url();
      return /compare=reinforce~baseline:off,compatible-critic~critic:incompatible,stochastic-optimum~features:rowcol(&|$)/.test(u) && u;
    }, 'the address to hold the setups');
    const again = await open(new URL(link).pathname + new URL(link).search);
    const view = await compareOf(again);
    assert.deepEqual(await want(view.panels), before, 'the same panels at the same settings');
    assert.deepEqual(await allSteps(view.panels), [0, 0, 0]);
    assert.equal(await again.locator('.cmp-notice').isHidden(), true);
    await stepTogether(view.cmp, view.panels, 8, 8);
    const refs = [
      cli('--preset', 'reinforce', '--baseline', 'off', '--steps', '9'),
      cli('--preset', 'compatible-critic', '--critic', 'incompatible', '--steps', '9'),
      cli('--preset', 'stochastic-optimum', '--features', 'rowcol', '--steps', '9'),
    ];
    for (let i = 0; i < 3; i++) assert.equal(await readout(view.panels.nth(i), 'Return'), fix(refs[i][8].return, 4), `panel ${i + 1}`);
    // Copy link carries the setups too.
    await button(again.locator('#simulation'), 'Copy link').click();
    await waitFor(async () => (await again.locator('#simulation .pg-copy').getAttribute('data-link'))?.includes('compare=reinforce~baseline:off~steps:8,'), 'Copy link with the setups');

    // A bad setup: the core's codec names the bad value in the panel, an unknown preset is replaced.
    const bad = await open('/?compare=nope,true-gradient~critic:oracle');
    const b = await compareOf(bad);
    assert.equal(await b.panels.count(), 2);
    assert.match(await bad.locator('.cmp-notice').textContent(), /panel 1: \u201cnope\u201d is not a preset/);
    assert.match(await b.panels.nth(1).locator('.pg-notice').textContent(), /ignored critic=oracle/);
    assert.equal(await control(b.panels.nth(1), 'Gradient estimate').inputValue(), 'true');
  });

  test("the compare link follows every panel change, and replays to the same panels, bit for bit (issue 22 item 6)", async () => {
    const page = await open('/', { handle: true });
    const { cmp, panels } = await openCompare(page);
    const compareOfUrl = () => new URL(page.url()).searchParams.get('compare');
    // Each panel's theta and J, read through the page's handle.
    const runs = (p) => p.evaluate(async () => (await window.pglab.compare()).panels.map((x) => ({ step: x.widget.stepCount, ret: x.widget.lastView.ret, theta: Array.from(x.widget.model.theta()) })));
    // A baseline switch at step 0, and nothing else: the address follows it.
    await control(panels.nth(0), 'Preset').selectOption('reinforce');
    await waitFor(async () => compareOfUrl() === 'reinforce,compatible-critic', 'the preset in the address');
    await control(panels.nth(0), 'Value baseline').uncheck();
    await waitFor(async () => compareOfUrl() === 'reinforce~baseline:off,compatible-critic', 'the baseline in the address');
    // Ten steps, then panel 2's critic mid-run, then five more: the steps and the change.
    await stepTogether(cmp, panels, 10, 10);
    await control(panels.nth(1), 'Gradient estimate').selectOption('incompatible');
    await waitFor(async () => compareOfUrl() === 'reinforce~baseline:off~steps:10,compatible-critic~steps:10~changes:10:critic=incompatible', `the critic switch in the address (${compareOfUrl()})`);
    await stepTogether(cmp, panels, 5, 15);
    const link = await waitFor(async () => compareOfUrl() === 'reinforce~baseline:off~steps:15,compatible-critic~steps:15~changes:10:critic=incompatible' && page.url(), `the steps in the address (${compareOfUrl()})`);
    const before = await runs(page);
    // Each panel is what the native core replays from the panel's own link, written out by
    // hand, and what `pglab run --link L --panel N` replays from the page's whole address.
    const native = [cliLink('preset=reinforce&baseline=off&steps=15'), cliLink('preset=compatible-critic&steps=15&changes=10:critic=incompatible')];
    const query = new URL(link).search;
    for (let i = 0; i < 2; i++) {
      assert.equal(before[i].step, 15);
      assert.deepEqual(bitDiff(before[i].theta, native[i].theta), [], `panel ${i + 1}'s theta is the native run's`);
      assert.ok(Object.is(before[i].ret, native[i].ret), `panel ${i + 1}: J ${before[i].ret}, natively ${native[i].ret}`);
      const panel = cliPanel(query, i + 1);
      assert.deepEqual(bitDiff(before[i].theta, panel.theta), [], `pglab run --link --panel ${i + 1}: theta bit for bit`);
      assert.ok(Object.is(before[i].ret, panel.ret), `pglab run --link --panel ${i + 1}: J bit for bit`);
    }
    // The same address in a fresh page: the same panels, at the same step, bit for bit.
    const again = await open(new URL(link).pathname + new URL(link).search, { handle: true });
    const view = await compareOf(again);
    await waitFor(async () => (await allSteps(view.panels)).join() === '15,15', 'the panels replayed to step 15');
    const after = await runs(again);
    for (let i = 0; i < 2; i++) {
      assert.deepEqual(bitDiff(after[i].theta, before[i].theta), [], `panel ${i + 1}: theta bit for bit`);
      assert.ok(Object.is(after[i].ret, before[i].ret), `panel ${i + 1}: J bit for bit`);
    }
    assert.equal(await control(view.panels.nth(1), 'Gradient estimate').inputValue(), 'incompatible');
    assert.equal(await control(view.panels.nth(0), 'Value baseline').isChecked(), false);
    assert.equal(await again.locator('.cmp-notice').isHidden(), true, 'nothing of the link was refused');
    // And stepping on from there stays the native run.
    await stepTogether(view.cmp, view.panels, 1, 16);
    const next = cliLink('preset=compatible-critic&steps=16&changes=10:critic=incompatible');
    assert.deepEqual(bitDiff((await runs(again))[1].theta, next.theta), [], 'one step on');
  });

  test('the legend and the exported image name each panel by what sets it apart', async () => {
    const page = await open('/?compare=reinforce,reinforce~baseline:off', { handle: true });
    const { cmp, panels } = await compareOf(page);
    const legend = () => cmp.locator('.cmp-legend .cmp-key').allTextContents();
    await waitFor(async () => (await legend()).length === 2, 'two legend entries');
    assert.deepEqual(await legend(), ['Panel 1: Value baseline on', 'Panel 2: Value baseline off']);
    assert.equal(await cmp.locator('.cmp-common').textContent(), 'All panels: Sampled returns (REINFORCE)');
    assert.equal(await panels.nth(1).getAttribute('aria-label'), 'Panel 2: Sampled returns (REINFORCE): Value baseline off');
    await stepTogether(cmp, panels, 3, 3);
    // The image: a PNG at 2x of both charts, with the caption and the legend above them.
    const sizes = await cmp.evaluate((root) => ['.cmp-chart-svg', '.cmp-strip-svg'].map((sel) => root.querySelector(sel).getBoundingClientRect()).map((r) => [r.width, r.height]));
    const [file] = await Promise.all([page.waitForEvent('download'), button(cmp, 'Download image').click()]);
    const png = readFileSync(await file.path());
    assert.match(file.suggestedFilename(), /^pglab-side-by-side-step-3\.png$/);
    assert.deepEqual([...png.subarray(0, 8)], [137, 80, 78, 71, 13, 10, 26, 10], 'a PNG signature');
    const drawn = await page.evaluate(async () => (await window.pglab.compare()).lastImage);
    assert.equal(drawn.caption, 'pglab \u00b7 side by side \u00b7 Sampled returns (REINFORCE) \u00b7 step 3');
    assert.deepEqual(drawn.legend.map((r) => r.text), ['Panel 1: Value baseline on', 'Panel 2: Value baseline off']);
    const colours = await cmp.locator('.cmp-chart-svg .cmp-series').evaluateAll((ps) => ps.map((p) => getComputedStyle(p).stroke));
    assert.deepEqual(drawn.legend.map((r) => r.color), colours, 'each row in its line\'s colour');
    const height = png.readUInt32BE(20);
    const charts = sizes[0][1] + sizes[1][1];
    assert.ok(height >= 2 * (charts + 28 + 2 * 20), `room for the caption and two legend rows: ${height} px for ${charts} px of charts`);
    // Presets apart: each by its title, with what a panel changed from its preset.
    const other = await open('/?compare=true-gradient,compatible-critic,true-gradient~alpha:5,true-gradient');
    const o = await compareOf(other);
    await waitFor(async () => (await o.cmp.locator('.cmp-legend .cmp-key').count()) === 4, 'four legend entries');
    assert.deepEqual(await o.cmp.locator('.cmp-legend .cmp-key').allTextContents(), [
      'Panel 1: Follow the true gradient, Step size 20',
      'Panel 2: Swap in a compatible critic',
      'Panel 3: Follow the true gradient, Step size 5',
      'Panel 4: Follow the true gradient, Step size 20 (same setup as panel 1)',
    ]);
    assert.equal(await o.cmp.locator('.cmp-common').isHidden(), true, 'nothing shared to name');
  });

  test('the theta difference only between panels whose thetas mean the same thing: not SARSA against a gradient', async () => {
    const page = await open('/?compare=value-methods,stochastic-optimum', { handle: true });
    const { cmp, panels } = await compareOf(page);
    await stepTogether(cmp, panels, 5, 5);
    const sizes = await page.evaluate(async () => (await window.pglab.compare()).panels.map((p) => p.widget.model.theta().length));
    assert.equal(sizes[0], sizes[1], `as many parameters (${sizes}): only their meaning differs`);
    const diff = cmp.getByLabel('Largest theta difference', { exact: true });
    assert.equal(await diff.textContent(), 'not comparable');
    assert.equal(await diff.getAttribute('data-value'), '');
    assert.equal(await cmp.locator('.cmp-diff-sub').textContent(), 'panel 1\u2019s are action-value weights of a value-based learner, the others\u2019 a policy\u2019s preferences');
    // Two gradient runs beside the learner: they compare, and it is left out.
    const three = await open('/?compare=value-methods,stochastic-optimum,stochastic-optimum~alpha:0.12', { handle: true });
    const t = await compareOf(three);
    await waitFor(async () => (await t.panels.count()) === 3, 'three panels');
    await stepTogether(t.cmp, t.panels, 5, 5);
    const d = Number(await t.cmp.getByLabel('Largest theta difference', { exact: true }).getAttribute('data-value'));
    const direct = await three.evaluate(async () => {
      const [, a, b] = (await window.pglab.compare()).panels.map((p) => p.widget.model.theta());
      return Math.max(...a.map((x, i) => Math.abs(x - b[i])));
    });
    assert.equal(d, direct, 'panels 2 and 3 only');
    assert.ok(d > 0);
    assert.match(await t.cmp.locator('.cmp-diff-sub').textContent(), /^panels 2 and 3 at step 5; .*; panel 1 left out \(another kind of \u03b8\)$/);
  });

  test('Add panel replays the new panel to the panels\' step, or restarts them all, and says which', async () => {
    const page = await open('/', { handle: true });
    const { cmp, panels } = await openCompare(page);
    const status = cmp.locator('.cmp-status');
    await stepTogether(cmp, panels, 12, 12);
    await button(cmp, 'Add panel').click();
    await waitFor(async () => (await panels.count()) === 3, 'a third panel');
    await waitFor(async () => (await allSteps(panels)).join() === '12,12,12', 'the new panel at step 12 too');
    assert.equal(await control(panels.nth(2), 'Preset').inputValue(), 'incompatible-critic');
    assert.equal(await status.textContent(), 'Panel 3 (\u201cAn incompatible critic biases it\u201d) was replayed from step 0 to step 12, the other panels\u2019 step, so all are at one step.');
    const theta = await page.evaluate(async () => Array.from((await window.pglab.compare()).panels[2].widget.model.theta()));
    assert.deepEqual(bitDiff(theta, cliLink('preset=incompatible-critic&steps=12').theta), [], 'the native run at step 12');
    assert.equal(await cmp.getByLabel('Largest theta difference', { exact: true }).textContent() !== 'not comparable', true, 'comparable at once');
    // One panel a step ahead: a fourth panel restarts them all at step 0.
    await button(panels.nth(0), 'Step').click();
    await waitFor(async () => (await allSteps(panels)).join() === '13,12,12', 'panel 1 a step ahead');
    await button(cmp, 'Add panel').click();
    await waitFor(async () => (await panels.count()) === 4, 'a fourth panel');
    await waitFor(async () => (await allSteps(panels)).join() === '0,0,0,0', 'every panel at step 0');
    assert.equal(await status.textContent(), 'Panel 4 (\u201cSampled returns (REINFORCE)\u201d) was added and, as the panels were at steps 13, 12, every panel restarted at step 0.');
  });

  test("one clock: a panel's Play is Play together, the page's simulation pauses, and Play there pauses the panels", async () => {
    const page = await open('/');
    const sim = page.locator('#simulation');
    await button(sim, 'Play').click();
    await waitFor(async () => (await steps(sim)) >= 3, 'the page simulation playing');
    const { cmp, panels } = await openCompare(page);
    await button(panels.nth(1), 'Play').click();
    assert.equal(await button(cmp, 'Pause together').count(), 1, 'a panel Play plays them all');
    for (let i = 0; i < 2; i++) assert.equal(await button(panels.nth(i), 'Pause').count(), 1, `panel ${i + 1} shows the shared state`);
    assert.equal(await button(sim, 'Play').count(), 1, 'the page simulation paused');
    const held = await steps(sim);
    await waitFor(async () => (await steps(panels.nth(0))) >= held + 10 || (await steps(panels.nth(0))) >= 10, 'the panels playing');
    assert.equal(await steps(sim), held, 'the page simulation did not step meanwhile');
    // Pause from panel 1: both stop, in step.
    await button(panels.nth(0), 'Pause').click();
    assert.equal(await button(cmp, 'Play together').count(), 1);
    await waitFor(async () => new Set(await allSteps(panels)).size === 1, 'lockstep');
    // Play together, then Play on the page: the panels pause.
    await button(cmp, 'Play together').click();
    await button(sim, 'Play').click();
    assert.equal(await button(cmp, 'Play together').count(), 1, 'the panels paused');
    assert.equal(await button(panels.nth(0), 'Play').count(), 1);
    await button(sim, 'Pause').click();
  });

  test('Play together spreads a step\'s drawing over frames; paused, every panel and both charts show the step the panels are at, the native run\'s', async () => {
    const page = await open('/', { handle: true });
    const { cmp, panels } = await openCompare(page);
    await button(cmp, 'Play together').click();
    await waitFor(async () => (await steps(panels.nth(0))) >= 20, 'the panels playing');
    // Pause in the middle of whatever is being drawn, and read what is shown at once (no
    // frame in between): the drawing a step still owed is done by the pause itself.
    const shown = await page.evaluate(async () => {
      const view = await window.pglab.compare();
      view.pause();
      const last = (path) => Number(path.getAttribute('d').trim().split(/[ML]/).filter(Boolean).pop().split(/[ ,]/)[0]);
      return {
        models: view.panels.map((p) => p.widget.stepCount),
        drawn: view.panels.map((p) => Number(p.widget.root.dataset.step)),
        charted: view.shownViews.map((v) => v.step),
        ends: [...view.root.querySelectorAll('.cmp-chart-svg .cmp-series')].map(last),
        owed: view.drawQueue.length,
      };
    });
    assert.equal(shown.owed, 0, 'nothing left to draw once paused');
    assert.equal(new Set(shown.models).size, 1, `lockstep: ${shown.models}`);
    assert.deepEqual(shown.drawn, shown.models, 'each panel drawn at its step');
    assert.deepEqual(shown.charted, shown.models, 'the charts and readout drawn from those steps');
    assert.equal(new Set(shown.ends).size, 1, `the series end at one x: ${shown.ends}`);
    // And the numbers are the native runs' at that step.
    const k = shown.models[0];
    const tg = cli('--preset', 'true-gradient', '--steps', String(k + 1));
    const cc = cli('--preset', 'compatible-critic', '--steps', String(k + 1));
    assert.equal(await readout(panels.nth(0), 'Return'), fix(tg[k].return, 4));
    assert.equal(await readout(panels.nth(1), 'Return'), fix(cc[k].return, 4));
    assert.equal(await steps(panels.nth(1)), k);
  });

  test('scrolled out of view, Play stands still, and goes on when back in view (panels and the page simulation)', async () => {
    const page = await open('/', { handle: true });
    const { cmp, panels } = await openCompare(page);
    await cmp.scrollIntoViewIfNeeded();
    await button(cmp, 'Play together').click();
    await waitFor(async () => (await steps(panels.nth(0))) >= 3, 'the panels playing');
    // To the top of the page: the whole view out of sight.
    await page.evaluate(() => window.scrollTo(0, 0));
    await waitFor(async () => (await cmp.getAttribute('data-offscreen')) === 'true', 'the view to know it is out of sight');
    const held = await allSteps(panels);
    await frames(page, 40);
    assert.deepEqual(await allSteps(panels), held, 'no steps out of view');
    assert.equal(await button(cmp, 'Pause together').count(), 1, 'still playing, only standing still');
    assert.equal(await page.evaluate(async () => (await window.pglab.compare()).animator.running), false, 'no animation loop out of view');
    await panels.nth(1).scrollIntoViewIfNeeded();
    await waitFor(async () => (await steps(panels.nth(0))) > held[0] + 2, 'the panels going on in view');
    await button(cmp, 'Pause together').click();
    await waitFor(async () => new Set(await allSteps(panels)).size === 1, 'still in lockstep');

    // The page's own simulation the same way.
    const sim = page.locator('#simulation');
    await sim.scrollIntoViewIfNeeded();
    await button(sim, 'Play').click();
    await waitFor(async () => (await steps(sim)) >= 3, 'the simulation playing');
    await page.locator('.site-foot').scrollIntoViewIfNeeded();
    await waitFor(async () => (await sim.locator('.pg').first().getAttribute('data-offscreen')) === 'true', 'the simulation to know it is out of sight');
    const at = await steps(sim);
    await frames(page, 40);
    assert.equal(await steps(sim), at, 'no steps out of view');
    assert.equal(await button(sim, 'Pause').count(), 1);
    await sim.scrollIntoViewIfNeeded();
    await waitFor(async () => (await steps(sim)) > at + 2, 'the simulation going on in view');
    await button(sim, 'Pause').click();
  });

  for (const [width, height] of [
    [1440, 900],
    [1280, 800],
    [768, 1024],
    [390, 844],
  ]) {
    test(`at ${width}x${height}: no sideways scroll (light and dark)`, async () => {
      for (const colorScheme of ['light', 'dark']) {
        const page = await open('/?compare=true-gradient,compatible-critic,incompatible-critic', { viewport: { width, height }, deviceScaleFactor: 1, colorScheme });
        const { cmp, panels } = await compareOf(page);
        await stepTogether(cmp, panels, 25, 25);
        const overflow = await page.evaluate(() => document.documentElement.scrollWidth - innerWidth);
        assert.ok(overflow <= 0, `the page scrolls sideways by ${overflow}px`);
        const box = await cmp.locator('.cmp-chart-svg').boundingBox();
        await cmp.locator('.cmp-chart-svg').scrollIntoViewIfNeeded();
        const b = await cmp.locator('.cmp-chart-svg').boundingBox();
        await page.mouse.move(b.x + b.width * 0.45, b.y + box.height / 2);
        await shot(page.locator('#compare'), { path: `${ARTIFACTS}side-by-side-${width}x${height}-${colorScheme}.png` });
      }
    });
  }
});

describe('embeds', () => {
  /** The preset's title as the core names it (the page's own module). */
  const titleFromCore = (page, name) => page.evaluate(async (n) => (await (await import('/js/model.js')).loadCore()).preset(n).title, name);

  test("embed.html: the preset's title, and the Critic menu repairs the incompatible critic as natively", async () => {
    const page = await open('/embed.html?preset=incompatible-critic&controls=minimal');
    const title = page.locator('h1.embed-title');
    assert.equal(await title.locator('.embed-title-text').textContent(), await titleFromCore(page, 'incompatible-critic'));
    assert.equal(await title.locator('.embed-modified').isHidden(), true);
    const critic = control(page, 'Gradient estimate');
    assert.equal(await critic.inputValue(), 'incompatible');
    // Three steps with the incompatible critic, then the repair, then three more.
    for (let i = 0; i < 3; i++) await button(page, 'Step').click();
    await waitFor(async () => (await steps(page)) === 3, 'step 3');
    await critic.selectOption('compatible');
    for (let i = 0; i < 3; i++) await button(page, 'Step').click();
    await waitFor(async () => (await steps(page)) === 6, 'step 6');
    const ref = cliLink('preset=incompatible-critic&steps=6&changes=3:critic=compatible');
    assert.equal(await readout(page, 'Return'), fix(ref.ret, 4));
    assert.equal(await readout(page, 'Alignment'), '1.00', 'the compatible critic steps along the gradient');
    assert.equal(await readout(page, 'Alignment'), fix(ref.lines[5].alignment, 2));
    assert.equal(await title.locator('.embed-modified').isHidden(), false, 'the run departs from its preset now');
    // The incompatible critic's own run is not that one.
    assert.notEqual(fix(cli('--preset', 'incompatible-critic', '--steps', '7')[6].return, 4), fix(ref.ret, 4));
    // Full controls: the title follows the preset menu.
    const full = await open('/embed.html?preset=reinforce&controls=full');
    assert.equal(await full.locator('.embed-title-text').textContent(), await titleFromCore(full, 'reinforce'));
    await control(full, 'Preset').selectOption('few-features');
    await waitFor(async () => (await full.locator('.embed-title-text').textContent()) === (await titleFromCore(full, 'few-features')), 'the title to follow the preset');
  });

  test('<pglab-sim controls="minimal"> has the Critic menu too', async () => {
    const page = await open('/examples/', { ready: '#demo-incompatible .pg-grid .pg-cell' });
    const el = page.locator('#demo-incompatible');
    await control(el, 'Gradient estimate').selectOption('compatible');
    for (let i = 0; i < 4; i++) await button(el, 'Step').click();
    await waitFor(async () => (await steps(el)) === 4, 'step 4');
    const ref = cli('--preset', 'incompatible-critic', '--critic', 'compatible', '--steps', '5');
    assert.equal(await readout(el, 'Return'), fix(ref[4].return, 4));
  });

  test('at 390 px the embed fits its frame: no sideways scroll, on its own or in the example page', async () => {
    for (const controls of ['minimal', 'full']) {
      for (const colorScheme of ['light', 'dark']) {
        const page = await open(`/embed.html?preset=stochastic-optimum&controls=${controls}&steps=4`, { viewport: { width: 390, height: 844 }, colorScheme });
        const [sw, cw] = await page.evaluate(() => [document.documentElement.scrollWidth, document.documentElement.clientWidth]);
        assert.ok(sw <= cw, `embed.html (${controls}, ${colorScheme}): scrollWidth ${sw} > clientWidth ${cw}`);
      }
    }
    const page = await open('/examples/', { viewport: { width: 390, height: 844 }, ready: '#demo-reinforce .pg-grid .pg-cell' });
    const frame = page.frameLocator('#demo-frame');
    await frame.locator('.pg-grid .pg-cell').first().waitFor();
    const [sw, cw] = await frame.locator('html').evaluate((el) => [el.scrollWidth, el.clientWidth]);
    assert.ok(cw > 0 && cw < 390, `the frame is narrower than the phone (${cw})`);
    assert.ok(sw <= cw, `the iframe's content: scrollWidth ${sw} > clientWidth ${cw}`);
  });
});
