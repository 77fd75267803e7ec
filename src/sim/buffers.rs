//! Render buffers for a game loop: f32 positions and normals, u32 indices, texture
//! coordinates, kept inside the simulation and borrowed without copying.
//!
//! A renderer needs one texture coordinate per vertex it draws, so a mesh vertex on a UV
//! seam (different coordinates in the triangles on either side) is drawn as one render
//! vertex per coordinate, all at its position and with its normal: the seam is invisible
//! in the shading and the texture stays continuous on each side.

use nalgebra::{Point3, Vector3};
use rustc_hash::FxHashMap;

use crate::mesh::Mesh;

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
            let n = n.try_normalize(1e-300).unwrap_or_else(Vector3::zeros);
            self.normals.push([n.x as f32, n.y as f32, n.z as f32]);
        }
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
