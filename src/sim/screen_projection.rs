//! The deformed surface as a screen stroke sees it: the triangles under the stroke's box,
//! projected through the camera and binned in a grid, and the rays through them.
//!
//! A stroke touches a few triangles of a large model, but which ones depends on where
//! every vertex is now (the surface moves every step), so every position is compared with
//! the stroke's box once per stroke. That pass is kept to what the question needs: each
//! vertex gets the sides of the box it lies beyond (Cohen–Sutherland outcodes, a byte a
//! vertex), a triangle is dropped when its three vertices lie beyond one side, and only
//! the triangles left get their corners and a place in the grid.

use nalgebra::{Matrix4, Point2, Point3, Vector3, Vector4};

use crate::curve::Camera;
use crate::mesh::{Mesh, TriangleId};
use crate::{Error, Result};

/// A box in normalised device coordinates: its lower and upper corners.
pub(super) type NdcBox = (Point2<f64>, Point2<f64>);

/// A hit of the screen path on one triangle of one layer.
#[derive(Copy, Clone, Debug)]
pub(super) struct Hit {
    /// The triangle hit.
    pub triangle: TriangleId,
    /// Where, in material coordinates.
    pub material: Point2<f64>,
    /// Smallest barycentric coordinate in the triangle.
    pub clearance: f64,
    /// The barycentric coordinates in the triangle.
    pub bary: [f64; 3],
}

/// A vertex's outcode: it lies left of, right of, below or above the box looked under
/// (normalised device coordinates), or it does not project (behind the eye, or not
/// finite).
const LEFT: u8 = 1;
const RIGHT: u8 = 2;
const BELOW: u8 = 4;
const ABOVE: u8 = 8;
const UNSEEN: u8 = 16;

/// Each vertex's outcode against `within` (normalised device coordinates).
///
/// Compared in clip space (x < lo w for w > 0 is x / w < lo), without a division or a
/// branch a vertex. Rounding at the box's sides only moves a triangle there in or out,
/// and the box is wider than the stroke.
fn outcodes(camera: &Camera, x: &[Point3<f64>], within: &NdcBox) -> Vec<u8> {
    let m = &camera.view_projection;
    let row = |r: usize| [m[(r, 0)], m[(r, 1)], m[(r, 2)], m[(r, 3)]];
    let (rx, ry, rw) = (row(0), row(1), row(3));
    let apply = |r: &[f64; 4], p: &Point3<f64>| r[0] * p.x + r[1] * p.y + r[2] * p.z + r[3];
    x.iter()
        .map(|p| {
            let w = apply(&rw, p);
            let (cx, cy) = (apply(&rx, p), apply(&ry, p));
            (u8::from(!(w > 0.0)) * UNSEEN)
                | (u8::from(cx < within.0.x * w) * LEFT)
                | (u8::from(cx > within.1.x * w) * RIGHT)
                | (u8::from(cy < within.0.y * w) * BELOW)
                | (u8::from(cy > within.1.y * w) * ABOVE)
        })
        .collect()
}

/// The triangles that may meet the box whose outcodes are `codes`, in id order, with
/// their corners as the camera projects them: a triangle is dropped when all three
/// corners lie beyond one side, or when one does not project.
fn triangles_under(mesh: &Mesh, x: &[Point3<f64>], camera: &Camera, codes: &[u8]) -> Vec<Binned> {
    let mut under = Vec::new();
    for (t, tri) in mesh.triangles().iter().enumerate() {
        let [a, b, c] = tri.vertices.map(|v| codes[v.index()]);
        // One test for both ways out, on the pass over every triangle.
        if (a & b & c) | ((a | b | c) & UNSEEN) != 0 {
            continue;
        }
        let [a, b, c] = tri.vertices.map(|v| camera.project(&x[v.index()]));
        if let (Some(a), Some(b), Some(c)) = (a, b, c) {
            under.push(Binned {
                triangle: TriangleId(t as u32),
                corners: [a.xy(), b.xy(), c.xy()],
                world: tri.vertices.map(|v| x[v.index()]),
            });
        }
    }
    under
}

/// A triangle under the stroke's box, with its projected corners and the positions they
/// were projected from.
struct Binned {
    triangle: TriangleId,
    corners: [Point2<f64>; 3],
    world: [Point3<f64>; 3],
}

/// The projected surface under a stroke and the rays through it: owned, so the surface
/// can be cut while the stroke still asks what lies under it.
pub(super) struct Projection {
    inverse: Matrix4<f64>,
    /// The triangles under the box, in id order.
    binned: Vec<Binned>,
    /// Uniform grid over the binned triangles' boxes.
    lo: Point2<f64>,
    cell: f64,
    dims: [usize; 2],
    /// Each cell's triangles, as indices into `binned` (ascending).
    cells: Vec<Vec<u32>>,
}

impl Projection {
    /// The projection of the triangles whose projected box meets `within` (normalised
    /// device coordinates: the stroke's box), binned in a grid over them. Only what lies
    /// under the stroke is ever looked up, so a large model bins a few triangles, not all.
    pub(super) fn new(
        mesh: &Mesh,
        x: &[Point3<f64>],
        camera: &Camera,
        within: NdcBox,
    ) -> Result<Projection> {
        let inverse = camera
            .view_projection
            .try_inverse()
            .ok_or_else(|| Error::field("view_projection", "must be invertible to cast rays"))?;
        let codes = outcodes(camera, x, &within);
        let binned = triangles_under(mesh, x, camera, &codes);
        let (mut lo, mut hi) = (
            Point2::new(f64::MAX, f64::MAX),
            Point2::new(f64::MIN, f64::MIN),
        );
        let mut edge_sum = 0.0;
        for b in &binned {
            let (a, z) = b.bounds();
            lo = lo.inf(&a);
            hi = hi.sup(&z);
            edge_sum += (z - a).max();
        }
        let count = binned.len();
        let mean = if count > 0 {
            edge_sum / count as f64
        } else {
            1.0
        };
        let extent = if count > 0 { (hi - lo).max() } else { 1.0 };
        // Cells of about two triangles a side, at most 512 a side and no more cells than
        // twice the triangles binned.
        let cells_wide = (2.0 * count as f64).sqrt().max(1.0);
        let cell = (2.0 * mean)
            .max(extent / 512.0)
            .max(extent / cells_wide)
            .max(f64::MIN_POSITIVE);
        let dims = if count > 0 {
            [
                (((hi.x - lo.x) / cell) as usize + 1).min(512),
                (((hi.y - lo.y) / cell) as usize + 1).min(512),
            ]
        } else {
            [1, 1]
        };
        let mut p = Projection {
            inverse,
            binned,
            lo,
            cell,
            dims,
            cells: vec![Vec::new(); dims[0] * dims[1]],
        };
        for (k, b) in p.binned.iter().enumerate() {
            let (a, z) = b.bounds();
            let (i0, j0) = p.cell_of(&a);
            let (i1, j1) = p.cell_of(&z);
            for j in j0..=j1 {
                for i in i0..=i1 {
                    p.cells[j * dims[0] + i].push(k as u32);
                }
            }
        }
        Ok(p)
    }

    /// Mean projected triangle size, for the sampling density.
    pub(super) fn mean_size(&self) -> f64 {
        self.cell / 2.0
    }

    fn cell_of(&self, q: &Point2<f64>) -> (usize, usize) {
        let f =
            |v: f64, o: f64, n: usize| (((v - o) / self.cell).floor().max(0.0) as usize).min(n - 1);
        (
            f(q.x, self.lo.x, self.dims[0]),
            f(q.y, self.lo.y, self.dims[1]),
        )
    }

    /// The binned triangles of the cell under `q` that cover it (either facing).
    fn covering<'s>(&'s self, q: &'s Point2<f64>) -> impl Iterator<Item = TriangleId> + 's {
        let (i, j) = self.cell_of(q);
        self.cells[j * self.dims[0] + i]
            .iter()
            .map(|&k| &self.binned[k as usize])
            .filter(|b| b.covers(q))
            .map(|b| b.triangle)
    }

    /// The world ray through NDC point `q`.
    fn ray(&self, q: &Point2<f64>) -> Option<(Point3<f64>, Vector3<f64>)> {
        let at = |z: f64| {
            let h = self.inverse * Vector4::new(q.x, q.y, z, 1.0);
            (h.w != 0.0).then(|| Point3::new(h.x / h.w, h.y / h.w, h.z / h.w))
        };
        let (a, b) = (at(-1.0)?, at(1.0)?);
        let d = b - a;
        (d.norm_squared() > 0.0 && d.iter().all(|c| c.is_finite())).then_some((a, d))
    }

    /// Where the ray through `q` meets the plane of deformed triangle `t`, as material
    /// coordinates (barycentric in the deformed triangle, applied to the rest one).
    /// `t` is a binned triangle of `mesh`, the surface projected.
    pub(super) fn material_point(
        &self,
        mesh: &Mesh,
        t: TriangleId,
        q: &Point2<f64>,
    ) -> Option<Point2<f64>> {
        self.material_point_and_bary(mesh, t, q).map(|(p, _)| p)
    }

    fn material_point_and_bary(
        &self,
        mesh: &Mesh,
        t: TriangleId,
        q: &Point2<f64>,
    ) -> Option<(Point2<f64>, [f64; 3])> {
        let (o, d) = self.ray(q)?;
        let x = self.binned_world(t)?;
        let (_, b) = crate::geometry::ray_plane_barycentric(&o, &d, &x)?;
        let rest = mesh.corners(t)?;
        let p = rest[0].coords * b[0] + rest[1].coords * b[1] + rest[2].coords * b[2];
        let p = Point2::new(p.x, p.y);
        (p.x.is_finite() && p.y.is_finite()).then_some((p, b))
    }

    /// The corners' positions of binned triangle `t`.
    fn binned_world(&self, t: TriangleId) -> Option<[Point3<f64>; 3]> {
        let k = self.binned.binary_search_by_key(&t, |b| b.triangle).ok()?;
        Some(self.binned[k].world)
    }

    /// The hits of the ray through `q` on the binned triangles of `mesh`.
    pub(super) fn hits(&self, mesh: &Mesh, q: &Point2<f64>) -> Vec<Hit> {
        if !(q.x >= self.lo.x - self.cell && q.y >= self.lo.y - self.cell) {
            return Vec::new();
        }
        self.covering(q)
            .filter_map(|t| {
                self.material_point_and_bary(mesh, t, q)
                    .map(|(material, bary)| Hit {
                        triangle: t,
                        material,
                        clearance: bary[0].min(bary[1]).min(bary[2]),
                        bary,
                    })
            })
            .collect()
    }

    /// Whether triangles `a` and `b` of `mesh` share a vertex (or are one).
    pub(super) fn adjacent(mesh: &Mesh, a: TriangleId, b: TriangleId) -> bool {
        if a == b {
            return true;
        }
        match (mesh.triangle(a), mesh.triangle(b)) {
            (Some(x), Some(y)) => x.vertices.iter().any(|v| y.vertices.contains(v)),
            _ => false,
        }
    }
}

/// A piece of the stroke's crossing belongs to the nearest layer when no surface lies
/// nearer the camera along the ray through its middle by more than this fraction of the
/// near-to-far depth range.
const NEAREST_DEPTH_SLACK: f64 = 1e-7;

impl Projection {
    /// The triangles whose projection may meet the segment from `a` to `b` (normalised
    /// device coordinates): those listed in the grid cells its box covers, once each, in
    /// id order. Triangles behind the camera are in no cell.
    pub(super) fn triangles_over(&self, a: &Point2<f64>, b: &Point2<f64>) -> Vec<TriangleId> {
        let (lo, hi) = (a.inf(b), a.sup(b));
        let beyond =
            |p: &Point2<f64>, q: &Point2<f64>| p.x > q.x + self.cell || p.y > q.y + self.cell;
        let far = Point2::new(
            self.lo.x + self.dims[0] as f64 * self.cell,
            self.lo.y + self.dims[1] as f64 * self.cell,
        );
        if beyond(&self.lo, &hi) || beyond(&lo, &far) {
            return Vec::new();
        }
        let (i0, j0) = self.cell_of(&lo);
        let (i1, j1) = self.cell_of(&hi);
        let mut out = Vec::new();
        for j in j0..=j1 {
            for i in i0..=i1 {
                out.extend_from_slice(&self.cells[j * self.dims[0] + i]);
            }
        }
        // `binned` is in id order, so sorted indices give sorted ids.
        out.sort_unstable();
        out.dedup();
        out.into_iter()
            .map(|k| self.binned[k as usize].triangle)
            .collect()
    }

    /// Whether no triangle lies nearer the camera than `x` along the ray through it.
    pub(super) fn is_nearest(&self, camera: &Camera, x: &Point3<f64>) -> bool {
        let Some(q) = camera.project(x).map(|p| p.xy()) else {
            return false;
        };
        let Some((o, d)) = self.ray(&q) else {
            return false;
        };
        let own = (x - o).dot(&d) / d.norm_squared();
        !self
            .covering(&q)
            .filter_map(|t| self.ray_parameter(t, o, d))
            .any(|s| s < own - NEAREST_DEPTH_SLACK)
    }

    /// Where the ray `o + s d` meets the plane of deformed triangle `t`, as `s`.
    fn ray_parameter(&self, t: TriangleId, o: Point3<f64>, d: Vector3<f64>) -> Option<f64> {
        let x = self.binned_world(t)?;
        crate::geometry::ray_plane_barycentric(&o, &d, &x).map(|(s, _)| s)
    }
}

impl Binned {
    /// The projected triangle's box.
    fn bounds(&self) -> NdcBox {
        let [a, b, c] = &self.corners;
        (a.inf(b).inf(c), a.sup(b).sup(c))
    }

    /// Whether NDC point `q` lies in the projected triangle (either facing).
    fn covers(&self, q: &Point2<f64>) -> bool {
        let c = &self.corners;
        let area = |a: &Point2<f64>, b: &Point2<f64>, p: &Point2<f64>| {
            (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x)
        };
        let (a0, a1, a2) = (
            area(&c[1], &c[2], q),
            area(&c[2], &c[0], q),
            area(&c[0], &c[1], q),
        );
        (a0 >= 0.0 && a1 >= 0.0 && a2 >= 0.0) || (a0 <= 0.0 && a1 <= 0.0 && a2 <= 0.0)
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{Isometry3, Perspective3, Vector3};

    use super::*;

    /// The outcodes keep exactly the triangles whose whole projection exists and whose
    /// projected box meets the box, as projecting every corner and comparing boxes does.
    #[test]
    fn the_outcodes_keep_the_triangles_whose_projected_box_meets_the_box() {
        let mesh = Mesh::torus(1.2, 0.4, 60, 20).unwrap();
        let x = mesh.positions().to_vec();
        // The second eye inside the torus's hole, so some corners lie behind it.
        for eye in [Point3::new(0.0, -4.0, 2.0), Point3::new(0.3, 0.2, 0.1)] {
            let view = Isometry3::look_at_rh(&eye, &Point3::new(0.0, 1.0, 0.0), &Vector3::z());
            let vp =
                Perspective3::new(1.0, 0.8, 0.05, 20.0).to_homogeneous() * view.to_homogeneous();
            let camera = Camera::new(vp, [800.0, 800.0]).unwrap();
            for within in [
                (Point2::new(-0.3, -0.05), Point2::new(0.4, 0.02)),
                (Point2::new(-2.0, -2.0), Point2::new(2.0, 2.0)),
                (Point2::new(0.01, 0.01), Point2::new(0.011, 0.011)),
            ] {
                let p = Projection::new(&mesh, &x, &camera, within).unwrap();
                let kept: Vec<TriangleId> = p.binned.iter().map(|b| b.triangle).collect();
                let expected: Vec<TriangleId> = (0..mesh.triangle_count())
                    .map(|t| TriangleId(t as u32))
                    .filter(|&t| {
                        let c = mesh.tri(t).vertices.map(|v| camera.project(&x[v.index()]));
                        let [Some(a), Some(b), Some(c)] = c else {
                            return false;
                        };
                        let (lo, hi) = (
                            a.xy().inf(&b.xy()).inf(&c.xy()),
                            a.xy().sup(&b.xy()).sup(&c.xy()),
                        );
                        lo.x <= within.1.x
                            && lo.y <= within.1.y
                            && hi.x >= within.0.x
                            && hi.y >= within.0.y
                    })
                    .collect();
                assert_eq!(kept, expected, "eye {eye:?}, box {within:?}");
                assert!(!kept.is_empty(), "the box meets the torus");
            }
        }
    }
}
