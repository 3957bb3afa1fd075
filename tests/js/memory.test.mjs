// Memory that stays flat: wasm memory must stop growing once the first
// rounds have warmed the allocator, through many updates, create/free
// cycles of both hands and state round trips. (wasm memory never shrinks,
// so a leak shows as growth that goes on.)
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { test } from 'node:test';
import init, { Hand } from '../../pkg/node.js';

const wasm = await init();
const memory = () => wasm.memory.buffer.byteLength;
const webxr = new Uint8Array(readFileSync(new URL('../fixtures/webxr-generic-hand-right.glb', import.meta.url)));

/** Runs `step(i)` `n` times; returns the memory after a tenth of them and at the end. */
function flat(n, step) {
  let warm = 0;
  for (let i = 0; i < n; i++) {
    step(i);
    if (i === Math.floor(n / 10)) warm = memory();
  }
  return { warm, end: memory() };
}

test('100,000 updates allocate nothing that stays', (t) => {
  const hand = Hand.fromGlb(webxr);
  const names = hand.dofNames();
  const m = flat(100_000, (i) => {
    hand.setAngle(names[i % names.length], Math.sin(i * 0.01));
    hand.update();
  });
  hand.free();
  t.diagnostic(`wasm memory after 10,000 updates ${m.warm} bytes, after 100,000 ${m.end}`);
  assert.equal(m.end, m.warm, `grew from ${m.warm} to ${m.end} bytes`);
});

test('1,000 create/free cycles of each hand leave memory where it was', (t) => {
  for (const [name, make] of [
    ['webxr', () => Hand.fromGlb(webxr)],
    ['default (1,000 vertices)', () => Hand.default({ resolution: 1000 })],
  ]) {
    const m = flat(1000, () => {
      const h = make();
      h.setPreset('fist');
      h.update();
      h.free();
    });
    t.diagnostic(`${name}: wasm memory after 100 cycles ${m.warm} bytes, after 1,000 ${m.end}`);
    assert.equal(m.end, m.warm, `${name}: grew from ${m.warm} to ${m.end} bytes`);
  }
});

test('10,000 encode/decode round trips leave memory where it was', (t) => {
  const hand = Hand.default({ resolution: 1000 });
  hand.addPalmLine([0.2, 0.3, 0.5, 0.5, 0.8, 0.4]);
  const presets = hand.presetNames();
  const m = flat(10_000, (i) => {
    hand.setPreset(presets[i % presets.length]);
    const s = hand.encodeState();
    hand.decodeState(s);
  });
  hand.free();
  t.diagnostic(`wasm memory after 1,000 round trips ${m.warm} bytes, after 10,000 ${m.end}`);
  assert.equal(m.end, m.warm, `grew from ${m.warm} to ${m.end} bytes`);
});

test('views taken before memory grows go stale; fresh ones are right', () => {
  const hand = Hand.fromGlb(webxr);
  hand.update();
  const before = hand.positions();
  const n = before.length;
  // Make memory grow: hands are big.
  const held = [];
  const start = memory();
  while (memory() === start) held.push(Hand.default({ resolution: 2000 }));
  // The old view's buffer was detached by the growth (length 0), as the
  // package README says; a fresh view is whole and right.
  assert.equal(before.length, 0);
  const after = hand.positions();
  assert.equal(after.length, n);
  assert.ok(after.every(Number.isFinite));
  for (const h of held) h.free();
  hand.free();
});
