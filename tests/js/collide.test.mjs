// Folding, contacts, objects and the collision options through the built
// package, as an npm user calls them.
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { before, test } from 'node:test';
import { loadPackage, WEBXR } from './setup.mjs';

let Hand;
before(async () => {
  ({ Hand } = await loadPackage());
});

const STRIDE = 9;

/** The contacts as objects, with part names. */
function contacts(hand) {
  const c = hand.contacts();
  assert.equal(c.length % STRIDE, 0, 'contacts come 9 numbers each');
  const out = [];
  for (let i = 0; i < c.length; i += STRIDE) {
    out.push({
      position: [c[i], c[i + 1], c[i + 2]],
      normal: [c[i + 3], c[i + 4], c[i + 5]],
      depth: c[i + 6],
      a: Hand.partName(c[i + 7]),
      b: Hand.partName(c[i + 8]),
    });
  }
  return out;
}

const touches = (list, x, y) => list.some((c) => (c.a === x && c.b === y) || (c.a === y && c.b === x));

function hands() {
  return [
    ['default', Hand.default({ resolution: 4000 })],
    ['webxr', Hand.fromGlb(readFileSync(WEBXR))],
  ];
}

test('no contacts at flat; thumb and index touch at pinch; the thumb lies on the index at fist', () => {
  for (const [name, hand] of hands()) {
    hand.setPreset('flat');
    hand.update();
    assert.deepEqual(contacts(hand), [], `${name}: contacts at flat`);
    hand.setPreset('pinch');
    hand.update();
    assert.ok(touches(contacts(hand), 'thumb', 'index'), `${name}: pinch`);
    hand.setPreset('fist');
    hand.update();
    const fist = contacts(hand);
    assert.ok(touches(fist, 'thumb', 'index'), `${name}: fist`);
    for (const c of fist) {
      assert.ok(c.depth > 0 && Number.isFinite(c.depth), `${name}: depth ${c.depth}`);
      assert.ok(Math.abs(Math.hypot(...c.normal) - 1) < 1e-4, `${name}: normal ${c.normal}`);
      assert.notEqual(c.a, c.b);
    }
    hand.free();
  }
});

test('a ball added and grasped reports contacts with the thumb and the fingers, and no skin is inside it', () => {
  for (const [name, hand] of hands()) {
    hand.setPreset('flat');
    hand.update();
    const palm = hand.palmSurfaceDebug();
    const s = palm.samples;
    const at = (i, k) => Array.from(palm.surface.subarray(3 * (i * s + k), 3 * (i * s + k) + 3));
    const mid = Math.floor(s / 2);
    const p = at(mid, mid);
    const n = Array.from(palm.normals.subarray(3 * (mid * s + mid), 3 * (mid * s + mid) + 3));
    const r = 0.035;
    const id = hand.addSphere(p.map((x, j) => x + n[j] * (r + 0.004)), r);
    hand.grasp(id);
    hand.update();
    const ball = `object:${id}`;
    const list = contacts(hand);
    const digits = ['thumb', 'index', 'middle', 'ring', 'little'].filter((d) => touches(list, d, ball));
    assert.ok(digits.includes('thumb') && digits.length >= 4, `${name}: the ball touches ${digits}`);
    const centre = p.map((x, j) => x + n[j] * (r + 0.004));
    const q = hand.positions();
    let deepest = -Infinity;
    for (let i = 0; i < q.length; i += 3) {
      deepest = Math.max(deepest, r - Math.hypot(q[i] - centre[0], q[i + 1] - centre[1], q[i + 2] - centre[2]));
    }
    assert.ok(deepest <= 0, `${name}: skin ${deepest} m inside the ball`);
    hand.moveObject(id, [10, 10, 10]);
    hand.update();
    assert.ok(!contacts(hand).some((c) => c.a === ball || c.b === ball), `${name}: contacts after moving the ball away`);
    hand.removeObject(id);
    assert.throws(() => hand.removeObject(id), /no object has id/);
    hand.free();
  }
});

test('options: folding and the response can be turned off and read back; intervals rebuild the primitives', () => {
  const hand = Hand.default({ resolution: 3000 });
  assert.equal(hand.getOption('foldAtJoints'), 1);
  assert.equal(hand.getOption('resolveCollisions'), 1);
  hand.setPreset('fist');
  hand.update();
  const on = hand.positions().slice();
  hand.setOption('foldAtJoints', false);
  hand.setOption('resolveCollisions', false);
  hand.update();
  const off = hand.positions().slice();
  assert.ok(on.some((x, i) => Math.abs(x - off[i]) > 1e-4), 'folding and the response move skin at fist');
  assert.equal(hand.getOption('foldAtJoints'), 0);
  assert.equal(hand.getOption('keepVolume'), 1);
  hand.setOption('keepVolume', false);
  hand.update();
  const lean = hand.positions().slice();
  assert.equal(hand.getOption('keepVolume'), 0);
  assert.ok(lean.some((x, i) => Math.abs(x - off[i]) > 1e-4), 'the flesh moves skin at fist');
  // Contacts are still reported with the response off.
  assert.ok(contacts(hand).length > 0);
  const before = hand.collisionDebug();
  hand.setOption('sphereSpacing', 0.008);
  hand.setOption('planeStep', 0.2);
  const after = hand.collisionDebug();
  assert.ok(after.spheres.length < before.spheres.length);
  assert.ok(after.planes.length < before.planes.length);
  assert.equal(after.spheres.length / 4, after.sphereParts.length);
  assert.equal(after.planes.length % 7, 0);
  assert.equal(after.foldPlanes.length, 6 * (3 + 4 * 3), 'a fold plane at 3 thumb and 12 finger joints');
  assert.ok(after.jointSpheres.reduce((a, b) => a + b, 0) === 9, 'joint spheres at the IP, PIPs and DIPs');
  assert.equal(after.webSpheres.length, after.sphereParts.length);
  for (let finger = 1; finger <= 4; finger++) {
    assert.ok(after.webSpheres.some((w, i) => w === 1 && after.sphereParts[i] === finger), `web spheres on finger ${finger}`);
  }
  assert.ok(after.webSpheres.every((w, i) => w === 0 || after.sphereParts[i] !== 0), 'no web spheres on the thumb');
  hand.free();
});

test('bad objects and options throw clear errors and change nothing', () => {
  const hand = Hand.default({ resolution: 2000 });
  hand.setPreset('relaxed');
  hand.update();
  const before = hand.positions().slice();
  assert.throws(() => hand.addSphere([NaN, 0, 0], 0.03), /not a finite number/);
  assert.throws(() => hand.addSphere([0, 0, 0], -1), /radius/);
  assert.throws(() => hand.addSphere([0, 0], 0.03), /center must have 3 numbers/);
  assert.throws(() => hand.addPlane([0, 0, 0], [0, 0, 0]), /zero length/);
  assert.throws(() => hand.addCapsule([0, 0, 0], [1, 0, 0], 0), /radius/);
  assert.throws(() => hand.moveObject(42, [0, 0, 0]), /no object has id 42: there are no objects/);
  assert.throws(() => hand.grasp(42), /no object has id 42/);
  assert.throws(() => hand.setOption('sphereSpacing', 0), /sphereSpacing/);
  assert.throws(() => hand.setOption('planeStep', 2), /planeStep/);
  assert.throws(() => hand.setOption('collisions', true), /unknown option name/);
  assert.throws(() => hand.getOption('nope'), /unknown option name/);
  hand.update();
  assert.deepEqual(hand.positions().slice(), before);
  assert.deepEqual(contacts(hand), []);
  hand.free();
});
