// The article's tour, run on the page. Each 'pglab-tour' event's detail (the vocabulary is in
// web/article/tour.html) sets up the main simulation, or the lab's own side-by-side view,
// plays at the step's speed and pauses by itself at the step its text names. Nothing scrolls:
// the lab (web/styles/lab.css) keeps the simulation beside the step on a wide screen, and on a
// narrow one pins a compact simulation above it while the tour is on (data-touring).

import { PACE, SPEEDS } from './state.js';

/** Where the tour covers the page (web/styles/lab.css has the same width). */
const NARROW = '(max-width: 1099px)';
/** Steps per second of a speed position (1-based), as the widget's Speed slider has them. */
const rateOf = (speed) => (SPEEDS[(speed ?? 6) - 1] ?? SPEEDS[5]) * PACE;

/**
 * `lab`: the element holding the simulation and the tour; `compareHost`: where the tour's
 * side-by-side view goes (inside the lab); `mountCompare(host, {presets})`: compare.js's.
 * Returns {run(detail), leave()}.
 */
export function createTour({ widget, lab, compareHost, mountCompare }) {
  let compare = null; // Promise of the tour's CompareView, once a step needed one
  let run = 0; // the step under way: a newer one makes an older one's async work stop
  let frame = 0;

  const stopDriving = () => {
    if (frame) cancelAnimationFrame(frame);
    frame = 0;
  };
  function stage(name) {
    lab.dataset.stage = name;
    compareHost.hidden = name !== 'compare';
  }
  /** On a narrow screen the tour covers the page: what is behind it takes no focus. */
  const narrow = matchMedia(NARROW);
  narrow.addEventListener('change', () => touring(lab.dataset.touring === 'true'));
  function touring(on) {
    const cover = on && narrow.matches;
    // The frame leaves the flow while it covers the page: the lab keeps its height, so
    // nothing behind it moves (the scroll position stays where the reader left it).
    if (cover && lab.dataset.touring !== 'true') lab.style.minHeight = `${lab.getBoundingClientRect().height}px`;
    if (!cover) lab.style.minHeight = '';
    if (on) lab.dataset.touring = 'true';
    else delete lab.dataset.touring;
    for (const el of document.querySelectorAll('body > *, main > *')) {
      if (el.contains(lab) || el === lab) continue;
      el.inert = cover;
    }
  }

  /**
   * Step every panel of `view` together until the first is at step `until`, `rate` steps a
   * second (lockstep: no new steps while a panel still takes the last ones); it stops when a
   * newer step starts or the reader presses Play together.
   */
  function drive(view, until, rate, mine) {
    let carry = 0;
    let last = 0;
    const tick = (now) => {
      frame = 0;
      if (mine !== run || view.playing) return;
      const dt = last ? Math.min(now - last, 100) : 0;
      last = now;
      if (!view.stepping) {
        const left = until - view.panels[0].widget.stepCount;
        if (left <= 0) return;
        carry += rate === Infinity ? left : (rate * dt) / 1000;
        const n = Math.min(left, Math.floor(carry), rate === Infinity ? left : Math.ceil(rate / 10));
        if (n > 0) {
          carry -= n;
          view.stepTogether(n);
        }
      }
      frame = requestAnimationFrame(tick);
    };
    frame = requestAnimationFrame(tick);
  }

  async function runCompare(detail, mine) {
    widget.pause();
    stage('compare');
    const fresh = !compare;
    if (fresh) compare = mountCompare(compareHost, { presets: detail.compare });
    const view = await compare;
    if (mine !== run) return;
    if (!fresh) view.setPresets(detail.compare);
    view.pause();
    if (detail.until) drive(view, detail.until, rateOf(detail.speed), mine);
    else if (detail.play === true) view.play();
  }

  async function runSimulation(detail, mine) {
    stage('sim');
    if (compare) compare.then((view) => view.pause());
    const send = (action) => widget.dispatch(action);
    if (detail.preset) send({ type: 'preset', value: detail.preset });
    if (detail.advance) {
      send({ type: 'pause' });
      const err = await send({ type: 'steps', value: detail.advance });
      if (err || mine !== run) return;
    }
    // Any knob of the core's table the step names (critic, baseline, features, ...).
    for (const knob of widget.core.knobs) {
      if (detail[knob.name] !== undefined) send({ type: 'set', name: knob.name, value: detail[knob.name] });
    }
    if (detail.select === 'start' && widget.lastView) send({ type: 'select', value: [...widget.lastView.start] });
    if (detail.speed) send({ type: 'speed', value: detail.speed });
    if (detail.until) send({ type: 'play', until: detail.until });
    else if (detail.play === true) send({ type: 'play' });
    else if (detail.play === false) send({ type: 'pause' });
  }

  return {
    /** Apply one tour step (the event's detail); false when it asks for something this page lacks. */
    run(detail) {
      run += 1;
      stopDriving();
      touring(true);
      const mine = run;
      if (detail.cite) lab.dataset.cite = detail.cite;
      else delete lab.dataset.cite;
      const done = detail.compare ? runCompare(detail, mine) : runSimulation(detail, mine);
      done.catch((e) => {
        compareHost.textContent = `The side-by-side view could not start: ${e instanceof Error ? e.message : e}`;
      });
      return true;
    },
    /** Leave the tour: the full simulation again, where the reader left it. */
    leave() {
      run += 1;
      stopDriving();
      if (compare) compare.then((view) => view.pause());
      stage('sim');
      delete lab.dataset.cite;
      touring(false);
    },
  };
}
