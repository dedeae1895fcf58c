// The class best of a large world (the return curve's second line), found off the page's
// thread. The core's snapshot leaves `classBest` null and names the class in
// `classBestWanted` when its search is dear (an ascent on the 100 x 100 field takes seconds);
// this module asks the worker (spread-worker.js) once per class and page, the class wanted
// last first, and draws again every widget that waits for it when it lands.

import { createSpreadJobs } from './spread-client.js';

/** key -> the snapshot's `classBest` object, or null when the search failed. */
const found = new Map();
/** key -> {recipe, redraws}: classes wanted and not found yet, the last wanted last. */
const wanted = new Map();
let jobs = null;
let searching = null;

/** Search the class wanted last, unless it is under way. */
function pump() {
  if (searching !== null) return;
  const key = [...wanted.keys()].pop();
  if (key === undefined) return;
  searching = key;
  const { recipe } = wanted.get(key);
  let job;
  try {
    jobs ??= createSpreadJobs();
    job = jobs.run({ type: 'classBest', recipe });
  } catch (e) {
    // No worker here (an embed on another origin may not start one): J* alone, drawn later,
    // not inside the render that asked.
    job = Promise.reject(e);
  }
  job.then(
    (m) => land(key, m.best ?? null),
    (e) => {
      if (!e?.cancelled) land(key, null);
    },
  );
}

function land(key, best) {
  const w = wanted.get(key);
  wanted.delete(key);
  found.set(key, best);
  if (searching === key) searching = null;
  for (const redraw of w?.redraws ?? []) redraw();
  pump();
}

/**
 * The class best to draw for `view`: the snapshot's own, the worker's once found, or null
 * while it is searched (the curve then draws J* alone). `recipe()` gives the run
 * description (read only when a search starts); `redraw()` is called when it lands.
 */
export function classBestOf(view, recipe, redraw) {
  if (view.classBest || !view.classBestWanted) return view.classBest ?? null;
  const key = view.classBestWanted;
  if (found.has(key)) return found.get(key);
  const w = wanted.get(key);
  if (w) {
    w.redraws.add(redraw);
    return null;
  }
  wanted.set(key, { recipe: recipe(), redraws: new Set([redraw]) });
  if (searching !== null) {
    // The newest class first: stop the search under way (it stays wanted, and runs next).
    searching = null;
    jobs.cancel();
  }
  pump();
  return null;
}

/** Whether the class best of `view` is being searched (for the curve's "searching" note). */
export function classBestSearching(view) {
  return !view.classBest && Boolean(view.classBestWanted) && !found.has(view.classBestWanted);
}
