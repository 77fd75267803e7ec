//! Verification of the membrane element, the assembly and the implicit step: the
//! textbook stiffness, the patch test, co-rotation, equilibrium against a static solve,
//! energy, long runs, falling pieces.

use incise::fem::{Assembly, Material, ReducedSystem};
use incise::solve::{DirectCholesky, LinearSolver};
use incise::{CutPath, Mesh, SimConfig, Simulation, VertexId};
use nalgebra::{Point2, Point3, Rotation3, Vector3};

fn material() -> Material {
    Material {
        young: 1.0e5,
        poisson: 0.3,
        density: 200.0,
        thickness: 0.001,
        ..Material::default()
    }
}

fn max_abs(v: &[Vector3<f64>]) -> f64 {
    v.iter().map(|f| f.amax()).fold(0.0, f64::max)
}

/// The constant-strain triangle of any finite-element textbook (e.g. Zienkiewicz &
/// Taylor, vol. 1, §4.2), written out independently of the crate.
fn textbook_cst(x: [[f64; 2]; 3], e: f64, nu: f64, t: f64) -> [[f64; 6]; 6] {
    let area2 =
        (x[1][0] - x[0][0]) * (x[2][1] - x[0][1]) - (x[2][0] - x[0][0]) * (x[1][1] - x[0][1]);
    let b = |i: usize| x[(i + 1) % 3][1] - x[(i + 2) % 3][1];
    let c = |i: usize| x[(i + 2) % 3][0] - x[(i + 1) % 3][0];
    let mut bm = [[0.0; 6]; 3];
    for i in 0..3 {
        bm[0][2 * i] = b(i) / area2;
        bm[1][2 * i + 1] = c(i) / area2;
        bm[2][2 * i] = c(i) / area2;
        bm[2][2 * i + 1] = b(i) / area2;
    }
    let k = e / (1.0 - nu * nu);
    let d = [
        [k, k * nu, 0.0],
        [k * nu, k, 0.0],
        [0.0, 0.0, k * (1.0 - nu) / 2.0],
    ];
    let mut out = [[0.0; 6]; 6];
    for r in 0..6 {
        for s in 0..6 {
            let mut sum = 0.0;
            for p in 0..3 {
                for q in 0..3 {
                    sum += bm[p][r] * d[p][q] * bm[q][s];
                }
            }
            out[r][s] = sum * t * area2 / 2.0;
        }
    }
    out
}

#[test]
fn rest_stiffness_is_the_textbook_constant_strain_triangle() {
    let corners = [[0.1, 0.2], [1.3, 0.4], [0.5, 1.1]];
    let mesh = Mesh::from_indexed(&corners.map(|c| [c[0], c[1], 0.0]), &[[0, 1, 2]]).unwrap();
    let m = material();
    let a = Assembly::new(&mesh, &m, mesh.positions()).unwrap();
    let expected = textbook_cst(corners, m.young, m.poisson, m.thickness);
    let k = a.stiffness_matrix().to_dense();
    let scale = expected
        .iter()
        .flatten()
        .map(|v| v.abs())
        .fold(0.0, f64::max);
    for i in 0..3 {
        for j in 0..3 {
            for (r, c) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
                let got = k[(3 * i + r, 3 * j + c)];
                let want = expected[2 * i + r][2 * j + c];
                assert!(
                    (got - want).abs() <= 1e-12 * scale,
                    "{i}{j} {r}{c}: {got} vs {want}"
                );
            }
            // A flat membrane has no stiffness out of its plane.
            for r in 0..3 {
                assert!(k[(3 * i + r, 3 * j + 2)].abs() <= 1e-12 * scale);
                assert!(k[(3 * i + 2, 3 * j + r)].abs() <= 1e-12 * scale);
            }
        }
    }
}

#[test]
fn patch_test_linear_field_gives_no_force_at_interior_nodes() {
    let mesh = Mesh::grid(9, 7, 1.0, 0.8).unwrap();
    // An affine map with stretch, shear and a tilt out of the plane.
    let map = |p: &Point3<f64>| {
        Point3::new(
            0.02 + 1.03 * p.x + 0.02 * p.y,
            -0.01 + 0.01 * p.x + 0.97 * p.y,
            0.05 * p.x - 0.03 * p.y,
        )
    };
    let x: Vec<Point3<f64>> = mesh.positions().iter().map(map).collect();
    let a = Assembly::new(&mesh, &material(), &x).unwrap();
    let forces = a.forces();
    let scale = max_abs(forces);
    assert!(scale > 1e-3, "the stretch loads the boundary: {scale}");
    for (v, p) in mesh.positions().iter().enumerate() {
        let interior = p.x > 1e-9 && p.x < 1.0 - 1e-9 && p.y > 1e-9 && p.y < 0.8 - 1e-9;
        if interior {
            assert!(
                forces[v].amax() <= 1e-10 * scale,
                "vertex {v}: {}",
                forces[v]
            );
        }
    }
}

#[test]
fn a_rigid_rotation_gives_no_elastic_force() {
    let mesh = Mesh::grid(8, 8, 1.0, 1.0).unwrap();
    let rotation = Rotation3::from_euler_angles(0.7, -1.2, 2.5);
    let shift = Vector3::new(3.0, -2.0, 1.5);
    let x: Vec<Point3<f64>> = mesh
        .positions()
        .iter()
        .map(|p| rotation * p + shift)
        .collect();
    let a = Assembly::new(&mesh, &material(), &x).unwrap();
    assert!(max_abs(a.forces()) < 1e-9, "{}", max_abs(a.forces()));
    assert!(a.energy().abs() < 1e-15, "{}", a.energy());
    // Against a stretched state the same rotation keeps energy and force magnitudes.
    let stretched: Vec<Point3<f64>> = mesh
        .positions()
        .iter()
        .map(|p| Point3::new(1.1 * p.x, p.y, 0.0))
        .collect();
    let turned: Vec<Point3<f64>> = stretched.iter().map(|p| rotation * p + shift).collect();
    let (a1, a2) = (
        Assembly::new(&mesh, &material(), &stretched).unwrap(),
        Assembly::new(&mesh, &material(), &turned).unwrap(),
    );
    assert!((a1.energy() - a2.energy()).abs() <= 1e-10 * a1.energy());
    for (f1, f2) in a1.forces().iter().zip(a2.forces()) {
        assert!((rotation * f1 - f2).norm() <= 1e-9 * max_abs(a1.forces()));
    }
}

fn top_edge(mesh: &Mesh) -> Vec<VertexId> {
    let top = mesh
        .positions()
        .iter()
        .map(|p| p.y)
        .fold(f64::MIN, f64::max);
    (0..mesh.vertex_count())
        .filter(|&v| mesh.positions()[v].y > top - 1e-9)
        .map(|v| VertexId(v as u32))
        .collect()
}

#[test]
fn a_hanging_sheet_settles_where_a_static_solve_puts_it() {
    let mesh = Mesh::grid(8, 8, 1.0, 1.0).unwrap();
    let pins = top_edge(&mesh);
    let mut damped = material();
    damped.damping.mass = 20.0;
    // Gravity in the sheet's plane: the membrane carries it by stretching.
    let gravity = Vector3::new(0.0, -9.81, 0.0);
    let config = SimConfig {
        gravity,
        ..SimConfig::default()
    };
    let mut sim = Simulation::new(mesh.clone(), damped, config).unwrap();
    sim.set_pinned(&pins, true).unwrap();
    for _ in 0..3000 {
        sim.step(0.01).unwrap();
    }
    assert!(sim.velocities().iter().all(|v| v.norm() < 1e-9));

    // Static equilibrium f_elastic(x) + M g = 0 by Newton's method on the co-rotational
    // tangent, from the rest state.
    let mut pinned = vec![false; mesh.vertex_count()];
    for p in &pins {
        pinned[p.index()] = true;
    }
    let mut x = mesh.positions().to_vec();
    let mut system = ReducedSystem::default();
    let mut solver = DirectCholesky::default();
    for _ in 0..50 {
        let a = Assembly::new(&mesh, &damped, &x).unwrap();
        system.build(&a, &pinned, (0, 0));
        system.fill(&a, 0.0, 1.0);
        let mut b = vec![0.0; system.matrix.n()];
        for (k, &v) in system.free_vertices().iter().enumerate() {
            let f = a.forces()[v as usize] + gravity * a.mass()[v as usize];
            b[3 * k..3 * k + 3].copy_from_slice(f.as_slice());
        }
        // Out of the plane the flat membrane has no stiffness: pin those DOFs by a tiny
        // mass term (the load has no z component, so z stays 0).
        system.fill(&a, 1e-9, 1.0);
        let mut dx = vec![0.0; system.matrix.n()];
        solver.solve(&system.matrix, &b, &mut dx).unwrap();
        for (k, &v) in system.free_vertices().iter().enumerate() {
            x[v as usize] += Vector3::new(dx[3 * k], dx[3 * k + 1], dx[3 * k + 2]);
        }
        if dx.iter().map(|d| d.abs()).fold(0.0, f64::max) < 1e-14 {
            break;
        }
    }
    let sag = mesh.positions()[0].y - x[0].y;
    assert!(sag > 1e-4, "the sheet stretches under its weight: {sag}");
    for (p, q) in sim.positions().iter().zip(&x) {
        assert!((p - q).norm() < 1e-7 * sag.max(1.0), "{p} vs {q}");
    }
}

#[test]
fn without_damping_a_free_oscillation_loses_energy_never_gains_it() {
    // A sheet released from a stretched state, no gravity, no pins: it oscillates; the
    // implicit step dissipates, so the energy falls step after step.
    let mesh = Mesh::grid(10, 10, 1.0, 1.0).unwrap();
    let config = SimConfig {
        gravity: Vector3::zeros(),
        ..SimConfig::default()
    };
    let mut sim = Simulation::new(mesh.clone(), material(), config).unwrap();
    for v in 0..mesh.vertex_count() {
        let id = VertexId(v as u32);
        let p = mesh.positions()[v];
        sim.pin(id).unwrap();
        sim.move_pinned(id, Point3::new(1.05 * p.x, 0.98 * p.y, 0.02 * p.x * p.y))
            .unwrap();
        sim.unpin(id).unwrap();
    }
    let start = sim.energy().total();
    assert!(start > 0.0);
    let mut previous = start;
    for step in 0..300 {
        sim.step(1.0 / 60.0).unwrap();
        let e = sim.energy().total();
        assert!(
            e <= previous * (1.0 + 1e-12),
            "step {step}: {previous} -> {e}"
        );
        previous = e;
    }
    assert!(previous < start);
}

#[test]
fn without_damping_a_swinging_sheet_loses_energy_at_every_step() {
    let mesh = Mesh::grid(10, 10, 1.0, 1.0).unwrap();
    let pins = top_edge(&mesh);
    let mut sim = Simulation::new(mesh, material(), SimConfig::default()).unwrap();
    sim.set_pinned(&pins, true).unwrap();
    // From rest in the plane z = 0 the membrane swings down under gravity and back. With
    // the tension's stiffness in the tangent (src/fem/element.rs) the once-linearised
    // step loses energy at every step; without it, this very test measured a gain of
    // 0.27 J in one step at the bottom of the swing.
    let start = sim.energy().total();
    let mut previous = start;
    for step in 0..300 {
        sim.step(1.0 / 60.0).unwrap();
        let e = sim.energy().total();
        assert!(
            e <= previous + 1e-12 * previous.abs().max(1.0),
            "step {step}: {previous} -> {e}"
        );
        previous = e;
    }
    assert!(sim.energy().total() < start);
}

#[test]
fn a_cut_sheet_runs_ten_thousand_steps_and_stays_finite() {
    let mesh = Mesh::grid(15, 15, 1.0, 1.0).unwrap();
    let pins = top_edge(&mesh);
    let mut sim = Simulation::new(mesh, material(), SimConfig::default()).unwrap();
    sim.set_pinned(&pins, true).unwrap();
    let path = CutPath::cubic(
        Point2::new(-0.1, 0.45),
        Point2::new(0.3, 0.7),
        Point2::new(0.6, 0.3),
        Point2::new(0.7, 0.5),
    )
    .unwrap();
    sim.cut(&path).unwrap();
    for _ in 0..10_000 {
        sim.step(1.0 / 60.0).unwrap();
    }
    assert!(
        sim.positions()
            .iter()
            .all(|p| p.iter().all(|c| c.is_finite()))
    );
    let e = sim.energy();
    assert!(e.kinetic.is_finite() && e.elastic.is_finite());
}

#[test]
fn preparing_for_cuts_changes_no_result() {
    // `prepare_for_cutting` only builds indices and reserves room: the cuts and steps
    // after it are the same, bit for bit, as without it (the snapshot records the room
    // left, and nothing else differs).
    let run = |prepare: bool| {
        let mesh = Mesh::grid(12, 12, 1.0, 1.0).unwrap();
        let pins = top_edge(&mesh);
        let mut sim = Simulation::new(mesh, material(), SimConfig::default()).unwrap();
        sim.set_pinned(&pins, true).unwrap();
        if prepare {
            sim.prepare_for_cutting(500, 1_000).unwrap();
        }
        sim.step(1.0 / 60.0).unwrap();
        let first = CutPath::polyline(&[Point2::new(-0.1, 0.43), Point2::new(1.1, 0.47)]).unwrap();
        let punch = CutPath::circle(Point2::new(0.5, 0.75), 0.12).unwrap();
        let mut reports = Vec::new();
        for path in [first, punch] {
            let mut r = sim.cut(&path).unwrap();
            r.time_ms = Default::default();
            if let Some(refine) = &mut r.refine {
                refine.time_ms = 0.0;
            }
            reports.push(r);
            sim.step(1.0 / 60.0).unwrap();
        }
        let mut snapshot = sim.snapshot();
        assert_eq!(snapshot.cutting_room.is_some(), prepare);
        snapshot.cutting_room = None;
        (reports, snapshot)
    };
    assert_eq!(run(true), run(false));
}

#[test]
fn an_impossible_reservation_is_refused_and_changes_nothing() {
    let mesh = Mesh::grid(6, 6, 1.0, 1.0).unwrap();
    let mut sim = Simulation::new(mesh, material(), SimConfig::default()).unwrap();
    sim.step(1.0 / 60.0).unwrap();
    let before = sim.snapshot();
    for (vertices, triangles) in [(usize::MAX, 0), (0, usize::MAX), (usize::MAX / 2, 3)] {
        let err = sim.prepare_for_cutting(vertices, triangles).unwrap_err();
        assert!(
            err.to_string().contains("vertices") || err.to_string().contains("triangles"),
            "{err}"
        );
        assert_eq!(sim.snapshot(), before);
    }
    let mut bare = Mesh::grid(6, 6, 1.0, 1.0).unwrap();
    let copy = bare.clone();
    assert!(bare.reserve(usize::MAX, usize::MAX).is_err());
    assert_eq!(bare, copy);
}

#[test]
fn a_piece_cut_off_falls_while_the_pinned_part_stays() {
    let mesh = Mesh::grid(12, 12, 1.0, 1.0).unwrap();
    let pins = top_edge(&mesh);
    let mut sim = Simulation::new(mesh, material(), SimConfig::default()).unwrap();
    sim.set_pinned(&pins, true).unwrap();
    let through = CutPath::polyline(&[Point2::new(-0.1, 0.43), Point2::new(1.1, 0.47)]).unwrap();
    let report = sim.cut(&through).unwrap();
    assert_eq!(report.pieces, 2);
    let events = sim.poll_events();
    assert!(events.contains(&incise::SimEvent::PiecesChanged {
        before: 1,
        after: 2
    }));
    let steps = 30;
    let dt = 1.0 / 60.0;
    for _ in 0..steps {
        sim.step(dt).unwrap();
    }
    let t = steps as f64 * dt;
    let free_fall = 0.5 * 9.81 * t * t;
    let rest = sim.mesh().positions().to_vec();
    let mut lower = Vec::new();
    let mut upper = Vec::new();
    for (v, p) in sim.positions().iter().enumerate() {
        let drop = rest[v].z - p.z;
        if rest[v].y < 0.4 {
            lower.push(drop);
        } else if rest[v].y > 0.5 {
            upper.push(drop);
        }
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    // Implicit Euler lags free fall by O(h): within 10% after 30 steps.
    assert!(
        (mean(&lower) - free_fall).abs() < 0.1 * free_fall,
        "{} vs {free_fall}",
        mean(&lower)
    );
    assert!(
        mean(&upper) < 0.7 * free_fall,
        "the pinned piece hangs: {}",
        mean(&upper)
    );
    for p in &pins {
        assert_eq!(sim.positions()[p.index()], rest[p.index()]);
    }
}

#[test]
fn bad_input_is_refused_naming_the_field_and_changes_nothing() {
    let mesh = Mesh::grid(5, 5, 1.0, 1.0).unwrap();
    let mut sim = Simulation::new(mesh.clone(), material(), SimConfig::default()).unwrap();
    for dt in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let err = sim.step(dt).unwrap_err();
        assert!(err.to_string().contains("dt"), "{err}");
    }
    assert!(sim.pin(VertexId(25)).is_err());
    let err = sim
        .set_pinned(&[VertexId(0), VertexId(99)], true)
        .unwrap_err();
    assert!(err.to_string().contains("vertices[1]"), "{err}");
    assert!(
        !sim.is_pinned(VertexId(0)),
        "nothing pinned by a refused call"
    );
    let err = sim
        .set_force(VertexId(3), Vector3::new(0.0, f64::NAN, 0.0))
        .unwrap_err();
    assert!(err.to_string().contains("force[3].y"), "{err}");
    let mut bad = material();
    bad.poisson = 0.5;
    let err = Simulation::new(mesh.clone(), bad, SimConfig::default()).unwrap_err();
    assert!(err.to_string().contains("material.poisson"), "{err}");
    let config = SimConfig {
        gravity: Vector3::new(0.0, f64::INFINITY, 0.0),
        ..SimConfig::default()
    };
    let err = Simulation::new(mesh, material(), config).unwrap_err();
    assert!(err.to_string().contains("gravity[1]"), "{err}");
    assert_eq!(sim.step_count(), 0);
    assert!(
        sim.positions()
            .iter()
            .zip(sim.mesh().positions())
            .all(|(a, b)| a == b)
    );
}

#[test]
fn bending_resists_curvature_but_not_rigid_motion() {
    let mesh = Mesh::grid(9, 9, 1.0, 1.0).unwrap();
    let bends = Material {
        bending: 1e-3,
        ..material()
    };
    let rest = Assembly::new(&mesh, &bends, mesh.positions()).unwrap();
    assert_eq!(
        rest.bending_stencils(),
        mesh.edges()
            .iter()
            .filter(|e| e.kind() == incise::EdgeKind::Interior)
            .count()
    );
    assert_eq!(
        Assembly::new(&mesh, &material(), mesh.positions())
            .unwrap()
            .bending_stencils(),
        0,
        "no bending, no stencils"
    );
    // A rigid motion of the flat sheet: no bending force (the stencils are exact on planes).
    let rotation = Rotation3::from_euler_angles(0.3, 1.1, -0.4);
    let moved: Vec<Point3<f64>> = mesh
        .positions()
        .iter()
        .map(|p| rotation * p + Vector3::new(1.0, 2.0, 3.0))
        .collect();
    let a = Assembly::new(&mesh, &bends, &moved).unwrap();
    assert!(max_abs(a.forces()) < 1e-9, "{}", max_abs(a.forces()));
    // Rolled onto a cylinder (an isometry): membrane energy ~0, bending energy > 0.
    let radius = 1.0;
    let rolled: Vec<Point3<f64>> = mesh
        .positions()
        .iter()
        .map(|p| {
            Point3::new(
                radius * (p.x / radius).sin(),
                p.y,
                radius * (1.0 - (p.x / radius).cos()),
            )
        })
        .collect();
    let with = Assembly::new(&mesh, &bends, &rolled).unwrap();
    let without = Assembly::new(&mesh, &material(), &rolled).unwrap();
    assert!(
        with.energy() > without.energy() + 1e-6,
        "{} vs {}",
        with.energy(),
        without.energy()
    );
}

#[test]
fn a_cantilever_with_bending_sags_less() {
    let sag = |bending: f64| {
        let mesh = Mesh::grid(12, 4, 1.0, 0.3).unwrap();
        // Two columns clamped: one alone is a hinge that no bending stencil spans.
        let left: Vec<VertexId> = (0..mesh.vertex_count())
            .filter(|&v| mesh.positions()[v].x < 0.1)
            .map(|v| VertexId(v as u32))
            .collect();
        let mut m = material();
        m.bending = bending;
        m.damping.mass = 5.0;
        let mut sim = Simulation::new(mesh, m, SimConfig::default()).unwrap();
        sim.set_pinned(&left, true).unwrap();
        for _ in 0..200 {
            sim.step(1.0 / 60.0).unwrap();
        }
        -sim.positions()
            .iter()
            .map(|p| p.z)
            .fold(f64::INFINITY, f64::min)
    };
    let (free, stiff) = (sag(0.0), sag(0.5));
    assert!(stiff < 0.3 * free, "bending {stiff} vs membrane {free}");
}

/// A cut of an affinely deformed sheet (stretched, sheared, turned out of its plane) gives
/// every vertex it makes or moves the same affine deformation: new elements start
/// unstrained relative to their neighbours. Curved paths matter here: refinement splits
/// their crack edges at the path point, off the chord, and node snapping moves vertices.
#[test]
fn a_cut_of_an_affinely_deformed_sheet_places_every_new_vertex_by_the_same_map() {
    let map = |p: &Point3<f64>| {
        let f = nalgebra::Matrix3::new(1.3, 0.2, 0.0, -0.1, 0.8, 0.0, 0.4, 0.3, 1.0);
        Rotation3::from_euler_angles(0.3, -0.5, 0.9) * (f * p.coords) + Vector3::new(2.0, -1.0, 0.5)
    };
    let paths = [
        CutPath::cubic(
            Point2::new(-0.02, 0.5),
            Point2::new(0.3, 0.95),
            Point2::new(0.7, 0.05),
            Point2::new(1.02, 0.5),
        )
        .unwrap(),
        CutPath::circle(Point2::new(0.43, 0.61), 0.17).unwrap(),
        // A slit whose ends lie a fifth of an edge from grid vertices: both move onto them.
        CutPath::polyline(&[Point2::new(0.2025, 0.3138), Point2::new(0.6902, 0.3188)]).unwrap(),
    ];
    let velocity =
        |p: &Point3<f64>| Vector3::new(0.5 * p.x - 0.2 * p.y, 0.1 + 0.3 * p.x, -0.4 * p.y);
    let mut splits = 0;
    for path in paths {
        let mesh = Mesh::grid(20, 20, 1.0, 1.0).unwrap();
        let sim = Simulation::new(mesh, material(), SimConfig::default()).unwrap();
        let mut snapshot = sim.snapshot();
        snapshot.positions = sim
            .mesh()
            .positions()
            .iter()
            .map(|p| map(p).into())
            .collect();
        // An affine velocity field too: every new or moved vertex must get it.
        snapshot.velocities = sim
            .mesh()
            .positions()
            .iter()
            .map(|p| velocity(p).into())
            .collect();
        let mut sim = Simulation::from_snapshot(snapshot).unwrap();
        let report = sim.cut(&path).unwrap();
        splits += report.refine.as_ref().map_or(0, |r| r.splits);
        let close = |a: Vector3<f64>, b: Vector3<f64>| (a - b).norm() <= 1e-12 * (1.0 + b.norm());
        for (v, rest) in sim.mesh().positions().iter().enumerate() {
            let (x, u) = (sim.positions()[v], sim.velocities()[v]);
            assert!(
                close(x.coords, map(rest)),
                "vertex {v} is at {x}, the map puts it at {}",
                map(rest)
            );
            assert!(
                close(u, velocity(rest)),
                "vertex {v} moves at {u}, the field gives {}",
                velocity(rest)
            );
        }
    }
    assert!(splits > 0, "no refinement split was tested");
}

#[test]
fn an_element_pass_shared_among_threads_steps_the_same_to_the_bit() {
    use incise::{CutPath, SimConfig, Simulation, VertexId};
    let run = |threads: usize| {
        let config = SimConfig {
            element_threads: threads,
            ..SimConfig::default()
        };
        let mesh = incise::Mesh::grid(40, 40, 1.0, 1.0).unwrap();
        let mut sim = Simulation::new(mesh, incise::Material::default(), config).unwrap();
        let top: Vec<VertexId> = (1560..1600).map(VertexId).collect();
        sim.set_pinned(&top, true).unwrap();
        for k in 0..12 {
            sim.step(1.0 / 60.0).unwrap();
            if k == 5 {
                let path = CutPath::polyline(&[
                    nalgebra::Point2::new(-0.1, 0.4),
                    nalgebra::Point2::new(1.1, 0.55),
                ])
                .unwrap();
                sim.cut(&path).unwrap();
            }
        }
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<u64>>();
        let x: Vec<f64> = sim
            .positions()
            .iter()
            .flat_map(|p| p.coords.iter().copied())
            .collect();
        let u: Vec<f64> = sim
            .velocities()
            .iter()
            .flat_map(|v| v.iter().copied())
            .collect();
        (bits(&x), bits(&u))
    };
    let one = run(1);
    assert!(run(2) == one, "two threads step as one does, to the bit");
    assert!(run(3) == one, "three threads step as one does, to the bit");
    let err = SimConfig {
        element_threads: 0,
        ..SimConfig::default()
    }
    .validate()
    .unwrap_err();
    assert!(err.to_string().contains("element_threads"), "{err}");
}
