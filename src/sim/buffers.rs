//! Render buffers for a game loop: f32 positions and normals, u32 indices, texture
//! coordinates, kept inside the simulation and borrowed without copying.

use nalgebra::{Point3, Vector3};

use crate::mesh::Mesh;

/// Vertex and index buffers ready for upload.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RenderBuffers {
    /// Current positions.
    pub positions: Vec<[f32; 3]>,
    /// Area-weighted vertex normals of the current shape (unit length, or zero for a
    /// vertex whose triangles have collapsed).
    pub normals: Vec<[f32; 3]>,
    /// Texture coordinates (empty when the mesh has none).
    pub uvs: Vec<[f32; 2]>,
    /// Three indices per triangle, counter-clockwise.
    pub indices: Vec<u32>,
}

impl RenderBuffers {
    /// Rewrite the vertex data for positions `x`; the indices and texture coordinates
    /// only when `topology_changed`.
    pub fn update(&mut self, mesh: &Mesh, x: &[Point3<f64>], topology_changed: bool) {
        if topology_changed || self.indices.len() != 3 * mesh.triangle_count() {
            self.indices = mesh.indices();
            self.uvs = mesh
                .uvs()
                .map(|uv| uv.iter().map(|p| [p.x as f32, p.y as f32]).collect())
                .unwrap_or_default();
        }
        self.positions.clear();
        self.positions
            .extend(x.iter().map(|p| [p.x as f32, p.y as f32, p.z as f32]));
        let mut normals = vec![Vector3::<f64>::zeros(); x.len()];
        for t in self.indices.chunks_exact(3) {
            let [a, b, c] = [t[0], t[1], t[2]].map(|i| i as usize);
            let n = (x[b] - x[a]).cross(&(x[c] - x[a]));
            for v in [a, b, c] {
                normals[v] += n;
            }
        }
        self.normals.clear();
        self.normals.extend(normals.iter().map(|n| {
            let n = n.try_normalize(1e-300).unwrap_or_else(Vector3::zeros);
            [n.x as f32, n.y as f32, n.z as f32]
        }));
    }
}
