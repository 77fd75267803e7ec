//! Robust orientation and in-circle tests. The signs are exact for any finite input, so
//! the triangulation never sees a contradictory pair of answers.

use nalgebra::Point2;

fn coord(p: &Point2<f64>) -> robust::Coord<f64> {
    robust::Coord { x: p.x, y: p.y }
}

/// Twice the signed area of triangle `a b c`, with the exact sign: positive when
/// counter-clockwise, negative when clockwise, zero only when exactly collinear.
#[inline]
pub fn orient2d(a: &Point2<f64>, b: &Point2<f64>, c: &Point2<f64>) -> f64 {
    robust::orient2d(coord(a), coord(b), coord(c))
}

/// Positive when `d` lies strictly inside the circle through counter-clockwise `a b c`,
/// negative outside, zero exactly on it (exact sign).
pub fn incircle(a: &Point2<f64>, b: &Point2<f64>, c: &Point2<f64>, d: &Point2<f64>) -> f64 {
    robust::incircle(coord(a), coord(b), coord(c), coord(d))
}

/// Whether two exact predicate values have strictly opposite signs. Compare the signs,
/// never the product: two tiny exact values (subnormal coordinates give orientations of
/// 1e-318) multiply to an underflowed zero (a fuzz finding: a vertex beside a sliver 1e-317
/// high was taken for one hanging on the sheet's edge).
pub fn opposite_signs(x: f64, y: f64) -> bool {
    (x > 0.0 && y < 0.0) || (x < 0.0 && y > 0.0)
}

/// The relative margin of [`clearly_incircle`]: thousands of times the error bound of the
/// floating-point in-circle determinant over its permanent, so no rounding passes it.
const CLEARLY_INSIDE_MARGIN: f64 = 1e-12;

/// Whether `d` lies inside the circle through counter-clockwise `a b c` by more than the
/// rounding of a floating-point evaluation could explain (a relative margin of
/// `CLEARLY_INSIDE_MARGIN`, 1e-12): a certain "inside", decided without the exact
/// arithmetic. For a choice between two valid triangulations (a Delaunay flip), where a
/// tie or near-tie means both diagonals are about as good: the exact evaluation is slow
/// precisely at ties (the four corners of every grid cell are cocircular) and could only
/// turn one into a flip of no value.
pub fn clearly_incircle(
    a: &Point2<f64>,
    b: &Point2<f64>,
    c: &Point2<f64>,
    d: &Point2<f64>,
) -> bool {
    let (adx, ady) = (a.x - d.x, a.y - d.y);
    let (bdx, bdy) = (b.x - d.x, b.y - d.y);
    let (cdx, cdy) = (c.x - d.x, c.y - d.y);
    let (alift, blift, clift) = (
        adx * adx + ady * ady,
        bdx * bdx + bdy * bdy,
        cdx * cdx + cdy * cdy,
    );
    let det = alift * (bdx * cdy - cdx * bdy)
        + blift * (cdx * ady - adx * cdy)
        + clift * (adx * bdy - bdx * ady);
    let permanent = ((bdx * cdy).abs() + (cdx * bdy).abs()) * alift
        + ((cdx * ady).abs() + (adx * cdy).abs()) * blift
        + ((adx * bdy).abs() + (bdx * ady).abs()) * clift;
    det > CLEARLY_INSIDE_MARGIN * permanent && det.is_finite()
}

/// The turn from `a` to `b` to `c`.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Orientation {
    /// Counter-clockwise (left turn).
    CounterClockwise,
    /// Clockwise (right turn).
    Clockwise,
    /// Exactly collinear.
    Collinear,
}

/// The exact orientation of `a b c`.
pub fn orientation(a: &Point2<f64>, b: &Point2<f64>, c: &Point2<f64>) -> Orientation {
    let d = orient2d(a, b, c);
    if d > 0.0 {
        Orientation::CounterClockwise
    } else if d < 0.0 {
        Orientation::Clockwise
    } else {
        Orientation::Collinear
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orientation_is_exact_for_nearly_collinear_points() {
        // The classic failure of naive arithmetic: points on a line through tiny offsets.
        let a = Point2::new(0.5, 0.5);
        let b = Point2::new(12.0, 12.0);
        let c = Point2::new(24.0, 24.0);
        assert_eq!(orientation(&a, &b, &c), Orientation::Collinear);
        let c2 = Point2::new(24.0, 24.0 + f64::EPSILON * 16.0);
        assert_eq!(orientation(&a, &b, &c2), Orientation::CounterClockwise);
    }

    #[test]
    fn incircle_signs() {
        let (a, b, c) = (
            Point2::new(0.0, 0.0),
            Point2::new(1.0, 0.0),
            Point2::new(0.0, 1.0),
        );
        assert!(incircle(&a, &b, &c, &Point2::new(0.5, 0.5)) > 0.0);
        assert!(incircle(&a, &b, &c, &Point2::new(2.0, 2.0)) < 0.0);
        assert_eq!(incircle(&a, &b, &c, &Point2::new(1.0, 1.0)), 0.0);
    }

    #[test]
    fn opposite_signs_of_tiny_values_do_not_underflow() {
        let (tiny, small) = (
            std::hint::black_box(-1.9e-318),
            std::hint::black_box(4.8e-13),
        );
        assert_eq!(tiny * small, 0.0, "the product underflows");
        assert!(opposite_signs(tiny, small));
        assert!(!opposite_signs(0.0, -1.0));
        assert!(!opposite_signs(2.0, 1e-320));
    }

    #[test]
    fn clearly_incircle_says_inside_only_beyond_rounding() {
        let (a, b, c) = (
            Point2::new(0.0, 0.0),
            Point2::new(1.0, 0.0),
            Point2::new(0.0, 1.0),
        );
        assert!(clearly_incircle(&a, &b, &c, &Point2::new(0.5, 0.5)));
        assert!(!clearly_incircle(&a, &b, &c, &Point2::new(2.0, 2.0)));
        // Cocircular, and a hair inside: a tie either way.
        assert!(!clearly_incircle(&a, &b, &c, &Point2::new(1.0, 1.0)));
        assert!(!clearly_incircle(
            &a,
            &b,
            &c,
            &Point2::new(1.0 - 1e-15, 1.0)
        ));
        assert!(clearly_incircle(&a, &b, &c, &Point2::new(1.0 - 1e-6, 1.0)));
        let huge = Point2::new(1e300, 1e300);
        assert!(!clearly_incircle(&a, &b, &huge, &Point2::new(0.5, 0.5)));
    }
}
