// The keys that move between cells, shared by the SVG grid and the canvas grid (one tab stop
// for the whole grid; arrows move, Home and End go to the row's ends).

/** The cell a key moves cell `i` to on a rows x cols grid (clamped at the edges); null for another key. */
export function cellAfterKey(key, i, rows, cols) {
  let r = Math.floor(i / cols);
  let c = i % cols;
  if (key === 'ArrowUp') r = Math.max(0, r - 1);
  else if (key === 'ArrowDown') r = Math.min(rows - 1, r + 1);
  else if (key === 'ArrowLeft') c = Math.max(0, c - 1);
  else if (key === 'ArrowRight') c = Math.min(cols - 1, c + 1);
  else if (key === 'Home') c = 0;
  else if (key === 'End') c = cols - 1;
  else return null;
  return r * cols + c;
}
