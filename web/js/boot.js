// The page's first script, a classic one in <head> that the parser runs as soon as it has
// it: it starts compiling the core's WebAssembly while the rest of the page is still being
// parsed and laid out. The page's module (main.js, async) may wait until the parse is over
// before it runs, and a compile started only then added about 25 ms of compiling, and the
// tasks queued behind the parser, to the path to the first grid. model.js takes the compiled
// module from here (`__pglabWasm`, a Promise of a WebAssembly.Module), or fetches and compiles
// the module itself when this is absent or failed (a host that serves .wasm with another
// type refuses compileStreaming; the glue then compiles from the bytes).
(() => {
  const self = document.currentScript;
  if (!self || typeof WebAssembly !== 'object' || typeof WebAssembly.compileStreaming !== 'function') return;
  const url = new URL('../pkg/pglab_wasm_bg.wasm', self.src);
  const compiled = WebAssembly.compileStreaming(fetch(url, { credentials: 'same-origin' }));
  // A failure is model.js's to handle (it loads the module itself); never an unhandled one.
  compiled.catch(() => {});
  Object.defineProperty(window, '__pglabWasm', { value: compiled });
})();
