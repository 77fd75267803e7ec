//! OBJ import and export: exact round trips and errors with line numbers.

mod common;

use incise::{Error, Mesh};
use proptest::prelude::*;

proptest! {
    #![proptest_config(common::config(256))]

    /// Export then import gives back the same positions, texture coordinates and
    /// triangles, bit for bit.
    #[test]
    fn obj_round_trip_is_exact(mesh in common::strategies::edited_sheet()) {
        let back = match Mesh::from_obj_str(&mesh.to_obj()) {
            Ok(back) => back,
            Err(e) => {
                // A random vertex split can leave two fans meeting at a point, which a
                // file may not hold: then that vertex must be one.
                let text = e.to_string();
                let v: usize = text
                    .split("vertex ")
                    .nth(1)
                    .and_then(|r| r.split(' ').next())
                    .and_then(|n| n.parse().ok())
                    .expect("names the vertex");
                prop_assert!(text.contains("bowtie"), "{text}");
                prop_assert!(fans(&mesh, incise::VertexId(v as u32 - 1)) > 1);
                return Ok(());
            }
        };
        prop_assert_eq!(back.positions(), mesh.positions());
        prop_assert_eq!(back.corner_uvs(), mesh.corner_uvs());
        prop_assert_eq!(back.indices(), mesh.indices());
    }

    /// Arbitrary text never panics the parser.
    #[test]
    fn arbitrary_text_never_panics(text in "(v|vt|f|#|-|/| |[0-9]|\\.|e|\n){0,200}") {
        let _ = Mesh::from_obj_str(&text);
    }
}

/// The fans of triangles around `v`: its star split where no edge at `v` joins two.
fn fans(mesh: &Mesh, v: incise::VertexId) -> usize {
    let star = mesh.triangles_around(v).to_vec();
    let mut label: Vec<usize> = (0..star.len()).collect();
    for _ in 0..star.len() {
        for (i, &t) in star.iter().enumerate() {
            for (j, &u) in star.iter().enumerate() {
                let shared = mesh
                    .triangle(t)
                    .unwrap()
                    .vertices
                    .iter()
                    .filter(|w| mesh.triangle(u).unwrap().vertices.contains(w) && **w != v)
                    .count();
                let joined = shared == 1
                    && mesh
                        .edge_between(v, {
                            let tv = mesh.triangle(t).unwrap().vertices;
                            *tv.iter()
                                .find(|w| {
                                    **w != v && mesh.triangle(u).unwrap().vertices.contains(w)
                                })
                                .unwrap()
                        })
                        .is_some_and(|e| mesh.edge(e).unwrap().triangles().1.is_some());
                if i != j && joined {
                    let m = label[i].min(label[j]);
                    label[i] = m;
                    label[j] = m;
                }
            }
        }
    }
    label.sort_unstable();
    label.dedup();
    label.len()
}

#[test]
fn deformed_positions_are_written_and_checked() {
    let mesh = Mesh::grid(3, 3, 1.0, 1.0).unwrap();
    let moved: Vec<_> = mesh
        .positions()
        .iter()
        .map(|p| p + nalgebra::Vector3::new(0.0, 0.0, 0.25))
        .collect();
    let text = mesh.to_obj_with_positions(&moved).unwrap();
    assert_eq!(Mesh::from_obj_str(&text).unwrap().positions(), &moved[..]);
    assert!(mesh.to_obj_with_positions(&moved[..3]).is_err());
}

fn line_of(text: &str) -> usize {
    match Mesh::from_obj_str(text) {
        Err(Error::Obj { line, .. }) => line,
        other => panic!("expected an OBJ error, got {other:?}"),
    }
}

#[test]
fn malformed_files_name_the_line() {
    let good = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    assert_eq!(line_of("v 0 0 0\nv 1 zero 0\n"), 2);
    assert_eq!(line_of("v 0 0\n"), 1);
    assert_eq!(line_of(&format!("{good}f 1 2 4\n")), 4);
    assert_eq!(line_of(&format!("{good}f 1 2\n")), 4);
    assert_eq!(line_of(&format!("{good}f 1 2 0\n")), 4);
    assert_eq!(line_of(&format!("{good}# comment\nf 1 2 2\n")), 5);
    assert_eq!(line_of(&format!("{good}v 1 1 0\nf 1 2 3\nf 1 2 4\n")), 6);
    assert_eq!(line_of(&format!("{good}bogus 1\n")), 4);
    assert_eq!(line_of(&format!("{good}v 1e999 0 0\n")), 4);
    assert_eq!(
        line_of(&format!("{good}vt 0 0\nf 1/1 2/1 3/1\nf 1 2 3\n")),
        6
    );
    assert_eq!(line_of(&format!("{good}f 1 2 -9223372036854775808\n")), 4);
}

#[test]
fn polygons_negative_indices_and_texture_coordinates_are_read() {
    let text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\nf -4/1/1 -3/2/1 -2/3/1 -1/4/1\n";
    let mesh = Mesh::from_obj_str(text).unwrap();
    assert_eq!(mesh.triangle_count(), 2);
    assert_eq!(
        mesh.uv_at(incise::TriangleId(0), incise::VertexId(2)),
        Some(nalgebra::Point2::new(1.0, 1.0))
    );
    mesh.check_conformity().unwrap();
}

/// A 3 x 3 grid of squares (4 x 4 vertices) as quads; `uv_of(i, j, face)` gives the texture
/// coordinate of vertex (i, j) in face `face`.
fn quads(uv_of: &dyn Fn(usize, usize, usize) -> [f64; 2], skip: &[usize]) -> String {
    let mut text = String::new();
    for j in 0..4 {
        for i in 0..4 {
            text.push_str(&format!("v {} {} 0\n", i as f64, j as f64));
        }
    }
    let mut vt = 0;
    for f in 0..9 {
        if skip.contains(&f) {
            continue;
        }
        let (i, j) = (f % 3, f / 3);
        let corners = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
        let mut face = String::from("f");
        for (ci, cj) in corners {
            let [u, v] = uv_of(ci, cj, f);
            text.push_str(&format!("vt {u} {v}\n"));
            vt += 1;
            face.push_str(&format!(" {}/{vt}", cj * 4 + ci + 1));
        }
        text.push_str(&face);
        text.push('\n');
    }
    text
}

#[test]
fn a_textured_model_with_a_seam_and_a_hole_is_read_and_written_per_corner() {
    // The right column of squares has its own texture chart: the edges along x = 2 are a
    // seam. The middle square is a hole.
    let uv = |i: usize, j: usize, f: usize| {
        let chart = if f % 3 == 2 { 10.0 } else { 0.0 };
        [chart + i as f64 / 3.0, j as f64 / 3.0]
    };
    let text = quads(&uv, &[4]);
    let (mesh, input) = Mesh::read_obj_str(&text).unwrap();
    assert_eq!(input.triangles, 16);
    assert_eq!(input.vertices, 16);
    assert_eq!(input.dropped_vertices, 0);
    assert_eq!(input.boundary_loops, 2, "the outline and the hole's rim");
    assert_eq!(
        input.seam_edges, 2,
        "the edges along x = 2 the hole does not border"
    );
    let back = Mesh::from_obj_str(&mesh.to_obj()).unwrap();
    assert_eq!(back.corner_uvs(), mesh.corner_uvs());
    assert_eq!(back.seam_edge_count(), 2);
}

#[test]
fn unused_vertices_are_dropped_and_counted_and_a_bowtie_is_refused() {
    let text = "v 0 0 0\nv 9 9 9\nv 1 0 0\nv 0 1 0\nf 1 3 4\n";
    let (mesh, input) = Mesh::read_obj_str(text).unwrap();
    assert_eq!((input.vertices, input.dropped_vertices), (3, 1));
    assert_eq!(mesh.positions()[1], nalgebra::Point3::new(1.0, 0.0, 0.0));
    // Two triangles sharing only vertex 1.
    let bowtie = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv -1 0 0\nv 0 -1 0\nf 1 2 3\nf 1 4 5\n";
    let err = Mesh::from_obj_str(bowtie).unwrap_err().to_string();
    assert!(err.contains("vertex 1") && err.contains("bowtie"), "{err}");
}

#[test]
fn a_concave_polygon_face_is_split_into_triangles_inside_it() {
    // An L-shaped hexagon: fanned from its first corner it would cover outside itself.
    let text = "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\nf 3 4 5 6 1 2\n";
    let mesh = Mesh::from_obj_str(text).unwrap();
    assert_eq!(mesh.triangle_count(), 4);
    assert!(
        (mesh.rest_area() - 3.0).abs() < 1e-12,
        "{}",
        mesh.rest_area()
    );
    mesh.check_conformity().unwrap();
}
