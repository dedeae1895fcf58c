// Which grid draws the run: the SVG grid (grid.js: an element per cell, each a button with
// its own accessible name, "Show the step") for worlds of up to CANVAS_ABOVE cells, the
// canvas grid (canvas-grid.js) above. Measured in headless Chromium on open n x n worlds
// (tests/artifacts scratch runs, see README "Performance"): the SVG grid's frame is the
// per-cell snapshot plus an attribute pass over every cell, ~11 ms at 20 x 20 and ~45 ms at
// 40 x 40 for the snapshot alone, and opening a 100 x 100 world took ~30 s; so the 20 x 20
// maze (400 cells) keeps the SVG grid and anything larger is drawn on the canvas.
//
// The board swaps the two in place (the same spot in the stage, the same legend slot) when
// a new run's world crosses the line, and says which one the snapshot must feed: the SVG
// grid reads `view.cells`, the canvas grid `view.layout` and `view.fields`.

import { createCanvasGrid } from './canvas-grid.js';
import { createGrid } from './grid.js';

/** Worlds with more cells than this are drawn on the canvas. */
export const CANVAS_ABOVE = 400;

/** True when `layout` ({rows, cols}) is drawn on the canvas. */
export function drawsOnCanvas(layout) {
  return layout.rows * layout.cols > CANVAS_ABOVE;
}

export function createBoard({ onSelect }) {
  const svg = createGrid({ onSelect });
  let canvas = null;
  let current = svg;

  function use(next) {
    if (next === current) return;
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
    destroy() {
      canvas?.destroy();
    },
  };
}
