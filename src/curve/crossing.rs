//! Where a curve segment meets a straight mesh edge (3.3).

use nalgebra::Point2;
use serde::{Deserialize, Serialize};

use super::roots::{RootKind, bernstein_roots};
use super::segment::{Aabb, Segment};

/// An edge parameter within this fraction of the edge's ends (or within 64 ulps of the
/// coordinates, if that is more) is taken as the end itself: the path passes through the
/// mesh vertex, and the cutter treats it once, as a vertex.
pub const ENDPOINT_TOLERANCE: f64 = 1e-12;

/// How the path meets the edge.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum CrossingKind {
    /// From one side of the edge's line to the other.
    Transversal,
    /// Touching the edge and staying on one side (a tangency; no cut across the edge).
    Touch,
    /// Start of a stretch where the path runs along the edge.
    OverlapStart,
    /// End of a stretch where the path runs along the edge.
    OverlapEnd,
}

/// One meeting of a curve segment with a mesh edge.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Crossing {
    /// Parameter on the curve segment, in [0, 1].
    pub t: f64,
    /// Parameter on the edge from its first to its second end, in [0, 1].
    pub s: f64,
    /// The point, evaluated on the curve at `t`.
    pub point: Point2<f64>,
    /// How the path meets the edge.
    pub kind: CrossingKind,
    /// `Some(0)` or `Some(1)` when the meeting is at the edge's first or second end (the
    /// path passes through a mesh vertex); `s` is then exactly 0 or 1.
    pub at_end: Option<u8>,
}

impl Segment {
    /// Every meeting of this segment with the edge from `a` to `b`, ordered by `t`.
    pub fn crossings(&self, a: &Point2<f64>, b: &Point2<f64>) -> Vec<Crossing> {
        let mut out = Vec::new();
        self.crossings_into(a, b, &mut out);
        out
    }

    /// As [`Segment::crossings`], appending to `out` (no allocation when nothing meets).
    pub fn crossings_into(&self, a: &Point2<f64>, b: &Point2<f64>, out: &mut Vec<Crossing>) {
        if a == b || !self.bounding_box().overlaps(&Aabb::of(&[*a, *b])) {
            return;
        }
        let (c, n) = self.line_function(a, b);
        let c = &c[..=n];
        if c.iter().all(|&x| x > 0.0) || c.iter().all(|&x| x < 0.0) {
            return;
        }
        let d = b - a;
        let len2 = d.norm_squared();
        let edge_param = |p: &Point2<f64>| (p - a).dot(&d) / len2;
        if c.iter().all(|&x| x == 0.0) {
            // The segment lies on the edge's line (exactly: the orientations are exact).
            self.overlap_into(a, b, &edge_param, out);
            return;
        }
        for &(t, root) in bernstein_roots(c).iter() {
            let kind = match root {
                RootKind::Crossing => CrossingKind::Transversal,
                RootKind::Touch => CrossingKind::Touch,
            };
            let point = self.point(t);
            let s = edge_param(&point);
            if let Some(crossing) = classify(t, s, point, kind, a, b) {
                out.push(crossing);
            }
        }
    }

    /// A segment lying on the edge's line: report where each stretch of it that runs
    /// inside the edge starts and ends. The edge parameter along the curve, s(t), is a
    /// (rational) polynomial, so the stretches are bounded by the roots of s(t) = 0 and
    /// s(t) = 1, found like any crossing; a curve that doubles back gives several.
    fn overlap_into(
        &self,
        a: &Point2<f64>,
        b: &Point2<f64>,
        edge_param: &dyn Fn(&Point2<f64>) -> f64,
        out: &mut Vec<Crossing>,
    ) {
        let n = self.degree();
        let s_ctrl: Vec<f64> = self.points().iter().map(edge_param).collect();
        let w = self.weights();
        let mut breaks = vec![0.0, 1.0];
        for target in [0.0, 1.0] {
            let c: Vec<f64> = (0..=n).map(|i| w[i] * (s_ctrl[i] - target)).collect();
            if c.iter().any(|&x| x != 0.0) {
                breaks.extend(bernstein_roots(&c).iter().map(|&(t, _)| t));
            }
        }
        breaks.sort_by(f64::total_cmp);
        breaks.dedup();
        let s_at = |t: f64| edge_param(&self.point(t));
        for win in breaks.windows(2) {
            let (u, v) = (win[0], win[1]);
            if v <= u {
                continue;
            }
            let mid = s_at(0.5 * (u + v));
            if !(mid > 0.0 && mid < 1.0) {
                continue;
            }
            for (t, kind) in [
                (u, CrossingKind::OverlapStart),
                (v, CrossingKind::OverlapEnd),
            ] {
                let s = s_at(t).clamp(0.0, 1.0);
                let point = if t == 0.0 || t == 1.0 {
                    self.point(t)
                } else {
                    a + (b - a) * s
                };
                if let Some(c) = classify(t, s, point, kind, a, b) {
                    out.push(c);
                }
            }
        }
    }
}

fn classify(
    t: f64,
    s: f64,
    point: Point2<f64>,
    kind: CrossingKind,
    a: &Point2<f64>,
    b: &Point2<f64>,
) -> Option<Crossing> {
    // Relative to the edge, but never below the rounding of the coordinates themselves
    // (64 ulps), so a path through a vertex is seen at the vertex on short edges too.
    let len = (b - a).norm();
    let ulps = 64.0 * f64::EPSILON * a.coords.amax().max(b.coords.amax());
    let tol = ENDPOINT_TOLERANCE.max(ulps / len);
    if !(s >= -tol && s <= 1.0 + tol) {
        return None;
    }
    let (s, at_end, point) = if s <= tol {
        (0.0, Some(0), *a)
    } else if s >= 1.0 - tol {
        (1.0, Some(1), *b)
    } else {
        (s, None, point)
    };
    Some(Crossing {
        t,
        s,
        point,
        kind,
        at_end,
    })
}
