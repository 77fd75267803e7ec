//! Finite elements: the validated material now; the co-rotational membrane element,
//! mass, damping and incremental assembly as they land.
//!
//! Imports the mesh's ids and geometry only through the public mesh API; knows nothing of
//! cutting, solvers' internals or the simulation.

mod material;

pub use material::{Damping, Material};
