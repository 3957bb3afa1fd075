// The demo page: loads the sweephand package exactly as a user would, poses
// the hand with the presets, and draws it with ./renderer.js. Overlays show
// the palm-control surface, the collision spheres and palm planes, and the
// contacts; a ball can be put on the palm for the hand to grasp.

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
  /** Which overlays are shown (the checkboxes under the header). */
  overlays: { palm: false, spheres: false, planes: false, contacts: false },
  /** The grasped ball, `{ id, center, radius }`, or null. */
  ball: null,
  /** How many contacts the contacts overlay draws now (0 when it is off). */
  contactsDrawn: 0,
  /** How many contacts the last update() found. */
  contactCount: 0,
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
  uploadOverlays();
}

// ---- overlays ---------------------------------------------------------------

const BALL_RADIUS = 0.035;
const BALL_GAP = 0.004; // above the palm before the grasp
const COLORS = {
  palmGrid: [0.45, 0.3, 0.85, 0.8],
  palmPoint: [0.45, 0.3, 0.85, 1],
  palmMoving: [1.0, 0.62, 0.1, 1],
  sphere: [0.3, 0.72, 0.86, 1],
  jointSphere: [1.0, 0.74, 0.18, 1],
  plane: [0.3, 0.78, 0.42, 0.22],
  planeNormal: [0.08, 0.4, 0.16, 0.9],
  contact: [1.0, 0.1, 0.08, 1],
  contactNormal: [1.0, 0.9, 0.1, 1],
};

/** Packs rows of numbers into one Float32Array. */
function pack(rows, stride) {
  const out = new Float32Array(rows.length * stride);
  rows.forEach((r, i) => out.set(r, i * stride));
  return out;
}

/** Builds the overlays that are switched on from the hand as last updated. */
function uploadOverlays() {
  const hand = state.hand;
  const on = state.overlays;
  const under = { spheres: [], discs: [], lines: [], points: [] };
  const top = { discs: [], lines: [], points: [] };
  const contacts = hand.contacts();
  state.contactCount = contacts.length / 9;
  if (on.palm) {
    const d = hand.palmSurfaceDebug();
    const n = d.samples;
    const p = (i, j) => Array.from(d.surface.subarray(3 * (i * n + j), 3 * (i * n + j) + 3));
    for (let i = 0; i < n; i++) {
      for (let j = 0; j + 1 < n; j++) {
        under.lines.push([...p(i, j), ...p(i, j + 1), ...COLORS.palmGrid, 1.5]);
        under.lines.push([...p(j, i), ...p(j + 1, i), ...COLORS.palmGrid, 1.5]);
      }
    }
    for (let k = 0; k < d.points.length / 3; k++) {
      const moving = d.moving[k] === 1;
      under.points.push([...d.points.subarray(3 * k, 3 * k + 3), ...(moving ? COLORS.palmMoving : COLORS.palmPoint), moving ? 9 : 6]);
    }
  }
  if (on.spheres || on.planes) {
    const d = hand.collisionDebug();
    if (on.spheres) {
      for (let k = 0; k < d.spheres.length / 4; k++) {
        under.spheres.push([...d.spheres.subarray(4 * k, 4 * k + 4), ...(d.jointSpheres[k] ? COLORS.jointSphere : COLORS.sphere)]);
      }
    }
    if (on.planes) {
      for (let k = 0; k < d.planes.length / 7; k++) {
        const q = d.planes.subarray(7 * k, 7 * k + 7);
        // On top: they lie on the skin, and would show through it in patches.
        top.discs.push([...q, ...COLORS.plane]);
        const tip = [0, 1, 2].map((i) => q[i] + q[3 + i] * 0.008);
        top.lines.push([q[0], q[1], q[2], ...tip, ...COLORS.planeNormal, 1.5]);
      }
    }
  }
  if (on.contacts) {
    for (let k = 0; k < contacts.length / 9; k++) {
      const c = contacts.subarray(9 * k, 9 * k + 9);
      const tip = [0, 1, 2].map((i) => c[i] + c[3 + i] * 0.01);
      top.lines.push([c[0], c[1], c[2], ...tip, ...COLORS.contactNormal, 2.5]);
      top.points.push([c[0], c[1], c[2], ...COLORS.contact, 9]);
    }
  }
  state.contactsDrawn = on.contacts ? contacts.length / 9 : 0;
  const S = { spheres: 8, discs: 11, lines: 11, points: 8 };
  const packAll = (layer) => Object.fromEntries(Object.entries(layer).map(([k, rows]) => [k, pack(rows, S[k])]));
  renderer.setOverlays({ under: packAll(under), top: packAll(top), xray: on.palm || on.spheres });
}

function setOverlay(name, on) {
  if (!(name in state.overlays)) throw new Error(`unknown overlay ${JSON.stringify(name)}`);
  state.overlays[name] = Boolean(on);
  const box = document.querySelector(`[data-overlay="${name}"]`);
  if (box) box.checked = Boolean(on);
  uploadOverlays();
  updateStatus();
  requestRedraw();
}

/** Where a ball rests on the palm: the palm surface's centre and its normal, toward the palm side. */
function palmRest(hand) {
  const d = hand.palmSurfaceDebug();
  const n = d.samples;
  const m = (n - 1) >> 1;
  const p = (i, j) => Array.from(d.surface.subarray(3 * (i * n + j), 3 * (i * n + j) + 3));
  const center = p(m, m);
  const du = p(m + 1, m).map((x, k) => x - p(m - 1, m)[k]);
  const dv = p(m, m + 1).map((x, k) => x - p(m, m - 1)[k]);
  let normal = [du[1] * dv[2] - du[2] * dv[1], du[2] * dv[0] - du[0] * dv[2], du[0] * dv[1] - du[1] * dv[0]];
  const len = Math.hypot(...normal) || 1;
  normal = normal.map((x) => x / len);
  // The cross product's sign flips with the hand's side (and a file's
  // conventions): the palm's tangent planes face out of the palm, so follow them.
  const planes = hand.collisionDebug().planes;
  let facing = 0;
  for (let k = 0; k < planes.length; k += 7) {
    facing += normal[0] * planes[k + 3] + normal[1] * planes[k + 4] + normal[2] * planes[k + 5];
  }
  if (facing < 0) normal = normal.map((x) => -x);
  return { center, normal };
}

/** Puts a ball on the open palm and grasps it, or takes it away and restores the pose. */
function setBall(on) {
  on = Boolean(on);
  const hand = state.hand;
  const box = $('ball');
  if (box) box.checked = on;
  if (on === Boolean(state.ball)) return;
  const names = hand.dofNames();
  if (on) {
    const saved = { angles: names.map((n) => hand.angle(n)), preset: state.preset };
    // Set on the open palm first, as one would put a ball in a hand; the
    // grasp then closes every digit onto it.
    if (hand.presetNames().includes('flat')) {
      hand.setPreset('flat');
      hand.update();
    }
    const { center, normal } = palmRest(hand);
    const c = center.map((x, k) => x + normal[k] * (BALL_RADIUS + BALL_GAP));
    const id = hand.addSphere(c, BALL_RADIUS);
    try {
      hand.grasp(id);
    } catch (err) {
      hand.removeObject(id);
      names.forEach((n, i) => hand.setAngle(n, saved.angles[i]));
      hand.update();
      throw err;
    }
    state.ball = { id, center: c, radius: BALL_RADIUS, saved };
    state.preset = null;
    renderer.setBall(c, BALL_RADIUS);
  } else {
    const { id, saved } = state.ball;
    state.ball = null;
    hand.removeObject(id);
    names.forEach((n, i) => hand.setAngle(n, saved.angles[i]));
    state.preset = saved.preset;
    renderer.setBall(null);
  }
  timedUpdate();
  uploadPose();
  markPreset();
  updateStatus();
  requestRedraw();
}

/** Drops the ball without touching the pose (a preset or a new hand replaces it). */
function dropBall() {
  if (!state.ball) return;
  try {
    state.hand.removeObject(state.ball.id);
  } catch {
    // the hand that held it is gone
  }
  state.ball = null;
  $('ball').checked = false;
  renderer.setBall(null);
}

const OPTIONS = ['foldAtJoints', 'resolveCollisions'];

function setOption(name, on) {
  if (!OPTIONS.includes(name)) throw new Error(`unknown option ${JSON.stringify(name)}`);
  state.hand.setOption(name, Boolean(on));
  const box = document.querySelector(`[data-option="${name}"]`);
  if (box) box.checked = Boolean(on);
  timedUpdate();
  uploadPose();
  updateStatus();
  requestRedraw();
}

function timedUpdate() {
  const t0 = performance.now();
  state.hand.update();
  state.updateMs = performance.now() - t0;
}

function markPreset() {
  for (const b of presetsEl.querySelectorAll('button')) {
    b.setAttribute('aria-pressed', String(b.dataset.preset === state.preset));
  }
}

function setHand(hand, source) {
  const old = state.hand;
  dropBall(); // it belonged to the old hand
  state.hand = hand;
  state.source = source;
  // A new hand starts at rest.
  state.preset = hand.presetNames().includes('rest') ? 'rest' : null;
  if (old && old !== hand) old.free();
  // Keep the collision switches as the visitor set them.
  let changed = false;
  for (const name of OPTIONS) {
    const want = document.querySelector(`[data-option="${name}"]`)?.checked ?? true;
    if (Boolean(hand.getOption(name)) !== want) {
      hand.setOption(name, want);
      changed = true;
    }
  }
  if (changed) hand.update();
  // Stand the hand up for display (files come in their author's frame).
  const model = uprightFrame(hand.jointPositions(), hand.side) ?? undefined;
  renderer.setMesh(hand.indices(), hand.positions(), hand.normals(), model);
  renderer.frameMesh();
  uploadOverlays();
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
  dropBall(); // a new pose lets go of the ball
  hand.setPreset(name);
  timedUpdate();
  state.preset = name;
  uploadPose();
  markPreset();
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
  const n = state.contactCount;
  parts.push(` · ${n} contact${n === 1 ? '' : 's'}`);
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

for (const box of document.querySelectorAll('[data-overlay]')) {
  box.addEventListener('change', () => run(() => setOverlay(box.dataset.overlay, box.checked)));
}
for (const box of document.querySelectorAll('[data-option]')) {
  box.addEventListener('change', () => run(() => setOption(box.dataset.option, box.checked)));
}
$('ball').addEventListener('change', (ev) =>
  run(async () => {
    try {
      setBall(ev.target.checked);
    } finally {
      ev.target.checked = Boolean(state.ball); // shows what is, even after an error
    }
  }),
);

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
    updateStatus();
    requestRedraw();
  };
  // Overlays (`palm`, `spheres`, `planes`, `contacts`), the ball, and the
  // collision switches (`foldAtJoints`, `resolveCollisions`), as the
  // checkboxes set them.
  state.setOverlay = setOverlay;
  state.setBall = setBall;
  state.setOption = setOption;
  resolutionEl.value = '7500';
  // What a reload may have left checked: the page starts plain.
  for (const box of document.querySelectorAll('[data-overlay], #ball')) box.checked = false;
  for (const box of document.querySelectorAll('[data-option]')) box.checked = true;
  setHand(Hand.default({ side: 'right' }), 'default');
}

start().catch((err) => {
  console.warn(err);
  showError(err);
});
