//! Locate: the broad phase over triangles near the path, then every exact crossing of
//! the path with their edges, and the path's tips inside triangles.

use nalgebra::Point2;
use smallvec::SmallVec;

use super::broad_phase::BroadPhase;
use super::places::{
    Event, Events, NEAR_EDGE_POINT, ON_EDGE, PathPoint, Place, SAME_PARAMETER,
    VERTEX_MERGE_OF_TOLERANCE, beside_passage_reach, merge_reach, reach_into_vertex, xy,
};
use crate::curve::{Aabb, CrossingKind, CutPath};
use crate::geometry::barycentric;
use crate::geometry::orient2d;
use crate::mesh::{EdgeId, Mesh, TriangleId, VertexId};
use crate::{Error, Result};

/// The raw crossings of the paths with a set of edges, kept per edge so that a snap can
/// recompute just the edges it moved.
pub(super) struct Crossings {
    /// (edge, path, crossing), Touch crossings dropped.
    pub list: Vec<(EdgeId, usize, crate::curve::PathCrossing)>,
}

impl Crossings {
    /// Every crossing of the paths with the edges near them.
    pub fn find(mesh: &Mesh, grid: &BroadPhase, paths: &[CutPath]) -> Crossings {
        let edges = candidate_edges(mesh, grid, paths);
        // A punch finds about three crossings for every four candidate edges (270 of
        // 368), and after snapping its re-test (`refresh_around`) leaves about one and a
        // half per candidate (566): room for both, not a table grown and copied (the
        // re-test's growth alone was 0.65% of the punch's instructions).
        let mut list = Vec::with_capacity(2 * edges.len());
        collect(mesh, paths, &edges, &mut list);
        Crossings { list }
    }

    /// Recompute the crossings of every edge around the moved vertices, each with where
    /// on a path it went when that is known (the crossing at that end is then proven
    /// rather than searched for, where it is the edge's only one on that segment).
    pub fn refresh_around(
        &mut self,
        mesh: &Mesh,
        paths: &[CutPath],
        moved: &[(VertexId, Option<PathPoint>)],
    ) {
        // The edges at each moved vertex, read off its star's rows (edge k of a triangle
        // joins its corners k and k + 1), as one sortable word each: the edge in the high
        // half, the vertex's place among the moved ones sorted by id in the low half. So
        // the words sort by edge, then vertex, and an edge between two moved vertices is
        // two neighbouring entries (sorting 40-byte records by a tuple key was nearly a
        // third of this re-test's instructions, callgrind).
        let mut by_id: Vec<(VertexId, Option<PathPoint>)> = moved.to_vec();
        by_id.sort_unstable_by_key(|m| m.0);
        by_id.dedup_by_key(|m| m.0);
        // Each edge once per vertex where it can be: an edge held by two triangles runs
        // out of `v` in one of them (the triangles turn one way, so no directed edge is
        // used twice), and only an edge held by one triangle may run into `v` alone. That
        // is half the words to sort, the same set after the sort's dedup (the sort was
        // an eighth of this re-test).
        let mut keys: Vec<u64> = Vec::with_capacity(8 * moved.len());
        for (place, &(v, _)) in by_id.iter().enumerate() {
            for &t in mesh.triangles_around(v) {
                let tri = mesh.tri(t);
                let Some(c) = tri.vertices.iter().position(|&w| w == v) else {
                    continue;
                };
                // Edge k joins corners k and k + 1: edge c leaves `v`, edge c + 2 enters.
                let (out, into) = (tri.edges[c], tri.edges[(c + 2) % 3]);
                keys.push((u64::from(out.0) << 32) | place as u64);
                if mesh.edge_row(into).triangles().1.is_none() {
                    keys.push((u64::from(into.0) << 32) | place as u64);
                }
            }
        }
        crate::sort::sort_by_whole_key(&mut keys, |&k| k);
        keys.dedup();
        let at: Vec<(EdgeId, VertexId, Option<PathPoint>)> = keys
            .iter()
            .map(|&key| {
                let (v, on) = by_id[key as u32 as usize];
                (EdgeId((key >> 32) as u32), v, on)
            })
            .collect();
        let mut edges: Vec<EdgeId> = at.iter().map(|x| x.0).collect();
        edges.dedup();
        self.list
            .retain(|(e, _, _)| edges.binary_search(e).is_err());
        let (mut found, mut scratch) = (Vec::new(), Vec::new());
        for group in at.chunk_by(|x, y| x.0 == y.0) {
            let e = group[0].0;
            let [a, b] = mesh.edge_row(e).vertices;
            let (pa, pb) = (xy(mesh, a), xy(mesh, b));
            for (j, path) in paths.iter().enumerate() {
                // Pushed, not collected (SmallVec's `extend` was 0.5% of a punch's
                // instructions here).
                let mut known: SmallVec<[(u8, usize, f64); 2]> = SmallVec::new();
                for &(_, v, on) in group {
                    if let Some((p, segment, t)) = on
                        && p == j
                    {
                        known.push((u8::from(v != a), segment, t));
                    }
                }
                found.clear();
                path.crossings_with_known(&pa, &pb, &known, &mut found, &mut scratch);
                self.list.extend(
                    found
                        .iter()
                        .filter(|c| c.crossing.kind != CrossingKind::Touch)
                        .map(|&c| (e, j, c)),
                );
            }
        }
    }
}

fn collect(
    mesh: &Mesh,
    paths: &[CutPath],
    edges: &[EdgeId],
    out: &mut Vec<(EdgeId, usize, crate::curve::PathCrossing)>,
) {
    let (mut found, mut scratch) = (Vec::new(), Vec::new());
    for &e in edges {
        let [a, b] = mesh.edge_row(e).vertices;
        let (pa, pb) = (xy(mesh, a), xy(mesh, b));
        for (j, path) in paths.iter().enumerate() {
            found.clear();
            path.crossings_with(&pa, &pb, &mut found, &mut scratch);
            for &c in &found {
                if c.crossing.kind != CrossingKind::Touch {
                    out.push((e, j, c));
                }
            }
        }
    }
}

/// Events along each path from the crossings, plus the tips. `on_path` lists vertices
/// known to lie exactly on a path (moved there by snapping): a crossing computed within
/// 1e-9 of an edge's length from one is that vertex (the computed root can stray by
/// rounding amplified where the path meets the edge at a shallow angle).
pub(super) fn events(
    mesh: &Mesh,
    grid: &BroadPhase,
    paths: &[CutPath],
    crossings: &Crossings,
    on_path: &[VertexId],
) -> Result<Events> {
    // Room for every crossing on each path (one path holds them all, as a rule).
    let mut events: Events = (0..paths.len())
        .map(|_| Vec::with_capacity(crossings.list.len() + 2))
        .collect();
    let mut sorted = on_path.to_vec();
    sorted.sort_unstable();
    let on_path = |v: &VertexId| sorted.binary_search(v).is_ok();
    let mut snapped_seen: rustc_hash::FxHashSet<(usize, VertexId, u64)> =
        rustc_hash::FxHashSet::with_capacity_and_hasher(sorted.len(), Default::default());
    for &(e, j, c) in &crossings.list {
        let [a, b] = mesh.edge_row(e).vertices;
        let (pa, pb) = (xy(mesh, a), xy(mesh, b));
        let near_snapped = |v: VertexId, q: Point2<f64>| {
            on_path(&v) && (c.crossing.point - q).norm() <= ON_EDGE * (pb - pa).norm()
        };
        // Both ends snapped onto a straight piece of the path: the edge lies along the
        // path to rounding, and a "crossing" inside it is a rounding artefact that would
        // make a sliver beside the snapped vertex (kirigami slits snapped two neighbours).
        // The plan runs the path along the edge between the two vertex events.
        if c.crossing.at_end.is_none()
            && on_path(&a)
            && on_path(&b)
            && along_segment(paths, j, c.at.segment, pa, pb)
        {
            continue;
        }
        let place = match c.crossing.at_end {
            Some(0) => Place::Vertex(a),
            Some(_) => Place::Vertex(b),
            None if near_snapped(a, pa) => Place::Vertex(a),
            None if near_snapped(b, pb) => Place::Vertex(b),
            None => Place::Edge {
                edge: e,
                s: c.crossing.s,
            },
        };
        let g = c.at.segment as f64 + c.at.t;
        // Every edge around a snapped vertex reports it at the same parameter. The
        // merge below keeps the first of those in the list's order, which the sort keeps
        // together: no other place is at that point (a snapped vertex has no seam
        // copies), so dropping the later copies here changes nothing and sorts fewer
        // events (a punch's re-test reports its 84 snapped vertices about six times each).
        if let Place::Vertex(v) = place
            && on_path(&v)
            && !snapped_seen.insert((j, v, g.to_bits()))
        {
            continue;
        }
        // Overlap ends are events like crossings: the plan sees that the piece between
        // two of them runs along their common edge.
        events[j].push(Event {
            g,
            place,
            point: c.crossing.point,
        });
    }
    for (j, path) in paths.iter().enumerate() {
        let list = &mut events[j];
        sort_along(list);
        // One passage through a vertex is reported by every edge around it: merge those,
        // but not a later return to the same vertex.
        list.dedup_by(|later, earlier| {
            later.place == earlier.place && (later.g - earlier.g).abs() <= SAME_PARAMETER
        });
        let last_g = path.segments().len() as f64;
        let tips: Vec<(f64, Point2<f64>)> = if path.is_closed() {
            if list.is_empty() {
                vec![(0.0, path.start())]
            } else {
                Vec::new()
            }
        } else {
            vec![(0.0, path.start()), (last_g, path.end())]
        };
        for (g, point) in tips {
            if list.iter().any(|ev| ev.g == g) {
                continue;
            }
            // An open path's end a rounding error outside the sheet is on the outline, as
            // one that far inside is (`tip_place`): a path from an earlier crack's end on
            // the outline, its start 1e-14 outside, missed the passage through that
            // vertex its start exactly there has, and cut a different piece off where it
            // came back in beside the vertex (proptest).
            let located = locate_point(mesh, grid, point)
                .map(|(triangle, bary)| (tip_place(mesh, triangle, bary), point))
                .or_else(|| {
                    (!path.is_closed())
                        .then(|| outline_place_near(mesh, grid, point))
                        .flatten()
                });
            if let Some((place, point)) = located {
                // A tip taken as a vertex is at the vertex's point, as its passage's other
                // events are: a stretch from a crack's tip on the outline started 1e-17
                // inside the sheet, its tip event at its own point and the crossings
                // there at the vertex's; the passage was split in two, the first ending
                // before the path left the sheet and came back in beside the vertex, and
                // the piece on from it was lost (proptest).
                // And it passes through every copy of the vertex (the sides of an earlier
                // crack there), as a path through the vertex itself does, each edge round
                // it reporting its own copy: a start 1e-14 outside the sheet beside a
                // crack's end, taken as one side's copy only, kept a crossing beside it
                // (of an edge at the other side's copy) apart from its passage, and cut
                // off a piece the start exactly there did not (proptest).
                let tip: SmallVec<[Event; 2]> = match place {
                    Place::Vertex(v) => mesh
                        .seam_copies(v)
                        .into_iter()
                        .map(|copy| Event {
                            g,
                            place: Place::Vertex(copy),
                            point: xy(mesh, v),
                        })
                        .collect(),
                    _ => SmallVec::from_elem(Event { g, place, point }, 1),
                };
                if g == 0.0 {
                    list.splice(0..0, tip);
                } else {
                    list.extend(tip);
                }
            }
        }
        for ev in list.iter() {
            if !ev.point.x.is_finite() || !ev.point.y.is_finite() {
                return Err(Error::field("path", "a crossing is not finite"));
            }
        }
    }
    Ok(events)
}

/// Order events by their parameter, ties in their order (a stable sort by `total_cmp`),
/// as one integer each: the float's bits mapped to an unsigned key in the same total
/// order, and the event's index. A punch sorts a thousand events twice, and the stable
/// sort moving 48-byte events was 2% of it (perf). (A radix sort by the 64-bit key took
/// more instructions: a float's key differs in every byte.)
fn sort_along(list: &mut Vec<Event>) {
    let key = |g: f64| {
        let bits = g.to_bits();
        if bits >> 63 == 1 {
            !bits
        } else {
            bits | 1 << 63
        }
    };
    let mut order: Vec<u128> = list
        .iter()
        .enumerate()
        .map(|(i, ev)| (u128::from(key(ev.g)) << 64) | i as u128)
        .collect();
    order.sort_unstable();
    *list = order.iter().map(|&k| list[k as u64 as usize]).collect();
}

/// The last touches to the events once no vertex moves any more: crossings a hair from a
/// vertex become that vertex, crossings of one edge a hair apart become one, then tip
/// stubs are dropped. Returns how far the dropped stubs reach from the crack (0 when
/// none was dropped): part of the crack's distance from the path.
pub(super) fn settle(mesh: &Mesh, paths: &[CutPath], events: &mut Events, tol: f64) -> f64 {
    merge_near_vertices(mesh, paths, events, tol);
    merge_corner_pairs(mesh, paths, events, tol);
    merge_crossings_beside_passages(mesh, paths, events, tol);
    merge_close_crossings(mesh, paths, events, tol);
    drop_tip_stubs(mesh, paths, events, tol)
}

/// Two paths crossing the same edge a hair apart (they cross each other on it, or
/// beside it) would make two points of no distance between them: every crossing of an
/// edge within [`merge_reach`] of an earlier one of another path along the edge is
/// moved onto it, so the paths meet there. So is a path's crossing of an edge right
/// after its crossing of the same edge within that reach, where the path between the
/// two runs along the edge (it strays no further from the edge's line than
/// [`NEAR_EDGE_POINT`] of its length: a path dipping a hair across an edge and back
/// would leave two crack vertices a hair apart on the edge, a sliver between).
fn merge_close_crossings(mesh: &Mesh, paths: &[CutPath], events: &mut Events, tol: f64) {
    // (edge, s, path, index) of every edge crossing, by edge then s.
    let mut on_edges: Vec<(EdgeId, f64, usize, usize)> = events
        .iter()
        .enumerate()
        .flat_map(|(j, list)| {
            list.iter()
                .enumerate()
                .filter_map(move |(k, ev)| match ev.place {
                    Place::Edge { edge, s } => Some((edge, s, j, k)),
                    _ => None,
                })
        })
        .collect();
    if on_edges.len() < 2 {
        return;
    }
    on_edges.sort_by(|x, y| x.0.cmp(&y.0).then(x.1.total_cmp(&y.1)));
    let mut moved = vec![false; events.len()];
    for run in on_edges.chunk_by(|x, y| x.0 == y.0) {
        let [a, b] = mesh.edge_row(run[0].0).vertices;
        let len = (xy(mesh, b) - xy(mesh, a)).norm();
        let reach = merge_reach(len, tol);
        // Clusters of crossings each within the reach of the cluster's first. One path
        // alone in a cluster is its own business (the plan joins its passages along the
        // path); where two or more paths meet, every crossing of the cluster, a second
        // passage of one of them too, is moved onto the first (a path touching the edge
        // where another crosses it crossed it twice 1.4e-14 apart by rounding, one of
        // the two left beside the meeting point: proptest). `merge_repeated_places` then
        // tells one passage from two.
        let mut start = 0;
        while start < run.len() {
            let anchor = run[start];
            let end = start
                + run[start..]
                    .iter()
                    .take_while(|here| (here.1 - anchor.1) * len <= reach)
                    .count();
            let cluster = &run[start..end];
            let meeting = cluster.iter().any(|here| here.2 != anchor.2);
            // A dip is two passages next to each other along one path, with the path
            // between them along the edge; the later by `s` takes the place its partner
            // took. Any two of the cluster, not just the anchor and another: a path
            // starting a rounding error inside the sheet beside an edge, crossing it at
            // once and coming back in further along within the reach, had its start
            // (snapped onto the edge) and its crossing 2e-16 apart on the edge while the
            // anchor was the crossing back in, and the cut was refused for a flat
            // triangle between the two (found tracing a proptest case).
            for i in 1..cluster.len() {
                let here = cluster[i];
                let partner = if meeting {
                    Some(anchor)
                } else {
                    cluster[..i].iter().copied().find(|other| {
                        let list = &events[here.2];
                        other.3.abs_diff(here.3) == 1
                            && runs_along(
                                &paths[here.2],
                                list[here.3].g,
                                list[other.3].g,
                                (xy(mesh, a), xy(mesh, b)),
                            )
                    })
                };
                if let Some(partner) = partner {
                    let to = &events[partner.2][partner.3];
                    let (place, point) = (to.place, to.point);
                    let ev = &mut events[here.2][here.3];
                    (ev.place, ev.point) = (place, point);
                    moved[here.2] = true;
                }
            }
            start = end;
        }
    }
    for ((list, moved), path) in events.iter_mut().zip(moved).zip(paths) {
        if moved {
            merge_repeated_places(list, path, tol);
        }
    }
}

/// Where a path crosses an edge a hair from one of its ends (within [`super::places::merge_reach`]),
/// let it pass through that end: the crossing becomes a vertex event. The crossings it
/// made of every edge around that vertex become one passage, at the first one's path
/// parameter, each copy of the vertex (the sides of an earlier crack) once.
fn merge_near_vertices(mesh: &Mesh, paths: &[CutPath], events: &mut Events, tol: f64) {
    for (list, path) in events.iter_mut().zip(paths) {
        let mut merged_any = false;
        for ev in list.iter_mut() {
            let Place::Edge { edge, s } = ev.place else {
                continue;
            };
            let [a, b] = mesh.edge_row(edge).vertices;
            let (pa, pb) = (xy(mesh, a), xy(mesh, b));
            let len = (pb - pa).norm();
            let reach = merge_reach(len, tol);
            let (v, p) = if s * len < reach_into_vertex(mesh, edge, a, len, reach) {
                (a, pa)
            } else if (1.0 - s) * len < reach_into_vertex(mesh, edge, b, len, reach) {
                (b, pb)
            } else {
                continue;
            };
            ev.place = Place::Vertex(v);
            ev.point = p;
            merged_any = true;
        }
        if !merged_any {
            continue;
        }
        merge_repeated_places(list, path, tol);
    }
}

/// Two crossings of a path one after the other, on two edges that meet at a vertex `v`,
/// closer to each other than [`merge_reach`] (one point to the cutter) and both within
/// [`beside_passage_reach`] of `v`, the path between them too: the path passes through
/// `v` instead. Each crossing alone lies just beyond the merge reach of `v`, but the
/// corner of the triangle between them and `v` would be a near-zero triangle (two
/// crossings 1e-6 apart, 1.07e-3 of their edges from the vertex where an earlier cut
/// had left a narrow wedge: 9e-9 of the mean element, proptest). The crack then passes
/// `v` within the reach, inside the margin every chord keeps.
fn merge_corner_pairs(mesh: &Mesh, paths: &[CutPath], events: &mut Events, tol: f64) {
    for (list, path) in events.iter_mut().zip(paths) {
        let mut merged_any = false;
        for k in 1..list.len() {
            let (Place::Edge { edge: e0, .. }, Place::Edge { edge: e1, .. }) =
                (list[k - 1].place, list[k].place)
            else {
                continue;
            };
            let ([a0, b0], [a1, b1]) = (mesh.edge_row(e0).vertices, mesh.edge_row(e1).vertices);
            let Some(v) = [a0, b0].into_iter().find(|&u| u == a1 || u == b1) else {
                continue;
            };
            let length = |a, b| (xy(mesh, b) - xy(mesh, a)).norm();
            let shorter = length(a0, b0).min(length(a1, b1));
            let (p0, p1, pv) = (list[k - 1].point, list[k].point, xy(mesh, v));
            // Into an outline vertex only as far as a crossing of an edge inside the sheet
            // may merge, unless one of the two crosses the outline.
            let reach = beside_passage_reach(shorter, tol);
            let reach = reach_into_vertex(mesh, e0, v, shorter, reach)
                .max(reach_into_vertex(mesh, e1, v, shorter, reach));
            if e0 != e1
                && (p1 - p0).norm() < merge_reach(shorter, tol)
                && (p0 - pv).norm() <= reach
                && (p1 - pv).norm() <= reach
                && stays_near(path, list[k - 1].g, list[k].g, pv, reach)
            {
                for ev in &mut list[k - 1..=k] {
                    (ev.place, ev.point) = (Place::Vertex(v), pv);
                }
                merged_any = true;
            }
        }
        if merged_any {
            merge_repeated_places(list, path, tol);
        }
    }
}

/// A path's crossing of an edge at vertex `v`, next along the path to its passage
/// through `v` (a crossing merged into it, or a crack's tip a progressive cut's stretch
/// starts at), is part of that passage where the path between them stays within
/// [`beside_passage_reach`] of `v`: it becomes `v`, or the copy of `v` that is the edge's
/// end (the other side of an earlier crack there). Else the piece between the two would run
/// along that edge, which no triangle holds, and the crack would part there (a stretch
/// starting at a tip, its path turning a hair away to cross back over an edge of the
/// tip's fan, left a gap of 3e-4 at the tip: proptest).
fn merge_crossings_beside_passages(mesh: &Mesh, paths: &[CutPath], events: &mut Events, tol: f64) {
    for (list, path) in events.iter_mut().zip(paths) {
        let mut merged_any = false;
        for k in 1..list.len() {
            for (at, beside) in [(k - 1, k), (k, k - 1)] {
                let Place::Vertex(v) = list[at].place else {
                    continue;
                };
                let Place::Edge { edge, .. } = list[beside].place else {
                    continue;
                };
                let point = list[at].point;
                let [a, b] = mesh.edge_row(edge).vertices;
                let reach = beside_passage_reach((xy(mesh, b) - xy(mesh, a)).norm(), tol);
                // The edge's end in the passage: `v`, or another vertex of the passage's
                // run at its point (a passage through an earlier crack's end holds both
                // sides' copies, and the crossing next to it may be of an edge at either:
                // a path from the crack's end on the outline, leaving and coming back in
                // beside it, had that crossing merged into the passage when its start was
                // 1e-14 off the vertex and kept when exactly there, cutting off a piece
                // the other did not: proptest).
                let end = [a, b]
                    .into_iter()
                    .find(|&u| in_passage_run(list, at, at < beside, u));
                if let Some(end) = end
                    && (list[beside].point - point).norm() <= reach
                    && stays_near(path, list[at].g, list[beside].g, point, reach)
                {
                    let crossed_at = list[beside].point;
                    list[beside].place = Place::Vertex(end);
                    list[beside].point = point;
                    // The crossing's twin, where the path crosses an earlier crack there
                    // (the other side's copy of the crack edge reports the same point),
                    // joins the passage too, at that side's copy of the vertex: a path
                    // from the crack's end on the outline crossed the crack a hair below
                    // it, one side's crossing merged and the other's stayed a crossing,
                    // and the crack joined the far side, leaving the sheet whole where the
                    // path runs from border to border (proptest).
                    let twin = if at < beside {
                        Some(beside + 1)
                    } else {
                        beside.checked_sub(1)
                    };
                    if let Some(twin) = twin.filter(|&i| i < list.len())
                        && list[twin].point == crossed_at
                        && let Some(copy) = other_side_copy(mesh, list[twin].place, end)
                    {
                        list[twin].place = Place::Vertex(copy);
                        list[twin].point = point;
                    }
                    // The passage takes the crossing's parameter: the piece on from it (or
                    // into it) is then judged by where the path runs beyond the turn, not
                    // inside it (its middle would lie across the crossed edge).
                    // Only this passage's events: an earlier passage through `v` (a path
                    // running out along a spike and back past `v` within a hair of it)
                    // keeps its own parameter, or the two would be taken for one and the
                    // spike lost (proptest).
                    // An open path's end has no piece beyond it: where the crossing is
                    // that end, or the path runs on from it no further than the reach
                    // (a start on the outline, leaving and coming back in beside a vertex
                    // snapping moved there; an end 1e-14 inside the sheet, crossing the
                    // outline 1e-9 before it), the passage keeps its own parameter and
                    // the crossing takes it. Taking the crossing's, the piece on from the
                    // passage was judged by the path outside the sheet and dropped, and
                    // the sheet stayed whole where the path runs from border to border
                    // (proptest).
                    let g_at = list[at].g;
                    let toward_end = if at < beside {
                        path.segments().len() as f64
                    } else {
                        0.0
                    };
                    let end_of_path = !path.is_closed()
                        && stays_near(path, list[beside].g, toward_end, point, reach);
                    if end_of_path {
                        list[beside].g = g_at;
                    }
                    let g = list[beside].g;
                    let mut i = at;
                    while (list[i].place == Place::Vertex(v) || list[i].point == point)
                        && (i == at || stays_near(path, list[i].g, g_at, point, reach))
                    {
                        list[i].g = g;
                        match (at < beside, i.checked_sub(1)) {
                            (true, Some(j)) => i = j,
                            (false, _) if i + 1 < list.len() => i += 1,
                            _ => break,
                        }
                    }
                    merged_any = true;
                }
            }
        }
        if merged_any {
            merge_repeated_places(list, path, tol);
        }
    }
}

/// Whether vertex `u` is in the passage whose event is `list[at]`: that event's vertex, or
/// another in the run of vertex events at its point reaching back from it along the path
/// (`backward`) or on from it (the copies of one vertex, the sides of an earlier crack,
/// each reported by its own edges).
fn in_passage_run(list: &[Event], at: usize, backward: bool, u: VertexId) -> bool {
    let point = list[at].point;
    let mut i = at;
    loop {
        if list[i].place == Place::Vertex(u) {
            return true;
        }
        let next = if backward {
            i.checked_sub(1)
        } else {
            Some(i + 1)
        };
        match next.filter(|&j| j < list.len()) {
            Some(j) if list[j].point == point && matches!(list[j].place, Place::Vertex(_)) => i = j,
            _ => return false,
        }
    }
}

/// The copy of vertex `v` other than `v` at an end of the edge of `place`, if `place` is
/// an edge crossing and its edge has one: where the path crosses an earlier crack, the
/// other side's edge.
fn other_side_copy(mesh: &Mesh, place: Place, v: VertexId) -> Option<VertexId> {
    let Place::Edge { edge, .. } = place else {
        return None;
    };
    let copies = mesh.seam_copies(v);
    mesh.edge_row(edge)
        .vertices
        .into_iter()
        .find(|u| *u != v && copies.contains(u))
}

/// How far, as a fraction of the chordal tolerance, the path may stray between two events
/// merged onto one point for them to be one passage (four times the largest merge reach:
/// the path between two crossings a hair from a vertex stays that close to it).
const PASSAGE_REACH: f64 = 4.0 * VERTEX_MERGE_OF_TOLERANCE;

/// Points of the path tested between two such events.
const PASSAGE_SAMPLES: usize = 8;

/// Events in a run at one point (a passage through a vertex, or through its copies, or
/// two crossings of an edge moved onto one point) take the run's first parameter, so
/// the plan sees one passage; each place of the run is kept once. Only one passage: the
/// path between two events of the run stays within [`PASSAGE_REACH`] of the point (a
/// path that leaves the sheet at a vertex and comes back in beside it is two passages,
/// the stretch outside between them).
fn merge_repeated_places(list: &mut Vec<Event>, path: &CutPath, tol: f64) {
    let mut k = 0;
    while k < list.len() {
        let mut end = k + 1;
        // One place: one point, or one vertex (a crossing merged into a vertex may keep
        // its own point an ulp from the vertex's: a stretch from a crack's tip then
        // started with two events at the tip's vertex, the run unmerged, and the piece
        // on from it was lost, leaving a corner cap on: proptest).
        let same_vertex = |a: &Event, b: &Event| matches!((a.place, b.place), (Place::Vertex(x), Place::Vertex(y)) if x == y);
        while end < list.len()
            && (list[end].point == list[k].point || same_vertex(&list[end], &list[k]))
            && !matches!(list[end].place, Place::Inside { .. })
            && !matches!(list[k].place, Place::Inside { .. })
            && one_passage(path, list[end - 1].g, list[end].g, list[k].point, tol)
        {
            end += 1;
        }
        // A run at an open path's start has no piece into it: it takes its last
        // parameter, so the piece on from it is judged by where the path runs beyond the
        // run, not inside it (a stretch starting at a crack's tip ran a hair into one
        // triangle of the tip's fan and turned back across an edge of it beside the tip;
        // the middle of the piece on lay in the wrong triangle and the piece was lost,
        // leaving a gap in the crack: proptest). A run whose events are one parameter
        // (to SAME_PARAMETER) keeps the start's exact 0, which marks the path's end.
        let starts_the_path =
            k == 0 && !path.is_closed() && list[0].g == 0.0 && list[end - 1].g > SAME_PARAMETER;
        let g = if starts_the_path {
            list[end - 1].g
        } else {
            list[k].g
        };
        for ev in &mut list[k..end] {
            ev.g = g;
        }
        k = end;
    }
    let mut kept: Vec<Event> = Vec::with_capacity(list.len());
    for ev in list.drain(..) {
        let repeat = kept
            .iter()
            .rev()
            .take_while(|e| e.g == ev.g && e.point == ev.point)
            .any(|e| e.place == ev.place);
        if !repeat {
            kept.push(ev);
        }
    }
    *list = kept;
}

/// Whether the path between parameters `g0` and `g1` stays within [`PASSAGE_REACH`] of
/// `point`: two events there are one passage of the path.
fn one_passage(path: &CutPath, g0: f64, g1: f64, point: Point2<f64>, tol: f64) -> bool {
    (1..PASSAGE_SAMPLES).all(|i| {
        let g = g0 + (g1 - g0) * i as f64 / PASSAGE_SAMPLES as f64;
        (path.point_at(g) - point).norm() <= PASSAGE_REACH * tol
    })
}

/// Whether the path between parameters `g0` and `g1` stays within `reach` of `point`
/// (at [`PASSAGE_SAMPLES`] points and every segment joint between: a polyline's corner
/// is where it strays furthest).
fn stays_near(path: &CutPath, g0: f64, g1: f64, point: Point2<f64>, reach: f64) -> bool {
    samples_between(g0, g1).all(|g| (path.point_at(g) - point).norm() <= reach)
}

/// Whether the path between parameters `g0` and `g1` runs along the edge from `pa` to
/// `pb`: it strays no further than [`NEAR_EDGE_POINT`] of the edge's length from the
/// edge's line.
fn runs_along(path: &CutPath, g0: f64, g1: f64, (pa, pb): (Point2<f64>, Point2<f64>)) -> bool {
    let len = (pb - pa).norm();
    samples_between(g0, g1)
        .all(|g| orient2d(&pa, &pb, &path.point_at(g)).abs() <= NEAR_EDGE_POINT * len * len)
}

/// Parameters strictly between `g0` and `g1` to test the path at: [`PASSAGE_SAMPLES`]
/// evenly spaced, and every segment joint (a polyline's corner is where it strays
/// furthest).
fn samples_between(g0: f64, g1: f64) -> impl Iterator<Item = f64> {
    let (lo, hi) = (g0.min(g1), g0.max(g1));
    let joints = (lo.floor() as usize + 1..)
        .map(|k| k as f64)
        .take_while(move |&k| k < hi);
    (1..PASSAGE_SAMPLES)
        .map(move |i| lo + (hi - lo) * i as f64 / PASSAGE_SAMPLES as f64)
        .chain(joints)
}

/// Drop a path's end inside a triangle (a tip) that lies a hair past the crossing before
/// it, along the path: the stub between them would make a sliver no bisection removes (a
/// kirigami slit ending 3% of an edge past it made one of aspect ratio 44). The crack
/// then ends at the crossing, on the path; the stub it leaves uncovered reaches less
/// than the chordal tolerance from it (nine tenths of it, as for every chord), within
/// which the crack covers the path anyway. Only where the path keeps at least two
/// events, so a slit inside one or two triangles still opens. Returns the farthest a
/// dropped stub reaches from its crossing (the report's deviation counts it).
fn drop_tip_stubs(mesh: &Mesh, paths: &[CutPath], events: &mut Events, tol: f64) -> f64 {
    let mut reach = 0.0f64;
    for (list, path) in events.iter_mut().zip(paths) {
        if path.is_closed() {
            continue;
        }
        // An end on its triangle's boundary to rounding is that edge or vertex, not a
        // tip: a progressive stretch ends at its last edge crossing, found again on the
        // path 9e-19 off the edge; dropped as a stub, it left on the corner cap a cut
        // made at once cuts off (proptest).
        let mut on_boundary = false;
        for i in [0, list.len().saturating_sub(1)] {
            if let Some(ev) = list.get_mut(i)
                && let Place::Inside { triangle, bary } = ev.place
                && let Some(place) = super::places::boundary_place(mesh, triangle, &bary)
            {
                ev.place = place;
                if let Place::Vertex(v) = place {
                    ev.point = xy(mesh, v);
                }
                on_boundary = true;
            }
        }
        if on_boundary {
            merge_repeated_places(list, path, tol);
        }
        let last_g = path.segments().len() as f64;
        // How far the stub from `tip` back to the crossing `next` reaches from the
        // crossing, when it is one to drop.
        let stub = |tip: &Event, next: &Event| {
            let Place::Inside { triangle, .. } = tip.place else {
                return None;
            };
            if matches!(next.place, Place::Inside { .. }) {
                return None;
            }
            let c = mesh.tri(triangle).vertices.map(|v| xy(mesh, v));
            let shortest = (0..3)
                .map(|i| (c[(i + 1) % 3] - c[i]).norm())
                .fold(f64::INFINITY, f64::min);
            // How far the stub reaches from the crossing, along the path between them,
            // not straight across: a cubic that loops back to end 5e-3 from a crossing
            // it made 0.2 of its length earlier had its whole loop dropped (proptest).
            let (g0, g1) = (next.g.min(tip.g), next.g.max(tip.g));
            let joints = (g0.floor() as usize + 1..)
                .map(|k| k as f64)
                .take_while(|&k| k < g1);
            let length = (0..=16)
                .map(|i| g0 + (g1 - g0) * i as f64 / 16.0)
                .chain(joints)
                .map(|g| (path.point_at(g) - next.point).norm())
                .fold(0.0, f64::max);
            (length < 0.25 * shortest && length < 0.9 * tol).then_some(length)
        };
        if list.len() > 2
            && list[0].g == 0.0
            && let Some(length) = stub(&list[0], &list[1])
        {
            list.remove(0);
            reach = reach.max(length);
        }
        let n = list.len();
        if n > 2
            && list[n - 1].g == last_g
            && let Some(length) = stub(&list[n - 1], &list[n - 2])
        {
            list.pop();
            reach = reach.max(length);
        }
    }
    reach
}

/// Whether every control point of segment `segment` of path `j` lies within 1e-9 of the
/// edge's length from the edge's line (the segment is straight along it, to rounding).
fn along_segment(
    paths: &[CutPath],
    j: usize,
    segment: usize,
    pa: Point2<f64>,
    pb: Point2<f64>,
) -> bool {
    let Some(seg) = paths.get(j).and_then(|p| p.segments().get(segment)) else {
        return false;
    };
    let len = (pb - pa).norm();
    seg.points()
        .iter()
        .all(|q| orient2d(&pa, &pb, q).abs() <= ON_EDGE * len * len)
}

/// The edges that may meet the paths: the edges whose boxes overlap a box holding a
/// piece of a path — for a straight segment a box per quarter of the broad phase's
/// length scale (a quarter cell on a compact sheet) along it, for a curve the crossing
/// cull's boxes of its pieces, the coarsest within that quarter or else the finest (each
/// holds its piece of the segment, so no crossing is missed; a short curve, as a
/// progressive cut's stretch is, has its whole box) — found through the grid cells under
/// those boxes. Testing the triangles' and edges' own boxes, not just taking every edge
/// in those cells, leaves a quarter of the edges for the exact test (1,788 edges for the
/// punch of the 50 x 50 sheet before).
fn candidate_edges(mesh: &Mesh, grid: &BroadPhase, paths: &[CutPath]) -> Vec<EdgeId> {
    // The boxes' size, as a fraction of the length scale.
    const QUARTER: f64 = 0.25;
    let scale = grid.length_scale();
    let pad = nalgebra::Vector2::new(1.0, 1.0) * (ON_EDGE * scale);
    let mut boxes: Vec<Aabb> = Vec::new();
    for path in paths {
        for (i, seg) in path.segments().iter().enumerate() {
            if seg.degree() == 1 {
                // The part of the segment over the sheet, a quarter of the scale at a time.
                let (p0, q0) = (seg.start(), seg.end());
                let Some((u0, u1)) = grid.clip(p0, q0) else {
                    continue;
                };
                let (p, q) = (p0 + (q0 - p0) * u0, p0 + (q0 - p0) * u1);
                let steps = ((q - p).norm() / (QUARTER * scale)).ceil().clamp(1.0, 1e6) as usize;
                boxes.extend((0..steps).map(|k| {
                    let (a, b) = (
                        p + (q - p) * (k as f64 / steps as f64),
                        p + (q - p) * ((k + 1) as f64 / steps as f64),
                    );
                    Aabb {
                        min: a.inf(&b) - pad,
                        max: a.sup(&b) + pad,
                    }
                }));
            } else {
                boxes.extend(path.piece_boxes(i, QUARTER * scale).iter().map(|b| Aabb {
                    min: b.min - pad,
                    max: b.max + pad,
                }));
            }
        }
    }
    let mut edges: Vec<EdgeId> = Vec::new();
    // Cell by cell, each triangle there against the boxes over that cell: a cell lies
    // under several boxes (a fine box is a fifth of a cell on the punch), and going box
    // by box read each of its triangles once per box.
    let mut under: Vec<(usize, u32)> = Vec::with_capacity(2 * boxes.len());
    for (i, b) in boxes.iter().enumerate() {
        under.extend(grid.cells_in(b.min, b.max).map(|c| (c, i as u32)));
    }
    // Each (cell, box) once: the same order as sorting the pairs.
    crate::sort::sort_by_whole_key(&mut under, |&(c, i)| ((c as u64) << 32) | u64::from(i));
    let mut over: SmallVec<[Aabb; 16]> = SmallVec::new();
    for run in under.chunk_by(|x, y| x.0 == y.0) {
        over.clear();
        for &(_, i) in run {
            over.push(boxes[i as usize]);
        }
        // The boxes over a cell cover a thin band of it: a triangle clear of the band's
        // box meets none of them (most of a cell's triangles), tested once instead of
        // box by box.
        let band = over.iter().skip(1).fold(over[0], |u, b| Aabb {
            min: u.min.inf(&b.min),
            max: u.max.sup(&b.max),
        });
        for &t in grid.cell(run[0].0) {
            let corners = mesh.tri(t).vertices.map(|v| xy(mesh, v));
            let triangle = Aabb::of(&corners);
            if !band.overlaps(&triangle) {
                continue;
            }
            // An edge's box lies in its triangle's, so only the boxes over the triangle
            // can meet it: usually one or two of the cell's several.
            let hits = overlapping(&over, &triangle);
            if hits == 0 {
                continue;
            }
            for (k, &e) in mesh.tri(t).edges.iter().enumerate() {
                // Edge k joins corners k and k + 1.
                let ends = Aabb::of(&[corners[k], corners[(k + 1) % 3]]);
                if overlaps_any_of(&over, hits, &ends) {
                    edges.push(e);
                }
            }
        }
    }
    crate::sort::sort_by_whole_key(&mut edges, |e| e.0);
    edges.dedup();
    edges
}

/// Which of `boxes` overlap `b`, as bits (bit i for box i; every bit set past the 64th
/// box, so those are always tested), without a branch per box: most triangles in a cell
/// under the path overlap none of its boxes, and testing them one by one with an early
/// exit mispredicted (perf).
fn overlapping(boxes: &[Aabb], b: &Aabb) -> u64 {
    let mut hits = boxes.iter().enumerate().fold(0u64, |hits, (i, o)| {
        let hit = (o.min.x <= b.max.x)
            & (b.min.x <= o.max.x)
            & (o.min.y <= b.max.y)
            & (b.min.y <= o.max.y);
        hits | (u64::from(hit) << (i & 63))
    });
    if boxes.len() > 64 && hits != 0 {
        hits = u64::MAX;
    }
    hits
}

/// Whether `b` overlaps one of the boxes named by the bits `among` (from
/// [`overlapping`]; all bits set means every box).
fn overlaps_any_of(boxes: &[Aabb], among: u64, b: &Aabb) -> bool {
    let meets = |o: &Aabb| {
        (o.min.x <= b.max.x) & (b.min.x <= o.max.x) & (o.min.y <= b.max.y) & (b.min.y <= o.max.y)
    };
    if among == u64::MAX {
        return boxes.iter().any(meets);
    }
    let mut bits = among;
    while bits != 0 {
        if meets(&boxes[bits.trailing_zeros() as usize]) {
            return true;
        }
        bits &= bits - 1;
    }
    false
}

/// The triangle holding `p` in material space and its barycentric coordinates, if any.
/// Exact orientation tests decide containment.
pub(super) fn locate_point(
    mesh: &Mesh,
    grid: &BroadPhase,
    p: Point2<f64>,
) -> Option<(TriangleId, [f64; 3])> {
    let mut best: Option<(TriangleId, [f64; 3])> = None;
    for t in grid
        .cells_in(p, p)
        .flat_map(|c| grid.cell(c).iter().copied())
    {
        let c = mesh.tri(t).vertices.map(|v| xy(mesh, v));
        // A triangle holding `p` holds it in its box: four comparisons rule out most of
        // the cell's triangles before three exact orientations would (a flower's 72
        // corners, each located, spent 2% of its cut in them).
        if !Aabb::of(&c).overlaps(&Aabb { min: p, max: p }) {
            continue;
        }
        let o = [
            orient2d(&c[1], &c[2], &p),
            orient2d(&c[2], &c[0], &p),
            orient2d(&c[0], &c[1], &p),
        ];
        if o.iter().all(|&x| x >= 0.0) {
            let bary = barycentric(&c, &p);
            if best.is_none_or(|(_, b)| min3(&bary) > min3(&b)) {
                best = Some((t, bary));
            }
        }
    }
    best
}

/// Where a tip inside triangle `t` goes: inside it, or — when it lies within the
/// conformity check's tolerance (1e-9 of the edge's length) of an edge or a vertex — on
/// that edge or vertex, so that the vertex the tip becomes is shared by the triangles
/// there instead of hanging on their edge (the fuzzer found a tip 8e-18 from an edge).
fn tip_place(mesh: &Mesh, t: TriangleId, bary: [f64; 3]) -> Place {
    let c = mesh.tri(t).vertices.map(|v| xy(mesh, v));
    let twice_area = (c[1] - c[0]).perp(&(c[2] - c[0])).abs();
    let mut snapped = bary;
    for k in 0..3 {
        // Corner k is opposite the edge from corner k+1 to corner k+2.
        let edge = (c[(k + 2) % 3] - c[(k + 1) % 3]).norm();
        let distance = bary[k] * twice_area / edge;
        if distance.abs() < ON_EDGE * edge {
            snapped[k] = 0.0;
        }
    }
    // A coordinate already exactly 0 puts the point on the boundary too (a start 7e-18
    // inside the sheet had its third coordinate round to 0; kept inside, it met the
    // path's crossing of that edge only after the crossings were merged, and the cut was
    // refused for a flat triangle between the two: proptest).
    if !snapped.contains(&0.0) {
        return Place::Inside { triangle: t, bary };
    }
    let total: f64 = snapped.iter().sum();
    if !(total > 0.0) {
        return Place::Inside { triangle: t, bary };
    }
    let snapped = snapped.map(|b| b / total);
    let on_boundary = if snapped.iter().filter(|&&b| b == 0.0).count() == 2 {
        snapped
            .iter()
            .position(|&b| b > 0.0)
            .map(|k| Place::Vertex(mesh.tri(t).vertices[k]))
    } else {
        super::places::boundary_place(mesh, t, &snapped)
    };
    on_boundary.unwrap_or(Place::Inside { triangle: t, bary })
}

/// How far round a point outside the sheet, in [`ON_EDGE`] of the grid's length scale,
/// [`outline_place_near`] looks for the triangles of outline edges near it.
const OUTLINE_SEARCH_OF_SCALE: f64 = 16.0;

/// The place on the outline within the conformity check's tolerance ([`ON_EDGE`] of the
/// edge's length) of `p`, a point outside every triangle, with its point there: the
/// nearest such outline edge's vertex, when `p` is that near it along the edge, or else
/// the edge. `None` when `p` is farther from the sheet.
fn outline_place_near(
    mesh: &Mesh,
    grid: &BroadPhase,
    p: Point2<f64>,
) -> Option<(Place, Point2<f64>)> {
    // A box this far round `p` finds the triangles of every outline edge up to sixteen
    // times the grid's length scale (about twice the mean edge) that `p` is near.
    let reach = OUTLINE_SEARCH_OF_SCALE * ON_EDGE * grid.length_scale();
    let around = Aabb {
        min: p - nalgebra::Vector2::repeat(reach),
        max: p + nalgebra::Vector2::repeat(reach),
    };
    let mut best: Option<(f64, Place, Point2<f64>)> = None;
    for t in grid
        .cells_in(around.min, around.max)
        .flat_map(|c| grid.cell(c).iter().copied())
    {
        let tri = mesh.tri(t);
        if !Aabb::of(&tri.vertices.map(|v| xy(mesh, v))).overlaps(&around) {
            continue;
        }
        for edge in tri.edges {
            let row = mesh.edge_row(edge);
            if row.triangles().1.is_some() {
                continue;
            }
            let [a, b] = row.vertices;
            let (pa, pb) = (xy(mesh, a), xy(mesh, b));
            let along = pb - pa;
            let len = along.norm();
            let s = ((p - pa).dot(&along) / (len * len)).clamp(0.0, 1.0);
            let foot = pa + along * s;
            let d = (p - foot).norm();
            if !(d <= ON_EDGE * len) || best.is_some_and(|(e, _, _)| e <= d) {
                continue;
            }
            best = Some(if s <= ON_EDGE {
                (d, Place::Vertex(a), pa)
            } else if 1.0 - s <= ON_EDGE {
                (d, Place::Vertex(b), pb)
            } else {
                (d, Place::Edge { edge, s }, foot)
            });
        }
    }
    best.map(|(_, place, point)| (place, point))
}

fn min3(b: &[f64; 3]) -> f64 {
    b[0].min(b[1]).min(b[2])
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::{Event, Place, sort_along};
    use crate::mesh::VertexId;

    proptest! {
        /// The integer-key sort orders events exactly as a stable sort by `total_cmp`:
        /// ties (drawn often from a few values), signed zeros and NaN included.
        #[test]
        fn events_sort_as_a_stable_sort_by_total_order(
            picks in prop::collection::vec(0usize..8, 0..60),
        ) {
            let values = [0.0, -0.0, 1.0, 0.5, 2.25, f64::NAN, 1e-300, 3.0];
            let events: Vec<Event> = picks
                .iter()
                .enumerate()
                .map(|(i, &k)| Event {
                    g: values[k],
                    place: Place::Vertex(VertexId::from_index(i)),
                    point: nalgebra::Point2::origin(),
                })
                .collect();
            let mut stable = events.clone();
            stable.sort_by(|x, y| x.g.total_cmp(&y.g));
            let mut ours = events;
            sort_along(&mut ours);
            let ids = |list: &[Event]| list.iter().map(|e| e.place).collect::<Vec<_>>();
            prop_assert_eq!(ids(&ours), ids(&stable));
        }
    }
}
