//! A corner cut out, then the cut-out corner cut again.
//!
//! `cargo run --release --example corner_cut_again [-- --out DIR] [--steps N]`; writes
//! `corner_cut_again-rest.png` (cracks in red), `corner_cut_again-deformed.png` and OBJs.

#[path = "support/scenario.rs"]
mod scenario;

use incise::CutPath;
use scenario::{Cut, p};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    scenario::run(
        "corner_cut_again",
        50,
        false,
        vec![
            Cut::Material(vec![CutPath::cubic(
                p(0.55, -0.05),
                p(0.6, 0.2),
                p(0.8, 0.4),
                p(1.05, 0.45),
            )?]),
            Cut::Material(vec![CutPath::polyline(&[p(0.7, -0.05), p(1.05, 0.3)])?]),
        ],
    )
}
