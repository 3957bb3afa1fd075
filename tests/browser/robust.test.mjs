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
import { ROOT, assertAnglesEqual, grabSkin, openPage, presetAngles, settle } from './harness.mjs';

const WEBXR = readFileSync(join(ROOT, 'tests', 'fixtures', 'webxr-generic-hand-right.glb'));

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
  const skin = () => grabSkin(page, 'context');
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

test('the Viewer API under abuse: odd events, wrapped canvases, failing calls, two viewers, lost touches', { timeout: 60_000 }, async () => {
  await settle(page);
  const r = await page.evaluate(async () => {
    const sw = window.__sweephand;
    const Viewer = sw.viewer.constructor;
    const Hand = sw.hand.constructor;
    const out = {};
    const canvas = (w = 200, h = 150) => {
      const c = document.createElement('canvas');
      c.style.width = `${w}px`;
      c.style.height = `${h}px`;
      document.body.append(c);
      return c;
    };
    const wait = (ms) => new Promise((r) => setTimeout(r, ms));
    // 1. A MouseEvent named like a pointer event is ignored.
    const view = document.getElementById('view');
    view.dispatchEvent(new MouseEvent('pointermove', { clientX: 10, clientY: 10, bubbles: true }));
    view.dispatchEvent(new MouseEvent('pointerdown', { clientX: 10, clientY: 10, bubbles: true }));
    await wait(100);
    sw.viewer.setAngle('index.mcp.flex', 0.3);
    out.afterMouseEvent = sw.viewer.canUndo;
    // 2. A Proxy of a canvas is refused, and nothing is left borrowed.
    const hand = Hand.default({ resolution: 1000 });
    let proxyError = '';
    for (let i = 0; i < 200; i++) {
      try { new Viewer(new Proxy(canvas(), {}), hand); } catch (e) { proxyError = e.message; }
    }
    out.proxyError = proxyError;
    try { new Viewer({ tagName: 'CANVAS', width: 300 }, hand); } catch (e) { out.lookAlike = e.message; }
    hand.setAngle('index.mcp.flex', 0.5);
    out.handAfterProxies = hand.angle('index.mcp.flex');
    const fresh = Hand.default({ resolution: 1000 });
    fresh.update();
    out.freshAfterProxies = fresh.vertexCount;
    // 3. Failing calls change nothing: the ball stays, an animation runs on.
    const a = new Viewer(canvas(), hand);
    a.setBall(true);
    const thrown = [];
    for (const call of [() => a.setState('garbage!!'), () => a.setPreset('nope')]) {
      try { call(); } catch (e) { thrown.push(e.message); }
    }
    out.thrown = thrown;
    out.ballKept = a.ball !== undefined && a.ball !== null;
    a.setBall(false);
    a.setPreset('fist', 2);
    try { a.setState('xx'); } catch (e) { thrown.push(e.message); }
    out.stillAnimating = a.animating;
    a.setPreset('rest', 0);
    // 4. A second viewer of the hand draws the other's animation, as one undo step.
    const b = new Viewer(canvas(), hand);
    await wait(300);
    const before = b.frames;
    a.setPreset('victory', 0.4);
    await wait(900);
    out.bFramesDuringAnimation = b.frames - before;
    let steps = 0;
    while (b.undo() && steps < 50) steps++;
    out.bUndoSteps = steps;
    // 5. setHand with the hand it shows is nothing: the history stays.
    a.setPreset('point', 0);
    for (let i = 0; i < 1000; i++) a.setHand(hand);
    out.historyKept = a.canUndo;
    // 6. A touch whose capture is lost is gone: a later one-finger drag orbits.
    const c6 = canvas(300, 300);
    const v6 = new Viewer(c6, hand);
    await wait(200);
    const box = c6.getBoundingClientRect();
    const at = (x, y, id, type) => ({ pointerId: id, pointerType: 'touch', isPrimary: id === 7, clientX: box.left + x, clientY: box.top + y, bubbles: true, buttons: type === 'pointerup' ? 0 : 1 });
    c6.dispatchEvent(new PointerEvent('pointerdown', at(20, 20, 7, 'pointerdown')));
    c6.dispatchEvent(new PointerEvent('lostpointercapture', at(20, 20, 7, 'lostpointercapture')));
    const yaw0 = v6.view.yaw;
    c6.dispatchEvent(new PointerEvent('pointerdown', at(10, 150, 8, 'pointerdown')));
    for (let k = 1; k <= 10; k++) c6.dispatchEvent(new PointerEvent('pointermove', at(10 + 20 * k, 150, 8, 'pointermove')));
    c6.dispatchEvent(new PointerEvent('pointerup', at(210, 150, 8, 'pointerup')));
    out.orbited = v6.view.yaw !== yaw0;
    // 7. An options getter cannot put a second viewer on the canvas.
    const c7 = canvas();
    let inner;
    let outerError = '';
    try {
      new Viewer(c7, hand, { get overlays() { inner = new Viewer(c7, hand); return ['handles']; } });
    } catch (e) { outerError = e.message; }
    out.outerError = outerError;
    out.innerMade = inner !== undefined;
    // 8. Freed mid-animation, the hand ends where it was going.
    a.setPreset('rest', 0);
    a.setPreset('fist', 2);
    a.free();
    const h2 = Hand.default({ side: hand.side, resolution: 1000 });
    h2.setPreset('fist');
    out.endedAtFist = Math.abs(hand.angle('index.mcp.flex') - h2.angle('index.mcp.flex')) < 1e-5;
    // 9. A canvas of an iframe's document is a canvas.
    const frame = document.createElement('iframe');
    document.body.append(frame);
    const fc = frame.contentDocument.createElement('canvas');
    frame.contentDocument.body.append(fc);
    try {
      new Viewer(fc, hand).free();
      out.iframe = 'ok';
    } catch (e) { out.iframe = e.message; }
    for (const v of [b, v6, inner]) v?.free();
    for (const h of [hand, fresh, h2]) h.free();
    return out;
  });
  assert.equal(r.afterMouseEvent, true, 'the viewer works after MouseEvents named pointer events');
  assert.match(r.proxyError, /needs a <canvas> element itself, not a Proxy/);
  assert.match(r.lookAlike, /needs a <canvas> element, not Object/);
  assert.equal(r.handAfterProxies, 0.5);
  assert.ok(r.freshAfterProxies > 900, 'a new hand works after 200 refused Proxy canvases');
  assert.match(r.thrown[0], /not a base64url character/);
  assert.match(r.thrown[1], /unknown preset name "nope"/);
  assert.equal(r.ballKept, true, 'a failing setState or setPreset took the ball');
  assert.equal(r.stillAnimating, true, 'a failing setState stopped the animation');
  assert.ok(r.bFramesDuringAnimation >= 3, `the second viewer drew ${r.bFramesDuringAnimation} frames of the animation`);
  assert.ok(r.bUndoSteps <= 2, `the second viewer made ${r.bUndoSteps} undo steps of one animation`);
  assert.equal(r.historyKept, true);
  assert.equal(r.orbited, true, 'a lost touch stayed as a phantom finger');
  assert.match(r.outerError, /already has a Viewer/);
  assert.equal(r.innerMade, true);
  assert.equal(r.endedAtFist, true);
  assert.equal(r.iframe, 'ok');
  assert.deepEqual(session.problems.filter((p) => !/console.error: sweephand Viewer/.test(p)), [], 'the page logged errors');
});
