//! Tearing: a notched sheet with a strength, held by its left and right edges and pulled
//! apart, tears from the notch's tip up to its top edge and falls into two halves; the
//! same pull without the notch stays below the strength and holds.
//!
//! `cargo run --release --example tear [-- --out DIR] [--steps N]` (`N` steps of the
//! pull, 50 by default); writes `tear-rest.png` (the crack in red) and
//! `tear-deformed.png`.

#[path = "support/cli.rs"]
mod cli;
#[allow(dead_code)]
#[path = "support/picture.rs"]
mod picture;

use incise::{CutPath, Damping, Material, Mesh, SimConfig, SimEvent, Simulation, VertexId};
use nalgebra::{Point2, Point3, Vector3};

const DT: f64 = 1.0 / 60.0;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (out, steps) = cli::out_and_steps(50)?;
    std::fs::create_dir_all(&out)?;
    let n = 21;
    let material = Material {
        damping: Damping {
            mass: 2.0,
            stiffness: 0.0,
        },
        strength: Some(3.0e4),
        ..Material::default()
    };
    let config = SimConfig {
        gravity: Vector3::zeros(),
        ..SimConfig::default()
    };
    let mut sim = Simulation::new(Mesh::grid(n, n, 1.0, 1.0)?, material, config)?;
    let left: Vec<VertexId> = (0..n).map(|j| VertexId((j * n) as u32)).collect();
    let right: Vec<VertexId> = (0..n).map(|j| VertexId((j * n + n - 1) as u32)).collect();
    sim.set_pinned(&left, true)?;
    sim.set_pinned(&right, true)?;
    sim.prepare_for_cutting(5_000, 10_000)?;
    // A notch up from the bottom edge.
    sim.cut(&CutPath::polyline(&[
        Point2::new(0.5, -0.05),
        Point2::new(0.5, 0.3),
    ])?)?;
    let shift = Vector3::x() * 0.1 * DT;
    let mut tears = 0;
    for step in 0..steps {
        for &v in &left {
            let x = sim.positions()[v.index()];
            sim.move_pinned(v, x - shift)?;
        }
        for &v in &right {
            let x = sim.positions()[v.index()];
            sim.move_pinned(v, x + shift)?;
        }
        sim.step(DT)?;
        for event in sim.poll_events() {
            if let SimEvent::Tore {
                stress,
                pieces_after,
                ..
            } = event
            {
                tears += 1;
                println!(
                    "step {step}: tore at {:.0} kPa, {pieces_after} piece(s)",
                    stress / 1e3
                );
            }
        }
    }
    println!(
        "{tears} tears, {} pieces, energy {:.3e} J",
        sim.piece_count(),
        sim.energy().total()
    );
    picture::rest_mesh(sim.mesh(), &out.join("tear-rest.png"), 600)?;
    let camera = picture::look_at(
        Point3::new(0.5, -1.4, 1.2),
        Point3::new(0.5, 0.5, 0.0),
        Vector3::z(),
        0.9,
        1.0,
    );
    picture::deformed(
        sim.mesh(),
        sim.positions(),
        &camera,
        &out.join("tear-deformed.png"),
        [600, 600],
    )?;
    println!("wrote {}", out.display());
    Ok(())
}
