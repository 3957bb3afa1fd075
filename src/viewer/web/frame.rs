//! A viewer's animation frame: the preset animation's step, the drawing
//! buffer's size, the hand's update, the overlays and the draw.

use glam::{Mat4, Vec2, Vec3};
use web_sys::HtmlCanvasElement;

use super::input::{Gesture, Mode};
use super::{now_ms, ViewerState};
use crate::hand::Hand;
use crate::viewer::camera::{bounds, upright_frame, View};
use crate::viewer::gl::FrameDraw;
use crate::viewer::pose::all_limits;
use crate::viewer::scene::{self, Pointer};

/// A canvas that CSS does not size shows at its attribute size; the viewer
/// changes the attributes (the drawing buffer), so it first fixes that size
/// in the canvas' style, or the canvas would grow with every frame on a
/// high-density screen.
pub(super) fn lock_attribute_size(canvas: &HtmlCanvasElement) {
    let Some(style) = web_sys::window().and_then(|w| w.get_computed_style(canvas).ok().flatten())
    else {
        return;
    };
    let px = |name: &str| {
        style
            .get_property_value(name)
            .ok()
            .and_then(|v| v.trim_end_matches("px").parse::<f32>().ok())
    };
    let (Some(w), Some(h)) = (px("width"), px("height")) else {
        return;
    };
    let inline = canvas.style();
    let unset = |name: &str| {
        inline
            .get_property_value(name)
            .map_or(true, |v| v.is_empty())
    };
    if (w - canvas.width() as f32).abs() < 0.5 && unset("width") {
        let _ = inline.set_property("width", &format!("{w}px"));
    }
    if (h - canvas.height() as f32).abs() < 0.5 && unset("height") {
        let _ = inline.set_property("height", &format!("{h}px"));
    }
}

impl ViewerState {
    /// The hand shown, for reading.
    pub(super) fn hand(&self) -> std::cell::Ref<'_, Hand> {
        self.shared.get()
    }

    /// The camera's view of the canvas' content box.
    pub(super) fn view(&self) -> View {
        self.camera.view(self.size)
    }

    /// The hand's display transform, from its current joints.
    pub(super) fn reframe(&mut self) {
        let hand = self.shared.get();
        self.model = upright_frame(hand.joint_positions(), hand.side()).unwrap_or(Mat4::IDENTITY);
        self.limits = all_limits(&hand);
        drop(hand);
        self.framed = false;
    }

    /// The canvas' padding (left, top, right, bottom), CSS px.
    fn read_padding(&self) -> [f32; 4] {
        let Some(style) =
            web_sys::window().and_then(|w| w.get_computed_style(&self.canvas).ok().flatten())
        else {
            return [0.0; 4];
        };
        let px = |side: &str| {
            style
                .get_property_value(&format!("padding-{side}"))
                .ok()
                .and_then(|v| v.trim_end_matches("px").parse::<f32>().ok())
                .unwrap_or(0.0)
        };
        [px("left"), px("top"), px("right"), px("bottom")]
    }

    /// The drawing buffer follows the canvas' content box (CSS size less
    /// padding) times the device pixel ratio.
    fn measure(&mut self) {
        if self.restyle {
            self.padding = self.read_padding();
            self.restyle = false;
        }
        let pad = self.padding;
        self.pad = Vec2::new(pad[0], pad[1]);
        let w = (self.canvas.client_width() as f32 - pad[0] - pad[2]).max(1.0);
        let h = (self.canvas.client_height() as f32 - pad[1] - pad[3]).max(1.0);
        let dpr = web_sys::window()
            .map_or(1.0, |w| w.device_pixel_ratio())
            .clamp(0.5, 3.0) as f32;
        let (bw, bh) = ((w * dpr).round() as u32, (h * dpr).round() as u32);
        if self.canvas.width() != bw || self.canvas.height() != bh {
            self.canvas.set_width(bw);
            self.canvas.set_height(bh);
            self.draw_dirty = true;
        }
        if self.size != Vec2::new(w, h) || self.pixel_ratio != dpr {
            self.size = Vec2::new(w, h);
            self.pixel_ratio = dpr;
            self.draw_dirty = true;
        }
    }

    /// One animation frame. Returns whether another is needed and whether
    /// the hand changed (for `onChange`).
    pub(super) fn frame(&mut self, now: f64) -> (bool, bool) {
        let mut again = false;
        if let Some(t) = self.tween {
            let (pose, done) = t.at(now / 1000.0);
            // Tween poses are within the limits and finite.
            let _ = self.shared.get_mut_quiet().set_angles(&pose);
            // Other viewers of the hand draw every step; the last one is an
            // ordinary change, which they may record.
            if done {
                self.shared.touch();
            } else {
                self.shared.touch_tween();
            }
            self.seen = None;
            if done {
                self.tween = None;
            } else {
                again = true;
            }
        }
        self.measure();
        let mut changed = false;
        if self.seen != Some(self.shared.revision()) || self.mesh_dirty {
            let t0 = now_ms();
            self.shared.get_mut_quiet().update();
            self.update_ms = now_ms() - t0;
            self.seen = Some(self.shared.revision());
            let hand = self.shared.get();
            if self.mesh_dirty {
                self.renderer
                    .set_mesh(hand.indices(), hand.positions(), hand.normals());
            } else {
                self.renderer.set_vertices(hand.positions(), hand.normals());
            }
            let model = self.model;
            self.bounds = bounds(hand.deformed().iter().map(|p| model.transform_point3(*p)))
                .unwrap_or((Vec3::splat(-0.1), Vec3::splat(0.1)));
            drop(hand);
            if !self.framed {
                self.camera.frame(self.bounds.0, self.bounds.1);
                self.framed = true;
            }
            self.mesh_dirty = false;
            self.overlays_dirty = true;
            changed = true;
            // A change made through the Hand, not the viewer, is an undo
            // step of its own (nothing is recorded if the state is the same).
            let editing = self.tween.is_some()
                || matches!(self.gesture, Gesture::Joint { .. })
                || self.shared.tweening();
            if !editing && self.recorded != self.shared.revision() {
                self.history.seal();
                self.record(None);
            }
        }
        if self.overlays_dirty {
            let hand = self.shared.get();
            let (hover, active) = match self.gesture {
                Gesture::Joint { handle, .. } => (None, Some(handle)),
                _ => (self.hover, None),
            };
            let ptr = Pointer {
                hover,
                active,
                stroke: &self.stroke,
                sketching: self.mode == Mode::Sketch,
            };
            scene::build(&hand, &self.shown, &self.handles, &ptr, &mut self.overlays);
            drop(hand);
            self.renderer.set_overlays(&self.overlays);
            self.overlays_dirty = false;
            self.draw_dirty = true;
        }
        if self.draw_dirty && !self.renderer.is_lost() {
            let view = self.view();
            let f = FrameDraw {
                view: &view,
                model: self.model,
                bounds: self.bounds,
                ball: self.ball.as_ref().map(|b| b.ball),
                pixel_ratio: self.pixel_ratio,
            };
            self.renderer.draw(
                &f,
                self.overlays.xray,
                self.canvas.width() as i32,
                self.canvas.height() as i32,
            );
            self.frames += 1;
            self.draw_dirty = false;
        }
        (again, changed || std::mem::take(&mut self.notify))
    }
}
