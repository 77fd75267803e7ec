//! Cuts dragged on screen: each new pixel carried onto the sheet as it is at that
//! frame, the crack following the blade.

use incise::{Camera, CutPath, EdgeKind, Material, Mesh, SimConfig, Simulation, VertexId};
use nalgebra::{Matrix4, Point2, Point3, Vector3};

mod common;

use common::invariants::assembly_difference;
use common::top_camera as top;
use proptest::prelude::*;

fn pixel(x: f64, y: f64) -> [f64; 2] {
    [x * 800.0, (1.0 - y) * 800.0]
}

fn flat(n: usize) -> Simulation {
    let mesh = Mesh::grid(n, n, 1.0, 1.0).unwrap();
    Simulation::new(mesh, Material::default(), SimConfig::default()).unwrap()
}

/// The sheet hung by its top edge, `steps` into its fall, and a camera in front of it.
fn hanging(steps: usize) -> (Simulation, Matrix4<f64>) {
    let mut sim = flat(21);
    let top: Vec<VertexId> = (420..441).map(VertexId).collect();
    sim.set_pinned(&top, true).unwrap();
    for _ in 0..steps {
        sim.step(1.0 / 60.0).unwrap();
    }
    (sim, front_camera(0.0))
}

fn front_camera(turn: f64) -> Matrix4<f64> {
    let target = Point3::new(0.5, 1.0, -0.5);
    let eye = target + 2.0 * Vector3::new(turn.sin(), -turn.cos(), 0.3);
    Matrix4::new_perspective(1.0, 0.8, 0.05, 50.0)
        * Matrix4::look_at_rh(&eye, &target, &Vector3::z())
}

/// The pixels where the deformed sheet's rest point (x, y) is seen.
fn seen(sim: &Simulation, vp: &Matrix4<f64>, x: f64, y: f64) -> [f64; 2] {
    let camera = Camera::new(*vp, [800.0, 800.0]).unwrap();
    // The rest point's current place, from the grid's bilinear cell (21 x 21 grid).
    let n = 21;
    let (i, j) = ((x * 20.0).floor() as usize, (y * 20.0).floor() as usize);
    let (i, j) = (i.min(19), j.min(19));
    let (s, t) = (x * 20.0 - i as f64, y * 20.0 - j as f64);
    let at = |i: usize, j: usize| sim.positions()[j * n + i].coords;
    let p = at(i, j) * (1.0 - s) * (1.0 - t)
        + at(i + 1, j) * s * (1.0 - t)
        + at(i, j + 1) * (1.0 - s) * t
        + at(i + 1, j + 1) * s * t;
    let q = camera.project(&Point3::from(p)).unwrap();
    [(q.x + 1.0) * 400.0, (1.0 - q.y) * 400.0]
}

/// The rest places of the crack's vertices (each once per crack edge it ends).
fn crack_points(sim: &Simulation) -> Vec<Point3<f64>> {
    sim.mesh()
        .edges()
        .iter()
        .filter(|e| e.kind() == EdgeKind::Crack)
        .flat_map(|e| e.vertices)
        .map(|v| sim.mesh().positions()[v.index()])
        .collect()
}

fn crack_edges(sim: &Simulation) -> usize {
    sim.mesh()
        .edges()
        .iter()
        .filter(|e| e.kind() == EdgeKind::Crack)
        .count()
}

#[test]
fn a_drag_across_a_flat_sheet_cuts_as_the_same_line_cut_at_once() {
    let (vp, viewport) = top();
    let mut dragged = flat(16);
    let h = dragged
        .begin_drag_cut(&vp, viewport, pixel(-0.1, 0.43))
        .unwrap();
    // Twelve samples along the line from beside the sheet to beyond its far side.
    for k in 1..=12 {
        let s = k as f64 / 12.0;
        let (x, y) = (-0.1 + 1.2 * s, 0.43 + 0.06 * s);
        dragged.drag_cut_to(h, &vp, viewport, pixel(x, y)).unwrap();
    }
    let path = dragged.cut_path(h).unwrap().clone();
    let ended = dragged.end_cut(h).unwrap();
    assert_eq!(ended.pieces, 2);
    assert!(dragged.cuts_in_progress().is_empty());
    assert!(dragged.mesh().is_conformal());
    // The material path is the line (to rounding), and the crack lies on it.
    let line = CutPath::polyline(&[Point2::new(-0.1, 0.43), Point2::new(1.1, 0.49)]).unwrap();
    for p in [path.start(), path.end()] {
        let q = (p.coords - line.start().coords).dot(&(line.end() - line.start()).normalize());
        let foot = line.start() + (line.end() - line.start()).normalize() * q;
        assert!((p - foot).norm() < 1e-12, "{p} off the line");
    }
    let mut at_once = flat(16);
    let report = at_once.cut(&line).unwrap();
    assert_eq!(report.pieces, 2);
    for e in dragged
        .mesh()
        .edges()
        .iter()
        .filter(|e| e.kind() == EdgeKind::Crack)
    {
        for v in e.vertices {
            let p = dragged.mesh().positions()[v.index()];
            let d = (p.y - 0.43) - 0.05 * (p.x + 0.1);
            assert!(d.abs() < 1e-12, "crack vertex {v} at {p} off the line");
        }
    }
    assert!((dragged.mesh().rest_area() - 1.0).abs() < 1e-12);
}

#[test]
fn a_drag_on_the_moving_sheet_follows_it_and_cuts_it_in_two() {
    let (mut sim, vp) = hanging(30);
    let viewport = [800.0, 800.0];
    // From beside the sheet's left edge to beyond its right, at rest height y = 0.5; the
    // sheet keeps swinging and the camera turns while the blade moves.
    let start = seen(&sim, &vp, 0.0, 0.5);
    let h = sim
        .begin_drag_cut(&vp, viewport, [start[0] - 40.0, start[1]])
        .unwrap();
    let samples = 30;
    for k in 1..=samples {
        sim.step(1.0 / 60.0).unwrap();
        let vp = front_camera(0.004 * k as f64);
        let s = k as f64 / samples as f64;
        let p = seen(&sim, &vp, (1.2 * s - 0.1).clamp(0.0, 1.0), 0.5);
        let over = if s > 0.92 { 40.0 } else { 0.0 };
        sim.drag_cut_to(h, &vp, viewport, [p[0] + over, p[1]])
            .unwrap();
        assert!(sim.mesh().is_conformal(), "conformal after sample {k}");
    }
    let report = sim.end_cut(h).unwrap();
    assert_eq!(report.pieces, 2, "the lower half is cut off");
    // The crack runs near y = 0.5 in the rest sheet, all the way across.
    let cracks = crack_points(&sim);
    assert!(
        cracks.iter().all(|p| (p.y - 0.5).abs() < 0.08),
        "near the stroke"
    );
    let span = cracks.iter().map(|p| p.x).fold(f64::MIN, f64::max)
        - cracks.iter().map(|p| p.x).fold(f64::MAX, f64::min);
    assert!(span > 0.999, "border to border: {span}");
}

#[test]
fn a_drag_into_the_sheet_is_a_partial_cut_and_a_miss_cuts_nothing() {
    let (vp, viewport) = top();
    let mut sim = flat(16);
    let h = sim.begin_drag_cut(&vp, viewport, pixel(-0.2, 0.5)).unwrap();
    assert_eq!(sim.cuts_in_progress(), vec![h]);
    for x in [0.0, 0.2, 0.4, 0.55] {
        sim.drag_cut_to(h, &vp, viewport, pixel(x, 0.5)).unwrap();
    }
    let report = sim.end_cut(h).unwrap();
    assert_eq!(report.pieces, 1);
    assert!(crack_edges(&sim) > 5);
    assert!(sim.cuts_in_progress().is_empty());

    // A stroke entirely beside the sheet never reaches it: nothing happens.
    let before = sim.mesh().triangle_count();
    let h = sim.begin_drag_cut(&vp, viewport, pixel(-0.5, 0.2)).unwrap();
    for y in [0.3, 0.4, 0.6] {
        let r = sim.drag_cut_to(h, &vp, viewport, pixel(-0.5, y)).unwrap();
        assert!(!r.changed);
    }
    let r = sim.end_cut(h).unwrap();
    assert!(!r.changed);
    assert_eq!(sim.mesh().triangle_count(), before);
    assert!(sim.cuts_in_progress().is_empty());
}

#[test]
fn bad_drags_are_refused_by_name_and_change_nothing() {
    let (vp, viewport) = top();
    let mut sim = flat(8);
    let err = sim
        .begin_drag_cut(&vp, viewport, [f64::NAN, 1.0])
        .unwrap_err();
    assert!(err.to_string().contains("pixel"), "{err}");
    let err = sim
        .begin_drag_cut(&vp, [0.0, 800.0], [1.0, 1.0])
        .unwrap_err();
    assert!(err.to_string().contains("viewport"), "{err}");
    let h = sim.begin_drag_cut(&vp, viewport, pixel(0.1, 0.5)).unwrap();
    sim.drag_cut_to(h, &vp, viewport, pixel(0.3, 0.5)).unwrap();
    let snapshot = sim.snapshot();
    let err = sim
        .drag_cut_to(h, &vp, viewport, [f64::INFINITY, 3.0])
        .unwrap_err();
    assert!(err.to_string().contains("pixel"), "{err}");
    assert_eq!(sim.snapshot(), snapshot, "a refused move changes nothing");
    sim.end_cut(h).unwrap();
    let err = sim
        .drag_cut_to(h, &vp, viewport, pixel(0.5, 0.5))
        .unwrap_err();
    assert!(err.to_string().contains("handle"), "{err}");
    let err = sim.end_cut(h).unwrap_err();
    assert!(err.to_string().contains("handle"), "{err}");
}

#[test]
fn a_blade_moving_in_world_space_cuts_where_its_ray_meets_the_sheet() {
    let mut sim = flat(12);
    // A scalpel held above the sheet, its edge slanted down into it, drawn across.
    let down = Vector3::new(0.2, 0.0, -1.0);
    let above = |x: f64| Point3::new(x, 0.37, 0.5);
    let h = sim.begin_ray_cut(&above(-0.3), &down).unwrap();
    for k in 1..=10 {
        let x = -0.3 + 1.4 * k as f64 / 10.0;
        sim.ray_cut_to(h, &above(x), &down).unwrap();
    }
    assert_eq!(sim.end_cut(h).unwrap().pieces, 2);
    for e in sim
        .mesh()
        .edges()
        .iter()
        .filter(|e| e.kind() == EdgeKind::Crack)
    {
        for v in e.vertices {
            let p = sim.mesh().positions()[v.index()];
            assert!((p.y - 0.37).abs() < 1e-12, "on the blade's line: {p}");
        }
    }
    let err = sim
        .begin_ray_cut(&above(0.0), &Vector3::zeros())
        .unwrap_err();
    assert!(err.to_string().contains("direction"), "{err}");
    let err = sim
        .begin_ray_cut(&Point3::new(f64::NAN, 0.0, 0.0), &down)
        .unwrap_err();
    assert!(err.to_string().contains("origin"), "{err}");
}

#[test]
fn a_drag_across_a_sphere_slits_its_near_side_along_the_stroke() {
    let sphere = Mesh::icosphere(0.5, 3).unwrap();
    let mut sim = Simulation::new(sphere, Material::default(), SimConfig::default()).unwrap();
    let area = sim.mesh().rest_area();
    // Looking at the sphere from -y, level with z = 0.1: the stroke's plane through the
    // eye is z = 0.1.
    let eye = Point3::new(0.0, -3.0, 0.1);
    let vp = Matrix4::new_perspective(1.0, 0.6, 0.05, 50.0)
        * Matrix4::look_at_rh(&eye, &Point3::new(0.0, 0.0, 0.1), &Vector3::z());
    let viewport = [800.0, 800.0];
    let h = sim.begin_drag_cut(&vp, viewport, [100.0, 400.0]).unwrap();
    let mut grew = 0;
    for k in 1..=40 {
        let x = 100.0 + 600.0 * k as f64 / 40.0;
        let r = sim.drag_cut_to(h, &vp, viewport, [x, 400.0]).unwrap();
        grew += r.changed as usize;
        assert!(sim.mesh().is_conformal(), "conformal after move {k}");
    }
    assert!(grew > 10, "the crack grew move by move: {grew}");
    let ended = sim.end_cut(h).unwrap();
    assert_eq!(ended.pieces, 1, "a slit in the near side");
    assert!(sim.cuts_in_progress().is_empty());
    assert!(((sim.mesh().rest_area() - area) / area).abs() < 1e-12);
    let crack = crack_points(&sim);
    assert!(crack.len() > 40);
    assert!(crack.iter().all(|p| p.y < 0.0), "only the near side");
    assert!(
        crack.iter().all(|p| (p.z - 0.1).abs() < 0.03),
        "along the stroke's plane"
    );
    // One crack: its edges form one closed loop (the two lips meeting at both tips).
    let edges: Vec<[VertexId; 2]> = sim
        .mesh()
        .edges()
        .iter()
        .filter(|e| e.kind() == EdgeKind::Crack)
        .map(|e| e.vertices)
        .collect();
    let mut reached = vec![edges[0][0]];
    let mut grown = true;
    while grown {
        grown = false;
        for e in &edges {
            for (a, b) in [(e[0], e[1]), (e[1], e[0])] {
                if reached.contains(&a) && !reached.contains(&b) {
                    reached.push(b);
                    grown = true;
                }
            }
        }
    }
    let all: std::collections::BTreeSet<u32> = edges.iter().flatten().map(|v| v.0).collect();
    assert_eq!(reached.len(), all.len(), "the crack is one chain");
}

/// A surface for the random drags: a hanging sheet, a sphere or a tube.
fn surface(kind: u8, n: usize) -> Simulation {
    let mesh = match kind {
        0 => Mesh::grid(n, n, 1.0, 1.0).unwrap(),
        1 => Mesh::icosphere(0.45, 2 + n % 2).unwrap(),
        _ => Mesh::tube(0.3, 1.0, 8 + 2 * n, n).unwrap(),
    };
    let mut sim = Simulation::new(mesh, Material::default(), SimConfig::default()).unwrap();
    let top = sim
        .mesh()
        .positions()
        .iter()
        .map(|p| if kind == 0 { p.y } else { p.z })
        .fold(f64::MIN, f64::max);
    let pins: Vec<VertexId> = (0..sim.mesh().vertex_count())
        .filter(|&v| {
            let p = sim.mesh().positions()[v];
            (if kind == 0 { p.y } else { p.z }) > top - 1e-9
        })
        .map(|v| VertexId(v as u32))
        .collect();
    sim.set_pinned(&pins, true).unwrap();
    sim.step(1.0 / 60.0).unwrap();
    sim
}

proptest! {
    #![proptest_config(common::config(48))]

    /// Random drags across random sheets, spheres and tubes, with steps between the
    /// moves: after every move the mesh is conformal, keeps its rest area, counts its
    /// pieces right and its incremental assembly equals a fresh one; a refused move
    /// changes nothing.
    #[test]
    fn random_drags_keep_the_surface_sound(
        kind in 0u8..3,
        n in 4usize..10,
        pixels in prop::collection::vec((100.0f64..700.0, 100.0f64..700.0), 2..10),
        steps in prop::collection::vec(0usize..3, 10),
    ) {
        let mut sim = surface(kind, n);
        let area = sim.mesh().rest_area();
        // Looking at the surface's middle from the front and above, so that it fills
        // most of the view and most strokes cross it.
        let (lo, hi) = sim.positions().iter().fold(
            (Point3::from([f64::MAX; 3]), Point3::from([f64::MIN; 3])),
            |(lo, hi), p| (lo.inf(p), hi.sup(p)),
        );
        let centre = nalgebra::center(&lo, &hi);
        let vp = Matrix4::new_perspective(1.0, 0.9, 0.05, 50.0)
            * Matrix4::look_at_rh(
                &(centre + Vector3::new(0.2, -1.2, 0.9)),
                &centre,
                &Vector3::z(),
            );
        let viewport = [800.0, 800.0];
        let h = sim.begin_drag_cut(&vp, viewport, [pixels[0].0, pixels[0].1]).unwrap();
        for (k, &(x, y)) in pixels.iter().enumerate().skip(1) {
            for _ in 0..steps[k] {
                sim.step(1.0 / 60.0).unwrap();
            }
            let state = sim.snapshot();
            match sim.drag_cut_to(h, &vp, viewport, [x, y]) {
                Ok(_) => {
                    prop_assert!(sim.mesh().is_conformal(), "conformal after move {}", k);
                    let kept = sim.mesh().rest_area();
                    prop_assert!(((kept - area) / area).abs() < 1e-12, "area {} -> {}", area, kept);
                    prop_assert_eq!(sim.piece_count(), sim.mesh().components().count);
                    let d = assembly_difference(&sim);
                    prop_assert!(d <= 1e-12, "incremental assembly {:e} off a fresh one", d);
                }
                Err(e) => {
                    prop_assert!(sim.snapshot() == state, "a refused move changed the state: {}", e);
                }
            }
        }
        sim.end_cut(h).unwrap();
        prop_assert!(sim.cuts_in_progress().is_empty());
        prop_assert!(sim.mesh().is_conformal());
    }
}
