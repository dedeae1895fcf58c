// The page's entry point: mount one simulation widget into the simulation section, keep the
// address bar holding its permalink, open the side-by-side view on demand, and let the
// article's "Try it" steps drive the simulation or the lab's own side-by-side view (the
// 'pglab-tour' events of web/article/tour.html, run by tour.js).

import { createTour } from './tour.js';
import { mountSimulation } from './widget.js';

// This script loads `async`: it may run while the parser is still inside the article (a
// third of a megabyte of MathML, half a second of parsing), so the simulation mounts as soon
// as its host exists and everything that reaches further into the page waits for the parse.
/** Run `fn` once the whole document is parsed (at once if it is). */
function whenParsed(fn) {
  if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', fn, { once: true });
  else fn();
}
let compareSection = null;
let compareHost = null;
let compareOpens = null;
let lab = null;
let tourCompareHost = null;

/** Address-bar updates at most this often (browsers throttle replaceState themselves). */
const URL_EVERY_MS = 500;

// The compare view loads only when opened (or named by the link), so the first grid never
// waits for it. Its setups are the `compare` part of the permalink; while its panels play,
// the page's simulation pauses, and the other way round.
let compare = null;
let compareView = null;
let mainWidget = null;
let addressChanged = () => {};
/** Does the query name a side-by-side setup? (compare.js reads it.) */
const COMPARE_IN_LINK = /(?:^\?|&)compare=/;
function openCompare(presets, read = null) {
  if (!compare) {
    if (compareOpens) compareOpens.hidden = true;
    compareHost.hidden = false;
    const options = {
      ...(presets ? { presets } : {}),
      ...(read ? { setups: read.setups, notices: read.notices } : {}),
      onPlay: () => {
        if (mainWidget?.state.playing) mainWidget.pause();
      },
      onChange: () => addressChanged(),
    };
    compare = import('./compare.js').then((m) => m.mountCompare(compareHost, options));
    compare.then(
      (view) => {
        compareView = view;
        addressChanged();
      },
      () => {},
    );
    compare.catch((e) => {
      compareHost.textContent = `The side-by-side view could not start: ${e instanceof Error ? e.message : e}`;
      compareHost.classList.add('pg-failed');
    });
    return compare;
  }
  return compare.then((view) => {
    if (presets) view.setPresets(presets);
    return view;
  });
}
/** The page around the simulation, once parsed: the side-by-side view's openers and hosts. */
function findPage() {
  compareSection = document.getElementById('compare');
  compareHost = document.querySelector('[data-pglab-compare]');
  compareOpens = document.querySelector('[data-compare-opens]');
  lab = document.querySelector('[data-lab]');
  tourCompareHost = document.querySelector('[data-tour-compare-host]');
  // Each opener names its panels' presets (data-compare-open="a,b"), or none for the default.
  for (const button of document.querySelectorAll('[data-compare-open]')) {
    const keys = button.dataset.compareOpen;
    button.addEventListener('click', () => openCompare(keys ? keys.split(',') : undefined));
  }
}

/**
 * Keep the address bar on the widget's permalink, throttled, keeping any #fragment. Not while
 * a replay runs (the address is the link being replayed), and not past the length a link may
 * have: then the address stops following, and the widget says so and offers the run as a file.
 */
function keepAddress(widget, extra) {
  let last = 0;
  let timer = 0;
  let written = location.search.slice(1);
  let stopped = false;
  const write = () => {
    timer = 0;
    last = performance.now();
    if (widget.replaying || widget.destroyed) return;
    const link = widget.linkState();
    if (!link.ok) {
      if (!stopped) widget.linkTooLong(link, 'address');
      stopped = true;
      return;
    }
    if (stopped) widget.shareNote('');
    stopped = false;
    const more = extra();
    const query = more ? `${link.query}&${more}` : link.query;
    if (query === written) return;
    written = query;
    history.replaceState(history.state, '', `${location.pathname}?${query}${location.hash}`);
  };
  const schedule = () => {
    if (timer) return;
    timer = setTimeout(write, Math.max(0, URL_EVERY_MS - (performance.now() - last)));
  };
  widget.onChange(schedule);
  return schedule;
}

/**
 * Lay the whole article out at its real size (see .pg-laid-out in styles/pglab.css): once the
 * first grid is drawn, one section per idle frame so no frame pays for all of its MathML, or
 * all at once when the reader starts to move (these handlers run before the key's or the
 * wheel's scroll, so End reaches the real end). A link to a #fragment is laid out at once, so
 * the browser scrolls to where the target really is, and is put back on its target if the
 * reader has not moved yet.
 */
function layOutArticle() {
  const root = document.documentElement;
  const events = ['keydown', 'wheel', 'touchstart', 'pointerdown'];
  let moved = false;
  const done = (e) => {
    if (e) moved = true;
    for (const name of events) removeEventListener(name, done, true);
    root.classList.add('pg-laid-out');
  };
  for (const name of events) addEventListener(name, done, { capture: true, passive: true });
  const target = () => {
    try {
      return location.hash.length > 1 ? document.getElementById(decodeURIComponent(location.hash.slice(1))) : null;
    } catch {
      return null;
    }
  };
  if (target()) done();
  return () => {
    const idle = window.requestIdleCallback ?? ((f) => setTimeout(f, 50));
    const pending = [...document.querySelectorAll('.cmp-section, .article-after > *')];
    const next = () => {
      if (root.classList.contains('pg-laid-out')) return;
      const el = pending.shift();
      if (el) {
        el.classList.add('pg-sized');
        requestAnimationFrame(() => idle(next, { timeout: 500 }));
        return;
      }
      done();
      const t = target();
      if (t && !moved) t.scrollIntoView({ block: 'start' });
    };
    requestAnimationFrame(() => requestAnimationFrame(() => idle(next, { timeout: 1000 })));
  };
}
/** Mount the simulation into `host`, then wire the rest of the page once it is parsed. */
function start(host) {
  const section = host.closest('section') ?? host;
  let afterFirstGrid = () => {};
  whenParsed(() => {
    findPage();
    afterFirstGrid = layOutArticle();
  });
  mountSimulation(host, {
    preset: host.dataset.preset || 'true-gradient',
    query: location.search,
    knownKeys: ['compare'],
    linkExtra: () => compareView?.link() ?? '',
    copyLink: true,
    spread: true,
    pinBar: true,
    glossary: '',
  })
    .then((widget) => whenParsed(() => {
      mainWidget = widget;
      // A handle for the tests and scripts/bench-page.mjs, only when they ask for it by setting
      // window.__PGLAB_TEST__ before the page loads (an init script): a visitor's page has none.
      if (window.__PGLAB_TEST__ === true) window.pglab = Object.freeze({ widget, compare: () => compare });
      afterFirstGrid();
      addressChanged = keepAddress(widget, () => compareView?.link() ?? '');
      // Play here pauses the panels (one thing plays at a time).
      widget.onChange(() => {
        if (widget.state.playing && compareView?.playing) compareView.pause();
      });
      // A link with a side-by-side setup opens the view with those panels, and shows it.
      if (COMPARE_IN_LINK.test(location.search)) {
        import('./compare.js').then(async (m) => {
          const read = await m.readSetups(location.search);
          openCompare(undefined, read).then(() => {
            if (!location.hash) compareSection.scrollIntoView({ block: 'start' });
          });
        });
      } else if (widget.fromLink && !location.hash) {
        // A shared link is about the simulation: show it (unless the link points elsewhere).
        section.scrollIntoView({ block: 'start' });
      }
      // The article's tour runs in the lab, beside (or above) its steps: nothing scrolls.
      const mountTourCompare = (el, options) => import('./compare.js').then((m) => m.mountCompare(el, options));
      const tour = createTour({ widget, lab, compareHost: tourCompareHost, mountCompare: mountTourCompare });
      document.addEventListener('pglab-tour', (e) => {
        if (e.detail && tour.run(e.detail)) e.preventDefault();
      });
      document.addEventListener('pglab-tour-leave', () => tour.leave());
    }))
    .catch((e) => {
      whenParsed(() => afterFirstGrid());
      host.classList.add('pg-failed');
      host.textContent = `The simulation could not start: ${e instanceof Error ? e.message : e}`;
      throw e;
    });
}

// The host is near the top of the page: usually parsed by the time this runs.
const host = document.querySelector('[data-pglab-sim]');
if (host) start(host);
else whenParsed(() => start(document.querySelector('[data-pglab-sim]')));
