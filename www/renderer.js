// A small hand-written WebGL2 renderer for one skin mesh: gradient backdrop,
// a ground disc with a soft planar shadow, and smooth-shaded skin (wrapped
// Lambert with a warm scatter tint, hemisphere ambient, a soft specular and a
// rim term, ACES-style tone mapping, sRGB output).

import { bounds, lookAt, multiply, normalize3, perspective, planarShadow, transformPoints } from './math.js';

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

  vec3 scatter = vec3(1.0, 0.42, 0.30);   // what skin lets through: red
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

  outColor = vec4(toSrgb(aces(color * 0.85)), 1.0);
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
    const groundY = b.min[1] - radius * 0.01;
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
        gl.disable(gl.STENCIL_TEST);
      }
    }
    gl.disable(gl.BLEND);

    // The hand.
    if (this.indexCount > 0) {
      gl.enable(gl.DEPTH_TEST);
      gl.depthFunc(gl.LEQUAL);
      gl.useProgram(this.hand.p);
      gl.uniformMatrix4fv(this.hand.u.uViewProj, false, viewProj);
      gl.uniformMatrix4fv(this.hand.u.uModel, false, this.model);
      gl.uniform3fv(this.hand.u.uEye, eye);
      gl.uniform3fv(this.hand.u.uKeyDir, keyDir);
      gl.uniform3fv(this.hand.u.uFillDir, fillDir);
      gl.uniform3fv(this.hand.u.uBackDir, backDir);
      gl.uniform3fv(this.hand.u.uAlbedo, this.albedo);
      gl.uniform1f(this.hand.u.uGroundY, groundY);
      gl.bindVertexArray(this.vao);
      gl.drawElements(gl.TRIANGLES, this.indexCount, gl.UNSIGNED_INT, 0);
    }
    gl.bindVertexArray(null);
  }
}
