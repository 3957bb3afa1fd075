// sweephand for Node.js (>= 18).
//
//   import init, { Hand } from 'sweephand';
//   await init();                       // reads sweephand_wasm_bg.wasm next to this file
//   const hand = Hand.default({ side: 'right' });
//
// Node's fetch cannot read file: URLs, so without an input, and for a file:
// URL or a path, the module is read from disk with node:fs.

import { readFile } from 'node:fs/promises';
import wasmInit, { Hand, Viewer } from './sweephand_wasm.js';
import { guardFreed } from './guard.js';

export * from './sweephand_wasm.js';

guardFreed(Hand, 'Hand');
guardFreed(Viewer, 'Viewer');

const DEFAULT_WASM = new URL('./sweephand_wasm_bg.wasm', import.meta.url);

function isFileLocation(input) {
  if (input instanceof URL) return input.protocol === 'file:';
  if (typeof input === 'string') return !/^[a-z][a-z0-9+.-]*:/i.test(input) || input.startsWith('file:');
  return false;
}

/**
 * Loads and instantiates the WebAssembly module. Call it once, and await it,
 * before using anything else from the package; later calls return the same
 * instance.
 * @param {string | URL | Response | BufferSource | WebAssembly.Module | Promise<any>} [input]
 *   a file path or file: URL (read with node:fs), an http(s) URL (fetched),
 *   the module's bytes, a Response, or a compiled module. Defaults to the
 *   .wasm file shipped beside this one.
 */
export default async function init(input) {
  let source = await (input === undefined ? DEFAULT_WASM : input);
  if (isFileLocation(source)) {
    source = await readFile(source instanceof URL || source.startsWith('file:') ? new URL(source) : source);
  }
  return wasmInit({ module_or_path: source });
}

export { init };
