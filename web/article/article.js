// pglab article enhancements (progressive: the article reads fully without this script).
//  1. The six reading levels become an ARIA tablist (role=tablist/tab/tabpanel), with arrow
//     keys, Home and End, deep links (#level-phd or any heading inside a panel) and a
//     remembered choice.
//  2. Tour buttons (data-tour-* attributes, documented in web/article/tour.html) dispatch
//        new CustomEvent('pglab-tour', { bubbles: true, cancelable: true, detail })
//     from the button. The simulation page listens for it and calls preventDefault() once it
//     has acted.
//  3. The table of contents (render-article.mjs writes it closed) opens on wide screens, where
//     it is a sticky sidebar, and marks the section being read with aria-current.
//  4. Glossary tooltips: Escape hides the one shown (WCAG 1.4.13), and one that would overflow
//     the right edge opens leftwards instead. On a touch screen the first tap on a term
//     shows its definition in place; a second tap follows the link to the glossary.
//  5. The tour's list becomes a stepper: one step at a time, with Back and Next (each runs
//     the step it goes to) and "Step k of n"; Leave the tour dispatches 'pglab-tour-leave'.
//     Nothing scrolls: the page keeps the simulation beside the step (see web/styles/lab.css).

const STORE_KEY = 'pglab.article.level';
// The core's PRESET_NAMES (crates/pglab-core/src/settings/preset.rs) and the critics a tour step may
// set; tests/article.test.mjs checks both against their sources.
const PRESETS = [
  'true-gradient', 'compatible-critic', 'incompatible-critic', 'reinforce',
  'few-features', 'natural-gradient', 'stochastic-optimum', 'shrinking-steps', 'unweighted-critic',
  'actor-critic', 'actor-critic-natural', 'value-methods',
];
const CRITICS = ['true', 'compatible', 'incompatible', 'sampled'];
/** The data-tour-* attributes a button may carry (their dataset names). */
const TOUR_KEYS = ['tourPreset', 'tourAdvance', 'tourCritic', 'tourBaseline', 'tourCompare', 'tourSelect', 'tourSpeed', 'tourUntil', 'tourPlay', 'tourCite'];
/** The page's playback speeds are positions 1 to 10 of its Speed slider (web/js/state.js). */
const SPEED_POSITIONS = 10;
/** Most steps a tour button may ask for (a step's run must stay short). */
const MAX_TOUR_STEPS = 100_000;

function remember(id) {
  try { localStorage.setItem(STORE_KEY, id); } catch { /* storage may be unavailable */ }
}
function recall() {
  try { return localStorage.getItem(STORE_KEY); } catch { return null; }
}

/**
 * The element the address's #fragment names, or null. A fragment that is not valid
 * percent-encoding (`#%`, `#%E0%A4%A`) names nothing: decodeURIComponent would throw a
 * URIError, so it is read as written instead.
 */
export function hashTarget(hash = location.hash) {
  const raw = hash.replace(/^#/, '');
  if (!raw) return null;
  let id = raw;
  try {
    id = decodeURIComponent(raw);
  } catch {
    /* malformed percent-encoding: keep the raw text */
  }
  return document.getElementById(id);
}

/** Turn one `.levels` container into a tablist. Returns an object with select(id). */
export function enhanceLevels(container) {
  if (!container || container.classList.contains('is-enhanced')) return null;
  const panels = [...container.querySelectorAll(':scope > section.level')];
  if (panels.length < 2) return null;

  const list = document.createElement('div');
  list.className = 'level-tabs';
  list.setAttribute('role', 'tablist');
  list.setAttribute('aria-label', 'Reading level');

  const tabs = panels.map((panel, i) => {
    const heading = panel.querySelector('h3');
    const tab = document.createElement('button');
    tab.type = 'button';
    tab.id = `tab-${panel.id}`;
    tab.setAttribute('role', 'tab');
    tab.setAttribute('aria-controls', panel.id);
    const label = panel.dataset.levelLabel || (heading ? heading.textContent.replace(/#\s*$/, '').trim() : `Level ${i + 1}`);
    // A digit keeps its hyphen (a non-breaking one): on a phone, where the six tabs share one
    // row, "5-year-old" may wrap as "5-year-" over "old", never with "5-" alone on a line.
    tab.textContent = label.replace(/(\d)-/g, '$1\u2011');
    panel.setAttribute('role', 'tabpanel');
    panel.setAttribute('aria-labelledby', tab.id);
    panel.tabIndex = 0;
    list.append(tab);
    return tab;
  });

  const index = container.querySelector(':scope > .level-index');
  if (index) index.hidden = true;
  container.insertBefore(list, panels[0]);
  container.classList.add('is-enhanced');

  function select(i, { focus = false, store = true } = {}) {
    tabs.forEach((tab, j) => {
      const on = i === j;
      tab.setAttribute('aria-selected', String(on));
      tab.tabIndex = on ? 0 : -1;
      panels[j].hidden = !on;
    });
    if (focus) tabs[i].focus();
    if (store) remember(panels[i].id);
  }

  list.addEventListener('click', (e) => {
    const i = tabs.indexOf(e.target.closest('[role="tab"]'));
    if (i >= 0) select(i);
  });
  list.addEventListener('keydown', (e) => {
    const i = tabs.indexOf(document.activeElement);
    if (i < 0) return;
    const n = tabs.length;
    const next = { ArrowRight: (i + 1) % n, ArrowLeft: (i - 1 + n) % n, Home: 0, End: n - 1 }[e.key];
    if (next === undefined) return;
    e.preventDefault();
    select(next, { focus: true });
  });

  function panelForHash() {
    const target = hashTarget();
    return target ? panels.findIndex((p) => p.contains(target)) : -1;
  }
  function followHash() {
    const i = panelForHash();
    if (i < 0) return;
    select(i, { store: false });
    hashTarget()?.scrollIntoView();
  }

  const fromHash = panelForHash();
  const stored = panels.findIndex((p) => p.id === recall());
  select(fromHash >= 0 ? fromHash : stored >= 0 ? stored : 0, { store: false });
  if (fromHash >= 0) requestAnimationFrame(followHash);
  window.addEventListener('hashchange', followHash);
  return { select: (id) => select(Math.max(0, panels.findIndex((p) => p.id === id))) };
}

/** Read a tour button's data-tour-* attributes into an event detail (throws on bad values). */
export function tourDetail(button) {
  const d = button.dataset;
  const detail = { label: button.textContent.trim() };
  for (const key of Object.keys(d)) {
    if (key.startsWith('tour') && !TOUR_KEYS.includes(key)) {
      throw new Error(`unknown tour attribute data-${key.replace(/[A-Z]/g, (c) => `-${c.toLowerCase()}`)}`);
    }
  }
  if (d.tourPreset !== undefined) {
    if (!PRESETS.includes(d.tourPreset)) throw new Error(`unknown preset "${d.tourPreset}"`);
    detail.preset = d.tourPreset;
  }
  if (d.tourCritic !== undefined) {
    if (!CRITICS.includes(d.tourCritic)) throw new Error(`unknown critic "${d.tourCritic}"`);
    detail.critic = d.tourCritic;
  }
  if (d.tourBaseline !== undefined) {
    if (!['on', 'off'].includes(d.tourBaseline)) throw new Error(`baseline must be on or off, not "${d.tourBaseline}"`);
    detail.baseline = d.tourBaseline === 'on';
  }
  if (d.tourCompare !== undefined) {
    const keys = d.tourCompare.split(',').map((s) => s.trim()).filter(Boolean);
    if (keys.length < 2 || keys.length > 4 || keys.some((k) => !PRESETS.includes(k))) {
      throw new Error(`compare needs 2 to 4 preset keys, not "${d.tourCompare}"`);
    }
    detail.compare = keys;
  }
  if (d.tourPlay !== undefined) {
    if (!['true', 'false'].includes(d.tourPlay)) throw new Error(`play must be true or false, not "${d.tourPlay}"`);
    detail.play = d.tourPlay === 'true';
  }
  const whole = (name, text, min) => {
    if (!/^\d+$/.test(text) || Number(text) < min || Number(text) > MAX_TOUR_STEPS) throw new Error(`${name} must be a whole number from ${min} to ${MAX_TOUR_STEPS}, not "${text}"`);
    return Number(text);
  };
  if (d.tourAdvance !== undefined) detail.advance = whole('advance', d.tourAdvance, 1);
  if (d.tourUntil !== undefined) {
    detail.until = whole('until', d.tourUntil, 1);
    if (detail.advance !== undefined && detail.until <= detail.advance) throw new Error(`until (${detail.until}) must come after advance (${detail.advance})`);
  }
  if (d.tourSpeed !== undefined) {
    const v = Number(d.tourSpeed);
    if (!/^\d+$/.test(d.tourSpeed) || v < 1 || v > SPEED_POSITIONS) throw new Error(`speed must be a position from 1 to ${SPEED_POSITIONS}, not "${d.tourSpeed}"`);
    detail.speed = v;
  }
  if (d.tourCite !== undefined) {
    // What the step's text points at beyond the grid and the light, so a compact pinned
    // simulation (a phone) shows it too.
    if (d.tourCite !== 'curve') throw new Error(`cite must be "curve", not "${d.tourCite}"`);
    detail.cite = 'curve';
  }
  if (d.tourSelect !== undefined) {
    if (d.tourSelect !== 'start') throw new Error(`select must be "start", not "${d.tourSelect}"`);
    detail.select = 'start';
  }
  return detail;
}

const TOUR_SELECTOR = TOUR_KEYS.map((k) => `button[data-${k.replace(/[A-Z]/g, (c) => `-${c.toLowerCase()}`)}]`).join(', ');

/** Make tour buttons dispatch 'pglab-tour' events. */
export function wireTour(root = document) {
  root.addEventListener('click', (e) => {
    const button = e.target.closest(TOUR_SELECTOR);
    if (!button || !root.contains(button) || !button.closest('.article')) return;
    const tour = button.closest('.tour');
    const status = tour ? tour.querySelector('.tour-status') : null;
    let detail;
    try {
      detail = tourDetail(button);
    } catch (err) {
      console.error('pglab tour:', err.message, button);
      return;
    }
    const event = new CustomEvent('pglab-tour', { bubbles: true, cancelable: true, detail });
    const handled = !button.dispatchEvent(event);
    if (tour) {
      for (const step of tour.querySelectorAll('.tour-step[aria-current]')) step.removeAttribute('aria-current');
      const step = button.closest('.tour-step');
      if (step && handled) step.setAttribute('aria-current', 'step');
    }
    if (status) {
      status.textContent = handled
        ? `Done: ${detail.label}.`
        : 'The simulation could not run this step: it may still be loading, or this page lacks the view the step needs.';
    }
  });
}

/** Wide screens show the contents as a sidebar, open; narrow ones as a block, closed. */
export function wireContents(root = document) {
  const nav = root.querySelector('.article nav.toc');
  const details = nav && nav.querySelector('details');
  if (!details) return;
  const wide = window.matchMedia('(min-width: 82em)');
  const fit = () => {
    details.open = wide.matches;
  };
  fit();
  wide.addEventListener('change', fit);
  // The sidebar cannot be closed (its summary is only a label there).
  details.addEventListener('toggle', () => {
    if (wide.matches && !details.open) details.open = true;
  });
  // Mark the entry of the last heading that has scrolled above the top third of the window.
  const links = new Map([...nav.querySelectorAll('a[href^="#"]')].map((a) => [a.getAttribute('href').slice(1), a]));
  const headings = [...links.keys()].map((id) => document.getElementById(id)).filter(Boolean);
  if (!('IntersectionObserver' in window) || !headings.length) return;
  let current = null;
  const mark = () => {
    const line = window.innerHeight / 3;
    let best = null;
    for (const h of headings) {
      const box = h.getBoundingClientRect();
      if (box.height === 0 && box.width === 0) continue; // a heading in a hidden level panel
      if (box.top <= line) best = h;
      else break;
    }
    const link = best ? links.get(best.id) : null;
    if (link === current) return;
    if (current) current.removeAttribute('aria-current');
    if (link) link.setAttribute('aria-current', 'true');
    current = link;
  };
  const io = new IntersectionObserver(mark, { rootMargin: '0px 0px -66% 0px' });
  for (const h of headings) io.observe(h);
}

/** Glossary tooltips: Escape dismisses; a tooltip that would leave the window opens leftwards. */
export function wireGlossary(root = document) {
  const place = (term) => {
    const tip = term.nextElementSibling;
    if (!tip || !tip.classList.contains('gloss-tip')) return;
    tip.classList.remove('is-flipped');
    const box = tip.getBoundingClientRect();
    if (box.right > document.documentElement.clientWidth - 8) tip.classList.add('is-flipped');
  };
  const show = (e) => {
    const gloss = e.target.closest && e.target.closest('.article .gloss');
    if (!gloss) return;
    gloss.classList.remove('is-dismissed');
    requestAnimationFrame(() => place(gloss.querySelector('.gloss-term')));
  };
  root.addEventListener('focusin', show);
  root.addEventListener('mouseover', show);
  root.addEventListener('keydown', (e) => {
    if (e.key !== 'Escape') return;
    for (const g of root.querySelectorAll('.article .gloss:hover, .article .gloss:focus-within, .article .gloss.is-open')) {
      g.classList.add('is-dismissed');
      g.classList.remove('is-open');
    }
  });
  // A touch has no hover: the first tap on a term opens its definition where it stands (a
  // link would jump to the glossary at the article's end); a second tap follows the link;
  // a tap anywhere else closes it.
  let touch = false;
  root.addEventListener('pointerdown', (e) => {
    touch = e.pointerType === 'touch' || e.pointerType === 'pen';
  });
  root.addEventListener('click', (e) => {
    const term = e.target.closest && e.target.closest('.article a.gloss-term');
    const gloss = term && term.parentElement;
    for (const g of root.querySelectorAll('.article .gloss.is-open')) if (g !== gloss) g.classList.remove('is-open');
    if (!term || !touch || gloss.classList.contains('is-open')) return;
    e.preventDefault();
    gloss.classList.remove('is-dismissed');
    gloss.classList.add('is-open');
    requestAnimationFrame(() => place(term));
  });
}

/**
 * Turn a `.tour` into a stepper: one step shown at a time, a bar with Back, "Step k of n" and
 * Next (each runs the step it moves to, through its button, so the page's answer and the
 * status line are the button's), and Leave the tour. Returns {show(i)}.
 */
export function enhanceTour(tour) {
  if (!tour || tour.classList.contains('is-enhanced')) return null;
  const steps = [...tour.querySelectorAll('.tour-steps > .tour-step')];
  if (steps.length < 2) return null;
  const run = (i) => steps[i].querySelector(TOUR_SELECTOR)?.click();
  // The bar is in the page's markup (tour.html), so wiring it moves nothing; a page without
  // it gets one.
  let bar = tour.querySelector('.tour-nav');
  if (!bar) {
    bar = document.createElement('div');
    bar.className = 'tour-nav';
    bar.setAttribute('role', 'group');
    bar.setAttribute('aria-label', 'Tour steps');
    for (const [cls, text] of [['tour-back', 'Back'], ['tour-where', ''], ['tour-next', 'Next'], ['tour-leave', 'Leave the tour']]) {
      const el = document.createElement(cls === 'tour-where' ? 'span' : 'button');
      if (el.tagName === 'BUTTON') el.type = 'button';
      el.className = cls;
      el.textContent = text;
      bar.append(el);
    }
    tour.querySelector('.tour-steps').before(bar);
  }
  const [back, where, next, leave] = ['.tour-back', '.tour-where', '.tour-next', '.tour-leave'].map((sel) => bar.querySelector(sel));
  steps.forEach((step, j) => { step.dataset.step = String(j + 1); });
  tour.classList.add('is-enhanced');

  let current = 0;
  function show(i) {
    current = Math.max(0, Math.min(steps.length - 1, i));
    steps.forEach((step, j) => { step.hidden = j !== current; });
    where.textContent = `Step ${current + 1} of ${steps.length}`;
    back.disabled = current === 0;
    next.disabled = current === steps.length - 1;
  }
  back.addEventListener('click', () => { show(current - 1); run(current); });
  next.addEventListener('click', () => { show(current + 1); run(current); });
  leave.addEventListener('click', () => tour.dispatchEvent(new CustomEvent('pglab-tour-leave', { bubbles: true })));
  // A step's own button (or a click on its text) makes it the current one.
  tour.addEventListener('click', (e) => {
    const step = e.target.closest('.tour-step');
    if (step && steps.includes(step)) show(steps.indexOf(step));
  });
  show(0);
  return { show };
}

function init() {
  // The tour first: whatever happens to the levels, its buttons keep working.
  wireTour(document);
  for (const el of document.querySelectorAll('.article .tour')) enhanceTour(el);
  for (const el of document.querySelectorAll('.article [data-levels]')) enhanceLevels(el);
  wireContents(document);
  wireGlossary(document);
}

if (typeof document !== 'undefined') {
  if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', init, { once: true });
  else init();
}
