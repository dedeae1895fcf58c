// The world editor: a draft of the world file (SPEC section 1b, what `pglab world --world
// FILE` reads), painted on its own grid with a tool (wall, terminal, start, swapped cell,
// eraser) by click and drag or by the keyboard (arrows move a cell cursor, Space or Enter
// paints), with its size, gamma and step reward, Undo and Redo, and Download / Open world.
//
// The core judges every draft (`core.checkWorld`): a world that can run is handed to
// `onWorld` (the widget starts a new run on it, so the permalink follows); one that cannot
// shows the core's reason and the cell it names, highlighted, while the run keeps its last
// valid world. One stroke of the pointer is one edit (one Undo). The editor holds no
// mathematics: only the cells' roles.

import { h, s, setAttr, uniqueId } from '../dom.js';
import { terminalText } from '../format.js';

const CELL = 40;
const MAX_SIDE = 100;
/** Undo steps kept. */
const HISTORY = 200;
/** The largest world file "Open world" reads (the core reads at most 4 MiB of text). */
const MAX_WORLD_FILE_BYTES = 4 << 20;

const TOOLS = [
  { name: 'wall', label: 'Wall' },
  { name: 'terminal', label: 'Terminal' },
  { name: 'start', label: 'Start' },
  { name: 'swapped', label: 'Swapped cell' },
  { name: 'erase', label: 'Eraser' },
];

/**
 * `core` (model.js's Core), `onWorld(json)` (start a run on a valid world, the core's text),
 * `onFail(message)` (a visible notice: a file that is not a world), `onSave(blob)`.
 */
export function createEditor({ core, onWorld, onFail, onSave }) {
  let open = false;
  let spec = null; // the draft, in the file format's fields
  let roles = []; // per cell: null | 'wall' | 'swapped' | {reward, name}
  let applied = null; // the core's text of the last world handed to onWorld (or the run's)
  let undo = [];
  let redo = [];
  let tool = 'wall';
  let problem = null; // {message, cell} of the draft, or null
  let cursor = 0;
  let stroke = null; // {before, last} while the pointer paints

  const toggle = h('button', { type: 'button', class: 'pg-btn pg-edit-toggle', 'aria-pressed': 'false', title: 'Draw your own world: walls, terminals, swapped cells, the start; it runs at once.', onclick: () => setOpen(!open) }, 'Edit world');

  const toolButtons = TOOLS.map((t) =>
    h('button', { type: 'button', class: 'pg-btn pg-tool', 'data-tool': t.name, 'aria-pressed': String(t.name === tool), onclick: () => pick(t.name) }, t.label),
  );
  const field = (label, input) => {
    const id = uniqueId('pg-ed');
    input.id = id;
    return h('div', { class: 'pg-field pg-ed-field' }, h('label', { for: id }, label), input);
  };
  const num = (cls, attrs) => h('input', { type: 'number', class: `pg-number ${cls}`, ...attrs });
  const rewardIn = num('pg-ed-reward', { step: 'any', value: '1' });
  const nameIn = h('input', { type: 'text', class: 'pg-input pg-ed-name', value: 'goal', maxlength: 24, size: 8 });
  const rowsIn = num('pg-ed-rows', { min: 1, max: MAX_SIDE, step: 1 });
  const colsIn = num('pg-ed-cols', { min: 1, max: MAX_SIDE, step: 1 });
  const gammaIn = num('pg-ed-gamma', { min: 0, max: 1, step: 'any' });
  const stepIn = num('pg-ed-step', { step: 'any' });
  const terminalBox = h('div', { class: 'pg-ed-terminal' }, field('Terminal reward', rewardIn), field('Terminal name', nameIn));

  const undoBtn = h('button', { type: 'button', class: 'pg-btn pg-ed-undo', onclick: () => history(-1) }, 'Undo edit');
  const redoBtn = h('button', { type: 'button', class: 'pg-btn pg-ed-redo', onclick: () => history(1) }, 'Redo edit');
  const fileIn = h('input', {
    type: 'file',
    class: 'pg-world-file',
    accept: '.json,application/json',
    hidden: true,
    onchange: () => {
      const f = fileIn.files?.[0];
      fileIn.value = '';
      if (f) openFile(f);
    },
  });
  const downloadBtn = h('button', { type: 'button', class: 'pg-btn pg-ed-download', onclick: () => download() }, 'Download world');
  const openBtn = h('button', { type: 'button', class: 'pg-btn pg-ed-open', onclick: () => fileIn.click() }, 'Open world');

  const say = h('p', { class: 'pg-ed-problem', role: 'status', 'aria-live': 'polite' });
  // What a file got wrong (the world stays as it was), until the next edit.
  const note = h('p', { class: 'pg-ed-note', role: 'alert', hidden: true });
  const fail = (message) => {
    note.textContent = message;
    note.hidden = false;
    onFail(message);
  };
  const where = h('p', { class: 'pg-ed-where pg-hint', 'aria-live': 'polite' });
  const hintId = uniqueId('pg-ed-hint');
  const svg = s('svg', {
    class: 'pg-ed-grid',
    role: 'application',
    tabindex: 0,
    'aria-label': 'World editor grid',
    'aria-describedby': hintId,
  });
  const cellsLayer = s('g', { class: 'pg-ed-cells' });
  const textLayer = s('g', { class: 'pg-ed-texts', 'aria-hidden': 'true' });
  // Inside its cell (its stroke too), so the grid's edge never clips it.
  const mark = s('rect', { class: 'pg-ed-bad', width: CELL - 5, height: CELL - 5, rx: 3, visibility: 'hidden' });
  const cursorRect = s('rect', { class: 'pg-ed-cursor', width: CELL - 4, height: CELL - 4, x: 2, y: 2, rx: 4 });
  svg.append(cellsLayer, textLayer, mark, cursorRect);
  let rects = [];
  let shape = '';

  const el = h(
    'section',
    { class: 'pg-editor pg-panel', hidden: true, 'aria-label': 'World editor' },
    h('div', { class: 'pg-ed-tools', role: 'group', 'aria-label': 'Tools' }, toolButtons),
    terminalBox,
    h('div', { class: 'pg-ed-size' }, field('Rows', rowsIn), field('Columns', colsIn), field('Gamma', gammaIn), field('Step reward', stepIn)),
    svg,
    h('p', { class: 'pg-hint', id: hintId }, 'Click or drag to paint with the tool; arrow keys move the cursor, Space or Enter paints. Ctrl+Z undoes, Ctrl+Shift+Z redoes.'),
    where,
    say,
    h('div', { class: 'pg-ed-actions' }, undoBtn, redoBtn, downloadBtn, openBtn, fileIn),
    note,
  );

  // ---- the draft ----------------------------------------------------------------------

  function load(json) {
    spec = JSON.parse(json);
    spec.walls ??= [];
    spec.swapped ??= [];
    spec.step_reward ??= 0;
    roles = Array.from({ length: spec.rows * spec.cols }, () => null);
    for (const [r, c] of spec.walls) if (r < spec.rows && c < spec.cols) roles[r * spec.cols + c] = 'wall';
    for (const [r, c] of spec.swapped) if (r < spec.rows && c < spec.cols) roles[r * spec.cols + c] = 'swapped';
    for (const t of spec.terminals) if (t.at[0] < spec.rows && t.at[1] < spec.cols) roles[t.at[0] * spec.cols + t.at[1]] = { reward: t.reward, name: t.name };
  }

  /** The file text of the draft: the cells' roles in row-major order. */
  function text() {
    const walls = [];
    const swapped = [];
    const terminals = [];
    roles.forEach((role, i) => {
      const at = [Math.floor(i / spec.cols), i % spec.cols];
      if (role === 'wall') walls.push(at);
      else if (role === 'swapped') swapped.push(at);
      else if (role) terminals.push({ at, reward: role.reward, name: role.name });
    });
    return JSON.stringify({ rows: spec.rows, cols: spec.cols, start: spec.start, gamma: spec.gamma, step_reward: spec.step_reward, terminals, walls, swapped });
  }

  /** Judge the draft; a valid one, if new, becomes the run's world. */
  function check() {
    const out = core.checkWorld(text());
    problem = out.ok ? null : { message: out.message, cell: out.cell };
    if (out.ok && out.world !== applied) {
      applied = out.world;
      onWorld(out.world);
    }
  }

  /** One edit: `change()` mutates the draft; it counts if the text changed. */
  function edit(change) {
    const before = text();
    change();
    commit(before);
  }

  function commit(before) {
    note.hidden = true;
    if (text() === before) return draw();
    undo.push(before);
    if (undo.length > HISTORY) undo.shift();
    redo = [];
    check();
    draw();
  }

  function history(dir) {
    const from = dir < 0 ? undo : redo;
    const to = dir < 0 ? redo : undo;
    if (!from.length) return;
    to.push(text());
    load(from.pop());
    check();
    draw();
  }

  function paint(i) {
    const r = Math.floor(i / spec.cols);
    const c = i % spec.cols;
    if (tool === 'wall') roles[i] = 'wall';
    else if (tool === 'swapped') roles[i] = 'swapped';
    else if (tool === 'erase') roles[i] = null;
    else if (tool === 'terminal') {
      const reward = rewardIn.value.trim() === '' ? NaN : Number(rewardIn.value);
      roles[i] = { reward: Number.isFinite(reward) ? reward : 0, name: nameIn.value.slice(0, 24) };
    } else if (tool === 'start') {
      // A start needs a live cell: it clears a wall or terminal there (keeps a swapped cell).
      if (roles[i] !== 'swapped') roles[i] = null;
      spec.start = [r, c];
    }
  }

  function resize(rows, cols) {
    const old = roles;
    const oc = spec.cols;
    const or = spec.rows;
    roles = Array.from({ length: rows * cols }, (_, i) => {
      const r = Math.floor(i / cols);
      const c = i % cols;
      return r < or && c < oc ? old[r * oc + c] : null;
    });
    spec.rows = rows;
    spec.cols = cols;
    spec.start = [Math.min(spec.start[0], rows - 1), Math.min(spec.start[1], cols - 1)];
    cursor = Math.min(cursor, rows * cols - 1);
  }

  // ---- drawing ------------------------------------------------------------------------

  function build() {
    const { rows, cols } = spec;
    svg.setAttribute('viewBox', `-2 -2 ${cols * CELL + 4} ${rows * CELL + 4}`);
    svg.style.aspectRatio = `${cols * CELL + 4} / ${rows * CELL + 4}`;
    cellsLayer.replaceChildren();
    rects = roles.map((_, i) => {
      const rect = s('rect', { class: 'pg-ed-cell', x: (i % cols) * CELL + 1, y: Math.floor(i / cols) * CELL + 1, width: CELL - 2, height: CELL - 2, rx: 3, 'data-row': Math.floor(i / cols), 'data-col': i % cols });
      cellsLayer.append(rect);
      return rect;
    });
    shape = `${rows}x${cols}`;
  }

  function roleClass(role) {
    if (role === 'wall') return 'pg-ed-wall';
    if (role === 'swapped') return 'pg-ed-swapped';
    if (role) return role.reward > 0 ? 'pg-ed-goal' : role.reward < 0 ? 'pg-ed-trap' : 'pg-ed-end';
    return 'pg-ed-open';
  }

  function draw() {
    if (!open || !spec) return;
    if (shape !== `${spec.rows}x${spec.cols}`) build();
    const startI = spec.start[0] * spec.cols + spec.start[1];
    roles.forEach((role, i) => setAttr(rects[i], 'class', `pg-ed-cell ${roleClass(role)}${i === startI ? ' pg-ed-start' : ''}`));
    // Words on the cells while they are big enough to read.
    const texts = [];
    if (spec.cols <= 30 && spec.rows <= 30) {
      const size = CELL * 0.28;
      roles.forEach((role, i) => {
        const x = (i % spec.cols) * CELL + CELL / 2;
        const y = Math.floor(i / spec.cols) * CELL + CELL / 2;
        if (role && typeof role === 'object') {
          // Small enough to fit the cell (about 0.6 em a character).
          const words = terminalText(role);
          const fit = Math.min(size, (CELL * 0.9) / (0.6 * Math.max(1, words.length)));
          texts.push(s('text', { class: 'pg-ed-text', x, y: y + fit * 0.35, 'font-size': fit.toFixed(2) }, words));
        } else if (role === 'swapped') texts.push(s('text', { class: 'pg-ed-text pg-ed-swaptext', x, y: y + size * 0.35, 'font-size': size * 1.4 }, '\u21c4'));
        if (i === startI) texts.push(s('text', { class: 'pg-ed-text pg-ed-starttext', x, y: y + size * 0.35, 'font-size': size * 1.2 }, 'S'));
      });
    }
    textLayer.replaceChildren(...texts);
    const bad = problem?.cell;
    if (bad && bad[0] < spec.rows && bad[1] < spec.cols) {
      mark.setAttribute('x', bad[1] * CELL + 2.5);
      mark.setAttribute('y', bad[0] * CELL + 2.5);
      mark.setAttribute('visibility', 'visible');
      rects[bad[0] * spec.cols + bad[1]].classList.add('pg-ed-problem-cell');
    } else mark.setAttribute('visibility', 'hidden');
    say.textContent = problem ? `This world cannot run yet, so the run keeps its last valid world: ${problem.message.replace(/^invalid world: /, '')}` : '';
    say.hidden = !problem;
    el.dataset.valid = String(!problem);
    cursorRect.setAttribute('transform', `translate(${(cursor % spec.cols) * CELL} ${Math.floor(cursor / spec.cols) * CELL})`);
    where.textContent = `Cursor: ${describe(cursor)}.`;
    setIfIdle(rowsIn, spec.rows);
    setIfIdle(colsIn, spec.cols);
    setIfIdle(gammaIn, spec.gamma);
    setIfIdle(stepIn, spec.step_reward);
    undoBtn.disabled = undo.length === 0;
    redoBtn.disabled = redo.length === 0;
  }

  function describe(i) {
    const r = Math.floor(i / spec.cols);
    const c = i % spec.cols;
    const role = roles[i];
    const what = role === 'wall' ? 'wall' : role === 'swapped' ? 'swapped cell' : role ? `terminal ${terminalText(role)}` : 'open';
    const start = r === spec.start[0] && c === spec.start[1] ? ', start' : '';
    return `cell (${r}, ${c}), ${what}${start}`;
  }

  function setIfIdle(input, value) {
    if (document.activeElement === input) return;
    const v = Number.isFinite(value) ? String(value) : '';
    if (input.value !== v) input.value = v;
  }

  // ---- input --------------------------------------------------------------------------

  function pick(name) {
    tool = name;
    toolButtons.forEach((b) => b.setAttribute('aria-pressed', String(b.dataset.tool === name)));
    terminalBox.classList.toggle('pg-ed-off', name !== 'terminal');
  }

  function cellAt(e) {
    const m = svg.getScreenCTM();
    if (!m) return -1;
    const p = new DOMPoint(e.clientX, e.clientY).matrixTransform(m.inverse());
    const c = Math.floor(p.x / CELL);
    const r = Math.floor(p.y / CELL);
    if (r < 0 || c < 0 || r >= spec.rows || c >= spec.cols) return -1;
    return r * spec.cols + c;
  }

  svg.addEventListener('pointerdown', (e) => {
    if (e.button !== 0 || !spec) return;
    const i = cellAt(e);
    if (i < 0) return;
    e.preventDefault();
    svg.focus({ preventScroll: true });
    svg.setPointerCapture?.(e.pointerId);
    stroke = { before: text(), last: i };
    cursor = i;
    paint(i);
    draw();
  });
  svg.addEventListener('pointermove', (e) => {
    if (!stroke) return;
    const i = cellAt(e);
    if (i < 0 || i === stroke.last) return;
    stroke.last = i;
    cursor = i;
    paint(i);
    draw();
  });
  const endStroke = () => {
    if (!stroke) return;
    const { before } = stroke;
    stroke = null;
    commit(before);
  };
  svg.addEventListener('pointerup', endStroke);
  svg.addEventListener('pointercancel', endStroke);
  svg.addEventListener('lostpointercapture', endStroke);

  svg.addEventListener('keydown', (e) => {
    if (!spec || e.ctrlKey || e.metaKey || e.altKey) return;
    let r = Math.floor(cursor / spec.cols);
    let c = cursor % spec.cols;
    if (e.key === 'ArrowUp') r = Math.max(0, r - 1);
    else if (e.key === 'ArrowDown') r = Math.min(spec.rows - 1, r + 1);
    else if (e.key === 'ArrowLeft') c = Math.max(0, c - 1);
    else if (e.key === 'ArrowRight') c = Math.min(spec.cols - 1, c + 1);
    else if (e.key === 'Home') c = 0;
    else if (e.key === 'End') c = spec.cols - 1;
    else if (e.key === ' ' || e.key === 'Enter') {
      e.preventDefault();
      e.stopPropagation();
      edit(() => paint(cursor));
      return;
    } else return;
    e.preventDefault();
    e.stopPropagation();
    cursor = r * spec.cols + c;
    draw();
  });

  // Undo and Redo while the focus is in the editor (a text field keeps its own).
  el.addEventListener('keydown', (e) => {
    if (!(e.ctrlKey || e.metaKey) || e.altKey || e.key.toLowerCase() !== 'z' && e.key.toLowerCase() !== 'y') return;
    if (e.target instanceof HTMLInputElement && e.target.type === 'text') return;
    e.preventDefault();
    e.stopPropagation();
    history(e.shiftKey || e.key.toLowerCase() === 'y' ? 1 : -1);
  });

  const whole = (input, lo, hi) => {
    const v = Number(input.value);
    return input.value.trim() !== '' && Number.isInteger(v) && v >= lo && v <= hi ? v : null;
  };
  const onSize = () => {
    const rows = whole(rowsIn, 1, MAX_SIDE);
    const cols = whole(colsIn, 1, MAX_SIDE);
    if (rows === null || cols === null) {
      problem = { message: `rows and columns must each be a whole number from 1 to ${MAX_SIDE}`, cell: null };
      say.textContent = `This size cannot be used: ${problem.message}.`;
      say.hidden = false;
      return;
    }
    edit(() => resize(rows, cols));
  };
  rowsIn.addEventListener('change', onSize);
  colsIn.addEventListener('change', onSize);
  const onNumber = (input, key, label) => () => {
    // A number goes to the core, which says what range it takes; an empty field, or text a
    // number field cannot read ("Infinity", "1e400"), is refused here in words (JSON would
    // carry it as null), and the world stays as it was.
    const raw = input.value.trim();
    const v = Number(raw);
    if (raw === '' || !Number.isFinite(v)) {
      const what = input.validity?.badInput || raw !== '' ? 'is not a finite number' : 'is empty';
      fail(`${label} ${what}; it takes a number, and the world stays as it was`);
      return;
    }
    edit(() => {
      spec[key] = v;
    });
  };
  gammaIn.addEventListener('change', onNumber(gammaIn, 'gamma', 'Gamma'));
  stepIn.addEventListener('change', onNumber(stepIn, 'step_reward', 'Step reward'));

  // ---- files --------------------------------------------------------------------------

  function download() {
    if (!spec) return;
    onSave(new Blob([`${text()}\n`], { type: 'application/json' }));
  }

  async function openFile(file) {
    if (file.size > MAX_WORLD_FILE_BYTES) return fail(`that file is ${file.size} bytes; a world file is at most 4 MiB, so the world stays as it was`);
    let body;
    try {
      body = await file.text();
    } catch (e) {
      return fail(`that file could not be read: ${e instanceof Error ? e.message : e}`);
    }
    const out = core.checkWorld(body);
    if (!out.ok) return fail(`that file is not a world pglab can run, so the world stays as it was: ${out.message.replace(/^invalid world: /, '')}`);
    const before = text();
    load(out.world);
    commit(before);
  }

  // ---- the widget's side ----------------------------------------------------------------

  function setOpen(on) {
    open = Boolean(on);
    toggle.setAttribute('aria-pressed', String(open));
    el.hidden = !open;
    onToggle(open);
    if (open) {
      sync(true);
      draw();
    }
  }

  let onToggle = () => {};
  let readRun = () => null;

  /**
   * The run's world changed (a preset, a link, the World menu) or the editor opens: the
   * draft follows it unless it is the world the editor itself handed over.
   */
  function sync(force = false) {
    const json = readRun();
    if (!json || json === applied) {
      if (force && !spec && json) load(json);
      return;
    }
    if (spec && !force) undo.push(text());
    else undo = [];
    redo = [];
    applied = json;
    load(json);
    problem = null;
    draw();
  }

  pick(tool);
  return {
    toggle,
    el,
    get open() {
      return open;
    },
    setOpen,
    /** `onToggle(open)`: the widget shows the editor's grid in place of the run's. */
    connect(hooks) {
      onToggle = hooks.onToggle ?? onToggle;
      readRun = hooks.readRun ?? readRun;
    },
    sync,
  };
}
