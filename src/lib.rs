//! # incise
//!
//! Real-time cutting of deformable triangle-surface models — cloth, skin, paper and
//! kirigami sheets — simulated with the finite element method.
//!
//! Everything sits behind one [`Simulation`]: a sheet hangs, is cut, and keeps moving.
//!
//! ```
//! use incise::{CutPath, Material, Mesh, SimConfig, Simulation, VertexId};
//! use nalgebra::Point2;
//!
//! let sheet = Mesh::grid(50, 50, 1.0, 1.0)?; // the thesis's 2,500-vertex sheet
//! let mut sim = Simulation::new(sheet, Material::default(), SimConfig::default())?;
//! let top: Vec<VertexId> = (2450..2500).map(VertexId).collect();
//! sim.set_pinned(&top, true)?; // hang it by its top edge
//! let cut = CutPath::cubic(
//!     Point2::new(-0.1, 0.4),
//!     Point2::new(0.3, 0.7),
//!     Point2::new(0.6, 0.3),
//!     Point2::new(1.1, 0.5),
//! )?;
//! let report = sim.cut(&cut)?; // in the sheet's own (material) coordinates
//! assert_eq!(report.pieces, 2);
//! for _ in 0..10 {
//!     sim.step(1.0 / 60.0)?; // the cut-off piece starts to fall
//! }
//! let buffers = sim.render_buffers(); // f32 positions and normals, u32 indices
//! assert_eq!(buffers.indices.len(), 3 * sim.mesh().triangle_count());
//! # Ok::<(), incise::Error>(())
//! ```
//!
//! The pieces: the [`Mesh`] (vertex, edge and triangle tables, validation, generators,
//! adjacency, edits, quality, conformity check, OBJ I/O, serde), cut paths ([`curve`]),
//! the conditional Delaunay triangulation ([`delaunay`]), the cut ([`Mesh::cut`]), the
//! bisection optimisation ([`refine`]), the finite elements ([`fem`]), the solvers
//! ([`solve`]), the simulation ([`sim`]) and, with the `scene` feature, the scene
//! runner's library side (`incise::scene`, which `examples/scene.rs` drives).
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
//!
//! A punch: a circle cuts a disc out of the sheet.
//!
//! ```
//! use incise::{CutOptions, CutPath, Mesh};
//! use nalgebra::Point2;
//!
//! let mut sheet = Mesh::grid(50, 50, 1.0, 1.0)?;
//! let punch = CutPath::circle(Point2::new(0.5, 0.5), 0.2)?;
//! let report = sheet.cut(&punch, &CutOptions::default())?;
//! assert_eq!(report.pieces, 2);
//! assert!(sheet.is_conformal());
//! assert!((sheet.rest_area() - 1.0).abs() < 1e-12); // cutting keeps the area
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
mod incision;
pub mod mesh;
pub mod refine;
mod reuse;
#[cfg(feature = "scene")]
pub mod scene;
pub mod sim;
pub mod solve;
mod sort;

/// The `mint` crate, re-exported with the `mint` feature: every nalgebra point, vector and
/// matrix at this crate's interface converts to and from its mint twin with `.into()`.
#[cfg(feature = "mint")]
pub use mint;

pub use curve::Blade;
pub use curve::Camera;
pub use curve::CutPath;
pub use cut::{CutOptions, CutReport, Cutter};
pub use error::{Error, Result};
pub use fem::{Damping, Material};
pub use mesh::{
    Defect, Edge, EdgeId, EdgeKind, Mesh, MeshDelta, OriginId, SurfacePoint, Triangle, TriangleId,
    VertexId,
};
pub use refine::{RefineOptions, RefineReport};
pub use sim::{
    CutHandle, CutSpace, CuttingRoom, Energy, RayHit, RenderBuffers, ScreenLayers, SimConfig,
    SimEvent, Simulation, Snapshot, StepReport,
};
pub use solve::{SolverKind, SolverSettings};
