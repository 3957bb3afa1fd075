// Screenshots of the palm-control surface in the page (palm-*.png, in
// harness.mjs's SHOTS folder): flat and fist, sweeps alone vs the palm
// surface, and sketched palm lines, seen from the palm side. Also checks
// that the surface changes the pixels, and that changes made through the
// page's Hand show by themselves.
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { after, before, test } from 'node:test';
import { SHOTS, openPage, settle as settlePage } from './harness.mjs';

// From the palm side and a little below the fingers: Viewer.facePalm(), then
// an orbit drag and the wheel (radians, and a zoom factor).
const PALM_VIEW = { yaw: -0.3, pitch: -0.45, zoom: 0.72 };

let session;
let page;
let problems;

before(async () => {
  session = await openPage('', { width: 1070, height: 740 });
  ({ page, problems } = session);
  await page.waitForFunction(() => window.__sweephand?.ready, null, { timeout: 60_000 });
  // The hand alone: no handles.
  await page.getByTestId('overlay-handles').uncheck();
});

after(async () => {
  await session?.close();
});

const frames = () => page.evaluate(() => window.__sweephand.frames);

const settle = () => settlePage(page);

/** Faces the palm, then turns by an orbit drag (2π per canvas width, or per 400 px) and zooms with the wheel. */
async function lookAtPalm({ yaw, pitch, zoom }) {
  await page.evaluate(() => window.__sweephand.viewer.facePalm());
  const box = await page.getByTestId('canvas').boundingBox();
  const perPx = (2 * Math.PI) / Math.max(box.width, 400);
  const [x0, y0] = [box.x + box.width / 2, box.y + box.height / 2];
  const [dx, dy] = [-yaw / perPx, pitch / perPx];
  await page.mouse.move(x0, y0);
  await page.mouse.down();
  for (let k = 1; k <= 4; k++) {
    await page.mouse.move(x0 + (dx * k) / 4, y0 + (dy * k) / 4);
    await page.waitForTimeout(20);
  }
  await page.mouse.up();
  await page.mouse.wheel(0, Math.log(zoom) / 0.0012);
  await settle();
}

/** Poses the page's hand through its Hand object (the viewer redraws by itself), and looks at its palm. */
async function show({ preset, surface, lines }) {
  const n = await frames();
  await page.evaluate(({ preset, surface, lines }) => {
    const s = window.__sweephand;
    s.hand.setPreset(preset);
    s.hand.setOption('palmSurface', surface);
    if (lines) {
      // A sketched line across the palm, on top of the three creases.
      s.hand.addPalmLine(new Float32Array([0.35, 0.2, 0.55, 0.45, 0.62, 0.75]), { width: 0.003, depth: 0.0015 });
    }
  }, { preset, surface, lines });
  await page.waitForFunction((n) => window.__sweephand.frames > n, n, { timeout: 20_000 });
  await lookAtPalm(PALM_VIEW);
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

test('the palm surface changes the fist, and the shots are written', { timeout: 90_000 }, async () => {
  const shots = [
    ['palm-flat-sweeps.png', { preset: 'flat', surface: false }],
    ['palm-flat-surface.png', { preset: 'flat', surface: true }],
    ['palm-fist-sweeps.png', { preset: 'fist', surface: false }],
    ['palm-fist-surface.png', { preset: 'fist', surface: true }],
  ];
  const pixels = {};
  for (const [file, opts] of shots) {
    await show(opts);
    assert.equal(await page.evaluate(() => window.__sweephand.hand.getOption('palmSurface')), opts.surface ? 1 : 0);
    pixels[file] = await canvasPixels();
    await page.locator('#view').screenshot({ path: join(SHOTS, file) });
  }
  const diff = (a, b) => a.reduce((n, x, i) => n + (Math.abs(x - b[i]) > 8 ? 1 : 0), 0);
  const fist = diff(pixels['palm-fist-sweeps.png'], pixels['palm-fist-surface.png']);
  assert.ok(fist > 200, `the palm surface changes how the fist looks (${fist} px)`);
  // At flat no palm joint bends: the surface gives the sweeps' palm.
  const flat = diff(pixels['palm-flat-sweeps.png'], pixels['palm-flat-surface.png']);
  assert.ok(flat < fist / 4, `at flat the surface changed ${flat} px (fist: ${fist})`);

  // Creases and a sketched line, drawn on the skin by the lines overlay.
  await page.getByTestId('overlay-lines').check();
  await show({ preset: 'fist', surface: true, lines: true });
  const lines = await canvasPixels();
  assert.ok(diff(pixels['palm-fist-surface.png'], lines) > 300, 'the palm lines do not show');
  await page.locator('#view').screenshot({ path: join(SHOTS, 'palm-fist-lines.png') });
  assert.equal(await page.evaluate(() => window.__sweephand.hand.palmLines().length), 4);
  assert.match(await page.getByTestId('status').textContent(), /contacts/);
  assert.equal(await page.evaluate(() => window.__sweephand.lastError), null);
  assert.deepEqual(problems, []);
});
