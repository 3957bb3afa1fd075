#!/usr/bin/env node
// Builds the publishable npm package `sweephand` into pkg/:
//
//   1. wasm-pack build --target web --release --mode no-install
//        --out-dir pkg --out-name sweephand_wasm
//   2. replaces wasm-pack's pkg/package.json with the package's own
//      (version from Cargo.toml, one exports map for browsers and Node)
//   3. copies the entry points from js/ (index.js, node.js, guard.js, index.d.ts, cli.js: the `sweephand` bin) and
//      the package's README.md and the licence files
//   4. removes wasm-pack's pkg/.gitignore, so `npm pack` keeps the files
//   5. rewrites the generated classes' `[Symbol.dispose]` declarations so
//      the types compile with any TypeScript lib (portableDispose below)
//
// Flags: --dev builds without --release (faster, bigger, slower at run time).

import { spawnSync } from 'node:child_process';
import { copyFileSync, existsSync, readFileSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..');
const PKG = join(ROOT, 'pkg');
const OUT_NAME = 'sweephand_wasm';
/** The crate's licences (MIT OR Apache-2.0), shipped with the package. */
const LICENSE_FILES = ['LICENSE-MIT', 'LICENSE-APACHE'];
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
    files: [...ENTRY_FILES, ...GENERATED_FILES, 'README.md', ...LICENSE_FILES],
    // The entry points patch the generated classes (js/guard.js).
    sideEffects: ['./index.js', './node.js'],
    engines: { node: '>=18' },
    keywords: ['hand', 'skinning', 'deformation', 'webassembly', 'webgl'],
  };
  if (cargo.repository) pkg.repository = { type: 'git', url: cargo.repository };
  for (const k of Object.keys(pkg)) if (pkg[k] === undefined) delete pkg[k];
  return pkg;
}

/**
 * wasm-bindgen declares `[Symbol.dispose](): void` in every class of
 * sweephand_wasm.d.ts, which compiles only where the consumer's lib declares
 * `Symbol.dispose` (`esnext.disposable`; not es2022, not what `tsc --strict`
 * alone gives). This moves each one into an interface merged with its
 * class, keyed by the `Symbol.dispose` the consumer's program declares, or
 * by nothing where it declares none. With that lib, `using` and
 * `hand[Symbol.dispose]()` type-check as before; without it the key is
 * `never` and the declarations need no particular lib. The generated
 * JavaScript, which defines the method wherever the engine has
 * `Symbol.dispose`, is left as it is. The trailing `export {}` keeps the
 * helper type out of the module's exports.
 */
export function portableDispose(dts) {
  const classes = [];
  let current = null;
  const lines = dts.split('\n').filter((line) => {
    const open = /^export class (\w+)\b/.exec(line);
    if (open) current = open[1];
    if (!/^\s*\[Symbol\.dispose\]\(\): void;\s*$/.test(line)) return true;
    if (!current) throw new Error('[Symbol.dispose] declared outside a class');
    classes.push(current);
    return false;
  });
  const out = lines.join('\n');
  const code = out.replace(/\/\*[\s\S]*?\*\//g, '').replace(/\/\/.*$/gm, '');
  if (code.includes('Symbol.dispose')) throw new Error(`${OUT_NAME}.d.ts uses Symbol.dispose in a form the build does not rewrite`);
  if (classes.length === 0) return dts;
  return (
    out.replace(/\n*$/, '\n') +
    `
/**
 * \`typeof Symbol.dispose\` where the program's lib declares it
 * (\`esnext.disposable\`, TypeScript 5.2+), \`never\` where it does not.
 */
type SymbolDisposeKey = typeof globalThis extends { Symbol: { dispose: infer K extends symbol } } ? K : never;
// \`[Symbol.dispose]()\` frees the object as \`free()\` does (what \`using\`
// calls), where the engine has \`Symbol.dispose\`.
${classes.map((c) => `export interface ${c} extends Record<SymbolDisposeKey, () => void> {}\n`).join('')}export {};
`
  );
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
  for (const f of LICENSE_FILES) copyFileSync(join(ROOT, f), join(PKG, f));
  rmSync(join(PKG, '.gitignore'), { force: true });
  const dts = join(PKG, `${OUT_NAME}.d.ts`);
  writeFileSync(dts, portableDispose(readFileSync(dts, 'utf8')));

  const wasmKiB = statSync(join(PKG, `${OUT_NAME}_bg.wasm`)).size / 1024;
  console.log(
    `[build] pkg/ is sweephand@${pkg.version} (${OUT_NAME}_bg.wasm ${wasmKiB.toFixed(0)} KiB) ` +
      `in ${((Date.now() - started) / 1000).toFixed(1)} s`,
  );
}

if (process.argv[1] && fileURLToPath(import.meta.url) === process.argv[1]) {
  main(process.argv.slice(2));
}
