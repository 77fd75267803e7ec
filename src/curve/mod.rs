//! Cut paths (docs/method.md §1): cubic and rational Bézier segments, circles and ellipses made
//! of exact quadratic rational arcs, polylines, the [`CutPath`] joining them; evaluation,
//! curvature, flattening; exact crossings with straight edges; screen-space clicks; a blade
//! (a plane or a disc on it) in world space.
//!
//! Imports only `geometry` (robust orientation) and the error type: no mesh.

mod blade;
mod crossing;
mod path;
mod roots;
mod screen;
mod segment;
mod shapes;
mod tree;

pub use blade::Blade;
pub use crossing::{Crossing, CrossingKind, ENDPOINT_TOLERANCE};
pub use path::{CutPath, CutPathData, PathCrossing, PathParam, Piece};
pub use screen::Camera;
pub(crate) use screen::Wedge;
pub use segment::{Aabb, Segment, SegmentData};
pub use shapes::{Circle, CubicBezier, Ellipse, Polyline, RationalBezier};
