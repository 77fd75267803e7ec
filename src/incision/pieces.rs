//! The pieces (connected components) kept up to date across cuts without a pass over the
//! whole mesh: the cutter's own state, held beside the mesh (`crate::cut::Cutter`). A mesh whose pieces are all genus-0 surfaces of manifold vertices (every
//! sheet, disc or sphere) keeps only their number, which a crack changes by Euler's
//! formula ([`super::euler`]); any other keeps a label per triangle, updated by floods:
//! after a cut, floods start from every triangle around the new crack and run
//! in lockstep, merging where they meet; a flood that runs out of triangles has found a
//! piece. Once one flood per old piece is left running it must be the rest of that piece,
//! so the work is proportional to the pieces cut off, not to the sheet.
//!
//! The lockstep is uneven by a bounded factor: each round, the group with the shortest
//! frontier of its piece takes `FLOOD_LEAD` batches, the others one. A piece being
//! closed off has a front that shrinks as it fills (a disc's front is a circle closing
//! in), where the rest of the sheet's front spreads, so the flood that will finish first
//! is usually the one that leads: a punch of half the sheet took 1,857 vertices instead
//! of the even lockstep's 2,666, the cubic through it 1,851 instead of 2,580 (a scratch
//! harness; either side is about half of the sheet's 2,601 vertices, so no flood can
//! take fewer than about 1,300). The bound stays proportional to the smallest piece:
//! until it is done it takes a batch a round, and no other group more than the lead.

use rustc_hash::FxHashMap;
use smallvec::SmallVec;

use super::euler;
use crate::mesh::{Mesh, TriangleId, VertexId};

/// How many pieces there are, and the piece label of every triangle unless the count is
/// kept by Euler's formula ([`super::euler`]), which needs no labels.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct PieceLabels {
    /// Empty when `counted`.
    pub of_triangle: Vec<u32>,
    pub count: usize,
    /// Every piece was a genus-0 surface of manifold vertices when the count was made, so
    /// cracks update it by Euler's formula; the labels are not kept.
    pub counted: bool,
}

/// The piece count (and labels) the cutter keeps, and the per-vertex scratch its updates
/// mark vertices in (all `u32::MAX` between uses).
#[derive(Clone, Debug, Default)]
pub(crate) struct PieceTracker {
    pieces: Option<PieceLabels>,
    claims: Vec<u32>,
}

/// What the piece count's update needs from the mesh before a crack opens.
#[derive(Clone, Debug)]
pub(crate) struct BeforeSplit {
    vertices: usize,
    edges: usize,
    /// The crack's vertices and the far ends of their crack edges: every vertex whose
    /// boundary edges a split of them can change (an edge opens only at a split end).
    through: Vec<VertexId>,
    /// The boundary loops through them.
    loops: usize,
    /// Whether the crack is one that cannot cut a piece off
    /// ([`euler::opens_without_cutting_off`]): nothing was traced, nothing changes.
    keeps_pieces: bool,
}

/// Vertices each flood takes per round.
const FLOOD_BATCH: usize = 32;

/// How many batches a round gives the group with the shortest frontier of its piece
/// (the module docs say why). 8 and 16 took more vertices than 4 on the punch and the
/// cubic (1,913 and 2,060; 2,191 and 2,037).
const FLOOD_LEAD: usize = 4;

struct Flood {
    label: u32,
    frontier: Queue,
    /// Vertices claimed by the group this flood is the root of (the smaller of two
    /// merging groups joins the larger). Who they are is read off the claims at the end:
    /// a member list per flood, grown and merged, was a tenth of the update's instructions
    /// (callgrind).
    size: usize,
}

/// A first-in, first-out queue of vertices, on the stack while short: a cut seeds a flood
/// at each of its few hundred split vertices and most merge into a neighbour's within a
/// few vertices (their queues and member lists were 584 of a punch's 7,438 allocations).
#[derive(Default)]
struct Queue {
    items: SmallVec<[VertexId; 8]>,
    head: usize,
}

impl Queue {
    fn of(v: VertexId) -> Queue {
        Queue {
            items: smallvec::smallvec![v],
            head: 0,
        }
    }

    fn is_empty(&self) -> bool {
        self.head >= self.items.len()
    }

    fn waiting(&self) -> usize {
        self.items.len().saturating_sub(self.head)
    }

    fn pop_front(&mut self) -> Option<VertexId> {
        let v = self.items.get(self.head).copied()?;
        self.head += 1;
        Some(v)
    }

    fn push_back(&mut self, v: VertexId) {
        self.items.push(v);
    }

    /// Move the other queue's waiting vertices to the back of this one.
    fn append(&mut self, other: Queue) {
        self.items
            .extend_from_slice(&other.items[other.head.min(other.items.len())..]);
    }
}

impl PieceTracker {
    /// Number of pieces of `mesh`, counting them if they are not kept yet.
    pub(crate) fn count(&mut self, mesh: &Mesh) -> usize {
        self.labels(mesh).count
    }

    /// The piece count if it is kept (without counting).
    pub(crate) fn kept_count(&self) -> Option<usize> {
        self.pieces.as_ref().map(|p| p.count)
    }

    /// Room for this many more vertices in the scratch, so a cut does not grow it.
    pub(crate) fn reserve(
        &mut self,
        mesh: &Mesh,
        vertices: usize,
        triangles: usize,
    ) -> crate::Result<()> {
        // The piece update's per-vertex scratch grows with the vertices too: growing it
        // inside a cut copied the whole table (360 kB on the 300 x 300 sheet).
        let scratch = (mesh.vertex_count() + vertices).saturating_sub(self.claims.len());
        self.claims
            .try_reserve(scratch)
            .map_err(|_| crate::Error::cannot_reserve("vertices", vertices))?;
        if let Some(p) = self.pieces.as_mut().filter(|p| !p.counted) {
            p.of_triangle
                .try_reserve(triangles)
                .map_err(|_| crate::Error::cannot_reserve("triangles", triangles))?;
        }
        Ok(())
    }

    pub(crate) fn labels(&mut self, mesh: &Mesh) -> &PieceLabels {
        if !self.is_current(mesh) {
            let c = mesh.components();
            let counted = euler::pieces_are_genus_zero_manifolds(mesh, c.count, &mut self.claims);
            self.pieces = Some(PieceLabels {
                of_triangle: if counted { Vec::new() } else { c.of_triangle },
                count: c.count,
                counted,
            });
            // The scratch every cut's piece update marks vertices in, sized now with the
            // labels (`Cutter::prepare`), not filled by the first cut: on a fresh
            // 300 x 300 sheet that was a 360 kB table written inside the cut.
            self.claims.resize(mesh.vertex_count(), u32::MAX);
        }
        self.pieces.as_ref().expect("just filled")
    }

    /// Whether the cached pieces describe the mesh as it is (labels that missed appended
    /// triangles do not).
    fn is_current(&self, mesh: &Mesh) -> bool {
        self.pieces
            .as_ref()
            .is_some_and(|p| p.counted || p.of_triangle.len() == mesh.triangle_count())
    }

    /// The counts a crack's piece update starts from, taken before the crack's vertices
    /// split; `None` when the pieces are labelled, not counted (the floods then update
    /// them), or a loop through the crack is not a manifold boundary.
    pub(crate) fn before_split(
        &mut self,
        mesh: &Mesh,
        crack_vertices: &[VertexId],
    ) -> Option<BeforeSplit> {
        if !self.pieces.as_ref().is_some_and(|p| p.counted) {
            return None;
        }
        if euler::opens_without_cutting_off(mesh, crack_vertices, &mut self.claims) {
            return Some(BeforeSplit {
                vertices: mesh.vertex_count(),
                edges: mesh.edge_count(),
                through: Vec::new(),
                loops: 0,
                keeps_pieces: true,
            });
        }
        // Every crack edge this cut made joins two of its vertices; an older one that
        // never opened (a slit between tips) may end elsewhere.
        let mut ends = Vec::new();
        let loops =
            euler::boundary_loops_through(mesh, crack_vertices, Some(&mut ends), &mut self.claims)?;
        let mut through = crack_vertices.to_vec();
        through.append(&mut ends);
        Some(BeforeSplit {
            vertices: mesh.vertex_count(),
            edges: mesh.edge_count(),
            through,
            loops,
            keeps_pieces: false,
        })
    }

    /// Update the piece count after the crack's vertices split, `copies` being the new
    /// vertices, by Euler's formula: each split adds a vertex and the edges it opens, no
    /// face, and changes only the boundary loops through the vertices `before` lists and
    /// the copies (every loop that changed passes through one), so the pieces grow
    /// by `(ΔV - ΔE + ΔB) / 2` ([`super::euler`]). Where that cannot be shown (a loop
    /// that is not a manifold boundary, a change that is odd or negative, neither of
    /// which a genus-0 manifold can give), the pieces are counted afresh.
    pub(crate) fn count_after_split(
        &mut self,
        mesh: &Mesh,
        before: BeforeSplit,
        copies: &[VertexId],
    ) {
        if before.keeps_pieces {
            return;
        }
        let mut through = before.through;
        through.extend_from_slice(copies);
        let change = euler::boundary_loops_through(mesh, &through, None, &mut self.claims)
            .and_then(|after| {
                let twice = (mesh.vertex_count() - before.vertices) as i64
                    - (mesh.edge_count() as i64 - before.edges as i64)
                    + (after as i64 - before.loops as i64);
                (twice >= 0 && twice % 2 == 0).then_some((twice / 2) as usize)
            });
        match (change, self.pieces.as_mut()) {
            (Some(change), Some(p)) if p.counted => p.count += change,
            _ => self.recount(mesh),
        }
    }

    /// Whether the piece count is kept by Euler's formula (no labels).
    pub(crate) fn are_counted(&self) -> bool {
        self.pieces.as_ref().is_some_and(|p| p.counted)
    }

    /// Count the pieces afresh (one pass over the mesh).
    pub(crate) fn recount(&mut self, mesh: &Mesh) {
        self.forget();
        self.labels(mesh);
    }

    /// Label the triangles appended to `mesh` since the labels were made, each with the
    /// label of a neighbour across an interior edge: an edit that appends triangles tiles
    /// the region it replaces (a re-triangulation, a bisection), which joins no pieces and
    /// splits none, and every edge across lies inside one piece. A triangle with no
    /// labelled neighbour at all (never made by the cutter's edits) has the labels made
    /// afresh.
    pub(crate) fn label_appended(&mut self, mesh: &Mesh) {
        let Some(p) = self.pieces.as_mut().filter(|p| !p.counted) else {
            return;
        };
        let first = p.of_triangle.len();
        if first >= mesh.triangle_count() {
            return;
        }
        p.of_triangle.resize(mesh.triangle_count(), u32::MAX);
        let labels = &mut p.of_triangle;
        // Breadth first from the appended triangles that touch a labelled one.
        let mut queue: Vec<TriangleId> = Vec::new();
        let neighbours = |t: TriangleId| {
            mesh.tri(t)
                .edges
                .map(|e| mesh.edge_row(e).other_triangle(t))
        };
        for t in first..mesh.triangle_count() {
            let t = TriangleId::from_index(t);
            if let Some(n) = neighbours(t)
                .into_iter()
                .flatten()
                .find(|n| labels[n.index()] != u32::MAX)
            {
                labels[t.index()] = labels[n.index()];
                queue.push(t);
            }
        }
        let mut head = 0;
        while let Some(&t) = queue.get(head) {
            head += 1;
            for n in neighbours(t).into_iter().flatten() {
                if labels[n.index()] == u32::MAX {
                    labels[n.index()] = labels[t.index()];
                    queue.push(n);
                }
            }
        }
        if labels.contains(&u32::MAX) {
            self.recount(mesh);
        }
    }

    /// Forget the cached labels (after an edit that may split a piece without telling).
    pub(crate) fn forget(&mut self) {
        self.pieces = None;
    }

    /// Update the labels after vertex splits at `seeds` may have cut pieces apart. The
    /// floods walk vertices (each vertex's star is read once), which is what connects
    /// pieces: a shared vertex is a shared degree of freedom.
    pub(crate) fn update(&mut self, mesh: &Mesh, seeds: &[VertexId]) {
        if !self.is_current(mesh) || self.are_counted() {
            // Counted pieces are updated by `count_pieces_after_split`; labels that missed
            // an edit are made afresh.
            self.recount(mesh);
            return;
        }
        let old = &self.pieces.as_ref().expect("checked").of_triangle;
        let label_of = |v: VertexId| mesh.triangles_around(v).first().map(|t| old[t.index()]);
        let mut floods: Vec<Flood> = Vec::new();
        let mut parent: Vec<usize> = Vec::new();
        // Which flood claimed each vertex: a dense array, reused across cuts and cleared
        // only where this update wrote.
        let mut claim = std::mem::take(&mut self.claims);
        claim.resize(mesh.vertex_count(), u32::MAX);
        // Room for the punch of docs/performance.md, whose floods claim about seven vertices
        // a seed, without growing the table a dozen times.
        let mut claimed: Vec<VertexId> = Vec::with_capacity(8 * seeds.len());
        for &v in seeds {
            let Some(label) = label_of(v) else { continue };
            if claim[v.index()] != u32::MAX {
                continue;
            }
            claim[v.index()] = floods.len() as u32;
            claimed.push(v);
            parent.push(floods.len());
            floods.push(Flood {
                label,
                frontier: Queue::of(v),
                size: 1,
            });
        }
        fn root(parent: &mut [usize], mut i: usize) -> usize {
            while parent[i] != i {
                parent[i] = parent[parent[i]];
                i = parent[i];
            }
            i
        }
        // The groups still growing, as flood roots; refreshed each round from the last.
        // Both tables live across the rounds (a punch's flood takes 39 of them).
        let mut active: Vec<usize> = (0..floods.len()).collect();

        // Per label: how many groups still grow, and the shortest frontier among them.
        let mut per_label: FxHashMap<u32, (usize, usize)> = FxHashMap::default();
        loop {
            for i in &mut active {
                *i = root(&mut parent, *i);
            }
            active.retain(|&r| !floods[r].frontier.is_empty());
            active.sort_unstable();
            active.dedup();
            per_label.clear();
            for &r in &active {
                let waiting = floods[r].frontier.waiting();
                let entry = per_label.entry(floods[r].label).or_insert((0, usize::MAX));
                entry.0 += 1;
                entry.1 = entry.1.min(waiting);
            }
            let mut progressed = false;
            for &g in &active {
                let (groups, shortest) = per_label[&floods[g].label];
                if groups < 2 || root(&mut parent, g) != g {
                    continue;
                }
                let batch = if floods[g].frontier.waiting() == shortest {
                    FLOOD_BATCH * FLOOD_LEAD
                } else {
                    FLOOD_BATCH
                };
                // A batch of vertices per flood and round (the lead's more for the shortest
                // front): the round's bookkeeping costs more than one vertex's star, and a
                // bounded lead keeps the lockstep bound (work proportional to the pieces
                // cut off).
                // The root of `g`'s group (`g`, checked above); only a merge below changes it.
                let mut gr = g;
                for _ in 0..batch {
                    let Some(v) = floods[g].frontier.pop_front() else {
                        break;
                    };
                    progressed = true;
                    for &t in mesh.triangles_around(v) {
                        // Only the corner after `v` in each triangle: within a triangle
                        // "next corner" is a 3-cycle, so following it from every claimed
                        // vertex reaches every corner of every triangle touched — the same
                        // pieces as all neighbours, for a third of the claims checked.
                        let corners = mesh.tri(t).vertices;
                        // Selects, not a search and a remainder (perf).
                        let w = if corners[0] == v {
                            corners[1]
                        } else if corners[1] == v {
                            corners[2]
                        } else {
                            corners[0]
                        };
                        match claim[w.index()] {
                            u32::MAX => {
                                claim[w.index()] = gr as u32;
                                claimed.push(w);
                                floods[gr].frontier.push_back(w);
                                floods[gr].size += 1;
                            }
                            other if other as usize == gr => {}
                            other => {
                                let a = root(&mut parent, other as usize);
                                if a == gr {
                                    // Claimed by a flood merged into this group: name the
                                    // group, so the next visit needs no root search (those
                                    // searches were about a tenth of the flood's
                                    // instructions, callgrind).
                                    claim[w.index()] = gr as u32;
                                } else {
                                    // Merge the smaller flood into the larger.
                                    let (big, small) = if floods[a].size >= floods[gr].size {
                                        (a, gr)
                                    } else {
                                        (gr, a)
                                    };
                                    parent[small] = big;
                                    let moved = std::mem::take(&mut floods[small].frontier);
                                    floods[big].frontier.append(moved);
                                    floods[big].size += floods[small].size;
                                    // `g`'s group now grows as the merged one.
                                    gr = big;
                                }
                            }
                        }
                    }
                }
            }
            if !progressed {
                break;
            }
        }
        // Each old label keeps one group (a still-running one if any); the others are new
        // pieces.
        let mut kept: FxHashMap<u32, usize> = FxHashMap::default();
        for i in 0..floods.len() {
            if root(&mut parent, i) == i && !floods[i].frontier.is_empty() {
                kept.insert(floods[i].label, i);
            }
        }
        let mut roots: Vec<usize> = (0..floods.len())
            .filter(|&i| root(&mut parent, i) == i)
            .collect();
        roots.sort_unstable();
        let p = self.pieces.as_mut().expect("checked");
        // The new label of each group that is a new piece, by its root.
        let mut new_label = vec![u32::MAX; floods.len()];
        for r in roots {
            let label = floods[r].label;
            match kept.get(&label) {
                Some(&k) if k == r => {}
                None => {
                    kept.insert(label, r);
                }
                Some(_) => {
                    new_label[r] = p.count as u32;
                    p.count += 1;
                }
            }
        }
        let relabel = new_label.iter().any(|&l| l != u32::MAX);
        let labels = &mut p.of_triangle[..];
        for v in claimed {
            let flood = std::mem::replace(&mut claim[v.index()], u32::MAX) as usize;
            if relabel {
                let label = new_label[root(&mut parent, flood)];
                if label != u32::MAX {
                    for &t in mesh.triangles_around(v) {
                        labels[t.index()] = label;
                    }
                }
            }
        }
        self.claims = claim;
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::Point2;

    use super::{PieceLabels, PieceTracker};
    use crate::curve::CutPath;
    use crate::cut::{CutOptions, Cutter};
    use crate::mesh::Mesh;

    fn tracker(cutter: &mut Cutter) -> &mut PieceTracker {
        &mut cutter.state_mut().pieces
    }

    #[test]
    fn a_cut_into_reserved_room_writes_the_piece_scratch_in_place() {
        let sheet = Mesh::grid(20, 20, 1.0, 1.0).unwrap();
        let mut prepared = Cutter::new();
        prepared.prepare(&sheet);
        // Sized with the labels, all clear, for every vertex.
        let claims = &tracker(&mut prepared).claims;
        assert_eq!(claims.len(), sheet.vertex_count());
        assert!(claims.iter().all(|&c| c == u32::MAX));
        let (mut mesh, mut cutter) = (sheet.clone(), prepared.clone());
        mesh.reserve(2_000, 4_000).unwrap();
        cutter.reserve(&mesh, 2_000, 4_000).unwrap();
        let at = tracker(&mut cutter).claims.as_ptr();
        let options = CutOptions {
            refine: None,
            ..CutOptions::default()
        };
        let punch = CutPath::circle(Point2::new(0.5, 0.5), 0.3).unwrap();
        let report = cutter.cut(&mut mesh, &punch, &options).unwrap();
        assert_eq!(report.pieces, 2);
        assert!(mesh.vertex_count() > sheet.vertex_count());
        // Grown with the vertices inside the room `reserve` made, and left clear.
        let claims = &tracker(&mut cutter).claims;
        assert_eq!(claims.as_ptr(), at);
        assert_eq!(claims.len(), mesh.vertex_count());
        assert!(claims.iter().all(|&c| c == u32::MAX));
    }

    /// The kept labels (when there are any) split the triangles exactly as a fresh component search does (the
    /// same partition, whatever the numbering).
    fn assert_labels_are_the_components(mesh: &Mesh, cutter: &mut Cutter) {
        let fresh = mesh.components();
        let kept = tracker(cutter).labels(mesh).clone();
        assert_eq!(kept.count, fresh.count);
        if kept.counted {
            return;
        }
        let mut to_fresh = vec![u32::MAX; kept.count];
        let mut to_kept = vec![u32::MAX; fresh.count];
        for (&k, &f) in kept.of_triangle.iter().zip(&fresh.of_triangle) {
            let (k, f) = (k as usize, f as usize);
            assert!(
                to_fresh[k] == u32::MAX || to_fresh[k] == f as u32,
                "label {k} spans two components"
            );
            assert!(
                to_kept[f] == u32::MAX || to_kept[f] == k as u32,
                "component {f} has two labels"
            );
            to_fresh[k] = f as u32;
            to_kept[f] = k as u32;
        }
    }

    #[test]
    fn the_floods_find_the_pieces_a_fresh_search_finds() {
        random_cuts(true);
    }

    #[test]
    fn the_count_by_eulers_formula_is_a_fresh_searchs() {
        random_cuts(false);
    }

    /// Random cubics, circles and slits on a small sheet, the pieces checked after each:
    /// labelled and flooded, or counted by Euler's formula (the sheet qualifies).
    fn random_cuts(flooded: bool) {
        let mut seed = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let p = |x: f64, y: f64| Point2::new(x, y);
        for _ in 0..6 {
            let mut mesh = Mesh::grid(12, 12, 1.0, 1.0).unwrap();
            let mut cutter = Cutter::new();
            assert!(!tracker(&mut cutter).are_counted());
            cutter.prepare(&mesh);
            assert!(tracker(&mut cutter).are_counted());
            if flooded {
                let c = mesh.components();
                tracker(&mut cutter).pieces = Some(PieceLabels {
                    of_triangle: c.of_triangle,
                    count: c.count,
                    counted: false,
                });
            }
            for _ in 0..8 {
                let kind = (next() * 3.0) as usize;
                let path = match kind {
                    0 => CutPath::cubic(
                        p(-0.1, next()),
                        p(next(), next()),
                        p(next(), next()),
                        p(1.1, next()),
                    ),
                    1 => CutPath::circle(
                        p(0.2 + 0.6 * next(), 0.2 + 0.6 * next()),
                        0.05 + 0.2 * next(),
                    ),
                    _ => CutPath::polyline(&[p(next(), next()), p(next(), next())]),
                }
                .unwrap();
                if cutter.cut(&mut mesh, &path, &CutOptions::default()).is_ok() {
                    assert_eq!(tracker(&mut cutter).are_counted(), !flooded);
                    assert_labels_are_the_components(&mesh, &mut cutter);
                } else {
                    // A failed cut leaves the cutter to start afresh, which counts a
                    // sheet by Euler's formula again: keep flooding.
                    break;
                }
            }
        }
    }

    #[test]
    fn a_mesh_with_two_fans_at_a_vertex_keeps_labels_and_floods() {
        // Two 4 x 4 grids, on [0, 1]^2 and [1, 2]^2, sharing the corner (1, 1): one piece
        // through that vertex, which is not a manifold one.
        let n = 4;
        let mut positions: Vec<[f64; 3]> = Vec::new();
        let mut index = std::collections::HashMap::new();
        let mut id = |x: usize, y: usize, positions: &mut Vec<[f64; 3]>| {
            *index.entry((x, y)).or_insert_with(|| {
                positions.push([x as f64 / n as f64, y as f64 / n as f64, 0.0]);
                (positions.len() - 1) as u32
            })
        };
        let mut triangles = Vec::new();
        for (ox, oy) in [(0, 0), (n, n)] {
            for i in 0..n {
                for j in 0..n {
                    let (x, y) = (ox + i, oy + j);
                    let a = id(x, y, &mut positions);
                    let b = id(x + 1, y, &mut positions);
                    let c = id(x + 1, y + 1, &mut positions);
                    let d = id(x, y + 1, &mut positions);
                    triangles.push([a, b, c]);
                    triangles.push([a, c, d]);
                }
            }
        }
        let mut mesh = Mesh::from_indexed(&positions, &triangles).unwrap();
        let mut cutter = Cutter::new();
        assert_eq!(cutter.piece_count(&mesh), 1);
        assert!(!tracker(&mut cutter).are_counted());
        // Across the first grid: its halves part, the upper one still holding the second
        // grid at the shared corner.
        let path = CutPath::polyline(&[Point2::new(-0.1, 0.4), Point2::new(1.1, 0.45)]).unwrap();
        let report = cutter
            .cut(&mut mesh, &path, &CutOptions::default())
            .unwrap();
        assert_eq!(report.pieces, 2);
        assert!(!tracker(&mut cutter).are_counted());
        assert_labels_are_the_components(&mesh, &mut cutter);
    }

    /// An edit made without the cutter (a replacement that leaves a hanging node) is
    /// noticed: the cutter counts afresh, finds the vertex with four boundary edges, which
    /// no genus-0 manifold has, and keeps labels and floods from then on.
    #[test]
    fn an_edit_without_the_cutter_is_noticed_and_a_hanging_node_floods() {
        use crate::mesh::{EdgeKind, TriangleId};
        let mut mesh = Mesh::grid(4, 4, 1.0, 1.0).unwrap();
        let mut cutter = Cutter::new();
        assert_eq!(cutter.piece_count(&mesh), 1);
        assert!(tracker(&mut cutter).are_counted());
        // An interior edge from a vertex on the outline, split at its midpoint in one of
        // its two triangles only: the outline vertex then has four boundary edges.
        let on_outline = |mesh: &Mesh, v| {
            mesh.edges()
                .iter()
                .any(|e| e.kind() == EdgeKind::Boundary && e.vertices.contains(&v))
        };
        let edge = *mesh
            .edges()
            .iter()
            .find(|e| e.kind() == EdgeKind::Interior && on_outline(&mesh, e.vertices[0]))
            .unwrap();
        let t: TriangleId = edge.triangles().0;
        let corners = mesh.triangles()[t.index()].vertices;
        let k = (0..3)
            .find(|&k| {
                let (u, v) = (corners[k], corners[(k + 1) % 3]);
                edge.vertices.contains(&u) && edge.vertices.contains(&v)
            })
            .unwrap();
        let (u, v, w) = (corners[k], corners[(k + 1) % 3], corners[(k + 2) % 3]);
        let mid = nalgebra::center(&mesh.positions()[u.index()], &mesh.positions()[v.index()]);
        let m = mesh.add_vertex(mid).unwrap();
        // Counted before the edit, by Euler's formula; the cutter notices the edit.
        mesh.replace_triangles(&[(t, vec![[u, m, w], [m, v, w]])])
            .unwrap();
        assert_eq!(cutter.piece_count(&mesh), 1);
        // A cut right across: its loops include the outline, through that vertex.
        let path = CutPath::polyline(&[Point2::new(-0.1, 0.55), Point2::new(1.1, 0.6)]).unwrap();
        let report = cutter
            .cut(&mut mesh, &path, &CutOptions::default())
            .unwrap();
        assert_eq!(report.pieces, mesh.components().count);
        assert_eq!(report.pieces, 2);
        // The mesh no longer qualifies for Euler's formula.
        assert!(!tracker(&mut cutter).are_counted());
        assert_labels_are_the_components(&mesh, &mut cutter);
    }
}
