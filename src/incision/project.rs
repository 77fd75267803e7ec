//! Where on its path a crack edge's midpoint belongs: the refinement splits a crack edge
//! at the path point between its ends rather than at the chord's midpoint, so every crack
//! vertex stays on the path (the cut's invariant, to rounding).

use nalgebra::Point2;

use smallvec::SmallVec;

use super::bounds::chord_deviation;
use super::places::{ON_EDGE, ROUNDING, SAME_PARAMETER};
use crate::curve::CutPath;

/// At most this many polyline corners between a crack edge's ends, the nearest the
/// chord's midpoint, are tried as its split point (a freehand stroke's crack edge may
/// stand for dozens).
const MAX_SPLIT_CORNERS: usize = 64;

/// How far along, from a crack vertex towards the path point midway between its crack
/// neighbours, the points a slide tries lie: the whole way first (two crack edges of
/// equal length along the path), then nearer.
const SLIDE_FRACTIONS: [f64; 4] = [1.0, 0.75, 0.5, 0.25];

/// Path parameters near which each path passes, sampled once per cut.
pub(crate) struct Projector<'a> {
    paths: &'a [CutPath],
    samples: Vec<Vec<(f64, Point2<f64>)>>,
    tolerance: f64,
}

impl<'a> Projector<'a> {
    /// `tolerance`: the cut's chordal tolerance (the path point may be no further than
    /// this from the chord's midpoint).
    pub(crate) fn new(paths: &'a [CutPath], tolerance: f64) -> Projector<'a> {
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

    /// Every parameter on path `j` of point `x`, which lies on it to rounding: one per
    /// pass of the path through it (a branch point, where the path crosses itself, has
    /// two). Each piece of the flattened path that passes within the flattening's
    /// tolerance of `x` is a candidate, polished by Newton's method from the nearest
    /// point of that piece; the ones that reach `x` are kept, each pass once.
    fn parameters(&self, j: usize, x: &Point2<f64>, scale: f64) -> Vec<f64> {
        let path = &self.paths[j];
        let samples = &self.samples[j];
        let n = path.segments().len() as f64;
        let near = 0.05 * self.tolerance + ON_EDGE * scale;
        let polish = |found: &mut Vec<f64>, mut g: f64| {
            for _ in 0..8 {
                let d = path.derivative_at(g);
                let len2 = d.norm_squared();
                if !(len2 > 0.0) {
                    break;
                }
                g = (g - (path.point_at(g) - x).dot(&d) / len2).clamp(0.0, n);
            }
            let on = (path.point_at(g) - x).norm() <= ON_EDGE * scale;
            // Two pieces either side of one sample polish to one pass.
            if on
                && found
                    .iter()
                    .all(|&f| (f - g).abs() > SAME_PARAMETER * n.max(1.0))
            {
                found.push(g);
            }
        };
        let mut found: Vec<f64> = Vec::new();
        for w in samples.windows(2) {
            let ((g0, p0), (g1, p1)) = (w[0], w[1]);
            let d = p1 - p0;
            let len2 = d.norm_squared();
            let u = if len2 > 0.0 {
                ((x - p0).dot(&d) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            if (p0 + d * u - x).norm() <= near {
                polish(&mut found, g0 + (g1 - g0) * u);
            }
        }
        if found.is_empty() {
            // The nearest sample, as before (a single sample, or rounding past `near`).
            if let Some((g, _)) = samples
                .iter()
                .map(|(g, q)| (*g, (q - x).norm()))
                .min_by(|a, b| a.1.total_cmp(&b.1))
            {
                polish(&mut found, g);
            }
        }
        found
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
            let d = path.derivative_at(g);
            let len2 = d.norm_squared();
            if !(len2 > 0.0) {
                break;
            }
            g = (g - (path.point_at(g) - x).dot(&d) / len2).clamp(lo, hi);
        }
        g
    }

    /// The path point between crack-edge ends `a` and `b`, when one path holds both and
    /// that point is within the chordal tolerance of the chord's midpoint, and the two
    /// chords it makes of the crack edge stray from the path no further than the edge
    /// does (to rounding): the parameter midway when both ends lie on one segment, else
    /// the path point nearest the chord's midpoint, or failing that the polyline corner
    /// between the ends nearest the midpoint that keeps the chords so. A split on the
    /// path so brings the crack no further from the path (a polyline's corners dropped
    /// beside a long crack edge: its midpoint's path point, between two of them, left a
    /// chord 1.06 tolerances from the corner beside it, which the plan's chord had passed
    /// within 0.7: proptest).
    pub(crate) fn between(&self, a: Point2<f64>, b: Point2<f64>) -> Option<Point2<f64>> {
        let scale = (b - a).norm();
        let mid = Point2::from((a.coords + b.coords) * 0.5);
        (0..self.paths.len()).find_map(|j| {
            let path = &self.paths[j];
            // Both ends on one segment: the parameter midway is the point between them.
            // On different segments (the plan dropped a polyline corner a hair from the
            // crack's chord), the path point between them nearest the chord's midpoint.
            // Ends found on a wrong pass of a path that comes back near itself give a
            // point far from the chord, which the tolerance refuses.
            // Of the passes through each end, the pair closest along the path: the chord
            // follows the path between them (an end at a branch point has a pass on
            // each branch, and the far one gave a point off the chord, so such crack
            // edges were never split: the self-intersecting cubic's aspect ratio 11.4).
            let (pa, pb) = (self.parameters(j, &a, scale), self.parameters(j, &b, scale));
            let (ga, gb) = pa
                .iter()
                .flat_map(|&ga| pb.iter().map(move |&gb| (ga, gb)))
                .min_by(|x, y| (x.0 - x.1).abs().total_cmp(&(y.0 - y.1).abs()))?;
            let (lo, hi, at_lo, at_hi) = if ga <= gb {
                (ga, gb, a, b)
            } else {
                (gb, ga, b, a)
            };
            let one_segment = ga.floor() == gb.floor() || ga.fract() == 0.0 || gb.fract() == 0.0;
            let g = if one_segment && (ga - gb).abs() <= 1.0 {
                0.5 * (ga + gb)
            } else {
                self.nearest_between(j, &mid, lo, hi)
            };
            let allowed = chord_deviation(path, lo, hi, &at_lo, &at_hi)
                + ROUNDING * (1.0 + at_lo.coords.amax().max(at_hi.coords.amax()));
            let keeps = |g: f64| {
                let q = path.point_at(g);
                let straying = chord_deviation(path, lo, g, &at_lo, &q)
                    .max(chord_deviation(path, g, hi, &q, &at_hi));
                ((q - mid).norm() <= self.tolerance && straying <= allowed).then_some(q)
            };
            keeps(g).or_else(|| {
                // The corners strictly between the ends, nearest the midpoint first.
                let mut joints: SmallVec<[(f64, f64); 8]> = SmallVec::new();
                let mut corner = lo.floor() + 1.0;
                while corner < hi {
                    joints.push((corner, (path.point_at(corner) - mid).norm()));
                    corner += 1.0;
                }
                joints.sort_by(|x, y| x.1.total_cmp(&y.1));
                joints
                    .iter()
                    .take(MAX_SPLIT_CORNERS)
                    .find_map(|&(g, _)| keeps(g))
            })
        })
    }

    /// Points of the path to which crack vertex `p` between crack-edge ends `a` and `b`
    /// may slide, the midway point first: from `p` towards the path point midway between
    /// `a` and `b` (by parameter), at [`SLIDE_FRACTIONS`] of the way, each kept only when
    /// both chords to it, from `a` and to `b`, stray from the path no further than the
    /// two crack edges at `p` do (to rounding): the crack comes no further from the path
    /// than the cut's report says, and a polyline corner at `p` stays. The refinement
    /// slides a crack vertex that a short crack edge leaves in a sliver (a path that
    /// passes through a vertex and crosses one of its edges a tenth of the way along).
    pub(crate) fn along_between(
        &self,
        a: Point2<f64>,
        p: Point2<f64>,
        b: Point2<f64>,
    ) -> SmallVec<[Point2<f64>; 4]> {
        let scale = (b - a).norm();
        let mut out = SmallVec::new();
        for j in 0..self.paths.len() {
            let path = &self.paths[j];
            let (pa, pp, pb) = (
                self.parameters(j, &a, scale),
                self.parameters(j, &p, scale),
                self.parameters(j, &b, scale),
            );
            // The passes closest along the path with p's between a's and b's.
            let Some((ga, gp, gb)) = pa
                .iter()
                .flat_map(|&ga| pb.iter().map(move |&gb| (ga, gb)))
                .flat_map(|(ga, gb)| pp.iter().map(move |&gp| (ga, gp, gb)))
                .filter(|&(ga, gp, gb)| (ga < gp && gp < gb) || (gb < gp && gp < ga))
                .min_by(|x, y| (x.0 - x.2).abs().total_cmp(&(y.0 - y.2).abs()))
            else {
                continue;
            };
            let (lo, hi, at_lo, at_hi) = if ga < gb {
                (ga, gb, a, b)
            } else {
                (gb, ga, b, a)
            };
            let middle = 0.5 * (lo + hi);
            let allowed = chord_deviation(path, lo, gp, &at_lo, &p)
                .max(chord_deviation(path, gp, hi, &p, &at_hi))
                + ROUNDING * (1.0 + at_lo.coords.amax().max(at_hi.coords.amax()));
            for fraction in SLIDE_FRACTIONS {
                let g = gp + (middle - gp) * fraction;
                let q = path.point_at(g);
                let straying = chord_deviation(path, lo, g, &at_lo, &q)
                    .max(chord_deviation(path, g, hi, &q, &at_hi));
                if straying <= allowed {
                    out.push(q);
                }
            }
            if !out.is_empty() {
                break;
            }
        }
        out
    }
}
