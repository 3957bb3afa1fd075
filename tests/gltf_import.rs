//! Importing rigged glTF 2.0 binary hands: the WebXR generic hand as it is,
//! synthetic rigs built from it under other naming conventions, units and
//! armature transforms, and broken files (which must fail with a clear
//! message and never panic).

#[path = "common/glb.rs"]
mod glb;

use glam::{Mat4, Quat, Vec2, Vec3};
use sweephand::hand::io::gltf_import::{import_glb, ImportedHand};
use sweephand::hand::{HandError, JointId, Side};

const WEBXR: &[u8] = include_bytes!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/fixtures/webxr-generic-hand-right.glb"
));

// ---------------------------------------------------------------------------
// The WebXR hand, read independently with the gltf crate's own reader.
// ---------------------------------------------------------------------------

struct Source {
    positions: Vec<Vec3>,
    indices: Vec<u32>,
    uvs: Vec<Vec2>,
    joints: Vec<[u16; 4]>,
    weights: Vec<[f32; 4]>,
    /// Bind transforms (inverse of the IBMs), indexed by `JointId`.
    bind: Vec<Mat4>,
    /// `G_j · IBM_j` for every joint.
    node_times_ibm: Vec<Mat4>,
}

fn source() -> Source {
    let g = gltf::Gltf::from_slice(WEBXR).expect("the WebXR hand parses");
    let blob = g.blob.as_deref().expect("BIN chunk");
    let prim = g.meshes().next().unwrap().primitives().next().unwrap();
    let r = prim.reader(|_| Some(blob));
    let skin = g.skins().next().unwrap();
    let ibms: Vec<Mat4> = skin
        .reader(|_| Some(blob))
        .read_inverse_bind_matrices()
        .unwrap()
        .map(|m| Mat4::from_cols_array_2d(&m))
        .collect();
    let names: Vec<&str> = skin.joints().map(|j| j.name().unwrap()).collect();
    let expected: Vec<&str> = JointId::ALL.iter().map(|j| j.webxr_name()).collect();
    assert_eq!(
        names, expected,
        "the file's skin lists the joints in WebXR order"
    );
    // The joints are children of the untransformed "Armature" root, so their
    // local transforms are their global ones.
    let armature = g.nodes().find(|n| n.name() == Some("Armature")).unwrap();
    assert_eq!(
        armature.transform().matrix(),
        Mat4::IDENTITY.to_cols_array_2d()
    );
    let node_times_ibm = skin
        .joints()
        .zip(&ibms)
        .map(|(j, ibm)| Mat4::from_cols_array_2d(&j.transform().matrix()) * *ibm)
        .collect();
    Source {
        positions: r.read_positions().unwrap().map(Vec3::from).collect(),
        indices: r.read_indices().unwrap().into_u32().collect(),
        uvs: r
            .read_tex_coords(0)
            .unwrap()
            .into_f32()
            .map(Vec2::from)
            .collect(),
        joints: r.read_joints(0).unwrap().into_u16().collect(),
        weights: r.read_weights(0).unwrap().into_f32().collect(),
        bind: ibms.iter().map(|m| m.inverse()).collect(),
        node_times_ibm,
    }
}

fn bind_position(src: &Source, j: JointId) -> Vec3 {
    src.bind[j.index()].w_axis.truncate()
}

/// The canonical parent of a joint (the wrist for each digit's first joint).
fn canonical_parent(k: usize) -> Option<usize> {
    match k {
        0 => None,
        1 | 5 | 10 | 15 | 20 => Some(0),
        k => Some(k - 1),
    }
}

fn import_ok(bytes: &[u8]) -> ImportedHand {
    match import_glb(bytes) {
        Ok(h) => h,
        Err(e) => panic!("import failed: {e}"),
    }
}

fn import_err(bytes: &[u8]) -> HandError {
    match import_glb(bytes) {
        Ok(_) => panic!("import succeeded on a bad file"),
        Err(e) => e,
    }
}

fn assert_err_contains(bytes: &[u8], phrases: &[&str]) -> HandError {
    let e = import_err(bytes);
    let msg = e.to_string();
    for p in phrases {
        assert!(msg.contains(p), "error {msg:?} does not contain {p:?}");
    }
    e
}

fn assert_weights_normalised(h: &ImportedHand) {
    let skin = h.mesh.skin.as_ref().expect("skin weights");
    assert_eq!(skin.weights.len(), h.mesh.vertex_count());
    for (v, (w, j)) in skin.weights.iter().zip(&skin.joints).enumerate() {
        let sum: f32 = w.iter().sum();
        assert!((sum - 1.0).abs() < 1e-5, "vertex {v} weights sum to {sum}");
        assert!(w.iter().all(|&x| (0.0..=1.0).contains(&x)));
        assert!(j.iter().all(|&x| (x as usize) < 25));
    }
}

/// Signed volume of a closed-ish mesh (positive when faces point outward).
fn signed_volume(positions: &[Vec3], indices: &[u32]) -> f32 {
    indices
        .chunks_exact(3)
        .map(|t| {
            let (a, b, c) = (
                positions[t[0] as usize],
                positions[t[1] as usize],
                positions[t[2] as usize],
            );
            a.dot(b.cross(c)) / 6.0
        })
        .sum()
}

// ---------------------------------------------------------------------------
// Synthetic rigs from the WebXR hand's data.
// ---------------------------------------------------------------------------

#[derive(Clone)]
struct RigJoint {
    name: String,
    parent: Option<usize>,
    /// Global bind transform in bind space (metres, right hand).
    bind: Mat4,
    /// The WebXR joint it stands for.
    canon: Option<usize>,
}

#[derive(Clone, Copy)]
struct Opts {
    /// Bind space units per metre (100 for centimetres).
    unit: f32,
    /// Transform of an "Armature" root node above all joints.
    root: Option<Mat4>,
    /// Shuffle the node order and reverse the skin's joint order.
    shuffle: bool,
    /// Mirror through x = 0 (a left hand).
    mirror: bool,
}

impl Default for Opts {
    fn default() -> Self {
        Self {
            unit: 1.0,
            root: None,
            shuffle: false,
            mirror: false,
        }
    }
}

const MIRROR: Vec3 = Vec3::new(-1.0, 1.0, 1.0);

fn mirror_and_scale(m: Mat4, o: &Opts) -> Mat4 {
    let s = Mat4::from_scale(MIRROR);
    let mut m = if o.mirror { s * m * s } else { m };
    m.w_axis = (m.w_axis.truncate() * o.unit).extend(1.0);
    m
}

fn shuffled(n: usize, seed: u64) -> Vec<usize> {
    let mut p: Vec<usize> = (0..n).collect();
    let mut s = seed;
    for i in (1..n).rev() {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        p.swap(i, (s >> 33) as usize % (i + 1));
    }
    p
}

fn bake(src: &Source, rig: &[RigJoint], o: &Opts) -> glb::Builder {
    let binds: Vec<Mat4> = rig.iter().map(|j| mirror_and_scale(j.bind, o)).collect();
    let offset = usize::from(o.root.is_some());
    let mut logical = Vec::new();
    if let Some(r) = o.root {
        logical.push(glb::Node::with_local("Armature", None, r));
    }
    for (i, j) in rig.iter().enumerate() {
        let local = match j.parent {
            Some(p) => binds[p].inverse() * binds[i],
            None => binds[i],
        };
        let parent = j.parent.map(|p| p + offset).or(o.root.map(|_| 0));
        logical.push(glb::Node::with_local(&j.name, parent, local));
    }
    let n = logical.len();
    let perm = if o.shuffle {
        shuffled(n, 7)
    } else {
        (0..n).collect()
    };
    let mut nodes = vec![glb::Node::new("", None); n];
    for (i, node) in logical.into_iter().enumerate() {
        let mut node = node;
        node.parent = node.parent.map(|p| perm[p]);
        nodes[perm[i]] = node;
    }
    let order: Vec<usize> = if o.shuffle {
        (0..rig.len()).rev().collect()
    } else {
        (0..rig.len()).collect()
    };
    let mut slot_of_rig = vec![0usize; rig.len()];
    for (s, &r) in order.iter().enumerate() {
        slot_of_rig[r] = s;
    }
    let slot_of_canon = |k: usize| {
        let mut c = Some(k);
        while let Some(k) = c {
            if let Some(r) = rig.iter().position(|j| j.canon == Some(k)) {
                return slot_of_rig[r] as u16;
            }
            c = canonical_parent(k);
        }
        panic!("the rig has no wrist")
    };
    let mut indices = src.indices.clone();
    if o.mirror {
        for t in indices.chunks_exact_mut(3) {
            t.swap(1, 2);
        }
    }
    let positions = src
        .positions
        .iter()
        .map(|&p| if o.mirror { p * MIRROR } else { p } * o.unit)
        .collect();
    let mut b = glb::Builder::new(positions, Some(indices));
    b.primitives[0].uvs = Some(src.uvs.clone());
    b.primitives[0].joints = Some(
        src.joints
            .iter()
            .map(|js| js.map(|k| slot_of_canon(k as usize)))
            .collect(),
    );
    b.primitives[0].weights = Some(src.weights.clone());
    b.nodes = nodes;
    b.skin_joints = Some(order.iter().map(|&r| perm[r + offset]).collect());
    b.ibms = Some(order.iter().map(|&r| binds[r].inverse()).collect());
    b
}

/// Where the importer should put WebXR joint `k` of a rig baked with `o`
/// (`divide`: the importer's unit correction).
fn expected(src: &Source, o: &Opts, k: usize, divide: f32) -> Vec3 {
    let p = mirror_and_scale(src.bind[k], o).w_axis.truncate();
    o.root.unwrap_or(Mat4::IDENTITY).transform_point3(p) / divide
}

/// Checks every joint the rig has within 1e-4 m, and synthesised ones
/// within `cmc_tol`/`tip_tol` of the WebXR hand's.
fn check_joints(
    h: &ImportedHand,
    src: &Source,
    rig: &[RigJoint],
    o: &Opts,
    divide: f32,
    cmc_tol: f32,
    tip_tol: f32,
) {
    for j in JointId::ALL {
        let k = j.index();
        let got = h.joints.get(j);
        let want = expected(src, o, k, divide);
        let tol = if rig.iter().any(|r| r.canon == Some(k)) {
            1e-4
        } else if [5, 10, 15, 20].contains(&k) {
            cmc_tol
        } else {
            tip_tol
        };
        assert!(
            got.distance(want) <= tol,
            "{}: got {got}, want {want} (off by {:.5} m, tolerance {tol})",
            j.webxr_name(),
            got.distance(want)
        );
    }
}

fn webxr_rig(src: &Source, hierarchical: bool) -> Vec<RigJoint> {
    JointId::ALL
        .iter()
        .map(|j| RigJoint {
            name: j.webxr_name().to_string(),
            parent: if hierarchical {
                canonical_parent(j.index())
            } else {
                None
            },
            bind: src.bind[j.index()],
            canon: Some(j.index()),
        })
        .collect()
}

/// A bone of the body above the hand, at an offset from the wrist.
fn body_bone(src: &Source, name: &str, parent: Option<usize>, offset: Vec3) -> RigJoint {
    RigJoint {
        name: name.to_string(),
        parent,
        bind: Mat4::from_translation(bind_position(src, JointId::Wrist) + offset),
        canon: None,
    }
}

/// Adds the chain `names` (canonical joints `canon`) below `parent`.
fn chain(rig: &mut Vec<RigJoint>, src: &Source, parent: usize, names: &[String], canon: &[usize]) {
    let mut p = parent;
    for (name, &k) in names.iter().zip(canon) {
        rig.push(RigJoint {
            name: name.clone(),
            parent: Some(p),
            bind: src.bind[k],
            canon: Some(k),
        });
        p = rig.len() - 1;
    }
}

/// Mixamo: a deep body hierarchy, `Hand`, `HandThumb1..4`,
/// `HandIndex1..4` ... (no finger metacarpals), and a bit of the other hand.
fn mixamo_rig(src: &Source, prefix: &str, side: &str) -> Vec<RigJoint> {
    let other = if side == "Right" { "Left" } else { "Right" };
    let mut rig = vec![body_bone(
        src,
        &format!("{prefix}Hips"),
        None,
        Vec3::new(-0.3, 0.9, 0.0),
    )];
    for (i, name) in ["Spine", "Spine1", "Spine2"].iter().enumerate() {
        rig.push(body_bone(
            src,
            &format!("{prefix}{name}"),
            Some(i),
            Vec3::new(-0.3, 1.0 + 0.1 * i as f32, 0.0),
        ));
    }
    let spine2 = rig.len() - 1;
    for (s, dx) in [(side, 0.0), (other, -0.6)] {
        let mut p = spine2;
        for (name, off) in [("Shoulder", 0.45), ("Arm", 0.5), ("ForeArm", 0.3)] {
            rig.push(body_bone(
                src,
                &format!("{prefix}{s}{name}"),
                Some(p),
                Vec3::new(dx, off, 0.0),
            ));
            p = rig.len() - 1;
        }
        if s == side {
            rig.push(RigJoint {
                name: format!("{prefix}{s}Hand"),
                parent: Some(p),
                bind: src.bind[0],
                canon: Some(0),
            });
            let hand = rig.len() - 1;
            for (finger, base) in [
                ("Thumb", 1),
                ("Index", 6),
                ("Middle", 11),
                ("Ring", 16),
                ("Pinky", 21),
            ] {
                let names: Vec<String> = (1..=4)
                    .map(|n| format!("{prefix}{s}Hand{finger}{n}"))
                    .collect();
                chain(
                    &mut rig,
                    src,
                    hand,
                    &names,
                    &[base, base + 1, base + 2, base + 3],
                );
            }
        } else {
            rig.push(body_bone(
                src,
                &format!("{prefix}{s}Hand"),
                Some(p),
                Vec3::new(dx, 0.0, 0.0),
            ));
            let hand = rig.len() - 1;
            rig.push(body_bone(
                src,
                &format!("{prefix}{s}HandIndex1"),
                Some(hand),
                Vec3::new(dx, -0.09, 0.0),
            ));
        }
    }
    rig
}

/// VRM 1.0 names: no finger metacarpals, no tips.
fn vrm1_rig(src: &Source, side: &str) -> Vec<RigJoint> {
    let mut rig = vec![
        body_bone(
            src,
            &format!("{side}LowerArm"),
            None,
            Vec3::new(0.0, 0.25, 0.0),
        ),
        RigJoint {
            name: format!("{side}Hand"),
            parent: Some(0),
            bind: src.bind[0],
            canon: Some(0),
        },
    ];
    let names = |f: &str, segs: &[&str]| {
        segs.iter()
            .map(|s| format!("{side}{f}{s}"))
            .collect::<Vec<_>>()
    };
    chain(
        &mut rig,
        src,
        1,
        &names("Thumb", &["Metacarpal", "Proximal", "Distal"]),
        &[1, 2, 3],
    );
    for (f, base) in [("Index", 6), ("Middle", 11), ("Ring", 16), ("Little", 21)] {
        chain(
            &mut rig,
            src,
            1,
            &names(f, &["Proximal", "Intermediate", "Distal"]),
            &[base, base + 1, base + 2],
        );
    }
    rig
}

/// VRM 0.x: the thumb's `Proximal` is its metacarpal; no tips. `jbip` uses
/// VRoid's `J_Bip_R_Index1` names instead.
fn vrm0_rig(src: &Source, jbip: bool) -> Vec<RigJoint> {
    let name = |f: &str, n: usize| {
        if jbip {
            format!("J_Bip_R_{f}{}", n + 1)
        } else {
            format!("Right{f}{}", ["Proximal", "Intermediate", "Distal"][n])
        }
    };
    let hand = if jbip { "J_Bip_R_Hand" } else { "RightHand" };
    let mut rig = vec![RigJoint {
        name: hand.to_string(),
        parent: None,
        bind: src.bind[0],
        canon: Some(0),
    }];
    for (f, canon) in [
        ("Thumb", [1, 2, 3]),
        ("Index", [6, 7, 8]),
        ("Middle", [11, 12, 13]),
        ("Ring", [16, 17, 18]),
        ("Little", [21, 22, 23]),
    ] {
        let names: Vec<String> = (0..3).map(|n| name(f, n)).collect();
        chain(&mut rig, src, 0, &names, &canon);
    }
    rig
}

/// OpenXR names with a palm joint.
fn openxr_rig(src: &Source) -> Vec<RigJoint> {
    let mut rig: Vec<RigJoint> = JointId::ALL
        .iter()
        .map(|j| {
            let n = j
                .webxr_name()
                .to_uppercase()
                .replace("-FINGER", "")
                .replace("PINKY", "LITTLE")
                .replace("PHALANX-", "");
            RigJoint {
                name: format!("XR_HAND_JOINT_{}_EXT", n.replace('-', "_")),
                parent: None,
                bind: src.bind[j.index()],
                canon: Some(j.index()),
            }
        })
        .collect();
    let palm =
        bind_position(src, JointId::MiddleCmc).lerp(bind_position(src, JointId::MiddleMcp), 0.5);
    rig.insert(
        0,
        RigJoint {
            name: "XR_HAND_JOINT_PALM_EXT".into(),
            parent: None,
            bind: Mat4::from_translation(palm),
            canon: None,
        },
    );
    rig
}

// ---------------------------------------------------------------------------
// The WebXR file itself
// ---------------------------------------------------------------------------

#[test]
fn webxr_hand_imports_as_the_file_has_it() {
    let src = source();
    let h = import_ok(WEBXR);
    // M = G_wrist · IBM_wrist is the identity up to float rounding in this
    // file (every joint's G_j · IBM_j is), so the mesh is the file's mesh.
    for (k, m) in src.node_times_ibm.iter().enumerate() {
        assert!(
            m.abs_diff_eq(Mat4::IDENTITY, 1e-6),
            "joint {k}: G·IBM = {m}"
        );
    }
    assert_eq!(h.mesh.vertex_count(), 1360);
    assert_eq!(h.mesh.triangle_count(), 2314);
    assert_eq!(h.mesh.indices, src.indices);
    for (i, (a, b)) in h.mesh.positions.iter().zip(&src.positions).enumerate() {
        assert!(a.distance(*b) < 1e-6, "vertex {i}: {a} vs {b}");
    }
    assert_eq!(h.mesh.uvs.as_deref(), Some(&src.uvs[..]));
    for j in JointId::ALL {
        let want = bind_position(&src, j);
        assert!(
            h.joints.get(j).distance(want) < 1e-6,
            "{}: {} vs {want}",
            j.webxr_name(),
            h.joints.get(j)
        );
    }
    assert_eq!(h.side_hint, None);
    assert!(h.joints.is_finite());
    assert_weights_normalised(&h);
    // The skin lists the joints in canonical order, so the canonical weights
    // are the file's (normalised, strongest first).
    let skin = h.mesh.skin.as_ref().unwrap();
    for v in 0..src.positions.len() {
        let total: f32 = src.weights[v].iter().sum();
        for k in 0..4 {
            let (j, w) = (src.joints[v][k], src.weights[v][k]);
            if w > 0.0 {
                let got: f32 = (0..4)
                    .filter(|&s| skin.joints[v][s] as u16 == j)
                    .map(|s| skin.weights[v][s])
                    .sum();
                assert!(
                    (got - w / total).abs() < 1e-5,
                    "vertex {v} joint {j}: {got} vs {}",
                    w / total
                );
            }
        }
    }
    h.mesh.validate().unwrap();
}

#[test]
fn a_rebuilt_webxr_rig_round_trips() {
    let src = source();
    let o = Opts::default();
    let rig = webxr_rig(&src, false);
    let h = import_ok(&bake(&src, &rig, &o).build());
    check_joints(&h, &src, &rig, &o, 1.0, 0.0, 0.0);
    assert_eq!(h.mesh.indices, src.indices);
    assert_eq!(h.side_hint, None);
}

#[test]
fn node_order_and_hierarchy_do_not_matter() {
    let src = source();
    for hierarchical in [false, true] {
        let o = Opts {
            shuffle: true,
            ..Default::default()
        };
        let rig = webxr_rig(&src, hierarchical);
        let h = import_ok(&bake(&src, &rig, &o).build());
        check_joints(&h, &src, &rig, &o, 1.0, 0.0, 0.0);
        for (a, b) in h.mesh.positions.iter().zip(&src.positions) {
            assert!(a.distance(*b) < 1e-5);
        }
        assert_weights_normalised(&h);
    }
}

// ---------------------------------------------------------------------------
// Naming conventions
// ---------------------------------------------------------------------------

#[test]
fn mixamo_rig_with_any_prefix_synthesises_metacarpals() {
    let src = source();
    for prefix in ["mixamorig:", "mixamorig1:", "mixamorig_", ""] {
        let rig = mixamo_rig(&src, prefix, "Right");
        let o = Opts {
            shuffle: prefix.is_empty(),
            ..Default::default()
        };
        let h = import_ok(&bake(&src, &rig, &o).build());
        check_joints(&h, &src, &rig, &o, 1.0, 0.008, 0.0);
        assert_eq!(h.side_hint, Some(Side::Right), "prefix {prefix:?}");
        assert_weights_normalised(&h);
        // Vertices the WebXR file weights to a metacarpal go to the wrist
        // (the metacarpal's nearest canonical ancestor in this rig).
        let skin = h.mesh.skin.as_ref().unwrap();
        let mut moved = 0;
        for v in 0..src.positions.len() {
            let total: f32 = src.weights[v].iter().sum();
            let mut want = [0f32; 25];
            for k in 0..4 {
                let j = src.joints[v][k] as usize;
                let j = if [5, 10, 15, 20].contains(&j) { 0 } else { j };
                want[j] += src.weights[v][k] / total;
            }
            let mut got = [0f32; 25];
            for k in 0..4 {
                got[skin.joints[v][k] as usize] += skin.weights[v][k];
            }
            assert!(
                want.iter().zip(&got).all(|(a, b)| (a - b).abs() < 1e-5),
                "vertex {v}: {want:?} vs {got:?}"
            );
            moved += usize::from(
                src.joints[v]
                    .iter()
                    .zip(&src.weights[v])
                    .any(|(&j, &w)| j == 5 && w > 0.0),
            );
        }
        assert!(moved > 100);
    }
}

#[test]
fn synthesised_metacarpals_fan_out_from_the_wrist() {
    let src = source();
    let rig = mixamo_rig(&src, "mixamorig:", "Right");
    let h = import_ok(&bake(&src, &rig, &Opts::default()).build());
    let w = h.joints.get(JointId::Wrist);
    let cmc = [
        JointId::IndexCmc,
        JointId::MiddleCmc,
        JointId::RingCmc,
        JointId::LittleCmc,
    ];
    let mcp = [
        JointId::IndexMcp,
        JointId::MiddleMcp,
        JointId::RingMcp,
        JointId::LittleMcp,
    ];
    for (c, m) in cmc.iter().zip(&mcp) {
        let (c, m) = (h.joints.get(*c), h.joints.get(*m));
        assert!(
            (c - w).normalize().dot((m - w).normalize()) > 0.9999,
            "on the wrist → MCP segment"
        );
        assert!(w.distance(c) < w.distance(m));
    }
    // Bases nearer each other than the knuckles are.
    let spread = |js: &[JointId; 4]| h.joints.get(js[0]).distance(h.joints.get(js[3]));
    assert!(spread(&cmc) < spread(&mcp));
}

#[test]
fn vrm1_rig_synthesises_tips_and_metacarpals() {
    let src = source();
    let rig = vrm1_rig(&src, "right");
    let o = Opts::default();
    let h = import_ok(&bake(&src, &rig, &o).build());
    check_joints(&h, &src, &rig, &o, 1.0, 0.008, 0.004);
    assert_eq!(h.side_hint, Some(Side::Right));
    assert_weights_normalised(&h);
}

#[test]
fn vrm0_rig_reads_the_thumb_proximal_as_metacarpal() {
    let src = source();
    for jbip in [false, true] {
        let rig = vrm0_rig(&src, jbip);
        let o = Opts {
            shuffle: jbip,
            ..Default::default()
        };
        let h = import_ok(&bake(&src, &rig, &o).build());
        check_joints(&h, &src, &rig, &o, 1.0, 0.008, 0.004);
        assert_eq!(h.side_hint, Some(Side::Right));
    }
}

#[test]
fn openxr_names_with_a_palm_joint() {
    let src = source();
    let rig = openxr_rig(&src);
    assert_eq!(rig[10].name, "XR_HAND_JOINT_INDEX_TIP_EXT");
    assert_eq!(rig[7].name, "XR_HAND_JOINT_INDEX_PROXIMAL_EXT");
    assert_eq!(rig[3].name, "XR_HAND_JOINT_THUMB_PROXIMAL_EXT");
    let o = Opts::default();
    let h = import_ok(&bake(&src, &rig, &o).build());
    check_joints(&h, &src, &rig, &o, 1.0, 0.0, 0.0);
    assert_eq!(h.side_hint, None);
}

#[test]
fn tips_missing_from_a_full_rig_are_synthesised_near_the_real_ones() {
    let src = source();
    let mut rig = webxr_rig(&src, true);
    rig.retain(|j| !matches!(j.canon, Some(4 | 9 | 14 | 19 | 24)));
    let canon: Vec<Option<usize>> = rig.iter().map(|j| j.canon).collect();
    for j in &mut rig {
        j.parent = j
            .canon
            .and_then(canonical_parent)
            .and_then(|p| canon.iter().position(|&c| c == Some(p)));
    }
    let o = Opts::default();
    let h = import_ok(&bake(&src, &rig, &o).build());
    check_joints(&h, &src, &rig, &o, 1.0, 0.0, 0.004);
    // Each tip continues its distal bone.
    for (tip, dip, pip) in [
        (JointId::IndexTip, JointId::IndexDip, JointId::IndexPip),
        (JointId::ThumbTip, JointId::ThumbIp, JointId::ThumbMcp),
    ] {
        let d = (h.joints.get(dip) - h.joints.get(pip)).normalize();
        let t = (h.joints.get(tip) - h.joints.get(dip)).normalize();
        assert!(d.dot(t) > 0.9999);
    }
}

// ---------------------------------------------------------------------------
// Space and units
// ---------------------------------------------------------------------------

#[test]
fn centimetre_rig_with_a_root_scale() {
    let src = source();
    let rig = mixamo_rig(&src, "mixamorig:", "Right");
    // As Blender exports an FBX character: armature rotated and scaled 0.01.
    let root =
        Mat4::from_rotation_x(std::f32::consts::FRAC_PI_2) * Mat4::from_scale(Vec3::splat(0.01));
    let o = Opts {
        unit: 100.0,
        root: Some(root),
        ..Default::default()
    };
    let h = import_ok(&bake(&src, &rig, &o).build());
    check_joints(&h, &src, &rig, &o, 1.0, 0.008, 0.0);
    let length = h
        .joints
        .get(JointId::Wrist)
        .distance(h.joints.get(JointId::MiddleTip));
    assert!((0.12..0.3).contains(&length), "{length}");
    for (a, b) in h.mesh.positions.iter().zip(&src.positions) {
        assert!(a.distance(root.transform_point3(*b * 100.0)) < 1e-5);
    }
}

#[test]
fn centimetre_rig_without_scale_is_divided_by_100() {
    let src = source();
    let rig = vrm1_rig(&src, "Right");
    let o = Opts {
        unit: 100.0,
        ..Default::default()
    };
    let h = import_ok(&bake(&src, &rig, &o).build());
    check_joints(&h, &src, &rig, &o, 100.0, 0.008, 0.004);
    for (a, b) in h.mesh.positions.iter().zip(&src.positions) {
        assert!(a.distance(*b) < 1e-5);
    }
}

#[test]
fn rotated_and_moved_armature() {
    let src = source();
    let root = Mat4::from_rotation_translation(
        Quat::from_axis_angle(Vec3::new(1.0, 2.0, -0.5).normalize(), 2.1),
        Vec3::new(0.3, 1.2, -0.4),
    );
    let rig = webxr_rig(&src, true);
    let o = Opts {
        root: Some(root),
        shuffle: true,
        ..Default::default()
    };
    let h = import_ok(&bake(&src, &rig, &o).build());
    check_joints(&h, &src, &rig, &o, 1.0, 0.0, 0.0);
    for (a, b) in h.mesh.positions.iter().zip(&src.positions) {
        assert!(a.distance(root.transform_point3(*b)) < 1e-5);
    }
}

#[test]
fn mirrored_left_hand_with_left_names() {
    let src = source();
    for (rig, tip_tol) in [
        (mixamo_rig(&src, "mixamorig:", "Left"), 0.0),
        (vrm1_rig(&src, "left"), 0.004),
    ] {
        let o = Opts {
            mirror: true,
            ..Default::default()
        };
        let h = import_ok(&bake(&src, &rig, &o).build());
        check_joints(&h, &src, &rig, &o, 1.0, 0.008, tip_tol);
        assert_eq!(h.side_hint, Some(Side::Left));
        assert!(h.joints.get(JointId::ThumbTip).x < h.joints.get(JointId::LittleTip).x + 0.1);
        for (a, b) in h.mesh.positions.iter().zip(&src.positions) {
            assert!(a.distance(*b * MIRROR) < 1e-6);
        }
    }
}

#[test]
fn a_mirroring_armature_keeps_faces_outward() {
    let src = source();
    let rig = webxr_rig(&src, false);
    let mirror = Mat4::from_scale(MIRROR);
    let o = Opts {
        root: Some(mirror),
        ..Default::default()
    };
    let h = import_ok(&bake(&src, &rig, &o).build());
    check_joints(&h, &src, &rig, &o, 1.0, 0.0, 0.0);
    let before = signed_volume(&src.positions, &src.indices);
    let after = signed_volume(&h.mesh.positions, &h.mesh.indices);
    assert!(
        before.signum() == after.signum() && (before - after).abs() < 1e-3 * before.abs(),
        "{before} {after}"
    );
}

#[test]
fn without_inverse_bind_matrices_joints_sit_at_their_nodes() {
    let src = source();
    // Flat joints: each node's global transform is its bind transform.
    let rig = webxr_rig(&src, false);
    let mut b = bake(&src, &rig, &Opts::default());
    b.ibms = None;
    let h = import_ok(&b.build());
    check_joints(&h, &src, &rig, &Opts::default(), 1.0, 0.0, 0.0);
    assert_eq!(h.mesh.positions, src.positions);
    // The mesh node's transform places the vertices.
    let mut b = bake(&src, &rig, &Opts::default());
    b.ibms = None;
    b.nodes.push(glb::Node::new("offset", None));
    b.nodes.last_mut().unwrap().translation = Vec3::new(0.0, 0.0, 2.0);
    b.mesh_parent = Some(b.nodes.len() - 1);
    let e = assert_err_contains(&b.build(), &["not a hand"]);
    assert!(matches!(e, HandError::NotAHand(_)));
}

#[test]
fn side_hints_from_other_conventions() {
    let src = source();
    for (names, side) in [("_l", Side::Left), ("_r", Side::Right), (".L", Side::Left)] {
        let mut rig = webxr_rig(&src, true);
        for j in &mut rig {
            j.name = format!("{}{names}", j.name.replace('-', "_"));
        }
        let h = import_ok(&bake(&src, &rig, &Opts::default()).build());
        assert_eq!(h.side_hint, Some(side), "{names}");
    }
}

// ---------------------------------------------------------------------------
// Mesh assembly
// ---------------------------------------------------------------------------

fn webxr_builder(src: &Source) -> glb::Builder {
    bake(src, &webxr_rig(src, false), &Opts::default())
}

#[test]
fn primitives_are_merged_in_order() {
    let src = source();
    let mut b = webxr_builder(&src);
    let second = b.primitives[0].clone();
    b.primitives.push(second);
    let h = import_ok(&b.build());
    assert_eq!(h.mesh.vertex_count(), 2720);
    assert_eq!(h.mesh.triangle_count(), 2 * 2314);
    let n = src.indices.len();
    assert_eq!(&h.mesh.indices[..n], &src.indices[..]);
    assert!(h.mesh.indices[n..]
        .iter()
        .zip(&src.indices)
        .all(|(a, b)| *a == b + 1360));
    assert_eq!(h.mesh.uvs.as_ref().map(Vec::len), Some(2720));
    assert_weights_normalised(&h);

    // UVs are dropped when one primitive has none.
    b.primitives[1].uvs = None;
    assert_eq!(import_ok(&b.build()).mesh.uvs, None);
}

#[test]
fn non_indexed_primitives_get_sequential_indices() {
    let src = source();
    let mut b = webxr_builder(&src);
    let p = b.primitives[0].clone();
    let ix = p.indices.clone().unwrap();
    let expand = |v: &[[f32; 4]]| ix.iter().map(|&i| v[i as usize]).collect::<Vec<_>>();
    b.primitives[0] = glb::Primitive {
        positions: ix.iter().map(|&i| p.positions[i as usize]).collect(),
        indices: None,
        uvs: None,
        joints: Some(
            ix.iter()
                .map(|&i| p.joints.as_ref().unwrap()[i as usize])
                .collect(),
        ),
        weights: Some(expand(p.weights.as_ref().unwrap())),
        mode: 4,
    };
    let h = import_ok(&b.build());
    assert_eq!(h.mesh.vertex_count(), ix.len());
    assert!(h
        .mesh
        .indices
        .iter()
        .enumerate()
        .all(|(k, &i)| i as usize == k));
}

#[test]
fn non_triangle_primitives_are_skipped() {
    let src = source();
    let mut b = webxr_builder(&src);
    let mut strip = b.primitives[0].clone();
    strip.mode = 5;
    b.primitives.insert(0, strip.clone());
    let h = import_ok(&b.build());
    assert_eq!(h.mesh.vertex_count(), 1360);
    assert_eq!(h.mesh.indices, src.indices);

    b.primitives = vec![strip.clone(), glb::Primitive { mode: 1, ..strip }];
    let e = assert_err_contains(
        &b.build(),
        &[
            "no triangle primitives",
            "primitive 0 (TriangleStrip)",
            "primitive 1 (Lines)",
        ],
    );
    assert!(matches!(e, HandError::NoMesh(_)));
}

#[test]
fn embedded_data_uri_buffers_are_read() {
    let src = source();
    let (json, bin) = webxr_builder(&src).to_parts();
    let uri = format!(
        "\"uri\":\"data:application/octet-stream;base64,{}\",",
        glb::base64(&bin)
    );
    let json = json.replace("\"buffers\":[{", &format!("\"buffers\":[{{{uri}"));
    let h = import_ok(&glb::glb(&json, None));
    assert_eq!(h.mesh.indices, src.indices);
    assert!(
        h.joints
            .get(JointId::IndexTip)
            .distance(bind_position(&src, JointId::IndexTip))
            < 1e-6
    );
}

// ---------------------------------------------------------------------------
// Bad input
// ---------------------------------------------------------------------------

#[test]
fn empty_and_foreign_bytes() {
    assert_err_contains(b"", &["empty"]);
    let mut zip = b"PK\x03\x04".to_vec();
    zip.resize(64, 0);
    let e = assert_err_contains(&zip, &["not a glTF binary", "wrong magic"]);
    assert!(matches!(e, HandError::InvalidGlb(_)));
    assert_err_contains(
        br#"{"asset":{"version":"2.0"}}"#,
        &["wrong magic", "text .gltf"],
    );
    let mut v1 = WEBXR.to_vec();
    v1[4] = 1;
    assert_err_contains(&v1, &["version 1"]);
}

#[test]
fn truncated_files() {
    let n = WEBXR.len();
    for cut in [1, 3, 10, 12, 19, 20, 100, n / 2, n - 1] {
        let e = assert_err_contains(&WEBXR[..cut], &["truncated"]);
        assert!(matches!(e, HandError::InvalidGlb(_)), "{cut}");
    }
    assert_err_contains(
        &WEBXR[..100],
        &["truncated: file says 94004 bytes, got 100"],
    );
    // A header whose length field was cut with the file: the JSON chunk says
    // more than remains.
    let mut cut = WEBXR[..500].to_vec();
    cut[8..12].copy_from_slice(&500u32.to_le_bytes());
    assert_err_contains(&cut, &["truncated", "JSON chunk"]);
}

#[test]
fn json_that_is_not_gltf() {
    assert_err_contains(
        &glb::glb(r#"{"name":"a hand","vertices":[1,2,3]}"#, None),
        &["not glTF", "asset"],
    );
    assert_err_contains(&glb::glb("[1,2,3]", None), &["not glTF"]);
    assert_err_contains(&glb::glb("{\"asset\": ", None), &["not valid JSON"]);
    assert_err_contains(
        &glb::glb(r#"{"asset":{"version":"1.0"}}"#, None),
        &["version \"1.0\""],
    );
    assert_err_contains(
        &glb::glb(r#"{"asset":{"version":"2.0"},"nodes":"many"}"#, None),
        &["not glTF 2.0"],
    );
    let draco =
        r#"{"asset":{"version":"2.0"},"extensionsRequired":["KHR_draco_mesh_compression"]}"#;
    assert_err_contains(&glb::glb(draco, None), &["KHR_draco_mesh_compression"]);
}

#[test]
fn no_mesh_or_no_skin() {
    let e = assert_err_contains(
        &glb::glb(r#"{"asset":{"version":"2.0"}}"#, None),
        &["no meshes"],
    );
    assert!(matches!(e, HandError::NoMesh(_)));
    let src = source();
    let mut b = webxr_builder(&src);
    b.no_mesh = true;
    assert!(matches!(import_err(&b.build()), HandError::NoMesh(_)));
    let mut b = webxr_builder(&src);
    b.skin_joints = None;
    let e = assert_err_contains(&b.build(), &["no skin", "hand_mesh"]);
    assert!(matches!(e, HandError::NoSkin(_)));
}

#[test]
fn missing_joints_are_listed_by_webxr_name() {
    let src = source();
    let mut rig = webxr_rig(&src, false);
    rig[0].name = "root".into();
    rig[16].name = "Bone.016".into();
    let e = import_err(&bake(&src, &rig, &Opts::default()).build());
    assert_eq!(
        e,
        HandError::MissingJoints(vec!["wrist".into(), "ring-finger-phalanx-proximal".into()])
    );
    assert!(e
        .to_string()
        .contains("wrist, ring-finger-phalanx-proximal"));
    // Nothing recognisable at all.
    for j in &mut rig {
        j.name = format!("Bone{}", j.canon.unwrap());
    }
    match import_err(&bake(&src, &rig, &Opts::default()).build()) {
        HandError::MissingJoints(m) => assert_eq!(m.len(), 25),
        e => panic!("{e}"),
    }
}

#[test]
fn nan_position() {
    let src = source();
    let mut b = webxr_builder(&src);
    b.primitives[0].positions[5].y = f32::NAN;
    let e = assert_err_contains(&b.build(), &["vertex 5"]);
    assert!(matches!(e, HandError::NotFinite(_)));
    let mut b = webxr_builder(&src);
    b.primitives[0].weights.as_mut().unwrap()[9][0] = f32::INFINITY;
    assert!(matches!(import_err(&b.build()), HandError::NotFinite(m) if m.contains("vertex 9")));
}

#[test]
fn accessor_out_of_range() {
    let src = source();
    let (json, bin) = webxr_builder(&src).to_parts();
    assert!(json.contains("\"count\":1360,\"type\":\"VEC3\""));
    let json2 = json.replacen(
        "\"count\":1360,\"type\":\"VEC3\"",
        "\"count\":5000,\"type\":\"VEC3\"",
        1,
    );
    let e = assert_err_contains(
        &glb::glb(&json2, Some(&bin)),
        &["accessor 0", "out of bounds", "buffer view 0"],
    );
    assert!(matches!(e, HandError::InvalidGlb(_)));
    // A buffer view beyond the buffer.
    let json3 = json.replacen("\"byteOffset\":0,", "\"byteOffset\":90000,", 1);
    assert_err_contains(
        &glb::glb(&json3, Some(&bin)),
        &["buffer view 0", "outside buffer 0"],
    );
    // An accessor index that does not exist.
    let json4 = json.replacen("\"POSITION\":0", "\"POSITION\":77", 1);
    assert_err_contains(
        &glb::glb(&json4, Some(&bin)),
        &["accessor 77 does not exist"],
    );
    // Counts that disagree between attributes.
    let uv = json.find("\"type\":\"VEC2\"").unwrap();
    let at = json[..uv].rfind("\"count\":1360").unwrap();
    let json5 = format!(
        "{}\"count\":1000{}",
        &json[..at],
        &json[at + "\"count\":1360".len()..]
    );
    assert_err_contains(
        &glb::glb(&json5, Some(&bin)),
        &["count mismatch", "TEXCOORD_0"],
    );
    // Fewer inverse bind matrices than joints.
    let json6 = json.replacen(
        "\"count\":25,\"type\":\"MAT4\"",
        "\"count\":20,\"type\":\"MAT4\"",
        1,
    );
    assert_err_contains(
        &glb::glb(&json6, Some(&bin)),
        &["25 joints but only 20 inverse bind matrices"],
    );
}

#[test]
fn indices_out_of_range() {
    let src = source();
    let mut b = webxr_builder(&src);
    b.primitives[0].indices.as_mut().unwrap()[7] = 99_999;
    let e = assert_err_contains(&b.build(), &["index 99999 is out of range"]);
    assert!(matches!(e, HandError::InvalidGlb(_)));
    let mut b = webxr_builder(&src);
    b.primitives[0].joints.as_mut().unwrap()[3] = [40, 0, 0, 0];
    assert_err_contains(&b.build(), &["vertex 3", "joint 40", "25 joints"]);
}

#[test]
fn external_buffers_are_refused() {
    let src = source();
    let (json, bin) = webxr_builder(&src).to_parts();
    let json = json.replace("\"buffers\":[{", "\"buffers\":[{\"uri\":\"hand.bin\",");
    let e = assert_err_contains(&glb::glb(&json, Some(&bin)), &["external file", "hand.bin"]);
    assert!(matches!(e, HandError::InvalidGlb(_)));
}

#[test]
fn broken_node_hierarchies() {
    let cycle = r#"{"asset":{"version":"2.0"},"nodes":[{"children":[1]},{"children":[0]}]}"#;
    assert_err_contains(&glb::glb(cycle, None), &["cycle"]);
    let two = r#"{"asset":{"version":"2.0"},"nodes":[{"children":[2]},{"children":[2]},{}]}"#;
    assert_err_contains(&glb::glb(two, None), &["two parents"]);
    let far = r#"{"asset":{"version":"2.0"},"nodes":[{"children":[9]}]}"#;
    assert_err_contains(&glb::glb(far, None), &["child 9"]);
    let zero = r#"{"asset":{"version":"2.0"},"nodes":[{"rotation":[0,0,0,0]}]}"#;
    assert_err_contains(&glb::glb(zero, None), &["rotation"]);
}

/// A box of the hand's size, skinned to a perfect hand skeleton.
#[test]
fn a_cube_with_a_hand_skeleton_is_not_a_hand() {
    let src = source();
    let mut b = webxr_builder(&src);
    let (lo, hi) = src
        .positions
        .iter()
        .fold((Vec3::splat(9.0), Vec3::splat(-9.0)), |(l, h), &p| {
            (l.min(p), h.max(p))
        });
    let corners: Vec<Vec3> = (0..8)
        .map(|i| {
            Vec3::new(
                [lo.x, hi.x][i & 1],
                [lo.y, hi.y][(i >> 1) & 1],
                [lo.z, hi.z][i >> 2],
            )
        })
        .collect();
    let faces = [
        [0, 2, 1, 1, 2, 3],
        [4, 5, 6, 5, 7, 6],
        [0, 1, 4, 1, 5, 4],
        [2, 6, 3, 3, 6, 7],
        [0, 4, 2, 2, 4, 6],
        [1, 3, 5, 3, 7, 5],
    ];
    b.primitives[0] = glb::Primitive {
        positions: corners,
        indices: Some(faces.iter().flatten().copied().collect()),
        uvs: None,
        joints: Some(vec![[0; 4]; 8]),
        weights: Some(vec![[1.0, 0.0, 0.0, 0.0]; 8]),
        mode: 4,
    };
    let e = assert_err_contains(
        &b.build(),
        &["not a hand", "vertices", "lie along the thumb bones"],
    );
    assert!(matches!(e, HandError::NotAHand(_)));
}

#[test]
fn implausible_skeletons_are_not_hands() {
    let src = source();
    // A mesh ten times the skeleton's size.
    let mut b = webxr_builder(&src);
    for p in &mut b.primitives[0].positions {
        *p *= 10.0;
    }
    assert_err_contains(&b.build(), &["not a hand", "much larger"]);
    // All finger joints collapsed onto the wrist.
    let mut rig = webxr_rig(&src, false);
    for j in rig.iter_mut().skip(5) {
        j.bind = src.bind[0];
    }
    assert!(matches!(
        import_err(&bake(&src, &rig, &Opts::default()).build()),
        HandError::NotAHand(_)
    ));
    // A finger pointing back at the wrist.
    let mut rig = webxr_rig(&src, false);
    let (a, b) = (rig[6].bind, rig[9].bind);
    rig[6].bind = b;
    rig[9].bind = a;
    let e = import_err(&bake(&src, &rig, &Opts::default()).build());
    assert!(e.to_string().contains("fold back on themselves"), "{e}");
}

// ---------------------------------------------------------------------------
// Never panic
// ---------------------------------------------------------------------------

struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

fn small_glb() -> Vec<u8> {
    let mut b = glb::Builder::new(
        vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z],
        Some(vec![0, 1, 2, 0, 2, 3, 0, 3, 1, 1, 3, 2]),
    );
    b.primitives[0].uvs = Some(vec![Vec2::ZERO; 4]);
    b.primitives[0].joints = Some(vec![[0, 1, 0, 0]; 4]);
    b.primitives[0].weights = Some(vec![[0.5, 0.5, 0.0, 0.0]; 4]);
    b.nodes = vec![
        glb::Node::new("wrist", None),
        glb::Node::new("index_proximal", Some(0)),
    ];
    b.nodes[1].translation = Vec3::Y;
    b.skin_joints = Some(vec![0, 1]);
    b.ibms = Some(vec![Mat4::IDENTITY, Mat4::from_translation(-Vec3::Y)]);
    b.build()
}

#[test]
fn every_truncation_of_a_small_file_fails_cleanly() {
    let bytes = small_glb();
    assert!(matches!(import_err(&bytes), HandError::MissingJoints(_)));
    for cut in 0..bytes.len() {
        assert!(import_glb(&bytes[..cut]).is_err());
    }
}

#[test]
fn random_corruption_never_panics() {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let small = small_glb();
    let json_end = 20 + u32::from_le_bytes(WEBXR[12..16].try_into().unwrap()) as usize;
    let digits: Vec<usize> = (20..json_end)
        .filter(|&i| WEBXR[i].is_ascii_digit())
        .collect();
    let mut outcomes = [0usize; 2];
    for round in 0..600 {
        let mut bytes = if round % 3 == 0 {
            small.clone()
        } else {
            WEBXR.to_vec()
        };
        match round % 3 {
            // Digits in the JSON: counts, offsets, indices, lengths.
            1 => {
                for _ in 0..1 + rng.below(3) {
                    let at = digits[rng.below(digits.len())];
                    bytes[at] = b'0' + rng.below(10) as u8;
                }
            }
            // Any bytes anywhere.
            _ => {
                for _ in 0..1 + rng.below(8) {
                    let at = rng.below(bytes.len());
                    bytes[at] = rng.next() as u8;
                }
            }
        }
        outcomes[usize::from(import_glb(&bytes).is_ok())] += 1;
    }
    assert!(outcomes[0] > 0 && outcomes[1] > 0, "{outcomes:?}");
}

/// The WebXR file's JSON chunk and BIN chunk.
fn webxr_parts() -> (String, Vec<u8>) {
    let len = u32::from_le_bytes(WEBXR[12..16].try_into().unwrap()) as usize;
    let json = String::from_utf8(WEBXR[20..20 + len].to_vec()).unwrap();
    (json.trim_end().to_string(), WEBXR[20 + len + 8..].to_vec())
}

#[test]
fn the_armature_scale_is_applied() {
    // The WebXR file's root node "Armature" holds every joint and the
    // mesh; scaled by 2 it is a hand twice the size, in the same place
    // relative to the scaled root.
    let (json, bin) = webxr_parts();
    let at = json
        .find("\"name\":\"Armature\"")
        .expect("an Armature node");
    let scaled = format!("{}\"scale\":[2,2,2],{}", &json[..at], &json[at..]);
    let a = import_ok(WEBXR);
    let b = import_ok(&glb::glb(&scaled, Some(&bin)));
    for (p, q) in a.mesh.positions.iter().zip(&b.mesh.positions) {
        assert!((*p * 2.0 - *q).length() < 1e-5, "{p} → {q}");
    }
    for j in JointId::ALL {
        assert!(
            (a.joints.get(j) * 2.0 - b.joints.get(j)).length() < 1e-5,
            "{j:?}"
        );
    }
}
