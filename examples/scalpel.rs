//! A scalpel drawn across the hanging 50 x 50 sheet through a camera over 60
//! frames: each frame the blade's pixel moves along a curved stroke on screen, is carried
//! onto the sheet as it is at that frame (`Simulation::drag_cut_to`), and the crack
//! follows it; a step runs between moves, so the sheet moves under the blade. The stroke
//! starts and ends beside the sheet, so the cut enters and leaves through its borders and
//! the lower part falls. Prints the moves' costs and writes the view half-way and after.
//!
//! `cargo run --release --example scalpel [-- --out DIR] [--steps N]` (`N` steps after
//! the cut, 30 by default); writes `scalpel-half.png` and `scalpel-after.png`.

#[path = "support/cli.rs"]
mod cli;
#[allow(dead_code)]
#[path = "support/picture.rs"]
mod picture;
#[allow(dead_code)]
#[path = "support/sheets.rs"]
mod sheets;

use std::time::Instant;

use incise::Camera;
use nalgebra::{Point3, Vector3};

const DT: f64 = 1.0 / 60.0;
/// Frames the blade takes to cross the screen.
const FRAMES: usize = 60;
/// The view, pixels.
const SIZE: [u32; 2] = [640, 640];

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (out, steps) = cli::out_and_steps(30)?;
    std::fs::create_dir_all(&out)?;
    // Two and a half seconds into its fall: hanging, still swinging a little.
    let mut sim = sheets::hanging(50, 150, 4_000)?;
    let view = picture::look_at(
        Point3::new(0.5, -1.1, -0.25),
        Point3::new(0.5, 1.0, -0.5),
        Vector3::z(),
        0.9,
        1.0,
    );
    let viewport = [SIZE[0] as f64, SIZE[1] as f64];
    let camera = Camera::new(view, viewport)?;
    // Where the sheet is on screen now: the stroke crosses it a little below the middle,
    // from 60 pixels left of it to 60 right, bending down and up.
    let (lo, hi) = camera.project_all(sim.positions()).iter().flatten().fold(
        ([f64::MAX; 2], [f64::MIN; 2]),
        |(lo, hi), q| {
            let p = [
                (q.x + 1.0) * 0.5 * viewport[0],
                (1.0 - q.y) * 0.5 * viewport[1],
            ];
            (
                [lo[0].min(p[0]), lo[1].min(p[1])],
                [hi[0].max(p[0]), hi[1].max(p[1])],
            )
        },
    );
    let y = lo[1] + 0.55 * (hi[1] - lo[1]);
    let (x0, x1) = (lo[0] - 60.0, hi[0] + 60.0);
    let control = [
        [x0, y],
        [x0 + 0.35 * (x1 - x0), y + 90.0],
        [x0 + 0.65 * (x1 - x0), y - 90.0],
        [x1, y],
    ];
    let blade = |s: f64| {
        let b = [
            (1.0 - s).powi(3),
            3.0 * s * (1.0 - s).powi(2),
            3.0 * s * s * (1.0 - s),
            s.powi(3),
        ];
        let mut p = [0.0; 2];
        for (w, c) in b.iter().zip(&control) {
            p[0] += w * c[0];
            p[1] += w * c[1];
        }
        p
    };

    let handle = sim.begin_drag_cut(&view, viewport, blade(0.0))?;
    let mut moves = Vec::with_capacity(FRAMES);
    let mut drawn: Vec<[f64; 2]> = vec![blade(0.0)];
    let mut crossed = 0;
    for frame in 1..=FRAMES {
        let pixel = blade(frame as f64 / FRAMES as f64);
        drawn.push(pixel);
        let start = Instant::now();
        let report = sim.drag_cut_to(handle, &view, viewport, pixel)?;
        moves.push(start.elapsed().as_secs_f64() * 1e3);
        crossed += report.crossed_triangles;
        sim.step(DT)?;
        if frame == FRAMES / 2 {
            picture::deformed_with_stroke(
                sim.mesh(),
                sim.positions(),
                &view,
                &out.join("scalpel-half.png"),
                SIZE,
                &drawn,
            )?;
        }
    }
    let start = Instant::now();
    let ended = sim.end_cut(handle)?;
    let end_ms = start.elapsed().as_secs_f64() * 1e3;
    crossed += ended.crossed_triangles;
    for _ in 0..steps {
        sim.step(DT)?;
    }
    picture::deformed_with_stroke(
        sim.mesh(),
        sim.positions(),
        &view,
        &out.join("scalpel-after.png"),
        SIZE,
        &drawn,
    )?;
    let whole: f64 = moves.iter().sum::<f64>() + end_ms;
    let mut sorted = moves.clone();
    sorted.sort_by(f64::total_cmp);
    println!(
        "a scalpel over {FRAMES} frames through the camera: {} pieces, {crossed} triangles crossed",
        ended.pieces
    );
    println!(
        "the moves: median {:.2} ms, dearest {:.2} ms, {whole:.2} ms in all (the end {end_ms:.2} ms)",
        sorted[sorted.len() / 2],
        sorted[sorted.len() - 1]
    );
    println!("wrote {}", out.display());
    Ok(())
}
