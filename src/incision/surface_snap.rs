//! Node snapping for surface cuts (docs/method.md §1): a crossing within a fraction of
//! its edge from a vertex slides that vertex along the edge onto the cut, in the rest
//! shape and in the positions the cut is made in alike (the same edge parameter in both,
//! and in the texture coordinates), so no sliver is left beside it; the crossing is then
//! found again. Each source says which vertices may move: a blade's, a stroke chord's or
//! a surface polyline's step's plane takes flat stars, and curved ones when the cut's
//! options allow it ([`PlaneSnap::curved_stars`]: the star's triangles turn, and the
//! vertex is lifted off its star within the plane to keep its area, `Keep::OnPlane`);
//! a texture-space path takes flat stars (a
//! texture that is not one affine map of the star is interpolated anew inside it), and
//! curved ones as a plane does, lifted along a star triangle's normal alone so its
//! texture coordinate stays on the path (`Keep::AlongNormal`). An outline vertex slides
//! along the outline only
//! (`Mesh::slide_vertex_along_edge`).

use nalgebra::{Point3, Vector3};

use super::blade::{Cutting, pieces};
use super::places::Place;
use super::snap::Snapped;
use super::surface::Piece;
use crate::curve::Blade;
use crate::mesh::{Keep, Mesh, MovedVertex, VertexId};

/// How far a crossing reaches for a vertex to move onto the cut, and whether a curved
/// star's vertex may move onto a plane.
#[derive(Copy, Clone, Debug)]
pub(crate) struct PlaneSnap {
    /// A crossing this fraction of its edge or nearer an end moves that end; 0: none.
    pub fraction: f64,
    /// Whether a vertex whose star is curved may move (`CutOptions::snap_curved_stars`).
    pub curved_stars: bool,
}

/// Snap, then cross: the pieces, their distance from the plane, and the vertices moved.
pub(super) fn snap_and_cross(
    mesh: &mut Mesh,
    x: &[Point3<f64>],
    blade: &Blade,
    snap: PlaneSnap,
    fixed: &[VertexId],
) -> (Vec<Piece>, f64, Vec<Snapped>) {
    snap_and_cross_by(
        mesh,
        x,
        snap,
        fixed,
        CutBy {
            cross: &|mesh, x, _| pieces(mesh, x, blade, None),
            admits: &|mesh, x, v, _, moved| plane_admits(mesh, x, v, moved, blade, snap),
            offset: &|x, v| Some(blade.signed_distance(&x[v.index()])),
            normal: &|_| Some(blade.normal()),
        },
    )
}

/// What a crossing is found by, in some positions, for [`snap_and_cross_by`]: given the
/// vertices moved onto the cut so far (their stars may now be crossed), the pieces and
/// their largest distance from the cut.
pub(super) type Crossing<'a> = &'a dyn Fn(&Mesh, &[Point3<f64>], &[VertexId]) -> (Vec<Piece>, f64);

/// Whether a cut's source lets vertex `v` move to `target` (a crossing on one of its
/// edges), given the positions cut in and which vertices have moved onto the cut so far.
pub(super) type Admits<'a> =
    &'a dyn Fn(&Mesh, &[Point3<f64>], VertexId, Point3<f64>, &dyn Fn(VertexId) -> bool) -> bool;

/// A vertex's signed distance from the cut in some positions, where the cut has one (a
/// plane's); `None` where it has none (a texture-space path), so a vertex the crossing
/// merged into stays where it is.
pub(super) type Offset<'a> = &'a dyn Fn(&[Point3<f64>], VertexId) -> Option<f64>;

/// The normal of the cut's plane at a crossing, where the cut is a plane there (a
/// blade's, a stroke chord's, a polyline step's); `None` where it is none (a
/// texture-space path). A curved star's move keeps its area by a lift within that plane.
pub(super) type PlaneAt<'a> = &'a dyn Fn(&Point3<f64>) -> Option<Vector3<f64>>;

/// What [`snap_and_cross_by`] knows of a cut: how it is crossed, which vertices it lets
/// move, how far a vertex is from it, and its plane at a crossing.
pub(super) struct CutBy<'a> {
    pub cross: Crossing<'a>,
    pub admits: Admits<'a>,
    pub offset: Offset<'a>,
    pub normal: PlaneAt<'a>,
}

/// [`snap_and_cross`] for any cut ([`CutBy`]): `cross` finds the crossing, and `admits` says which
/// of the vertices near it may move onto it (besides the checks every move passes: not
/// fixed, not twice, no fold); the moves slide along the crossed edges. A vertex the
/// crossing passes through without lying on the cut (nearer it than a thousandth of its
/// shortest edge, `offset` away) slides along its edge to the nearest crossing beyond
/// it, onto the cut, by the same rules.
pub(super) fn snap_and_cross_by(
    mesh: &mut Mesh,
    x: &[Point3<f64>],
    snap: PlaneSnap,
    fixed: &[VertexId],
    by: CutBy,
) -> (Vec<Piece>, f64, Vec<Snapped>) {
    let CutBy {
        cross,
        admits,
        offset,
        normal,
    } = by;
    let (found, deviation) = cross(mesh, x, &[]);
    let snap_fraction = snap.fraction;
    if !(snap_fraction > 0.0) {
        return (found, deviation, Vec::new());
    }
    let mut moved_x: Vec<Point3<f64>> = Vec::new();
    let mut snapped: Vec<Snapped> = Vec::new();
    for piece in &found {
        for end in [piece.from, piece.to] {
            let positions = if moved_x.is_empty() { x } else { &moved_x[..] };
            let Some((v, w, t)) = slide_onto_the_cut(mesh, positions, end, snap_fraction, offset)
            else {
                continue;
            };
            // Not twice, and not along an edge whose other end already moved onto the
            // blade (the edge's fraction was found before that move).
            if fixed.binary_search(&v).is_ok()
                || snapped.iter().any(|m| m.vertex == v || m.vertex == w)
            {
                continue;
            }
            let target = positions[v.index()] + (positions[w.index()] - positions[v.index()]) * t;
            let moved = |u: VertexId| snapped.iter().any(|m| m.vertex == u);
            if !admits(mesh, positions, v, target, &moved) {
                continue;
            }
            if folds_in(mesh, positions, v, target) {
                continue;
            }
            let (position, uv) = (mesh.positions()[v.index()], mesh.vertex_texture(v));
            // A curved star's move keeps its area, lifted within the cut's plane (in the
            // positions cut in) or, on a texture-space path, along the normal.
            let keep = match normal(&target) {
                Some(normal) => Keep::OnPlane {
                    x: positions,
                    normal,
                },
                None => Keep::AlongNormal,
            };
            let curved = snap.curved_stars.then_some(keep);
            if let Ok(kept) = mesh.slide_vertex_along_edge(v, w, t, curved) {
                let move_ = MovedVertex {
                    id: v,
                    corners: kept.corners,
                    bary: kept.bary,
                    normal_offset: kept.normal_offset,
                };
                // Where the positions cut in carry a lifted move; a move along the
                // edge is exactly the crossing.
                let along = kept.normal_offset == 0.0
                    && kept.corners.iter().zip(kept.bary).all(|(&c, b)| {
                        b == match c {
                            c if c == v => 1.0 - t,
                            c if c == w => t,
                            _ => 0.0,
                        }
                    });
                let at = if along {
                    target
                } else {
                    move_.carried(positions).unwrap_or(target)
                };
                if moved_x.is_empty() {
                    moved_x = x.to_vec();
                }
                moved_x[v.index()] = at;
                snapped.push(Snapped {
                    vertex: v,
                    position,
                    uv,
                    corners: kept.corners,
                    bary: kept.bary,
                    normal_offset: kept.normal_offset,
                    on_path: None,
                });
            }
        }
    }
    if snapped.is_empty() {
        return (found, deviation, snapped);
    }
    let moved: Vec<VertexId> = snapped.iter().map(|m| m.vertex).collect();
    let (found, deviation) = cross(mesh, &moved_x, &moved);
    (found, deviation, snapped)
}

/// Undo the move of every vertex in `snapped` that the crack `found` passes through and
/// also crosses one of its own edges nearer than the crossing it moved for (a fraction
/// `t` of its edge: the barycentric weight its move gave the edge's other end): the path
/// runs on along that edge (a texture-space curve tangent to it there), and the short
/// crack edge between the two would stay, the vertex being unable to move twice; and
/// of every later move of a curved star beside an undone one (it kept its star's area
/// with that neighbour moved). Returns whether any move was undone (the crossing must then be
/// found again).
pub(super) fn undo_moves_recrossed_nearer(
    mesh: &mut Mesh,
    snapped: &mut Vec<Snapped>,
    found: &[Piece],
) -> bool {
    let moved_for = |m: &Snapped| {
        let k = m.corners.iter().position(|&c| c == m.vertex).unwrap_or(0);
        1.0 - m.bary[k]
    };
    // In one pass over the crack: the vertices it passes through, and for each end of a
    // crossed edge the crossing's nearest fraction from it.
    let mut through: rustc_hash::FxHashSet<VertexId> = Default::default();
    let mut nearest: rustc_hash::FxHashMap<VertexId, f64> = Default::default();
    for end in found.iter().flat_map(|p| [p.from, p.to]) {
        match end {
            Place::Vertex(v) => {
                through.insert(v);
            }
            Place::Edge { edge, s } => {
                let [a, b] = mesh.edge_row(edge).vertices;
                for (v, f) in [(a, s), (b, 1.0 - s)] {
                    let at = nearest.entry(v).or_insert(f);
                    *at = at.min(f);
                }
            }
            Place::Inside { .. } => {}
        }
    }
    let before = snapped.len();
    let recrossed = |m: &Snapped| {
        nearest
            .get(&m.vertex)
            .copied()
            .filter(|_| through.contains(&m.vertex))
            .is_some_and(|f| f < moved_for(m))
    };
    // A later curved star's move next to an undone one is undone too: it kept its
    // star's area with its neighbours where they then were, and a neighbour's return
    // would change it.
    let mut undo: Vec<bool> = snapped.iter().map(recrossed).collect();
    for j in 0..snapped.len() {
        // A flat star's move keeps its area wherever its neighbours are.
        if !undo[j] && !mesh.star_is_flat(snapped[j].vertex) {
            let neighbours = mesh.vertex_neighbours(snapped[j].vertex);
            undo[j] = (0..j).any(|i| undo[i] && neighbours.contains(&snapped[i].vertex));
        }
    }
    let mut kept = Vec::with_capacity(before);
    // Newest first, as the moves are undone in reverse.
    for (m, undone) in std::mem::take(snapped).into_iter().zip(undo).rev() {
        if undone {
            mesh.restore_vertex_texture(m.vertex, m.position, m.uv.as_ref());
        } else {
            kept.push(m);
        }
    }
    kept.reverse();
    *snapped = kept;
    snapped.len() < before
}

/// The slide that would put piece end `end` on a vertex on the cut: `(v, w, t)`, vertex
/// `v` the fraction `t` of the way to `w`. An end on an edge within `fraction` of a
/// vertex moves that vertex along the edge; an end at a vertex off the cut (the
/// crossing merged into it) moves it along the edge to the neighbour beyond the cut
/// whose crossing is nearest, when that crossing lies within `fraction`.
fn slide_onto_the_cut(
    mesh: &Mesh,
    x: &[Point3<f64>],
    end: Place,
    fraction: f64,
    offset: Offset,
) -> Option<(VertexId, VertexId, f64)> {
    match end {
        Place::Edge { edge, s } => {
            let [a, b] = mesh.edge_row(edge).vertices;
            if s < fraction {
                Some((a, b, s))
            } else if s > 1.0 - fraction {
                Some((b, a, 1.0 - s))
            } else {
                None
            }
        }
        Place::Vertex(v) => {
            let d = offset(x, v).filter(|&d| d != 0.0)?;
            mesh.triangles_around(v)
                .iter()
                .flat_map(|&t| mesh.tri(t).vertices)
                .filter(|&w| w != v)
                .filter_map(|w| {
                    let e = offset(x, w)?;
                    // Beyond the cut: the edge crosses it the fraction d / (d - e) along.
                    (e * d < 0.0).then(|| (w, d / (d - e)))
                })
                .filter(|&(_, t)| t < fraction)
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .map(|(w, t)| (v, w, t))
        }
        _ => None,
    }
}

/// Whether a piece of `found` ends on an edge within `fraction` of one of its ends: a
/// vertex snapping could move.
pub(super) fn reaches_a_vertex<'a>(
    found: impl IntoIterator<Item = &'a Piece>,
    fraction: f64,
) -> bool {
    found
        .into_iter()
        .flat_map(|p| [p.from, p.to])
        .any(|end| matches!(end, Place::Edge { s, .. } if s < fraction || s > 1.0 - fraction))
}

/// Whether a plane (a blade's, a stroke chord's) lets `v` move onto it: no star triangle
/// comes to lie in the plane, and a curved star (when `snap` lets curved stars move at
/// all) keeps the pieces the cut makes.
pub(super) fn plane_admits(
    mesh: &Mesh,
    x: &[Point3<f64>],
    v: VertexId,
    moved: &dyn Fn(VertexId) -> bool,
    plane: &dyn Cutting,
    snap: PlaneSnap,
) -> bool {
    let on_plane = |u: VertexId| moved(u) || plane.signed_distance(&x[u.index()]) == 0.0;
    if lays_a_triangle_on_the_blade(mesh, v, &on_plane) {
        return false;
    }
    // An outline vertex moves along a bent outline only when curved stars may, and
    // then, as a curved star's, it could cut off less than the cut was to (a cap of a
    // disc's rim); a plane cannot cross both edges of a straight outline.
    let bends = snap.curved_stars && (!mesh.star_is_flat(v) || mesh.outline_bends_at(v));
    !bends || !could_change_the_pieces(mesh, x, plane, v, snap.fraction, &on_plane)
}

/// Whether moving `v` onto the blade would lay a star triangle in the blade's plane (its
/// two other corners are on the blade already): no crossing runs through such a
/// triangle, and the crack could not go round it.
fn lays_a_triangle_on_the_blade(
    mesh: &Mesh,
    v: VertexId,
    on_blade: &dyn Fn(VertexId) -> bool,
) -> bool {
    mesh.triangles_around(v).iter().any(|&t| {
        mesh.tri(t)
            .vertices
            .iter()
            .filter(|&&u| u != v)
            .all(|&u| on_blade(u))
    })
}

/// Whether moving curved-star vertex `v` onto the blade could change the pieces the cut
/// makes. It could unless the neighbours on its side (not counting those already moved
/// onto the blade, `on_blade`) form one run around it (along its open fan, for a vertex
/// of the outline), so the part of the surface on its side keeps its connections
/// without `v`, and one of them is out of snapping's
/// reach (no crossing on its edges within `fraction` of it), so stays there whatever
/// else moves. Moving every vertex of a cap, or of a ridge narrower than the reach, onto
/// the plane would leave the plane touching the surface where the cut was to cut a
/// piece off; moving a saddle's vertex would part what only it joined.
fn could_change_the_pieces(
    mesh: &Mesh,
    x: &[Point3<f64>],
    blade: &dyn Cutting,
    v: VertexId,
    fraction: f64,
    on_blade: &dyn Fn(VertexId) -> bool,
) -> bool {
    let distance = |u: VertexId| blade.signed_distance(&x[u.index()]);
    let side = distance(v);
    let on_its_side = |u: VertexId| !on_blade(u) && distance(u) * side > 0.0;
    // The link of v as directed edges, each star triangle's two other corners in order.
    let link = |u: VertexId| {
        mesh.triangles_around(u).iter().map(move |&t| {
            let c = mesh.tri(t).vertices;
            let k = c.iter().position(|&w| w == u).unwrap_or(0);
            (c[(k + 1) % 3], c[(k + 2) % 3])
        })
    };
    // A run starts where the link enters its side; on the outline the link is open,
    // and a run may start at its first vertex (one that follows no other).
    let entered = link(v)
        .filter(|&(a, b)| !on_its_side(a) && on_its_side(b))
        .count();
    let opens_on_its_side = link(v).any(|(a, _)| on_its_side(a) && !link(v).any(|(_, b)| b == a));
    let runs = entered + usize::from(opens_on_its_side);

    let out_of_reach = |u: VertexId| {
        let d = distance(u);
        link(u).all(|(w, _)| {
            let e = distance(w);
            // A crossing on edge u-w lies the fraction d / (d - e) of the way from u.
            e * d > 0.0 || d / (d - e) >= fraction
        })
    };
    // Every vertex of the link, the last of an open fan's too (it starts no link edge).
    runs != 1
        || !link(v)
            .flat_map(|(a, b)| [a, b])
            .any(|u| on_its_side(u) && out_of_reach(u))
}

/// Whether moving vertex `v` to `target` in positions `x` would turn a triangle of its
/// star over there (the cut's positions need not be flat where the rest star is).
fn folds_in(mesh: &Mesh, x: &[Point3<f64>], v: VertexId, target: Point3<f64>) -> bool {
    mesh.triangles_around(v).iter().any(|&t| {
        let c = mesh.tri(t).vertices.map(|u| x[u.index()]);
        let moved = mesh
            .tri(t)
            .vertices
            .map(|u| if u == v { target } else { x[u.index()] });
        let before = (c[1] - c[0]).cross(&(c[2] - c[0]));
        let after = (moved[1] - moved[0]).cross(&(moved[2] - moved[0]));
        !(before.dot(&after) > 0.0)
    })
}
