//! The robustness catalogue (docs/robustness.md): bad and hard input, each with
//! what it gets — a clear `Err` naming the item, or a correct result; never a panic, a NaN
//! or a half-changed state.

mod common;
#[path = "../fuzz/fuzz_targets/simulation_calls.rs"]
mod simulation_calls;
// The solver decoder loads the input reader the simulation decoder loads too.
#[allow(clippy::duplicate_mod)]
#[path = "../fuzz/fuzz_targets/solver_calls.rs"]
mod solver_calls;

use common::invariants::{Before, assert_cut_invariants};
use incise::cut::CutOptions;
use incise::{CutPath, Damping, Material, Mesh, SimConfig, Simulation, VertexId};
use nalgebra::{Point2, Vector3};
use std::time::Instant;

fn p(x: f64, y: f64) -> Point2<f64> {
    Point2::new(x, y)
}

/// Cut, then: conformal with the area kept, or refused with the mesh unchanged. (The crack
/// is not checked against the path: these paths are beyond what rounding lets it follow.)
fn cut_keeps_the_mesh_valid_or_changes_nothing(mesh: &mut Mesh, path: &CutPath) {
    let area = mesh.rest_area();
    let before = mesh.clone();
    match mesh.cut(path, &CutOptions::default()) {
        Ok(_) => {
            mesh.check_conformity().unwrap();
            common::invariants::assert_every_triangle_turns_counter_clockwise(mesh);
            assert!((mesh.rest_area() - area).abs() <= 1e-12 * area);
        }
        Err(_) => assert!(*mesh == before, "a refused cut changed the mesh"),
    }
}

fn finite(sim: &Simulation) -> bool {
    sim.positions()
        .iter()
        .all(|q| q.iter().all(|c| c.is_finite()))
        && sim
            .velocities()
            .iter()
            .all(|v| v.iter().all(|c| c.is_finite()))
}

fn hanging(n: usize, material: Material) -> Simulation {
    let mesh = Mesh::grid(n, n, 1.0, 1.0).unwrap();
    let mut sim = Simulation::new(mesh, material, SimConfig::default()).unwrap();
    let top: Vec<VertexId> = (0..n).map(|i| VertexId((n * (n - 1) + i) as u32)).collect();
    sim.set_pinned(&top, true).unwrap();
    sim
}

#[test]
fn non_finite_and_huge_coordinates_are_refused_by_name() {
    let tri = [[0u32, 1, 2]];
    for (bad, needle) in [
        ([f64::NAN, 0.0, 0.0], "not finite"),
        ([f64::INFINITY, 0.0, 0.0], "not finite"),
        ([1e300, 0.0, 0.0], "beyond"),
        ([0.0, -1e13, 0.0], "beyond"),
    ] {
        let err = Mesh::from_indexed(&[bad, [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], &tri).unwrap_err();
        let text = err.to_string();
        assert!(text.contains("vertex 0") && text.contains(needle), "{text}");
    }
    assert!(Mesh::grid(3, 3, 1e300, 1.0).is_err());
    for q in [p(1e300, 0.0), p(0.0, f64::NAN), p(-2e12, 0.3)] {
        let err = CutPath::cubic(p(0.0, 0.0), q, p(0.5, 0.5), p(1.0, 1.0)).unwrap_err();
        assert!(err.to_string().contains("points[1]"), "{err}");
    }
}

#[test]
fn a_path_a_hundred_billion_times_the_sheet_finishes_quickly() {
    // Within the coordinate bound but absurdly large next to the sheet (the unbounded
    // version once ran for minutes).
    let mut mesh = Mesh::grid(20, 20, 1.0, 1.0).unwrap();
    let path = CutPath::cubic(p(-1e11, 0.5), p(1e11, 0.6), p(-1e11, 0.4), p(1e11, 0.5)).unwrap();
    let start = Instant::now();
    // Evaluating a cubic whose coefficients are 1e11 loses 1e11 x 1e-16 = 1e-5 to
    // rounding, so the crack is on the path only that well: check the rest.
    cut_keeps_the_mesh_valid_or_changes_nothing(&mut mesh, &path);
    // A generous bound against a hang, not a timing assertion of speed.
    assert!(start.elapsed().as_secs() < 60, "{:?}", start.elapsed());
}

#[test]
fn degenerate_inverted_and_non_manifold_meshes_are_refused() {
    let zero = Mesh::from_indexed(&[[0.0; 3], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]], &[[0, 1, 2]]);
    assert!(zero.unwrap_err().to_string().contains("triangle 0"));
    let inverted = Mesh::from_indexed(
        &[[0.0; 3], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]],
        &[[0, 1, 2], [0, 3, 2]],
    );
    assert!(inverted.is_err());
    let fan = Mesh::from_indexed(
        &[
            [0.0; 3],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, -1.0, 0.0],
            [-1.0, 0.0, 0.0],
        ],
        &[[0, 1, 2], [1, 0, 3], [0, 1, 4]],
    );
    assert!(fan.is_err());
}

#[test]
fn repeated_points_and_zero_length_segments_are_refused_or_cut_cleanly() {
    assert!(CutPath::polyline(&[p(0.2, 0.2), p(0.2, 0.2)]).is_err());
    assert!(CutPath::cubic(p(0.5, 0.5), p(0.5, 0.5), p(0.5, 0.5), p(0.5, 0.5)).is_err());
    // Repeated interior points: refused or cut like the polyline without them.
    if let Ok(path) = CutPath::polyline(&[p(-0.1, 0.5), p(0.4, 0.52), p(0.4, 0.52), p(1.1, 0.5)]) {
        let mut mesh = Mesh::grid(15, 15, 1.0, 1.0).unwrap();
        let before = Before::of(&mesh);
        let report = mesh.cut(&path, &CutOptions::default()).unwrap();
        assert_cut_invariants(&mesh, &before, &[&path]);
        assert_eq!(report.pieces, 2);
    }
}

#[test]
fn a_path_exactly_along_an_existing_crack_changes_nothing_or_keeps_the_invariants() {
    let mut mesh = Mesh::grid(15, 15, 1.0, 1.0).unwrap();
    let path = CutPath::cubic(p(-0.1, 0.45), p(0.3, 0.7), p(0.6, 0.3), p(1.1, 0.5)).unwrap();
    let first = Before::of(&mesh);
    mesh.cut(&path, &CutOptions::default()).unwrap();
    let before = mesh.clone();
    match mesh.cut(&path, &CutOptions::default()) {
        Ok(report) => {
            assert_cut_invariants(&mesh, &first, &[&path]);
            assert_eq!(report.pieces, 2);
        }
        Err(_) => assert!(mesh == before),
    }
}

#[test]
fn hundreds_of_tiny_cuts_in_one_area_keep_every_invariant() {
    let mut mesh = Mesh::grid(30, 30, 1.0, 1.0).unwrap();
    let mut baseline = Before::of(&mesh);
    let mut done = Vec::new();
    let mut cut = 0;
    for i in 0..12 {
        for j in 0..12 {
            let (x, y) = (
                0.35 + 0.025 * i as f64,
                0.35 + 0.025 * j as f64 + 0.003 * i as f64,
            );
            let slit = CutPath::polyline(&[p(x, y), p(x + 0.012, y + 0.004)]).unwrap();
            let before = mesh.clone();
            baseline.include(&mesh);
            match mesh.cut(&slit, &CutOptions::default()) {
                Ok(_) => {
                    cut += 1;
                    done.push(slit);
                }
                Err(_) => assert!(mesh == before, "a refused cut changed the mesh"),
            }
        }
    }
    let refs: Vec<&CutPath> = done.iter().collect();
    assert_cut_invariants(&mesh, &baseline, &refs);
    assert!(cut >= 140, "only {cut} of 144 tiny cuts were made");
}

#[test]
fn pins_on_a_piece_that_is_cut_away_hold_it_and_the_rest_falls() {
    let mut sim = hanging(12, Material::default());
    // Also pin a few vertices in the lower half, then cut the lower half off.
    let low: Vec<VertexId> = (0..12).map(VertexId).collect();
    sim.set_pinned(&low, true).unwrap();
    let path = CutPath::polyline(&[p(-0.1, 0.48), p(1.1, 0.52)]).unwrap();
    assert_eq!(sim.cut(&path).unwrap().pieces, 2);
    for _ in 0..30 {
        sim.step(1.0 / 60.0).unwrap();
    }
    assert!(finite(&sim));
    for v in &low {
        assert_eq!(
            sim.positions()[v.index()],
            sim.mesh().positions()[v.index()]
        );
    }
}

#[test]
fn extreme_materials_and_time_steps_stay_finite() {
    for (young, poisson) in [(1.0, 0.3), (1e12, 0.3), (1e5, -0.99), (1e5, 0.499)] {
        let material = Material {
            young,
            poisson,
            damping: Damping {
                mass: 0.1,
                stiffness: 0.0,
            },
            ..Material::default()
        };
        for dt in [1e-6, 1.0 / 60.0, 0.1] {
            let mut sim = hanging(8, material);
            for _ in 0..10 {
                sim.step(dt).unwrap();
            }
            assert!(finite(&sim), "E {young}, nu {poisson}, dt {dt}");
        }
    }
}

#[test]
fn slivers_of_aspect_ratio_a_million_keep_the_step_finite_and_bounded() {
    // A sheet whose middle row of vertices sits 1e-6 of a cell from the row below: its
    // triangles there have aspect ratios near 1e6; no refinement touches them.
    let n = 8;
    let mut positions = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let h = 1.0 / (n - 1) as f64;
            let y = if j == 4 {
                3.0 * h + 1e-6 * h
            } else {
                j as f64 * h
            };
            positions.push([i as f64 * h, y, 0.0]);
        }
    }
    let grid = Mesh::grid(n, n, 1.0, 1.0).unwrap();
    let triangles: Vec<[u32; 3]> = grid
        .triangles()
        .iter()
        .map(|t| t.vertices.map(|v| v.0))
        .collect();
    let mesh = Mesh::from_indexed(&positions, &triangles).unwrap();
    assert!(mesh.quality().aspect_ratio.max > 1e5);
    let mut sim = Simulation::new(mesh, Material::default(), SimConfig::default()).unwrap();
    let top: Vec<VertexId> = (0..n).map(|i| VertexId((n * (n - 1) + i) as u32)).collect();
    sim.set_pinned(&top, true).unwrap();
    for _ in 0..120 {
        sim.step(1.0 / 60.0).unwrap();
    }
    assert!(finite(&sim));
    // Bounded: nothing has gone further than free fall for two seconds would take it.
    assert!(sim.positions().iter().all(|q| q.coords.norm() < 25.0));
}

#[test]
fn a_failed_step_leaves_the_simulation_exactly_as_it_was() {
    // The log normalisation makes an indefinite system the direct solver refuses.
    let mut config = SimConfig::default();
    config.solver.normalisation.kind = incise::solve::NormalisationKind::Log;
    let mesh = Mesh::grid(5, 5, 1.0, 1.0).unwrap();
    let mut sim = Simulation::new(mesh, Material::default(), config).unwrap();
    sim.set_force(VertexId(3), Vector3::new(0.0, 0.0, 1.0))
        .unwrap();
    let before = sim.snapshot();
    assert!(sim.step(1.0 / 60.0).is_err());
    assert!(sim.snapshot() == before);
}

#[test]
fn a_step_that_fails_after_moving_on_keeps_the_rotations_and_changes_no_later_step() {
    // Found by the simulation fuzz target: after a step had moved the sheet, a step of
    // 2.7e24 s (its system not positive definite) was refused, but the element rotations
    // it had refreshed at the new positions stayed: the snapshot differed. The step now
    // refreshes them as a trial and commits them only once it has succeeded.
    let mesh = Mesh::grid(8, 8, 1.0, 1.0).unwrap();
    let mut sim = Simulation::new(mesh, Material::paper(), SimConfig::default()).unwrap();
    sim.step(0.04).unwrap();
    let before = sim.snapshot();
    assert!(sim.step(2.7e24).is_err());
    assert!(sim.snapshot() == before, "a refused step changed the state");
    // And the next steps are those of a run that never tried it, bit for bit.
    let mut untried = Simulation::from_snapshot(before).unwrap();
    for _ in 0..3 {
        sim.step(0.04).unwrap();
        untried.step(0.04).unwrap();
    }
    assert!(sim.snapshot() == untried.snapshot());
}

/// A 4 x 4 sheet moved (by its pins) out to x = 1.797e308, a hair below the largest float.
fn sheet_at_the_largest_floats() -> Simulation {
    let mesh = Mesh::grid(4, 4, 1.0, 1.0).unwrap();
    let mut sim = Simulation::new(mesh, Material::default(), SimConfig::default()).unwrap();
    for v in 0..16 {
        let y = sim.positions()[v].y;
        let v = VertexId(v as u32);
        sim.pin(v).unwrap();
        sim.move_pinned(v, nalgebra::Point3::new(1.797e308, y, 0.0))
            .unwrap();
    }
    sim
}

#[test]
fn a_step_that_would_carry_a_vertex_past_the_largest_float_is_refused() {
    // The velocity change is finite; the position it leads to was not, and the step
    // returned Ok with an infinite position.
    let mut sim = sheet_at_the_largest_floats();
    sim.unpin(VertexId(5)).unwrap();
    sim.set_force(VertexId(5), Vector3::new(1e308, 0.0, 0.0))
        .unwrap();
    let before = sim.snapshot();
    let refused = sim.step(1.0).unwrap_err();
    assert!(format!("{refused}").contains("positions[5]"), "{refused}");
    assert!(sim.snapshot() == before);
}

#[test]
fn a_cut_of_a_sheet_moved_out_to_the_largest_floats_never_fails_half_way() {
    // Pins moved to x = +1.797e308 and -1.797e308 alternately: a new crack vertex
    // interpolated between two of them overflowed, and the simulation's cut returned an
    // Err after the mesh had been cut. A new vertex whose interpolated state overflows now
    // starts at a source vertex's state.
    let mut sim = sheet_at_the_largest_floats();
    for v in (1..16).step_by(2) {
        let y = sim.positions()[v].y;
        sim.move_pinned(
            VertexId(v as u32),
            nalgebra::Point3::new(-1.797e308, y, 0.0),
        )
        .unwrap();
    }
    let path = CutPath::polyline(&[p(-0.1, 0.48), p(1.1, 0.52)]).unwrap();
    assert_eq!(sim.cut(&path).unwrap().pieces, 2);
    assert!(finite(&sim));
    sim.step(0.01).unwrap();
    assert!(finite(&sim));
}

#[test]
fn a_tip_a_hair_from_an_edge_is_placed_on_it() {
    // Found by the cut_path fuzz target: a tiny slit whose start lies 8e-18 from the
    // diagonal of the corner triangle became a vertex hanging on that diagonal.
    let mut mesh = Mesh::grid(12, 12, 1.0, 1.0).unwrap();
    let a = p(0.0004767922794117618, 0.00047679227941176995);
    let b = p(0.0004767922794117647, 0.00048662704579970415);
    let path = CutPath::polyline(&[a, b]).unwrap();
    cut_keeps_the_mesh_valid_or_changes_nothing(&mut mesh, &path);
}

#[test]
fn an_obj_without_faces_is_refused_and_an_unused_vertex_dropped() {
    // Found by the obj fuzz target: "v 0 0 0" alone parsed into a mesh that failed its own
    // conformity check. A file of no faces is no surface; an unused vertex is dropped.
    let err = Mesh::from_obj_str("v 0 0 0\n").unwrap_err();
    assert!(err.to_string().contains("no face"), "{err}");
    let (mesh, input) =
        Mesh::read_obj_str("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 5 0\nf 1 2 3\n").unwrap();
    assert_eq!((mesh.vertex_count(), input.dropped_vertices), (3, 1));
    // A T-junction: vertex 3 lies inside the edge of the first triangle it does not end.
    let t = Mesh::from_indexed(
        &[
            [0.0, 0.0, 0.0],
            [2.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, -1.0, 0.0],
        ],
        &[[0, 1, 2], [0, 4, 3], [3, 4, 1]],
    );
    assert!(t.is_err());
}

#[test]
fn a_path_down_the_sheet_s_edge_from_far_away_cuts_quickly() {
    // Found by the cut_path fuzz target: it split a constraint forever in one triangle.
    let mut mesh = Mesh::grid(12, 12, 1.0, 1.0).unwrap();
    let path = CutPath::polyline(&[
        p(4.806159534375554e-306, 144.0),
        p(4.030109579389318e-13, 2.37636446257145e-212),
    ])
    .unwrap();
    cut_keeps_the_mesh_valid_or_changes_nothing(&mut mesh, &path);
}

#[test]
fn a_path_that_doubles_back_onto_itself_is_refused_or_cut_in_bounded_time() {
    // Found by the cut_path fuzz target: out from a corner and back to it (to a subnormal
    // hair), the incision crossed itself without end inside one triangle.
    let mut mesh = Mesh::grid(12, 12, 1.0, 1.0).unwrap();
    let path = CutPath::polyline(&[
        p(0.0, 0.0),
        p(2.000000001862702, 1.8852893305831355),
        p(3.47667870520463e-310, 3.49962624816482e-310),
    ])
    .unwrap();
    let start = Instant::now();
    cut_keeps_the_mesh_valid_or_changes_nothing(&mut mesh, &path);
    assert!(start.elapsed().as_secs() < 30, "{:?}", start.elapsed());
}

#[test]
fn a_path_up_the_sheet_s_edge_from_a_hair_inside_keeps_the_mesh_conformal() {
    // Found by the cut_path fuzz target: from a subnormal distance beside the corner, up
    // along the left edge (3e-5 inside it) and far off the sheet; the cut said Ok and left
    // the mesh non-conformal.
    let mut mesh = Mesh::grid(12, 12, 1.0, 1.0).unwrap();
    let path = CutPath::polyline(&[
        p(6.577e-319, 0.014160163642372492),
        p(3.0517578238921025e-05, 131072.00048928708),
    ])
    .unwrap();
    cut_keeps_the_mesh_valid_or_changes_nothing(&mut mesh, &path);
}

#[test]
fn a_path_out_to_six_billion_and_back_is_refused_or_cut_in_bounded_time() {
    // Found by the cut_path fuzz target: from the corner out along the diagonal to 6e9
    // and back to a subnormal hair from the corner, the incision crossed itself in one
    // triangle until the round bound (0.9 s here with 256 rounds).
    let mut mesh = Mesh::grid(12, 12, 1.0, 1.0).unwrap();
    let path = CutPath::polyline(&[
        p(4.451229943166706e-308, 2.1360073e-317),
        p(6441402368.0, 6441402880.062495),
        p(0.0, 5.092789898317e-312),
        p(0.0, 1.8364857187598803e-40),
    ])
    .unwrap();
    let start = Instant::now();
    cut_keeps_the_mesh_valid_or_changes_nothing(&mut mesh, &path);
    assert!(start.elapsed().as_secs() < 30, "{:?}", start.elapsed());
}

#[test]
fn a_path_into_the_corner_and_back_out_along_the_diagonal_keeps_the_mesh_conformal() {
    // Found by the cut_path fuzz target: in from far away to a hair outside the corner,
    // then out again a hair beside the grid's diagonal; the cut said Ok and left the
    // mesh non-conformal.
    let mut mesh = Mesh::grid(12, 12, 1.0, 1.0).unwrap();
    let path = CutPath::polyline(&[
        p(18.0, 2.068847656250085),
        p(-4.527840046788259e-70, -5.776622002767455e-275),
        p(2.0000000000001137, 2.000000005301122),
    ])
    .unwrap();
    cut_keeps_the_mesh_valid_or_changes_nothing(&mut mesh, &path);
}

#[test]
fn a_tiny_loop_and_a_tiny_slit_at_the_corner_keep_the_mesh_conformal() {
    // Found by the cut_path fuzz target: a cubic loop 5e-4 across (a 190th of a cell) at
    // the sheet's corner, then a slit beside it; the second cut said Ok and left the mesh
    // non-conformal.
    let mut mesh = Mesh::grid(12, 12, 1.0, 1.0).unwrap();
    let first = CutPath::cubic(
        p(2.781342324105374e-309, 2.4988622434407e-310),
        p(3.283629441038726e-288, 0.00047303410292833317),
        p(0.0004767923885511289, 7.9994e-320),
        p(0.0004767922795295837, 0.00047679227963913837),
    )
    .unwrap();
    cut_keeps_the_mesh_valid_or_changes_nothing(&mut mesh, &first);
    let second = CutPath::polyline(&[
        p(0.000476777553558353, 0.0004767922795286536),
        p(0.00047679227963913837, 1.4938594837523946e-305),
    ])
    .unwrap();
    cut_keeps_the_mesh_valid_or_changes_nothing(&mut mesh, &second);
}

#[test]
fn two_paths_a_hair_above_the_sheet_s_edge_keep_the_mesh_conformal() {
    // Found by the cut_path fuzz target: back and forth along the bottom edge at heights
    // of 1e-304 and less, then along it again; the second cut split one side of the first
    // one's crack and not the other (legitimately: the sides are not joined), which the
    // conformity check took for a hanging node.
    let mut mesh = Mesh::grid(12, 12, 1.0, 1.0).unwrap();
    let first = CutPath::polyline(&[
        p(6442094591.999999, 5.467507112023404e-304),
        p(7.122015265264663e-304, 5.411102542407e-312),
        p(6442449536.062499, 4.451234100240931e-308),
        p(2.1360073e-317, 2.716154612594e-312),
    ])
    .unwrap();
    cut_keeps_the_mesh_valid_or_changes_nothing(&mut mesh, &first);
    let second = CutPath::polyline(&[
        p(2261634.507839203, 1.2885442403635803e-231),
        p(9.674367504365413e-150, 7.584831768889708e-304),
    ])
    .unwrap();
    cut_keeps_the_mesh_valid_or_changes_nothing(&mut mesh, &second);
}

#[test]
fn a_sliver_piece_cut_off_along_the_sheet_s_edge_keeps_the_mesh_conformal() {
    // Found by the cut_path fuzz target: up and down the left edge 1e-304 inside it, then
    // along it again; a sliver piece 1e-18 wide was cut off along the edge, and a vertex
    // of the main piece across the crack lay within 1e-9 of the sliver's boundary edge.
    let mut mesh = Mesh::grid(12, 12, 1.0, 1.0).unwrap();
    let first = CutPath::polyline(&[
        p(7.290405823882494e-304, 3.785766995733679e-270),
        p(3.2885e-320, 2261634.001499772),
        p(8.758387515001771e-115, 5.43230922487e-312),
        p(7.06329183983478e-304, 3.785766995733679e-270),
    ])
    .unwrap();
    cut_keeps_the_mesh_valid_or_changes_nothing(&mut mesh, &first);
    let second = CutPath::polyline(&[
        p(3.2885e-320, 2261634.001499772),
        p(8.758387515001771e-115, 5.43230922487e-312),
    ])
    .unwrap();
    cut_keeps_the_mesh_valid_or_changes_nothing(&mut mesh, &second);
}

#[test]
fn a_cut_beside_a_crack_that_ends_on_the_sheet_s_edge_keeps_the_mesh_conformal() {
    // Found by the cut_path fuzz target: in from far away to the bottom edge and along it
    // to the corner, then a second path beside it. The second cut put a vertex on an edge
    // 2e-9 from its end, where another edge leaves that end at an angle of 5e-5 rad: the
    // vertex lay within 1e-9 of that interior edge, which the conformity check took for
    // a hanging node.
    let mut mesh = Mesh::grid(12, 12, 1.0, 1.0).unwrap();
    let first = CutPath::polyline(&[
        p(6293553151.999999, 6441652496.00561),
        p(0.006348129361867905, 9.532824124368238e-130),
        p(9.532824124368238e-130, 9.532824124368238e-130),
        p(9.532824124368238e-130, 9.532824124368238e-130),
    ])
    .unwrap();
    cut_keeps_the_mesh_valid_or_changes_nothing(&mut mesh, &first);
    let second = CutPath::polyline(&[
        p(6441652496.00561, 0.006348129361867905),
        p(9.532824124368238e-130, 1.0622006197e-314),
        p(2.90118256e-315, 1.0630532086e-314),
    ])
    .unwrap();
    cut_keeps_the_mesh_valid_or_changes_nothing(&mut mesh, &second);
}

#[test]
fn a_vertex_just_above_a_sliver_on_the_sheet_s_edge_does_not_hang_on_it() {
    // Found by the cut_path fuzz target: out to 2e6 and back to the corner, then along
    // the bottom edge; the second cut left a sliver on the bottom edge (apex 1.5e-12
    // above it) and a vertex 6e-11 above, within 1e-9 of the edge but on the sliver's
    // side of it, which the conformity check took for a hanging node.
    let mut mesh = Mesh::grid(12, 12, 1.0, 1.0).unwrap();
    let first = CutPath::polyline(&[
        p(7.8874581477917e-310, 5.70392468611465e-310),
        p(2228224.007812381, 136736.00017356873),
        p(2908290.5098039214, 2261634.5098039214),
        p(7.290231990013047e-304, 6.007700283397659e-307),
    ])
    .unwrap();
    cut_keeps_the_mesh_valid_or_changes_nothing(&mut mesh, &first);
    let second = CutPath::polyline(&[
        p(2261898.0012779236, 2.980324834015599e-76),
        p(2.112894e-317, 7.2911207293829566e-304),
    ])
    .unwrap();
    cut_keeps_the_mesh_valid_or_changes_nothing(&mut mesh, &second);
}

/// Every input the cut_path fuzz target found (fuzz/regressions/cut_path/), replayed as
/// the target reads it: each cut keeps the mesh conformal with its area, or is refused
/// with the mesh unchanged.
#[test]
fn every_cut_path_fuzz_finding_replays_clean() {
    for file in fuzz_findings("cut_path") {
        let data = std::fs::read(&file).unwrap();
        let numbers: Vec<f64> = data
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
            .collect();
        let points: Vec<nalgebra::Point2<f64>> = numbers
            .chunks_exact(2)
            .map(|c| nalgebra::Point2::new(c[0], c[1]))
            .collect();
        let mut mesh = Mesh::grid(12, 12, 1.0, 1.0).unwrap();
        for chunk in points.chunks(4) {
            let path = if chunk.len() == 4 && data.first().is_some_and(|b| b % 2 == 0) {
                CutPath::cubic(chunk[0], chunk[1], chunk[2], chunk[3])
            } else {
                CutPath::polyline(chunk)
            };
            let Ok(path) = path else { continue };
            let start = Instant::now();
            cut_keeps_the_mesh_valid_or_changes_nothing(&mut mesh, &path);
            assert!(start.elapsed().as_secs() < 30, "{}", file.display());
        }
    }
}

#[test]
fn every_simulation_fuzz_finding_replays_clean() {
    for file in fuzz_findings("simulation") {
        let data = std::fs::read(&file).unwrap();
        let start = Instant::now();
        simulation_calls::run(&data);
        assert!(start.elapsed().as_secs() < 30, "{}", file.display());
    }
}

#[test]
fn every_solvers_fuzz_finding_replays_clean() {
    for file in fuzz_findings("solvers") {
        let data = std::fs::read(&file).unwrap();
        let start = Instant::now();
        solver_calls::run(&data);
        assert!(start.elapsed().as_secs() < 30, "{}", file.display());
    }
}

#[test]
fn every_block_solvers_fuzz_finding_replays_clean() {
    for file in fuzz_findings("block_solvers") {
        let data = std::fs::read(&file).unwrap();
        let start = Instant::now();
        solver_calls::run_blocks(&data);
        assert!(start.elapsed().as_secs() < 30, "{}", file.display());
    }
}

/// The inputs a fuzz target found, kept in fuzz/regressions/`target`, in name order.
fn fuzz_findings(target: &str) -> Vec<std::path::PathBuf> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fuzz/regressions")
        .join(target);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no findings in {}", dir.display());
    files
}

#[test]
fn an_assembly_refresh_at_bad_positions_is_refused_naming_them() {
    let mesh = Mesh::grid(4, 4, 1.0, 1.0).unwrap();
    let material = Material::default();
    let mut assembly = incise::fem::Assembly::new(&mesh, &material, mesh.positions()).unwrap();
    let (forces, rotations) = (
        assembly.forces().to_vec(),
        assembly.rotations().copied().collect::<Vec<_>>(),
    );
    let short = &mesh.positions()[..5];
    let refused = assembly.refresh(short).unwrap_err();
    assert!(format!("{refused}").contains("positions"), "{refused}");
    let mut nan = mesh.positions().to_vec();
    nan[7].y = f64::NAN;
    let refused = assembly.refresh_trial(&nan).unwrap_err();
    assert!(format!("{refused}").contains('7'), "{refused}");
    assert_eq!(assembly.forces(), &forces[..]);
    assert!(assembly.rotations().copied().eq(rotations));
}

/// The FEM building blocks are public too: handed a mesh and delta that are not the ones
/// the assembly was built for, they must refuse or stay in bounds, never panic.
#[test]
fn low_level_fem_pieces_refuse_a_foreign_mesh_and_delta() {
    use incise::TriangleId;
    use incise::fem::{Assembly, ReducedSystem};
    use incise::mesh::MeshDelta;
    // A strip (20 vertices, 18 triangles) and a square grid with as many triangles
    // but fewer vertices (16).
    let strip = Mesh::grid(10, 2, 4.0, 1.0).unwrap();
    let square = Mesh::grid(4, 4, 1.0, 1.0).unwrap();
    let material = Material::default();
    let mut assembly = Assembly::new(&strip, &material, strip.positions()).unwrap();
    let before = (assembly.mass().to_vec(), assembly.stiffness_matrix());
    let delta = MeshDelta {
        changed_triangles: (0..18).map(TriangleId).collect(),
        ..MeshDelta::default()
    };
    let result = assembly.apply_delta(&square, &delta, square.positions());
    assert!(
        result.is_err(),
        "a mesh with fewer vertices is not a cut of this one"
    );
    assert_eq!(
        (assembly.mass().to_vec(), assembly.stiffness_matrix()),
        before
    );
    // A reduced system built for one assembly and filled from another reads zeros where
    // the other lacks entries; its products with vectors of the wrong length give zero.
    let other = Assembly::new(&square, &material, square.positions()).unwrap();
    let mut system = ReducedSystem::default();
    system.build(&assembly, &[], (0, 0));
    system.fill(&other, 1.0, 1e-3);
    let mut y = vec![1.0; 3];
    system.multiply_stiffness(&[1.0; 5], &mut y);
    assert_eq!(y, vec![0.0; 3]);
}

/// A cut beside pinned vertices moves none of them: node snapping and the refinement's
/// smoothing would move them in rest space and so carry them through the deformation,
/// away from where the user pinned them.
#[test]
fn a_cut_beside_pinned_vertices_moves_none_of_them() {
    let n = 20;
    let h = 1.0 / (n - 1) as f64;
    // A straight cut a tenth of an edge above grid row 10: snapping moves that row's
    // vertices onto it, and smoothing moves the rows beside it, on a bare mesh.
    let path = CutPath::polyline(&[p(-0.1, 10.1 * h), p(1.1, 10.1 * h)]).unwrap();
    let row: Vec<VertexId> = (0..n).map(|i| VertexId((10 * n + i) as u32)).collect();
    let mut bare = Mesh::grid(n, n, 1.0, 1.0).unwrap();
    let report = bare.cut(&path, &CutOptions::default()).unwrap();
    assert!(
        report
            .delta
            .moved_vertices
            .iter()
            .any(|m| row.contains(&m.id)),
        "the bare mesh snaps the row"
    );
    let mut sim = hanging(n, Material::default());
    sim.set_pinned(&row, true).unwrap();
    for _ in 0..5 {
        sim.step(1.0 / 60.0).unwrap();
    }
    let pinned: Vec<VertexId> = (0..sim.mesh().vertex_count() as u32)
        .map(VertexId)
        .filter(|&v| sim.is_pinned(v))
        .collect();
    let rest_before: Vec<_> = pinned
        .iter()
        .map(|v| sim.mesh().positions()[v.index()])
        .collect();
    let world_before: Vec<_> = pinned.iter().map(|v| sim.positions()[v.index()]).collect();
    let report = sim.cut(&path).unwrap();
    assert!(report.changed);
    let moved: Vec<VertexId> = report
        .delta
        .moved_vertices
        .iter()
        .chain(&report.delta.smoothed_vertices)
        .map(|m| m.id)
        .collect();
    assert!(pinned.iter().all(|v| !moved.contains(v)), "{moved:?}");
    for (k, v) in pinned.iter().enumerate() {
        assert_eq!(
            sim.mesh().positions()[v.index()],
            rest_before[k],
            "rest of {v}"
        );
        assert_eq!(sim.positions()[v.index()], world_before[k], "world of {v}");
    }
    sim.step(1.0 / 60.0).unwrap();
    assert!(finite(&sim));
}

/// A pin on the outline between two pinned outline neighbours (a sheet hung from a rod)
/// may slide along the outline when a cut crosses the rod beside it: it stays on the
/// pinned line, and no sliver is left beside it.
#[test]
fn a_cut_through_a_pinned_rod_slides_its_pins_along_it() {
    let n = 20;
    let h = 1.0 / (n - 1) as f64;
    let mut sim = hanging(n, Material::default());
    for _ in 0..5 {
        sim.step(1.0 / 60.0).unwrap();
    }
    // Down through the top edge a tenth of an edge beside vertex (7, 19).
    let x = 7.1 * h;
    let path = CutPath::polyline(&[p(x, 1.1), p(x, 0.6)]).unwrap();
    let report = sim.cut(&path).unwrap();
    let top = (n * (n - 1)) as u32;
    assert!(
        report
            .delta
            .moved_vertices
            .iter()
            .any(|m| m.id == VertexId(top + 7)),
        "the pin beside the crossing slides onto it"
    );
    for v in (0..sim.mesh().vertex_count() as u32).map(VertexId) {
        if sim.is_pinned(v) {
            let q = sim.positions()[v.index()];
            assert!(
                (q.y - 1.0).abs() <= 1e-12 && q.z.abs() <= 1e-12,
                "{v} at {q:?}"
            );
        }
    }
    let worst = sim.mesh().quality().aspect_ratio.max;
    assert!(worst < 3.0, "aspect ratio {worst}");
    sim.step(1.0 / 60.0).unwrap();
    assert!(finite(&sim));
}
