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
        let back = Mesh::from_obj_str(&mesh.to_obj()).unwrap();
        prop_assert_eq!(back.positions(), mesh.positions());
        prop_assert_eq!(back.uvs(), mesh.uvs());
        prop_assert_eq!(back.indices(), mesh.indices());
    }

    /// Arbitrary text never panics the parser.
    #[test]
    fn arbitrary_text_never_panics(text in "(v|vt|f|#|-|/| |[0-9]|\\.|e|\n){0,200}") {
        let _ = Mesh::from_obj_str(&text);
    }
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
        line_of(&format!(
            "{good}vt 0 0\nvt 1 0\nf 1/1 2/2 3/1\nf 1/2 3/1 2/2\n"
        )),
        7
    );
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
    assert_eq!(mesh.uvs().unwrap()[2], nalgebra::Point2::new(1.0, 1.0));
    mesh.check_conformity().unwrap();
}
