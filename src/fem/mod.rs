//! Finite elements (METHOD.md §4): the validated material, the co-rotational linear
//! triangle membrane, lumped mass, and the global assembly in a fixed block pattern that
//! a cut's [`MeshDelta`](crate::MeshDelta) updates incrementally.
//!
//! Reads the mesh only through its public API; knows nothing of cutting's internals, of
//! solvers or of the simulation loop.

mod assembly;
mod bending;
mod blocks;
mod element;
mod material;
mod system;

pub use assembly::Assembly;
pub use bending::{STENCIL_PAIRS, Stencil, stencil};
pub use blocks::SymmetricBlocks;
pub use element::{CORNER_PAIRS, Evaluated, RestElement, RestStiffness, plane_stress, rest_frame};
pub use material::{Damping, Material};
pub(crate) use system::DetachedValues;
pub use system::ReducedSystem;
