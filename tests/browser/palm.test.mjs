// Screenshots of the palm-control surface in the page (docs/palm-*.png):
// flat and fist, sweeps alone vs the palm surface, and sketched palm lines,
// seen from the palm side. Also checks that the surface changes the pixels.
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { after, before, test } from 'node:test';
import { DOCS, openPage } from './harness.mjs';

let session;
let page;
let problems;

before(async () => {
  session = await openPage('', { width: 800, height: 700 });
  ({ page, problems } = session);
  await page.waitForFunction(() => window.__sweephand?.ready, null, { timeout: 30_000 });
});

after(async () => {
  await session?.close();
});

/** Poses the page's hand and looks at its palm from below the fingers. */
async function show({ preset, surface, lines }) {
  const before = await page.evaluate(() => window.__sweephand.frames);
  await page.evaluate(({ preset, surface, lines }) => {
    const s = window.__sweephand;
    s.hand.setPreset(preset);
    s.hand.setOption('palmSurface', surface);
    if (lines) {
      // A sketched line across the palm, on top of the three creases.
      s.hand.addPalmLine(new Float32Array([0.35, 0.2, 0.55, 0.45, 0.62, 0.75]), { width: 0.003, depth: 0.0015 });
    }
    const r = s.renderer;
    r.view = { yaw: r.home.yaw - 0.3, pitch: -0.45, zoom: 0.5 };
    s.refresh();
  }, { preset, surface, lines });
  await page.waitForFunction((n) => window.__sweephand.frames > n, before, { timeout: 20_000 });
}

async function canvasPixels() {
  return page.evaluate(() => {
    const c = document.getElementById('view');
    const t = document.createElement('canvas');
    t.width = c.width;
    t.height = c.height;
    t.getContext('2d').drawImage(c, 0, 0);
    return Array.from(t.getContext('2d').getImageData(0, 0, t.width, t.height).data.filter((_, i) => i % 4 === 0));
  });
}

test('the palm surface changes the fist, and the shots are written', async () => {
  const shots = [
    ['palm-flat-sweeps.png', { preset: 'flat', surface: false }],
    ['palm-flat-surface.png', { preset: 'flat', surface: true }],
    ['palm-fist-sweeps.png', { preset: 'fist', surface: false }],
    ['palm-fist-surface.png', { preset: 'fist', surface: true }],
  ];
  const pixels = {};
  for (const [file, opts] of shots) {
    await show(opts);
    pixels[file] = await canvasPixels();
    await page.locator('#view').screenshot({ path: join(DOCS, file) });
  }
  const diff = (a, b) => a.reduce((n, x, i) => n + (Math.abs(x - b[i]) > 8 ? 1 : 0), 0);
  assert.ok(diff(pixels['palm-fist-sweeps.png'], pixels['palm-fist-surface.png']) > 200, 'the palm surface changes how the fist looks');
  await show({ preset: 'fist', surface: true, lines: true });
  await page.locator('#view').screenshot({ path: join(DOCS, 'palm-fist-lines.png') });
  const lines = await page.evaluate(() => window.__sweephand.hand.palmLines().length);
  assert.equal(lines, 4);
  assert.deepEqual(problems, []);
});
