//! Surface cuts (docs/method.md §1): a cut given as straight pieces between surface
//! points, each within one triangle or along one edge, as a blade's crossing with the
//! surface or a user's surface polyline makes them. The plan takes each piece as an
//! incision segment of its triangle; the triangulation (in each triangle's own rest
//! frame) and the separation are the material-space cut's own.

use rustc_hash::FxHashMap;

use super::places::{Place, xy};
use super::plan::{Plan, PlanPoint};
use crate::mesh::{EdgeId, Mesh, TriangleId, VertexId};

/// What a straight piece of a surface cut runs through.
#[derive(Copy, Clone, Debug, PartialEq)]
pub(crate) enum Within {
    /// The inside of a triangle, from one point of it to another.
    Triangle(TriangleId),
    /// An edge, from one point of it to another (a cut along an existing edge).
    Edge(EdgeId),
}

/// One straight piece of a surface cut.
#[derive(Copy, Clone, Debug, PartialEq)]
pub(crate) struct Piece {
    pub(super) from: Place,
    pub(super) to: Place,
    pub(super) within: Within,
}

/// The triangles a place lies in (a vertex's star, an edge's one or two, the triangle).
pub(super) fn triangles_of(mesh: &Mesh, p: Place) -> Vec<TriangleId> {
    match p {
        Place::Vertex(v) => mesh.triangles_around(v).to_vec(),
        Place::Edge { edge, .. } => {
            let (a, b) = mesh.edge_row(edge).triangles();
            std::iter::once(a).chain(b).collect()
        }
        Place::Inside { triangle, .. } => vec![triangle],
    }
}

/// The edge both places lie on, if any.
pub(super) fn shared_edge(mesh: &Mesh, a: Place, b: Place) -> Option<EdgeId> {
    let on = |p: Place, e: EdgeId| match p {
        Place::Vertex(v) => mesh.edge_row(e).vertices.contains(&v),
        Place::Edge { edge, .. } => edge == e,
        Place::Inside { .. } => false,
    };
    let candidate = match (a, b) {
        (Place::Edge { edge, .. }, _) | (_, Place::Edge { edge, .. }) => Some(edge),
        (Place::Vertex(u), Place::Vertex(v)) => mesh.edge_between(u, v),
        _ => None,
    };
    candidate.filter(|&e| on(a, e) && on(b, e))
}

/// Plan points, each place once.
#[derive(Default)]
struct Points {
    plan: Plan,
    of_vertex: FxHashMap<VertexId, usize>,
    of_edge: FxHashMap<(EdgeId, u64), usize>,
    of_inside: FxHashMap<(TriangleId, [u64; 3]), usize>,
    work_slot: FxHashMap<TriangleId, usize>,
}

impl Points {
    fn work(&mut self, t: TriangleId) -> usize {
        let work = &mut self.plan.work;
        *self.work_slot.entry(t).or_insert_with(|| {
            work.push((t, Default::default()));
            work.len() - 1
        })
    }

    fn point(&mut self, mesh: &Mesh, place: Place) -> usize {
        let next = self.plan.points.len();
        let existing = match place {
            Place::Vertex(v) => *self.of_vertex.entry(v).or_insert(next),
            Place::Edge { edge, s } => *self.of_edge.entry((edge, s.to_bits())).or_insert(next),
            Place::Inside { triangle, bary } => *self
                .of_inside
                .entry((triangle, bary.map(f64::to_bits)))
                .or_insert(next),
        };
        if existing != next {
            return existing;
        }
        let point = match place {
            Place::Vertex(v) => xy(mesh, v),
            Place::Edge { edge, s } => {
                let [a, b] = mesh.edge_row(edge).vertices.map(|v| xy(mesh, v));
                a + (b - a) * s
            }
            Place::Inside { triangle, bary } => {
                let c = mesh.tri(triangle).vertices.map(|v| xy(mesh, v).coords);
                (c[0] * bary[0] + c[1] * bary[1] + c[2] * bary[2]).into()
            }
        };
        self.plan.points.push(PlanPoint { place, point });
        match place {
            Place::Edge { edge, .. } => self.plan.edge_points.entry(edge).or_default().push(next),
            Place::Inside { triangle, .. } => {
                let slot = self.work(triangle);
                self.plan.work[slot].1.interior.push(next);
            }
            Place::Vertex(_) => {}
        }
        next
    }
}

/// Whether the crack may end at this point without opening there: a tip (inside the
/// surface), not on its boundary or an earlier crack.
fn is_tip(mesh: &Mesh, place: Place) -> bool {
    match place {
        Place::Vertex(v) => !mesh.is_on_boundary(v),
        Place::Edge { edge, .. } => mesh.edge_row(edge).triangles().1.is_some(),
        Place::Inside { .. } => true,
    }
}

/// The plan of a surface cut: every piece an incision segment of its triangle (or a
/// stretch along its edge).
pub(crate) fn plan(mesh: &Mesh, pieces: &[Piece]) -> Plan {
    let mut points = Points::default();
    let mut ends: Vec<(usize, usize, Within)> = Vec::with_capacity(pieces.len());
    for piece in pieces {
        let (a, b) = (points.point(mesh, piece.from), points.point(mesh, piece.to));
        if a != b {
            ends.push((a, b, piece.within));
        }
    }
    // A crack of one piece from tip to tip would not open (a tip is never duplicated):
    // it needs a vertex between its tips, as a material-space slit inside one triangle.
    let mut degree = vec![0usize; points.plan.points.len()];
    for &(a, b, _) in &ends {
        degree[a] += 1;
        degree[b] += 1;
    }
    let mut split: Vec<(usize, usize, Within)> = Vec::with_capacity(ends.len());
    for (a, b, within) in ends {
        let (pa, pb) = (points.plan.points[a].place, points.plan.points[b].place);
        let lone = degree[a] == 1 && degree[b] == 1 && is_tip(mesh, pa) && is_tip(mesh, pb);
        let middle = lone.then(|| middle_place(mesh, pa, pb, within)).flatten();
        match middle {
            Some(m) => {
                let m = points.point(mesh, m);
                split.push((a, m, within));
                split.push((m, b, within));
            }
            None => split.push((a, b, within)),
        }
    }
    for (a, b, within) in split {
        match within {
            Within::Triangle(t) => {
                let slot = points.work(t);
                points.plan.work[slot].1.constraints.push((a, b));
            }
            Within::Edge(e) => points.plan.along.push((e, a, b)),
        }
    }
    let mut plan = points.plan;
    plan.work.sort_unstable_by_key(|w| w.0);
    plan
}

/// The place halfway between two places of one triangle (or one edge).
fn middle_place(mesh: &Mesh, a: Place, b: Place, within: Within) -> Option<Place> {
    match within {
        Within::Triangle(t) => {
            let (ba, bb) = (bary_in(mesh, t, a)?, bary_in(mesh, t, b)?);
            let bary = [0, 1, 2].map(|k| 0.5 * (ba[k] + bb[k]));
            Some(Place::Inside { triangle: t, bary })
        }
        Within::Edge(e) => {
            let [v0, _] = mesh.edge_row(e).vertices;
            let s_of = |p: Place| match p {
                Place::Vertex(v) => Some(if v == v0 { 0.0 } else { 1.0 }),
                Place::Edge { s, .. } => Some(s),
                Place::Inside { .. } => None,
            };
            Some(Place::Edge {
                edge: e,
                s: 0.5 * (s_of(a)? + s_of(b)?),
            })
        }
    }
}

/// Barycentric coordinates of a place of triangle `t` over its vertices.
pub(crate) fn bary_in(mesh: &Mesh, t: TriangleId, p: Place) -> Option<[f64; 3]> {
    let v = mesh.tri(t).vertices;
    let mut bary = [0.0; 3];
    match p {
        Place::Vertex(w) => bary[v.iter().position(|&c| c == w)?] = 1.0,
        Place::Edge { edge, s } => {
            let [a, b] = mesh.edge_row(edge).vertices;
            bary[v.iter().position(|&c| c == a)?] = 1.0 - s;
            bary[v.iter().position(|&c| c == b)?] = s;
        }
        Place::Inside { triangle, bary: b } => {
            if triangle != t {
                return None;
            }
            bary = b;
        }
    }
    Some(bary)
}
