// The widget's one state object, described by a schema. The schema says how each field is
// checked and how it is written to and read from a URL (permalinks use the same table).

/** The estimators, in menu order: value for the core, label for people. */
export const CRITICS = [
  { value: 'true', label: 'True gradient (exact Q)' },
  { value: 'compatible', label: 'Compatible critic' },
  { value: 'incompatible', label: 'Incompatible critic' },
  { value: 'sampled', label: 'Sampled returns (REINFORCE)' },
];

/** Playback speeds in steps per second; the last is "as fast as a frame allows". */
export const SPEEDS = [1, 2, 4, 8, 15, 30, 60, 120, 240, Infinity];
export const DEFAULT_SPEED = 6; // 30 steps per second: the climb of true-gradient takes ~5 s

export const ALPHA_MIN = 0.5;
export const ALPHA_MAX = 100;
export const ALPHA_STEP = 0.5;
export const EPISODES_MAX = 64;

const isWhole = (x, lo, hi) => Number.isInteger(x) && x >= lo && x <= hi;

/**
 * Each field: `check(v)` says whether a value is acceptable, `url` names its query key
 * (absent: not in URLs), `parse(text)` reads it back.
 */
export const SCHEMA = {
  preset: { url: 'preset', check: (v) => typeof v === 'string' && v.length > 0, parse: (t) => t },
  critic: {
    url: 'critic',
    check: (v) => CRITICS.some((c) => c.value === v),
    parse: (t) => t,
  },
  baseline: {
    url: 'baseline',
    check: (v) => typeof v === 'boolean',
    parse: (t) => (t === 'on' ? true : t === 'off' ? false : undefined),
    write: (v) => (v ? 'on' : 'off'),
  },
  alpha: {
    url: 'alpha',
    check: (v) => Number.isFinite(v) && v > 0 && v <= 1e6,
    parse: (t) => Number(t),
  },
  episodes: { url: 'k', check: (v) => isWhole(v, 1, 10000), parse: (t) => Number(t) },
  seed: { url: 'seed', check: (v) => isWhole(v, 0, Number.MAX_SAFE_INTEGER), parse: (t) => Number(t) },
  steps: { url: 'steps', check: (v) => isWhole(v, 0, 1e6), parse: (t) => Number(t) },
  speed: { check: (v) => isWhole(v, 1, SPEEDS.length) },
  playing: { check: (v) => typeof v === 'boolean' },
  selected: {
    check: (v) => v === null || (Array.isArray(v) && v.length === 2 && v.every((x) => isWhole(x, 0, 99))),
  },
};

/** A fresh state. Settings that come from a preset are filled in when it loads. */
export function createState(init = {}) {
  const state = {
    preset: 'true-gradient',
    critic: 'true',
    baseline: true,
    alpha: 20,
    episodes: 1,
    seed: 1,
    steps: 0,
    speed: DEFAULT_SPEED,
    playing: false,
    selected: [4, 0],
  };
  for (const [k, v] of Object.entries(init)) {
    if (k in SCHEMA && v !== undefined && SCHEMA[k].check(v)) state[k] = v;
  }
  return state;
}

/** The URL query of a state (only fields with a `url` key). */
export function toQuery(state) {
  const q = new URLSearchParams();
  for (const [k, f] of Object.entries(SCHEMA)) {
    if (!f.url) continue;
    q.set(f.url, f.write ? f.write(state[k]) : String(state[k]));
  }
  return q.toString();
}

/**
 * Read a query string: `{ values, errors }`. Unknown keys are ignored; a bad value is left
 * out of `values` and described in `errors`, never thrown.
 */
export function fromQuery(search) {
  const q = new URLSearchParams(search);
  const values = {};
  const errors = [];
  for (const [k, f] of Object.entries(SCHEMA)) {
    if (!f.url || !q.has(f.url)) continue;
    const raw = q.get(f.url);
    const v = f.parse(raw);
    if (v !== undefined && f.check(v)) values[k] = v;
    else errors.push(`ignored ${f.url}=${raw}`);
  }
  return { values, errors };
}
