// The page's wiring: one scene (scene.js), the solver worker (client.js) and when to solve
// (solve.js), and the parts of the page by concern: the canvas and its tools (ui/canvas.js), the
// scene editor (ui/editor.js), the settings (ui/settings-panel.js), the results and plots
// (ui/results.js), files and sharing (ui/files.js), the QE console (ui/console.js) and its CAD
// view (ui/cad-view.js). They reach
// each other through `page`. All user text reaches the DOM through textContent or input values
// only; nothing is ever parsed as HTML.
import { SolverClient } from './client.js';
import { CODES, formatApiError, formatMs } from './protocol.js';
import { SCENES } from './scenes.js';
import { History } from './history.js';
import { Scene, blankProblem } from './scene.js';
import { SolveQueue } from './solve.js';
import { decodeFragment } from './state.js';
import { Canvas } from './ui/canvas.js';
import { QeConsole } from './ui/console.js';
import { CadView } from './ui/cad-view.js';
import { Editor } from './ui/editor.js';
import { Files } from './ui/files.js';
import { Results } from './ui/results.js';
import { ParamsPanel } from './ui/params-panel.js';
import { FamilyPanel } from './ui/family-panel.js';
import { SettingsPanel } from './ui/settings-panel.js';
import { $ } from './ui/dom.js';
import { toPixel as familyPixel } from './family.js';
import { parseRat, toText } from './rational.js';
import { stateAt } from './format.js';

const embed = decodeFragment(location.hash).embed;
if (embed) document.body.dataset.embed = '1';
const status = $('status');

const page = {
  scene: new Scene(structuredClone(SCENES[0].problem)),
  editTimer: 0,
  busyTimer: 0,
  /**
   * The scene changed: redraw and (live re-solve on) solve again, else mark the verdict out of
   * date. `scene: false` for what is not part of the scene but changes its solve (the work budget).
   */
  edited(kind, delay, { scene = true, key = null } = {}) {
    if (scene) page.files.unnameExample();
    // A member chosen in the parameter region belongs to the scene as it was.
    if (scene) page.family?.forget();
    // One undo step per edit; a drag's live moves are one step, recorded when it ends.
    if (scene && kind !== 'live') page.record(key);
    // Sliders show their parameters' values after any other edit (a typed coordinate, a drag).
    if (kind !== 'live' && !String(key ?? '').startsWith('slider') && page.params?.sliders.length) page.params.render();
    page.ws.render();
    clearTimeout(page.editTimer);
    if (!$('live').checked) { page.results.markOutOfDate(); return; }
    if (delay === 0) page.solver.request(kind);
    else page.editTimer = setTimeout(() => page.solver.request(kind), delay);
  },
  /** Another scene: every panel shows it; solved unless `solve` is false. */
  setProblem(p, { solve = true, hide = [] } = {}) {
    page.show(p, hide);
    page.params.reset();
    page.results.reset();
    page.ws.fitScene();
    $('formula-texts').replaceChildren();
    // Loading a scene is an edit too (an example picked by mistake is undone).
    page.record();
    // An edit's re-solve still waiting for its delay was for the scene this one replaces.
    clearTimeout(page.editTimer);
    if (solve) page.solver.request('full');
  },
  /** The panels and the canvas show problem `p` (hiding obstacles `hide`). */
  show(p, hide) {
    page.family?.forget();
    page.scene.load(p, { hide });
    page.ws.selected = -1;
    page.ws.selectedObstacle = -1;
    page.editor.render();
    page.settings.render();
    page.ws.invalidateRegions();
    page.updateSlice();
    page.params?.render();
  },
  // ----- undo and redo (history.js) ------------------------------------------------------------
  snapshot: () => JSON.stringify({ problem: page.scene.problem, hidden: [...page.scene.hidden].sort((a, b) => a - b) }),
  record(key = null) {
    if (page.history.record(page.snapshot(), { key })) page.updateHistory();
  },
  updateHistory() {
    $('undo').disabled = !page.history.canUndo();
    $('redo').disabled = !page.history.canRedo();
  },
  /** Undo (d = -1) or redo (d = 1): the scene as it was, solved again (or marked out of date). */
  step(d) {
    const state = d < 0 ? page.history.undo() : page.history.redo();
    if (state === null) return;
    const { problem, hidden } = JSON.parse(state);
    page.show(problem, hidden);
    page.updateHistory();
    page.files.unnameExample();
    status.textContent = d < 0 ? 'undone' : 'redone';
    if ($('live').checked) page.solver.request('full'); else page.results.markOutOfDate();
  },
  /** New scene: start and goal only, the settings kept; an edit (undo brings the old scene back). */
  newScene() {
    page.show(blankProblem(page.scene.problem), []);
    page.ws.fitScene();
    page.edited('full', 0);
  },
  updateSlice() {
    const { scene } = page;
    $('slice').hidden = scene.dimension() < 3;
    if (scene.dimension() >= 3) $('slice').textContent = `3-D scene: the canvas shows the ${scene.variables()[0]}–${scene.variables()[1]} plane; regions are cut at ${scene.variables()[2]} ≈ ${page.ws.host.zSlice().toFixed(2)} (the robot's height)`;
  },
  selectTab(which) {
    for (const [t, p] of [['tab-scene', 'panel-scene'], ['tab-qe', 'panel-qe']]) {
      const on = (which === 'qe') === (t === 'tab-qe');
      $(t).setAttribute('aria-selected', String(on));
      $(t).tabIndex = on ? 0 : -1;
      $(p).hidden = !on;
    }
    if (which === 'scene') { page.ws.sizeToBox(); page.ws.render(); page.results.renderPlots(); } else page.cadView?.draw();
  },
};

function updateButtons() {
  $('solve').disabled = !page.solver.ready;
  $('cancel').disabled = !page.solver.busy();
}

page.client = new SolverClient({
  onState(state, detail) {
    if (state === 'ready') {
      status.textContent = `ready · qeplan ${detail.version}`;
      if (!document.body.dataset.readyMs) document.body.dataset.readyMs = String(Math.round(performance.now()));
      // The worker's own time to fetch, compile and instantiate the module (bench/page.mjs).
      if (!document.body.dataset.wasmStartMs && Number.isFinite(detail.ms)) document.body.dataset.wasmStartMs = String(Math.round(detail.ms));
      document.body.dataset.ready = '1';
    } else if (state === 'loading') {
      status.textContent = 'loading the solver…';
    } else {
      status.textContent = formatApiError(detail);
    }
    // The boot worker (boot.js) may be ready already, and then this runs inside `new
    // SolverClient(...)`, before the queue exists: it reads the state when it is made.
    if (page.solver) { page.solver.setReady(state === 'ready'); updateButtons(); } else page.clientReady = state === 'ready';
  },
});

page.solver = new SolveQueue({
  client: page.client,
  build(kind) {
    // With the member chosen in the parameter region panel (family_parameters), if any.
    const request = { problem: page.family.requestProblem(page.scene.problem) };
    page.lastRequestProblem = request.problem; // read by the end-to-end tests
    const budget = page.settings.budget();
    if (budget) request.budget = budget;
    return { op: page.scene.solveOp(kind), request };
  },
  onStart(kind) {
    updateButtons();
    clearInterval(page.busyTimer);
    page.busyTimer = setInterval(() => {
      if (!page.solver.inflight) { status.dataset.busy = '0'; return; }
      status.dataset.busy = '1';
      status.textContent = `solving… ${formatMs(performance.now() - page.solver.inflight.t0)}`;
    }, 100);
    if (kind === 'full') page.results.setVerdict('busy', 'solving…', '');
  },
  onStop() {
    clearInterval(page.busyTimer);
    status.dataset.busy = '0';
  },
  onFail(failure, t0) {
    page.results.showError(failure);
    page.results.setTiming(`after ${formatMs(performance.now() - t0)}`);
    if (!page.solver.busy()) status.textContent = failure.code === CODES.cancelled ? 'cancelled · the solver was restarted' : 'ready';
  },
  onDone({ op, reply, ms, request, t0 }) {
    page.results.showResult(op, reply, request.problem);
    const total = performance.now() - t0;
    document.body.dataset.solveToPlotMs = total.toFixed(2);
    if (!document.body.dataset.firstVerdictMs) document.body.dataset.firstVerdictMs = String(Math.round(performance.now()));
    page.results.setTiming(`${reply.live ? 'live preview, ' : ''}solved in ${formatMs(ms)} · to the plot ${formatMs(total)}`);
    if (!page.solver.busy()) status.textContent = `ready · last solve ${formatMs(total)}`;
  },
  onSettled(seq) {
    document.body.dataset.solveSeq = String(seq);
    updateButtons();
  },
});
page.solver.setReady(Boolean(page.clientReady));

page.results = new Results(page);
page.editor = new Editor(page);
page.settings = new SettingsPanel(page);
page.canvas = new Canvas(page);
page.ws = page.canvas.ws;
page.files = new Files(page);
page.history = new History(page.snapshot());
page.console = new QeConsole(page);
page.cadView = new CadView(page);
page.params = new ParamsPanel(page);
page.family = new FamilyPanel(page);

// ----- tabs, in-page links, buttons and keys -------------------------------------------------
$('tab-scene').addEventListener('click', () => page.selectTab('scene'));
$('tab-qe').addEventListener('click', () => page.selectTab('qe'));
for (const t of ['tab-scene', 'tab-qe']) $(t).addEventListener('keydown', (e) => {
  if (e.key === 'ArrowRight' || e.key === 'ArrowLeft') { const to = t === 'tab-scene' ? 'qe' : 'scene'; page.selectTab(to); $(to === 'qe' ? 'tab-qe' : 'tab-scene').focus(); e.preventDefault(); }
});

// In-page links (skip link, verdict chip) must not replace a #scene= fragment in the address bar
// (a reload would then lose the shared scene): scroll and focus instead.
for (const a of document.querySelectorAll('a.skip, #verdict-chip')) a.addEventListener('click', (e) => {
  const target = document.getElementById(a.getAttribute('href').slice(1));
  if (!target) return;
  e.preventDefault();
  if (!target.hasAttribute('tabindex') && target.tabIndex < 0) target.tabIndex = -1;
  target.focus({ preventScroll: true });
  target.scrollIntoView({ block: 'nearest' });
});

const isTextField = (t) => t instanceof HTMLTextAreaElement || (t instanceof HTMLInputElement && ['text', 'number', 'search', ''].includes(t.type));
const cancel = () => { page.solver.dropQueued(); page.client.cancel(); };
$('solve').addEventListener('click', () => page.solver.request('full'));
$('new-scene').addEventListener('click', () => page.newScene());
$('undo').addEventListener('click', () => page.step(-1));
$('redo').addEventListener('click', () => page.step(1));
$('cancel').addEventListener('click', cancel);
$('live').addEventListener('change', () => { if ($('live').checked) page.solver.request('full'); });
document.addEventListener('keydown', (e) => {
  if (e.defaultPrevented) return;
  if (e.key === 'Enter' && (e.ctrlKey || e.metaKey) && !$('panel-scene').hidden) { e.preventDefault(); page.solver.request('full'); }
  // Ctrl+Z, Ctrl+Shift+Z, Ctrl+Y: the scene's undo and redo, except in a text field (its own undo).
  const z = e.key === 'z' || e.key === 'Z', y = e.key === 'y' || e.key === 'Y';
  if ((e.ctrlKey || e.metaKey) && !e.altKey && (z || y) && !$('panel-scene').hidden && !isTextField(e.target)) {
    e.preventDefault();
    page.step(z && !e.shiftKey ? -1 : 1);
  }
  if (e.key === 'Escape' && (page.solver.busy() || ((page.console.busy || page.cadView.busy) && !$('panel-qe').hidden))) { e.preventDefault(); cancel(); }
});

// A read-only hook for the end-to-end tests and the benchmark: world to CSS pixels of the canvas.
window.qeplanPage = Object.freeze({
  stats: () => ({ ...page.ws.stats }),
  handles: () => (page.ws.selectedObstacle >= 0 ? page.ws.host.handles(page.ws.selectedObstacle).map((h) => ({ id: h.id, at: [...h.at] })) : []),
  selectedObstacle: () => page.ws.selectedObstacle,
  canvasDecisions: () => (page.ws.result ? [...page.ws.result.decisions] : null),
  // The parameter region panel: the page pixel of parameter values (texts; null: the witness) and the member chosen.
  familyPixel: (values = null) => {
    const f = page.family, r = f.current?.region;
    const at = values ? values.map((v) => parseRat(String(v))) : f.witnessOf(f.current);
    if (!r || !at || at.some((v) => !v)) return null;
    const box = $('family-canvas').getBoundingClientRect();
    const [x, y] = familyPixel(f.box(), r, at);
    return [box.left + x, box.top + y];
  },
  familyPreview: () => (page.ws.preview ? { T: page.ws.preview.T, ok: page.ws.preview.ok, start: [page.ws.preview.pos[0][0], page.ws.preview.pos[1]?.[0] ?? 0] } : null),
  trajectoryAt: (t) => { const v = page.results.result?.view; const s = v ? stateAt(v, t) : null; return s ? { pos: s.pos, total: v.total } : null; },
  familyStrip: () => page.family.box(),
  lastRequestProblem: () => (page.lastRequestProblem ? structuredClone(page.lastRequestProblem) : null),
  familyChoice: () => (page.family.choice ? { segment: page.family.choice.segment, values: page.family.choice.values.map(toText) } : null),
  toScreen: (x, y) => { const r = $('workspace').getBoundingClientRect(); const v = page.ws.view; return [r.left + v.width / 2 + (x - v.cx) * v.scale, r.top + v.height / 2 - (y - v.cy) * v.scale]; },
});

// ----- start ---------------------------------------------------------------------------------
if (!page.files.loadFragment({ atStart: true })) page.files.loadDefault();
page.history.reset(page.snapshot()); // the scene the page opens with is where undo stops
page.updateHistory();
page.solver.start();
window.addEventListener('resize', () => page.results.renderPlots());
