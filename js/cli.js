#!/usr/bin/env node
// The `sweephand` command: pose a hand and write it as .glb, for batch work
// such as making posed hands for a data set. `sweephand --help` for usage.

import { readFileSync, writeFileSync } from 'node:fs';
import init, { Hand } from './node.js';

/** A hand from a file, by its extension: .obj and .stl are fitted, anything else is read as .glb. */
function readHand(path) {
  const bytes = readFileSync(path);
  if (/\.obj$/i.test(path)) return Hand.fromObj(bytes.toString('utf8'));
  if (/\.stl$/i.test(path)) return Hand.fromStl(bytes);
  return Hand.fromGlb(bytes);
}

const USAGE = `Usage: sweephand [options] --out FILE.glb

Poses a hand and writes it as a glTF 2.0 binary.

The hand (default: the built-in hand, right side, 7,500 vertices):
  --hand FILE            a hand mesh to pose instead: a rigged .glb keeps its
                         rig; an unskinned .glb, an .obj or an .stl gets its
                         skeleton found from the mesh
  --side left|right      side of the built-in hand
  --resolution N         vertex count of the built-in hand (1000 to 200000)

The pose (applied in this order; default: the hand's rest pose):
  --preset NAME          a preset: rest, flat, relaxed, fist, victory, point,
                         ok, pinch, thumbs-up
  --state STRING         a state string from hand.encodeState() (or the page's
                         URL fragment): pose and palm lines
  --pose FILE.json       angles by DOF name, e.g. {"index.mcp.flex": 1.2}
                         in radians, or {"degrees": {"index.mcp.flex": 70}}

Output:
  -o, --out FILE.glb     where to write (required)
  --skinned              also write the skeleton and skin weights
                         (--skinned=false: not, the default)
  -h, --help             this text
  --version              the package's version

Exit status: 0 done, 2 bad arguments, 1 anything else (e.g. a broken .glb).`;

class UsageError extends Error {}

function parse(argv) {
  const o = { skinned: false };
  const takes = new Set(['--hand', '--side', '--resolution', '--preset', '--state', '--pose', '--out', '-o']);
  // --name=value is --name value (a flag's --skinned=false is read below).
  argv = argv.flatMap((a) => (/^--[a-z]+=/.test(a) && !a.startsWith('--skinned=') ? [a.slice(0, a.indexOf('=')), a.slice(a.indexOf('=') + 1)] : [a]));
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    if (a === '-h' || a === '--help') return { help: true };
    if (a === '--version') return { version: true };
    if (takes.has(a) && o[a === '-o' ? 'out' : a.slice(2)] !== undefined) {
      throw new UsageError(`${a} is given twice`);
    }
    if (a === '--skinned') { o.skinned = true; continue; }
    if (a.startsWith('--skinned=')) {
      const v = a.slice('--skinned='.length).toLowerCase();
      if (!['true', 'false', 'yes', 'no', '1', '0'].includes(v)) {
        throw new UsageError(`--skinned takes true or false, not ${JSON.stringify(a.slice('--skinned='.length))}`);
      }
      o.skinned = ['true', 'yes', '1'].includes(v);
      continue;
    }
    if (!takes.has(a)) throw new UsageError(`unknown argument ${JSON.stringify(a)}`);
    const v = argv[++i];
    if (v === undefined || v.startsWith('--')) throw new UsageError(`${a} needs a value`);
    o[a === '-o' ? 'out' : a.slice(2)] = v;
  }
  if (!o.out) throw new UsageError('--out FILE.glb is required');
  if (o.side !== undefined && !['left', 'right'].includes(o.side)) {
    throw new UsageError(`--side must be left or right, not ${JSON.stringify(o.side)}`);
  }
  if (o.resolution !== undefined && !/^\d+$/.test(o.resolution)) {
    throw new UsageError(`--resolution must be a whole number, not ${JSON.stringify(o.resolution)}`);
  }
  if (o.hand !== undefined && (o.side !== undefined || o.resolution !== undefined)) {
    throw new UsageError('--side and --resolution are for the built-in hand, not with --hand');
  }
  return o;
}

function readPose(file) {
  let json;
  try {
    json = JSON.parse(readFileSync(file, 'utf8'));
  } catch (e) {
    throw new UsageError(`--pose ${file}: ${e.code === 'ENOENT' ? 'no such file' : e.message}`);
  }
  if (json === null || typeof json !== 'object' || Array.isArray(json)) {
    throw new UsageError(`--pose ${file}: expected an object of DOF names to angles`);
  }
  const degrees = json.degrees !== undefined;
  const table = degrees ? json.degrees : json;
  for (const [k, v] of Object.entries(table)) {
    if (typeof v !== 'number' || !Number.isFinite(v)) {
      throw new UsageError(`--pose ${file}: ${k} must be a finite number`);
    }
  }
  return Object.entries(table).map(([k, v]) => [k, degrees ? (v * Math.PI) / 180 : v]);
}

async function main(argv) {
  let o;
  try {
    o = parse(argv);
  } catch (e) {
    if (!(e instanceof UsageError)) throw e;
    console.error(`sweephand: ${e.message}\n\n${USAGE}`);
    return 2;
  }
  if (o.help) {
    console.log(USAGE);
    return 0;
  }
  if (o.version) {
    const pkg = JSON.parse(readFileSync(new URL('./package.json', import.meta.url), 'utf8'));
    console.log(pkg.version);
    return 0;
  }
  const angles = o.pose !== undefined ? (() => {
    try { return readPose(o.pose); } catch (e) { console.error(`sweephand: ${e.message}`); return null; }
  })() : [];
  if (angles === null) return 2;
  await init();
  let hand;
  try {
    hand = o.hand !== undefined
      ? readHand(o.hand)
      : Hand.default({ side: o.side ?? 'right', resolution: o.resolution ? Number(o.resolution) : 7500 });
  } catch (e) {
    console.error(`sweephand: ${o.hand ?? 'the built-in hand'}: ${e.message}`);
    return e.code === 'ENOENT' || /resolution/.test(e.message) ? 2 : 1;
  }
  try {
    if (o.preset !== undefined) hand.setPreset(o.preset);
    if (o.state !== undefined) hand.decodeState(o.state);
    for (const [name, value] of angles) hand.setAngle(name, value);
  } catch (e) {
    console.error(`sweephand: ${e.message}`);
    return 2;
  }
  hand.update();
  writeFileSync(o.out, hand.toGlb({ skinned: o.skinned }));
  console.log(`sweephand: wrote ${o.out} (${hand.vertexCount} vertices${o.skinned ? ', skinned' : ''})`);
  hand.free();
  return 0;
}

main(process.argv.slice(2)).then(
  (code) => { process.exitCode = code; },
  (e) => { console.error(`sweephand: ${e.message}`); process.exitCode = 1; },
);
