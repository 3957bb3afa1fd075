//! Errors a caller can act on. Every message names what is wrong.

use std::fmt;

/// An error from building or posing a hand. The hand it was called on is
/// left as it was.
#[derive(Debug, Clone, PartialEq)]
pub enum HandError {
    /// The bytes are not a usable glTF 2.0 binary (`.glb`).
    InvalidGlb(String),
    /// The file is a glTF, but it has no skinned mesh to use.
    NoMesh(String),
    /// The file has a mesh but no skin (no skeleton to pose it with).
    NoSkin(String),
    /// Joints the hand needs are not in the skin; lists which.
    MissingJoints(Vec<String>),
    /// The mesh and skeleton do not describe a hand.
    NotAHand(String),
    /// A degree of freedom, preset or option name that does not exist.
    UnknownName {
        /// What kind of name (`"DOF"`, `"preset"`, ...).
        kind: &'static str,
        /// The name given.
        name: String,
        /// A few valid names, for the message.
        hint: String,
    },
    /// A number that is NaN or infinite where a finite one is needed.
    NotFinite(String),
    /// Any other argument that is out of its documented range.
    InvalidArgument(String),
    /// A mesh over the documented size limits
    /// ([`crate::hand::model::mesh::MAX_VERTICES`], [`crate::hand::model::mesh::MAX_TRIANGLES`]).
    TooLarge(String),
}

impl fmt::Display for HandError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            HandError::InvalidGlb(m) => write!(f, "not a valid .glb file: {m}"),
            HandError::NoMesh(m) => write!(f, "no mesh to use: {m}"),
            HandError::NoSkin(m) => write!(f, "the mesh has no skin: {m}"),
            HandError::MissingJoints(j) => {
                write!(
                    f,
                    "the skin is missing joints a hand needs: {}",
                    j.join(", ")
                )
            }
            HandError::NotAHand(m) => write!(f, "the mesh is not a hand: {m}"),
            HandError::UnknownName { kind, name, hint } => {
                // A name can be anything a caller passed: a long one is cut.
                let shown: String = name.chars().take(60).collect();
                let more = if name.chars().count() > 60 { "…" } else { "" };
                write!(f, "unknown {kind} name {shown:?}{more}; {hint}")
            }
            HandError::NotFinite(m) => write!(f, "not a finite number: {m}"),
            HandError::InvalidArgument(m) => write!(f, "invalid argument: {m}"),
            HandError::TooLarge(m) => write!(f, "the mesh is too large: {m}"),
        }
    }
}

impl std::error::Error for HandError {}
