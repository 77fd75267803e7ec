//! A blade's crossing with the surface (docs/method.md §1): the signed distances of the
//! vertices from its plane, in the positions the cut is made in (the current, deformed
//! ones in a simulation); an edge whose ends lie on opposite sides is crossed at the
//! parameter where the distance vanishes, the same parameter in the rest shape. Inside
//! each crossed triangle the crossing is the straight piece between its two edge points
//! (or a vertex on the plane and the opposite edge's point), clipped to the disc of a
//! bounded blade, where the clipped end is a tip inside the triangle.

use nalgebra::Point3;

use super::places::{NEAR_EDGE_POINT, Place};
use super::surface::{Piece, Within, bary_in};
use crate::curve::Blade;
use crate::mesh::{Mesh, TriangleId, VertexId};

/// A vertex nearer the plane than this fraction of its shortest edge is on it: a
/// crossing that close to a vertex would stand beside it on the crack and make a
/// triangle no bisection mends (the material-space cut's own merge of a crossing into a
/// vertex, `VERTEX_MERGE_OF_EDGE`).
const ON_PLANE_OF_EDGE: f64 = 1e-3;

/// A clipped end within this fraction of its piece from the piece's own end is that end:
/// a tip so near an edge would make a sliver beside it.
const CLIP_MERGE: f64 = 1e-3;

/// A surface that cuts: a plane with a signed distance, bounded by a clip of the straight
/// pieces on it (a blade's disc, a screen stroke's wedge).
pub(crate) trait Cutting {
    /// Signed distance from the cutting plane.
    fn signed_distance(&self, x: &Point3<f64>) -> f64;
    /// The cutting plane's normal (the gradient of the signed distance).
    fn normal(&self) -> nalgebra::Vector3<f64>;
    /// The part `t0 <= t1` of the segment from `a` to `b` (on the plane) that is cut.
    fn clip(&self, a: &Point3<f64>, b: &Point3<f64>) -> Option<(f64, f64)>;
}

impl Cutting for Blade {
    fn signed_distance(&self, x: &Point3<f64>) -> f64 {
        Blade::signed_distance(self, x)
    }
    fn normal(&self) -> nalgebra::Vector3<f64> {
        Blade::normal(self)
    }
    fn clip(&self, a: &Point3<f64>, b: &Point3<f64>) -> Option<(f64, f64)> {
        Blade::clip(self, a, b)
    }
}

impl Cutting for crate::curve::Wedge {
    fn signed_distance(&self, x: &Point3<f64>) -> f64 {
        crate::curve::Wedge::signed_distance(self, x)
    }
    fn normal(&self) -> nalgebra::Vector3<f64> {
        crate::curve::Wedge::normal(self)
    }
    fn clip(&self, a: &Point3<f64>, b: &Point3<f64>) -> Option<(f64, f64)> {
        crate::curve::Wedge::clip(self, a, b)
    }
}

/// Where two cuts' pieces meet inside a triangle (the joint of two chords of a stroke,
/// each clipped there by its own plane), their ends closer than this in barycentric
/// coordinates are one point: the two clips differ by rounding, or one was taken as its
/// piece's end ([`CLIP_MERGE`]), or one runs along an edge taken to lie in its plane,
/// which may stand [`ON_PLANE_OF_EDGE`] of an edge off it, a few times that in
/// barycentric coordinates (a triangle's heights are fractions of its edges). At the
/// bare clip merge, a joint beside such an edge on a torus left the crack two tips
/// 0.0021 apart there, and slivers of aspect ratio 420.
const JOINT_MERGE: f64 = 2.0 * CLIP_MERGE + 4.0 * ON_PLANE_OF_EDGE;

/// Join the ends of pieces that meet (the joint of two chords of a stroke, where each
/// chord's wedge clips the surface by its own planes): two ends within [`JOINT_MERGE`] of
/// each other in a triangle's barycentric coordinates become one, the one more on the
/// boundary (a vertex before an edge point before an inside point), so the crack stays
/// connected through the joint. Only where the kept end lies wherever the dropped one is
/// used: an inside point joins any point of its triangle, an edge point another point
/// of its edge or one of its ends.
pub(crate) fn join_pieces(mesh: &Mesh, pieces: &mut Vec<Piece>) {
    let rank = |p: &Place| match p {
        Place::Vertex(_) => 0,
        Place::Edge { .. } => 1,
        Place::Inside { .. } => 2,
    };
    let mut by_triangle: rustc_hash::FxHashMap<TriangleId, Vec<Place>> = Default::default();
    for piece in pieces.iter() {
        let triangles: Vec<TriangleId> = match piece.within {
            super::surface::Within::Triangle(t) => vec![t],
            super::surface::Within::Edge(e) => {
                let (a, b) = mesh.edge_row(e).triangles();
                std::iter::once(a).chain(b).collect()
            }
        };
        for t in triangles {
            let list = by_triangle.entry(t).or_default();
            for p in [piece.from, piece.to] {
                if !list.contains(&p) {
                    list.push(p);
                }
            }
        }
    }
    let may_become = |from: &Place, to: &Place| match (from, to) {
        (Place::Inside { .. }, _) => true,
        (Place::Edge { edge, .. }, Place::Edge { edge: other, .. }) => edge == other,
        (Place::Edge { edge, .. }, Place::Vertex(v)) => mesh.edge_row(*edge).vertices.contains(v),
        _ => false,
    };
    let key = super::places::place_key;
    let mut becomes: rustc_hash::FxHashMap<super::places::PlaceKey, Place> = Default::default();
    let mut triangles: Vec<&TriangleId> = by_triangle.keys().collect();
    triangles.sort_unstable();
    for t in triangles {
        let mut list = by_triangle[t].clone();
        list.sort_by_key(rank);
        for (i, p) in list.iter().enumerate() {
            if becomes.contains_key(&key(p)) {
                continue;
            }
            let Some(bp) = bary_in(mesh, *t, *p) else {
                continue;
            };
            let target = list[..i].iter().find(|q| {
                rank(q) <= rank(p)
                    && may_become(p, q)
                    && !becomes.contains_key(&key(q))
                    && bary_in(mesh, *t, **q)
                        .is_some_and(|bq| (0..3).all(|k| (bq[k] - bp[k]).abs() < JOINT_MERGE))
            });
            if let Some(q) = target {
                becomes.insert(key(p), *q);
            }
        }
    }
    if becomes.is_empty() {
        return;
    }
    for piece in pieces.iter_mut() {
        for end in [&mut piece.from, &mut piece.to] {
            if let Some(q) = becomes.get(&key(end)) {
                *end = *q;
            }
        }
    }
    pieces.retain(|p| p.from != p.to);
}

/// The cut's crossing with the surface of `mesh` in positions `x`: the straight pieces
/// and their largest distance from the plane (the crack's deviation). Only the
/// `candidates` are looked at when given (the triangles a stroke's chord passes over),
/// every triangle otherwise.
pub(crate) fn pieces(
    mesh: &Mesh,
    x: &[Point3<f64>],
    blade: &dyn Cutting,
    candidates: Option<&[TriangleId]>,
) -> (Vec<Piece>, f64) {
    let all: Vec<TriangleId>;
    let candidates = match candidates {
        Some(c) => c,
        None => {
            all = (0..mesh.triangle_count())
                .map(TriangleId::from_index)
                .collect();
            &all
        }
    };
    // Each vertex of a candidate: its signed distance and side (0 on the plane: nearer
    // than a fraction of its shortest edge, judged by the vertex's own scale).
    let classify = |v: VertexId| -> (f64, i8) {
        let d = blade.signed_distance(&x[v.index()]);
        let shortest = mesh
            .triangles_around(v)
            .iter()
            .flat_map(|&s| mesh.tri(s).vertices)
            .filter(|&w| w != v)
            .map(|w| (x[w.index()] - x[v.index()]).norm())
            .fold(f64::INFINITY, f64::min);
        let side = if d.abs() <= ON_PLANE_OF_EDGE * shortest {
            0
        } else if d > 0.0 {
            1
        } else {
            -1
        };
        (d, side)
    };
    let mut sides: rustc_hash::FxHashMap<u32, (f64, i8)> = Default::default();
    sides.reserve(2 * candidates.len());
    for &t in candidates {
        for v in mesh.tri(t).vertices {
            sides.entry(v.0).or_insert_with(|| classify(v));
        }
    }
    // A vertex outside the candidates (across an edge on the plane) is judged alike.
    let side_of = |v: VertexId| -> i8 { sides.get(&v.0).map_or_else(|| classify(v).1, |s| s.1) };
    let distance = |v: usize| sides.get(&(v as u32)).map_or(0.0, |s| s.0);
    let place_at = |p: Place| position_in(mesh, x, p);
    let crossing = |t: TriangleId, k: usize| -> Place {
        let e = mesh.tri(t).edges[k];
        let [a, b] = mesh.edge_row(e).vertices.map(|v| v.index());
        Place::Edge {
            edge: e,
            s: distance(a) / (distance(a) - distance(b)),
        }
    };
    let mut found = Vec::new();
    for &t in candidates {
        let tri = mesh.tri(t);
        let s = tri.vertices.map(side_of);
        let zeros: Vec<usize> = (0..3).filter(|&k| s[k] == 0).collect();
        let straddles = s.contains(&1) && s.contains(&-1);
        let piece = match (zeros.len(), straddles) {
            // Two edges crossed: edge k joins corners k and k + 1.
            (0, true) => {
                let crossed: Vec<usize> = (0..3).filter(|&k| s[k] != s[(k + 1) % 3]).collect();
                Some((
                    crossing(t, crossed[0]),
                    crossing(t, crossed[1]),
                    Within::Triangle(t),
                ))
            }
            // Through a vertex and the opposite edge (edge k + 1 is opposite corner k).
            (1, true) => {
                let k = zeros[0];
                Some((
                    Place::Vertex(tri.vertices[k]),
                    crossing(t, (k + 1) % 3),
                    Within::Triangle(t),
                ))
            }
            // An edge on the plane: a cut along it when its two triangles lie on
            // opposite sides, listed once, from the triangle on the positive side.
            (2, false) => {
                let third = (0..3)
                    .find(|&k| s[k] != 0)
                    .expect("one corner off the plane");
                let k = (third + 1) % 3;
                let e = tri.edges[k];
                let other = mesh.edge_row(e).other_triangle(t).and_then(|o| {
                    let ov = mesh.tri(o).vertices;
                    ov.iter()
                        .find(|v| !mesh.edge_row(e).vertices.contains(v))
                        .copied()
                });
                match other {
                    Some(w) if s[third] == 1 && side_of(w) == -1 => Some((
                        Place::Vertex(tri.vertices[k]),
                        Place::Vertex(tri.vertices[(k + 1) % 3]),
                        Within::Edge(e),
                    )),
                    _ => None,
                }
            }
            // Off the plane, touching it at a vertex, or lying in it: no cut.
            _ => None,
        };
        let Some((from, to, within)) = piece else {
            continue;
        };
        let (a, b) = (place_at(from), place_at(to));
        let Some((t0, t1)) = blade.clip(&a, &b) else {
            continue;
        };
        let clipped = |u: f64| -> Place {
            if u <= CLIP_MERGE {
                return from;
            }
            if u >= 1.0 - CLIP_MERGE {
                return to;
            }
            match within {
                Within::Triangle(t) => {
                    let (ba, bb) = (
                        bary_in(mesh, t, from).expect("a place of t"),
                        bary_in(mesh, t, to).expect("a place of t"),
                    );
                    let bary = [0, 1, 2].map(|k| ba[k] + (bb[k] - ba[k]) * u);
                    if bary.iter().any(|&c| c < NEAR_EDGE_POINT) {
                        // A tip a hair from the boundary is the piece's end nearer it.
                        return if u < 0.5 { from } else { to };
                    }
                    Place::Inside { triangle: t, bary }
                }
                Within::Edge(e) => {
                    let [v0, _] = mesh.edge_row(e).vertices;
                    let s_of = |p: Place| match p {
                        Place::Vertex(v) if v == v0 => 0.0,
                        _ => 1.0,
                    };
                    let (sa, sb) = (s_of(from), s_of(to));
                    Place::Edge {
                        edge: e,
                        s: sa + (sb - sa) * u,
                    }
                }
            }
        };
        let (p, q) = (clipped(t0), clipped(t1));
        if p != q {
            found.push(Piece {
                from: p,
                to: q,
                within,
            });
        }
    }
    let deviation = found
        .iter()
        .flat_map(|piece| [piece.from, piece.to])
        .map(|p| blade.signed_distance(&place_at(p)).abs())
        .fold(0.0, f64::max);
    (found, deviation)
}

/// A stroke's crossing with the surface: every wedge's pieces, joined where neighbouring
/// wedges meet; the deviation is the largest distance from a wedge's plane.
pub(crate) fn stroke_pieces(
    mesh: &Mesh,
    x: &[Point3<f64>],
    wedges: &[crate::curve::Wedge],
    candidates: &dyn Fn(usize) -> Vec<TriangleId>,
) -> (Vec<Piece>, f64) {
    let mut all = Vec::new();
    let mut deviation = 0.0f64;
    for (k, w) in wedges.iter().enumerate() {
        let (found, d) = pieces(mesh, x, w, Some(&candidates(k)));
        all.extend(found);
        deviation = deviation.max(d);
    }
    join_pieces(mesh, &mut all);
    (all, deviation)
}

/// The middle of a piece in positions `x`.
pub(crate) fn midpoint(mesh: &Mesh, x: &[Point3<f64>], piece: &Piece) -> Point3<f64> {
    nalgebra::center(
        &position_in(mesh, x, piece.from),
        &position_in(mesh, x, piece.to),
    )
}

/// Where a place is for vertex positions `x` (rest or current).
pub(crate) fn position_in(mesh: &Mesh, x: &[Point3<f64>], p: Place) -> Point3<f64> {
    match p {
        Place::Vertex(v) => x[v.index()],
        Place::Edge { edge, s } => {
            let [a, b] = mesh.edge_row(edge).vertices.map(|v| x[v.index()]);
            a + (b - a) * s
        }
        Place::Inside { triangle, bary } => {
            let c = mesh.tri(triangle).vertices.map(|v| x[v.index()].coords);
            Point3::from(c[0] * bary[0] + c[1] * bary[1] + c[2] * bary[2])
        }
    }
}
