// glTF export: the Khronos validator reports nothing, three.js's GLTFLoader
// loads it in Node, and sweephand itself reads a skinned export back.
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { before, test } from 'node:test';
import validator from 'gltf-validator';
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { loadPackage, WEBXR } from './setup.mjs';

let Hand;
before(async () => {
  ({ Hand } = await loadPackage());
});

function hands() {
  return [
    ['default', Hand.default({ resolution: 3000 })],
    ['webxr', Hand.fromGlb(readFileSync(WEBXR))],
  ];
}

test('the Khronos glTF-Validator reports 0 errors and 0 warnings, skinned or not', async () => {
  for (const [name, hand] of hands()) {
    hand.setPreset('fist');
    hand.update();
    for (const skinned of [false, true]) {
      const glb = hand.toGlb({ skinned });
      assert.ok(glb instanceof Uint8Array);
      const report = await validator.validateBytes(glb);
      const shown = report.issues.messages.filter((m) => m.severity <= 1).slice(0, 5);
      assert.equal(report.issues.numErrors, 0, `${name} skinned=${skinned}: ${JSON.stringify(shown)}`);
      assert.equal(report.issues.numWarnings, 0, `${name} skinned=${skinned}: ${JSON.stringify(shown)}`);
      assert.equal(report.info.totalVertexCount, hand.vertexCount);
    }
    hand.free();
  }
});

function load(glb) {
  const buf = glb.buffer.slice(glb.byteOffset, glb.byteOffset + glb.byteLength);
  return new Promise((resolve, reject) => new GLTFLoader().parse(buf, '', resolve, reject));
}

test("three.js's GLTFLoader loads the posed hand and its skeleton in Node", async () => {
  for (const [name, hand] of hands()) {
    hand.setPreset('victory');
    hand.update();
    const positions = hand.positions().slice();
    const plain = await load(hand.toGlb());
    let mesh;
    plain.scene.traverse((o) => { if (o.isMesh) mesh = o; });
    assert.ok(mesh, `${name}: no mesh`);
    const p = mesh.geometry.getAttribute('position');
    assert.equal(p.count, hand.vertexCount);
    assert.ok(p.array.every((x, i) => Math.abs(x - positions[i]) < 1e-6), `${name}: positions differ`);
    assert.equal(mesh.geometry.index.count, 3 * hand.triangleCount);

    const skinned = await load(hand.toGlb({ skinned: true }));
    let sm;
    skinned.scene.traverse((o) => { if (o.isSkinnedMesh) sm = o; });
    assert.ok(sm, `${name}: no skinned mesh`);
    assert.equal(sm.skeleton.bones.length, 25);
    assert.ok(sm.skeleton.bones.some((b) => b.name === 'index-finger-tip'));
    // In its bind pose, skinning gives the exported positions back.
    skinned.scene.updateMatrixWorld(true);
    const v = new THREE.Vector3();
    let worst = 0;
    for (let i = 0; i < sm.geometry.getAttribute('position').count; i += 7) {
      v.fromBufferAttribute(sm.geometry.getAttribute('position'), i);
      sm.applyBoneTransform(i, v);
      worst = Math.max(worst, Math.hypot(v.x - positions[3 * i], v.y - positions[3 * i + 1], v.z - positions[3 * i + 2]));
    }
    assert.ok(worst < 1e-4, `${name}: bind pose moves a vertex by ${worst} m`);
    // Bending a bone in three.js moves its skin.
    const bone = sm.skeleton.bones.find((b) => b.name === 'index-finger-phalanx-proximal');
    bone.rotateX(0.5);
    skinned.scene.updateMatrixWorld(true);
    let moved = 0;
    for (let i = 0; i < sm.geometry.getAttribute('position').count; i++) {
      v.fromBufferAttribute(sm.geometry.getAttribute('position'), i);
      sm.applyBoneTransform(i, v);
      if (Math.hypot(v.x - positions[3 * i], v.y - positions[3 * i + 1], v.z - positions[3 * i + 2]) > 1e-3) moved++;
    }
    assert.ok(moved > 20, `${name}: bending the index moved ${moved} vertices`);
    hand.free();
  }
});

test('a skinned export reads back into sweephand, and keeps the input UVs', async () => {
  const hand = Hand.fromGlb(readFileSync(WEBXR));
  hand.setPreset('relaxed');
  hand.update();
  const glb = hand.toGlb({ skinned: true });
  const again = Hand.fromGlb(glb);
  assert.equal(again.vertexCount, hand.vertexCount);
  assert.equal(again.side, hand.side);
  const gltf = await load(glb);
  let mesh;
  gltf.scene.traverse((o) => { if (o.isMesh) mesh = o; });
  assert.ok(mesh.geometry.getAttribute('uv'), 'UVs were dropped');
  assert.throws(() => hand.toGlb({ skinned: 'yes' }), /skinned must be true or false/);
  hand.free();
  again.free();
});

test("hand.material is the file's material, or the built-in skin, and the export carries it", async () => {
  const webxr = Hand.fromGlb(readFileSync(WEBXR));
  assert.deepEqual(webxr.material, { name: 'lambert2', baseColor: [0.5, 0.5, 0.5, 1], metallic: 0, roughness: Math.fround(0.5527864098548889), doubleSided: false });
  const own = Hand.default({ resolution: 1000 });
  assert.equal(own.material.name, 'sweephand skin');
  for (const hand of [webxr, own]) {
    const gltf = await load(hand.toGlb({ skinned: true }));
    let mesh;
    gltf.scene.traverse((o) => { if (o.isMesh) mesh = o; });
    assert.equal(mesh.material.name, hand.material.name);
    assert.ok(Math.abs(mesh.material.roughness - hand.material.roughness) < 1e-6);
    hand.free();
  }
});
