//! A cut path: segments joined end to start, open or closed.

use std::sync::OnceLock;

use nalgebra::Point2;
use serde::{Deserialize, Serialize};

use super::crossing::{Crossing, CrossingKind};
use super::segment::{Aabb, Segment};
use super::shapes::{Circle, CubicBezier, Ellipse, Polyline, RationalBezier};
use super::tree::SegmentTree;
use crate::{Error, Result};

/// The cull boxes are padded by this fraction of their size (or of their coordinates,
/// if larger): the rounding of the subdivision that made them, so no crossing is culled.
const CULL_PAD: f64 = 1e-12;

/// Three points whose turn is within this fraction of their two sides' product go
/// straight on (to the rounding of a rotated ellipse's control points).
const STRAIGHT_TURN: f64 = 1e-12;

/// A join is accepted when the gap is within this fraction of the path's size; the next
/// segment's start is then snapped onto the previous end so the join is exact.
const JOIN_TOLERANCE: f64 = 1e-9;

/// A position on a path: segment index and parameter on it. Orders along the path.
#[derive(Copy, Clone, Debug, PartialEq, PartialOrd, Serialize, Deserialize)]
pub struct PathParam {
    /// Index of the segment.
    pub segment: usize,
    /// Parameter on it, in [0, 1].
    pub t: f64,
}

/// A crossing of a path with a mesh edge, at a place along the path.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PathCrossing {
    /// Where along the path.
    pub at: PathParam,
    /// The crossing on that segment.
    pub crossing: Crossing,
}

/// One drawn piece of a path, as a scene or a user gives it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Piece {
    /// A cubic Bézier.
    Cubic(CubicBezier),
    /// A rational Bézier of degree 2 or 3.
    Rational(RationalBezier),
    /// A full circle (four arcs).
    Circle(Circle),
    /// A full ellipse (four arcs).
    Ellipse(Ellipse),
    /// A polyline.
    Polyline(Polyline),
    /// Any segment.
    Segment(Segment),
}

impl Piece {
    fn segments(&self) -> Result<Vec<Segment>> {
        match self {
            Piece::Cubic(c) => Ok(vec![c.segment()?]),
            Piece::Rational(r) => Ok(vec![r.segment()?]),
            Piece::Circle(c) => c.segments(),
            Piece::Ellipse(e) => e.segments(),
            Piece::Polyline(p) => p.segments(),
            Piece::Segment(s) => Ok(vec![*s]),
        }
    }
}

/// A cut path: segments joined end to start.
///
/// Deserialising validates like [`CutPath::new`] (joins, at least one segment).
#[derive(Clone, Serialize, Deserialize)]
#[serde(try_from = "CutPathData", into = "CutPathData")]
pub struct CutPath {
    segments: Vec<Segment>,
    closed: bool,
    /// Per segment, its cull: a cheap, conservative test before the exact crossing
    /// test.
    culls: Vec<SegmentCull>,
    /// The segments' whole boxes in a hierarchy: an edge is tested against the
    /// segments near it only, not against every segment of a long polyline.
    tree: SegmentTree,
}

/// A path shows its segments and whether it is closed (the cull is made from them).
impl std::fmt::Debug for CutPath {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CutPath")
            .field("segments", &self.segments)
            .field("closed", &self.closed)
            .finish_non_exhaustive()
    }
}

/// Two paths are equal when their segments are (the cull is made from them).
impl PartialEq for CutPath {
    fn eq(&self, other: &CutPath) -> bool {
        self.segments == other.segments
    }
}

/// The serialised form of a [`CutPath`]: its segments.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CutPathData {
    /// The segments, joined end to start.
    pub segments: Vec<Segment>,
}

impl TryFrom<CutPathData> for CutPath {
    type Error = Error;
    fn try_from(d: CutPathData) -> Result<CutPath> {
        CutPath::new(d.segments)
    }
}

impl From<CutPath> for CutPathData {
    fn from(p: CutPath) -> CutPathData {
        CutPathData {
            segments: p.segments,
        }
    }
}

/// Pieces per segment in the crossing cull's coarse level, and fine pieces per coarse
/// one: a curve across a whole sheet has coarse boxes many cells wide, which most
/// edges near the path overlap; the fine boxes (about a cell wide there) let through
/// only edges the curve really passes.
const CULL_PIECES: usize = 8;

/// A curve whose whole box is at most this many times an edge's box across is tested
/// against that edge by its whole box alone: its pieces' boxes would rule out few such
/// edges, and making them (73 subdivisions) cost more than the exact tests they spare
/// on a short stretch of a progressive cut (a tenth of its instructions, callgrind).
const WHOLE_BOX_EDGES: f64 = 4.0;

/// A segment's crossing cull: its whole box (its control polygon's, which holds it), and
/// for a curve its pieces' boxes, each level made the first time a test needs it (a
/// short curve never needs the fine one).
#[derive(Clone)]
struct SegmentCull {
    whole: Aabb,
    /// For a curve: the `CULL_PIECES` coarse boxes over [k/8, (k+1)/8].
    coarse: OnceLock<Vec<Aabb>>,
    /// For a curve: the fine boxes over [k/64, (k+1)/64], the coarse piece k's from
    /// `k * CULL_PIECES` on.
    fine: OnceLock<Vec<Aabb>>,
}

impl SegmentCull {
    fn new(s: &Segment) -> SegmentCull {
        SegmentCull {
            whole: s.bounding_box(),
            coarse: OnceLock::new(),
            fine: OnceLock::new(),
        }
    }

    /// The coarse boxes of curve `s` (this cull's segment).
    fn coarse(&self, s: &Segment) -> &[Aabb] {
        self.coarse.get_or_init(|| piece_boxes_of(s, CULL_PIECES))
    }

    /// The fine boxes of curve `s` (this cull's segment).
    fn fine(&self, s: &Segment) -> &[Aabb] {
        self.fine
            .get_or_init(|| piece_boxes_of(s, CULL_PIECES * CULL_PIECES))
    }

    /// Whether `edge` overlaps a piece of segment `s` (this cull's): the whole box
    /// first, then for a curve large beside the edge the coarse boxes, then the fine
    /// boxes of each coarse piece it overlaps.
    fn lets_through(&self, s: &Segment, edge: &Aabb) -> bool {
        if !self.whole.overlaps(edge) {
            return false;
        }
        if s.degree() == 1 || diagonal(&self.whole) <= WHOLE_BOX_EDGES * diagonal(edge) {
            return true;
        }
        let (coarse, fine) = (self.coarse(s), self.fine(s));
        coarse.iter().enumerate().any(|(k, b)| {
            b.overlaps(edge)
                && fine[k * CULL_PIECES..(k + 1) * CULL_PIECES]
                    .iter()
                    .any(|f| f.overlaps(edge))
        })
    }

    /// Boxes that hold segment `s`'s pieces (this cull's), each at most `across` across
    /// where the coarse or the whole box is, else the fine ones: the whole box of a line
    /// or a short curve, a curve's coarse or fine boxes.
    fn boxes_within(&self, s: &Segment, across: f64) -> &[Aabb] {
        if s.degree() == 1 || diagonal(&self.whole) <= across {
            return std::slice::from_ref(&self.whole);
        }
        let coarse = self.coarse(s);
        if coarse.iter().all(|b| diagonal(b) <= across) {
            coarse
        } else {
            self.fine(s)
        }
    }
}

/// A box's diagonal.
fn diagonal(b: &Aabb) -> f64 {
    (b.max - b.min).norm()
}

/// The boxes of a curve's `count` pieces over [k/count, (k+1)/count], each padded by the
/// rounding of the subdivision that made it.
fn piece_boxes_of(s: &Segment, count: usize) -> Vec<Aabb> {
    let n = count as f64;
    (0..count)
        .map(|k| {
            let (points, used) = s.piece_points(k as f64 / n, (k + 1) as f64 / n);
            let mut b = Aabb::of(&points[..used]);
            // Pad by the rounding of the subdivision, so the cull never drops a crossing.
            let pad = CULL_PAD * (b.max - b.min).norm().max(b.max.coords.norm());
            b.min -= nalgebra::Vector2::new(pad, pad);
            b.max += nalgebra::Vector2::new(pad, pad);
            b
        })
        .collect()
}

impl CutPath {
    /// A path from segments joined end to start. Refused: no segment, or a segment that
    /// does not start where the previous ended (the error names its index). The path is
    /// closed when the last segment ends where the first starts.
    pub fn new(mut segments: Vec<Segment>) -> Result<CutPath> {
        if segments.is_empty() {
            return Err(Error::field("path", "a path needs at least one segment"));
        }
        let bbox = segments.iter().fold(segments[0].bounding_box(), |b, s| {
            let o = s.bounding_box();
            Aabb {
                min: b.min.inf(&o.min),
                max: b.max.sup(&o.max),
            }
        });
        let size = (bbox.max - bbox.min).norm();
        let tol = JOIN_TOLERANCE * size;
        for i in 1..segments.len() {
            let (end, start) = (segments[i - 1].end(), segments[i].start());
            if (end - start).norm() > tol {
                return Err(Error::field(
                    format!("path[{i}]"),
                    format!(
                        "starts at ({}, {}) but segment {} ended at ({}, {})",
                        start.x,
                        start.y,
                        i - 1,
                        end.x,
                        end.y
                    ),
                ));
            }
            let prev_end = end;
            segments[i] = segments[i].with_start(prev_end);
        }
        let first = segments[0].start();
        let last = segments[segments.len() - 1].end();
        let closed = (last - first).norm() <= tol;
        if closed && segments.len() > 1 {
            let n = segments.len() - 1;
            segments[n] = segments[n].with_end(first);
        }
        let culls: Vec<SegmentCull> = segments.iter().map(SegmentCull::new).collect();
        // A segment's whole box holds everything of it the cull lets through.
        let whole: Vec<Aabb> = culls.iter().map(|c| c.whole).collect();
        let tree = SegmentTree::new(&whole);
        Ok(CutPath {
            segments,
            closed,
            culls,
            tree,
        })
    }

    /// A path from drawn pieces joined end to start; an error names the piece
    /// (`path[i]`) and the field.
    pub fn from_pieces(pieces: &[Piece]) -> Result<CutPath> {
        let mut segments = Vec::new();
        let mut first_of_piece = Vec::new();
        for (i, piece) in pieces.iter().enumerate() {
            first_of_piece.push(segments.len());
            segments.extend(
                piece
                    .segments()
                    .map_err(|e| e.within(&format!("path[{i}]")))?,
            );
        }
        CutPath::new(segments).map_err(|e| match e {
            Error::InvalidField { field, reason } if field.starts_with("path[") => {
                let seg: usize = field
                    .strip_prefix("path[")
                    .and_then(|f| f.strip_suffix(']'))
                    .and_then(|f| f.parse().ok())
                    .unwrap_or(0);
                let piece = first_of_piece.iter().rposition(|&f| f <= seg).unwrap_or(0);
                Error::field(format!("path[{piece}]"), reason)
            }
            other => other,
        })
    }

    /// A single cubic Bézier.
    pub fn cubic(
        p0: Point2<f64>,
        p1: Point2<f64>,
        p2: Point2<f64>,
        p3: Point2<f64>,
    ) -> Result<CutPath> {
        CutPath::new(vec![CubicBezier::new(p0, p1, p2, p3)?.segment()?])
    }

    /// A circle (closed: it punches a piece out).
    pub fn circle(center: Point2<f64>, radius: f64) -> Result<CutPath> {
        CutPath::new(Circle::new(center, radius)?.segments()?)
    }

    /// An ellipse (closed).
    pub fn ellipse(center: Point2<f64>, radii: [f64; 2], angle: f64) -> Result<CutPath> {
        CutPath::new(Ellipse::new(center, radii, angle)?.segments()?)
    }

    /// A polyline (closed if its last point is its first). A cut turns exactly at each
    /// corner it needs; a corner so slight that the crack's chord past it stays within
    /// nine tenths of the chordal tolerance is not made a crack vertex, so a densely
    /// sampled stroke cuts like the curve it samples (`CutOptions::chordal_tolerance`).
    pub fn polyline(points: &[Point2<f64>]) -> Result<CutPath> {
        CutPath::new(Polyline::new(points)?.segments()?)
    }

    /// The segments.
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// Whether the path ends where it starts.
    pub fn is_closed(&self) -> bool {
        self.closed
    }

    /// Whether the path is a closed loop around a convex region, traversed once: its
    /// control polygon (every segment's control points in order) turns the same way at
    /// every corner (robust orientation; a turn within 1e-12 of straight counts as
    /// straight), never doubles back, and goes once around.
    /// Then it cannot cross itself: each segment lies in the hull of its own control
    /// points (positive weights), which meets another segment's hull only at a joint they
    /// share, and a segment whose control polygon is convex has no loop (a line meets
    /// it no more often than its control polygon). A circle or an ellipse is one.
    pub(crate) fn is_convex_loop(&self) -> bool {
        if !self.closed {
            return false;
        }
        // Each segment's points but its last, which is the next one's first.
        let mut corners: Vec<Point2<f64>> = Vec::new();
        for s in &self.segments {
            corners.extend_from_slice(&s.points()[..s.degree()]);
        }
        corners.dedup();
        if corners.len() > 1 && corners.first() == corners.last() {
            corners.pop();
        }
        let n = corners.len();
        if n < 3 {
            return false;
        }
        let (mut side, mut turning) = (0.0f64, 0.0f64);
        for i in 0..n {
            let (p, q, r) = (corners[i], corners[(i + 1) % n], corners[(i + 2) % n]);
            let (u, w) = (q - p, r - q);
            let o = crate::geometry::orient2d(&p, &q, &r);
            // Straight on (to the rounding of a rotated ellipse's control points, whose
            // joints lie on the sides of its box), or back on itself.
            if o.abs() <= STRAIGHT_TURN * u.norm() * w.norm() {
                if !(u.dot(&w) > 0.0) {
                    return false;
                }
                continue;
            }
            if side == 0.0 {
                side = o.signum();
            } else if o.signum() != side {
                return false;
            }
            turning += (u.x * w.y - u.y * w.x).atan2(u.dot(&w)).abs();
        }
        // Once around is a full turn; twice (a star polygon) would be two.
        side != 0.0 && (turning - std::f64::consts::TAU).abs() < 1.0
    }

    /// The segment holding global parameter `g` (segment index plus the parameter on
    /// it): its integral part, clamped. `as usize` rounds toward zero and takes
    /// negatives and NaN to 0, the floor clamped at 0 without a call of libm's floor
    /// (the x86-64 baseline has no rounding instruction, and a cut evaluates points
    /// thousands of times).
    pub(crate) fn segment_at(&self, g: f64) -> usize {
        (g as usize).min(self.segments.len() - 1)
    }

    /// The point at global parameter `g`, wrapping past the end for a closed path.
    pub(crate) fn point_at(&self, g: f64) -> Point2<f64> {
        let n = self.segments.len();
        let g = if g > n as f64 { g - n as f64 } else { g };
        let seg = self.segment_at(g);
        self.segments[seg].point((g - seg as f64).clamp(0.0, 1.0))
    }

    /// The derivative of the point with respect to the global parameter.
    pub(crate) fn derivative_at(&self, g: f64) -> nalgebra::Vector2<f64> {
        let n = self.segments.len();
        let g = if g > n as f64 { g - n as f64 } else { g };
        let seg = self.segment_at(g);
        self.segments[seg].derivative((g - seg as f64).clamp(0.0, 1.0))
    }

    /// The point at a path parameter (`None` for a segment index out of range).
    pub fn point(&self, at: PathParam) -> Option<Point2<f64>> {
        self.segments
            .get(at.segment)
            .map(|s| s.point(at.t.clamp(0.0, 1.0)))
    }

    /// The stretch of the path from `from` to `to` (`from` before `to` along the path),
    /// as a path of its own: each segment's piece by de Casteljau's split, so the stretch
    /// lies on this path to the rounding of the split; with `start`, it begins exactly
    /// there (the end of the stretch before it, so that consecutive stretches join
    /// exactly). Refused when a parameter is out of range or the stretch is a single
    /// point.
    pub fn between(
        &self,
        from: PathParam,
        to: PathParam,
        start: Option<Point2<f64>>,
    ) -> Result<CutPath> {
        let n = self.segments.len();
        let valid = |p: &PathParam| p.segment < n && (0.0..=1.0).contains(&p.t);
        if !valid(&from) {
            return Err(Error::field("from", "not a parameter of the path"));
        }
        if !valid(&to) {
            return Err(Error::field("to", "not a parameter of the path"));
        }
        if !(from < to) {
            return Err(Error::field("to", "must come after `from` along the path"));
        }
        let mut pieces = Vec::new();
        for k in from.segment..=to.segment {
            let t0 = if k == from.segment { from.t } else { 0.0 };
            let t1 = if k == to.segment { to.t } else { 1.0 };
            if t1 > t0 {
                let (points, weights, count) = self.segments[k].piece(t0, t1);
                // A piece too short to be a segment (its control points one to the
                // rounding) adds nothing; the next piece starts where it would have.
                if let Ok(piece) = Segment::rational(&points[..count], &weights[..count]) {
                    pieces.push(piece);
                }
            }
        }
        if pieces.is_empty() {
            return Err(Error::field("to", "the stretch is a single point"));
        }
        if let (Some(first), Some(p)) = (pieces.first_mut(), start) {
            *first = first.with_start(p);
        }
        CutPath::new(pieces)
    }

    /// Start of the path.
    pub fn start(&self) -> Point2<f64> {
        self.segments[0].start()
    }

    /// End of the path.
    pub fn end(&self) -> Point2<f64> {
        self.segments[self.segments.len() - 1].end()
    }

    /// Bounding box of all control polygons.
    pub fn bounding_box(&self) -> Aabb {
        let pts: Vec<Point2<f64>> = self
            .segments
            .iter()
            .flat_map(|s| s.points().to_vec())
            .collect();
        Aabb::of(&pts)
    }

    /// Total arc length.
    pub fn arc_length(&self) -> f64 {
        self.segments.iter().map(|s| s.arc_length()).sum()
    }

    /// The path flattened to a polyline within `tolerance` of it.
    pub fn flatten(&self, tolerance: f64) -> Vec<(PathParam, Point2<f64>)> {
        let mut out = Vec::new();
        for (i, s) in self.segments.iter().enumerate() {
            let pts = s.flatten(tolerance);
            let skip = if i == 0 { 0 } else { 1 };
            out.extend(
                pts.into_iter()
                    .skip(skip)
                    .map(|(t, p)| (PathParam { segment: i, t }, p)),
            );
        }
        out
    }

    /// Every meeting of the path with the edge from `a` to `b`, ordered along the path.
    /// A meeting exactly at a join of two segments is reported once, as a touch when the
    /// path comes back to the side it came from.
    pub fn crossings(&self, a: &Point2<f64>, b: &Point2<f64>) -> Vec<PathCrossing> {
        let mut out = Vec::new();
        self.crossings_with(a, b, &mut out, &mut Vec::new());
        out
    }

    /// Boxes that hold segment `i`'s pieces (the crossing cull's: a piece's box padded
    /// for rounding, the whole box its control polygon's), each at most `across` across
    /// where that is not finer than a 1/64th of a curve: the whole box of a line or of a
    /// curve that small, else a curve's 1/8ths or 1/64ths. An edge that meets the
    /// segment overlaps one of them.
    pub(crate) fn piece_boxes(&self, i: usize, across: f64) -> &[Aabb] {
        match (self.culls.get(i), self.segments.get(i)) {
            (Some(cull), Some(s)) => cull.boxes_within(s, across),
            _ => &[],
        }
    }

    /// As [`CutPath::crossings`], appending to `out` and using `buf` as scratch: the cut
    /// tests hundreds of edges and allocated twice for each.
    pub(crate) fn crossings_with(
        &self,
        a: &Point2<f64>,
        b: &Point2<f64>,
        out: &mut Vec<PathCrossing>,
        buf: &mut Vec<Crossing>,
    ) {
        self.crossings_with_known(a, b, &[], out, buf);
    }

    /// As [`CutPath::crossings_with`], where `known` lists the edge's ends known to lie
    /// on the path: (end, segment, parameter), 0 for `a` and 1 for `b`. A segment holding
    /// one or two of them is tested by [`Segment::crossings_at_known_ends`] first, the
    /// full test only where that cannot decide.
    pub(crate) fn crossings_with_known(
        &self,
        a: &Point2<f64>,
        b: &Point2<f64>,
        known: &[(u8, usize, f64)],
        out: &mut Vec<PathCrossing>,
        buf: &mut Vec<Crossing>,
    ) {
        let n = self.segments.len();
        let edge_box = Aabb::of(&[*a, *b]);
        // The segments near the edge, in their order (the order the crossings are
        // reported in).
        let near = self.tree.near(&edge_box);
        let first = near.start;
        let candidates = self.segments[near.clone()].iter().zip(&self.culls[near]);
        for (k, (seg, cull)) in candidates.enumerate() {
            let i = first + k;
            if !cull.lets_through(seg, &edge_box) {
                continue;
            }
            buf.clear();
            // The first pass knows no ends: it goes straight to the full test.
            let proven = !known.is_empty() && {
                // At most two known ends can be proven (`crossings_at_known_ends`
                // refuses more); a fixed array, not a collected list (SmallVec's
                // `extend` was 0.4% of a punch's instructions here).
                let mut on_segment = [(0u8, 0.0f64); 3];
                let mut count = 0;
                for &(end, segment, t) in known {
                    if segment == i && count < on_segment.len() {
                        on_segment[count] = (end, t);
                        count += 1;
                    }
                }
                count > 0 && seg.crossings_at_known_ends(a, b, &on_segment[..count], buf)
            };
            if !proven {
                seg.crossings_into(a, b, buf);
            }
            let has_predecessor = i > 0 || self.closed;
            for c in buf.drain(..) {
                if c.t == 0.0
                    && has_predecessor
                    && matches!(c.kind, CrossingKind::Transversal | CrossingKind::Touch)
                {
                    continue; // the predecessor reports it at its t = 1
                }
                let mut c = c;
                if c.t == 1.0 && (i + 1 < n || self.closed) && c.kind == CrossingKind::Transversal {
                    let next = &self.segments[(i + 1) % n];
                    let before = seg.side_near_end(a, b);
                    let after = next.side_near_start(a, b);
                    if before != 0 && before == after {
                        c.kind = CrossingKind::Touch;
                    }
                }
                out.push(PathCrossing {
                    at: PathParam { segment: i, t: c.t },
                    crossing: c,
                });
            }
        }
    }
}

impl Segment {
    /// Side of the line a→b the curve lies on just before its end: the sign of the first
    /// non-zero line-function coefficient from the end.
    fn side_near_end(&self, a: &Point2<f64>, b: &Point2<f64>) -> i8 {
        let (c, n) = self.line_function(a, b);
        c[..=n]
            .iter()
            .rev()
            .find(|&&x| x != 0.0)
            .map_or(0, |&x| if x > 0.0 { 1 } else { -1 })
    }

    /// Side just after its start.
    fn side_near_start(&self, a: &Point2<f64>, b: &Point2<f64>) -> i8 {
        let (c, n) = self.line_function(a, b);
        c[..=n]
            .iter()
            .find(|&&x| x != 0.0)
            .map_or(0, |&x| if x > 0.0 { 1 } else { -1 })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// A long polyline's crossings with an edge, found through the segment tree, are
        /// those of testing every segment, bit for bit and in the same order.
        #[test]
        fn the_tree_finds_every_crossing_of_a_long_polyline(
            start in (0.0..1.0f64, 0.0..1.0f64),
            turns in prop::collection::vec(-1.0..1.0f64, 5..150),
            step in 0.005..0.2f64,
            closed in any::<bool>(),
            edges in prop::collection::vec((0.0..1.0f64, 0.0..1.0f64, -0.1..0.1f64,
                -0.1..0.1f64), 1..40),
        ) {
            let mut points = vec![Point2::new(start.0, start.1)];
            let mut angle: f64 = 0.0;
            for turn in turns {
                angle += turn;
                let last = points[points.len() - 1];
                points.push(last + nalgebra::Vector2::new(angle.cos(), angle.sin()) * step);
            }
            if closed {
                points.push(points[0]);
            }
            let Ok(path) = CutPath::polyline(&points) else {
                return Ok(());
            };
            let mut every = path.clone();
            every.tree = SegmentTree::one_leaf(path.segments.len());
            for (x, y, dx, dy) in edges {
                let (a, b) = (Point2::new(x, y), Point2::new(x + dx, y + dy));
                let (found, reference) = (path.crossings(&a, &b), every.crossings(&a, &b));
                prop_assert_eq!(found, reference);
            }
        }
    }
}
