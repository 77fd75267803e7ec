//! A partial cut from the left edge that ends inside the sheet: a flap opens.
//!
//! `cargo run --release --example partial_cut [-- --out DIR] [--steps N]`; writes
//! `partial_cut-rest.png` (cracks in red), `partial_cut-deformed.png` and OBJs.

#[path = "support/scenario.rs"]
mod scenario;

use incise::CutPath;
use scenario::{Cut, p};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    scenario::run(
        "partial_cut",
        50,
        false,
        vec![Cut::Material(vec![CutPath::cubic(
            p(-0.05, 0.45),
            p(0.2, 0.6),
            p(0.45, 0.3),
            p(0.6, 0.5),
        )?])],
    )
}
