// What the widget hands out and takes in: the permalink (the core's link codec; too long a
// link is offered as a file instead), Copy link, the downloads (the run file, every step as
// CSV, a picture of the grid and the curves) and Open run (a run file, through the budgeted
// replay). Each function takes the widget.

import { h } from '../dom.js';
import { embedCode as codeFor } from '../embed-code.js';
import { imageOf } from '../export-image.js';
import { count } from '../format.js';

/** A link longer than this, or with more recorded changes, is offered as a file instead. */
export const MAX_LINK_CHARS = 8000;
export const MAX_LINK_CHANGES = 1000;
/** The largest run file "Open run" reads (the core reads at most 4 MiB of text). */
const MAX_RUN_FILE_BYTES = 4 << 20;

/** The full permalink of the current run. */
export function permalink(w) {
  const base = new URL(w.linkBase ?? location.href, location.href);
  base.search = '';
  base.hash = '';
  const extra = w.linkExtra?.() ?? '';
  return `${base.href}?${w.query()}${extra ? `&${extra}` : ''}`;
}

/**
 * Whether this run's link can be shared: `{ok: true, query}`, or `{ok: false, length,
 * changes}` when it is longer than MAX_LINK_CHARS or records more than MAX_LINK_CHANGES
 * changes. A run's link only grows, so once too long it is not built again for this run.
 */
export function linkState(w) {
  if (w.tooLong?.generation === w.model.generation) return w.tooLong;
  const query = w.query();
  let changes = 0;
  if (query.length <= MAX_LINK_CHARS) {
    try {
      changes = JSON.parse(w.model.recipe() ?? '{}').changes?.length ?? 0;
    } catch {
      changes = 0;
    }
    if (changes <= MAX_LINK_CHANGES) return { ok: true, query };
  }
  w.tooLong = { ok: false, generation: w.model.generation, length: query.length, changes, step: w.model.sim?.clock() ?? 0 };
  return w.tooLong;
}

/** Say that the link is too long (`where`: 'copy' or 'address') and offer the file. */
export function linkTooLong(w, state, where) {
  const size = state.length > MAX_LINK_CHARS ? `${count(state.length)} characters` : `${count(state.changes)} changes`;
  const text =
    where === 'address'
      ? `The address bar stopped following this run: its link is too long (${size}). Download run saves all of it.`
      : `This run is too long for a link (${size}). Download run saves it as a file.`;
  w.shareNote(text);
  w.controls.offerDownload();
}

/** Hand `blob` to the browser as a download named after the run. */
export function save(w, blob, ext, name = `pglab-${w.preset ?? 'run'}-step-${w.model.sim?.clock() ?? 0}.${ext}`) {
  const url = URL.createObjectURL(blob);
  const a = h('a', { href: url, download: name, hidden: true });
  w.root.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 60_000);
}

/** Save the run description as a .json file (`pglab run --recipe FILE` replays it). */
export function downloadRun(w) {
  const json = w.model.recipe();
  if (!json) return;
  save(w, new Blob([json], { type: 'application/json' }), 'json');
}

/**
 * Save every step as CSV: the core replays the run's description (the running run keeps
 * only a decimated curve), so the rows are the steps taken, bit for bit, as `pglab run
 * --recipe FILE --csv` writes them. Past 100,000 steps the core refuses, and says so.
 */
export function downloadCsv(w) {
  const out = w.model.csv();
  if (out.error) return w.fail(`Download CSV: ${out.error}`);
  save(w, new Blob([out.csv], { type: 'text/csv' }), 'csv');
}

/** Save a PNG of the grid, the return curve and the alignment strip, at 2x. */
export async function downloadImage(w) {
  const view = w.lastView;
  if (!view) return;
  const cs = getComputedStyle(w.root);
  const title = view.preset ? w.core.preset(view.preset)?.title : 'A run of its own';
  const caption = `pglab \u00b7 ${title} \u00b7 ${w.core.choiceLabel('critic', view.lastCritic)} \u00b7 step ${count(view.step)} \u00b7 J = ${view.ret.toFixed(4)}`;
  try {
    const png = await imageOf([[w.grid.image], w.curve.svgs()], {
      caption,
      background: cs.getPropertyValue('--panel').trim() || '#fff',
      ink: cs.getPropertyValue('--ink').trim() || '#000',
      font: cs.getPropertyValue('--sans').trim() || 'sans-serif',
    });
    if (!w.destroyed) save(w, png, 'png');
  } catch (e) {
    w.fail(`Download image: ${e instanceof Error ? e.message : e}`);
  }
}

/** Open a run file (a File or Blob of the core's JSON) through the budgeted replay. */
export async function openRun(w, file) {
  if (!(file instanceof Blob)) return w.fail('Open run takes a file');
  if (file.size > MAX_RUN_FILE_BYTES) {
    w.fail(`that file is ${count(file.size)} bytes; a run file is at most ${count(MAX_RUN_FILE_BYTES)}`);
    return w.render();
  }
  let text;
  try {
    text = await file.text();
  } catch (e) {
    return w.fail(`that file could not be read: ${e instanceof Error ? e.message : e}`);
  }
  if (w.destroyed) return;
  w.replays.end();
  if (w.state.playing) w.apply({ type: 'pause' });
  const err = w.beginReplay(text, { source: 'the run file' });
  if (err) w.fail(`that file is not a run pglab can replay: ${err}`);
  else w.clearStatus();
  w.render();
  w.notify();
}

/**
 * "Copy embed code": the element and the iframe that rebuild the run as it is, from this
 * page's site (`{element, iframe}`), or `{error}` when its link is too long to embed.
 */
export function embedCode(w) {
  const state = linkState(w);
  if (!state.ok) return { error: 'This run is too long for a link, so it cannot be embedded; Download run saves it as a file.' };
  const site = new URL('./', new URL(w.linkBase ?? location.href, location.href)).href;
  return codeFor({ site, query: state.query });
}

/** Put the permalink on the clipboard (or, failing that, show where to find it). */
export async function copyLink(w) {
  const state = linkState(w);
  if (!state.ok) {
    linkTooLong(w, state, 'copy');
    w.notify({ copied: null });
    return;
  }
  const link = permalink(w);
  w.shareNote('', link);
  try {
    if (!navigator.clipboard?.writeText) throw new Error('no clipboard');
    await navigator.clipboard.writeText(link);
    w.shareNote('Link copied', link);
  } catch {
    w.shareNote('Copying was blocked; the address bar holds the link', link);
  }
  w.notify({ copied: link });
}
