// The built npm package (pkg/), used from Node.js exactly as a user would.
//
//   npm run build && node --test tests/js/

import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { readFile } from 'node:fs/promises';
import { before, describe, test } from 'node:test';
import { fileURLToPath, pathToFileURL } from 'node:url';

const PKG_DIR = new URL('../../pkg/', import.meta.url);
const WEBXR_GLB = new URL('../fixtures/webxr-generic-hand-right.glb', import.meta.url);
const REST_TOLERANCE = 1e-4; // metres

const REQUIRED_PRESETS = ['rest', 'flat', 'relaxed', 'fist', 'victory', 'point', 'ok', 'pinch', 'thumbs-up'];

let mod;
before(async () => {
  mod = await import(new URL('node.js', PKG_DIR));
  await mod.default();
});

function assertFinite(array, what) {
  for (let i = 0; i < array.length; i++) {
    if (!Number.isFinite(array[i])) assert.fail(`${what}[${i}] is ${array[i]}`);
  }
}

function maxDistance(a, b) {
  assert.equal(a.length, b.length);
  let worst = 0;
  for (let i = 0; i < a.length; i += 3) {
    const d = Math.hypot(a[i] - b[i], a[i + 1] - b[i + 1], a[i + 2] - b[i + 2]);
    if (!(d <= worst)) worst = d; // NaN wins
  }
  return worst;
}

/** Checks the sizes and finiteness of the mesh arrays. Views are taken fresh. */
function assertMeshArrays(hand) {
  const v = hand.vertexCount;
  const t = hand.triangleCount;
  const positions = hand.positions();
  const normals = hand.normals();
  const indices = hand.indices();
  assert.ok(positions instanceof Float32Array);
  assert.ok(normals instanceof Float32Array);
  assert.ok(indices instanceof Uint32Array);
  assert.equal(positions.length, 3 * v);
  assert.equal(normals.length, 3 * v);
  assert.equal(indices.length, 3 * t);
  assertFinite(positions, 'positions');
  assertFinite(normals, 'normals');
  let maxIndex = 0;
  for (const i of indices) if (i > maxIndex) maxIndex = i;
  assert.ok(maxIndex < v, `index ${maxIndex} out of range for ${v} vertices`);
}

/** rest → fist → rest gives the mesh it started with. */
function assertRestRoundTrip(hand) {
  const rest = hand.positions().slice(); // copy: the view is not ours to keep
  hand.setPreset('fist');
  hand.update();
  const fist = hand.positions().slice();
  assertFinite(fist, 'fist positions');
  const moved = maxDistance(rest, fist);
  assert.ok(moved > 0.01, `the fist preset moved no vertex more than ${moved} m`);
  hand.setPreset('rest');
  hand.update();
  const back = hand.positions();
  const err = maxDistance(rest, back);
  assert.ok(err <= REST_TOLERANCE, `rest after fist is ${err} m from the input mesh (limit ${REST_TOLERANCE})`);
}

describe('package.json', () => {
  const pkg = JSON.parse(readFileSync(new URL('package.json', PKG_DIR), 'utf8'));

  test('is the sweephand package, an ES module, version from Cargo.toml', () => {
    const cargo = readFileSync(new URL('../../Cargo.toml', import.meta.url), 'utf8');
    const version = /^\[package\][\s\S]*?^version\s*=\s*"([^"]+)"/m.exec(cargo)[1];
    assert.equal(pkg.name, 'sweephand');
    assert.equal(pkg.version, version);
    assert.equal(pkg.type, 'module');
    // The entry points patch the generated classes (js/guard.js), so they are kept.
    assert.deepEqual(pkg.sideEffects, ['./index.js', './node.js']);
  });

  test('exports map resolves for types, node and browsers, and lists only shipped files', () => {
    const dot = pkg.exports['.'];
    assert.deepEqual(Object.keys(dot), ['types', 'node', 'default']);
    for (const target of Object.values(dot)) {
      const file = new URL(target, PKG_DIR);
      assert.doesNotThrow(() => readFileSync(file), `${target} is missing`);
      assert.ok(pkg.files.includes(target.replace(/^\.\//, '')), `${target} is not in files`);
    }
    for (const f of pkg.files) {
      assert.doesNotThrow(() => readFileSync(new URL(f, PKG_DIR)), `files lists ${f}, which is missing`);
    }
    assert.ok(pkg.files.includes('sweephand_wasm_bg.wasm'));
    for (const licence of ['LICENSE-MIT', 'LICENSE-APACHE']) assert.ok(pkg.files.includes(licence), `${licence} is not shipped`);
  });

  test('no .gitignore in pkg/ (npm pack would drop everything)', async () => {
    await assert.rejects(readFile(new URL('.gitignore', PKG_DIR)), { code: 'ENOENT' });
  });

  test('npm pack ships the wasm, the glue, the entry points and the types', () => {
    const r = spawnSync('npm', ['pack', '--dry-run', '--json', '--ignore-scripts'], {
      cwd: fileURLToPath(PKG_DIR),
      encoding: 'utf8',
    });
    assert.equal(r.status, 0, r.stderr);
    const [info] = JSON.parse(r.stdout);
    const packed = info.files.map((f) => f.path).sort();
    for (const f of pkg.files) assert.ok(packed.includes(f), `npm pack leaves out ${f} (packs ${packed.join(', ')})`);
    assert.ok(packed.includes('package.json'));
    assert.ok(info.size < 2 * 1024 * 1024, `packed size ${info.size} bytes`);
  });

  test('npm publish --dry-run corrects nothing and warns about nothing', () => {
    // --offline and an unreachable registry: nothing leaves the machine, and
    // npm still checks and normalises package.json as a publish does.
    const r = spawnSync('npm', ['publish', '--dry-run', '--offline', '--ignore-scripts', '--registry', 'http://127.0.0.1:9/'], {
      cwd: fileURLToPath(PKG_DIR),
      encoding: 'utf8',
    });
    assert.equal(r.status, 0, r.stderr);
    // Not being logged in is this machine's state, not the package's.
    const warnings = `${r.stdout}\n${r.stderr}`
      .split('\n')
      .filter((line) => /\bwarn\b/i.test(line) && !/requires you to be logged in/.test(line));
    assert.deepEqual(warnings, []);
  });

  test('no placeholder metadata; the bin is a shipped file', () => {
    const strings = [];
    const walk = (v) => (typeof v === 'string' ? strings.push(v) : v && typeof v === 'object' && Object.values(v).forEach(walk));
    walk(pkg);
    for (const s of strings) {
      assert.doesNotMatch(s, /example\.(invalid|com|org|net)|localhost|\bTODO\b|your[- ]?name|placeholder/i, `package.json says ${s}`);
    }
    for (const target of Object.values(pkg.bin)) {
      assert.ok(pkg.files.includes(target), `bin ${target} is not in files`);
      assert.match(readFileSync(new URL(target, PKG_DIR), 'utf8'), /^#!\/usr\/bin\/env node\n/);
    }
  });

  test('the node condition resolves to node.js through the exports map', async () => {
    // Resolve as Node does for `import 'sweephand'` from inside the package.
    const { createRequire } = await import('node:module');
    const viaRequireResolve = createRequire(new URL('package.json', PKG_DIR));
    // require.resolve uses the "require"/"node"/"default" conditions.
    const resolved = viaRequireResolve.resolve('sweephand');
    assert.equal(resolved, fileURLToPath(new URL('node.js', PKG_DIR)));
    const self = await import(pathToFileURL(resolved));
    assert.equal(typeof self.default, 'function');
    assert.equal(typeof self.init, 'function');
    assert.equal(typeof self.Hand, 'function');
  });

  test('index.js (browser entry) exports the same names as node.js', async () => {
    const src = readFileSync(new URL('index.js', PKG_DIR), 'utf8');
    assert.match(src, /export \* from '\.\/sweephand_wasm\.js'/);
    assert.match(src, /export default async function init/);
    assert.match(src, /module_or_path/);
  });
});

describe('init', () => {
  test('is exported by name and by default, and can be called again', async () => {
    assert.equal(mod.init, mod.default);
    const again = await mod.init();
    assert.ok(again.memory instanceof WebAssembly.Memory);
  });

  // Each input kind in a fresh process: the generated init keeps its first
  // instance, so a second call in this process would prove nothing.
  const kinds = {
    'nothing (the .wasm beside node.js)': 'undefined',
    'bytes (Uint8Array)': "new Uint8Array(await readFile(wasmUrl))",
    'an ArrayBuffer': "((b) => b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength))(await readFile(wasmUrl))",
    'a file: URL': 'wasmUrl',
    'a file path string': "fileURLToPath(wasmUrl)",
    'a compiled WebAssembly.Module': "await WebAssembly.compile(await readFile(wasmUrl))",
    'a Response': "new Response(await readFile(wasmUrl), { headers: { 'content-type': 'application/wasm' } })",
    'a promise of bytes': 'readFile(wasmUrl)',
  };
  for (const [kind, expr] of Object.entries(kinds)) {
    test(`takes ${kind}`, () => {
      const script = `
        import { readFile } from 'node:fs/promises';
        import { fileURLToPath } from 'node:url';
        const pkg = ${JSON.stringify(PKG_DIR.href)};
        const wasmUrl = new URL('sweephand_wasm_bg.wasm', pkg);
        const { default: init, Hand } = await import(new URL('node.js', pkg));
        const exports = await init(${expr});
        if (!(exports.memory instanceof WebAssembly.Memory)) throw new Error('init returned no memory');
        const hand = Hand.default({ resolution: 2000 });
        console.log(hand.vertexCount);
        hand.free();
      `;
      const r = spawnSync(process.execPath, ['--input-type=module', '-e', script], { encoding: 'utf8' });
      assert.equal(r.status, 0, `init(${kind}) failed:\n${r.stderr}`);
      assert.ok(Number(r.stdout.trim()) > 0, r.stdout);
      assert.doesNotMatch(r.stderr, /deprecated/i, 'init printed a deprecation warning');
    });
  }
});

describe('Hand.default()', () => {
  let hand;
  before(() => {
    hand = mod.Hand.default();
  });

  test('has about 7,500 vertices, and triangles', () => {
    assert.ok(hand.vertexCount >= 5000 && hand.vertexCount <= 10000, `vertexCount ${hand.vertexCount}`);
    assert.ok(hand.triangleCount > hand.vertexCount, `triangleCount ${hand.triangleCount}`);
    assert.equal(hand.side, 'right');
  });

  test('positions, normals and indices have the right lengths and are finite', () => {
    assertMeshArrays(hand);
    const n = hand.normals();
    for (let i = 0; i < n.length; i += 3) {
      const len = Math.hypot(n[i], n[i + 1], n[i + 2]);
      assert.ok(Math.abs(len - 1) < 1e-3, `normal ${i / 3} has length ${len}`);
    }
  });

  test('is a hand-sized mesh with the wrist at the origin and fingers along +Y', () => {
    const p = hand.positions();
    let minY = Infinity, maxY = -Infinity;
    for (let i = 1; i < p.length; i += 3) {
      minY = Math.min(minY, p[i]);
      maxY = Math.max(maxY, p[i]);
    }
    const length = maxY - minY;
    assert.ok(length > 0.12 && length < 0.3, `hand is ${length} m long along Y`);
    assert.ok(maxY > 0.12, `fingertips reach only y = ${maxY}`);
    const joints = hand.jointPositions();
    assert.equal(joints.length, 25 * 3);
    assertFinite(joints, 'jointPositions');
    assert.ok(Math.hypot(joints[0], joints[1], joints[2]) < 0.02, 'the wrist joint is not at the origin');
  });

  test('options: side and resolution', () => {
    const left = mod.Hand.default({ side: 'left' });
    assert.equal(left.side, 'left');
    assertMeshArrays(left);
    left.free();
    const coarse = mod.Hand.default({ side: 'right', resolution: 2000 });
    assert.ok(coarse.vertexCount < hand.vertexCount, `resolution 2000 gave ${coarse.vertexCount} vertices`);
    assertMeshArrays(coarse);
    coarse.free();
    assert.throws(() => mod.Hand.default({ side: 'middle' }), (e) => e instanceof Error && /side/.test(e.message));
  });

  test('dofNames() lists the DOFs, angle/limits/setAngle work and clamp', () => {
    const names = hand.dofNames();
    assert.ok(Array.isArray(names));
    assert.ok(names.includes('index.mcp.flex'), names.join(', '));
    assert.ok(names.includes('thumb.cmc.twist'), names.join(', '));
    for (const name of names) {
      const [lo, hi] = hand.limits(name);
      assert.ok(Number.isFinite(lo) && Number.isFinite(hi) && lo <= hi, `${name} limits [${lo}, ${hi}]`);
      assert.ok(Number.isFinite(hand.angle(name)), `${name} angle`);
    }
    const name = 'index.mcp.flex';
    const lim = hand.limits(name);
    assert.ok(lim instanceof Float32Array && lim.length === 2);
    const [lo, hi] = lim;
    assert.equal(hand.setAngle(name, hi + 10), hi);
    assert.equal(hand.angle(name), hi);
    assert.equal(hand.setAngle(name, lo - 10), lo);
    assert.equal(hand.angle(name), lo);
    const mid = Math.fround((lo + hi) / 2);
    assert.ok(Math.abs(hand.setAngle(name, mid) - mid) < 1e-6);
    assert.ok(Math.abs(hand.angle(name) - mid) < 1e-6);
    hand.update();
    assertMeshArrays(hand);
  });

  test('presetNames() has the presets, and every preset gives finite positions', () => {
    const presets = hand.presetNames();
    for (const p of REQUIRED_PRESETS) assert.ok(presets.includes(p), `no preset ${p} in ${presets.join(', ')}`);
    for (const p of presets) {
      hand.setPreset(p);
      hand.update();
      assertFinite(hand.positions(), `positions in preset ${p}`);
      assertFinite(hand.normals(), `normals in preset ${p}`);
      assertFinite(hand.jointPositions(), `joints in preset ${p}`);
    }
  });

  test('the rest preset gives back the input mesh', () => {
    const fresh = mod.Hand.default();
    assertRestRoundTrip(fresh);
    fresh.free();
  });

  test('errors: unknown DOF, NaN angle, unknown preset', () => {
    assert.throws(() => hand.setAngle('nope.mcp.flex', 0), (e) => e instanceof Error && e.message.includes('nope.mcp.flex'));
    assert.throws(() => hand.angle('nope.mcp.flex'), (e) => e instanceof Error && e.message.includes('nope.mcp.flex'));
    assert.throws(() => hand.limits('nope.mcp.flex'), (e) => e instanceof Error && e.message.includes('nope.mcp.flex'));
    hand.setAngle('index.mcp.flex', 0.3);
    const before = hand.angle('index.mcp.flex');
    assert.throws(() => hand.setAngle('index.mcp.flex', NaN), Error);
    assert.throws(() => hand.setAngle('index.mcp.flex', Infinity), Error);
    assert.equal(hand.angle('index.mcp.flex'), before, 'a rejected NaN changed the angle');
    assert.throws(() => hand.setPreset('nope'), (e) => e instanceof Error && e.message.includes('nope'));
  });

  test('free() releases the hand', () => {
    const h = mod.Hand.default({ resolution: 2000 });
    h.free();
    // wasm-bindgen nulls the pointer: using a freed hand throws instead of reading garbage.
    assert.throws(() => h.vertexCount);
  });
});

describe('Hand.fromGlb()', () => {
  test('loads the WebXR generic right hand: 1,360 vertices, rest round trip', async () => {
    const bytes = new Uint8Array(await readFile(WEBXR_GLB));
    const hand = mod.Hand.fromGlb(bytes);
    assert.equal(hand.vertexCount, 1360);
    assert.equal(hand.side, 'right');
    assert.ok(hand.triangleCount > 0);
    assertMeshArrays(hand);
    for (const p of hand.presetNames()) {
      hand.setPreset(p);
      hand.update();
      assertFinite(hand.positions(), `WebXR positions in preset ${p}`);
    }
    hand.setPreset('rest');
    hand.update();
    assertRestRoundTrip(hand);
    hand.free();
  });

  test('rejects bytes that are not a .glb with an Error that says so', () => {
    assert.throws(
      () => mod.Hand.fromGlb(new Uint8Array([1, 2, 3])),
      (e) => e instanceof Error && /glb/i.test(e.message),
    );
    assert.throws(() => mod.Hand.fromGlb(new Uint8Array(0)), Error);
  });
});
