// Just enough 4×4 matrix math for an orbit camera. Column-major Float32Arrays,
// as WebGL expects.

export function perspective(fovY, aspect, near, far) {
  const f = 1 / Math.tan(fovY / 2);
  const nf = 1 / (near - far);
  return new Float32Array([
    f / aspect, 0, 0, 0,
    0, f, 0, 0,
    0, 0, (far + near) * nf, -1,
    0, 0, 2 * far * near * nf, 0,
  ]);
}

export function lookAt(eye, target, up) {
  let zx = eye[0] - target[0], zy = eye[1] - target[1], zz = eye[2] - target[2];
  let l = Math.hypot(zx, zy, zz) || 1;
  zx /= l; zy /= l; zz /= l;
  let xx = up[1] * zz - up[2] * zy, xy = up[2] * zx - up[0] * zz, xz = up[0] * zy - up[1] * zx;
  l = Math.hypot(xx, xy, xz) || 1;
  xx /= l; xy /= l; xz /= l;
  const yx = zy * xz - zz * xy, yy = zz * xx - zx * xz, yz = zx * xy - zy * xx;
  return new Float32Array([
    xx, yx, zx, 0,
    xy, yy, zy, 0,
    xz, yz, zz, 0,
    -(xx * eye[0] + xy * eye[1] + xz * eye[2]),
    -(yx * eye[0] + yy * eye[1] + yz * eye[2]),
    -(zx * eye[0] + zy * eye[1] + zz * eye[2]),
    1,
  ]);
}

export function multiply(a, b) {
  const out = new Float32Array(16);
  for (let c = 0; c < 4; c++) {
    for (let r = 0; r < 4; r++) {
      out[c * 4 + r] =
        a[r] * b[c * 4] + a[4 + r] * b[c * 4 + 1] + a[8 + r] * b[c * 4 + 2] + a[12 + r] * b[c * 4 + 3];
    }
  }
  return out;
}

/** Projects points onto the plane y = h along the direction `dir` (towards the light). */
export function planarShadow(dir, h) {
  const [lx, ly, lz] = dir;
  // p' = p - dir * (p.y - h) / ly
  return new Float32Array([
    1, 0, 0, 0,
    -lx / ly, 0, -lz / ly, 0,
    0, 0, 1, 0,
    (lx / ly) * h, h, (lz / ly) * h, 1,
  ]);
}

export function normalize3(v) {
  const l = Math.hypot(v[0], v[1], v[2]) || 1;
  return [v[0] / l, v[1] / l, v[2] / l];
}

/** Axis-aligned bounds of an xyz array: { min, max, center, radius } (NaNs ignored). */
export function bounds(positions) {
  const min = [Infinity, Infinity, Infinity];
  const max = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i + 2 < positions.length; i += 3) {
    for (let k = 0; k < 3; k++) {
      const v = positions[i + k];
      if (v < min[k]) min[k] = v;
      if (v > max[k]) max[k] = v;
    }
  }
  if (!(min[0] <= max[0])) return { min: [-0.1, -0.1, -0.1], max: [0.1, 0.1, 0.1], center: [0, 0, 0], radius: 0.17 };
  const center = [0, 1, 2].map((k) => (min[k] + max[k]) / 2);
  const radius = Math.hypot(max[0] - min[0], max[1] - min[1], max[2] - min[2]) / 2 || 0.1;
  return { min, max, center, radius };
}

/** Applies a rigid 4×4 (column-major) to an xyz array, into `out`. */
export function transformPoints(m, src, out = new Float32Array(src.length)) {
  for (let i = 0; i + 2 < src.length; i += 3) {
    const x = src[i], y = src[i + 1], z = src[i + 2];
    out[i] = m[0] * x + m[4] * y + m[8] * z + m[12];
    out[i + 1] = m[1] * x + m[5] * y + m[9] * z + m[13];
    out[i + 2] = m[2] * x + m[6] * y + m[10] * z + m[14];
  }
  return out;
}

const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];

/**
 * The rigid transform that stands a hand up for display, from its 25 WebXR
 * joints: wrist at the origin, fingers along +Y, palm facing +Z (the default
 * hand's own frame). Meshes from files come in whatever frame their author
 * used. Returns null when the joints don't give a usable frame.
 */
export function uprightFrame(joints, side) {
  if (!joints || joints.length < 75) return null;
  const j = (i) => [joints[3 * i], joints[3 * i + 1], joints[3 * i + 2]];
  const wrist = j(0);
  const up = sub(j(11), wrist); // wrist → middle knuckle
  let across = sub(j(6), j(21)); // pinky knuckle → index knuckle: +X on a right hand
  if (side === 'left') across = across.map((v) => -v);
  if (![...up, ...across].every(Number.isFinite)) return null;
  const y = normalize3(up);
  const xRaw = sub(across, y.map((v) => v * dot(across, y)));
  if (Math.hypot(...xRaw) < 1e-6 || Math.hypot(...up) < 1e-6) return null;
  const x = normalize3(xRaw);
  const z = cross(x, y);
  // Rows of the rotation are the hand's axes; then move the wrist to 0.
  const t = [-dot(x, wrist), -dot(y, wrist), -dot(z, wrist)];
  return new Float32Array([
    x[0], y[0], z[0], 0,
    x[1], y[1], z[1], 0,
    x[2], y[2], z[2], 0,
    t[0], t[1], t[2], 1,
  ]);
}
