// The palm-control surface and palm lines through the built package.
import assert from 'node:assert/strict';
import { before, test } from 'node:test';
import { loadPackage } from './setup.mjs';

let Hand;
before(async () => {
  ({ Hand } = await loadPackage());
});

const maxDiff = (a, b) => a.reduce((m, x, i) => Math.max(m, Math.abs(x - b[i])), 0);

test('the default hand ships three creases, dormant at flat and deepest at fist', () => {
  const hand = Hand.default({ resolution: 3000 });
  const lines = hand.palmLines();
  assert.equal(lines.length, 3);
  for (const l of lines) {
    assert.ok(l.uv instanceof Float32Array && l.uv.length >= 4);
    assert.ok(l.uv.every((x) => x >= 0 && x <= 1));
  }
  const depthAt = (preset) => {
    hand.setPreset(preset);
    hand.update();
    const withLines = hand.positions().slice();
    const saved = hand.palmLines();
    hand.clearPalmLines();
    hand.update();
    const without = hand.positions().slice();
    for (const l of saved) hand.addPalmLine(l.uv, { width: l.width, depth: l.depth });
    return maxDiff(withLines, without);
  };
  assert.ok(depthAt('flat') < 1e-7, 'lines are dormant at flat');
  const fist = depthAt('fist');
  assert.ok(fist > 3e-4 && fist <= 0.0012 + 1e-6, `crease depth at fist ${fist}`);
  hand.free();
});

test('addPalmLine, removePalmLine, clear, and bad strokes leave the hand as it was', () => {
  const hand = Hand.default({ resolution: 2000 });
  hand.clearPalmLines();
  const id = hand.addPalmLine(new Float32Array([0.2, 0.2, 0.8, 0.7]), { width: 0.002, depth: 0.001 });
  assert.equal(hand.palmLines().length, 1);
  assert.equal(hand.palmLines()[0].id, id);
  assert.throws(() => hand.addPalmLine(new Float32Array([0.2, NaN, 0.8, 0.7])), /finite/);
  assert.throws(() => hand.addPalmLine(new Float32Array([0.2, 0.2])), /at least 2 points/);
  assert.throws(() => hand.addPalmLine(new Float32Array([0.2, 0.2, 0.5, 0.5]), { width: 1 }), /width/);
  assert.throws(() => hand.addPalmLine(new Float32Array([0.2, 0.2, 0.5, 0.5]), { depth: 0 }), /depth/);
  assert.throws(() => hand.removePalmLine(id + 100), new RegExp(String(id + 100)));
  assert.equal(hand.palmLines().length, 1);
  hand.removePalmLine(id);
  assert.equal(hand.palmLines().length, 0);
  hand.free();
});

test('pickPalm finds (u, v) on the palm from in front and undefined beside it', () => {
  const hand = Hand.default({ resolution: 2000 });
  hand.update();
  const dbg = hand.palmSurfaceDebug();
  assert.equal(dbg.rows * dbg.cols, 54);
  assert.equal(dbg.points.length, 54 * 3);
  assert.equal(dbg.moving.reduce((a, b) => a + b, 0), 8);
  const n = dbg.samples;
  const mid = ((n - 1) / 2) * n + (n - 1) / 2;
  const c = dbg.surface.slice(3 * mid, 3 * mid + 3);
  // The default hand's palm faces +Z.
  const uv = hand.pickPalm(new Float32Array([c[0], c[1], c[2] + 0.1]), new Float32Array([0, 0, -1]));
  assert.ok(uv, 'a ray into the palm hits it');
  assert.ok(Math.abs(uv[0] - 0.5) < 0.03 && Math.abs(uv[1] - 0.5) < 0.03, `uv ${uv}`);
  assert.equal(hand.pickPalm(new Float32Array([c[0] + 1, c[1], c[2] + 0.1]), new Float32Array([0, 0, -1])), undefined);
  assert.throws(() => hand.pickPalm(new Float32Array([0, 0]), new Float32Array([0, 0, 1])), /3 numbers/);
  hand.free();
});

test('setOption palmSurface switches the surface stage and refuses unknown names', () => {
  const hand = Hand.default({ resolution: 2000 });
  hand.setPreset('fist');
  hand.update();
  const surface = hand.positions().slice();
  hand.setOption('palmSurface', false);
  hand.update();
  const sweeps = hand.positions().slice();
  assert.ok(maxDiff(surface, sweeps) > 5e-4, 'the palm surface changes the fist');
  assert.throws(() => hand.setOption('palmSurfaces', true), /palmSurfaces/);
  hand.free();
});
