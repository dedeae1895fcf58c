// The page's dear work, off its thread: a module worker with its own instance of the core
// (the one place besides model.js that loads pkg/, since a worker cannot share the page's).
// It draws REINFORCE estimates at one theta (the binding's `Spread`, with and without the
// value baseline) or replays a run over several seeds (`Seeds`), a chunk at a time, posting
// progress between chunks, or finds the class best of a large world (`classBestFor`, one
// call of seconds). It never waits: the page cancels by terminating it.
//
// Messages in:  {id, type: 'sample', recipe, theta (Float64Array), samples}
//               {id, type: 'seeds', recipe, count}
//               {id, type: 'classBest', recipe}
// Messages out: {id, type: 'progress', done, of}
//               {id, type: 'sampled', arms: [{baseline, alignments, summary}], options}
//               {id, type: 'band', band, count}
//               {id, type: 'classBest', key, best}
//               {id, type: 'error', message}

import init, { Spread, Seeds, classBestFor } from '../pkg/pglab_wasm.js';

const ready = init({ module_or_path: new URL('../pkg/pglab_wasm_bg.wasm', import.meta.url) });
/** Progress is posted at most this often (ms). */
const PROGRESS_EVERY = 40;
/** A chunk aims at this long (ms) before its size is measured again. */
const CHUNK_MS = 20;

const message = (e) => (e instanceof Error ? e.message : String(e));

function sample({ id, recipe, theta, samples }) {
  const arms = [new Spread(recipe, theta, true), new Spread(recipe, theta, false)];
  try {
    const of = 2 * samples;
    let chunk = 1;
    let posted = performance.now();
    const have = [0, 0];
    while (have[0] < samples || have[1] < samples) {
      const t0 = performance.now();
      for (let a = 0; a < 2; a++) have[a] = arms[a].sample(Math.min(chunk, samples - have[a]));
      const dt = performance.now() - t0;
      // Grow or shrink the chunk toward CHUNK_MS of work.
      chunk = Math.max(1, Math.min(1000, Math.round(dt > 0 ? (chunk * CHUNK_MS) / dt : chunk * 2)));
      const now = performance.now();
      if (now - posted >= PROGRESS_EVERY) {
        posted = now;
        postMessage({ id, type: 'progress', done: have[0] + have[1], of });
      }
    }
    const out = arms.map((s, a) => ({ baseline: a === 0, alignments: s.alignments(), summary: s.summary() }));
    const options = arms[0].options();
    postMessage({ id, type: 'sampled', arms: out, options }, out.map((o) => o.alignments.buffer));
  } finally {
    for (const s of arms) s.free();
  }
}

function seeds({ id, recipe, count }) {
  const runs = new Seeds(recipe, count);
  try {
    const of = runs.total();
    let chunk = 1;
    let left = of;
    let posted = performance.now();
    while (left > 0) {
      const t0 = performance.now();
      left = runs.advance(chunk);
      const dt = performance.now() - t0;
      chunk = Math.max(1, Math.min(100000, Math.round(dt > 0 ? (chunk * CHUNK_MS) / dt : chunk * 2)));
      const now = performance.now();
      if (now - posted >= PROGRESS_EVERY) {
        posted = now;
        postMessage({ id, type: 'progress', done: of - left, of });
      }
    }
    const band = runs.band();
    postMessage({ id, type: 'band', band, count }, [band.buffer]);
  } finally {
    runs.free();
  }
}

self.onmessage = async (e) => {
  const job = e.data;
  try {
    await ready;
    if (job.type === 'sample') sample(job);
    else if (job.type === 'seeds') seeds(job);
    else if (job.type === 'classBest') postMessage({ id: job.id, type: 'classBest', ...classBestFor(job.recipe) });
    else throw new Error(`unknown job ${job.type}`);
  } catch (err) {
    postMessage({ id: job.id, type: 'error', message: message(err) });
  }
};
