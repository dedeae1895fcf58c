// Loads the WebAssembly core once per page; every widget shares the module (the module is
// stateless: each widget owns its own `Simulation` handles).

let ready = null;

/** The initialised wasm-bindgen module (`Simulation`, `presets`). */
export function loadCore() {
  if (!ready) {
    ready = import('../pkg/pglab_wasm.js').then(async (mod) => {
      await mod.default({ module_or_path: new URL('../pkg/pglab_wasm_bg.wasm', import.meta.url) });
      return mod;
    });
    // A failed load may be retried (e.g. after a network blip).
    ready.catch(() => {
      ready = null;
    });
  }
  return ready;
}
