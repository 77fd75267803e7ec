//! Kirigami: twenty staggered slits; the sheet stretches into a lattice.
//!
//! `cargo run --release --example kirigami [-- --out DIR] [--steps N]`; writes
//! `kirigami-rest.png` (cracks in red), `kirigami-deformed.png` and OBJs.

#[path = "support/scenario.rs"]
mod scenario;

use incise::CutPath;
use scenario::{Cut, p};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    scenario::run("kirigami", 50, false, {
        let mut slits = Vec::new();
        for row in 0..4 {
            for col in 0..5 {
                let y = 0.2 + 0.15 * row as f64;
                let x = 0.04 + 0.19 * col as f64 + if row % 2 == 1 { 0.095 } else { 0.0 };
                slits.push(CutPath::polyline(&[p(x, y), p(x + 0.14, y)])?);
            }
        }
        vec![Cut::Material(slits)]
    })
}
