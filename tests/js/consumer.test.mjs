// The package as an npm user gets it: `npm pack` the built pkg/, install the
// tarball into an empty project, and run a script there (import, pose a
// preset, read positions, export a glb) and the `sweephand` bin.
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { after, test } from 'node:test';
import { fileURLToPath } from 'node:url';

const PKG = fileURLToPath(new URL('../../pkg', import.meta.url));
const npm = process.platform === 'win32' ? 'npm.cmd' : 'npm';
const dir = mkdtempSync(join(tmpdir(), 'sweephand-consumer-'));
after(() => rmSync(dir, { recursive: true, force: true }));

function sh(cmd, args, cwd) {
  const r = spawnSync(cmd, args, { cwd, encoding: 'utf8' });
  assert.equal(r.status, 0, `${cmd} ${args.join(' ')} failed:\n${r.stdout}\n${r.stderr}`);
  return r.stdout;
}

test('npm pack → npm install → import, pose, read positions, export a glb, run the bin', () => {
  const packed = JSON.parse(sh(npm, ['pack', PKG, '--json', '--pack-destination', dir], dir));
  const tarball = join(dir, packed[0].filename);
  const files = packed[0].files.map((f) => f.path);
  for (const f of ['package.json', 'README.md', 'index.js', 'node.js', 'index.d.ts', 'cli.js', 'sweephand_wasm_bg.wasm']) {
    assert.ok(files.includes(f), `the tarball lacks ${f}`);
  }
  const app = join(dir, 'app');
  sh('mkdir', ['-p', app], dir);
  writeFileSync(join(app, 'package.json'), JSON.stringify({ name: 'app', private: true, type: 'module' }));
  sh(npm, ['install', '--offline', '--no-audit', '--no-fund', tarball], app);
  writeFileSync(join(app, 'main.js'), `
import { writeFileSync } from 'node:fs';
import init, { Hand } from 'sweephand';
await init();
const hand = Hand.default({ side: 'left' });
hand.setPreset('fist');
hand.update();
const p = hand.positions();
if (p.length !== 3 * hand.vertexCount || !p.every(Number.isFinite)) throw new Error('bad positions');
writeFileSync('fist.glb', hand.toGlb({ skinned: true }));
// Symbol.dispose frees it, as \`using\` will where the syntax exists.
const scoped = Hand.default({ resolution: 1000 });
scoped[Symbol.dispose]();
let freed = false;
try { scoped.update(); } catch { freed = true; }
if (!freed) throw new Error('Symbol.dispose did not free the hand');
hand.free();
console.log('ok', p.length / 3);
`);
  const out = sh(process.execPath, ['main.js'], app);
  assert.match(out, /^ok \d+/);
  const glb = readFileSync(join(app, 'fist.glb'));
  assert.equal(glb.subarray(0, 4).toString(), 'glTF');
  const help = sh(join(app, 'node_modules', '.bin', 'sweephand'), ['--help'], app);
  assert.match(help, /Usage: sweephand/);
  sh(join(app, 'node_modules', '.bin', 'sweephand'), ['--preset', 'pinch', '-o', 'pinch.glb'], app);
  assert.ok(existsSync(join(app, 'pinch.glb')));
});
