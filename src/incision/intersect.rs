//! Where the paths of a cut cross themselves or each other: found on fine flattenings,
//! then refined by Newton's method on the curves, so the crack's branch point lies on
//! both paths exactly (to rounding).

use nalgebra::Point2;

use super::places::ROUNDING;
use crate::curve::CutPath;
use crate::geometry::{opposite_signs, orient2d};

/// The paths are flattened no finer than this fraction of their size (the crossings are
/// refined by Newton's method on the curves anyway), so a huge path does not flatten
/// into millions of chords.
const FLATTENING_OF_PATH_SIZE: f64 = 1e-4;

/// Newton's method on two paths' crossing stops once both parameter steps are below this
/// (a few ulps of a parameter of order one).
const NEWTON_STEP: f64 = 1e-15;

/// ... and the crossing counts once the two paths' points there agree to this, relative
/// to `1 + |p|` (a hundred ulps: a converged root, not a near miss).
const NEWTON_AGREEMENT: f64 = 1e-13;

/// Crossings of different pairs of paths closer than this fraction of the chordal
/// tolerance are one branch point of the crack (three cuts through one point): a point
/// for each would stand a hair from the others, making triangles of no size between.
const SITE_MERGE_OF_TOLERANCE: f64 = 0.05;

/// One crossing of two paths (or of a path with itself).
#[derive(Copy, Clone, Debug)]
pub(super) struct PathCross {
    pub paths: [usize; 2],
    pub g: [f64; 2],
    /// The branch point: the site's, where several crossings share one.
    pub point: Point2<f64>,
    /// The index of the first crossing at this branch point (its own index when it is
    /// the first): the plan makes one crack vertex a site.
    pub site: usize,
}

pub(super) fn path_crossings(paths: &[CutPath], tol: f64) -> Vec<PathCross> {
    // A convex loop cannot cross itself (`CutPath::is_convex_loop`): alone, a disc punch
    // needs no flattening and no search (2% of the punch's instructions).
    let searched: Vec<bool> = paths.iter().map(|p| !p.is_convex_loop()).collect();
    crossings_among(paths, tol, &searched)
}

/// [`path_crossings`], searching each path against itself only where `searched` says so
/// (every pair of different paths is searched).
fn crossings_among(paths: &[CutPath], tol: f64, searched: &[bool]) -> Vec<PathCross> {
    if paths.len() == 1 && !searched[0] {
        return Vec::new();
    }
    let flat: Vec<Vec<(f64, Point2<f64>)>> = paths
        .iter()
        .map(|p| {
            // A tolerance relative to the path's size too, so a huge path does not flatten
            // into millions of chords (the crossings are refined by Newton anyway).
            // About 2,000 chords a path where a coarser tolerance gets there (the sweep
            // below looks at pairs of nearby chords). A polyline's chords are its own
            // segments, which no tolerance makes fewer: stop once a coarser flattening is
            // no shorter (before, a stroke of 3,000 points was flattened again about 500
            // times, the tolerance growing to infinity: 0.4 s of its cut).
            let b = p.bounding_box();
            let mut t = (0.25 * tol).max(FLATTENING_OF_PATH_SIZE * (b.max - b.min).norm());
            let mut flat = p.flatten(t);
            while flat.len() > 2048 && t.is_finite() {
                t *= 4.0;
                let coarser = p.flatten(t);
                let shrank = coarser.len() < flat.len();
                flat = coarser;
                if !shrank {
                    break;
                }
            }
            flat.into_iter()
                .map(|(at, q)| (at.segment as f64 + at.t, q))
                .collect()
        })
        .collect();
    // Each chord's bounding box: chords whose boxes are apart cannot cross, and comparing
    // boxes is far cheaper than four exact orientations (a disc's flattening has hundreds
    // of chords, and every pair is looked at).
    let boxes: Vec<Vec<[f64; 4]>> = flat
        .iter()
        .map(|f| {
            f.windows(2)
                .map(|w| {
                    let (p, q) = (w[0].1, w[1].1);
                    [p.x.min(q.x), p.x.max(q.x), p.y.min(q.y), p.y.max(q.y)]
                })
                .collect()
        })
        .collect();
    let mut out: Vec<PathCross> = Vec::new();
    for j1 in 0..paths.len() {
        for j2 in j1..paths.len() {
            if j1 == j2 && !searched[j1] {
                continue;
            }
            let (f1, f2) = (&flat[j1], &flat[j2]);
            for (a, b) in overlapping_chords(&boxes, j1, j2, paths[j1].is_closed()) {
                let (p, q) = (f1[a].1, f1[a + 1].1);
                let (r, s) = (f2[b].1, f2[b + 1].1);
                let o1 = orient2d(&p, &q, &r);
                let o2 = orient2d(&p, &q, &s);
                let o3 = orient2d(&r, &s, &p);
                let o4 = orient2d(&r, &s, &q);
                let (u, v) = if opposite_signs(o1, o2) && opposite_signs(o3, o4) {
                    (o3 / (o3 - o4), o1 / (o1 - o2))
                } else if let Some(at) = touching(&[p, q], &[r, s], [o1, o2, o3, o4]) {
                    at
                } else {
                    continue;
                };
                let g1 = f1[a].0 + (f1[a + 1].0 - f1[a].0) * u;
                let g2 = f2[b].0 + (f2[b + 1].0 - f2[b].0) * v;
                let found = path_intersection(
                    &paths[j1],
                    (f1[a].0, f1[a + 1].0),
                    &paths[j2],
                    (f2[b].0, f2[b + 1].0),
                    (g1, g2),
                );
                if let Some((g1, g2, point)) = found {
                    let rounding = ROUNDING * (1.0 + point.coords.norm());
                    // The same crossing found from two pairs of chords.
                    let duplicate = out
                        .iter()
                        .any(|c| c.paths == [j1, j2] && (c.point - point).norm() <= rounding);
                    if duplicate {
                        continue;
                    }
                    // Another pair of paths crossing at (or a hair from) a branch point
                    // already found: one point of the crack where three or more
                    // branches meet, not points a hair apart.
                    let reach = (SITE_MERGE_OF_TOLERANCE * tol).max(rounding);
                    let site = out
                        .iter()
                        .enumerate()
                        .position(|(k, c)| c.site == k && (c.point - point).norm() <= reach);
                    let index = out.len();
                    out.push(PathCross {
                        paths: [j1, j2],
                        g: [g1, g2],
                        point: site.map_or(point, |k| out[k].point),
                        site: site.unwrap_or(index),
                    });
                }
            }
        }
    }
    out
}

/// Where two chords that do not cross properly still meet: an end of one exactly on the
/// other (two polylines through one point with corners there, which meet at chord ends
/// only: missed, their crack vertices lay a hair apart and the chords beside them
/// crossed where no path crossing was known; proptest). The chord parameters of the
/// meeting, or `None` for chords apart or collinear. `o` are the orientations of `c`'s
/// ends about `d` and of `d`'s about `c`, as the proper test computes them.
fn touching(c: &[Point2<f64>; 2], d: &[Point2<f64>; 2], o: [f64; 4]) -> Option<(f64, f64)> {
    if o.iter().all(|&x| x == 0.0) {
        return None;
    }
    // The parameter of `x` along the chord `a b`, when it lies on it.
    let along = |a: Point2<f64>, b: Point2<f64>, x: Point2<f64>| {
        let ab = b - a;
        let t = (x - a).dot(&ab) / ab.norm_squared();
        (0.0..=1.0).contains(&t).then_some(t)
    };
    let [o1, o2, o3, o4] = o;
    if o1 == 0.0
        && let Some(u) = along(c[0], c[1], d[0])
    {
        return Some((u, 0.0));
    }
    if o2 == 0.0
        && let Some(u) = along(c[0], c[1], d[1])
    {
        return Some((u, 1.0));
    }
    if o3 == 0.0
        && let Some(v) = along(d[0], d[1], c[0])
    {
        return Some((0.0, v));
    }
    if o4 == 0.0
        && let Some(v) = along(d[0], d[1], c[1])
    {
        return Some((1.0, v));
    }
    None
}

/// The pairs of chords, one of path `j1` and one of `j2`, whose boxes overlap, in the
/// order of a loop over the first chord then the second (the order the crossings are
/// found in decides which of two near-duplicates is kept). Of one path, only chords that
/// are not neighbours: each chord with a later one two or more places on, and not the
/// first with the last of a closed path (they share its start point). Found by a sweep
/// over the boxes sorted by their left side: comparing every pair was a disc's flattening
/// of about 90 chords squared (2% of a punch, callgrind).
fn overlapping_chords(
    boxes: &[Vec<[f64; 4]>],
    j1: usize,
    j2: usize,
    closed: bool,
) -> Vec<(usize, usize)> {
    // (left side, path 0 or 1 of the pair, chord).
    let mut sides: Vec<(f64, u8, usize)> = boxes[j1]
        .iter()
        .enumerate()
        .map(|(a, b)| (b[0], 0, a))
        .collect();
    if j1 != j2 {
        sides.extend(boxes[j2].iter().enumerate().map(|(b, bx)| (bx[0], 1, b)));
    }
    sides.sort_unstable_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)).then(x.2.cmp(&y.2)));
    let last = boxes[j2].len().saturating_sub(1);
    let mut pairs = Vec::new();
    for (i, &(_, side_i, ci)) in sides.iter().enumerate() {
        let box_i = boxes[if side_i == 0 { j1 } else { j2 }][ci];
        for &(left, side_k, ck) in &sides[i + 1..] {
            if left > box_i[1] {
                break;
            }
            let box_k = boxes[if side_k == 0 { j1 } else { j2 }][ck];
            if box_i[3] < box_k[2] || box_k[3] < box_i[2] || box_k[1] < box_i[0] {
                continue;
            }
            let pair = if j1 == j2 {
                let (a, b) = (ci.min(ck), ci.max(ck));
                if b < a + 2 || (closed && a == 0 && b == last) {
                    continue;
                }
                (a, b)
            } else if side_i == side_k {
                continue;
            } else if side_i == 0 {
                (ci, ck)
            } else {
                (ck, ci)
            };
            pairs.push(pair);
        }
    }
    pairs.sort_unstable();
    pairs
}

/// Where two stretches of path cross, refined by Newton's method from a first guess
/// `(g1, g2)`; `None` when it does not converge near both stretches.
pub(super) fn path_intersection(
    p1: &CutPath,
    r1: (f64, f64),
    p2: &CutPath,
    r2: (f64, f64),
    guess: (f64, f64),
) -> Option<(f64, f64, Point2<f64>)> {
    let (mut g1, mut g2) = guess;
    for _ in 0..30 {
        let f = p1.point_at(g1) - p2.point_at(g2);
        let (d1, d2) = (p1.derivative_at(g1), p2.derivative_at(g2));
        // Solve [d1, -d2] (dg1, dg2) = -f.
        let det = -d1.x * d2.y + d2.x * d1.y;
        if det == 0.0 || !det.is_finite() {
            return None;
        }
        let dg1 = (-f.x * -d2.y - -d2.x * -f.y) / det;
        let dg2 = (d1.x * -f.y - -f.x * d1.y) / det;
        g1 += dg1;
        g2 += dg2;
        // The chords cross inside both stretches; the curves may cross just beyond one
        // (in the neighbouring stretch), so allow one stretch's width either side.
        let within = |g: f64, r: (f64, f64)| {
            let (lo, hi) = (r.0.min(r.1), r.0.max(r.1));
            g >= lo - (hi - lo) && g <= hi + (hi - lo)
        };
        if !(within(g1, r1) && within(g2, r2)) {
            return None;
        }
        if dg1.abs() < NEWTON_STEP && dg2.abs() < NEWTON_STEP {
            break;
        }
    }
    let (a, b) = (p1.point_at(g1), p2.point_at(g2));
    ((a - b).norm() <= NEWTON_AGREEMENT * (1.0 + a.coords.norm())).then_some((g1, g2, a))
}

#[cfg(test)]
mod tests {
    use nalgebra::Point2;
    use proptest::prelude::*;

    use super::{crossings_among, overlapping_chords};
    use crate::curve::CutPath;

    #[test]
    fn circles_and_ellipses_are_convex_loops_and_stars_and_figures_of_eight_are_not() {
        let p = Point2::new;
        assert!(CutPath::circle(p(0.5, 0.5), 0.4).unwrap().is_convex_loop());
        assert!(
            CutPath::ellipse(p(0.2, -0.3), [2.0, 0.1], 0.7)
                .unwrap()
                .is_convex_loop()
        );
        let square = [
            p(0.0, 0.0),
            p(1.0, 0.0),
            p(1.0, 1.0),
            p(0.0, 1.0),
            p(0.0, 0.0),
        ];
        assert!(CutPath::polyline(&square).unwrap().is_convex_loop());
        // Clockwise is as convex; a straight run through a corner point too.
        let clockwise: Vec<_> = square.iter().rev().copied().collect();
        assert!(CutPath::polyline(&clockwise).unwrap().is_convex_loop());
        let run = [
            p(0.0, 0.0),
            p(0.5, 0.0),
            p(1.0, 0.0),
            p(0.0, 1.0),
            p(0.0, 0.0),
        ];
        assert!(CutPath::polyline(&run).unwrap().is_convex_loop());
        // Every turn the same way, twice around: a pentagram crosses itself.
        let star: Vec<_> = (0..=5)
            .map(|k| {
                let a = std::f64::consts::TAU * (2 * k % 5) as f64 / 5.0;
                p(a.cos(), a.sin())
            })
            .collect();
        assert!(!CutPath::polyline(&star).unwrap().is_convex_loop());
        let eight = [
            p(0.0, 0.0),
            p(1.0, 1.0),
            p(1.0, 0.0),
            p(0.0, 1.0),
            p(0.0, 0.0),
        ];
        assert!(!CutPath::polyline(&eight).unwrap().is_convex_loop());
        // Back on itself, and open.
        let back = [p(0.0, 0.0), p(1.0, 0.0), p(2.0, 0.0), p(0.0, 0.0)];
        assert!(CutPath::polyline(&back).map_or(true, |c| !c.is_convex_loop()));
        let open = [p(0.0, 0.0), p(1.0, 0.0), p(1.0, 1.0)];
        assert!(!CutPath::polyline(&open).unwrap().is_convex_loop());
    }

    /// A freehand stroke of 3,000 points, more than the flattening's 2,048 chords and
    /// made of segments no tolerance makes fewer, that crosses itself once: the one
    /// crossing is found, on both passes, at the point where its two lines meet.
    #[test]
    fn a_stroke_of_thousands_of_points_has_its_one_self_crossing_found() {
        // Along y = 0 from x = 0 to 1, up and back left, then down along x = x0 to below
        // the first stretch: the last stretch crosses the first at (x0, 0), between
        // points of both.
        let (n, x0) = (1000, 0.50037);
        let mut points: Vec<Point2<f64>> = (0..=n)
            .map(|k| Point2::new(k as f64 / n as f64, 0.0))
            .collect();
        let up = |k: usize| k as f64 / n as f64;
        points.extend((1..=n).map(|k| Point2::new(1.0 - (1.0 - x0) * up(k), 0.5 * up(k))));
        points.extend((1..=n).map(|k| Point2::new(x0, 0.5 - (k as f64 - 0.3) / n as f64)));
        let path = CutPath::polyline(&points).unwrap();
        assert!(path.segments().len() > 2048);
        let found = super::path_crossings(std::slice::from_ref(&path), 1e-3);
        assert_eq!(found.len(), 1, "{found:?}");
        assert!((found[0].point - Point2::new(x0, 0.0)).norm() < 1e-12);
        assert_eq!(found[0].paths, [0, 0]);
    }

    /// The pairs the loop over every pair of chords took before the sweep, in its order.
    fn every_pair(
        boxes: &[Vec<[f64; 4]>],
        j1: usize,
        j2: usize,
        closed: bool,
    ) -> Vec<(usize, usize)> {
        let mut out = Vec::new();
        let last = boxes[j2].len().saturating_sub(1);
        for a in 0..boxes[j1].len() {
            let start = if j1 == j2 { a + 2 } else { 0 };
            for b in start..boxes[j2].len() {
                if j1 == j2 && closed && a == 0 && b == last {
                    continue;
                }
                let (p, q) = (boxes[j1][a], boxes[j2][b]);
                if p[1] < q[0] || q[1] < p[0] || p[3] < q[2] || q[3] < p[2] {
                    continue;
                }
                out.push((a, b));
            }
        }
        out
    }

    fn chord_boxes() -> impl Strategy<Value = Vec<[f64; 4]>> {
        // Corners on a coarse lattice, so boxes often touch and share sides exactly.
        prop::collection::vec((0u8..12, 0u8..12, 0u8..12, 0u8..12), 0..40).prop_map(|v| {
            v.into_iter()
                .map(|(a, b, c, d)| {
                    let (x0, x1, y0, y1) = (a as f64, b as f64, c as f64, d as f64);
                    [x0.min(x1), x0.max(x1), y0.min(y1), y0.max(y1)]
                })
                .collect()
        })
    }

    proptest! {
        /// A path taken for a convex loop has no crossing with itself that the full
        /// search finds: ellipses, jittered polygons (convex or not) and random closed
        /// polylines.
        #[test]
        fn a_convex_loop_has_no_self_crossing(
            center in (-1.0f64..1.0, -1.0f64..1.0),
            radii in (0.01f64..2.0, 0.01f64..2.0),
            angle in 0.0f64..7.0,
            corners in 3usize..12,
            jitter in prop::collection::vec((-0.6f64..0.6, -0.6f64..0.6), 12),
            kind in 0u8..3,
        ) {
            let c = Point2::new(center.0, center.1);
            let path = match kind {
                0 => CutPath::ellipse(c, [radii.0, radii.1], angle),
                1 => {
                    let mut pts: Vec<Point2<f64>> = (0..corners)
                        .map(|k| {
                            let a = angle + std::f64::consts::TAU * k as f64 / corners as f64;
                            let (dx, dy) = jitter[k];
                            Point2::new(c.x + radii.0 * a.cos() + 0.2 * dx, c.y + radii.0 * a.sin() + 0.2 * dy)
                        })
                        .collect();
                    pts.push(pts[0]);
                    CutPath::polyline(&pts)
                }
                _ => {
                    let mut pts: Vec<Point2<f64>> = jitter[..corners].iter().map(|&(x, y)| Point2::new(x, y)).collect();
                    pts.push(pts[0]);
                    CutPath::polyline(&pts)
                }
            };
            let Ok(path) = path else { return Ok(()) };
            if path.is_convex_loop() {
                let found = crossings_among(std::slice::from_ref(&path), 1e-3, &[true]);
                prop_assert!(found.is_empty(), "{} crossings of a convex loop", found.len());
            }
        }

        /// The sweep over the boxes sorted by their left side takes exactly the pairs, in
        /// exactly the order, of the loop over every pair it replaced: of one path (open
        /// or closed) and of two.
        #[test]
        fn the_sweep_finds_every_overlapping_pair_in_order(
            first in chord_boxes(),
            second in chord_boxes(),
            closed in any::<bool>(),
        ) {
            let boxes = vec![first, second];
            for (j1, j2) in [(0, 0), (1, 1), (0, 1)] {
                prop_assert_eq!(
                    overlapping_chords(&boxes, j1, j2, closed),
                    every_pair(&boxes, j1, j2, closed)
                );
            }
        }
    }
}
