#!/usr/bin/env node
// Builds the publishable npm package `sweephand` into pkg/:
//
//   1. wasm-pack build --target web --release --mode no-install
//        --out-dir pkg --out-name sweephand_wasm
//   2. replaces wasm-pack's pkg/package.json with the package's own
//      (version from Cargo.toml, one exports map for browsers and Node)
//   3. copies the entry points from js/ (index.js, node.js, guard.js, index.d.ts, cli.js: the `sweephand` bin) and
//      the package's README.md
//   4. removes wasm-pack's pkg/.gitignore, so `npm pack` keeps the files
//
// Flags: --dev builds without --release (faster, bigger, slower at run time).

import { spawnSync } from 'node:child_process';
import { copyFileSync, existsSync, readFileSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..');
const PKG = join(ROOT, 'pkg');
const OUT_NAME = 'sweephand_wasm';
const ENTRY_FILES = ['index.js', 'node.js', 'guard.js', 'index.d.ts', 'cli.js'];
const GENERATED_FILES = [`${OUT_NAME}.js`, `${OUT_NAME}.d.ts`, `${OUT_NAME}_bg.wasm`, `${OUT_NAME}_bg.wasm.d.ts`];

/** [package] fields of Cargo.toml that the npm package repeats. */
export function cargoPackage(root = ROOT) {
  const toml = readFileSync(join(root, 'Cargo.toml'), 'utf8');
  const section = /^\[package\]\s*$([\s\S]*?)(?=^\[)/m.exec(toml + '\n[')?.[1] ?? '';
  const field = (name) => new RegExp(`^\\s*${name}\\s*=\\s*"([^"]*)"`, 'm').exec(section)?.[1];
  const version = field('version');
  if (!version) throw new Error('no version in the [package] section of Cargo.toml');
  return {
    version,
    description: field('description'),
    license: field('license'),
    repository: field('repository'),
  };
}

export function packageJson(cargo) {
  const pkg = {
    name: 'sweephand',
    version: cargo.version,
    description: cargo.description,
    license: cargo.license,
    type: 'module',
    exports: {
      '.': {
        types: './index.d.ts',
        node: './node.js',
        default: './index.js',
      },
    },
    types: './index.d.ts',
    bin: { sweephand: 'cli.js' },
    files: [...ENTRY_FILES, ...GENERATED_FILES, 'README.md'],
    // The entry points patch the generated classes (js/guard.js).
    sideEffects: ['./index.js', './node.js'],
    engines: { node: '>=18' },
    keywords: ['hand', 'skinning', 'deformation', 'webassembly', 'webgl'],
  };
  if (cargo.repository) pkg.repository = { type: 'git', url: cargo.repository };
  for (const k of Object.keys(pkg)) if (pkg[k] === undefined) delete pkg[k];
  return pkg;
}

function main(argv) {
  const dev = argv.includes('--dev');
  const started = Date.now();
  const args = [
    'build',
    '--target', 'web',
    dev ? '--dev' : '--release',
    '--mode', 'no-install',
    '--out-dir', 'pkg',
    '--out-name', OUT_NAME,
  ];
  console.log(`[build] $ wasm-pack ${args.join(' ')}`);
  const r = spawnSync('wasm-pack', args, { cwd: ROOT, stdio: 'inherit' });
  if (r.error) {
    console.error(`[build] could not run wasm-pack (${r.error.message}); run \`node scripts/setup.mjs --rust\` first`);
    process.exit(1);
  }
  if (r.status !== 0) {
    console.error(`[build] wasm-pack failed with ${r.status ?? r.signal}`);
    process.exit(1);
  }

  for (const f of GENERATED_FILES) {
    if (!existsSync(join(PKG, f))) {
      console.error(`[build] wasm-pack did not write pkg/${f}`);
      process.exit(1);
    }
  }
  const pkg = packageJson(cargoPackage());
  writeFileSync(join(PKG, 'package.json'), JSON.stringify(pkg, null, 2) + '\n');
  for (const f of ENTRY_FILES) copyFileSync(join(ROOT, 'js', f), join(PKG, f));
  // The package's own README (for its users), not the repository's (for developers).
  copyFileSync(join(ROOT, 'js', 'README.md'), join(PKG, 'README.md'));
  rmSync(join(PKG, '.gitignore'), { force: true });

  const wasmKiB = statSync(join(PKG, `${OUT_NAME}_bg.wasm`)).size / 1024;
  console.log(
    `[build] pkg/ is sweephand@${pkg.version} (${OUT_NAME}_bg.wasm ${wasmKiB.toFixed(0)} KiB) ` +
      `in ${((Date.now() - started) / 1000).toFixed(1)} s`,
  );
}

if (process.argv[1] && fileURLToPath(import.meta.url) === process.argv[1]) {
  main(process.argv.slice(2));
}
