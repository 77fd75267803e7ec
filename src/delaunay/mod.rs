//! Conditional (constrained) Delaunay triangulation of one crossed triangle (3.1.2,
//! 3.2.2, 3.3.1): Bowyer–Watson point insertion, then the cut segments forced in by edge
//! flips (Sloan 1993) and Lawson flips until every unconstrained interior edge is locally
//! Delaunay. All predicates are exact (`geometry::orient2d`, `geometry::incircle`).
//!
//! Works on plain point lists in a 2D frame; knows nothing of meshes.

mod cdt;

pub use cdt::{TriangleInput, Triangulation, triangulate, triangulate_into};
