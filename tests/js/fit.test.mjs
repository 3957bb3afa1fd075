// Hands without a rig, from Node: Hand.fromMesh, fromObj, fromStl (binary
// and ASCII) and fromGlb of an unskinned file or with { fitSkeleton: true }
// all find the same skeleton, close to the rig the WebXR hand comes with;
// bad input throws saying what is wrong.
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { before, test } from 'node:test';
import { loadPackage, WEBXR } from './setup.mjs';

let Hand;
before(async () => {
  ({ Hand } = await loadPackage());
});

/** The WebXR hand at rest: its positions, triangles, rig joints and names. */
function webxr() {
  const hand = Hand.fromGlb(readFileSync(WEBXR));
  const out = {
    positions: hand.positions().slice(),
    indices: hand.indices().slice(),
    joints: hand.jointPositions().slice(),
    names: hand.jointNames(),
    glb: hand.toGlb({ skinned: false }),
  };
  hand.free();
  return out;
}

/** Wrist and metacarpal bases within 10 mm, every other joint within 5 mm. */
function assertNear(hand, want, names, what) {
  const got = hand.jointPositions();
  for (let j = 0; j < names.length; j++) {
    const d = Math.hypot(got[3 * j] - want[3 * j], got[3 * j + 1] - want[3 * j + 1], got[3 * j + 2] - want[3 * j + 2]);
    const base = names[j] === 'wrist' || names[j].endsWith('metacarpal');
    assert.ok(d <= (base ? 0.010 : 0.005), `${what}: ${names[j]} is ${(d * 1e3).toFixed(1)} mm from the rig's`);
  }
}

function objText(p, ix) {
  const lines = ['# a hand', 'o hand'];
  for (let i = 0; i < p.length; i += 3) lines.push(`v ${p[i]} ${p[i + 1]} ${p[i + 2]}`);
  for (let i = 0; i < ix.length; i += 3) lines.push(`f ${ix[i] + 1} ${ix[i + 1] + 1} ${ix[i + 2] + 1}`);
  return lines.join('\n');
}

function stlBinary(p, ix) {
  const n = ix.length / 3;
  const buf = new ArrayBuffer(84 + 50 * n);
  const view = new DataView(buf);
  view.setUint32(80, n, true);
  for (let t = 0; t < n; t++) {
    const o = 84 + 50 * t;
    for (let c = 0; c < 3; c++) {
      for (let k = 0; k < 3; k++) view.setFloat32(o + 12 + 12 * c + 4 * k, p[3 * ix[3 * t + c] + k], true);
    }
  }
  return new Uint8Array(buf);
}

function stlAscii(p, ix) {
  const lines = ['solid hand'];
  for (let t = 0; t < ix.length; t += 3) {
    lines.push('  facet normal 0 0 0', '    outer loop');
    for (let c = 0; c < 3; c++) {
      const v = ix[t + c];
      lines.push(`      vertex ${p[3 * v]} ${p[3 * v + 1]} ${p[3 * v + 2]}`);
    }
    lines.push('    endloop', '  endfacet');
  }
  lines.push('endsolid hand');
  return new TextEncoder().encode(lines.join('\n'));
}

test('fromMesh finds the WebXR hand\'s skeleton from its positions and triangles alone', () => {
  const w = webxr();
  const hand = Hand.fromMesh(w.positions, w.indices);
  assert.equal(hand.side, 'right');
  assert.equal(hand.vertexCount, w.positions.length / 3);
  assertNear(hand, w.joints, w.names, 'fromMesh');
  // It poses.
  hand.setPreset('fist');
  hand.update();
  assert.ok(hand.positions().every(Number.isFinite));
  hand.free();
  // Plain arrays, millimetres, and the mirror image (a left hand).
  const mm = Array.from(w.positions, (x, i) => (i % 3 === 0 ? -x : x) * 1000);
  const flipped = Array.from(w.indices);
  for (let i = 0; i < flipped.length; i += 3) [flipped[i + 1], flipped[i + 2]] = [flipped[i + 2], flipped[i + 1]];
  const left = Hand.fromMesh(mm, flipped);
  assert.equal(left.side, 'left');
  const mirrored = Array.from(w.joints, (x, i) => (i % 3 === 0 ? -x : x));
  assertNear(left, mirrored, w.names, 'fromMesh, mirrored, mm');
  left.free();
  const told = Hand.fromMesh(w.positions, w.indices, { side: 'right' });
  assert.equal(told.side, 'right');
  told.free();
});

test('fromObj, fromStl (binary and ASCII) and an unskinned fromGlb find the same skeleton', () => {
  const w = webxr();
  const ref = Hand.fromMesh(w.positions, w.indices);
  const want = ref.jointPositions().slice();
  ref.free();
  const same = (hand, what) => {
    const got = hand.jointPositions();
    const worst = got.reduce((m, x, i) => Math.max(m, Math.abs(x - want[i])), 0);
    assert.ok(worst < 1e-4, `${what}: ${worst} m from fromMesh's joints`);
    hand.free();
  };
  same(Hand.fromObj(objText(w.positions, w.indices)), 'fromObj');
  same(Hand.fromStl(stlBinary(w.positions, w.indices)), 'fromStl binary');
  same(Hand.fromStl(stlAscii(w.positions, w.indices).buffer), 'fromStl ASCII');
  // A glb without a skin (the UV seams split vertices: welded alike).
  same(Hand.fromGlb(w.glb), 'fromGlb unskinned');
  // A rigged file keeps its rig unless asked to fit.
  const rigged = readFileSync(WEBXR);
  const own = Hand.fromGlb(rigged);
  const fitted = Hand.fromGlb(rigged, { fitSkeleton: true });
  assert.deepEqual(Array.from(own.jointPositions()), Array.from(w.joints));
  assert.notDeepEqual(Array.from(fitted.jointPositions()), Array.from(w.joints));
  assertNear(fitted, w.joints, w.names, 'fitSkeleton');
  own.free();
  // The rigged file's own rest mesh, not `positions()` at rest: the two
  // differ by the rest pose's rounding (3.5e-8 m), which must not move the
  // fitted joints (it moved the thumb's by 1.25 mm while a ring's level was
  // compared with its bound exactly).
  same(fitted, 'fitSkeleton');
});

test('what is not one hand, or not a mesh, throws saying why', () => {
  const w = webxr();
  // A sphere.
  const p = [];
  const ix = [];
  const rows = 16;
  const cols = 32;
  for (let i = 0; i <= rows; i++) {
    for (let j = 0; j < cols; j++) {
      const t = (Math.PI * i) / rows;
      const f = (2 * Math.PI * j) / cols;
      p.push(0.08 * Math.sin(t) * Math.cos(f), 0.08 * Math.cos(t), 0.08 * Math.sin(t) * Math.sin(f));
    }
  }
  for (let i = 0; i < rows; i++) {
    for (let j = 0; j < cols; j++) {
      const a = i * cols + j;
      const b = i * cols + ((j + 1) % cols);
      ix.push(a, a + cols, b, b, a + cols, b + cols);
    }
  }
  assert.throws(() => Hand.fromMesh(p, ix), /not a hand/);
  // Two hands.
  const two = new Float32Array(w.positions.length * 2);
  two.set(w.positions);
  two.set(w.positions.map((x, i) => (i % 3 === 0 ? x + 0.3 : x)), w.positions.length);
  const n = w.positions.length / 3;
  const ix2 = [...w.indices, ...Array.from(w.indices, (i) => i + n)];
  assert.throws(() => Hand.fromMesh(two, ix2), /one hand at a time/);
  assert.throws(() => Hand.fromMesh(w.positions, []), /no triangles/);
  assert.throws(() => Hand.fromMesh(w.positions, [0, 1]), /three a triangle/);
  assert.throws(() => Hand.fromMesh(w.positions, [0, 1, 1e9]), /out of range/);
  assert.throws(() => Hand.fromMesh(w.positions, [0, 1, 2.5]), /not a whole number/);
  assert.throws(() => Hand.fromMesh([0, 1], [0, 0, 0]), /three a vertex/);
  assert.throws(() => Hand.fromMesh('hand.obj', w.indices), /positions must be/);
  const nan = w.positions.slice();
  nan[4] = NaN;
  assert.throws(() => Hand.fromMesh(nan, w.indices), /NaN|finite/);
  assert.throws(() => Hand.fromMesh(w.positions, w.indices, { sid: 'left' }), /unknown option "sid"/);
  assert.throws(() => Hand.fromMesh(w.positions, w.indices, { side: 'up' }), /side must be 'left' or 'right'/);
  assert.throws(() => Hand.fromObj('this is not an OBJ file'), /OBJ/);
  assert.throws(() => Hand.fromObj(new Uint8Array(4)), /must be a string/);
  assert.throws(() => Hand.fromStl(new Uint8Array(10)), /STL/);
  assert.throws(() => Hand.fromStl('hand.stl'), /not a path/);
  assert.throws(() => Hand.fromGlb(w.glb, { fitSkeleton: 'yes' }), /fitSkeleton must be true or false/);
});
