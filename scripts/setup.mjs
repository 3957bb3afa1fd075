#!/usr/bin/env node
// Installs whatever the build and the tests need and is missing, and skips
// whatever is already there. Plain Node with no dependencies: it runs before
// `npm install`, so it must not import anything from node_modules.
//
//   node scripts/setup.mjs [--rust] [--npm] [--chromium] [--all] [--check]
//
//   --rust      the wasm32-unknown-unknown target, wasm-pack, and
//               wasm-bindgen-cli at the wasm-bindgen version in Cargo.lock
//   --npm       node_modules, from package-lock.json (npm ci / npm install)
//   --chromium  Debian's chromium (/usr/bin/chromium), for the browser tests
//   --all       all of the above (what `npm test` and .ci/run use)
//   --check     only report what is missing; install nothing (exit 1 if any)
//
// With no flag it does --rust --npm (what `npm start` needs).

import { spawnSync } from 'node:child_process';
import { existsSync, readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

export const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..');
export const WASM_TARGET = 'wasm32-unknown-unknown';
/** wasm-pack version installed when none is on PATH (any installed one is accepted). */
export const WASM_PACK_VERSION = '0.15.1';
export const CHROMIUM_PATH = process.env.CHROMIUM_PATH || '/usr/bin/chromium';

const log = (msg) => console.log(`[setup] ${msg}`);

class SetupError extends Error {}

/** Runs a command, inheriting stdio. Throws on failure unless `allowFail`. */
function run(cmd, args, { allowFail = false, cwd = ROOT, env = {} } = {}) {
  log(`$ ${[cmd, ...args].join(' ')}`);
  const r = spawnSync(cmd, args, { stdio: 'inherit', cwd, env: { ...process.env, ...env } });
  if (r.error) {
    if (allowFail) return false;
    throw new SetupError(`could not run ${cmd}: ${r.error.message}`);
  }
  if (r.status !== 0) {
    if (allowFail) return false;
    throw new SetupError(`${cmd} ${args.join(' ')} exited with ${r.status ?? r.signal}`);
  }
  return true;
}

/** Runs a command and returns its trimmed stdout, or null when it cannot run or fails. */
function capture(cmd, args) {
  const r = spawnSync(cmd, args, { encoding: 'utf8', cwd: ROOT, env: process.env });
  if (r.error || r.status !== 0) return null;
  return r.stdout.trim();
}

/**
 * The wasm-bindgen version the crate builds with: from Cargo.lock, or, when
 * there is no Cargo.lock yet, from the exact pin (`=x.y.z`) in Cargo.toml.
 * The CLI must match it exactly, or wasm-bindgen refuses the module.
 */
export function wasmBindgenVersion(root = ROOT) {
  const lockPath = join(root, 'Cargo.lock');
  if (existsSync(lockPath)) {
    const lock = readFileSync(lockPath, 'utf8');
    for (const block of lock.split('[[package]]')) {
      const name = /^\s*name\s*=\s*"([^"]+)"/m.exec(block)?.[1];
      if (name === 'wasm-bindgen') {
        const version = /^\s*version\s*=\s*"([^"]+)"/m.exec(block)?.[1];
        if (version) return version;
      }
    }
  }
  const toml = readFileSync(join(root, 'Cargo.toml'), 'utf8');
  const pin = /^\s*wasm-bindgen\s*=\s*(?:\{[^}]*version\s*=\s*)?"=?\s*([0-9][^"]*)"/m.exec(toml)?.[1];
  if (pin) return pin.trim();
  throw new SetupError('cannot find the wasm-bindgen version in Cargo.lock or Cargo.toml');
}

function ensureRust({ check }) {
  const missing = [];
  if (capture('cargo', ['--version']) === null) {
    throw new SetupError('cargo is not on PATH: install Rust with rustup first (https://rustup.rs)');
  }

  // 1. the wasm32 target
  const targets = capture('rustup', ['target', 'list', '--installed']);
  if (targets === null) {
    // No rustup (a distro toolchain, say): trust the sysroot instead.
    const sysroot = capture('rustc', ['--print', 'sysroot']);
    if (!sysroot || !existsSync(join(sysroot, 'lib', 'rustlib', WASM_TARGET))) {
      throw new SetupError(`the ${WASM_TARGET} target is missing and there is no rustup to add it`);
    }
    log(`ok: ${WASM_TARGET} target`);
  } else if (targets.split(/\s+/).includes(WASM_TARGET)) {
    log(`ok: ${WASM_TARGET} target`);
  } else if (check) {
    missing.push(`rustup target add ${WASM_TARGET}`);
  } else {
    run('rustup', ['target', 'add', WASM_TARGET]);
  }

  // 2. wasm-pack (any version; a fresh machine gets WASM_PACK_VERSION)
  const wp = capture('wasm-pack', ['--version']);
  if (wp !== null) {
    log(`ok: ${wp}`);
  } else if (check) {
    missing.push(`cargo install --locked wasm-pack --version ${WASM_PACK_VERSION}`);
  } else {
    run('cargo', ['install', '--locked', 'wasm-pack', '--version', WASM_PACK_VERSION]);
  }

  // 3. wasm-bindgen-cli at exactly the version in Cargo.lock
  const want = wasmBindgenVersion();
  const have = capture('wasm-bindgen', ['--version']);
  const haveVersion = have?.split(/\s+/)[1];
  if (haveVersion === want) {
    log(`ok: ${have}`);
  } else if (check) {
    missing.push(`cargo install --locked wasm-bindgen-cli --version ${want}`);
  } else {
    if (have) log(`wasm-bindgen on PATH is ${haveVersion}, the crate needs ${want}`);
    const args = ['install', 'wasm-bindgen-cli', '--version', want, '--force'];
    // --locked first (reproducible). Its lockfile can name a dependency
    // version that the registry no longer serves (yanked); then let cargo
    // resolve compatible versions itself.
    if (!run('cargo', [args[0], '--locked', ...args.slice(1)], { allowFail: true })) {
      log('cargo install --locked failed; retrying without --locked');
      run('cargo', args);
    }
    const after = capture('wasm-bindgen', ['--version']);
    if (after?.split(/\s+/)[1] !== want) {
      throw new SetupError(`installed wasm-bindgen-cli but \`wasm-bindgen --version\` says ${after}: is ~/.cargo/bin on PATH?`);
    }
    log(`ok: ${after}`);
  }
  return missing;
}

/**
 * Whether node_modules matches package-lock.json: every package the lock
 * lists is installed at the locked version. Returns a reason string when
 * stale, or null when up to date.
 */
export function npmStaleReason(root = ROOT) {
  const lockPath = join(root, 'package-lock.json');
  if (!existsSync(join(root, 'node_modules'))) return 'node_modules is missing';
  if (!existsSync(lockPath)) return 'package-lock.json is missing';
  const lock = JSON.parse(readFileSync(lockPath, 'utf8'));
  const pkg = JSON.parse(readFileSync(join(root, 'package.json'), 'utf8'));
  const lockRoot = lock.packages?.[''] ?? {};
  for (const field of ['dependencies', 'devDependencies', 'optionalDependencies']) {
    if (JSON.stringify(sortKeys(pkg[field])) !== JSON.stringify(sortKeys(lockRoot[field]))) {
      return `package.json ${field} differ from package-lock.json`;
    }
  }
  for (const [path, entry] of Object.entries(lock.packages ?? {})) {
    if (path === '' || entry.link || !path.startsWith('node_modules/')) continue;
    const manifest = join(root, path, 'package.json');
    if (!existsSync(manifest)) {
      if (entry.optional) continue; // optional packages for other platforms
      return `${path} is not installed`;
    }
    const version = JSON.parse(readFileSync(manifest, 'utf8')).version;
    if (entry.version && version !== entry.version) {
      return `${path} is ${version}, package-lock.json wants ${entry.version}`;
    }
  }
  return null;
}

function sortKeys(obj) {
  if (!obj || Object.keys(obj).length === 0) return {};
  return Object.fromEntries(Object.entries(obj).sort(([a], [b]) => a.localeCompare(b)));
}

function lockMatchesPackageJson(root = ROOT) {
  const lockPath = join(root, 'package-lock.json');
  if (!existsSync(lockPath)) return false;
  const lock = JSON.parse(readFileSync(lockPath, 'utf8'));
  const pkg = JSON.parse(readFileSync(join(root, 'package.json'), 'utf8'));
  const lockRoot = lock.packages?.[''] ?? {};
  return ['dependencies', 'devDependencies', 'optionalDependencies'].every(
    (f) => JSON.stringify(sortKeys(pkg[f])) === JSON.stringify(sortKeys(lockRoot[f])),
  );
}

function ensureNpm({ check }) {
  const reason = npmStaleReason();
  if (reason === null) {
    log('ok: node_modules matches package-lock.json');
    return [];
  }
  log(`npm dependencies: ${reason}`);
  // `npm ci` installs exactly the lock; when package.json was edited and the
  // lock is behind, only `npm install` can bring the lock up to date (never
  // in CI, where a lock that disagrees with package.json is an error).
  const useCi = lockMatchesPackageJson() || process.env.CI === 'true';
  const args = useCi ? ['ci'] : ['install'];
  if (check) return [`npm ${args.join(' ')}`];
  run('npm', [...args, '--no-audit', '--no-fund']);
  const still = npmStaleReason();
  if (still !== null) throw new SetupError(`after npm ${args[0]}: ${still}`);
  log('ok: node_modules matches package-lock.json');
  return [];
}

function ensureChromium({ check }) {
  if (existsSync(CHROMIUM_PATH)) {
    log(`ok: ${CHROMIUM_PATH}`);
    return [];
  }
  const cmd = 'apt-get update && apt-get install -y chromium';
  if (check) return [cmd];
  const isRoot = typeof process.getuid === 'function' && process.getuid() === 0;
  if (!isRoot) {
    throw new SetupError(
      `${CHROMIUM_PATH} is missing. The browser tests use Debian's chromium; install it with:\n` +
        `    sudo sh -c '${cmd}'\n` +
        '  (or point CHROMIUM_PATH at another Chromium build) and run this again.',
    );
  }
  const env = { DEBIAN_FRONTEND: 'noninteractive' };
  run('apt-get', ['update'], { env });
  run('apt-get', ['install', '-y', 'chromium'], { env });
  if (!existsSync(CHROMIUM_PATH)) throw new SetupError(`apt-get installed chromium but ${CHROMIUM_PATH} is still missing`);
  log(`ok: ${CHROMIUM_PATH}`);
  return [];
}

function main(argv) {
  const flags = new Set(argv);
  for (const f of flags) {
    if (!['--rust', '--npm', '--chromium', '--all', '--check', '--help', '-h'].includes(f)) {
      console.error(`[setup] unknown flag ${f}`);
      process.exit(2);
    }
  }
  if (flags.has('--help') || flags.has('-h')) {
    const src = readFileSync(fileURLToPath(import.meta.url), 'utf8');
    console.log(src.split('\n').slice(1, 15).map((l) => l.replace(/^\/\/ ?/, '')).join('\n'));
    return;
  }
  const all = flags.has('--all');
  const none = !['--rust', '--npm', '--chromium', '--all'].some((f) => flags.has(f));
  const check = flags.has('--check');
  const started = Date.now();
  const missing = [];
  try {
    if (all || none || flags.has('--rust')) missing.push(...ensureRust({ check }));
    if (all || none || flags.has('--npm')) missing.push(...ensureNpm({ check }));
    if (all || flags.has('--chromium')) missing.push(...ensureChromium({ check }));
  } catch (e) {
    if (e instanceof SetupError) {
      console.error(`[setup] error: ${e.message}`);
      process.exit(1);
    }
    throw e;
  }
  if (missing.length) {
    console.error(`[setup] missing (run these, or run setup without --check):\n  ${missing.join('\n  ')}`);
    process.exit(1);
  }
  log(`done in ${((Date.now() - started) / 1000).toFixed(1)} s`);
}

if (process.argv[1] && fileURLToPath(import.meta.url) === process.argv[1]) {
  main(process.argv.slice(2));
}
