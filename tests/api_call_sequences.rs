//! Random call sequences through the public API, decoded from random bytes by the same
//! decoders the `simulation`, `frames`, `mesh_edits` and `solvers` fuzz targets use
//! (fuzz/fuzz_targets/): every call either succeeds keeping its invariants or is refused
//! leaving the state exactly as it was (the solvers' calls: returns, never panics). The fuzzers search these sequences guided by coverage; this runs a fixed-seed
//! sample on every test run, so a regression shows without a fuzzer.

// Each decoder includes the shared input reader itself (each fuzz target is built
// alone), so this crate, which holds all four, loads that file four times.
#![allow(clippy::duplicate_mod)]

mod common;

#[path = "../fuzz/fuzz_targets/frame_calls.rs"]
mod frame_calls;
#[path = "../fuzz/fuzz_targets/mesh_edit_calls.rs"]
mod mesh_edit_calls;
#[path = "../fuzz/fuzz_targets/simulation_calls.rs"]
mod simulation_calls;
#[path = "../fuzz/fuzz_targets/solver_calls.rs"]
mod solver_calls;

use proptest::prelude::*;

/// Bytes biased towards what the decoders read as the sheet's range and small ids
/// (low values), with some raw bytes.
fn call_bytes() -> impl Strategy<Value = Vec<u8>> {
    prop::collection::vec(prop_oneof![4 => 0u8..224, 1 => any::<u8>()], 0..300)
}

proptest! {
    #![proptest_config(common::unpersisted(256, 6))]

    #[test]
    fn random_simulation_calls_keep_the_state_valid_or_unchanged(data in call_bytes()) {
        simulation_calls::run(&data);
    }

    #[test]
    fn random_frames_of_progressive_cuts_drags_and_tears_keep_the_state_valid_or_unchanged(
        data in call_bytes()
    ) {
        frame_calls::run(&data);
    }

    #[test]
    fn random_mesh_edits_keep_the_mesh_valid_or_unchanged(data in call_bytes()) {
        mesh_edit_calls::run(&data);
    }

    #[test]
    fn random_solver_calls_return_never_panic(data in call_bytes()) {
        solver_calls::run(&data);
    }

    #[test]
    fn random_block_solver_calls_return_never_panic(data in call_bytes()) {
        solver_calls::run_blocks(&data);
    }
}
