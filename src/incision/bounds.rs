//! How far a chord strays from its stretch of path: the hull bound that spares sampling,
//! the sampled deviation, the subdivision of a stretch to the chordal tolerance, and the
//! point of largest curvature the thesis's rule adds (3.1.2).

use nalgebra::Point2;

use smallvec::SmallVec;

use super::places::ROUNDING;
use crate::curve::CutPath;

/// A stretch whose largest curvature times its chord is under this turns by less than a
/// micro-radian, about: it is straight, and the curvature rule adds no point to it.
const STRAIGHT_STRETCH: f64 = 1e-6;

/// A chord bound and the chord ends it was found for.
#[derive(Copy, Clone, Debug)]
pub(super) struct ChordBound {
    pub deviation: f64,
    pub ends: [Point2<f64>; 2],
}

/// An upper bound of every distance [`chord_deviation`] and `subdivide` sample between
/// parameters `a` and `b` from the chord `pa`–`pb`, when `a` and `b` lie on one segment.
/// Each point of the piece is a convex combination of its control points (positive
/// weights), and the distance to a segment is convex, so the distance is at most the
/// combination of the control points' distances. The share of the inner control points
/// is bounded: for a conic (degree 2) at most w / (1 + w), w the middle weight in
/// standard form (w1 / sqrt(w0 w2)), which is where the middle of the piece has it; for a
/// polynomial cubic 3 t (1 - t) <= 3/4. So the bound is that share of the farthest inner
/// point plus the rest of the farther end, where an inner point is the farthest; the
/// largest distance of all the control points otherwise (a rational cubic). A circle's
/// arc then gets about the deviation of its middle where the largest control distance
/// was twice it, and the report samples a few chords instead of a third of them.
/// Padded for the rounding of the points, so a sample computed a hair outside stays
/// under it.
pub(super) fn hull_deviation(
    path: &CutPath,
    a: f64,
    b: f64,
    pa: &Point2<f64>,
    pb: &Point2<f64>,
) -> Option<f64> {
    let n = path.segments().len();
    // Wrapped as `CutPath::point_at` wraps, each on its own: both must land on one segment.
    let wrap = |g: f64| if g > n as f64 { g - n as f64 } else { g };
    let (wa, wb) = (wrap(a), wrap(b));
    let k = path.segment_at(wa);
    if (a > n as f64) != (b > n as f64) || !(wa <= wb && wb <= (k + 1) as f64) {
        return None;
    }
    let segment = &path.segments()[k];
    let (t0, t1) = (
        (wa - k as f64).clamp(0.0, 1.0),
        (wb - k as f64).clamp(0.0, 1.0),
    );
    let (points, weights, count) = segment.piece(t0, t1);
    let points = &points[..count];
    let size = points
        .iter()
        .chain([pa, pb])
        .map(|p| p.coords.amax())
        .fold(0.0, f64::max);
    let mut d = [0.0f64; 4];
    for (di, q) in d.iter_mut().zip(points) {
        *di = crate::geometry::segment_distance(pa, pb, q);
    }
    let ends = d[0].max(d[count - 1]);
    let inner = d
        .get(1..count.saturating_sub(1))
        .map_or(0.0, |m| m.iter().copied().fold(0.0, f64::max));
    let share = match count {
        3 => {
            let w = weights[1] / (weights[0] * weights[2]).sqrt();
            w / (1.0 + w)
        }
        4 if segment.weights().iter().all(|&w| w == segment.weights()[0]) => 0.75,
        _ => 1.0,
    };
    let bound = if inner > ends && share.is_finite() && (0.0..1.0).contains(&share) {
        share * inner + (1.0 - share) * ends
    } else {
        ends.max(inner)
    };
    let bound = bound + ROUNDING * size;
    bound.is_finite().then_some(bound)
}

/// Largest distance of the path between parameters `a` and `b` from the chord `pa`–`pb`:
/// at every polyline corner in between and at sixteen samples.
pub(super) fn chord_deviation(
    path: &CutPath,
    a: f64,
    b: f64,
    pa: &Point2<f64>,
    pb: &Point2<f64>,
) -> f64 {
    let at = |g: f64| crate::geometry::segment_distance(pa, pb, &path.point_at(g));
    let mut corner = a.floor() + 1.0;
    let mut worst = 0.0f64;
    while corner < b {
        worst = worst.max(at(corner));
        corner += 1.0;
    }
    (1..16)
        .map(|i| at(a + (b - a) * i as f64 / 16.0))
        .fold(worst, f64::max)
}

/// The parameter of largest curvature strictly inside (ga, gb) on one segment, if the
/// path bends there at all.
pub(super) fn max_curvature_param(path: &CutPath, ga: f64, gb: f64) -> Option<f64> {
    let n = path.segments().len();
    let seg = ga.floor() as usize;
    if (gb.floor() as usize != seg && gb != (seg + 1) as f64) || seg >= n {
        return None;
    }
    let s = &path.segments()[seg];
    let (t0, t1) = (ga - seg as f64, gb - seg as f64);
    let (t, k) = s.max_curvature(t0, t1);
    let chord = (s.point(t1) - s.point(t0)).norm();
    let margin = 0.1 * (t1 - t0);
    (k * chord > STRAIGHT_STRETCH && t > t0 + margin && t < t1 - margin).then_some(seg as f64 + t)
}

/// Split the stretch from `a` to `b` until every chord stays within `tol` of the path,
/// appending the split parameters to `out`. When it does not split, the stretch's hull
/// bound (if found) and the ends it was found for: the chord's bound for the report.
pub(super) fn subdivide(
    path: &CutPath,
    a: f64,
    b: f64,
    tol: f64,
    depth: u32,
    out: &mut SmallVec<[f64; 8]>,
) -> Option<ChordBound> {
    let (pa, pb) = (path.point_at(a), path.point_at(b));
    // The samples below lie in the hull of the piece's control points: when all of those
    // are close enough, so is every sample, and the decision is the same without them
    // (most chords of a cut are; the samples were a third of the plan).
    let hull = hull_deviation(path, a, b, &pa, &pb);
    let bound = hull.map(|deviation| ChordBound {
        deviation,
        ends: [pa, pb],
    });
    if hull.is_some_and(|h| h <= 0.9 * tol) {
        return bound;
    }
    // Distance to the chord as a segment, at the sixteen samples the report measures;
    // the 10% margin covers the peaks between them.
    let deviation = (1..16)
        .map(|i| {
            crate::geometry::segment_distance(
                &pa,
                &pb,
                &path.point_at(a + (b - a) * i as f64 / 16.0),
            )
        })
        .fold(0.0, f64::max);
    if deviation <= 0.9 * tol || depth == 0 || !deviation.is_finite() {
        return bound;
    }
    let m = 0.5 * (a + b);
    subdivide(path, a, m, tol, depth - 1, out);
    out.push(m);
    subdivide(path, m, b, tol, depth - 1, out);
    None
}

#[cfg(test)]
mod tests {
    use nalgebra::Point2;
    use proptest::prelude::*;

    use super::{chord_deviation, hull_deviation};
    use crate::curve::{CutPath, Segment};

    proptest! {
        /// The hull bound that lets a chord skip its samples is a bound of them: on
        /// random conics and cubics, rational and polynomial (whose inner control
        /// points get a bounded share), against chords between random points of one
        /// segment (exactly on the path, as the report's chords nearly are, or off it,
        /// as the pruning passes), at the plan's and the report's samples.
        #[test]
        fn the_hull_bound_bounds_the_sampled_deviation(
            coords in prop::array::uniform8(-2.0f64..2.0),
            weights in prop::array::uniform4(0.05f64..5.0),
            (cubic, polynomial, on_path) in (any::<bool>(), any::<bool>(), any::<bool>()),
            span in (0.0f64..1.0, 0.0f64..1.0),
            offset in prop::array::uniform4(-0.01f64..0.01),
            segment in 0usize..2,
        ) {
            let n = if cubic { 4 } else { 3 };
            let p: Vec<Point2<f64>> = (0..n).map(|i| Point2::new(coords[2 * i], coords[2 * i + 1])).collect();
            let w = if polynomial { [1.0; 4] } else { weights };
            let Ok(first) = Segment::rational(&p, &w[..n]) else { return Ok(()) };
            let back: Vec<Point2<f64>> = p.iter().rev().copied().collect();
            let Ok(second) = Segment::rational(&back, &w[..n]) else { return Ok(()) };
            let Ok(path) = CutPath::new(vec![first, second]) else { return Ok(()) };
            let (a, b) = (span.0.min(span.1), span.0.max(span.1));
            let (a, b) = (segment as f64 + a, segment as f64 + b);
            let shift = |q: Point2<f64>, d: (f64, f64)| {
                if on_path { q } else { Point2::new(q.x + d.0, q.y + d.1) }
            };
            let pa = shift(path.point_at(a), (offset[0], offset[1]));
            let pb = shift(path.point_at(b), (offset[2], offset[3]));
            if let Some(bound) = hull_deviation(&path, a, b, &pa, &pb) {
                prop_assert!(chord_deviation(&path, a, b, &pa, &pb) <= bound);
                for i in 0..=16 {
                    let q = path.point_at(a + (b - a) * i as f64 / 16.0);
                    let sample = crate::geometry::segment_distance(&pa, &pb, &q);
                    prop_assert!(sample <= bound, "sample {} {} over the bound {}", i, sample, bound);
                }
            }
        }
    }
}
