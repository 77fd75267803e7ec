//! The thesis's cut patterns (its Fig. 5.1), shared by the cut bench and the thesis
//! tables.

use incise::CutPath;
use nalgebra::{Point2, Vector2};

/// The thesis's patterns (Fig. 5.1: straight-ish, curvy, flower-like) and a disc, each
/// intersecting about 150 triangles of the uncut 50 x 50 sheet (Table 5.1's 151 +- 3),
/// drawn in a window `span` wide centred on (0.5, 0.5). On the 300 x 300 sheet the window
/// is 49/299 wide: the same number of grid cells as the 50 x 50 sheet's 49, centred on a
/// cell's middle as there, so each path meets the same triangles in the same way (the
/// same cut, not just the same length).
pub fn thesis_patterns(span: f64) -> Vec<(&'static str, CutPath)> {
    thesis_patterns_at(span, Vector2::zeros())
}

/// [`thesis_patterns`] moved by `offset` (material units): the thesis cut each pattern
/// ten times at random places.
pub fn thesis_patterns_at(span: f64, offset: Vector2<f64>) -> Vec<(&'static str, CutPath)> {
    let p = |x: f64, y: f64| Point2::new(0.5 + (x - 0.5) * span, 0.5 + (y - 0.5) * span) + offset;
    let flower: Vec<Point2<f64>> = (0..=72)
        .map(|k| {
            let a = k as f64 / 72.0 * std::f64::consts::TAU;
            let r = 0.14 + 0.042 * (6.0 * a).cos();
            p(0.5 + r * a.cos(), 0.5 + r * a.sin())
        })
        .collect();
    vec![
        (
            "straight-ish",
            CutPath::polyline(&[p(-0.02, 0.77), p(1.02, 0.23)]).unwrap(),
        ),
        (
            "curvy",
            CutPath::cubic(p(-0.02, 0.5), p(0.3, 1.25), p(0.7, -0.25), p(1.02, 0.5)).unwrap(),
        ),
        ("flower-like", CutPath::polyline(&flower).unwrap()),
        ("disc", CutPath::circle(p(0.5, 0.5), 0.22 * span).unwrap()),
    ]
}

/// The thesis's Table 5.3 scenes on its 225-vertex (15 x 15) sheet: each scene's name, the
/// cuts made before the timed one, and the timed one.
pub fn small_sheet_scenes() -> Vec<(&'static str, Vec<CutPath>, CutPath)> {
    let p = Point2::new;
    let across = CutPath::cubic(p(-0.1, 0.45), p(0.3, 0.7), p(0.6, 0.3), p(1.1, 0.55)).unwrap();
    let down = CutPath::cubic(p(0.45, -0.1), p(0.3, 0.3), p(0.7, 0.6), p(0.55, 1.1)).unwrap();
    vec![
        ("single cut", vec![], across.clone()),
        ("intersecting cuts", vec![across], down),
        (
            "punch",
            vec![],
            CutPath::circle(p(0.5, 0.45), 0.25).unwrap(),
        ),
    ]
}
