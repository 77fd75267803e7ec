//! The `solvers` target's calls with matrices of full 3 x 3 vertex blocks, which the
//! direct solver analyses on their vertex graph: any blocks, vectors and settings, the
//! fields tampered with between calls. A panic or a hang is a bug.
#![no_main]

mod solver_calls;

libfuzzer_sys::fuzz_target!(|data: &[u8]| solver_calls::run_blocks(data));
