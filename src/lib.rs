//! # incise
//!
//! Real-time cutting of deformable triangle-surface models — cloth, skin, paper and
//! kirigami sheets — simulated with the finite element method.
//!
//! This version provides the foundation: the [`Mesh`] with its vertex, edge and triangle
//! tables, construction with validation, generators, adjacency, the edits the cutter
//! builds on, element quality, the conformity check and OBJ I/O; the validated
//! [`Material`]; and the [`scene`] runner's library side.
//!
//! ```
//! use incise::Mesh;
//!
//! // The thesis's sheet: 50 x 50 vertices, 4,802 isosceles right triangles.
//! let sheet = Mesh::grid(50, 50, 1.0, 1.0)?;
//! assert_eq!((sheet.vertex_count(), sheet.triangle_count()), (2500, 4802));
//! sheet.check_conformity()?;
//! let quality = sheet.quality();
//! assert!((quality.aspect_ratio.max - 2f64.sqrt()).abs() < 1e-12);
//! # Ok::<(), incise::Error>(())
//! ```
#![deny(missing_docs)]
#![forbid(unsafe_code)]
// `!(x > 0.0)` is deliberate throughout: it refuses NaN together with the out-of-range
// values, where `x <= 0.0` would let NaN through.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
// Index loops in the numerics mirror the subscripts of the equations they implement.
#![allow(clippy::needless_range_loop)]

pub mod curve;
pub mod cut;
pub mod delaunay;
mod error;
pub mod fem;
pub mod geometry;
pub mod mesh;
pub mod scene;

pub use error::{Error, Result};
pub use fem::{Damping, Material};
pub use mesh::{Defect, Edge, EdgeId, EdgeKind, Mesh, OriginId, Triangle, TriangleId, VertexId};
