// A world of its own, end to end: a link carrying a custom world (walls, three terminals, a
// reversed cell, a step cost), a feature set and mid-run changes with a reset opens on the
// page, draws that world, and ends in exactly the state the native binary reaches.
//
//   node --test tests/worlds.test.mjs      (after scripts/build.sh)

import assert from 'node:assert/strict';
import { test } from 'node:test';

import { openPage } from './helpers/browser.mjs';
import { bitDiff, cli, cliLink, cliWorld } from './helpers/reference.mjs';
import { browserSuite } from './helpers/suite.mjs';

const WORLD = {
  rows: 6,
  cols: 7,
  start: [5, 0],
  gamma: 0.95,
  step_reward: -0.02,
  terminals: [
    { at: [0, 6], reward: 1, name: 'goal' },
    { at: [2, 3], reward: -1, name: 'pit' },
    { at: [5, 6], reward: 0.5, name: 'exit' },
  ],
  walls: [[3, 1], [3, 2], [1, 4], [4, 5]],
  swapped: [[4, 2]],
};

const QUERY = [
  'preset=few-features',
  `world=${encodeURIComponent(JSON.stringify(WORLD))}`,
  'features=coords',
  'steps=45',
  'changes=10:critic=natural;10:alpha=2;25:reset;30:critic=sampled;30:k=3;38:schedule=shrinking',
].join('&');

const suite = browserSuite();

test('a custom world in a link replays bit for bit, page and native alike, and is drawn', async () => {
  const native = cliLink(QUERY);
  // The native replay really went through the changes: the reset restarted the step count.
  assert.equal(native.lines.length, 46);
  assert.equal(native.lines[25].step, 0);
  assert.equal(native.lines[31].critic, 'sampled');
  assert.equal(native.theta.length, 12, 'coords has 4 x 3 parameters');

  const { context, page, problems } = await openPage(suite.browser, suite.server.origin, { viewport: { width: 1280, height: 900 } }, { handle: true });
  try {
    await page.goto(`${suite.server.origin}/?${QUERY}`);
    await page.waitForFunction(() => { const sim = window.pglab?.widget?.model?.sim; return sim && sim.clock() === 45 && sim.replayRemaining() === 0; }, null, { timeout: 20000 });
    const got = await page.evaluate(() => {
      const { widget } = window.pglab;
      const snap = widget.model.sim.snapshot();
      return {
        theta: Array.from(widget.model.sim.theta()),
        ret: snap.ret,
        rows: snap.rows,
        cols: snap.cols,
        kinds: snap.cells.map((c) => c.kind),
        terminals: snap.terminals.map((t) => `${t.name} ${t.reward}`),
        notice: document.querySelector('.pg-notice')?.hidden === false ? document.querySelector('.pg-notice').textContent : '',
      };
    });
    assert.equal(got.notice, '', 'the link is read whole');
    assert.deepEqual(bitDiff(got.theta, native.theta), [], 'theta differs from the native replay');
    assert.ok(Object.is(got.ret, native.ret), `return ${got.ret} vs ${native.ret}`);
    assert.equal(got.rows, 6);
    assert.equal(got.cols, 7);
    assert.deepEqual(got.terminals, ['goal 1', 'pit -1', 'exit 0.5']);
    const count = (k) => got.kinds.filter((x) => x === k).length;
    assert.deepEqual([count('wall'), count('terminal'), count('swapped')], [4, 3, 1]);
    // The grid draws every cell, and names the reversed one.
    const cells = await page.getByRole('group', { name: 'Gridworld' }).locator('[data-row]').count();
    assert.equal(cells, 42);
    const reversed = await page.locator('[data-row="4"][data-col="2"]').getAttribute('aria-label');
    assert.match(reversed, /revers/i);
    // The world the native binary prints from the same file format has the same optimum.
    const { writeFileSync, mkdtempSync } = await import('node:fs');
    const { join } = await import('node:path');
    const { tmpdir } = await import('node:os');
    const file = join(mkdtempSync(join(tmpdir(), 'pglab-world-')), 'world.json');
    writeFileSync(file, JSON.stringify(WORLD));
    const w = cliWorld('--world', file);
    const optimal = await page.evaluate(() => window.pglab.widget.model.sim.snapshot().optimal);
    assert.ok(Object.is(optimal, w.optimal_return), `J* ${optimal} vs ${w.optimal_return}`);
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});

test('choosing the cliff in the World menu starts its recommended run, the native one, under a story it keeps', async () => {
  // The native binary's recommended run: `pglab run --world cliff` with no other flag.
  const native = cli('--world', 'cliff', '--steps', '81');
  const { context, page, problems } = await openPage(suite.browser, suite.server.origin, { viewport: { width: 1280, height: 800 } }, { handle: true });
  const view = () => page.evaluate(() => {
    const v = window.pglab.widget.lastView;
    return { clock: v.clock, world: v.world, preset: v.preset, features: v.features, critic: v.settings.critic, alpha: v.settings.alpha, ret: v.ret, story: document.querySelector('.pg-story').textContent };
  });
  const stepTo = async (k) => {
    await page.evaluate((k) => window.pglab.widget.dispatch({ type: 'steps', value: k - window.pglab.widget.lastView.clock }), k);
    await page.waitForFunction((k) => window.pglab.widget.lastView.clock === k, k, { timeout: 20000 });
  };
  try {
    await page.goto(`${suite.server.origin}/`);
    await page.waitForFunction(() => window.pglab?.widget?.lastView, null, { timeout: 20000 });
    const before = await view();
    assert.deepEqual([before.preset, before.critic, before.alpha], ['true-gradient', 'true', 20]);
    // The menu says what each world is for.
    assert.match(await page.locator('select option[value="cliff"]').getAttribute('title'), /plain gradient falls/);
    await page.getByLabel('World', { exact: true }).selectOption('cliff');
    await page.waitForFunction(() => window.pglab.widget.lastView.world === 'cliff', null, { timeout: 20000 });
    const chosen = await view();
    assert.equal(chosen.clock, 0);
    assert.equal(chosen.preset, null, 'the world\u2019s recommended run belongs to no preset');
    assert.deepEqual([chosen.critic, chosen.alpha, chosen.features], [native[0].critic, native[0].step_size, 'tabular']);
    assert.deepEqual([chosen.critic, chosen.alpha], ['natural', 1], 'the natural gradient at alpha 1, not the true gradient at 20');
    assert.ok(Object.is(chosen.ret, native[0].return), `J(theta_0) ${chosen.ret} vs ${native[0].return}`);
    // The story is the cliff's: it never says the return climbs to optimal, and its figure
    // (round the cliff one row clear of the edge, J = -15) is where the run goes.
    assert.doesNotMatch(chosen.story, /climbs to optimal/);
    assert.match(chosen.story, /J = -15/);
    // (Past -17 at step 8, one row clear of the edge from step 62.)
    await stepTo(80);
    const ran = await view();
    assert.ok(Object.is(ran.ret, native[80].return), `J at step 80: ${ran.ret} vs native ${native[80].return}`);
    assert.ok(Math.abs(ran.ret + 15) < 1e-3, `J ${ran.ret} is the story's -15`);
    assert.equal(ran.story, chosen.story);
    // The true gradient on the same world: into the cliff (-101), under a story that says
    // what the estimator is and that the run departs from the recommendation, not the cliff's.
    await page.evaluate(() => window.pglab.widget.dispatch({ type: 'set', name: 'critic', value: 'true' }));
    await page.evaluate(() => window.pglab.widget.dispatch({ type: 'reset' }));
    // A reset keeps the clock (the timeline goes on) and starts theta and the step count over.
    await page.waitForFunction(() => window.pglab.widget.lastView.step === 0 && window.pglab.widget.lastView.settings.critic === 'true', null, { timeout: 20000 });
    await stepTo(110);
    const fell = await view();
    assert.ok(Math.abs(fell.ret + 101) < 0.01, `the true gradient falls in: J ${fell.ret}`);
    assert.doesNotMatch(fell.story, /optimal|J = -15/);
    assert.match(fell.story, /departs from the world\u2019s recommended run/);
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});
