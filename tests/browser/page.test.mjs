// The demo page in headless Chromium (Debian's /usr/bin/chromium, driven by
// playwright-core): it loads the package from /pkg/, draws a hand, poses it,
// loads the WebXR hand through the file input, and writes screenshots to
// docs/ for people to look at.
//
//   node --test tests/browser/         (after `npm run build`)

import assert from 'node:assert/strict';
import { existsSync, mkdirSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { after, before, test } from 'node:test';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { startServer } from '../../scripts/serve.mjs';

const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
const DOCS = join(ROOT, 'docs');
const WEBXR_GLB = join(ROOT, '..', 'shared', 'hands', 'webxr-generic-hand-right.glb');
const CHROMIUM = process.env.CHROMIUM_PATH || '/usr/bin/chromium';
const VIEWPORT = { width: 1000, height: 750 };

const CHROMIUM_ARGS = [
  '--no-sandbox',
  '--use-angle=swiftshader',
  '--enable-unsafe-swiftshader',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
  '--no-first-run',
];

let server;
let browser;
let page;
const problems = []; // console errors, page errors, failed requests

before(async () => {
  assert.ok(existsSync(join(ROOT, 'pkg', 'index.js')), 'pkg/ is not built: run `npm run build` first');
  assert.ok(existsSync(CHROMIUM), `${CHROMIUM} is missing: run \`node scripts/setup.mjs --chromium\``);
  mkdirSync(DOCS, { recursive: true });
  server = await startServer({ port: 0 });
  // launch() gives the browser a fresh, empty profile (--user-data-dir) of its own.
  browser = await chromium.launch({ executablePath: CHROMIUM, headless: true, args: CHROMIUM_ARGS });
  page = await browser.newPage({ viewport: VIEWPORT, deviceScaleFactor: 1 });
  page.on('console', (msg) => {
    if (msg.type() === 'error') problems.push(`console.error: ${msg.text()}`);
  });
  page.on('pageerror', (err) => problems.push(`page error: ${err.message}`));
  page.on('requestfailed', (req) => problems.push(`request failed: ${req.url()} ${req.failure()?.errorText}`));
  page.on('response', (res) => {
    if (res.status() >= 400) problems.push(`HTTP ${res.status()}: ${res.url()}`);
  });
});

after(async () => {
  await browser?.close();
  await server?.close();
});

function assertNoProblems() {
  assert.deepEqual(problems, [], 'the page logged errors');
}

/** Waits until the page has drawn a frame after `before`. */
async function waitForFrameAfter(before) {
  await page.waitForFunction((n) => window.__sweephand.frames > n, before, { timeout: 20_000 });
}

const frames = () => page.evaluate(() => window.__sweephand.frames);

/**
 * Reads the WebGL canvas back (via a 2D canvas) and classifies each pixel:
 * skin is warm (red clearly above blue); the backdrop, the ground and the
 * shadow are cool or neutral. Keeps the skin mask in the page under `key`
 * and returns its area and bounding box.
 */
async function skinStats(key) {
  return page.evaluate((key) => {
    const c = document.querySelector('[data-testid=canvas]');
    const w = c.width;
    const h = c.height;
    const tmp = document.createElement('canvas');
    tmp.width = w;
    tmp.height = h;
    const ctx = tmp.getContext('2d');
    ctx.drawImage(c, 0, 0);
    const d = ctx.getImageData(0, 0, w, h).data;
    const mask = new Uint8Array(w * h);
    let skin = 0;
    let x0 = w, y0 = h, x1 = -1, y1 = -1;
    let rSum = 0, gSum = 0, bSum = 0;
    for (let i = 0, p = 0; p < w * h; p++, i += 4) {
      const r = d[i], g = d[i + 1], b = d[i + 2];
      if (r - b > 28 && r >= g && r > 40) {
        mask[p] = 1;
        skin++;
        rSum += r; gSum += g; bSum += b;
        const x = p % w, y = (p / w) | 0;
        if (x < x0) x0 = x;
        if (x > x1) x1 = x;
        if (y < y0) y0 = y;
        if (y > y1) y1 = y;
      }
    }
    window.__testMasks ??= {};
    window.__testMasks[key] = mask;
    // The backdrop at a corner, to show what "not skin" looked like.
    const corner = [d[0], d[1], d[2]];
    return {
      w, h, skin, fraction: skin / (w * h), bbox: [x0, y0, x1, y1], corner,
      mean: skin ? [rSum / skin, gSum / skin, bSum / skin].map(Math.round) : null,
    };
  }, key);
}

/** Fraction of canvas pixels whose skin/not-skin class differs between two masks. */
async function maskDiff(a, b) {
  return page.evaluate(([a, b]) => {
    const ma = window.__testMasks[a];
    const mb = window.__testMasks[b];
    let n = 0;
    for (let i = 0; i < ma.length; i++) n += ma[i] !== mb[i];
    return n / ma.length;
  }, [a, b]);
}

function assertLooksLikeAHand(stats, what) {
  const { w, h, fraction, bbox } = stats;
  const msg = `${what}: ${JSON.stringify(stats)}`;
  // A framed hand covers a good part of the view, but not all of it.
  assert.ok(fraction > 0.03, `too few skin-coloured pixels: ${msg}`);
  assert.ok(fraction < 0.6, `too many skin-coloured pixels (is the backdrop drawn?): ${msg}`);
  // ... and sits roughly in the middle.
  const cx = (bbox[0] + bbox[2]) / 2 / w;
  const cy = (bbox[1] + bbox[3]) / 2 / h;
  assert.ok(cx > 0.25 && cx < 0.75 && cy > 0.2 && cy < 0.8, `hand is not centred: ${msg}`);
  assert.ok((bbox[3] - bbox[1]) / h > 0.25, `hand is too small in the view: ${msg}`);
  // The backdrop is not skin.
  assert.ok(stats.corner[2] >= stats.corner[0], `backdrop corner is warm: ${msg}`);
}

async function clickPreset(name) {
  const n = await frames();
  await page.getByTestId(`preset-${name}`).click();
  await waitForFrameAfter(n);
  const current = await page.evaluate(() => window.__sweephand.preset);
  assert.equal(current, name);
}

async function shot(name) {
  await page.screenshot({ path: join(DOCS, name) });
}

test('the page loads the package and draws the default hand', { timeout: 90_000 }, async () => {
  await page.goto(server.url, { waitUntil: 'load' });
  await page.waitForFunction(() => window.__sweephand?.ready === true || window.__sweephand?.lastError, null, {
    timeout: 60_000,
  });
  const s = await page.evaluate(() => ({
    ready: window.__sweephand.ready,
    lastError: window.__sweephand.lastError,
    frames: window.__sweephand.frames,
    side: window.__sweephand.hand?.side,
    vertexCount: window.__sweephand.hand?.vertexCount,
  }));
  assert.equal(s.lastError, null, `the page reported: ${s.lastError}`);
  assert.equal(s.ready, true);
  assert.ok(s.frames >= 1);
  assert.equal(s.side, 'right');
  assert.ok(s.vertexCount >= 5000 && s.vertexCount <= 10000, `vertexCount ${s.vertexCount}`);
  const shown = await page.getByTestId('vertex-count').textContent();
  assert.equal(Number(shown), s.vertexCount);
  assert.equal(await page.getByTestId('error').isHidden(), true);
  assertLooksLikeAHand(await skinStats('default-rest'), 'default hand at rest');
  assertNoProblems();
});

test('the page redraws only when something changed', async () => {
  const n = await frames();
  await page.waitForTimeout(400);
  assert.equal(await frames(), n, 'frames were drawn while nothing changed');
});

test('presets pose the hand (flat, then fist)', { timeout: 60_000 }, async () => {
  const names = await page.evaluate(() => window.__sweephand.hand.presetNames());
  for (const name of ['rest', 'flat', 'fist']) {
    assert.ok(await page.getByTestId(`preset-${name}`).isVisible(), `no button for preset ${name}`);
  }
  assert.equal(await page.getByTestId('presets').locator('button').count(), names.length);

  await clickPreset('flat');
  const flat = await skinStats('default-flat');
  assertLooksLikeAHand(flat, 'default hand, flat');
  await shot('default-hand-flat.png');

  await clickPreset('fist');
  const fist = await skinStats('default-fist');
  assertLooksLikeAHand(fist, 'default hand, fist');
  await shot('default-hand-fist.png');

  const changed = await maskDiff('default-flat', 'default-fist');
  assert.ok(changed > 0.01, `flat and fist look the same (${(changed * 100).toFixed(2)}% of pixels differ)`);
  // Fingers curled in: the hand's silhouette shrinks.
  assert.ok(fist.skin < flat.skin, `fist (${fist.skin} px) is not smaller than flat (${flat.skin} px)`);
  const status = await page.getByTestId('status').textContent();
  assert.match(status, /update\(\) \d+(\.\d+)? ms/);
  assertNoProblems();
});

test('orbiting with the mouse moves the camera', async () => {
  const box = await page.getByTestId('canvas').boundingBox();
  const before = await skinStats('before-orbit');
  const n = await frames();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width / 2 + 200, box.y + box.height / 2 + 40, { steps: 5 });
  await page.mouse.up();
  await waitForFrameAfter(n);
  await skinStats('after-orbit');
  assert.ok((await maskDiff('before-orbit', 'after-orbit')) > 0.005, 'dragging did not change the view');
  const m = await frames();
  await page.getByTestId('reset-view').click();
  await waitForFrameAfter(m);
  await skinStats('after-reset');
  assert.ok((await maskDiff('before-orbit', 'after-reset')) < 0.002, 'reset view did not restore the camera');
  assert.ok(before.fraction > 0);
  assertNoProblems();
});

test('the side toggle makes a left hand, and back', { timeout: 30_000 }, async () => {
  let n = await frames();
  await page.getByTestId('side-left').click();
  await waitForFrameAfter(n);
  assert.equal(await page.evaluate(() => window.__sweephand.hand.side), 'left');
  assert.equal(await page.getByTestId('side-left').getAttribute('aria-pressed'), 'true');
  assertLooksLikeAHand(await skinStats('left'), 'left hand');
  n = await frames();
  await page.getByTestId('side-right').click();
  await waitForFrameAfter(n);
  assert.equal(await page.evaluate(() => window.__sweephand.hand.side), 'right');
  assertNoProblems();
});

test('the resolution select rebuilds the built-in hand', { timeout: 30_000 }, async () => {
  const before = await page.evaluate(() => window.__sweephand.hand.vertexCount);
  let n = await frames();
  await page.getByTestId('resolution').selectOption('2000');
  await waitForFrameAfter(n);
  const coarse = await page.evaluate(() => window.__sweephand.hand.vertexCount);
  assert.ok(coarse < before / 2, `resolution 2000 gave ${coarse} vertices (was ${before})`);
  assert.equal(Number(await page.getByTestId('vertex-count').textContent()), coarse);
  assertLooksLikeAHand(await skinStats('coarse'), 'coarse hand');
  n = await frames();
  await page.getByTestId('resolution').selectOption('7500');
  await waitForFrameAfter(n);
  assert.equal(await page.evaluate(() => window.__sweephand.hand.vertexCount), before);
  assertNoProblems();
});

test('a broken .glb shows its error as text and keeps the hand', async () => {
  const before = await page.evaluate(() => window.__sweephand.hand.vertexCount);
  await page.getByTestId('glb-input').setInputFiles({
    name: 'broken<b>.glb',
    mimeType: 'model/gltf-binary',
    buffer: Buffer.from([1, 2, 3]),
  });
  await page.waitForFunction(() => window.__sweephand.lastError !== null, null, { timeout: 10_000 });
  const err = page.getByTestId('error');
  assert.equal(await err.isVisible(), true);
  const text = await err.textContent();
  assert.match(text, /glb/i);
  assert.equal(await err.evaluate((el) => el.children.length), 0, 'the error was rendered as HTML');
  assert.equal(await page.evaluate(() => window.__sweephand.hand.vertexCount), before);
  assert.equal(Number(await page.getByTestId('vertex-count').textContent()), before);
  assertNoProblems();
});

test('the WebXR hand loads through the file input', { timeout: 60_000 }, async () => {
  assert.ok(existsSync(WEBXR_GLB), `${WEBXR_GLB} is missing (../shared/hands beside the repo)`);
  const n = await frames();
  await page.getByTestId('glb-input').setInputFiles(WEBXR_GLB);
  await page.waitForFunction(
    () => window.__sweephand.hand.vertexCount === 1360 || window.__sweephand.lastError !== null,
    null,
    { timeout: 20_000 },
  );
  assert.equal(await page.evaluate(() => window.__sweephand.lastError), null);
  await waitForFrameAfter(n);
  await page.waitForFunction(() => document.querySelector('[data-testid=vertex-count]')?.textContent === '1360');
  assert.equal(await page.getByTestId('error').isHidden(), true, 'a good file left the error showing');
  assertLooksLikeAHand(await skinStats('webxr-rest'), 'WebXR hand at rest');

  await clickPreset('flat');
  const flat = await skinStats('webxr-flat');
  assertLooksLikeAHand(flat, 'WebXR hand, flat');
  await shot('webxr-hand-flat.png');

  await clickPreset('fist');
  const fist = await skinStats('webxr-fist');
  assertLooksLikeAHand(fist, 'WebXR hand, fist');
  await shot('webxr-hand-fist.png');

  const changed = await maskDiff('webxr-flat', 'webxr-fist');
  assert.ok(changed > 0.01, `flat and fist look the same (${(changed * 100).toFixed(2)}% of pixels differ)`);
  assertNoProblems();
});
