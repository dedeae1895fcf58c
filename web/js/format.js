// Number formatting for readouts. Never prints NaN: a non-finite value shows as a dash.

const MINUS = '\u2212';
const DASH = '\u2014';

/** `x` with `digits` decimals and a typographic minus; a dash when not finite. */
export function fixed(x, digits) {
  if (typeof x !== 'number' || !Number.isFinite(x)) return DASH;
  const t = x.toFixed(digits);
  // -0.00 reads as 0.00.
  if (/^-0\.?0*$/.test(t)) return t.slice(1);
  return t.startsWith('-') ? MINUS + t.slice(1) : t;
}

/** A signed number: +0.012 / −0.034. */
export function signed(x, digits) {
  const t = fixed(x, digits);
  if (t === DASH || t.startsWith(MINUS) || /^0\.?0*$/.test(t)) return t;
  return `+${t}`;
}

/** A whole number with thin grouping: 12 345. */
export function count(n) {
  if (typeof n !== 'number' || !Number.isFinite(n)) return DASH;
  return Math.round(n).toLocaleString('en-US').replace(/,/g, '\u2009');
}

/** A setting's value for display, to 4 significant digits: 20, 2.5, 0.01, 10 000. */
export function valueText(x) {
  if (typeof x !== 'number' || !Number.isFinite(x)) return DASH;
  const r = Number(x.toPrecision(4));
  const t = r.toLocaleString('en-US', { maximumFractionDigits: 8 }).replace(/,/g, '\u2009');
  return t.startsWith('-') ? MINUS + t.slice(1) : t;
}

/** A reward with its sign: +1, −1, 0, +2.5. */
export function rewardText(r) {
  const t = valueText(r);
  return typeof r === 'number' && r > 0 ? `+${t}` : t;
}

/** A fraction as a percentage: 78%, 3.4%, 0.0%; a dash when absent. */
export function percent(x) {
  if (typeof x !== 'number' || !Number.isFinite(x)) return DASH;
  const p = 100 * x;
  return p >= 9.95 ? `${Math.round(p)}%` : `${p.toFixed(1)}%`;
}

/** A terminal cell's name with its reward, as the grid writes it: "goal +1", "goal 0". */
export function terminalText(cell) {
  return `${cell.name ?? 'end'} ${rewardText(cell.reward ?? 0)}`;
}

/** A length of time for a sentence: 0.4 s, 12 s, 3 min, 2 h, 5 days (a no-break space before the unit). */
export function duration(ms) {
  if (typeof ms !== 'number' || !Number.isFinite(ms) || ms < 0) return DASH;
  const s = ms / 1000;
  if (s < 1) return `${s.toFixed(1)}\u00a0s`;
  if (s < 90) return `${Math.round(s)}\u00a0s`;
  if (s < 90 * 60) return `${Math.round(s / 60)}\u00a0min`;
  if (s < 48 * 3600) return `${Math.round(s / 3600)}\u00a0h`;
  return `${count(s / 86400)}\u00a0days`;
}

/** The cost of one step for a sentence: 4 µs, 0.3 ms, 114 ms, 2.1 s. */
export function stepCost(ms) {
  if (typeof ms !== 'number' || !Number.isFinite(ms) || ms < 0) return DASH;
  if (ms < 0.1) return `${Math.max(1, Math.round(ms * 1000))}\u00a0\u00b5s`;
  if (ms < 10) return `${ms.toPrecision(2)}\u00a0ms`;
  if (ms < 1000) return `${Math.round(ms)}\u00a0ms`;
  return `${(ms / 1000).toPrecision(2)}\u00a0s`;
}
