#!/usr/bin/env node
// Refreshes the screenshots in docs/ that the READMEs show: runs the browser
// suite (tests/browser/) with its screenshot folder set to a fresh temporary
// one (SWEEPHAND_SCREENSHOTS, see tests/browser/harness.mjs) and, only if
// every test passes, copies the screenshots it took into docs/.
//
//   npm run docs          (builds pkg/ first: node scripts/build.mjs)
//   node scripts/docs.mjs (with pkg/ already built)
//
// The quality report's renders (docs/quality/) are `npm run evaluate`'s.

import { spawnSync } from 'node:child_process';
import { copyFileSync, existsSync, mkdtempSync, readdirSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..');
const DOCS = join(ROOT, 'docs');

/** Runs the browser suite with its screenshots in `shots`; copies them into docs/. Returns the exit code. */
function refresh(shots) {
  console.log(`[docs] node --test tests/browser/ (screenshots into ${shots})`);
  const r = spawnSync(process.execPath, ['--test', 'tests/browser/'], {
    cwd: ROOT,
    stdio: 'inherit',
    env: { ...process.env, SWEEPHAND_SCREENSHOTS: shots },
  });
  if (r.error || r.status !== 0) {
    console.error(`[docs] the browser tests failed (${r.error?.message ?? `exit ${r.status ?? r.signal}`}); docs/ is unchanged`);
    return 1;
  }
  const files = readdirSync(shots).filter((f) => f.endsWith('.png')).sort();
  if (files.length === 0) {
    console.error('[docs] the browser tests took no screenshots; docs/ is unchanged');
    return 1;
  }
  const added = files.filter((f) => !existsSync(join(DOCS, f)));
  for (const f of files) copyFileSync(join(shots, f), join(DOCS, f));
  console.log(`[docs] copied ${files.length} screenshots into docs/: ${files.join(', ')}`);
  if (added.length) console.log(`[docs] of which new in docs/: ${added.join(', ')}`);
  return 0;
}

const shots = mkdtempSync(join(tmpdir(), 'sweephand-docs-'));
try {
  process.exitCode = refresh(shots);
} finally {
  rmSync(shots, { recursive: true, force: true });
}
