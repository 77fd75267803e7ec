//! The README's main job: build the thesis's sheet, report its quality, write it as OBJ.
//!
//! `cargo run --release --example quickstart [-- --out DIR]` (default `./incise-out`).
//! Later versions grow this into a cut and a simulation.

use std::path::PathBuf;
use std::time::Instant;

use incise::Mesh;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let out = args
        .iter()
        .position(|a| a == "--out")
        .and_then(|i| args.get(i + 1))
        .map_or_else(|| PathBuf::from("incise-out"), PathBuf::from);

    let start = Instant::now();
    let sheet = Mesh::grid(50, 50, 1.0, 1.0)?;
    let built = start.elapsed();
    sheet.check_conformity()?;
    let q = sheet.quality();

    println!("incise quickstart: the thesis's 50 x 50 sheet");
    println!(
        "  {} vertices, {} triangles, {} edges, {} piece(s), built in {:.2} ms",
        sheet.vertex_count(),
        sheet.triangle_count(),
        sheet.edge_count(),
        sheet.components().count,
        built.as_secs_f64() * 1e3
    );
    println!(
        "  aspect ratio mean {:.3} max {:.3}; min angle {:.1} deg; rest area {:.6} m^2",
        q.aspect_ratio.mean,
        q.aspect_ratio.max,
        q.min_angle_deg.min,
        sheet.rest_area()
    );
    std::fs::create_dir_all(&out)?;
    let path = out.join("sheet.obj");
    std::fs::write(&path, sheet.to_obj())?;
    println!("  wrote {}", path.display());
    Ok(())
}
