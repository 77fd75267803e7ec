//! The linear algebra's public API (`incise::solve`) with any matrix, vectors and
//! settings: every call returns, `Ok` or a named `Err`. A panic or a hang is a bug.
#![no_main]

mod solver_calls;

libfuzzer_sys::fuzz_target!(|data: &[u8]| solver_calls::run(data));
