//! What every scenario example does: build the sheet, pin its top edge, cut, simulate a
//! second, print a line and write `NAME-rest.png`, `NAME-deformed.png` and OBJs into the
//! output folder (default `./incise-out`; `--out DIR`, `--steps N`).

use incise::{CutPath, Damping, Material, Mesh, SimConfig, Simulation, VertexId};
use nalgebra::{Point2, Point3, Vector3};

#[path = "cli.rs"]
mod cli;
#[path = "picture.rs"]
mod picture;

/// One cut of a scenario (each example uses some of the variants).
#[allow(dead_code)]
pub enum Cut {
    /// In material coordinates; several paths are cut at once.
    Material(Vec<CutPath>),
    /// Four clicks through a top-down camera over the unit square (800 x 800 pixels).
    Screen([[f64; 2]; 4]),
}

/// A material-space point (shorthand for the examples' paths).
#[allow(dead_code)]
pub fn p(x: f64, y: f64) -> Point2<f64> {
    Point2::new(x, y)
}

/// Run a scenario on an `n` x `n` sheet, `folded` in half along x = 0.5 before cutting.
pub fn run(
    name: &str,
    n: usize,
    folded: bool,
    cuts: Vec<Cut>,
) -> Result<(), Box<dyn std::error::Error>> {
    let (out, steps) = cli::out_and_steps(60)?;
    let material = Material {
        damping: Damping {
            mass: 0.3,
            stiffness: 0.0,
        },
        ..Material::default()
    };
    let mut sim = Simulation::new(Mesh::grid(n, n, 1.0, 1.0)?, material, SimConfig::default())?;
    if folded {
        let mut s = sim.snapshot();
        for p in &mut s.positions {
            if p[0] > 0.5 {
                let over = p[0] - 0.5;
                *p = [0.5 - over, p[1], 0.02 * (over / 0.5).min(1.0).sqrt()];
            }
        }
        sim = Simulation::from_snapshot(s)?;
    }
    let top: Vec<VertexId> = (0..n).map(|i| VertexId((n * (n - 1) + i) as u32)).collect();
    sim.set_pinned(&top, true)?;
    #[rustfmt::skip]
    let top_view = nalgebra::Matrix4::new(
        2.0, 0.0, 0.0, -1.0,
        0.0, 2.0, 0.0, -1.0,
        0.0, 0.0, -1.0, 0.0,
        0.0, 0.0, 0.0, 1.0,
    );
    let mut line = format!("{name}:");
    for cut in &cuts {
        let r = match cut {
            Cut::Material(paths) => sim.cut_all(paths)?,
            Cut::Screen(clicks) => sim.cut_screen(&top_view, [800.0, 800.0], clicks)?,
        };
        line += &format!(
            " cut {} triangles in {:.2} ms ({} pieces);",
            r.crossed_triangles, r.time_ms.total, r.pieces
        );
    }
    std::fs::create_dir_all(&out)?;
    picture::rest_mesh(sim.mesh(), &out.join(format!("{name}-rest.png")), 700)?;
    for _ in 0..steps {
        sim.step(1.0 / 60.0)?;
    }
    let view = picture::look_at(
        Point3::new(2.2, -1.6, 0.9),
        Point3::new(0.5, 0.6, -0.3),
        Vector3::z(),
        0.8,
        4.0 / 3.0,
    );
    picture::deformed(
        sim.mesh(),
        sim.positions(),
        &view,
        &out.join(format!("{name}-deformed.png")),
        [800, 600],
    )?;
    std::fs::write(out.join(format!("{name}-rest.obj")), sim.mesh().to_obj())?;
    std::fs::write(
        out.join(format!("{name}-deformed.obj")),
        sim.mesh().to_obj_with_positions(sim.positions())?,
    )?;
    let q = sim.mesh().quality();
    println!(
        "{line} {} vertices, max aspect ratio {:.2}; wrote {name}-*.png/obj to {}",
        sim.mesh().vertex_count(),
        q.aspect_ratio.max,
        out.display()
    );
    Ok(())
}
