//! Any bytes as an OBJ file: a mesh that passes the conformity check, or an error naming
//! the line.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(mesh) = incise::Mesh::from_obj_str(text) {
        assert!(mesh.is_conformal());
        let again = incise::Mesh::from_obj_str(&mesh.to_obj()).expect("round trip");
        assert_eq!(again.triangle_count(), mesh.triangle_count());
    }
});
