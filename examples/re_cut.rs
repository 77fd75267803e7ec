//! A partial cut, then a second cut across its crack.
//!
//! `cargo run --release --example re_cut [-- --out DIR] [--steps N]`; writes
//! `re_cut-rest.png` (cracks in red), `re_cut-deformed.png` and OBJs.

#[path = "support/scenario.rs"]
mod scenario;

use incise::CutPath;
use scenario::{Cut, p};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    scenario::run(
        "re_cut",
        50,
        false,
        vec![
            Cut::Material(vec![CutPath::cubic(
                p(-0.05, 0.5),
                p(0.2, 0.6),
                p(0.4, 0.4),
                p(0.6, 0.5),
            )?]),
            Cut::Material(vec![CutPath::polyline(&[p(0.35, 0.2), p(0.4, 0.8)])?]),
        ],
    )
}
