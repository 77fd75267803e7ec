//! The calls of the `mesh_edits` fuzz target, read from its bytes, and the checks made
//! after each; shared with tests/robustness.rs, which replays every finding kept in
//! fuzz/regressions/mesh_edits through the same code.

use incise::cut::CutOptions;
use incise::refine::RefineOptions;
use incise::{CutPath, EdgeId, Mesh, TriangleId, VertexId};
use nalgebra::{Point2, Point3};

// It reads no 3D vectors.
#[allow(dead_code)]
#[path = "reader.rs"]
mod reader;
use reader::Reader;

/// What a call promises when it succeeds.
enum Promise {
    /// A conformal mesh with every triangle counter-clockwise, the rest area kept.
    Conformal,
    /// Nothing checked beyond the absence of a panic (a partial edit the caller
    /// completes, like an isolated vertex for a later replacement).
    Partial,
}

/// One call; `None` when the input ran out.
fn call(mesh: &mut Mesh, r: &mut Reader<'_>) -> Option<(Result<(), incise::Error>, Promise)> {
    let op = r.byte()? % 6;
    let (nv, nt, ne) = (
        mesh.vertex_count(),
        mesh.triangle_count(),
        mesh.edge_count(),
    );
    Some(match op {
        0 => {
            let e = EdgeId(r.id(ne)?);
            let s = r.num()?;
            (
                mesh.insert_vertex_on_edge(e, s).map(|_| ()),
                Promise::Conformal,
            )
        }
        1 => {
            // Split a vertex, moving the star triangles the bits of a byte pick (or,
            // sometimes, triangles named by id, in or out of the star).
            let v = VertexId(r.id(nv)?);
            let pick = r.byte()?;
            let moved: Vec<TriangleId> = if pick == 0 {
                let k = r.byte()? as usize % 4;
                (0..k)
                    .map(|_| r.id(nt).map(TriangleId))
                    .collect::<Option<_>>()?
            } else {
                mesh.triangles_around(v)
                    .iter()
                    .enumerate()
                    .filter(|(i, _)| pick & (1 << (i % 8)) != 0)
                    .map(|(_, &t)| t)
                    .collect()
            };
            (mesh.split_vertex(v, &moved).map(|_| ()), Promise::Conformal)
        }
        2 => {
            let v = VertexId(r.id(nv)?);
            let to = r.point()?;
            (mesh.move_vertex_within_star(v, to), Promise::Conformal)
        }
        3 => {
            let k = 1 + r.byte()? as usize % 6;
            let seeds: Vec<TriangleId> = (0..k)
                .map(|_| r.id(nt).map(TriangleId))
                .collect::<Option<_>>()?;
            let flags = r.byte()?;
            let options = RefineOptions {
                max_aspect_ratio: 1.0 + r.num()? * 2.0,
                min_area_ratio: r.num()? * 0.1,
                delaunay_flips: flags & 1 != 0,
                split_crack_edges: flags & 2 != 0,
                ..RefineOptions::default()
            };
            (
                mesh.refine(&seeds, &options).map(|_| ()),
                Promise::Conformal,
            )
        }
        4 => {
            let k = 2 + r.byte()? as usize % 3;
            let points: Vec<Point2<f64>> = (0..k).map(|_| r.point()).collect::<Option<_>>()?;
            let snap = r.byte()?;
            let options = CutOptions {
                snap_fraction: [0.0, 0.3, 0.45][snap as usize % 3],
                ..CutOptions::default()
            };
            match CutPath::polyline(&points) {
                Ok(path) => (mesh.cut(&path, &options).map(|_| ()), Promise::Conformal),
                Err(_) => (Ok(()), Promise::Conformal),
            }
        }
        _ => {
            // A new vertex and a triangle replaced by the fan of three children around it,
            // or by children the input names outright.
            let t = TriangleId(r.id(nt)?);
            let (u, w) = (r.num()?, r.num()?);
            let named = r.byte()? % 4 == 0;
            let Some(tri) = mesh.triangle(t).copied() else {
                return Some((
                    mesh.replace_triangles(&[(t, vec![])]).map(|_| ()),
                    Promise::Partial,
                ));
            };
            let c = mesh.corners(t)?;
            let at = Point3::from(c[0].coords * (1.0 - u - w) + c[1].coords * u + c[2].coords * w);
            let before = mesh.clone();
            let v = match mesh.add_vertex(at) {
                Ok(v) => v,
                Err(e) => return Some((Err(e), Promise::Conformal)),
            };
            let [a, b, d] = tri.vertices;
            let children = if named {
                let k = 1 + r.byte()? as usize % 3;
                (0..k)
                    .map(|_| {
                        Some([
                            VertexId(r.id(nv + 1)?),
                            VertexId(r.id(nv + 1)?),
                            VertexId(r.id(nv + 1)?),
                        ])
                    })
                    .collect::<Option<Vec<_>>>()?
            } else {
                vec![[a, b, v], [b, d, v], [d, a, v]]
            };
            match mesh.replace_triangles(&[(t, children)]) {
                // The fan around a point inside the triangle is conformal; named
                // children may leave hanging nodes, which the caller would mend.
                Ok(_) if named => (Ok(()), Promise::Partial),
                Ok(_) => (Ok(()), Promise::Conformal),
                Err(e) => {
                    // The vertex was the target's own addition: take it back, so the
                    // refused replacement is judged on the mesh as it was.
                    *mesh = before;
                    (Err(e), Promise::Conformal)
                }
            }
        }
    })
}

/// Make up to 12 calls on a 6 x 6 sheet, checking each: a refused call leaves the mesh
/// exactly as it was, an accepted one keeps what it promises; the piece count is always a
/// fresh search's. Panics on a violation.
pub fn run(data: &[u8]) {
    let mut r = Reader::new(data);
    let mut mesh = Mesh::grid(6, 6, 1.0, 1.0).expect("a valid grid");
    let area = mesh.rest_area();
    // Once a partial edit succeeded, later calls are only checked for panics and for
    // leaving the mesh as it was when refused.
    let mut complete = true;
    for _ in 0..12 {
        let before = mesh.clone();
        let Some((result, promise)) = call(&mut mesh, &mut r) else {
            break;
        };
        match (result, promise) {
            (Ok(()), Promise::Conformal) if complete => {
                assert!(mesh.is_conformal(), "{:?}", mesh.check_conformity());
                for t in 0..mesh.triangle_count() {
                    let c = mesh
                        .corners(TriangleId(t as u32))
                        .expect("an id in range")
                        .map(|p| p.xy());
                    assert!(incise::geometry::orient2d(&c[0], &c[1], &c[2]) > 0.0);
                }
                assert!((mesh.rest_area() - area).abs() <= 1e-9 * area);
            }
            (Ok(()), Promise::Partial) => complete = false,
            (Ok(()), Promise::Conformal) => {}
            (Err(_), _) => assert!(mesh == before, "a refused call changed the mesh"),
        }
        // The count the cuts keep (by Euler's formula on this grid, or by labels) is a
        // fresh component search's, whatever edits came before.
        assert_eq!(mesh.piece_count(), mesh.components().count);
    }
}
