//! Frames of a game loop while a blade moves and the cloth tears, as a sequence of calls
//! read from the bytes: progressive, dragged, surface and blade cuts, pulls, pins, cut
//! options and steps. Any call may be refused; a refused call must leave the state
//! exactly as it was, an accepted one a conformal mesh with finite state. A panic is a
//! bug.
#![no_main]

mod frame_calls;

libfuzzer_sys::fuzz_target!(|data: &[u8]| frame_calls::run(data));
