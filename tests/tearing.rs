//! Tearing: a notched sheet pulled apart tears from its notch into two pieces, the same
//! sheet without the notch holds, tearing is deterministic and the energy stays finite,
//! and a strength out of range is refused by name; a notched tube (a surface no
//! material-space path cuts) pulled by its rims tears round into two pieces, and a
//! sphere pulled by its poles tears in two; every step tears a bounded length.

mod common;

use common::surfaces::longest_edge;
use incise::{CutPath, Damping, Material, Mesh, SimConfig, SimEvent, Simulation, VertexId};
use nalgebra::{Point2, Vector3};

const DT: f64 = 1.0 / 60.0;
const N: usize = 21;
/// The notch's tip: a slit up from the bottom border to here.
const NOTCH_TIP: [f64; 2] = [0.5, 0.3];
/// Below the uniform stress the pull reaches in the run, above the notch's.
const STRENGTH: f64 = 3.0e4;

/// The pulled bodies' material (damped, of `strength`) and a weightless configuration.
fn pulled(strength: Option<f64>) -> (Material, SimConfig) {
    let material = Material {
        damping: Damping {
            mass: 2.0,
            stiffness: 0.0,
        },
        strength,
        ..Material::default()
    };
    let config = SimConfig {
        gravity: Vector3::zeros(),
        ..SimConfig::default()
    };
    (material, config)
}

/// The 1 m sheet held by its left and right columns, weightless, optionally notched.
fn sheet(notched: bool, strength: Option<f64>) -> (Simulation, Vec<VertexId>, Vec<VertexId>) {
    sheet_of(N, notched.then_some(NOTCH_TIP), strength)
}

/// [`sheet`] with `n` vertices a side, notched up from the bottom border to `tip`.
fn sheet_of(
    n: usize,
    tip: Option<[f64; 2]>,
    strength: Option<f64>,
) -> (Simulation, Vec<VertexId>, Vec<VertexId>) {
    let (material, config) = pulled(strength);
    let mut sim = Simulation::new(Mesh::grid(n, n, 1.0, 1.0).unwrap(), material, config).unwrap();
    let left: Vec<VertexId> = (0..n).map(|j| VertexId((j * n) as u32)).collect();
    let right: Vec<VertexId> = (0..n).map(|j| VertexId((j * n + n - 1) as u32)).collect();
    sim.set_pinned(&left, true).unwrap();
    sim.set_pinned(&right, true).unwrap();
    sim.prepare_for_cutting(5_000, 10_000).unwrap();
    if let Some(tip) = tip {
        let notch =
            CutPath::polyline(&[Point2::new(tip[0], -0.05), Point2::new(tip[0], tip[1])]).unwrap();
        sim.cut(&notch).unwrap();
    }
    (sim, left, right)
}

/// A step tears at most a bounded length: a tear is three of its element's longest
/// edges long, and the crack it adds at most twice that (a walk along the surface is
/// a little longer than its chord), so never more than six of the mesh's longest edges
/// as it was before any tear.
const MOST_TORN_A_STEP_IN_EDGES: f64 = 6.0;

/// Pull the two columns apart at 0.1 m/s each for `steps` steps; the events seen.
fn pull(
    sim: &mut Simulation,
    left: &[VertexId],
    right: &[VertexId],
    steps: usize,
) -> Vec<SimEvent> {
    let mut events = Vec::new();
    let shift = Vector3::x() * 0.1 * DT;
    let edge = longest_edge(sim.mesh());
    for _ in 0..steps {
        let crack = sim.mesh().crack_length();
        for &v in left {
            let x = sim.positions()[v.index()];
            sim.move_pinned(v, x - shift).unwrap();
        }
        for &v in right {
            let x = sim.positions()[v.index()];
            sim.move_pinned(v, x + shift).unwrap();
        }
        sim.step(DT).unwrap();
        assert!(sim.energy().total().is_finite(), "the energy stays finite");
        assert!(sim.mesh().crack_length() - crack <= MOST_TORN_A_STEP_IN_EDGES * edge);
        events.extend(sim.poll_events());
    }
    events
}

#[test]
fn a_notched_sheet_pulled_apart_tears_from_the_notch_into_two_pieces() {
    let (mut sim, left, right) = sheet(true, Some(STRENGTH));
    let events = pull(&mut sim, &left, &right, 50);
    let tears: Vec<_> = events
        .iter()
        .filter_map(|e| match e {
            SimEvent::Tore {
                stress,
                pieces_after,
                ..
            } => Some((*stress, *pieces_after)),
            _ => None,
        })
        .collect();
    assert!(!tears.is_empty(), "the sheet tore");
    assert!(tears.iter().all(|(stress, _)| *stress > STRENGTH));
    assert_eq!(sim.piece_count(), 2, "two halves");
    assert_eq!(tears.last().map(|t| t.1), Some(2));
    // It tore from the notch: the crack runs on up from the notch's tip to the top.
    let mesh = sim.mesh();
    let crack_above = |y: f64| {
        mesh.edges().iter().filter(|e| e.is_crack()).any(|e| {
            e.vertices.iter().all(|v| {
                let p = mesh.positions()[v.index()];
                p.y > y && (p.x - NOTCH_TIP[0]).abs() < 0.25
            })
        })
    };
    assert!(crack_above(NOTCH_TIP[1]) && crack_above(0.9));
    mesh.check_conformity().unwrap();
    assert!((mesh.rest_area() - 1.0).abs() < 1e-12);
}

#[test]
fn the_same_sheet_without_a_notch_holds_below_its_strength() {
    let (mut sim, left, right) = sheet(false, Some(STRENGTH));
    let events = pull(&mut sim, &left, &right, 50);
    assert!(!events.iter().any(|e| matches!(e, SimEvent::Tore { .. })));
    assert_eq!(sim.piece_count(), 1);
    // Without a strength, even the notched sheet never tears.
    let (mut sim, left, right) = sheet(true, None);
    pull(&mut sim, &left, &right, 50);
    assert_eq!(sim.piece_count(), 1);
}

#[test]
fn tearing_is_deterministic() {
    let run = || {
        let (mut sim, left, right) = sheet(true, Some(STRENGTH));
        pull(&mut sim, &left, &right, 40);
        sim.snapshot()
    };
    assert!(
        run() == run(),
        "the same inputs, the same state bit for bit"
    );
}

#[test]
fn a_strength_out_of_range_is_refused_by_name() {
    for strength in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let material = Material {
            strength: Some(strength),
            ..Material::default()
        };
        let e = Simulation::new(
            Mesh::grid(3, 3, 1.0, 1.0).unwrap(),
            material,
            SimConfig::default(),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("material.strength"), "{e}");
    }
}

/// A tube held by its two rims and pulled apart along its axis, weightless, optionally
/// notched a quarter of the way round at mid-height (a cut in texture space).
fn pulled_tube(notched: bool, steps: usize) -> (Simulation, Vec<SimEvent>) {
    pulled_tube_of(24, 21, notched.then_some(0.35), steps)
}

/// [`pulled_tube`] with `around` x `rings` vertices, notched from 0.1 round to `notch_end`.
fn pulled_tube_of(
    around: usize,
    rings: usize,
    notch_end: Option<f64>,
    steps: usize,
) -> (Simulation, Vec<SimEvent>) {
    let (material, config) = pulled(Some(STRENGTH));
    let tube = Mesh::tube(0.2, 1.0, around, rings).unwrap();
    let mut sim = Simulation::new(tube, material, config).unwrap();
    assert!(!sim.cuts_in_material_space(), "a surface, not a sheet");
    let rim = |top: bool| -> Vec<VertexId> {
        (0..sim.mesh().vertex_count())
            .filter(|&v| {
                let z = sim.positions()[v].z;
                if top { z > 1.0 - 1e-9 } else { z < 1e-9 }
            })
            .map(|v| VertexId(v as u32))
            .collect()
    };
    let (top, bottom) = (rim(true), rim(false));
    sim.set_pinned(&top, true).unwrap();
    sim.set_pinned(&bottom, true).unwrap();
    if let Some(end) = notch_end {
        let notch = CutPath::polyline(&[Point2::new(0.1, 0.5), Point2::new(end, 0.5)]).unwrap();
        sim.cut_uv(&[notch]).unwrap();
    }
    let shift = Vector3::z() * 0.1 * DT;
    let mut events = Vec::new();
    let edge = longest_edge(sim.mesh());
    for _ in 0..steps {
        let crack = sim.mesh().crack_length();
        for &v in &top {
            let x = sim.positions()[v.index()];
            sim.move_pinned(v, x + shift).unwrap();
        }
        for &v in &bottom {
            let x = sim.positions()[v.index()];
            sim.move_pinned(v, x - shift).unwrap();
        }
        sim.step(DT).unwrap();
        assert!(sim.energy().total().is_finite(), "the energy stays finite");
        assert!(sim.mesh().is_conformal());
        let torn = sim.mesh().crack_length() - crack;
        assert!(
            torn <= MOST_TORN_A_STEP_IN_EDGES * edge,
            "{around} x {rings}: a step tore {torn} m, the longest edge {edge} m"
        );
        events.extend(sim.poll_events());
    }
    (sim, events)
}

#[test]
fn a_notched_tube_pulled_apart_tears_round_into_two_pieces() {
    let (mut sim, events) = pulled_tube(true, 80);
    let tears = events
        .iter()
        .filter(|e| matches!(e, SimEvent::Tore { .. }))
        .count();
    assert!(tears > 3, "the tear grows over steps: {tears}");
    assert_eq!(sim.piece_count(), 2, "the tube comes apart");
    assert!(events.iter().any(|e| matches!(
        e,
        SimEvent::Tore {
            pieces_after: 2,
            ..
        }
    )));
    // Every tear runs near the notch's height, round the tube.
    for e in sim.mesh().edges().iter().filter(|e| e.is_crack()) {
        for v in e.vertices {
            let z = sim.mesh().positions()[v.index()].z;
            assert!((z - 0.5).abs() < 0.25, "crack vertex {v} at height {z}");
        }
    }
    // The same tube without the notch holds.
    let (mut plain, events) = pulled_tube(false, 80);
    assert!(!events.iter().any(|e| matches!(e, SimEvent::Tore { .. })));
    assert_eq!(plain.piece_count(), 1);
    // And tearing a surface is deterministic, bit for bit.
    let (again, _) = pulled_tube(true, 80);
    assert_eq!(again.snapshot(), sim.snapshot());
}

/// Notches at other places and sheets of other sizes tear into two pieces too: a tear that
/// would part off a fleck (an element inside the crack's bend torn across it, a crack's end
/// closing on the crack it has just joined) is not made (before, three of these nine
/// sheets ended in three pieces).
#[test]
fn notched_sheets_of_several_sizes_tear_into_two_pieces_wherever_the_notch_lies() {
    for n in [17, 25, 31] {
        for tip in [[0.5, 0.3], [0.43, 0.3], [0.52, 0.37]] {
            let (mut sim, left, right) = sheet_of(n, Some(tip), Some(STRENGTH));
            let events = pull(&mut sim, &left, &right, 50);
            assert!(events.iter().any(|e| matches!(e, SimEvent::Tore { .. })));
            assert_eq!(sim.piece_count(), 2, "{n} x {n}, notch to {tip:?}");
        }
    }
}

/// Tubes of other sizes, notched to other lengths, come apart in two as well (before a
/// tear was kept only if it parted off no fleck, the second ended in three pieces and
/// the third in seven; before two cracks' ends coalesced, the first ended in three: its
/// crack came round a ring above the notch, and the band between was torn off).
#[test]
fn notched_tubes_of_several_sizes_tear_round_into_two_pieces() {
    for (around, rings, end) in [
        (20, 21, 0.3),
        (20, 21, 0.35),
        (24, 21, 0.3),
        (24, 23, 0.35),
        (28, 21, 0.4),
        (32, 25, 0.4),
    ] {
        let (mut sim, _) = pulled_tube_of(around, rings, Some(end), 80);
        assert_eq!(sim.piece_count(), 2, "{around} x {rings}, notch to {end}");
    }
}

/// The largest stretch (current over rest length) of an edge of `triangles`.
fn most_stretched(sim: &Simulation, triangles: impl Iterator<Item = incise::TriangleId>) -> f64 {
    let (mesh, x) = (sim.mesh(), sim.positions());
    let mut most: f64 = 0.0;
    for t in triangles {
        let v = mesh.triangle(t).unwrap().vertices;
        for i in 0..3 {
            let (a, b) = (v[i].index(), v[(i + 1) % 3].index());
            let rest = (mesh.positions()[a] - mesh.positions()[b]).norm();
            most = most.max((x[a] - x[b]).norm() / rest);
        }
    }
    most
}

#[test]
fn a_sphere_pulled_by_its_poles_tears_in_two_each_tear_placing_its_vertices_on_their_own_side() {
    // Tears on a closed surface split the edges of earlier, opened cracks; each side's
    // new vertex must start in its own side's deformation. Placed on the other side, it
    // left elements stretched up to six times as much as any had been.
    for level in [2, 3] {
        let (material, config) = pulled(Some(STRENGTH));
        let sphere = Mesh::icosphere(0.5, level).unwrap();
        let mut sim = Simulation::new(sphere, material, config).unwrap();
        let caps: Vec<VertexId> = (0..sim.mesh().vertex_count())
            .filter(|&v| sim.positions()[v].z.abs() > 0.45)
            .map(|v| VertexId(v as u32))
            .collect();
        sim.set_pinned(&caps, true).unwrap();
        let mut tears = 0;
        for _ in 0..200 {
            // Every pinned vertex moves with its cap (a tear through a cap pins the
            // vertices it makes between pinned ones).
            for v in (0..sim.mesh().vertex_count()).map(|v| VertexId(v as u32)) {
                if sim.is_pinned(v) {
                    let up = sim.mesh().positions()[v.index()].z.signum();
                    let x = sim.positions()[v.index()];
                    sim.move_pinned(v, x + Vector3::z() * up * 0.1 * DT)
                        .unwrap();
                }
            }
            let all = (0..sim.mesh().triangle_count()).map(|t| incise::TriangleId(t as u32));
            let before = most_stretched(&sim, all);
            sim.step(DT).unwrap();
            assert!(sim.energy().total().is_finite());
            if let Some(delta) = sim.take_tear_delta() {
                tears += 1;
                let torn = most_stretched(&sim, delta.changed_triangles.iter().copied());
                assert!(
                    torn <= 2.0 * before,
                    "level {level}: a tear's elements stretched {torn}, the most before {before}"
                );
            }
        }
        assert!(tears > 0);
        assert_eq!(sim.piece_count(), 2, "level {level}");
    }
}
