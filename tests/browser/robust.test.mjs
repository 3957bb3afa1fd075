// The page under abuse, in headless Chromium: broken files dropped while a
// preset animates, preset clicks in a hurry with broken drops and garbage
// fragments between them, a lost WebGL context. The page must keep its
// hand, say what was wrong as text, end on the last preset asked for, draw
// again when the context comes back, and log no errors.
//
//   node --test tests/browser/robust.test.mjs      (after `npm run build`)
import assert from 'node:assert/strict';
import { randomBytes } from 'node:crypto';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { after, before, test } from 'node:test';
import { ROOT, assertAnglesEqual, openPage, presetAngles, settle } from './harness.mjs';

const WEBXR = readFileSync(join(ROOT, '..', 'shared', 'hands', 'webxr-generic-hand-right.glb'));

let session;
let page;

before(async () => {
  session = await openPage('', { width: 1000, height: 720 });
  page = session.page;
  page.on('dialog', (d) => {
    session.problems.push(`dialog: ${d.message()}`);
    d.dismiss().catch(() => {});
  });
  await page.waitForFunction(() => window.__sweephand?.ready || window.__sweephand?.lastError, null, { timeout: 60_000 });
  assert.equal(await page.evaluate(() => window.__sweephand.lastError), null);
});

after(async () => {
  await session?.close();
});

const angles = () => page.evaluate(() => window.__sweephand.hand.dofNames().map((n) => window.__sweephand.hand.angle(n)));
const animating = () => page.evaluate(() => window.__sweephand.viewer.animating);

/** Drops a file of `bytes` named `name` on the view, as a user dragging it in would. */
function drop(name, bytes) {
  return page.evaluate(
    ([name, data]) => {
      const dt = new DataTransfer();
      dt.items.add(new File([new Uint8Array(data)], name, { type: 'model/gltf-binary' }));
      const stage = document.getElementById('stage');
      stage.dispatchEvent(new DragEvent('dragover', { dataTransfer: dt, bubbles: true, cancelable: true }));
      stage.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
    },
    [name, Array.from(bytes)],
  );
}

/** What must hold after any abuse: the same hand, drawn, its fragment in step, no errors logged. */
async function assertIntact(vertices) {
  const s = await page.evaluate(() => {
    const h = window.__sweephand.hand;
    h.update();
    return {
      n: h.vertexCount,
      source: window.__sweephand.source,
      finite: h.positions().every(Number.isFinite),
      hash: location.hash,
      state: `#${h.encodeState()}${h.side === 'left' ? '&hand=left' : ''}`,
      errorIsText: document.getElementById('error').children.length === 0,
    };
  });
  assert.equal(s.n, vertices, 'the hand was replaced');
  assert.equal(s.source, 'default');
  assert.ok(s.finite);
  assert.ok(s.errorIsText, 'the error message holds markup');
  await page.waitForFunction(() => {
    const h = window.__sweephand.hand;
    return location.hash === `#${h.encodeState()}${h.side === 'left' ? '&hand=left' : ''}`;
  }, null, { timeout: 5_000 });
  assert.deepEqual(session.problems, [], 'the page logged errors');
}

test('broken files dropped while a preset animates leave the hand, say why, and the animation ends where it was going', { timeout: 60_000 }, async () => {
  const vertices = await page.evaluate(() => window.__sweephand.hand.vertexCount);
  const fist = await presetAngles(page, 'fist');
  await page.getByTestId('preset-rest').click();
  await settle(page);
  await page.getByTestId('preset-fist').click();
  assert.equal(await animating(), true, 'the fist animation should be running');
  await drop('noise.glb', randomBytes(4096));
  await drop('cut.glb', WEBXR.subarray(0, 5000));
  await page.waitForFunction(() => /cut\.glb/.test(window.__sweephand.lastError ?? ''), null, { timeout: 10_000 });
  const message = await page.getByTestId('error').textContent();
  assert.match(message, /^cut\.glb: not a valid \.glb file: truncated/);
  assert.equal(await page.getByTestId('error').isVisible(), true);
  await settle(page);
  assertAnglesEqual(await angles(), fist, 'after the drops');
  assert.equal(await page.evaluate(() => window.__sweephand.preset), 'fist');
  await assertIntact(vertices);
});

test('preset clicks in a hurry, with broken drops and garbage fragments between them, end on the last one', { timeout: 60_000 }, async () => {
  const vertices = await page.evaluate(() => window.__sweephand.hand.vertexCount);
  const point = await presetAngles(page, 'point');
  // Every message the page shows, as it shows it.
  await page.evaluate(() => {
    window.__shown = [];
    const el = document.getElementById('error');
    new MutationObserver(() => el.textContent && window.__shown.push(el.textContent)).observe(el, { childList: true, characterData: true, subtree: true });
  });
  await page.getByTestId('preset-rest').click();
  await page.getByTestId('preset-victory').click();
  await drop('noise.glb', randomBytes(200));
  await page.evaluate(() => {
    location.hash = '#%%%<b>garbage</b>';
  });
  await page.getByTestId('preset-ok').click();
  await drop('empty.glb', new Uint8Array(0));
  await page.getByTestId('preset-pinch').click();
  await page.evaluate(() => {
    location.hash = '#AAAA';
  });
  await drop('json.glb', Buffer.from('{"asset":{"version":"2.0"}}'));
  await page.getByTestId('preset-point').click();
  await page.waitForFunction(() => !window.__sweephand.viewer.animating, null, { timeout: 5_000 });
  await settle(page);
  assertAnglesEqual(await angles(), point, 'after the hurry');
  assert.equal(await page.evaluate(() => window.__sweephand.preset), 'point');
  const pressed = await page.getByTestId('presets').locator('button[aria-pressed=true]').allTextContents();
  assert.deepEqual(pressed, ['point']);
  await assertIntact(vertices);
  const shown = await page.evaluate(() => window.__shown);
  for (const [what, why] of [
    ['noise.glb', /^noise\.glb: not a valid \.glb file/],
    ['empty.glb', /^empty\.glb: not a valid \.glb file: empty input/],
    ['json.glb', /^json\.glb: not a valid \.glb file: .*text \.gltf/],
    ['the markup fragment', /^This link's pose could not be read, so the hand is left as it was\. .*not a base64url character/],
    ['the short fragment', /^This link's pose could not be read, so the hand is left as it was\./],
  ]) {
    assert.ok(shown.some((m) => why.test(m)), `no message for ${what}; shown: ${JSON.stringify(shown)}`);
  }
  // And it still works: a good file loads after all that.
  await drop('webxr.glb', WEBXR);
  await page.waitForFunction(() => window.__sweephand.source === 'webxr.glb' || /webxr/.test(window.__sweephand.lastError ?? ''), null, { timeout: 20_000 });
  assert.equal(await page.evaluate(() => window.__sweephand.hand.vertexCount), 1360);
  assert.deepEqual(session.problems, []);
});

test('a lost WebGL context is survived, and the hand is drawn again when it comes back', { timeout: 60_000 }, async () => {
  /** The fraction of canvas pixels that look like skin. */
  const skin = () => page.evaluate(() => {
    const c = document.getElementById('view');
    const t = document.createElement('canvas');
    t.width = c.width;
    t.height = c.height;
    const g = t.getContext('2d');
    g.drawImage(c, 0, 0);
    const d = g.getImageData(0, 0, t.width, t.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) if (d[i] - d[i + 2] > 28 && d[i] >= d[i + 1] && d[i] > 40) n++;
    return n / (t.width * t.height);
  });
  await settle(page);
  const drawn = await skin();
  assert.ok(drawn > 0.02, `the hand covers ${drawn} of the canvas before`);
  const lost = await page.evaluate(() => {
    const gl = document.getElementById('view').getContext('webgl2');
    window.__lose = gl.getExtension('WEBGL_lose_context');
    if (!window.__lose) return 'no WEBGL_lose_context';
    window.__lose.loseContext();
    return gl.isContextLost();
  });
  assert.equal(lost, true);
  // The page keeps working while the context is gone.
  await page.getByTestId('preset-victory').click();
  await settle(page);
  assert.equal(await page.evaluate(() => window.__sweephand.preset), 'victory');
  await page.evaluate(() => window.__lose.restoreContext());
  await page.waitForFunction(() => !document.getElementById('view').getContext('webgl2').isContextLost(), null, { timeout: 10_000 });
  await page.getByTestId('preset-fist').click();
  await settle(page);
  const again = await skin();
  assert.ok(again > 0.02, `the hand covers ${again} of the canvas after the context came back`);
  assert.deepEqual(session.problems, [], 'the page logged errors');
});
