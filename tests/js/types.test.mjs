// The package's TypeScript declarations, as a TypeScript user sees them:
// `import init, { Hand } from 'sweephand'` checked by tsc (TypeScript from
// devDependencies) with library checking on (no skipLibCheck) and no
// particular lib asked for: a tsconfig for es2022 with nodenext
// resolution, the tsconfig.json `tsc --init` writes, and no tsconfig at all
// (`tsc --strict`, which reads the package's "types" field).

import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, mkdirSync, readFileSync, rmSync, symlinkSync, writeFileSync } from 'node:fs';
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
  const fitted: Hand = Hand.fromGlb(bytes, { fitSkeleton: true });
  const plain: Hand = Hand.fromMesh(new Float32Array(9), new Uint32Array([0, 1, 2]), { side: 'left' });
  const fromArrays: Hand = Hand.fromMesh([0, 0, 0], [0, 0, 0]);
  const obj: Hand = Hand.fromObj('v 0 0 0', { side: 'right' });
  const stl: Hand = Hand.fromStl(bytes);
  for (const h of [fitted, plain, fromArrays, obj, stl]) h.free();
  hand.free();
  console.log(side, n, p, nn, i, j, clamped, limits, a, hand.dofNames(), hand.presetNames());
}
void main;

// @ts-expect-error: side is 'left' | 'right'
Hand.default({ side: 'middle' });
// @ts-expect-error: fitSkeleton is a boolean
Hand.fromGlb(new Uint8Array(0), { fitSkeleton: 'yes' });
// @ts-expect-error: fromObj takes the file's text
Hand.fromObj(new Uint8Array(0));
`;

// `using` and Symbol.dispose, for a program whose lib declares them (what
// `tsc --init` writes targets esnext, whose default lib does).
const USING = `
import { Hand } from 'sweephand';
export function scoped(): number {
  using hand = Hand.default({ resolution: 1000 });
  const d: Disposable = hand;
  void d;
  const other = Hand.default({ resolution: 1000 });
  other[Symbol.dispose]();
  return hand.vertexCount;
}
`;

// No async functions or Promise values: with no tsconfig the target is ES5,
// whose lib has no Promise constructor.
const PLAIN = `
import init, { Hand } from 'sweephand';
init().then(function () {
  const hand: Hand = Hand.default({ side: 'right' });
  hand.setPreset('fist');
  hand.update();
  const p: Float32Array = hand.positions();
  console.log(p.length / 3);
  hand.free();
});
`;

/**
 * Makes a project in a temporary folder (the built pkg/ as
 * node_modules/sweephand), lets `setup(dir)` add its tsconfig, and runs tsc
 * there with `args`; asserts it reports nothing.
 */
function typeCheck(sources, args, setup = () => {}) {
  const dir = mkdtempSync(join(tmpdir(), 'sweephand-types-'));
  try {
    mkdirSync(join(dir, 'node_modules'));
    symlinkSync(PKG, join(dir, 'node_modules', 'sweephand'), 'dir');
    writeFileSync(join(dir, 'package.json'), JSON.stringify({ name: 'consumer', type: 'module', private: true }));
    for (const [name, text] of Object.entries(sources)) writeFileSync(join(dir, name), text);
    setup(dir);
    // --preserveSymlinks: the package is read as node_modules/sweephand, not as pkg/.
    const r = spawnSync(process.execPath, [TSC, '--noEmit', '--preserveSymlinks', ...args], { cwd: dir, encoding: 'utf8' });
    assert.equal(r.status, 0, `tsc ${args.join(' ')} found errors:\n${r.stdout}${r.stderr}`);
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
}

test('the .d.ts files type-check for es2022 with nodenext, no esnext.disposable', { timeout: 120_000 }, () => {
  typeCheck({ 'consumer.ts': CONSUMER }, ['-p', '.'], (dir) =>
    writeFileSync(
      join(dir, 'tsconfig.json'),
      JSON.stringify({
        compilerOptions: {
          target: 'es2022',
          module: 'nodenext',
          moduleResolution: 'nodenext',
          lib: ['es2022', 'dom'],
          strict: true,
          skipLibCheck: false,
        },
        files: ['consumer.ts'],
      }),
    ),
  );
});

test('the .d.ts files type-check with the tsconfig.json `tsc --init` writes, skipLibCheck off', { timeout: 120_000 }, () => {
  typeCheck({ 'consumer.ts': CONSUMER, 'using.ts': USING }, ['-p', '.'], (dir) => {
    const r = spawnSync(process.execPath, [TSC, '--init'], { cwd: dir, encoding: 'utf8' });
    assert.equal(r.status, 0, `tsc --init failed:\n${r.stdout}${r.stderr}`);
    const path = join(dir, 'tsconfig.json');
    const config = readFileSync(path, 'utf8');
    // The file is JSON with comments; skipLibCheck is its one setting changed here.
    const off = config.replace(/"skipLibCheck":\s*true/, '"skipLibCheck": false');
    assert.notEqual(off, config, `tsc --init wrote no "skipLibCheck": true to turn off:\n${config}`);
    writeFileSync(path, off);
  });
});

test('the .d.ts files type-check with no tsconfig: tsc --strict', { timeout: 120_000 }, () => {
  typeCheck({ 'consumer.ts': PLAIN }, ['--strict', 'consumer.ts']);
});
