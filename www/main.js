// The demo page: loads the sweephand package exactly as a user would, poses
// the hand with the presets, and draws it with ./renderer.js.

import init, { Hand } from '../pkg/index.js';
import { uprightFrame } from './math.js';
import { Renderer } from './renderer.js';

const $ = (id) => document.getElementById(id);
const canvas = $('view');
const statusEl = $('status');
const errorEl = $('error');
const presetsEl = $('presets');

/** What tests (and curious people in the console) can look at. */
const state = {
  hand: null,
  ready: false,
  lastError: null,
  frames: 0,
  preset: null,
  source: 'default',
  updateMs: null,
};
window.__sweephand = state;

let renderer = null;

function showError(err) {
  const message = err instanceof Error ? err.message : String(err);
  state.lastError = message;
  errorEl.textContent = message; // text, never HTML: messages can quote file contents
  errorEl.hidden = false;
}

function clearError() {
  state.lastError = null; // lastError is what the page shows, if anything
  errorEl.hidden = true;
  errorEl.textContent = '';
}

// ---- drawing, only when something changed ---------------------------------

let pending = false;
function requestRedraw() {
  if (pending || !renderer) return;
  pending = true;
  requestAnimationFrame(() => {
    pending = false;
    renderer.resize();
    renderer.draw();
    state.frames += 1;
    if (!state.ready && state.hand) state.ready = true;
  });
}

// ---- the hand ---------------------------------------------------------------

function uploadPose() {
  // Views into wasm memory go stale whenever the memory grows, so they are
  // taken again after every call into the module and used at once.
  renderer.updateVertices(state.hand.positions(), state.hand.normals());
}

function setHand(hand, source) {
  const old = state.hand;
  state.hand = hand;
  state.source = source;
  // A new hand starts at rest.
  state.preset = hand.presetNames().includes('rest') ? 'rest' : null;
  if (old && old !== hand) old.free();
  // Stand the hand up for display (files come in their author's frame).
  const model = uprightFrame(hand.jointPositions(), hand.side) ?? undefined;
  renderer.setMesh(hand.indices(), hand.positions(), hand.normals(), model);
  renderer.frameMesh();
  buildPresetButtons();
  for (const side of ['left', 'right']) {
    $(`side-${side}`).setAttribute('aria-pressed', String(hand.side === side));
  }
  state.updateMs = null;
  updateStatus();
  requestRedraw();
}

function applyPreset(name) {
  const hand = state.hand;
  hand.setPreset(name);
  const t0 = performance.now();
  hand.update();
  state.updateMs = performance.now() - t0;
  state.preset = name;
  uploadPose();
  for (const b of presetsEl.querySelectorAll('button')) {
    b.setAttribute('aria-pressed', String(b.dataset.preset === name));
  }
  updateStatus();
  requestRedraw();
}

function buildPresetButtons() {
  presetsEl.replaceChildren();
  for (const name of state.hand.presetNames()) {
    const b = document.createElement('button');
    b.type = 'button';
    b.textContent = name;
    b.dataset.preset = name;
    b.dataset.testid = `preset-${name}`;
    b.setAttribute('aria-pressed', String(state.preset === name));
    b.addEventListener('click', () => run(() => applyPreset(name)));
    presetsEl.append(b);
  }
}

function updateStatus() {
  const h = state.hand;
  const parts = [];
  const count = document.createElement('span');
  count.dataset.testid = 'vertex-count';
  count.textContent = String(h.vertexCount);
  const tris = `${h.triangleCount.toLocaleString('en')} triangles`;
  parts.push(count, ' vertices · ', tris, ` · ${h.side} hand (${state.source})`);
  parts.push(state.updateMs === null ? '' : ` · update() ${state.updateMs.toFixed(2)} ms`);
  statusEl.replaceChildren(...parts);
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

// ---- controls -------------------------------------------------------------

const resolutionEl = $('resolution');
const defaultHand = (side) => Hand.default({ side, resolution: Number(resolutionEl.value) });

for (const side of ['left', 'right']) {
  $(`side-${side}`).addEventListener('click', () =>
    run(() => {
      if (state.hand && state.hand.side === side && state.source === 'default') return;
      setHand(defaultHand(side), 'default');
    }),
  );
}

resolutionEl.addEventListener('change', () =>
  run(() => setHand(defaultHand(state.hand?.side ?? 'right'), 'default')),
);

$('glb-input').addEventListener('change', (ev) => {
  const input = ev.target;
  const file = input.files?.[0];
  if (!file) return;
  run(async () => {
    const bytes = new Uint8Array(await file.arrayBuffer());
    // On failure this throws before anything changes: the previous hand stays.
    const hand = Hand.fromGlb(bytes);
    setHand(hand, file.name);
  }).finally(() => {
    input.value = ''; // choosing the same file again fires change again
  });
});

$('reset-view').addEventListener('click', () => {
  renderer?.resetView();
  requestRedraw();
});

// Orbit by dragging, zoom with the wheel, double-click to reset.
let drag = null;
canvas.addEventListener('pointerdown', (ev) => {
  drag = { x: ev.clientX, y: ev.clientY, id: ev.pointerId };
  canvas.setPointerCapture(ev.pointerId);
  canvas.classList.add('dragging');
});
canvas.addEventListener('pointermove', (ev) => {
  if (!drag || ev.pointerId !== drag.id || !renderer) return;
  const dx = ev.clientX - drag.x;
  const dy = ev.clientY - drag.y;
  drag.x = ev.clientX;
  drag.y = ev.clientY;
  const s = (2 * Math.PI) / Math.max(400, canvas.clientWidth);
  renderer.orbit(-dx * s, dy * s);
  requestRedraw();
});
const endDrag = (ev) => {
  if (drag && ev.pointerId === drag.id) {
    drag = null;
    canvas.classList.remove('dragging');
  }
};
canvas.addEventListener('pointerup', endDrag);
canvas.addEventListener('pointercancel', endDrag);
canvas.addEventListener(
  'wheel',
  (ev) => {
    ev.preventDefault();
    renderer?.zoomBy(Math.exp(ev.deltaY * 0.0012));
    requestRedraw();
  },
  { passive: false },
);
canvas.addEventListener('dblclick', () => {
  renderer?.resetView();
  requestRedraw();
});

new ResizeObserver(() => requestRedraw()).observe(canvas);
// devicePixelRatio changes (zoom, moving to another screen) don't resize the element.
function watchDpr() {
  matchMedia(`(resolution: ${window.devicePixelRatio}dppx)`).addEventListener(
    'change',
    () => {
      requestRedraw();
      watchDpr();
    },
    { once: true },
  );
}
watchDpr();

window.addEventListener('error', (ev) => showError(ev.error ?? ev.message));
window.addEventListener('unhandledrejection', (ev) => showError(ev.reason));

// ---- start ----------------------------------------------------------------

async function start() {
  try {
    await init();
  } catch (err) {
    throw new Error(`could not load the sweephand package from /pkg/ (run \`npm run build\`): ${err.message}`);
  }
  renderer = new Renderer(canvas);
  // For tests and the console: the camera, and a redraw after changing the
  // hand directly (`__sweephand.hand.setOption(...)`, then `refresh()`).
  state.renderer = renderer;
  state.refresh = () => {
    state.hand.update();
    uploadPose();
    requestRedraw();
  };
  resolutionEl.value = '7500';
  setHand(Hand.default({ side: 'right' }), 'default');
}

start().catch((err) => {
  console.warn(err);
  showError(err);
});
