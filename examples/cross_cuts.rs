//! Two cuts that cross, made in one call: four pieces.
//!
//! `cargo run --release --example cross_cuts [-- --out DIR] [--steps N]`; writes
//! `cross_cuts-rest.png` (cracks in red), `cross_cuts-deformed.png` and OBJs.

#[path = "support/scenario.rs"]
mod scenario;

use incise::CutPath;
use scenario::{Cut, p};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    scenario::run(
        "cross_cuts",
        50,
        false,
        vec![Cut::Material(vec![
            CutPath::cubic(p(-0.05, 0.42), p(0.3, 0.6), p(0.6, 0.3), p(1.05, 0.55))?,
            CutPath::cubic(p(0.47, -0.05), p(0.3, 0.3), p(0.7, 0.6), p(0.52, 1.05))?,
        ])],
    )
}
