// The demo page's Viewer in headless Chromium: it loads with no errors and
// draws a hand; redraws only when something changed; hovering a joint
// handle highlights it and dragging it bends the joint (undo, redo);
// presets animate to the hand's own preset pose, also when clicked in a
// hurry; orbit, zoom and reset move the camera; overlays draw and go away;
// sketch mode draws and erases palm lines (clear, undo). Screenshots:
// default-hand-{flat,fist}.png, page-{fist,victory,overlays,sketch}.png (in
// harness.mjs's SHOTS folder).
//
//   node --test tests/browser/viewer.test.mjs      (after `npm run build`)
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { after, before, test } from 'node:test';
import { SHOTS, assertAnglesEqual, openPage, presetAngles, settle as settlePage } from './harness.mjs';

const VIEWPORT = { width: 1100, height: 760 };

let session;
let page;
let problems;

before(async () => {
  session = await openPage('', VIEWPORT);
  ({ page, problems } = session);
  await page.waitForFunction(() => window.__sweephand?.ready || window.__sweephand?.lastError, null, { timeout: 60_000 });
});

after(async () => {
  await session?.close();
});

// ---- helpers ------------------------------------------------------------------

const frames = () => page.evaluate(() => window.__sweephand.frames);
const angle = (name) => page.evaluate((n) => window.__sweephand.hand.angle(n), name);
const angles = () => page.evaluate(() => window.__sweephand.hand.dofNames().map((n) => window.__sweephand.hand.angle(n)));
const lineCount = () => page.evaluate(() => window.__sweephand.hand.palmLines().length);

const settle = () => settlePage(page);

/**
 * Copies the canvas (the WebGL context keeps its drawing buffer) into the
 * page under `key`, and returns what it shows: how many pixels differ
 * strongly from the top-left corner (the backdrop), how many are skin
 * (warm: red well above blue), and the skin's bounding box.
 */
async function grab(key) {
  return page.evaluate((key) => {
    const c = document.getElementById('view');
    const t = document.createElement('canvas');
    t.width = c.width;
    t.height = c.height;
    const g = t.getContext('2d');
    g.drawImage(c, 0, 0);
    const d = g.getImageData(0, 0, t.width, t.height).data;
    (window.__testPixels ??= {})[key] = d;
    const corner = [d[0], d[1], d[2]];
    let differ = 0;
    let skin = 0;
    const box = [t.width, t.height, -1, -1];
    for (let i = 0, p = 0; i < d.length; i += 4, p++) {
      const r = d[i], gg = d[i + 1], b = d[i + 2];
      if (Math.abs(r - corner[0]) + Math.abs(gg - corner[1]) + Math.abs(b - corner[2]) > 60) differ++;
      if (r - b > 28 && r >= gg && r > 40) {
        skin++;
        const x = p % t.width, y = (p / t.width) | 0;
        box[0] = Math.min(box[0], x); box[1] = Math.min(box[1], y);
        box[2] = Math.max(box[2], x); box[3] = Math.max(box[3], y);
      }
    }
    const area = t.width * t.height;
    return { w: t.width, h: t.height, corner, differ: differ / area, skin: skin / area, box };
  }, key);
}

/** How many pixels differ by more than 8 in a channel between two grabs. */
function diffPx(a, b) {
  return page.evaluate(([a, b]) => {
    const pa = window.__testPixels[a];
    const pb = window.__testPixels[b];
    if (pa.length !== pb.length) return Infinity;
    let n = 0;
    for (let i = 0; i < pa.length; i += 4) {
      if (Math.abs(pa[i] - pb[i]) > 8 || Math.abs(pa[i + 1] - pb[i + 1]) > 8 || Math.abs(pa[i + 2] - pb[i + 2]) > 8) n++;
    }
    return n;
  }, [a, b]);
}

/** The same, as a fraction of the canvas. */
async function diff(a, b) {
  const n = await diffPx(a, b);
  const area = await page.evaluate((a) => window.__testPixels[a].length / 4, a);
  return n / area;
}

function assertLooksLikeAHand(s, what) {
  const msg = `${what}: ${JSON.stringify(s)}`;
  assert.ok(s.differ > 0.05 && s.differ < 0.6, `${(s.differ * 100).toFixed(1)}% of the pixels differ from the backdrop: ${msg}`);
  assert.ok(s.skin > 0.03 && s.skin < 0.6, `${(s.skin * 100).toFixed(1)}% of the pixels are skin: ${msg}`);
  const cx = (s.box[0] + s.box[2]) / 2 / s.w;
  const cy = (s.box[1] + s.box[3]) / 2 / s.h;
  assert.ok(cx > 0.25 && cx < 0.75 && cy > 0.2 && cy < 0.8, `the hand is not in the middle: ${msg}`);
  assert.ok((s.box[3] - s.box[1]) / s.h > 0.25, `the hand is small in the view: ${msg}`);
  assert.ok(s.corner[2] >= s.corner[0], `the backdrop corner is warm: ${msg}`);
}

/** A point of the canvas (CSS px from its top-left) in page coordinates. */
async function onPage([x, y]) {
  const box = await page.getByTestId('canvas').boundingBox();
  return [box.x + x, box.y + y];
}

const handleAt = async (name) => onPage(await page.evaluate((n) => Array.from(window.__sweephand.viewer.handlePosition(n)), name));

async function palmAt(u, v) {
  const p = await page.evaluate(([u, v]) => window.__sweephand.viewer.palmPosition(u, v), [u, v]);
  assert.ok(p, `the palm point (${u}, ${v}) is off screen`);
  return onPage(Array.from(p));
}

/**
 * Presses at the first point, moves through the others in small steps,
 * releases (with `hold`, only once the last move has been drawn, as a
 * person who stops before letting go).
 */
async function drag(points, { stepsPerLeg = 4, wait = 30, hold = false } = {}) {
  await page.mouse.move(...points[0]);
  await page.mouse.down();
  for (let i = 1; i < points.length; i++) {
    const [ax, ay] = points[i - 1];
    const [bx, by] = points[i];
    for (let k = 1; k <= stepsPerLeg; k++) {
      await page.mouse.move(ax + ((bx - ax) * k) / stepsPerLeg, ay + ((by - ay) * k) / stepsPerLeg);
      await page.waitForTimeout(wait);
    }
  }
  if (hold) await settle();
  await page.mouse.up();
}

/**
 * The distance (largest angle difference, rad) from the hand's angles to
 * `target` on every animation frame until the viewer stops animating: an
 * animation that heads for the last preset clicked shrinks it frame by
 * frame, one still finishing an earlier preset does not.
 */
const approach = (target) => page.evaluate(async (target) => {
  const { hand, viewer } = window.__sweephand;
  const names = hand.dofNames();
  const out = [];
  for (let frames = 0; viewer.animating && frames < 600; frames++) {
    await new Promise((resolve) => requestAnimationFrame(resolve));
    out.push(Math.max(...names.map((n, i) => Math.abs(hand.angle(n) - target[i]))));
  }
  return out;
}, target);

/** Asserts each of `distances` is no larger than the one before. */
function assertApproaches(distances, what) {
  for (let i = 1; i < distances.length; i++) {
    assert.ok(distances[i] <= distances[i - 1] + 1e-6, `${what}: frame ${i} moved away (${distances[i - 1]} → ${distances[i]} rad)`);
  }
}

/**
 * Clicks a preset and waits for its animation to end; given the preset's
 * angles, also checks the animation heads straight for them.
 */
async function clickPreset(name, target) {
  await page.getByTestId(`preset-${name}`).click();
  if (target) assertApproaches(await approach(target), `the ${name} animation`);
  await page.waitForFunction(() => !window.__sweephand.viewer.animating, null, { timeout: 5_000 });
  await settle();
}

/** The angles of `preset` on a fresh built-in hand like the page's (7,500 vertices). */
const referencePreset = (preset) => presetAngles(page, preset);

function assertNoProblems() {
  assert.deepEqual(problems, [], 'the page logged errors');
}

const shotView = (name) => page.locator('#view').screenshot({ path: join(SHOTS, name) });

/** A screenshot of the hand alone (no handles), for the README. */
async function shotHand(name) {
  await page.getByTestId('overlay-handles').uncheck();
  await settle();
  await shotView(name);
  await page.getByTestId('overlay-handles').check();
  await settle();
}
const shotPage = (name) => page.screenshot({ path: join(SHOTS, name) });

// ---- tests --------------------------------------------------------------------

test('the page loads with no errors and draws a hand', { timeout: 60_000 }, async () => {
  const s = await page.evaluate(() => {
    const st = window.__sweephand;
    return {
      ready: st.ready,
      lastError: st.lastError,
      frames: st.frames,
      side: st.hand.side,
      vertexCount: st.hand.vertexCount,
      shared: st.viewer.hand.encodeState() === st.hand.encodeState(),
      mode: st.viewer.mode,
      overlays: st.viewer.constructor.overlayNames(),
      on: st.viewer.constructor.overlayNames().filter((n) => st.viewer.overlay(n)),
      handles: st.viewer.constructor.handleNames().length,
      presets: st.hand.presetNames(),
    };
  });
  assert.equal(s.lastError, null, `the page reported: ${s.lastError}`);
  assert.equal(s.ready, true);
  assert.ok(s.frames >= 1);
  assert.equal(s.side, 'right');
  assert.equal(s.vertexCount, 7272);
  assert.equal(s.shared, true, 'viewer.hand is the page hand');
  assert.equal(s.mode, 'pose');
  assert.deepEqual(s.overlays, ['handles', 'skeleton', 'sweeps', 'palm', 'spheres', 'planes', 'contacts', 'lines']);
  assert.deepEqual(s.on, ['handles'], 'only the handles show at first');
  assert.equal(s.handles, 17);
  assert.equal(await page.getByTestId('vertex-count').textContent(), '7,272');
  assert.match(await page.getByTestId('status').textContent(), /7,272 vertices · 14,540 triangles · right hand \(default\) · 0 contacts · update\(\) \d+\.\d\d ms/);
  assert.equal(await page.getByTestId('error').isHidden(), true);
  assert.equal(await page.getByTestId('loading').isHidden(), true);
  for (const p of s.presets) assert.equal(await page.getByTestId(`preset-${p}`).isVisible(), true, `no button for ${p}`);
  assert.equal(await page.getByTestId('preset-rest').getAttribute('aria-pressed'), 'true');
  const start = await grab('start');
  assertLooksLikeAHand(start, 'the default hand at rest');
  console.log(`the default hand at rest: ${(start.differ * 100).toFixed(1)}% of the pixels differ from the backdrop, ${(start.skin * 100).toFixed(1)}% are skin`);
  assertNoProblems();
});

test('the viewer redraws only when something changed', { timeout: 30_000 }, async () => {
  await settle();
  const n = await frames();
  await page.waitForTimeout(1000);
  assert.equal(await frames(), n, 'frames were drawn over 1 s while nothing changed');
  // A change through the hand shows by itself, once.
  await page.evaluate(() => window.__sweephand.hand.setAngle('middle.pip.flex', 0.8));
  await page.waitForFunction((n) => window.__sweephand.frames > n, n, { timeout: 10_000 });
  await settle();
  const m = await frames();
  assert.ok(m - n <= 2, `${m - n} frames for one change`);
  await page.waitForTimeout(600);
  assert.equal(await frames(), m, 'frames were drawn after the change was shown');
  assert.equal(await page.getByTestId('slider-middle.pip.flex').evaluate((el) => el.nextElementSibling.textContent), '46°');
  await page.evaluate(() => window.__sweephand.hand.setAngle('middle.pip.flex', 0));
  await settle();
  assertNoProblems();
});

test('hovering the index MCP handle highlights it; dragging it down bends the joint; undo and redo', { timeout: 60_000 }, async () => {
  await settle();
  const [x, y] = await handleAt('index.mcp');
  const away = await onPage([30, 30]);
  await page.mouse.move(...away);
  await settle();
  assert.equal(await page.evaluate(() => window.__sweephand.viewer.hovered), undefined);
  await grab('no-hover');
  await page.mouse.move(x, y, { steps: 4 });
  await settle();
  assert.equal(await page.evaluate(() => window.__sweephand.viewer.hovered), 'index.mcp');
  assert.equal(await page.getByTestId('canvas').evaluate((c) => c.style.cursor), 'pointer');
  await grab('hover');
  const lit = await diffPx('no-hover', 'hover');
  assert.ok(lit > 20 && lit < 3000, `the highlight changed ${lit} pixels`);

  const before = await angles();
  const flex0 = await angle('index.mcp.flex');
  await drag([[x, y], [x, y + 40], [x, y + 80]], { stepsPerLeg: 4, wait: 40 });
  await settle();
  const flex1 = await angle('index.mcp.flex');
  assert.ok(flex1 > flex0 + 0.4, `index.mcp.flex went ${flex0} → ${flex1} rad`);
  const bent = await angles();
  const names = await page.evaluate(() => window.__sweephand.hand.dofNames());
  const moved = names.filter((_, i) => Math.abs(bent[i] - before[i]) > 1e-6);
  assert.ok(moved.every((n) => n.startsWith('index.mcp.')), `a drag of index.mcp moved ${moved}`);
  await grab('bent');
  assert.ok((await diff('hover', 'bent')) > 0.005, 'the bend shows');
  assert.equal(await page.getByTestId('slider-index.mcp.flex').evaluate((el) => el.nextElementSibling.textContent), `${Math.round((flex1 * 180) / Math.PI)}°`);
  assert.equal(await page.evaluate(() => window.__sweephand.viewer.canUndo), true);

  // Ctrl+Z / Ctrl+Shift+Z (the page's keys for viewer.undo/redo).
  await page.keyboard.press('Control+z');
  await settle();
  assertAnglesEqual(await angles(), before, 'undo');
  assert.equal(await page.evaluate(() => window.__sweephand.viewer.canRedo), true);
  await page.keyboard.press('Control+Shift+z');
  await settle();
  assertAnglesEqual(await angles(), bent, 'redo');

  await page.mouse.move(...away, { steps: 3 });
  await settle();
  assert.equal(await page.evaluate(() => window.__sweephand.viewer.hovered), undefined, 'the highlight goes with the pointer');
  assert.equal(await page.evaluate(() => window.__sweephand.lastError), null);
  assertNoProblems();
});

/** A fresh built-in hand at rest (no undo history), its index MCP bent by dragging its handle down 60 px. */
async function dragIndexOfFreshHand() {
  await page.evaluate(() => {
    const s = window.__sweephand;
    s.setHand(s.hand.constructor.default({ side: 'right', resolution: 7500 }), 'default');
  });
  await settle();
  assert.equal(await page.evaluate(() => window.__sweephand.viewer.canUndo), false);
  assert.equal(await page.getByTestId('undo').isDisabled(), true);
  assert.equal(await page.getByTestId('preset-rest').getAttribute('aria-pressed'), 'true');
  const before = await angles();
  const [x, y] = await handleAt('index.mcp');
  await drag([[x, y], [x, y + 60]], { stepsPerLeg: 5, wait: 40, hold: true });
  await settle();
  assert.ok((await angle('index.mcp.flex')) > 0.3);
  assert.equal(await page.evaluate(() => window.__sweephand.viewer.canUndo), true);
  return before;
}

test('after a joint drag the Undo button is enabled and undoes it', { timeout: 30_000 }, async () => {
  const before = await dragIndexOfFreshHand();
  assert.equal(await page.getByTestId('undo').isEnabled(), true, 'viewer.canUndo is true but the Undo button is disabled');
  await page.getByTestId('undo').click();
  await settle();
  assertAnglesEqual(await angles(), before, 'the Undo button');
  assertNoProblems();
});

test('after a joint drag no preset button shows pressed', { timeout: 30_000 }, async () => {
  await dragIndexOfFreshHand();
  // The pose is no longer the preset's (as after a slider edit).
  assert.equal(await page.evaluate(() => window.__sweephand.preset), null, 'state.preset is still set after a drag');
  assert.equal(await page.getByTestId('preset-rest').getAttribute('aria-pressed'), 'false', 'the rest button still shows pressed after a drag');
  assertNoProblems();
});

test('presets animate to the hand\'s own preset pose; screenshots', { timeout: 60_000 }, async () => {
  await page.mouse.move(5, 5);
  const flat = await referencePreset('flat');
  const fist = await referencePreset('fist');
  const victory = await referencePreset('victory');

  await clickPreset('flat', flat);
  assertAnglesEqual(await angles(), flat, 'flat');
  assert.equal(await page.getByTestId('preset-flat').getAttribute('aria-pressed'), 'true');
  const sFlat = await grab('flat');
  assertLooksLikeAHand(sFlat, 'flat');
  await shotHand('default-hand-flat.png');

  await clickPreset('fist', fist);
  assertAnglesEqual(await angles(), fist, 'fist');
  assert.ok((await angle('index.mcp.flex')) > 1, 'a fist bends the index MCP by more than 1 rad');
  const sFist = await grab('fist');
  assertLooksLikeAHand(sFist, 'fist');
  assert.ok(sFist.skin < sFlat.skin, `the fist (${sFist.skin}) is not smaller than flat (${sFlat.skin})`);
  assert.ok((await diff('flat', 'fist')) > 0.02, 'flat and fist look alike');
  await shotHand('default-hand-fist.png');
  await shotPage('page-fist.png');

  await clickPreset('victory', victory);
  assertAnglesEqual(await angles(), victory, 'victory');
  assert.equal(await page.getByTestId('preset-victory').getAttribute('aria-pressed'), 'true');
  assert.equal(await page.getByTestId('preset-fist').getAttribute('aria-pressed'), 'false');
  await grab('victory');
  assert.ok((await diff('fist', 'victory')) > 0.01, 'fist and victory look alike');
  await shotPage('page-victory.png');

  // Undo goes back through the presets.
  await page.keyboard.press('Control+z');
  await settle();
  assertAnglesEqual(await angles(), fist, 'undo after victory');
  await page.keyboard.press('Control+Shift+z');
  await settle();
  assertAnglesEqual(await angles(), victory, 'redo to victory');
  assert.equal(await page.evaluate(() => window.__sweephand.lastError), null);
  assertNoProblems();
});

test('a preset animates through in-between poses', { timeout: 30_000 }, async () => {
  const names = await page.evaluate(() => window.__sweephand.hand.dofNames());
  const i = names.indexOf('index.mcp.flex');
  const fist = await referencePreset('fist');
  await clickPreset('rest');
  const from = await angle('index.mcp.flex');
  // Slower than the page's 0.45 s, so that frames fall in between on a slow machine too.
  const started = await page.evaluate(() => {
    window.__sweephand.viewer.setPreset('fist', 1.5);
    return window.__sweephand.viewer.animating;
  });
  assert.equal(started, true);
  await page.waitForFunction(([from, to]) => {
    const a = window.__sweephand.hand.angle('index.mcp.flex');
    return window.__sweephand.viewer.animating && a > from + 0.1 && a < to - 0.1;
  }, [from, fist[i]], { timeout: 5_000, polling: 20 });
  await grab('between');
  await page.waitForFunction(() => !window.__sweephand.viewer.animating, null, { timeout: 5_000 });
  await settle();
  assertAnglesEqual(await angles(), fist, 'the end of the animation');
  await grab('fist-end');
  assert.ok((await diff('between', 'fist-end')) > 0.005, 'the in-between pose was not drawn');
  assertNoProblems();
});

test('preset clicks in a hurry end in the last one', { timeout: 30_000 }, async () => {
  const ok = await referencePreset('ok');
  await clickPreset('rest', await referencePreset('rest'));
  await page.getByTestId('preset-fist').click();
  await page.getByTestId('preset-victory').click();
  await page.getByTestId('preset-ok').click();
  // Each click restarts the animation from where the hand is: from the
  // last click on, it heads for ok, never for fist or victory first.
  assertApproaches(await approach(ok), 'after fist, victory, ok');
  await page.waitForFunction(() => !window.__sweephand.viewer.animating, null, { timeout: 5_000 });
  await settle();
  assertAnglesEqual(await angles(), ok, 'after fist, victory, ok');
  assert.equal(await page.evaluate(() => window.__sweephand.preset), 'ok');
  const pressed = await page.getByTestId('presets').locator('button[aria-pressed=true]').allTextContents();
  assert.deepEqual(pressed, ['ok']);
  assert.equal(await page.evaluate(() => window.__sweephand.lastError), null);
  assert.equal(await page.getByTestId('error').isHidden(), true);
  assertNoProblems();
});

test('orbit, zoom and reset view move the camera, not the hand', { timeout: 60_000 }, async () => {
  await clickPreset('flat');
  await page.evaluate(() => window.__sweephand.viewer.resetView());
  await settle();
  const pose = await angles();
  const before = await grab('home');
  // From the backdrop (no handle there), to the right and a little down.
  const [x0, y0] = await onPage([30, 30]);
  await drag([[x0, y0], [x0 + 120, y0 + 20], [x0 + 240, y0 + 40]]);
  await settle();
  await grab('orbited');
  assert.ok((await diff('home', 'orbited')) > 0.02, 'an orbit drag did not change the view');
  assertAnglesEqual(await angles(), pose, 'an orbit drag');

  const [cx, cy] = await onPage([before.w / 2, before.h / 2]);
  await page.mouse.move(cx, cy);
  await page.mouse.wheel(0, -400);
  await settle();
  const zoomed = await grab('zoomed');
  assert.ok(zoomed.skin > before.skin * 1.3, `zooming in: skin ${before.skin} → ${zoomed.skin}`);

  await page.getByTestId('reset-view').click();
  await settle();
  await grab('reset');
  assert.equal(await diff('home', 'reset'), 0, 'Reset view did not give the framed view back');

  // A double-click resets too.
  await drag([[x0, y0], [x0 + 100, y0]]);
  await settle();
  await page.mouse.dblclick(x0, y0);
  await settle();
  await grab('dblclick');
  assert.equal(await diff('home', 'dblclick'), 0, 'a double-click did not reset the view');
  assertNoProblems();
});

test('focus centres the view on joints; an unknown joint throws and changes nothing', { timeout: 30_000 }, async () => {
  await clickPreset('pinch');
  await settle();
  const r = await page.evaluate(() => {
    const v = window.__sweephand.viewer;
    v.resetView();
    v.setOverlay('handles', true);
    v.setView(0.8, 0.2, 0.5);
    v.focus(['index-finger-phalanx-distal']);
    const at = v.handlePosition('index.dip');
    const view = v.view;
    let message = '';
    try {
      v.focus(['index-finger-nail']);
    } catch (e) {
      message = e.message;
    }
    const still = v.handlePosition('index.dip');
    v.focus([]);
    const back = v.handlePosition('index.dip');
    return { at, still, back, view, message, size: [v.canvas?.clientWidth, v.canvas?.clientHeight] };
  });
  const box = await page.locator('#view').boundingBox();
  const [w, h] = [box.width, box.height];
  assert.ok(r.at && Math.hypot(r.at[0] - w / 2, r.at[1] - h / 2) < 2, `focused: ${r.at} in ${w}×${h}`);
  assert.ok(Math.abs(r.view.zoom - 0.5) < 1e-6 && Math.abs(r.view.yaw - 0.8) < 1e-6, `focus kept the view: ${JSON.stringify(r.view)}`);
  assert.match(r.message, /unknown joint "index-finger-nail"/);
  assert.deepEqual(r.still, r.at, 'a refused focus moved the camera');
  assert.ok(!r.back || Math.hypot(r.back[0] - r.at[0], r.back[1] - r.at[1]) > 5, 'focus([]) did not go back to the framed centre');
  await page.evaluate(() => window.__sweephand.viewer.resetView());
  assertNoProblems();
});

test('the skeleton, sweeps and palm-surface overlays draw, and go away', { timeout: 60_000 }, async () => {
  await clickPreset('relaxed');
  await grab('plain');
  for (const name of ['skeleton', 'sweeps', 'palm']) {
    await page.getByTestId(`overlay-${name}`).check();
  }
  await settle();
  const on = await page.evaluate(() => window.__sweephand.viewer.constructor.overlayNames().filter((n) => window.__sweephand.viewer.overlay(n)));
  assert.deepEqual(on, ['handles', 'skeleton', 'sweeps', 'palm']);
  const shown = await grab('overlays');
  const changed = await diff('plain', 'overlays');
  assert.ok(changed > 0.03, `the overlays changed ${(changed * 100).toFixed(2)}% of the pixels`);
  // Drawn through the skin: blue sweeps and the violet palm surface show.
  const colours = await page.evaluate(() => {
    const d = window.__testPixels.overlays;
    let blue = 0, violet = 0;
    for (let i = 0; i < d.length; i += 4) {
      const r = d[i], g = d[i + 1], b = d[i + 2];
      if (b > 150 && b - r > 80 && g > 80) blue++;
      if (b > 120 && r > 70 && b - g > 60 && r - g > 10) violet++;
    }
    return { blue, violet };
  });
  assert.ok(colours.blue > 300 && colours.violet > 300, `overlay colours ${JSON.stringify(colours)}`);
  assert.ok(shown.skin > 0.02);
  await shotPage('page-overlays.png');
  for (const name of ['skeleton', 'sweeps', 'palm']) {
    await page.getByTestId(`overlay-${name}`).uncheck();
  }
  await settle();
  await grab('plain-again');
  assert.equal(await diff('plain', 'plain-again'), 0, 'the overlays left something behind');
  assertNoProblems();
});

test('sketch mode: a stroke adds a palm line, a click erases it; Clear lines; undo', { timeout: 90_000 }, async () => {
  await clickPreset('flat');
  await grab('before-sketch');
  await page.getByTestId('mode-sketch').click();
  await settle();
  assert.equal(await page.evaluate(() => window.__sweephand.viewer.mode), 'sketch');
  assert.equal(await page.getByTestId('mode-sketch').getAttribute('aria-pressed'), 'true');
  assert.equal(await page.getByTestId('mode-pose').getAttribute('aria-pressed'), 'false');
  await grab('facing');
  assert.ok((await diff('before-sketch', 'facing')) > 0.02, 'sketch mode did not turn the camera to the palm');
  const lines0 = await lineCount();
  assert.equal(lines0, 3, 'the default creases');

  // A stroke along the palm, from near the wrist up toward the middle finger, bending to the little-finger side.
  const STROKE = [[0.12, 0.42], [0.3, 0.5], [0.5, 0.6], [0.72, 0.66]];
  const stroke = [];
  for (const [u, v] of STROKE) stroke.push(await palmAt(u, v));
  await drag(stroke);
  await settle();
  assert.equal(await lineCount(), lines0 + 1, 'the stroke did not become a palm line');
  const line = await page.evaluate(() => {
    const l = window.__sweephand.hand.palmLines().at(-1);
    return { id: l.id, uv: Array.from(l.uv) };
  });
  const first = line.uv.slice(0, 2);
  const last = line.uv.slice(-2);
  assert.ok(Math.hypot(first[0] - STROKE[0][0], first[1] - STROKE[0][1]) < 0.05, `the line starts at ${first}`);
  assert.ok(Math.hypot(last[0] - STROKE[3][0], last[1] - STROKE[3][1]) < 0.05, `the line ends at ${last}`);
  assert.equal(await page.evaluate(() => window.__sweephand.viewer.canUndo), true);
  await page.mouse.move(5, 5);
  await settle();
  await grab('sketched');
  const drawn = await diffPx('facing', 'sketched');
  assert.ok(drawn > 150, `the new line changed ${drawn} pixels`);
  await shotPage('page-sketch.png');

  // A click (no movement) on the line, a fifth of the way along (away from the creases it crosses), erases it.
  const k = 2 * Math.floor(line.uv.length / 10);
  const [ex, ey] = await palmAt(line.uv[k], line.uv[k + 1]);
  await page.mouse.click(ex, ey);
  await settle();
  let ids = await page.evaluate(() => window.__sweephand.hand.palmLines().map((l) => l.id));
  assert.equal(ids.length, lines0, 'a click on the line did not erase it');
  assert.ok(!ids.includes(line.id), 'a click erased another line');
  // A click on bare palm erases nothing.
  const [bx, by] = await palmAt(0.85, 0.5);
  await page.mouse.click(bx, by);
  await settle();
  assert.equal(await lineCount(), lines0);

  // Undo brings it back; Clear lines removes all; undo restores them.
  await page.keyboard.press('Control+z');
  await settle();
  assert.equal(await lineCount(), lines0 + 1, 'undo did not bring the erased line back');
  await page.getByTestId('clear-lines').click();
  await settle();
  assert.equal(await lineCount(), 0, 'Clear lines left lines');
  await grab('cleared');
  const cleared = await diffPx('sketched', 'cleared');
  assert.ok(cleared > 400, `clearing the lines changed ${cleared} pixels`);
  await page.getByTestId('undo').click();
  await settle();
  assert.equal(await lineCount(), lines0 + 1, 'undo did not restore the lines');

  // Dragging off the palm turns the view; back in pose mode the handles work again.
  const [ox, oy] = await onPage([30, 30]);
  await grab('before-orbit');
  await drag([[ox, oy], [ox + 80, oy + 10]]);
  await settle();
  assert.equal(await lineCount(), lines0 + 1, 'a drag off the palm drew a line');
  await grab('after-orbit');
  assert.ok((await diff('before-orbit', 'after-orbit')) > 0.01, 'a drag off the palm did not orbit');
  await page.getByTestId('mode-pose').click();
  await settle();
  assert.equal(await page.evaluate(() => window.__sweephand.viewer.mode), 'pose');
  await page.getByTestId('clear-lines').click();
  await settle();
  assert.equal(await page.evaluate(() => window.__sweephand.lastError), null);
  assertNoProblems();
});

test('with a sketched line, a click on a handle after an undo keeps the redo step', { timeout: 60_000 }, async () => {
  // A sketched line, then a slider edit, undone.
  const n0 = await lineCount();
  await page.getByTestId('mode-sketch').click();
  await settle();
  const stroke = [];
  for (const [u, v] of [[0.3, 0.25], [0.45, 0.5], [0.55, 0.75]]) stroke.push(await palmAt(u, v));
  await drag(stroke);
  await page.getByTestId('mode-pose').click();
  await settle();
  assert.equal(await lineCount(), n0 + 1, 'the stroke did not become a line');
  await page.getByTestId('slider-ring.pip.flex').evaluate((el) => {
    el.value = '60';
    el.dispatchEvent(new Event('input', { bubbles: true }));
  });
  await settle();
  await page.getByTestId('undo').click();
  await settle();
  assert.ok(Math.abs(await angle('ring.pip.flex')) < 1e-6);
  assert.equal(await page.evaluate(() => window.__sweephand.viewer.canRedo), true);
  // Press and release on a handle without moving: nothing changes.
  const state = await page.evaluate(() => window.__sweephand.hand.encodeState());
  const [x, y] = await handleAt('index.mcp');
  await page.mouse.move(x, y, { steps: 3 });
  await settle();
  assert.equal(await page.evaluate(() => window.__sweephand.viewer.hovered), 'index.mcp');
  await page.mouse.down();
  await page.mouse.up();
  await settle();
  assert.ok(Math.abs(await angle('ring.pip.flex')) < 1e-6);
  assert.equal(await page.evaluate(() => window.__sweephand.hand.encodeState()), state, 'a click on a handle changed the hand');
  assert.equal(await page.evaluate(() => window.__sweephand.viewer.canRedo), true, 'a click on a handle (no drag) threw the redo step away');
  await page.getByTestId('redo').click();
  await settle();
  assert.ok(Math.abs((await angle('ring.pip.flex')) - (60 * Math.PI) / 180) < 1e-6, 'redo did not redo the slider edit');
  assertNoProblems();
});
