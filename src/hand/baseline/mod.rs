//! The methods the paper is measured against: linear blend and dual
//! quaternion skinning of the same mesh ([`skinning`]).

pub mod skinning;
