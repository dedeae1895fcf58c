// The page's first script, a classic one in <head> that the parser runs as soon as it has
// it: it starts compiling the core's WebAssembly while the rest of the page is still being
// parsed and laid out. The page's module (main.js, async) may wait until the parse is over
// before it runs, and a compile started only then added about 25 ms of compiling, and the
// tasks queued behind the parser, to the path to the first grid. model.js takes the compiled
// module from here (`__pglabWasm`, a Promise of a WebAssembly.Module), or fetches and compiles
// the module itself when this is absent or failed (a host that serves .wasm with another
// type refuses compileStreaming; the glue then compiles from the bytes).
(() => {
  // The page may open with the build's picture of its first screen (step 0 of the default
  // preset; scripts/prerender-first-screen.mjs). A link (any query) names a run of its own:
  // there the picture only holds the layout until the widget draws that run.
  if (location.search) document.documentElement.classList.add('pg-linked');
  // The picture's marks, as the widget's first grid has its own: in the DOM at the frame that
  // finds it (rAF runs before that frame's paint), painted at the next.
  const findPicture = () => {
    if (document.querySelector('.pg-picture > .pg-picture-end')) {
      performance.mark('pglab:first-picture');
      requestAnimationFrame(() => performance.mark('pglab:first-picture-painted'));
    } else if (document.readyState === 'loading') requestAnimationFrame(findPicture);
  };
  requestAnimationFrame(findPicture);
  const self = document.currentScript;
  if (!self || typeof WebAssembly !== 'object' || typeof WebAssembly.compileStreaming !== 'function') return;
  const url = new URL('../pkg/pglab_wasm_bg.wasm', self.src);
  const compiled = WebAssembly.compileStreaming(fetch(url, { credentials: 'same-origin' }));
  // A failure is model.js's to handle (it loads the module itself); never an unhandled one.
  compiled.catch(() => {});
  Object.defineProperty(window, '__pglabWasm', { value: compiled });
})();
