// The Viewer embedded in someone else's page, as the package README shows:
// canvases sized by attributes or by CSS with padding and borders, a
// high-density screen, two viewers at once, bad arguments, free().
import assert from 'node:assert/strict';
import { after, before, test } from 'node:test';
import { chromium } from 'playwright-core';
import { CHROMIUM, CHROMIUM_ARGS } from './harness.mjs';
import { startServer } from '../../scripts/serve.mjs';

let server, browser, page;
const problems = [];

before(async () => {
  server = await startServer({ port: 0 });
  browser = await chromium.launch({ executablePath: CHROMIUM, headless: true, args: CHROMIUM_ARGS });
  page = await browser.newPage({ viewport: { width: 900, height: 700 }, deviceScaleFactor: 2 });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  page.on('console', (m) => {
    // Failed loads are checked by status below (the origin page has no favicon).
    if (m.type() === 'error' && !m.text().startsWith('Failed to load resource')) problems.push(`console.error: ${m.text()}`);
  });
  page.on('response', (r) => {
    if (r.status() >= 400 && !r.url().endsWith('/favicon.ico')) problems.push(`${r.status()} ${r.url()}`);
  });
  // Any page of the server will do as an origin; the body is replaced.
  await page.goto(`${server.url}pkg/package.json`); // an origin with no page script of its own; the body is replaced
  await page.evaluate(async () => {
    document.body.innerHTML =
      '<div style="height:40px"></div>' +
      '<canvas id="plain" width="400" height="300"></canvas>' +
      '<canvas id="styled" style="width:400px;height:300px;border:7px solid #345;padding:13px;box-sizing:content-box"></canvas>';
    const m = await import('/pkg/index.js');
    await m.default();
    window.m = m;
    window.plain = new m.Viewer(document.getElementById('plain'), m.Hand.default({ resolution: 2000 }));
    window.styled = new m.Viewer(document.getElementById('styled'), m.Hand.default({ resolution: 2000, side: 'left' }));
  });
  await page.waitForFunction(() => window.plain.frames > 0 && window.styled.frames > 0, null, { timeout: 30_000 });
});

after(async () => {
  await browser?.close();
  await server?.close();
});

const sizes = () =>
  page.evaluate(() =>
    ['plain', 'styled'].map((id) => {
      const c = document.getElementById(id);
      return [c.width, c.height, c.clientWidth, c.clientHeight];
    }),
  );

test('an attribute-sized canvas keeps its size on a 2× screen; a padded one draws its content box at 2×', async () => {
  const first = await sizes();
  await page.waitForTimeout(800);
  assert.deepEqual(await sizes(), first, 'sizes are stable');
  assert.deepEqual(first[0], [800, 600, 400, 300]);
  // clientWidth includes the padding; the buffer is the content box × 2.
  assert.deepEqual(first[1], [800, 600, 426, 326]);
});

test('a handle of the padded, bordered canvas is taken where handlePosition says', async () => {
  const p = await page.evaluate(() => Array.from(window.styled.handlePosition('index.pip')));
  const box = await page.locator('#styled').boundingBox();
  const at = [box.x + 7 + 13 + p[0], box.y + 7 + 13 + p[1]];
  await page.mouse.move(at[0], at[1]);
  await page.waitForTimeout(100);
  assert.equal(await page.evaluate(() => window.styled.hovered), 'index.pip');
  const before = await page.evaluate(() => window.styled.hand.angle('index.pip.flex'));
  await page.mouse.down();
  for (let i = 1; i <= 6; i++) {
    await page.mouse.move(at[0], at[1] + i * 6);
    await page.waitForTimeout(20);
  }
  await page.mouse.up();
  const after_ = await page.evaluate(() => window.styled.hand.angle('index.pip.flex'));
  assert.ok(after_ > before + 0.1, `index.pip.flex ${before} → ${after_}`);
  assert.equal(await page.evaluate(() => window.plain.hand.angle('index.pip.flex')) < 0.01, true, 'the other viewer is untouched');
});

test('a change through the Hand redraws; an idle viewer draws nothing', async () => {
  const f0 = await page.evaluate(() => window.plain.frames);
  await page.waitForTimeout(600);
  assert.equal(await page.evaluate(() => window.plain.frames), f0, 'idle');
  await page.evaluate(() => window.plain.hand.setAngle('middle.mcp.flex', 1));
  await page.waitForFunction((n) => window.plain.frames > n, f0, { timeout: 10_000 });
  // Writing back the same value is no change.
  const f1 = await page.evaluate(() => {
    window.plain.hand.setAngle('middle.mcp.flex', 1);
    return window.plain.frames;
  });
  await page.waitForTimeout(400);
  assert.equal(await page.evaluate(() => window.plain.frames), f1);
  // And it is an undo step of its own.
  assert.equal(await page.evaluate(() => window.plain.canUndo), true);
  await page.evaluate(() => window.plain.undo());
  assert.ok((await page.evaluate(() => window.plain.hand.angle('middle.mcp.flex'))) < 0.01);
});

test('bad arguments throw clear errors and change nothing', async () => {
  const messages = await page.evaluate(() => {
    const v = window.plain;
    const tries = [
      () => v.setOverlay(42, true),
      () => v.setOverlay('skeletn', true),
      () => v.setOverlay('skeleton', 'yes'),
      () => v.setBall('x'),
      () => { v.mode = 'draw'; },
      () => v.setAngle('index.mcp.flex', NaN),
      () => v.setAngle(7, 1),
      () => v.setPreset('nope'),
      () => v.setState('garbage!'),
      () => v.setView(NaN, 0, 1),
      () => v.onChange(42),
      () => new window.m.Viewer(document.getElementById('plain'), v.hand),
      () => new window.m.Viewer(null, v.hand),
      () => new window.m.Viewer(document.body, v.hand),
    ];
    return tries.map((f) => {
      try {
        f();
        return 'no error';
      } catch (e) {
        return e instanceof Error ? e.message : `not an Error: ${e}`;
      }
    });
  });
  for (const m of messages) {
    assert.notEqual(m, 'no error');
    assert.doesNotMatch(m, /memory access|unreachable|null pointer|not an Error/, m);
  }
  assert.match(messages[1], /unknown overlay "skeletn"/);
  assert.match(messages[11], /already has a Viewer/);
  assert.match(messages[12], /needs a <canvas> element, not null/);
  assert.match(messages[13], /not HTMLBodyElement/);
  // Still working.
  assert.equal(await page.evaluate(() => window.plain.mode), 'pose');
  assert.equal(await page.evaluate(() => typeof window.plain.hand.encodeState()), 'string');
});

test('touch: two fingers pinch to zoom, one finger bends a joint', async () => {
  const r = await page.evaluate(async () => {
    const v = window.styled;
    const c = document.getElementById('styled');
    const rect = c.getBoundingClientRect();
    const off = 7 + 13; // border + padding
    const fire = (type, id, x, y) =>
      c.dispatchEvent(new PointerEvent(type, { pointerId: id, pointerType: 'touch', isPrimary: id === 1, clientX: rect.left + off + x, clientY: rect.top + off + y, button: 0, buttons: type === 'pointerup' ? 0 : 1, bubbles: true }));
    const frame = () => new Promise((res) => requestAnimationFrame(() => requestAnimationFrame(res)));
    const zoom0 = v.view.zoom;
    fire('pointerdown', 1, 150, 150);
    fire('pointerdown', 2, 250, 150);
    for (let k = 1; k <= 5; k++) {
      fire('pointermove', 1, 150 - 10 * k, 150);
      fire('pointermove', 2, 250 + 10 * k, 150);
    }
    fire('pointerup', 1, 100, 150);
    fire('pointerup', 2, 300, 150);
    await frame();
    const zoom1 = v.view.zoom;
    v.resetView();
    await frame();
    const [x, y] = v.handlePosition('middle.pip');
    const before = v.hand.angle('middle.pip.flex');
    // A finger lands a little off the handle and takes it.
    fire('pointerdown', 3, x + 5, y + 4);
    for (let k = 1; k <= 6; k++) fire('pointermove', 3, x + 5, y + 4 + 6 * k);
    fire('pointerup', 3, x + 5, y + 40);
    await frame();
    return { zoom0, zoom1, before, after: v.hand.angle('middle.pip.flex') };
  });
  assert.ok(r.zoom1 < r.zoom0 * 0.8, `spreading two fingers zooms in: ${r.zoom0} → ${r.zoom1}`);
  assert.ok(r.after > r.before + 0.1, `middle.pip.flex ${r.before} → ${r.after}`);
});

test('free() gives the canvas back: a new viewer can take it, the hand lives on', async () => {
  const ok = await page.evaluate(async () => {
    const c = document.getElementById('plain');
    const hand = window.plain.hand;
    window.plain.free();
    hand.setAngle('ring.mcp.flex', 0.7); // still a working hand
    window.plain = new window.m.Viewer(c, hand);
    await new Promise((r) => setTimeout(r, 500));
    return { frames: window.plain.frames, ring: hand.angle('ring.mcp.flex'), mark: c.hasAttribute('data-sweephand-viewer') };
  });
  assert.ok(ok.frames > 0);
  assert.ok(Math.abs(ok.ring - 0.7) < 1e-6);
  assert.equal(ok.mark, true);
  assert.deepEqual(problems, []);
});
