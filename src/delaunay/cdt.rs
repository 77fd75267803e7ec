//! The triangulation of one triangle's point set with constraint segments.

use nalgebra::Point2;
use smallvec::SmallVec;

use crate::geometry::{incircle, opposite_signs, orient2d};
use crate::{Error, Result};

/// A point within this fraction of a constraint's length from it (its turn against the
/// constraint's ends, over the length squared) lies on the constraint, which is split
/// there.
const ON_CONSTRAINT: f64 = 1e-10;

/// The points of one crossed triangle, in a 2D frame where the triangle is
/// counter-clockwise.
#[derive(Clone, Debug, Default)]
pub struct TriangleInput {
    /// All points; the first three are the triangle's corners, counter-clockwise.
    pub points: Vec<Point2<f64>>,
    /// For each side k (corner k to corner k+1), the indices of the points strictly inside
    /// it, ordered from corner k. They are treated as lying exactly on the side, whatever
    /// their rounding.
    pub sides: [Vec<usize>; 3],
    /// Segments that must be edges of the result (the incision), as point index pairs.
    /// A point lying exactly on a segment splits it.
    pub constraints: Vec<(usize, usize)>,
}

/// A small triangulation: triangles as counter-clockwise index triples.
struct Tri {
    tris: Vec<[usize; 3]>,
    /// Edges that may not be flipped: boundary sub-edges and constraints.
    fixed: Small<(usize, usize)>,
}

/// A list on the stack while it is as short as a crossed triangle's usually are: a cut
/// triangulates every crossed triangle, and its scratch lists were 946 of the cut's
/// 7,438 allocations (the punch of the 50 x 50 sheet).
type Small<T> = SmallVec<[T; 24]>;

fn key(a: usize, b: usize) -> (usize, usize) {
    (a.min(b), a.max(b))
}

impl Tri {
    /// The triangle holding directed edge a→b, and its third vertex.
    fn with_edge(&self, a: usize, b: usize) -> Option<(usize, usize)> {
        self.tris.iter().enumerate().find_map(|(i, t)| {
            (0..3)
                .find(|&k| t[k] == a && t[(k + 1) % 3] == b)
                .map(|k| (i, t[(k + 2) % 3]))
        })
    }

    fn has_edge(&self, a: usize, b: usize) -> bool {
        self.with_edge(a, b).is_some() || self.with_edge(b, a).is_some()
    }

    fn is_fixed(&self, a: usize, b: usize) -> bool {
        self.fixed.contains(&key(a, b))
    }

    /// Flip the edge a-b shared by (a, b, c) and (b, a, d) into c-d, if the quadrilateral
    /// is strictly convex. Returns whether it flipped.
    fn flip(&mut self, p: &[Point2<f64>], a: usize, b: usize) -> bool {
        let (Some((t1, c)), Some((t2, d))) = (self.with_edge(a, b), self.with_edge(b, a)) else {
            return false;
        };
        if !(orient2d(&p[c], &p[d], &p[b]) > 0.0 && orient2d(&p[d], &p[c], &p[a]) > 0.0) {
            return false;
        }
        self.tris[t1] = [c, a, d];
        self.tris[t2] = [d, b, c];
        true
    }

    /// Bowyer–Watson insertion of point `m`, starting from triangle `start`. When `on_side`
    /// names the boundary sub-edge holding `m`, that edge is split instead of joined.
    fn insert(
        &mut self,
        p: &[Point2<f64>],
        m: usize,
        start: usize,
        on_side: Option<(usize, usize)>,
    ) -> Result<()> {
        // The cavity: triangles whose circumcircle holds m, connected to `start` across
        // edges that are not fixed. It and its boundary are on the stack (a crossed
        // triangle's cavities are a few triangles); kept in the triangulation and taken
        // out for each insertion, their inline buffers were copied four times a point.
        let mut cavity: Small<usize> = Small::new();
        cavity.push(start);
        let mut k = 0;
        while k < cavity.len() {
            let t = self.tris[cavity[k]];
            k += 1;
            for e in 0..3 {
                let (a, b) = (t[e], t[(e + 1) % 3]);
                if self.is_fixed(a, b) {
                    continue;
                }
                if let Some((n, _)) = self.with_edge(b, a)
                    && !cavity.contains(&n)
                {
                    let u = self.tris[n];
                    if incircle(&p[u[0]], &p[u[1]], &p[u[2]], &p[m]) > 0.0 {
                        cavity.push(n);
                    }
                }
            }
        }
        // Its boundary: directed edges of cavity triangles whose twin is not in the cavity.
        let mut boundary: Small<(usize, usize)> = Small::new();
        for &c in &cavity {
            let t = self.tris[c];
            for e in 0..3 {
                let (a, b) = (t[e], t[(e + 1) % 3]);
                let inside = self
                    .with_edge(b, a)
                    .is_some_and(|(n, _)| cavity.contains(&n));
                if !inside && on_side != Some((a, b)) {
                    boundary.push((a, b));
                }
            }
        }
        for &(a, b) in &boundary {
            if !(orient2d(&p[a], &p[b], &p[m]) > 0.0) {
                return Err(Error::edit(
                    "conditional Delaunay",
                    "a point lies on or beyond a cavity edge (points too close to resolve)",
                ));
            }
        }
        cavity.sort_unstable_by(|x, y| y.cmp(x));
        for &c in &cavity {
            self.tris.swap_remove(c);
        }
        for &(a, b) in &boundary {
            self.tris.push([a, b, m]);
        }
        if let Some((a, b)) = on_side {
            let pos = self.fixed.iter().position(|&f| f == key(a, b));
            if let Some(pos) = pos {
                self.fixed.swap_remove(pos);
            }
            self.fixed.push(key(a, m));
            self.fixed.push(key(m, b));
        }
        Ok(())
    }

    /// The triangle holding point m (all orientations ≥ 0), preferring one where m is
    /// strictly inside.
    fn locate(&self, p: &[Point2<f64>], m: usize) -> Option<usize> {
        let mut fallback = None;
        for (i, t) in self.tris.iter().enumerate() {
            let o = [0, 1, 2].map(|e| orient2d(&p[t[e]], &p[t[(e + 1) % 3]], &p[m]));
            if o.iter().all(|&x| x > 0.0) {
                return Some(i);
            }
            if o.iter().all(|&x| x >= 0.0) && fallback.is_none() {
                fallback = Some(i);
            }
        }
        fallback
    }
}

/// Whether segments p-q and a-b cross at a point interior to both.
fn crosses(p: &[Point2<f64>], s: (usize, usize), a: usize, b: usize) -> bool {
    let (u, v) = s;
    if a == u || a == v || b == u || b == v {
        return false;
    }
    let o1 = orient2d(&p[u], &p[v], &p[a]);
    let o2 = orient2d(&p[u], &p[v], &p[b]);
    let o3 = orient2d(&p[a], &p[b], &p[u]);
    let o4 = orient2d(&p[a], &p[b], &p[v]);
    opposite_signs(o1, o2) && opposite_signs(o3, o4)
}

/// The result of [`triangulate`].
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Triangulation {
    /// Counter-clockwise index triples covering the triangle exactly.
    pub triangles: Vec<[usize; 3]>,
    /// The constraint edges as they ended up (a constraint through a point is two edges).
    pub constraint_edges: Vec<(usize, usize)>,
}

/// The constrained Delaunay triangulation of one triangle's points: counter-clockwise
/// index triples covering the triangle exactly, every constraint an edge, every other
/// interior edge locally Delaunay.
pub fn triangulate(input: &TriangleInput) -> Result<Triangulation> {
    let mut out = Triangulation::default();
    triangulate_into(input, &mut out)?;
    Ok(out)
}

/// As [`triangulate`], into `out`, whose tables are cleared and refilled: a cutter
/// triangulates every crossed triangle, and two fresh tables each were a fifth of a
/// punch's allocations. On an error `out` is left empty.
pub fn triangulate_into(input: &TriangleInput, out: &mut Triangulation) -> Result<()> {
    let mut tris = std::mem::take(&mut out.triangles);
    let mut done = std::mem::take(&mut out.constraint_edges);
    tris.clear();
    done.clear();
    let p = &input.points;
    if p.len() < 3 || !(orient2d(&p[0], &p[1], &p[2]) > 0.0) {
        return Err(Error::edit(
            "conditional Delaunay",
            "the corners are not counter-clockwise",
        ));
    }
    let mut on_a_side: Small<bool> = smallvec::smallvec![false; p.len()];
    for side in &input.sides {
        for &i in side {
            if i < 3 || i >= p.len() {
                return Err(Error::edit(
                    "conditional Delaunay",
                    format!("side point {i} is not a new point"),
                ));
            }
            on_a_side[i] = true;
        }
    }
    // Each point adds two triangles; each side point and constraint a fixed edge or two.
    tris.reserve(2 * p.len());
    tris.push([0, 1, 2]);
    // Built in place: a list this size moved into the struct, and filled by `extend`,
    // cost more than the pushes.
    let mut t = Tri {
        tris,
        fixed: Small::new(),
    };
    for edge in [key(0, 1), key(1, 2), key(0, 2)] {
        t.fixed.push(edge);
    }
    // Side points first, in order along each side: each splits the boundary sub-edge from
    // the previous point to the side's far corner (combinatorially, no predicate).
    for (k, side) in input.sides.iter().enumerate() {
        let (mut from, to) = (k, (k + 1) % 3);
        for &m in side {
            let (start, _) = t
                .with_edge(from, to)
                .ok_or_else(|| Error::edit("conditional Delaunay", "lost a boundary edge"))?;
            t.insert(p, m, start, Some((from, to)))?;
            from = m;
        }
    }
    // Interior points.
    for m in 3..p.len() {
        if on_a_side[m] {
            continue;
        }
        let start = t.locate(p, m).ok_or_else(|| {
            Error::edit(
                "conditional Delaunay",
                format!("point {m} lies outside the triangle"),
            )
        })?;
        t.insert(p, m, start, None)?;
    }
    // Constraints: split at points lying on them, then flip crossing edges away. "On" is
    // within 1e-10 of the segment's length: points are mapped into this frame with
    // rounding, so a vertex the path passes through exactly may miss the line by an ulp.
    let mut pending: Small<(usize, usize)> = input
        .constraints
        .iter()
        .filter(|(a, b)| a != b)
        .copied()
        .collect();
    // Split every constraint at all the points on it at once, in order along it. Split
    // pieces are not split again: "on" is a tolerance, not transitive, and re-splitting
    // let two points each lie on the other's piece, forever (found by the fuzzer).
    let mut pieces: Small<(usize, usize)> = Small::new();
    for (u, v) in pending.drain(..) {
        let d = p[v] - p[u];
        let len2 = d.norm_squared();
        let mut on: Small<(f64, usize)> = (0..p.len())
            .filter(|&m| m != u && m != v)
            .filter_map(|m| {
                let r = (p[m] - p[u]).dot(&d);
                let off = orient2d(&p[u], &p[v], &p[m]).abs();
                (r > 0.0 && r < len2 && off <= ON_CONSTRAINT * len2).then_some((r, m))
            })
            .collect();
        on.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut from = u;
        for (_, m) in on {
            pieces.push((from, m));
            from = m;
        }
        pieces.push((from, v));
    }
    let mut pending = pieces;
    while let Some((u, v)) = pending.pop() {
        // Each flip removes one crossing edge when the geometry resolves; a triangle of n
        // points has at most 3n edges, so more flips than a small multiple of n² mean
        // the flips are cycling on near-degenerate points (the fuzzer found such a case
        // that took seconds per triangle with a fixed bound of 10,000).
        let bound = 4 * p.len() * p.len() + 16;
        let mut guard = 0;
        while !t.has_edge(u, v) {
            guard += 1;
            if guard > bound {
                return Err(Error::edit(
                    "conditional Delaunay",
                    "could not recover a cut segment",
                ));
            }
            let crossing: Small<(usize, usize)> = t
                .tris
                .iter()
                .flat_map(|tr| (0..3).map(move |e| (tr[e], tr[(e + 1) % 3])))
                .filter(|&(a, b)| a < b && crosses(p, (u, v), a, b))
                .collect();
            if crossing.is_empty() {
                return Err(Error::edit(
                    "conditional Delaunay",
                    "a cut segment crosses nothing but is missing",
                ));
            }
            if crossing.iter().any(|&(a, b)| t.is_fixed(a, b)) {
                return Err(Error::edit(
                    "conditional Delaunay",
                    "two cut segments cross without a shared point",
                ));
            }
            let flipped = crossing.iter().any(|&(a, b)| t.flip(p, a, b));
            if !flipped {
                return Err(Error::edit(
                    "conditional Delaunay",
                    "no flip recovers a cut segment",
                ));
            }
        }
        t.fixed.push(key(u, v));
        done.push(key(u, v));
    }
    // Lawson flips: make every unconstrained interior edge locally Delaunay.
    let mut guard = 0;
    loop {
        let mut changed = false;
        let edges: Small<(usize, usize)> = t
            .tris
            .iter()
            .flat_map(|tr| (0..3).map(move |e| (tr[e], tr[(e + 1) % 3])))
            .filter(|&(a, b)| a < b)
            .collect();
        for (a, b) in edges {
            if t.is_fixed(a, b) {
                continue;
            }
            let (Some((_, c)), Some((_, d))) = (t.with_edge(a, b), t.with_edge(b, a)) else {
                continue;
            };
            if incircle(&p[a], &p[b], &p[c], &p[d]) > 0.0 && t.flip(p, a, b) {
                changed = true;
            }
        }
        guard += 1;
        if !changed {
            break;
        }
        if guard > 1_000 {
            return Err(Error::edit(
                "conditional Delaunay",
                "edge flips did not settle",
            ));
        }
    }
    out.triangles = t.tris;
    out.constraint_edges = done;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_on_each_other_s_pieces_do_not_split_forever() {
        // Found by the cut_path fuzz target: corner 0 lies on the constraint 4-3 and point
        // 3 on the piece 4-0, each within the on-segment tolerance.
        let p = |x: f64, y: f64| Point2::new(x, y);
        let input = TriangleInput {
            points: vec![
                p(0.0, 0.0),
                p(0.12856486930664504, 0.0),
                p(0.06428243465332253, 0.06428243465332252),
                p(5.628650623343102e-13, 0.0),
                p(0.06428243465360661, 0.06428243465303844),
            ],
            sides: [vec![3], vec![4], vec![]],
            constraints: vec![(4, 3)],
        };
        let _ = triangulate(&input);
    }

    fn pt(x: f64, y: f64) -> Point2<f64> {
        Point2::new(x, y)
    }

    fn area(p: &[Point2<f64>], t: &[usize; 3]) -> f64 {
        orient2d(&p[t[0]], &p[t[1]], &p[t[2]]) / 2.0
    }

    /// The unit triangle with a cut from a point on side 0 to a point on side 2.
    fn cut_across_a_corner() -> TriangleInput {
        TriangleInput {
            points: vec![
                pt(0.0, 0.0),
                pt(1.0, 0.0),
                pt(0.0, 1.0),
                pt(0.3, 0.0),
                pt(0.0, 0.6),
            ],
            sides: [vec![3], vec![], vec![4]],
            constraints: vec![(3, 4)],
        }
    }

    #[test]
    fn a_cut_across_a_triangle_becomes_an_edge() {
        let input = cut_across_a_corner();
        let tris = triangulate(&input).unwrap().triangles;
        assert_eq!(tris.len(), 3);
        let total: f64 = tris.iter().map(|t| area(&input.points, t)).sum();
        assert!((total - 0.5).abs() < 1e-15);
        assert!(tris.iter().all(|t| area(&input.points, t) > 0.0));
        let has = |a, b| {
            tris.iter().any(|t| {
                (0..3).any(|k| (t[k], t[(k + 1) % 3]) == (a, b) || (t[k], t[(k + 1) % 3]) == (b, a))
            })
        };
        assert!(has(3, 4));
    }

    #[test]
    fn triangulating_into_used_tables_gives_what_a_fresh_triangulation_gives() {
        let cut = cut_across_a_corner();
        let mut inner = cut.clone();
        inner.points.push(pt(0.2, 0.2));
        inner.constraints.push((3, 5));
        // A point outside the triangle: an error, which leaves the tables empty.
        let mut outside = cut.clone();
        outside.points.push(pt(2.0, 2.0));
        assert!(triangulate(&outside).is_err());
        let mut out = Triangulation {
            triangles: vec![[7, 8, 9]; 5],
            constraint_edges: vec![(7, 8); 3],
        };
        for input in [&inner, &cut, &inner, &outside, &cut] {
            match triangulate(input) {
                Ok(fresh) => {
                    triangulate_into(input, &mut out).unwrap();
                    assert_eq!(out, fresh);
                }
                Err(_) => {
                    assert!(triangulate_into(input, &mut out).is_err());
                    assert_eq!(out, Triangulation::default());
                }
            }
        }
    }

    #[test]
    fn an_interior_loop_is_kept() {
        // A small square loop strictly inside: four interior points, four constraints.
        let mut points = vec![pt(0.0, 0.0), pt(1.0, 0.0), pt(0.0, 1.0)];
        points.extend([pt(0.2, 0.2), pt(0.3, 0.2), pt(0.3, 0.3), pt(0.2, 0.3)]);
        let input = TriangleInput {
            points,
            sides: Default::default(),
            constraints: vec![(3, 4), (4, 5), (5, 6), (6, 3)],
        };
        let tris = triangulate(&input).unwrap().triangles;
        let total: f64 = tris.iter().map(|t| area(&input.points, t)).sum();
        assert!((total - 0.5).abs() < 1e-15);
        // The loop's inside is tiled by triangles made of loop points only.
        let inner: f64 = tris
            .iter()
            .filter(|t| t.iter().all(|&i| i >= 3))
            .map(|t| area(&input.points, t))
            .sum();
        assert!((inner - 0.01).abs() < 1e-15, "{inner}");
    }
}
