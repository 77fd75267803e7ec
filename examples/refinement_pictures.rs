//! Pictures of what node snapping and the bisection optimisation do to the triangles a
//! cut makes (docs/method.md): the circle punch of tests/cut_scenarios.rs (a 20 x 20
//! sheet, radius 0.2) cut three ways — neither, snapping only, snapping and refinement
//! (the defaults) — each drawn over the disc with every triangle coloured by its aspect
//! ratio l_max / l_min (3.10): blue up to 2.5, amber up to 3, red above.
//!
//! `cargo run --release --example refinement_pictures` writes
//! `refine-{plain,snapped,refined}.png` into `./incise-out` (`-- --out DIR` to change)
//! and prints a table of each variant's figures over the triangles the cut changed.

// Only the windowed rest-mesh drawing of the shared picture code is used here.
#[allow(dead_code)]
#[path = "support/picture.rs"]
mod picture;

use incise::cut::CutOptions;
use incise::{CutPath, Mesh, TriangleId};
use nalgebra::Point2;

fn colour(aspect_ratio: f64) -> [u8; 3] {
    if aspect_ratio <= 2.5 {
        [205, 222, 245]
    } else if aspect_ratio <= 3.0 {
        [250, 200, 110]
    } else {
        [240, 120, 110]
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let out = args
        .iter()
        .position(|a| a == "--out")
        .and_then(|i| args.get(i + 1))
        .map_or_else(|| std::path::PathBuf::from("incise-out"), Into::into);
    std::fs::create_dir_all(&out)?;
    let path = CutPath::circle(Point2::new(0.5, 0.5), 0.2)?;
    let variants = [
        (
            "plain",
            "no snapping, no refinement",
            CutOptions {
                snap_fraction: 0.0,
                refine: None,
                ..CutOptions::default()
            },
        ),
        (
            "snapped",
            "snapping, no refinement",
            CutOptions {
                refine: None,
                ..CutOptions::default()
            },
        ),
        (
            "refined",
            "snapping and refinement (the defaults)",
            CutOptions::default(),
        ),
    ];
    println!(
        "| variant | triangles changed | AR above 2.5 | AR above 3 | AR p95 | AR max | smallest angle (deg) | picture |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for (name, label, options) in variants {
        let mut mesh = Mesh::grid(20, 20, 1.0, 1.0)?;
        let report = mesh.cut(&path, &options)?;
        let changed = &report.delta.changed_triangles;
        let ratio = |t: TriangleId| mesh.aspect_ratio(t).unwrap_or(0.0);
        let above = |bound: f64| changed.iter().filter(|&&t| ratio(t) > bound).count();
        let q = mesh.quality_of(changed);
        let file = format!("refine-{name}.png");
        picture::rest_mesh_in(
            &mesh,
            &out.join(&file),
            560,
            Some([0.26, 0.26, 0.74, 0.74]),
            &|t| colour(ratio(t)),
        )?;
        println!(
            "| {label} | {} | {} | {} | {:.2} | {:.2} | {:.1} | {file} |",
            changed.len(),
            above(2.5),
            above(3.0),
            q.aspect_ratio.p95,
            q.aspect_ratio.max,
            q.min_angle_deg.min,
        );
    }
    Ok(())
}
