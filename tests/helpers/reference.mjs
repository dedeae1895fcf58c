// The native reference the browser tests compare against, and readout parsing.

import { execFileSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';

export const ROOT = fileURLToPath(new URL('../..', import.meta.url));

/** Build the native `pglab` binary the references come from. */
export function buildCli() {
  execFileSync('cargo', ['build', '--quiet', '-p', 'pglab-cli'], { cwd: ROOT, stdio: 'inherit' });
}

/** `pglab run ARGS` as parsed JSON lines. */
export function cli(...args) {
  const out = execFileSync(`${ROOT}target/debug/pglab`, ['run', ...args], { encoding: 'utf8' });
  return out.trim().split('\n').map((l) => JSON.parse(l));
}

/** A readout's text as a number (typographic minus and thin spaces undone). */
export function num(text) {
  return Number(String(text).replace(/\u2212/g, '-').replace(/[\u2009\s]/g, ''));
}

/** x to d decimals as the page prints it (no "-0.00"). */
export function fix(x, d) {
  const t = x.toFixed(d);
  return /^-0\.?0*$/.test(t) ? t.slice(1) : t;
}
