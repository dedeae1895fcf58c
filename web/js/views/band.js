// The seed band on the return curve: the median of J over several seeds as a line and the
// band from the first to the third quartile (pglab_core::spread, computed in the worker),
// drawn on the curve's own scales. Kept apart from curve.js, which only gives it a layer and
// its scales. One point per pixel column, and redrawn only when the band or the scales change.

import { s } from '../dom.js';

export function createBandLayer() {
  const fill = s('path', { class: 'pg-band-iqr' });
  const median = s('path', { class: 'pg-band-median' });
  const el = s('g', { class: 'pg-band', visibility: 'hidden' }, fill, median);
  let drawn = '';

  /**
   * Draw `band` ({id, start, lower, median, upper}: arrays by clock tick, step k of the curve
   * at tick start + k) up to step `last`, on `scale` ({x(k), y(j)}); `key` names the scales.
   */
  function draw(band, scale, key, last) {
    if (!band) {
      if (drawn) {
        drawn = '';
        el.setAttribute('visibility', 'hidden');
        fill.setAttribute('d', '');
        median.setAttribute('d', '');
      }
      return;
    }
    const n = Math.min(band.median.length - band.start, last + 1);
    const k0 = `${key}|${band.id}|${n}`;
    if (k0 === drawn) return;
    drawn = k0;
    const cols = [];
    let prev = NaN;
    for (let k = 0; k < n; k++) {
      const px = Math.round(scale.x(k));
      const i = band.start + k;
      // The last point of a column wins, as on the curve.
      if (px === prev) cols[cols.length - 1] = [scale.x(k), i];
      else cols.push([scale.x(k), i]);
      prev = px;
    }
    let up = '';
    let down = '';
    let mid = '';
    cols.forEach(([x, i], c) => {
      const px = x.toFixed(1);
      up += `${c ? 'L' : 'M'}${px} ${scale.y(band.upper[i]).toFixed(1)}`;
      mid += `${c ? 'L' : 'M'}${px} ${scale.y(band.median[i]).toFixed(1)}`;
    });
    for (let c = cols.length - 1; c >= 0; c--) {
      const [x, i] = cols[c];
      down += `L${x.toFixed(1)} ${scale.y(band.lower[i]).toFixed(1)}`;
    }
    fill.setAttribute('d', cols.length ? `${up}${down}Z` : '');
    median.setAttribute('d', mid);
    el.setAttribute('visibility', 'visible');
    el.setAttribute('data-seeds', String(band.seeds));
    el.setAttribute('data-steps', String(n - 1));
  }
  return { el, draw };
}
