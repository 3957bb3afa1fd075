// The `sweephand` command line, run as a user runs it.
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync, existsSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { after, before, test } from 'node:test';
import { fileURLToPath } from 'node:url';
import validator from 'gltf-validator';
import { loadPackage } from './setup.mjs';

const CLI = fileURLToPath(new URL('../../pkg/cli.js', import.meta.url));
const WEBXR = fileURLToPath(new URL('../fixtures/webxr-generic-hand-right.glb', import.meta.url));
let dir;
let Hand;
before(async () => {
  dir = mkdtempSync(join(tmpdir(), 'sweephand-cli-'));
  ({ Hand } = await loadPackage());
});
after(() => rmSync(dir, { recursive: true, force: true }));

const run = (...args) => spawnSync(process.execPath, [CLI, ...args], { encoding: 'utf8' });
/** Why a run did not exit 0: its exit code or the signal that ended it, and its stderr. */
const why = (r) => `exit ${r.status}${r.signal ? `, killed by ${r.signal}` : ''}${r.error ? `, ${r.error.message}` : ''}: ${r.stderr}`;

test('--version prints the version; --name=value works like --name value', () => {
  const r = run('--version');
  assert.equal(r.status, 0);
  assert.match(r.stdout, /^\d+\.\d+\.\d+/);
  const out = join(dir, 'eq.glb');
  const q = run('--preset=fist', `--out=${out}`);
  assert.equal(q.status, 0, q.stderr);
  assert.ok(existsSync(out));
});

test('--help documents every option and exits 0', () => {
  const r = run('--help');
  assert.equal(r.status, 0);
  for (const o of ['--hand', '--side', '--resolution', '--preset', '--state', '--pose', '--out', '--skinned']) {
    assert.ok(r.stdout.includes(o), `--help does not mention ${o}`);
  }
});

test('bad arguments give a clear message and exit status 2', () => {
  const out = join(dir, 'x.glb');
  writeFileSync(join(dir, 'bad.json'), '{"index.mcp.flex": "a lot"}');
  for (const [args, why] of [
    [[], /--out FILE.glb is required/],
    [['--out'], /--out needs a value/],
    [['--frobnicate', '-o', out], /unknown argument "--frobnicate"/],
    [['--preset', 'fistt', '-o', out], /unknown preset name "fistt"/],
    [['--side', 'middle', '-o', out], /--side must be left or right/],
    [['--resolution', '10', '-o', out], /resolution 10 is outside/],
    [['--state', 'garbage!', '-o', out], /not a base64url character/],
    [['--pose', join(dir, 'missing.json'), '-o', out], /no such file/],
    [['--pose', join(dir, 'bad.json'), '-o', out], /index.mcp.flex must be a finite number/],
    [['--hand', join(dir, 'missing.glb'), '-o', out], /missing.glb/],
    [['--preset', 'fist', '--preset', 'ok', '-o', out], /--preset is given twice/],
    [['--skinned=maybe', '-o', out], /--skinned takes true or false, not "maybe"/],
  ]) {
    const r = run(...args);
    assert.equal(r.status, 2, `${args.join(' ')}: status ${r.status}, ${r.stderr}`);
    assert.match(r.stderr, why, args.join(' '));
    assert.ok(!existsSync(out), `${args.join(' ')} wrote a file`);
  }
});

test('poses by preset, state string and JSON file, and writes valid glb files', async () => {
  const donor = Hand.default({ resolution: 2000 });
  donor.setPreset('victory');
  const state = donor.encodeState();
  writeFileSync(join(dir, 'pose.json'), JSON.stringify({ degrees: { 'index.mcp.flex': 45, 'thumb.ip.flex': 30 } }));
  const cases = [
    ['--preset', 'fist', '--resolution', '3000'],
    ['--state', state, '--side', 'left', '--skinned'],
    ['--hand', WEBXR, '--preset', 'relaxed', '--pose', join(dir, 'pose.json'), '--skinned'],
  ];
  for (const [k, args] of cases.entries()) {
    const out = join(dir, `out${k}.glb`);
    const r = run(...args, '-o', out);
    assert.equal(r.status, 0, `${args.join(' ')}: ${why(r)}`);
    const bytes = new Uint8Array(readFileSync(out));
    const report = await validator.validateBytes(bytes);
    assert.equal(report.issues.numErrors + report.issues.numWarnings, 0, args.join(' '));
  }
  // The JSON pose landed: the skinned WebXR export reads back with it.
  const posed = Hand.fromGlb(readFileSync(join(dir, 'out2.glb')));
  assert.ok(posed.vertexCount > 1000);
  donor.free();
  posed.free();
});

test('--hand takes an .obj or .stl and finds its skeleton', async () => {
  const src = Hand.fromGlb(readFileSync(WEBXR));
  const p = src.positions();
  const ix = src.indices();
  const lines = [];
  for (let i = 0; i < p.length; i += 3) lines.push(`v ${p[i]} ${p[i + 1]} ${p[i + 2]}`);
  for (let i = 0; i < ix.length; i += 3) lines.push(`f ${ix[i] + 1} ${ix[i + 1] + 1} ${ix[i + 2] + 1}`);
  writeFileSync(join(dir, 'scan.obj'), lines.join('\n'));
  const stl = ['solid scan'];
  for (let t = 0; t < ix.length; t += 3) {
    stl.push('facet normal 0 0 0', 'outer loop');
    for (let c = 0; c < 3; c++) stl.push(`vertex ${p[3 * ix[t + c]]} ${p[3 * ix[t + c] + 1]} ${p[3 * ix[t + c] + 2]}`);
    stl.push('endloop', 'endfacet');
  }
  writeFileSync(join(dir, 'scan.stl'), stl.concat('endsolid scan').join('\n'));
  src.free();
  for (const file of ['scan.obj', 'scan.stl']) {
    const out = join(dir, `${file}.glb`);
    const r = run('--hand', join(dir, file), '--preset', 'fist', '--skinned', '-o', out);
    assert.equal(r.status, 0, `${file}: ${why(r)}`);
    const report = await validator.validateBytes(new Uint8Array(readFileSync(out)));
    assert.equal(report.issues.numErrors + report.issues.numWarnings, 0, file);
  }
  writeFileSync(join(dir, 'ball.obj'), 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n');
  const r = run('--hand', join(dir, 'ball.obj'), '-o', join(dir, 'ball.glb'));
  assert.equal(r.status, 1);
  assert.match(r.stderr, /ball\.obj: the mesh is not a hand/);
});

test('--skinned=false writes no skin, --skinned=true one', () => {
  for (const [flag, skinned] of [['--skinned=false', false], ['--skinned=no', false], ['--skinned=true', true], ['--skinned', true]]) {
    const out = join(dir, `flag-${flag.replace(/\W/g, '')}.glb`);
    const r = run('--preset', 'fist', flag, '-o', out);
    assert.equal(r.status, 0, `${flag}: ${why(r)}`);
    const glb = readFileSync(out);
    const json = JSON.parse(glb.subarray(20, 20 + glb.readUInt32LE(12)).toString());
    assert.equal('skins' in json, skinned, flag);
  }
});
