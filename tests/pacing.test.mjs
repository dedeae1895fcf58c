// Unit tests of the page's pacing (web/js/pacing.js), against a simulated machine: no browser.
//   - FrameBudget: full speed's stepping time a frame fits the frame (a frame whose stepping
//     plus everything else takes longer than the display's interval is late, and shows up as
//     a gap of two intervals), for machines fast and slow and displays at 60 and 120 Hz.
//   - Pacer: the cheapest cost a step has shown outlives one stalled chunk and a reset.
//
//   node --test tests/pacing.test.mjs

import assert from 'node:assert/strict';
import { describe, test } from 'node:test';

import { FRAME_MS, FrameBudget, Pacer } from '../web/js/pacing.js';

/**
 * Play `frames` frames on a display of `interval` ms where a frame's work other than stepping
 * takes `other(i)` ms: frame i is late when its stepping plus that passes the interval.
 * Returns the budgets used and how many frames were late, after the first `warmup`.
 */
function play(budget, { interval, other, frames = 3000, warmup = 600 }) {
  let dt = 0;
  let late = 0;
  const used = [];
  for (let i = 0; i < frames; i++) {
    budget.observe(dt);
    const work = budget.ms + other(i);
    const isLate = work > interval;
    dt = isLate ? 2 * interval : interval;
    if (i >= warmup) {
      used.push(budget.ms);
      if (isLate) late += 1;
    }
  }
  return { late: late / (frames - warmup), mean: used.reduce((a, b) => a + b, 0) / used.length, last: budget.ms };
}

describe('FrameBudget', () => {
  const HZ60 = 1000 / 60;

  test('a machine with 8 ms of drawing a frame: steps take most of the rest, and under 2% of frames are late', () => {
    const r = play(new FrameBudget(), { interval: HZ60, other: () => 8 });
    const room = HZ60 - 8;
    assert.ok(r.late < 0.02, `late ${(r.late * 100).toFixed(2)}% of frames`);
    assert.ok(r.mean > 0.8 * room && r.mean <= room, `mean budget ${r.mean.toFixed(2)} ms of ${room.toFixed(2)} ms of room`);
  });

  test('a fast machine grows to the stepping cap and never misses a frame', () => {
    const r = play(new FrameBudget(), { interval: HZ60, other: () => 2 });
    assert.equal(r.late, 0);
    assert.equal(r.last, FRAME_MS);
  });

  test('a 120 Hz display: the interval is learned from the gaps, and the budget fits it', () => {
    const interval = 1000 / 120;
    const r = play(new FrameBudget(), { interval, other: () => 3 });
    assert.ok(r.late < 0.02, `late ${(r.late * 100).toFixed(2)}%`);
    assert.ok(r.mean > 0.8 * (interval - 3) && r.mean <= interval - 3, `mean budget ${r.mean.toFixed(2)} ms`);
  });

  test('drawing that alone misses every frame: the interval is still a 60 Hz one, and the budget stops at its floor instead of starving the run', () => {
    const b = new FrameBudget({ min: 2.5 });
    const r = play(b, { interval: HZ60, other: () => 20 });
    assert.equal(r.last, 2.5);
    assert.equal(r.late, 1);
  });

  test('noise (one frame in 50 three times dearer) costs a little budget, not the run', () => {
    const r = play(new FrameBudget(), { interval: HZ60, other: (i) => (i % 50 === 0 ? 24 : 8) });
    assert.ok(r.mean > 0.6 * (HZ60 - 8), `mean budget ${r.mean.toFixed(2)} ms`);
  });

  test('the first frame of a play (dt 0) changes nothing', () => {
    const b = new FrameBudget({ start: 5 });
    b.observe(0);
    assert.equal(b.ms, 5);
    assert.equal(b.interval, 1000 / 60);
  });
});

describe('Pacer', () => {
  test('the cheapest cost a step has shown: one stalled chunk does not raise it, and a reset keeps it', () => {
    const p = new Pacer();
    assert.equal(p.cheapest, null);
    p.record(8, 2.0); // stalled: 0.25 ms a step
    p.record(64, 0.2); // 0.003125 ms a step
    p.record(512, 2.56); // 0.005 ms a step
    assert.equal(p.perStep, 2.56 / 512);
    assert.equal(p.cheapest, 0.2 / 64);
    p.reset();
    assert.equal(p.perStep, null);
    assert.equal(p.cheapest, 0.2 / 64);
  });

  test('a chunk that reads as no time counts one clock tick (an upper bound)', () => {
    const p = new Pacer();
    p.record(1000, 0);
    assert.equal(p.perStep, 0.1 / 1000);
    // 1 ms holds 10 000 such steps, but a chunk is at most 8 times the last (1000).
    assert.equal(p.fit(1), 8000);
  });
});
