//! Counting the pieces a crack makes by Euler's formula instead of flooding them.
//!
//! On a mesh whose every piece is a genus-0 surface (a disc with holes, or a sphere) and
//! whose every vertex is a manifold one (its triangles form a single fan), each piece
//! has Euler characteristic `2 - b` for its `b` boundary loops, so the pieces number
//! `C = (V - E + F + B) / 2` over the used vertices, edges, faces and boundary loops of
//! the whole mesh. Opening a crack keeps both properties (the pieces are parts of the
//! old ones, and each copy of a split vertex takes one fan), so the change in pieces
//! follows from the change in the counts: `ΔC = (ΔV - ΔE + ΔB) / 2` (a split adds no
//! face). `ΔB` needs only the boundary loops through the crack's vertices and the far
//! ends of their crack edges (an edge opens only at a split end; an older slit that
//! never opened may end off this crack), traced before and after the split, with the
//! new copies after it; every other loop is untouched.
//!
//! Why: the floods of [`super::pieces`] must visit a whole piece to know it is cut off
//! (a punch of half the 50 x 50 sheet visited 1,857 vertices, 13.7% of the cut's
//! instructions); the loops through a crack are about as long as the crack (the punch's
//! two loops, 146 vertices each). A mesh that does not qualify (a torus, a vertex where
//! two fans touch) keeps the floods.
//!
//! The check is made once, when the count is first needed (one pass over the edges and a
//! walk around each vertex: 5-6 ms on the 300 x 300 sheet against 2 ms for the component
//! search it adds to, in a scratch timing). Later edits cannot add a handle (a
//! replacement tiles the region it replaces, a crack cuts), but a public replacement that
//! leaves a hanging node can make a vertex with four boundary edges; a crack whose loops
//! meet one cannot be counted, and the pieces are then counted afresh. A vertex off the
//! crack's loops changes nothing the count's difference reads.

use smallvec::SmallVec;

use crate::mesh::{Edge, EdgeId, Mesh, TriangleId, VertexId};

/// Mark of [`boundary_loops_through`] for a vertex it was given and has not yet
/// traced (unmarked is `u32::MAX`).
const LISTED: u32 = 1;
/// Mark for a vertex whose loop (or whose lack of one) it has seen.
const TRACED: u32 = 0;

/// The boundary edges at one vertex.
enum BoundaryAt {
    /// None: the vertex is inside its piece (or no triangle uses it).
    Inside,
    /// Exactly two, as on a manifold boundary.
    Two([EdgeId; 2]),
    /// Any other number: not a manifold boundary vertex.
    Other,
}

/// The boundary edges (edges of one triangle) at `v`: each lies in exactly one
/// triangle of `v`'s star, as its edge out of `v` or into it.
fn boundary_at(mesh: &Mesh, v: VertexId) -> BoundaryAt {
    boundary_at_seeing(mesh, v, |_| {})
}

/// As [`boundary_at`], appending to `ends` the far ends of the crack edges at
/// `v` (opened or not) that `mark` leaves unmarked, read in the same pass over the
/// star.
fn boundary_and_crack_ends_at(
    mesh: &Mesh,
    v: VertexId,
    ends: &mut Vec<VertexId>,
    mark: &[u32],
) -> BoundaryAt {
    boundary_at_seeing(mesh, v, |edge| {
        if edge.is_crack() {
            let [a, b] = edge.vertices;
            let w = if a == v { b } else { a };
            if mark[w.index()] == u32::MAX {
                ends.push(w);
            }
        }
    })
}

/// The boundary edges at `v`, showing `see` every edge at `v` on the way (generic, so
/// the loop walks, which see nothing, keep a pass with nothing added).
#[inline]
fn boundary_at_seeing(mesh: &Mesh, v: VertexId, mut see: impl FnMut(&Edge)) -> BoundaryAt {
    let mut found: SmallVec<[EdgeId; 2]> = SmallVec::new();
    for &t in mesh.triangles_around(v) {
        let tri = mesh.tri(t);
        let Some(c) = tri.vertices.iter().position(|&w| w == v) else {
            return BoundaryAt::Other;
        };
        for e in [tri.edges[c], tri.edges[(c + 2) % 3]] {
            let edge = mesh.edge_row(e);
            if edge.triangles().1.is_none() {
                found.push(e);
            }
            see(edge);
        }
    }
    match found.as_slice() {
        [] => BoundaryAt::Inside,
        &[a, b] => BoundaryAt::Two([a, b]),
        _ => BoundaryAt::Other,
    }
}

/// How many boundary loops pass through `vertices`, each counted once; `None` when a
/// loop meets a vertex with other than two boundary edges (not a manifold boundary).
/// With `crack_ends`, the far ends of the crack edges at `vertices` are appended to
/// it, and the loops through them counted too: before a crack opens, those and the
/// crack's vertices are every vertex whose boundary edges its splits can change (an
/// edge opens only at a split end).
pub(crate) fn boundary_loops_through(
    mesh: &Mesh,
    vertices: &[VertexId],
    crack_ends: Option<&mut Vec<VertexId>>,
    mark: &mut Vec<u32>,
) -> Option<usize> {
    // Visited vertices are marked in the flood scratch `mark` (all `u32::MAX` between
    // uses) and cleared after.
    mark.resize(mesh.vertex_count(), u32::MAX);
    let mut visited: Vec<VertexId> = Vec::new();
    let counted = trace_loops(mesh, vertices, crack_ends, mark, &mut visited);
    for v in visited {
        mark[v.index()] = u32::MAX;
    }
    counted
}

fn trace_loops(
    mesh: &Mesh,
    vertices: &[VertexId],
    mut crack_ends: Option<&mut Vec<VertexId>>,
    mark: &mut [u32],
    visited: &mut Vec<VertexId>,
) -> Option<usize> {
    // Listed vertices are marked `LISTED` first, so only crack ends that are not
    // listed themselves (almost never any) are gathered; a traced vertex is marked
    // `TRACED`.
    for &v in vertices {
        if mark[v.index()] == u32::MAX {
            mark[v.index()] = LISTED;
            visited.push(v);
        }
    }
    let mut loops = 0;
    for &v in vertices {
        if mark[v.index()] == TRACED {
            // On a loop already counted; its crack edges still count.
            if let Some(ends) = crack_ends.as_deref_mut() {
                boundary_and_crack_ends_at(mesh, v, ends, mark);
            }
            continue;
        }
        loops += trace_loop_from(mesh, v, crack_ends.as_deref_mut(), mark, visited)?;
    }
    if let Some(ends) = crack_ends {
        for &w in ends.iter() {
            if mark[w.index()] != TRACED {
                loops += trace_loop_from(mesh, w, None, mark, visited)?;
            }
        }
    }
    Some(loops)
}

/// Whether the crack on `vertices` (every crack edge the cut made joins two of them) is
/// a forest that meets the boundary, or a crack edge leading off `vertices`, at one
/// vertex at most. Then opening it cuts no piece off: a surface cut along a tree that
/// meets its boundary at most once stays connected (the tree's neighbourhood is a disc,
/// or a half-disc on the boundary, and a connected surface less a disc is connected), so
/// the pieces stay as they are and no loop need be traced. This is a crack's common
/// case: a stretch of a progressive cut from its tip, a slit, a partial cut from the
/// border; tracing their loops went round the sheet's whole outline and the crack
/// behind the tip for every stretch (17% of a 60-stretch cut's instructions).
/// Looks at the crack's vertices' stars only. `mark` is the flood scratch (all
/// `u32::MAX` between uses), left so.
pub(crate) fn opens_without_cutting_off(
    mesh: &Mesh,
    vertices: &[VertexId],
    mark: &mut Vec<u32>,
) -> bool {
    mark.resize(mesh.vertex_count(), u32::MAX);
    // Each distinct vertex marked with its place in `members`.
    let mut members: Vec<VertexId> = Vec::with_capacity(vertices.len());
    for &v in vertices {
        if mark[v.index()] == u32::MAX {
            mark[v.index()] = members.len() as u32;
            members.push(v);
        }
    }
    let answer = forest_touching_once(mesh, &members, mark);
    for v in members {
        mark[v.index()] = u32::MAX;
    }
    answer
}

fn forest_touching_once(mesh: &Mesh, members: &[VertexId], mark: &[u32]) -> bool {
    // Union-find over the members: a crack edge joining two already joined is a cycle.
    let mut parent: Vec<u32> = (0..members.len() as u32).collect();
    fn root(parent: &mut [u32], mut i: u32) -> u32 {
        while parent[i as usize] != i {
            let up = parent[parent[i as usize] as usize];
            parent[i as usize] = up;
            i = up;
        }
        i
    }
    let mut touching = 0;
    for (i, &v) in members.iter().enumerate() {
        let mut neighbours: SmallVec<[VertexId; 8]> = SmallVec::new();
        let boundary = boundary_at_seeing(mesh, v, |edge| {
            if edge.is_crack() {
                let [a, b] = edge.vertices;
                let w = if a == v { b } else { a };
                if !neighbours.contains(&w) {
                    neighbours.push(w);
                }
            }
        });
        let mut touches = match boundary {
            BoundaryAt::Inside => false,
            BoundaryAt::Two(_) => true,
            BoundaryAt::Other => return false,
        };
        for w in neighbours {
            let j = mark[w.index()];
            if j == u32::MAX {
                touches = true; // A crack edge off the cut: an older crack.
            } else if j as usize > i {
                let (ri, rj) = (root(&mut parent, i as u32), root(&mut parent, j));
                if ri == rj {
                    return false; // A cycle: a loop may cut a piece out.
                }
                parent[ri as usize] = rj;
            }
        }
        if touches {
            touching += 1;
            if touching > 1 {
                return false;
            }
        }
    }
    true
}

/// Trace the loop through `start` if it is on one and mark its vertices (or mark
/// `start` alone, inside its piece): one loop found, or none.
fn trace_loop_from(
    mesh: &Mesh,
    start: VertexId,
    crack_ends: Option<&mut Vec<VertexId>>,
    mark: &mut [u32],
    visited: &mut Vec<VertexId>,
) -> Option<usize> {
    let boundary = match crack_ends {
        Some(ends) => boundary_and_crack_ends_at(mesh, start, ends, mark),
        None => boundary_at(mesh, start),
    };
    let mut traced = |v: VertexId, mark: &mut [u32]| {
        if mark[v.index()] == u32::MAX {
            visited.push(v);
        }
        mark[v.index()] = TRACED;
    };
    let [first, _] = match boundary {
        BoundaryAt::Inside => {
            // Marked too, so a vertex listed twice is looked at once.
            traced(start, mark);
            return Some(0);
        }
        BoundaryAt::Two(pair) => pair,
        BoundaryAt::Other => return None,
    };
    let (mut v, mut along) = (start, first);
    // Each step marks a new vertex, so a loop ends within a pass over the edges; the
    // bound only guards against a table that breaks the invariants.
    for _ in 0..=mesh.edge_count() {
        traced(v, mark);
        let [a, b] = mesh.edge_row(along).vertices;
        let w = if a == v { b } else { a };
        if w == start {
            return Some(1);
        }
        if mark[w.index()] == TRACED {
            // A loop that returns to a vertex other than its start.
            return None;
        }
        along = match boundary_at(mesh, w) {
            BoundaryAt::Two([x, y]) => {
                if x == along {
                    y
                } else {
                    x
                }
            }
            _ => return None,
        };
        v = w;
    }
    None
}

/// Whether every piece is a genus-0 surface and every used vertex a manifold one,
/// given the number of pieces: then a crack's pieces can be counted by Euler's
/// formula. One pass over the edges and one walk around each vertex, made when the
/// piece count is first needed.
pub(crate) fn pieces_are_genus_zero_manifolds(
    mesh: &Mesh,
    pieces: usize,
    mark: &mut Vec<u32>,
) -> bool {
    // Boundary edges at each vertex (saturating: more than two already disqualifies).
    let mut boundary = vec![0u8; mesh.vertex_count()];
    let mut on_boundary: Vec<VertexId> = Vec::new();
    for edge in mesh.edges() {
        if edge.triangles().1.is_none() {
            for v in edge.vertices {
                if boundary[v.index()] == 0 {
                    on_boundary.push(v);
                }
                boundary[v.index()] = boundary[v.index()].saturating_add(1);
            }
        }
    }
    let mut used = 0usize;
    for (v, &edges_on_boundary) in boundary.iter().enumerate() {
        let v = VertexId::from_index(v);
        if mesh.triangles_around(v).is_empty() {
            continue;
        }
        used += 1;
        if !matches!(edges_on_boundary, 0 | 2) || !is_single_fan(mesh, v, edges_on_boundary == 2) {
            return false;
        }
    }
    let Some(loops) = boundary_loops_through(mesh, &on_boundary, None, mark) else {
        return false;
    };
    // Each genus-0 piece with b loops has V - E + F = 2 - b; a handle lowers that by
    // two, so equality holds exactly when no piece has one.
    let chi = used as i64 - mesh.edge_count() as i64 + mesh.triangle_count() as i64;
    chi + loops as i64 == 2 * pieces as i64
}

/// Whether the triangles around `v` form one fan: walking from triangle to triangle
/// across the edges at `v` reaches all of them, from one end of the fan to the other
/// (from the triangle whose edge out of `v` is on the boundary), or around to the
/// start. (Every edge holds one or two triangles, consistently oriented, so the walk
/// never branches.) `on_boundary` tells whether `v` has boundary edges, so an inner
/// vertex's walk starts anywhere without a search.
fn is_single_fan(mesh: &Mesh, v: VertexId, on_boundary: bool) -> bool {
    let star = mesh.triangles_around(v);
    let corner = |t: TriangleId| mesh.tri(t).vertices.iter().position(|&w| w == v);
    let out_edge_is_boundary = |t: TriangleId| {
        corner(t).is_some_and(|c| {
            let e = mesh.tri(t).edges[c];
            mesh.edge_row(e).triangles().1.is_none()
        })
    };
    let Some(&first) = star.first() else {
        return true;
    };
    let start = if on_boundary {
        star.iter()
            .copied()
            .find(|&t| out_edge_is_boundary(t))
            .unwrap_or(first)
    } else {
        first
    };
    let mut t = start;
    for walked in 1..=star.len() {
        let Some(c) = corner(t) else {
            return false;
        };
        // Across the edge into `v` (edge k joins corners k and k + 1).
        let into = mesh.tri(t).edges[(c + 2) % 3];
        match mesh.edge_row(into).other_triangle(t) {
            None => return walked == star.len(),
            Some(n) if n == start => return walked == star.len(),
            Some(n) => t = n,
        }
    }
    false
}

#[cfg(test)]
mod tests {
    use super::{boundary_loops_through, pieces_are_genus_zero_manifolds};
    use crate::mesh::{Mesh, VertexId};

    #[test]
    fn a_sheet_is_a_genus_zero_manifold_with_one_boundary_loop() {
        let mesh = Mesh::grid(4, 3, 1.0, 1.0).unwrap();
        assert!(pieces_are_genus_zero_manifolds(&mesh, 1, &mut Vec::new()));
        assert!(!pieces_are_genus_zero_manifolds(&mesh, 2, &mut Vec::new()));
        let every: Vec<VertexId> = (0..mesh.vertex_count()).map(VertexId::from_index).collect();
        assert_eq!(
            boundary_loops_through(&mesh, &every, None, &mut Vec::new()),
            Some(1)
        );
        // The centre vertex of the grid is on no loop.
        assert_eq!(
            boundary_loops_through(&mesh, &[VertexId(6)], None, &mut Vec::new()),
            Some(0)
        );
    }

    #[test]
    fn a_closed_surface_qualifies_and_a_torus_does_not() {
        // A tetrahedron's surface: a sphere, no boundary.
        let positions = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
        ];
        let triangles = [[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]];
        let sphere = Mesh::from_indexed(&positions, &triangles).unwrap();
        assert!(pieces_are_genus_zero_manifolds(&sphere, 1, &mut Vec::new()));
        let torus = torus(4, 4);
        assert_eq!(torus.components().count, 1);
        assert!(!pieces_are_genus_zero_manifolds(&torus, 1, &mut Vec::new()));
    }

    #[test]
    fn two_fans_at_one_vertex_do_not_qualify() {
        // Two triangles touching at vertex 0 only (a bow tie).
        let positions = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [-1.0, 0.0, 0.0],
            [-1.0, -1.0, 0.0],
        ];
        let bow_tie = Mesh::from_indexed(&positions, &[[0, 1, 2], [0, 3, 4]]).unwrap();
        assert_eq!(bow_tie.components().count, 1);
        assert!(!pieces_are_genus_zero_manifolds(
            &bow_tie,
            1,
            &mut Vec::new()
        ));
    }

    /// A torus of `n x m` quads, each two triangles, counter-clockwise seen from outside.
    fn torus(n: usize, m: usize) -> Mesh {
        let (big, small) = (2.0, 0.7);
        let mut positions = Vec::new();
        for i in 0..n {
            for j in 0..m {
                let (u, w) = (
                    i as f64 / n as f64 * std::f64::consts::TAU,
                    j as f64 / m as f64 * std::f64::consts::TAU,
                );
                let r = big + small * w.cos();
                positions.push([r * u.cos(), r * u.sin(), small * w.sin()]);
            }
        }
        let id = |i: usize, j: usize| ((i % n) * m + j % m) as u32;
        let mut triangles = Vec::new();
        for i in 0..n {
            for j in 0..m {
                triangles.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
                triangles.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
        Mesh::from_indexed(&positions, &triangles).unwrap()
    }
}
