//! Cuts drawn on screen: through a camera onto the deformed sheet, every layer under the
//! path cut (an overlapping cut through a folded sheet, thesis 3.6.4).

use incise::sim::Snapshot;
use incise::{EdgeKind, Material, Mesh, SimConfig, Simulation};
use nalgebra::{Matrix4, Point3};

mod common;

use common::top_camera;

fn pixel(x: f64, y: f64) -> [f64; 2] {
    // World (x, y) on the z = 0 plane to pixels: origin top-left, y down.
    [x * 800.0, (1.0 - y) * 800.0]
}

/// A 20 x 20 sheet folded in half along x = 0.5: the right half lies over the left one,
/// 2 cm above it.
fn folded() -> Simulation {
    let mesh = Mesh::grid(21, 21, 1.0, 1.0).unwrap();
    let sim = Simulation::new(mesh, Material::default(), SimConfig::default()).unwrap();
    let mut s: Snapshot = sim.snapshot();
    for p in &mut s.positions {
        if p[0] > 0.5 {
            let over = p[0] - 0.5;
            *p = [0.5 - over, p[1], 0.02 * (over / 0.5).min(1.0).sqrt()];
        }
    }
    Simulation::from_snapshot(s).unwrap()
}

fn crack_xs(sim: &Simulation) -> Vec<f64> {
    let mesh = sim.mesh();
    mesh.edges()
        .iter()
        .filter(|e| e.kind() == EdgeKind::Crack)
        .map(|e| {
            0.5 * (mesh.position(e.vertices[0]).unwrap().x
                + mesh.position(e.vertices[1]).unwrap().x)
        })
        .collect()
}

#[test]
fn a_screen_cut_through_a_folded_sheet_cuts_both_layers() {
    let mut sim = folded();
    let (vp, viewport) = top_camera();
    // A gently curved stroke at x ≈ 0.25 from below the sheet to above it.
    let clicks = [
        pixel(0.26, -0.1),
        pixel(0.22, 0.3),
        pixel(0.28, 0.7),
        pixel(0.24, 1.1),
    ];
    let report = sim.cut_screen(&vp, viewport, &clicks).unwrap();
    assert!(report.changed);
    // The lower layer is cut near material x = 0.25, the upper (folded) one near 0.75.
    let xs = crack_xs(&sim);
    assert!(xs.iter().any(|&x| (x - 0.25).abs() < 0.05), "lower layer");
    assert!(xs.iter().any(|&x| (x - 0.75).abs() < 0.05), "upper layer");
    assert!(
        xs.iter()
            .all(|&x| (x - 0.25).abs() < 0.05 || (x - 0.75).abs() < 0.05)
    );
    // Both cuts go right through: three pieces.
    assert_eq!(report.pieces, 3);
    assert!(sim.mesh().is_conformal());
}

#[test]
fn a_screen_cut_on_a_flat_sheet_follows_the_pixels() {
    let mesh = Mesh::grid(21, 21, 1.0, 1.0).unwrap();
    let mut sim = Simulation::new(mesh, Material::default(), SimConfig::default()).unwrap();
    let (vp, viewport) = top_camera();
    let clicks = [
        pixel(-0.1, 0.43),
        pixel(0.3, 0.47),
        pixel(0.7, 0.41),
        pixel(1.1, 0.45),
    ];
    let report = sim.cut_screen(&vp, viewport, &clicks).unwrap();
    assert_eq!(report.pieces, 2);
    // Every crack vertex lies on the screen cubic mapped back (here the identity on z = 0).
    let ndc =
        |p: [f64; 2]| nalgebra::Point2::new(2.0 * p[0] / 800.0 - 1.0, 1.0 - 2.0 * p[1] / 800.0);
    let world =
        |q: nalgebra::Point2<f64>| nalgebra::Point2::new((q.x + 1.0) / 2.0, (q.y + 1.0) / 2.0);
    let c: Vec<_> = clicks.iter().map(|p| world(ndc(*p))).collect();
    let curve = incise::CutPath::cubic(c[0], c[1], c[2], c[3]).unwrap();
    let flat = curve.flatten(1e-7);
    let distance = |q: nalgebra::Point2<f64>| {
        flat.windows(2)
            .map(|w| {
                let (a, b) = (w[0].1, w[1].1);
                let d = b - a;
                let t = ((q - a).dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
                (a + d * t - q).norm()
            })
            .fold(f64::INFINITY, f64::min)
    };
    let mesh = sim.mesh();
    let mean_edge = Mesh::grid(21, 21, 1.0, 1.0).unwrap().mean_edge_length();
    for e in mesh.edges().iter().filter(|e| e.kind() == EdgeKind::Crack) {
        for v in e.vertices {
            let p = mesh.position(v).unwrap();
            // The layer polyline keeps the stroke's samples within 1% of an edge (its
            // corners are on the stroke; chords between them stay that close).
            let allowed = 0.01 * mean_edge + 1e-9;
            assert!(distance(p.xy()) <= allowed, "{p}: {}", distance(p.xy()));
        }
    }
}

#[test]
fn a_screen_path_that_misses_the_sheet_changes_nothing_and_bad_cameras_are_refused() {
    let mesh = Mesh::grid(5, 5, 1.0, 1.0).unwrap();
    let mut sim = Simulation::new(mesh, Material::default(), SimConfig::default()).unwrap();
    let (vp, viewport) = top_camera();
    let clicks = [
        pixel(2.0, 2.0),
        pixel(2.5, 2.2),
        pixel(3.0, 2.1),
        pixel(3.5, 2.4),
    ];
    let report = sim.cut_screen(&vp, viewport, &clicks).unwrap();
    assert!(!report.changed);
    assert!(
        sim.cut_screen(&Matrix4::zeros(), viewport, &clicks)
            .is_err()
    );
    assert!(sim.cut_screen(&vp, [0.0, 600.0], &clicks).is_err());
    assert!(sim.cut_screen(&vp, viewport, &clicks[..3]).is_err());
    assert_eq!(sim.mesh().vertex_count(), 25);
    let _ = Point3::<f64>::origin();
}

#[test]
fn a_stroke_through_the_camera_cuts_progressively_and_a_fold_is_refused() {
    let mesh = Mesh::grid(21, 21, 1.0, 1.0).unwrap();
    let mut sim = Simulation::new(mesh, Material::default(), SimConfig::default()).unwrap();
    let (vp, viewport) = top_camera();
    let clicks = [
        pixel(-0.1, 0.43),
        pixel(0.3, 0.47),
        pixel(0.7, 0.41),
        pixel(1.1, 0.45),
    ];
    let handle = sim.begin_screen_cut(&vp, viewport, &clicks).unwrap();
    // The blade moves along the path under the stroke over twenty frames.
    let segments = sim.cut_path(handle).unwrap().segments().len();
    for k in 1..20 {
        let g = segments as f64 * k as f64 / 20.0;
        let segment = (g as usize).min(segments - 1);
        let to = incise::curve::PathParam {
            segment,
            t: g - segment as f64,
        };
        let report = sim.extend_cut(handle, to).unwrap();
        assert_eq!(report.pieces, 1, "frame {k}: an open tip until the end");
        sim.step(1.0 / 60.0).unwrap();
    }
    assert_eq!(sim.end_cut(handle).unwrap().pieces, 2);
    // Through a fold the stroke passes over two layers: refused, naming the clicks.
    let mut folded = folded();
    let e = folded
        .begin_screen_cut(&vp, viewport, &clicks)
        .unwrap_err()
        .to_string();
    assert!(e.contains("clicks"), "{e}");
}
