//! The README's main job: build the thesis's sheet, cut it with a Bézier curve from four
//! clicks and punch a circle out of it, report what happened and write the result as OBJ.
//!
//! `cargo run --release --example quickstart [-- --out DIR]` (default `./incise-out`).
//! The simulation joins this example when the FEM lands.

use std::path::PathBuf;
use std::time::Instant;

use incise::{CutOptions, CutPath, Mesh};
use nalgebra::Point2;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let out = args
        .iter()
        .position(|a| a == "--out")
        .and_then(|i| args.get(i + 1))
        .map_or_else(|| PathBuf::from("incise-out"), PathBuf::from);

    let start = Instant::now();
    let mut sheet = Mesh::grid(50, 50, 1.0, 1.0)?;
    let built = start.elapsed();
    sheet.prepare_for_cutting();
    println!("incise quickstart: the thesis's 50 x 50 sheet");
    println!(
        "  {} vertices, {} triangles, built in {:.2} ms",
        sheet.vertex_count(),
        sheet.triangle_count(),
        built.as_secs_f64() * 1e3
    );

    // Four clicks: a cubic Bézier partial cut from the left edge into the sheet.
    let p = Point2::new;
    let bezier = CutPath::cubic(p(-0.05, 0.3), p(0.3, 0.55), p(0.5, 0.1), p(0.7, 0.35))?;
    let cut = sheet.cut(&bezier, &CutOptions::default())?;
    println!(
        "  Bezier cut: {} triangles crossed, {} vertices snapped onto the path, {} piece(s), {:.3} ms",
        cut.crossed_triangles, cut.snapped_vertices, cut.pieces, cut.time_ms.total
    );
    // A punch: a circle cuts a disc out.
    let punch = CutPath::circle(p(0.55, 0.7), 0.15)?;
    let cut = sheet.cut(&punch, &CutOptions::default())?;
    println!(
        "  punch: {} triangles crossed, {} piece(s), crack within {:.1e} m of the circle, {:.3} ms",
        cut.crossed_triangles, cut.pieces, cut.max_deviation, cut.time_ms.total
    );

    sheet.check_conformity()?;
    let q = sheet.quality();
    println!(
        "  after the cuts: {} vertices, {} triangles, conformal, rest area {:.12} m^2",
        sheet.vertex_count(),
        sheet.triangle_count(),
        sheet.rest_area()
    );
    println!(
        "  aspect ratio mean {:.3} p95 {:.3} max {:.3}; smallest angle {:.1} deg",
        q.aspect_ratio.mean, q.aspect_ratio.p95, q.aspect_ratio.max, q.min_angle_deg.min
    );
    std::fs::create_dir_all(&out)?;
    let path = out.join("sheet.obj");
    std::fs::write(&path, sheet.to_obj())?;
    println!("  wrote {}", path.display());
    Ok(())
}
