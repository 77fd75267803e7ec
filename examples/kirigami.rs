//! Kirigami: twenty staggered slits; the sheet stretches into a lattice.
//!
//! `cargo run --release --example kirigami [-- --out DIR] [--steps N]`; writes
//! `kirigami-rest.png` (cracks in red), `kirigami-deformed.png` and OBJs.

#[path = "support/scenario.rs"]
mod scenario;
#[allow(dead_code)]
#[path = "support/sheets.rs"]
mod sheets;

use scenario::Cut;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    scenario::run(
        "kirigami",
        50,
        false,
        vec![Cut::Material(sheets::kirigami_slits()?)],
    )
}
