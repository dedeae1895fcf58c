// Which grid draws the run: the SVG grid (grid.js: an element per cell, each a button with
// its own accessible name, "Show the step") for worlds of up to CANVAS_ABOVE cells, the
// canvas grid (canvas-grid.js) above. Measured in headless Chromium on open n x n worlds
// (tests/artifacts scratch runs, see docs/performance.md): the SVG grid's frame is the
// per-cell snapshot plus an attribute pass over every cell, ~11 ms at 20 x 20 and ~45 ms at
// 40 x 40 for the snapshot alone, and opening a 100 x 100 world took ~30 s; so the 20 x 20
// maze (400 cells) keeps the SVG grid and anything larger is drawn on the canvas.
//
// The board swaps the two in place (the same spot in the stage, the same legend slot) when
// a new run's world crosses the line, and says which one the snapshot must feed: the SVG
// grid reads `view.cells`, the canvas grid `view.layout` and `view.fields`.
//
// "Show an episode" (episode.js) is the board's too: the walk is drawn by whichever grid
// shows the run, and goes when a new run (a new handle) starts or the grid is swapped.
// With `onEpisode`, `episode.el` is its button and caption for the stage.

import { createCanvasGrid } from './canvas-grid.js';
import { createEpisodeControl, createEpisodeWalk } from './episode.js';
import { createGrid } from './grid.js';

/** Worlds with more cells than this are drawn on the canvas. */
export const CANVAS_ABOVE = 400;

/** True when `layout` ({rows, cols}) is drawn on the canvas. */
export function drawsOnCanvas(layout) {
  return layout.rows * layout.cols > CANVAS_ABOVE;
}

export function createBoard({ onSelect, onEpisode = null }) {
  const svg = createGrid({ onSelect });
  let canvas = null;
  let current = svg;
  const walk = createEpisodeWalk((state) => current.drawEpisode(state));
  const episode = onEpisode ? createEpisodeControl({ onShow: onEpisode, onHide: () => hideEpisode() }) : null;

  function hideEpisode() {
    walk.clear();
    episode?.hide();
  }

  function use(next) {
    if (next === current) return;
    hideEpisode();
    current.el.replaceWith(next.el);
    current.legend.replaceWith(next.legend);
    current = next;
  }

  return {
    /** The grid's element and legend as first mounted (the board swaps them in place later). */
    el: svg.el,
    legend: svg.legend,
    /** What the snapshot must carry for `layout`: `{cells, fields}` (model.js's `view`). */
    wants(layout) {
      const big = drawsOnCanvas(layout);
      return { cells: !big, fields: big };
    },
    update(view) {
      if (view.eventsRestart) hideEpisode();
      if (drawsOnCanvas(view.layout)) {
        canvas ??= createCanvasGrid({ onSelect });
        use(canvas);
      } else use(svg);
      current.update(view);
    },
    /** The drawing for the image export: the SVG element or the canvas. */
    get image() {
      return current === svg ? svg.el : current.canvas;
    },
    get onCanvas() {
      return current !== svg;
    },
    get canvasGrid() {
      return canvas;
    },
    /** The button and caption of "Show an episode" (null without `onEpisode`). */
    episode: episode ? { el: episode.el, button: episode.button } : null,
    /** Walk episode `ep` (the core's, from the policy at step `step`) on the grid shown. */
    showEpisode(ep, step) {
      walk.start(ep);
      episode?.show(ep, step);
    },
    hideEpisode,
    destroy() {
      walk.clear();
      canvas?.destroy();
    },
  };
}
