//! Cuts forced to meet each other where the mesh is most fragile: on an edge, at a
//! vertex, within 1e-12 of either, and exactly at a vertex of an earlier crack. Each
//! result must be conformal, hold no flat or near-zero-area triangle, keep its area, put
//! its crack on the paths, and report the pieces an independent count finds.

mod common;

use std::collections::HashMap;

use common::invariants::{Before, assert_cut_invariants};
use incise::curve::CutPath;
use incise::cut::CutOptions;
use incise::refine::RefineOptions;
use incise::{EdgeKind, Mesh, TriangleId};
use nalgebra::{Point2, Vector2};
use proptest::prelude::*;

/// A triangle smaller than this fraction of the sheet's mean triangle is "near zero":
/// a cut that leaves one has made a sliver no bisection mends. (The cutter passes a
/// path through a vertex it would otherwise cross an edge a thousandth of an edge from,
/// so a cut's smallest triangles stay far above this.)
const NEAR_ZERO_AREA: f64 = 1e-8;

/// Where the cuts are made to meet.
#[derive(Copy, Clone, Debug)]
enum Meeting {
    /// At a point of an edge: the cell's diagonal, bottom or left side at parameter `s`.
    Edge { side: u8, s: f64 },
    /// At the cell's lower-left vertex.
    Vertex,
}

/// The point of an n x n unit grid's cell where the cuts meet, the cell given as a
/// fraction of the sheet, moved by `nudge` (zero, or within 1e-12 of the point).
fn meeting_point(n: usize, cell: (f64, f64), at: Meeting, nudge: Vector2<f64>) -> Point2<f64> {
    let cell = (
        (cell.0 * (n - 1) as f64) as usize,
        (cell.1 * (n - 1) as f64) as usize,
    );
    let h = 1.0 / (n - 1) as f64;
    let corner = Point2::new(cell.0 as f64 * h, cell.1 as f64 * h);
    let along = match at {
        Meeting::Vertex => Vector2::zeros(),
        Meeting::Edge { side: 0, s } => Vector2::new(s * h, s * h),
        Meeting::Edge { side: 1, s } => Vector2::new(s * h, 0.0),
        Meeting::Edge { s, .. } => Vector2::new(0.0, s * h),
    };
    corner + along + nudge
}

/// A cut through `x` in direction `angle`: a cubic whose midpoint is `x` (its control
/// points symmetric about it), or a polyline with a corner at `x` (bent there by up to
/// about 5 degrees). The corner is `x` itself: with it beside `x` (7e-3 to 2e-2 of the
/// reach away, as it once was) the cuts only nearly meet, three crossings of the paths
/// a ten-thousandth of a cell apart, which with node snapping off leaves triangles of
/// aspect ratio in the thousands (the snapping is what mends those); the property here
/// is about cuts that do meet.
fn cut_through(x: Point2<f64>, angle: f64, reach: f64, bend: f64, cubic: bool) -> CutPath {
    let u = Vector2::new(angle.cos(), angle.sin()) * reach;
    let w = Vector2::new(-u.y, u.x) * bend + u * 0.3;
    if cubic {
        CutPath::cubic(x - u, x - w, x + w, x + u).expect("distinct control points")
    } else {
        CutPath::polyline(&[x - u, x, x + u + w * 0.2]).expect("distinct points")
    }
}

/// The pieces counted from the triangle table alone: triangles that share an edge (the
/// same two vertex ids) are one piece; the two sides of a crack have their own copies.
fn pieces_by_flooding(mesh: &Mesh) -> usize {
    let n = mesh.triangle_count();
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(parent: &mut [usize], mut x: usize) -> usize {
        while parent[x] != x {
            parent[x] = parent[parent[x]];
            x = parent[x];
        }
        x
    }
    let mut first_on: HashMap<(u32, u32), usize> = HashMap::new();
    for t in 0..n {
        let v = mesh.triangles()[t].vertices;
        for k in 0..3 {
            let (a, b) = (v[k].0, v[(k + 1) % 3].0);
            let key = (a.min(b), a.max(b));
            if let Some(&other) = first_on.get(&key) {
                let (x, y) = (root(&mut parent, t), root(&mut parent, other));
                parent[x] = y;
            } else {
                first_on.insert(key, t);
            }
        }
    }
    (0..n).filter(|&t| root(&mut parent, t) == t).count()
}

/// Every property a cut here must keep, the paths cut so far given.
fn assert_sound(mesh: &Mesh, before: &Before, paths: &[&CutPath], pieces: usize) {
    assert_cut_invariants(mesh, before, paths);
    let mean = mesh.rest_area() / mesh.triangle_count() as f64;
    for t in 0..mesh.triangle_count() {
        let area = mesh.area(TriangleId(t as u32)).expect("a triangle");
        assert!(
            area >= NEAR_ZERO_AREA * mean,
            "triangle {t} has {:e} of the mean area",
            area / mean
        );
    }
    assert_eq!(pieces, pieces_by_flooding(mesh), "the report's pieces");
    assert_eq!(pieces, mesh.components().count, "the mesh's components");
}

/// Cut `paths` in one call on an n x n unit grid; the result must be sound.
fn assert_sound_cut_in_one_call(n: usize, paths: &[CutPath], snap: bool, refine: bool) {
    let mut mesh = Mesh::grid(n, n, 1.0, 1.0).unwrap();
    let before = Before::of(&mesh);
    let report = mesh
        .cut_all(paths, &options(snap, refine))
        .expect("a valid cut");
    let refs: Vec<&CutPath> = paths.iter().collect();
    assert_sound(&mesh, &before, &refs, report.pieces);
    assert_covered(&mesh, paths, &report);
}

/// Every point of `paths` more than the chordal tolerance inside the unit sheet lies
/// within the report's deviation of the crack.
fn assert_covered(mesh: &Mesh, paths: &[CutPath], report: &incise::CutReport) {
    let (tol, _) = common::sheet_tolerance(1.0, 1.0);
    let reach = report.max_deviation * (1.0 + common::invariants::DEVIATION_ACCURACY) + 1e-12;
    for path in paths {
        let uncovered =
            common::invariants::uncovered_point(mesh, path, tol, reach, Point2::new(1.0, 1.0));
        assert!(
            uncovered.is_none(),
            "path point and its distance from the crack: {uncovered:?}, reported {}",
            report.max_deviation
        );
    }
}

/// Cut `paths` one after the other on an n x n unit grid; every result must be sound.
fn assert_sound_cuts_one_after_another(n: usize, paths: &[CutPath], snap: bool, refine: bool) {
    let mut mesh = Mesh::grid(n, n, 1.0, 1.0).unwrap();
    let mut done: Vec<&CutPath> = Vec::new();
    for path in paths {
        let before = Before::of(&mesh);
        let report = mesh.cut(path, &options(snap, refine)).expect("a valid cut");
        done.push(path);
        assert_sound(&mesh, &before, &done, report.pieces);
        assert_covered(&mesh, std::slice::from_ref(path), &report);
    }
}

fn options(snap: bool, refine: bool) -> CutOptions {
    CutOptions {
        snap_fraction: if snap { 0.3 } else { 0.0 },
        refine: refine.then(RefineOptions::default),
        ..CutOptions::default()
    }
}

/// A random way of meeting: the kind of place, its parameter, and a nudge of at most
/// 1e-12 (or none).
fn meeting() -> impl Strategy<Value = (Meeting, Vector2<f64>)> {
    let at = prop_oneof![
        Just(Meeting::Vertex),
        (0u8..3, prop_oneof![Just(0.5), 0.01f64..0.99])
            .prop_map(|(side, s)| Meeting::Edge { side, s }),
    ];
    // Within 1e-12 in any direction, no further: two paths crossing a distance d off an
    // edge (within the conformity check's tolerance of it) meet on the edge, at the
    // crossing's foot there, d from both paths, and every crack vertex is checked on a
    // path to 1e-12 (a nudge of 1e-12 in each coordinate put the crossing 1.1e-12 off a
    // diagonal: proptest).
    let nudge = prop_oneof![
        Just(Vector2::zeros()),
        (0.0f64..1e-12, 0.0f64..std::f64::consts::TAU)
            .prop_map(|(r, angle)| Vector2::new(angle.cos(), angle.sin()) * r),
    ];
    (at, nudge)
}

/// One cut's shape: direction, reach, bend, and cubic or polyline.
fn shape() -> impl Strategy<Value = (f64, f64, f64, bool)> {
    (
        0.0f64..std::f64::consts::TAU,
        0.12f64..0.4,
        -0.5f64..0.5,
        any::<bool>(),
    )
}

/// Two or three cuts through one point, their directions spread over a half turn (a
/// quarter of it apart at least), so no two of them run along each other.
fn fan_through(x: Point2<f64>, shapes: &[(f64, f64, f64, bool)]) -> Vec<CutPath> {
    let m = shapes.len() as f64;
    let spread = std::f64::consts::PI / m;
    let base = shapes[0].0;
    shapes
        .iter()
        .enumerate()
        .map(|(k, &(angle, reach, bend, cubic))| {
            let jitter = 0.25 * spread * (angle / std::f64::consts::PI - 1.0);
            cut_through(x, base + k as f64 * spread + jitter, reach, bend, cubic)
        })
        .collect()
}

proptest! {
    #![proptest_config(common::config(256))]

    /// Two or three cuts, one after the other, all through one point on an edge or at
    /// a vertex (exactly, or within 1e-12): every result sound.
    #[test]
    fn cuts_meeting_on_an_edge_or_at_a_vertex_leave_no_sliver(
        n in 8usize..40,
        cell in (0.2f64..0.8, 0.2f64..0.8),
        (at, nudge) in meeting(),
        shapes in prop::collection::vec(shape(), 2..=3),
        snap in any::<bool>(),
        refine in any::<bool>(),
    ) {
        let paths = fan_through(meeting_point(n, cell, at, nudge), &shapes);
        assert_sound_cuts_one_after_another(n, &paths, snap, refine);
    }

    /// A second and third cut through exactly a vertex of the first cut's crack.
    #[test]
    fn cuts_through_an_earlier_crack_vertex_leave_no_sliver(
        n in 8usize..40,
        first in shape(),
        start in (0.3f64..0.7, 0.3f64..0.7),
        pick in any::<prop::sample::Index>(),
        later in prop::collection::vec(shape(), 1..=2),
        snap in any::<bool>(),
        refine in any::<bool>(),
    ) {
        let (angle, reach, bend, cubic) = first;
        let a = cut_through(Point2::new(start.0, start.1), angle, reach, bend, cubic);
        let mut mesh = Mesh::grid(n, n, 1.0, 1.0).unwrap();
        let before = Before::of(&mesh);
        let report = mesh.cut(&a, &options(snap, refine)).expect("a valid cut");
        assert_sound(&mesh, &before, &[&a], report.pieces);
        let crack: Vec<Point2<f64>> = mesh
            .edges()
            .iter()
            .filter(|e| e.kind() == EdgeKind::Crack)
            .flat_map(|e| e.vertices)
            .map(|v| mesh.position(v).unwrap().xy())
            .collect();
        prop_assume!(!crack.is_empty());
        let x = crack[pick.index(crack.len())];
        let paths: Vec<CutPath> = later
            .iter()
            .map(|&(angle, reach, bend, cubic)| cut_through(x, angle, reach, bend, cubic))
            .collect();
        let mut done: Vec<&CutPath> = vec![&a];
        for path in &paths {
            let before = Before::of(&mesh);
            let report = mesh.cut(path, &options(snap, refine)).expect("a valid cut");
            done.push(path);
            assert_sound(&mesh, &before, &done, report.pieces);
        }
    }

    /// The same meetings with the cuts made in one call, where the crack branches.
    #[test]
    fn cuts_meeting_in_one_call_leave_no_sliver(
        n in 8usize..40,
        cell in (0.2f64..0.8, 0.2f64..0.8),
        (at, nudge) in meeting(),
        shapes in prop::collection::vec(shape(), 2..=3),
        snap in any::<bool>(),
        refine in any::<bool>(),
    ) {
        let paths = fan_through(meeting_point(n, cell, at, nudge), &shapes);
        assert_sound_cut_in_one_call(n, &paths, snap, refine);
    }
}

/// The case, found by a scratch search: two cubics through the midpoint of a
/// cell's diagonal on the thesis's sheet, one after the other, refinement off. Snapping
/// moved a corner of the diagonal for the first cut, so its crack vertex lay 5e-13 off
/// the midpoint the second passes through exactly: the second cut crossed two edges of
/// that crack vertex 2e-11 of an edge from it, a triangle of 1e-22 of the mean area.
#[test]
fn two_cubics_through_a_diagonal_midpoint_leave_no_sliver() {
    let p = Point2::new;
    let a = CutPath::cubic(
        p(0.2559700422717482, 0.4774189976175601),
        p(0.3880409240815955, 0.6700842587753288),
        p(0.4895100963265677, 0.8605279861226303),
        p(0.621580978136415, 1.053193247280399),
    )
    .unwrap();
    let b = CutPath::cubic(
        p(0.3219836116093385, 0.6384166361984117),
        p(0.40643011354841446, 0.7169543819621037),
        p(0.4711209068597488, 0.8136578629358554),
        p(0.5555674087988247, 0.8921956086995474),
    )
    .unwrap();
    for refine in [false, true] {
        let mut mesh = Mesh::grid(50, 50, 1.0, 1.0).unwrap();
        let mut done: Vec<&CutPath> = Vec::new();
        for path in [&a, &b] {
            let before = Before::of(&mesh);
            let report = mesh.cut(path, &options(true, refine)).unwrap();
            done.push(path);
            assert_sound(&mesh, &before, &done, report.pieces);
        }
        assert_eq!(mesh.quality().flat_triangles, 0);
        assert!(mesh.quality().aspect_ratio.max < 100.0);
    }
}

/// Found by the one-call property test: a polyline and two cubics through a point of a
/// diagonal, in one call. The cubics cross exactly on the edge, where the search for
/// the paths' crossings sees none; their crossings of the edge were one ulp apart, a
/// flat triangle between.
#[test]
fn two_cubics_crossing_exactly_on_an_edge_in_one_call_meet_there() {
    let p = Point2::new;
    let paths = vec![
        CutPath::polyline(&[
            p(0.2823057847869019, 0.3021209127561178),
            p(0.38913530308385247, 0.23227810216478725),
            p(0.4933281570009081, 0.18779874331740648),
        ])
        .unwrap(),
        CutPath::cubic(
            p(0.18504448025438955, 0.22759294605791852),
            p(0.3345584865089783, 0.15132575252974415),
            p(0.4410754552788317, 0.33859390354378016),
            p(0.5905894615334204, 0.26232671001560576),
        )
        .unwrap(),
        CutPath::cubic(
            p(0.30015689029562315, 0.057865779691020414),
            p(0.40948390928912065, 0.1663583573158143),
            p(0.3661500324986893, 0.32356129875771),
            p(0.47547705149218683, 0.43205387638250387),
        )
        .unwrap(),
    ];
    let mut mesh = Mesh::grid(8, 8, 1.0, 1.0).unwrap();
    let before = Before::of(&mesh);
    let report = mesh.cut_all(&paths, &options(false, false)).unwrap();
    let refs: Vec<&CutPath> = paths.iter().collect();
    assert_sound(&mesh, &before, &refs, report.pieces);
    assert_covered(&mesh, &paths, &report);
}

/// Found by the sequential property test: three cuts through a point of a diagonal 5%
/// of it from a corner, snapping on. The second cut meets the first one's crack chord
/// 2.4e-7 from the meeting point; the third, a polyline, has its corner exactly there,
/// on the diagonal: kept as a crack vertex beside the second cut's, it made a triangle of
/// 9e-9 of the mean area.
#[test]
fn a_polyline_corner_beside_where_two_earlier_cracks_meet_joins_them() {
    let (n, at) = (
        33,
        Meeting::Edge {
            side: 0,
            s: 0.9496162659106441,
        },
    );
    let shapes = [
        (
            5.57817976734893,
            0.2020297724013354,
            -0.333327926870073,
            true,
        ),
        (3.6086691430241893, 0.12, 0.32313529146968734, true),
        (0.0, 0.12, 0.4628711713668604, false),
    ];
    let paths = fan_through(meeting_point(n, (0.2, 0.2), at, Vector2::zeros()), &shapes);
    assert_sound_cuts_one_after_another(n, &paths, true, false);
}

/// An edit that would make a flat triangle is refused, the mesh left as it was (the
/// check's own test of a flat triangle is in src/mesh/check_tests.rs: no public call
/// can make one).
#[test]
fn an_edit_that_would_make_a_flat_triangle_is_refused() {
    let mut mesh = Mesh::grid(3, 3, 1.0, 1.0).unwrap();
    // The diagonal of the first cell split 1e-15 of its length from its end: the child
    // at that end would be a needle.
    let diagonal = mesh
        .edges()
        .iter()
        .position(|e| {
            let [a, b] = e.vertices;
            (a.0, b.0) == (0, 4) || (a.0, b.0) == (4, 0)
        })
        .unwrap();
    let err = mesh
        .insert_vertex_on_edge(incise::EdgeId(diagonal as u32), 1e-15)
        .unwrap_err();
    assert!(err.to_string().contains("flat"), "{err}");
    assert!(mesh.is_conformal());
    assert_eq!(mesh.quality().flat_triangles, 0);
}

/// Polylines with their corners at one point, cut in one call: found by the property
/// test above once its polylines' corners were put at the meeting point, each refused as
/// making a flat triangle or chords "too close to resolve". Two polylines cornering at a
/// cell diagonal's midpoint, one of them only touching the diagonal there: its second
/// crossing of the edge lay 1.4e-14 from the meeting point, left beside it.
#[test]
fn two_polylines_cornering_on_a_diagonal_cut_in_one_call_meet_at_one_vertex() {
    let n = 12;
    let shapes = [
        (5.365224148627735, 0.12, 0.0, false),
        (4.227546245435077, 0.12, -0.47433667256333045, false),
    ];
    let x = meeting_point(
        n,
        (0.5792884010055835, 0.2),
        Meeting::Edge { side: 0, s: 0.5 },
        Vector2::zeros(),
    );
    assert_sound_cut_in_one_call(n, &fan_through(x, &shapes), false, false);
}

/// Three polylines cornering 6e-13 beside a diagonal's midpoint, one of them only
/// touching the diagonal: the point where they cross lay between `ON_EDGE` and rounding
/// of the edge, and was dropped, so that polyline's chord crossed the others' a hair
/// beside the meeting point.
#[test]
fn three_polylines_cornering_beside_a_diagonal_cut_in_one_call_meet_at_one_vertex() {
    let n = 8;
    let shapes = [
        (1.8223943981671273, 0.12, 0.0, false),
        (0.0, 0.12, 0.0, false),
        (3.802037852963097, 0.12, -0.31465086939363324, false),
    ];
    let nudge = Vector2::new(-5.965287604961017e-13, 0.0);
    let x = meeting_point(n, (0.2, 0.2), Meeting::Edge { side: 0, s: 0.5 }, nudge);
    assert_sound_cut_in_one_call(n, &fan_through(x, &shapes), false, false);
}

/// Three cuts through a point of a cell's left side on the 10 x 10 sheet, snapping and
/// refinement off (a proptest case). The first left a narrow wedge at a grid vertex
/// (two edges from it 0.36 degrees apart); the second crossed both a millionth of an
/// edge apart, each 1.07e-3 of its edge from the vertex, just beyond the merge reach:
/// the corner between them and the vertex was a triangle of 9e-9 of the mean area. The
/// two crossings pass through the vertex instead.
#[test]
fn two_crossings_a_hair_apart_beside_a_vertex_pass_through_it() {
    let n = 10;
    let at = Meeting::Edge {
        side: 2,
        s: 0.752_487_993_812_140_3,
    };
    let x = meeting_point(n, (0.303_434_532_774_384_37, 0.2), at, Vector2::zeros());
    let shapes = [
        (2.924_334_044_136_440_3, 0.12, 0.0, false),
        (
            4.408_614_773_369_644,
            0.330_501_496_848_870_2,
            -0.470_890_974_898_066_3,
            true,
        ),
        (0.0, 0.12, 0.0, false),
    ];
    assert_sound_cuts_one_after_another(n, &fan_through(x, &shapes), false, false);
}

/// A polyline whose corner lies 9e-5 left of and 3.7e-5 below a vertex of the 17 x 17
/// sheet, snapping and refinement off (hunt finding, shrunk): the cut passes through the
/// vertex (the crossing beside it merged), and the corner, outside the triangle whose
/// chain ends at that vertex, was moved onto that triangle's edge: a crack vertex 2.8e-5
/// off the path.
#[test]
fn a_corner_just_past_a_vertex_the_cut_passes_leaves_no_vertex_off_the_path() {
    let a = cut_through(
        Point2::new(0.49990866040727294, 0.37496313907742257),
        5.591894257253903,
        0.12,
        0.42702722372919427,
        false,
    );
    let mut mesh = Mesh::grid(17, 17, 1.0, 1.0).unwrap();
    let before = Before::of(&mesh);
    let report = mesh.cut(&a, &options(false, false)).expect("a valid cut");
    assert_sound(&mesh, &before, &[&a], report.pieces);
}
