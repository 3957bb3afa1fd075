// Poses from trackers through the package: MediaPipe landmarks and WebXR
// joints computed from a known pose are fitted back.
import assert from 'node:assert/strict';
import { before, test } from 'node:test';
import { loadPackage } from './setup.mjs';

let Hand;
before(async () => {
  ({ Hand } = await loadPackage());
});

// Joint order of jointPositions() is WebXR's; MediaPipe's 21 pick from it.
const MEDIAPIPE = [0, 1, 2, 3, 4, 6, 7, 8, 9, 11, 12, 13, 14, 16, 17, 18, 19, 21, 22, 23, 24];

function worst(a, b) {
  let w = 0;
  let name = '';
  for (const d of a.dofNames()) {
    const e = Math.abs(a.angle(d) - b.angle(d)) * 180 / Math.PI;
    if (e > w) { w = e; name = d; }
  }
  return [w, name];
}

test('MediaPipe landmarks of a pose, turned and scaled like a camera sees them, fit back within 2°', () => {
  const src = Hand.default({ resolution: 2000 });
  const dst = Hand.default({ resolution: 1000 });
  for (const p of ['fist', 'victory', 'pinch']) {
    src.setPreset(p);
    src.update();
    const j = src.jointPositions();
    const pts = new Float32Array(63);
    const c = Math.cos(0.6);
    const s = Math.sin(0.6);
    MEDIAPIPE.forEach((k, i) => {
      const [x, y, z] = [j[3 * k], j[3 * k + 1], j[3 * k + 2]];
      pts.set([2 * (c * x - s * z) + 1, 2 * y - 3, 2 * (s * x + c * z)], 3 * i);
    });
    dst.setPreset('flat');
    dst.setFromLandmarks(pts, { handedness: 'Right' });
    const [w, name] = worst(src, dst);
    assert.ok(w < 2, `${p}: ${name} off by ${w.toFixed(1)}°`);
  }
  src.free();
  dst.free();
});

test('WebXR joint poses fit back; bad tracker input throws and changes nothing', () => {
  const src = Hand.default({ resolution: 2000 });
  src.setPreset('ok');
  src.update();
  const j = src.jointPositions();
  const poses = new Float32Array(400);
  for (let k = 0; k < 25; k++) {
    poses.set([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, j[3 * k], j[3 * k + 1], j[3 * k + 2], 1], 16 * k);
  }
  const dst = Hand.default({ side: 'left', resolution: 1000 });
  dst.setFromXRJoints(poses, { handedness: 'right' });
  const [w, name] = worst(src, dst);
  assert.ok(w < 2, `${name} off by ${w.toFixed(1)}°`);
  const before = dst.dofNames().map((d) => dst.angle(d));
  assert.throws(() => dst.setFromLandmarks(new Float32Array(60)), /21 landmarks/);
  assert.throws(() => dst.setFromLandmarks(new Float32Array(63).fill(NaN)), /not a finite number/);
  assert.throws(() => dst.setFromXRJoints(new Float32Array(10)), /25 joints/);
  assert.throws(() => dst.setFromLandmarks(new Float32Array(63), { handedness: 'both' }), /neither/);
  assert.deepEqual(dst.dofNames().map((d) => dst.angle(d)), before);
  src.free();
  dst.free();
});
