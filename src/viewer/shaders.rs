//! GLSL ES 3.0 sources of the viewer's programs.

/// Skin (and the ball): world position and normal.
pub const HAND_VS: &str = r"#version 300 es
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
}";

/// Skin: wrapped Lambert with a red scatter tint, hemisphere ambient, soft specular, rim light, ACES tone mapping, sRGB out.
pub const HAND_FS: &str = r"#version 300 es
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
}";

/// Full-screen triangle.
pub const BG_VS: &str = r"#version 300 es
out vec2 vUv;
void main() {
  vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  vUv = p;
  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}";

/// Backdrop gradient with a soft vignette.
pub const BG_FS: &str = r"#version 300 es
precision mediump float;
in vec2 vUv;
out vec4 outColor;
void main() {
  vec3 top = vec3(0.890, 0.914, 0.937);
  vec3 bottom = vec3(0.722, 0.757, 0.800);
  vec3 c = mix(bottom, top, smoothstep(0.0, 1.0, vUv.y));
  float vig = 1.0 - 0.18 * dot(vUv - 0.5, vUv - 0.5);
  outColor = vec4(c * vig, 1.0);
}";

/// Ground disc in the plane y = uGroundY.
pub const GROUND_VS: &str = r"#version 300 es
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
}";

/// Ground disc fading at its rim, with a soft contact shadow.
pub const GROUND_FS: &str = r"#version 300 es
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
}";

/// The hand squashed onto the ground along the key light: a flat shadow.
pub const SHADOW_FS: &str = r"#version 300 es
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
}";

/// Lines of a width in pixels: a screen-aligned quad per segment.
pub const LINE_VS: &str = r"#version 300 es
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
const vec2 CORNERS[6] = vec2[6](vec2(-1.0, -1.0), vec2(1.0, -1.0), vec2(1.0, 1.0),
                                      vec2(-1.0, -1.0), vec2(1.0, 1.0), vec2(-1.0, 1.0));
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
}";

/// Line colour with soft edges.
pub const LINE_FS: &str = r"#version 300 es
precision mediump float;
in vec4 vColor;
in float vSide;
uniform float uFade;
out vec4 outColor;
void main() {
  float a = smoothstep(1.0, 0.6, abs(vSide));
  outColor = vec4(vColor.rgb, vColor.a * a * uFade);
}";

/// Round points of a size in pixels.
pub const POINT_VS: &str = r"#version 300 es
layout(location = 0) in vec3 aPos;
layout(location = 1) in vec4 aColor;
layout(location = 2) in float aSize;
uniform mat4 uViewProj;
uniform mat4 uModel;
uniform vec2 uViewport;
uniform float uPx;
out vec4 vColor;
out vec2 vUv;
const vec2 CORNERS[6] = vec2[6](vec2(-1.0, -1.0), vec2(1.0, -1.0), vec2(1.0, 1.0),
                                      vec2(-1.0, -1.0), vec2(1.0, 1.0), vec2(-1.0, 1.0));
void main() {
  vec2 c = CORNERS[gl_VertexID];
  vec4 p = uViewProj * uModel * vec4(aPos, 1.0);
  p.xy += c * aSize * uPx * 0.5 / (uViewport * 0.5) * p.w;
  vColor = aColor;
  vUv = c;
  gl_Position = p;
}";

/// Round points with a dark rim and a highlight.
pub const POINT_FS: &str = r"#version 300 es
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
}";

/// Spheres as ray-traced impostors: a view-facing quad each.
pub const SPHERE_VS: &str = r"#version 300 es
layout(location = 0) in vec4 aSphere;  // centre, radius
layout(location = 1) in vec4 aColor;
uniform mat4 uModelView;
uniform mat4 uProj;
out vec3 vPos;
flat out vec3 vCenter;
flat out float vRadius;
flat out vec4 vColor;
const vec2 CORNERS[6] = vec2[6](vec2(-1.0, -1.0), vec2(1.0, -1.0), vec2(1.0, 1.0),
                                      vec2(-1.0, -1.0), vec2(1.0, 1.0), vec2(-1.0, 1.0));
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
}";

/// Sphere impostor: the hit point per pixel, depth written.
pub const SPHERE_FS: &str = r"#version 300 es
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
}";

/// Discs lying in a plane (point, normal, radius).
pub const DISC_VS: &str = r"#version 300 es
layout(location = 0) in vec3 aPoint;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in float aRadius;
layout(location = 3) in vec4 aColor;
uniform mat4 uViewProj;
uniform mat4 uModel;
out vec2 vUv;
out vec4 vColor;
const vec2 CORNERS[6] = vec2[6](vec2(-1.0, -1.0), vec2(1.0, -1.0), vec2(1.0, 1.0),
                                      vec2(-1.0, -1.0), vec2(1.0, 1.0), vec2(-1.0, 1.0));
void main() {
  vec2 c = CORNERS[gl_VertexID];
  vec3 n = normalize(aNormal);
  vec3 t = normalize(cross(n, abs(n.y) < 0.9 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0)));
  vec3 bt = cross(n, t);
  vec3 p = aPoint + (t * c.x + bt * c.y) * aRadius;
  vUv = c;
  vColor = aColor;
  gl_Position = uViewProj * uModel * vec4(p, 1.0);
}";

/// Disc with a darker ring.
pub const DISC_FS: &str = r"#version 300 es
precision mediump float;
in vec2 vUv;
in vec4 vColor;
out vec4 outColor;
void main() {
  float r = length(vUv);
  if (r > 1.0) discard;
  float ring = smoothstep(0.8, 0.9, r) * smoothstep(1.0, 0.95, r);
  outColor = vec4(mix(vColor.rgb, vColor.rgb * 0.5, ring), mix(vColor.a, 0.7, ring));
}";
