//! The viewer's orbit camera and the display frame: pure math, no browser.
//!
//! The hand is shown in a *display* frame: a rigid transform stands it up
//! (wrist at the origin, fingers along +Y, palm toward +Z), whatever frame a
//! file came in. The camera orbits a target in that frame.

use glam::{Mat4, Vec2, Vec3, Vec4Swizzles};

use crate::hand::{JointId, Side};

/// Vertical field of view, radians.
pub const FOV_Y: f32 = 0.61; // 35°

const MIN_PITCH: f32 = -80.0 * std::f32::consts::PI / 180.0;
const MAX_PITCH: f32 = 85.0 * std::f32::consts::PI / 180.0;

/// The rigid transform that stands a hand up for display, from its 25 posed
/// joints (x, y, z each, WebXR order): wrist at the origin, wrist → middle
/// knuckle along +Y, the knuckles across +X on a right hand (−X on a left
/// one), so the palm faces +Z. `None` when the joints give no usable frame.
#[must_use]
pub fn upright_frame(joints: &[f32], side: Side) -> Option<Mat4> {
    if joints.len() < 75 {
        return None;
    }
    let j = |id: JointId| Vec3::from_slice(&joints[3 * id.index()..3 * id.index() + 3]);
    let wrist = j(JointId::Wrist);
    let up = j(JointId::MiddleMcp) - wrist;
    let mut across = j(JointId::IndexMcp) - j(JointId::LittleMcp);
    if side == Side::Left {
        across = -across;
    }
    if !up.is_finite() || !across.is_finite() || up.length() < 1e-6 {
        return None;
    }
    let y = up.normalize();
    let x_raw = across - y * across.dot(y);
    if x_raw.length() < 1e-6 {
        return None;
    }
    let x = x_raw.normalize();
    let z = x.cross(y);
    // Rows of the rotation are the hand's axes; then the wrist goes to 0.
    let r = Mat4::from_cols(
        glam::Vec4::new(x.x, y.x, z.x, 0.0),
        glam::Vec4::new(x.y, y.y, z.y, 0.0),
        glam::Vec4::new(x.z, y.z, z.z, 0.0),
        glam::Vec4::W,
    );
    let t = r.transform_vector3(-wrist);
    Some(Mat4::from_cols(r.x_axis, r.y_axis, r.z_axis, t.extend(1.0)))
}

/// Axis-aligned bounds of xyz points, NaNs skipped; `None` when empty.
#[must_use]
pub fn bounds(points: impl Iterator<Item = Vec3>) -> Option<(Vec3, Vec3)> {
    let mut lo = Vec3::splat(f32::INFINITY);
    let mut hi = Vec3::splat(f32::NEG_INFINITY);
    for p in points.filter(|p| p.is_finite()) {
        lo = lo.min(p);
        hi = hi.max(p);
    }
    (lo.x <= hi.x).then_some((lo, hi))
}

/// An orbit camera: yaw and pitch around a target, a zoom factor on the
/// distance that fits the framed sphere, and a pan of the target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Around +Y, radians; 0 looks along −Z (from +Z).
    pub yaw: f32,
    /// Above the horizon, radians.
    pub pitch: f32,
    /// Distance factor: 1 fits the framed sphere; < 1 is closer.
    pub zoom: f32,
    /// Offset of the target from the framed centre, display frame.
    pub pan: Vec3,
    center: Vec3,
    radius: f32,
    home: (f32, f32),
}

impl Default for Camera {
    fn default() -> Self {
        Camera {
            yaw: 0.0,
            pitch: 0.0,
            zoom: 1.0,
            pan: Vec3::ZERO,
            center: Vec3::ZERO,
            radius: 0.1,
            home: (0.0, 0.0),
        }
    }
}

/// Where the camera is, for one drawing-buffer size.
#[derive(Debug, Clone, Copy)]
pub struct View {
    /// Eye position, display frame.
    pub eye: Vec3,
    /// World (display) → eye.
    pub view: Mat4,
    /// Eye → clip.
    pub proj: Mat4,
    /// `proj * view`.
    pub view_proj: Mat4,
    /// The canvas size in CSS pixels.
    pub size: Vec2,
    /// Framed radius (scales the ground and the clip planes).
    pub radius: f32,
}

impl Camera {
    /// Frames a box (display frame): looks at it from a pleasant
    /// three-quarter angle, from the side of its thinnest horizontal extent.
    pub fn frame(&mut self, lo: Vec3, hi: Vec3) {
        let ext = hi - lo;
        let upright = ext.y >= ext.x.max(ext.z) * 0.8;
        let base = if ext.z <= ext.x {
            0.0
        } else {
            90f32.to_radians()
        };
        self.home = (
            base + 22f32.to_radians(),
            if upright { 14f32 } else { 38f32 }.to_radians(),
        );
        self.center = (lo + hi) * 0.5;
        self.radius = (ext.length() * 0.5).max(0.01);
        self.reset();
    }

    /// Back to the framed view.
    pub fn reset(&mut self) {
        self.yaw = self.home.0;
        self.pitch = self.home.1;
        self.zoom = 1.0;
        self.pan = Vec3::ZERO;
    }

    /// The framed centre and radius.
    #[must_use]
    pub fn framed(&self) -> (Vec3, f32) {
        (self.center, self.radius)
    }

    /// Turns the camera (radians); pitch stays within −80°…85°.
    pub fn orbit(&mut self, d_yaw: f32, d_pitch: f32) {
        if !d_yaw.is_finite() || !d_pitch.is_finite() {
            return;
        }
        self.yaw += d_yaw;
        self.pitch = (self.pitch + d_pitch).clamp(MIN_PITCH, MAX_PITCH);
    }

    /// Multiplies the distance, within 0.2…3.
    pub fn zoom_by(&mut self, factor: f32) {
        if factor.is_finite() && factor > 0.0 {
            self.zoom = (self.zoom * factor).clamp(0.2, 3.0);
        }
    }

    /// Moves the target by a pointer motion of `d` CSS pixels, so that the
    /// point under the pointer follows it.
    pub fn pan_by(&mut self, d: Vec2, view: &View) {
        if !d.is_finite() || view.size.y <= 0.0 {
            return;
        }
        let dist = self.distance(view.size.x / view.size.y);
        let per_px = 2.0 * dist * (FOV_Y * 0.5).tan() / view.size.y;
        let inv = view.view.inverse();
        let right = inv.x_axis.xyz();
        let up = inv.y_axis.xyz();
        self.pan += (-right * d.x + up * d.y) * per_px;
        // Never lose the hand: the target stays within 3 radii.
        self.pan = self.pan.clamp_length_max(self.radius * 3.0);
    }

    /// Looks at `point` (display frame) instead of the framed centre, as
    /// far as a pan may go (3 radii); keeps the turn and the zoom.
    pub fn look_at_point(&mut self, point: Vec3) {
        if point.is_finite() {
            self.pan = (point - self.center).clamp_length_max(self.radius * 3.0);
        }
    }

    fn distance(&self, aspect: f32) -> f32 {
        let fit_y = self.radius / (FOV_Y * 0.5).sin();
        let fov_x = 2.0 * ((FOV_Y * 0.5).tan() * aspect.max(1e-3)).atan();
        let fit_x = self.radius / (fov_x * 0.5).sin();
        fit_y.max(fit_x) * 1.02 * self.zoom
    }

    /// The view for a canvas of `size` CSS pixels.
    #[must_use]
    pub fn view(&self, size: Vec2) -> View {
        let size = size.max(Vec2::ONE);
        let aspect = size.x / size.y;
        let dist = self.distance(aspect);
        let target = self.center + self.pan;
        let eye = target
            + dist
                * Vec3::new(
                    self.pitch.cos() * self.yaw.sin(),
                    self.pitch.sin(),
                    self.pitch.cos() * self.yaw.cos(),
                );
        let near = (dist - self.radius * 4.0).max(dist * 0.02);
        let far = dist + self.radius * 8.0;
        let proj = perspective(FOV_Y, aspect, near, far);
        let view = look_at(eye, target, Vec3::Y);
        View {
            eye,
            view,
            proj,
            view_proj: proj * view,
            size,
            radius: self.radius,
        }
    }
}

/// OpenGL's perspective projection (right-handed, clip z in −1…1).
fn perspective(fov_y: f32, aspect: f32, near: f32, far: f32) -> Mat4 {
    let f = 1.0 / (fov_y * 0.5).tan();
    let nf = 1.0 / (near - far);
    Mat4::from_cols(
        glam::Vec4::new(f / aspect, 0.0, 0.0, 0.0),
        glam::Vec4::new(0.0, f, 0.0, 0.0),
        glam::Vec4::new(0.0, 0.0, (far + near) * nf, -1.0),
        glam::Vec4::new(0.0, 0.0, 2.0 * far * near * nf, 0.0),
    )
}

/// A right-handed view matrix looking from `eye` at `target`.
fn look_at(eye: Vec3, target: Vec3, up: Vec3) -> Mat4 {
    let z = (eye - target).normalize_or(Vec3::Z);
    let x = up.cross(z).normalize_or(Vec3::X);
    let y = z.cross(x);
    Mat4::from_cols(
        glam::Vec4::new(x.x, y.x, z.x, 0.0),
        glam::Vec4::new(x.y, y.y, z.y, 0.0),
        glam::Vec4::new(x.z, y.z, z.z, 0.0),
        glam::Vec4::new(-x.dot(eye), -y.dot(eye), -z.dot(eye), 1.0),
    )
}

impl View {
    /// Where a display-frame point shows, in CSS pixels from the canvas'
    /// top-left corner, and its depth (NDC z); `None` behind the eye.
    #[must_use]
    pub fn project(&self, p: Vec3) -> Option<(Vec2, f32)> {
        let c = self.view_proj * p.extend(1.0);
        if c.w <= 1e-9 || !c.is_finite() {
            return None;
        }
        let ndc = c.xyz() / c.w;
        Some((
            Vec2::new(
                (ndc.x + 1.0) * 0.5 * self.size.x,
                (1.0 - ndc.y) * 0.5 * self.size.y,
            ),
            ndc.z,
        ))
    }

    /// The ray through a CSS pixel: origin (the eye) and unit direction,
    /// display frame.
    #[must_use]
    pub fn ray(&self, px: Vec2) -> (Vec3, Vec3) {
        let ndc = Vec2::new(
            px.x / self.size.x * 2.0 - 1.0,
            1.0 - px.y / self.size.y * 2.0,
        );
        let inv = self.view_proj.inverse();
        let far = inv.project_point3(ndc.extend(1.0));
        (self.eye, (far - self.eye).normalize_or_zero())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn framed() -> Camera {
        let mut c = Camera::default();
        c.frame(Vec3::new(-0.05, 0.0, -0.02), Vec3::new(0.05, 0.2, 0.02));
        c
    }

    #[test]
    fn project_and_ray_agree() {
        let c = framed();
        let v = c.view(Vec2::new(800.0, 500.0));
        let p = Vec3::new(0.01, 0.12, 0.005);
        let (px, _) = v.project(p).unwrap();
        let (o, d) = v.ray(px);
        // p lies on the ray through its own pixel.
        let along = (p - o).dot(d);
        assert!((o + d * along - p).length() < 1e-5);
        // The framed centre shows in the middle of the canvas.
        let (mid, _) = v.project(Vec3::new(0.0, 0.1, 0.0)).unwrap();
        assert!((mid - Vec2::new(400.0, 250.0)).length() < 0.5, "{mid}");
    }

    #[test]
    fn the_framed_box_fits_the_canvas() {
        for size in [Vec2::new(800.0, 500.0), Vec2::new(400.0, 900.0)] {
            let v = framed().view(size);
            for corner in 0..8 {
                let p = Vec3::new(
                    if corner & 1 == 0 { -0.05 } else { 0.05 },
                    if corner & 2 == 0 { 0.0 } else { 0.2 },
                    if corner & 4 == 0 { -0.02 } else { 0.02 },
                );
                let (px, z) = v.project(p).unwrap();
                assert!(
                    px.x > 0.0 && px.x < size.x && px.y > 0.0 && px.y < size.y,
                    "{px} in {size}"
                );
                assert!(z > -1.0 && z < 1.0);
            }
        }
    }

    #[test]
    fn pan_moves_the_scene_with_the_pointer() {
        let mut c = framed();
        let size = Vec2::new(800.0, 500.0);
        let p = Vec3::new(0.0, 0.1, 0.0);
        let before = c.view(size).project(p).unwrap().0;
        let v = c.view(size);
        c.pan_by(Vec2::new(30.0, -20.0), &v);
        let after = c.view(size).project(p).unwrap().0;
        assert!(
            (after - before - Vec2::new(30.0, -20.0)).length() < 1.0,
            "{before} → {after}"
        );
    }

    #[test]
    fn looking_at_a_point_puts_it_in_the_middle_of_the_view() {
        let mut c = framed();
        c.orbit(0.4, 0.2);
        c.zoom_by(0.4);
        let size = Vec2::new(800.0, 500.0);
        let p = Vec3::new(0.02, 0.15, -0.01);
        c.look_at_point(p);
        let px = c.view(size).project(p).unwrap().0;
        assert!((px - size * 0.5).length() < 0.5, "{px}");
        // Not beyond three radii, and a NaN changes nothing.
        c.look_at_point(Vec3::new(10.0, 0.0, 0.0));
        assert!(c.pan.length() <= c.framed().1 * 3.0 + 1e-6);
        let before = c.pan;
        c.look_at_point(Vec3::NAN);
        assert_eq!(c.pan, before);
    }

    #[test]
    fn orbit_clamps_pitch_and_ignores_nan() {
        let mut c = framed();
        c.orbit(0.0, 10.0);
        assert!((c.pitch - MAX_PITCH).abs() < 1e-6);
        let before = c;
        c.orbit(f32::NAN, 0.1);
        c.zoom_by(f32::INFINITY);
        assert_eq!(c, before);
    }

    #[test]
    fn upright_frame_stands_a_lying_hand_up() {
        // A right hand lying palm down: fingers along −Z, thumb toward −X.
        let mut joints = [0.0f32; 75];
        let mut put = |id: JointId, p: Vec3| {
            joints[3 * id.index()..3 * id.index() + 3].copy_from_slice(&p.to_array())
        };
        put(JointId::Wrist, Vec3::new(0.2, 1.0, 0.0));
        put(JointId::MiddleMcp, Vec3::new(0.2, 1.0, -0.09));
        put(JointId::IndexMcp, Vec3::new(0.18, 1.0, -0.085));
        put(JointId::LittleMcp, Vec3::new(0.24, 1.0, -0.08));
        let m = upright_frame(&joints, Side::Right).unwrap();
        let mcp = m.transform_point3(Vec3::new(0.2, 1.0, -0.09));
        assert!((mcp - Vec3::new(0.0, 0.09, 0.0)).length() < 1e-5, "{mcp}");
        let index = m.transform_point3(Vec3::new(0.18, 1.0, -0.085));
        assert!(index.x > 0.0);
        assert!(upright_frame(&joints[..60], Side::Right).is_none());
    }
}
