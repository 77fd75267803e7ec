//! Where a curve segment meets a straight mesh edge (3.3).

use nalgebra::Point2;
use serde::{Deserialize, Serialize};

use super::roots::{RootKind, bernstein_roots};
use super::segment::{Aabb, Segment};

/// A known root (a vertex snapped onto the path) is taken as proven only this far, in the
/// segment's parameter, from the segment's ends and from another known root, and with no
/// other root within this of [0, 1]; closer, the full test decides.
const KNOWN_ROOT_CLEARANCE: f64 = 1e-3;

/// The line function at a known root must vanish to this fraction of its coefficients'
/// scale: a check of the caller's claim, far above rounding.
const KNOWN_ROOT_RESIDUAL: f64 = 1e-8;

/// The quotient's hull must keep this fraction of the coefficients' scale clear of zero
/// for "no other root" to be proven.
const KNOWN_ROOT_MARGIN: f64 = 1e-9;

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

    /// The meetings of this segment with the edge from `a` to `b` when one or both of
    /// the edge's ends lie exactly at the segment's points of known parameters (vertices
    /// snapped there), `known` holding (end, parameter) with end 0 for `a` and 1 for
    /// `b`, if those are provably its only meetings: each parameter clear of the
    /// segment's ends and of the other, and the line function divided by `(t' - t)` for
    /// each of one strict sign over [0, 1] widened by a thousandth (so each known root
    /// is simple, a transversal crossing, and there is no other). Appended to `out` in
    /// the order of `t`; `false`, with nothing appended, when that cannot be shown, and
    /// the full test then decides.
    ///
    /// Why: the re-test of the edges around snapped vertices, each of which the path
    /// crosses at the snapped ends and almost never elsewhere (503 of 504 crossings of a
    /// punch's 458 re-tested edges), spent its time isolating and polishing those roots.
    /// And the full test is no better there: its root, polished only until the line
    /// function is within rounding of zero, can put the point a hair past an end, where
    /// it is dropped, or a hair inside, a crossing beside the vertex (proptest); the
    /// proven crossing is the end itself, on the path by construction.
    pub(crate) fn crossings_at_known_ends(
        &self,
        a: &Point2<f64>,
        b: &Point2<f64>,
        known: &[(u8, f64)],
        out: &mut Vec<Crossing>,
    ) -> bool {
        // Clear of the segment's ends and of each other by a thousandth of the
        // parameter, and no other root within a thousandth of [0, 1]: the full test
        // decides the rest (the joints of a path, where neighbouring segments share the
        // crossing, and roots too close to tell apart).
        let clear = |t: f64| (KNOWN_ROOT_CLEARANCE..=1.0 - KNOWN_ROOT_CLEARANCE).contains(&t);
        let separate = match known {
            [(_, t)] => clear(*t),
            [(e0, t0), (e1, t1)] => {
                clear(*t0) && clear(*t1) && e0 != e1 && (t0 - t1).abs() > KNOWN_ROOT_CLEARANCE
            }
            _ => false,
        };
        if a == b || !separate {
            return false;
        }
        let (c, n) = self.line_function(a, b);
        if known.len() > n {
            return false;
        }
        // Power form of the Bernstein coefficients (degree n <= 3).
        let mut p: [f64; 4] = match n {
            1 => [c[0], c[1] - c[0], 0.0, 0.0],
            2 => [c[0], 2.0 * (c[1] - c[0]), c[0] - 2.0 * c[1] + c[2], 0.0],
            3 => [
                c[0],
                3.0 * (c[1] - c[0]),
                3.0 * (c[2] - 2.0 * c[1] + c[0]),
                c[3] - 3.0 * c[2] + 3.0 * c[1] - c[0],
            ],
            _ => return false,
        };
        // The rounding scale is the Bernstein coefficients' (the exact orientations,
        // weighted), as in the full test: their power form can cancel far below it.
        let scale: f64 = c[..=n].iter().map(|x| x.abs()).sum();
        if !(scale > 0.0 && scale.is_finite()) {
            return false;
        }
        // Divide by (t' - t) for each known root (Horner); each remainder must vanish to
        // rounding (a check of the caller's claim, not a decision).
        let mut degree = n;
        for &(_, t) in known {
            let mut q = [0.0f64; 4];
            let mut carry = 0.0;
            for k in (1..=degree).rev() {
                carry = p[k] + t * carry;
                q[k - 1] = carry;
            }
            if (p[0] + t * carry).abs() > KNOWN_ROOT_RESIDUAL * scale {
                return false;
            }
            p = q;
            degree -= 1;
        }
        // The quotient on [L, L + W] as a polynomial in u in [0, 1], then its Bernstein
        // coefficients, whose hull holds its values.
        let (l, w) = (-KNOWN_ROOT_CLEARANCE, 1.0 + 2.0 * KNOWN_ROOT_CLEARANCE);
        let (q0, q1, q2) = (p[0], p[1], p[2]);
        let power = [
            q0 + q1 * l + q2 * l * l,
            q1 * w + 2.0 * q2 * l * w,
            q2 * w * w,
        ];
        let hull: [f64; 3] = match degree {
            0 => [power[0]; 3],
            1 => [power[0], power[0] + power[1], power[0] + power[1]],
            _ => [
                power[0],
                power[0] + 0.5 * power[1],
                power[0] + power[1] + power[2],
            ],
        };
        let margin = KNOWN_ROOT_MARGIN * scale;
        if !(hull.iter().all(|&h| h > margin) || hull.iter().all(|&h| h < -margin)) {
            return false;
        }
        let mut sorted: [(u8, f64); 2] = [(0, 0.0); 2];
        sorted[..known.len()].copy_from_slice(known);
        let sorted = &mut sorted[..known.len()];
        sorted.sort_by(|x, y| x.1.total_cmp(&y.1));
        for &(end, t) in sorted.iter() {
            let end = end.min(1);
            out.push(Crossing {
                t,
                s: f64::from(end),
                point: if end == 0 { *a } else { *b },
                kind: CrossingKind::Transversal,
                at_end: Some(end),
            });
        }
        true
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

#[cfg(test)]
mod tests {
    use nalgebra::Point2;

    use super::*;

    fn segment(points: &[(f64, f64)], weights: &[f64]) -> Segment {
        let points: Vec<Point2<f64>> = points.iter().map(|&(x, y)| Point2::new(x, y)).collect();
        Segment::rational(&points, &weights[..points.len()]).unwrap()
    }

    /// The proven crossings are the segment's only meetings with the edge: the line
    /// function changes sign at each known parameter and nowhere else (sampled densely),
    /// and the full test finds nothing away from the ends. The full test itself is no
    /// oracle at the ends: its root, polished to where the line function is within
    /// rounding of zero, can put the point a hair past an end and drop it (proptest),
    /// where the proven crossing is the end itself, on the path by construction.
    fn assert_the_only_crossings(
        seg: &Segment,
        a: &Point2<f64>,
        b: &Point2<f64>,
        fast: &[Crossing],
    ) {
        let (c, n) = seg.line_function(a, b);
        let f = |t: f64| crate::curve::roots::bernstein_eval(&c[..=n], t);
        for q in fast {
            assert_eq!(q.kind, CrossingKind::Transversal);
            assert!(
                f(q.t - 1e-4) * f(q.t + 1e-4) < 0.0,
                "no sign change at {q:?}"
            );
        }
        let samples = 4000;
        for k in 0..samples {
            let (t0, t1) = (k as f64 / samples as f64, (k + 1) as f64 / samples as f64);
            if f(t0) * f(t1) < 0.0 {
                assert!(
                    fast.iter().any(|q| q.t > t0 - 2e-3 && q.t < t1 + 2e-3),
                    "a sign change in [{t0}, {t1}] not proven: {fast:?}"
                );
            }
        }
        for full in seg.crossings(a, b) {
            assert!(
                fast.iter().any(|q| (q.point - full.point).norm() <= 1e-7),
                "the full test's {full:?} is none of {fast:?}"
            );
        }
    }

    #[test]
    fn a_vertex_on_a_circle_arc_is_proven_its_edges_one_crossing() {
        // A quarter of the unit circle and an edge from a point on it outwards.
        let w = std::f64::consts::FRAC_1_SQRT_2;
        let arc = segment(&[(1.0, 0.0), (1.0, 1.0), (0.0, 1.0)], &[1.0, w, 1.0]);
        let t = 0.3;
        let v = arc.point(t);
        let out_there = Point2::new(1.5, 1.5);
        let mut fast = Vec::new();
        assert!(arc.crossings_at_known_ends(&v, &out_there, &[(0, t)], &mut fast));
        assert_eq!(fast.len(), 1);
        assert_the_only_crossings(&arc, &v, &out_there, &fast);
        // A chord between two points of it: both ends, in order.
        let u = arc.point(0.7);
        let mut fast = Vec::new();
        assert!(arc.crossings_at_known_ends(&u, &v, &[(0, 0.7), (1, t)], &mut fast));
        assert_eq!(
            fast.iter().map(|c| c.at_end).collect::<Vec<_>>(),
            [Some(1), Some(0)]
        );
        assert_the_only_crossings(&arc, &u, &v, &fast);
        // An edge the arc crosses again, into the disc and out: not proven (the full
        // test decides, and finds the other crossing).
        let v2 = arc.point(0.9);
        let through = Point2::new(1.2, 0.2);
        let mut fast = Vec::new();
        assert!(!arc.crossings_at_known_ends(&v2, &through, &[(0, 0.9)], &mut fast));
        assert!(fast.is_empty());
        assert!(
            arc.crossings(&v2, &through)
                .iter()
                .any(|c| (c.point - v2).norm() > 0.1)
        );
    }

    proptest::proptest! {
        /// Wherever the known-end test answers, its crossings are the only ones: one or
        /// two ends of an edge exactly at points of a (rational) segment of degree 1 to 3.
        #[test]
        fn the_known_end_test_finds_the_only_crossings(
            degree in 1usize..=3,
            coords in proptest::collection::vec(-1.0f64..2.0, 8),
            weights in proptest::collection::vec(0.3f64..3.0, 4),
            t in 0.0f64..1.0,
            t2 in 0.0f64..1.0,
            far in (-1.0f64..2.0, -1.0f64..2.0),
            both in proptest::bool::ANY,
            flip in proptest::bool::ANY,
        ) {
            let points: Vec<(f64, f64)> =
                (0..=degree).map(|i| (coords[2 * i], coords[2 * i + 1])).collect();
            let points: Vec<Point2<f64>> = points.iter().map(|&(x, y)| Point2::new(x, y)).collect();
            let Ok(seg) = Segment::rational(&points, &weights[..=degree]) else {
                return Ok(());
            };
            let v = seg.point(t);
            let w = if both { seg.point(t2) } else { Point2::new(far.0, far.1) };
            let (a, b) = if flip { (w, v) } else { (v, w) };
            let end_v = u8::from(flip);
            let mut known = vec![(end_v, t)];
            if both {
                known.push((1 - end_v, t2));
            }
            let mut fast = Vec::new();
            if seg.crossings_at_known_ends(&a, &b, &known, &mut fast) {
                assert_the_only_crossings(&seg, &a, &b, &fast);
            } else {
                proptest::prop_assert!(fast.is_empty());
            }
        }
    }
}
