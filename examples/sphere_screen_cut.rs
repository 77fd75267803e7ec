//! A sphere hanging from its top, cut in two by a stroke drawn across it on screen: the
//! stroke's planes through the eye cut both the near and the far side, and the lower
//! part falls.
//!
//! `cargo run --release --example sphere_screen_cut [-- --out DIR] [--steps N]`; writes
//! `sphere_screen_cut-before.png` and `sphere_screen_cut-after.png` (the deformed sphere
//! through the same camera, just after the cut and `N` steps later, 15 by default).

#[path = "support/cli.rs"]
mod cli;
#[allow(dead_code)]
#[path = "support/picture.rs"]
mod picture;

use incise::{Material, Mesh, ScreenLayers, SimConfig, Simulation, VertexId};
use nalgebra::{Point3, Vector3};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (out, steps) = cli::out_and_steps(15)?;
    std::fs::create_dir_all(&out)?;

    let sphere = Mesh::icosphere(0.5, 4)?;
    let mut sim = Simulation::new(sphere, Material::default(), SimConfig::default())?;
    let top: Vec<VertexId> = (0..sim.mesh().vertex_count())
        .map(|v| VertexId(v as u32))
        .filter(|v| sim.positions()[v.index()].z > 0.47)
        .collect();
    sim.set_pinned(&top, true)?;
    let camera = picture::look_at(
        Point3::new(0.4, -2.6, 0.6),
        Point3::new(0.0, 0.0, -0.2),
        Vector3::z(),
        0.9,
        1.0,
    );
    // Four clicks across the sphere, a little below its middle, slightly curved.
    let clicks = [
        [60.0, 380.0],
        [260.0, 330.0],
        [540.0, 420.0],
        [740.0, 360.0],
    ];
    let report = sim.cut_screen_layers(&camera, [800.0, 800.0], &clicks, ScreenLayers::All)?;
    println!(
        "cut: {} triangles crossed, {} pieces, chords within {:.3} px of the stroke, {:.2} ms",
        report.crossed_triangles, report.pieces, report.max_deviation, report.time_ms.total
    );
    let size = [800, 800];
    picture::deformed(
        sim.mesh(),
        sim.positions(),
        &camera,
        &out.join("sphere_screen_cut-before.png"),
        size,
    )?;
    for _ in 0..steps {
        sim.step(1.0 / 60.0)?;
    }
    picture::deformed(
        sim.mesh(),
        sim.positions(),
        &camera,
        &out.join("sphere_screen_cut-after.png"),
        size,
    )?;
    println!("after {steps} steps: energy {:.4} J", sim.energy().total());
    Ok(())
}
