//! A walk along the surface between two surface points that share no triangle (a step of
//! a surface polyline): the plane through both points that holds the surface's mean
//! normal there (the plane "of the step") is crossed with the rest surface as a blade
//! is, and the walk follows that crossing from the first point to the second, the
//! shorter way where it closes on itself (around a sphere, a tube), across any crack
//! the plane crosses on the way.

use nalgebra::{Point3, Vector3};
use rustc_hash::FxHashMap;

use super::blade::{Cutting, pieces as crossing};
use super::places::Place;
use super::surface::{Piece, Within, bary_in};
use crate::mesh::Mesh;

/// Whether a walk crosses the cracks the step's plane crosses on its way.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub(crate) enum Cracks {
    /// A user's cut: a path across a crack cuts on beyond it, as a material-space path
    /// does.
    Crossed,
    /// A tear: a crack relieves the stress beyond it, so the walk stays on its side.
    Blocking,
}

/// The plane of a step, unbounded.
#[derive(Copy, Clone, Debug)]
pub(crate) struct StepPlane {
    point: Point3<f64>,
    normal: Vector3<f64>,
}

impl Cutting for StepPlane {
    fn signed_distance(&self, x: &Point3<f64>) -> f64 {
        self.normal.dot(&(x - self.point))
    }
    fn normal(&self) -> Vector3<f64> {
        self.normal
    }
    fn clip(&self, _: &Point3<f64>, _: &Point3<f64>) -> Option<(f64, f64)> {
        Some((0.0, 1.0))
    }
}

/// A place's rest position.
fn position(mesh: &Mesh, p: Place) -> Point3<f64> {
    super::blade::position_in(mesh, mesh.positions(), p)
}

/// The pieces of the walk from `a` to `b` along the surface, crossing cracks as `cracks`
/// says, or `None` when the plane of the step does not join them on the surface (they
/// lie on different pieces, or the surface is folded onto the step's line so that no
/// plane is defined).
pub(crate) fn walk(mesh: &Mesh, a: Place, b: Place, cracks: Cracks) -> Option<Vec<Piece>> {
    let plane = step_plane(mesh, a, b)?;
    let (mut found, _) = crossing(mesh, mesh.positions(), &plane, None);
    // The walk's own ends join the crossing: an inside end splits the piece of its
    // triangle; an end on an edge or at a vertex takes the place of the crossing there.
    for end in [a, b] {
        join_end(mesh, &mut found, end);
    }
    // The shortest chain of pieces from `a` to `b` (Dijkstra over the pieces' ends,
    // lengths in rest space).
    let mut nodes: FxHashMap<super::places::PlaceKey, usize> = FxHashMap::default();
    let mut places: Vec<Place> = Vec::new();
    let mut node = |p: Place, places: &mut Vec<Place>| {
        *nodes
            .entry(super::places::place_key(&p))
            .or_insert_with(|| {
                places.push(p);
                places.len() - 1
            })
    };
    let mut adjacent: Vec<Vec<(usize, usize)>> = Vec::new();
    for (k, piece) in found.iter().enumerate() {
        let (i, j) = (node(piece.from, &mut places), node(piece.to, &mut places));
        adjacent.resize(places.len(), Vec::new());
        adjacent[i].push((j, k));
        adjacent[j].push((i, k));
    }
    let (start, goal) = (node(a, &mut places), node(b, &mut places));
    adjacent.resize(places.len(), Vec::new());
    if cracks == Cracks::Crossed {
        link_across_cracks(mesh, &places, &mut adjacent);
    }
    let length = |k: usize| {
        if k == ACROSS_A_CRACK {
            return 0.0;
        }
        (position(mesh, found[k].to) - position(mesh, found[k].from)).norm()
    };
    let mut best = vec![f64::INFINITY; places.len()];
    let mut via: Vec<Option<(usize, usize)>> = vec![None; places.len()];
    best[start] = 0.0;
    // Distances are non-negative and finite: their bits order as the numbers do.
    let mut queue = std::collections::BinaryHeap::new();
    queue.push(std::cmp::Reverse((0u64, start)));
    while let Some(std::cmp::Reverse((bits, u))) = queue.pop() {
        let d = f64::from_bits(bits);
        if d > best[u] {
            continue;
        }
        if u == goal {
            break;
        }
        for &(w, k) in &adjacent[u] {
            let next = d + length(k);
            if next < best[w] {
                best[w] = next;
                via[w] = Some((u, k));
                queue.push(std::cmp::Reverse((next.to_bits(), w)));
            }
        }
    }
    if !best[goal].is_finite() {
        return None;
    }
    let mut chain = Vec::new();
    let mut at = goal;
    while let Some((from, k)) = via[at] {
        if k != ACROSS_A_CRACK {
            chain.push(Piece {
                from: places[from],
                to: places[at],
                within: found[k].within,
            });
        }
        at = from;
    }
    chain.reverse();
    Some(chain)
}

/// The piece index of a step from one side of a crack to the other: no piece, no length.
const ACROSS_A_CRACK: usize = usize::MAX;

/// Two places this close, relative to `1 + |p|`, are one place of the rest surface (a
/// crack's two sides: copies of a vertex, or points of twin edges an ulp apart).
const SAME_PLACE: f64 = 1e-12;

/// Join the walk's places that are one place of the rest surface on two sides of a
/// crack, so the walk crosses a crack as the step's plane does (a path in material space
/// crosses cracks too). Without it, the only way from one side to the other runs round
/// the far side of the surface (round a tube, slit across the step, the walk cut all of
/// it but the step).
fn link_across_cracks(mesh: &Mesh, places: &[Place], adjacent: &mut [Vec<(usize, usize)>]) {
    let at: Vec<Point3<f64>> = places.iter().map(|&p| position(mesh, p)).collect();
    let mut order: Vec<usize> = (0..places.len()).collect();
    order.sort_by(|&i, &j| at[i].x.total_cmp(&at[j].x).then(i.cmp(&j)));
    for (k, &i) in order.iter().enumerate() {
        let near = SAME_PLACE * (1.0 + at[i].coords.norm());
        for &j in order[k + 1..]
            .iter()
            .take_while(|&&j| at[j].x - at[i].x <= near)
        {
            if (at[j] - at[i]).norm() <= near {
                adjacent[i].push((j, ACROSS_A_CRACK));
                adjacent[j].push((i, ACROSS_A_CRACK));
            }
        }
    }
}

/// The mean of the surface's normals at a step's two points shorter than this, relative
/// to the sum of their lengths, holds no direction: the normals are opposite (points
/// facing away from each other across a tube or a sphere), and the plane rounding would
/// pick is no plane the step asks for.
const OPPOSITE_NORMALS: f64 = 1e-6;

/// The plane of the step from `a` to `b`: through both, holding the mean of the
/// surface's normals at them (of the triangles holding each), so it stands across the
/// surface; `None` where the surface is folded onto the step's line or its normals at
/// the two points are opposite.
pub(crate) fn step_plane(mesh: &Mesh, a: Place, b: Place) -> Option<StepPlane> {
    let (pa, pb) = (position(mesh, a), position(mesh, b));
    let normal_of = |p: Place| {
        super::surface::triangles_of(mesh, p)
            .iter()
            .fold(Vector3::zeros(), |n, &t| {
                let c = mesh.tri(t).vertices.map(|v| mesh.positions()[v.index()]);
                n + (c[1] - c[0]).cross(&(c[2] - c[0])).normalize()
            })
    };
    let (at_a, at_b) = (normal_of(a), normal_of(b));
    let sum = at_a + at_b;
    if !(sum.norm() > OPPOSITE_NORMALS * (at_a.norm() + at_b.norm())) {
        return None;
    }
    let mean = sum.try_normalize(0.0)?;
    let normal = (pb - pa).cross(&mean).try_normalize(0.0)?;
    Some(StepPlane { point: pa, normal })
}

/// Make `end` (a point of the step's plane) an end of the crossing's pieces.
fn join_end(mesh: &Mesh, pieces: &mut Vec<Piece>, end: Place) {
    match end {
        Place::Inside { triangle, bary } => {
            // Split the piece of its triangle at it.
            let Some(k) = pieces
                .iter()
                .position(|p| p.within == Within::Triangle(triangle))
            else {
                return;
            };
            let piece = pieces[k];
            if bary_in(mesh, triangle, piece.from).is_none() || bary.iter().any(|&c| c <= 0.0) {
                return;
            }
            pieces[k].to = end;
            pieces.push(Piece {
                from: end,
                to: piece.to,
                within: piece.within,
            });
        }
        Place::Edge { edge, s } => {
            // The crossing of that edge is this point, to rounding.
            for p in pieces.iter_mut() {
                for q in [&mut p.from, &mut p.to] {
                    if let Place::Edge { edge: e, s: t } = *q
                        && e == edge
                        && (t - s).abs() < 1e-9
                    {
                        *q = end;
                    }
                }
            }
        }
        Place::Vertex(_) => {}
    }
}
