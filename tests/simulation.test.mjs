// Browser tests of the simulation page (SPEC 7, issues 3 and 7): headless Debian Chromium
// through playwright-core, against dist/ served on a free 127.0.0.1 port. Expected numbers
// come from the native `pglab` command line (a second build of the core) or from closed
// forms, never from the page itself.
//
//   node --test --test-concurrency=1 tests/      (scripts/test.sh builds dist/ first)

import assert from 'node:assert/strict';
import { describe, test } from 'node:test';

import { fullPageShot, shot, SHOTS } from './helpers/browser.mjs';
import { button, clickSteps, control, pageOpener, readout, waitFor } from './helpers/page.mjs';
import { CORRIDOR, cli, fix, num, pct } from './helpers/reference.mjs';
import { ARTIFACTS, browserSuite } from './helpers/suite.mjs';

/** The presets of SPEC 6 and issues 7 and 11, in menu order, with their titles. */
const TITLES = {
  'true-gradient': 'Follow the true gradient',
  'compatible-critic': 'Swap in a compatible critic',
  'incompatible-critic': 'An incompatible critic biases it',
  reinforce: 'Sampled returns (REINFORCE)',
  'few-features': 'Few features, exact gradient',
  'natural-gradient': 'Natural gradient',
  'stochastic-optimum': 'The best policy is stochastic',
  'shrinking-steps': 'Step sizes that shrink (Theorem 3)',
  'unweighted-critic': 'Compatible features, wrong weights',
  'actor-critic': 'Actor-critic from samples',
  'actor-critic-natural': 'Natural actor-critic from samples',
  'value-methods': 'Value methods chase a deterministic policy',
};

const suite = browserSuite();
// Every page waits for a link's replay to end (hundreds of steps may replay first).
const open = pageOpener(suite, { replay: true });

async function choosePreset(page, name) {
  await control(page, 'Preset').selectOption({ label: TITLES[name] });
  await waitForStep(page, (n) => n === 0);
  assert.equal(await control(page, 'Preset').inputValue(), name);
}

const steps = (page, n) => clickSteps(page, 'Step', n);

async function waitForStep(page, ok, timeout = 15_000) {
  const t0 = Date.now();
  for (;;) {
    const k = num(await readout(page, 'Step count'));
    if (ok(k)) return k;
    if (Date.now() - t0 > timeout) throw new Error(`step count stuck at ${k}`);
    await page.waitForTimeout(25);
  }
}

/** Move a range input the way a person would (Playwright cannot `fill` a range). */
async function setRange(page, name, value) {
  await control(page, name).evaluate((el, v) => {
    el.value = String(v);
    el.dispatchEvent(new Event('input', { bubbles: true }));
    el.dispatchEvent(new Event('change', { bubbles: true }));
  }, value);
}

async function logText(page) {
  return page.getByRole('list', { name: 'Event log' }).textContent();
}

/** The inspector's column `field` (prob, adv, fw) as exact numbers from data-value. */
async function column(page, field) {
  return page
    .getByLabel('Cell inspector', { exact: true })
    .locator(`[data-field="${field}"]`)
    .evaluateAll((els) => els.map((e) => (e.dataset.value === '' ? null : Number(e.dataset.value))));
}

describe('the simulation page', () => {
  test('loads with no console error, draws the grid, and names every control', async () => {
    const page = await open();
    assert.equal(await page.locator('#simulation').count(), 1);
    assert.equal(await page.getByRole('group', { name: 'Gridworld' }).count(), 1);
    assert.equal(await page.locator('.pg-grid .pg-cell').count(), 25);
    // Four arrows on each of the 23 live cells; goal and trap carry text, not colour alone.
    assert.equal(await page.locator('.pg-grid .pg-arrow').count(), 23 * 4);
    assert.match(await page.locator('.pg-goal').textContent(), /goal \+1/);
    assert.match(await page.locator('.pg-trap').textContent(), /trap \u22121/);
    assert.equal(await page.getByRole('button', { name: 'Cell (0, 4), goal +1' }).count(), 1);
    assert.equal(await page.getByRole('button', { name: 'Cell (1, 3), trap \u22121' }).count(), 1);
    for (const name of ['Play', 'Step', 'Reset', 'Copy link']) assert.equal(await button(page, name).count(), 1, name);
    // New sample only where episodes are sampled.
    assert.equal(await button(page, 'New sample').count(), 0, 'New sample under the true gradient');
    // The rare settings wait in More settings (out of the accessibility tree until it opens).
    await button(page, 'More settings').click();
    for (const name of ['Preset', 'World', 'Policy features', 'Gradient estimate', 'Critic features', 'Step sizes']) {
      assert.equal(await page.getByRole('combobox', { name, exact: true }).count(), 1, name);
    }
    assert.equal(await page.getByRole('checkbox', { name: 'Value baseline', exact: true }).count(), 1);
    for (const name of ['Step size', 'Shrink after', 'Episodes', 'Speed']) assert.equal(await page.getByRole('slider', { name, exact: true }).count(), 1, name);
    await button(page, 'More settings').click();
    assert.equal(await page.getByLabel('Cell inspector', { exact: true }).count(), 1);
    assert.equal(await page.getByLabel('Event log', { exact: true }).count(), 1);
    assert.deepEqual(await control(page, 'Preset').locator('option:not([hidden])').allTextContents(), Object.values(TITLES));
    assert.deepEqual(await control(page, 'World').locator('option:not([hidden])').allTextContents(), [
      'Classic 5 x 5',
      'Short corridor',
      'Cliff walk 4 x 12',
      'Four rooms 11 x 11',
      'Maze 20 x 20',
      'Open field 100 x 100',
    ]);
    assert.deepEqual(await control(page, 'Policy features').locator('option').allTextContents(), [
      'Tabular',
      'Rows and columns',
      'Coordinates',
      'Aliased: every state looks the same',
    ]);
    assert.deepEqual(await control(page, 'Gradient estimate').locator('option').evaluateAll((os) => os.map((o) => o.value)), [
      'true',
      'compatible',
      'incompatible',
      'unweighted',
      'natural',
      'sampled',
      'sampled-compatible',
      'sampled-natural',
      'sarsa',
      'q-learning',
    ]);
    // The value-based learners sit apart from the policy-gradient estimators.
    assert.deepEqual(await control(page, 'Gradient estimate').locator('optgroup').evaluateAll((gs) => gs.map((g) => [g.label, g.children.length])), [
      ['Policy-gradient estimators', 8],
      ['Value-based learners (no policy gradient)', 2],
    ]);
    assert.deepEqual(await control(page, 'Step sizes').locator('option').evaluateAll((os) => os.map((o) => o.value)), ['constant', 'shrinking']);
    // Before any step: J of the uniform policy (SPEC 1), no alignment or critic error yet.
    const ref = cli('--preset', 'true-gradient', '--steps', '1');
    assert.equal(await readout(page, 'Return'), fix(ref[0].return, 4));
    assert.equal(await readout(page, 'Return'), fix(-0.0511839, 4));
    assert.equal(await readout(page, 'Alignment'), '\u2014');
    assert.equal(await readout(page, 'Critic error'), '\u2014');
    assert.equal(await readout(page, 'Step count'), '0');
    assert.match(await readout(page, 'Parameters'), /\b100 parameters/);
    assert.match(await logText(page), /Loaded \u201cFollow the true gradient\u201d/);
    // The step size slider is logarithmic over the table's 0.1 to 1000 and reads 20.
    assert.equal(await control(page, 'Step size').getAttribute('aria-valuetext'), '20');
    const mark = await page.evaluate(() => performance.getEntriesByName('pglab:first-grid').length);
    assert.equal(mark, 1);
    // The debugging handle is there only when a test asks for it.
    assert.equal(await page.evaluate(() => 'pglab' in window), false);
  });

  for (const name of Object.keys(TITLES)) {
    test(`${name}: the readouts match the native core, step by step`, async () => {
      const page = await open();
      await choosePreset(page, name);
      const ref = cli('--preset', name, '--steps', '7');
      assert.equal(await readout(page, 'Return'), fix(ref[0].return, 4), 'return before a step');
      const seen = [];
      for (let k = 1; k <= 6; k++) {
        await steps(page, 1);
        const a = await readout(page, 'Alignment');
        seen.push(a);
        // After k steps: the alignment and critic error of step k-1, the return J(theta_k).
        assert.equal(a, ref[k - 1].alignment === null ? '\u2014' : fix(ref[k - 1].alignment, 2), `alignment after ${k} steps`);
        assert.equal(await readout(page, 'Return'), fix(ref[k].return, 4), `return after ${k} steps`);
        const e = ref[k - 1].critic_error;
        assert.equal(await readout(page, 'Critic error'), e === null ? '\u2014' : pct(e), `critic error after ${k} steps`);
      }
      const critic = ref[0].critic;
      if (['true', 'compatible', 'natural'].includes(critic) && name !== 'natural-gradient') assert.ok(seen.every((a) => a === '1.00'), seen.join());
      if (critic === 'incompatible') assert.ok(seen.every((a) => num(a) < 1), seen.join());
      // At theta = 0 the policy is uniform, so the unweighted fit is the weighted one and the
      // first step is exact; after it the weights differ and so does the step.
      if (critic === 'unweighted') assert.ok(seen[0] === '1.00' && seen.slice(1).every((a) => num(a) < 1), seen.join());
      if (critic === 'sampled') assert.ok(new Set(seen).size > 2, `REINFORCE alignment should jitter: ${seen}`);
    });
  }

  test('few features: the compatible critic is far from A, yet its step is exact (Theorem 2)', async () => {
    const page = await open();
    await choosePreset(page, 'few-features');
    assert.match(await readout(page, 'Parameters'), /\b40 parameters/);
    await steps(page, 12);
    const ref = cli('--preset', 'few-features', '--steps', '12');
    assert.equal(await readout(page, 'Alignment'), '1.00');
    const err = num(await readout(page, 'Critic error')) / 100;
    assert.ok(err > 0.1, `critic error ${err}`);
    assert.equal(await readout(page, 'Critic error'), pct(ref[11].critic_error));
    // The inspector shows f_w beside A, and they differ: the critic is wrong where it matters least.
    await page.getByRole('button', { name: 'Cell (2, 2)' }).click();
    const [p, A, f] = [await column(page, 'prob'), await column(page, 'adv'), await column(page, 'fw')];
    assert.ok(f.every(Number.isFinite), `f_w ${f}`);
    assert.equal(await page.getByRole('columnheader', { name: 'f_w(s,a)' }).isVisible(), true);
    // f_w is centred under the policy, as A is: sum_a pi(a|s) f_w(s, a) = 0.
    assert.ok(Math.abs(p.reduce((s, pa, a) => s + pa * f[a], 0)) < 1e-12);
    assert.ok(Math.abs(p.reduce((s, pa, a) => s + pa * A[a], 0)) < 1e-12);
    assert.ok(Math.max(...A.map((x, a) => Math.abs(x - f[a]))) > 1e-6, `f_w ${f} equals A ${A}`);
  });

  test('actor-critic after 140 steps: a bounded critic error, and every readout inside its card', async () => {
    // The native run: the critic error of step 139 relative to the larger of |f_w| and |A| is
    // 100% (the policy has settled; A is near 0 where it acts, f_w is not), where relative to
    // |A| alone it was 8e90.
    const ref = cli('--preset', 'actor-critic', '--steps', '140');
    assert.ok(ref.every((r) => r.critic_error >= 0 && r.critic_error <= 2), 'bounded by 200%');
    const page = await open('/?preset=actor-critic&steps=140');
    assert.equal(num(await readout(page, 'Step count')), 140);
    assert.equal(await readout(page, 'Critic error'), pct(ref[139].critic_error));
    const outside = await page.evaluate(() =>
      [...document.querySelectorAll('.pg-readouts .pg-card')].flatMap((card) => {
        const box = card.getBoundingClientRect();
        return [...card.querySelectorAll('output, .pg-sub, .pg-note, .pg-k')]
          .filter((el) => {
            const r = el.getBoundingClientRect();
            const range = document.createRange();
            range.selectNodeContents(el);
            const t = range.getBoundingClientRect();
            const inside = (b) => b.width === 0 || (b.left >= box.left - 0.5 && b.right <= box.right + 0.5 && b.top >= box.top - 0.5 && b.bottom <= box.bottom + 0.5);
            return !inside(r) || !inside(t) || el.scrollWidth > el.clientWidth + 1;
          })
          .map((el) => `${el.getAttribute('aria-label') ?? el.className}: ${el.textContent}`);
      }),
    );
    assert.deepEqual(outside, []);
  });

  test('the inspector shows f_w for a critic and hides it for the true gradient', async () => {
    const page = await open();
    await choosePreset(page, 'compatible-critic');
    await steps(page, 5);
    await page.getByRole('button', { name: 'Cell (3, 1)' }).click();
    const fwHead = page.getByRole('columnheader', { name: 'f_w(s,a)' });
    assert.equal(await fwHead.isVisible(), true);
    // Tabular: the compatible features span every advantage, so the fit is A itself (the
    // special case in which Theorem 2 is an identity) and the critic error is rounding.
    const [A, f] = [await column(page, 'adv'), await column(page, 'fw')];
    assert.ok(Math.max(...A.map((x, a) => Math.abs(x - f[a]))) < 1e-9, `A ${A} f_w ${f}`);
    assert.ok(num(await readout(page, 'Critic error')) < 0.1);
    await control(page, 'Gradient estimate').selectOption('true');
    await steps(page, 1);
    assert.equal(await fwHead.isVisible(), false, 'no f_w column without a critic');
    assert.ok((await column(page, 'fw')).every((x) => x === null));
    assert.equal(await readout(page, 'Critic error'), '\u2014');
  });

  test('the corridor: a 1 x 4 strip with a reversed cell, and J climbs to the aliased optimum', async () => {
    const page = await open();
    await choosePreset(page, 'stochastic-optimum');
    const grid = page.getByRole('group', { name: 'Gridworld' });
    assert.equal(await grid.locator('.pg-cell').count(), 4);
    const box = await grid.boundingBox();
    // Four cells of 100 and one of 100, plus the row numbers' margin (22 + 4) and the column numbers' (20 + 4).
    assert.ok(Math.abs(box.width / box.height - 426 / 124) < 0.05, `the strip is ${box.width} x ${box.height}`);
    assert.deepEqual(await grid.locator('.pg-cell').evaluateAll((cs) => cs.map((c) => [Number(c.dataset.row), Number(c.dataset.col)])), [
      [0, 0],
      [0, 1],
      [0, 2],
      [0, 3],
    ]);
    assert.equal(await page.getByRole('button', { name: 'Cell (0, 0), start' }).count(), 1);
    assert.equal(await page.getByRole('button', { name: 'Cell (0, 1), moves reversed here' }).count(), 1);
    assert.equal(await page.getByRole('button', { name: 'Cell (0, 3), goal 0' }).count(), 1);
    assert.equal(await grid.locator('.pg-arrow').count(), 3 * 4);
    const legend = await page.getByRole('list', { name: 'Legend' }).textContent();
    assert.match(legend, /goal 0/);
    assert.match(legend, /moves reversed/);
    assert.match(legend, /every move pays \u22121/);
    assert.doesNotMatch(legend, /trap/);
    // J* = -3 (three steps right, were the cells told apart), but one distribution for every
    // cell can reach only the best right share 2 - sqrt 2: J = -(6 + 4 sqrt 2) = -11.657
    // (CORRIDOR.J, the closed form by hand). The return card names that line, not J*, and
    // the curve draws both, the class best labelled with how it was found.
    const classBest = CORRIDOR.J(CORRIDOR.pStar);
    assert.ok(Math.abs(classBest - -11.66) < 0.01);
    assert.equal(await page.locator('.pg-readouts .pg-sub').first().textContent(), `best for these features ${fix(classBest, 3)}`);
    const bestLabel = page.locator('.pg-best-label');
    assert.equal(await bestLabel.getAttribute('visibility'), 'visible');
    assert.ok(Math.abs(Number(await bestLabel.getAttribute('data-value')) - -11.66) < 0.01, 'the class-best line at -11.66');
    assert.ok(Math.abs(Number(await bestLabel.getAttribute('data-value')) - classBest) < 1e-9);
    assert.match(await bestLabel.textContent(), /^best for these features = \u221211\.657 \(closed form\)/);
    assert.equal(await page.locator('.pg-opt-label').textContent(), 'optimal J* = \u22123.000');
    // The line lies where the axis puts -11.657, below J*'s.
    const [yb, yo] = [await page.locator('.pg-best-line').getAttribute('y1'), await page.locator('.pg-opt-line').first().getAttribute('y1')].map(Number);
    assert.ok(yb > yo, `class best at y ${yb}, J* at y ${yo}`);
    // The uniform policy: half the moves stay put, so V2 = -2 + V1/2, V0 = V1 - 4 and
    // V1 = -1 + V1/2 + V0/4 + V2/4 give V1 = -20 and J = V0 = -24.
    assert.equal(await readout(page, 'Return'), fix(-24, 4));
    assert.equal(await readout(page, 'Return'), fix(cli('--preset', 'stochastic-optimum', '--steps', '1')[0].return, 4));
    assert.match(await readout(page, 'Parameters'), /\b4 parameters/);
    assert.ok(Math.abs(CORRIDOR.J(CORRIDOR.pStar) - CORRIDOR.jStar) < 1e-12 && CORRIDOR.J(0.5) === -12);
    // Full speed until step 3000.
    await setRange(page, 'Speed', 10);
    await button(page, 'Play').click();
    await waitForStep(page, (k) => k >= 3000, 60_000);
    await button(page, 'Pause').click();
    const k = num(await readout(page, 'Step count'));
    const J = num(await readout(page, 'Return'));
    assert.equal(await readout(page, 'Return'), fix(cli('--preset', 'stochastic-optimum', '--steps', String(k + 1))[k].return, 4));
    assert.ok(J <= CORRIDOR.jStar + 1e-4, `J ${J} above the class optimum ${CORRIDOR.jStar}`);
    assert.ok(J > CORRIDOR.jStar - 0.01, `J ${J} not within 0.01 of ${CORRIDOR.jStar}`);
    // The policy is the closed-form mix: right / (right + left) = 2 - sqrt 2, in every cell.
    await page.getByRole('button', { name: 'Cell (0, 2)' }).click();
    const p = await column(page, 'prob');
    assert.ok(Math.abs(p[1] / (p[1] + p[3]) - CORRIDOR.pStar) < 0.01, `right share ${p[1] / (p[1] + p[3])}`);
    assert.ok(p[0] + p[2] < 0.01, `up and down keep ${p[0] + p[2]}`);
  });

  test('Policy features and World start a new run with the parameters they give', async () => {
    const page = await open();
    await steps(page, 4);
    await control(page, 'Policy features').selectOption({ label: 'Rows and columns' });
    await waitForStep(page, (k) => k === 0);
    assert.match(await readout(page, 'Parameters'), /\b40 parameters/);
    assert.equal(await control(page, 'Policy features').inputValue(), 'rowcol');
    assert.equal(await control(page, 'Gradient estimate').inputValue(), 'true', 'the settings carry over');
    assert.match(await logText(page), /Loaded/);
    assert.doesNotMatch(await logText(page), /step 4/, 'the log starts over with the new run');
    assert.match(await page.locator('.pg-story').textContent(), /departs from the preset: Policy features: Rows and columns/);
    await steps(page, 3);
    const ref = cli('--preset', 'true-gradient', '--features', 'rowcol', '--steps', '4');
    assert.equal(await readout(page, 'Return'), fix(ref[3].return, 4));
    // The world: the corridor, 1 x 4, started with its recommended run (issue 22 item 3): the
    // aliased features, one feature for every cell times 4 moves = 4 parameters, not rowcol's 20.
    await control(page, 'World').selectOption({ label: 'Short corridor' });
    await waitForStep(page, (k) => k === 0);
    assert.equal(await page.locator('.pg-grid .pg-cell').count(), 4);
    assert.equal(await control(page, 'Policy features').inputValue(), 'aliased');
    assert.match(await readout(page, 'Parameters'), /\b4 parameters/);
    assert.equal(await page.getByLabel('Cell inspector', { exact: true }).locator('.pg-where').textContent(), '(0, 0) \u00b7 start');
  });

  test('knobs that do not matter are greyed with a note, and the schedule reaches the step size', async () => {
    const page = await open();
    const field = (name) => page.locator('.pg-settings .pg-field').filter({ has: page.getByLabel(name, { exact: true }) }).last();
    assert.match(await field('Critic features').getAttribute('class'), /pg-idle/);
    assert.match(await field('Critic features').textContent(), /Used only when Gradient estimate is \u201cIncompatible critic\u201d/);
    assert.match(await page.locator('[data-group]').getAttribute('class'), /pg-idle/, 'the sampling box');
    assert.match(await field('Shrink after').getAttribute('class'), /pg-idle/);
    await control(page, 'Gradient estimate').selectOption('incompatible');
    assert.doesNotMatch(await field('Critic features').getAttribute('class'), /pg-idle/);
    assert.match(await field('Critic features').textContent(), /The features the incompatible critic is fitted on/);
    // The basis reaches the core: the run is the native one with the same flags.
    await button(page, 'More settings').click();
    await control(page, 'Critic features').selectOption('tabular');
    await steps(page, 3);
    const fitted = cli('--critic', 'incompatible', '--critic-features', 'tabular', '--steps', '4');
    assert.equal(await readout(page, 'Return'), fix(fitted[3].return, 4));
    assert.equal(await readout(page, 'Critic error'), pct(fitted[2].critic_error));
    assert.notEqual(fitted[3].return, cli('--critic', 'incompatible', '--steps', '4')[3].return, 'the basis matters');
    await control(page, 'Gradient estimate').selectOption('sampled');
    assert.doesNotMatch(await page.locator('[data-group]').getAttribute('class'), /pg-idle/);
    await choosePreset(page, 'shrinking-steps');
    assert.equal(await control(page, 'Step sizes').inputValue(), 'shrinking');
    assert.doesNotMatch(await field('Shrink after').getAttribute('class'), /pg-idle/);
    assert.equal(await control(page, 'Shrink after').getAttribute('aria-valuetext'), '100');
    await steps(page, 5);
    // alpha_k = alpha / (1 + k / tau) of the last step (k = 4), as the native run reports it.
    const ref = cli('--preset', 'shrinking-steps', '--steps', '5');
    assert.ok(Math.abs(ref[4].step_size - 40 / (1 + 4 / 100)) < 1e-12);
    assert.match(await page.locator('.pg-readouts .pg-card').nth(3).locator('.pg-sub').textContent(), new RegExp(`\u03b1 ${String(Number(ref[4].step_size.toPrecision(4)))}$`));
    assert.equal(await readout(page, 'Return'), fix(cli('--preset', 'shrinking-steps', '--steps', '6')[5].return, 4));
  });

  test('true-gradient: the return rises and the favoured arrows turn clay', async () => {
    const page = await open();
    const r0 = num(await readout(page, 'Return'));
    await steps(page, 25);
    const r1 = num(await readout(page, 'Return'));
    assert.ok(r1 > r0 + 0.3, `return ${r0} -> ${r1}`);
    assert.ok((await page.locator('.pg-arrow.pg-fav').count()) >= 15);
    assert.ok((await page.locator('.pg-line').getAttribute('d')).length > 50, 'the return curve is drawn');
    // Hover to read a point of the curve.
    await page.locator('.pg-hit').scrollIntoViewIfNeeded();
    const plot = await page.locator('.pg-hit').boundingBox();
    await page.mouse.move(plot.x + plot.width * 0.3, plot.y + plot.height / 2);
    assert.match(await page.locator('.pg-tip').textContent(), /^step \d+ {2}\u00b7 {2}J = \u2212?\d\.\d{4} {2}\u00b7 {2}alignment \u2212?\d\.\d{2}$/);
    assert.equal(await page.locator('.pg-opt-label').textContent(), 'optimal J* = 0.478');
    assert.match(await page.locator('.pg-readouts .pg-sub').first().textContent(), /^\d+\.\d% of optimal J\*$/);
    // The compatible critic moves identically (Theorem 2).
    await choosePreset(page, 'compatible-critic');
    await steps(page, 25);
    assert.equal(num(await readout(page, 'Return')), r1);
  });

  test('switching the critic while playing changes the alignment and logs it', async () => {
    const page = await open();
    await choosePreset(page, 'incompatible-critic');
    await button(page, 'Play').click();
    const k0 = await waitForStep(page, (k) => k >= 3);
    assert.ok(num(await readout(page, 'Alignment')) < 0.99);
    await control(page, 'Gradient estimate').selectOption('compatible');
    assert.equal(await button(page, 'Pause').count(), 1, 'still playing after the switch');
    await waitForStep(page, (k) => k >= k0 + 4);
    await button(page, 'Pause').click();
    assert.equal(await readout(page, 'Alignment'), '1.00');
    assert.match(await logText(page), /Gradient estimate: incompatible \u2192 compatible/);
  });

  test('a clicked cell shows probabilities that sum to 1, and d and V', async () => {
    const page = await open();
    await steps(page, 10);
    await page.getByRole('button', { name: 'Cell (2, 1)' }).click();
    const inspector = page.getByLabel('Cell inspector', { exact: true });
    assert.match(await inspector.textContent(), /\(2, 1\)/);
    const values = await column(page, 'prob');
    assert.equal(values.length, 4);
    assert.ok(values.every((p) => p > 0 && p < 1), String(values));
    assert.ok(Math.abs(values.reduce((a, b) => a + b, 0) - 1) < 1e-12, String(values));
    const shown = (await inspector.locator('[data-field="prob"]').allTextContents()).map(num);
    assert.ok(Math.abs(shown.reduce((a, b) => a + b, 0) - 1) <= 0.002, String(shown));
    const adv = await column(page, 'adv');
    // The advantages average to zero under the policy: sum_a pi(a|s) A(s,a) = 0.
    assert.ok(Math.abs(values.reduce((s, p, a) => s + p * adv[a], 0)) < 1e-12);
    assert.ok(Number.isFinite(num(await inspector.locator('[data-field="d"]').textContent())));
    assert.ok(Number.isFinite(num(await inspector.locator('[data-field="v"]').textContent())));
    // The keyboard reaches the same inspector: arrow keys move, Enter selects.
    await page.getByRole('button', { name: 'Cell (2, 1)' }).focus();
    await page.keyboard.press('ArrowUp');
    await page.keyboard.press('ArrowRight');
    assert.match(await inspector.textContent(), /\(1, 2\)/);
    await page.keyboard.press('ArrowRight');
    assert.match(await inspector.textContent(), /trap \u22121/);
  });

  test('"New sample" changes a sampled run; a preset replays identically', async () => {
    const page = await open();
    const run = async () => {
      await steps(page, 8);
      return [await readout(page, 'Return'), await readout(page, 'Alignment')];
    };
    await choosePreset(page, 'reinforce');
    const first = await run();
    await button(page, 'Reset').click();
    await waitForStep(page, (k) => k === 0);
    assert.deepEqual(await run(), first, 'Reset replays the same episodes');
    await choosePreset(page, 'true-gradient');
    await choosePreset(page, 'reinforce');
    assert.deepEqual(await run(), first, 'reloading the preset replays it');
    await button(page, 'Reset').click();
    // New sample sits with the seed in More settings.
    await button(page, 'More settings').click();
    await button(page, 'New sample').click();
    assert.match(await logText(page), /New sample: seed \d+/);
    const other = await run();
    assert.notDeepEqual(other, first, 'a new sample draws other episodes');
  });

  test('Play and Pause', async () => {
    const page = await open();
    await button(page, 'Play').click();
    assert.equal(await button(page, 'Pause').count(), 1);
    await waitForStep(page, (k) => k >= 5);
    await button(page, 'Pause').click();
    assert.equal(await button(page, 'Play').count(), 1);
    const k = num(await readout(page, 'Step count'));
    await page.waitForTimeout(400);
    assert.equal(num(await readout(page, 'Step count')), k, 'no steps while paused');
    // Full speed still steps and renders (pacing only; the trajectory is the same).
    await setRange(page, 'Speed', 10);
    await button(page, 'Play').click();
    await waitForStep(page, (n) => n >= k + 200);
    await button(page, 'Pause').click();
    assert.match(await logText(page), /Reached optimal/);
  });

  test('the article\'s "Try it" buttons drive the simulation', async () => {
    const page = await open();
    const load = page.locator('button[data-tour-preset="incompatible-critic"]').first();
    assert.ok((await load.count()) > 0, 'the article is rendered into dist/ (scripts/build.sh)');
    // Step 2 of the tour (one step is shown at a time: Next reaches it) loads the preset and plays.
    await button(page, 'Next').click();
    assert.equal(await control(page, 'Preset').inputValue(), 'incompatible-critic');
    assert.equal(await button(page, 'Pause').count(), 1, 'the tour step starts playback');
    await waitForStep(page, (k) => k >= 2);
    // Step 3 runs it to step 50, switches the critic there and plays on.
    await button(page, 'Next').click();
    await waitForStep(page, (k) => k >= 53);
    // ... and pauses by itself at step 80, as its text says.
    await waitForStep(page, (k) => k === 80);
    await waitFor(async () => (await button(page, 'Play').count()) === 1, 'the tour step to pause at step 80');
    assert.equal(await control(page, 'Gradient estimate').inputValue(), 'compatible');
    assert.equal(await readout(page, 'Alignment'), '1.00');
    assert.match(await logText(page), /Gradient estimate: incompatible \u2192 compatible/);
  });

  test('bad input is refused with a message and the run keeps its last good state', async () => {
    const page = await open('/', { handle: true });
    await steps(page, 3);
    const result = await page.evaluate(async () => {
      const { model } = window.pglab.widget;
      const sim = model.sim;
      const raw = await import('/pkg/pglab_wasm.js');
      // The raw glue by its address: a module of its own (the page's is bundled into the facade).
      await raw.default({ module_or_path: '/pkg/pglab_wasm_bg.wasm' });
      const calls = {
        'step(-1)': () => sim.step(-1),
        'step(NaN)': () => sim.step(NaN),
        'step(1.5)': () => sim.step(1.5),
        'step(1e12)': () => sim.step(1e12),
        'step("3")': () => sim.step('3'),
        'set(alpha, NaN)': () => sim.set('alpha', NaN),
        'set(alpha, -1)': () => sim.set('alpha', -1),
        'set(alpha, "3")': () => sim.set('alpha', '3'),
        'set(alpha, {valueOf})': () => sim.set('alpha', { valueOf: () => 3 }),
        'set(episodes, 0)': () => sim.set('episodes', 0),
        'set(episodes, 1.5)': () => sim.set('episodes', 1.5),
        'set(critic, oracle)': () => sim.set('critic', 'oracle'),
        'set(baseline, "on")': () => sim.set('baseline', 'on'),
        'set(seed, -3)': () => sim.set('seed', -3),
        'set(seed, 2^53)': () => sim.set('seed', 2 ** 53),
        'set(gamma, 1)': () => sim.set('gamma', 1),
        'set(world, ...)': () => sim.set('world', 'corridor'),
        'selectCell(9, 0)': () => sim.selectCell(9, 0),
        'selectCell(-1, 0)': () => sim.selectCell(-1, 0),
        'snapshot(-1)': () => sim.snapshot(-1),
        'restartWith(world, mars)': () => sim.restartWith('world', 'mars'),
        'restartWith(features, pixels)': () => sim.restartWith('features', 'pixels'),
        'restartWith(gamma, 1)': () => sim.restartWith('gamma', '1'),
        'restartWith(world, broken)': () => sim.restartWith('world', '{"rows": 0}'),
        'fromRecipe(42)': () => raw.Simulation.fromRecipe(42),
        'fromRecipe(bad json)': () => raw.Simulation.fromRecipe('{"preset":'),
        'fromRecipe(colour)': () => raw.Simulation.fromRecipe('{"colour":"red"}'),
        'new Simulation(x)': () => new raw.Simulation('no-such-preset'),
        'readLink(42)': () => raw.readLink(42, [], 10),
      };
      const errors = {};
      for (const [k, f] of Object.entries(calls)) {
        try {
          f();
          errors[k] = null;
        } catch (e) {
          errors[k] = e instanceof Error ? e.message : String(e);
        }
      }
      const v = sim.snapshot();
      const numbers = [v.ret, v.optimal, v.alignment, v.gradNorm, v.stepSize, ...v.cells.flatMap((c) => [...c.probs, ...c.adv, c.v, c.d])];
      return { errors, step: v.step, settings: v.settings, finite: numbers.every(Number.isFinite) };
    });
    for (const [k, msg] of Object.entries(result.errors)) assert.ok(msg && msg.length > 10, `${k} should throw a clear error, got ${msg}`);
    assert.match(result.errors['step(-1)'], /whole number/);
    assert.match(result.errors['set(critic, oracle)'], /oracle/);
    assert.match(result.errors['set(alpha, "3")'], /alpha must be a number/);
    assert.match(result.errors['set(gamma, 1)'], /unknown setting "gamma"/);
    assert.match(result.errors['restartWith(world, mars)'], /mars/);
    assert.match(result.errors['fromRecipe(colour)'], /colour/);
    assert.equal(result.step, 3);
    assert.deepEqual(
      { critic: result.settings.critic, alpha: result.settings.alpha, episodes: result.settings.episodes, baseline: result.settings.baseline, seed: result.settings.seed },
      { critic: 'true', alpha: 20, episodes: 1, baseline: true, seed: 1 },
      'no refused value reached the run',
    );
    assert.ok(result.finite);
    // The instance still works, and the page's own controls still step it.
    await steps(page, 1);
    assert.equal(await readout(page, 'Step count'), '4');
    // A bad value through the widget shows a message and changes nothing.
    await page.evaluate(() => window.pglab.widget.dispatch({ type: 'set', name: 'alpha', value: Number.NaN }));
    assert.match(await page.locator('.pg-status').textContent(), /alpha/);
    assert.equal(await control(page, 'Step size').getAttribute('aria-valuetext'), '20');
    await page.evaluate(() => window.pglab.widget.dispatch({ type: 'set', name: 'world', value: 'mars' }));
    assert.match(await page.locator('.pg-status').textContent(), /mars/);
    assert.equal(await page.locator('.pg-grid .pg-cell').count(), 25);
    assert.equal(await readout(page, 'Step count'), '4', 'a refused world keeps the run');
    // The message (and the log) may quote the bad value; the readouts never show it.
    for (const part of ['.pg-stage', '.pg-readouts', '.pg-curve', '.pg-inspector', '.pg-settings']) {
      const text = await page.locator(part).textContent();
      assert.ok(!/NaN/.test(text), `${part}: ${text.slice(Math.max(0, text.indexOf('NaN') - 120), text.indexOf('NaN') + 30)}`);
    }
  });

  // What a visitor sees: the classic tabular run, the few-features preset and the corridor,
  // on a desktop and a phone, light and dark.
  for (const [width, height] of [
    [1280, 800],
    [390, 844],
  ]) {
    for (const scheme of ['light', 'dark']) {
      for (const [name, n, cell] of [
        ['true-gradient', 30, 'Cell (3, 1)'],
        ['few-features', 40, 'Cell (2, 2)'],
        ['stochastic-optimum', 300, 'Cell (0, 1), moves reversed here'],
      ]) {
        test(`${name} at ${width}x${height} ${scheme}: no sideways scroll, every setting inside its box`, async () => {
          const page = await open(`/?preset=${name}&steps=${n}`, { viewport: { width, height }, colorScheme: scheme, deviceScaleFactor: SHOTS ? 2 : 1 });
          await page.getByRole('button', { name: cell, exact: true }).click();
          // Nothing may stick out sideways on a phone.
          const overflow = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
          assert.ok(overflow <= 0, `the page scrolls sideways by ${overflow}px`);
          // Every setting's control fits its box (no menu cut off, no field wider than the panel).
          const clipped = await page.evaluate(() =>
            [...document.querySelectorAll('.pg-settings select, .pg-settings input')]
              .filter((el) => el.getBoundingClientRect().right > el.closest('.pg-settings').getBoundingClientRect().right + 0.5)
              .map((el) => el.id),
          );
          assert.deepEqual(clipped, []);
          if (name === 'true-gradient') await fullPageShot(page, `${ARTIFACTS}page-${width}x${height}-${scheme}.png`);
          // A 1,600 px element at 2x takes 20-30 s to capture on a busy CI machine: past the
          // default 30 s twice there (few-features, 1280 dark and 390 dark).
          await shot(page.locator('#simulation'), { path: `${ARTIFACTS}simulation-${name}-${width}x${height}-${scheme}.png`, timeout: 120_000 });
        });
      }
    }
  }
});
