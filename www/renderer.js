// A small hand-written WebGL2 renderer for one skin mesh: gradient backdrop,
// a ground disc with a soft planar shadow, and smooth-shaded skin (wrapped
// Lambert with a warm scatter tint, hemisphere ambient, a soft specular and a
// rim term, ACES-style tone mapping, sRGB output). Also a ball (a shaded UV
// sphere) and debug overlays: sphere impostors, discs, thick lines and round
// points, drawn under a see-through skin ("x-ray") or on top of everything.

import { bounds, lookAt, multiply, normalize3, perspective, planarShadow, transformPoints } from './math.js';

const EMPTY = new Float32Array(0);

const HAND_VS = `#version 300 es
layout(location = 0) in vec3 aPos;
layout(location = 1) in vec3 aNrm;
uniform mat4 uViewProj;
uniform mat4 uModel;
out vec3 vWorld;
out vec3 vNrm;
void main() {
  vec4 w = uModel * vec4(aPos, 1.0);
  vWorld = w.xyz;
  vNrm = mat3(uModel) * aNrm; // uModel is rigid
  gl_Position = uViewProj * w;
}`;

const HAND_FS = `#version 300 es
precision highp float;
in vec3 vWorld;
in vec3 vNrm;
uniform vec3 uEye;
uniform vec3 uKeyDir;    // towards the key light
uniform vec3 uFillDir;   // towards the fill light
uniform vec3 uBackDir;   // towards the back light
uniform vec3 uAlbedo;    // linear
uniform float uGroundY;
uniform float uSkin;     // 1 for skin (red subsurface tint), 0 for other materials
uniform float uAlpha;    // < 1 for the see-through skin of the x-ray overlays
out vec4 outColor;

vec3 aces(vec3 x) {
  return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
}
vec3 toSrgb(vec3 c) {
  return mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(0.0031308, c));
}
// Lambert wrapped by w: light reaches a little past the terminator, as in skin.
float wrapDiffuse(float ndl, float w) { return max((ndl + w) / (1.0 + w), 0.0); }

void main() {
  float len = length(vNrm);
  vec3 n = len > 1e-8 ? vNrm / len : vec3(0.0, 1.0, 0.0);
  if (!gl_FrontFacing) n = -n;
  vec3 v = normalize(uEye - vWorld);
  // Normals from a mesh can face away from the eye on silhouettes; bend them back.
  float ndv = dot(n, v);
  if (ndv < 0.0) { n = normalize(n - v * ndv * 1.01); ndv = dot(n, v); }

  vec3 scatter = mix(vec3(1.0), vec3(1.0, 0.42, 0.30), uSkin);   // what skin lets through: red
  vec3 keyCol = vec3(1.00, 0.95, 0.88) * 2.4;
  vec3 fillCol = vec3(0.70, 0.80, 1.00) * 0.55;
  vec3 backCol = vec3(1.00, 0.90, 0.85) * 0.9;

  float kd = dot(n, uKeyDir);
  float lam = max(kd, 0.0);
  float wrap = wrapDiffuse(kd, 0.45);
  vec3 diffuse = keyCol * (lam + scatter * (wrap - lam) * 0.9);
  float fd = dot(n, uFillDir);
  diffuse += fillCol * (max(fd, 0.0) + scatter * (wrapDiffuse(fd, 0.5) - max(fd, 0.0)));

  // Hemisphere ambient: cool sky above, warm bounce from the ground below.
  vec3 sky = vec3(0.60, 0.66, 0.78);
  vec3 ground = vec3(0.42, 0.34, 0.30);
  vec3 ambient = mix(ground, sky, 0.5 + 0.5 * n.y) * 0.34;
  // A little occlusion near the ground, where the hand meets the disc.
  ambient *= mix(0.75, 1.0, clamp((vWorld.y - uGroundY) * 40.0, 0.0, 1.0));

  vec3 color = uAlbedo * (diffuse + ambient);

  // Soft specular (Blinn-Phong with Schlick Fresnel), skin is not shiny.
  vec3 h = normalize(uKeyDir + v);
  float fres = 0.028 + 0.972 * pow(1.0 - max(dot(h, v), 0.0), 5.0);
  color += keyCol * fres * pow(max(dot(n, h), 0.0), 28.0) * lam * 0.35;

  // Rim: back light grazing the silhouette, tinted by the skin.
  float rim = pow(1.0 - clamp(ndv, 0.0, 1.0), 3.0);
  color += backCol * rim * (0.25 + 0.75 * max(dot(n, uBackDir), 0.0)) * mix(vec3(1.0), uAlbedo * 1.6, 0.5) * 0.35;

  outColor = vec4(toSrgb(aces(color * 0.85)), uAlpha);
}`;

const BG_VS = `#version 300 es
out vec2 vUv;
void main() {
  vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  vUv = p;
  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}`;

const BG_FS = `#version 300 es
precision mediump float;
in vec2 vUv;
out vec4 outColor;
void main() {
  vec3 top = vec3(0.890, 0.914, 0.937);
  vec3 bottom = vec3(0.722, 0.757, 0.800);
  vec3 c = mix(bottom, top, smoothstep(0.0, 1.0, vUv.y));
  float vig = 1.0 - 0.18 * dot(vUv - 0.5, vUv - 0.5);
  outColor = vec4(c * vig, 1.0);
}`;

// Ground: a disc in the plane y = uGroundY, fading out at its rim.
const GROUND_VS = `#version 300 es
layout(location = 0) in vec2 aXZ;   // unit square, -1..1
uniform mat4 uViewProj;
uniform vec3 uCenter;
uniform float uRadius;
out vec2 vLocal;
out vec3 vWorld;
void main() {
  vLocal = aXZ;
  vWorld = uCenter + vec3(aXZ.x * uRadius, 0.0, aXZ.y * uRadius);
  gl_Position = uViewProj * vec4(vWorld, 1.0);
}`;

const GROUND_FS = `#version 300 es
precision highp float;
in vec2 vLocal;
in vec3 vWorld;
uniform vec3 uContact;     // centre of the hand's footprint
uniform vec2 uContactSize; // its half extents in x and z
out vec4 outColor;
void main() {
  float r = length(vLocal);
  if (r > 1.0) discard;
  vec3 disc = vec3(0.800, 0.812, 0.830);
  // Soft contact shadow under the hand's footprint.
  vec2 d = (vWorld.xz - uContact.xz) / max(uContactSize, vec2(1e-3));
  float contact = exp(-dot(d, d) * 1.2) * 0.22;
  float edge = smoothstep(1.0, 0.55, r);
  outColor = vec4(disc * (1.0 - contact), edge * 0.9);
}`;

// The hand squashed onto the ground along the key light: a flat shadow.
const SHADOW_FS = `#version 300 es
precision highp float;
in vec3 vWorld;
in vec3 vNrm;
uniform vec3 uCenter;
uniform float uRadius;
out vec4 outColor;
void main() {
  float r = length(vWorld.xz - uCenter.xz) / uRadius;
  float a = 0.20 * smoothstep(1.0, 0.4, r);
  outColor = vec4(0.16, 0.17, 0.20, a);
}`;

// ---- overlays -----------------------------------------------------------------
// Every overlay primitive is an instanced quad (6 vertices from gl_VertexID).
const QUAD = `const vec2 CORNERS[6] = vec2[6](vec2(-1.0, -1.0), vec2(1.0, -1.0), vec2(1.0, 1.0),
                                      vec2(-1.0, -1.0), vec2(1.0, 1.0), vec2(-1.0, 1.0));`;

// Lines of a width in pixels: a screen-aligned quad around each segment.
const LINE_VS = `#version 300 es
layout(location = 0) in vec3 aA;
layout(location = 1) in vec3 aB;
layout(location = 2) in vec4 aColor;
layout(location = 3) in float aWidth;
uniform mat4 uViewProj;
uniform mat4 uModel;
uniform vec2 uViewport;
uniform float uPx;         // device pixels per CSS pixel
out vec4 vColor;
out float vSide;
${QUAD}
void main() {
  vec2 c = CORNERS[gl_VertexID];
  vec4 pa = uViewProj * uModel * vec4(aA, 1.0);
  vec4 pb = uViewProj * uModel * vec4(aB, 1.0);
  vec2 half_ = uViewport * 0.5;
  vec2 sa = pa.xy / pa.w * half_;
  vec2 sb = pb.xy / pb.w * half_;
  vec2 d = sb - sa;
  float len = length(d);
  vec2 dir = len > 1e-4 ? d / len : vec2(1.0, 0.0);
  vec2 nrm = vec2(-dir.y, dir.x);
  vec4 p = c.x < 0.0 ? pa : pb;
  float w = aWidth * uPx * 0.5;
  vec2 off = nrm * c.y * w + dir * c.x * w * 0.5;
  p.xy += off / half_ * p.w;
  vColor = aColor;
  vSide = c.y;
  gl_Position = p;
}`;

const LINE_FS = `#version 300 es
precision mediump float;
in vec4 vColor;
in float vSide;
uniform float uFade;
out vec4 outColor;
void main() {
  float a = smoothstep(1.0, 0.6, abs(vSide));
  outColor = vec4(vColor.rgb, vColor.a * a * uFade);
}`;

// Round points of a size in pixels, with a dark rim so they read on any background.
const POINT_VS = `#version 300 es
layout(location = 0) in vec3 aPos;
layout(location = 1) in vec4 aColor;
layout(location = 2) in float aSize;
uniform mat4 uViewProj;
uniform mat4 uModel;
uniform vec2 uViewport;
uniform float uPx;
out vec4 vColor;
out vec2 vUv;
${QUAD}
void main() {
  vec2 c = CORNERS[gl_VertexID];
  vec4 p = uViewProj * uModel * vec4(aPos, 1.0);
  p.xy += c * aSize * uPx * 0.5 / (uViewport * 0.5) * p.w;
  vColor = aColor;
  vUv = c;
  gl_Position = p;
}`;

const POINT_FS = `#version 300 es
precision mediump float;
in vec4 vColor;
in vec2 vUv;
uniform float uFade;
out vec4 outColor;
void main() {
  float r = length(vUv);
  if (r > 1.0) discard;
  vec3 rim = vColor.rgb * 0.25;
  vec3 c = mix(vColor.rgb, rim, smoothstep(0.62, 0.72, r));
  c = mix(c, vec3(1.0), 0.55 * smoothstep(0.45, 0.0, length(vUv - vec2(-0.25, 0.3))));
  outColor = vec4(c, vColor.a * smoothstep(1.0, 0.88, r) * uFade);
}`;

// Spheres as ray-traced impostors: a view-facing quad per sphere, the hit
// point found per pixel, the depth written so spheres cut each other right.
const SPHERE_VS = `#version 300 es
layout(location = 0) in vec4 aSphere;  // centre, radius
layout(location = 1) in vec4 aColor;
uniform mat4 uModelView;
uniform mat4 uProj;
out vec3 vPos;
flat out vec3 vCenter;
flat out float vRadius;
flat out vec4 vColor;
${QUAD}
void main() {
  vec2 c = CORNERS[gl_VertexID];
  vec3 center = (uModelView * vec4(aSphere.xyz, 1.0)).xyz;
  // In front of the sphere, big enough to hold its silhouette in perspective.
  vec3 p = center + vec3(c * aSphere.w * 1.35, aSphere.w);
  vPos = p;
  vCenter = center;
  vRadius = aSphere.w;
  vColor = aColor;
  gl_Position = uProj * vec4(p, 1.0);
}`;

const SPHERE_FS = `#version 300 es
precision highp float;
in vec3 vPos;
flat in vec3 vCenter;
flat in float vRadius;
flat in vec4 vColor;
uniform mat4 uProj;
uniform vec3 uLight;   // view space, towards the light
out vec4 outColor;
void main() {
  vec3 rd = normalize(vPos);
  float b = dot(rd, vCenter);
  float disc = b * b - (dot(vCenter, vCenter) - vRadius * vRadius);
  if (disc < 0.0) discard;
  vec3 hit = rd * (b - sqrt(disc));
  vec3 n = (hit - vCenter) / vRadius;
  vec4 clip = uProj * vec4(hit, 1.0);
  gl_FragDepth = clamp(clip.z / clip.w * 0.5 + 0.5, 0.0, 1.0);
  float ndl = dot(n, uLight);
  float diff = 0.38 + 0.62 * max(ndl, 0.0);
  vec3 h = normalize(uLight - rd);
  float spec = pow(max(dot(n, h), 0.0), 40.0) * 0.35;
  float rim = pow(1.0 - max(dot(n, -rd), 0.0), 2.0);
  vec3 c = vColor.rgb * diff + spec + vColor.rgb * rim * 0.25;
  outColor = vec4(c, vColor.a);
}`;

// Discs lying in a plane (point, normal, radius).
const DISC_VS = `#version 300 es
layout(location = 0) in vec3 aPoint;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in float aRadius;
layout(location = 3) in vec4 aColor;
uniform mat4 uViewProj;
uniform mat4 uModel;
out vec2 vUv;
out vec4 vColor;
${QUAD}
void main() {
  vec2 c = CORNERS[gl_VertexID];
  vec3 n = normalize(aNormal);
  vec3 t = normalize(cross(n, abs(n.y) < 0.9 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0)));
  vec3 bt = cross(n, t);
  vec3 p = aPoint + (t * c.x + bt * c.y) * aRadius;
  vUv = c;
  vColor = aColor;
  gl_Position = uViewProj * uModel * vec4(p, 1.0);
}`;

const DISC_FS = `#version 300 es
precision mediump float;
in vec2 vUv;
in vec4 vColor;
out vec4 outColor;
void main() {
  float r = length(vUv);
  if (r > 1.0) discard;
  float ring = smoothstep(0.8, 0.9, r) * smoothstep(1.0, 0.95, r);
  outColor = vec4(mix(vColor.rgb, vColor.rgb * 0.5, ring), mix(vColor.a, 0.7, ring));
}`;

/** Floats per instance of each overlay kind (see Renderer.setOverlays). */
export const OVERLAY_STRIDE = { spheres: 8, discs: 11, lines: 11, points: 8 };
const OVERLAY_ATTRIBS = {
  spheres: [4, 4],
  discs: [3, 3, 1, 4],
  lines: [3, 3, 4, 1],
  points: [3, 4, 1],
};

/** A unit UV sphere: positions, which are also its normals, and indices. */
function uvSphere(slices, stacks) {
  const pos = [];
  for (let i = 0; i <= stacks; i++) {
    const th = (i / stacks) * Math.PI;
    for (let j = 0; j <= slices; j++) {
      const ph = (j / slices) * 2 * Math.PI;
      pos.push(Math.sin(th) * Math.cos(ph), Math.cos(th), -Math.sin(th) * Math.sin(ph));
    }
  }
  const idx = [];
  const row = slices + 1;
  for (let i = 0; i < stacks; i++) {
    for (let j = 0; j < slices; j++) {
      const a = i * row + j, b = a + row;
      if (i > 0) idx.push(a, b, a + 1);
      if (i < stacks - 1) idx.push(a + 1, b, b + 1);
    }
  }
  return { positions: new Float32Array(pos), indices: new Uint32Array(idx) };
}

function compile(gl, type, src) {
  const s = gl.createShader(type);
  gl.shaderSource(s, src);
  gl.compileShader(s);
  if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) {
    const log = gl.getShaderInfoLog(s);
    gl.deleteShader(s);
    throw new Error(`shader compile error: ${log}`);
  }
  return s;
}

function program(gl, vsSrc, fsSrc) {
  const p = gl.createProgram();
  gl.attachShader(p, compile(gl, gl.VERTEX_SHADER, vsSrc));
  gl.attachShader(p, compile(gl, gl.FRAGMENT_SHADER, fsSrc));
  gl.linkProgram(p);
  if (!gl.getProgramParameter(p, gl.LINK_STATUS)) throw new Error(`shader link error: ${gl.getProgramInfoLog(p)}`);
  const uniforms = {};
  const n = gl.getProgramParameter(p, gl.ACTIVE_UNIFORMS);
  for (let i = 0; i < n; i++) {
    const name = gl.getActiveUniform(p, i).name;
    uniforms[name] = gl.getUniformLocation(p, name);
  }
  return { p, u: uniforms };
}

function srgbToLinear(c) {
  return c <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4;
}

const DEG = Math.PI / 180;
const FOV_Y = 35 * DEG;
const IDENTITY = new Float32Array([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]);

export class Renderer {
  /** @param {HTMLCanvasElement} canvas */
  constructor(canvas) {
    const gl = canvas.getContext('webgl2', {
      antialias: true,
      alpha: false,
      stencil: true,
      depth: true,
      // Kept so tests (and "save image") can read what is on screen.
      preserveDrawingBuffer: true,
      powerPreference: 'high-performance',
    });
    if (!gl) throw new Error('this browser has no WebGL2');
    this.canvas = canvas;
    this.gl = gl;
    this.hand = program(gl, HAND_VS, HAND_FS);
    this.shadow = program(gl, HAND_VS, SHADOW_FS);
    this.bg = program(gl, BG_VS, BG_FS);
    this.ground = program(gl, GROUND_VS, GROUND_FS);
    this.albedo = [0.86, 0.6, 0.47].map(srgbToLinear); // warm, light skin
    this.ballAlbedo = [0.42, 0.58, 0.8].map(srgbToLinear); // light blue-grey
    this.progs = {
      lines: program(gl, LINE_VS, LINE_FS),
      points: program(gl, POINT_VS, POINT_FS),
      spheres: program(gl, SPHERE_VS, SPHERE_FS),
      discs: program(gl, DISC_VS, DISC_FS),
    };

    this.vao = gl.createVertexArray();
    this.posBuf = gl.createBuffer();
    this.nrmBuf = gl.createBuffer();
    this.idxBuf = gl.createBuffer();
    gl.bindVertexArray(this.vao);
    gl.bindBuffer(gl.ARRAY_BUFFER, this.posBuf);
    gl.enableVertexAttribArray(0);
    gl.vertexAttribPointer(0, 3, gl.FLOAT, false, 0, 0);
    gl.bindBuffer(gl.ARRAY_BUFFER, this.nrmBuf);
    gl.enableVertexAttribArray(1);
    gl.vertexAttribPointer(1, 3, gl.FLOAT, false, 0, 0);
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, this.idxBuf);
    gl.bindVertexArray(null);

    this.groundVao = gl.createVertexArray();
    gl.bindVertexArray(this.groundVao);
    const quad = gl.createBuffer();
    gl.bindBuffer(gl.ARRAY_BUFFER, quad);
    gl.bufferData(gl.ARRAY_BUFFER, new Float32Array([-1, -1, 1, -1, -1, 1, 1, 1]), gl.STATIC_DRAW);
    gl.enableVertexAttribArray(0);
    gl.vertexAttribPointer(0, 2, gl.FLOAT, false, 0, 0);
    gl.bindVertexArray(null);
    this.emptyVao = gl.createVertexArray();

    // The ball: one unit sphere, placed by a model matrix.
    const ball = uvSphere(48, 24);
    this.ballVao = gl.createVertexArray();
    gl.bindVertexArray(this.ballVao);
    const ballBuf = gl.createBuffer();
    gl.bindBuffer(gl.ARRAY_BUFFER, ballBuf);
    gl.bufferData(gl.ARRAY_BUFFER, ball.positions, gl.STATIC_DRAW);
    gl.enableVertexAttribArray(0);
    gl.vertexAttribPointer(0, 3, gl.FLOAT, false, 0, 0);
    gl.enableVertexAttribArray(1);
    gl.vertexAttribPointer(1, 3, gl.FLOAT, false, 0, 0); // a unit sphere's normals are its positions
    const ballIdx = gl.createBuffer();
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, ballIdx);
    gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, ball.indices, gl.STATIC_DRAW);
    gl.bindVertexArray(null);
    this.ballIndexCount = ball.indices.length;
    this.ball = null; // { center, radius } in the hand's frame

    // Overlays: one instance buffer (and VAO) per kind and layer.
    this.layers = {};
    for (const layer of ['under', 'top']) {
      this.layers[layer] = {};
      for (const kind of Object.keys(OVERLAY_STRIDE)) {
        const vao = gl.createVertexArray();
        const buf = gl.createBuffer();
        gl.bindVertexArray(vao);
        gl.bindBuffer(gl.ARRAY_BUFFER, buf);
        const sizes = OVERLAY_ATTRIBS[kind];
        let offset = 0;
        sizes.forEach((n, loc) => {
          gl.enableVertexAttribArray(loc);
          gl.vertexAttribPointer(loc, n, gl.FLOAT, false, OVERLAY_STRIDE[kind] * 4, offset * 4);
          gl.vertexAttribDivisor(loc, 1);
          offset += n;
        });
        gl.bindVertexArray(null);
        this.layers[layer][kind] = { vao, buf, count: 0 };
      }
    }
    this.xray = false;

    this.indexCount = 0;
    this.model = IDENTITY;
    this.frame = { center: [0, 0, 0], radius: 0.1 };
    this.view = { yaw: 0, pitch: 0, zoom: 1 };
    this.home = { yaw: 0, pitch: 0 };
  }

  /**
   * New mesh (new topology): uploads indices, then the vertex data. `model`
   * is a rigid transform applied for display (see uprightFrame in math.js).
   */
  setMesh(indices, positions, normals, model = IDENTITY) {
    this.model = model;
    const gl = this.gl;
    gl.bindVertexArray(null);
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, this.idxBuf);
    gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, indices, gl.STATIC_DRAW);
    this.indexCount = indices.length;
    this.updateVertices(positions, normals);
  }

  /** Same topology, new pose. Copies the data now, so wasm views may be passed. */
  updateVertices(positions, normals) {
    const gl = this.gl;
    gl.bindBuffer(gl.ARRAY_BUFFER, this.posBuf);
    gl.bufferData(gl.ARRAY_BUFFER, positions, gl.DYNAMIC_DRAW);
    gl.bindBuffer(gl.ARRAY_BUFFER, this.nrmBuf);
    gl.bufferData(gl.ARRAY_BUFFER, normals, gl.DYNAMIC_DRAW);
    // Bounds as displayed: the ground follows the pose, the camera does not.
    this.scratch = transformPoints(this.model, positions, this.scratch?.length === positions.length ? this.scratch : undefined);
    this.lastBounds = bounds(this.scratch);
  }

  /** Shows a ball (centre in the hand's frame, radius in metres), or none for null. */
  setBall(center, radius) {
    this.ball = center ? { center: [...center], radius } : null;
  }

  /**
   * Replaces the overlays. `under` is drawn with depth, under the skin;
   * `top` over everything. Each layer may have, as flat Float32Arrays:
   *   spheres  x, y, z, radius, r, g, b, a
   *   discs    x, y, z, nx, ny, nz, radius, r, g, b, a
   *   lines    ax, ay, az, bx, by, bz, r, g, b, a, width (CSS px)
   *   points   x, y, z, r, g, b, a, size (CSS px)
   * in the hand's frame, colours in sRGB. With `xray`, the skin is drawn
   * see-through so what is inside it shows.
   */
  setOverlays({ under = {}, top = {}, xray = false } = {}) {
    const gl = this.gl;
    gl.bindVertexArray(null);
    for (const [name, given] of [['under', under], ['top', top]]) {
      for (const kind of Object.keys(OVERLAY_STRIDE)) {
        const slot = this.layers[name][kind];
        const data = given[kind] ?? EMPTY;
        slot.count = Math.floor(data.length / OVERLAY_STRIDE[kind]);
        if (slot.count > 0) {
          gl.bindBuffer(gl.ARRAY_BUFFER, slot.buf);
          gl.bufferData(gl.ARRAY_BUFFER, data, gl.DYNAMIC_DRAW);
        }
      }
    }
    this.xray = xray;
  }

  /** The ball's model matrix (hand frame → display), or null. */
  ballModel() {
    if (!this.ball) return null;
    const { center: c, radius: r } = this.ball;
    return multiply(this.model, new Float32Array([r, 0, 0, 0, 0, r, 0, 0, 0, 0, r, 0, c[0], c[1], c[2], 1]));
  }

  /** Draws one overlay layer: opaque-ish kinds first, then lines, then points. */
  drawLayer(name, { viewProj, viewM, proj, keyDir, w, h }, fade = 1) {
    const gl = this.gl;
    const L = this.layers[name];
    const px = this.canvas.clientWidth > 0 ? w / this.canvas.clientWidth : 1;
    if (L.spheres.count) {
      const P = this.progs.spheres;
      gl.useProgram(P.p);
      gl.uniformMatrix4fv(P.u.uModelView, false, multiply(viewM, this.model));
      gl.uniformMatrix4fv(P.u.uProj, false, proj);
      const l = [0, 1, 2].map((r) => viewM[r] * keyDir[0] + viewM[4 + r] * keyDir[1] + viewM[8 + r] * keyDir[2]);
      gl.uniform3fv(P.u.uLight, normalize3(l));
      gl.bindVertexArray(L.spheres.vao);
      gl.drawArraysInstanced(gl.TRIANGLES, 0, 6, L.spheres.count);
    }
    if (L.discs.count) {
      const P = this.progs.discs;
      gl.useProgram(P.p);
      gl.uniformMatrix4fv(P.u.uViewProj, false, viewProj);
      gl.uniformMatrix4fv(P.u.uModel, false, this.model);
      gl.bindVertexArray(L.discs.vao);
      gl.drawArraysInstanced(gl.TRIANGLES, 0, 6, L.discs.count);
    }
    for (const kind of ['lines', 'points']) {
      if (!L[kind].count) continue;
      const P = this.progs[kind];
      gl.useProgram(P.p);
      gl.uniformMatrix4fv(P.u.uViewProj, false, viewProj);
      gl.uniformMatrix4fv(P.u.uModel, false, this.model);
      gl.uniform2f(P.u.uViewport, w, h);
      gl.uniform1f(P.u.uPx, px);
      gl.uniform1f(P.u.uFade, fade);
      gl.bindVertexArray(L[kind].vao);
      gl.drawArraysInstanced(gl.TRIANGLES, 0, 6, L[kind].count);
    }
  }

  /**
   * Frames the camera on the current mesh: looks at its bounding box from a
   * pleasant three-quarter angle, with the ground just under its lowest point.
   */
  frameMesh() {
    const b = this.lastBounds ?? bounds([]);
    const ext = [0, 1, 2].map((k) => b.max[k] - b.min[k]);
    // An upright hand (tallest along y) is seen from the side of its thinnest
    // horizontal extent (the palm), a flat one from above.
    const upright = ext[1] >= Math.max(ext[0], ext[2]) * 0.8;
    const lookAlongZ = ext[2] <= ext[0];
    const baseYaw = lookAlongZ ? 0 : 90 * DEG;
    this.home = { yaw: baseYaw + 22 * DEG, pitch: (upright ? 14 : 38) * DEG };
    this.frame = { center: b.center, radius: b.radius };
    this.resetView();
  }

  resetView() {
    this.view = { yaw: this.home.yaw, pitch: this.home.pitch, zoom: 1 };
  }

  orbit(dYaw, dPitch) {
    this.view.yaw += dYaw;
    this.view.pitch = Math.max(-80 * DEG, Math.min(85 * DEG, this.view.pitch + dPitch));
  }

  zoomBy(factor) {
    this.view.zoom = Math.max(0.25, Math.min(6, this.view.zoom * factor));
  }

  /** Matches the drawing buffer to the canvas' CSS size × devicePixelRatio. Returns true if it changed. */
  resize() {
    const dpr = Math.min(window.devicePixelRatio || 1, 2);
    const w = Math.max(1, Math.round(this.canvas.clientWidth * dpr));
    const h = Math.max(1, Math.round(this.canvas.clientHeight * dpr));
    if (this.canvas.width === w && this.canvas.height === h) return false;
    this.canvas.width = w;
    this.canvas.height = h;
    return true;
  }

  draw() {
    const gl = this.gl;
    const { center, radius } = this.frame;
    // The ground sits just under the hand as posed now; the contact shadow
    // under its current footprint.
    const b = this.lastBounds ?? bounds([]);
    let minY = b.min[1];
    const bm = this.ballModel();
    if (bm) minY = Math.min(minY, bm[13] - this.ball.radius);
    const groundY = minY - radius * 0.01;
    const contact = [b.center[0], b.min[1], b.center[2]];
    const contactSize = [
      Math.max((b.max[0] - b.min[0]) / 2, radius * 0.15),
      Math.max((b.max[2] - b.min[2]) / 2, radius * 0.15),
    ];
    const { yaw, pitch, zoom } = this.view;
    const w = gl.drawingBufferWidth;
    const h = gl.drawingBufferHeight;
    const aspect = w / h;
    // Distance at which the bounding sphere fits both ways, with a margin.
    const fitY = radius / Math.sin(FOV_Y / 2);
    const fovX = 2 * Math.atan(Math.tan(FOV_Y / 2) * aspect);
    const fitX = radius / Math.sin(fovX / 2);
    const dist = Math.max(fitY, fitX) * 1.02 * zoom;
    const eye = [
      center[0] + dist * Math.cos(pitch) * Math.sin(yaw),
      center[1] + dist * Math.sin(pitch),
      center[2] + dist * Math.cos(pitch) * Math.cos(yaw),
    ];
    const proj = perspective(FOV_Y, aspect, Math.max(dist - radius * 4, dist * 0.02), dist + radius * 8);
    const viewM = lookAt(eye, center, [0, 1, 0]);
    const viewProj = multiply(proj, viewM);

    // Lights ride with the camera's yaw (a studio rig): key from the upper
    // right front, fill from the left, back light behind.
    const rot = (x, y, z) => normalize3([x * Math.cos(yaw) + z * Math.sin(yaw), y, -x * Math.sin(yaw) + z * Math.cos(yaw)]);
    const keyDir = rot(0.55, 0.85, 0.6);
    const fillDir = rot(-0.8, 0.25, 0.45);
    const backDir = rot(-0.2, 0.4, -1.0);

    gl.viewport(0, 0, w, h);
    gl.clearColor(0.8, 0.83, 0.86, 1);
    gl.clearStencil(0);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT | gl.STENCIL_BUFFER_BIT);

    // Backdrop.
    gl.disable(gl.DEPTH_TEST);
    gl.disable(gl.BLEND);
    gl.useProgram(this.bg.p);
    gl.bindVertexArray(this.emptyVao);
    gl.drawArrays(gl.TRIANGLES, 0, 3);

    const aboveGround = eye[1] > groundY;
    const groundRadius = radius * 2.2;
    const groundCenter = [center[0], groundY, center[2]];
    gl.enable(gl.BLEND);
    gl.blendFunc(gl.SRC_ALPHA, gl.ONE_MINUS_SRC_ALPHA);
    if (aboveGround) {
      // Ground disc.
      gl.useProgram(this.ground.p);
      gl.uniformMatrix4fv(this.ground.u.uViewProj, false, viewProj);
      gl.uniform3fv(this.ground.u.uCenter, groundCenter);
      gl.uniform1f(this.ground.u.uRadius, groundRadius);
      gl.uniform3fv(this.ground.u.uContact, contact);
      gl.uniform2fv(this.ground.u.uContactSize, contactSize);
      gl.bindVertexArray(this.groundVao);
      gl.drawArrays(gl.TRIANGLE_STRIP, 0, 4);

      // Planar shadow, each pixel darkened once (stencil).
      if (this.indexCount > 0) {
        gl.enable(gl.STENCIL_TEST);
        gl.stencilFunc(gl.EQUAL, 0, 0xff);
        gl.stencilOp(gl.KEEP, gl.KEEP, gl.INCR);
        gl.useProgram(this.shadow.p);
        gl.uniformMatrix4fv(this.shadow.u.uViewProj, false, viewProj);
        gl.uniformMatrix4fv(this.shadow.u.uModel, false, multiply(planarShadow(keyDir, groundY + radius * 0.002), this.model));
        gl.uniform3fv(this.shadow.u.uCenter, groundCenter);
        gl.uniform1f(this.shadow.u.uRadius, groundRadius);
        gl.bindVertexArray(this.vao);
        gl.drawElements(gl.TRIANGLES, this.indexCount, gl.UNSIGNED_INT, 0);
        const ballModel = this.ballModel();
        if (ballModel) {
          gl.uniformMatrix4fv(this.shadow.u.uModel, false, multiply(planarShadow(keyDir, groundY + radius * 0.002), ballModel));
          gl.bindVertexArray(this.ballVao);
          gl.drawElements(gl.TRIANGLES, this.ballIndexCount, gl.UNSIGNED_INT, 0);
        }
        gl.disable(gl.STENCIL_TEST);
      }
    }
    gl.disable(gl.BLEND);

    const ballModel = this.ballModel();
    const setLit = (model, albedo, skin, alpha) => {
      const u = this.hand.u;
      gl.uniformMatrix4fv(u.uModel, false, model);
      gl.uniform3fv(u.uAlbedo, albedo);
      gl.uniform1f(u.uSkin, skin);
      gl.uniform1f(u.uAlpha, alpha);
    };
    gl.enable(gl.DEPTH_TEST);
    gl.depthFunc(gl.LEQUAL);
    gl.useProgram(this.hand.p);
    gl.uniformMatrix4fv(this.hand.u.uViewProj, false, viewProj);
    gl.uniform3fv(this.hand.u.uEye, eye);
    gl.uniform3fv(this.hand.u.uKeyDir, keyDir);
    gl.uniform3fv(this.hand.u.uFillDir, fillDir);
    gl.uniform3fv(this.hand.u.uBackDir, backDir);
    gl.uniform1f(this.hand.u.uGroundY, groundY);

    // The ball.
    if (ballModel) {
      setLit(ballModel, this.ballAlbedo, 0, 1);
      gl.bindVertexArray(this.ballVao);
      gl.drawElements(gl.TRIANGLES, this.ballIndexCount, gl.UNSIGNED_INT, 0);
    }

    // Overlays that live inside the hand (seen through an x-ray skin).
    const cam = { viewProj, viewM, proj, keyDir, w, h };
    gl.enable(gl.BLEND);
    gl.blendFunc(gl.SRC_ALPHA, gl.ONE_MINUS_SRC_ALPHA);
    this.drawLayer('under', cam);
    gl.disable(gl.BLEND);

    // The hand.
    if (this.indexCount > 0) {
      gl.useProgram(this.hand.p);
      gl.bindVertexArray(this.vao);
      if (this.xray) {
        // Nearest skin only: depth first, then its colour blended over what
        // is behind it.
        setLit(this.model, this.albedo, 1, 0.5);
        gl.colorMask(false, false, false, false);
        gl.drawElements(gl.TRIANGLES, this.indexCount, gl.UNSIGNED_INT, 0);
        gl.colorMask(true, true, true, true);
        gl.enable(gl.BLEND);
        gl.blendFuncSeparate(gl.SRC_ALPHA, gl.ONE_MINUS_SRC_ALPHA, gl.ZERO, gl.ONE);
        gl.depthMask(false);
        gl.drawElements(gl.TRIANGLES, this.indexCount, gl.UNSIGNED_INT, 0);
        gl.depthMask(true);
        gl.disable(gl.BLEND);
      } else {
        setLit(this.model, this.albedo, 1, 1);
        gl.drawElements(gl.TRIANGLES, this.indexCount, gl.UNSIGNED_INT, 0);
      }
    }

    // Overlays over everything (contacts).
    gl.disable(gl.DEPTH_TEST);
    gl.enable(gl.BLEND);
    gl.blendFuncSeparate(gl.SRC_ALPHA, gl.ONE_MINUS_SRC_ALPHA, gl.ZERO, gl.ONE);
    this.drawLayer('top', cam);
    gl.disable(gl.BLEND);
    gl.bindVertexArray(null);
  }
}
