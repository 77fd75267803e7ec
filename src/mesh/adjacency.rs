//! Adjacency queries and connected components.

use super::{EdgeId, Mesh, TriangleId, VertexId};

/// The connected components (pieces) of a mesh: triangles connected through shared
/// vertices. A shared vertex is a shared degree of freedom, so two triangles meeting at
/// a vertex move together: they are one body.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Components {
    /// Number of components.
    pub count: usize,
    /// Component of each triangle, numbered 0.. in order of each component's
    /// lowest triangle id.
    pub of_triangle: Vec<u32>,
    /// Component of each vertex (`u32::MAX` for a vertex no triangle uses).
    pub of_vertex: Vec<u32>,
}

impl Components {
    /// Triangles in component `c`, in id order.
    pub fn triangles_of(&self, c: u32) -> Vec<TriangleId> {
        (0..self.of_triangle.len())
            .filter(|&t| self.of_triangle[t] == c)
            .map(TriangleId::from_index)
            .collect()
    }
}

impl Mesh {
    /// The triangles that use vertex `v` (its star), in no particular order.
    /// Empty for an id out of range.
    pub fn triangles_around(&self, v: VertexId) -> &[TriangleId] {
        self.stars.get(v.index()).map_or(&[], |s| s.as_slice())
    }

    /// The triangle across local edge `i` (0, 1 or 2) of `t`, if any. `None` for ids out of
    /// range.
    pub fn neighbour(&self, t: TriangleId, i: usize) -> Option<TriangleId> {
        let e = *self.triangles.get(t.index())?.edges.get(i)?;
        self.edges[e.index()].other_triangle(t)
    }

    /// The triangle across edge `e` from `t`, if `e` is an interior edge of `t`.
    pub fn neighbour_across(&self, t: TriangleId, e: EdgeId) -> Option<TriangleId> {
        self.edges.get(e.index())?.other_triangle(t)
    }

    /// The vertices joined to `v` by an edge.
    pub fn vertex_neighbours(&self, v: VertexId) -> Vec<VertexId> {
        let mut out = Vec::new();
        for &t in self.triangles_around(v) {
            for &w in &self.triangles[t.index()].vertices {
                if w != v && !out.contains(&w) {
                    out.push(w);
                }
            }
        }
        out
    }

    /// Number of pieces (connected components through shared vertices), counted afresh:
    /// one pass over the mesh. A [`crate::cut::Cutter`] keeps the count across its cuts
    /// instead, as a simulation does.
    pub fn piece_count(&self) -> usize {
        self.components().count
    }

    /// Connected components through shared vertices (union-find, near-linear).
    pub fn components(&self) -> Components {
        let n = self.positions.len();
        let mut parent: Vec<u32> = (0..n as u32).collect();
        fn find(parent: &mut [u32], mut x: u32) -> u32 {
            while parent[x as usize] != x {
                let up = parent[parent[x as usize] as usize];
                parent[x as usize] = up;
                x = up;
            }
            x
        }
        for tri in &self.triangles {
            let [a, b, c] = tri.vertices.map(|v| v.0);
            for (x, y) in [(a, b), (b, c)] {
                let (rx, ry) = (find(&mut parent, x), find(&mut parent, y));
                if rx != ry {
                    parent[rx.max(ry) as usize] = rx.min(ry);
                }
            }
        }
        let mut label = vec![u32::MAX; n];
        let mut of_triangle = Vec::with_capacity(self.triangles.len());
        let mut count = 0u32;
        for tri in &self.triangles {
            let root = find(&mut parent, tri.vertices[0].0) as usize;
            if label[root] == u32::MAX {
                label[root] = count;
                count += 1;
            }
            of_triangle.push(label[root]);
        }
        let of_vertex = (0..n as u32)
            .map(|v| {
                if self.stars[v as usize].is_empty() {
                    u32::MAX
                } else {
                    label[find(&mut parent, v) as usize]
                }
            })
            .collect();
        Components {
            count: count as usize,
            of_triangle,
            of_vertex,
        }
    }
}
