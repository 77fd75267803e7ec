//! Finite elements (docs/method.md §4): the validated material, the co-rotational linear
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

pub use assembly::{Assembly, MAX_ELEMENT_THREADS};
pub use material::{Damping, Material};
// The element, bending-stencil and block-matrix modules stay inside the crate: a user
// reaches the physics through `Assembly` (matrices, forces, energy) and `Simulation`.
pub(crate) use system::DetachedValues;
pub use system::ReducedSystem;
