//! The surface cut's two speed aims, measured side by side in one run:
//!
//! 1. a blade across a closed sphere costs no more per crossed triangle than the same
//!    kind of cut of the flat 50 x 50 sheet (a blade, and a material-space line);
//! 2. a screen stroke across a 200,000-triangle torus costs no more than 1.5x the same
//!    size of stroke (about as many crossed triangles) across a 5,000-triangle one.
//!
//! Each cut starts from a fresh copy of a prepared mesh or simulation (made outside the
//! timing; a simulation through its snapshot); medians over `--reps` cuts (at most 7 on
//! the large model). `cargo run --release --example surface_speed
//! [-- --reps N] [--small]` (`--small`: a 20,000-triangle torus instead, for a quick run).

use std::time::Instant;

use incise::{Blade, CutOptions, CutPath, Cutter, Material, Mesh, SimConfig, Simulation};
use nalgebra::{Isometry3, Matrix4, Perspective3, Point2, Point3, Vector3};

/// One way of cutting a mesh with a prepared cutter.
type CutFn<'a> = dyn Fn(&mut Cutter, &mut Mesh) -> incise::Result<incise::CutReport> + 'a;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Median milliseconds of a cut made `reps` times on fresh copies, and what it crossed.
fn cut_median(
    mesh: &Mesh,
    reps: usize,
    cut: &CutFn,
) -> Result<(f64, usize), Box<dyn std::error::Error>> {
    let mut prepared = Cutter::new();
    prepared.prepare(mesh);
    let mut times = Vec::with_capacity(reps);
    let mut crossed = 0;
    for _ in 0..reps {
        let (mut copy, mut cutter) = (mesh.clone(), prepared.clone());
        copy.reserve(20_000, 40_000)?;
        cutter.reserve(&copy, 20_000, 40_000)?;
        let report = cut(&mut cutter, &mut copy)?;
        crossed = report.crossed_triangles;
        times.push(report.time_ms.total);
    }
    Ok((median(times), crossed))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let reps: usize = match args.iter().position(|a| a == "--reps") {
        Some(i) => args.get(i + 1).ok_or("--reps needs a count")?.parse()?,
        None => 21,
    };
    let small = args.iter().any(|a| a == "--small");
    let options = CutOptions::default();

    println!("## A cut per crossed triangle: curved against flat (refinement on)\n");
    println!("| cut | triangles | crossed | median ms | µs per crossed triangle |");
    println!("|---|---|---|---|---|");
    let sheet = Mesh::grid(50, 50, 1.0, 1.0)?;
    let sphere = Mesh::icosphere(0.5, 4)?;
    let slant = Vector3::new(1.0, 0.35, 0.0);
    let flat_blade = Blade::plane(Point3::new(0.41, 0.5, 0.0), slant)?;
    let line = CutPath::polyline(&[Point2::new(0.55, -0.05), Point2::new(0.2, 1.05)])?;
    let sphere_blade = Blade::plane(Point3::new(0.0, 0.0, 0.03), Vector3::new(0.2, 0.1, 1.0))?;
    let rows: [(&str, &Mesh, Box<CutFn>); 3] = [
        (
            "blade across the flat 50 x 50 sheet",
            &sheet,
            Box::new(|c: &mut Cutter, m: &mut Mesh| c.cut_blade(m, &flat_blade, &options)),
        ),
        (
            "material-space line across the flat sheet",
            &sheet,
            Box::new(|c: &mut Cutter, m: &mut Mesh| c.cut(m, &line, &options)),
        ),
        (
            "blade across a closed sphere",
            &sphere,
            Box::new(|c: &mut Cutter, m: &mut Mesh| c.cut_blade(m, &sphere_blade, &options)),
        ),
    ];
    let mut per_crossed = Vec::new();
    for (name, mesh, cut) in &rows {
        let (ms, crossed) = cut_median(mesh, reps, cut.as_ref())?;
        let each = 1e3 * ms / crossed.max(1) as f64;
        per_crossed.push(each);
        println!(
            "| {name} | {} | {crossed} | {ms:.3} | {each:.2} |",
            mesh.triangle_count()
        );
    }
    println!(
        "\nsphere / flat blade: {:.2}; sphere / flat line: {:.2} (aim: at most 1.2)\n",
        per_crossed[2] / per_crossed[0],
        per_crossed[2] / per_crossed[1]
    );

    println!("## A screen stroke through the camera: a large model against a small one\n");
    println!(
        "| torus | triangles | crossed | cut ms (locate to refine) | assembly ms | whole call ms |"
    );
    println!("|---|---|---|---|---|---|");
    let camera: Matrix4<f64> = Perspective3::new(1.0, 0.8, 0.1, 100.0).to_homogeneous()
        * Isometry3::look_at_rh(
            &Point3::new(0.0, -4.0, 2.0),
            &Point3::origin(),
            &Vector3::z(),
        )
        .to_homogeneous();
    let large = if small { (200, 100) } else { (500, 200) };
    let mut medians = Vec::new();
    for (around, across) in [(100usize, 25usize), large] {
        let torus = Mesh::torus(1.2, 0.4, around, across)?;
        let n = torus.triangle_count();
        let mut sim = Simulation::new(torus, Material::default(), SimConfig::default())?;
        sim.prepare_for_cutting(20_000, 40_000)?;
        // A stroke as long as about 25 triangles of this torus, across its near side.
        let half = 0.5 * 25.0 * 800.0 / (2.0 * around as f64);
        let y = 500.0;
        let clicks = [
            [400.0 - half, y],
            [400.0 - half / 3.0, y + 2.0],
            [400.0 + half / 3.0, y - 2.0],
            [400.0 + half, y],
        ];
        let (mut cut, mut assemble, mut whole) = (Vec::new(), Vec::new(), Vec::new());
        let mut crossed = 0;
        for _ in 0..reps.min(if n > 50_000 { 7 } else { reps }) {
            // Loads prepared for cuts, as `sim` is.
            let mut copy = Simulation::from_snapshot(sim.snapshot())?;
            let start = Instant::now();
            let report = copy.cut_screen(&camera, [800.0, 800.0], &clicks)?;
            whole.push(start.elapsed().as_secs_f64() * 1e3);
            let t = report.time_ms;
            cut.push(t.locate + t.triangulate + t.separate + t.refine);
            assemble.push(t.assemble);
            crossed = report.crossed_triangles;
        }
        let row = (median(cut), median(assemble), median(whole));
        println!(
            "| {around} x {across} | {n} | {crossed} | {:.3} | {:.3} | {:.3} |",
            row.0, row.1, row.2
        );
        medians.push(row);
    }
    println!(
        "\nlarge / small: cut {:.2}, assembly {:.2}, whole call {:.2} (aim: at most 1.5)",
        medians[1].0 / medians[0].0,
        medians[1].1 / medians[0].1,
        medians[1].2 / medians[0].2
    );
    Ok(())
}
