//! Where the paths of a cut cross themselves or each other: found on fine flattenings,
//! then refined by Newton's method on the curves, so the crack's branch point lies on
//! both paths exactly (to rounding).

use nalgebra::Point2;

use super::plan::path_intersection;
use crate::curve::CutPath;
use crate::geometry::{opposite_signs, orient2d};

/// One crossing of two paths (or of a path with itself).
#[derive(Copy, Clone, Debug)]
pub(super) struct PathCross {
    pub paths: [usize; 2],
    pub g: [f64; 2],
    pub point: Point2<f64>,
}

pub(super) fn path_crossings(paths: &[CutPath], tol: f64) -> Vec<PathCross> {
    let flat: Vec<Vec<(f64, Point2<f64>)>> = paths
        .iter()
        .map(|p| {
            // A tolerance relative to the path's size too, so a huge path does not flatten
            // into millions of chords (the crossings are refined by Newton anyway).
            // At most about 2,000 chords a path: the pairwise search is quadratic.
            let b = p.bounding_box();
            let mut t = (0.25 * tol).max(1e-4 * (b.max - b.min).norm());
            let mut flat = p.flatten(t);
            while flat.len() > 2048 && t.is_finite() {
                t *= 4.0;
                flat = p.flatten(t);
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
            let (f1, f2) = (&flat[j1], &flat[j2]);
            for a in 0..f1.len().saturating_sub(1) {
                let start = if j1 == j2 { a + 2 } else { 0 };
                let box_a = boxes[j1][a];
                for b in start..f2.len().saturating_sub(1) {
                    // Neighbouring chords of a closed path share its start point.
                    if j1 == j2 && paths[j1].is_closed() && a == 0 && b == f2.len() - 2 {
                        continue;
                    }
                    let box_b = boxes[j2][b];
                    if box_a[1] < box_b[0]
                        || box_b[1] < box_a[0]
                        || box_a[3] < box_b[2]
                        || box_b[3] < box_a[2]
                    {
                        continue;
                    }
                    let (p, q) = (f1[a].1, f1[a + 1].1);
                    let (r, s) = (f2[b].1, f2[b + 1].1);
                    let o1 = orient2d(&p, &q, &r);
                    let o2 = orient2d(&p, &q, &s);
                    let o3 = orient2d(&r, &s, &p);
                    let o4 = orient2d(&r, &s, &q);
                    if !(opposite_signs(o1, o2) && opposite_signs(o3, o4)) {
                        continue;
                    }
                    let (u, v) = (o3 / (o3 - o4), o1 / (o1 - o2));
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
                        let duplicate = out.iter().any(|c| {
                            (c.point - point).norm() <= 1e-12 * (1.0 + point.coords.norm())
                        });
                        if !duplicate {
                            out.push(PathCross {
                                paths: [j1, j2],
                                g: [g1, g2],
                                point,
                            });
                        }
                    }
                }
            }
        }
    }
    out
}
