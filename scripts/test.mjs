#!/usr/bin/env node
// Runs every test suite in order and stops at the first failure:
//
//   1. cargo test --all-targets                 native Rust tests
//   2. wasm-pack test --node --mode no-install  Rust tests compiled to wasm, in Node
//   3. npm run build                            the npm package into pkg/
//   4. node --test tests/js/                    the package from Node.js
//   5. node --test tests/browser/               the demo page in headless Chromium
//                                               (screenshots into tests/browser/out/)
//
// `npm test` runs `node scripts/setup.mjs --all` first; this script assumes
// the tools are there. Pick suites by number or name:
//   node scripts/test.mjs 4 5      node scripts/test.mjs js browser

import { spawnSync } from 'node:child_process';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..');
const npm = process.platform === 'win32' ? 'npm.cmd' : 'npm';

const SUITES = [
  { key: 'cargo', name: 'native Rust tests', cmd: 'cargo', args: ['test', '--all-targets'] },
  { key: 'wasm', name: 'Rust tests on wasm32 in Node', cmd: 'wasm-pack', args: ['test', '--node', '--mode', 'no-install'] },
  { key: 'build', name: 'build the npm package (pkg/)', cmd: npm, args: ['run', 'build'] },
  { key: 'js', name: 'the package from Node.js', cmd: process.execPath, args: ['--test', 'tests/js/'] },
  { key: 'browser', name: 'the demo page in Chromium', cmd: process.execPath, args: ['--test', 'tests/browser/'] },
];

function pick(argv) {
  if (argv.length === 0) return SUITES;
  return argv.map((a) => {
    const s = SUITES[Number(a) - 1] ?? SUITES.find((x) => x.key === a);
    if (!s) {
      console.error(`unknown suite ${a}; suites: ${SUITES.map((x, i) => `${i + 1}=${x.key}`).join(' ')}`);
      process.exit(2);
    }
    return s;
  });
}

function banner(text) {
  const line = '='.repeat(Math.max(72, text.length + 8));
  console.log(`\n${line}\n=== ${text}\n${line}`);
}

const suites = pick(process.argv.slice(2));
const results = [];
let failed = false;
const t0 = Date.now();
for (const [i, s] of suites.entries()) {
  const label = `[${i + 1}/${suites.length}] ${s.name}: ${[s.cmd === process.execPath ? 'node' : s.cmd, ...s.args].join(' ')}`;
  banner(label);
  const started = Date.now();
  const r = spawnSync(s.cmd, s.args, { cwd: ROOT, stdio: 'inherit', env: process.env });
  const secs = (Date.now() - started) / 1000;
  const ok = !r.error && r.status === 0;
  results.push({ s, ok, secs });
  if (!ok) {
    const why = r.error ? r.error.message : `exit code ${r.status ?? r.signal}`;
    banner(`FAILED: ${s.name} (${why}) after ${secs.toFixed(1)} s`);
    failed = true;
    break;
  }
  console.log(`--- ok: ${s.name} in ${secs.toFixed(1)} s`);
}

const passed = results.filter((r) => r.ok).length;
const failedCount = results.length - passed;
const skipped = suites.length - results.length;
console.log('\nsummary:');
for (const r of results) console.log(`  ${r.ok ? 'ok  ' : 'FAIL'} ${r.s.name} (${r.secs.toFixed(1)} s)`);
for (const s of suites.slice(results.length)) console.log(`  skip ${s.name} (not run after the failure)`);
console.log(`  total ${((Date.now() - t0) / 1000).toFixed(1)} s`);
const counts = `${passed} passed, ${failedCount} failed${skipped ? `, ${skipped} skipped` : ''}`;
console.log(`suites: ${counts}`);
process.exit(failed ? 1 : 0);
