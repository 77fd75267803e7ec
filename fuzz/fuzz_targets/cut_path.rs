//! Cut paths on a fixed sheet: the bytes are read as control points (f64 pairs) of
//! polylines and cubics; every cut either keeps the mesh conformal with its area and
//! counts its pieces right, or is refused with the mesh unchanged.
#![no_main]

use incise::{CutOptions, CutPath, Mesh};
use libfuzzer_sys::fuzz_target;
use nalgebra::Point2;

fuzz_target!(|data: &[u8]| {
    let numbers: Vec<f64> = data
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8])))
        .collect();
    let points: Vec<Point2<f64>> = numbers
        .chunks_exact(2)
        .map(|c| Point2::new(c[0], c[1]))
        .collect();
    let mut mesh = Mesh::grid(12, 12, 1.0, 1.0).expect("a valid grid");
    let area = mesh.rest_area();
    for chunk in points.chunks(4) {
        let path = if chunk.len() == 4 && data.first().is_some_and(|b| b % 2 == 0) {
            CutPath::cubic(chunk[0], chunk[1], chunk[2], chunk[3])
        } else {
            CutPath::polyline(chunk)
        };
        let Ok(path) = path else { continue };
        let before = mesh.clone();
        match mesh.cut(&path, &CutOptions::default()) {
            Ok(report) => {
                assert!(mesh.is_conformal());
                // The pieces the cut counted (by Euler's formula on this grid) are a fresh
                // component search's.
                assert_eq!(report.pieces, mesh.components().count);
                // Every triangle the right way round, judged exactly.
                for t in 0..mesh.triangle_count() {
                    let c = mesh
                        .corners(incise::TriangleId(t as u32))
                        .expect("an id in range")
                        .map(|p| p.xy());
                    assert!(incise::geometry::orient2d(&c[0], &c[1], &c[2]) > 0.0);
                }
                assert!((mesh.rest_area() - area).abs() <= 1e-9 * area);
            }
            Err(_) => assert!(mesh == before),
        }
    }
});
