// sweephand for browsers and bundlers.
//
//   import init, { Hand } from 'sweephand';
//   await init();                       // fetches sweephand_wasm_bg.wasm next to this file
//   const hand = Hand.default({ side: 'right' });
//
// `init(input)` also takes the module's bytes, a URL, a Response, or a
// compiled WebAssembly.Module (see index.d.ts).

import wasmInit, { Hand, Viewer } from './sweephand_wasm.js';
import { guardFreed } from './guard.js';

export * from './sweephand_wasm.js';

guardFreed(Hand, 'Hand');
guardFreed(Viewer, 'Viewer');

/**
 * Loads and instantiates the WebAssembly module. Call it once, and await it,
 * before using anything else from the package; later calls return the same
 * instance.
 * @param {RequestInfo | URL | Response | BufferSource | WebAssembly.Module | Promise<any>} [input]
 */
export default async function init(input) {
  return input === undefined ? wasmInit() : wasmInit({ module_or_path: input });
}

export { init };
