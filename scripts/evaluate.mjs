#!/usr/bin/env node
// The quality report: runs the metrics (`cargo run --release --example
// evaluate`, src/quality), renders every preset with every method in the
// demo page (headless Chromium), and writes docs/quality.md with the
// renders under docs/quality/.
//
//   npm run evaluate              (needs pkg/ built: npm run build)
//   node scripts/evaluate.mjs --no-renders   the tables only

import { spawnSync } from 'node:child_process';
import { existsSync, mkdirSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { startServer } from './serve.mjs';

const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..');
const DOCS = join(ROOT, 'docs');
const SHOTS = join(DOCS, 'quality');
const METHOD_NAMES = { sweep: 'sweeps (paper)', lbs: 'LBS', dqs: 'DQS' };
const HAND_NAMES = { default: 'default hand', webxr: 'WebXR generic hand' };
const TARGET = { segLo: 0.97, segHi: 1.03, handLo: 0.98, handHi: 1.02, crushMm: 1, pairs: 0, twist: 0.95, sinkMm: 0.5, contactMm: 0.5 };

function metrics() {
  console.log('[evaluate] cargo run --release --example evaluate');
  const r = spawnSync('cargo', ['run', '--release', '--quiet', '--example', 'evaluate'], {
    cwd: ROOT,
    encoding: 'utf8',
    maxBuffer: 64 << 20,
    stdio: ['ignore', 'pipe', 'inherit'],
  });
  if (r.status !== 0) throw new Error(`the evaluate example failed (exit ${r.status})`);
  return JSON.parse(r.stdout);
}

// How far the skin moves for a 0.002 rad nudge of one angle, at random
// poses (examples/continuity.rs): its text, as printed.
function continuity() {
  console.log('[evaluate] cargo run --release --example continuity -- 1000');
  const r = spawnSync('cargo', ['run', '--release', '--quiet', '--example', 'continuity', '--', '1000'], {
    cwd: ROOT,
    encoding: 'utf8',
    stdio: ['ignore', 'pipe', 'inherit'],
  });
  if (r.status !== 0) throw new Error(`the continuity example failed (exit ${r.status})`);
  return r.stdout.trimEnd();
}

// Close-ups where skin meets skin: the pose, the joints the view centres on
// (WebXR names), and the view (yaw, pitch, zoom; see Viewer.setView).
const CLOSE_UPS = [
  { name: 'fist-tips', title: 'fist: the pressed fingertips', pose: 'fist', joints: ['index-finger-tip', 'middle-finger-tip'], view: [0.5, -0.6, 0.4] },
  { name: 'pinch-pads', title: 'pinch: the pads', pose: 'pinch', joints: ['thumb-tip', 'index-finger-tip'], view: [1.4, 0.1, 0.3] },
  { name: 'pinch-web', title: 'pinch: the thumb web', pose: 'pinch', joints: ['thumb-phalanx-proximal', 'index-finger-metacarpal'], view: [0.3, 0.2, 0.45] },
  { name: 'grasp-tips', title: 'grasp: thumb and index on the ball', pose: 'grasp', joints: ['thumb-tip', 'index-finger-tip'], view: [1.2, 0.2, 0.45] },
];

async function renders(data) {
  const { chromium } = await import('playwright-core');
  const { CHROMIUM, CHROMIUM_ARGS, settle: settled } = await import('../tests/browser/harness.mjs');
  mkdirSync(SHOTS, { recursive: true });
  const server = await startServer({ port: 0 });
  const browser = await chromium.launch({ executablePath: CHROMIUM, headless: true, args: CHROMIUM_ARGS });
  const files = {};
  try {
    const page = await browser.newPage({ viewport: { width: 1000, height: 640 }, deviceScaleFactor: 1 });
    const problems = [];
    page.on('pageerror', (e) => problems.push(e.message));
    await page.goto(server.url);
    await page.waitForFunction(() => window.__sweephand?.ready, null, { timeout: 60_000 });
    await page.evaluate(() => window.__sweephand.setOverlay('handles', false));
    // Hide the panels: the canvas alone, the hand large in it.
    await page.addStyleTag({ content: 'header, .tools, .panel, footer { display: none !important; }' });
    for (const hand of data.hands) {
      if (hand.name === 'webxr') {
        await page.evaluate(async () => {
          const s = window.__sweephand;
          const bytes = new Uint8Array(await (await fetch('/fixtures/webxr-generic-hand-right.glb')).arrayBuffer());
          s.setHand(s.hand.constructor.fromGlb(bytes), 'webxr-generic-hand-right.glb');
        });
      }
      // One render: the pose (the grasp is the page's ball, held) with
      // method `m`, seen from `view`, centred on `joints` once the pose has
      // settled (none: the framed centre); `width`, the share of the view
      // kept around its middle, where the hand is.
      const shoot = async (key, { pose, m, view, joints = [], width }) => {
        await page.evaluate(
          ([pose, m, view]) => {
            const s = window.__sweephand;
            s.setMethod(m);
            s.viewer.setBall(false);
            if (pose === 'grasp') {
              s.viewer.setPreset('flat', 0);
              s.viewer.setBall(true);
            } else {
              s.viewer.setPreset(pose, 0);
            }
            s.viewer.setView(...view);
          },
          [pose, m, view],
        );
        await settled(page);
        const before = await page.evaluate(() => window.__sweephand.frames);
        await page.evaluate((joints) => window.__sweephand.viewer.focus(joints), joints);
        await page.waitForFunction((n) => window.__sweephand.frames > n, before, { timeout: 20_000 });
        const file = `${key.replaceAll('/', '-')}.png`;
        const box = await page.locator('#view').boundingBox();
        const clip = { x: box.x + box.width * (0.5 - width / 2), y: box.y, width: box.width * width, height: box.height };
        await page.screenshot({ path: join(SHOTS, file), clip });
        files[key] = `quality/${file}`;
      };
      const methods = hand.methods.map((x) => x.method);
      for (const pose of hand.methods[0].poses.map((p) => p.pose)) {
        for (const m of methods) {
          await shoot(`${hand.name}/${pose}/${m}`, { pose, m, view: [0.45, 0.3, 0.9], width: 0.46 });
        }
      }
      for (const c of CLOSE_UPS) {
        for (const m of methods) {
          await shoot(`${hand.name}/${c.name}/${m}`, { pose: c.pose, m, view: c.view, joints: c.joints, width: 0.5 });
        }
      }
      await page.evaluate(() => {
        window.__sweephand.viewer.setBall(false);
        window.__sweephand.viewer.focus([]);
      });
    }
    if (problems.length) throw new Error(`the page reported errors: ${problems.join('; ')}`);
  } finally {
    await browser.close();
    await server.close();
  }
  return files;
}

const f2 = (x) => x.toFixed(2);
const f3 = (x) => x.toFixed(3);

// The contact gap where surfaces are meant to touch: the pads at pinch and
// ok, each digit and the ball at the grasp.
function contact(p) {
  if (p.objectGapsMm?.length) return p.objectGapsMm.map(f2).join(' / ');
  if (p.pose === 'pinch' || p.pose === 'ok') return f2(p.padGapMm);
  return '–';
}

function segStats(hand, pose) {
  const segs = pose.volume.slice(0, hand.regions.indexOf('palm'));
  let lo = Infinity, hi = -Infinity, loName = '', hiName = '';
  segs.forEach((v, i) => {
    if (v < lo) [lo, loName] = [v, hand.regions[i]];
    if (v > hi) [hi, hiName] = [v, hand.regions[i]];
  });
  return { lo, hi, loName, hiName, palm: pose.volume[hand.regions.indexOf('palm')], whole: pose.volume[hand.regions.indexOf('hand')] };
}

function report(data, files, nudges) {
  const out = [];
  const push = (...l) => out.push(...l);
  push(
    '# Deformation quality: sweeps against LBS and DQS',
    '',
    'Written by `npm run evaluate` (`scripts/evaluate.mjs`: the metrics are',
    '`cargo run --release --example evaluate`, code in `src/quality/`; the',
    'renders are the demo page in headless Chromium). Same meshes, skeleton and',
    'poses for every method. *sweeps* is the paper\'s method as the crate runs',
    'it by default: control sweeps, palm-control surface, folding at joints,',
    'the collision response, the flesh\'s volume given back',
    '(`src/hand/stages/flesh.rs`) and crumpled skin smoothed out',
    '(`src/hand/stages/relax.rs`). *LBS* and *DQS* are linear blend and dual',
    'quaternion skinning driven by the same skeleton: the WebXR hand with its',
    'file\'s skin weights, the default hand with smooth weights derived from the',
    'sweep binding (`src/hand/skinning.rs`). The baselines have no palm surface,',
    'folding or collision response.',
    '',
    '## Metrics',
    '',
    '- **Segment volume**: posed / rest volume of each finger segment (P1 MCP→PIP,',
    '  P2 PIP→DIP, P3 DIP→tip; thumb P1 MCP→IP, P2 IP→tip), a closed region:',
    '  the skin triangles bound to that stretch of the sweep, each boundary loop',
    '  closed by a fan to its centroid, volume by the divergence theorem. The',
    '  smallest and largest over the 14 segments, and which.',
    '- **Palm**, **hand**: the same for the palm and back (wrist to knuckles) and',
    '  for the whole skin.',
    '- **Crush**: how much thinner (mm) the flesh between a metacarpal and the',
    '  palmar skin just short of its MCP gets than at rest (thinnest of four).',
    '- **Pairs**: pairs of skin triangles that intersect (exact test).',
    '- **Sink**: how deep (mm) the skin lies inside a held object (grasp only).',
    '- **Contact**: whether touching skin meets (`src/quality/contact.rs`), in mm,',
    '  signed (negative: one skin inside the other). At pinch and ok, the gap',
    '  between the thumb\'s and the index\'s distal pads; at the grasp, each',
    '  digit\'s gap to the ball, thumb first. Target: within ±0.5 mm where the',
    '  surfaces are meant to touch.',
    '- **Stretch**: largest edge length ratio posed / rest (99th percentile in',
    '  brackets); **shrink**: the smallest.',
    '- **Twist**: a phalanx turned about its own axis, 0° to 180°: the smallest',
    '  cross-section radius around the joint relative to rest (LBS\'s candy',
    '  wrapper). *thumb*: the thumb\'s proximal phalanx at its MCP; *index',
    '  (wrist-like)*: the index finger\'s proximal phalanx at its MCP, a limb',
    '  twisted at its root as a forearm is at the wrist (the hands have no',
    '  forearm).',
    '',
  );
  // Headline: the fist, and the worst over presets.
  push('## Headline', '', 'Worst over the poses (flat, relaxed, fist, victory, point, ok, pinch, thumbs-up, grasp); twist at 180°.', '');
  push('| hand | method | segment volume | palm | hand | crush (mm) | sink (mm) | digits on the ball | pinch pads (mm) | pairs (fist) | pairs (max) | twist thumb | twist index |', '| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |');
  for (const hand of data.hands) {
    for (const m of hand.methods) {
      let lo = Infinity, hi = -Infinity, palmLo = Infinity, wholeLo = Infinity, wholeHi = -Infinity, crush = 0, pairs = 0, sink = 0;
      for (const p of m.poses) {
        const s = segStats(hand, p);
        lo = Math.min(lo, s.lo);
        hi = Math.max(hi, s.hi);
        palmLo = Math.min(palmLo, s.palm);
        wholeLo = Math.min(wholeLo, s.whole);
        wholeHi = Math.max(wholeHi, s.whole);
        sink = Math.max(sink, p.sinkMm);
        crush = Math.max(crush, p.crushMm);
        pairs = Math.max(pairs, p.pairs);
      }
      const fist = m.poses.find((p) => p.pose === 'fist');
      const grasp = m.poses.find((p) => p.pose === 'grasp');
      const onBall = grasp ? `${grasp.objectGapsMm.filter((g) => Math.abs(g) <= TARGET.contactMm).length} of 5` : '–';
      const pinch = m.poses.find((p) => p.pose === 'pinch');
      const tw = m.twist.map((t) => t.radius[t.radius.length - 1]);
      push(`| ${HAND_NAMES[hand.name]} | ${METHOD_NAMES[m.method]} | ${f2(lo)}–${f2(hi)} | ${f2(palmLo)} | ${f2(wholeLo)}–${f2(wholeHi)} | ${f2(crush)} | ${f2(sink)} | ${onBall} | ${pinch ? f2(pinch.padGapMm) : '–'} | ${fist?.pairs ?? '–'} | ${pairs} | ${f2(tw[0])} | ${f2(tw[1])} |`);
    }
  }
  push(
    '',
    `Targets for *sweeps*: every segment within [${TARGET.segLo}, ${TARGET.segHi}], the whole hand within [${TARGET.handLo}, ${TARGET.handHi}], ${TARGET.pairs} intersecting pairs, crush under ${TARGET.crushMm} mm, skin at most ${TARGET.sinkMm} mm inside a held object, touching surfaces within ±${TARGET.contactMm} mm (*digits on the ball*: how many meet it that closely; *pinch pads*: the thumb–index gap), twist radius ≥ ${TARGET.twist}.`,
    '',
  );
  push(
    '## Continuity',
    '',
    'The largest vertex move for a 0.002 rad nudge of one angle, over 1,000 random poses within the limits',
    '(every DOF at 0.05–0.95 of its range; *thumb in palm*: the thumb\'s CMC and MCP flexion at 0.7–0.95, a nudge of',
    'one of its four DOFs), every feature on and with folding, the response, the flesh and the smoothing off; and, for the',
    'worst nudge, what each stage makes of it. Target: no vertex moves more than 0.5 mm.',
    '`cargo run --release --example continuity`.',
    '',
    '```',
    nudges,
    '```',
    '',
  );
  for (const hand of data.hands) {
    push(`## ${HAND_NAMES[hand.name]} (${hand.vertices.toLocaleString('en')} vertices)`, '');
    push(`Rest flesh under the MCPs: ${hand.palmFleshMm} mm. LBS/DQS weights: ${hand.weightsFromFile ? "the file's own" : 'derived from the sweep binding'}.`, '');
    push('| pose | method | segments (min – max) | palm | hand | crush (mm) | sink (mm) | contact (mm) | pairs | stretch | shrink |', '| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |');
    const poses = hand.methods[0].poses.map((p) => p.pose);
    for (const pose of poses) {
      for (const m of hand.methods) {
        const p = m.poses.find((x) => x.pose === pose);
        const s = segStats(hand, p);
        push(`| ${pose} | ${METHOD_NAMES[m.method]} | ${f3(s.lo)} (${s.loName}) – ${f3(s.hi)} (${s.hiName}) | ${f3(s.palm)} | ${f3(s.whole)} | ${f2(p.crushMm)} | ${f2(p.sinkMm)} | ${contact(p)} | ${p.pairs} | ${f2(p.stretch)} (${f2(p.stretchP99)}) | ${f2(p.shrink)} |`);
      }
    }
    push('', '### Stage by stage (sweeps)', '', 'Each row adds one stage of the pipeline to the one above: what it gains or loses.', '');
    push('| pose | stages | segments (min – max) | palm | hand | pairs | sink (mm) |', '| --- | --- | --- | --- | --- | --- | --- |');
    for (const pose of poses) {
      for (const st of hand.stages) {
        const p = st.poses.find((x) => x.pose === pose);
        const s = segStats(hand, p);
        push(`| ${pose} | ${st.stage} | ${f3(s.lo)} (${s.loName}) – ${f3(s.hi)} (${s.hiName}) | ${f3(s.palm)} | ${f3(s.whole)} | ${p.pairs} | ${f2(p.sinkMm)} |`);
      }
    }
    push('', '### Twist', '');
    const degrees = hand.methods[0].twist[0].degrees;
    push(`| test | method | ${degrees.filter((d) => d % 30 === 0).map((d) => `${d}°`).join(' | ')} | min |`);
    push(`| --- | --- | ${degrees.filter((d) => d % 30 === 0).map(() => '---').join(' | ')} | --- |`);
    for (let t = 0; t < hand.methods[0].twist.length; t++) {
      for (const m of hand.methods) {
        const tw = m.twist[t];
        const cells = tw.degrees.map((d, i) => [d, tw.radius[i]]).filter(([d]) => d % 30 === 0).map(([, r]) => f2(r));
        push(`| ${tw.test} | ${METHOD_NAMES[m.method]} | ${cells.join(' | ')} | ${f2(Math.min(...tw.radius))} |`);
      }
    }
    push('');
    if (files) {
      push('### Renders', '', `| pose | ${hand.methods.map((m) => METHOD_NAMES[m.method]).join(' | ')} |`, `| --- | ${hand.methods.map(() => '---').join(' | ')} |`);
      for (const pose of poses) {
        const cell = (m) => {
          const p = m.poses.find((x) => x.pose === pose);
          const s = segStats(hand, p);
          return `![${pose}, ${m.method}](${files[`${hand.name}/${pose}/${m.method}`]})<br>segments ${f2(s.lo)}–${f2(s.hi)} · ${p.pairs} pairs · crush ${f2(p.crushMm)} mm`;
        };
        push(`| ${pose} | ${hand.methods.map(cell).join(' | ')} |`);
      }
      push('', '### Close-ups', '', `| where | ${hand.methods.map((m) => METHOD_NAMES[m.method]).join(' | ')} |`, `| --- | ${hand.methods.map(() => '---').join(' | ')} |`);
      for (const c of CLOSE_UPS) {
        const cell = (m) => `![${c.name}, ${m.method}](${files[`${hand.name}/${c.name}/${m.method}`]})`;
        push(`| ${c.title} | ${hand.methods.map(cell).join(' | ')} |`);
      }
      push('');
    }
  }
  return out.join('\n');
}

const data = metrics();
const nudges = continuity();
const files = process.argv.includes('--no-renders') ? null : await renders(data);
if (!existsSync(DOCS)) mkdirSync(DOCS, { recursive: true });
writeFileSync(join(DOCS, 'quality.md'), report(data, files, nudges) + '\n');
writeFileSync(join(DOCS, 'quality.json'), JSON.stringify(data, null, 1) + '\n');
console.log(`[evaluate] wrote docs/quality.md${files ? ` and ${Object.keys(files).length} renders in docs/quality/` : ''}`);

