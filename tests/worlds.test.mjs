// A world of its own, end to end: a link carrying a custom world (walls, three terminals, a
// reversed cell, a step cost), a feature set and mid-run changes with a reset opens on the
// page, draws that world, and ends in exactly the state the native binary reaches.
//
//   node --test tests/worlds.test.mjs      (after scripts/build.sh)

import assert from 'node:assert/strict';
import { test } from 'node:test';

import { openPage } from './helpers/browser.mjs';
import { bitDiff, cliLink, cliWorld } from './helpers/reference.mjs';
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
