//! The node hierarchy, and which node is the skinned hand.
//!
//! Each node's global transform is the product of its ancestors' local
//! ones (a `matrix`, or translation · rotation · scale with the rotation
//! normalised), whatever the order the nodes are listed in. A child listed
//! twice by one parent counts once; a node with two parents, a cycle, a
//! child that does not exist, or a zero or non-finite transform is an error.

use glam::{Mat4, Quat, Vec3};
use gltf::json;
use json::mesh::Semantic;
use json::validation::Checked;

use super::bad;
use super::mesh::is_triangles;
use crate::hand::error::HandError;
use crate::hand::model::mesh::check_size;

/// The nodes' names, parents, children and global transforms.
pub(super) struct NodeTree {
    names: Vec<String>,
    parent: Vec<Option<usize>>,
    children: Vec<Vec<usize>>,
    global: Vec<Mat4>,
}

impl NodeTree {
    pub(super) fn new(root: &json::Root) -> Result<Self, HandError> {
        let n = root.nodes.len();
        let names: Vec<String> = root
            .nodes
            .iter()
            .map(|node| node.name.clone().unwrap_or_default())
            .collect();
        let label = |i: usize| format!("node {i} {:?}", names.get(i).map_or("", String::as_str));
        let mut local = Vec::with_capacity(n);
        for (i, node) in root.nodes.iter().enumerate() {
            let m = match node.matrix {
                Some(m) => Mat4::from_cols_array(&m),
                None => {
                    let t = Vec3::from_array(node.translation.unwrap_or([0.0; 3]));
                    let q = node
                        .rotation
                        .map_or(Quat::IDENTITY, |r| Quat::from_array(r.0));
                    let s = Vec3::from_array(node.scale.unwrap_or([1.0; 3]));
                    let len = q.length();
                    if !(len.is_finite() && len > 1e-6) {
                        return Err(bad(format!(
                            "{} has a zero or non-finite rotation",
                            label(i)
                        )));
                    }
                    Mat4::from_scale_rotation_translation(s, q / len, t)
                }
            };
            if !m.is_finite() {
                return Err(HandError::NotFinite(format!(
                    "{} has a non-finite transform",
                    label(i)
                )));
            }
            local.push(m);
        }
        let mut parent: Vec<Option<usize>> = vec![None; n];
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); n];
        for (p, node) in root.nodes.iter().enumerate() {
            for c in node.children.iter().flatten() {
                let c = c.value();
                if c >= n {
                    return Err(bad(format!(
                        "{} lists child {c}, but the file has {n} nodes",
                        label(p)
                    )));
                }
                if c == p {
                    return Err(bad(format!("{} is its own child", label(p))));
                }
                match parent[c] {
                    Some(q) if q == p => continue,
                    Some(q) => {
                        return Err(bad(format!(
                            "{} has two parents (nodes {q} and {p})",
                            label(c)
                        )));
                    }
                    None => {}
                }
                parent[c] = Some(p);
                children[p].push(c);
            }
        }
        let mut global: Vec<Option<Mat4>> = vec![None; n];
        for i in 0..n {
            if global[i].is_some() {
                continue;
            }
            let mut chain = vec![i];
            let mut cur = i;
            while let Some(p) = parent[cur] {
                if global[p].is_some() {
                    break;
                }
                if chain.len() > n {
                    return Err(bad(format!(
                        "the node hierarchy has a cycle through {}",
                        label(i)
                    )));
                }
                chain.push(p);
                cur = p;
            }
            let mut acc = parent[cur]
                .and_then(|p| global[p])
                .unwrap_or(Mat4::IDENTITY);
            for &c in chain.iter().rev() {
                acc *= local[c];
                global[c] = Some(acc);
            }
        }
        let global: Vec<Mat4> = global
            .into_iter()
            .map(|g| g.unwrap_or(Mat4::IDENTITY))
            .collect();
        if let Some(i) = global.iter().position(|g| !g.is_finite()) {
            return Err(HandError::NotFinite(format!(
                "the global transform of {} is not finite",
                label(i)
            )));
        }
        Ok(Self {
            names,
            parent,
            children,
            global,
        })
    }

    /// How many nodes the file has.
    pub(super) fn count(&self) -> usize {
        self.names.len()
    }

    /// The children of node `i`.
    pub(super) fn children(&self, i: usize) -> &[usize] {
        self.children.get(i).map_or(&[], Vec::as_slice)
    }

    pub(super) fn name(&self, i: usize) -> &str {
        self.names.get(i).map_or("", String::as_str)
    }

    pub(super) fn global(&self, i: usize) -> Mat4 {
        self.global.get(i).copied().unwrap_or(Mat4::IDENTITY)
    }

    fn parent(&self, i: usize) -> Option<usize> {
        self.parent.get(i).copied().flatten()
    }

    /// `i` and its ancestors, nearest first.
    pub(super) fn ancestry(&self, i: usize) -> impl Iterator<Item = usize> + '_ {
        let n = self.names.len();
        std::iter::successors(Some(i), move |&c| self.parent(c)).take(n + 1)
    }
}

/// The skinned node, its mesh and its skin.
pub(super) struct Chosen {
    pub(super) node: usize,
    pub(super) mesh: usize,
    pub(super) skin: usize,
}

/// The node with a mesh (and, when `skinned`, a skin) whose triangle
/// primitives have the most vertices (the first on a tie), refused if it
/// is over the size limits. `chosen.skin` is 0 when not `skinned`.
pub(super) fn choose_node(
    root: &json::Root,
    tree: &NodeTree,
    skinned: bool,
) -> Result<Chosen, HandError> {
    let mut best: Option<(Chosen, u64)> = None;
    for (i, node) in root.nodes.iter().enumerate() {
        let Some(m) = node.mesh.map(|m| m.value()) else {
            continue;
        };
        let s = match node.skin.map(|s| s.value()) {
            Some(s) => s,
            None if skinned => continue,
            None => 0,
        };
        let mesh = root.meshes.get(m).ok_or_else(|| {
            bad(format!(
                "node {i} uses mesh {m}, which does not exist (the file has {})",
                root.meshes.len()
            ))
        })?;
        if skinned && root.skins.get(s).is_none() {
            return Err(bad(format!(
                "node {i} uses skin {s}, which does not exist (the file has {})",
                root.skins.len()
            )));
        }
        let vertices = mesh
            .primitives
            .iter()
            .filter(|p| is_triangles(p))
            .filter_map(|p| p.attributes.get(&Checked::Valid(Semantic::Positions)))
            .filter_map(|a| root.accessors.get(a.value()))
            .fold(0u64, |acc, a| acc.saturating_add(a.count.0));
        if best.as_ref().is_none_or(|(_, v)| vertices > *v) {
            best = Some((
                Chosen {
                    node: i,
                    mesh: m,
                    skin: s,
                },
                vertices,
            ));
        }
    }
    if let Some((chosen, vertices)) = best {
        // Refused before anything is read: a mesh over the limits would
        // take seconds and hundreds of megabytes to bind.
        let triangles = root.meshes[chosen.mesh]
            .primitives
            .iter()
            .filter(|p| is_triangles(p))
            .filter_map(|p| {
                p.indices
                    .or_else(|| {
                        p.attributes
                            .get(&Checked::Valid(Semantic::Positions))
                            .copied()
                    })
                    .and_then(|a| root.accessors.get(a.value()))
            })
            .fold(0u64, |acc, a| acc.saturating_add(a.count.0 / 3));
        check_size(&format!("mesh {}", chosen.mesh), vertices, triangles)?;
        return Ok(chosen);
    }
    if root.meshes.is_empty() {
        return Err(HandError::NoMesh("the file has no meshes".into()));
    }
    match root.nodes.iter().position(|n| n.mesh.is_some()) {
        Some(i) => Err(HandError::NoSkin(format!(
            "node {i} {:?} has a mesh but no skin; a rigged (skinned) hand is needed",
            tree.name(i)
        ))),
        None => Err(HandError::NoMesh(
            "the file has meshes but no node places one".into(),
        )),
    }
}

/// The nodes of skin `index`'s joints, by slot.
pub(super) fn skin_joint_nodes(
    skin: &json::Skin,
    index: usize,
    tree: &NodeTree,
) -> Result<Vec<usize>, HandError> {
    let n = tree.count();
    skin.joints
        .iter()
        .map(|j| {
            let j = j.value();
            if j < n {
                Ok(j)
            } else {
                Err(bad(format!(
                    "skin {index} lists joint node {j}, but the file has {n} nodes"
                )))
            }
        })
        .collect()
}
