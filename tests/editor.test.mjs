// The world editor on the page: painting with the mouse, one stroke one edit, Undo and Redo,
// the permalink of an edited world, a world that cannot run (its cell highlighted, the run
// kept), and world files out (checked by the native `pglab world`) and in (a broken one
// refused with a notice).
//
//   node --test --test-concurrency=1 tests/editor.test.mjs      (after building dist/)

import assert from 'node:assert/strict';
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { test } from 'node:test';

import { shot } from './helpers/browser.mjs';
import { button, pageOpener, waitFor } from './helpers/page.mjs';
import { bitDiff, cli, cliLink, cliWorld } from './helpers/reference.mjs';
import { ARTIFACTS, browserSuite } from './helpers/suite.mjs';

const suite = browserSuite();
const open = pageOpener(suite, { handle: true });

const tmp = () => mkdtempSync(join(tmpdir(), 'pglab-editor-'));
const key = (cells) => cells.map(([r, c]) => `${r},${c}`).sort();

/** The run's world on the page (the core's file text, parsed) and its generation. */
const runWorld = (page) => page.evaluate(() => ({ world: JSON.parse(window.pglab.widget.model.worldJson()), generation: window.pglab.widget.model.generation, step: window.pglab.widget.model.stepCount }));

/** Open the page with the editor on. */
async function editing(path = '/', options = {}) {
  const page = await open(path, options);
  const toggle = button(page, 'Edit world');
  await toggle.click();
  assert.equal(await toggle.getAttribute('aria-pressed'), 'true');
  await page.locator('.pg-ed-grid .pg-ed-cell').first().waitFor();
  return page;
}

/** The centre of an editor cell, on screen. */
async function centre(page, row, col) {
  const cell = page.locator(`.pg-ed-grid [data-row="${row}"][data-col="${col}"]`);
  await cell.scrollIntoViewIfNeeded();
  const box = await cell.boundingBox();
  assert.ok(box, `cell (${row}, ${col}) is drawn`);
  return { x: box.x + box.width / 2, y: box.y + box.height / 2 };
}

async function clickCell(page, row, col) {
  const p = await centre(page, row, col);
  await page.mouse.click(p.x, p.y);
}

async function download(page) {
  const [dl] = await Promise.all([page.waitForEvent('download'), button(page, 'Download world').click()]);
  const file = join(tmp(), dl.suggestedFilename());
  await dl.saveAs(file);
  return file;
}

test('a wall drawn with the mouse is in the downloaded world file, as the native binary reads it', async () => {
  const page = await editing();
  const before = await runWorld(page);
  assert.deepEqual(before.world.walls, []);
  await clickCell(page, 2, 2);
  await waitFor(async () => (await runWorld(page)).generation > before.generation, 'a new run on the edited world');
  const after = await runWorld(page);
  assert.deepEqual(after.world.walls, [[2, 2]]);
  assert.equal(after.step, 0, 'the run restarts at step 0');
  assert.equal(await page.locator('.pg').getAttribute('data-world'), 'custom');

  const file = await download(page);
  assert.match(file, /\.json$/);
  const native = cliWorld('--world', file);
  assert.deepEqual(native.walls, [[2, 2]]);
  assert.deepEqual(key(native.terminals.map((t) => t.at)), ['0,4', '1,3']);
  // And the page's J* is the native one for that file.
  const optimal = await page.evaluate(() => window.pglab.widget.model.sim.snapshot().optimal);
  assert.ok(Object.is(optimal, native.optimal_return), `J* ${optimal} vs ${native.optimal_return}`);

  // Leaving the editor shows the run's grid, on the edited world.
  await button(page, 'Edit world').click();
  assert.equal(await button(page, 'Edit world').getAttribute('aria-pressed'), 'false');
  assert.equal(await page.locator('.pg-editor').isVisible(), false);
  const wall = page.getByRole('group', { name: 'Gridworld' }).locator('[data-row="2"][data-col="2"]');
  assert.equal(await wall.isVisible(), true);
  assert.equal(await wall.getAttribute('aria-label'), 'Cell (2, 2), wall');
});

test('a drag over three cells paints three walls in one edit; Undo and Redo restore the worlds', async () => {
  const page = await editing();
  const start = await runWorld(page);
  const a = await centre(page, 3, 1);
  const b = await centre(page, 3, 2);
  const c = await centre(page, 3, 3);
  await page.mouse.move(a.x, a.y);
  await page.mouse.down();
  await page.mouse.move(b.x, b.y, { steps: 4 });
  await page.mouse.move(c.x, c.y, { steps: 4 });
  await page.mouse.up();
  await waitFor(async () => (await runWorld(page)).world.walls.length === 3, 'three walls');
  const dragged = await runWorld(page);
  assert.deepEqual(key(dragged.world.walls), ['3,1', '3,2', '3,3']);
  assert.equal(dragged.generation, start.generation + 1, 'one stroke is one edit: one new run');

  // A second edit: a terminal, with its reward and name.
  await button(page, 'Terminal').click();
  assert.equal(await button(page, 'Terminal').getAttribute('aria-pressed'), 'true');
  assert.equal(await button(page, 'Wall').getAttribute('aria-pressed'), 'false');
  await page.getByLabel('Terminal reward').fill('0.5');
  await page.getByLabel('Terminal name').fill('exit');
  await clickCell(page, 4, 4);
  await waitFor(async () => (await runWorld(page)).world.terminals.length === 3, 'a third terminal');
  const two = (await runWorld(page)).world;
  assert.ok(two.terminals.some((t) => t.name === 'exit' && t.reward === 0.5 && key([t.at])[0] === '4,4'));

  await button(page, 'Undo edit').click();
  await waitFor(async () => (await runWorld(page)).world.terminals.length === 2, 'Undo: the terminal goes');
  assert.deepEqual((await runWorld(page)).world, dragged.world, 'Undo restores the world before the edit');
  // Ctrl+Z with the focus in the editor: back to the classic world itself.
  await page.locator('.pg-ed-grid').focus();
  await page.keyboard.press('Control+z');
  await waitFor(async () => (await runWorld(page)).world.walls.length === 0, 'Ctrl+Z: the walls go');
  assert.deepEqual((await runWorld(page)).world, start.world);
  assert.equal(await page.locator('.pg').getAttribute('data-world'), 'classic');
  await button(page, 'Redo edit').click();
  await waitFor(async () => (await runWorld(page)).world.walls.length === 3, 'Redo: the walls again');
  assert.deepEqual((await runWorld(page)).world, dragged.world);
  await page.locator('.pg-ed-grid').focus();
  await page.keyboard.press('Control+Shift+z');
  await waitFor(async () => (await runWorld(page)).world.terminals.length === 3, 'Ctrl+Shift+Z: the terminal again');
  assert.deepEqual((await runWorld(page)).world, two);
});

test('the keyboard paints: arrows move the cursor, Space paints with the tool', async () => {
  const page = await editing();
  const grid = page.locator('.pg-ed-grid');
  await grid.focus();
  // The cursor starts at (0, 0): two right, one down, Space.
  for (const k of ['ArrowRight', 'ArrowRight', 'ArrowDown']) await page.keyboard.press(k);
  await page.keyboard.press(' ');
  await waitFor(async () => (await runWorld(page)).world.walls.length === 1, 'a wall by the keyboard');
  assert.deepEqual((await runWorld(page)).world.walls, [[1, 2]]);
  assert.equal(await page.locator('.pg-play').getAttribute('data-playing'), 'false', 'Space painted; it did not press Play');
  assert.match(await page.locator('.pg-ed-where').textContent(), /cell \(1, 2\), wall/);
});

test('the permalink of an edited world reopens the same world, and the native replay agrees', async () => {
  const page = await editing();
  await clickCell(page, 2, 1);
  await clickCell(page, 2, 3);
  await button(page, 'Swapped cell').click();
  await clickCell(page, 3, 0);
  await waitFor(async () => (await runWorld(page)).world.swapped.length === 1, 'a swapped cell');
  const edited = await runWorld(page);
  // The address bar follows the run (at most every half second).
  await waitFor(() => page.evaluate(() => location.search.includes('world=W1') && location.search.slice(1) === window.pglab.widget.query()), 'the edited world in the address');
  const query = (await page.evaluate(() => location.search)).slice(1);
  const file = await download(page);

  const again = await open(`/?${query}`, { replay: true });
  const reopened = await runWorld(again);
  assert.deepEqual(reopened.world, edited.world);

  // Natively: the link replays the same run as the preset on the downloaded world file.
  const viaLink = cli('--link', query, '--steps', '4').map((l) => l.return);
  assert.equal(viaLink.length, 4);
  assert.ok(Object.is(cliLink(query).ret, viaLink[0]));
  const viaFile = cli('--preset', 'true-gradient', '--world', file, '--steps', '4').map((l) => l.return);
  assert.deepEqual(bitDiff(viaLink, viaFile), []);
  const ret = await again.evaluate(() => window.pglab.widget.model.sim.snapshot().ret);
  assert.ok(Object.is(ret, viaLink[0]), `J ${ret} vs ${viaLink[0]}`);
  assert.deepEqual(key(cliWorld('--world', file).walls), ['2,1', '2,3']);
});

test('a world that cannot run shows its cell and why, and the run keeps its last valid world', async () => {
  const page = await editing();
  // Wall off the corner (0, 0): fine at gamma 0.9...
  await clickCell(page, 0, 1);
  await clickCell(page, 1, 0);
  await waitFor(async () => (await runWorld(page)).world.walls.length === 2, 'two walls');
  const valid = await runWorld(page);
  // ...but at gamma 1 the corner can reach no terminal.
  await page.getByLabel('Gamma', { exact: true }).fill('1');
  await page.getByLabel('Gamma', { exact: true }).press('Enter');
  await page.locator('.pg-ed-grid').focus();
  const say = page.locator('.pg-ed-problem');
  await say.waitFor({ state: 'visible' });
  assert.match(await say.textContent(), /\(0, 0\) cannot/);
  assert.match(await say.textContent(), /keeps its last valid world/);
  assert.equal(await page.locator('.pg-ed-problem-cell').count(), 1);
  assert.equal(await page.locator('.pg-ed-problem-cell').getAttribute('data-row'), '0');
  assert.equal(await page.locator('.pg-ed-problem-cell').getAttribute('data-col'), '0');
  assert.equal(await page.locator('.pg-ed-bad').getAttribute('visibility'), 'visible');
  const kept = await runWorld(page);
  assert.equal(kept.generation, valid.generation, 'no new run');
  assert.equal(kept.world.gamma, 0.9);
  // A start on a wall is named too, at the start.
  await clickCell(page, 4, 0);
  assert.match(await say.textContent(), /start \(4, 0\)/);
  assert.equal(await page.locator('.pg-ed-problem-cell').getAttribute('data-row'), '4');
  assert.equal((await runWorld(page)).generation, valid.generation);
  // Fixing the draft starts a run on it: erase the start's wall and free the corner.
  await button(page, 'Eraser').click();
  await clickCell(page, 4, 0);
  await clickCell(page, 0, 1);
  await waitFor(async () => (await runWorld(page)).world.gamma === 1, 'a run at gamma 1');
  assert.equal(await say.isVisible(), false);
  assert.deepEqual((await runWorld(page)).world.walls, [[1, 0]]);
  // No terminal at all: the reason, and no cell to point at.
  const fixed = await runWorld(page);
  await clickCell(page, 0, 4);
  await clickCell(page, 1, 3);
  await say.waitFor({ state: 'visible' });
  assert.match(await say.textContent(), /terminals is empty/);
  assert.equal(await page.locator('.pg-ed-problem-cell').count(), 0);
  assert.equal(await page.locator('.pg-ed-bad').getAttribute('visibility'), 'hidden');
  assert.equal((await runWorld(page)).generation, fixed.generation + 1, 'the first erase ran; the second could not');
  assert.equal((await runWorld(page)).world.terminals.length, 1);
});

test('a broken world file gives a notice and the world stays; a good one opens', async () => {
  const page = await editing();
  await clickCell(page, 2, 2);
  await waitFor(async () => (await runWorld(page)).world.walls.length === 1, 'a wall');
  const before = await runWorld(page);
  const input = page.locator('.pg-world-file');
  const note = page.locator('.pg-ed-note');
  const bad = [
    ['{"rows": 5, "cols": 5, "start": [4, 0], "gamma": 0.9}', /terminals.*missing/],
    ['{"rows": 5,', /world/i],
    [JSON.stringify({ ...before.world, walls: [[4, 0]] }), /start \(4, 0\)/],
  ];
  for (const [text, why] of bad) {
    await input.setInputFiles({ name: 'broken.json', mimeType: 'application/json', buffer: Buffer.from(text) });
    await note.waitFor({ state: 'visible' });
    assert.match(await note.textContent(), why);
    assert.match(await note.textContent(), /stays as it was/);
    const now = await runWorld(page);
    assert.deepEqual(now.world, before.world);
    assert.equal(now.generation, before.generation);
  }
  // A good file opens (and Undo goes back to the drawn world).
  const dir = tmp();
  const corridor = join(dir, 'corridor.json');
  writeFileSync(corridor, JSON.stringify({ rows: 1, cols: 4, start: [0, 0], gamma: 1, step_reward: -1, terminals: [{ at: [0, 3], reward: 0, name: 'goal' }], walls: [], swapped: [[0, 1]] }));
  await input.setInputFiles(corridor);
  await waitFor(async () => (await runWorld(page)).world.cols === 4 && (await runWorld(page)).world.rows === 1, 'the corridor opens');
  assert.equal(await note.isVisible(), false);
  assert.equal(await page.locator('.pg').getAttribute('data-world'), 'corridor');
  await button(page, 'Undo edit').click();
  await waitFor(async () => (await runWorld(page)).world.rows === 5, 'Undo: the drawn world again');
  assert.deepEqual((await runWorld(page)).world, before.world);
});

for (const [width, height] of [
  [1280, 800],
  [390, 844],
]) {
  test(`the editor fits at ${width}x${height}`, async () => {
    const page = await editing('/', { viewport: { width, height }, deviceScaleFactor: 1 });
    await button(page, 'Terminal').click();
    await clickCell(page, 4, 4);
    await button(page, 'Wall').click();
    await clickCell(page, 0, 1);
    await clickCell(page, 1, 0);
    const gamma = page.getByLabel('Gamma', { exact: true });
    await gamma.fill('1');
    await gamma.press('Enter');
    await page.locator('.pg-ed-problem').waitFor({ state: 'visible' });
    const overflow = await page.evaluate(() => document.documentElement.scrollWidth - innerWidth);
    assert.ok(overflow <= 0, `the page scrolls sideways by ${overflow}px`);
    // Every cell of the editor is on the page and a usable target (at least 24 px).
    const box = await page.locator('.pg-ed-grid [data-row="0"][data-col="0"]').boundingBox();
    assert.ok(box.width >= 24, `cells are ${box.width}px wide`);
    await shot(page.locator('.pg-editor'), { path: `${ARTIFACTS}editor-${width}x${height}.png` });
  });
}

test('rows and columns resize the draft, keeping what fits and moving the start inside', async () => {
  const page = await editing();
  const before = await runWorld(page);
  const rows = page.getByLabel('Rows', { exact: true });
  await rows.fill('3');
  await rows.press('Enter');
  await waitFor(async () => (await runWorld(page)).world.rows === 3, 'a 3 x 5 world');
  const w = (await runWorld(page)).world;
  assert.deepEqual([w.rows, w.cols, w.start], [3, 5, [2, 0]]);
  assert.deepEqual(key(w.terminals.map((t) => t.at)), ['0,4', '1,3']);
  assert.equal(await page.locator('.pg-ed-grid .pg-ed-cell').count(), 15);
  // 101 columns is refused by the field, and nothing changes.
  const cols = page.getByLabel('Columns', { exact: true });
  await cols.fill('101');
  await cols.press('Enter');
  assert.match(await page.locator('.pg-ed-problem').textContent(), /from 1 to 100/);
  assert.equal((await runWorld(page)).world.cols, 5);
  await button(page, 'Undo edit').click();
  await waitFor(async () => (await runWorld(page)).world.rows === 5, 'Undo: 5 x 5 again');
  assert.deepEqual((await runWorld(page)).world, before.world);
});

test('an empty gamma, or one a number field cannot read, is refused in words; the world stays as it was (issue 28 item 8)', async () => {
  const page = await editing();
  const before = await runWorld(page);
  const gamma = page.getByLabel('Gamma', { exact: true });
  const note = page.locator('.pg-ed-note');
  for (const [typed, said] of [
    ['', 'Gamma is empty; it takes a number, and the world stays as it was'],
    ['1e400', 'Gamma is not a finite number; it takes a number, and the world stays as it was'],
  ]) {
    // From the world's own gamma, so the field's value changes (a change event).
    await gamma.fill(String(before.world.gamma));
    await gamma.press('Enter');
    await gamma.fill(typed);
    await gamma.press('Enter');
    await waitFor(async () => (await note.isVisible()) && (await note.textContent()) === said, `the note for "${typed}": ${said}`);
    assert.doesNotMatch(await note.textContent(), /null/);
    const now = await runWorld(page);
    assert.deepEqual(now.world, before.world, 'the world is unchanged');
    assert.equal(now.generation, before.generation, 'no new run');
  }
});
