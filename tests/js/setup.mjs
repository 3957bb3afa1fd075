// What the package's Node tests share: the built package, loaded and
// initialised, and the WebXR generic hand in tests/fixtures/.

/** The WebXR generic right hand, rigged (`.glb`). */
export const WEBXR = new URL('../fixtures/webxr-generic-hand-right.glb', import.meta.url);

/**
 * The built package (`pkg/node.js`) with its wasm initialised: its exports,
 * and `wasm`, what initialising it returned.
 */
export async function loadPackage() {
  const mod = await import(new URL('../../pkg/node.js', import.meta.url));
  const wasm = await mod.default();
  return { ...mod, wasm };
}
