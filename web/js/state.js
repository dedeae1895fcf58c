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

/** Most steps a link may ask the page to replay (the core accepts 1e6; the page stays quick). */
export const PAGE_REPLAY_CAP = 100_000;
/** The episode cut when a link does not name one (the core's default). */
export const DEFAULT_HORIZON = 200;

/**
 * Each field: `check(v)` says whether a value is acceptable, `url` names its query key
 * (absent: not in URLs), `parse(text)` reads it back, `write(v)` writes it (default String),
 * `expect` says in words what the URL accepts, and `omit(v)` leaves a default out of links.
 * The recipe's start settings and its change kinds use these same field names.
 */
export const SCHEMA = {
  preset: {
    url: 'preset',
    check: (v) => typeof v === 'string' && v.length > 0,
    parse: (t) => t,
    expect: 'true-gradient, compatible-critic, incompatible-critic or reinforce',
  },
  critic: {
    url: 'critic',
    check: (v) => CRITICS.some((c) => c.value === v),
    parse: (t) => t,
    expect: 'true, compatible, incompatible or sampled',
  },
  baseline: {
    url: 'baseline',
    check: (v) => typeof v === 'boolean',
    parse: (t) => (t === 'on' ? true : t === 'off' ? false : undefined),
    write: (v) => (v ? 'on' : 'off'),
    expect: 'on or off',
  },
  alpha: {
    url: 'alpha',
    check: (v) => Number.isFinite(v) && v > 0 && v <= 1e6,
    parse: (t) => (t.trim() === '' ? NaN : Number(t)),
    expect: 'a number greater than 0 and at most 1000000',
  },
  episodes: {
    url: 'k',
    check: (v) => isWhole(v, 1, 10000),
    parse: wholeText,
    expect: 'a whole number from 1 to 10000',
  },
  horizon: {
    url: 'h',
    check: (v) => isWhole(v, 1, 10000),
    parse: wholeText,
    omit: (v) => v === DEFAULT_HORIZON,
    expect: 'a whole number from 1 to 10000',
  },
  seed: {
    url: 'seed',
    check: (v) => isWhole(v, 0, Number.MAX_SAFE_INTEGER),
    parse: wholeText,
    expect: 'a whole number from 0 to 9007199254740991',
  },
  steps: {
    url: 'steps',
    check: (v) => isWhole(v, 0, 1e6),
    parse: wholeText,
    expect: 'a whole number from 0 to 1000000',
  },
  speed: { check: (v) => isWhole(v, 1, SPEEDS.length) },
  playing: { check: (v) => typeof v === 'boolean' },
  selected: {
    check: (v) => v === null || (Array.isArray(v) && v.length === 2 && v.every((x) => isWhole(x, 0, 99))),
  },
};

/** The fields of a recipe's `start` (and the kinds of its changes), in link order. */
export const START_FIELDS = ['critic', 'baseline', 'alpha', 'episodes', 'horizon', 'seed'];
/** The query key of the mid-run changes. */
export const CHANGES_KEY = 'changes';

function wholeText(t) {
  return /^\d+$/.test(t) ? Number(t) : undefined;
}

/** A fresh state. Settings that come from a preset are filled in when it loads. */
export function createState(init = {}) {
  const state = {
    preset: 'true-gradient',
    critic: 'true',
    baseline: true,
    alpha: 20,
    episodes: 1,
    horizon: DEFAULT_HORIZON,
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

// A query value keeps ':', ';', '=' and ',' readable; everything else is percent-encoded.
const enc = (t) => encodeURIComponent(t).replace(/%3A/gi, ':').replace(/%3B/gi, ';').replace(/%3D/gi, '=').replace(/%2C/gi, ',');
const written = (k, v) => (SCHEMA[k].write ? SCHEMA[k].write(v) : String(v));

/** The URL query of a state (fields with a `url` key, defaults the schema omits left out). */
export function toQuery(state) {
  const parts = [];
  for (const [k, f] of Object.entries(SCHEMA)) {
    if (!f.url || state[k] === undefined || state[k] === null || f.omit?.(state[k])) continue;
    parts.push(`${f.url}=${enc(written(k, state[k]))}`);
  }
  return parts.join('&');
}

/**
 * The permalink query of a recipe (the `recipe()` of a wasm Simulation): the starting settings
 * under the simple keys, the step count, and, only when controls were switched mid-run,
 * `changes=STEP:KEY=VALUE;...`, e.g. `changes=30:critic=compatible;50:seed=77`. Changes made
 * before the first step are folded into the starting settings (the replay is the same).
 */
export function recipeToQuery(recipe) {
  const start = { ...recipe.start };
  const later = [];
  for (const c of recipe.changes ?? []) {
    if (c.step === 0 && START_FIELDS.includes(c.kind)) start[c.kind] = c.value;
    else later.push(c);
  }
  let q = toQuery({ preset: recipe.preset ?? undefined, ...start, steps: recipe.steps });
  if (later.length) {
    q += `&${CHANGES_KEY}=${later.map((c) => `${c.step}:${SCHEMA[c.kind].url}=${enc(written(c.kind, c.value))}`).join(';')}`;
  }
  return q;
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
    else errors.push(`ignored ${f.url}=${shorten(raw)}: expected ${f.expect}`);
  }
  return { values, errors };
}

/** A value quoted in a notice, cut short if long. */
const shorten = (t) => (t.length > 40 ? `${t.slice(0, 40)}\u2026` : t);

const byUrl = Object.fromEntries(
  Object.entries(SCHEMA)
    .filter(([, f]) => f.url)
    .map(([k, f]) => [f.url, k]),
);

/**
 * A permalink query back into a recipe for `Simulation.fromRecipe`, or `recipe: null` when the
 * query names nothing of ours. Never throws: every unknown key, bad value or bad change is
 * described in `notices` (polite sentences for the page) and left out, and the field keeps
 * the preset's value. `presets` is the core's preset list, `fallback` the preset to use when
 * the link names none (or a bad one), `known` extra keys the page itself reads (e.g. controls).
 */
export function queryToRecipe(search, { presets, fallback = 'true-gradient', known = [] } = {}) {
  const q = new URLSearchParams(search);
  const notices = [];
  let ours = false;
  for (const [key, raw] of q) {
    if (key in byUrl || key === CHANGES_KEY) ours = true;
    else if (!known.includes(key)) notices.push(`ignored ${shorten(key)}=${shorten(raw)}: not a setting this page knows`);
  }
  if (!ours) return { recipe: null, notices };
  const { values, errors } = fromQuery(search);
  notices.push(...errors);

  let preset = presets.find((p) => p.name === values.preset);
  if (values.preset !== undefined && !preset) notices.push(`ignored preset=${shorten(values.preset)}: expected ${SCHEMA.preset.expect}`);
  preset ??= presets.find((p) => p.name === fallback) ?? presets[0];
  const start = {
    critic: preset.critic,
    baseline: preset.baseline,
    alpha: preset.alpha,
    episodes: preset.episodes,
    horizon: DEFAULT_HORIZON,
    seed: preset.seed,
  };
  for (const k of START_FIELDS) if (values[k] !== undefined) start[k] = values[k];

  let steps = values.steps ?? 0;
  if (steps > PAGE_REPLAY_CAP) {
    notices.push(`steps=${steps} is more than this page replays at once; it stopped at ${PAGE_REPLAY_CAP}`);
    steps = PAGE_REPLAY_CAP;
  }

  const changes = [];
  if (q.has(CHANGES_KEY)) {
    let last = 0;
    for (const item of q.get(CHANGES_KEY).split(';').filter((t) => t.trim() !== '')) {
      const m = /^(\d+):([a-z]+)=(.*)$/.exec(item.trim());
      const kind = m ? byUrl[m[2]] : undefined;
      const value = kind ? SCHEMA[kind].parse(m[3]) : undefined;
      const at = m ? Number(m[1]) : NaN;
      let why = null;
      if (!m) why = 'expected STEP:KEY=VALUE, e.g. 30:critic=compatible';
      else if (!START_FIELDS.includes(kind)) why = `${m[2]} cannot change mid-run (one of ${START_FIELDS.map((k) => SCHEMA[k].url).join(', ')})`;
      else if (value === undefined || !SCHEMA[kind].check(value)) why = `${m[2]} expects ${SCHEMA[kind].expect}`;
      else if (at < last) why = 'changes must come in step order';
      else if (at > steps) why = `it comes after the last step (${steps})`;
      if (why) {
        notices.push(`ignored the change ${shorten(item)}: ${why}`);
        continue;
      }
      last = at;
      changes.push({ step: at, kind, value });
    }
  }
  return { recipe: { preset: preset.name, start, changes, steps }, notices };
}
