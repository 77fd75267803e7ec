//! A circle punched out of the sheet: the disc falls through.
//!
//! `cargo run --release --example punch [-- --out DIR] [--steps N]`; writes
//! `punch-rest.png` (cracks in red), `punch-deformed.png` and OBJs.

#[path = "support/scenario.rs"]
mod scenario;

use incise::CutPath;
use scenario::{Cut, p};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    scenario::run(
        "punch",
        50,
        false,
        vec![Cut::Material(vec![CutPath::circle(p(0.5, 0.55), 0.2)?])],
    )
}
