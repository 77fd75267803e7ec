//! Triangulate every crossed triangle in its own rest-space frame, create the new
//! vertices, replace the triangles (index replacement) and mark the incision's edges.

use rustc_hash::FxHashMap;

use nalgebra::{Point2, Point3};

use super::intersect::path_intersection;
use super::places::{ON_EDGE, Place};
use super::plan::Plan;
use crate::curve::CutPath;
use crate::delaunay::{TriangleInput, Triangulation, triangulate_into};
use crate::geometry::{opposite_signs, orient2d};
use crate::mesh::{EdgeId, Mesh, NewVertex, TriangleId, VertexId, VertexSource};
use crate::{Error, Result};

/// tan(1e-6 degrees): a child of a snapped cut with a smaller angle is degenerate.
const MIN_CHILD_ANGLE_TANGENT: f64 = 1.745_329_251_994_329_8e-8;

/// What applying the plan did.
#[derive(Clone, Debug, Default)]
pub(super) struct Applied {
    /// The replaced triangles (their slots now hold their first child).
    pub replaced: Vec<TriangleId>,
    /// Endpoints of the incision's edges.
    pub crack_vertices: Vec<VertexId>,
    /// Number of edges marked as incision.
    pub crack_edges: usize,
    /// Where each created vertex came from.
    pub sources: Vec<NewVertex>,
    /// Vertex count before the cut.
    pub vertices_before: usize,
    /// Triangle count before the cut.
    pub triangles_before: usize,
}

/// One triangle's triangulation, in plan point indices: its children and incision
/// segments as ranges of the lists all crossed triangles share ([`Retriangulations`]).
struct Retriangulated {
    triangle: TriangleId,
    children: std::ops::Range<usize>,
    incision: std::ops::Range<usize>,
}

/// The children and incision segments of every crossed triangle, one list each: a list
/// per triangle, with the triangulation's own two, was more than half of a punch's
/// allocations (417 of 726, DHAT).
#[derive(Default)]
struct Retriangulations {
    children: Vec<[usize; 3]>,
    incision: Vec<(usize, usize)>,
}

/// A triangle's rest-space frame: an isometry of its plane onto 2D, counter-clockwise.
fn frame(corners: &[Point3<f64>; 3]) -> [Point2<f64>; 3] {
    let e1 = corners[1] - corners[0];
    let e2 = corners[2] - corners[0];
    let u = e1.normalize();
    let n = e1.cross(&e2);
    let w = n.cross(&e1).normalize();
    [
        Point2::origin(),
        Point2::new(e1.norm(), 0.0),
        Point2::new(e2.dot(&u), e2.dot(&w)),
    ]
}

fn combine(c: &[Point2<f64>; 3], b: &[f64; 3]) -> Point2<f64> {
    Point2::from(c[0].coords * b[0] + c[1].coords * b[1] + c[2].coords * b[2])
}

/// The places of all points a cut creates or uses, with an index of the existing
/// vertices among them.
struct Places {
    list: Vec<Place>,
    of_vertex: FxHashMap<VertexId, usize>,
}

impl Places {
    fn vertex(&mut self, v: VertexId) -> usize {
        *self.of_vertex.entry(v).or_insert_with(|| {
            self.list.push(Place::Vertex(v));
            self.list.len() - 1
        })
    }

    fn push(&mut self, place: Place) -> usize {
        self.list.push(place);
        self.list.len() - 1
    }
}

/// Whether every triangle of `children` turns the same way as `parent` (a plane triangle
/// they lie in), exactly: each projected onto the coordinate plane across the parent's
/// largest normal component, where the parent's projection is not flat. The parent's
/// plane and turn are found once for all its children.
fn children_turn_like(mesh: &Mesh, parent: [VertexId; 3], children: &[[VertexId; 3]]) -> bool {
    let p = parent.map(|v| mesh.pos(v));
    let normal = (p[1] - p[0]).cross(&(p[2] - p[0]));
    let axis = normal.iamax();
    let project = |q: Point3<f64>| match axis {
        0 => Point2::new(q.y, q.z),
        1 => Point2::new(q.z, q.x),
        _ => Point2::new(q.x, q.y),
    };
    let turn = |c: [VertexId; 3]| {
        let q = c.map(|v| project(mesh.pos(v)));
        orient2d(&q[0], &q[1], &q[2])
    };
    let reference = turn(parent);
    children.iter().all(|&child| {
        let own = turn(child);
        reference != 0.0 && own != 0.0 && !opposite_signs(reference, own)
    })
}

/// `strict`: refuse children with an angle under 1e-6 degrees (a snapped cut then falls
/// back to cutting without snapping).
pub(super) fn apply(
    mesh: &mut Mesh,
    plan: &Plan,
    paths: &[CutPath],
    strict: bool,
) -> Result<Applied> {
    let mut places = Places {
        list: plan.points.iter().map(|p| p.place).collect(),
        of_vertex: FxHashMap::default(),
    };
    for (i, p) in places.list.iter().enumerate() {
        if let Place::Vertex(v) = *p {
            places.of_vertex.insert(v, i);
        }
    }
    // In id order, each once: a sorted table (a tree set's nodes cost more to build
    // than sorting a few hundred ids).
    let mut touched: Vec<TriangleId> = plan.work.iter().map(|w| w.0).collect();
    for e in plan.edge_points.keys() {
        let (a, b) = mesh.edge_row(*e).triangles();
        touched.push(a);
        touched.extend(b);
    }
    crate::sort::sort_by_whole_key(&mut touched, |t| t.0);
    touched.dedup();
    // Room for the corners the retriangulations name: a band of triangles has about
    // half as many vertices as triangles, and its outline more (growing this index and
    // the plan's of vertex points was 0.4% of the punch's instructions).
    places.of_vertex.reserve(2 * touched.len());
    let mut jobs = Vec::with_capacity(touched.len());
    let mut scratch = Scratch::default();
    // A crossed triangle has a handful of children and incision segments.
    let mut all = Retriangulations {
        children: Vec::with_capacity(8 * touched.len()),
        incision: Vec::with_capacity(4 * touched.len()),
    };
    for &t in &touched {
        jobs.push(retriangulate(
            mesh,
            plan,
            paths,
            t,
            &mut places,
            &mut scratch,
            &mut all,
        )?);
    }
    // Create the new vertices: rest position interpolated from the element they lie in
    // (their texture coordinates are each child's, interpolated in its parent).
    let vertices_before = mesh.vertex_count();
    let triangles_before = mesh.triangle_count();
    let mut vertex_of = Vec::with_capacity(places.list.len());
    let mut sources = Vec::new();
    for place in &places.list {
        let made = match *place {
            Place::Vertex(v) => Ok(v),
            Place::Edge { edge, s } => {
                let [a, b] = mesh.edge_row(edge).vertices;
                sources.push(VertexSource::OnEdge { a, b, s });
                let pos = mesh.pos(a) + (mesh.pos(b) - mesh.pos(a)) * s;
                mesh.add_vertex(pos)
            }
            Place::Inside { triangle, bary } => {
                let v = mesh.tri(triangle).vertices;
                sources.push(VertexSource::Inside { corners: v, bary });
                let p = v.map(|x| mesh.pos(x).coords);
                let pos = Point3::from(p[0] * bary[0] + p[1] * bary[1] + p[2] * bary[2]);
                mesh.add_vertex(pos)
            }
        };
        match made {
            Ok(v) => vertex_of.push(v),
            Err(e) => {
                mesh.truncate_isolated_vertices(vertices_before);
                return Err(e);
            }
        }
    }
    let children: Vec<[VertexId; 3]> = all
        .children
        .iter()
        .map(|c| c.map(|i| vertex_of[i]))
        .collect();
    let replacements: Vec<(TriangleId, &[[VertexId; 3]])> = jobs
        .iter()
        .map(|j| (j.triangle, &children[j.children.clone()]))
        .collect();
    // The incision as vertex pairs; edges along an existing edge are read before the
    // replacement renumbers edges.
    let mut crack_pairs: Vec<(VertexId, VertexId)> = jobs
        .iter()
        .flat_map(|j| {
            all.incision[j.incision.clone()]
                .iter()
                .map(|&(a, b)| (vertex_of[a], vertex_of[b]))
        })
        .collect();
    for &(e, a, b) in &plan.along {
        crack_pairs.extend(along_chain(mesh, plan, e, a, b, &vertex_of));
    }
    if strict {
        for (t, children) in &replacements {
            for c in children.iter() {
                let p = c.map(|v| mesh.pos(v));
                // Every angle above 1e-6 degrees, judged by its tangent (an angle is at
                // least that wide when its cosine side is not positive and it is not
                // empty): no arc tangent for each corner of each child.
                let wide_enough = (0..3).all(|i| {
                    let (u, w) = (p[(i + 1) % 3] - p[i], p[(i + 2) % 3] - p[i]);
                    let (sine, cosine) = (u.cross(&w).norm(), u.dot(&w));
                    if cosine > 0.0 {
                        sine > cosine * MIN_CHILD_ANGLE_TANGENT
                    } else {
                        sine > 0.0 || cosine < 0.0
                    }
                });
                if !wide_enough {
                    mesh.truncate_isolated_vertices(vertices_before);
                    return Err(Error::edit(
                        format!("triangle {t}"),
                        "a child would be degenerate",
                    ));
                }
            }
        }
    }
    // The children were triangulated in the parent's own frame; their corners' rest
    // positions were computed apart from it, and the two roundings can disagree on a
    // child thin enough (a tip 1e-13 from a corner, 2e-20 rad wide: fuzz). Judged
    // exactly in the rest positions, every child must turn the way its parent does.
    for (t, children) in &replacements {
        let parent = mesh.tri(*t).vertices;
        if !children_turn_like(mesh, parent, children) {
            mesh.truncate_isolated_vertices(vertices_before);
            return Err(Error::edit(
                format!("triangle {t}"),
                "a child would be inverted or flat in rest space",
            ));
        }
    }
    if let Err(e) = mesh.replace_triangles_in_place(&replacements) {
        mesh.truncate_isolated_vertices(vertices_before);
        return Err(e);
    }
    let mut crack_vertices = Vec::new();
    let mut crack_edges = 0;
    for (a, b) in crack_pairs {
        // A stretch of path along the outline opens nothing: the edge is not marked (it
        // was, and a cut reporting no change left the outline marked as a crack).
        if let Some(e) = mesh.edge_between(a, b)
            && (mesh.edge_row(e).triangles().1.is_some() || mesh.edge_row(e).is_crack())
        {
            crack_edges += 1;
            mesh.set_crack(e, true);
            crack_vertices.push(a);
            crack_vertices.push(b);
        }
    }
    crate::sort::sort_by_whole_key(&mut crack_vertices, |v| v.0);
    crack_vertices.dedup();
    let sources = vertex_of
        .iter()
        .filter(|v| v.index() >= vertices_before)
        .zip(sources)
        .map(|(&id, source)| NewVertex { id, source })
        .collect();
    Ok(Applied {
        replaced: jobs.iter().map(|j| j.triangle).collect(),
        crack_vertices,
        crack_edges,
        sources,
        vertices_before,
        triangles_before,
    })
}

/// The sub-edges of edge `e` between plan points `a` and `b` (both on it), as vertex pairs.
fn along_chain(
    mesh: &Mesh,
    plan: &Plan,
    e: EdgeId,
    a: usize,
    b: usize,
    vertex_of: &[VertexId],
) -> Vec<(VertexId, VertexId)> {
    let [v0, v1] = mesh.edge_row(e).vertices;
    let s_of = |i: usize| match plan.points[i].place {
        Place::Vertex(v) if v == v0 => 0.0,
        Place::Vertex(_) => 1.0,
        Place::Edge { s, .. } => s,
        Place::Inside { .. } => 0.0,
    };
    let mut chain: Vec<(f64, VertexId)> = vec![(0.0, v0), (1.0, v1)];
    if let Some(list) = plan.edge_points.get(&e) {
        chain.extend(list.iter().map(|&i| (s_of(i), vertex_of[i])));
    }
    chain.sort_by(|x, y| x.0.total_cmp(&y.0));
    let (lo, hi) = (s_of(a).min(s_of(b)), s_of(a).max(s_of(b)));
    let inside: Vec<VertexId> = chain
        .iter()
        .filter(|(s, _)| *s >= lo && *s <= hi)
        .map(|c| c.1)
        .collect();
    inside.windows(2).map(|w| (w[0], w[1])).collect()
}

/// The tables one triangle's retriangulation fills, kept across the crossed triangles so
/// their memory is reused (they were eight allocations a triangle, 1,178 of a punch's
/// 2,725).
#[derive(Default)]
struct Scratch {
    input: TriangleInput,
    /// Plan point index of each local point past the corners.
    global: Vec<usize>,
    /// One side's plan points, by their parameter from the side's first corner.
    side: Vec<(f64, usize)>,
    constraints: Vec<Constraint>,
    result: Triangulation,
}

/// Build and triangulate one crossed triangle's point set in its rest-space frame.
fn retriangulate(
    mesh: &Mesh,
    plan: &Plan,
    paths: &[CutPath],
    t: TriangleId,
    places: &mut Places,
    scratch: &mut Scratch,
    all: &mut Retriangulations,
) -> Result<Retriangulated> {
    let tri = *mesh.tri(t);
    let corners3 = mesh.corners_of(t);
    let frame = frame(&corners3);
    let Scratch {
        input,
        global,
        side,
        constraints,
        result,
    } = scratch;
    input.points.clear();
    input.points.extend_from_slice(&frame);
    for list in &mut input.sides {
        list.clear();
    }
    input.constraints.clear();
    global.clear();
    constraints.clear();
    let corner_of = |v: VertexId| tri.vertices.iter().position(|&c| c == v);
    for k in 0..3 {
        let e = tri.edges[k];
        let forward = mesh.edge_row(e).vertices[0] == tri.vertices[k];
        if let Some(list) = plan.edge_points.get(&e) {
            side.clear();
            side.extend(list.iter().map(|&i| match plan.points[i].place {
                Place::Edge { s, .. } => (if forward { s } else { 1.0 - s }, i),
                _ => (0.5, i),
            }));
            side.sort_by(|x, y| x.0.total_cmp(&y.0));
            for &(u, i) in side.iter() {
                let local = input.points.len();
                input
                    .points
                    .push(frame[k] + (frame[(k + 1) % 3] - frame[k]) * u);
                input.sides[k].push(local);
                global.push(i);
            }
        }
    }
    let work = plan
        .work
        .binary_search_by_key(&t, |w| w.0)
        .ok()
        .map(|k| &plan.work[k].1);
    if let Some(w) = work {
        for &i in &w.interior {
            let Place::Inside { bary, .. } = plan.points[i].place else {
                continue;
            };
            input.points.push(combine(&frame, &bary));
            global.push(i);
        }
    }
    let local_of = |i: usize, global: &[usize]| -> Option<usize> {
        match plan.points.get(i).map(|p| p.place) {
            Some(Place::Vertex(v)) => corner_of(v),
            _ => global.iter().position(|&g| g == i).map(|k| k + 3),
        }
    };
    if let Some(w) = work {
        for &(a, b) in &w.constraints {
            let (Some(la), Some(lb)) = (local_of(a, global), local_of(b, global)) else {
                return Err(Error::edit(
                    format!("triangle {t}"),
                    "an incision segment ends outside it",
                ));
            };
            let chord = plan.chord_of.get(&(a, b)).map(|&k| {
                let c = &plan.chords[k];
                Stretch {
                    path: c.path,
                    g: (c.g0, c.g1),
                }
            });
            constraints.push(Constraint {
                ends: (la, lb),
                stretch: chord,
            });
        }
    }
    let material = tri.vertices.map(|v| mesh.pos(v).xy());
    split_crossing_constraints(input, constraints, global, places, t, paths, &material)?;
    input.constraints.extend(constraints.iter().map(|c| c.ends));
    triangulate_into(input, result).map_err(|e| match e {
        Error::InvalidEdit { reason, .. } => Error::edit(format!("triangle {t}"), reason),
        other => other,
    })?;
    // Corners map to their vertex through a point of their own, made on demand.
    let corner_points = tri.vertices.map(|v| places.vertex(v));
    let map = |l: usize| {
        if l < 3 {
            corner_points[l]
        } else {
            global[l - 3]
        }
    };
    let (children, incision) = (all.children.len(), all.incision.len());
    all.children
        .extend(result.triangles.iter().map(|c| c.map(map)));
    all.incision
        .extend(result.constraint_edges.iter().map(|e| (map(e.0), map(e.1))));
    Ok(Retriangulated {
        triangle: t,
        children: children..all.children.len(),
        incision: incision..all.incision.len(),
    })
}

/// The stretch of a path a straight incision segment stands for.
#[derive(Copy, Clone, Debug)]
struct Stretch {
    path: usize,
    g: (f64, f64),
}

/// An incision segment in local indices.
#[derive(Copy, Clone, Debug)]
struct Constraint {
    ends: (usize, usize),
    stretch: Option<Stretch>,
}

/// The path point (not a corner) within a billionth of the triangle's size of `x`, if
/// any: where incision segments cross there, they meet at that point. A path's one
/// self-crossing beside a near-cusp is where several pairs of its short chords cross;
/// each pair's exact crossing is that same point, and making it a new point each time
/// left points 1e-13 apart whose chords kept crossing until the rounds ran out
/// (proptest). Every point past the corners lies on a path, so the crack stays on them; a
/// corner may not.
fn point_at(input: &TriangleInput, x: Point2<f64>) -> Option<usize> {
    let corners = &input.points[..3];
    let size = (0..3)
        .map(|k| (corners[(k + 1) % 3] - corners[k]).norm())
        .fold(0.0, f64::max);
    (3..input.points.len()).find(|&k| (input.points[k] - x).norm() <= ON_EDGE * size)
}

/// Split the crossing segments `i` and `j` at the existing point `e` instead of a new
/// one (each unless `e` already ends it), at the fractions `s` along them where they
/// cross, for their stretches of path.
fn route_through(constraints: &mut Vec<Constraint>, i: usize, j: usize, e: usize, s: (f64, f64)) {
    for (k, s) in [(i, s.0), (j, s.1)] {
        let c = constraints[k];
        if c.ends.0 == e || c.ends.1 == e {
            continue;
        }
        let part = |first: bool| {
            c.stretch.map(|st| {
                let m = st.g.0 + (st.g.1 - st.g.0) * s;
                Stretch {
                    path: st.path,
                    g: if first { (st.g.0, m) } else { (m, st.g.1) },
                }
            })
        };
        constraints[k] = Constraint {
            ends: (c.ends.0, e),
            stretch: part(true),
        };
        constraints.push(Constraint {
            ends: (e, c.ends.1),
            stretch: part(false),
        });
    }
}

/// Where two incision segments cross inside the triangle (a path crossing itself, or two
/// cuts crossing), add the crossing point and split both segments there. The point is
/// where the paths themselves cross (Newton from the chords' crossing), so it lies on both.
#[allow(clippy::too_many_arguments)]
fn split_crossing_constraints(
    input: &mut TriangleInput,
    constraints: &mut Vec<Constraint>,
    global: &mut Vec<usize>,
    places: &mut Places,
    t: TriangleId,
    paths: &[CutPath],
    material: &[Point2<f64>; 3],
) -> Result<()> {
    let p = |input: &TriangleInput, i: usize| input.points[i];
    // Each round resolves one crossing; paths that overlap themselves to rounding can make
    // crossings without end (the fuzzer found one that took seconds a triangle with a
    // bound of 10,000, and 0.9 s with 256): a round costs a pass over all constraint
    // pairs, and 64 crossings inside one triangle are more than any real cut makes.
    for _round in 0..64 {
        let mut found = None;
        'search: for i in 0..constraints.len() {
            for j in i + 1..constraints.len() {
                let ((a, b), (c, d)) = (constraints[i].ends, constraints[j].ends);
                if a == c || a == d || b == c || b == d {
                    continue;
                }
                let (pa, pb, pc, pd) = (p(input, a), p(input, b), p(input, c), p(input, d));
                let o1 = orient2d(&pa, &pb, &pc);
                let o2 = orient2d(&pa, &pb, &pd);
                let o3 = orient2d(&pc, &pd, &pa);
                let o4 = orient2d(&pc, &pd, &pb);
                if opposite_signs(o1, o2) && opposite_signs(o3, o4) {
                    let s1 = o3 / (o3 - o4);
                    let s2 = o1 / (o1 - o2);
                    found = Some((i, j, s1, s2, pa + (pb - pa) * s1));
                    break 'search;
                }
            }
        }
        let Some((i, j, s1, s2, x)) = found else {
            return Ok(());
        };
        let local_frame = [input.points[0], input.points[1], input.points[2]];
        let (ci, cj) = (constraints[i], constraints[j]);
        if let Some(e) = point_at(input, x) {
            route_through(constraints, i, j, e, (s1, s2));
            continue;
        }
        let at = |s: f64, st: Option<Stretch>| st.map(|st| (st, st.g.0 + (st.g.1 - st.g.0) * s));
        let (a1, a2) = (at(s1, ci.stretch), at(s2, cj.stretch));
        let crossing = match (a1, a2) {
            (Some((st1, g1)), Some((st2, g2))) => {
                path_intersection(&paths[st1.path], st1.g, &paths[st2.path], st2.g, (g1, g2))
                    .map(|(_, _, q)| crate::geometry::barycentric(material, &q))
            }
            _ => None,
        };
        let exact = crossing.filter(|b| b.iter().all(|&x| x > ON_EDGE));
        if exact.is_none()
            && let (Some(st1), Some(st2)) = (ci.stretch, cj.stretch)
        {
            // The chords cross but the paths do not here (they only pass close): refine
            // both at their path midpoints and look again.
            let middle = |st: Stretch| {
                let gm = 0.5 * (st.g.0 + st.g.1);
                let q = paths[st.path].point_at(gm);
                (gm, crate::geometry::barycentric(material, &q))
            };
            let (m1, m2) = (middle(st1), middle(st2));
            let inside = |(_, bary): (f64, [f64; 3])| bary.iter().all(|&x| x > ON_EDGE);
            if inside(m1) && inside(m2) {
                for (idx, c, st, (gm, bary)) in [(i, ci, st1, m1), (j, cj, st2, m2)] {
                    let local = input.points.len();
                    input.points.push(combine(&local_frame, &bary));
                    global.push(places.push(Place::Inside { triangle: t, bary }));
                    constraints[idx] = Constraint {
                        ends: (c.ends.0, local),
                        stretch: Some(Stretch {
                            path: st.path,
                            g: (st.g.0, gm),
                        }),
                    };
                    constraints.push(Constraint {
                        ends: (local, c.ends.1),
                        stretch: Some(Stretch {
                            path: st.path,
                            g: (gm, st.g.1),
                        }),
                    });
                }
                continue;
            }
            // No way between them inside the triangle. Where the paths do cross, just
            // beyond it, the chords branch here, where they cross (within both chords'
            // reach of their paths): a merge took one stretch's chord through a vertex
            // beside the crossing and left the other's (a path crossing itself 7.5e-4
            // from a vertex, its first passage taken through the vertex, its second not),
            // and the cut was refused (proptest).
            if crossing.is_none() {
                return Err(Error::edit(
                    format!("triangle {t}"),
                    "two stretches of path pass too close to resolve",
                ));
            }
        }
        let bary = exact.unwrap_or_else(|| crate::geometry::barycentric(&local_frame, &x));
        let x = combine(&local_frame, &bary);
        if let Some(e) = point_at(input, x) {
            route_through(constraints, i, j, e, (s1, s2));
            continue;
        }
        let local = input.points.len();
        input.points.push(x);
        global.push(places.push(Place::Inside { triangle: t, bary }));
        route_through(constraints, i, j, local, (s1, s2));
    }
    Err(Error::edit(
        format!("triangle {t}"),
        "too many crossing incision segments",
    ))
}
