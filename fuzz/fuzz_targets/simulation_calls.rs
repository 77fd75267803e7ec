//! The calls of the `simulation` fuzz target, read from its bytes, and the checks made
//! after each; shared with tests/robustness.rs, which replays every finding kept in
//! fuzz/regressions/simulation through the same code.

use incise::solve::SolverKind;
use incise::{CutPath, Material, Mesh, SimConfig, Simulation, VertexId};
use nalgebra::{Matrix4, Point3};

// It reads no ids: vertex ids here come from one byte each (`vertex`).
#[allow(dead_code)]
#[path = "reader.rs"]
mod reader;
use reader::Reader;

/// A vertex id, mostly in range of a small sheet, sometimes far out of it.
fn vertex(r: &mut Reader<'_>) -> Option<VertexId> {
    let b = r.byte()?;
    Some(VertexId(if b == 255 { u32::MAX } else { b as u32 }))
}

/// Orthographic camera looking down -z at [0, 1]², 800 x 800 pixels.
#[rustfmt::skip]
fn top_camera() -> Matrix4<f64> {
    Matrix4::new(
        2.0, 0.0, 0.0, -1.0,
        0.0, 2.0, 0.0, -1.0,
        0.0, 0.0, -1.0, 0.0,
        0.0, 0.0, 0.0, 1.0,
    )
}

/// One call; `None` when the input ran out.
fn call(sim: &mut Simulation, r: &mut Reader<'_>) -> Option<Result<(), incise::Error>> {
    let op = r.byte()? % 10;
    Some(match op {
        0 => {
            let dt = r.num()?;
            sim.step(dt / 20.0).map(|_| ())
        }
        1 => {
            let k = 2 + r.byte()? as usize % 4;
            let points: Option<Vec<_>> = (0..k).map(|_| r.point()).collect();
            match CutPath::polyline(&points?) {
                Ok(path) => sim.cut(&path).map(|_| ()),
                Err(_) => return Some(Ok(())),
            }
        }
        2 => {
            let (a, b, c, d) = (r.point()?, r.point()?, r.point()?, r.point()?);
            match CutPath::cubic(a, b, c, d) {
                Ok(path) => sim.cut(&path).map(|_| ()),
                Err(_) => return Some(Ok(())),
            }
        }
        3 => {
            // The top camera, with entries the input names replaced.
            let mut m = top_camera();
            let changes = r.byte()? % 4;
            for _ in 0..changes {
                let i = r.byte()? as usize % 16;
                m[i] = r.num()?;
            }
            let viewport = if r.byte()? % 4 == 0 {
                [r.num()? * 800.0, r.num()? * 800.0]
            } else {
                [800.0, 800.0]
            };
            let k = 1 + r.byte()? as usize % 5;
            let clicks: Option<Vec<[f64; 2]>> = (0..k)
                .map(|_| Some([r.num()? * 800.0, r.num()? * 800.0]))
                .collect();
            sim.cut_screen(&m, viewport, &clicks?).map(|_| ())
        }
        4 => {
            let v = vertex(r)?;
            if r.byte()? % 2 == 0 {
                sim.pin(v)
            } else {
                sim.unpin(v)
            }
        }
        5 => {
            let v = vertex(r)?;
            let f = r.vector()?;
            sim.set_force(v, f * 10.0)
        }
        6 => {
            let v = vertex(r)?;
            let p = r.vector()?;
            sim.move_pinned(v, Point3::from(p))
        }
        7 => {
            let k = r.byte()? as usize % 8;
            let vertices: Option<Vec<VertexId>> = (0..k).map(|_| vertex(r)).collect();
            let pinned = r.byte()? % 2 == 0;
            sim.set_pinned(&vertices?, pinned)
        }
        8 => {
            let (v, t) = (r.byte()? as usize * 4, r.byte()? as usize * 8);
            sim.prepare_for_cutting(v, t)
        }
        _ => {
            let snapshot = sim.snapshot();
            let loaded = Simulation::from_snapshot(snapshot.clone())
                .expect("a simulation's own snapshot loads");
            assert!(loaded.snapshot() == snapshot, "a loaded snapshot differs");
            sim.clear_forces();
            Ok(())
        }
    })
}

/// Set a simulation up from the first byte and make up to 16 calls from the rest,
/// checking each: a refused call leaves the snapshot unchanged, an accepted one a
/// conformal mesh and finite positions and velocities. Panics on a violation.
pub fn run(data: &[u8]) {
    let mut r = Reader::new(data);
    let Some(setup) = r.byte() else { return };
    let kind = match setup % 4 {
        0 | 1 => SolverKind::Direct,
        2 => SolverKind::Pcg,
        _ => SolverKind::GaussSeidelPcg,
    };
    let material = if setup & 4 == 0 {
        Material::default()
    } else {
        Material::paper()
    };
    let mut config = SimConfig::default();
    config.solver.kind = kind;
    config.solver.max_iterations = 300;
    if setup & 8 != 0 {
        config.ground = Some(-0.2);
    }
    // The first step after a cut analyses beside its element pass, or not.
    config.solver.background_analysis = setup & 16 == 0;
    let mesh = Mesh::grid(8, 8, 1.0, 1.0).expect("a valid grid");
    let mut sim = Simulation::new(mesh, material, config).expect("a valid simulation");
    for _ in 0..16 {
        let before = sim.snapshot();
        let Some(result) = call(&mut sim, &mut r) else {
            break;
        };
        match result {
            Ok(()) => {
                assert!(sim.mesh().is_conformal());
                assert!(
                    sim.positions()
                        .iter()
                        .all(|p| p.iter().all(|x| x.is_finite()))
                );
                assert!(
                    sim.velocities()
                        .iter()
                        .all(|v| v.iter().all(|x| x.is_finite()))
                );
            }
            Err(_) => assert!(sim.snapshot() == before, "a refused call changed the state"),
        }
    }
}
