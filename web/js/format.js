// Number formatting for readouts. Never prints NaN: a non-finite value shows as a dash.

const MINUS = '\u2212';

/** `x` with `digits` decimals and a typographic minus; a dash when not finite. */
export function fixed(x, digits) {
  if (typeof x !== 'number' || !Number.isFinite(x)) return '\u2014';
  const t = x.toFixed(digits);
  // -0.00 reads as 0.00.
  if (/^-0\.?0*$/.test(t)) return t.slice(1);
  return t.startsWith('-') ? MINUS + t.slice(1) : t;
}

/** A signed number: +0.012 / −0.034. */
export function signed(x, digits) {
  const t = fixed(x, digits);
  if (t === '\u2014' || t.startsWith(MINUS) || /^0\.?0*$/.test(t)) return t;
  return `+${t}`;
}

/** A whole number with thin grouping: 12 345. */
export function count(n) {
  if (typeof n !== 'number' || !Number.isFinite(n)) return '\u2014';
  return Math.round(n).toLocaleString('en-US').replace(/,/g, '\u2009');
}

/** A step size for display: 20, 2.5, 0.5. */
export function alphaText(a) {
  if (!Number.isFinite(a)) return '\u2014';
  return String(Math.round(a * 1000) / 1000);
}
