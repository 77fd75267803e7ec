//! The README's main job: hang the thesis's sheet by its top edge, cut it with a Bézier
//! curve drawn as four clicks through a camera, punch a circle out of it, simulate two
//! seconds, report what happened and write pictures (PNG) and OBJs.
//!
//! `cargo run --release --example quickstart [-- --out DIR] [--steps N]`
//! (default `./incise-out`, 120 steps of 1/60 s).

#[path = "support/cli.rs"]
mod cli;
#[path = "support/picture.rs"]
mod picture;

use incise::{CutPath, Damping, Material, Mesh, SimConfig, Simulation, VertexId};
use nalgebra::{Matrix4, Point2, Point3, Vector3};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (out, steps) = cli::out_and_steps(120)?;

    let n = 50;
    let sheet = Mesh::grid(n, n, 1.0, 1.0)?;
    let material = Material {
        damping: Damping {
            mass: 0.3,
            stiffness: 0.0,
        },
        ..Material::default()
    };
    let mut sim = Simulation::new(sheet, material, SimConfig::default())?;
    let top: Vec<VertexId> = (0..n).map(|i| VertexId((n * (n - 1) + i) as u32)).collect();
    sim.set_pinned(&top, true)?;
    // What a game would do while loading: the cuts to come then cost only what they
    // change (no broad phase to build, no table to grow inside their frame).
    sim.prepare_for_cutting(2_000, 4_000)?;
    println!("incise quickstart: the thesis's 50 x 50 sheet, pinned along its top edge");
    println!(
        "  {} vertices, {} triangles",
        sim.mesh().vertex_count(),
        sim.mesh().triangle_count()
    );

    // Four clicks on an 800 x 800 window looking straight down at the sheet: a Bézier
    // partial cut from the left edge into the sheet.
    #[rustfmt::skip]
    let top_view = Matrix4::new(
        2.0, 0.0, 0.0, -1.0,
        0.0, 2.0, 0.0, -1.0,
        0.0, 0.0, -1.0, 0.0,
        0.0, 0.0, 0.0, 1.0,
    );
    let click = |x: f64, y: f64| [x * 800.0, (1.0 - y) * 800.0];
    let clicks = [
        click(-0.05, 0.3),
        click(0.3, 0.55),
        click(0.5, 0.1),
        click(0.7, 0.35),
    ];
    let cut = sim.cut_screen(&top_view, [800.0, 800.0], &clicks)?;
    println!(
        "  Bezier cut from 4 clicks: {} triangles crossed, {} piece(s), {:.2} ms (refine {:.2}, assemble {:.2})",
        cut.crossed_triangles,
        cut.pieces,
        cut.time_ms.total,
        cut.time_ms.refine,
        cut.time_ms.assemble
    );
    // A punch: a circle cuts a disc out, which then falls.
    let punch = sim.cut(&CutPath::circle(Point2::new(0.55, 0.7), 0.15)?)?;
    println!(
        "  punch: {} triangles crossed, {} piece(s), crack within {:.1e} m of the circle, {:.2} ms",
        punch.crossed_triangles, punch.pieces, punch.max_deviation, punch.time_ms.total
    );
    std::fs::create_dir_all(&out)?;
    picture::rest_mesh(sim.mesh(), &out.join("rest.png"), 900)?;

    let mut times = Vec::with_capacity(steps);
    for _ in 0..steps {
        times.push(sim.step(1.0 / 60.0)?.time_ms);
    }
    times.sort_by(f64::total_cmp);
    let median = times.get(times.len() / 2).copied().unwrap_or(0.0);
    let q = sim.mesh().quality();
    println!(
        "  {} steps of 1/60 s: median {:.2} ms a step (direct solver); {} vertices, {} piece(s)",
        steps,
        median,
        sim.mesh().vertex_count(),
        sim.piece_count()
    );
    println!(
        "  aspect ratio mean {:.2} p95 {:.2} max {:.2}; smallest angle {:.1} deg",
        q.aspect_ratio.mean, q.aspect_ratio.p95, q.aspect_ratio.max, q.min_angle_deg.min
    );

    let view = picture::look_at(
        Point3::new(2.2, -1.6, 0.9),
        Point3::new(0.5, 0.7, -0.5),
        Vector3::z(),
        0.75,
        4.0 / 3.0,
    );
    picture::deformed(
        sim.mesh(),
        sim.positions(),
        &view,
        &out.join("deformed.png"),
        [800, 600],
    )?;
    std::fs::write(out.join("rest.obj"), sim.mesh().to_obj())?;
    std::fs::write(
        out.join("deformed.obj"),
        sim.mesh().to_obj_with_positions(sim.positions())?,
    )?;
    println!(
        "  wrote rest.png (cracks in red), deformed.png (UV checkerboard), rest.obj, deformed.obj to {}",
        out.display()
    );
    Ok(())
}
