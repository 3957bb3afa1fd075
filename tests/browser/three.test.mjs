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

/**
 * Screenshots the page and keeps its skin mask (warm pixels against the
 * blue-grey scene) in the page as `window.__testMasks[key]`; returns its
 * pixel count and the width and height of its bounding box.
 */
async function skinMask(key) {
  const png = await page.screenshot();
  return page.evaluate(async ({ b64, key }) => {
    const img = new Image();
    img.src = `data:image/png;base64,${b64}`;
    await img.decode();
    const c = new OffscreenCanvas(img.width, img.height);
    const g = c.getContext('2d');
    g.drawImage(img, 0, 0);
    const d = g.getImageData(0, 0, img.width, img.height).data;
    const mask = new Uint8Array(img.width * img.height);
    let count = 0;
    let [x0, y0, x1, y1] = [img.width, img.height, -1, -1];
    for (let p = 0; p < mask.length; p++) {
      if (d[4 * p] <= d[4 * p + 2] + 25) continue;
      mask[p] = 1;
      count++;
      const x = p % img.width;
      const y = (p - x) / img.width;
      x0 = Math.min(x0, x);
      x1 = Math.max(x1, x);
      y0 = Math.min(y0, y);
      y1 = Math.max(y1, y);
    }
    (window.__testMasks ??= {})[key] = mask;
    return { count, width: x1 - x0 + 1, height: y1 - y0 + 1 };
  }, { b64: png.toString('base64'), key });
}

/** The pixels in exactly one of two masks, as a fraction of those in either. */
function maskChange(a, b) {
  return page.evaluate(({ a, b }) => {
    const [ma, mb] = [window.__testMasks[a], window.__testMasks[b]];
    let either = 0;
    let one = 0;
    for (let p = 0; p < ma.length; p++) {
      either += ma[p] | mb[p];
      one += ma[p] ^ mb[p];
    }
    return one / either;
  }, { a, b });
}

test('the three.js example draws the hand and poses it', async () => {
  // The page opens on the hand as built: the rest pose.
  const rest = await skinMask('rest');
  assert.ok(rest.count > 5000, `only ${rest.count} skin pixels`);
  await page.click('text=fist');
  await page.waitForTimeout(800);
  await page.waitForFunction(() => window.__three.frames > 10);
  const flex = await page.evaluate(() => window.__three.hand.angle('index.mcp.flex'));
  assert.ok(flex > 1, `index.mcp.flex ${flex} after the fist button`);
  const fist = await skinMask('fist');
  // The fist curls the fingers down onto the palm: the silhouette loses
  // about a third of its area and of its height, and about 0.43 of the
  // pixels covered in either pose are covered in only one (measured at
  // 800×600 in SwiftShader: area 0.64, height 0.62, change 0.43; the
  // `relaxed` preset gives 0.88, 0.86 and 0.29).
  const area = fist.count / rest.count;
  const height = fist.height / rest.height;
  const changed = await maskChange('rest', 'fist');
  const measured = `area ${area.toFixed(2)}, height ${height.toFixed(2)}, change ${changed.toFixed(2)} (rest ${JSON.stringify(rest)}, fist ${JSON.stringify(fist)})`;
  assert.ok(area > 0.5 && area < 0.8, `fist/rest skin area: ${measured}`);
  assert.ok(height > 0.5 && height < 0.75, `fist/rest silhouette height: ${measured}`);
  assert.ok(changed > 0.3 && changed < 0.6, `skin pixels that changed: ${measured}`);
  await page.screenshot({ path: join(SHOTS, 'three-example.png') });
  assert.deepEqual(problems, []);
});
