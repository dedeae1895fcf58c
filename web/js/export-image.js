// A PNG of SVGs (and canvases) as they are drawn on the page, at 2x: each SVG is cloned with its computed
// styles written into the clone as presentation attributes (an image has no access to the
// page's stylesheet), loaded as a data: image (the pages' CSP allows img-src data:), and drawn
// on a canvas with a caption. Nothing of the page changes; the clones never enter the DOM.

/** Properties an SVG of ours is styled with, copied from the computed style. */
const PROPS = [
  'fill',
  'fill-opacity',
  'stroke',
  'stroke-width',
  'stroke-opacity',
  'stroke-dasharray',
  'stroke-linecap',
  'stroke-linejoin',
  'opacity',
  'visibility',
  'font-family',
  'font-size',
  'font-weight',
  'font-style',
  'text-anchor',
  'dominant-baseline',
  'stop-color',
  'stop-opacity',
  'paint-order',
];

/** A standalone copy of `svg` (text) with its look written in, sized as drawn. */
export function standaloneSvg(svg) {
  const box = svg.getBoundingClientRect();
  const copy = svg.cloneNode(true);
  const from = [svg, ...svg.querySelectorAll('*')];
  const to = [copy, ...copy.querySelectorAll('*')];
  from.forEach((el, i) => {
    const cs = getComputedStyle(el);
    const out = to[i];
    if (cs.display === 'none') {
      out.setAttribute('display', 'none');
      return;
    }
    for (const p of PROPS) {
      const v = cs.getPropertyValue(p);
      if (v) out.setAttribute(p, v);
    }
    out.removeAttribute('class');
    out.removeAttribute('style');
    // The page's own timing name (views/grid.js) means nothing in a file.
    out.removeAttribute('elementtiming');
  });
  copy.setAttribute('xmlns', 'http://www.w3.org/2000/svg');
  copy.setAttribute('width', String(Math.round(box.width)));
  copy.setAttribute('height', String(Math.round(box.height)));
  return { text: new XMLSerializer().serializeToString(copy), width: box.width, height: box.height };
}

/** A canvas as an image source, sized as drawn. */
function canvasBox(canvas) {
  const box = canvas.getBoundingClientRect();
  return { img: canvas, width: box.width, height: box.height };
}

function load(text) {
  return new Promise((resolve, reject) => {
    const img = new Image();
    img.onload = () => resolve(img);
    img.onerror = () => reject(new Error('the drawing could not be turned into an image'));
    img.src = `data:image/svg+xml;charset=utf-8,${encodeURIComponent(text)}`;
  });
}

/**
 * A PNG (Blob) of `columns`: an array of columns, each an array of SVGs stacked top to
 * bottom, the columns side by side; `caption` above them, and `legend` rows under the caption
 * (`[{text, color}]`: a swatch in `color`, then the text); `scale` pixels per CSS pixel.
 */
export async function imageOf(columns, { caption = '', legend = [], scale = 2, background = '#fff', ink = '#000', font = 'sans-serif' } = {}) {
  const pad = 16;
  const gap = 16;
  const row = 20;
  const head = (caption ? 28 : 0) + legend.length * row + (legend.length ? 6 : 0);
  const laid = [];
  let x = pad;
  let height = 0;
  for (const col of columns) {
    let y = pad + head;
    let w = 0;
    for (const svg of col) {
      // A canvas (the large worlds' grid) is drawn as it is, at the size it is shown.
      const s = svg instanceof HTMLCanvasElement ? canvasBox(svg) : standaloneSvg(svg);
      laid.push({ ...s, x, y, img: s.img ?? (await load(s.text)) });
      y += s.height + 8;
      w = Math.max(w, s.width);
    }
    height = Math.max(height, y - 8 + pad);
    x += w + gap;
  }
  // Wide enough for the caption and the legend's longest row too.
  const measure = document.createElement('canvas').getContext('2d');
  let text = 0;
  if (measure) {
    measure.font = `600 14px ${font}`;
    text = caption ? measure.measureText(caption).width : 0;
    measure.font = `13px ${font}`;
    for (const r of legend) text = Math.max(text, 26 + measure.measureText(r.text).width);
  }
  const width = Math.ceil(Math.max(x - gap + pad, text + 2 * pad));
  const canvas = document.createElement('canvas');
  canvas.width = Math.round(width * scale);
  canvas.height = Math.round(height * scale);
  const g = canvas.getContext('2d');
  if (!g) throw new Error('this browser gives no canvas to draw the image on');
  g.scale(scale, scale);
  g.fillStyle = background;
  g.fillRect(0, 0, width, height);
  if (caption) {
    g.fillStyle = ink;
    g.font = `600 14px ${font}`;
    g.fillText(caption, pad, pad + 14);
  }
  legend.forEach((r, i) => {
    const y = pad + (caption ? 28 : 0) + i * row;
    g.fillStyle = r.color || ink;
    g.fillRect(pad, y + 6, 18, 5);
    g.fillStyle = ink;
    g.font = `13px ${font}`;
    g.fillText(r.text, pad + 26, y + 13);
  });
  for (const l of laid) g.drawImage(l.img, l.x, l.y, l.width, l.height);
  return new Promise((resolve, reject) => canvas.toBlob((b) => (b ? resolve(b) : reject(new Error('the image could not be encoded'))), 'image/png'));
}
