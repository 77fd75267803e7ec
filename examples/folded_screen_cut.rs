//! A sheet folded in half, cut through both layers by four clicks on screen.
//!
//! `cargo run --release --example folded_screen_cut [-- --out DIR] [--steps N]`; writes
//! `folded_screen_cut-rest.png` (cracks in red), `folded_screen_cut-deformed.png` and OBJs.

#[path = "support/scenario.rs"]
mod scenario;

#[allow(unused_imports)]
use incise::CutPath as _;
use scenario::Cut;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    scenario::run(
        "folded_screen_cut",
        21,
        true,
        vec![Cut::Screen([
            [0.26 * 800.0, 1.1 * 800.0],
            [0.22 * 800.0, 0.7 * 800.0],
            [0.28 * 800.0, 0.3 * 800.0],
            [0.24 * 800.0, -0.1 * 800.0],
        ])],
    )
}
