//! Plan: from the events along each path to, for every crossed triangle, its new points
//! and incision segments (the Dynamic Edge Map's chains, 3.6.4, fall out of the events'
//! order along the path).

use rustc_hash::FxHashMap;

use nalgebra::Point2;
use smallvec::SmallVec;

use super::CurvatureRule;
use super::bounds::{ChordBound, chord_deviation, hull_deviation, max_curvature_param, subdivide};
use super::places::{
    Events, NEAR_EDGE_POINT, ON_EDGE, Place, ROUNDING, SAME_PARAMETER, boundary_place, xy,
};
use crate::curve::CutPath;
use crate::geometry::barycentric;
use crate::mesh::{EdgeId, Mesh, TriangleId, VertexId};
use crate::{Error, Result};

/// A path point on a triangle's boundary closer than this fraction of its longest edge
/// to the crossing it sits next to is that crossing, to rounding (a corner a hair before
/// the edge its next segment crosses).
const NEAR_CROSSING_POINT: f64 = 1e-8;

/// A joint of two segments whose tangents' cross product is within this fraction of
/// their lengths' product is tangent-continuous: a point, not a corner.
const SMOOTH_JOINT_SINE: f64 = 1e-9;

/// A point of the incision.
#[derive(Copy, Clone, Debug)]
pub(super) struct PlanPoint {
    pub place: Place,
    pub point: Point2<f64>,
}

/// What one crossed triangle receives: a few points and segments, on the stack (two
/// lists a triangle, and one a crossed edge below, were a fifth of a punch's
/// allocations).
#[derive(Clone, Debug, Default)]
pub(super) struct Work {
    /// Plan points strictly inside it.
    pub interior: SmallVec<[usize; 4]>,
    /// Incision segments between plan points.
    pub constraints: SmallVec<[(usize, usize); 4]>,
}

/// A straight piece of the crack and the stretch of path it stands for.
#[derive(Copy, Clone, Debug)]
pub(super) struct Chord {
    pub from: usize,
    pub to: usize,
    pub path: usize,
    pub g0: f64,
    pub g1: f64,
    /// The plan's own bound on the stretch's distance from the chord between its path
    /// points at `g0` and `g1` ([`hull_deviation`]), with those two points, where the
    /// plan found it for exactly this stretch: the report widens it by how far the
    /// chord's ends lie from them instead of computing it again.
    pub bound: Option<ChordBound>,
}

impl Chord {
    /// The chord between two consecutive (plan point, path parameter) links of a chain.
    fn between(from: (usize, f64), to: (usize, f64), path: usize) -> Chord {
        Chord {
            from: from.0,
            to: to.0,
            path,
            g0: from.1,
            g1: to.1,
            bound: None,
        }
    }
}

/// The whole plan of a cut.
#[derive(Clone, Debug, Default)]
pub(super) struct Plan {
    pub points: Vec<PlanPoint>,
    pub edge_points: FxHashMap<EdgeId, SmallVec<[usize; 2]>>,
    /// Sorted by triangle once planned (a tree map moved its 128-byte values about as
    /// it grew; this table cut the punch's instructions by 1%, callgrind).
    pub work: Vec<(TriangleId, Work)>,
    /// Incisions running along an existing edge between two plan points on it.
    pub along: Vec<(EdgeId, usize, usize)>,
    pub chords: Vec<Chord>,
    /// Index into `chords` by (from, to).
    pub chord_of: FxHashMap<(usize, usize), usize>,
    /// How far the path's tip stubs that were dropped before planning reach from the
    /// crack's ends (0: none): the crack's distance from the path there.
    pub stub_reach: f64,
    /// Stretches of path whose chain collapsed to one plan point (`from == to`: a
    /// polyline's spike beyond where the path crosses itself, its corners dropped within
    /// the chordal tolerance). They make no crack edge, but the crack's distance from
    /// the path there is the stretch's from that point.
    pub collapsed: Vec<Chord>,
}

/// How a piece of path between two event groups is cut.
struct Choice {
    a: usize,
    b: usize,
    triangle: TriangleId,
    along: Option<EdgeId>,
}

struct Planner<'a> {
    mesh: &'a Mesh,
    plan: Plan,
    vertex_points: FxHashMap<VertexId, usize>,
    edge_keys: FxHashMap<(EdgeId, u64), usize>,
    /// Plan point of each path crossing, once placed.
    cross_points: FxHashMap<usize, usize>,
    /// Plan points on an edge made from a path's inside rather than from an event (a
    /// polyline corner on the edge, a point where paths cross on it): a later crossing
    /// of that edge within the merge reach is the same point.
    touch_points: Vec<usize>,
    /// The chordal tolerance, which bounds the merge reach.
    tol: f64,
    /// Where each triangle's entry is in `plan.work` while planning.
    work_slot: FxHashMap<TriangleId, usize>,
}

impl Planner<'_> {
    fn point(&mut self, place: Place, point: Point2<f64>) -> usize {
        let existing = match place {
            Place::Vertex(v) => self.vertex_points.get(&v).copied(),
            Place::Edge { edge, s } => self
                .edge_keys
                .get(&(edge, s.to_bits()))
                .copied()
                // Rare (a polyline corner on an edge): no search when there is none.
                .or_else(|| {
                    (!self.touch_points.is_empty())
                        .then(|| self.edge_point_near(place, self.tol, true))
                        .flatten()
                }),
            Place::Inside { .. } => None,
        };
        if let Some(i) = existing {
            return i;
        }
        let i = self.plan.points.len();
        self.plan.points.push(PlanPoint { place, point });
        match place {
            Place::Vertex(v) => {
                self.vertex_points.insert(v, i);
            }
            Place::Edge { edge, s } => {
                self.edge_keys.insert((edge, s.to_bits()), i);
                self.plan.edge_points.entry(edge).or_default().push(i);
            }
            Place::Inside { triangle, .. } => {
                let slot = self.work_slot(triangle);
                self.plan.work[slot].1.interior.push(i);
            }
        }
        i
    }

    /// A plan point already on the edge of `place` within [`merge_reach`] of it (with
    /// `touches_only`, one where a path only touches the edge).
    ///
    /// [`merge_reach`]: super::places::merge_reach
    fn edge_point_near(&self, place: Place, tol: f64, touches_only: bool) -> Option<usize> {
        let Place::Edge { edge, s } = place else {
            return None;
        };
        let [a, b] = self.mesh.edge_row(edge).vertices;
        let len = (xy(self.mesh, b) - xy(self.mesh, a)).norm();
        let reach = super::places::merge_reach(len, tol);
        self.plan.edge_points.get(&edge)?.iter().copied().find(|&i| {
            (!touches_only || self.touch_points.contains(&i))
                && matches!(self.plan.points[i].place, Place::Edge { s: other, .. } if (other - s).abs() * len <= reach)
        })
    }

    /// Where the work of triangle `t` is in `plan.work`, made empty on first use.
    fn work_slot(&mut self, t: TriangleId) -> usize {
        let work = &mut self.plan.work;
        *self.work_slot.entry(t).or_insert_with(|| {
            work.push((t, Work::default()));
            work.len() - 1
        })
    }

    fn candidates(&self, place: Place) -> SmallVec<[TriangleId; 8]> {
        match place {
            Place::Vertex(v) => SmallVec::from_slice(self.mesh.triangles_around(v)),
            Place::Edge { edge, .. } => {
                let (a, b) = self.mesh.edge_row(edge).triangles();
                // Pushed, not collected: SmallVec's `extend` is a call with its own
                // bookkeeping, and this runs for every link of a chain.
                let mut both = SmallVec::new();
                both.push(a);
                if let Some(b) = b {
                    both.push(b);
                }
                both
            }
            Place::Inside { triangle, .. } => smallvec::smallvec![triangle],
        }
    }

    /// The members of two consecutive event groups that a piece of path joins, and the
    /// triangle it runs through (or the edge it runs along); `None` when the piece runs
    /// outside the sheet.
    fn choose(
        &self,
        group_a: &[usize],
        group_b: &[usize],
        evs: &[super::places::Event],
        mid: Point2<f64>,
    ) -> Option<Choice> {
        let mut best: Option<(Choice, f64)> = None;
        let mut beside_edge: Option<Choice> = None;
        for &a in group_a {
            for &b in group_b {
                let (pa, pb) = (evs[a].place, evs[b].place);
                if let Some(e) = self.shared_edge(pa, pb) {
                    let [u, v] = self.mesh.edge_row(e).vertices.map(|v| xy(self.mesh, v));
                    let d = v - u;
                    let off = (d.x * (mid.y - u.y) - d.y * (mid.x - u.x)).abs() / d.norm();
                    let along = (mid - u).dot(&d) / d.norm_squared();
                    if off <= ON_EDGE * d.norm() && (0.0..=1.0).contains(&along) {
                        return Some(Choice {
                            a,
                            b,
                            triangle: TriangleId(0),
                            along: Some(e),
                        });
                    }
                    let inner = self.mesh.edge_row(e).triangles().1.is_some();
                    if inner
                        && off <= super::places::beside_passage_reach(d.norm(), self.tol)
                        && (0.0..=1.0).contains(&along)
                    {
                        beside_edge = Some(Choice {
                            a,
                            b,
                            triangle: TriangleId(0),
                            along: Some(e),
                        });
                    }
                }
                let cb = self.candidates(pb);
                for t in self.candidates(pa).into_iter().filter(|t| cb.contains(t)) {
                    let c = self.mesh.tri(t).vertices.map(|v| xy(self.mesh, v));
                    let m = barycentric(&c, &mid);
                    let score = m[0].min(m[1]).min(m[2]);
                    if best.as_ref().is_none_or(|(_, s)| score > *s) {
                        best = Some((
                            Choice {
                                a,
                                b,
                                triangle: t,
                                along: None,
                            },
                            score,
                        ));
                    }
                }
            }
        }
        // Below zero the piece's middle lies outside every shared triangle: outside the
        // sheet, or across a hole; or in a third triangle round a vertex the piece ends
        // at beside the path, the piece running from that vertex a hair beside an inner
        // edge of it to where it crosses the edge (a progressive stretch back to a crack
        // vertex an earlier stretch's refinement left 6.6e-5 off the path, the edge
        // crossed 3.6e-4 from it: the piece was dropped and the loop stayed shut,
        // proptest). Within the reach of such a passage the piece runs along that edge.
        best.filter(|(_, score)| *score >= -ON_EDGE)
            .map(|(c, _)| c)
            .or(beside_edge)
    }

    /// Cut the piece of path `j` between two plan points (with their parameters) along
    /// edge `e`, which both lie on. A slit from tip to tip along one edge (a short path
    /// whose ends are at, or were snapped onto, two points of an edge inside the sheet,
    /// `slit`) needs a vertex between its tips to open, as inside one triangle: the
    /// middle of the stretch, on the path to rounding (the path runs along the edge). It
    /// splits the edge's two triangles.
    fn cut_along(&mut self, e: EdgeId, a: (usize, f64), b: (usize, f64), j: usize, slit: bool) {
        let mut chain: SmallVec<[(usize, f64); 3]> = smallvec::smallvec![a, b];
        let [v0, v1] = self.mesh.edge_row(e).vertices;
        let s_of = |i: usize| match self.plan.points[i].place {
            Place::Vertex(v) if v == v0 => 0.0,
            Place::Edge { s, .. } => s,
            _ => 1.0,
        };
        if a.0 != b.0 && slit {
            let s = 0.5 * (s_of(a.0) + s_of(b.0));
            let (u, v) = (xy(self.mesh, v0), xy(self.mesh, v1));
            let middle = self.point(Place::Edge { edge: e, s }, u + (v - u) * s);
            chain.insert(1, (middle, 0.5 * (a.1 + b.1)));
        }
        for w in chain.windows(2) {
            self.plan.along.push((e, w[0].0, w[1].0));
            self.plan.chords.push(Chord::between(w[0], w[1], j));
        }
    }

    /// The mesh edge both places lie on, if any.
    fn shared_edge(&self, a: Place, b: Place) -> Option<EdgeId> {
        let on = |p: Place, e: EdgeId| match p {
            Place::Vertex(v) => self.mesh.edge_row(e).vertices.contains(&v),
            Place::Edge { edge, .. } => edge == e,
            Place::Inside { .. } => false,
        };
        let option = match (a, b) {
            (Place::Edge { edge, .. }, _) | (_, Place::Edge { edge, .. }) => Some(edge),
            (Place::Vertex(u), Place::Vertex(v)) => self.mesh.edge_between(u, v),
            _ => None,
        };
        option.filter(|&e| on(a, e) && on(b, e))
    }
}

pub(super) fn plan(
    mesh: &Mesh,
    paths: &[CutPath],
    events: &Events,
    crosses: &[super::intersect::PathCross],
    tol: f64,
    curvature_rule: CurvatureRule,
) -> Result<Plan> {
    // Sized from the events up front: every event makes a point, most on an edge, and
    // a chord or two; growing these tables rehashed and copied them several times a cut.
    let n: usize = events.iter().map(Vec::len).sum();
    let mut p = Planner {
        mesh,
        plan: Plan {
            points: Vec::with_capacity(2 * n),
            edge_points: FxHashMap::with_capacity_and_hasher(n, Default::default()),
            chords: Vec::with_capacity(2 * n),
            work: Vec::with_capacity(n),
            ..Plan::default()
        },
        vertex_points: FxHashMap::with_capacity_and_hasher(n, Default::default()),
        edge_keys: FxHashMap::with_capacity_and_hasher(n, Default::default()),
        cross_points: FxHashMap::default(),
        touch_points: Vec::new(),
        tol,
        work_slot: FxHashMap::with_capacity_and_hasher(n, Default::default()),
    };
    for (j, path) in paths.iter().enumerate() {
        // Where other paths (or this one) cross this path: points every piece must pass.
        let n_seg = path.segments().len() as f64;
        let mut marks: Vec<(f64, usize)> = Vec::new();
        for (k, c) in crosses.iter().enumerate() {
            for side in 0..2 {
                if c.paths[side] == j {
                    marks.push((c.g[side], k));
                    if path.is_closed() {
                        marks.push((c.g[side] + n_seg, k));
                    }
                }
            }
        }
        let evs = &events[j];
        if evs.is_empty() {
            continue;
        }
        let n = path.segments().len() as f64;
        let ids: Vec<usize> = evs.iter().map(|e| p.point(e.place, e.point)).collect();
        // Events at one point of the path (the two sides of an earlier crack, or copies
        // of a split vertex) form a group; a piece of path joins the members of two
        // consecutive groups that share a triangle.
        let mut groups: Vec<SmallVec<[usize; 2]>> = Vec::new();
        for (k, ev) in evs.iter().enumerate() {
            let same = groups.last().is_some_and(|g| {
                let first = &evs[g[0]];
                (ev.g - first.g).abs() <= SAME_PARAMETER
                    && (ev.point - first.point).norm()
                        <= ROUNDING * (1.0 + first.point.coords.norm())
            });
            if same {
                groups.last_mut().expect("checked").push(k);
            } else {
                groups.push(smallvec::smallvec![k]);
            }
        }
        let count = if path.is_closed() {
            groups.len()
        } else {
            groups.len() - 1
        };
        // Whether the crack of this path is the one piece between its first and last
        // events, and a plan point is a tip of it there (not on the outline or an
        // earlier crack, which split and open it): such a crack of one edge needs a
        // vertex between its tips to open, since tips are never duplicated.
        let whole_crack = !path.is_closed() && groups.len() == 2;
        let tip = |p: &Planner, i: usize| match p.plan.points[i].place {
            Place::Vertex(v) => !mesh.is_on_boundary(v),
            Place::Edge { edge, .. } => mesh.edge_row(edge).triangles().1.is_some(),
            Place::Inside { .. } => true,
        };
        for k in 0..count {
            let (group_a, group_b) = (&groups[k], &groups[(k + 1) % groups.len()]);
            let (ga, mut gb) = (evs[group_a[0]].g, evs[group_b[0]].g);
            if gb <= ga {
                gb += n; // the closing piece of a closed path wraps past its start
            }
            let mid = path.point_at(0.5 * (ga + gb));
            let Some(choice) = p.choose(group_a, group_b, evs, mid) else {
                continue;
            };
            let (ia, ib) = (ids[choice.a], ids[choice.b]);
            let t = match choice.along {
                Some(e) => {
                    p.cut_along(
                        e,
                        (ia, ga),
                        (ib, gb),
                        j,
                        whole_crack && tip(&p, ia) && tip(&p, ib),
                    );
                    continue;
                }
                None => choice.triangle,
            };
            let corners = mesh.tri(t).vertices.map(|v| xy(mesh, v));
            let rule = match (evs[choice.a].place, evs[choice.b].place) {
                (Place::Edge { edge: ea, .. }, Place::Edge { edge: eb, .. }) => {
                    let midpoint = |e: EdgeId| {
                        let [a, b] = mesh.edge_row(e).vertices;
                        nalgebra::center(&xy(mesh, a), &xy(mesh, b))
                    };
                    match curvature_rule {
                        CurvatureRule::Off => None,
                        CurvatureRule::AfterSubdivision => {
                            Some((CurvatureRule::AfterSubdivision, 0.0))
                        }
                        CurvatureRule::Thesis => {
                            Some((CurvatureRule::Thesis, (midpoint(eb) - midpoint(ea)).norm()))
                        }
                    }
                }
                _ => None,
            };
            let (inner, whole) = interior_params(&marks, path, ga, gb, tol, rule, &corners);
            // A chain from a border edge back to the same border edge (a path grazing
            // the outline) bounds a cap the path cuts off, however thin, as does a
            // closed path meeting the mesh at two points of one edge: either keeps a
            // point inside (below). So does a chain from the path's own start or end at
            // an end of a border edge back to that edge, straying from it (a progressive
            // cut's stretch starting where the last one came back in across the outline,
            // a vertex there: pruned, the cap a cut made at once cuts off stayed on), and
            // a chain from a vertex the path passes back to an outline edge at that
            // vertex: the path came in across the outline there (a vertex an earlier
            // stretch made at its crossing: pruned, the cap stayed on, proptest). A
            // chain from a vertex the path passes back to a crack's side (a crack vertex
            // of an earlier cut along the same path, whose sides are border edges now)
            // is no cap: it follows that crack's chord.
            let border = |e: EdgeId| mesh.edge_row(e).triangles().1.is_none();
            let last_g = path.segments().len() as f64;
            let path_end = |g: f64| g == 0.0 || g == last_g;
            let strays_from = |e: EdgeId| {
                let [a, b] = mesh.edge_row(e).vertices.map(|v| xy(mesh, v));
                let len = (b - a).norm();
                (1..CAP_SAMPLES).any(|i| {
                    let q = path.point_at(ga + (gb - ga) * i as f64 / CAP_SAMPLES as f64);
                    crate::geometry::orient2d(&a, &b, &q).abs() > NEAR_EDGE_POINT * len * len
                })
            };
            let on_one_border_edge = match (evs[choice.a].place, evs[choice.b].place) {
                (Place::Edge { edge: ea, .. }, Place::Edge { edge: eb, .. }) => {
                    ea == eb && border(ea)
                }
                (Place::Vertex(v), Place::Edge { edge, .. })
                    if path_end(evs[choice.a].g) || !mesh.edge_row(edge).is_crack() =>
                {
                    border(edge) && mesh.edge_row(edge).vertices.contains(&v) && strays_from(edge)
                }
                (Place::Edge { edge, .. }, Place::Vertex(v))
                    if path_end(evs[choice.b].g) || !mesh.edge_row(edge).is_crack() =>
                {
                    border(edge) && mesh.edge_row(edge).vertices.contains(&v) && strays_from(edge)
                }
                _ => false,
            };
            // A loop closing on itself inside one triangle (a circle smaller than it)
            // keeps all its points: pruned, it could collapse to nothing.
            let inner = if ia == ib {
                inner
            } else {
                prune_sliver_points(
                    path,
                    inner,
                    [(ga, p.plan.points[ia].point), (gb, p.plan.points[ib].point)],
                    &corners,
                    tol,
                    on_one_border_edge || (path.is_closed() && groups.len() == 2),
                )
            };
            let mut chain: SmallVec<[(usize, f64); 8]> = smallvec::smallvec![(ia, ga)];
            for (g, cross) in inner {
                let q = cross.map_or_else(|| path.point_at(g), |k| crosses[k].point);
                // A branch point the chain's end was moved onto (it lay within the merge
                // reach of that end's edge or vertex): the end is the branch point. So is
                // any other path point within that reach of an end (a polyline corner on
                // a diagonal 2.4e-7 from where an earlier crack crosses it, a triangle of
                // 1e-8 of the mean between: proptest), but for a loop closing inside this
                // triangle, whose points all lie near its one end.
                let merged = |i: usize| {
                    (p.plan.points[i].point - q).norm()
                        <= super::places::merge_reach(size_of(&corners), tol)
                };
                if (cross.is_some() || ia != ib) && (merged(ia) || merged(ib)) {
                    continue;
                }
                let mut bary = barycentric(&corners, &q);
                let mut q = q;
                // A path point (a polyline corner, a subdivision or curvature point) a
                // hair inside an edge would make a sliver the triangulation cannot
                // resolve: within 1e-7 of the triangle's size of an edge it is on that
                // edge, and so is a point where paths cross. Where the path crosses the
                // edge right beside it (a crossing is an
                // event of its own) it is that crossing, below; where the path only
                // touches the edge there, it is a point of the edge (a polyline whose
                // corner lies 6e-13 inside a cell's diagonal where two other paths cross
                // it, dropped, left its chord crossing theirs a hair beside the meeting
                // point: proptest). Within that distance on either side: a point further
                // outside (a polyline corner 3.7e-5 past the edge, beyond the vertex its
                // chain ends at, merged a hair from it) is no point of this triangle, and
                // moved onto the edge it made a crack vertex off the path (proptest).
                let size = (corners[1] - corners[0])
                    .norm()
                    .max((corners[2] - corners[1]).norm());
                if edge_distance(&corners, &bary).abs() < NEAR_EDGE_POINT * size
                    && boundary_place(mesh, t, &bary).is_none()
                {
                    bary = onto_nearest_edge(&corners, &bary);
                    // Within the merge reach of an end of that edge, it is that end.
                    let reach = super::places::merge_reach(size, tol);
                    if let Some(k) = (0..3)
                        .find(|&k| (combine_corners(&corners, &bary) - corners[k]).norm() <= reach)
                    {
                        bary = [0.0; 3];
                        bary[k] = 1.0;
                    }
                    q = combine_corners(&corners, &bary);
                }
                if bary.iter().any(|&x| x < ON_EDGE) {
                    // On the triangle's boundary (a polyline corner at a vertex or on an
                    // edge) it is a vertex or edge point; merely near it, it is dropped.
                    // So is one that is, to rounding, the crossing it sits next to (a
                    // corner a hair before the edge its next segment crosses).
                    let near =
                        |i: usize| (p.plan.points[i].point - q).norm() < NEAR_CROSSING_POINT * size;
                    if near(ia) || near(ib) {
                        continue;
                    }
                    if let Some(place) = boundary_place(mesh, t, &bary) {
                        // Another path's point of that edge within the merge reach (a
                        // crossing of the edge where the two paths meet) is this one:
                        // the same point by two computations (one from the edge's
                        // parameter, one from the path) differs by rounding, two crack
                        // vertices an ulp apart (proptest: two polylines with their
                        // corners at one point of a cell's diagonal, cut in one call).
                        let i = match p.edge_point_near(place, tol, false) {
                            Some(i) => i,
                            None => {
                                // A later crossing event of the edge here is this point
                                // too, whether a path only touches the edge here or two
                                // paths cross on it (their crossing of the edge, found
                                // by the edge's own test, lands an ulp away).
                                let i = p.point(place, q);
                                p.touch_points.push(i);
                                i
                            }
                        };
                        if i != ia && i != ib {
                            chain.push((i, g));
                        }
                    }
                    continue;
                }
                let cross = cross.map(|k| crosses[k].site);
                let i = match cross.and_then(|k| p.cross_points.get(&k).copied()) {
                    Some(i) if matches!(p.plan.points[i].place, Place::Inside { triangle, .. } if triangle == t) => {
                        i
                    }
                    Some(_) => continue,
                    None => {
                        let i = p.point(Place::Inside { triangle: t, bary }, q);
                        if let Some(k) = cross {
                            p.cross_points.insert(k, i);
                        }
                        i
                    }
                };
                chain.push((i, g));
            }
            // A slit from tip to tip inside one triangle needs a vertex between them:
            // both ends of the path inside it (or at vertices it ends on), or a crossing
            // and an end once a tip's stub is dropped or a vertex snapped onto an end
            // (a slit across a few thin triangles then lay in one and stayed shut:
            // proptest).
            let is_end = |g: f64| g == 0.0 || g == n;
            let slit = (is_end(ga) && is_end(gb)) || (whole_crack && tip(&p, ia) && tip(&p, ib));
            if chain.len() == 1 && !path.is_closed() && slit {
                let gm = 0.5 * (ga + gb);
                let q = path.point_at(gm);
                let bary = barycentric(&corners, &q);
                if bary.iter().all(|&x| x >= ON_EDGE) {
                    let i = p.point(Place::Inside { triangle: t, bary }, q);
                    chain.push((i, gm));
                }
            }
            chain.push((ib, gb));
            // One chord for the whole stretch: it keeps the bound its subdivision found.
            let whole = whole.filter(|_| chain.len() == 2);
            let slot = p.work_slot(t);
            for w in chain.windows(2) {
                if w[0].0 != w[1].0 {
                    p.plan.work[slot].1.constraints.push((w[0].0, w[1].0));
                    p.plan.chords.push(Chord {
                        bound: whole,
                        ..Chord::between(w[0], w[1], j)
                    });
                } else if w[0].1 != w[1].1 {
                    p.plan.collapsed.push(Chord::between(w[0], w[1], j));
                }
            }
        }
    }
    for list in p.plan.edge_points.values_mut() {
        list.sort_by(|&x, &y| {
            let s = |i: usize| match p.plan.points[i].place {
                Place::Edge { s, .. } => s,
                _ => 0.0,
            };
            s(x).total_cmp(&s(y))
        });
    }
    p.plan.chord_of = p
        .plan
        .chords
        .iter()
        .enumerate()
        .map(|(k, c)| ((c.from, c.to), k))
        .collect();
    p.plan.work.sort_unstable_by_key(|w| w.0);
    if p.plan.points.len() > 4_000_000 {
        return Err(Error::field(
            "path",
            "the cut would create more than 4 million points",
        ));
    }
    Ok(p.plan)
}

/// These barycentric coordinates moved onto the nearest edge of a triangle with these
/// corners (the coordinate of the corner opposite it set to zero, the others rescaled).
fn onto_nearest_edge(corners: &[Point2<f64>; 3], bary: &[f64; 3]) -> [f64; 3] {
    let heights = [0, 1, 2].map(|i| {
        let edge = (corners[(i + 2) % 3] - corners[(i + 1) % 3]).norm();
        bary[i] / edge
    });
    let k = (0..3)
        .min_by(|&a, &b| heights[a].total_cmp(&heights[b]))
        .unwrap_or(0);
    let rest = 1.0 - bary[k];
    let mut out = bary.map(|x| x / rest);
    out[k] = 0.0;
    out
}

/// The point of a triangle with these corners at these barycentric coordinates.
fn combine_corners(corners: &[Point2<f64>; 3], bary: &[f64; 3]) -> Point2<f64> {
    Point2::from(
        corners[0].coords * bary[0] + corners[1].coords * bary[1] + corners[2].coords * bary[2],
    )
}

/// The longest edge of a triangle with these corners.
fn size_of(corners: &[Point2<f64>; 3]) -> f64 {
    (0..3)
        .map(|i| (corners[(i + 1) % 3] - corners[i]).norm())
        .fold(0.0, f64::max)
}

/// Distance from the point with barycentric coordinates `bary` to the nearest edge of the
/// triangle: `bary_i` times the height over the edge opposite corner i.
fn edge_distance(corners: &[Point2<f64>; 3], bary: &[f64; 3]) -> f64 {
    let twice_area = ((corners[1] - corners[0]).perp(&(corners[2] - corners[0]))).abs();
    (0..3)
        .map(|i| {
            let edge = (corners[(i + 2) % 3] - corners[(i + 1) % 3]).norm();
            bary[i] * twice_area / edge
        })
        .fold(f64::INFINITY, f64::min)
}

/// Samples of a chain searched for its point farthest from the edge its ends lie on (or
/// for any point off that edge).
const CAP_SAMPLES: usize = 16;

/// The parameter between `ga` and `gb` (exclusive) of the sampled path point farthest
/// inside the triangle from its edge opposite corner `i`, if any lies inside at all.
fn farthest_from_edge(
    path: &CutPath,
    ga: f64,
    gb: f64,
    corners: &[Point2<f64>; 3],
    i: usize,
) -> Option<f64> {
    (1..CAP_SAMPLES)
        .map(|k| ga + (gb - ga) * k as f64 / CAP_SAMPLES as f64)
        .map(|g| (g, barycentric(corners, &path.point_at(g))[i]))
        .filter(|&(_, b)| b > ON_EDGE)
        .max_by(|x, y| x.1.total_cmp(&y.1))
        .map(|(g, _)| g)
}

/// Path parameters of the points inside one triangle's chain, each with the path
/// crossing it is, if any: on the stack, since every crossed triangle makes a few.
type Params = SmallVec<[(f64, Option<usize>); 8]>;

/// Parameters of the path points to insert strictly between `ga` and `gb` inside one
/// triangle: every join of two segments (a polyline corner), then as many points as keep
/// the chords within `tol` of the path, and the thesis's curvature point where its rule
/// asks for one. With none, also the bound the subdivision found for the stretch's one
/// chord (between the path's points at `ga` and `gb`), for the report.
fn interior_params(
    marks: &[(f64, usize)],
    path: &CutPath,
    ga: f64,
    gb: f64,
    tol: f64,
    curvature_rule: Option<(CurvatureRule, f64)>,
    corners: &[Point2<f64>; 3],
) -> (Params, Option<ChordBound>) {
    let mut breaks: Params = smallvec::smallvec![(ga, None)];
    let mut k = ga.floor() + 1.0;
    let mut joints = Vec::new();
    while k < gb {
        joints.push(k);
        k += 1.0;
    }
    // Pushed one by one: SmallVec's `extend` over a filter was a call with its own
    // bookkeeping for every crossed triangle, mostly for nothing (a few percent of the
    // plan, callgrind).
    for &(g, k) in marks {
        if g > ga && g < gb {
            breaks.push((g, Some(k)));
        }
    }
    breaks.push((gb, None));
    for &k in &joints {
        breaks.push((k, None));
    }
    breaks.sort_by(|x, y| x.0.total_cmp(&y.0));
    // A smooth joint is not a corner: it leaves the chain unless the path turns by more
    // than a right angle between the breaks either side of it (a circle's quarter arcs
    // would then become one chord; a disc inside one triangle keeps its four joints).
    let mut kept: Params = SmallVec::with_capacity(breaks.len());
    for (i, &b) in breaks.iter().enumerate() {
        let droppable = b.1.is_none()
            && i > 0
            && i + 1 < breaks.len()
            && joints.contains(&b.0)
            && smooth_joint(path, b.0);
        let prev = kept.last().map_or(ga, |k: &(f64, Option<usize>)| k.0);
        if droppable && turning(path, prev, breaks[i + 1].0) <= std::f64::consts::FRAC_PI_2 {
            continue;
        }
        kept.push(b);
    }
    let breaks = kept;
    let mut out = Params::new();
    let mut whole = None;
    for w in breaks.windows(2) {
        let mut plain = SmallVec::new();
        let bound = subdivide(path, w[0].0, w[1].0, tol, 16, &mut plain);
        if breaks.len() == 2 {
            whole = bound;
        }
        for g in plain {
            out.push((g, None));
        }
        out.push(w[1]);
    }
    out.pop();
    let chord = (path.point_at(gb) - path.point_at(ga)).norm();
    match curvature_rule {
        Some((CurvatureRule::AfterSubdivision, _)) if out.is_empty() => {
            // The thesis compares the crossing chord with the segment between the
            // crossed edges' midpoints; any two edge midpoints of a triangle are half an
            // edge apart, so this compares with the shortest half-edge, whichever edges
            // the path crossed.
            let half_edges =
                [0, 1, 2].map(|i| 0.5 * (corners[(i + 1) % 3] - corners[(i + 2) % 3]).norm());
            let mids_apart = half_edges.iter().copied().fold(f64::INFINITY, f64::min);
            if chord > mids_apart
                && let Some(g) = max_curvature_param(path, ga, gb)
            {
                out.push((g, None));
            }
        }
        Some((CurvatureRule::Thesis, mids_apart)) if chord > mids_apart => {
            if let Some(g) = max_curvature_param(path, ga, gb)
                && out.iter().all(|&(h, _)| h != g)
            {
                out.push((g, None));
                out.sort_by(|x, y| x.0.total_cmp(&y.0));
            }
        }
        _ => {}
    }
    // With no point inside, the stretch from `ga` to `gb` is one chord: the bound its
    // subdivision found is that chord's.
    let whole = whole.filter(|_| out.is_empty());
    (out, whole)
}

/// Whether the path is tangent-continuous at the joint of segments `k - 1` and `k` (`k`
/// a global parameter, wrapping on a closed path): a circle's or an ellipse's joints
/// between its arcs. Such a joint is a point like any other, not a corner the crack must
/// turn at: forcing a crack vertex there put one wherever the joint fell (a circle punch
/// had four triangles of aspect ratio 2.6 at its four joints).
fn smooth_joint(path: &CutPath, k: f64) -> bool {
    let segments = path.segments();
    let n = segments.len();
    let j = (k as usize) % n.max(1);
    if n < 2 || (j == 0 && !path.is_closed()) {
        return false;
    }
    let before = segments[(j + n - 1) % n].derivative(1.0);
    let after = segments[j].derivative(0.0);
    let scale = before.norm() * after.norm();
    let cross = before.x * after.y - before.y * after.x;
    scale > 0.0 && cross.abs() <= SMOOTH_JOINT_SINE * scale && before.dot(&after) > 0.0
}

/// How far the path's tangent turns between global parameters `a` and `b` (radians, the
/// sum over eight steps, so more than a half-turn is measured too).
fn turning(path: &CutPath, a: f64, b: f64) -> f64 {
    let tangent = |g: f64| path.derivative_at(g);
    (0..8)
        .map(|i| {
            let (u, w) = (
                tangent(a + (b - a) * i as f64 / 8.0),
                tangent(a + (b - a) * (i + 1) as f64 / 8.0),
            );
            (u.x * w.y - u.y * w.x).atan2(u.dot(&w)).abs()
        })
        .sum()
}

/// A path point closer than this fraction of its triangle's shortest edge to a chain
/// neighbour or to an edge makes triangles about as thin (aspect ratio near its inverse).
const SLIVER_FRACTION: f64 = 0.25;

/// A dropped point may move the crack off the path by at most this fraction of the
/// chordal tolerance. Half keeps curved cuts close to their path (a punched disc keeps
/// its area to 1%) while removing the slivers of polyline corners a hair from a crossing
/// (the flower scenario's worst aspect ratio falls from 35 to 4.7; docs/method.md).
const PRUNE_DEVIATION: f64 = 0.5;

/// A polyline corner may be dropped wherever it lies when the chord past it stays within
/// this fraction of the chordal tolerance: the margin a subdivided chord is held to, so a
/// densely sampled polyline (a freehand stroke, the flower) is followed as closely as a
/// curve, not with a crack vertex at every sample. The flower's 60 corners made 7.45 new
/// triangles per crossed one after refinement (each corner a short crack edge to grade
/// down to), 4.08 without the corners it did not need (docs/method.md).
const JOINT_DEVIATION: f64 = 0.9;

/// Drop the interior path points of one triangle's chain (polyline corners, subdivision
/// and curvature points; never a crossing of paths or a point on the triangle's
/// boundary) that lie so close to a neighbour in the chain or to an edge that they would
/// make slivers, and polyline corners the chain does not need, where the chain without
/// them still follows the path within the chordal tolerance. The crack stays on the path
/// at every vertex it keeps; only its chords change, within the same tolerance as every
/// curved cut's. A chain that `bounds_a_cap` (its ends on one edge, the path between
/// cutting off the cap beside it) keeps one point inside, added if it had none.
fn prune_sliver_points(
    path: &CutPath,
    inner: Params,
    ends: [(f64, Point2<f64>); 2],
    corners: &[Point2<f64>; 3],
    tol: f64,
    bounds_a_cap: bool,
) -> Params {
    let on_edge = |p: &Point2<f64>| barycentric(corners, p).map(|b| b.abs() <= ON_EDGE);
    let (on_a, on_b) = (on_edge(&ends[0].1), on_edge(&ends[1].1));
    let shared_edge = (0..3).find(|&i| on_a[i] && on_b[i]);
    let one_edge = bounds_a_cap && shared_edge.is_some();
    // Most crossed triangles have no inner point: nothing to prune (gathering the chain
    // anyway was 2.4% of a punch's instructions, callgrind).
    if inner.is_empty() {
        return match shared_edge {
            Some(i) if one_edge => farthest_from_edge(path, ends[0].0, ends[1].0, corners, i)
                .into_iter()
                .map(|g| (g, None))
                .collect(),
            _ => inner,
        };
    }
    let shortest = (0..3)
        .map(|i| (corners[(i + 1) % 3] - corners[i]).norm())
        .fold(f64::INFINITY, f64::min);
    let near = SLIVER_FRACTION * shortest;
    // (parameter, path crossing, point) of the chain's ends and inner points.
    type ChainPoint = (f64, Option<usize>, Point2<f64>);
    let mut points: SmallVec<[ChainPoint; 16]> = std::iter::once((ends[0].0, None, ends[0].1))
        .chain(inner.into_iter().map(|(g, c)| (g, c, path.point_at(g))))
        .chain(std::iter::once((ends[1].0, None, ends[1].1)))
        .collect();
    // A closed path meeting the mesh at two points only, both on one edge of this
    // triangle (a circle a hair across a grid diagonal): pruned to its one chord, each
    // half would run along that edge, the two halves would coincide and the disc would
    // collapse to nothing (no piece cut out: proptest). A path grazing the outline is
    // the same: its chord along the border edge cuts nothing off, where the same path
    // cut in stretches, a stretch ending inside the cap, does. Such a chain keeps a
    // point inside. (An open path's chain along an inner edge is a crack along part of
    // it, which is fine: a point kept there would make a sliver instead.)
    let mut k = 1;
    while k + 1 < points.len() {
        if one_edge && points.len() == 3 {
            break;
        }
        let (g, cross, q) = points[k];
        let bary = barycentric(corners, &q);
        let free = cross.is_none() && bary.iter().all(|&x| x >= ON_EDGE);
        let (prev, next) = (points[k - 1], points[k + 1]);
        let crowded = (q - prev.2).norm() < near
            || (q - next.2).norm() < near
            || edge_distance(corners, &bary) < near;
        // A join of two segments (an integral parameter; subdivision and curvature points
        // lie strictly inside a segment's piece).
        let joint = g == g.floor();
        let bound = if joint {
            JOINT_DEVIATION
        } else if crowded {
            PRUNE_DEVIATION
        } else {
            0.0
        };
        if free
            && bound > 0.0
            && (hull_deviation(path, prev.0, next.0, &prev.2, &next.2)
                .is_some_and(|h| h <= bound * tol)
                || chord_deviation(path, prev.0, next.0, &prev.2, &next.2) <= bound * tol)
        {
            points.remove(k);
            // The previous point may now be droppable: its neighbour changed.
            k = k.saturating_sub(1).max(1);
            continue;
        }
        k += 1;
    }
    points.pop();
    points.remove(0);
    points.into_iter().map(|(g, c, _)| (g, c)).collect()
}
