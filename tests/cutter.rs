//! The cutter's state beside the mesh: a `Cutter` kept across cuts (its broad phase and
//! piece count updated from each cut's changes) cuts exactly as a fresh one does, also
//! when the mesh was edited without it in between, or when it is handed another mesh.

mod common;

use incise::{CutOptions, CutPath, CutReport, Cutter, Mesh, VertexId};
use nalgebra::Point2;
use proptest::prelude::*;

/// Everything a cut decides, bit for bit: the report's counts and the mesh's tables.
fn outcome(result: incise::Result<CutReport>, mesh: &Mesh) -> String {
    match result {
        Ok(r) => format!(
            "{} {} {} {} {:?} {:?}",
            r.crossed_triangles, r.new_triangles, r.pieces, r.snapped_vertices, r.delta, mesh
        ),
        Err(e) => format!("refused: {e} {mesh:?}"),
    }
}

/// A cubic or a circle from six numbers in [0, 1].
fn path_of((x0, y0, x1, y1, bend, kind): (f64, f64, f64, f64, f64, f64)) -> Option<CutPath> {
    if kind < 0.3 {
        CutPath::circle(Point2::new(x0, y0), 0.05 + 0.3 * bend).ok()
    } else {
        let (p, q) = (Point2::new(x0, y0), Point2::new(x1, y1));
        let side = Point2::new(p.y - q.y, q.x - p.x).coords * (bend - 0.5);
        CutPath::cubic(
            p,
            p + (q - p) / 3.0 + side,
            p + (q - p) * (2.0 / 3.0) - side,
            q,
        )
        .ok()
    }
}

proptest! {
    #![proptest_config(common::unpersisted(24, 5150))]
    /// Cuts by a kept cutter, with edits made without it in between (a vertex moved
    /// inside its star, an edge split), give the same mesh and report, bit for bit, as
    /// each cut made with a fresh cutter on a copy of the mesh; and the kept piece count
    /// is a fresh component search's.
    #[test]
    fn a_kept_cutter_cuts_as_a_fresh_one_through_edits_made_without_it(
        n in 4usize..14,
        steps in prop::collection::vec(
            (
                (0.05f64..0.95, 0.05f64..0.95, 0.05f64..0.95, 0.05f64..0.95, 0.0f64..1.0, 0.0f64..1.0),
                0u8..3,
                0.0f64..1.0,
                -0.2f64..0.2,
            ),
            1..5,
        ),
    ) {
        let mut kept_mesh = Mesh::grid(n, n, 1.0, 1.0).unwrap();
        let mut cutter = Cutter::new();
        cutter.prepare(&kept_mesh);
        for (shape, edit, pick, nudge) in steps {
            // An edit without the cutter, on both copies alike.
            let mut fresh_mesh = kept_mesh.clone();
            for mesh in [&mut kept_mesh, &mut fresh_mesh] {
                let v = VertexId((pick * mesh.vertex_count() as f64) as u32);
                match edit {
                    0 => {
                        if let Some(p) = mesh.position(v) {
                            let h = 1.0 / n as f64;
                            let _ = mesh.move_vertex_within_star(
                                v,
                                Point2::new(p.x + nudge * h, p.y - nudge * h),
                            );
                        }
                    }
                    1 => {
                        let e = incise::EdgeId((pick * mesh.edge_count() as f64) as u32);
                        let _ = mesh.insert_vertex_on_edge(e, 0.5 + nudge);
                    }
                    _ => {}
                }
            }
            prop_assert_eq!(&kept_mesh, &fresh_mesh);
            let Some(path) = path_of(shape) else { continue };
            let kept = cutter.cut(&mut kept_mesh, &path, &CutOptions::default());
            let fresh = fresh_mesh.cut(&path, &CutOptions::default());
            prop_assert_eq!(outcome(kept, &kept_mesh), outcome(fresh, &fresh_mesh));
            prop_assert_eq!(cutter.piece_count(&kept_mesh), kept_mesh.components().count);
        }
    }
}

/// A cutter handed another mesh than the one it kept state for starts afresh for it: the
/// cut of the second mesh is the one a fresh cutter makes, and so is the next cut of the
/// first.
#[test]
fn a_cutter_handed_another_mesh_starts_afresh() {
    let slit = CutPath::polyline(&[Point2::new(0.1, 0.5), Point2::new(0.9, 0.52)]).unwrap();
    let across = CutPath::polyline(&[Point2::new(-0.1, 0.3), Point2::new(1.1, 0.35)]).unwrap();
    let options = CutOptions::default();
    let mut small = Mesh::grid(6, 6, 1.0, 1.0).unwrap();
    let mut large = Mesh::grid(17, 17, 1.0, 1.0).unwrap();
    let (mut small_alone, mut large_alone) = (small.clone(), large.clone());
    let mut cutter = Cutter::new();
    cutter.prepare(&small);
    let a = cutter.cut(&mut large, &slit, &options);
    let b = large_alone.cut(&slit, &options);
    assert_eq!(outcome(a, &large), outcome(b, &large_alone));
    let a = cutter.cut(&mut small, &across, &options);
    let b = small_alone.cut(&across, &options);
    assert_eq!(outcome(a, &small), outcome(b, &small_alone));
    assert_eq!(cutter.piece_count(&small), 2);
    assert_eq!(cutter.piece_count(&large), 1);
}

/// A clone of a mesh and of its cutter go on as one pair; cutting the original after
/// its clone was cut (the two now differ, so their revisions do) is not confused by it.
#[test]
fn a_cloned_mesh_and_cutter_go_on_apart() {
    let options = CutOptions::default();
    let mut mesh = Mesh::grid(10, 10, 1.0, 1.0).unwrap();
    let mut cutter = Cutter::new();
    cutter.prepare(&mesh);
    let mut copy = mesh.clone();
    let punch = CutPath::circle(Point2::new(0.5, 0.5), 0.3).unwrap();
    // One cutter for both: after cutting the copy it must not take its state for the
    // original's.
    assert_eq!(cutter.cut(&mut copy, &punch, &options).unwrap().pieces, 2);
    let slit = CutPath::polyline(&[Point2::new(-0.1, 0.2), Point2::new(1.1, 0.25)]).unwrap();
    let mut alone = mesh.clone();
    let a = cutter.cut(&mut mesh, &slit, &options);
    let b = alone.cut(&slit, &options);
    assert_eq!(outcome(a, &mesh), outcome(b, &alone));
}

#[test]
fn a_curvature_point_brings_the_crack_nearer_the_path_under_either_rule() {
    // A cubic that turns sharply inside a few triangles of a coarse sheet, with a loose
    // chordal tolerance so the subdivision leaves room for the curvature rule.
    let path = CutPath::cubic(
        Point2::new(-0.02, 0.3),
        Point2::new(1.2, 0.6),
        Point2::new(-0.2, 0.6),
        Point2::new(1.02, 0.3),
    )
    .unwrap();
    let cutter = |n: usize, tolerance: f64| {
        let sheet = Mesh::grid(n, n, 1.0, 1.0).unwrap();
        let path = path.clone();
        move |curvature_points: bool, thesis_curvature_rule: bool| {
            let mut mesh = sheet.clone();
            let options = CutOptions {
                curvature_points,
                thesis_curvature_rule,
                chordal_tolerance: Some(tolerance),
                refine: None,
                ..CutOptions::default()
            };
            let report = mesh.cut(&path, &options).unwrap();
            mesh.check_conformity().unwrap();
            assert!((mesh.rest_area() - 1.0).abs() < 1e-12);
            report
        }
    };
    // Where the subdivision added no point, the crate's rule adds one; the thesis's,
    // against the longer segment between the crossed edges' midpoints, does not.
    let cut = cutter(12, 0.5);
    let none = cut(false, false);
    let crate_rule = cut(true, false);
    let thesis_rule = cut(true, true);
    assert!(
        crate_rule.new_vertices > none.new_vertices,
        "the crate's rule adds here"
    );
    assert!(crate_rule.max_deviation < none.max_deviation);
    assert!(thesis_rule.new_vertices <= crate_rule.new_vertices);
    assert!(thesis_rule.max_deviation <= none.max_deviation);
    // Where the subdivision did add points, only the thesis's rule adds its own.
    let cut = cutter(10, 0.05);
    let none = cut(false, false);
    let crate_rule = cut(true, false);
    let thesis_rule = cut(true, true);
    assert_eq!(crate_rule.new_vertices, none.new_vertices);
    assert!(
        thesis_rule.new_vertices > none.new_vertices,
        "the thesis's rule adds here"
    );
    assert!(thesis_rule.max_deviation < none.max_deviation);
}
