//! Geometric primitives shared by the curve, cut and Delaunay stages: exact orientation
//! and in-circle predicates (Shewchuk's adaptive arithmetic, through the `robust` crate).
//!
//! Owns no mesh state; imports nothing from the rest of the crate.

mod predicates;

pub use predicates::{Orientation, incircle, orient2d, orientation};
