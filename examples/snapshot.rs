//! Renders a posed hand to a PNG with a small software rasteriser (flat
//! Lambert shading, orthographic views), for looking at deformations without
//! a browser. Run:
//! `cargo run --release --example snapshot -- [default|webxr] <preset> <out.png> [fold] [resolve]`
//! (`fold` and `resolve` are 0 or 1, default 1).
use glam::{Mat3, Vec3};
use sweephand::hand::pipeline::Options;
use sweephand::hand::{Hand, Side};

fn crc32(data: &[u8]) -> u32 {
    let mut c = 0xffff_ffffu32;
    for &b in data {
        c ^= b as u32;
        for _ in 0..8 {
            c = if c & 1 != 0 {
                0xedb8_8320 ^ (c >> 1)
            } else {
                c >> 1
            };
        }
    }
    !c
}

fn adler32(data: &[u8]) -> u32 {
    let (mut a, mut b) = (1u32, 0u32);
    for &x in data {
        a = (a + x as u32) % 65521;
        b = (b + a) % 65521;
    }
    (b << 16) | a
}

fn png(w: usize, h: usize, rgb: &[u8]) -> Vec<u8> {
    let mut raw = Vec::new();
    for y in 0..h {
        raw.push(0);
        raw.extend_from_slice(&rgb[y * w * 3..(y + 1) * w * 3]);
    }
    // zlib with stored (uncompressed) deflate blocks.
    let mut z = vec![0x78, 0x01];
    for (i, chunk) in raw.chunks(65535).enumerate() {
        let last = (i + 1) * 65535 >= raw.len();
        z.push(last as u8);
        z.extend_from_slice(&(chunk.len() as u16).to_le_bytes());
        z.extend_from_slice(&(!(chunk.len() as u16)).to_le_bytes());
        z.extend_from_slice(chunk);
    }
    z.extend_from_slice(&adler32(&raw).to_be_bytes());
    let mut out = b"\x89PNG\r\n\x1a\n".to_vec();
    let mut chunk = |kind: &[u8], data: &[u8]| {
        out.extend_from_slice(&(data.len() as u32).to_be_bytes());
        let mut c = kind.to_vec();
        c.extend_from_slice(data);
        out.extend_from_slice(&c);
        out.extend_from_slice(&crc32(&c).to_be_bytes());
    };
    let mut ihdr = Vec::new();
    ihdr.extend_from_slice(&(w as u32).to_be_bytes());
    ihdr.extend_from_slice(&(h as u32).to_be_bytes());
    ihdr.extend_from_slice(&[8, 2, 0, 0, 0]);
    chunk(b"IHDR", &ihdr);
    chunk(b"IDAT", &z);
    chunk(b"IEND", &[]);
    out
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let which = a.get(1).map_or("default", |s| s.as_str());
    let preset = a.get(2).map_or("fist", |s| s.as_str());
    let out = a.get(3).map_or("/tmp/snapshot.png", |s| s.as_str());
    let flag = |i: usize| a.get(i).map_or(1.0, |s| s.parse().unwrap());
    let mut hand = if which == "webxr" {
        Hand::from_glb(
            &std::fs::read(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/tests/fixtures/webxr-generic-hand-right.glb"
            ))
            .unwrap(),
        )
        .unwrap()
    } else {
        Hand::default_hand(Side::Right, 7500).unwrap()
    };
    hand.set_options(Options {
        fold_at_joints: flag(4) != 0.0,
        resolve_collisions: flag(5) != 0.0,
        ..hand.options()
    });
    hand.set_preset(preset).unwrap();
    hand.update();
    let rig = hand.rig().hand;
    // Views in the hand frame: palm side, thumb side, back.
    let (x, y, z) = (rig.x_axis(), rig.y_axis(), rig.z_axis());
    let views = [
        Mat3::from_cols(x, y, z).transpose(),
        Mat3::from_cols(z, y, -x).transpose(),
        Mat3::from_cols((x + z).normalize(), y, (z - x).normalize()).transpose(),
    ];
    let s: usize = std::env::var("SNAP").map_or(256, |v| v.parse().unwrap());
    let (w, h) = (s * 3, s);
    let mut rgb = vec![40u8; w * h * 3];
    let p = hand.deformed();
    let centre = p.iter().copied().sum::<Vec3>() / p.len() as f32;
    let scale = s as f32 / 0.23;
    for (k, view) in views.iter().enumerate() {
        let mut zbuf = vec![f32::NEG_INFINITY; s * s];
        let q: Vec<Vec3> = p.iter().map(|&v| *view * (v - centre)).collect();
        for t in hand.indices().chunks(3) {
            let (a, b, c) = (q[t[0] as usize], q[t[1] as usize], q[t[2] as usize]);
            let n = (b - a).cross(c - a).normalize_or_zero();
            let shade = (0.25 + 0.75 * n.dot(Vec3::new(0.3, 0.4, 0.87).normalize()).abs()) * 255.0;
            let colour = if n.z >= 0.0 {
                [shade, shade * 0.8, shade * 0.7]
            } else {
                [shade * 0.5, shade * 0.6, shade]
            };
            let px = |v: Vec3| (v.x * scale + s as f32 / 2.0, s as f32 / 2.0 - v.y * scale);
            let (pa, pb, pc) = (px(a), px(b), px(c));
            let minx = pa.0.min(pb.0).min(pc.0).floor().max(0.0) as usize;
            let maxx = pa.0.max(pb.0).max(pc.0).ceil().min(s as f32 - 1.0) as usize;
            let miny = pa.1.min(pb.1).min(pc.1).floor().max(0.0) as usize;
            let maxy = pa.1.max(pb.1).max(pc.1).ceil().min(s as f32 - 1.0) as usize;
            let area = (pb.0 - pa.0) * (pc.1 - pa.1) - (pc.0 - pa.0) * (pb.1 - pa.1);
            if area.abs() < 1e-9 {
                continue;
            }
            for yy in miny..=maxy {
                for xx in minx..=maxx {
                    let (fx, fy) = (xx as f32 + 0.5, yy as f32 + 0.5);
                    let w0 = ((pb.0 - fx) * (pc.1 - fy) - (pc.0 - fx) * (pb.1 - fy)) / area;
                    let w1 = ((pc.0 - fx) * (pa.1 - fy) - (pa.0 - fx) * (pc.1 - fy)) / area;
                    let w2 = 1.0 - w0 - w1;
                    if w0 < 0.0 || w1 < 0.0 || w2 < 0.0 {
                        continue;
                    }
                    let d = w0 * a.z + w1 * b.z + w2 * c.z;
                    if d > zbuf[yy * s + xx] {
                        zbuf[yy * s + xx] = d;
                        let o = (yy * w + k * s + xx) * 3;
                        for ch in 0..3 {
                            rgb[o + ch] = colour[ch].min(255.0) as u8;
                        }
                    }
                }
            }
        }
    }
    std::fs::write(out, png(w, h, &rgb)).unwrap();
    println!("wrote {out}");
}
