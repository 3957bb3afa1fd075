#!/usr/bin/env node
// The benchmark table (never a test): in one run, on the same meshes and the
// same pose sequence, the wasm package's update() with every feature on,
// with the sweeps alone, the crate's own LBS, and three.js's CPU skinning
// (SkinnedMesh.applyBoneTransform over every vertex); set-up costs; the
// .wasm size; the page's first frame in headless Chromium. Writes
// docs/benchmarks.md.
//
//   npm run build && npm run bench          (--quick: fewer rounds, no 120k mesh, no page)

import { spawnSync } from 'node:child_process';
import { readFileSync, writeFileSync } from 'node:fs';
import os from 'node:os';
import { dirname, join } from 'node:path';
import { performance } from 'node:perf_hooks';
import { fileURLToPath } from 'node:url';
import { gzipSync } from 'node:zlib';
import * as THREE from 'three';
import init, { Hand } from '../pkg/node.js';

const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..');
const QUICK = process.argv.includes('--quick');
const ROUNDS = QUICK ? 3 : 8;
const FRAMES = 120;
const WEBXR = join(ROOT, 'tests', 'fixtures', 'webxr-generic-hand-right.glb');

await init();

// ---- pose sequence ------------------------------------------------------------

/** flat → fist → victory → flat, FRAMES angle sets, from the hand's presets. */
function poseSequence(hand) {
  const names = hand.dofNames();
  const grab = (p) => {
    hand.setPreset(p);
    return names.map((n) => hand.angle(n));
  };
  const keys = [grab('flat'), grab('fist'), grab('victory'), grab('flat')];
  hand.setPreset('rest');
  const out = [];
  for (let f = 0; f < FRAMES; f++) {
    const s = (f / FRAMES) * (keys.length - 1);
    const k = Math.min(Math.floor(s), keys.length - 2);
    const u = s - k;
    out.push(keys[k].map((a, i) => a + (keys[k + 1][i] - a) * u));
  }
  return { names, frames: out };
}

// ---- three.js CPU skinning of the same mesh ---------------------------------

/** Joint index (WebXR order) of each DOF's joint: the bone that DOF rotates. */
function dofJoint(name) {
  const [digit, joint] = name.split('.');
  const base = { thumb: 1, index: 5, middle: 10, ring: 15, little: 20 }[digit];
  const slot = digit === 'thumb' ? { cmc: 0, mcp: 1, ip: 2 }[joint] : { cmc: 0, mcp: 1, pip: 2, dip: 3 }[joint];
  return base + slot;
}

/** A SkinnedMesh of the hand's rest mesh with its LBS weights and a 25-bone skeleton at the rest joints. */
function threeHand(hand) {
  hand.setPreset('rest');
  hand.update();
  const positions = new Float32Array(hand.positions());
  const joints = new Float32Array(hand.jointPositions());
  const { joints: ji, weights } = hand.skinWeights();
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
  geometry.setAttribute('skinIndex', new THREE.Uint16BufferAttribute(Uint16Array.from(ji), 4));
  geometry.setAttribute('skinWeight', new THREE.BufferAttribute(weights, 4));
  const at = (j) => new THREE.Vector3(joints[3 * j], joints[3 * j + 1], joints[3 * j + 2]);
  const bones = [];
  for (let j = 0; j < 25; j++) bones.push(new THREE.Bone());
  bones[0].position.copy(at(0));
  const chains = [[1, 2, 3, 4], [5, 6, 7, 8, 9], [10, 11, 12, 13, 14], [15, 16, 17, 18, 19], [20, 21, 22, 23, 24]];
  for (const chain of chains) {
    let parent = 0;
    for (const j of chain) {
      bones[parent].add(bones[j]);
      bones[j].position.copy(at(j).sub(at(parent)));
      parent = j;
    }
  }
  const mesh = new THREE.SkinnedMesh(geometry, new THREE.MeshBasicMaterial());
  mesh.add(bones[0]);
  mesh.updateMatrixWorld(true);
  mesh.bind(new THREE.Skeleton(bones));
  const out = new Float32Array(positions.length);
  const v = new THREE.Vector3();
  const count = positions.length / 3;
  return {
    pose(names, angles) {
      for (const b of bones) b.rotation.set(0, 0, 0);
      names.forEach((n, i) => {
        const b = bones[dofJoint(n)];
        const axis = n.endsWith('.flex') ? 'x' : n.endsWith('.abd') ? 'z' : 'y';
        b.rotation[axis] = angles[i];
      });
    },
    skin() {
      mesh.updateMatrixWorld(true);
      mesh.skeleton.update();
      for (let i = 0; i < count; i++) {
        v.fromBufferAttribute(geometry.attributes.position, i);
        mesh.applyBoneTransform(i, v);
        out[3 * i] = v.x;
        out[3 * i + 1] = v.y;
        out[3 * i + 2] = v.z;
      }
    },
  };
}

// ---- measuring ------------------------------------------------------------------

const q = (xs, p) => {
  const s = [...xs].sort((a, b) => a - b);
  return s[Math.min(s.length - 1, Math.floor(p * s.length))];
};
const stats = (xs) => ({ median: q(xs, 0.5), p10: q(xs, 0.1), p90: q(xs, 0.9), n: xs.length });

/** Every stage after the sweeps on or off (the palm surface, folding, the response, the flesh, the smoothing). */
function setOptions(hand, on) {
  for (const o of ['palmSurface', 'foldAtJoints', 'resolveCollisions', 'keepVolume', 'relaxCrumples']) hand.setOption(o, on);
}

const VARIANTS = {
  all: { label: 'sweephand update(), every feature', prepare: (h) => { h.setMethod('sweep'); setOptions(h, true); } },
  sweeps: { label: 'sweephand, sweeps only', prepare: (h) => { h.setMethod('sweep'); setOptions(h, false); } },
  lbs: { label: "sweephand's own LBS", prepare: (h) => { h.setMethod('lbs'); setOptions(h, true); } },
};

function benchMesh(label, make) {
  const t0 = performance.now();
  const hand = make();
  const setup = performance.now() - t0;
  const { names, frames } = poseSequence(hand);
  const three = threeHand(hand);
  const times = { all: [], sweeps: [], lbs: [], three: [] };
  // Interleaved rounds: drift on the machine touches every variant alike.
  for (let r = 0; r < ROUNDS + 1; r++) {
    for (const [key, v] of Object.entries(VARIANTS)) {
      v.prepare(hand);
      for (const pose of frames) {
        for (let i = 0; i < names.length; i++) hand.setAngle(names[i], pose[i]);
        const a = performance.now();
        hand.update();
        const dt = performance.now() - a;
        if (r > 0) times[key].push(dt); // round 0 warms the JIT and caches
      }
    }
    for (const pose of frames) {
      three.pose(names, pose);
      const a = performance.now();
      three.skin();
      const dt = performance.now() - a;
      if (r > 0) times.three.push(dt);
    }
  }
  const n = hand.vertexCount;
  hand.free();
  return { label, vertices: n, setupMs: setup, ...Object.fromEntries(Object.entries(times).map(([k, t]) => [k, stats(t)])) };
}

/**
 * A held pose, every feature on: `fist` (the preset) or `grasp` (a 35 mm ball
 * over the palm's middle, grasped), as a still frame costs when an app redraws
 * it. ROUNDS rounds of CONTACT_UPDATES updates after a warm-up round.
 */
const CONTACT_UPDATES = 100;
function contactPose(make, pose) {
  const hand = make();
  setOptions(hand, true);
  if (pose === 'grasp') {
    hand.setPreset('flat');
    hand.update();
    const palm = hand.palmSurfaceDebug();
    const s = palm.samples;
    const mid = Math.floor(s / 2) * s + Math.floor(s / 2);
    const p = Array.from(palm.surface.subarray(3 * mid, 3 * mid + 3));
    const n = Array.from(palm.normals.subarray(3 * mid, 3 * mid + 3));
    const r = 0.035;
    hand.grasp(hand.addSphere(p.map((x, j) => x + n[j] * (r + 0.004)), r));
  } else {
    hand.setPreset(pose);
  }
  const times = [];
  for (let r = 0; r < ROUNDS + 1; r++) {
    for (let i = 0; i < CONTACT_UPDATES; i++) {
      const a = performance.now();
      hand.update();
      const dt = performance.now() - a;
      if (r > 0) times.push(dt);
    }
  }
  hand.free();
  return stats(times);
}

function setupCosts() {
  const bytes = new Uint8Array(readFileSync(WEBXR));
  const runs = { default: [], glb: [], fit: [], fitWebxr: [] };
  // Meshes without a rig: the skeleton found from the surface, then bound.
  const big = Hand.default({ resolution: 10000 });
  const plain = { p: big.positions().slice(), ix: big.indices().slice(), n: big.vertexCount };
  big.free();
  const xr = Hand.fromGlb(bytes);
  const plainXr = { p: xr.positions().slice(), ix: xr.indices().slice() };
  xr.free();
  for (let i = 0; i < 5; i++) {
    let f = performance.now();
    Hand.fromMesh(plain.p, plain.ix).free();
    runs.fit.push(performance.now() - f);
    f = performance.now();
    Hand.fromMesh(plainXr.p, plainXr.ix).free();
    runs.fitWebxr.push(performance.now() - f);
    let t = performance.now();
    Hand.default().free();
    runs.default.push(performance.now() - t);
    t = performance.now();
    Hand.fromGlb(bytes).free();
    runs.glb.push(performance.now() - t);
  }
  return {
    default: stats(runs.default),
    glb: stats(runs.glb),
    fit: stats(runs.fit),
    fitWebxr: stats(runs.fitWebxr),
    fitVertices: plain.n,
    firstDefault: runs.default[0],
    firstGlb: runs.glb[0],
    firstFit: runs.fit[0],
    firstFitWebxr: runs.fitWebxr[0],
  };
}

async function firstFrame() {
  const { chromium } = await import('playwright-core');
  const { CHROMIUM, CHROMIUM_ARGS } = await import('../tests/browser/harness.mjs');
  const { startServer } = await import('./serve.mjs');
  const server = await startServer({ port: 0 });
  const browser = await chromium.launch({ executablePath: CHROMIUM, headless: true, args: CHROMIUM_ARGS });
  const out = [];
  try {
    for (let i = 0; i < 3; i++) {
      const page = await browser.newPage({ viewport: { width: 1200, height: 760 } });
      await page.goto(server.url);
      await page.waitForFunction(() => window.__sweephand?.firstFrameMs, null, { timeout: 60_000 });
      out.push(await page.evaluate(() => window.__sweephand.firstFrameMs));
      await page.close();
    }
  } finally {
    await browser.close();
    await server.close();
  }
  return stats(out);
}

const version = (cmd, args) => spawnSync(cmd, args, { encoding: 'utf8' }).stdout?.trim() ?? '?';

const meshes = [
  ['WebXR generic hand', () => Hand.fromGlb(new Uint8Array(readFileSync(WEBXR)))],
  ['default hand (the paper’s resolution)', () => Hand.default({ resolution: 7500 })],
  ['default hand', () => Hand.default({ resolution: 30000 })],
  ...(QUICK ? [] : [['default hand', () => Hand.default({ resolution: 120000 })]]),
];

const us = (s) => `${(s.median * 1000).toFixed(0)} µs (${(s.p10 * 1000).toFixed(0)}–${(s.p90 * 1000).toFixed(0)})`;
const results = [];
for (const [label, make] of meshes) {
  const r = benchMesh(label, make);
  results.push(r);
  console.log(
    `${r.label} (${r.vertices}): all ${(r.all.median * 1000).toFixed(0)} µs, sweeps ${(r.sweeps.median * 1000).toFixed(0)} µs, ` +
      `LBS ${(r.lbs.median * 1000).toFixed(0)} µs, three.js ${(r.three.median * 1000).toFixed(0)} µs`,
  );
}
const contactMeshes = meshes.slice(0, 2);
const contacts = contactMeshes.map(([label, make]) => ({
  label,
  ...Object.fromEntries(['flat', 'fist', 'grasp'].map((p) => [p, contactPose(make, p)])),
}));
for (const c of contacts) console.log(`${c.label} held: flat ${us(c.flat)}, fist ${us(c.fist)}, grasp ${us(c.grasp)}`);
const setup = setupCosts();
const wasm = readFileSync(join(ROOT, 'pkg', 'sweephand_wasm_bg.wasm'));
const page = QUICK ? null : await firstFrame();

const ratio = (a, b) => (a.median / b.median).toFixed(2);
const mid = results.find((r) => r.vertices > 5000 && r.vertices < 10000);
const big = results.at(-1);
const lines = [
  '# Benchmarks',
  '',
  `Written by \`npm run bench\` (\`scripts/bench.mjs\`) on ${new Date().toISOString().slice(0, 10)}. A benchmark, never a test:`,
  'the numbers move with the machine. Native per-stage numbers: `cargo bench` (`benches/update.rs`).',
  '',
  `- machine: ${os.cpus()[0]?.model ?? '?'}, ${os.cpus().length} cores, ${(os.totalmem() / 2 ** 30).toFixed(0)} GiB, ${os.type()} ${os.release()}`,
  `- Node ${process.version}; three.js r${THREE.REVISION}; ${version('rustc', ['--version'])}; sweephand ${JSON.parse(readFileSync(join(ROOT, 'pkg', 'package.json'), 'utf8')).version}`,
  `- pose sequence: ${FRAMES} frames interpolating flat → fist → victory → flat; ${ROUNDS} rounds after a warm-up round, interleaved (every variant in every round); median with the 10th–90th percentile`,
  '',
  '## One update, wasm in Node',
  '',
  '| mesh | vertices | every feature | sweeps only | own LBS | three.js CPU skinning | every feature / three.js | sweeps / LBS |',
  '| --- | --- | --- | --- | --- | --- | --- | --- |',
  ...results.map((r) => `| ${r.label} | ${r.vertices.toLocaleString('en')} | ${us(r.all)} | ${us(r.sweeps)} | ${us(r.lbs)} | ${us(r.three)} | ${ratio(r.all, r.three)} | ${ratio(r.sweeps, r.lbs)} |`),
  '',
  `*every feature*: control sweeps, the palm-control surface and palm lines, folding at joints, collision detection and response, the flesh's volume given back, crumpled skin smoothed, normals. *sweeps only*: sweeps and blending, normals (every later stage off: palm surface, folding, response, flesh, smoothing). *own LBS*: \`hand.setMethod('lbs')\` (the skeleton, LBS, contacts found but not resolved, normals). *three.js*: \`SkinnedMesh.applyBoneTransform\` on every vertex after \`updateMatrixWorld\` and \`skeleton.update()\`, with the same weights (\`hand.skinWeights()\`), positions only.`,
  '',
  `Growth: the ${big.vertices.toLocaleString('en')}-vertex hand costs ${ratio(big.all, mid.all)}× the ${mid.vertices.toLocaleString('en')}-vertex one (every feature; ${(big.vertices / mid.vertices).toFixed(1)}× the vertices).`,
  '',
  '## Held contact poses, wasm in Node',
  '',
  `Every feature on, the pose held and updated ${CONTACT_UPDATES} times a round (${ROUNDS} rounds after a warm-up): *fist* the preset, *grasp* a 35 mm ball over the palm's middle, grasped. Issue 16's target: at most 0.6 ms at the fist and at the grasp on the default hand.`,
  '',
  '| mesh | flat | fist | grasp |',
  '| --- | --- | --- | --- |',
  ...contacts.map((c) => `| ${c.label} | ${us(c.flat)} | ${us(c.fist)} | ${us(c.grasp)} |`),
  '',
  '## Set-up',
  '',
  '| | median of 5 | first call |',
  '| --- | --- | --- |',
  `| \`Hand.default()\` (7,500) | ${setup.default.median.toFixed(1)} ms | ${setup.firstDefault.toFixed(1)} ms |`,
  `| \`Hand.fromGlb(webxr)\` (1,360) | ${setup.glb.median.toFixed(1)} ms | ${setup.firstGlb.toFixed(1)} ms |`,
  `| \`Hand.fromMesh()\`, the default hand's mesh without its rig (${setup.fitVertices.toLocaleString('en')}): skeleton found, then bound | ${setup.fit.median.toFixed(1)} ms | ${setup.firstFit.toFixed(1)} ms |`,
  `| \`Hand.fromMesh()\`, the WebXR hand's mesh without its rig (1,360) | ${setup.fitWebxr.median.toFixed(1)} ms | ${setup.firstFitWebxr.toFixed(1)} ms |`,
  ...(page ? [`| the page's first drawn frame after load, headless Chromium | ${page.median.toFixed(0)} ms (of 3 loads) | |`] : []),
  '',
  `\`.wasm\`: ${wasm.length.toLocaleString('en')} bytes raw, ${gzipSync(wasm, { level: 9 }).length.toLocaleString('en')} gzip.`,
  '',
];
// What follows the notes marker in docs/benchmarks.md is written by hand
// (the native stages, what was tried) and kept.
const DOC = join(ROOT, 'docs', 'benchmarks.md');
const MARK = '<!-- notes: kept by npm run bench -->';
let notes = '';
try {
  const old = readFileSync(DOC, 'utf8');
  if (old.includes(MARK)) notes = old.slice(old.indexOf(MARK));
} catch {
  // no file yet
}
if (!QUICK) writeFileSync(DOC, lines.join('\n') + (notes ? `\n${notes}` : '\n'));
console.log(lines.join('\n'));
