//! The crate's exact self-intersection test, for the tests and examples
//! that include this file with `#[path]`.
#![allow(unused_imports)]

pub use sweephand::quality::intersect::*;
