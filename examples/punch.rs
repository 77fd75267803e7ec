//! A circle punched out of the sheet: the disc falls through.
//!
//! `cargo run --release --example punch [-- --out DIR] [--steps N]`; writes
//! `punch-rest.png` (cracks in red), `punch-deformed.png` and OBJs.

#[path = "support/scenario.rs"]
mod scenario;

use incise::CutPath;
use nalgebra::Point2;
use scenario::Cut;

#[allow(dead_code)]
fn p(x: f64, y: f64) -> Point2<f64> {
    Point2::new(x, y)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    scenario::run(
        "punch",
        50,
        false,
        vec![Cut::Material(vec![CutPath::circle(p(0.5, 0.55), 0.2)?])],
    )
}
