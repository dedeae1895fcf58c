// The shared frame of the browser test files: before all tests, build the native reference,
// serve dist/ on a free port and launch Chromium; after them, close both.

import assert from 'node:assert/strict';
import { existsSync, mkdirSync } from 'node:fs';
import { after, before } from 'node:test';
import { fileURLToPath } from 'node:url';

import { launch } from './browser.mjs';
import { buildCli } from './reference.mjs';
import { DIST, serveStatic } from './server.mjs';

export const ARTIFACTS = fileURLToPath(new URL('../artifacts/', import.meta.url));

/** Register the hooks; the returned object's `server` and `browser` are set before tests run. */
export function browserSuite() {
  const suite = { server: null, browser: null };
  before(async () => {
    assert.ok(existsSync(`${DIST}/index.html`), 'dist/ is missing: run scripts/build.sh first');
    buildCli();
    mkdirSync(ARTIFACTS, { recursive: true });
    suite.server = await serveStatic();
    suite.browser = await launch();
  });
  after(async () => {
    await suite.browser?.close();
    await suite.server?.close();
  });
  return suite;
}
