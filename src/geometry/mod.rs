//! Geometric primitives shared by the curve, cut and Delaunay stages: exact orientation
//! and in-circle predicates (Shewchuk's adaptive arithmetic, through the `robust` crate),
//! barycentric coordinates and distances, a ray against a triangle's plane, and the ear clipping of a polygon in 3D.
//!
//! Owns no mesh state; imports nothing from the rest of the crate.

mod measures;
mod polygon;
mod predicates;

/// The largest coordinate magnitude a mesh or a cut path may have. Geometry squares
/// coordinates (areas, lengths, predicates), so beyond about 1e150 it overflows; well
/// before that, exact predicates on huge values get slow. 1e12 leaves every sheet from
/// micrometres to kilometres room to spare and keeps every product finite.
pub const MAX_COORDINATE: f64 = 1e12;

pub(crate) use measures::{barycentric, segment_distance};
pub use measures::{nearest_on_triangle, ray_plane_barycentric};
pub(crate) use polygon::ear_clip;
pub use predicates::{
    Orientation, clearly_incircle, incircle, opposite_signs, orient2d, orientation,
};
