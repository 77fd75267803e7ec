//! The conformity check accepts every mesh the public API makes and rejects each kind of
//! injected defect, naming it. Defects are injected straight into the tables, which only
//! code inside the crate can reach.

use nalgebra::Point3;
use proptest::prelude::*;

use super::{Defect, Mesh, NO_TRIANGLE, TriangleId, VertexId};
use crate::Error;

/// A grid of random size and extent, with random edge insertions and vertex splits applied
/// through the public edits.
fn edited_mesh() -> impl Strategy<Value = Mesh> {
    (
        2usize..9,
        2usize..9,
        0.1f64..10.0,
        0.1f64..10.0,
        prop::collection::vec(
            (any::<u32>(), 0.05f64..0.95, any::<bool>(), any::<u32>()),
            0..12,
        ),
    )
        .prop_map(|(nx, ny, w, h, edits)| {
            let mut mesh = Mesh::grid(nx, ny, w, h).unwrap();
            for (pick, s, split, subset) in edits {
                if split {
                    let v = VertexId(pick % mesh.vertex_count() as u32);
                    let star = mesh.triangles_around(v).to_vec();
                    if star.len() < 2 {
                        continue;
                    }
                    let moved: Vec<TriangleId> = star
                        .iter()
                        .enumerate()
                        .filter(|(i, _)| subset >> (i % 32) & 1 == 1)
                        .map(|(_, t)| *t)
                        .take(star.len() - 1)
                        .collect();
                    if !moved.is_empty() {
                        mesh.split_vertex(v, &moved).unwrap();
                    }
                } else {
                    let e = super::EdgeId(pick % mesh.edge_count() as u32);
                    mesh.insert_vertex_on_edge(e, s).unwrap();
                }
            }
            mesh
        })
}

fn defect(mesh: &Mesh) -> Defect {
    match mesh.check_conformity() {
        Err(Error::NotConformal(d)) => d,
        other => panic!("expected a defect, got {other:?}"),
    }
}

fn interior_edge(mesh: &Mesh, pick: u32) -> Option<usize> {
    let interior: Vec<usize> = (0..mesh.edges.len())
        .filter(|&e| mesh.edges[e].triangles[1] != NO_TRIANGLE)
        .collect();
    (!interior.is_empty()).then(|| interior[pick as usize % interior.len()])
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn accepts_every_edited_mesh(mesh in edited_mesh()) {
        prop_assert_eq!(mesh.check_conformity(), Ok(()));
    }

    #[test]
    fn rejects_a_flipped_triangle(mut mesh in edited_mesh(), pick in any::<u32>()) {
        let Some(e) = interior_edge(&mesh, pick) else { return Ok(()) };
        let t = mesh.edges[e].triangles[0] as usize;
        mesh.triangles[t].vertices.swap(1, 2);
        let d = defect(&mesh);
        prop_assert!(matches!(d, Defect::OrientationMismatch { .. }), "{:?}", d);
    }

    #[test]
    fn rejects_a_duplicate_triangle(mut mesh in edited_mesh(), pick in any::<u32>()) {
        let t = pick as usize % mesh.triangles.len();
        let copy = mesh.triangles[t];
        mesh.triangles.push(copy);
        prop_assert_eq!(defect(&mesh), Defect::DuplicateTriangle { first: t as u32, second: mesh.triangles.len() as u32 - 1 });
    }

    #[test]
    fn rejects_a_degenerate_triangle(mut mesh in edited_mesh(), pick in any::<u32>()) {
        let t = pick as usize % mesh.triangles.len();
        let v = mesh.triangles[t].vertices;
        mesh.triangles[t].vertices[2] = v[0];
        let d = defect(&mesh);
        prop_assert!(matches!(d, Defect::DegenerateTriangle { .. }), "{:?}", d);
    }

    #[test]
    fn rejects_a_third_triangle_on_an_edge(mut mesh in edited_mesh(), pick in any::<u32>()) {
        let Some(e) = interior_edge(&mesh, pick) else { return Ok(()) };
        let [a, b] = mesh.edges[e].vertices;
        let far = mesh.add_vertex(Point3::new(-50.0, -50.0, 1.0)).unwrap();
        let mut extra = mesh.triangles[0];
        extra.vertices = [a, b, far];
        mesh.triangles.push(extra);
        prop_assert_eq!(defect(&mesh), Defect::NonManifoldEdge { a: a.0, b: b.0 });
    }

    #[test]
    fn rejects_a_hanging_node(mut mesh in edited_mesh(), pick in any::<u32>(), s in 0.1f64..0.9) {
        let Some(e) = interior_edge(&mesh, pick) else { return Ok(()) };
        let t = TriangleId(mesh.edges[e].triangles[0]);
        let v = mesh.triangles[t.index()].vertices;
        let i = (0..3).find(|&i| mesh.edge_between(v[i], v[(i + 1) % 3]) == Some(super::EdgeId(e as u32))).unwrap();
        let (a, b, c) = (v[i], v[(i + 1) % 3], v[(i + 2) % 3]);
        let p = mesh.position(a).unwrap() + (mesh.position(b).unwrap() - mesh.position(a).unwrap()) * s;
        let m = mesh.add_vertex(p).unwrap();
        // Split only one side of the edge: the neighbour keeps the whole edge.
        mesh.replace_triangles(&[(t, vec![[a, m, c], [m, b, c]])]).unwrap();
        prop_assert_eq!(defect(&mesh), Defect::HangingNode { vertex: m.0, a: a.min(b).0, b: a.max(b).0 });
    }

    #[test]
    fn rejects_an_isolated_vertex(mut mesh in edited_mesh()) {
        let v = mesh.add_vertex(Point3::new(0.5, 0.5, 3.0)).unwrap();
        prop_assert_eq!(defect(&mesh), Defect::IsolatedVertex { vertex: v.0 });
    }

    #[test]
    fn rejects_a_corrupt_edge_table(mut mesh in edited_mesh(), pick in any::<u32>(), kind in 0u8..3) {
        let e = pick as usize % mesh.edges.len();
        match kind {
            0 => { mesh.edges.pop(); }
            1 => { mesh.edges[e].triangles = [mesh.edges[e].triangles[0], NO_TRIANGLE].map(|t| if t == NO_TRIANGLE { NO_TRIANGLE } else { (t + 1) % mesh.triangles.len() as u32 }); }
            _ => { let other = (e + 1) % mesh.edges.len(); mesh.edges.swap(e, other); }
        }
        let d = defect(&mesh);
        prop_assert!(matches!(d, Defect::EdgeTable { .. }), "{:?}", d);
    }

    #[test]
    fn rejects_a_corrupt_star(mut mesh in edited_mesh(), pick in any::<u32>()) {
        let v = pick as usize % mesh.stars.len();
        mesh.stars[v].pop();
        mesh.stars[v].push(TriangleId(mesh.triangles.len() as u32 + 5));
        prop_assert_eq!(defect(&mesh), Defect::Star { vertex: v as u32 });
    }
}

#[test]
fn a_sliver_whose_apex_lies_a_hair_from_its_base_is_conformal() {
    // Found by the cut_path fuzz target: a cut a hair inside the sheet's edge leaves a
    // sliver between crack and boundary; its apex (and the apex's crack copy) lies within
    // the hanging-node tolerance of the base without hanging on it.
    let positions = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.5, 5e-10, 0.0],
        [0.5, 1.0, 0.0],
    ];
    let mesh = Mesh::from_indexed(&positions, &[[0, 1, 2], [0, 2, 3], [2, 1, 3]]).unwrap();
    assert!(mesh.check_conformity().is_ok());
}

#[test]
fn a_flat_triangle_is_not_conformal_and_is_counted() {
    // The apex of the first triangle pulled to 1e-13 of its base's length above it:
    // positive area, but flatter than any mesh the constructor accepts.
    let positions = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.5, 0.5, 0.0],
        [0.5, 1.0, 0.0],
    ];
    let mut mesh = Mesh::from_indexed(&positions, &[[0, 1, 2], [0, 2, 3], [2, 1, 3]]).unwrap();
    assert!(mesh.is_conformal());
    mesh.positions[2] = Point3::new(0.5, 1e-13, 0.0);
    assert!(mesh.area_of(TriangleId(0)) > 0.0);
    assert!(matches!(
        mesh.check_conformity(),
        Err(Error::NotConformal(Defect::FlatTriangle { triangle: 0 }))
    ));
    assert_eq!(mesh.quality().flat_triangles, 1);
}
