//! Building meshes: generators, validation that names the offending item, adjacency and
//! components.

mod common;

use incise::{EdgeKind, Error, Mesh, TriangleId, VertexId};
use proptest::prelude::*;

#[test]
fn the_thesis_sheet_has_2500_vertices_and_4802_triangles() {
    let mesh = Mesh::grid(50, 50, 1.0, 1.0).unwrap();
    assert_eq!(mesh.vertex_count(), 2500);
    assert_eq!(mesh.triangle_count(), 4802);
    assert!(mesh.is_conformal());
    assert_eq!(mesh.components().count, 1);
    assert!((mesh.rest_area() - 1.0).abs() < 1e-12);
    let boundary = mesh
        .edges()
        .iter()
        .filter(|e| e.kind() == EdgeKind::Boundary)
        .count();
    assert_eq!(boundary, 4 * 49);
}

#[test]
fn the_disc_has_the_stated_counts() {
    for rings in 1..6 {
        let mesh = Mesh::disc(2.0, rings).unwrap();
        assert_eq!(mesh.vertex_count(), 1 + 3 * rings * (rings + 1));
        assert_eq!(mesh.triangle_count(), 6 * rings * rings);
        mesh.check_conformity().unwrap();
        // The disc's area approaches pi r^2 from below (inscribed polygon).
        let area = mesh.rest_area();
        assert!(area < std::f64::consts::PI * 4.0 && area > 0.8 * std::f64::consts::PI * 4.0);
    }
}

#[test]
fn generator_parameters_are_validated_by_name() {
    let field = |r: incise::Result<Mesh>| match r {
        Err(Error::InvalidField { field, .. }) => field,
        other => panic!("{other:?}"),
    };
    assert_eq!(field(Mesh::grid(1, 5, 1.0, 1.0)), "grid.nx");
    assert_eq!(field(Mesh::grid(5, 0, 1.0, 1.0)), "grid.ny");
    assert_eq!(field(Mesh::grid(5, 5, 0.0, 1.0)), "grid.width");
    assert_eq!(field(Mesh::grid(5, 5, 1.0, f64::NAN)), "grid.height");
    assert_eq!(field(Mesh::grid(usize::MAX, 5, 1.0, 1.0)), "grid");
    assert_eq!(field(Mesh::disc(-1.0, 3)), "disc.radius");
    assert_eq!(field(Mesh::disc(1.0, 0)), "disc.rings");
}

const SQUARE: [[f64; 3]; 4] = [
    [0.0, 0.0, 0.0],
    [1.0, 0.0, 0.0],
    [1.0, 1.0, 0.0],
    [0.0, 1.0, 0.0],
];

#[test]
fn each_kind_of_bad_input_names_its_item() {
    let mut nan = SQUARE;
    nan[2][1] = f64::NAN;
    assert!(matches!(
        Mesh::from_indexed(&nan, &[[0, 1, 2]]),
        Err(Error::NonFiniteCoordinate {
            vertex: 2,
            axis: "y",
            ..
        })
    ));
    assert!(matches!(
        Mesh::from_indexed(&SQUARE, &[[0, 1, 2], [0, 2, 7]]),
        Err(Error::VertexIndexOutOfRange {
            triangle: 1,
            index: 7,
            count: 4
        })
    ));
    assert!(matches!(
        Mesh::from_indexed(&SQUARE, &[[0, 1, 1]]),
        Err(Error::RepeatedVertex {
            triangle: 0,
            vertex: 1
        })
    ));
    let collinear = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]];
    assert!(matches!(
        Mesh::from_indexed(&collinear, &[[0, 1, 2]]),
        Err(Error::ZeroAreaTriangle { triangle: 0, .. })
    ));
    let fan = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.5, 1.0, 0.0],
        [0.5, -1.0, 0.0],
        [0.5, 0.0, 1.0],
    ];
    assert!(matches!(
        Mesh::from_indexed(&fan, &[[0, 1, 2], [1, 0, 3], [0, 1, 4]]),
        Err(Error::NonManifoldEdge {
            a: 0,
            b: 1,
            triangles: [0, 1, 2]
        })
    ));
    assert!(matches!(
        Mesh::from_indexed(&SQUARE, &[[0, 1, 2], [0, 3, 2]]),
        Err(Error::InconsistentOrientation {
            a: 0,
            b: 2,
            first: 0,
            second: 1
        })
    ));
    let uv_short = Mesh::from_indexed_with_uvs(&SQUARE, &[[0.0, 0.0]], &[[0, 1, 2]]);
    assert!(matches!(uv_short, Err(Error::InvalidField { field, .. }) if field == "uvs"));
    // Error messages carry the item.
    let msg = Mesh::from_indexed(&SQUARE, &[[0, 1, 9]])
        .unwrap_err()
        .to_string();
    assert!(msg.contains("triangle 0") && msg.contains('9'), "{msg}");
}

#[test]
fn adjacency_queries_agree_with_the_tables() {
    let mesh = Mesh::grid(4, 3, 3.0, 2.0).unwrap();
    for (t, tri) in mesh.triangles().iter().enumerate() {
        let t = TriangleId(t as u32);
        for i in 0..3 {
            let e = tri.edges[i];
            assert_eq!(mesh.neighbour(t, i), mesh.neighbour_across(t, e));
            if let Some(n) = mesh.neighbour(t, i) {
                assert!(mesh.triangle(n).unwrap().edges.contains(&e));
            }
        }
    }
    assert_eq!(mesh.triangles_around(VertexId(5)).len(), 6);
    assert_eq!(mesh.vertex_neighbours(VertexId(5)).len(), 6);
    assert!(mesh.triangles_around(VertexId(999)).is_empty());
    assert_eq!(mesh.neighbour(TriangleId(999), 0), None);
}

proptest! {
    #![proptest_config(common::config(256))]

    /// Every generated and edited sheet passes the conformity check and keeps its area.
    #[test]
    fn generated_and_edited_sheets_are_conformal(mesh in common::strategies::edited_sheet()) {
        prop_assert_eq!(mesh.check_conformity(), Ok(()));
        for t in 0..mesh.triangle_count() {
            prop_assert!(mesh.area(TriangleId(t as u32)).unwrap() > 0.0);
        }
        let components = mesh.components();
        prop_assert!(components.count >= 1);
        prop_assert!(components.of_vertex.iter().all(|&c| (c as usize) < components.count));
    }

    /// from_indexed rebuilds the same topology from a mesh's own index list.
    #[test]
    fn from_indexed_round_trips_a_sheet(mesh in common::strategies::sheet()) {
        let positions: Vec<[f64; 3]> = mesh.positions().iter().map(|p| [p.x, p.y, p.z]).collect();
        let triangles: Vec<[u32; 3]> = mesh.indices().chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
        let rebuilt = Mesh::from_indexed(&positions, &triangles).unwrap();
        prop_assert_eq!(rebuilt.edge_count(), mesh.edge_count());
        prop_assert_eq!(rebuilt.indices(), mesh.indices());
    }
}

#[test]
fn ids_out_of_range_are_none_not_a_panic() {
    let mesh = Mesh::grid(3, 3, 1.0, 1.0).unwrap();
    let (v, t, e) = (VertexId(9), TriangleId(8), incise::EdgeId(16));
    assert!(mesh.position(v).is_none() && mesh.triangle(t).is_none() && mesh.edge(e).is_none());
    assert!(mesh.corners(t).is_none() && mesh.area(t).is_none() && mesh.aspect_ratio(t).is_none());
    assert!(
        mesh.area_ratio(t).is_none()
            && mesh.min_angle_deg(t).is_none()
            && mesh.edge_lengths(t).is_none()
    );
    assert!(mesh.origin_area(incise::OriginId(8)).is_none());
    assert!(mesh.triangles_around(v).is_empty() && mesh.seam_copies(v).is_empty());
    assert!(mesh.edge_between(v, VertexId(0)).is_none() && mesh.neighbour(t, 0).is_none());
    assert!(mesh.position(VertexId(8)).is_some() && mesh.triangle(TriangleId(7)).is_some());
}

#[cfg(feature = "mint")]
#[test]
fn mint_types_convert_at_the_interface() {
    let mesh = incise::Mesh::grid(3, 3, 1.0, 1.0).unwrap();
    let p: incise::mint::Point3<f64> = mesh.positions()[4].into();
    assert_eq!((p.x, p.y), (0.5, 0.5));
    let back: nalgebra::Point3<f64> = p.into();
    assert_eq!(back, mesh.positions()[4]);
}

#[test]
fn a_boundary_vertex_slides_only_along_its_straight_piece_of_the_outline() {
    // Grid 5 x 5 on the unit square: vertex 2 is (0.5, 0) on the bottom edge, vertex 0
    // the corner, vertex 12 the centre.
    let mut mesh = Mesh::grid(5, 5, 1.0, 1.0).unwrap();
    let area = mesh.rest_area();
    let before = mesh.clone();
    // Off the line y = 0, past a neighbour, and a corner (whose outline turns): refused,
    // nothing changed.
    for (v, to) in [(2, (0.55, 0.01)), (2, (0.8, 0.0)), (0, (0.1, 0.0))] {
        assert!(
            mesh.move_vertex_within_star(VertexId(v), nalgebra::Point2::new(to.0, to.1))
                .is_err()
        );
        assert_eq!(mesh, before);
    }
    // Along the line, between its neighbours: moved, outline and area kept.
    mesh.move_vertex_within_star(VertexId(2), nalgebra::Point2::new(0.6, 0.0))
        .unwrap();
    assert_eq!(mesh.position(VertexId(2)).unwrap().x, 0.6);
    assert!((mesh.rest_area() - area).abs() <= 1e-15);
    mesh.check_conformity().unwrap();
    // An interior vertex moves freely inside its star.
    mesh.move_vertex_within_star(VertexId(12), nalgebra::Point2::new(0.52, 0.47))
        .unwrap();
    mesh.check_conformity().unwrap();
}

#[test]
fn a_vertex_moved_a_hair_above_the_outline_is_refused_rather_than_left_flat() {
    // Grid 6 x 6 on the unit square: vertex 10 is (0.8, 0.2), its star reaching down to
    // the bottom edge. A target 7e-304 above that edge lies in the star and folds no
    // triangle by exact orientation, yet leaves one flat where the conformity check
    // measures it (a hunt of the public edits found it accepted).
    let mut mesh = Mesh::grid(6, 6, 1.0, 1.0).unwrap();
    let before = mesh.clone();
    let to = nalgebra::Point2::new(0.607_142_857_142_857_2, 7.291_122_019_556_398e-304);
    assert!(mesh.move_vertex_within_star(VertexId(10), to).is_err());
    assert_eq!(mesh, before);
}
