// Hostile arguments through the JS API: getters that throw, revoked
// proxies, typed arrays that cannot be copied, absurd lengths, methods
// called on the wrong class. Each gives an Error that names the argument
// (never a WebAssembly.RuntimeError), leaves the hand as it was and still
// usable, and leaks no wasm memory.
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { before, test } from 'node:test';
import { loadPackage, WEBXR } from './setup.mjs';

let Hand;
let Viewer;
let wasm;
before(async () => {
  ({ Hand, Viewer, wasm } = await loadPackage());
});

/** What a refused call must not change, and proof the hand still works. */
function snapshot(h) {
  h.update();
  return { state: h.encodeState(), positions: Array.from(h.positions()), lines: h.palmLines().length };
}

function refusedCleanly(h, call, why) {
  const before = snapshot(h);
  assert.throws(call, (e) => e instanceof Error && !(e instanceof WebAssembly.RuntimeError) && why.test(e.message), String(why));
  assert.deepEqual(snapshot(h), before, `${why}: the hand changed`);
}

function revoked() {
  const { proxy, revoke } = Proxy.revocable({}, {});
  revoke();
  return proxy;
}

const throwing = (key) => Object.defineProperty({}, key, { enumerable: true, get() { throw new Error('boom'); } });

test('getters that throw and revoked proxies give Errors and leave the hand usable', () => {
  const h = Hand.default({ resolution: 1000 });
  const landmarks = new Array(63).fill(0.01);
  Object.defineProperty(landmarks, 5, { get() { throw new Error('boom'); } });
  refusedCleanly(h, () => h.setFromLandmarks(landmarks), /boom/);
  const lengthy = new Proxy([], { get(t, k) { if (k === 'length') throw new Error('no length'); return t[k]; } });
  refusedCleanly(h, () => h.setFromLandmarks(lengthy), /no length/);
  refusedCleanly(h, () => h.addPalmLine([0.2, 0.3, 0.8, 0.5], revoked()), /addPalmLine's options cannot be read|cannot be inspected/);
  refusedCleanly(h, () => h.toGlb(revoked()), /toGlb|cannot be inspected/);
  refusedCleanly(h, () => h.setFromXRJoints(new Float32Array(75), revoked()), /setFromXRJoints|cannot be inspected/);
  refusedCleanly(h, () => h.setFromLandmarks(new Float32Array(63), revoked()), /setFromLandmarks|cannot be inspected/);
  refusedCleanly(h, () => h.addPalmLine([0.2, 0.3, 0.8, 0.5], throwing('width')), /reading addPalmLine's option width threw: boom/);
  refusedCleanly(h, () => h.setFromLandmarks(new Float32Array(63), throwing('handedness')), /reading setFromLandmarks's option handedness threw: boom/);
  refusedCleanly(h, () => h.addSphere(revoked(), 0.02), /center|cannot be inspected/);
  assert.throws(() => Hand.default(throwing('resolution')), /reading Hand.default's option resolution threw: boom/);
  // Still whole: it frees, and a second free does nothing.
  h.setPreset('fist');
  h.update();
  assert.ok(h.positions().every(Number.isFinite));
  h.free();
  h.free();
});

test('arrays that cannot be read as numbers are refused without leaking wasm memory', () => {
  const h = Hand.default({ resolution: 1000 });
  const memory = () => wasm.memory.buffer.byteLength;
  const calls = [
    [() => h.addSphere(new BigInt64Array(3), 0.01), /center cannot be read as numbers/],
    [() => h.addPlane([0, 0, 0], new BigInt64Array(100000)), /normal cannot be read as numbers/],
    [() => h.addPalmLine(new BigUint64Array(100000)), /uv cannot be read as numbers/],
    [() => h.setFromXRJoints(new BigInt64Array(75)), /poses cannot be read as numbers/],
    [() => h.pickPalm([0, 0, 1], new BigInt64Array(3)), /direction cannot be read as numbers/],
    [() => h.addSphere({ length: 2 ** 29 }, 0.01), /center must be an array of numbers/],
    [() => h.addSphere(new Proxy([], { get: (t, k) => (k === 'length' ? 2 ** 29 : 0) }), 0.01), /center has 536870912 numbers/],
    [() => h.addPalmLine(null), /uv must be an array of numbers or a Float32Array, not null/],
  ];
  for (const [call, why] of calls) refusedCleanly(h, call, why);
  const warm = memory();
  for (let i = 0; i < 200; i++) for (const [call] of calls) assert.throws(call);
  assert.equal(memory(), warm, 'wasm memory grew on refused calls');
  h.free();
});

test('a method called on the other class, or on an impostor, is a TypeError and harms nothing', () => {
  const h = Hand.default({ resolution: 1000 });
  const before = snapshot(h);
  assert.throws(() => Viewer.prototype.undo.call(h), (e) => e instanceof TypeError && /not a Viewer/.test(e.message));
  assert.throws(() => Viewer.prototype.setView.call(h, 1, 0.5, 2), /not a Viewer/);
  assert.throws(() => Object.getOwnPropertyDescriptor(Viewer.prototype, 'view').get.call(h), /not a Viewer/);
  assert.throws(() => Hand.prototype.update.call({}), /not a Hand/);
  assert.throws(() => Object.create(Hand.prototype).update(), /not a Hand made by sweephand/);
  assert.deepEqual(snapshot(h), before);
  h.free();
});

test('what a careful user would expect of odd but meaningful arguments', () => {
  const h = Hand.default({ resolution: 1000 });
  const [, hi] = h.limits('index.mcp.flex');
  assert.equal(h.setAngle('index.mcp.flex', 1e39), hi, 'a finite angle beyond f32 clamps');
  assert.equal(h.setAngle('index.mcp.flex', Number.MAX_VALUE), hi);
  assert.throws(() => h.setAngle('index.mcp.flex', Infinity), /angle Infinity for index.mcp.flex/);
  assert.throws(() => h.setOption('nope', 'x'), /unknown option name "nope"/);
  assert.throws(() => h.setOption('sphereSpacing', 'x'), /option sphereSpacing needs a boolean or a number, not string/);
  assert.throws(() => h.setAngle('x'.repeat(100000), 0), (e) => e.message.length < 400);
  assert.throws(() => Hand.partName(null), /a part code is a number, not null/);
  assert.equal(Hand.partName(5), 'palm');
  // [u, v] pairs are points too.
  const n = h.palmLines().length;
  h.addPalmLine([[0.2, 0.3], [0.5, 0.4], [0.8, 0.5]]);
  assert.equal(h.palmLines().length, n + 1);
  // A ray's direction counts, not its length; NaN is refused.
  h.setPreset('flat');
  h.update();
  const at = h.pickPalm([0, 0.06, 0.2], [0, 0, -1]);
  assert.ok(at, 'the ray meets the palm');
  assert.deepEqual(h.pickPalm([0, 0.06, 0.2], [0, 0, -1e30]), at);
  assert.throws(() => h.pickPalm([NaN, 0, 0], [0, 0, -1]), /finite origin/);
  assert.throws(() => h.pickPalm([0, 0, 0], [0, 0, 0]), /non-zero direction/);
  // A transferred buffer is named as such.
  const bytes = readFileSync(WEBXR);
  const buf = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
  structuredClone(buf, { transfer: [buf] });
  assert.throws(() => Hand.fromGlb(buf), /transferred or detached/);
  h.free();
});
