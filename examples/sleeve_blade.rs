//! A textured sleeve (an open tube with a UV seam down its side, as a game asset's sleeve
//! has) hanging from its top ring, cut off by a slanted blade half-way through a run:
//! the blade crosses the seam, each side keeps its own texture coordinates, so the
//! checkerboard stays continuous across the seam after the cut, and the cut-off cuff
//! falls.
//!
//! `cargo run --release --example sleeve_blade [-- --out DIR] [--steps N]`; writes
//! `sleeve_blade-before.png` (the moment of the cut) and `sleeve_blade-after.png` (`N`
//! steps later, 14 by default).

#[path = "support/cli.rs"]
mod cli;
#[allow(dead_code)]
#[path = "support/picture.rs"]
mod picture;

use incise::{Blade, Damping, Material, Mesh, SimConfig, Simulation, VertexId};
use nalgebra::{Point3, Vector3};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (out, steps) = cli::out_and_steps(14)?;
    std::fs::create_dir_all(&out)?;

    // A sleeve 0.6 m long, 0.15 m in radius, its seam facing the camera.
    let sleeve = Mesh::tube(0.15, 0.6, 48, 25)?;
    println!(
        "sleeve: {} triangles, {} seam edges",
        sleeve.triangle_count(),
        sleeve.seam_edge_count()
    );
    let material = Material {
        damping: Damping {
            mass: 0.3,
            ..Material::default().damping
        },
        ..Material::default()
    };
    let mut sim = Simulation::new(sleeve, material, SimConfig::default())?;
    let top: Vec<VertexId> = (0..sim.mesh().vertex_count())
        .map(|v| VertexId(v as u32))
        .filter(|v| sim.positions()[v.index()].z > 0.6 - 1e-9)
        .collect();
    sim.set_pinned(&top, true)?;
    sim.prepare_for_cutting(10_000, 20_000)?;
    for _ in 0..10 {
        sim.step(1.0 / 60.0)?;
    }
    // A slanted blade through the lower third, across the seam.
    let blade = Blade::plane(Point3::new(0.0, 0.0, 0.2), Vector3::new(0.35, 0.0, 1.0))?;
    let report = sim.cut_blade(&blade)?;
    println!(
        "cut: {} triangles crossed, {} pieces, crack within {:.1e} m of the blade, {:.2} ms",
        report.crossed_triangles, report.pieces, report.max_deviation, report.time_ms.total
    );
    println!(
        "after the cut: {} seam edges (each side keeps its own coordinates)",
        sim.mesh().seam_edge_count()
    );
    let camera = picture::look_at(
        Point3::new(1.3, 0.35, 0.55),
        Point3::new(0.0, 0.0, 0.2),
        Vector3::z(),
        0.8,
        1.0,
    );
    let size = [800, 800];
    picture::deformed(
        sim.mesh(),
        sim.positions(),
        &camera,
        &out.join("sleeve_blade-before.png"),
        size,
    )?;
    for _ in 0..steps {
        sim.step(1.0 / 60.0)?;
    }
    picture::deformed(
        sim.mesh(),
        sim.positions(),
        &camera,
        &out.join("sleeve_blade-after.png"),
        size,
    )?;
    println!("after {steps} steps: energy {:.4} J", sim.energy().total());
    Ok(())
}
