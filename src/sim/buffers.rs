//! Render buffers for a game loop: f32 positions and normals, u32 indices, texture
//! coordinates, kept inside the simulation and borrowed without copying.
//!
//! A renderer needs one texture coordinate per vertex it draws, so a mesh vertex on a UV
//! seam (different coordinates in the triangles on either side) is drawn as one render
//! vertex per coordinate, all at its position and with its normal: the seam is invisible
//! in the shading and the texture stays continuous on each side.

use nalgebra::{Point3, Vector3};
use rustc_hash::FxHashMap;

use crate::mesh::{Mesh, MeshDelta, TriangleId, VertexId};

/// Vertex and index buffers ready for upload.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RenderBuffers {
    /// Current positions, one per render vertex.
    pub positions: Vec<[f32; 3]>,
    /// Area-weighted vertex normals of the current shape (unit length, or zero for a
    /// vertex whose triangles have collapsed), one per render vertex.
    pub normals: Vec<[f32; 3]>,
    /// Texture coordinates, one per render vertex (empty when the mesh has none).
    pub uvs: Vec<[f32; 2]>,
    /// Three render-vertex indices per triangle, counter-clockwise, in triangle order.
    pub indices: Vec<u32>,
    /// The mesh vertex each render vertex draws: the identity without texture
    /// coordinates; a vertex on a UV seam appears once per coordinate it has.
    pub source_vertices: Vec<u32>,
}

impl RenderBuffers {
    /// Rewrite the vertex data for positions `x`; the indices and texture coordinates
    /// only when `topology_changed`.
    pub fn update(&mut self, mesh: &Mesh, x: &[Point3<f64>], topology_changed: bool) {
        if topology_changed || self.indices.len() != 3 * mesh.triangle_count() {
            self.rebuild_topology(mesh);
        }
        let mut normals = vec![Vector3::<f64>::zeros(); x.len()];
        for t in mesh.triangles() {
            let [a, b, c] = t.vertices.map(|v| v.index());
            let n = (x[b] - x[a]).cross(&(x[c] - x[a]));
            for v in [a, b, c] {
                normals[v] += n;
            }
        }
        self.positions.clear();
        self.normals.clear();
        for &v in &self.source_vertices {
            let (p, n) = (x[v as usize], normals[v as usize]);
            self.positions.push([p.x as f32, p.y as f32, p.z as f32]);
            let n = unit_or_zero(n);
            self.normals.push([n.x as f32, n.y as f32, n.z as f32]);
        }
    }

    /// Follow a cut that `delta` records at the cost of what it changed, not the model's
    /// size: rewrite the changed triangles' indices, append the new ones and the new
    /// vertices, and recompute the position, normal and texture coordinate of each vertex
    /// a changed triangle held before or holds now (the only vertices whose star or
    /// place the cut changed). The result equals a fresh [`RenderBuffers::update`] to the
    /// bit: each normal is summed over its star in triangle order, as the fresh pass adds
    /// them. Where a vertex of the cut is drawn more than once (a UV seam), or the
    /// buffers were not in step with the mesh before the cut, they are rebuilt whole.
    pub fn take_in_cut(&mut self, mesh: &Mesh, x: &[Point3<f64>], delta: &MeshDelta) {
        let mut changed = delta.changed_triangles.clone();
        changed.sort_unstable();
        changed.dedup();
        let appended_in_order = changed
            .iter()
            .filter(|t| t.index() >= delta.triangles_before)
            .map(|t| t.index())
            .eq(delta.triangles_before..mesh.triangle_count());
        // No render vertex beyond the mesh's own: nothing drawn twice before the cut.
        let in_step = delta.triangles_before <= mesh.triangle_count()
            && delta.vertices_before <= mesh.vertex_count()
            && self.indices.len() == 3 * delta.triangles_before
            && self.source_vertices.len() == delta.vertices_before
            && self.positions.len() == delta.vertices_before
            && self.uvs.len()
                == if mesh.has_uvs() {
                    delta.vertices_before
                } else {
                    0
                }
            && x.len() == mesh.vertex_count()
            && changed.iter().all(|t| t.index() < mesh.triangle_count());
        if !(in_step && appended_in_order) {
            self.update(mesh, x, true);
            return;
        }
        let mut affected: Vec<u32> = Vec::with_capacity(6 * changed.len());
        for &t in &changed {
            affected.extend_from_slice(
                self.indices
                    .get(3 * t.index()..3 * t.index() + 3)
                    .unwrap_or(&[]),
            );
            affected.extend(mesh.triangles()[t.index()].vertices.map(|v| v.0));
        }
        affected.extend(delta.vertices_before as u32..mesh.vertex_count() as u32);
        affected.sort_unstable();
        affected.dedup();
        // Each affected vertex's one texture coordinate, or a rebuild for a seam.
        let mut uvs: Vec<[f32; 2]> = Vec::new();
        let mut star: Vec<TriangleId> = Vec::new();
        if let Some(corner_uvs) = mesh.corner_uvs() {
            for &v in &affected {
                let mut own: Option<[u64; 2]> = None;
                for &t in mesh.triangles_around(VertexId(v)) {
                    let tri = &mesh.triangles()[t.index()];
                    for (w, uv) in tri.vertices.iter().zip(&corner_uvs[t.index()]) {
                        let key = [uv.x.to_bits(), uv.y.to_bits()];
                        if w.0 == v && *own.get_or_insert(key) != key {
                            self.update(mesh, x, true);
                            return;
                        }
                    }
                }
                let uv = own.map_or([0.0; 2], |k| {
                    [f64::from_bits(k[0]) as f32, f64::from_bits(k[1]) as f32]
                });
                uvs.push(uv);
            }
        }
        for &t in &changed {
            let row = mesh.triangles()[t.index()].vertices.map(|v| v.0);
            let i = 3 * t.index();
            if i < self.indices.len() {
                self.indices[i..i + 3].copy_from_slice(&row);
            } else {
                self.indices.extend_from_slice(&row);
            }
        }
        let n = mesh.vertex_count();
        self.source_vertices
            .extend(delta.vertices_before as u32..n as u32);
        self.positions.resize(n, [0.0; 3]);
        self.normals.resize(n, [0.0; 3]);
        if !uvs.is_empty() {
            self.uvs.resize(n, [0.0; 2]);
        }
        for (k, &v) in affected.iter().enumerate() {
            star.clear();
            star.extend_from_slice(mesh.triangles_around(VertexId(v)));
            star.sort_unstable();
            let normal = star.iter().fold(Vector3::zeros(), |sum, &t| {
                let [a, b, c] = mesh.triangles()[t.index()].vertices.map(|w| w.index());
                sum + (x[b] - x[a]).cross(&(x[c] - x[a]))
            });
            let (p, n) = (x[v as usize], unit_or_zero(normal));
            self.positions[v as usize] = [p.x as f32, p.y as f32, p.z as f32];
            self.normals[v as usize] = [n.x as f32, n.y as f32, n.z as f32];
            if let Some(uv) = uvs.get(k) {
                self.uvs[v as usize] = *uv;
            }
        }
    }

    /// Room for this many more vertices and triangles, so that taking a cut in does not
    /// reallocate the buffers inside a frame.
    pub(crate) fn reserve(&mut self, vertices: usize, triangles: usize) -> crate::Result<()> {
        let refused = |_| crate::Error::cannot_reserve("vertices", vertices);
        self.positions.try_reserve(vertices).map_err(refused)?;
        self.normals.try_reserve(vertices).map_err(refused)?;
        self.source_vertices
            .try_reserve(vertices)
            .map_err(refused)?;
        if !self.uvs.is_empty() {
            self.uvs.try_reserve(vertices).map_err(refused)?;
        }
        self.indices
            .try_reserve(triangles.saturating_mul(3))
            .map_err(|_| crate::Error::cannot_reserve("triangles", triangles))
    }

    /// The render vertices (one per mesh vertex and texture coordinate) and the indices.
    fn rebuild_topology(&mut self, mesh: &Mesh) {
        self.indices.clear();
        self.uvs.clear();
        self.source_vertices.clear();
        let Some(corner_uvs) = mesh.corner_uvs() else {
            self.indices = mesh.indices();
            self.source_vertices = (0..mesh.vertex_count() as u32).collect();
            return;
        };
        // Render vertex of each (mesh vertex, coordinate); the first of each mesh vertex
        // takes its own index, so a mesh without seams renders with its own numbering.
        let mut first: Vec<Option<[u64; 2]>> = vec![None; mesh.vertex_count()];
        let mut extra: FxHashMap<(u32, [u64; 2]), u32> = FxHashMap::default();
        self.source_vertices = (0..mesh.vertex_count() as u32).collect();
        self.uvs = vec![[0.0; 2]; mesh.vertex_count()];
        for (tri, uvs) in mesh.triangles().iter().zip(corner_uvs) {
            for (v, uv) in tri.vertices.iter().zip(uvs) {
                let key = [uv.x.to_bits(), uv.y.to_bits()];
                let own = &mut first[v.index()];
                let index = match *own {
                    None => {
                        *own = Some(key);
                        self.uvs[v.index()] = [uv.x as f32, uv.y as f32];
                        v.0
                    }
                    Some(k) if k == key => v.0,
                    Some(_) => *extra.entry((v.0, key)).or_insert_with(|| {
                        self.source_vertices.push(v.0);
                        self.uvs.push([uv.x as f32, uv.y as f32]);
                        (self.source_vertices.len() - 1) as u32
                    }),
                };
                self.indices.push(index);
            }
        }
    }
}

/// A summed vertex normal made unit, or zero where the star has collapsed.
fn unit_or_zero(n: Vector3<f64>) -> Vector3<f64> {
    n.try_normalize(1e-300).unwrap_or_else(Vector3::zeros)
}
