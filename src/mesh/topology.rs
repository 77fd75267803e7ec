//! Low-level upkeep of the edge table and the vertex stars: attaching a triangle to them
//! and detaching it. Every public edit is built from these two, after validating that the
//! result will be consistent, so the tables can never be left half-updated.

use super::{Edge, EdgeId, Mesh, NO_TRIANGLE, OriginId, Triangle, TriangleId, VertexId};

impl Mesh {
    /// The edge joining `a` and `b`, if one exists. Searches the star of `a`, so its cost is
    /// the valence of `a`, not the size of the mesh. It reads the star's triangle rows
    /// only: `edges[i]` joins `vertices[i]` and the next corner, so the corners name the
    /// edge (perf counted the edge rows' reads at two fifths of what the 300 x 300
    /// sheet's refinement spends beyond the 50 x 50 one's, docs/performance.md).
    pub fn edge_between(&self, a: VertexId, b: VertexId) -> Option<EdgeId> {
        let star = self.stars.get(a.index())?;
        for &t in star {
            let row = &self.triangles[t.index()];
            let v = row.vertices;
            // Where `b` is, then which neighbouring corner is `a`: the edge from corner k
            // to k + 1 is edge k (three comparisons for most triangles, not twelve).
            let k = if v[0] == b {
                0
            } else if v[1] == b {
                1
            } else if v[2] == b {
                2
            } else {
                continue;
            };
            if v[(k + 1) % 3] == a {
                return Some(row.edges[k]);
            }
            if v[(k + 2) % 3] == a {
                return Some(row.edges[(k + 2) % 3]);
            }
        }
        None
    }

    /// Remove `t` from its edges and vertex stars. Edges left without a triangle are
    /// deleted (swap-remove, with the moved edge's references fixed). `t`'s own row is
    /// left stale: the caller overwrites it with [`Mesh::attach`].
    pub(super) fn detach(&mut self, t: TriangleId) {
        self.revise();
        let tri = self.triangles[t.index()];
        let mut emptied: smallvec::SmallVec<[EdgeId; 3]> = smallvec::SmallVec::new();
        for e in tri.edges {
            let slots = &mut self.edges[e.index()].triangles;
            if slots[0] == t.0 {
                slots[0] = slots[1];
                slots[1] = NO_TRIANGLE;
            } else if slots[1] == t.0 {
                slots[1] = NO_TRIANGLE;
            }
            if slots[0] == NO_TRIANGLE {
                emptied.push(e);
            }
        }
        // Descending order: the edge moved into a freed slot is never one still to delete.
        emptied.sort_unstable_by(|a, b| b.cmp(a));
        emptied.dedup();
        for e in emptied {
            self.delete_edge(e);
        }
        for v in tri.vertices {
            let star = &mut self.stars[v.index()];
            if let Some(pos) = star.iter().position(|&s| s == t) {
                star.swap_remove(pos);
            }
        }
    }

    fn delete_edge(&mut self, e: EdgeId) {
        let last = EdgeId::from_index(self.edges.len() - 1);
        self.edges.swap_remove(e.index());
        if last == e {
            return;
        }
        // The former last edge now lives at `e`: point its triangles at the new id.
        for slot in self.edges[e.index()].triangles {
            if slot == NO_TRIANGLE {
                continue;
            }
            for edge in &mut self.triangles[slot as usize].edges {
                if *edge == last {
                    *edge = e;
                }
            }
        }
    }

    /// Write triangle `t` (an existing slot, or `triangle_count()` to append) with the
    /// given vertices and hook it into edges and stars. A newly created edge gets its
    /// crack flag from `crack_hint`. The caller has checked that no edge gets a third
    /// triangle.
    pub(super) fn attach(
        &mut self,
        t: TriangleId,
        vertices: [VertexId; 3],
        origin: OriginId,
        crack_hint: &dyn Fn(VertexId, VertexId) -> bool,
    ) {
        self.revise();
        let mut edges = [EdgeId(0); 3];
        for (i, edge) in edges.iter_mut().enumerate() {
            let (a, b) = (vertices[i], vertices[(i + 1) % 3]);
            *edge = match self.edge_between(a, b) {
                Some(e) => {
                    let slots = &mut self.edges[e.index()].triangles;
                    debug_assert_eq!(slots[1], NO_TRIANGLE, "edge gets a third triangle");
                    slots[1] = t.0;
                    e
                }
                None => {
                    let e = EdgeId::from_index(self.edges.len());
                    self.edges.push(Edge {
                        vertices: [a.min(b), a.max(b)],
                        triangles: [t.0, NO_TRIANGLE],
                        crack: crack_hint(a, b),
                    });
                    e
                }
            };
        }
        let row = Triangle {
            vertices,
            edges,
            origin,
        };
        if t.index() == self.triangles.len() {
            self.triangles.push(row);
        } else {
            self.triangles[t.index()] = row;
        }
        for v in vertices {
            self.stars[v.index()].push(t);
        }
    }

    /// Set or clear the crack flag of an edge (the cutter marks incision edges).
    pub(crate) fn set_crack(&mut self, e: EdgeId, crack: bool) {
        self.revise();
        self.edges[e.index()].crack = crack;
    }
}

impl Mesh {
    /// The fans of triangles around vertex `v`: its star split where no edge at `v` joins
    /// two of its triangles. One for every vertex of a surface; two or more at a bowtie
    /// (or at a crack vertex before its sides are given copies).
    pub(crate) fn fan_count(&self, v: VertexId) -> usize {
        let star = &self.stars[v.index()];
        let mut root: smallvec::SmallVec<[usize; 12]> = (0..star.len()).collect();
        fn find(root: &mut [usize], mut i: usize) -> usize {
            while root[i] != i {
                root[i] = root[root[i]];
                i = root[i];
            }
            i
        }
        for (i, &t) in star.iter().enumerate() {
            for &e in &self.triangles[t.index()].edges {
                let edge = &self.edges[e.index()];
                if !edge.vertices.contains(&v) {
                    continue;
                }
                if let Some(n) = edge.other_triangle(t)
                    && let Some(j) = star.iter().position(|&s| s == n)
                {
                    let (a, b) = (find(&mut root, i), find(&mut root, j));
                    root[a.max(b)] = a.min(b);
                }
            }
        }
        (0..star.len()).filter(|&i| find(&mut root, i) == i).count()
    }

    /// The first vertex where two fans of triangles meet at a point only.
    pub(crate) fn first_bowtie(&self) -> Option<VertexId> {
        (0..self.positions.len())
            .map(VertexId::from_index)
            .find(|&v| self.fan_count(v) > 1)
    }

    /// Closed loops of boundary edges (edges with one triangle: the outline, the rims of
    /// holes, the two sides of every opened crack).
    pub fn boundary_loop_count(&self) -> usize {
        let mut next: Vec<Vec<VertexId>> = vec![Vec::new(); self.positions.len()];
        for e in &self.edges {
            if e.triangles().1.is_none() {
                let [a, b] = e.vertices;
                next[a.index()].push(b);
                next[b.index()].push(a);
            }
        }
        let mut seen = vec![false; self.positions.len()];
        let mut loops = 0;
        for start in 0..self.positions.len() {
            if seen[start] || next[start].is_empty() {
                continue;
            }
            loops += 1;
            let mut stack = vec![start];
            seen[start] = true;
            while let Some(v) = stack.pop() {
                for w in &next[v] {
                    if !seen[w.index()] {
                        seen[w.index()] = true;
                        stack.push(w.index());
                    }
                }
            }
        }
        loops
    }
}
