// The pose-sharing codec through the built package.
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { before, test } from 'node:test';
import { loadPackage, WEBXR } from './setup.mjs';

let Hand;
before(async () => {
  ({ Hand } = await loadPackage());
});

const STEP = (Math.PI / 180) * 0.06; // the coarsest DOF's quantisation step is 0.049°

test('every preset round-trips between hands, in at most 100 URL-safe characters', () => {
  const a = Hand.default({ resolution: 3000 });
  const b = Hand.fromGlb(readFileSync(WEBXR));
  const lengths = {};
  for (const p of a.presetNames()) {
    a.setPreset(p);
    const s = a.encodeState();
    lengths[p] = s.length;
    assert.match(s, /^[A-Za-z0-9_-]+$/);
    assert.ok(s.length <= 100, `${p}: ${s.length}`);
    const c = Hand.default({ resolution: 2000 });
    c.decodeState(`#${s}`);
    for (const d of a.dofNames()) {
      assert.ok(Math.abs(a.angle(d) - c.angle(d)) <= STEP, `${p} ${d}`);
    }
    assert.equal(c.palmLines().length, 3);
    c.free();
  }
  b.setPreset('pinch');
  const s = b.encodeState();
  const c = Hand.fromGlb(readFileSync(WEBXR));
  c.decodeState(s);
  for (const d of b.dofNames()) assert.ok(Math.abs(b.angle(d) - c.angle(d)) <= STEP, d);
  assert.equal(c.palmLines().length, 0);
  console.log('encoded lengths:', JSON.stringify(lengths));
  a.free(); b.free(); c.free();
});

test('a sketched line comes back within 1e-3 in (u, v)', () => {
  const a = Hand.default({ resolution: 2000 });
  const uv = [];
  for (let k = 0; k < 30; k++) uv.push(0.2 + 0.02 * k, 0.4 + 0.1 * Math.sin(k / 5));
  a.addPalmLine(uv, { width: 0.003, depth: 0.002 });
  const b = Hand.default({ resolution: 2000 });
  b.decodeState(a.encodeState());
  const la = a.palmLines();
  const lb = b.palmLines();
  assert.equal(lb.length, 4);
  const x = la[3].uv;
  const y = lb[3].uv;
  assert.equal(x.length, y.length);
  assert.ok(x.every((v, i) => Math.abs(v - y[i]) < 1e-3));
  assert.ok(Math.abs(la[3].width - lb[3].width) < 1e-4);
  a.free(); b.free();
});

test('bad strings throw a clear error and leave the hand as it was', () => {
  const h = Hand.default({ resolution: 2000 });
  h.setPreset('victory');
  const good = h.encodeState();
  const angles = h.dofNames().map((d) => h.angle(d));
  const lines = JSON.stringify(h.palmLines().map((l) => [l.id, Array.from(l.uv)]));
  const damaged = good.slice(0, 10) + (good[10] === 'A' ? 'B' : 'A') + good.slice(11);
  for (const [s, why] of [
    ['', /empty/],
    ['<script>alert(1)</script>', /not a base64url character/],
    [good.slice(0, -2), /truncated|checksum/],
    [damaged, /checksum/],
    ['A'.repeat(20000), /limit is 16384/],
  ]) {
    assert.throws(() => h.decodeState(s), why);
    assert.deepEqual(h.dofNames().map((d) => h.angle(d)), angles);
    assert.equal(JSON.stringify(h.palmLines().map((l) => [l.id, Array.from(l.uv)])), lines);
  }
  h.free();
});
