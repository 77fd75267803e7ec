//! Every cut scenario of the thesis and more, each with its expected pieces.

mod common;
#[path = "../examples/support/cut_scenarios.rs"]
mod cut_scenarios;

use common::invariants::{Before, assert_cut_invariants, distance_to_crack};
use incise::curve::CutPath;
use incise::cut::CutOptions;
use incise::{Mesh, VertexId};
use nalgebra::Point2;

fn p(x: f64, y: f64) -> Point2<f64> {
    Point2::new(x, y)
}

fn sheet() -> Mesh {
    Mesh::grid(20, 20, 1.0, 1.0).unwrap()
}

/// The sheet size and cuts of the scenario named `name` (examples/support/cut_scenarios.rs).
fn scenario(name: &str) -> (usize, Vec<Vec<CutPath>>) {
    let (_, n, cuts) = cut_scenarios::all()
        .unwrap()
        .into_iter()
        .find(|(s, _, _)| *s == name)
        .unwrap();
    (n, cuts)
}

/// Cut and check the invariants; returns the pieces.
fn cut(mesh: &mut Mesh, path: &CutPath) -> usize {
    recut(mesh, path, &[])
}

/// Cut a mesh already cut along `earlier`, checking the crack lies on one of the paths.
fn recut(mesh: &mut Mesh, path: &CutPath, earlier: &[&CutPath]) -> usize {
    let before = Before::of(mesh);
    let report = mesh.cut(path, &CutOptions::default()).unwrap();
    let mut all = earlier.to_vec();
    all.push(path);
    assert_cut_invariants(mesh, &before, &all);
    assert_eq!(report.pieces, mesh.components().count);
    assert_refinement_accounts_for_every_ill_shaped_triangle(mesh, &report);
    report.pieces
}

/// Refinement (on by default) leaves a triangle with aspect ratio above 3 only for a
/// reason it reports: below the area-ratio floor, or its longest-edge path ends on a crack
/// edge (which stays unsplit so the crack stays on the path). Issue #5's stricter aims
/// (max 3 everywhere, p95 2.5) are checked per scenario below, with the exceptions named;
/// docs/method.md has the measured figures.
fn assert_refinement_accounts_for_every_ill_shaped_triangle(
    mesh: &Mesh,
    report: &incise::CutReport,
) {
    common::invariants::assert_ill_shaped_triangles_accounted_for(mesh, report, 3.0);
    if let Some(refined) = &report.refine {
        assert!(refined.after.aspect_ratio.mean <= refined.before.aspect_ratio.mean + 1e-12);
    }
}

#[test]
fn a_smooth_cut_right_through_makes_two_pieces() {
    let mut mesh = sheet();
    let path = CutPath::cubic(p(-0.1, 0.45), p(0.3, 0.8), p(0.6, 0.2), p(1.1, 0.55)).unwrap();
    assert_eq!(cut(&mut mesh, &path), 2);
}

/// A path coming in from outside through an outline vertex, dipping a hair into the
/// sheet and leaving through the border edge beside that vertex, cuts off the thin cap
/// between it and the edge (its two chain ends lie on one border edge, one of them at the
/// edge's vertex). Pruned as a sliver-maker, the cap's inner point would leave the chain
/// along the edge, cutting nothing, where the same path on a sheet without the vertex
/// cuts the cap off (a progressive cut whose stretch ended at the crossing, making the
/// vertex, lost a piece so: proptest).
#[test]
fn a_path_in_through_an_outline_vertex_and_out_beside_it_cuts_off_the_cap_between() {
    let mut mesh = Mesh::grid(4, 4, 1.0, 1.0).unwrap();
    // The top edge's vertex at x = 1/3.
    let v = mesh.position(VertexId(13)).unwrap();
    assert_eq!(v.y, 1.0);
    let dip = p(v.x - 0.005, 0.9973);
    let out = p(v.x - 0.027, 1.0);
    let path = CutPath::polyline(&[
        p(v.x + 0.03, 1.05),
        p(v.x, v.y),
        dip,
        p(2.0 * out.x - dip.x, 2.0 * out.y - dip.y),
    ])
    .unwrap();
    assert_eq!(cut(&mut mesh, &path), 2);
    // The cap: the triangle of the vertex, the dip and the exit, to rounding.
    let cap = 0.5 * ((dip - p(v.x, v.y)).perp(&(out - p(v.x, v.y)))).abs();
    let components = mesh.components();
    let mut areas = vec![0.0; components.count];
    for t in 0..mesh.triangle_count() {
        let t = incise::TriangleId(t as u32);
        let [a, b, c] = mesh.corners(t).unwrap();
        areas[components.of_triangle[t.index()] as usize] += 0.5 * (b - a).cross(&(c - a)).norm();
    }
    let smallest = areas.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(
        (smallest - cap).abs() <= 1e-12,
        "cap {smallest:e}, expected {cap:e}"
    );
}

/// A path starting a rounding error inside the sheet beside a border edge, leaving across
/// it at once and coming back in a little further along, cuts off the corner it then
/// runs round: its start snaps onto the edge, where it crosses the edge a rounding error
/// away. Left two points on the edge 1e-16 apart, the cut was refused for a flat
/// triangle between them (proptest).
#[test]
fn a_path_from_a_rounding_error_inside_the_border_out_and_back_in_cuts_its_corner_off() {
    let mut mesh = Mesh::grid(4, 4, 1.0, 1.0).unwrap();
    let path = CutPath::polyline(&[
        p(0.5554925296311045, 1.1275702593849246e-17),
        p(0.5554400002006911, -3.010063371090668e-4),
        p(0.0, 0.957080098385472),
    ])
    .unwrap();
    assert_eq!(cut(&mut mesh, &path), 2);
}

/// The same from the end of an earlier crack at the border: the path starts a rounding
/// error inside the sheet beside the crack's vertex there, leaves at once and comes back
/// in beside it. The start is taken as the vertex, and with the vertex's point, so its
/// passage through the vertex is one; split in two, the first ended before the path left
/// the sheet and the corner stayed on (a progressive stretch from its tip: proptest).
#[test]
fn a_path_from_a_rounding_error_beside_a_crack_end_on_the_border_cuts_its_corner_off() {
    let mut mesh = Mesh::grid(4, 4, 1.0, 1.0).unwrap();
    let into = CutPath::polyline(&[
        p(0.6998495309266644, 0.8272005208138551),
        p(0.5554400002006911, -3.010063371090668e-4),
    ])
    .unwrap();
    assert_eq!(cut(&mut mesh, &into), 1);
    // The crack's vertex on the bottom edge.
    let end = (0..mesh.vertex_count())
        .filter_map(|v| mesh.position(VertexId(v as u32)))
        .find(|q| q.y == 0.0 && (q.x - 0.5555).abs() < 1e-3)
        .unwrap();
    let path = CutPath::polyline(&[
        p(end.x, 1.1275702593849246e-17),
        p(0.5554400002006911, -3.010063371090668e-4),
        p(0.0, 0.957080098385472),
    ])
    .unwrap();
    assert_eq!(recut(&mut mesh, &path, &[&into]), 2);
}

/// A path crossing itself 7.5e-4 from a vertex (its first passage taken through the
/// vertex, its second not) cuts its loop out and the sheet in two: the chords of the two
/// passages cross inside a triangle the paths' own crossing lies just outside, and they
/// branch where the chords cross. Refining the chords in search of a way between them
/// refused the cut (proptest).
#[test]
fn a_path_crossing_itself_a_hair_from_a_vertex_cuts_its_loop_out() {
    let path = CutPath::polyline(&[
        p(5.091832224459302, -0.36982349868846937),
        p(1.6488735181014844, 2.486090316870337),
        p(1.9547263281859961, 0.34716493288534017),
        p(4.034861977854823, 3.5370900959136606),
    ])
    .unwrap();
    for snap_fraction in [0.0, CutOptions::default().snap_fraction] {
        let mut mesh = Mesh::grid(10, 14, 4.9560853855142275, 3.4033336188107586).unwrap();
        let before = Before::of(&mesh);
        let options = CutOptions {
            snap_fraction,
            refine: None,
            ..CutOptions::default()
        };
        let report = mesh.cut(&path, &options).unwrap();
        assert_cut_invariants(&mesh, &before, &[&path]);
        assert_eq!(report.pieces, 3, "snap fraction {snap_fraction}");
    }
    let mut mesh = Mesh::grid(10, 14, 4.9560853855142275, 3.4033336188107586).unwrap();
    assert_eq!(cut(&mut mesh, &path), 3);
}

/// A path in across the border that runs on a hair inside it, past a border vertex, and
/// ends inside is a slit: one piece. It passes within the merge reach of the vertex, but
/// taking it through the vertex would touch the outline where the path does not and cut
/// off the sliver between (a stroke 3e-4 inside the border: proptest).
#[test]
fn a_path_a_hair_inside_the_border_past_a_border_vertex_cuts_no_piece_off() {
    for offset in [1.5e-4, 3e-4] {
        let mut mesh = Mesh::grid(5, 5, 1.0, 1.0).unwrap();
        let path = CutPath::polyline(&[
            p(-0.1, 0.95),
            p(offset, 0.8),
            p(offset, 0.5),
            p(offset, 0.3),
        ])
        .unwrap();
        assert_eq!(cut(&mut mesh, &path), 1, "offset {offset}");
        // The crack meets the outline only where the path crosses it.
        for e in mesh
            .edges()
            .iter()
            .filter(|e| e.kind() == incise::EdgeKind::Crack)
        {
            for v in e.vertices {
                let q = mesh.position(v).unwrap();
                assert!(
                    q.x > 0.0 || q.y > 0.79,
                    "offset {offset}: crack vertex {v:?} at {q:?} on the border"
                );
            }
        }
    }
}

#[test]
fn circles_grazing_the_sheets_sides_cut_off_its_corners_leaving_ill_shaped_triangles_only_below_the_area_floor()
 {
    // A cut meeting the outline at a small angle closes a strip with it thinner than an
    // element; triangles of the thesis's quality there would lie below the area floor, so
    // refinement leaves the strip's slivers and the report counts them (docs/method.md
    // §1: a stroke grazing a tube's rim leaves the same). Half a degree to two.
    for degrees in [0.5, 1.0, 1.5, 2.0] {
        let mut mesh = Mesh::grid(40, 40, 1.0, 1.0).unwrap();
        let circle = CutPath::circle(p(0.5, 0.5), 0.5 / f64::to_radians(degrees).cos()).unwrap();
        assert_eq!(cut(&mut mesh, &circle), 5, "{degrees} degrees");
    }
}

#[test]
fn a_partial_cut_ending_inside_keeps_one_piece() {
    let mut mesh = sheet();
    let path = CutPath::cubic(p(-0.1, 0.45), p(0.2, 0.6), p(0.4, 0.3), p(0.55, 0.52)).unwrap();
    assert_eq!(cut(&mut mesh, &path), 1);
    let cracks = mesh
        .edges()
        .iter()
        .filter(|e| e.kind() == incise::EdgeKind::Crack)
        .count();
    assert!(cracks > 10, "{cracks}");
}

#[test]
fn a_slit_with_both_ends_inside_keeps_one_piece() {
    let mut mesh = sheet();
    let path = CutPath::cubic(p(0.23, 0.41), p(0.4, 0.6), p(0.6, 0.3), p(0.77, 0.52)).unwrap();
    assert_eq!(cut(&mut mesh, &path), 1);
}

#[test]
fn two_crossing_cuts_make_four_pieces_in_one_call_and_in_two() {
    let a = CutPath::cubic(p(-0.1, 0.43), p(0.3, 0.6), p(0.6, 0.3), p(1.1, 0.57)).unwrap();
    let b = CutPath::cubic(p(0.47, -0.1), p(0.3, 0.3), p(0.7, 0.6), p(0.52, 1.1)).unwrap();
    let mut one = sheet();
    let before = Before::of(&one);
    let report = one
        .cut_all(&[a.clone(), b.clone()], &CutOptions::default())
        .unwrap();
    assert_cut_invariants(&one, &before, &[&a, &b]);
    assert_eq!(report.pieces, 4);
    let mut two = sheet();
    assert_eq!(cut(&mut two, &a), 2);
    assert_eq!(recut(&mut two, &b, &[&a]), 4);
}

#[test]
fn a_re_cut_across_an_earlier_crack() {
    let mut mesh = sheet();
    let first = CutPath::cubic(p(0.2, 0.5), p(0.4, 0.55), p(0.6, 0.45), p(0.8, 0.5)).unwrap();
    assert_eq!(cut(&mut mesh, &first), 1);
    let second = CutPath::cubic(p(0.5, 0.3), p(0.45, 0.45), p(0.55, 0.55), p(0.5, 0.7)).unwrap();
    assert_eq!(
        recut(&mut mesh, &second, &[&first]),
        1,
        "a cross-shaped slit still holds together"
    );
    let through = CutPath::polyline(&[p(0.33, -0.1), p(0.37, 1.1)]).unwrap();
    assert_eq!(recut(&mut mesh, &through, &[&first, &second]), 2);
}

#[test]
fn a_circle_punch_cuts_out_a_disc() {
    let mut mesh = sheet();
    let path = CutPath::circle(p(0.5, 0.5), 0.2).unwrap();
    let before = Before::of(&mesh);
    let report = mesh.cut(&path, &CutOptions::default()).unwrap();
    assert_cut_invariants(&mesh, &before, &[&path]);
    assert_eq!(report.pieces, 2);
    let comps = mesh.components();
    let areas: Vec<f64> = (0..2)
        .map(|c| {
            comps
                .triangles_of(c as u32)
                .iter()
                .map(|&t| mesh.area(t).unwrap())
                .sum()
        })
        .collect();
    let disc = areas.iter().copied().fold(f64::INFINITY, f64::min);
    let exact = std::f64::consts::PI * 0.04;
    // The crack's polygon has its vertices on the circle and its chords within the
    // reported deviation of it, so the disc it cuts misses at most the band of that width
    // along the circumference (1.1% of the disc here, the band 2.4%).
    let band = std::f64::consts::TAU * 0.2 * report.max_deviation;
    assert!(report.max_deviation > 0.0);
    assert!(
        disc <= exact && exact - disc <= band,
        "disc area {disc} vs {exact}: short by {} (band {band})",
        exact - disc
    );
}

#[test]
fn a_corner_cut_out_and_cut_again() {
    let mut mesh = sheet();
    let corner = CutPath::polyline(&[p(0.62, -0.1), p(1.1, 0.38)]).unwrap();
    assert_eq!(cut(&mut mesh, &corner), 2);
    // Cut the corner piece again: its own tip near (1, 0) comes off.
    let again = CutPath::polyline(&[p(0.85, -0.1), p(1.1, 0.1)]).unwrap();
    assert_eq!(recut(&mut mesh, &again, &[&corner]), 3);
    // A path that crosses the first crack twice: it splits the corner piece in three
    // and cuts a wedge out of the sheet, between itself and the crack.
    let mut mesh = sheet();
    assert_eq!(cut(&mut mesh, &corner), 2);
    let twice = CutPath::polyline(&[p(0.93, -0.1), p(0.71, 0.2), p(1.1, 0.16)]).unwrap();
    assert_eq!(recut(&mut mesh, &twice, &[&corner]), 5);
}

#[test]
fn a_flower_shaped_polyline_punches_a_flower() {
    let mut mesh = sheet();
    let points: Vec<Point2<f64>> = (0..=60)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / 60.0;
            let r = 0.25 + 0.08 * (5.0 * a).cos();
            p(0.5 + r * a.cos(), 0.5 + r * a.sin())
        })
        .collect();
    let mut closed = points.clone();
    *closed.last_mut().unwrap() = closed[0];
    let path = CutPath::polyline(&closed).unwrap();
    assert!(path.is_closed());
    assert_eq!(cut(&mut mesh, &path), 2);
}

#[test]
fn a_self_intersecting_cubic_cuts_out_its_loop() {
    let mut mesh = sheet();
    let path = CutPath::cubic(p(0.2, 0.3), p(1.1, 0.9), p(-0.1, 0.9), p(0.8, 0.3)).unwrap();
    assert_eq!(cut(&mut mesh, &path), 2);
}

#[test]
fn a_path_along_grid_lines_and_through_grid_vertices() {
    // An 11 x 11 grid has its lines at multiples of 0.1, exactly.
    let mut mesh = Mesh::grid(11, 11, 1.0, 1.0).unwrap();
    let along = CutPath::polyline(&[p(-0.1, 0.5), p(1.1, 0.5)]).unwrap();
    assert_eq!(cut(&mut mesh, &along), 2);
    let mut mesh = Mesh::grid(11, 11, 1.0, 1.0).unwrap();
    let diagonal = CutPath::polyline(&[p(-0.1, -0.1), p(1.1, 1.1)]).unwrap();
    assert_eq!(cut(&mut mesh, &diagonal), 2);
    let mut mesh = Mesh::grid(11, 11, 1.0, 1.0).unwrap();
    let steep = CutPath::polyline(&[p(0.1, -0.2), p(0.6, 1.2)]).unwrap();
    assert_eq!(
        cut(&mut mesh, &steep),
        2,
        "through vertices (0.2, 0.1)... transversally"
    );
}

#[test]
fn a_path_tangent_to_edges() {
    // The quadratic touches the grid line y = 0.5 at x = 0.5 from below.
    let mut mesh = Mesh::grid(11, 11, 1.0, 1.0).unwrap();
    let path = CutPath::new(vec![
        incise::curve::Segment::bezier(&[p(-0.1, 0.2), p(0.5, 0.8), p(1.1, 0.2)]).unwrap(),
    ])
    .unwrap();
    assert_eq!(cut(&mut mesh, &path), 2);
}

#[test]
fn a_path_outside_the_sheet_changes_nothing() {
    let mut mesh = sheet();
    let before = mesh.clone();
    let report = mesh
        .cut(
            &CutPath::circle(p(3.0, 3.0), 0.5).unwrap(),
            &CutOptions::default(),
        )
        .unwrap();
    assert!(!report.changed);
    assert_eq!(mesh, before);
}

#[test]
fn a_circle_smaller_than_one_triangle_still_cuts_out_its_piece() {
    let mut mesh = sheet();
    // Cells are 1/19 wide; this circle sits inside the lower triangle of one cell.
    let h = 1.0 / 19.0;
    let path = CutPath::circle(p(5.0 * h + 0.7 * h, 7.0 * h + 0.25 * h), 0.08 * h).unwrap();
    assert_eq!(cut(&mut mesh, &path), 2);
}

#[test]
fn bad_options_are_refused_and_change_nothing() {
    let mut mesh = sheet();
    let before = mesh.clone();
    let path = CutPath::circle(p(0.5, 0.5), 0.2).unwrap();
    assert!(
        mesh.cut(
            &path,
            &CutOptions {
                chordal_tolerance: Some(-1.0),
                ..Default::default()
            }
        )
        .is_err()
    );
    assert_eq!(mesh, before);
}

#[test]
fn a_dense_polyline_sampled_from_a_cubic_cuts_like_the_cubic() {
    // Found by the screen cut: samples a hair (1e-17) before a grid line made a corner
    // and a crossing that were one point to rounding.
    let cubic = CutPath::cubic(p(-0.1, 0.43), p(0.3, 0.47), p(0.7, 0.41), p(1.1, 0.45)).unwrap();
    let s = &cubic.segments()[0];
    for n in [20usize, 100, 200] {
        let points: Vec<_> = (0..=n).map(|k| s.point(k as f64 / n as f64)).collect();
        let path = CutPath::polyline(&points).unwrap();
        for snap in [0.0, 0.3] {
            let mut mesh = Mesh::grid(21, 21, 1.0, 1.0).unwrap();
            let before = Before::of(&mesh);
            let options = CutOptions {
                snap_fraction: snap,
                ..CutOptions::default()
            };
            let report = mesh.cut(&path, &options).unwrap();
            assert_cut_invariants(&mesh, &before, &[&path]);
            assert_eq!(report.pieces, 2, "n {n}, snap {snap}");
        }
    }
}

#[test]
fn a_polyline_corner_a_hair_from_a_crossing_makes_no_sliver() {
    // The corner lies 0.5% of a cell below the grid line y = 7h, and its next segment
    // crosses that line right beside it: kept, the corner and the crossing would make a
    // sliver no bisection removes. Dropped (the crack moves by far less than the
    // chordal tolerance), the triangles stay well-shaped.
    let h = 1.0 / 19.0;
    let corner = p(5.5 * h, 7.0 * h - 0.005 * h);
    let path = CutPath::polyline(&[
        p(corner.x - 2.0 * h, corner.y - 2.6 * h),
        corner,
        p(corner.x + 0.3 * h, corner.y + 2.7 * h),
    ])
    .unwrap();
    let worst = worst_aspect_ratio_without_refinement(sheet(), &path);
    assert!(worst < 10.0, "aspect ratio {worst}");
}

/// Issue #5's aims for every scenario with refinement on (the defaults): worst aspect ratio
/// at most 3, p95 at most 2.5, at most 6 new triangles per crossed one, over the triangles
/// the scenario's cuts changed. Where a scenario misses an aim, the list below says why;
/// a listed scenario that meets its aim fails the test, so the list stays true.
#[test]
fn refinement_aims_hold_in_every_scenario_but_those_named_with_their_reason() {
    let exceptions: &[(&str, &str, &str)] = &[
        (
            "corner out, cut again",
            "max",
            "the third cut crosses a grid line a ninth of an edge before it meets the first crack: two fixed crack points a hair apart, and a triangle between them below the 3% area floor, which refinement leaves alone (the thesis's rule)",
        ),
        (
            "flower polyline",
            "max",
            "a crossing a tenth of an edge from one of the polyline's corners (every 6 degrees) leaves a crack edge that short, and the triangles on it below the 3% area floor, which refinement leaves alone (the thesis's rule)",
        ),
        (
            "self-intersecting cubic",
            "max",
            "the loop's crossing lies 6% of an edge from a grid diagonal both branches cross: a crack edge a tenth of an edge long between the crossing and the branch point, and the triangle on it below the 3% area floor, which refinement leaves alone (the thesis's rule; 5.52, 11.4 while crack edges at the branch point were never split on the path, 30.3 before snaps were kept clear of branch points)",
        ),
        (
            "circle inside one triangle",
            "new",
            "a disc cut from one triangle needs a polygon of crack vertices and the ring around it: tens of triangles for the one crossed",
        ),
    ];
    let mut missed = Vec::new();
    for (name, n, cuts) in cut_scenarios::all().unwrap() {
        let mut mesh = Mesh::grid(n, n, 1.0, 1.0).unwrap();
        let (mut crossed, mut new, mut changed) = (0, 0, Vec::new());
        for paths in &cuts {
            let report = mesh.cut_all(paths, &CutOptions::default()).unwrap();
            crossed += report.crossed_triangles;
            new += report.new_triangles;
            changed.extend(report.delta.changed_triangles.iter().copied());
        }
        changed.sort_unstable();
        changed.dedup();
        let q = mesh.quality_of(&changed);
        let per_crossed = new as f64 / crossed.max(1) as f64;
        for (aim, value, bound) in [
            ("max", q.aspect_ratio.max, 3.0),
            ("p95", q.aspect_ratio.p95, 2.5),
            ("new", per_crossed, 6.0),
        ] {
            let listed = exceptions.iter().any(|&(s, a, _)| s == name && a == aim);
            if (value > bound) != listed {
                missed.push(format!(
                    "{name}: {aim} = {value:.3} (aim {bound}, listed as exception: {listed})"
                ));
            }
        }
    }
    assert!(missed.is_empty(), "{missed:#?}");
}

#[test]
fn snapping_keeps_edges_clear_of_where_two_cuts_cross() {
    // With a snap fraction of 0.35 a vertex beside the crossing of the two cuts was moved
    // onto one of them, bringing its edge 0.3% of an edge from the branch point: the
    // other cut crossed that edge a hair from it, a triangle of aspect ratio 190. Snaps
    // that bring an edge that close to a branch point are refused now.
    let (n, cuts) = scenario("cross cuts, one call");
    for snap_fraction in [0.3, 0.35, 0.4] {
        let mut mesh = Mesh::grid(n, n, 1.0, 1.0).unwrap();
        let before = Before::of(&mesh);
        let options = CutOptions {
            snap_fraction,
            ..CutOptions::default()
        };
        let report = mesh.cut_all(&cuts[0], &options).unwrap();
        assert!(report.snapped_vertices > 0);
        let worst = mesh
            .quality_of(&report.delta.changed_triangles)
            .aspect_ratio
            .max;
        assert!(
            worst <= 3.0,
            "snap fraction {snap_fraction}: aspect ratio {worst}"
        );
        let paths: Vec<&CutPath> = cuts[0].iter().collect();
        assert_cut_invariants(&mesh, &before, &paths);
    }
}

#[test]
fn a_straight_slit_that_snaps_two_neighbours_runs_along_their_edge() {
    // A kirigami slit of the speed-against-error report: node snapping moves neighbouring
    // vertices onto it, so the edges between them lie along the slit to rounding; a
    // "crossing" that rounding found inside such an edge made a sliver beside the snapped
    // vertex (aspect ratio 83 among the report's 20 slits). No new vertex may sit inside
    // an edge between two snapped vertices.
    let x = 0.08 + 0.18 * 4.0 + 0.09;
    let path = CutPath::polyline(&[p(x, 0.65), p(x + 0.12, 0.654)]).unwrap();
    let mut mesh = Mesh::grid(50, 50, 1.0, 1.0).unwrap();
    let before = Before::of(&mesh);
    let report = mesh.cut(&path, &CutOptions::default()).unwrap();
    assert_cut_invariants(&mesh, &before, &[&path]);
    let moved: Vec<VertexId> = report.delta.moved_vertices.iter().map(|m| m.id).collect();
    assert!(moved.len() >= 2, "{moved:?}");
    for v in &report.delta.new_vertices {
        if let incise::mesh::VertexSource::OnEdge { a, b, s } = v.source {
            assert!(
                !(moved.contains(&a) && moved.contains(&b)),
                "vertex {:?} at {s} inside the edge between snapped {a:?} and {b:?}",
                v.id
            );
        }
    }
}

#[test]
fn a_slit_from_tip_to_tip_along_one_edge_opens() {
    // A slit whose two ends are the two ends of one edge — drawn so, or snapped so (a
    // random cut sequence's short slit a few percent of an edge from two grid vertices:
    // proptest) — ran along that edge between two tips, which are never duplicated: the
    // crack stayed shut and the mesh kept no crack edge. The edge's middle opens it now.
    let slits = [
        ("along a grid edge", p(0.4, 0.5), p(0.5, 0.5), 0.3),
        ("along a grid diagonal", p(0.4, 0.4), p(0.5, 0.5), 0.3),
        (
            "along a grid edge, no snapping",
            p(0.4, 0.5),
            p(0.5, 0.5),
            0.0,
        ),
        (
            "snapped onto a grid edge",
            p(0.41, 0.501),
            p(0.49, 0.502),
            0.3,
        ),
    ];
    for (name, a, b, snap_fraction) in slits {
        let mut mesh = Mesh::grid(11, 11, 1.0, 1.0).unwrap();
        let before = Before::of(&mesh);
        let path = CutPath::polyline(&[a, b]).unwrap();
        let options = CutOptions {
            snap_fraction,
            ..CutOptions::default()
        };
        let report = mesh.cut(&path, &options).unwrap();
        assert!(report.changed, "{name}");
        // The snapped case is the proptest's: both ends moved onto the path's ends.
        let snapped = if name.starts_with("snapped") { 2 } else { 0 };
        assert_eq!(report.snapped_vertices, snapped, "{name}");
        assert_cut_invariants(&mesh, &before, &[&path]);
        // Two crack edges, each held by one triangle on either side: four boundary rows.
        let cracks = mesh
            .edges()
            .iter()
            .filter(|e| e.kind() == incise::EdgeKind::Crack)
            .count();
        assert_eq!(cracks, 4, "{name}");
        assert_eq!(report.crack_edges, 2, "{name}");
        assert!(
            distance_to_crack(&mesh, nalgebra::center(&a, &b)) <= 1e-12,
            "{name}"
        );
    }
}

#[test]
fn a_slit_whose_crack_is_one_edge_from_a_crossing_to_an_end_opens() {
    // A slit across three thin triangles (a random cut sequence: proptest, seed 22): its
    // start lies a hair past the first edge it crosses, so the stub before that crossing
    // is dropped, and the vertex beside its end snaps onto the end. What is left is one
    // chord inside one triangle, from the crossing to the snapped vertex: two tips, which
    // are never duplicated, so the crack stayed shut and the mesh kept no crack edge.
    let mut mesh = Mesh::grid(12, 21, 2.8586710559434207, 1.3213124040939774).unwrap();
    let path = CutPath::polyline(&[
        p(0.970595125062675, 0.7319045483308293),
        p(0.8063154552285736, 0.6411686281451955),
    ])
    .unwrap();
    let before = Before::of(&mesh);
    let options = CutOptions {
        chordal_tolerance: Some(0.01 * 1.3213124040939774),
        ..CutOptions::default()
    };
    let report = mesh.cut(&path, &options).unwrap();
    assert_eq!(report.snapped_vertices, 1, "the case snaps its end");
    assert_cut_invariants(&mesh, &before, &[&path]);
    assert!(
        report.crack_edges >= 2,
        "{} crack edges",
        report.crack_edges
    );
    // The crack covers the path from the crossing to the end.
    for k in 1..=8 {
        let q = path.segments()[0].point(0.06 + 0.94 * k as f64 / 8.0);
        assert!(
            distance_to_crack(&mesh, q) <= 0.01 * 1.3213124040939774,
            "{q:?}"
        );
    }
}

#[test]
fn chords_crossing_at_a_near_cusp_meet_at_one_point() {
    // A cubic whose loop beside a near-cusp crosses itself inside one triangle (a random
    // cut sequence: proptest): several pairs of its short chords cross there, and each
    // pair's exact crossing is the path's one self-crossing. Each was made a new point,
    // 1e-13 from the last, and their chords kept crossing until the rounds ran out: the
    // cut was refused ("too many crossing incision segments"). They meet at one point now.
    for snap_fraction in [0.3, 0.0] {
        let mut mesh = Mesh::grid(13, 21, 2.8586710559434207, 1.3213124040939774).unwrap();
        let path = CutPath::cubic(
            p(3.0144836887035815, 1.400923054241283),
            p(0.7195765814205773, -0.246776576227732),
            p(2.6853469763307833, 0.25344684121743466),
            p(2.021478377635857, 0.14230942095571808),
        )
        .unwrap();
        let before = Before::of(&mesh);
        let options = CutOptions {
            chordal_tolerance: Some(0.01 * 1.3213124040939774),
            snap_fraction,
            ..CutOptions::default()
        };
        let report = mesh.cut(&path, &options).unwrap();
        assert!(report.changed);
        assert_cut_invariants(&mesh, &before, &[&path]);
    }
}

#[test]
fn a_path_along_the_outline_opens_nothing_and_marks_nothing() {
    // A path along the sheet's outline from vertex to vertex has nothing to separate: the
    // cut reports no change, and it used to leave those outline edges marked as cracks.
    // One from the outline inwards along one edge opens by splitting its outline end (no
    // vertex at the edge's middle: that is only for a slit from tip to tip).
    for (a, b) in [(p(0.4, 0.0), p(0.5, 0.0)), (p(0.4, 0.0), p(0.6, 0.0))] {
        let mut mesh = Mesh::grid(11, 11, 1.0, 1.0).unwrap();
        let before = mesh.clone();
        let report = mesh.cut(&CutPath::polyline(&[a, b]).unwrap(), &CutOptions::default());
        assert!(!report.unwrap().changed);
        assert!(mesh == before, "a path along the outline changed the mesh");
    }
    let mut mesh = Mesh::grid(11, 11, 1.0, 1.0).unwrap();
    let path = CutPath::polyline(&[p(0.4, 0.0), p(0.4, 0.1)]).unwrap();
    let report = mesh.cut(&path, &CutOptions::default()).unwrap();
    assert_eq!((report.crack_edges, report.new_vertices), (1, 1));
}

#[test]
fn a_slit_ending_a_hair_past_an_edge_ends_at_that_edge() {
    // A kirigami slit of the speed-against-error report ends 3% of an edge past the last
    // edge it crosses: its stub made a sliver (aspect ratio 44). The crack ends at the
    // crossing instead, within the chordal tolerance of the path's end.
    let x = 0.08 + 0.18 + 0.09;
    let path = CutPath::polyline(&[p(x, 0.65), p(x + 0.12, 0.654)]).unwrap();
    let worst = worst_aspect_ratio_without_refinement(Mesh::grid(50, 50, 1.0, 1.0).unwrap(), &path);
    assert!(worst < 10.0, "aspect ratio {worst}");
}

/// Cut `mesh` along `path` with refinement off (what the plan alone makes), check the
/// cut's invariants, and return the worst aspect ratio among the triangles it changed.
fn worst_aspect_ratio_without_refinement(mut mesh: Mesh, path: &CutPath) -> f64 {
    let before = Before::of(&mesh);
    let options = CutOptions {
        refine: None,
        ..CutOptions::default()
    };
    let report = mesh.cut(path, &options).unwrap();
    assert_cut_invariants(&mesh, &before, &[path]);
    mesh.quality_of(&report.delta.changed_triangles)
        .aspect_ratio
        .max
}

/// The 20 slits of the speed-against-error report's kirigami, on its 50 x 50 sheet.
fn kirigami_slits() -> Vec<CutPath> {
    let mut slits = Vec::new();
    for row in 0..4 {
        for col in 0..5 {
            let y = 0.2 + 0.15 * row as f64;
            let x = 0.08 + 0.18 * col as f64 + if row % 2 == 1 { 0.09 } else { 0.0 };
            slits.push(CutPath::polyline(&[p(x, y), p(x + 0.12, y + 0.004)]).unwrap());
        }
    }
    slits
}

#[test]
fn a_slit_ending_a_hair_from_a_vertex_ends_at_that_vertex() {
    // The first kirigami slit ends 0.4% of an edge beside a grid line, a fifth of an edge
    // from a grid vertex: the fan from its tip had a cap of 0.15 degrees. The vertex moves
    // onto the tip, so the crack ends at a vertex exactly at the path's end.
    let path = kirigami_slits().swap_remove(0);
    let mut mesh = Mesh::grid(50, 50, 1.0, 1.0).unwrap();
    let before = Before::of(&mesh);
    let report = mesh.cut(&path, &CutOptions::default()).unwrap();
    assert_cut_invariants(&mesh, &before, &[&path]);
    let end = path.end();
    let tip = report.delta.moved_vertices.iter().find(|m| {
        mesh.position(m.id)
            .is_some_and(|q| q.x == end.x && q.y == end.y)
    });
    assert!(tip.is_some(), "no vertex moved onto the tip {end}");
    let q = mesh.quality_of(&report.delta.changed_triangles);
    assert!(q.min_angle_deg.min > 10.0, "{q:?}");
}

#[test]
fn kirigami_slits_ending_a_hair_from_edges_leave_no_cap() {
    // Slits that end a hair from a grid vertex (tip snapping) or from an edge (the
    // Delaunay flips across it after the cut): before either, the pattern left caps of
    // 0.15 degrees and the condition number after the cut was 23 times that before. The
    // smallest angle is now 13 degrees.
    let slits = kirigami_slits();
    let mut mesh = Mesh::grid(50, 50, 1.0, 1.0).unwrap();
    let before = Before::of(&mesh);
    mesh.cut_all(&slits, &CutOptions::default()).unwrap();
    assert_cut_invariants(&mesh, &before, &slits.iter().collect::<Vec<_>>());
    let q = mesh.quality();
    assert!(q.min_angle_deg.min > 10.0, "{q:?}");
    assert!(q.aspect_ratio.max < 5.0, "{q:?}");
}

/// Crack vertices of the mesh (ends of crack edges), each once.
fn crack_vertices(mesh: &Mesh) -> Vec<Point2<f64>> {
    let mut points: Vec<Point2<f64>> = mesh
        .edges()
        .iter()
        .filter(|e| e.kind() == incise::EdgeKind::Crack)
        .flat_map(|e| e.vertices)
        .map(|v| mesh.position(v).unwrap().xy())
        .collect();
    points.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    points.dedup();
    points
}

#[test]
fn a_densely_sampled_polyline_is_followed_like_the_curve_it_samples() {
    // A freehand stroke is a polyline of many slight corners. Corners the crack does not
    // need (the chord past one stays within the chordal tolerance) are not crack
    // vertices: the stroke cuts about as the circle it samples does, not with a crack
    // vertex and a short crack edge at each sample for refinement to grade down to (the
    // code before made 92 and 184 new triangles for the circle's 20, with 60 and 120
    // samples about a third and a sixth of an edge apart).
    let tol = 0.003;
    let options = CutOptions {
        chordal_tolerance: Some(tol),
        ..CutOptions::default()
    };
    let (centre, radius) = (p(0.5, 0.5), 0.3);
    let circle = CutPath::circle(centre, radius).unwrap();
    let mut by_circle = sheet();
    let circle_report = by_circle.cut(&circle, &options).unwrap();
    let circle_vertices = crack_vertices(&by_circle).len();
    for count in [60usize, 120] {
        let samples: Vec<Point2<f64>> = (0..=count)
            .map(|i| {
                let a = std::f64::consts::TAU * (i % count) as f64 / count as f64;
                p(centre.x + radius * a.cos(), centre.y + radius * a.sin())
            })
            .collect();
        let stroke = CutPath::polyline(&samples).unwrap();
        let mut mesh = sheet();
        let before = Before::of(&mesh);
        let report = mesh.cut(&stroke, &options).unwrap();
        assert_cut_invariants(&mesh, &before, &[&stroke]);
        assert_eq!(report.pieces, 2);
        assert!(
            report.max_deviation <= tol,
            "deviation {}",
            report.max_deviation
        );
        let vertices = crack_vertices(&mesh).len();
        assert!(
            (vertices as f64) <= 1.25 * circle_vertices as f64,
            "{count} samples: {vertices} crack vertices, the circle {circle_vertices}"
        );
        assert!(
            report.new_triangles <= 2 * circle_report.new_triangles,
            "{count} samples: {} new triangles, the circle {}",
            report.new_triangles,
            circle_report.new_triangles
        );
        let worst = mesh
            .quality_of(&report.delta.changed_triangles)
            .aspect_ratio
            .max;
        assert!(worst <= 3.0, "{count} samples: aspect ratio {worst}");
    }
}

#[test]
fn a_sharp_polyline_corner_stays_a_crack_vertex() {
    // A corner the chord past it would miss by more than the tolerance is where the
    // crack turns, exactly: a vertex of the mesh lies on it.
    let corner = p(0.512, 0.537);
    let path = CutPath::polyline(&[p(0.2, 0.2), corner, p(0.8, 0.25)]).unwrap();
    let mut mesh = sheet();
    let before = Before::of(&mesh);
    mesh.cut(&path, &CutOptions::default()).unwrap();
    assert_cut_invariants(&mesh, &before, &[&path]);
    let at_corner = crack_vertices(&mesh)
        .iter()
        .any(|q| (q - corner).norm() <= 1e-12);
    assert!(at_corner, "no crack vertex at the corner");
}

#[test]
fn crack_edges_at_a_branch_point_are_split_on_the_path() {
    // A crack edge ending where the path crosses itself has two path parameters at that
    // end, one per branch; the split point between its ends was looked up from whichever
    // came first, the far branch's gave a point off the chord, and the edge was never
    // split (the self-intersecting cubic's aspect ratio of 11.4, its walk "blocked by a
    // crack"). Now the pair of parameters closest along the path is taken.
    let (n, cuts) = scenario("self-intersecting cubic");
    let mut mesh = Mesh::grid(n, n, 1.0, 1.0).unwrap();
    let before = Before::of(&mesh);
    let report = mesh.cut_all(&cuts[0], &CutOptions::default()).unwrap();
    let paths: Vec<&CutPath> = cuts[0].iter().collect();
    assert_cut_invariants(&mesh, &before, &paths);
    let refined = report.refine.as_ref().unwrap();
    assert_eq!(refined.limits.blocked_by_crack, 0, "{:?}", refined.limits);
    let worst = mesh
        .quality_of(&report.delta.changed_triangles)
        .aspect_ratio
        .max;
    assert!(worst < 6.0, "aspect ratio {worst}");
}

#[test]
fn with_the_area_floor_at_one_percent_the_flower_and_the_loop_meet_the_worst_aspect_ratio_aim() {
    // Their exceptions above are the thesis's 3% area floor, not a limit of the method:
    // the worst triangle of each lies just below it, and one bisection further mends it.
    for name in ["flower polyline", "self-intersecting cubic"] {
        let (n, cuts) = scenario(name);
        let options = CutOptions {
            refine: Some(incise::RefineOptions {
                min_area_ratio: 0.01,
                ..incise::RefineOptions::default()
            }),
            ..CutOptions::default()
        };
        let mut mesh = Mesh::grid(n, n, 1.0, 1.0).unwrap();
        let mut changed = Vec::new();
        for paths in &cuts {
            let report = mesh.cut_all(paths, &options).unwrap();
            changed.extend(report.delta.changed_triangles);
        }
        changed.sort_unstable();
        changed.dedup();
        let q = mesh.quality_of(&changed);
        assert!(q.aspect_ratio.max <= 3.0, "{name}: {}", q.aspect_ratio.max);
        assert!(
            q.aspect_ratio.p95 <= 2.5,
            "{name}: p95 {}",
            q.aspect_ratio.p95
        );
    }
}

#[test]
fn a_circle_a_hair_across_a_diagonal_cuts_out_its_disc() {
    // Found by a random proptest hunt: a circle of radius 0.001 centred on a grid
    // diagonal crosses it twice, so each of its halves enters and leaves its triangle by
    // the same edge. Pruning the halves' crowded points (each within the tolerance of
    // the chord between the crossings) left that one chord on both sides, along the
    // diagonal: the disc collapsed and no piece was cut out. A closed path meeting the
    // mesh at two points only keeps a point inside each half now.
    let mut mesh = Mesh::grid(16, 16, 1.0, 1.0).unwrap();
    let path = CutPath::circle(p(0.3, 0.3), 0.001).unwrap();
    assert_eq!(cut(&mut mesh, &path), 2);
}

#[test]
fn a_path_looping_back_to_end_beside_a_crossing_keeps_its_loop() {
    // Found by a random proptest hunt: a cubic on a sheet of thin elements crosses an edge
    // at 0.76 of its length, loops back 0.06 and ends 5e-3 from that crossing. The
    // straight distance from the crossing to the end made the last stretch look like a
    // stub a hair past the crossing, and dropping the end dropped the loop: path points
    // 0.015 from the crack, three times the tolerance. The stub is measured along the
    // path now.
    let (w, h) = (3.839605610788764, 0.6014194599067445);
    let mut mesh = Mesh::grid(12, 20, w, h).unwrap();
    let path = CutPath::cubic(
        p(1.466695902752948, 0.009667365625760512),
        p(4.477294822540728, 0.6235015597253604),
        p(2.663774107377164, 0.15132589465206256),
        p(3.045724623108659, 0.25662726650863105),
    )
    .unwrap();
    let (tol, options) = common::sheet_tolerance(w, h);
    let before = Before::of(&mesh);
    mesh.cut(&path, &options).unwrap();
    assert_cut_invariants(&mesh, &before, &[&path]);
    let s = &path.segments()[0];
    for k in 0..=64 {
        let q = s.point(k as f64 / 64.0);
        let d = distance_to_crack(&mesh, q);
        assert!(d <= tol * 1.0001, "path point {q:?} is {d} from the crack");
    }
}
