// Arguments of the wrong kind get an Error that says so (never a wasm
// trap), and the forms users naturally pass are accepted.
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { before, test } from 'node:test';
import { loadPackage, WEBXR } from './setup.mjs';

let Hand;
before(async () => {
  ({ Hand } = await loadPackage());
});

test('a non-string name is an Error naming the argument, and the hand still works', () => {
  const h = Hand.default({ resolution: 1000 });
  for (const [call, why] of [
    [() => h.setAngle(5, 0.5), /the DOF name must be a string, not number/],
    [() => h.angle({}), /the DOF name must be a string, not object/],
    [() => h.limits(undefined), /the DOF name must be a string, not undefined/],
    [() => h.setPreset(42), /the preset name must be a string, not number/],
    [() => h.setOption(1, true), /the option name must be a string/],
    [() => h.getOption(null), /the option name must be a string, not null/],
    [() => h.decodeState(12), /the state string must be a string/],
  ]) {
    assert.throws(call, (e) => e instanceof Error && !(e instanceof WebAssembly.RuntimeError) && why.test(e.message));
  }
  h.setPreset('fist');
  h.update();
  assert.ok(h.positions().every(Number.isFinite));
  h.free();
});

test('Hand.default checks its options object', () => {
  assert.throws(() => Hand.default('left'), /takes an options object/);
  assert.throws(() => Hand.default({ sdie: 'left' }), /unknown option "sdie"/);
  Hand.default(undefined).free();
  Hand.default({}).free();
});

test('fromGlb takes an ArrayBuffer as well as a Uint8Array, and says so for a path', () => {
  const bytes = readFileSync(WEBXR);
  const buf = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
  const a = Hand.fromGlb(buf);
  const b = Hand.fromGlb(new Uint8Array(buf));
  assert.equal(a.vertexCount, b.vertexCount);
  assert.throws(() => Hand.fromGlb('hand.glb'), /not a path or URL/);
  assert.throws(() => Hand.fromGlb(42), /takes the file's bytes/);
  a.free();
  b.free();
});

test("setFromLandmarks takes MediaPipe's own {x, y, z} objects", () => {
  const src = Hand.default({ resolution: 1000 });
  src.setPreset('victory');
  src.update();
  const j = src.jointPositions();
  const MP = [0, 1, 2, 3, 4, 6, 7, 8, 9, 11, 12, 13, 14, 16, 17, 18, 19, 21, 22, 23, 24];
  const objects = MP.map((k) => ({ x: j[3 * k], y: j[3 * k + 1], z: j[3 * k + 2] }));
  const dst = Hand.default({ resolution: 1000 });
  dst.setFromLandmarks(objects);
  for (const d of src.dofNames()) assert.ok(Math.abs(src.angle(d) - dst.angle(d)) < 0.05, d);
  assert.throws(() => dst.setFromLandmarks([{ x: 1 }]), /points\[0\].y is not a number/);
  src.free();
  dst.free();
});

test('a skinned export of every preset reads back as a hand', () => {
  const h = Hand.fromGlb(readFileSync(WEBXR));
  for (const p of h.presetNames()) {
    h.setPreset(p);
    h.update();
    const again = Hand.fromGlb(h.toGlb({ skinned: true }));
    assert.equal(again.vertexCount, h.vertexCount, p);
    again.free();
  }
  h.free();
});

test('a second free() does nothing, and a freed Hand says so when used', () => {
  const h = Hand.default({ resolution: 1000 });
  h.free();
  h.free();
  h[Symbol.dispose]?.();
  for (const call of [() => h.update(), () => h.setAngle('index.mcp.flex', 0.3), () => h.vertexCount, () => h.positions()]) {
    assert.throws(call, (e) => e instanceof Error && /this Hand was freed/.test(e.message));
  }
  // The module is unharmed.
  const g = Hand.default({ resolution: 1000 });
  g.update();
  assert.ok(g.positions().every(Number.isFinite));
  g.free();
});

test('ids must be the whole numbers the API returned', () => {
  const h = Hand.default({ resolution: 1000 });
  const ball = h.addSphere([0, 0.06, 0.05], 0.03);
  const line = h.addPalmLine([0.2, 0.3, 0.8, 0.5]);
  for (const bad of [ball + 0.5, -1, NaN, Infinity, 2 ** 32]) {
    assert.throws(() => h.moveObject(bad, [0, 0, 0]), new RegExp(`object id ${String(bad).replace('+', '\\+')} is not an id`));
    assert.throws(() => h.grasp(bad), /is not an id/);
    assert.throws(() => h.removeObject(bad), /is not an id/);
    assert.throws(() => h.removePalmLine(bad), /palm line id .* is not an id/);
  }
  h.moveObject(ball, [0, 0.07, 0.05]);
  h.removePalmLine(line);
  h.removeObject(ball);
  h.free();
});

test('misspelt option keys are errors, not ignored', () => {
  const h = Hand.default({ resolution: 1000 });
  const lines = h.palmLines().length;
  assert.throws(() => h.addPalmLine([0.2, 0.3, 0.8, 0.5], { widht: 0.004 }), /unknown option "widht" for addPalmLine; the options are width and depth/);
  assert.throws(() => h.toGlb({ skined: true }), /unknown option "skined" for toGlb/);
  assert.throws(() => h.toGlb([true]), /toGlb takes an options object/);
  assert.throws(() => h.setFromLandmarks(new Float32Array(63), { handednes: 'left' }), /unknown option "handednes" for setFromLandmarks/);
  assert.equal(h.palmLines().length, lines, 'the refused line was added');
  h.free();
});
