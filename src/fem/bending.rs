//! Quadratic bending (Bergou, Wardetzky, Harmon, Zorin & Grinspun 2006, "A quadratic
//! bending model for inextensible surfaces"): over each pair of triangles sharing an
//! interior edge, a constant 4 x 4 Hessian built from the rest cotangents. For a flat rest
//! sheet and isometric deformation the energy `½ k xᵀ Q x` is exact to first order; a
//! pair bent at rest keeps its rest curvature, co-rotated (see [`Stencil`]). Q
//! never changes, so it is assembled once per stencil and a cut only rebuilds the
//! stencils around the triangles it changed. A crack edge has one triangle: no stencil
//! ever spans a crack. Built only when the material's bending stiffness is positive.

use nalgebra::{Point3, Vector3};

use crate::mesh::{Mesh, TriangleId, VertexId};

/// The pairs `(i, j)`, `i <= j`, of a stencil's ten distinct Hessian entries.
pub const STENCIL_PAIRS: [(usize, usize); 10] = [
    (0, 0),
    (1, 1),
    (2, 2),
    (3, 3),
    (0, 1),
    (0, 2),
    (0, 3),
    (1, 2),
    (1, 3),
    (2, 3),
];

/// One bending stencil: the shared edge's ends (x0, x1) and the two opposite vertices
/// (x2, x3), with the Hessian's distinct entries in [`STENCIL_PAIRS`] order (stiffness
/// included).
///
/// The energy is `½ s |Σ K_i x_i - R b̄|²` with `s = k · 3 / (A0 + A1)`: `Σ K_i x_i` is
/// the stencil's discrete curvature vector, zero on a flat pair, and `b̄` its value in the
/// rest shape, carried by the rotation `R` of the stencil's first triangle from rest to
/// now (co-rotated, as the membrane is), so a surface curved at rest is at rest in its
/// rest shape and in any rigid motion of it. A flat rest pair has no `b̄` and costs
/// nothing more than the quadratic model.
#[derive(Clone, Debug, PartialEq)]
pub struct Stencil {
    /// `[x0, x1, x2, x3]`.
    pub vertices: [u32; 4],
    /// `s K_i K_j`.
    pub hessian: [f64; 10],
    /// `s K_i`, for the rest curvature's force.
    pub weights: [f64; 4],
    /// `s`.
    pub scale: f64,
    /// `b̄` in the rest frame of the first triangle (its first edge, the in-plane
    /// perpendicular, the normal), `None` for a flat rest pair.
    pub rest_bend: Option<Vector3<f64>>,
}

/// A rest curvature vector this small, against the stencil's size times its weights, is
/// a flat pair's rounding.
const FLAT_REST_BEND: f64 = 1e-12;

fn cot(a: Vector3<f64>, b: Vector3<f64>) -> f64 {
    let s = a.cross(&b).norm();
    if s > 0.0 { a.dot(&b) / s } else { 0.0 }
}

/// The stencil of the interior edge between triangles `t0` and `t1`, if they share one.
pub fn stencil(mesh: &Mesh, t0: TriangleId, t1: TriangleId, stiffness: f64) -> Option<Stencil> {
    let a = mesh.triangle(t0)?.vertices;
    let b = mesh.triangle(t1)?.vertices;
    let shared: Vec<VertexId> = a.iter().copied().filter(|v| b.contains(v)).collect();
    if shared.len() != 2 {
        return None;
    }
    let x2 = *a.iter().find(|v| !shared.contains(v))?;
    let x3 = *b.iter().find(|v| !shared.contains(v))?;
    let ids = [shared[0], shared[1], x2, x3];
    let p: Vec<Point3<f64>> = ids
        .iter()
        .map(|&v| mesh.position(v))
        .collect::<Option<_>>()?;
    let e0 = p[1] - p[0];
    let (e1, e2) = (p[2] - p[0], p[3] - p[0]);
    let (e3, e4) = (p[2] - p[1], p[3] - p[1]);
    let (c01, c02) = (cot(e0, e1), cot(e0, e2));
    let (c03, c04) = (cot(-e0, e3), cot(-e0, e4));
    let k = [c03 + c04, c01 + c02, -(c01 + c03), -(c02 + c04)];
    let areas = 0.5 * (e0.cross(&e1).norm() + e0.cross(&e2).norm());
    if !(areas > 0.0) {
        return None;
    }
    let scale = stiffness * 3.0 / areas;
    let bend = (0..4).fold(Vector3::zeros(), |b, i| b + p[i].coords * k[i]);
    let size = e0.norm().max(e1.norm()).max(e2.norm());
    let weight: f64 = k.iter().map(|x| x.abs()).sum();
    // The first triangle's rest frame, as its membrane element takes it: its first edge,
    // the in-plane perpendicular, the normal.
    let c = a
        .map(|v| mesh.position(v))
        .map(|q| q.unwrap_or(Point3::origin()));
    let (d1, d2) = (c[1] - c[0], c[2] - c[0]);
    let normal = d1.cross(&d2).try_normalize(0.0)?;
    let u = d1.normalize();
    let w = normal.cross(&u);
    let rest_bend = (bend.norm() > FLAT_REST_BEND * size * weight)
        .then(|| Vector3::new(u.dot(&bend), w.dot(&bend), normal.dot(&bend)));
    Some(Stencil {
        vertices: ids.map(|v| v.0),
        hessian: STENCIL_PAIRS.map(|(i, j)| scale * k[i] * k[j]),
        weights: k.map(|x| scale * x),
        scale,
        rest_bend,
    })
}
