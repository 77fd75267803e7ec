//! Where on its path a crack edge's midpoint belongs: the refinement splits a crack edge
//! at the path point between its ends rather than at the chord's midpoint, so every crack
//! vertex stays on the path (the cut's invariant, to rounding).

use nalgebra::Point2;

use super::plan::{derivative_at, point_at};
use crate::curve::CutPath;

/// Path parameters near which each path passes, sampled once per cut.
pub(super) struct Projector<'a> {
    paths: &'a [CutPath],
    samples: Vec<Vec<(f64, Point2<f64>)>>,
    tolerance: f64,
}

impl<'a> Projector<'a> {
    /// `tolerance`: the cut's chordal tolerance (the path point may be no further than
    /// this from the chord's midpoint).
    pub(super) fn new(paths: &'a [CutPath], tolerance: f64) -> Projector<'a> {
        let samples = paths
            .iter()
            .map(|p| {
                p.flatten(0.05 * tolerance)
                    .into_iter()
                    .map(|(at, q)| (at.segment as f64 + at.t, q))
                    .collect()
            })
            .collect();
        Projector {
            paths,
            samples,
            tolerance,
        }
    }

    /// The parameter on path `j` of point `x`, which lies on it to rounding.
    fn parameter(&self, j: usize, x: &Point2<f64>, scale: f64) -> Option<f64> {
        let path = &self.paths[j];
        let (mut g, _) = self.samples[j]
            .iter()
            .map(|(g, q)| (*g, (q - x).norm()))
            .min_by(|a, b| a.1.total_cmp(&b.1))?;
        let n = path.segments().len() as f64;
        for _ in 0..8 {
            let d = derivative_at(path, g);
            let len2 = d.norm_squared();
            if !(len2 > 0.0) {
                break;
            }
            g = (g - (point_at(path, g) - x).dot(&d) / len2).clamp(0.0, n);
        }
        ((point_at(path, g) - x).norm() <= 1e-9 * scale).then_some(g)
    }

    /// The parameter in `[lo, hi]` of path `j`'s point nearest `x`: the nearest sample in
    /// the range, polished by Newton's method kept inside it.
    fn nearest_between(&self, j: usize, x: &Point2<f64>, lo: f64, hi: f64) -> f64 {
        let path = &self.paths[j];
        let mut g = self.samples[j]
            .iter()
            .filter(|(g, _)| (lo..=hi).contains(g))
            .map(|(g, q)| (*g, (q - x).norm()))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map_or(0.5 * (lo + hi), |(g, _)| g);
        for _ in 0..8 {
            let d = derivative_at(path, g);
            let len2 = d.norm_squared();
            if !(len2 > 0.0) {
                break;
            }
            g = (g - (point_at(path, g) - x).dot(&d) / len2).clamp(lo, hi);
        }
        g
    }

    /// The path point between crack-edge ends `a` and `b`, when one path holds both and
    /// that point is within the chordal tolerance of the chord's midpoint.
    pub(super) fn between(&self, a: Point2<f64>, b: Point2<f64>) -> Option<Point2<f64>> {
        let scale = (b - a).norm();
        let mid = Point2::from((a.coords + b.coords) * 0.5);
        (0..self.paths.len()).find_map(|j| {
            // Both ends on one segment: the parameter midway is the point between them.
            // On different segments (the plan dropped a polyline corner a hair from the
            // crack's chord), the path point between them nearest the chord's midpoint.
            // Ends found on a wrong pass of a path that comes back near itself give a
            // point far from the chord, which the tolerance refuses.
            let (ga, gb) = (self.parameter(j, &a, scale)?, self.parameter(j, &b, scale)?);
            let one_segment = ga.floor() == gb.floor() || ga.fract() == 0.0 || gb.fract() == 0.0;
            let g = if one_segment && (ga - gb).abs() <= 1.0 {
                0.5 * (ga + gb)
            } else {
                self.nearest_between(j, &mid, ga.min(gb), ga.max(gb))
            };
            let q = point_at(&self.paths[j], g);
            ((q - mid).norm() <= self.tolerance).then_some(q)
        })
    }
}
