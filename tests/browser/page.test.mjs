// The demo page's shell around the Viewer, in headless Chromium: the joint
// sliders, the URL fragment (a link restores the pose and the palm lines in
// a new page; broken or hostile fragments show a message as text and the
// default hand), Copy link, the side and resolution selects, loading the
// WebXR hand through the file input (and a broken file), Export .glb.
// Screenshots: webxr-hand-{flat,fist}.png (in harness.mjs's SHOTS folder).
//
//   node --test tests/browser/page.test.mjs      (after `npm run build`)
import assert from 'node:assert/strict';
import { randomBytes } from 'node:crypto';
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { after, before, test } from 'node:test';
import { SHOTS, ROOT, grabSkin, openPage, settle as settlePage } from './harness.mjs';

const VIEWPORT = { width: 1000, height: 720 };
const WEBXR_GLB = join(ROOT, 'tests', 'fixtures', 'webxr-generic-hand-right.glb');
const DEG = 180 / Math.PI;
// The state string's coarsest angle step is 0.049°.
const STEP = 0.06 / DEG;

let session;
let page;
let problems;
const dialogs = [];

before(async () => {
  session = await openPage('', VIEWPORT);
  ({ page, problems } = session);
  page.on('dialog', (d) => {
    dialogs.push(`${d.type()}: ${d.message()}`);
    d.dismiss().catch(() => {});
  });
  await page.waitForFunction(() => window.__sweephand?.ready || window.__sweephand?.lastError, null, { timeout: 60_000 });
  assert.equal(await page.evaluate(() => window.__sweephand.lastError), null);
});

after(async () => {
  await session?.close();
});

// ---- helpers ------------------------------------------------------------------

const frames = (p = page) => p.evaluate(() => window.__sweephand.frames);
const angles = (p = page) => p.evaluate(() => window.__sweephand.hand.dofNames().map((n) => window.__sweephand.hand.angle(n)));
const lastError = (p = page) => p.evaluate(() => window.__sweephand.lastError);

const settle = (p = page) => settlePage(p);

/** Keeps the canvas pixels in the page under `key`; returns the fraction of skin-coloured pixels. */
const grab = (key, p = page) => grabSkin(p, key);

/** The fraction of pixels that differ by more than 8 in a channel between two grabs. */
function diff(a, b, p = page) {
  return p.evaluate(([a, b]) => {
    const pa = window.__testPixels[a];
    const pb = window.__testPixels[b];
    if (pa.length !== pb.length) return 1;
    let n = 0;
    for (let i = 0; i < pa.length; i += 4) {
      if (Math.abs(pa[i] - pb[i]) > 8 || Math.abs(pa[i + 1] - pb[i + 1]) > 8 || Math.abs(pa[i + 2] - pb[i + 2]) > 8) n++;
    }
    return n / (pa.length / 4);
  }, [a, b]);
}

/** The state string of a fresh built-in hand: the default pose and creases. */
const defaultState = (p = page) => p.evaluate(() => window.__sweephand.hand.constructor.default({ resolution: 2000 }).encodeState());

/** Waits until the page's fragment holds its hand's state. */
async function fragmentInStep(p = page) {
  await p.waitForFunction(() => {
    const h = window.__sweephand.hand;
    return location.hash === `#${h.encodeState()}${h.side === 'left' ? '&hand=left' : ''}`;
  }, null, { timeout: 5_000 });
}

/** Opens `fragment` in another page of the same browser, recording its problems and dialogs. */
async function openAnother(fragment) {
  const p = await session.browser.newPage({ viewport: VIEWPORT, deviceScaleFactor: 1 });
  const probs = [];
  const dialogs = [];
  p.on('pageerror', (err) => probs.push(`page error: ${err.message}`));
  p.on('console', (msg) => {
    if (msg.type() === 'error') probs.push(`console.error: ${msg.text()}`);
  });
  p.on('requestfailed', (req) => probs.push(`request failed: ${req.url()}`));
  p.on('dialog', (d) => {
    dialogs.push(`${d.type()}: ${d.message()}`);
    d.dismiss().catch(() => {});
  });
  await p.goto(`${session.server.url}${fragment}`);
  await p.waitForFunction(() => window.__sweephand?.ready, null, { timeout: 60_000 });
  return { p, probs, dialogs };
}

async function sliderInput(name, degrees) {
  await page.getByTestId(`slider-${name}`).evaluate((el, deg) => {
    el.value = String(deg);
    el.dispatchEvent(new Event('input', { bubbles: true }));
  }, degrees);
}

const sliderLabel = (name) => page.getByTestId(`slider-${name}`).evaluate((el) => el.nextElementSibling.textContent);

/** Draws a stroke through palm points `(u, v)` in sketch mode, then goes back to pose mode. */
async function sketch(points) {
  await page.getByTestId('mode-sketch').click();
  await settle();
  const box = await page.getByTestId('canvas').boundingBox();
  const at = [];
  for (const [u, v] of points) {
    const q = await page.evaluate(([u, v]) => window.__sweephand.viewer.palmPosition(u, v), [u, v]);
    assert.ok(q, `palm point (${u}, ${v}) is off screen`);
    at.push([box.x + q[0], box.y + q[1]]);
  }
  await page.mouse.move(...at[0]);
  await page.mouse.down();
  for (let i = 1; i < at.length; i++) {
    for (let k = 1; k <= 4; k++) {
      await page.mouse.move(at[i - 1][0] + ((at[i][0] - at[i - 1][0]) * k) / 4, at[i - 1][1] + ((at[i][1] - at[i - 1][1]) * k) / 4);
      await page.waitForTimeout(30);
    }
  }
  await page.mouse.up();
  await page.getByTestId('mode-pose').click();
  await settle();
}

const linesOf = (p = page) => p.evaluate(() => window.__sweephand.hand.palmLines().map((l) => ({ uv: Array.from(l.uv), width: l.width, depth: l.depth })));

function assertNoProblems() {
  assert.deepEqual(problems, [], 'the page logged errors');
  assert.deepEqual(dialogs, [], 'the page opened dialogs');
}

// ---- tests --------------------------------------------------------------------

test('the sliders show every DOF in degrees and set its angle', { timeout: 30_000 }, async () => {
  const names = await page.evaluate(() => window.__sweephand.hand.dofNames());
  assert.equal(await page.getByTestId('sliders').locator('input[type=range]').count(), names.length);
  const [lo, hi] = await page.evaluate(() => window.__sweephand.hand.limits('index.pip.flex'));
  const input = page.getByTestId('slider-index.pip.flex');
  assert.ok(Math.abs(Number(await input.getAttribute('min')) - lo * DEG) < 1e-6);
  assert.ok(Math.abs(Number(await input.getAttribute('max')) - hi * DEG) < 1e-6);
  assert.equal(await sliderLabel('index.pip.flex'), '0°');
  await settle();
  await grab('before-slider');

  // A slider drag: several inputs in a row.
  for (const deg of [20, 40, 55]) await sliderInput('index.pip.flex', deg);
  await settle();
  assert.ok(Math.abs((await page.evaluate(() => window.__sweephand.hand.angle('index.pip.flex'))) - 55 / DEG) < 1e-6);
  assert.equal(await sliderLabel('index.pip.flex'), '55°');
  await grab('after-slider');
  assert.ok((await diff('before-slider', 'after-slider')) > 0.003, 'the bent PIP does not show');
  assert.equal(await page.evaluate(() => window.__sweephand.preset), null, 'a slider edit leaves no preset chosen');
  assert.equal(await page.getByTestId('presets').locator('button[aria-pressed=true]').count(), 0);
  assert.equal(await page.getByTestId('undo').isEnabled(), true);
  // Beyond the limit the range input stops at its max.
  await sliderInput('index.pip.flex', 500);
  await settle();
  assert.ok(Math.abs((await page.evaluate(() => window.__sweephand.hand.angle('index.pip.flex'))) - hi) < 1e-3);
  assert.equal(await sliderLabel('index.pip.flex'), `${Math.round(hi * DEG)}°`);
  // The run of inputs on one slider is one undo step.
  await page.getByTestId('undo').click();
  await settle();
  assert.ok(Math.abs(await page.evaluate(() => window.__sweephand.hand.angle('index.pip.flex'))) < 1e-6);
  assert.equal(await sliderLabel('index.pip.flex'), '0°');
  await page.getByTestId('redo').click();
  await settle();
  assert.ok(Math.abs((await page.evaluate(() => window.__sweephand.hand.angle('index.pip.flex'))) - hi) < 1e-3);
  // Another slider: a step of its own; the label shows degrees, rounded.
  await sliderInput('thumb.ip.flex', 22.5);
  await settle();
  assert.match(await sliderLabel('thumb.ip.flex'), /^2[23]°$/);
  assert.equal(await lastError(), null);
  assertNoProblems();
});

test('a link taken from the page restores the same pose and palm lines in a new page', { timeout: 60_000 }, async () => {
  const entries = await page.evaluate(() => history.length);
  // A pose edit and a sketched line.
  await sliderInput('middle.mcp.flex', 35);
  await settle();
  await sketch([[0.25, 0.3], [0.4, 0.45], [0.5, 0.65], [0.55, 0.8]]);
  const lines = await linesOf();
  assert.equal(lines.length, 4, 'three creases and the sketched line');
  await fragmentInStep();
  const state = await page.evaluate(() => window.__sweephand.hand.encodeState());
  const pose = await angles();
  // The fragment is replaced, not pushed: edits make no history entries.
  assert.equal(await page.evaluate(() => history.length), entries);

  // Copy link puts the same URL on the clipboard.
  await page.context().grantPermissions(['clipboard-read', 'clipboard-write'], { origin: session.server.url });
  await page.getByTestId('copy-link').click();
  await page.getByTestId('toast').filter({ hasText: 'Link copied' }).waitFor({ timeout: 5_000 });
  const link = await page.evaluate(() => navigator.clipboard.readText());
  assert.equal(link, await page.evaluate(() => location.href));
  assert.equal(new URL(link).hash, `#${state}`);

  const other = await openAnother(new URL(link).hash);
  try {
    const got = await other.p.evaluate(() => ({
      state: window.__sweephand.hand.encodeState(),
      lastError: window.__sweephand.lastError,
      side: window.__sweephand.hand.side,
    }));
    assert.equal(got.lastError, null);
    assert.equal(got.side, 'right');
    const pose2 = await angles(other.p);
    const worst = Math.max(...pose2.map((a, i) => Math.abs(a - pose[i])));
    assert.ok(worst <= STEP, `the pose came back within ${worst * DEG}°`);
    const lines2 = await linesOf(other.p);
    assert.equal(lines2.length, lines.length, 'the palm line count');
    for (let i = 0; i < lines.length; i++) {
      assert.equal(lines2[i].uv.length, lines[i].uv.length, `line ${i} has as many points`);
      const off = Math.max(...lines2[i].uv.map((x, k) => Math.abs(x - lines[i].uv[k])));
      assert.ok(off < 1e-3, `line ${i} came back ${off} off in (u, v)`);
    }
    assert.deepEqual(other.probs, []);
    assert.deepEqual(other.dialogs, []);
    // The same state: the new page's hand encodes to the link, and its
    // fragment stays the link.
    await other.p.waitForTimeout(400);
    assert.equal(got.state, state, 'the new page encodes another state string than the link it opened');
    assert.equal(await other.p.evaluate(() => location.hash), `#${state}`, 'the new page rewrote the link');
  } finally {
    await other.p.close();
  }
  assertNoProblems();
});

test('a link with &hand=left opens a left hand', { timeout: 60_000 }, async () => {
  const posed = await page.evaluate(() => {
    const h = window.__sweephand.hand.constructor.default({ side: 'left', resolution: 2000 });
    h.setPreset('point');
    return h.encodeState();
  });
  const other = await openAnother(`#${posed}&hand=left`);
  try {
    const got = await other.p.evaluate(() => ({
      side: window.__sweephand.hand.side,
      select: document.querySelector('[data-testid=side]').value,
      state: window.__sweephand.hand.encodeState(),
      lastError: window.__sweephand.lastError,
      status: document.querySelector('[data-testid=status]').textContent,
    }));
    assert.equal(got.lastError, null);
    assert.equal(got.side, 'left');
    assert.equal(got.select, 'left');
    assert.equal(got.state, posed);
    assert.match(got.status, /left hand/);
    const skin = await grab('left', other.p);
    assert.ok(skin > 0.03 && skin < 0.6, `the left hand shows (${skin})`);
    assert.equal(await other.p.evaluate(() => location.hash), `#${posed}&hand=left`);
    assert.deepEqual(other.probs, []);
    assert.deepEqual(other.dialogs, []);
  } finally {
    await other.p.close();
  }
  assertNoProblems();
});

for (const fragment of ['#not-a-state!!', '#<script>alert(1)</script>', '#AQJoKC1gBR5_9KVVVxwwBERVWAAwBERmZVVxwwBERaVVVmYwBETaag&x=<img src=x onerror=alert(1)>']) {
  test(`a broken fragment (${fragment.slice(0, 32)}) shows a message as text and the default hand`, { timeout: 60_000 }, async () => {
    const other = await openAnother(fragment);
    try {
      const got = await other.p.evaluate(() => {
        const e = document.querySelector('[data-testid=error]');
        return {
          lastError: window.__sweephand.lastError,
          text: e.textContent,
          hidden: e.hidden,
          children: e.children.length,
          injected: document.querySelector('#error script, #error img, body > script:not([type=module]), img[src=x]') !== null,
          state: window.__sweephand.hand.encodeState(),
          side: window.__sweephand.hand.side,
        };
      });
      assert.equal(got.hidden, false, 'the error is not shown');
      assert.match(got.text, /^This link's pose could not be read, so the default pose is shown\. \(.+\)$/);
      assert.equal(got.text, got.lastError);
      assert.equal(got.children, 0, 'the message has elements in it');
      assert.equal(got.injected, false, 'an element from the fragment got into the page');
      assert.ok(await other.p.getByTestId('error').isVisible());
      assert.equal(got.side, 'right');
      assert.equal(got.state, await defaultState(other.p), 'not the default pose and creases');
      const skin = await grab('shown', other.p);
      assert.ok(skin > 0.03 && skin < 0.6, `the default hand is drawn (${skin})`);
      // The fragment is replaced by the state shown.
      await other.p.waitForFunction((s) => location.hash === `#${s}`, got.state, { timeout: 5_000 });
      assert.deepEqual(other.dialogs, [], 'a dialog opened');
      assert.deepEqual(other.probs, []);
    } finally {
      await other.p.close();
    }
  });
}

test('a state typed into the address bar poses the hand, as one undo step', { timeout: 30_000 }, async () => {
  await settle();
  const before = await angles();
  const fist = await page.evaluate(() => {
    const h = window.__sweephand.hand.constructor.default({ resolution: 2000 });
    h.setPreset('fist');
    return { state: h.encodeState(), angles: h.dofNames().map((n) => h.angle(n)) };
  });
  await page.evaluate((s) => {
    location.hash = `#${s}`;
  }, fist.state);
  await page.waitForFunction(() => window.__sweephand.hand.angle('index.mcp.flex') > 1, null, { timeout: 5_000 });
  await settle();
  assert.equal(await lastError(), null);
  const worst = Math.max(...(await angles()).map((a, i) => Math.abs(a - fist.angles[i])));
  assert.ok(worst <= STEP, `the typed state's pose is off by ${worst * DEG}°`);
  assert.equal(await page.evaluate(() => window.__sweephand.hand.palmLines().length), 3, 'the fist state has the creases only');
  await page.getByTestId('undo').click();
  await settle();
  const back = Math.max(...(await angles()).map((a, i) => Math.abs(a - before[i])));
  assert.ok(back < 1e-6, `undo went back to ${back} rad off`);
  await fragmentInStep();
  assertNoProblems();
});

test('a broken fragment typed into the address bar keeps the hand and says so', { timeout: 30_000 }, async () => {
  await sliderInput('index.dip.flex', 30);
  await settle();
  const before = await page.evaluate(() => window.__sweephand.hand.encodeState());
  const isDefault = before === (await defaultState());
  assert.equal(isDefault, false, 'the hand is posed');
  await page.evaluate(() => {
    location.hash = '#garbage';
  });
  await page.waitForFunction(() => window.__sweephand.lastError !== null, null, { timeout: 5_000 });
  await settle();
  const msg = await lastError();
  assert.match(msg, /could not be read/);
  assert.equal(await page.getByTestId('error').evaluate((e) => e.children.length), 0);
  // main.js: "a bad one shows why and leaves the hand as it is".
  assert.equal(await page.evaluate(() => window.__sweephand.hand.encodeState()), before, 'the hand changed');
  await fragmentInStep();
  assert.doesNotMatch(msg, /default pose is shown/, `the message says the default pose is shown, but the posed hand stays: "${msg}"`);
});

test('the side select makes a left hand and back; the fragment says which', { timeout: 60_000 }, async () => {
  // Clear any message left by the previous test.
  await sliderInput('index.pip.flex', 10);
  await settle();
  assert.equal(await lastError(), null);
  await grab('right');
  await page.getByTestId('side').selectOption('left');
  await settle();
  assert.equal(await page.evaluate(() => window.__sweephand.hand.side), 'left');
  assert.match(await page.getByTestId('status').textContent(), /left hand \(default\)/);
  assert.equal(await page.evaluate(() => window.__sweephand.viewer.canUndo), false, 'a new hand starts a new history');
  await fragmentInStep();
  assert.match(await page.evaluate(() => location.hash), /&hand=left$/);
  const skin = await grab('left');
  assert.ok(skin > 0.03 && skin < 0.6, `the left hand shows (${skin})`);
  assert.ok((await diff('right', 'left')) > 0.02, 'the left hand looks like the right one');
  await page.getByTestId('side').selectOption('right');
  await settle();
  assert.equal(await page.evaluate(() => window.__sweephand.hand.side), 'right');
  await fragmentInStep();
  assert.doesNotMatch(await page.evaluate(() => location.hash), /hand=/);
  assert.equal(await lastError(), null);
  assertNoProblems();
});

test('the resolution select rebuilds the built-in hand, keeping its pose and lines', { timeout: 60_000 }, async () => {
  await sliderInput('ring.pip.flex', 70);
  await settle();
  await page.evaluate(() => window.__sweephand.hand.addPalmLine(new Float32Array([0.3, 0.3, 0.6, 0.6]), {}));
  await settle();
  const before = await page.evaluate(() => ({ n: window.__sweephand.hand.vertexCount, lines: window.__sweephand.hand.palmLines().length }));
  const pose = await angles();
  assert.equal(before.n, 7272);
  await page.getByTestId('resolution').selectOption('2000');
  await settle();
  const coarse = await page.evaluate(() => ({ n: window.__sweephand.hand.vertexCount, lines: window.__sweephand.hand.palmLines().length }));
  assert.ok(coarse.n < before.n / 2, `resolution 2000 gave ${coarse.n} vertices`);
  assert.equal(await page.getByTestId('vertex-count').textContent(), coarse.n.toLocaleString('en'));
  assert.equal(coarse.lines, before.lines, 'the palm lines carry over');
  const worst = Math.max(...(await angles()).map((a, i) => Math.abs(a - pose[i])));
  assert.ok(worst <= STEP, `the pose carried over within ${worst * DEG}°`);
  const skin = await grab('coarse');
  assert.ok(skin > 0.03 && skin < 0.6, `the coarse hand shows (${skin})`);
  await page.getByTestId('resolution').selectOption('7500');
  await settle();
  assert.equal(await page.evaluate(() => window.__sweephand.hand.vertexCount), 7272);
  assert.equal(await lastError(), null);
  assertNoProblems();
});

test('the WebXR hand loads through the file input; a broken file keeps it', { timeout: 90_000 }, async () => {
  assert.ok(existsSync(WEBXR_GLB), `${WEBXR_GLB} is missing (tests/fixtures/)`);
  await settle();
  await grab('built-in');
  await page.getByTestId('glb-input').setInputFiles(WEBXR_GLB);
  await page.waitForFunction(() => window.__sweephand.hand.vertexCount === 1360 || window.__sweephand.lastError !== null, null, { timeout: 20_000 });
  assert.equal(await lastError(), null);
  await settle();
  const s = await page.evaluate(() => ({ source: window.__sweephand.source, side: window.__sweephand.hand.side, lines: window.__sweephand.hand.palmLines().length, preset: window.__sweephand.preset }));
  assert.deepEqual(s, { source: 'webxr-generic-hand-right.glb', side: 'right', lines: 0, preset: 'rest' });
  assert.equal(await page.getByTestId('vertex-count').textContent(), '1,360');
  assert.match(await page.getByTestId('status').textContent(), /1,360 vertices · 2,314 triangles · right hand \(webxr-generic-hand-right\.glb\)/);
  assert.match(await page.getByTestId('toast').textContent(), /Loaded webxr-generic-hand-right\.glb: 1,360 vertices/);
  assert.equal(await page.getByTestId('error').isHidden(), true);
  assert.equal(await page.getByTestId('loading').isHidden(), true);
  const skin = await grab('webxr');
  assert.ok(skin > 0.03 && skin < 0.6, `the WebXR hand shows (${skin})`);
  assert.ok((await diff('built-in', 'webxr')) > 0.02, 'the picture did not change');

  // Its presets, for the README (without the toast and the handles).
  await page.getByTestId('toast').waitFor({ state: 'hidden', timeout: 5_000 });
  await page.getByTestId('overlay-handles').uncheck();
  await page.getByTestId('preset-flat').click();
  await settle();
  await grab('webxr-flat');
  await page.locator('#view').screenshot({ path: join(SHOTS, 'webxr-hand-flat.png') });
  await page.getByTestId('preset-fist').click();
  await settle();
  assert.ok((await page.evaluate(() => window.__sweephand.hand.angle('index.mcp.flex'))) > 1);
  await grab('webxr-fist');
  assert.ok((await diff('webxr-flat', 'webxr-fist')) > 0.02, 'flat and fist look alike');
  await page.locator('#view').screenshot({ path: join(SHOTS, 'webxr-hand-fist.png') });
  await page.getByTestId('overlay-handles').check();
  await settle();

  // Export: the posed hand as a .glb named after the file and the preset.
  const [download] = await Promise.all([page.waitForEvent('download', { timeout: 20_000 }), page.getByTestId('export').click()]);
  assert.equal(download.suggestedFilename(), 'webxr-generic-hand-right-fist.glb');
  const bytes = readFileSync(await download.path());
  assert.equal(bytes.subarray(0, 4).toString('latin1'), 'glTF');
  assert.ok(bytes.length > 20_000);

  // Random bytes, with markup in the name: the message is text, the hand stays.
  const state = await page.evaluate(() => window.__sweephand.hand.encodeState());
  const status = await page.getByTestId('status').textContent();
  await grab('before-broken');
  await page.getByTestId('glb-input').setInputFiles({
    name: 'noise<img src=x onerror=alert(1)>.glb',
    mimeType: 'model/gltf-binary',
    buffer: randomBytes(4096),
  });
  await page.waitForFunction(() => window.__sweephand.lastError !== null, null, { timeout: 10_000 });
  await settle();
  const err = page.getByTestId('error');
  assert.equal(await err.isVisible(), true);
  const text = await err.textContent();
  assert.match(text, /^noise<img src=x onerror=alert\(1\)>\.glb: .*glb/i);
  assert.equal(await err.evaluate((e) => e.children.length), 0, 'the message was put in as HTML');
  assert.equal(await page.evaluate(() => document.querySelector('img[src=x]')), null);
  assert.equal(await page.evaluate(() => window.__sweephand.hand.vertexCount), 1360, 'the previous hand went away');
  assert.equal(await page.evaluate(() => window.__sweephand.hand.encodeState()), state);
  assert.equal(await page.getByTestId('status').textContent(), status);
  assert.equal(await page.getByTestId('loading').isHidden(), true);
  await grab('after-broken');
  assert.equal(await diff('before-broken', 'after-broken'), 0, 'the picture changed');

  // A good file again clears the message.
  await page.getByTestId('glb-input').setInputFiles(WEBXR_GLB);
  await page.waitForFunction(() => window.__sweephand.lastError === null, null, { timeout: 10_000 });
  await page.getByTestId('error').waitFor({ state: 'hidden', timeout: 5_000 });
  assert.equal(await page.evaluate(() => window.__sweephand.hand.vertexCount), 1360);
  assertNoProblems();
});

test('an .obj dropped and an .stl picked load, the skeleton found from the mesh', { timeout: 90_000 }, async () => {
  await page.getByTestId('glb-input').setInputFiles(WEBXR_GLB);
  await page.waitForFunction(() => window.__sweephand.source === 'webxr-generic-hand-right.glb', null, { timeout: 20_000 });
  await settle();
  // The WebXR hand's mesh alone, as an OBJ file dropped on the view.
  const rig = await page.evaluate(async () => {
    const h = window.__sweephand.hand;
    const p = h.positions();
    const ix = h.indices();
    const lines = [];
    for (let i = 0; i < p.length; i += 3) lines.push(`v ${p[i]} ${p[i + 1]} ${p[i + 2]}`);
    for (let i = 0; i < ix.length; i += 3) lines.push(`f ${ix[i] + 1} ${ix[i + 1] + 1} ${ix[i + 2] + 1}`);
    const dt = new DataTransfer();
    dt.items.add(new File([lines.join('\n')], 'scan.obj', { type: 'model/obj' }));
    const joints = Array.from(h.jointPositions());
    document.getElementById('stage').dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
    return joints;
  });
  await page.waitForFunction(() => window.__sweephand.source === 'scan.obj' || window.__sweephand.lastError, null, { timeout: 20_000 });
  await settle();
  assert.equal(await lastError(), null);
  const fitted = await page.evaluate(() => ({
    n: window.__sweephand.hand.vertexCount,
    joints: Array.from(window.__sweephand.hand.jointPositions()),
    side: window.__sweephand.hand.side,
  }));
  assert.equal(fitted.n, 1360);
  assert.equal(fitted.side, 'right');
  let worst = 0;
  for (let j = 0; j < rig.length; j += 3) {
    worst = Math.max(worst, Math.hypot(fitted.joints[j] - rig[j], fitted.joints[j + 1] - rig[j + 1], fitted.joints[j + 2] - rig[j + 2]));
  }
  assert.ok(worst < 0.010, `a fitted joint is ${(worst * 1e3).toFixed(1)} mm from the rig's`);
  assert.match(await page.getByTestId('status').textContent(), /\(scan\.obj\)/);
  // The fitted skeleton, shown by the overlay, on a fist.
  await page.getByTestId('overlay-skeleton').check();
  await page.getByTestId('preset-fist').click();
  await settle();
  await page.locator('#view').screenshot({ path: join(SHOTS, 'fitted-obj-fist.png') });
  await page.getByTestId('overlay-skeleton').uncheck();
  // An ASCII STL of the same mesh through the file picker.
  const text = ['solid scan'];
  const mesh = await page.evaluate(() => {
    const h = window.__sweephand.hand;
    h.setPreset('rest');
    h.update();
    return { p: Array.from(h.positions()), ix: Array.from(h.indices()) };
  });
  for (let t = 0; t < mesh.ix.length; t += 3) {
    text.push('facet normal 0 0 0', 'outer loop');
    for (let c = 0; c < 3; c++) {
      const v = mesh.ix[t + c];
      text.push(`vertex ${mesh.p[3 * v]} ${mesh.p[3 * v + 1]} ${mesh.p[3 * v + 2]}`);
    }
    text.push('endloop', 'endfacet');
  }
  text.push('endsolid scan');
  await page.getByTestId('glb-input').setInputFiles({ name: 'scan.stl', mimeType: 'model/stl', buffer: Buffer.from(text.join('\n')) });
  await page.waitForFunction(() => window.__sweephand.source === 'scan.stl' || window.__sweephand.lastError, null, { timeout: 20_000 });
  assert.equal(await lastError(), null);
  assert.equal(await page.evaluate(() => window.__sweephand.hand.vertexCount), 1159, 'the STL shares its vertices by position');
  // A file of another kind says so, and the hand stays.
  await page.getByTestId('glb-input').setInputFiles({ name: 'notes.txt', mimeType: 'text/plain', buffer: Buffer.from('hello') });
  await page.waitForFunction(() => window.__sweephand.lastError, null, { timeout: 10_000 });
  assert.match(await lastError(), /\.txt files are not hands this page reads/);
  assert.equal(await page.evaluate(() => window.__sweephand.source), 'scan.stl');
});

test('a .glb dropped on the view loads', { timeout: 60_000 }, async () => {
  await page.getByTestId('preset-fist').click();
  await settle();
  assert.equal(await page.evaluate(() => window.__sweephand.viewer.canUndo), true);
  await page.evaluate(async () => {
    const bytes = await (await fetch('/fixtures/webxr-generic-hand-right.glb')).arrayBuffer();
    const dt = new DataTransfer();
    dt.items.add(new File([bytes], 'dropped.glb', { type: 'model/gltf-binary' }));
    const stage = document.getElementById('stage');
    stage.dispatchEvent(new DragEvent('dragover', { dataTransfer: dt, bubbles: true, cancelable: true }));
    if (document.getElementById('drop-hint').hidden) throw new Error('no drop hint while a file is dragged over');
    stage.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
  });
  await page.waitForFunction(() => window.__sweephand.source === 'dropped.glb' || window.__sweephand.lastError, null, { timeout: 20_000 });
  await settle();
  assert.equal(await lastError(), null);
  assert.equal(await page.evaluate(() => document.getElementById('drop-hint').hidden), true);
  const s = await page.evaluate(() => ({
    n: window.__sweephand.hand.vertexCount,
    flex: window.__sweephand.hand.angle('index.mcp.flex'),
    canUndo: window.__sweephand.viewer.canUndo,
    preset: window.__sweephand.preset,
  }));
  assert.equal(s.n, 1360);
  assert.ok(s.flex < 0.5, 'the dropped hand starts at rest');
  assert.equal(s.canUndo, false, 'a new hand starts a new history');
  assert.equal(s.preset, 'rest');
  assert.match(await page.getByTestId('status').textContent(), /\(dropped\.glb\)/);
  assertNoProblems();
});
