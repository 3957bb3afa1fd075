// Collisions in the page: the contacts, collision-sphere, palm-plane and
// palm-surface overlays, the grasped ball, and the fold / resolve switches.
// Screenshots: fist-contacts.png, ball.png (in harness.mjs's SHOTS folder).
//
//   node --test tests/browser/collide.test.mjs      (after `npm run build`)
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { after, before, test } from 'node:test';
import { SHOTS, openPage, settle as settlePage } from './harness.mjs';

// Camera turns from the viewer's framed view, made with the mouse as a
// visitor would: yaw and pitch (radians), then a zoom factor.
const FIST_VIEW = { yaw: 0.4, pitch: 0.31, zoom: 0.55 }; // from above the thumb: it crosses under the index
const BALL_VIEW = { yaw: -0.9, pitch: 0.21, zoom: 0.7 }; // into the palm, the fingers over the ball

const THUMB = 0;
const PALM = 5;
const OBJECT = 6;

let session;
let page;
let problems;

before(async () => {
  session = await openPage('', { width: 900, height: 750 });
  ({ page, problems } = session);
  await page.waitForFunction(() => window.__sweephand?.ready, null, { timeout: 60_000 });
});

after(async () => {
  await session?.close();
});

const frames = () => page.evaluate(() => window.__sweephand.frames);

async function waitForFrameAfter(n) {
  await page.waitForFunction((n) => window.__sweephand.frames > n, n, { timeout: 20_000 });
}

const settle = () => settlePage(page);

/** Clicks a checkbox of the panel into `on`, and waits for the redraw. */
async function setBox(testid, on) {
  const n = await frames();
  const box = page.getByTestId(testid);
  if (on) await box.check();
  else await box.uncheck();
  await waitForFrameAfter(n);
  await settle();
  assert.equal(await page.evaluate(() => window.__sweephand.lastError), null);
}

/**
 * Turns the camera from its framed view: Reset view, an orbit drag (the
 * handles are off, so a drag anywhere orbits: the viewer turns by 2π per
 * canvas width, or per 400 px if narrower), then the wheel.
 */
async function look({ yaw, pitch, zoom }) {
  await page.getByTestId('reset-view').click();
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
  // The wheel zooms by exp(0.0012 per pixel of deltaY).
  if (zoom !== 1) await page.mouse.wheel(0, Math.log(zoom) / 0.0012);
  await settle();
}

/** Poses the hand at a preset (no animation), with only the given overlays, seen from `view`. */
async function show(preset, overlays, view) {
  await page.evaluate(({ preset, overlays }) => {
    const s = window.__sweephand;
    s.setBall(false);
    s.viewer.setPreset(preset, 0);
    for (const name of s.viewer.constructor.overlayNames()) s.setOverlay(name, overlays.includes(name));
  }, { preset, overlays });
  await look(view);
}

/** Keeps the canvas' pixels in the page under `key`; returns counts of some colour classes. */
async function grab(key) {
  return page.evaluate((key) => {
    const c = document.getElementById('view');
    const t = document.createElement('canvas');
    t.width = c.width;
    t.height = c.height;
    const ctx = t.getContext('2d');
    ctx.drawImage(c, 0, 0);
    const d = ctx.getImageData(0, 0, t.width, t.height).data;
    (window.__testPixels ??= {})[key] = d;
    let red = 0, skin = 0, ball = 0;
    const ballBox = [t.width, t.height, -1, -1];
    const skinBox = [t.width, t.height, -1, -1];
    const grow = (b, x, y) => {
      b[0] = Math.min(b[0], x); b[1] = Math.min(b[1], y); b[2] = Math.max(b[2], x); b[3] = Math.max(b[3], y);
    };
    for (let i = 0, p = 0; i < d.length; i += 4, p++) {
      const r = d[i], g = d[i + 1], b = d[i + 2];
      const x = p % t.width, y = (p / t.width) | 0;
      if (r > 180 && g < 70 && b < 70) red++; // a contact point
      else if (r - b > 28 && r >= g && r > 40) { skin++; grow(skinBox, x, y); }
      // The ball: light and clearly bluer than the grey backdrop and ground.
      else if (b - r > 28 && b > 120) { ball++; grow(ballBox, x, y); }
    }
    return { w: t.width, h: t.height, red, skin, ball, ballBox, skinBox };
  }, key);
}

/** How many pixels differ (any channel by more than 8) between two grabs. */
function diff(a, b) {
  return page.evaluate(([a, b]) => {
    const pa = window.__testPixels[a];
    const pb = window.__testPixels[b];
    let n = 0;
    for (let i = 0; i < pa.length; i += 4) {
      if (Math.abs(pa[i] - pb[i]) > 8 || Math.abs(pa[i + 1] - pb[i + 1]) > 8 || Math.abs(pa[i + 2] - pb[i + 2]) > 8) n++;
    }
    return n;
  }, [a, b]);
}

/** The contacts of the last update(), as { a, b, depth } objects. */
function contacts() {
  return page.evaluate(() => {
    const c = window.__sweephand.hand.contacts();
    const out = [];
    for (let i = 0; i < c.length; i += 9) out.push({ a: c[i + 7], b: c[i + 8], depth: c[i + 6], n: [c[i + 3], c[i + 4], c[i + 5]] });
    return out;
  });
}

test('the panel has the overlay, ball and collision switches', async () => {
  for (const id of ['overlay-palm', 'overlay-spheres', 'overlay-planes', 'overlay-contacts', 'ball']) {
    assert.equal(await page.getByTestId(id).isChecked(), false, `${id} starts off`);
  }
  for (const id of ['opt-foldAtJoints', 'opt-resolveCollisions']) {
    assert.equal(await page.getByTestId(id).isChecked(), true, `${id} starts on`);
  }
  const opts = await page.evaluate(() => ['foldAtJoints', 'resolveCollisions'].map((n) => window.__sweephand.hand.getOption(n)));
  assert.deepEqual(opts, [1, 1]);
  assert.deepEqual(problems, []);
});

test('at fist the contacts overlay draws the contacts', { timeout: 60_000 }, async () => {
  await show('fist', [], FIST_VIEW);
  const plain = await grab('fist-plain');
  const list = await contacts();
  assert.ok(list.length > 0, 'a fist has contacts');
  for (const c of list) {
    assert.ok(c.depth > 0 && c.a !== c.b, `bad contact ${JSON.stringify(c)}`);
    assert.ok(Math.abs(Math.hypot(...c.n) - 1) < 1e-3, `normal not unit: ${JSON.stringify(c)}`);
  }
  assert.equal(await page.evaluate(() => window.__sweephand.contactsDrawn), 0, 'nothing drawn with the overlay off');

  // Through the panel, as a visitor would.
  await setBox('overlay-contacts', true);
  const drawn = await page.evaluate(() => window.__sweephand.contactsDrawn);
  assert.equal(drawn, list.length, 'every contact is drawn');
  const shown = await grab('fist-contacts');
  const changed = await diff('fist-plain', 'fist-contacts');
  const area = shown.w * shown.h;
  assert.ok(changed > 40 * drawn ** 0.5 && changed < area * 0.1, `the overlay changed ${changed} px for ${drawn} contacts`);
  assert.ok(shown.red > 60 && plain.red < 20, `red contact points: ${plain.red} → ${shown.red} px`);
  assert.ok(shown.skin > area * 0.08, `the fist fills the view (${shown.skin} skin px)`);
  assert.match(await page.getByTestId('status').textContent(), new RegExp(`${list.length} contacts`));
  await page.locator('#view').screenshot({ path: join(SHOTS, 'fist-contacts.png') });

  await setBox('overlay-contacts', false);
  await grab('fist-off-again');
  assert.equal(await diff('fist-plain', 'fist-off-again'), 0, 'turning the overlay off restores the picture');
  assert.deepEqual(problems, []);
});

test('the sphere, plane and palm-surface overlays draw something each', { timeout: 60_000 }, async () => {
  await show('fist', [], FIST_VIEW);
  await grab('ov-none');
  for (const name of ['spheres', 'planes', 'palm']) {
    await setBox(`overlay-${name}`, true);
    await grab(`ov-${name}`);
    const changed = await diff('ov-none', `ov-${name}`);
    assert.ok(changed > 2000, `the ${name} overlay changed only ${changed} px`);
    await setBox(`overlay-${name}`, false);
  }
  const d = await page.evaluate(() => {
    const c = window.__sweephand.hand.collisionDebug();
    return { spheres: c.spheres.length / 4, parts: c.sphereParts.length, joints: c.jointSpheres.reduce((a, b) => a + b, 0), planes: c.planes.length / 7 };
  });
  assert.ok(d.spheres > 20 && d.parts === d.spheres && d.joints > 0 && d.planes > 10, JSON.stringify(d));
  assert.deepEqual(problems, []);
});

test('the ball is grasped by the thumb and at least three fingers, and let go', { timeout: 60_000 }, async () => {
  await show('rest', [], BALL_VIEW);
  const restAngles = await page.evaluate(() => window.__sweephand.hand.dofNames().map((n) => window.__sweephand.hand.angle(n)));
  await grab('no-ball');

  await setBox('ball', true);
  const ball = await page.evaluate(() => window.__sweephand.ball);
  assert.ok(ball && Number.isInteger(ball.id), 'the page holds a ball');
  assert.ok(Math.abs(ball.radius - 0.035) < 1e-6, `ball radius ${ball.radius}`);
  const list = await contacts();
  const code = OBJECT + ball.id;
  const touching = new Set();
  for (const c of list) {
    if (c.a === code) touching.add(c.b);
    if (c.b === code) touching.add(c.a);
  }
  const fingers = [1, 2, 3, 4].filter((p) => touching.has(p));
  assert.ok(touching.has(THUMB), `the thumb touches the ball (parts: ${[...touching]})`);
  assert.ok(fingers.length >= 3, `at least three fingers touch the ball (parts: ${[...touching]})`);
  assert.ok(list.every((c) => c.a < OBJECT || c.a === code) && list.every((c) => c.b < OBJECT || c.b === code));
  // The ball rests on the palm side: it is in front of the palm, +Z in the hand's frame.
  const palmZ = await page.evaluate(() => {
    const d = window.__sweephand.hand.palmSurfaceDebug();
    const i = (d.samples * d.samples - 1) / 2;
    return d.surface[3 * i + 2];
  });
  assert.ok(ball.center[2] > palmZ + 0.02, `ball centre z ${ball.center[2]} vs palm ${palmZ}`);

  // Drawn, and held: the ball is on screen and the hand's pixels surround it.
  const held = await grab('ball');
  const area = held.w * held.h;
  assert.ok(held.ball > area * 0.03, `the ball is drawn (${held.ball} px)`);
  const [bx0, by0, bx1, by1] = held.ballBox;
  const [sx0, sy0, sx1, sy1] = held.skinBox;
  assert.ok(bx0 < sx1 && sx0 < bx1 && by0 < sy1 && sy0 < by1, `ball ${held.ballBox} and hand ${held.skinBox} overlap on screen`);
  assert.ok((await diff('no-ball', 'ball')) > area * 0.05, 'the grasp changes the picture');

  await setBox('overlay-contacts', true);
  assert.equal(await page.evaluate(() => window.__sweephand.contactsDrawn), list.length);
  await page.locator('#view').screenshot({ path: join(SHOTS, 'ball.png') });
  await setBox('overlay-contacts', false);

  // Off: the object is gone and the previous pose is back.
  await setBox('ball', false);
  assert.equal(await page.evaluate(() => window.__sweephand.ball), null);
  const after = await page.evaluate(() => window.__sweephand.hand.dofNames().map((n) => window.__sweephand.hand.angle(n)));
  assert.deepEqual(after, restAngles, 'the pose before the ball is restored');
  assert.ok((await contacts()).every((c) => c.a < OBJECT && c.b < OBJECT), 'no contacts with a removed ball');
  const gone = await grab('ball-gone');
  assert.ok(gone.ball < area * 0.002, `the ball is still drawn (${gone.ball} px)`);
  assert.equal(await diff('no-ball', 'ball-gone'), 0, 'the picture before the ball is back');

  // A preset lets go of the ball too.
  await setBox('ball', true);
  await page.getByTestId('preset-fist').click();
  await settle();
  assert.equal(await page.evaluate(() => window.__sweephand.ball), null);
  assert.equal(await page.getByTestId('ball').isChecked(), false);
  assert.ok((await contacts()).every((c) => c.a < OBJECT && c.b < OBJECT));
  assert.deepEqual(problems, []);
});

test('the left hand grasps the ball on its palm side too', { timeout: 60_000 }, async () => {
  await page.getByTestId('side').selectOption('left');
  await settle();
  assert.equal(await page.evaluate(() => window.__sweephand.hand.side), 'left');
  await setBox('ball', true);
  const { ball, parts } = await page.evaluate(() => {
    const s = window.__sweephand;
    const c = s.hand.contacts();
    const code = 6 + s.ball.id;
    const parts = new Set();
    for (let i = 0; i < c.length; i += 9) {
      if (c[i + 7] === code) parts.add(c[i + 8]);
      if (c[i + 8] === code) parts.add(c[i + 7]);
    }
    return { ball: s.ball, parts: [...parts] };
  });
  assert.ok(ball.center[2] > 0.03, `left ball centre ${ball.center}`);
  assert.ok(parts.includes(THUMB) && parts.filter((p) => p >= 1 && p <= 4).length >= 3, `left parts ${parts}`);
  await page.getByTestId('side').selectOption('right');
  await settle();
  assert.equal(await page.evaluate(() => window.__sweephand.hand.side), 'right');
  assert.equal(await page.evaluate(() => window.__sweephand.ball), null, 'a new hand starts without the ball');
  assert.equal(await page.getByTestId('ball').isChecked(), false);
  assert.deepEqual(problems, []);
});

test('resolveCollisions and foldAtJoints change the fist', { timeout: 60_000 }, async () => {
  await show('fist', [], FIST_VIEW);
  await grab('resolve-on');
  await setBox('opt-resolveCollisions', false);
  assert.equal(await page.evaluate(() => window.__sweephand.hand.getOption('resolveCollisions')), 0);
  await grab('resolve-off');
  // Off, contacts are still reported.
  assert.ok((await contacts()).length > 0);
  const changed = await diff('resolve-on', 'resolve-off');
  assert.ok(changed > 150, `resolveCollisions off changed only ${changed} px`);
  await setBox('opt-resolveCollisions', true);
  await grab('resolve-on-again');
  assert.equal(await diff('resolve-on', 'resolve-on-again'), 0, 'back on, the fist looks as before');

  await setBox('opt-foldAtJoints', false);
  assert.equal(await page.evaluate(() => window.__sweephand.hand.getOption('foldAtJoints')), 0);
  await grab('fold-off');
  const folded = await diff('resolve-on', 'fold-off');
  assert.ok(folded > 50, `foldAtJoints off changed only ${folded} px`);
  // A new hand keeps the switches.
  await page.getByTestId('resolution').selectOption('2000');
  await settle();
  assert.equal(await page.evaluate(() => window.__sweephand.hand.getOption('foldAtJoints')), 0);
  await setBox('opt-foldAtJoints', true);
  assert.equal(await page.evaluate(() => window.__sweephand.hand.getOption('foldAtJoints')), 1);
  assert.deepEqual(problems, []);
});

test('part codes name the parts', async () => {
  const names = await page.evaluate(() => {
    const H = window.__sweephand.hand.constructor;
    let refused = '';
    try { H.partName(6); } catch (e) { refused = e.message; }
    return { names: [0, 1, 2, 3, 4, 5, 7].map((c) => H.partName(c)), refused };
  });
  assert.deepEqual(names.names.slice(0, 6), ['thumb', 'index', 'middle', 'ring', 'little', 'palm']);
  assert.equal(names.names[PALM], 'palm');
  // Object ids start at 1: code 6 is no part.
  assert.equal(names.names[6], 'object:1');
  assert.match(names.refused, /not a part code/);
  assert.deepEqual(problems, []);
});
