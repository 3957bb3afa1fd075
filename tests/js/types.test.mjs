// The package's TypeScript declarations, as a TypeScript user sees them:
// `import init, { Hand } from 'sweephand'` resolved through the exports map
// ("types" condition) with moduleResolution nodenext, checked by tsc.

import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, mkdirSync, rmSync, symlinkSync, writeFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { test } from 'node:test';
import { fileURLToPath } from 'node:url';

const PKG = fileURLToPath(new URL('../../pkg', import.meta.url));
const TSC = createRequire(import.meta.url).resolve('typescript/bin/tsc');

const CONSUMER = `
import init, { init as namedInit, Hand } from 'sweephand';
import type { SweephandInitInput } from 'sweephand';

async function main(bytes: Uint8Array, url: URL, mod: WebAssembly.Module, res: Response): Promise<void> {
  await init();
  await init(bytes);
  await init(url);
  await init(mod);
  await init(res);
  await namedInit(Promise.resolve(bytes));
  const input: SweephandInitInput = bytes;
  void input;

  const hand: Hand = Hand.default({ side: 'left', resolution: 7500 });
  const side: string = hand.side;
  const n: number = hand.vertexCount + hand.triangleCount;
  const p: Float32Array = hand.positions();
  const nn: Float32Array = hand.normals();
  const i: Uint32Array = hand.indices();
  const j: Float32Array = hand.jointPositions();
  const clamped: number = hand.setAngle('index.mcp.flex', 0.5);
  const limits: Float32Array = hand.limits('index.mcp.flex');
  const a: number = hand.angle('index.mcp.flex');
  hand.setPreset('fist');
  hand.update();
  const contacts: Float32Array = hand.contacts();
  const part: string = Hand.partName(5);
  const ball: number = hand.addSphere([0, 0.05, 0.05], 0.03);
  hand.grasp(ball);
  hand.moveObject(ball, [0, 1, 0]);
  hand.removeObject(ball);
  const dbg: import('sweephand').CollisionDebug = hand.collisionDebug();
  const glb: Uint8Array = hand.toGlb({ skinned: true });
  const state: string = hand.encodeState();
  hand.decodeState(state);
  hand.setFromLandmarks(new Float32Array(63), { handedness: 'Right' });
  hand.setFromXRJoints(new Float32Array(75), { handedness: 'left' });
  hand.setOption('resolveCollisions', false);
  const fold: number = hand.getOption('foldAtJoints');
  console.log(contacts, part, dbg.spheres, glb.length, fold);
  const other: Hand = Hand.fromGlb(bytes);
  other.free();
  hand.free();
  console.log(side, n, p, nn, i, j, clamped, limits, a, hand.dofNames(), hand.presetNames());
}
void main;

// @ts-expect-error: side is 'left' | 'right'
Hand.default({ side: 'middle' });
`;

test('the .d.ts files type-check for a TypeScript user (tsc, nodenext)', { timeout: 120_000 }, () => {
  const dir = mkdtempSync(join(tmpdir(), 'sweephand-types-'));
  try {
    mkdirSync(join(dir, 'node_modules'));
    symlinkSync(PKG, join(dir, 'node_modules', 'sweephand'), 'dir');
    writeFileSync(join(dir, 'package.json'), JSON.stringify({ name: 'consumer', type: 'module', private: true }));
    writeFileSync(join(dir, 'consumer.ts'), CONSUMER);
    writeFileSync(
      join(dir, 'tsconfig.json'),
      JSON.stringify({
        compilerOptions: {
          target: 'es2022',
          module: 'nodenext',
          moduleResolution: 'nodenext',
          // wasm-bindgen's classes declare [Symbol.dispose]() (TypeScript >= 5.2).
          lib: ['es2022', 'esnext.disposable', 'dom'],
          strict: true,
          noEmit: true,
          skipLibCheck: false,
          preserveSymlinks: true,
        },
        files: ['consumer.ts'],
      }),
    );
    const r = spawnSync(process.execPath, [TSC, '-p', dir], { encoding: 'utf8' });
    assert.equal(r.status, 0, `tsc found errors:\n${r.stdout}${r.stderr}`);
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
});
