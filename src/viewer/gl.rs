//! The WebGL2 renderer: a gradient backdrop, a ground disc with a soft
//! planar shadow, smooth-shaded skin, a ball, and the overlay primitives of
//! [`super::scene`] (sphere impostors, discs, thick lines, round points)
//! under a see-through skin or over everything.

use glam::{Mat4, Vec3};
use wasm_bindgen::{JsCast, JsValue};
use web_sys::{
    HtmlCanvasElement, WebGl2RenderingContext as Gl, WebGlBuffer, WebGlProgram, WebGlShader,
    WebGlUniformLocation, WebGlVertexArrayObject,
};

use super::camera::View;
use super::scene::{Overlays, DISC_STRIDE, LINE_STRIDE, POINT_STRIDE, SPHERE_STRIDE};
use super::shaders::*;
use crate::api::{f32_view, u32_view};

/// A linked program and its active uniforms.
struct Prog {
    p: WebGlProgram,
    uniforms: Vec<(String, WebGlUniformLocation)>,
}

impl Prog {
    fn u(&self, name: &str) -> Option<&WebGlUniformLocation> {
        self.uniforms
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, l)| l)
    }
}

fn compile(gl: &Gl, kind: u32, src: &str) -> Result<WebGlShader, String> {
    let s = gl.create_shader(kind).ok_or("could not create a shader")?;
    gl.shader_source(&s, src);
    gl.compile_shader(&s);
    if gl.get_shader_parameter(&s, Gl::COMPILE_STATUS).as_bool() == Some(true) {
        Ok(s)
    } else {
        let log = gl.get_shader_info_log(&s).unwrap_or_default();
        gl.delete_shader(Some(&s));
        Err(format!("shader compile error: {log}"))
    }
}

fn program(gl: &Gl, vs: &str, fs: &str) -> Result<Prog, String> {
    let p = gl.create_program().ok_or("could not create a program")?;
    let (v, f) = (
        compile(gl, Gl::VERTEX_SHADER, vs)?,
        compile(gl, Gl::FRAGMENT_SHADER, fs)?,
    );
    gl.attach_shader(&p, &v);
    gl.attach_shader(&p, &f);
    gl.link_program(&p);
    if gl.get_program_parameter(&p, Gl::LINK_STATUS).as_bool() != Some(true) {
        return Err(format!(
            "shader link error: {}",
            gl.get_program_info_log(&p).unwrap_or_default()
        ));
    }
    let n = gl
        .get_program_parameter(&p, Gl::ACTIVE_UNIFORMS)
        .as_f64()
        .unwrap_or(0.0) as u32;
    let mut uniforms = Vec::new();
    for i in 0..n {
        if let Some(info) = gl.get_active_uniform(&p, i) {
            let name = info.name();
            if let Some(loc) = gl.get_uniform_location(&p, &name) {
                uniforms.push((name, loc));
            }
        }
    }
    Ok(Prog { p, uniforms })
}

fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// A unit UV sphere: positions (also its normals) and indices.
fn uv_sphere(slices: u32, stacks: u32) -> (Vec<f32>, Vec<u32>) {
    let mut pos = Vec::new();
    for i in 0..=stacks {
        let th = i as f32 / stacks as f32 * std::f32::consts::PI;
        for j in 0..=slices {
            let ph = j as f32 / slices as f32 * std::f32::consts::TAU;
            pos.extend_from_slice(&[th.sin() * ph.cos(), th.cos(), -th.sin() * ph.sin()]);
        }
    }
    let mut idx = Vec::new();
    let row = slices + 1;
    for i in 0..stacks {
        for j in 0..slices {
            let (a, b) = (i * row + j, i * row + j + row);
            if i > 0 {
                idx.extend_from_slice(&[a, b, a + 1]);
            }
            if i + 1 < stacks {
                idx.extend_from_slice(&[a + 1, b, b + 1]);
            }
        }
    }
    (pos, idx)
}

/// Projects points onto the plane y = h along `dir` (toward the light).
fn planar_shadow(dir: Vec3, h: f32) -> Mat4 {
    let (lx, ly, lz) = (dir.x, dir.y.max(1e-3), dir.z);
    Mat4::from_cols_array(&[
        1.0,
        0.0,
        0.0,
        0.0,
        -lx / ly,
        0.0,
        -lz / ly,
        0.0,
        0.0,
        0.0,
        1.0,
        0.0,
        lx / ly * h,
        h,
        lz / ly * h,
        1.0,
    ])
}

/// One overlay kind's instance buffer.
struct Slot {
    vao: WebGlVertexArrayObject,
    buf: WebGlBuffer,
    count: i32,
    capacity: usize,
}

const KINDS: [(usize, &[i32]); 4] = [
    (SPHERE_STRIDE, &[4, 4]),
    (DISC_STRIDE, &[3, 3, 1, 4]),
    (LINE_STRIDE, &[3, 3, 4, 1]),
    (POINT_STRIDE, &[3, 4, 1]),
];

/// The ball: centre and radius in the hand's coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ball {
    pub center: Vec3,
    pub radius: f32,
}

/// What one frame draws.
pub struct FrameDraw<'a> {
    pub view: &'a View,
    /// Hand coordinates → display frame.
    pub model: Mat4,
    /// Bounds of the posed skin, display frame.
    pub bounds: (Vec3, Vec3),
    pub ball: Option<Ball>,
    /// Pixels of the drawing buffer per CSS pixel.
    pub pixel_ratio: f32,
}

/// The WebGL2 renderer of one canvas.
pub struct Renderer {
    gl: Gl,
    skin: Prog,
    shadow: Prog,
    bg: Prog,
    ground: Prog,
    kinds: [Prog; 4],
    vao: WebGlVertexArrayObject,
    pos_buf: WebGlBuffer,
    nrm_buf: WebGlBuffer,
    idx_buf: WebGlBuffer,
    index_count: i32,
    vertex_floats: usize,
    ground_vao: WebGlVertexArrayObject,
    empty_vao: WebGlVertexArrayObject,
    ball_vao: WebGlVertexArrayObject,
    ball_index_count: i32,
    layers: [[Slot; 4]; 2],
    albedo: [f32; 3],
    ball_albedo: [f32; 3],
}

fn err(e: impl Into<String>) -> JsValue {
    JsValue::from(js_sys::Error::new(&e.into()))
}

impl Renderer {
    /// A renderer on `canvas`'s WebGL2 context.
    pub fn new(canvas: &HtmlCanvasElement) -> Result<Renderer, JsValue> {
        let attrs = web_sys::WebGlContextAttributes::new();
        attrs.set_antialias(true);
        attrs.set_alpha(false);
        attrs.set_stencil(true);
        attrs.set_depth(true);
        // Kept so tests (and "save image") can read what is on screen.
        attrs.set_preserve_drawing_buffer(true);
        let context = canvas
            .get_context_with_context_options("webgl2", &attrs)?
            .ok_or_else(|| err("this canvas gives no WebGL2 context: it already has another kind (2d or webgl), or the browser has no WebGL2"))?;
        // `getContext("webgl2")` gives a WebGL2 context or null; one of an
        // iframe's canvas is of that window's class, not an instance of ours.
        let gl: Gl = context.unchecked_into();
        let p = |vs: &str, fs: &str| program(&gl, vs, fs).map_err(err);
        let skin = p(HAND_VS, HAND_FS)?;
        let shadow = p(HAND_VS, SHADOW_FS)?;
        let bg = p(BG_VS, BG_FS)?;
        let ground = p(GROUND_VS, GROUND_FS)?;
        let kinds = [
            p(SPHERE_VS, SPHERE_FS)?,
            p(DISC_VS, DISC_FS)?,
            p(LINE_VS, LINE_FS)?,
            p(POINT_VS, POINT_FS)?,
        ];
        let vao_new = || {
            gl.create_vertex_array()
                .ok_or_else(|| err("out of WebGL objects"))
        };
        let buf_new = || {
            gl.create_buffer()
                .ok_or_else(|| err("out of WebGL objects"))
        };

        let vao = vao_new()?;
        let (pos_buf, nrm_buf, idx_buf) = (buf_new()?, buf_new()?, buf_new()?);
        gl.bind_vertex_array(Some(&vao));
        for (loc, b) in [(0, &pos_buf), (1, &nrm_buf)] {
            gl.bind_buffer(Gl::ARRAY_BUFFER, Some(b));
            gl.enable_vertex_attrib_array(loc);
            gl.vertex_attrib_pointer_with_i32(loc, 3, Gl::FLOAT, false, 0, 0);
        }
        gl.bind_buffer(Gl::ELEMENT_ARRAY_BUFFER, Some(&idx_buf));
        gl.bind_vertex_array(None);

        let ground_vao = vao_new()?;
        gl.bind_vertex_array(Some(&ground_vao));
        let quad = buf_new()?;
        gl.bind_buffer(Gl::ARRAY_BUFFER, Some(&quad));
        let q = [-1.0f32, -1.0, 1.0, -1.0, -1.0, 1.0, 1.0, 1.0];
        gl.buffer_data_with_array_buffer_view(
            Gl::ARRAY_BUFFER,
            &js_sys::Float32Array::from(&q[..]),
            Gl::STATIC_DRAW,
        );
        gl.enable_vertex_attrib_array(0);
        gl.vertex_attrib_pointer_with_i32(0, 2, Gl::FLOAT, false, 0, 0);
        gl.bind_vertex_array(None);
        let empty_vao = vao_new()?;

        let (bp, bi) = uv_sphere(48, 24);
        let ball_vao = vao_new()?;
        gl.bind_vertex_array(Some(&ball_vao));
        let ball_buf = buf_new()?;
        gl.bind_buffer(Gl::ARRAY_BUFFER, Some(&ball_buf));
        gl.buffer_data_with_array_buffer_view(
            Gl::ARRAY_BUFFER,
            &js_sys::Float32Array::from(&bp[..]),
            Gl::STATIC_DRAW,
        );
        for loc in [0, 1] {
            // A unit sphere's normals are its positions.
            gl.enable_vertex_attrib_array(loc);
            gl.vertex_attrib_pointer_with_i32(loc, 3, Gl::FLOAT, false, 0, 0);
        }
        let ball_idx = buf_new()?;
        gl.bind_buffer(Gl::ELEMENT_ARRAY_BUFFER, Some(&ball_idx));
        gl.buffer_data_with_array_buffer_view(
            Gl::ELEMENT_ARRAY_BUFFER,
            &js_sys::Uint32Array::from(&bi[..]),
            Gl::STATIC_DRAW,
        );
        gl.bind_vertex_array(None);

        let slot = || -> Result<[Slot; 4], JsValue> {
            let mut out = Vec::new();
            for (stride, sizes) in KINDS {
                let vao = vao_new()?;
                let buf = buf_new()?;
                gl.bind_vertex_array(Some(&vao));
                gl.bind_buffer(Gl::ARRAY_BUFFER, Some(&buf));
                let mut offset = 0;
                for (loc, &n) in sizes.iter().enumerate() {
                    let loc = loc as u32;
                    gl.enable_vertex_attrib_array(loc);
                    gl.vertex_attrib_pointer_with_i32(
                        loc,
                        n,
                        Gl::FLOAT,
                        false,
                        (stride * 4) as i32,
                        offset * 4,
                    );
                    gl.vertex_attrib_divisor(loc, 1);
                    offset += n;
                }
                gl.bind_vertex_array(None);
                out.push(Slot {
                    vao,
                    buf,
                    count: 0,
                    capacity: 0,
                });
            }
            out.try_into().map_err(|_| err("overlay slots"))
        };
        let layers = [slot()?, slot()?];
        let lin = |c: [f32; 3]| c.map(srgb_to_linear);
        Ok(Renderer {
            gl,
            skin,
            shadow,
            bg,
            ground,
            kinds,
            vao,
            pos_buf,
            nrm_buf,
            idx_buf,
            index_count: 0,
            vertex_floats: 0,
            ground_vao,
            empty_vao,
            ball_vao,
            ball_index_count: bi.len() as i32,
            layers,
            albedo: lin([0.86, 0.6, 0.47]),
            ball_albedo: lin([0.42, 0.58, 0.8]),
        })
    }

    /// Clears the canvas to the backdrop's colour, so nothing that looks
    /// interactive stays on it. The context is kept, for a next viewer on
    /// the same canvas.
    pub fn blank(&self) {
        let gl = &self.gl;
        gl.viewport(0, 0, gl.drawing_buffer_width(), gl.drawing_buffer_height());
        gl.clear_color(0.8, 0.83, 0.86, 1.0);
        gl.clear(Gl::COLOR_BUFFER_BIT | Gl::DEPTH_BUFFER_BIT | Gl::STENCIL_BUFFER_BIT);
    }

    /// Whether the context is gone (the GPU was reset); nothing draws then.
    pub fn is_lost(&self) -> bool {
        self.gl.is_context_lost()
    }

    /// New topology: the triangle indices, then the vertices.
    pub fn set_mesh(&mut self, indices: &[u32], positions: &[f32], normals: &[f32]) {
        let gl = &self.gl;
        gl.bind_vertex_array(None);
        gl.bind_buffer(Gl::ELEMENT_ARRAY_BUFFER, Some(&self.idx_buf));
        gl.buffer_data_with_array_buffer_view(
            Gl::ELEMENT_ARRAY_BUFFER,
            &u32_view(indices),
            Gl::STATIC_DRAW,
        );
        self.index_count = indices.len() as i32;
        self.vertex_floats = 0;
        self.set_vertices(positions, normals);
    }

    /// Same topology, new pose. Copies straight out of wasm memory.
    pub fn set_vertices(&mut self, positions: &[f32], normals: &[f32]) {
        let gl = &self.gl;
        let same = self.vertex_floats == positions.len();
        for (buf, data) in [(&self.pos_buf, positions), (&self.nrm_buf, normals)] {
            gl.bind_buffer(Gl::ARRAY_BUFFER, Some(buf));
            if same {
                gl.buffer_sub_data_with_i32_and_array_buffer_view(
                    Gl::ARRAY_BUFFER,
                    0,
                    &f32_view(data),
                );
            } else {
                gl.buffer_data_with_array_buffer_view(
                    Gl::ARRAY_BUFFER,
                    &f32_view(data),
                    Gl::DYNAMIC_DRAW,
                );
            }
        }
        self.vertex_floats = positions.len();
    }

    /// Uploads the overlays.
    pub fn set_overlays(&mut self, o: &Overlays) {
        let gl = &self.gl;
        gl.bind_vertex_array(None);
        for (slots, layer) in self.layers.iter_mut().zip([&o.under, &o.top]) {
            let data: [&[f32]; 4] = [&layer.spheres, &layer.discs, &layer.lines, &layer.points];
            for ((slot, d), (stride, _)) in slots.iter_mut().zip(data).zip(KINDS) {
                slot.count = (d.len() / stride) as i32;
                if d.is_empty() {
                    continue;
                }
                gl.bind_buffer(Gl::ARRAY_BUFFER, Some(&slot.buf));
                if d.len() <= slot.capacity {
                    gl.buffer_sub_data_with_i32_and_array_buffer_view(
                        Gl::ARRAY_BUFFER,
                        0,
                        &f32_view(d),
                    );
                } else {
                    gl.buffer_data_with_array_buffer_view(
                        Gl::ARRAY_BUFFER,
                        &f32_view(d),
                        Gl::DYNAMIC_DRAW,
                    );
                    slot.capacity = d.len();
                }
            }
        }
    }

    fn mat(&self, p: &Prog, name: &str, m: &Mat4) {
        self.gl
            .uniform_matrix4fv_with_f32_array(p.u(name), false, &m.to_cols_array());
    }

    fn vec3(&self, p: &Prog, name: &str, v: Vec3) {
        self.gl.uniform3f(p.u(name), v.x, v.y, v.z);
    }

    fn draw_layer(&self, li: usize, f: &FrameDraw<'_>, key_dir: Vec3, w: i32, h: i32) {
        let gl = &self.gl;
        let slots = &self.layers[li];
        let v = f.view;
        for (k, slot) in slots.iter().enumerate() {
            if slot.count == 0 {
                continue;
            }
            let p = &self.kinds[k];
            gl.use_program(Some(&p.p));
            match k {
                0 => {
                    self.mat(p, "uModelView", &(v.view * f.model));
                    self.mat(p, "uProj", &v.proj);
                    self.vec3(
                        p,
                        "uLight",
                        v.view.transform_vector3(key_dir).normalize_or_zero(),
                    );
                }
                _ => {
                    self.mat(p, "uViewProj", &v.view_proj);
                    self.mat(p, "uModel", &f.model);
                    gl.uniform2f(p.u("uViewport"), w as f32, h as f32);
                    gl.uniform1f(p.u("uPx"), f.pixel_ratio);
                    gl.uniform1f(p.u("uFade"), 1.0);
                }
            }
            gl.bind_vertex_array(Some(&slot.vao));
            gl.draw_arrays_instanced(Gl::TRIANGLES, 0, 6, slot.count);
        }
    }

    fn ball_model(f: &FrameDraw<'_>) -> Option<(Mat4, f32)> {
        f.ball.map(|b| {
            let m = f.model
                * Mat4::from_scale_rotation_translation(
                    Vec3::splat(b.radius),
                    glam::Quat::IDENTITY,
                    b.center,
                );
            (m, b.radius)
        })
    }

    /// Draws one frame into a drawing buffer of `w` × `h` pixels.
    pub fn draw(&self, f: &FrameDraw<'_>, xray: bool, w: i32, h: i32) {
        let gl = &self.gl;
        let v = f.view;
        let (center, radius) = ((f.bounds.0 + f.bounds.1) * 0.5, v.radius);
        let ball = Self::ball_model(f);
        let mut min_y = f.bounds.0.y;
        if let Some((m, r)) = ball {
            min_y = min_y.min(m.w_axis.y - r);
        }
        let ground_y = min_y - radius * 0.01;
        let contact = Vec3::new(center.x, f.bounds.0.y, center.z);
        let size = (f.bounds.1 - f.bounds.0) * 0.5;
        let contact_size = (size.x.max(radius * 0.15), size.z.max(radius * 0.15));

        // Lights ride with the camera's yaw (a studio rig): key from the
        // upper right front, fill from the left, back light behind.
        let fwd = (v.eye - center) * Vec3::new(1.0, 0.0, 1.0);
        let yaw = fwd.x.atan2(fwd.z);
        let rot = |x: f32, y: f32, z: f32| {
            Vec3::new(
                x * yaw.cos() + z * yaw.sin(),
                y,
                -x * yaw.sin() + z * yaw.cos(),
            )
            .normalize()
        };
        let key_dir = rot(0.55, 0.85, 0.6);
        let fill_dir = rot(-0.8, 0.25, 0.45);
        let back_dir = rot(-0.2, 0.4, -1.0);

        gl.viewport(0, 0, w, h);
        gl.clear_color(0.8, 0.83, 0.86, 1.0);
        gl.clear_stencil(0);
        gl.clear(Gl::COLOR_BUFFER_BIT | Gl::DEPTH_BUFFER_BIT | Gl::STENCIL_BUFFER_BIT);

        gl.disable(Gl::DEPTH_TEST);
        gl.disable(Gl::BLEND);
        gl.use_program(Some(&self.bg.p));
        gl.bind_vertex_array(Some(&self.empty_vao));
        gl.draw_arrays(Gl::TRIANGLES, 0, 3);

        let ground_radius = radius * 2.2;
        let ground_center = Vec3::new(center.x, ground_y, center.z);
        gl.enable(Gl::BLEND);
        gl.blend_func(Gl::SRC_ALPHA, Gl::ONE_MINUS_SRC_ALPHA);
        if v.eye.y > ground_y {
            let g = &self.ground;
            gl.use_program(Some(&g.p));
            self.mat(g, "uViewProj", &v.view_proj);
            self.vec3(g, "uCenter", ground_center);
            gl.uniform1f(g.u("uRadius"), ground_radius);
            self.vec3(g, "uContact", contact);
            gl.uniform2f(g.u("uContactSize"), contact_size.0, contact_size.1);
            gl.bind_vertex_array(Some(&self.ground_vao));
            gl.draw_arrays(Gl::TRIANGLE_STRIP, 0, 4);

            // Planar shadow, each pixel darkened once (stencil).
            if self.index_count > 0 {
                gl.enable(Gl::STENCIL_TEST);
                gl.stencil_func(Gl::EQUAL, 0, 0xff);
                gl.stencil_op(Gl::KEEP, Gl::KEEP, Gl::INCR);
                let s = &self.shadow;
                gl.use_program(Some(&s.p));
                self.mat(s, "uViewProj", &v.view_proj);
                let flat = planar_shadow(key_dir, ground_y + radius * 0.002);
                self.mat(s, "uModel", &(flat * f.model));
                self.vec3(s, "uCenter", ground_center);
                gl.uniform1f(s.u("uRadius"), ground_radius);
                gl.bind_vertex_array(Some(&self.vao));
                gl.draw_elements_with_i32(Gl::TRIANGLES, self.index_count, Gl::UNSIGNED_INT, 0);
                if let Some((m, _)) = ball {
                    self.mat(s, "uModel", &(flat * m));
                    gl.bind_vertex_array(Some(&self.ball_vao));
                    gl.draw_elements_with_i32(
                        Gl::TRIANGLES,
                        self.ball_index_count,
                        Gl::UNSIGNED_INT,
                        0,
                    );
                }
                gl.disable(Gl::STENCIL_TEST);
            }
        }
        gl.disable(Gl::BLEND);

        let s = &self.skin;
        let lit = |model: &Mat4, albedo: [f32; 3], skin: f32, alpha: f32| {
            self.mat(s, "uModel", model);
            gl.uniform3f(s.u("uAlbedo"), albedo[0], albedo[1], albedo[2]);
            gl.uniform1f(s.u("uSkin"), skin);
            gl.uniform1f(s.u("uAlpha"), alpha);
        };
        gl.enable(Gl::DEPTH_TEST);
        gl.depth_func(Gl::LEQUAL);
        gl.use_program(Some(&s.p));
        self.mat(s, "uViewProj", &v.view_proj);
        self.vec3(s, "uEye", v.eye);
        self.vec3(s, "uKeyDir", key_dir);
        self.vec3(s, "uFillDir", fill_dir);
        self.vec3(s, "uBackDir", back_dir);
        gl.uniform1f(s.u("uGroundY"), ground_y);
        if let Some((m, _)) = ball {
            lit(&m, self.ball_albedo, 0.0, 1.0);
            gl.bind_vertex_array(Some(&self.ball_vao));
            gl.draw_elements_with_i32(Gl::TRIANGLES, self.ball_index_count, Gl::UNSIGNED_INT, 0);
        }

        // Overlays inside the hand or lying on it.
        gl.enable(Gl::BLEND);
        gl.blend_func(Gl::SRC_ALPHA, Gl::ONE_MINUS_SRC_ALPHA);
        self.draw_layer(0, f, key_dir, w, h);
        gl.disable(Gl::BLEND);

        if self.index_count > 0 {
            gl.use_program(Some(&s.p));
            gl.bind_vertex_array(Some(&self.vao));
            if xray {
                // Nearest skin only: depth first, then its colour over what
                // is behind it.
                lit(&f.model, self.albedo, 1.0, 0.5);
                gl.color_mask(false, false, false, false);
                gl.draw_elements_with_i32(Gl::TRIANGLES, self.index_count, Gl::UNSIGNED_INT, 0);
                gl.color_mask(true, true, true, true);
                gl.enable(Gl::BLEND);
                gl.blend_func_separate(Gl::SRC_ALPHA, Gl::ONE_MINUS_SRC_ALPHA, Gl::ZERO, Gl::ONE);
                gl.depth_mask(false);
                gl.draw_elements_with_i32(Gl::TRIANGLES, self.index_count, Gl::UNSIGNED_INT, 0);
                gl.depth_mask(true);
                gl.disable(Gl::BLEND);
            } else {
                lit(&f.model, self.albedo, 1.0, 1.0);
                gl.draw_elements_with_i32(Gl::TRIANGLES, self.index_count, Gl::UNSIGNED_INT, 0);
            }
        }

        // Over everything: contacts, handles, the stroke being drawn.
        gl.disable(Gl::DEPTH_TEST);
        gl.enable(Gl::BLEND);
        gl.blend_func_separate(Gl::SRC_ALPHA, Gl::ONE_MINUS_SRC_ALPHA, Gl::ZERO, Gl::ONE);
        self.draw_layer(1, f, key_dir, w, h);
        gl.disable(Gl::BLEND);
        gl.bind_vertex_array(None);
    }
}
