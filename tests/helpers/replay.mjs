// Waiting for a page's budgeted replay (web/js/replay.js): a link, a run file or an element's
// `steps` replays between frames, and may stop short after 5 s of measured work (or when its
// first frame says it would take longer). Tests that need the whole run continue it.

/**
 * Wait until the replay in `scope` (a page or a locator) has ended, pressing "Continue replay"
 * whenever it stopped short (a loaded machine may be slow enough for the budget to cut in).
 */
export async function replayDone(scope, { timeout = 120_000 } = {}) {
  const box = scope.locator('.pg-replay').first();
  const t0 = Date.now();
  for (;;) {
    if (await box.isHidden()) return;
    const state = await box.getAttribute('data-state');
    if (state === 'stopped') await box.getByRole('button', { name: 'Continue replay', exact: true }).click();
    if (Date.now() - t0 > timeout) throw new Error(`the replay did not end within ${timeout} ms (${await box.textContent()})`);
    await new Promise((r) => setTimeout(r, 50));
  }
}
