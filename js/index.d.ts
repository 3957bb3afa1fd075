// Types for the `sweephand` package: everything the generated bindings
// export, plus `init`, which loads the WebAssembly module.

export * from './sweephand_wasm.js';

import type { InitOutput } from './sweephand_wasm.js';

/**
 * What `init` accepts:
 * - nothing: the `sweephand_wasm_bg.wasm` file shipped next to the module
 *   (fetched in browsers, read from disk in Node.js);
 * - the module's bytes (`ArrayBuffer`, `Uint8Array`, any `BufferSource`);
 * - a URL (`URL` or string) to fetch — in Node.js a file path or `file:` URL
 *   is read from disk;
 * - a `Response` (or a `Request`), e.g. `fetch('/sweephand_wasm_bg.wasm')`;
 * - a compiled `WebAssembly.Module`;
 * - or a promise of any of these.
 */
export type SweephandInitInput =
  | BufferSource
  | URL
  | string
  | Response
  | Request
  | WebAssembly.Module;

/**
 * Loads and instantiates the WebAssembly module. Await it once before using
 * anything else from the package; later calls return the same instance.
 *
 * @example
 * import init, { Hand } from 'sweephand';
 * await init();
 * const hand = Hand.default({ side: 'right' });
 *
 * @param input where to take the module from; see {@link SweephandInitInput}.
 * @returns the module's exports.
 */
export default function init(
  input?: SweephandInitInput | Promise<SweephandInitInput>,
): Promise<InitOutput>;

export { init };
