//! Proptest strategies for meshes, built only through the public API.

use incise::{EdgeId, Mesh, TriangleId, VertexId};
use proptest::prelude::*;

/// A grid of random resolution (2..=max_n vertices a side) and extent.
pub fn grid(max_n: usize) -> impl Strategy<Value = Mesh> {
    (2..=max_n, 2..=max_n, 0.05f64..20.0, 0.05f64..20.0)
        .prop_map(|(nx, ny, w, h)| Mesh::grid(nx, ny, w, h).expect("valid grid parameters"))
}

/// A disc of random radius and 1..=max_rings rings.
pub fn disc(max_rings: usize) -> impl Strategy<Value = Mesh> {
    (0.05f64..20.0, 1..=max_rings)
        .prop_map(|(r, k)| Mesh::disc(r, k).expect("valid disc parameters"))
}

/// A grid or a disc.
pub fn sheet() -> impl Strategy<Value = Mesh> {
    prop_oneof![grid(12), disc(6)]
}

/// A sheet after random public edits: vertices inserted on edges and vertices split
/// (cracks opened), as the cutter and the refinement will do.
pub fn edited_sheet() -> impl Strategy<Value = Mesh> {
    (
        sheet(),
        prop::collection::vec(
            (any::<u32>(), 0.02f64..0.98, any::<bool>(), any::<u32>()),
            0..16,
        ),
    )
        .prop_map(|(mut mesh, edits)| {
            for (pick, s, split, subset) in edits {
                if split {
                    let v = VertexId(pick % mesh.vertex_count() as u32);
                    let star = mesh.triangles_around(v).to_vec();
                    let moved: Vec<TriangleId> = star
                        .iter()
                        .enumerate()
                        .filter(|(i, _)| (subset >> (i % 32)) & 1 == 1)
                        .map(|(_, t)| *t)
                        .take(star.len().saturating_sub(1))
                        .collect();
                    if !moved.is_empty() {
                        mesh.split_vertex(v, &moved)
                            .expect("a proper subset of a star splits");
                    }
                } else {
                    let e = EdgeId(pick % mesh.edge_count() as u32);
                    mesh.insert_vertex_on_edge(e, s)
                        .expect("an edge splits inside (0, 1)");
                }
            }
            mesh
        })
}
