//! The pieces (connected components) kept up to date across cuts without a pass over the
//! whole mesh: after a cut, floods start from every triangle around the new crack and run
//! in lockstep, merging where they meet; a flood that runs out of triangles has found a
//! piece. Once one flood per old piece is left running it must be the rest of that piece,
//! so the work is proportional to the pieces cut off, not to the sheet.

use std::collections::VecDeque;

use rustc_hash::FxHashMap;

use super::{Mesh, TriangleId, VertexId};

/// Piece label of every triangle, and how many pieces there are.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct PieceLabels {
    pub of_triangle: Vec<u32>,
    pub count: usize,
}

/// Vertices each flood takes per round.
const FLOOD_BATCH: usize = 32;

struct Flood {
    label: u32,
    frontier: VecDeque<VertexId>,
    members: Vec<VertexId>,
}

impl Mesh {
    /// Number of pieces, using (and filling) the cache.
    pub fn piece_count(&mut self) -> usize {
        self.piece_labels().count
    }

    pub(crate) fn piece_labels(&mut self) -> &PieceLabels {
        if self
            .pieces
            .as_ref()
            .is_none_or(|p| p.of_triangle.len() != self.triangles.len())
        {
            let c = self.components();
            self.pieces = Some(PieceLabels {
                of_triangle: c.of_triangle,
                count: c.count,
            });
        }
        self.pieces.as_ref().expect("just filled")
    }

    /// Extend the labels to triangles appended since they were computed (children keep
    /// their parent's piece: a replacement never joins or splits pieces).
    pub(crate) fn inherit_piece_labels(&mut self, parent_of_new: &[(TriangleId, TriangleId)]) {
        if let Some(p) = &mut self.pieces {
            for &(child, parent) in parent_of_new {
                let label = p.of_triangle.get(parent.index()).copied().unwrap_or(0);
                if child.index() == p.of_triangle.len() {
                    p.of_triangle.push(label);
                } else if let Some(l) = p.of_triangle.get_mut(child.index()) {
                    *l = label;
                }
            }
        }
    }

    /// Forget the cached labels (after an edit that may split a piece without telling).
    pub(crate) fn forget_pieces(&mut self) {
        self.pieces = None;
    }

    /// Update the labels after vertex splits at `seeds` may have cut pieces apart. The
    /// floods walk vertices (each vertex's star is read once), which is what connects
    /// pieces: a shared vertex is a shared degree of freedom.
    pub(crate) fn update_pieces(&mut self, seeds: &[VertexId]) {
        if self
            .pieces
            .as_ref()
            .is_none_or(|p| p.of_triangle.len() != self.triangles.len())
        {
            self.piece_labels();
            return;
        }
        let old = &self.pieces.as_ref().expect("checked").of_triangle;
        let label_of = |v: VertexId| self.stars[v.index()].first().map(|t| old[t.index()]);
        let mut floods: Vec<Flood> = Vec::new();
        let mut parent: Vec<usize> = Vec::new();
        // Which flood claimed each vertex: a dense array, reused across cuts and cleared
        // only where this update wrote.
        let mut claim = std::mem::take(&mut self.flood_claims);
        claim.resize(self.positions.len(), u32::MAX);
        let mut claimed: Vec<VertexId> = Vec::new();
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
                frontier: VecDeque::from([v]),
                members: vec![v],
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
        let mut active: Vec<usize> = (0..floods.len()).collect();
        loop {
            let mut next: Vec<usize> = active
                .iter()
                .map(|&i| root(&mut parent, i))
                .filter(|&r| !floods[r].frontier.is_empty())
                .collect();
            next.sort_unstable();
            next.dedup();
            active = next;
            let mut per_label: FxHashMap<u32, usize> = FxHashMap::default();
            for &r in &active {
                *per_label.entry(floods[r].label).or_default() += 1;
            }
            let mut progressed = false;
            for &g in &active {
                if per_label[&floods[g].label] < 2 || root(&mut parent, g) != g {
                    continue;
                }
                // A batch of vertices per flood and round: the round's bookkeeping costs
                // more than one vertex's star, and a bounded lead keeps the lockstep bound
                // (work proportional to the pieces cut off).
                for _ in 0..FLOOD_BATCH {
                    let Some(v) = floods[g].frontier.pop_front() else {
                        break;
                    };
                    progressed = true;
                    for &t in &self.stars[v.index()] {
                        for w in self.triangles[t.index()].vertices {
                            if w == v {
                                continue;
                            }
                            // `g` may have been merged into another flood meanwhile: grow the
                            // group it now belongs to.
                            let gr = root(&mut parent, g);
                            match claim[w.index()] {
                                u32::MAX => {
                                    claim[w.index()] = gr as u32;
                                    claimed.push(w);
                                    floods[gr].frontier.push_back(w);
                                    floods[gr].members.push(w);
                                }
                                other => {
                                    let a = root(&mut parent, other as usize);
                                    if a != gr {
                                        // Merge the smaller flood into the larger.
                                        let (big, small) = if floods[a].members.len()
                                            >= floods[gr].members.len()
                                        {
                                            (a, gr)
                                        } else {
                                            (gr, a)
                                        };
                                        parent[small] = big;
                                        let moved = std::mem::take(&mut floods[small].frontier);
                                        floods[big].frontier.extend(moved);
                                        let members = std::mem::take(&mut floods[small].members);
                                        floods[big].members.extend(members);
                                    }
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
        for v in claimed {
            claim[v.index()] = u32::MAX;
        }
        self.flood_claims = claim;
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
        for r in roots {
            let label = floods[r].label;
            match kept.get(&label) {
                Some(&k) if k == r => {}
                None => {
                    kept.insert(label, r);
                }
                Some(_) => {
                    let new = p.count as u32;
                    p.count += 1;
                    for &v in &floods[r].members {
                        for &t in &self.stars[v.index()] {
                            p.of_triangle[t.index()] = new;
                        }
                    }
                }
            }
        }
    }
}
