//! A single smooth cut right through the sheet: the lower piece falls.
//!
//! `cargo run --release --example single_cut [-- --out DIR] [--steps N]`; writes
//! `single_cut-rest.png` (cracks in red), `single_cut-deformed.png` and OBJs.

#[path = "support/scenario.rs"]
mod scenario;

use incise::CutPath;
use scenario::{Cut, p};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    scenario::run(
        "single_cut",
        50,
        false,
        vec![Cut::Material(vec![CutPath::cubic(
            p(-0.05, 0.45),
            p(0.3, 0.7),
            p(0.6, 0.25),
            p(1.05, 0.5),
        )?])],
    )
}
