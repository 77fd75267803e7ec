//! Longest-edge bisection along the longest-edge propagation path (LEPP, Rivara 1997), the
//! conformal form of the thesis's Algorithm 1: to refine a triangle, walk to the neighbour
//! across its longest edge while that neighbour's longest edge is longer still; the walk
//! ends at a terminal edge (the longest edge of both triangles sharing it, or a boundary),
//! which is bisected in both triangles. Repeat until the triangle itself has been split.
//! Splitting terminal edges only means a neighbour is never cut across a short edge, so no
//! split makes a worse triangle than the ones it replaces (Rivara's angle bound).

use nalgebra::Point2;
use smallvec::SmallVec;

use super::{RefineLimits, RefineOptions, RefinedVertex};
use crate::mesh::{BentFlip, Chart, EdgeId, Mesh, TriangleId, VertexId};

/// Bound on one propagation path: longest edges strictly grow along it, so it cannot
/// revisit a triangle; this only guards against pathological ties.
const MAX_PATH: usize = 256;

pub(super) struct Outcome {
    pub splits: usize,
    pub flips: usize,
    pub limits: RefineLimits,
    pub changed: Vec<TriangleId>,
    pub new_vertices: Vec<RefinedVertex>,
    /// The flips made across a bend, in order, with the area each changed.
    pub bent_flips: Vec<BentFlip>,
}

/// Where on its path a crack edge should be split, or a crack vertex slid, if the caller
/// knows the path (the cut does): the chart the path was drawn in, the path point between
/// two of its points (a crack edge's ends there), and the points a crack vertex may slide
/// to.
#[derive(Copy, Clone)]
pub(crate) struct CrackPoint<'a> {
    pub chart: Chart,
    pub between: &'a dyn Fn(Point2<f64>, Point2<f64>) -> Option<Point2<f64>>,
    /// The path points a crack vertex (the second point) between two crack neighbours
    /// (the first and third) may slide to, the midway point first (see
    /// `crate::incision::Projector::along_between`).
    pub along: &'a dyn Fn(Point2<f64>, Point2<f64>, Point2<f64>) -> SlideTargets,
}

/// The path points a crack vertex may slide to, the point midway between its crack
/// neighbours first.
pub(crate) type SlideTargets = SmallVec<[Point2<f64>; 4]>;

struct Refiner<'a> {
    mesh: &'a mut Mesh,
    options: &'a RefineOptions,
    crack_point: Option<CrackPoint<'a>>,
    /// How far a flip across a bend may move the surface, relative to the edge
    /// ([`Mesh::flip_if_not_delaunay`]).
    bend: f64,
    outcome: Outcome,
    work: Vec<TriangleId>,
    budget: usize,
}

pub(super) fn refine(
    mesh: &mut Mesh,
    seeds: &[TriangleId],
    options: &RefineOptions,
    crack_point: Option<CrackPoint>,
    bend: f64,
) -> Outcome {
    let budget = (options.max_splits_per_triangle.saturating_mul(seeds.len())).max(64);
    let mut r = Refiner {
        mesh,
        options,
        crack_point,
        bend,
        outcome: Outcome {
            splits: 0,
            flips: 0,
            limits: RefineLimits::default(),
            changed: Vec::new(),
            new_vertices: Vec::new(),
            bent_flips: Vec::new(),
        },
        work: seeds.iter().rev().copied().collect(),
        budget,
    };
    if options.delaunay_flips {
        r.flip_seeds(seeds);
    }
    r.run();
    let mut out = r.outcome;
    out.changed.sort_unstable();
    out.changed.dedup();
    out.new_vertices.sort_by_key(|v| v.id);
    out
}

impl Refiner<'_> {
    fn is_bad(&self, t: TriangleId) -> bool {
        t.index() < self.mesh.triangle_count()
            && self.mesh.aspect_ratio_of(t) > self.options.max_aspect_ratio
            && self.mesh.area_ratio_of(t) > self.options.min_area_ratio
    }

    fn run(&mut self) {
        while let Some(t) = self.work.pop() {
            if !self.is_bad(t) {
                continue;
            }
            if self.outcome.splits >= self.budget {
                self.outcome.limits.budget_exhausted = true;
                return;
            }
            match self.refine_one(t) {
                Step::Split | Step::Blocked => {}
                Step::Refused => {
                    self.outcome.limits.edit_refused = true;
                    return;
                }
            }
        }
    }

    /// Bisect terminal edges of `t`'s propagation path until `t`'s own longest edge is
    /// split.
    fn refine_one(&mut self, t: TriangleId) -> Step {
        loop {
            if self.outcome.splits >= self.budget {
                return Step::Blocked;
            }
            let own = self.longest_edge(t);
            let Some((terminal, on_path)) = self.terminal_edge(t) else {
                return Step::Blocked;
            };
            if !self.split(terminal, on_path) {
                return Step::Refused;
            }
            if terminal == own {
                return Step::Split;
            }
        }
    }

    /// The terminal edge of `t`'s propagation path, as its two end vertices, with the
    /// path point to split it at when it is a crack edge split on its path; `None` when
    /// the walk ends on a crack edge that may not be split.
    fn terminal_edge(&self, t: TriangleId) -> Option<([VertexId; 2], Option<Point2<f64>>)> {
        let mut current = t;
        for _ in 0..MAX_PATH {
            let ends = self.longest_edge(current);
            let e = self.mesh.edge_between(ends[0], ends[1])?;
            let edge = self.mesh.edge(e)?;
            if edge.is_crack() {
                if self.options.split_crack_edges {
                    return Some((ends, None));
                }
                // On the path between the ends, if the cut knows the path and the
                // children stay counter-clockwise; otherwise the crack edge stays whole.
                let crack = self.crack_point?;
                let [a, b] = self.mesh.chart_edge_ends(crack.chart, e, ends)?;
                let q = (crack.between)(a, b)?;
                return self
                    .mesh
                    .crack_split_is_valid(e, q, crack.chart)
                    .then_some((ends, Some(q)));
            }
            match self.mesh.neighbour_across(current, e) {
                None => return Some((ends, None)),
                Some(n) if self.longest_edge(n) == ends => return Some((ends, None)),
                Some(n) => current = n,
            }
        }
        None
    }

    /// `t`'s longest rest edge as its sorted end vertices; ties go to the smaller vertex
    /// pair, so two triangles agree on which of their equal edges is longest.
    fn longest_edge(&self, t: TriangleId) -> [VertexId; 2] {
        let v = self.mesh.tri(t).vertices;
        let l = self.mesh.edge_lengths_of(t);
        let key = |i: usize| {
            let (a, b) = (v[i], v[(i + 1) % 3]);
            (l[i], std::cmp::Reverse((a.min(b), a.max(b))))
        };
        let i = (0..3)
            .max_by(|&i, &j| {
                let (ki, kj) = (key(i), key(j));
                ki.0.total_cmp(&kj.0).then(ki.1.cmp(&kj.1))
            })
            .unwrap_or(0);
        let (a, b) = (v[i], v[(i + 1) % 3]);
        [a.min(b), a.max(b)]
    }

    /// Bisect the edge between `ends` in every triangle holding it (and its twin across a
    /// crack), queue the new triangles, flip around the new vertex. False if refused.
    fn split(&mut self, ends: [VertexId; 2], on_path: Option<Point2<f64>>) -> bool {
        let Some(e) = self.mesh.edge_between(ends[0], ends[1]) else {
            return false;
        };
        let vertices_before = self.mesh.vertex_count();
        // Each side's edge, and where the path point lies on that side before the split,
        // for whoever must place each side's new vertex in a deformed sheet (the chord's
        // midpoint would be wrong, and so would the other side of an open crack).
        let chart = self.crack_point.map_or(Chart::Material, |c| c.chart);
        let sides = self.mesh.split_sides(e, on_path.map(|q| (q, chart)));
        let Ok(mid) = self.mesh.insert_vertex_on_edge(e, 0.5) else {
            return false;
        };
        if let Some(q) = on_path {
            // Checked before the split: the copies move from the chord onto the path.
            let copies: Vec<VertexId> = (vertices_before..self.mesh.vertex_count())
                .map(|i| VertexId(i as u32))
                .collect();
            if !self.mesh.move_seam_to(&copies, q, chart) {
                return false;
            }
        }
        self.outcome.splits += 1;
        // The split's k-th new vertex lies on its k-th side.
        for (k, id) in (vertices_before..self.mesh.vertex_count()).enumerate() {
            let id = VertexId(id as u32);
            let side = sides.get(k);
            self.outcome.new_vertices.push(RefinedVertex {
                id,
                ends: side.map_or(ends, |s| s.ends),
                copy_of: (id != mid).then_some(mid),
                on_path_at: side.and_then(|s| s.on_path_at),
            });
        }
        let copies: Vec<VertexId> = (vertices_before..self.mesh.vertex_count())
            .map(|i| VertexId(i as u32))
            .collect();
        for &m in &copies {
            if self.options.delaunay_flips {
                self.flip_around(m);
            }
            let around = self.mesh.triangles_around(m).to_vec();
            self.outcome.changed.extend(&around);
            self.work.extend(around);
        }
        true
    }

    /// Lawson flips of the edges opposite `m` until all are locally Delaunay (or a
    /// generous bound is hit: each flip strictly improves the triangulation, so the bound
    /// is never the reason it stops in practice).
    fn flip_around(&mut self, m: VertexId) {
        let mut pending: Vec<EdgeId> = self.opposite_edges(m);
        let mut flips = 0;
        while let Some(e) = pending.pop() {
            if flips > 64 {
                break;
            }
            if let Some(pair) =
                self.mesh
                    .flip_if_not_delaunay(e, self.bend, &mut self.outcome.bent_flips)
            {
                flips += 1;
                self.outcome.changed.extend(pair);
                // The two new triangles both hold m; their edges opposite m are new
                // candidates.
                pending = self.opposite_edges(m);
            }
        }
        self.outcome.flips += flips;
    }

    /// Lawson flips over the handed-in triangles before any split: the cut triangulates
    /// each crossed triangle on its own, so an edge of the original mesh between two of
    /// them, or between one and its neighbour, may be far from Delaunay (a path's end a
    /// hair from an edge leaves a cap of almost 180 degrees that a flip across that edge
    /// removes and no bisection can). Inside one crossed triangle its constrained
    /// Delaunay triangulation already holds, so the flips start from the edges between
    /// two original elements. Only edges of a handed-in triangle are flipped, so the
    /// flips stay within one ring of the cut even on a mesh that is not Delaunay.
    /// Flipped triangles join the work list: a neighbour's slot may now hold a bad one.
    fn flip_seeds(&mut self, seeds: &[TriangleId]) {
        let flipped = self.mesh.lawson_flips(
            seeds,
            crate::mesh::FlipScope::BetweenElements,
            self.bend,
            &mut self.outcome.bent_flips,
        );
        for pair in &flipped {
            self.outcome.changed.extend(pair);
            self.work.extend(pair);
        }
        self.outcome.flips += flipped.len();
    }

    fn opposite_edges(&self, m: VertexId) -> Vec<EdgeId> {
        self.mesh
            .triangles_around(m)
            .iter()
            .filter_map(|&t| {
                let row = self.mesh.tri(t);
                (0..3)
                    .find(|&i| row.vertices[i] != m && row.vertices[(i + 1) % 3] != m)
                    .map(|i| row.edges[i])
            })
            .collect()
    }
}

/// Sort the ill-shaped triangles left among `seeds` and `changed` by why they are left:
/// below the area floor, or (refinement having run to its end) blocked by a crack.
pub(super) fn count_leftovers(
    mesh: &Mesh,
    options: &RefineOptions,
    seeds: &[TriangleId],
    changed: &[TriangleId],
    limits: &mut RefineLimits,
) {
    let mut region: Vec<TriangleId> = changed.iter().chain(seeds).copied().collect();
    region.sort_unstable();
    region.dedup();
    for t in region {
        if t.index() >= mesh.triangle_count() || mesh.aspect_ratio_of(t) <= options.max_aspect_ratio
        {
            continue;
        }
        if mesh.area_ratio_of(t) <= options.min_area_ratio {
            limits.below_area_floor += 1;
        } else {
            limits.blocked_by_crack += 1;
        }
    }
}

enum Step {
    Split,
    Blocked,
    Refused,
}
