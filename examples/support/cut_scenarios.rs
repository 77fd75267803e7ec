//! The cut scenarios as data: a sheet and the cuts made on it in turn. Shared
//! by the cut_quality example (its scenario table) and tests/cut_scenarios.rs (the
//! refinement aims), so both measure the same cuts.

use incise::curve::CutPath;
use nalgebra::Point2;

fn p(x: f64, y: f64) -> Point2<f64> {
    Point2::new(x, y)
}

/// A scenario: its name, its sheet (grid vertices per side) and the cuts made on it in
/// turn, each one `cut_all` call.
pub type Scenario = (&'static str, usize, Vec<Vec<CutPath>>);

/// Every scenario.
pub fn all() -> Result<Vec<Scenario>, incise::Error> {
    let mut flower: Vec<Point2<f64>> = (0..=60)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / 60.0;
            let r = 0.25 + 0.08 * (5.0 * a).cos();
            p(0.5 + r * a.cos(), 0.5 + r * a.sin())
        })
        .collect();
    flower[60] = flower[0];
    let h = 1.0 / 19.0;
    let cross_a = CutPath::cubic(p(-0.1, 0.43), p(0.3, 0.6), p(0.6, 0.3), p(1.1, 0.57))?;
    let cross_b = CutPath::cubic(p(0.47, -0.1), p(0.3, 0.3), p(0.7, 0.6), p(0.52, 1.1))?;
    Ok(vec![
        (
            "smooth cut through",
            20,
            vec![vec![CutPath::cubic(
                p(-0.1, 0.45),
                p(0.3, 0.8),
                p(0.6, 0.2),
                p(1.1, 0.55),
            )?]],
        ),
        (
            "partial cut",
            20,
            vec![vec![CutPath::cubic(
                p(-0.1, 0.45),
                p(0.2, 0.6),
                p(0.4, 0.3),
                p(0.55, 0.52),
            )?]],
        ),
        (
            "slit",
            20,
            vec![vec![CutPath::cubic(
                p(0.23, 0.41),
                p(0.4, 0.6),
                p(0.6, 0.3),
                p(0.77, 0.52),
            )?]],
        ),
        (
            "cross cuts, one call",
            20,
            vec![vec![cross_a.clone(), cross_b.clone()]],
        ),
        (
            "cross cuts, two calls",
            20,
            vec![vec![cross_a], vec![cross_b]],
        ),
        (
            "re-cut across two cracks",
            20,
            vec![
                vec![CutPath::cubic(
                    p(0.2, 0.5),
                    p(0.4, 0.55),
                    p(0.6, 0.45),
                    p(0.8, 0.5),
                )?],
                vec![CutPath::cubic(
                    p(0.5, 0.3),
                    p(0.45, 0.45),
                    p(0.55, 0.55),
                    p(0.5, 0.7),
                )?],
                vec![CutPath::polyline(&[p(0.33, -0.1), p(0.37, 1.1)])?],
            ],
        ),
        (
            "circle punch",
            20,
            vec![vec![CutPath::circle(p(0.5, 0.5), 0.2)?]],
        ),
        (
            "corner out, cut again",
            20,
            vec![
                vec![CutPath::polyline(&[p(0.62, -0.1), p(1.1, 0.38)])?],
                vec![CutPath::polyline(&[p(0.85, -0.1), p(1.1, 0.1)])?],
                vec![CutPath::polyline(&[
                    p(0.93, -0.1),
                    p(0.71, 0.2),
                    p(1.1, 0.16),
                ])?],
            ],
        ),
        (
            "flower polyline",
            20,
            vec![vec![CutPath::polyline(&flower)?]],
        ),
        (
            "self-intersecting cubic",
            20,
            vec![vec![CutPath::cubic(
                p(0.2, 0.3),
                p(1.1, 0.9),
                p(-0.1, 0.9),
                p(0.8, 0.3),
            )?]],
        ),
        (
            "along a grid line",
            11,
            vec![vec![CutPath::polyline(&[p(-0.1, 0.5), p(1.1, 0.5)])?]],
        ),
        (
            "through grid vertices",
            11,
            vec![vec![CutPath::polyline(&[p(0.1, -0.2), p(0.6, 1.2)])?]],
        ),
        (
            "tangent to edges",
            11,
            vec![vec![CutPath::new(vec![incise::curve::Segment::bezier(
                &[p(-0.1, 0.2), p(0.5, 0.8), p(1.1, 0.2)],
            )?])?]],
        ),
        (
            "circle inside one triangle",
            20,
            vec![vec![CutPath::circle(p(5.7 * h, 7.25 * h), 0.08 * h)?]],
        ),
    ])
}
