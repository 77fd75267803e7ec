//! The `Simulation` API a game loop drives, as a sequence of calls read from the bytes:
//! steps, cuts in material space and through a camera, pins, forces, moved pins,
//! preparation and snapshots. Any call may be refused; a refused call must leave the
//! state exactly as it was (its snapshot unchanged), an accepted one a conformal mesh
//! and finite positions; a snapshot loads back equal. A panic is a bug.
#![no_main]

mod simulation_calls;

libfuzzer_sys::fuzz_target!(|data: &[u8]| simulation_calls::run(data));
