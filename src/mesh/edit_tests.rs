//! Unit tests of the edits: counts, crack flags, seams and refusals that change nothing.

use nalgebra::Point3;

use super::{EdgeKind, Mesh, TriangleId, VertexId};

fn crack_count(mesh: &Mesh) -> usize {
    mesh.edges()
        .iter()
        .filter(|e| e.kind() == EdgeKind::Crack)
        .count()
}

#[test]
fn inserting_on_an_interior_edge_bisects_both_triangles() {
    let mut mesh = Mesh::grid(3, 3, 1.0, 1.0).unwrap();
    let e = mesh.edge_between(VertexId(0), VertexId(4)).unwrap();
    let (v, t) = (mesh.vertex_count(), mesh.triangle_count());
    let m = mesh.insert_vertex_on_edge(e, 0.25).unwrap();
    assert_eq!((mesh.vertex_count(), mesh.triangle_count()), (v + 1, t + 2));
    assert_eq!(mesh.position(m).unwrap(), Point3::new(0.125, 0.125, 0.0));
    for &t in mesh.triangles_around(m) {
        assert_eq!(mesh.uv_at(t, m), Some(nalgebra::Point2::new(0.125, 0.125)));
    }
    assert_eq!(mesh.triangles_around(m).len(), 4);
    assert!((mesh.rest_area() - 1.0).abs() < 1e-15);
    mesh.check_conformity().unwrap();
}

/// Split every vertex on the grid's middle row, moving the triangles above it: the sheet
/// falls into two pieces joined by nothing, with crack edges on both sides.
#[test]
fn splitting_a_row_of_vertices_opens_a_crack() {
    let n = 5;
    let mut mesh = Mesh::grid(n, n, 1.0, 1.0).unwrap();
    let row = n / 2;
    for i in 0..n {
        let v = VertexId((row * n + i) as u32);
        let above: Vec<TriangleId> = mesh
            .triangles_around(v)
            .iter()
            .copied()
            .filter(|&t| {
                mesh.corners(t).unwrap().iter().map(|p| p.y).sum::<f64>()
                    > 3.0 * mesh.position(v).unwrap().y
            })
            .collect();
        mesh.split_vertex(v, &above).unwrap();
    }
    mesh.check_conformity().unwrap();
    assert_eq!(mesh.components().count, 2);
    assert_eq!(crack_count(&mesh), 2 * (n - 1));
    assert_eq!(mesh.vertex_count(), n * n + n);
    assert!((mesh.rest_area() - 1.0).abs() < 1e-15);
    // A crack edge split again stays a crack edge on both pieces.
    let crack = mesh
        .edges()
        .iter()
        .position(|e| e.kind() == EdgeKind::Crack)
        .unwrap();
    let m = mesh
        .insert_vertex_on_edge(super::EdgeId(crack as u32), 0.5)
        .unwrap();
    assert_eq!(
        crack_count(&mesh),
        2 * (n - 1) + 2,
        "split on both sides of the crack"
    );
    assert_eq!(mesh.seam_copies(m).len(), 2);
    mesh.check_conformity().unwrap();
}

#[test]
fn a_partial_split_keeps_the_tip_shared() {
    let mut mesh = Mesh::grid(5, 5, 1.0, 1.0).unwrap();
    // Split only vertex 12 (the centre) between its upper and lower triangles: a slit
    // whose two tips, 11 and 13, stay single.
    let v = VertexId(12);
    let above: Vec<TriangleId> = mesh
        .triangles_around(v)
        .iter()
        .copied()
        .filter(|&t| mesh.corners(t).unwrap().iter().map(|p| p.y).sum::<f64>() > 1.5)
        .collect();
    mesh.split_vertex(v, &above).unwrap();
    mesh.check_conformity().unwrap();
    assert_eq!(mesh.components().count, 1);
    assert_eq!(crack_count(&mesh), 4);
}

#[test]
fn refused_edits_leave_the_mesh_unchanged() {
    let mut mesh = Mesh::grid(4, 4, 1.0, 1.0).unwrap();
    let before = mesh.clone();
    assert!(mesh.insert_vertex_on_edge(super::EdgeId(0), 0.0).is_err());
    assert!(
        mesh.insert_vertex_on_edge(super::EdgeId(0), f64::NAN)
            .is_err()
    );
    assert!(
        mesh.insert_vertex_on_edge(super::EdgeId(9999), 0.5)
            .is_err()
    );
    assert!(mesh.split_vertex(VertexId(5), &[]).is_err());
    assert!(mesh.split_vertex(VertexId(5), &[TriangleId(17)]).is_err());
    let all = mesh.triangles_around(VertexId(5)).to_vec();
    assert!(mesh.split_vertex(VertexId(5), &all).is_err());
    // Children that do not tile the parent.
    let t = mesh.triangle(TriangleId(0)).unwrap().vertices;
    assert!(
        mesh.replace_triangles(&[(TriangleId(0), vec![[t[0], t[2], t[1]]])])
            .is_err()
    );
    assert!(
        mesh.replace_triangles(&[(TriangleId(0), vec![[t[0], t[1], VertexId(15)]])])
            .is_err()
    );
    assert!(mesh.replace_triangles(&[(TriangleId(0), vec![])]).is_err());
    assert!(
        mesh.add_vertex(Point3::new(f64::INFINITY, 0.0, 0.0))
            .is_err()
    );
    assert_eq!(mesh, before);
}

#[test]
fn index_replacement_reuses_the_parent_slot() {
    let mut mesh = Mesh::grid(3, 3, 1.0, 1.0).unwrap();
    let [a, b, c] = mesh.triangle(TriangleId(3)).unwrap().vertices;
    let centroid = (mesh.position(a).unwrap().coords
        + mesh.position(b).unwrap().coords
        + mesh.position(c).unwrap().coords)
        / 3.0;
    let m = mesh.add_vertex(Point3::from(centroid)).unwrap();
    let ids = mesh
        .replace_triangles(&[(TriangleId(3), vec![[a, b, m], [b, c, m], [c, a, m]])])
        .unwrap();
    assert_eq!(ids, vec![vec![TriangleId(3), TriangleId(8), TriangleId(9)]]);
    assert!(
        ids[0]
            .iter()
            .all(|&t| mesh.triangle(t).unwrap().origin == super::OriginId(3))
    );
    let ratio: f64 = ids[0].iter().map(|&t| mesh.area_ratio(t).unwrap()).sum();
    assert!((ratio - 1.0).abs() < 1e-12);
    mesh.check_conformity().unwrap();
}

/// A triangle a few tenths of a micrometre across, half a unit from the origin (as
/// refinement makes beside a vertex of a sphere), knows its area only to its
/// coordinates' rounding: bisecting it is no tiling error.
#[test]
fn bisecting_a_tiny_triangle_far_from_the_origin_is_accepted() {
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    for _ in 0..200 {
        let centre = Point3::new(0.3 + next(), 0.2 + next(), 0.4 + next());
        let mut corner = || centre + nalgebra::Vector3::new(next(), next(), next()) * 6e-7;
        let (a, b, c, d) = (corner(), corner(), corner(), corner());
        let positions: Vec<[f64; 3]> = [a, b, c, d].iter().map(|p| p.coords.into()).collect();
        // Two triangles on edge a-b, wound alike about their (folded) normals.
        let Ok(mut mesh) = Mesh::from_indexed(&positions, &[[0, 1, 2], [1, 0, 3]]) else {
            continue;
        };
        let e = mesh.edge_between(VertexId(0), VertexId(1)).unwrap();
        mesh.insert_vertex_on_edge(e, 0.5).unwrap();
        mesh.check_conformity().unwrap();
    }
}
