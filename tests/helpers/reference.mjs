// The native reference the browser tests compare against (the `pglab` command line, a second
// build of the core), closed forms, and readout parsing.

import { execFileSync } from 'node:child_process';
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';

export const ROOT = fileURLToPath(new URL('../..', import.meta.url));
/** The release build scripts/build.sh makes for the article's figures: no second build of the core. */
export const PGLAB = `${ROOT}target/release/pglab`;

/** Build the native `pglab` binary the references come from (a no-op after scripts/build.sh). */
export function buildCli() {
  execFileSync('cargo', ['build', '--quiet', '--release', '-p', 'pglab-cli'], { cwd: ROOT, stdio: 'inherit' });
}

/** `pglab ARGS` as parsed JSON lines (stderr, e.g. a link's warnings, is kept out of the way). */
function pglab(args) {
  const out = execFileSync(PGLAB, args, { encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'], maxBuffer: 1 << 28 });
  return out.trim().split('\n').filter(Boolean).map((l) => JSON.parse(l));
}

/** `pglab run ARGS` as parsed JSON lines: line k is the state before step k. */
export function cli(...args) {
  return pglab(['run', ...args]);
}

/** theta as one flat array of K (the trace writes tabular theta as rows*cols arrays of 4). */
export const flat = (theta) => theta.flat();

/**
 * The state a permalink query ends in, natively: `pglab run --link QUERY --steps 1 --trace`
 * replays the link and prints one more line, whose theta is the state the replay reached.
 */
export function cliLink(query) {
  const lines = cli('--link', query, '--steps', '1', '--trace');
  const last = lines[lines.length - 1];
  return { theta: flat(last.theta), ret: last.return, lines };
}

/** The state panel `n` (1-based) of a side-by-side link reaches, natively: `pglab run --link QUERY --panel N`. */
export function cliPanel(query, n) {
  const lines = cli('--link', query, '--panel', String(n), '--steps', '1', '--trace');
  const last = lines[lines.length - 1];
  return { theta: flat(last.theta), ret: last.return, lines };
}

/** The same for a run description (JSON text), through `--recipe FILE`. */
export function cliRecipe(json) {
  const dir = mkdtempSync(join(tmpdir(), 'pglab-recipe-'));
  const file = join(dir, 'run.json');
  writeFileSync(file, json);
  const lines = cli('--recipe', file, '--steps', '1', '--trace');
  const last = lines[lines.length - 1];
  return { theta: flat(last.theta), ret: last.return, lines };
}

/**
 * The paths "Show an episode" draws for the run a permalink query describes, natively:
 * `pglab episode --link QUERY --from K --count N`, one object per path.
 */
export function cliEpisodes(query, from = 0, count = 1) {
  return pglab(['episode', '--link', query, '--from', String(from), '--count', String(count)]);
}

/** `pglab world ARGS` as one parsed object. */
export function cliWorld(...args) {
  return pglab(['world', ...args])[0];
}

/** Indices where two arrays of numbers differ in any bit (Object.is), or a length mismatch. */
export function bitDiff(a, b) {
  if (a.length !== b.length) return [`lengths ${a.length} and ${b.length}`];
  return a.map((x, i) => (Object.is(x, b[i]) ? -1 : i)).filter((i) => i >= 0);
}

/** A readout's text as a number (typographic minus, thin spaces and a trailing % undone). */
export function num(text) {
  return Number(String(text).replace(/\u2212/g, '-').replace(/[\u2009\s%]/g, ''));
}

/** x to d decimals as the page prints it (no "-0.00"), with the typographic minus. */
export function fix(x, d) {
  const t = x.toFixed(d);
  if (/^-0\.?0*$/.test(t)) return t.slice(1);
  return t.replace('-', '\u2212');
}

/** A fraction as the page's critic-error readout prints it: 78%, 3.4%. */
export function pct(x) {
  const p = 100 * x;
  return p >= 9.95 ? `${Math.round(p)}%` : `${p.toFixed(1)}%`;
}

/**
 * The short corridor (SPEC 1b) under aliased features, in closed form. With p the share of
 * "right" among the moves that go anywhere (up and down only stay put and cost a step), the
 * values satisfy V0 = -1 + p V1 + (1-p) V0, V1 = -1 + p V0 + (1-p) V2 (cell 1 is reversed),
 * V2 = -1 + (1-p) V1, so J(p) = V0 = -2 (2 - p) / (p (1 - p)); it is largest at
 * p* = 2 - sqrt 2, where J = -(6 + 4 sqrt 2) = -11.657. Up and down only lower J, so this is
 * the supremum of the aliased class, approached as their probability goes to 0.
 */
export const CORRIDOR = {
  J: (p) => (-2 * (2 - p)) / (p * (1 - p)),
  pStar: 2 - Math.SQRT2,
  jStar: -(6 + 4 * Math.SQRT2),
};
