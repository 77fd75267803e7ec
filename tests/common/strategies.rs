//! Proptest strategies for meshes, built only through the public API.

use incise::{EdgeId, Mesh, TriangleId, VertexId};
use proptest::prelude::*;

/// A grid of random resolution (2..=max_n vertices a side) and extent.
pub fn grid(max_n: usize) -> impl Strategy<Value = Mesh> {
    (2..=max_n, 2..=max_n, 0.05f64..20.0, 0.05f64..20.0)
        .prop_map(|(nx, ny, w, h)| Mesh::grid(nx, ny, w, h).expect("valid grid parameters"))
}

/// A disc of random radius and 1..=max_rings rings.
pub fn disc(max_rings: usize) -> impl Strategy<Value = Mesh> {
    (0.05f64..20.0, 1..=max_rings)
        .prop_map(|(r, k)| Mesh::disc(r, k).expect("valid disc parameters"))
}

/// A grid or a disc.
pub fn sheet() -> impl Strategy<Value = Mesh> {
    prop_oneof![grid(12), disc(6)]
}

/// A sheet after random public edits: vertices inserted on edges and vertices split
/// (cracks opened), as the cutter and the refinement will do.
pub fn edited_sheet() -> impl Strategy<Value = Mesh> {
    (
        sheet(),
        prop::collection::vec(
            (any::<u32>(), 0.02f64..0.98, any::<bool>(), any::<u32>()),
            0..16,
        ),
    )
        .prop_map(|(mut mesh, edits)| {
            for (pick, s, split, subset) in edits {
                if split {
                    let v = VertexId(pick % mesh.vertex_count() as u32);
                    let star = mesh.triangles_around(v).to_vec();
                    let moved: Vec<TriangleId> = star
                        .iter()
                        .enumerate()
                        .filter(|(i, _)| (subset >> (i % 32)) & 1 == 1)
                        .map(|(_, t)| *t)
                        .take(star.len().saturating_sub(1))
                        .collect();
                    if !moved.is_empty() {
                        mesh.split_vertex(v, &moved)
                            .expect("a proper subset of a star splits");
                    }
                } else {
                    let e = EdgeId(pick % mesh.edge_count() as u32);
                    mesh.insert_vertex_on_edge(e, s)
                        .expect("an edge splits inside (0, 1)");
                }
            }
            mesh
        })
}

use incise::curve::CutPath;
use nalgebra::Point2;

/// A point in the box [-0.2, 1.2]² scaled by `size` (so some paths leave the sheet).
fn point_in(size: (f64, f64)) -> impl Strategy<Value = Point2<f64>> {
    (-0.2f64..1.2, -0.2f64..1.2).prop_map(move |(x, y)| Point2::new(x * size.0, y * size.1))
}

/// A freehand stroke: a polyline of 8 to 80 points, each a short step from the last in
/// a heading that turns a little at a time (a drawn curve, not a zigzag), so long paths
/// cross the sheet's triangles many segments at a time.
fn freehand_over(size: (f64, f64)) -> impl Strategy<Value = CutPath> {
    let scale = size.0.min(size.1);
    (
        point_in(size),
        0.0f64..std::f64::consts::TAU,
        0.01f64..0.08,
        prop::collection::vec(-0.7f64..0.7, 7..80),
    )
        .prop_filter_map("freehand", move |(start, heading, step, turns)| {
            let mut points = vec![start];
            let mut angle = heading;
            for turn in turns {
                angle += turn;
                let last = points[points.len() - 1];
                points.push(last + nalgebra::Vector2::new(angle.cos(), angle.sin()) * step * scale);
            }
            CutPath::polyline(&points).ok()
        })
}

/// A random cut path over a sheet of the given size: a cubic, a circle, an ellipse, an
/// open or closed polyline, or a freehand stroke of many points.
pub fn path_over(size: (f64, f64)) -> impl Strategy<Value = CutPath> {
    let scale = size.0.min(size.1);
    prop_oneof![
        (
            point_in(size),
            point_in(size),
            point_in(size),
            point_in(size)
        )
            .prop_filter_map("distinct", |(a, b, c, d)| CutPath::cubic(a, b, c, d).ok()),
        (point_in(size), 0.02f64..0.6).prop_filter_map("circle", move |(c, r)| CutPath::circle(
            c,
            r * scale
        )
        .ok()),
        (point_in(size), 0.02f64..0.5, 0.02f64..0.5, 0.0f64..3.2).prop_filter_map(
            "ellipse",
            move |(c, a, b, t)| CutPath::ellipse(c, [a * scale, b * scale], t).ok()
        ),
        (prop::collection::vec(point_in(size), 2..7), any::<bool>()).prop_filter_map(
            "polyline",
            |(mut pts, close)| {
                if close && pts.len() > 2 {
                    let first = pts[0];
                    pts.push(first);
                }
                CutPath::polyline(&pts).ok()
            }
        ),
        freehand_over(size),
    ]
}

/// A grid sheet and a sequence of 1 to `max_cuts` random paths over it.
pub fn sheet_and_cuts(max_cuts: usize) -> impl Strategy<Value = (Mesh, Vec<CutPath>)> {
    (3usize..22, 3usize..22, 0.2f64..5.0, 0.2f64..5.0).prop_flat_map(move |(nx, ny, w, h)| {
        let mesh = Mesh::grid(nx, ny, w, h).expect("valid grid");
        (
            Just(mesh),
            prop::collection::vec(path_over((w, h)), 1..=max_cuts),
        )
    })
}
