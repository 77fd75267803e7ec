//! Keeping a curved star's rest area when its vertex moves (beyond the thesis;
//! docs/method.md §1). A vertex moved to a point of its curved star (node snapping onto
//! a surface cut, smoothing) turns the star's other triangles about their far edges, and
//! the star's area changes; on a convex star it always shrinks, wherever in the star the
//! point lies, since the new star spans the same link inside the old one. So the move
//! lifts the point off the star, by the smallest offset that gives the star its area
//! back, within the directions the cut allows (the cut's plane, or the star's normal
//! where a texture coordinate must stay), and no further than the star's own bend (how
//! far its link leaves the plane at the vertex): a vertex of a convex mesh, which lies
//! on the surface the mesh samples, sinks below it when it slides within a star, and
//! the offset lifts it back towards it.

use nalgebra::{Matrix3, Point3, Vector3};

use super::{Mesh, VertexId};

/// Newton steps allowed to give a star its area back; each step's error is about the
/// square of the last one's relative to the area (the area is smooth in the point), so
/// two or three reach rounding from a snap's change of a few 1e-4.
const AREA_KEEPING_STEPS: usize = 8;

/// A star's area counts as kept within this fraction of it: a few roundings of the sum
/// of its triangles' areas, far inside the 1e-12 every cut keeps the total area to.
const AREA_KEEPING_ROUNDING: f64 = 1e-14;

/// Where a moved vertex's offset may go.
#[derive(Copy, Clone, Debug)]
pub(crate) enum Keep<'a> {
    /// Any direction (a smoothing move: the vertex is on no cut).
    Anywhere,
    /// Along the normal of the triangle the move is expressed in only, so the point's
    /// barycentric coordinates, and the texture coordinate they give, stay (a crack
    /// vertex on a texture-space path).
    AlongNormal,
    /// Within the plane of normal `normal` in the positions `x` the cut is made in (a
    /// blade's, a stroke chord's, a surface polyline step's): the offset, carried into
    /// `x` as a simulation carries the move ([`super::MovedVertex::carried`]), lies in the
    /// plane, so the crack stays on it.
    OnPlane {
        x: &'a [Point3<f64>],
        normal: Vector3<f64>,
    },
}

/// A move that keeps its star's area: the new rest position, as barycentric coordinates
/// over three corners of a star triangle before the move and an offset along that
/// triangle's unit normal (in corner order).
#[derive(Copy, Clone, Debug, PartialEq)]
pub(crate) struct KeptMove {
    pub corners: [VertexId; 3],
    pub bary: [f64; 3],
    pub normal_offset: f64,
    pub position: Point3<f64>,
}

/// The unit normal of the triangle with corners `c` (in their order), `None` when it has
/// none (flat corners).
pub(crate) fn unit_normal(c: [Point3<f64>; 3]) -> Option<Vector3<f64>> {
    let n = (c[1] - c[0]).cross(&(c[2] - c[0]));
    let length = n.norm();
    (length > 0.0 && length.is_finite()).then(|| n / length)
}

/// The point with barycentric coordinates `bary` over `c`, lifted `offset` along their
/// triangle's unit normal.
pub(crate) fn lifted(c: [Point3<f64>; 3], bary: [f64; 3], offset: f64) -> Option<Point3<f64>> {
    let on = c[0].coords * bary[0] + c[1].coords * bary[1] + c[2].coords * bary[2];
    if offset == 0.0 {
        return Some(Point3::from(on));
    }
    Some(Point3::from(on + unit_normal(c)? * offset))
}

impl Mesh {
    /// The area of `v`'s star with `v` at `q`, and its gradient in `q`.
    fn star_area_and_gradient(&self, v: VertexId, q: Point3<f64>) -> (f64, Vector3<f64>) {
        let (mut area, mut gradient) = (0.0, Vector3::zeros());
        for &t in &self.stars[v.index()] {
            let c = self.triangles[t.index()].vertices;
            let k = c.iter().position(|&u| u == v).unwrap_or(0);
            let (a, b) = (
                self.positions[c[(k + 1) % 3].index()],
                self.positions[c[(k + 2) % 3].index()],
            );
            let n = (a - q).cross(&(b - q));
            let length = n.norm();
            area += 0.5 * length;
            if length > 0.0 {
                // d|n| = dq · ((a - b) x n / |n|).
                gradient += (a - b).cross(&n) * (0.5 / length);
            }
        }
        (area, gradient)
    }

    /// How far `v`'s star bends: the largest distance of a corner of its star from the
    /// plane through `v` normal to the star's mean normal, or, on the outline, of `v`
    /// from the line through its two outline neighbours, if that is more (a rim's bend).
    pub(super) fn star_bend(&self, v: VertexId) -> f64 {
        let outline = match self.outline_neighbours(v).as_slice() {
            &[a, b] => {
                let (a, b, p) = (self.pos(a), self.pos(b), self.pos(v));
                let chord = b - a;
                let length = chord.norm();
                if length > 0.0 {
                    (p - a).cross(&chord).norm() / length
                } else {
                    0.0
                }
            }
            _ => 0.0,
        };
        outline.max(self.surface_bend(v))
    }

    /// The largest distance of a corner of `v`'s star from the plane through `v` normal
    /// to the star's mean normal.
    fn surface_bend(&self, v: VertexId) -> f64 {
        let p = self.positions[v.index()];
        let mut normal = Vector3::zeros();
        for &t in &self.stars[v.index()] {
            let c = self.triangles[t.index()]
                .vertices
                .map(|u| self.positions[u.index()]);
            normal += (c[1] - c[0]).cross(&(c[2] - c[0]));
        }
        let Some(normal) = normal.try_normalize(0.0) else {
            return 0.0;
        };
        self.stars[v.index()]
            .iter()
            .flat_map(|&t| self.triangles[t.index()].vertices)
            .map(|u| (self.positions[u.index()] - p).dot(&normal).abs())
            .fold(0.0, f64::max)
    }

    /// The move of `v` to the point with barycentric coordinates `bary` over `corners`
    /// (a triangle of its star, as it is now), lifted off the star by the smallest offset
    /// in the directions `keep` allows that gives the star the area it has now, to
    /// [`AREA_KEEPING_ROUNDING`]. `None` when no such offset within the star's bend is
    /// found (a saddle's star can need one along the surface as long as the move, or
    /// none exists in the plane allowed): the caller then leaves `v` where it is.
    pub(crate) fn area_keeping_move(
        &self,
        v: VertexId,
        corners: [VertexId; 3],
        bary: [f64; 3],
        keep: Keep,
    ) -> Option<KeptMove> {
        let area = self.star_area(v);
        self.move_to_star_area(v, corners, bary, keep, area)
    }

    /// The area of `v`'s star.
    pub(crate) fn star_area(&self, v: VertexId) -> f64 {
        self.star_area_and_gradient(v, self.positions[v.index()]).0
    }

    /// [`Mesh::area_keeping_move`] to a star area of `area` rather than the star's own
    /// (the refinement gives back what a flip across a bend changed by moving a corner
    /// of the flip: `bary` then puts the point at `v`).
    pub(crate) fn move_to_star_area(
        &self,
        v: VertexId,
        corners: [VertexId; 3],
        bary: [f64; 3],
        keep: Keep,
        area: f64,
    ) -> Option<KeptMove> {
        let c = corners.map(|u| self.positions[u.index()]);
        let start = lifted(c, bary, 0.0)?;
        let normal = unit_normal(c)?;
        // The rest-space directions the offset may take, as the normal of a plane they
        // lie in or as the one direction allowed.
        enum Allowed {
            All,
            Along(Vector3<f64>),
            Across(Vector3<f64>),
        }
        let allowed = match keep {
            Keep::Anywhere => Allowed::All,
            Keep::AlongNormal => Allowed::Along(normal),
            Keep::OnPlane { x, normal: plane } => {
                // The move's offset o carries into x as M o, M taking the triangle's two
                // edges and unit normal at rest to theirs in x; M o lies in the plane
                // when o is orthogonal to M^T times the plane's normal.
                let cx = corners.map(|u| x.get(u.index()).copied());
                let [Some(x0), Some(x1), Some(x2)] = cx else {
                    return None;
                };
                let nx = unit_normal([x0, x1, x2])?;
                let rest = Matrix3::from_columns(&[c[1] - c[0], c[2] - c[0], normal]);
                let there = Matrix3::from_columns(&[x1 - x0, x2 - x0, nx]);
                let m = there * rest.try_inverse()?;
                Allowed::Across(m.transpose() * plane)
            }
        };
        // An outline vertex keeps its outline in the plane the outline bends in there
        // (a tube's rim stays in its plane): its offset also lies in that plane.
        let outline = match self.outline_neighbours(v).as_slice() {
            &[a, b] => (self.pos(v) - self.pos(a))
                .cross(&(self.pos(b) - self.pos(v)))
                .try_normalize(0.0),
            _ => None,
        };
        let across_both = |g: Vector3<f64>, n: Vector3<f64>| {
            let g = g - n * (n.dot(&g) / n.norm_squared());
            match outline {
                Some(o) => {
                    // Off the outline's plane too, within the cut's: along their line.
                    let line = n.cross(&o);
                    match line.try_normalize(0.0) {
                        Some(d) => d * d.dot(&g),
                        None => g - o * o.dot(&g),
                    }
                }
                None => g,
            }
        };
        let project = |g: Vector3<f64>| match allowed {
            Allowed::All => match outline {
                Some(o) => g - o * o.dot(&g),
                None => g,
            },
            Allowed::Along(d) => d * d.dot(&g),
            Allowed::Across(n) => across_both(g, n),
        };
        let kept = |q: Point3<f64>| {
            let (a, _) = self.star_area_and_gradient(v, q);
            (a - area).abs() <= AREA_KEEPING_ROUNDING * area
        };
        let mut q = start;
        for _ in 0..AREA_KEEPING_STEPS {
            let (a, gradient) = self.star_area_and_gradient(v, q);
            let f = a - area;
            if f.abs() <= AREA_KEEPING_ROUNDING * area {
                break;
            }
            let g = project(gradient);
            let g2 = g.norm_squared();
            if !(g2 > 0.0) {
                return None;
            }
            // The smallest step that makes the linearised area right.
            q -= g * (f / g2);
        }
        let offset = q - start;
        if !(offset.norm() <= self.star_bend(v)) {
            return None;
        }
        // The offset over the triangle's edges and normal: barycentric coordinates and a
        // lift that carry into any positions as the triangle's own map does.
        let frame = Matrix3::from_columns(&[c[1] - c[0], c[2] - c[0], normal]);
        let [da, db, lift] = (frame.try_inverse()? * offset).into();
        let bary = match keep {
            // Exactly the coordinates asked for: the texture coordinate stays.
            Keep::AlongNormal => bary,
            _ => [bary[0] - da - db, bary[1] + da, bary[2] + db],
        };
        let normal_offset = match keep {
            Keep::AlongNormal => offset.dot(&normal),
            _ => lift,
        };
        let position = lifted(c, bary, normal_offset)?;
        kept(position).then_some(KeptMove {
            corners,
            bary,
            normal_offset,
            position,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The vertex nearest `p`.
    fn nearest(mesh: &Mesh, p: Point3<f64>) -> VertexId {
        (0..mesh.vertex_count())
            .map(|i| VertexId(i as u32))
            .min_by(|a, b| {
                (mesh.pos(*a) - p)
                    .norm()
                    .total_cmp(&(mesh.pos(*b) - p).norm())
            })
            .unwrap()
    }

    #[test]
    fn every_point_of_a_spheres_star_but_its_vertex_makes_the_star_smaller() {
        // The new star spans the same link inside the old one's convex hull: no move
        // within a convex star keeps its area, which is why a kept move is lifted.
        let mesh = Mesh::icosphere(1.0, 2).unwrap();
        for i in 0..mesh.vertex_count() {
            let v = VertexId(i as u32);
            let area = mesh.star_area(v);
            for &t in mesh.triangles_around(v) {
                let c = mesh.tri(t).vertices.map(|u| mesh.pos(u));
                for (a, b) in [(0.9, 0.05), (0.5, 0.25), (0.2, 0.7), (0.05, 0.05)] {
                    let q = lifted(c, [a, b, 1.0 - a - b], 0.0).unwrap();
                    let there = mesh.star_area_and_gradient(v, q).0;
                    assert!(there < area, "vertex {v}, triangle {t}: {there} >= {area}");
                }
            }
        }
    }

    #[test]
    fn a_move_within_a_spheres_star_is_lifted_to_keep_its_area_and_towards_the_sphere() {
        let mesh = Mesh::icosphere(1.0, 3).unwrap();
        let v = nearest(&mesh, Point3::new(0.3, 0.4, 0.8));
        let star = mesh.triangles_around(v).to_vec();
        let corners = mesh.tri(star[0]).vertices;
        let k = corners.iter().position(|&u| u == v).unwrap();
        let mut bary = [0.0; 3];
        bary[k] = 0.8;
        bary[(k + 1) % 3] = 0.2;
        let on_star = lifted(corners.map(|u| mesh.pos(u)), bary, 0.0).unwrap();
        let kept = mesh
            .area_keeping_move(v, corners, bary, Keep::Anywhere)
            .unwrap();
        let area = |q| mesh.star_area_and_gradient(v, q).0;
        let before = area(mesh.pos(v));
        // Sliding within the convex star shrinks it; the lift gives the area back.
        assert!(area(on_star) < before * (1.0 - 1e-6));
        assert!((area(kept.position) - before).abs() <= 1e-14 * before);
        // Lifted outwards, nearer the sphere the vertices lie on.
        assert!(kept.normal_offset > 0.0);
        assert!((kept.position.coords.norm() - 1.0).abs() < (on_star.coords.norm() - 1.0).abs());
    }

    #[test]
    fn an_offset_on_a_plane_stays_on_it_and_one_along_the_normal_keeps_the_coordinates() {
        let mesh = Mesh::icosphere(1.0, 3).unwrap();
        let v = nearest(&mesh, Point3::new(0.0, 0.6, 0.8));
        let corners = mesh.tri(mesh.triangles_around(v)[1]).vertices;
        let k = corners.iter().position(|&u| u == v).unwrap();
        let mut bary = [0.0; 3];
        bary[k] = 0.75;
        bary[(k + 2) % 3] = 0.25;
        let start = lifted(corners.map(|u| mesh.pos(u)), bary, 0.0).unwrap();
        // A plane through the start, holding the sphere's normal there.
        let plane = start.coords.cross(&Vector3::new(1.0, 0.2, 0.0)).normalize();
        let x = mesh.positions();
        let kept = mesh
            .area_keeping_move(v, corners, bary, Keep::OnPlane { x, normal: plane })
            .unwrap();
        assert!((kept.position - start).dot(&plane).abs() < 1e-15);
        let along = mesh
            .area_keeping_move(v, corners, bary, Keep::AlongNormal)
            .unwrap();
        assert_eq!(along.bary, bary);
    }

    #[test]
    fn a_flat_stars_move_needs_no_offset() {
        let mesh = Mesh::grid(4, 4, 1.0, 1.0).unwrap();
        let v = nearest(&mesh, Point3::new(0.33, 0.33, 0.0));
        let corners = mesh.tri(mesh.triangles_around(v)[0]).vertices;
        let k = corners.iter().position(|&u| u == v).unwrap();
        let mut bary = [0.1; 3];
        bary[k] = 0.8;
        let kept = mesh
            .area_keeping_move(v, corners, bary, Keep::Anywhere)
            .unwrap();
        assert_eq!(kept.normal_offset, 0.0);
        assert_eq!(kept.bary, bary);
    }
}
