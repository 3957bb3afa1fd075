//! Random sequences of API calls on one hand (DOFs, presets, options,
//! methods, palm lines, objects, grasps, trackers, state round trips,
//! updates): errors are fine, panics are not, and every update leaves
//! finite positions and normals.
#![no_main]
use std::sync::OnceLock;

use libfuzzer_sys::fuzz_target;
use sweephand::hand::pipeline::Options;
use sweephand::hand::stages::collide::Settings;
use sweephand::hand::stages::collide::Shape;
use sweephand::hand::baseline::skinning::Method;
use sweephand::hand::{Hand, Side};

fn hand() -> &'static Hand {
    static H: OnceLock<Hand> = OnceLock::new();
    H.get_or_init(|| Hand::default_hand(Side::Left, 1000).expect("default hand"))
}

/// Reads the input as a stream of small values.
struct Bytes<'a>(&'a [u8]);

impl Bytes<'_> {
    fn u8(&mut self) -> Option<u8> {
        let (&b, rest) = self.0.split_first()?;
        self.0 = rest;
        Some(b)
    }
    /// Any f32, NaN and infinities included.
    fn f32(&mut self) -> Option<f32> {
        let mut b = [0u8; 4];
        for x in &mut b {
            *x = self.u8()?;
        }
        Some(f32::from_le_bytes(b))
    }
    /// A float in a sensible range most of the time, anything sometimes.
    fn num(&mut self, scale: f32) -> Option<f32> {
        let k = self.u8()?;
        if k < 16 {
            self.f32()
        } else {
            Some((f32::from(self.u8()?) / 255.0 - 0.5) * 2.0 * scale)
        }
    }
    fn vec3(&mut self, scale: f32) -> Option<glam::Vec3> {
        Some(glam::Vec3::new(self.num(scale)?, self.num(scale)?, self.num(scale)?))
    }
}


fuzz_target!(|data: &[u8]| {
    let mut h = hand().clone();
    let names: Vec<&str> = Hand::dof_names().collect();
    let presets = Hand::preset_names();
    let mut b = Bytes(data);
    let mut ops = 0;
    while let Some(op) = b.u8() {
        ops += 1;
        if ops > 64 {
            break;
        }
        let r: Option<()> = (|| {
            match op % 16 {
                0 => {
                    let i = b.u8()? as usize % (names.len() + 1);
                    let name = names.get(i).copied().unwrap_or("index.mcp.flx");
                    let _ = h.set_angle(name, b.num(4.0)?);
                }
                1 => {
                    let i = b.u8()? as usize % (presets.len() + 1);
                    let _ = h.set_preset(presets.get(i).copied().unwrap_or("fists"));
                }
                2 => {
                    let (o, s) = (h.options(), h.collision_settings());
                    let x = b.num(0.2)?;
                    match b.u8()? % 5 {
                        0 => h.set_options(Options { palm_surface: x != 0.0, ..o }),
                        1 => h.set_options(Options { fold_at_joints: x != 0.0, ..o }),
                        2 => h.set_options(Options { resolve_collisions: x != 0.0, ..o }),
                        3 => { let _ = h.set_collision_settings(Settings { sphere_spacing: x, ..s }); }
                        _ => { let _ = h.set_collision_settings(Settings { plane_step: x, ..s }); }
                    }
                }
                3 => h.set_method(Method::ALL[b.u8()? as usize % 3]),
                4 => {
                    let n = b.u8()? as usize % 12;
                    let mut uv = Vec::new();
                    for _ in 0..2 * n {
                        uv.push(b.num(1.5)? + 0.5);
                    }
                    let _ = h.add_palm_line(&uv, b.num(0.02)?, b.num(0.01)?);
                }
                5 => {
                    let _ = h.remove_palm_line(u32::from(b.u8()?));
                }
                6 => h.clear_palm_lines(),
                7 => {
                    let c = b.vec3(0.2)?;
                    let _ = h.add_object(Shape::Sphere { center: c, radius: b.num(0.1)? });
                }
                8 => {
                    let (p, n) = (b.vec3(0.2)?, b.vec3(1.0)?);
                    let _ = h.add_object(Shape::Plane { point: p, normal: n });
                }
                9 => {
                    let (p, q) = (b.vec3(0.2)?, b.vec3(0.2)?);
                    let _ = h.add_object(Shape::Capsule { a: p, b: q, radius: b.num(0.05)? });
                }
                10 => {
                    let id = u32::from(b.u8()? % 8);
                    let _ = h.move_object(id, b.vec3(0.2)?);
                }
                11 => {
                    let id = u32::from(b.u8()? % 8);
                    if b.u8()? % 2 == 0 {
                        let _ = h.remove_object(id);
                    } else {
                        let _ = h.grasp(id);
                    }
                }
                12 => {
                    let mut pts = Vec::new();
                    for _ in 0..63 {
                        pts.push(b.num(0.2)?);
                    }
                    let _ = h.set_from_landmarks(&pts, None);
                }
                13 => {
                    let s = h.encode_state();
                    h.decode_state(&s).expect("a hand's own state decodes");
                }
                14 => {
                    let _ = h.pick_palm(b.vec3(0.3)?, b.vec3(1.0)?);
                }
                _ => {
                    h.update();
                    assert!(h.positions().iter().all(|x| x.is_finite()), "non-finite positions");
                    assert!(h.normals().iter().all(|x| x.is_finite()), "non-finite normals");
                }
            }
            Some(())
        })();
        if r.is_none() {
            break;
        }
    }
    h.update();
    assert!(h.positions().iter().all(|x| x.is_finite()), "non-finite positions");
});
