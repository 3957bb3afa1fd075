// Measures Hand.update() in Node on the built package (pkg/): median and
// spread over many runs, posing along a flat → fist → victory sequence.
// A benchmark, not a test: `npm run bench:update` (after `npm run build`).
import { readFile } from 'node:fs/promises';
import { performance } from 'node:perf_hooks';
import init, { Hand } from '../pkg/node.js';

await init();

const webxr = new URL('../../shared/hands/webxr-generic-hand-right.glb', import.meta.url);
const cases = [
  ['default hand (7,500)', () => Hand.default()],
  ['default hand (30,000)', () => Hand.default({ resolution: 30000 })],
  ['WebXR hand (1,360)', async () => Hand.fromGlb(new Uint8Array(await readFile(webxr)))],
];

function poses(hand, frames) {
  const names = hand.dofNames();
  const grab = (p) => { hand.setPreset(p); return names.map((n) => hand.angle(n)); };
  const keys = [grab('flat'), grab('fist'), grab('victory'), grab('flat')];
  const out = [];
  for (let f = 0; f < frames; f++) {
    const s = (f / frames) * (keys.length - 1);
    const k = Math.min(Math.floor(s), keys.length - 2);
    const u = s - k;
    out.push(keys[k].map((a, i) => a + (keys[k + 1][i] - a) * u));
  }
  return { names, out };
}

const q = (xs, p) => xs[Math.min(xs.length - 1, Math.floor(p * xs.length))];

for (const [label, make] of cases) {
  const t0 = performance.now();
  const hand = await make();
  const setup = performance.now() - t0;
  const { names, out } = poses(hand, 240);
  const times = [];
  for (let rep = 0; rep < 8; rep++) {
    for (const pose of out) {
      for (let i = 0; i < names.length; i++) hand.setAngle(names[i], pose[i]);
      const a = performance.now();
      hand.update();
      times.push(performance.now() - a);
    }
  }
  times.sort((x, y) => x - y);
  const warm = times; // the first reps warm the JIT; medians are robust to them
  console.log(
    `${label.padEnd(24)} ${String(hand.vertexCount).padStart(7)} vertices  update(): median ${(q(warm, 0.5) * 1000).toFixed(0)} µs, ` +
      `p10 ${(q(warm, 0.1) * 1000).toFixed(0)} µs, p90 ${(q(warm, 0.9) * 1000).toFixed(0)} µs over ${warm.length} runs; set-up ${setup.toFixed(1)} ms`,
  );
  hand.free();
}
