// www/examples/three.html: a sweephand hand in a three.js scene (three from
// npm), fed from hand.positions()/normals() each frame.
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { after, before, test } from 'node:test';
import { SHOTS, openPage } from './harness.mjs';

let session;
let page;
let problems;

before(async () => {
  session = await openPage('examples/three.html', { width: 800, height: 600 });
  ({ page, problems } = session);
  await page.waitForFunction(() => window.__three?.ready && window.__three.frames > 2, null, { timeout: 30_000 });
});

after(async () => {
  await session?.close();
});

async function skinPixels() {
  const png = await page.screenshot();
  return page.evaluate(async (b64) => {
    const img = new Image();
    img.src = `data:image/png;base64,${b64}`;
    await img.decode();
    const c = new OffscreenCanvas(img.width, img.height);
    const g = c.getContext('2d');
    g.drawImage(img, 0, 0);
    const d = g.getImageData(0, 0, img.width, img.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) if (d[i] > d[i + 2] + 25) n++; // warm skin against the blue-grey scene
    return n;
  }, png.toString('base64'));
}

test('the three.js example draws the hand and poses it', async () => {
  const flat = await skinPixels();
  assert.ok(flat > 5000, `only ${flat} skin pixels`);
  await page.click('text=fist');
  await page.waitForTimeout(800);
  await page.waitForFunction(() => window.__three.frames > 10);
  const flex = await page.evaluate(() => window.__three.hand.angle('index.mcp.flex'));
  assert.ok(flex > 1, `index.mcp.flex ${flex} after the fist button`);
  const fist = await skinPixels();
  assert.notEqual(fist, flat);
  await page.screenshot({ path: join(SHOTS, 'three-example.png') });
  assert.deepEqual(problems, []);
});
