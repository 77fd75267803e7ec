//! Separation (3.6.1): open the crack by giving each side of it its own copy of every
//! incision vertex. Around a vertex, triangles joined by an edge that is neither on the
//! boundary nor on a crack are one side; each side beyond the first gets a copy. A tip
//! has one side and stays whole; where cracks cross, four sides get four vertices.

use smallvec::SmallVec;

use super::pieces::PieceTracker;
use crate::mesh::{Mesh, TriangleId, VertexId};

/// One vertex split: the copy, the vertex it was split from, and the triangles it took.
#[derive(Clone, Debug)]
pub(super) struct Split {
    pub copy: VertexId,
    pub from: VertexId,
    pub triangles: Side,
}

/// Triangles of one side of a vertex: on the stack for an ordinary valence (every crack
/// vertex has two or more).
pub(super) type Side = SmallVec<[TriangleId; 6]>;

pub(super) fn separate(
    mesh: &mut Mesh,
    pieces: &mut PieceTracker,
    crack_vertices: &[VertexId],
) -> Vec<Split> {
    // Most crack vertices split once: room for that from the start (growing the list
    // copied it seven times a punch).
    let mut splits = Vec::with_capacity(crack_vertices.len());
    // Counted pieces need the boundary loops through the crack before it opens.
    let before = pieces.before_split(mesh, crack_vertices);
    let counted = pieces.are_counted();
    for &v in crack_vertices {
        let sides = sides_around(mesh, v);
        for side in sides.into_iter().skip(1) {
            // A proper, non-empty subset of the star by construction.
            if let Ok(copy) = mesh.split_vertex(v, &side) {
                splits.push(Split {
                    copy,
                    from: v,
                    triangles: side,
                });
            }
        }
    }
    if splits.is_empty() {
        return splits;
    }
    if counted {
        let copies: Vec<VertexId> = splits.iter().map(|s| s.copy).collect();
        match before {
            Some(before) => pieces.count_after_split(mesh, before, &copies),
            None => pieces.recount(mesh),
        }
    } else {
        let seeds: Vec<VertexId> = splits.iter().flat_map(|s| [s.copy, s.from]).collect();
        pieces.update(mesh, &seeds);
    }
    splits
}

/// The star of `v` partitioned into sides: triangles connected through edges at `v` that
/// are interior and not on a crack.
fn sides_around(mesh: &Mesh, v: VertexId) -> SmallVec<[Side; 2]> {
    let star = mesh.triangles_around(v);
    // On the stack: this runs for every crack vertex.
    let mut label: smallvec::SmallVec<[usize; 12]> = (0..star.len()).collect();
    fn root(label: &mut [usize], mut i: usize) -> usize {
        while label[i] != i {
            label[i] = label[label[i]];
            i = label[i];
        }
        i
    }
    for (i, &t) in star.iter().enumerate() {
        let tri = mesh.tri(t);
        // The edge out of `v` only (edge k joins corners k and k + 1): the two triangles
        // on an interior edge run it opposite ways, so it leaves `v` in exactly one of
        // them, and joining across every triangle's edge out of `v` joins across every
        // edge at `v` once (the edge into `v` as well was each join twice: a fifth of the
        // separation, callgrind). The joins give the same sides in any order: each
        // side's root is its first triangle.
        let Some(c) = tri.vertices.iter().position(|&w| w == v) else {
            continue;
        };
        let edge = mesh.edge_row(tri.edges[c]);
        if edge.is_crack() {
            continue;
        }
        if let Some(n) = edge.other_triangle(t)
            && let Some(j) = star.iter().position(|&s| s == n)
        {
            let (ri, rj) = (root(&mut label, i), root(&mut label, j));
            label[ri.max(rj)] = ri.min(rj);
        }
    }
    let mut sides: SmallVec<[(usize, Side); 2]> = SmallVec::new();
    for (i, &t) in star.iter().enumerate() {
        let r = root(&mut label, i);
        match sides.iter_mut().find(|(k, _)| *k == r) {
            Some((_, list)) => list.push(t),
            None => sides.push((r, smallvec::smallvec![t])),
        }
    }
    sides.into_iter().map(|(_, list)| list).collect()
}
