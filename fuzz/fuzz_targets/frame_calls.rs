//! The calls of the `frames` fuzz target, read from its bytes, and the checks made after
//! each: what a game loop does frame by frame while a blade moves and the cloth tears.
//! Progressive cuts (begun, extended to a parameter or along more path, ended, with
//! handles stale or unknown), cuts dragged by a ray, cuts along the surface between
//! surface points, blades, pins moved and forces set (a material that tears when the
//! setup asks), cut options changed, steps; on a flat sheet or a tube. Shared with
//! tests/api_call_sequences.rs.

use incise::curve::{Blade, PathParam};
use incise::cut::CutOptions;
use incise::{
    CutHandle, CutPath, CutSpace, Material, Mesh, SimConfig, Simulation, SurfacePoint, TriangleId,
    VertexId,
};
use nalgebra::{Point3, Vector3};

#[allow(dead_code)]
#[path = "reader.rs"]
mod reader;
use reader::Reader;

/// A polyline of two to four points.
fn polyline(r: &mut Reader<'_>) -> Option<Option<CutPath>> {
    let k = 2 + r.byte()? as usize % 3;
    let points: Option<Vec<_>> = (0..k).map(|_| r.point()).collect();
    Some(CutPath::polyline(&points?).ok())
}

/// A handle: one of the cuts in progress, or one begun before (perhaps ended since);
/// `Some(None)` when no cut was ever begun.
fn handle(sim: &Simulation, begun: &[CutHandle], r: &mut Reader<'_>) -> Option<Option<CutHandle>> {
    let live = sim.cuts_in_progress();
    let b = r.byte()? as usize;
    Some(if b % 4 != 0 && !live.is_empty() {
        Some(live[b / 4 % live.len()])
    } else {
        begun.get(b / 4 % begun.len().max(1)).copied()
    })
}

/// A surface point: a vertex, a point on an edge of a triangle, or inside one.
fn surface_point(sim: &Simulation, r: &mut Reader<'_>) -> Option<SurfacePoint> {
    let mesh = sim.mesh();
    let t = TriangleId(r.id(mesh.triangle_count())?);
    let corners = mesh.triangle(t).map(|tri| tri.vertices);
    Some(match (r.byte()? % 3, corners) {
        (0, Some(c)) => SurfacePoint::Vertex(c[r.byte()? as usize % 3]),
        (1, Some(c)) => {
            let i = r.byte()? as usize % 3;
            SurfacePoint::Edge {
                from: c[i],
                to: c[(i + 1) % 3],
                t: r.num()?,
            }
        }
        _ => {
            let (a, b) = (r.num()?.abs(), r.num()?.abs());
            SurfacePoint::Face {
                triangle: t,
                bary: [a, b, 1.0 - a - b],
            }
        }
    })
}

/// One call; `None` when the input ran out.
fn call(
    sim: &mut Simulation,
    begun: &mut Vec<CutHandle>,
    r: &mut Reader<'_>,
) -> Option<Result<(), incise::Error>> {
    let op = r.byte()? % 12;
    Some(match op {
        0 => sim.step(r.num()?.abs() / 20.0).map(|_| ()),
        1 => {
            let Some(path) = polyline(r)? else {
                return Some(Ok(()));
            };
            let space = if r.byte()? % 8 == 0 {
                CutSpace::Uv
            } else {
                CutSpace::Material
            };
            sim.begin_cut(space, path).map(|h| begun.push(h))
        }
        2 => {
            let Some(h) = handle(sim, begun, r)? else {
                return Some(Ok(()));
            };
            let segments = sim.cut_path(h).map_or(1, |p| p.segments().len());
            let to = PathParam {
                segment: r.byte()? as usize % (segments + 1),
                t: r.num()?,
            };
            sim.extend_cut(h, to).map(|_| ())
        }
        3 => {
            let Some(h) = handle(sim, begun, r)? else {
                return Some(Ok(()));
            };
            // More path from the end of the cut's own (so it joins), or from anywhere.
            let start = match (r.byte()? % 2, sim.cut_path(h)) {
                (0, Some(path)) => path.end(),
                _ => r.point()?,
            };
            let Ok(more) = CutPath::polyline(&[start, r.point()?]) else {
                return Some(Ok(()));
            };
            sim.extend_cut_along(h, &more).map(|_| ())
        }
        4 => {
            let Some(h) = handle(sim, begun, r)? else {
                return Some(Ok(()));
            };
            sim.end_cut(h).map(|_| ())
        }
        5 => {
            // A ray down onto the sheet (or the tube) from above the point.
            let (p, tilt) = (r.point()?, r.vector()?);
            let origin = Point3::new(p.x, p.y, 2.0);
            let direction = Vector3::new(0.0, 0.0, -1.0) + 0.2 * tilt;
            match sim.cuts_in_progress().last().copied() {
                Some(h) if r.byte()? % 2 == 0 => sim.ray_cut_to(h, &origin, &direction),
                _ => sim.begin_ray_cut(&origin, &direction).map(|h| {
                    begun.push(h);
                    Default::default()
                }),
            }
            .map(|_| ())
        }
        6 => {
            let k = 2 + r.byte()? as usize % 3;
            let points: Option<Vec<SurfacePoint>> = (0..k).map(|_| surface_point(sim, r)).collect();
            sim.cut_surface(&[points?]).map(|_| ())
        }
        7 => {
            let (p, n) = (r.vector()?, r.vector()?);
            let blade = if r.byte()? % 2 == 0 {
                Blade::plane(Point3::from(p), n)
            } else {
                Blade::disc(Point3::from(p), n, r.num()?)
            };
            match blade {
                Ok(blade) => sim.cut_blade(&blade).map(|_| ()),
                Err(_) => return Some(Ok(())),
            }
        }
        8 => {
            let v = VertexId(r.id(sim.mesh().vertex_count())?);
            sim.move_pinned(v, Point3::from(r.vector()? * 2.0))
        }
        9 => {
            let v = VertexId(r.id(sim.mesh().vertex_count())?);
            sim.set_force(v, r.vector()? * 50.0)
        }
        10 => {
            let options = CutOptions {
                snap_fraction: r.num()?,
                refine: if r.byte()? % 2 == 0 {
                    None
                } else {
                    CutOptions::default().refine
                },
                ..CutOptions::default()
            };
            sim.set_cut_options(options)
        }
        _ => {
            let v = VertexId(r.id(sim.mesh().vertex_count())?);
            if r.byte()? % 2 == 0 {
                sim.pin(v)
            } else {
                sim.unpin(v)
            }
        }
    })
}

/// Set a simulation up from the first byte (a sheet or a tube, a material that tears or
/// not, its top pinned) and make up to 24 calls from the rest, checking each: a refused
/// call leaves the state unchanged (its snapshot and the cuts in progress), an accepted
/// one a conformal mesh, finite positions and velocities, and pieces that agree with
/// the mesh's components. Panics on a violation.
pub fn run(data: &[u8]) {
    let mut r = Reader::new(data);
    let Some(setup) = r.byte() else { return };
    let mesh = if setup % 4 == 3 {
        Mesh::tube(0.2, 1.0, 12, 8).expect("a valid tube")
    } else {
        Mesh::grid(8, 8, 1.0, 1.0).expect("a valid grid")
    };
    let material = Material {
        strength: (setup & 4 != 0).then_some(2.0e3),
        ..Material::default()
    };
    let mut sim =
        Simulation::new(mesh, material, SimConfig::default()).expect("a valid simulation");
    // The top row (a tube's far ring) pinned, so pulls stretch the cloth.
    let top: Vec<VertexId> = (0..sim.mesh().vertex_count() as u32)
        .map(VertexId)
        .filter(|&v| {
            let p = sim.mesh().position(v).expect("in range");
            p.y >= 1.0 - 1e-9 || p.z >= 1.0 - 1e-9
        })
        .collect();
    sim.set_pinned(&top, true).expect("valid pins");
    let mut begun = Vec::new();
    for _ in 0..24 {
        let (before, in_progress) = (sim.snapshot(), sim.cuts_in_progress());
        let Some(result) = call(&mut sim, &mut begun, &mut r) else {
            break;
        };
        match result {
            Ok(()) => {
                assert!(sim.mesh().is_conformal(), "a non-conformal mesh");
                let finite = |v: &[[f64; 3]]| v.iter().all(|p| p.iter().all(|x| x.is_finite()));
                let snapshot = sim.snapshot();
                assert!(finite(&snapshot.positions), "a position not finite");
                assert!(finite(&snapshot.velocities), "a velocity not finite");
                let components = sim.mesh().components().count;
                assert_eq!(sim.piece_count(), components, "pieces against components");
            }
            Err(e) => {
                assert!(
                    sim.snapshot() == before,
                    "a refused call changed the state: {e}"
                );
                assert_eq!(
                    sim.cuts_in_progress(),
                    in_progress,
                    "a refused call changed the cuts in progress: {e}"
                );
            }
        }
    }
}
