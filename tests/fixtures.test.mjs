// The fixture corpus on the page (docs/testing.md, "The fixture corpus"): every link of
// fixtures/links.txt mounted as the page mounts its address (web/js/widget.js with the core's
// codec, all in one page), every side-by-side link opened as the page's address, every run
// description of fixtures/recipes/ through Open run and every world file of fixtures/worlds/
// through the world editor's Open world, each against the outcome fixtures/expected.json
// recorded from the release CLI (scripts/fixtures.sh): the run description it reads as, theta
// (its length and hash) and J, or the world and J*, every bit. Every fixture that differs is
// named.
//
//   bash scripts/build.sh && node --test tests/fixtures.test.mjs

import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { test } from 'node:test';

import { RECIPES, WORLDS, jsonFiles, panelCount, readExpected, readLinks, thetaHash } from './helpers/fixtures.mjs';
import { button, pageOpener, waitFor } from './helpers/page.mjs';
import { browserSuite } from './helpers/suite.mjs';

const suite = browserSuite();
const open = pageOpener(suite, { handle: true });
const expected = readExpected();
const outcomeOf = new Map(expected.links.map((e) => [e.link, e]));

/**
 * What differs between a run on the page (`{recipe?, theta, ret, error?}`) and a recorded
 * outcome, one phrase each.
 */
function differences(got, want) {
  if (!want) return ['no outcome in fixtures/expected.json (scripts/fixtures.sh records a new fixture)'];
  if (got.error) return [got.error];
  const out = [];
  if (got.notices?.length) out.push(`it does not apply whole: ${got.notices.join('; ')}`);
  if ('recipe' in got && got.recipe !== want.recipe) out.push(`reads as ${got.recipe}\n      recorded ${want.recipe}`);
  const h = thetaHash(got.theta);
  if (h.len !== want.theta.len || h.fnv1a64 !== want.theta.fnv1a64) out.push(`theta is ${h.len} numbers hashing to ${h.fnv1a64}, recorded ${JSON.stringify(want.theta)}`);
  if (!Object.is(got.ret, Number(want.return))) out.push(`J is ${got.ret}, recorded ${want.return}`);
  if (out.length && got.status) out.push(`the page says: ${got.status}`);
  return out;
}

/** One line per fixture that differs, for assert.deepEqual against []. */
const report = (name, what) => (what.length ? [`${name}:\n    ${what.join('\n    ')}`] : []);

const clip = (s) => (s.length > 100 ? `${s.slice(0, 100)}...` : s);

test('every link of links.txt, mounted as the page mounts its address, reads and replays as recorded', { timeout: 180_000 }, async () => {
  const links = readLinks();
  assert.ok(links.length >= 10, 'a corpus, not a few');
  const page = await open('/');
  const seen = await page.evaluate(async (list) => {
    const { mountSimulation } = await import('/js/widget.js');
    const { PAGE_REPLAY_CAP } = await import('/js/state.js');
    const out = [];
    for (const query of list) {
      const host = document.createElement('div');
      document.body.append(host);
      try {
        // As web/js/main.js mounts the page's own simulation from its address.
        const w = await mountSimulation(host, { query, knownKeys: ['compare'], controls: 'full' });
        const t0 = performance.now();
        while (w.replay) {
          if (w.replay.status === 'stopped') w.replays.resume();
          if (performance.now() - t0 > 30_000) throw new Error('the replay did not end within 30 s');
          await new Promise((r) => setTimeout(r, 5));
        }
        out.push({
          recipe: w.core.readLink(query, ['compare'], PAGE_REPLAY_CAP).recipe,
          notices: w.notices,
          theta: Array.from(w.model.theta()),
          ret: w.model.sim.snapshot().ret,
          status: w.status.hidden ? '' : w.status.textContent,
        });
        w.destroy();
      } catch (e) {
        out.push({ error: `mounting it threw ${e instanceof Error ? `${e.name}: ${e.message}` : e}` });
      }
      host.remove();
    }
    return out;
  }, links.map((l) => l.link));
  const wrong = links.flatMap(({ line, link }, i) => report(`fixtures/links.txt:${line} (${clip(link)})`, differences(seen[i], outcomeOf.get(link))));
  assert.deepEqual(wrong, []);
});

test("every side-by-side link, as the page's address: its own run and every panel as recorded", { timeout: 180_000 }, async () => {
  const links = readLinks().filter(({ link }) => panelCount(link) > 0);
  assert.ok(links.length >= 2);
  const wrong = [];
  for (const { line, link } of links) {
    const want = outcomeOf.get(link);
    const name = `fixtures/links.txt:${line} (${clip(link)})`;
    if (!want) {
      wrong.push(...report(name, differences(null, want)));
      continue;
    }
    const page = await open(`/?${link.replace(/^\?/, '')}`);
    const steps = want.panels.map((p) => JSON.parse(p.recipe).steps);
    // The view opens itself from the address. Wait for every panel's replay to its recorded
    // step; after 20 s, take what there is (and say what differs).
    const deadline = Date.now() + 20_000;
    const seen = await waitFor(
      async () => {
        const got = await page.evaluate(async () => {
          const w = window.pglab.widget;
          const view = await window.pglab.compare();
          const run = (x) => ({ theta: Array.from(x.model.theta()), ret: x.model.sim.snapshot().ret, clock: x.model.sim.clock(), busy: Boolean(x.replay) });
          const notice = document.querySelector('.cmp-notice');
          return {
            main: { ...run(w), recipe: w.core.readLink(location.search, ['compare'], 100_000).recipe, notices: w.notices },
            panels: (view?.panels ?? []).map((p) => run(p.widget)),
            notice: notice && !notice.hidden ? notice.textContent : '',
          };
        });
        const done = !got.main.busy && got.panels.length === steps.length && got.panels.every((p, i) => !p.busy && p.clock === steps[i]);
        return (done || Date.now() > deadline) && got;
      },
      `the side-by-side view of ${name}`,
      60_000,
    );
    wrong.push(...report(name, differences(seen.main, want)));
    if (seen.notice) wrong.push(`${name}: the side-by-side view says ${seen.notice}`);
    if (seen.panels.length !== steps.length) wrong.push(`${name}: ${seen.panels.length} panels, recorded ${steps.length}`);
    seen.panels.forEach((p, i) => {
      const what = p.clock === steps[i] ? [] : [`at step ${p.clock}, recorded ${steps[i]}`];
      wrong.push(...report(`${name}, panel ${i + 1}`, [...what, ...differences(p, want.panels[i])]));
    });
    assert.deepEqual(await open.close(page), [], name);
  }
  assert.deepEqual(wrong, []);
});

test('every run description of fixtures/recipes/, through Open run, replays as recorded', { timeout: 180_000 }, async () => {
  const files = jsonFiles(RECIPES);
  assert.deepEqual(files, Object.keys(expected.recipes).sort(), 'a recorded outcome for each file, and a file for each');
  const page = await open('/');
  const sim = page.locator('#simulation');
  const wrong = [];
  for (const file of files) {
    const generation = await page.evaluate(() => window.pglab.widget.model.generation);
    const [chooser] = await Promise.all([page.waitForEvent('filechooser'), button(sim, 'Open run').click()]);
    await chooser.setFiles(`${RECIPES}${file}`);
    // A new run replayed to its end, or the reason the file was refused.
    const seen = await waitFor(
      () =>
        page.evaluate((generation) => {
          const w = window.pglab.widget;
          const status = w.status.hidden ? '' : w.status.textContent;
          if (/that file/.test(status)) return { error: `Open run refused it: ${status}` };
          if (w.model.generation === generation || w.replay) {
            if (w.replay?.status === 'stopped') w.replays.resume();
            return null;
          }
          return { theta: Array.from(w.model.theta()), ret: w.model.sim.snapshot().ret, status };
        }, generation),
      `Open run of ${file}`,
      60_000,
    );
    wrong.push(...report(`fixtures/recipes/${file}`, differences(seen, expected.recipes[file])));
  }
  assert.deepEqual(wrong, []);
});

/**
 * A world file's text as the world editor keeps a world: its cells by role in row-major order
 * (so walls, swapped cells and terminals in that order) and its numbers through JSON (-0 is 0).
 */
function asDrawn(text) {
  const w = JSON.parse(text);
  const byCell = (a, b) => a[0] - b[0] || a[1] - b[1];
  return JSON.stringify({ ...w, terminals: [...w.terminals].sort((a, b) => byCell(a.at, b.at)), walls: [...w.walls].sort(byCell), swapped: [...w.swapped].sort(byCell) });
}

test('every world file of fixtures/worlds/ is read as the world recorded, and opens in the editor on it with the J* recorded', { timeout: 180_000 }, async () => {
  const files = jsonFiles(WORLDS);
  assert.deepEqual(files, Object.keys(expected.worlds).sort(), 'a recorded outcome for each file, and a file for each');
  const page = await open('/');
  await button(page, 'Edit world').click();
  const input = page.locator('.pg-world-file');
  /** Open world with `file` (a path or a file payload): the new run's world and J*, or why not. */
  async function openWorld(file, name) {
    const generation = await page.evaluate(() => window.pglab.widget.model.generation);
    await input.setInputFiles(file);
    return waitFor(
      () =>
        page.evaluate((generation) => {
          const w = window.pglab.widget;
          const note = document.querySelector('.pg-ed-note');
          if (note && !note.hidden) return { error: `Open world refused it: ${note.textContent}` };
          if (w.model.generation === generation || w.replay) return null;
          return { world: w.model.worldJson(), optimal: w.model.sim.snapshot().optimal };
        }, generation),
      `Open world of ${name}`,
      30_000,
    );
  }
  // A world none of the files is, opened before each, so that each opens a run of its own.
  const other = { name: 'other.json', mimeType: 'application/json', buffer: Buffer.from('{"rows":1,"cols":3,"start":[0,0],"gamma":0.5,"terminals":[{"at":[0,2],"reward":7,"name":"other"}]}') };
  const wrong = [];
  for (const file of files) {
    const want = expected.worlds[file];
    const what = [];
    // The core's reader of world files, which Open world calls first.
    const checked = await page.evaluate((text) => window.pglab.widget.core.checkWorld(text), readFileSync(`${WORLDS}${file}`, 'utf8'));
    if (!checked.ok || checked.world !== want.world) what.push(`checkWorld gives ${JSON.stringify(checked)}\n      recorded ${want.world}`);
    const before = await openWorld(other, 'other.json');
    if (before.error) what.push(before.error);
    const seen = await openWorld(`${WORLDS}${file}`, file);
    if (seen.error) what.push(seen.error);
    else if (asDrawn(seen.world) !== asDrawn(want.world)) what.push(`the run's world is ${seen.world}\n      recorded ${want.world}`);
    else if (!Object.is(seen.optimal, Number(want.optimal_return))) what.push(`J* is ${seen.optimal}, recorded ${want.optimal_return}`);
    wrong.push(...report(`fixtures/worlds/${file}`, what));
  }
  assert.deepEqual(wrong, []);
});
