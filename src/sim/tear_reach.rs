//! How far a tear may run inside the sheet: a straight walk in rest (x, y) from a point of
//! a triangle, triangle by triangle across shared edges, until it meets the sheet's
//! boundary (its outline or a crack's side) or has run its length. A material-space cut
//! cuts every layer at a rest place, and the two sides of a crack share their rest
//! places: a tear running past a crack's side would cut the piece across it too.

use nalgebra::{Point2, Vector2};

use crate::mesh::{Mesh, TriangleId, VertexId};

/// At most this many triangles a walk crosses per triangle of the mesh it could cross (a
/// walk past a vertex exactly may step round it; the bound ends any such loop).
const STEPS_PER_TRIANGLE: usize = 4;

/// The distance from `start` (in triangle `t`, rest x, y) along unit direction `dir` to
/// where the straight line leaves the sheet, or `reach` if it does not within that.
pub(super) fn reach_inside(
    mesh: &Mesh,
    t: TriangleId,
    start: Point2<f64>,
    dir: Vector2<f64>,
    reach: f64,
) -> f64 {
    let mut current = t;
    let limit = STEPS_PER_TRIANGLE * mesh.triangle_count().max(1);
    for _ in 0..limit {
        let tri = mesh.tri(current);
        let c = tri.vertices.map(|v| mesh.pos(v).xy());
        // Counter-clockwise or not (a height field may be either), the outward normal of
        // each side.
        let turn = (c[1] - c[0]).perp(&(c[2] - c[0]));
        let sign = if turn >= 0.0 { 1.0 } else { -1.0 };
        // The side the line leaves through: of the sides it heads out of, the nearest.
        let exit = (0..3)
            .filter_map(|k| {
                let edge = c[(k + 1) % 3] - c[k];
                let outward = Vector2::new(edge.y, -edge.x) * sign;
                let rate = dir.dot(&outward);
                (rate > 0.0).then(|| (k, (c[k] - start).dot(&outward) / rate))
            })
            .min_by(|a, b| a.1.total_cmp(&b.1));
        let Some((k, s)) = exit else {
            return reach;
        };
        if !(s < reach) {
            return reach;
        }
        let (first, second) = mesh.edge_row(tri.edges[k]).triangles();
        let next = if first == current {
            second
        } else {
            Some(first)
        };
        match next {
            Some(next) => current = next,
            None => return s.max(0.0),
        }
    }
    reach
}

/// The triangle around vertex `v` that the line from `v` along `dir` enters, if any
/// (rest x, y; none where `dir` points out of the sheet at once).
pub(super) fn triangle_ahead(mesh: &Mesh, v: VertexId, dir: Vector2<f64>) -> Option<TriangleId> {
    let p = mesh.pos(v).xy();
    mesh.triangles_around(v).iter().copied().find(|&t| {
        let tri = mesh.tri(t);
        let Some(k) = tri.vertices.iter().position(|&w| w == v) else {
            return false;
        };
        let (a, b) = (
            mesh.pos(tri.vertices[(k + 1) % 3]).xy() - p,
            mesh.pos(tri.vertices[(k + 2) % 3]).xy() - p,
        );
        // Within the angle at v, between its two sides (either turning).
        let (ab, ad, db) = (a.perp(&b), a.perp(&dir), dir.perp(&b));
        if ab >= 0.0 {
            ad >= 0.0 && db >= 0.0
        } else {
            ad <= 0.0 && db <= 0.0
        }
    })
}

#[cfg(test)]
mod tests {
    use nalgebra::{Point2, Vector2};

    use super::{reach_inside, triangle_ahead};
    use crate::curve::CutPath;
    use crate::cut::CutOptions;
    use crate::mesh::{Mesh, TriangleId, VertexId};

    /// The triangle of `mesh` whose rest (x, y) holds `q` strictly inside.
    fn holding(mesh: &Mesh, q: Point2<f64>) -> TriangleId {
        (0..mesh.triangle_count())
            .map(TriangleId::from_index)
            .find(|&t| {
                let b = crate::geometry::barycentric(
                    &mesh.tri(t).vertices.map(|v| mesh.pos(v).xy()),
                    &q,
                );
                b.iter().all(|&x| x > 0.0)
            })
            .expect("a triangle holds the point")
    }

    #[test]
    fn a_walk_stops_at_a_cracks_side_and_at_the_outline_and_otherwise_runs_its_length() {
        // A unit sheet cut in two along x = 0.55 (a crack from border to border).
        let mut mesh = Mesh::grid(6, 6, 1.0, 1.0).unwrap();
        let cut = CutPath::polyline(&[Point2::new(0.55, -0.1), Point2::new(0.55, 1.1)]).unwrap();
        let options = CutOptions {
            snap_fraction: 0.0,
            refine: None,
            ..CutOptions::default()
        };
        assert_eq!(mesh.cut(&cut, &options).unwrap().pieces, 2);
        let start = Point2::new(0.31, 0.47);
        let t = holding(&mesh, start);
        let east = Vector2::new(1.0, 0.0);
        // Up to the crack, not across it into the other piece.
        let to_crack = reach_inside(&mesh, t, start, east, 10.0);
        assert!((to_crack - 0.24).abs() <= 1e-12, "{to_crack}");
        // Up to the outline the other way.
        let to_border = reach_inside(&mesh, t, start, -east, 10.0);
        assert!((to_border - 0.31).abs() <= 1e-12, "{to_border}");
        // A walk shorter than either runs its whole length.
        assert_eq!(reach_inside(&mesh, t, start, east, 0.1), 0.1);
        // Slanted, across several triangles to the crack.
        let slant = Vector2::new(0.8, 0.6);
        let d = reach_inside(&mesh, t, start, slant, 10.0);
        assert!((d - 0.24 / 0.8).abs() <= 1e-12, "{d}");
    }

    #[test]
    fn the_triangle_ahead_of_a_vertex_holds_the_direction_and_none_lies_outside() {
        let mesh = Mesh::grid(5, 5, 1.0, 1.0).unwrap();
        // Vertex 2 is (0.5, 0) on the bottom edge.
        let v = VertexId(2);
        let up = Vector2::new(0.1, 1.0);
        let t = triangle_ahead(&mesh, v, up).expect("into the sheet");
        let p = mesh.pos(v).xy() + up * 1e-3;
        let b = crate::geometry::barycentric(&mesh.tri(t).vertices.map(|w| mesh.pos(w).xy()), &p);
        assert!(b.iter().all(|&x| x >= 0.0), "{b:?}");
        assert_eq!(triangle_ahead(&mesh, v, Vector2::new(0.0, -1.0)), None);
    }
}
