// The demo page: a thin shell around the package's `Viewer`, loaded exactly
// as a user would load it. The viewer draws the hand and handles the pointer
// (drag joints, orbit, sketch palm lines); this file builds the panels
// (presets, sliders, overlays), keeps the URL fragment in step with the
// pose, and loads and exports files.
//
// The fragment is `#<state>` (Hand.encodeState: pose and palm lines), with
// `&hand=left` for a left hand. It is data: it is decoded by the package,
// never put into the page as HTML.

import init, { Hand, Viewer } from '../pkg/index.js';

const $ = (id) => document.getElementById(id);
const canvas = $('view');
const statusEl = $('status');
const errorEl = $('error');
const toastEl = $('toast');
const loadingEl = $('loading');
const presetsEl = $('presets');
const slidersEl = $('sliders');
const resolutionEl = $('resolution');
const sideEl = $('side');

const DEG = 180 / Math.PI;

/** What tests (and curious people in the console) can look at. */
const state = {
  hand: null,
  viewer: null,
  ready: false,
  lastError: null,
  /** The preset last chosen, until the pose is edited otherwise. */
  preset: null,
  source: 'default',
  /** How many contacts the contacts overlay shows now (0 when it is off). */
  contactsDrawn: 0,
  get frames() {
    return state.viewer ? state.viewer.frames : 0;
  },
  /** The ball, `{ id, center, radius }`, or null. */
  get ball() {
    return state.viewer?.ball ?? null;
  },
};
window.__sweephand = state;

// ---- messages ---------------------------------------------------------------

function showError(err) {
  const message = err instanceof Error ? err.message : String(err);
  state.lastError = message;
  errorEl.textContent = message; // text, never HTML: messages can quote file contents
  errorEl.hidden = false;
}

function clearError() {
  state.lastError = null;
  errorEl.hidden = true;
  errorEl.textContent = '';
}

let toastTimer = 0;
function toast(text) {
  toastEl.textContent = text;
  toastEl.hidden = false;
  clearTimeout(toastTimer);
  toastTimer = setTimeout(() => (toastEl.hidden = true), 2200);
}

function setLoading(text) {
  loadingEl.hidden = !text;
  if (text) $('loading-text').textContent = text;
}

/** Runs a UI action, showing any error in the page instead of losing it. */
async function run(action) {
  try {
    clearError();
    await action();
  } catch (err) {
    console.warn(err);
    showError(err);
  }
}

// ---- the URL fragment -------------------------------------------------------

/** Splits a fragment into the state string and the hand's side. Throws for what is not ours. */
export function parseFragment(hash) {
  const text = hash.replace(/^#/, '');
  if (!text) return null;
  const [encoded, ...rest] = text.split('&');
  let side = 'right';
  for (const part of rest) {
    const [k, v] = part.split('=');
    if (k === 'hand' && (v === 'left' || v === 'right')) side = v;
    else throw new Error(`the link's "${part.slice(0, 40)}" is not understood`);
  }
  return { encoded, side };
}

function fragmentFor(hand) {
  return `#${hand.encodeState()}${hand.side === 'left' ? '&hand=left' : ''}`;
}

let fragmentTimer = 0;
let lastFragment = '';
/** Keeps the fragment holding the state, replacing (not pushing) history entries, a few times a second at most. */
function scheduleFragment() {
  if (fragmentTimer) return;
  fragmentTimer = setTimeout(() => {
    fragmentTimer = 0;
    writeFragment();
  }, 150);
}

function writeFragment() {
  if (!state.hand) return;
  const f = fragmentFor(state.hand);
  if (f === lastFragment && location.hash === f) return;
  lastFragment = f;
  history.replaceState(null, '', f);
}

// ---- panels -----------------------------------------------------------------

const sliders = new Map(); // DOF name -> { input, out }

function groupOf(name) {
  return name.split('.')[0];
}

function buildSliders() {
  const hand = state.hand;
  slidersEl.replaceChildren();
  sliders.clear();
  let group = null;
  for (const name of hand.dofNames()) {
    if (groupOf(name) !== group?.dataset.finger) {
      group = document.createElement('fieldset');
      group.className = 'finger';
      group.dataset.finger = groupOf(name);
      const legend = document.createElement('legend');
      legend.textContent = groupOf(name);
      group.append(legend);
      slidersEl.append(group);
    }
    const [lo, hi] = hand.limits(name);
    const row = document.createElement('label');
    row.className = 'dof';
    const label = document.createElement('span');
    label.className = 'dof-name';
    label.textContent = name.split('.').slice(1).join(' ');
    const input = document.createElement('input');
    input.type = 'range';
    input.min = String(lo * DEG);
    input.max = String(hi * DEG);
    input.step = '0.5';
    input.dataset.dof = name;
    input.dataset.testid = `slider-${name}`;
    input.setAttribute('aria-label', name);
    const out = document.createElement('output');
    out.className = 'dof-value';
    input.addEventListener('input', () =>
      run(() => {
        state.viewer.setAngle(name, Number(input.value) / DEG);
        state.preset = null;
        markPreset();
      }),
    );
    input.addEventListener('change', () => state.viewer.commit()); // let go: the next drag is its own undo step
    row.append(label, input, out);
    group.append(row);
    sliders.set(name, { input, out });
  }
  syncSliders();
}

function syncSliders() {
  const hand = state.hand;
  for (const [name, { input, out }] of sliders) {
    const deg = hand.angle(name) * DEG;
    if (document.activeElement !== input) input.value = String(deg);
    out.textContent = `${Math.round(deg)}°`;
  }
}

function buildPresets() {
  presetsEl.replaceChildren();
  for (const name of state.hand.presetNames()) {
    const b = document.createElement('button');
    b.type = 'button';
    b.textContent = name;
    b.dataset.preset = name;
    b.dataset.testid = `preset-${name}`;
    b.addEventListener('click', () => run(() => applyPreset(name)));
    presetsEl.append(b);
  }
  markPreset();
}

function markPreset() {
  for (const b of presetsEl.querySelectorAll('button')) {
    b.setAttribute('aria-pressed', String(b.dataset.preset === state.preset));
  }
}

function applyPreset(name) {
  state.viewer.setPreset(name);
  state.preset = name;
  presetAngles = null;
  $('ball').checked = false;
  markPreset();
}

function syncEditButtons() {
  $('undo').disabled = !state.viewer.canUndo;
  $('redo').disabled = !state.viewer.canRedo;
}

function updateStatus() {
  const h = state.hand;
  const v = state.viewer;
  const count = document.createElement('span');
  count.dataset.testid = 'vertex-count';
  count.textContent = h.vertexCount.toLocaleString('en');
  const ms = document.createElement('span');
  ms.dataset.testid = 'update-ms';
  ms.textContent = v.updateMs.toFixed(2);
  const contacts = h.contacts().length / 9;
  state.contactsDrawn = v.overlay('contacts') ? contacts : 0;
  statusEl.replaceChildren(
    count,
    ` vertices · ${h.triangleCount.toLocaleString('en')} triangles · ${h.side} hand (${state.source}) · `,
    `${contacts} contact${contacts === 1 ? '' : 's'} · update() `,
    ms,
    ' ms',
  );
}

/** The angles the chosen preset ended at: an edit away from them unmarks it. */
let presetAngles = null;
const currentAngles = () => state.hand.dofNames().map((n) => state.hand.angle(n));

function trackPreset() {
  if (state.viewer.animating || !state.preset) return;
  const now = currentAngles();
  if (!presetAngles) {
    presetAngles = now; // the preset's animation just ended here
  } else if (now.some((a, i) => Math.abs(a - presetAngles[i]) > 1e-6)) {
    state.preset = null;
    presetAngles = null;
    markPreset();
  }
}

/** After every frame in which the hand changed. */
function onHandChanged() {
  // For the benchmark of the first drawn frame (ms after navigation).
  state.firstFrameMs ??= performance.now();
  trackPreset();
  syncSliders();
  syncEditButtons();
  updateStatus();
  scheduleFragment();
}

// ---- the hand ---------------------------------------------------------------

const OPTIONS = ['foldAtJoints', 'resolveCollisions', 'keepVolume', 'relaxCrumples'];

function setOption(name, on) {
  if (!OPTIONS.includes(name)) throw new Error(`unknown option ${JSON.stringify(name)}`);
  state.hand.setOption(name, Boolean(on));
  const box = document.querySelector(`[data-option="${name}"]`);
  if (box) box.checked = Boolean(on);
}

function setOverlay(name, on) {
  state.viewer.setOverlay(name, Boolean(on));
  const box = document.querySelector(`[data-overlay="${name}"]`);
  if (box) box.checked = Boolean(on);
  updateStatus();
}

function setBall(on) {
  try {
    state.viewer.setBall(Boolean(on));
    if (on) state.preset = null;
    markPreset();
  } finally {
    $('ball').checked = Boolean(state.viewer.ball);
  }
}

const METHODS = ['sweep', 'lbs', 'dqs'];
let method = 'sweep';

/** The sweeps, or a skinning baseline for comparison. */
function setMethod(name) {
  if (!METHODS.includes(name)) throw new Error(`unknown method ${JSON.stringify(name)}`);
  state.hand.setMethod(name);
  method = name;
  for (const b of document.querySelectorAll('[data-method]')) b.setAttribute('aria-pressed', String(b.dataset.method === name));
}

function setMode(mode) {
  state.viewer.mode = mode;
  $('mode-pose').setAttribute('aria-pressed', String(mode === 'pose'));
  $('mode-sketch').setAttribute('aria-pressed', String(mode === 'sketch'));
  document.body.dataset.mode = mode;
  $('hint-text').textContent =
    mode === 'sketch'
      ? 'draw on the palm: add a line · click a line: erase · drag off the palm: turn'
      : 'drag a handle: bend · drag: turn · right-drag: pan · wheel: zoom';
  if (mode === 'sketch') state.viewer.facePalm();
}

/** Shows a new hand; the previous one is freed. */
function setHand(hand, source) {
  const old = state.hand;
  state.hand = hand;
  state.source = source;
  state.preset = 'rest';
  presetAngles = null;
  for (const name of OPTIONS) {
    const want = document.querySelector(`[data-option="${name}"]`)?.checked ?? true;
    hand.setOption(name, want);
  }
  hand.setMethod(method);
  if (state.viewer) {
    state.viewer.setHand(hand);
  } else {
    const overlays = [...document.querySelectorAll('[data-overlay]')].filter((b) => b.checked).map((b) => b.dataset.overlay);
    state.viewer = new Viewer(canvas, hand, { overlays });
    state.viewer.onChange(onHandChanged);
  }
  if (old && old !== hand) old.free();
  $('ball').checked = false;
  sideEl.value = hand.side;
  buildPresets();
  buildSliders();
  syncEditButtons();
  updateStatus();
  scheduleFragment();
}

function defaultHand(side) {
  return Hand.default({ side, resolution: Number(resolutionEl.value) });
}

/**
 * A hand from a file's bytes by its kind: a .glb (rigged, or fitted when it
 * has no skin), an .obj or an .stl (the skeleton found from the mesh). The
 * name's extension decides; without one, the bytes do.
 */
function handFromFile(name, bytes) {
  const ext = /\.([a-z0-9]+)$/i.exec(name)?.[1]?.toLowerCase();
  const head = new TextDecoder().decode(bytes.subarray(0, 5));
  const kind = ext ?? (head.startsWith('glTF') ? 'glb' : head.startsWith('solid') ? 'stl' : 'obj');
  if (kind === 'glb' || kind === 'gltf') return Hand.fromGlb(bytes);
  if (kind === 'stl') return Hand.fromStl(bytes);
  if (kind === 'obj') return Hand.fromObj(new TextDecoder().decode(bytes));
  throw new Error(`.${kind} files are not hands this page reads: load a .glb, .obj or .stl`);
}

/** Loads a hand from a file; on failure the previous hand stays. */
async function loadFile(file) {
  setLoading(`Loading ${file.name}…`);
  try {
    const bytes = new Uint8Array(await file.arrayBuffer());
    // Throws before anything changes when the file is not a usable hand.
    const hand = handFromFile(file.name, bytes);
    setHand(hand, file.name);
    toast(`Loaded ${file.name}: ${hand.vertexCount.toLocaleString('en')} vertices`);
  } catch (err) {
    throw new Error(`${file.name}: ${err instanceof Error ? err.message : err}`);
  } finally {
    setLoading(null);
  }
}

function download(bytes, name) {
  const url = URL.createObjectURL(new Blob([bytes], { type: 'model/gltf-binary' }));
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

// ---- controls -------------------------------------------------------------

sideEl.addEventListener('change', () => run(() => setHand(defaultHand(sideEl.value), 'default')));
resolutionEl.addEventListener('change', () =>
  run(() => {
    // The pose and lines carry over to the new mesh.
    const keep = state.hand.encodeState();
    const hand = defaultHand(state.hand.side);
    hand.decodeState(keep);
    setHand(hand, 'default');
  }),
);

$('glb-input').addEventListener('change', (ev) => {
  const input = ev.target;
  const file = input.files?.[0];
  if (!file) return;
  run(() => loadFile(file)).finally(() => {
    input.value = ''; // choosing the same file again fires change again
  });
});

const stage = $('stage');
const dropHint = $('drop-hint');
stage.addEventListener('dragover', (ev) => {
  if (![...(ev.dataTransfer?.types ?? [])].includes('Files')) return;
  ev.preventDefault();
  dropHint.hidden = false;
});
stage.addEventListener('dragleave', (ev) => {
  if (ev.target === stage || ev.target === dropHint) dropHint.hidden = true;
});
stage.addEventListener('drop', (ev) => {
  ev.preventDefault();
  dropHint.hidden = true;
  const file = ev.dataTransfer?.files?.[0];
  if (file) run(() => loadFile(file));
});

$('export').addEventListener('click', () =>
  run(() => {
    const base = state.source === 'default' ? 'sweephand' : state.source.replace(/\.(glb|obj|stl)$/i, '');
    download(state.hand.toGlb({ skinned: true }), `${base}-${state.preset ?? 'posed'}.glb`);
  }),
);

$('copy-link').addEventListener('click', () =>
  run(async () => {
    writeFragment();
    const url = location.href;
    try {
      await navigator.clipboard.writeText(url);
      toast('Link copied');
    } catch {
      // No clipboard (an insecure origin, or permission refused): show it to copy by hand.
      window.prompt('Copy this link:', url);
    }
  }),
);

$('undo').addEventListener('click', () => run(() => state.viewer.undo()));
$('redo').addEventListener('click', () => run(() => state.viewer.redo()));
document.addEventListener('keydown', (ev) => {
  if (!state.viewer || ev.target instanceof HTMLInputElement || ev.target instanceof HTMLSelectElement) return;
  const mod = ev.ctrlKey || ev.metaKey;
  const key = ev.key.toLowerCase();
  if (mod && key === 'z') {
    ev.preventDefault();
    run(() => (ev.shiftKey ? state.viewer.redo() : state.viewer.undo()));
  } else if (mod && key === 'y') {
    ev.preventDefault();
    run(() => state.viewer.redo());
  }
});

$('mode-pose').addEventListener('click', () => run(() => setMode('pose')));
$('mode-sketch').addEventListener('click', () => run(() => setMode('sketch')));
$('clear-lines').addEventListener('click', () => run(() => state.viewer.clearLines()));

for (const box of document.querySelectorAll('[data-overlay]')) {
  box.addEventListener('change', () => run(() => setOverlay(box.dataset.overlay, box.checked)));
}
for (const box of document.querySelectorAll('[data-option]')) {
  box.addEventListener('change', () => run(() => setOption(box.dataset.option, box.checked)));
}
for (const b of document.querySelectorAll('[data-method]')) {
  b.addEventListener('click', () => run(() => setMethod(b.dataset.method)));
}
$('ball').addEventListener('change', (ev) => run(() => setBall(ev.target.checked)));
$('reset-view').addEventListener('click', () => state.viewer?.resetView());

window.addEventListener('error', (ev) => showError(ev.error ?? ev.message));
window.addEventListener('unhandledrejection', (ev) => showError(ev.reason));
// Someone edits the fragment by hand, or goes back to a link.
window.addEventListener('hashchange', () => {
  if (location.hash === lastFragment) return;
  run(() => restoreFragment(false));
});

/**
 * Applies the fragment to the page's hand; a bad one shows why and leaves
 * the hand as it is (at load: the default pose).
 */
function restoreFragment(atLoad) {
  let parsed;
  try {
    parsed = parseFragment(location.hash);
    if (!parsed) return;
    if (parsed.side !== state.hand.side) {
      const hand = defaultHand(parsed.side);
      hand.decodeState(parsed.encoded); // throws before the page changes
      setHand(hand, 'default');
    }
    state.viewer.setState(parsed.encoded);
    state.preset = null;
    markPreset();
  } catch (err) {
    lastFragment = '';
    writeFragment();
    const what = atLoad ? 'so the default pose is shown' : 'so the hand is left as it was';
    throw new Error(`This link's pose could not be read, ${what}. (${err instanceof Error ? err.message : err})`);
  }
}

// ---- start ----------------------------------------------------------------

async function start() {
  setLoading('Loading sweephand…');
  try {
    await init();
  } catch (err) {
    throw new Error(`could not load the sweephand package from /pkg/ (run \`npm run build\`): ${err.message}`);
  }
  setLoading('Building the hand…');
  // What a reload may have left checked: the page starts plain.
  for (const box of document.querySelectorAll('[data-overlay]')) box.checked = box.dataset.overlay === 'handles';
  for (const box of document.querySelectorAll('[data-option]')) box.checked = true;
  $('ball').checked = false;
  resolutionEl.value = '7500';
  let wanted = 'right';
  try {
    wanted = parseFragment(location.hash)?.side ?? 'right';
  } catch {
    // reported by restoreFragment below
  }
  setHand(defaultHand(wanted), 'default');
  await run(() => restoreFragment(true));
  setMode('pose');
  // Test hooks, as the controls do it.
  Object.assign(state, { setOverlay, setBall, setOption, setMode, setMethod, applyPreset, setHand: (h, s) => setHand(h, s ?? 'script') });
  await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
  setLoading(null);
  state.ready = true;
}

start().catch((err) => {
  setLoading(null);
  console.warn(err);
  showError(err);
});
