//! Snapshots: save, load and step reproduces the same steps bit for bit; loading
//! validates.

use incise::sim::Snapshot;
use incise::{
    CutPath, Material, Mesh, SimConfig, Simulation, SolverKind, SolverSettings, VertexId,
};
use nalgebra::{Point2, Vector3};

fn running(kind: SolverKind) -> Simulation {
    let mesh = Mesh::grid(14, 14, 1.0, 1.0).unwrap();
    let config = SimConfig {
        solver: SolverSettings {
            kind,
            ..SolverSettings::default()
        },
        ..SimConfig::default()
    };
    let mut sim = Simulation::new(mesh, Material::default(), config).unwrap();
    let top: Vec<VertexId> = (0..14).map(|i| VertexId(13 * 14 + i)).collect();
    sim.set_pinned(&top, true).unwrap();
    sim.set_force(VertexId(3), Vector3::new(0.01, 0.0, 0.0))
        .unwrap();
    for _ in 0..10 {
        sim.step(1.0 / 60.0).unwrap();
    }
    let path = CutPath::cubic(
        Point2::new(-0.1, 0.4),
        Point2::new(0.3, 0.7),
        Point2::new(0.6, 0.3),
        Point2::new(0.8, 0.5),
    )
    .unwrap();
    sim.cut(&path).unwrap();
    for _ in 0..5 {
        sim.step(1.0 / 60.0).unwrap();
    }
    sim
}

#[test]
fn save_load_and_step_reproduces_the_run_bit_for_bit() {
    for kind in [SolverKind::Direct, SolverKind::Pcg] {
        let mut original = running(kind);
        let json = serde_json::to_string(&original.snapshot()).unwrap();
        let loaded: Snapshot = serde_json::from_str(&json).unwrap();
        let mut copy = Simulation::from_snapshot(loaded).unwrap();
        let (a, b) = (
            incise::mesh::MeshData::from(copy.mesh()),
            incise::mesh::MeshData::from(original.mesh()),
        );
        assert!(a.positions == b.positions, "positions");
        assert!(a.corner_uvs == b.corner_uvs, "corner_uvs");
        assert!(a.triangles == b.triangles, "triangles");
        assert!(a.edges == b.edges, "edges");
        assert!(a.stars == b.stars, "stars");
        assert!(a.seams == b.seams, "seams");
        assert!(a.origin_areas == b.origin_areas, "origin areas");
        assert!(copy.mesh() == original.mesh(), "mesh");
        assert!(copy.snapshot() == original.snapshot(), "snapshot");
        for step in 0..30 {
            let (a, b) = (
                original.step(1.0 / 60.0).unwrap(),
                copy.step(1.0 / 60.0).unwrap(),
            );
            assert_eq!(
                a.solve.iterations, b.solve.iterations,
                "{kind:?} step {step}"
            );
            assert_eq!(
                original.positions(),
                copy.positions(),
                "{kind:?} step {step}"
            );
            assert_eq!(
                original.velocities(),
                copy.velocities(),
                "{kind:?} step {step}"
            );
        }
        // Cutting the copy and the original alike keeps them equal too.
        let punch = CutPath::circle(Point2::new(0.5, 0.75), 0.1).unwrap();
        original.cut(&punch).unwrap();
        copy.cut(&punch).unwrap();
        assert!(
            copy.mesh() == original.mesh(),
            "{kind:?}: meshes after the cut"
        );
        assert!(
            copy.positions() == original.positions(),
            "{kind:?}: positions after the cut"
        );
        for _ in 0..5 {
            original.step(1.0 / 60.0).unwrap();
            copy.step(1.0 / 60.0).unwrap();
        }
        assert_eq!(original.positions(), copy.positions());
    }
}

#[test]
fn a_bad_snapshot_is_refused_naming_the_field() {
    let sim = running(SolverKind::Direct);
    let good = sim.snapshot();
    type Spoil = fn(&mut Snapshot);
    let cases: [(&str, Spoil); 5] = [
        ("positions", |s| {
            s.positions.pop();
        }),
        ("velocities[2]", |s| s.velocities[2][1] = f64::NAN),
        ("pinned", |s| {
            s.pinned.push(true);
        }),
        ("mass[0]", |s| s.mass[0] = -1.0),
        ("format", |s| s.format = 99),
    ];
    for (field, spoil) in cases {
        let mut s = good.clone();
        spoil(&mut s);
        let err = Simulation::from_snapshot(s).unwrap_err();
        assert!(err.to_string().contains(field), "{field}: {err}");
    }
    // A mesh whose tables disagree is refused while parsing.
    let mut json: serde_json::Value = serde_json::to_value(&good).unwrap();
    json["mesh"]["seams"][0] = serde_json::json!(1);
    let err = serde_json::from_value::<Snapshot>(json).unwrap_err();
    assert!(err.to_string().contains("seams"), "{err}");
    let mut json: serde_json::Value = serde_json::to_value(&good).unwrap();
    json["mesh"]["triangles"][0][0][0] = serde_json::json!(100000);
    let err = serde_json::from_value::<Snapshot>(json).unwrap_err();
    assert!(err.to_string().contains("triangles[0]"), "{err}");
}

/// The first step after each cut analyses the new pattern beside its element pass on a
/// second thread, or on the caller's thread with `background_analysis` off: the runs are
/// the same bit for bit, through cuts and a change of pins. (A sheet large enough for
/// the helper: 45 x 45, 121,554 stored entries.)
#[test]
fn the_background_analysis_changes_no_bit() {
    let run = |background: bool| {
        let n = 45;
        let mesh = Mesh::grid(n, n, 1.0, 1.0).unwrap();
        let mut config = SimConfig::default();
        config.solver.background_analysis = background;
        let mut sim = Simulation::new(mesh, Material::default(), config).unwrap();
        let top: Vec<VertexId> = (0..n).map(|i| VertexId((n * (n - 1) + i) as u32)).collect();
        sim.set_pinned(&top, true).unwrap();
        let cuts = [
            CutPath::circle(Point2::new(0.4, 0.4), 0.2).unwrap(),
            CutPath::polyline(&[Point2::new(-0.1, 0.7), Point2::new(0.6, 0.75)]).unwrap(),
        ];
        for cut in &cuts {
            for _ in 0..3 {
                sim.step(1.0 / 60.0).unwrap();
            }
            sim.cut(cut).unwrap();
        }
        sim.set_pinned(&[VertexId(0)], true).unwrap();
        for _ in 0..3 {
            sim.step(1.0 / 60.0).unwrap();
        }
        let mut snapshot = sim.snapshot();
        snapshot.config.solver.background_analysis = true;
        // Debug's digits round-trip and keep a zero's sign: equal text, equal bits.
        format!("{snapshot:?}")
    };
    assert_eq!(run(true), run(false));
}

/// A simulation prepared for cutting saves the room it has left, and loads prepared with
/// it: the copy's snapshot says the same, a cut uses the room alike in both, and a
/// snapshot without the field (written before it was) loads unprepared.
#[test]
fn a_prepared_simulation_loads_prepared_with_the_room_it_had_left() {
    let mut original = running(SolverKind::Direct);
    assert_eq!(original.snapshot().cutting_room, None, "never prepared");
    original.prepare_for_cutting(1_000, 2_000).unwrap();
    let (vertices, triangles) = (
        original.mesh().vertex_count(),
        original.mesh().triangle_count(),
    );
    let slit = CutPath::polyline(&[Point2::new(0.2, 0.15), Point2::new(0.7, 0.2)]).unwrap();
    original.cut(&slit).unwrap();
    let added = (
        original.mesh().vertex_count() - vertices,
        original.mesh().triangle_count() - triangles,
    );
    assert!(added.0 > 0 && added.1 > 0, "the slit cut the sheet");
    let saved = original.snapshot();
    let room = saved.cutting_room.expect("prepared");
    assert_eq!(
        (room.vertices, room.triangles),
        (1_000 - added.0, 2_000 - added.1)
    );

    let json = serde_json::to_string(&saved).unwrap();
    let mut copy = Simulation::from_snapshot(serde_json::from_str(&json).unwrap()).unwrap();
    assert!(copy.snapshot() == saved, "the copy has the same room");
    let second = CutPath::polyline(&[Point2::new(0.2, 0.85), Point2::new(0.7, 0.8)]).unwrap();
    original.cut(&second).unwrap();
    copy.cut(&second).unwrap();
    assert!(
        copy.snapshot() == original.snapshot(),
        "a cut uses the room alike"
    );

    let mut older: serde_json::Value = serde_json::from_str(&json).unwrap();
    older.as_object_mut().unwrap().remove("cutting_room");
    let older: Snapshot = serde_json::from_value(older).unwrap();
    assert_eq!(older.cutting_room, None);
    let loaded = Simulation::from_snapshot(older).unwrap();
    assert_eq!(loaded.snapshot().cutting_room, None, "loads unprepared");
}

/// Room that cannot be had is refused naming the field, not a panic or an abort.
#[test]
fn room_that_cannot_be_had_is_refused_naming_the_field() {
    let mut s = running(SolverKind::Direct).snapshot();
    s.cutting_room = Some(incise::CuttingRoom {
        vertices: usize::MAX,
        triangles: 0,
    });
    let err = Simulation::from_snapshot(s).unwrap_err();
    assert!(err.to_string().contains("cutting_room"), "{err}");
}
