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

/**
 * Digits grouped in threes with thin spaces: '12345.5' -> '12 345.5'. By hand, not
 * `toLocaleString`: the first call of that loads the locale data, 30 ms before the first grid.
 */
function grouped(t) {
  const dot = t.indexOf('.');
  const whole = dot < 0 ? t : t.slice(0, dot);
  return whole.replace(/\B(?=(\d{3})+$)/g, '\u2009') + (dot < 0 ? '' : t.slice(dot));
}

/** A whole number with thin grouping: 12 345. */
export function count(n) {
  if (typeof n !== 'number' || !Number.isFinite(n)) return DASH;
  const r = Math.round(n);
  if (Math.abs(r) >= 1e21) return String(r);
  return (r < 0 ? '-' : '') + grouped(String(Math.abs(r)));
}

/** A setting's value for display, to 4 significant digits: 20, 2.5, 0.01, 10 000. */
export function valueText(x) {
  if (typeof x !== 'number' || !Number.isFinite(x)) return DASH;
  const r = Number(x.toPrecision(4));
  if (Math.abs(r) >= 1e21) return String(r);
  const t = grouped(decimals8(Math.abs(r)));
  return r < 0 || Object.is(r, -0) ? MINUS + t : t;
}

/**
 * `x` >= 0 in plain decimals, at most 8 of them, rounded half up from its shortest decimal
 * form (as `maximumFractionDigits: 8` does; `toFixed` would round the binary value), with
 * trailing zeros dropped: 6.585e-6 -> '0.00000659', 2.5 -> '2.5'.
 */
function decimals8(x) {
  const [mantissa, e] = x.toExponential().split('e');
  const digits = mantissa.replace('.', '');
  const exp = Number(e);
  let whole = exp >= 0 ? digits.slice(0, exp + 1).padEnd(exp + 1, '0') : '0';
  let frac = exp >= 0 ? digits.slice(exp + 1) : '0'.repeat(-exp - 1) + digits;
  if (frac.length > 8) {
    const n = (BigInt(whole + frac.slice(0, 8)) + (frac[8] >= '5' ? 1n : 0n)).toString().padStart(9, '0');
    whole = n.slice(0, -8);
    frac = n.slice(-8);
  }
  frac = frac.replace(/0+$/, '');
  return frac ? `${whole}.${frac}` : whole;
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
