//! The mesh's public edits in any order with any arguments: vertex insertion on an edge,
//! vertex splits, moves within a star, refinement with any options, cuts, and triangle
//! replacement. A refused edit must leave the mesh exactly as it was; an accepted one a
//! conformal mesh with its rest area, every triangle counter-clockwise. A panic is a bug.
#![no_main]

mod mesh_edit_calls;

libfuzzer_sys::fuzz_target!(|data: &[u8]| mesh_edit_calls::run(data));
