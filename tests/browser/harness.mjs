// What the browser tests share: headless Debian Chromium with SwiftShader,
// the dev server, and a page that records every error it shows. Not a test
// file itself (node --test picks only *.test.mjs here).
import assert from 'node:assert/strict';
import { existsSync, mkdirSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { startServer } from '../../scripts/serve.mjs';

export const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
/**
 * The folder the browser tests write their screenshots to: tests/browser/out/
 * (ignored by git), or SWEEPHAND_SCREENSHOTS when set. `npm run docs`
 * (scripts/docs.mjs) runs the suite with it set to a temporary folder and
 * copies the screenshots into docs/.
 */
export const SHOTS = process.env.SWEEPHAND_SCREENSHOTS
  ? resolve(process.env.SWEEPHAND_SCREENSHOTS)
  : join(ROOT, 'tests', 'browser', 'out');
export const CHROMIUM = process.env.CHROMIUM_PATH || '/usr/bin/chromium';
export const CHROMIUM_ARGS = ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-background-networking', '--disable-component-update', '--disable-sync', '--no-first-run'];

/**
 * Serves the repository, opens `path` in a fresh headless Chromium page of
 * `viewport`, and collects page errors, console errors and failed requests
 * into `problems`. `close()` ends it all.
 */
export async function openPage(path, viewport) {
  assert.ok(existsSync(join(ROOT, 'pkg', 'index.js')), 'pkg/ is not built: run `npm run build` first');
  assert.ok(existsSync(CHROMIUM), `${CHROMIUM} is missing: run \`node scripts/setup.mjs --chromium\``);
  mkdirSync(SHOTS, { recursive: true });
  const server = await startServer({ port: 0 });
  const browser = await chromium.launch({ executablePath: CHROMIUM, headless: true, args: CHROMIUM_ARGS });
  const page = await browser.newPage({ viewport, deviceScaleFactor: 1 });
  const problems = [];
  page.on('pageerror', (err) => problems.push(`page error: ${err.message}`));
  page.on('console', (msg) => {
    if (msg.type() === 'error') problems.push(`console.error: ${msg.text()}`);
  });
  page.on('requestfailed', (req) => problems.push(`request failed: ${req.url()} ${req.failure()?.errorText}`));
  await page.goto(`${server.url}${path}`);
  const close = async () => {
    await browser.close();
    await server.close();
  };
  return { server, browser, page, problems, close };
}

/** Waits until no animation runs on `page` and no frame has been drawn for 300 ms. */
export async function settle(page) {
  // Read after two animation frames: a draw the page has asked for (its
  // frame callback, requested before ours) has then run, however slowly a
  // busy machine renders, so a quiet interval means nothing is pending. A
  // page whose frames are throttled answers after 2 s all the same.
  const frames = () =>
    page.evaluate(
      () =>
        new Promise((done) => {
          const read = () => done(window.__sweephand.frames);
          requestAnimationFrame(() => requestAnimationFrame(read));
          setTimeout(read, 2000);
        }),
    );
  await page.waitForFunction(() => !window.__sweephand.viewer.animating, null, { timeout: 10_000 });
  let last = await frames();
  for (;;) {
    await page.waitForTimeout(300);
    const now = await frames();
    if (now === last) return;
    last = now;
  }
}

/** The angles `preset` gives a fresh built-in hand of the page's side at 7,500 vertices (the page's default). */
export function presetAngles(page, preset) {
  return page.evaluate((preset) => {
    const s = window.__sweephand;
    const h = s.hand.constructor.default({ side: s.hand.side, resolution: 7500 });
    h.setPreset(preset);
    const out = h.dofNames().map((n) => h.angle(n));
    h.free();
    return out;
  }, preset);
}

/** Asserts two angle lists agree within 1e-5 rad. */
export function assertAnglesEqual(actual, expected, what) {
  assert.equal(actual.length, expected.length);
  const worst = Math.max(...actual.map((a, i) => Math.abs(a - expected[i])));
  assert.ok(worst < 1e-5, `${what}: angles differ by up to ${worst} rad`);
}

/**
 * Copies the page's `#view` canvas (the viewer keeps its drawing buffer)
 * into the page as `window.__testPixels[key]`; returns the fraction of its
 * pixels that are skin-coloured (warm: red well above blue).
 */
export function grabSkin(page, key) {
  return page.evaluate((key) => {
    const c = document.getElementById('view');
    const t = document.createElement('canvas');
    t.width = c.width;
    t.height = c.height;
    const g = t.getContext('2d');
    g.drawImage(c, 0, 0);
    const d = g.getImageData(0, 0, t.width, t.height).data;
    (window.__testPixels ??= {})[key] = d;
    let skin = 0;
    for (let i = 0; i < d.length; i += 4) if (d[i] - d[i + 2] > 28 && d[i] >= d[i + 1] && d[i] > 40) skin++;
    return skin / (t.width * t.height);
  }, key);
}
