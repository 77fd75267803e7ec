//! Property tests of the cut over random paths on random sheets.

mod common;

use common::invariants::{
    Before, DEVIATION_ACCURACY, assert_cut_invariants, distance_to_crack, distance_to_path,
    uncovered_point,
};
use common::strategies::sheet_and_cuts;
use incise::curve::CutPath;
use incise::cut::CutOptions;
use incise::{EdgeKind, Mesh};
use nalgebra::Point2;
use proptest::prelude::*;

proptest! {
    #![proptest_config(common::config(256))]

    /// After every cut of a random sequence: conformal, area kept, counter-clockwise,
    /// crack on the paths, the path inside the sheet covered by crack edges within the
    /// reported deviation (itself within the chordal tolerance); a refused cut changes
    /// nothing.
    #[test]
    fn random_cut_sequences_keep_every_invariant((mut mesh, paths) in sheet_and_cuts(3)) {
        let size = mesh.positions().iter().fold(Point2::new(0.0f64, 0.0), |m, p| Point2::new(m.x.max(p.x), m.y.max(p.y)));
        let (tol, options) = common::sheet_tolerance(size.x, size.y);
        let mut done: Vec<&CutPath> = Vec::new();
        for path in &paths {
            let before = mesh.clone();
            let baseline = Before::of(&mesh);
            match mesh.cut(path, &options) {
                Ok(report) => {
                    done.push(path);
                    assert_cut_invariants(&mesh, &baseline, &done);
                    prop_assert_eq!(report.pieces, mesh.components().count);
                    prop_assert!(report.max_deviation <= tol * 1.0001, "deviation {}", report.max_deviation);
                    // Coverage: path points more than the chordal tolerance inside the
                    // sheet lie within the reported deviation of a crack edge. Nearer the
                    // outline the path may be cut as running along it: a path poking
                    // 3e-4 into the sheet, a tenth of the tolerance, ends in a stub the
                    // cutter drops (the sliver it would make no refinement mends), which
                    // leaves nothing to cut (proptest).
                    let reach = report.max_deviation * (1.0 + DEVIATION_ACCURACY) + 1e-12;
                    if let Some((q, d)) = uncovered_point(&mesh, path, tol, reach, size) {
                        prop_assert!(false, "path point {:?} is {} from the crack, reported {}", q, d, report.max_deviation);
                    }
                }
                Err(e) => {
                    prop_assert_eq!(&mesh, &before, "a refused cut changed the mesh: {}", e);
                    // Every path here is valid: a refusal is a defect of the cutter.
                    prop_assert!(false, "a valid cut was refused: {}", e);
                }
            }
        }
    }

    /// A circle well inside the sheet punches out exactly one more piece.
    #[test]
    fn a_circle_inside_the_sheet_adds_one_piece(n in 4usize..30, cx in 0.3f64..0.7, cy in 0.3f64..0.7, r in 0.001f64..0.25) {
        let mut mesh = Mesh::grid(n, n, 1.0, 1.0).unwrap();
        let path = CutPath::circle(Point2::new(cx, cy), r).unwrap();
        let before = Before::of(&mesh);
        let report = mesh.cut(&path, &CutOptions::default()).unwrap();
        assert_cut_invariants(&mesh, &before, &[&path]);
        prop_assert_eq!(report.pieces, 2);
        for e in mesh.edges().iter().filter(|e| e.kind() == EdgeKind::Crack) {
            let d = distance_to_path(&path, mesh.position(e.vertices[0]).unwrap().xy());
            prop_assert!(d <= 1e-12);
        }
    }
}

/// An outline vertex snaps onto the point where the path leaves the sheet even when the
/// other end of the crossed outline edge has slid first (hunt finding, shrunk): the
/// crossing's parameter belongs to the edge as it was, so the vertex used to land 4.3e-4
/// off the path, a crack vertex off the cut.
#[test]
fn an_outline_vertex_snaps_onto_the_crossing_after_its_neighbour_slid() {
    use incise::curve::Segment;
    let p = Point2::new;
    let w = [1.0, std::f64::consts::FRAC_1_SQRT_2, 1.0];
    let arcs = [
        [
            p(-0.29736927737051577, 2.2646533258809125),
            p(-0.8974240939897162, 2.04018104304818),
            p(-0.7841785567550938, 1.7374553380269488),
        ],
        [
            p(-0.7841785567550938, 1.7374553380269488),
            p(-0.6709330195204715, 1.4347296330057173),
            p(-0.07087820290127095, 1.6592019158384497),
        ],
        [
            p(-0.07087820290127095, 1.6592019158384497),
            p(0.5291766137179295, 1.883674198671182),
            p(0.41593107648330707, 2.1863999036924135),
        ],
        [
            p(0.41593107648330707, 2.1863999036924135),
            p(0.3026855392486847, 2.4891256087136453),
            p(-0.29736927737051577, 2.2646533258809125),
        ],
    ];
    let path = CutPath::new(
        arcs.iter()
            .map(|a| Segment::rational(a, &w).unwrap())
            .collect(),
    )
    .unwrap();
    let (width, height) = (1.3690751630030151, 3.3800192121905654);
    let mut mesh = Mesh::grid(5, 5, width, height).unwrap();
    let before = Before::of(&mesh);
    let (_, options) = common::sheet_tolerance(width, height);
    let report = mesh.cut(&path, &options).unwrap();
    assert_cut_invariants(&mesh, &before, &[&path]);
    assert_eq!(report.pieces, 2);
}

/// A closed triangle whose corner is a spike 0.03 degrees wide, its two sides passing a
/// vertex a hair apart on the way out and on the way back (hunt finding, shrunk): the
/// crossings beside the way back became that vertex and took its parameter, and with it
/// the way out's passage through the same vertex, so the two were one passage and the
/// spike beyond (0.43 long) was never cut.
#[test]
fn a_spike_passing_one_vertex_out_and_back_is_cut_to_its_tip() {
    let (w, h) = (3.616479121003613, 4.1063742256395095);
    let mut mesh = Mesh::grid(16, 4, w, h).unwrap();
    let p = Point2::new;
    let slit = CutPath::polyline(&[
        p(3.5794231170255992, 0.0),
        p(1.445844592490351, 3.4952865971393816),
    ])
    .unwrap();
    let (a, b, c) = (
        p(3.7889080076406265, 2.3874941955640607),
        p(3.4061863959873135, 2.53137773799675),
        p(0.6392491845478123, 3.5549354273973828),
    );
    let triangle = CutPath::polyline(&[a, b, c, a]).unwrap();
    let (tol, options) = common::sheet_tolerance(w, h);
    let before = Before::of(&mesh);
    mesh.cut(&slit, &options).unwrap();
    let report = mesh.cut(&triangle, &options).unwrap();
    assert_cut_invariants(&mesh, &before, &[&slit, &triangle]);
    assert_eq!(report.pieces, mesh.components().count);
    let reach = report.max_deviation * (1.0 + DEVIATION_ACCURACY) + 1e-12;
    assert!(report.max_deviation <= tol);
    let uncovered = uncovered_point(&mesh, &triangle, tol, reach, Point2::new(w, h));
    assert!(
        uncovered.is_none(),
        "path point and its distance to the crack: {uncovered:?}"
    );
}

/// A freehand polyline whose corners the plan drops beside one long crack edge (a snapped
/// vertex at one end, a corner kept 0.4 further on), within 0.7 of the chordal tolerance
/// of them all (proptest, shrunk): the refinement split that edge at the path point
/// nearest its midpoint, between two dropped corners, and the new chord passed one of
/// them 1.06 tolerances away. A split keeps both new chords as near the path as the edge
/// was (a corner between serves where the nearest point does not).
#[test]
fn a_crack_edge_split_on_a_polyline_stays_within_the_tolerance_of_its_corners() {
    let (w, h) = (2.6000351432580255, 4.083906530299633);
    let mut mesh = Mesh::grid(7, 20, w, h).unwrap();
    let p = Point2::new;
    let path = CutPath::polyline(&[
        p(0.5830116405798115, 3.6751588254601004),
        p(0.5483856975458749, 3.6713654826467903),
        p(0.5166366080843727, 3.6856951964978846),
        p(0.4822114909715925, 3.680379494055114),
        p(0.4512853140748241, 3.6964081235423314),
        p(0.4164579663470376, 3.697041551467637),
        p(0.3888304030156877, 3.67582686021226),
        p(0.35472659375487764, 3.66873633310978),
        p(0.31989473500915333, 3.66844138056),
        p(0.285062876263429, 3.66814642801022),
        p(0.2516091922822082, 3.6778519114486334),
        p(0.21679021097806386, 3.6768599832101194),
        p(0.18197122967391954, 3.6758680549716054),
        p(0.15222717195467528, 3.693996386695263),
        p(0.11775375439399569, 3.6890035055254633),
        p(0.0832803368333161, 3.6840106243556634),
        p(0.04880691927263651, 3.6790177431858635),
        p(0.014333501711956922, 3.6740248620160636),
    ])
    .unwrap();
    let (tol, options) = common::sheet_tolerance(w, h);
    let before = Before::of(&mesh);
    let report = mesh.cut(&path, &options).unwrap();
    assert_cut_invariants(&mesh, &before, &[&path]);
    assert!(report.max_deviation <= tol);
    let reach = report.max_deviation * (1.0 + DEVIATION_ACCURACY) + 1e-12;
    assert_eq!(
        uncovered_point(&mesh, &path, tol, reach, Point2::new(w, h)),
        None
    );
}

/// The report's deviation is at least the distance from the crack of the path point
/// `q` (to rounding: the two measure it along different sums), and within the chordal
/// tolerance of the sheet `w` x `h`.
fn assert_deviation_counts(
    mesh: &Mesh,
    report: &incise::CutReport,
    q: Point2<f64>,
    w: f64,
    h: f64,
) {
    let (tol, _) = common::sheet_tolerance(w, h);
    let d = distance_to_crack(mesh, q);
    assert!(d > 1e-4 * tol, "the point lies on the crack: {d}");
    assert!(
        report.max_deviation >= d * (1.0 - 1e-12) && report.max_deviation <= tol,
        "point {q:?} {d} from the crack, reported {} (tolerance {tol})",
        report.max_deviation
    );
}

/// A cubic ending inside a triangle a hair past its last crossing: the cutter drops the
/// stub (it would make a sliver), and the path's end lies that far from the crack's
/// (proptest, shrunk: the report left it out, 4% short).
#[test]
fn a_tip_stub_the_cut_drops_counts_in_the_reported_deviation() {
    let p = Point2::new;
    let end = p(0.164_766_709_128_811_7, 1.757_406_772_918_982_8);
    let path = CutPath::cubic(
        p(0.166_023_025_210_914_64, 1.457_989_696_164_523_1),
        p(0.119_841_688_574_933_48, 0.901_064_338_170_694_8),
        p(-0.032_062_011_052_334_846, 2.059_276_611_496_474_5),
        end,
    )
    .unwrap();
    let (w, h) = (0.2, 2.221_300_176_494_431_3);
    let mut mesh = Mesh::grid(3, 3, w, h).unwrap();
    let (_, options) = common::sheet_tolerance(w, h);
    let report = mesh.cut(&path, &options).unwrap();
    assert_deviation_counts(&mesh, &report, end, w, h);
}

/// A closed polyline starting at a spike 8e-3 long, narrower than the merge reach where
/// the path crosses itself at its base: the spike's chain collapses to the crossing and
/// makes no crack edge, and its tip lies that far from the crack (proptest, shrunk: the
/// report said 1e-15).
#[test]
fn a_spike_collapsed_to_where_the_path_crosses_itself_counts_in_the_reported_deviation() {
    let p = Point2::new;
    let tip = p(1.457_055_230_075_302, 2.025_634_311_294_972);
    let path = CutPath::polyline(&[
        tip,
        p(1.463_318_687_564_754, 2.020_034_841_365_889_7),
        p(0.0, 0.0),
        p(3.814_542_080_523_487_8, -0.320_851_093_818_673_7),
        tip,
    ])
    .unwrap();
    let (w, h) = (4.678_385_002_965_758, 2.592_018_097_176_538_7);
    let mut mesh = Mesh::grid(14, 7, w, h).unwrap();
    let (_, options) = common::sheet_tolerance(w, h);
    let report = mesh.cut(&path, &options).unwrap();
    assert_deviation_counts(&mesh, &report, tip, w, h);
}

/// A cubic turning back sharply inside one chord's stretch: seventeen samples of the
/// stretch missed its farthest point by 1.6% (proptest, shrunk); the search round them
/// finds it.
#[test]
fn a_cubic_turning_sharply_within_a_chord_is_measured_at_its_farthest_point() {
    let p = Point2::new;
    let path = CutPath::cubic(
        p(0.119_752_855_081_233_39, 0.828_507_270_047_957_1),
        p(0.262_078_732_598_476_47, 2.958_167_056_285_213_4),
        p(0.188_929_396_682_418_76, 3.061_407_958_676_428_5),
        p(0.244_722_023_018_475_1, 0.032_023_250_268_202_914),
    )
    .unwrap();
    let (w, h) = (0.330_254_736_071_723_8, 3.376_015_954_874_859);
    let mut mesh = Mesh::grid(4, 12, w, h).unwrap();
    let (_, options) = common::sheet_tolerance(w, h);
    let report = mesh.cut(&path, &options).unwrap();
    let farthest = p(0.213_145_671_770_111_46, 2.373_669_309_804_917_3);
    assert_deviation_counts(&mesh, &report, farthest, w, h);
}

/// A point on the unit square's outline: side `side` (bottom, right, top, left) at `t`
/// along it, or the grid vertex nearest there on an `n` x `n` grid when `at_vertex`.
fn on_outline(side: usize, t: f64, at_vertex: bool, n: usize) -> Point2<f64> {
    let t = if at_vertex {
        (t * (n - 1) as f64).round() / (n - 1) as f64
    } else {
        t
    };
    match side % 4 {
        0 => Point2::new(t, 0.0),
        1 => Point2::new(1.0, t),
        2 => Point2::new(1.0 - t, 1.0),
        _ => Point2::new(0.0, 1.0 - t),
    }
}

/// The outward normal of side `side` of the unit square (as in [`on_outline`]).
fn outward(side: usize) -> nalgebra::Vector2<f64> {
    match side % 4 {
        0 => nalgebra::Vector2::new(0.0, -1.0),
        1 => nalgebra::Vector2::new(1.0, 0.0),
        2 => nalgebra::Vector2::new(0.0, 1.0),
        _ => nalgebra::Vector2::new(-1.0, 0.0),
    }
}

/// `q` moved `by` in the direction at `angle`.
fn nudged(q: Point2<f64>, by: f64, angle: f64) -> Point2<f64> {
    q + nalgebra::Vector2::new(angle.cos(), angle.sin()) * by
}

proptest! {
    #![proptest_config(common::config(256))]

    /// A path's end moved by a rounding error changes no piece. The path starts on the
    /// outline (on an edge or at a vertex), or at the end of an earlier crack there, and
    /// runs on through random points (first, it may dip a hair outside and come back in
    /// beside where it left), or runs the same way backwards. With that end a rounding
    /// error off its point, in any direction (inside the sheet or out), the cut is made
    /// too, cuts the same pieces and keeps every invariant (paths running along the
    /// earlier crack within the merge reach of it are left out, as the body says why).
    /// Found so: a start 1e-17
    /// inside the sheet beside a border edge, leaving at once and coming back in, was
    /// refused for a flat triangle (its start and its crossing 1e-16 apart on the edge);
    /// from beside an earlier crack's end it lost the piece it cut off; 1e-14 outside
    /// beside that end, it cut off a piece the start exactly there did not.
    #[test]
    fn a_rounding_error_at_a_path_s_end_changes_no_piece(
        n in 3usize..12,
        side in 0usize..4,
        t in 0.05f64..0.95,
        at_vertex in any::<bool>(),
        from_crack in any::<bool>(),
        dip in prop::option::of((1e-5f64..1e-3, -1e-3f64..1e-3)),
        reversed in any::<bool>(),
        snapping in any::<bool>(),
        rest in prop::collection::vec((-0.2f64..1.2, -0.2f64..1.2), 1..5),
        exponent in -17i32..-12,
        angle in 0.0f64..std::f64::consts::TAU,
    ) {
        let options = if snapping {
            CutOptions::default()
        } else {
            CutOptions { snap_fraction: 0.0, ..CutOptions::default() }
        };
        let mut sheet = Mesh::grid(n, n, 1.0, 1.0).unwrap();
        let mut start = on_outline(side, t, at_vertex, n);
        let mut earlier = Vec::new();
        if from_crack {
            // A cut from inside out across that side, ending outside: its crack ends on
            // the outline at a vertex where it crossed.
            let inward = Point2::new(0.5, 0.5) + (start - Point2::new(0.5, 0.5)) * 0.4;
            let outward = Point2::new(0.5, 0.5) + (start - Point2::new(0.5, 0.5)) * 1.05;
            let into = CutPath::polyline(&[inward, outward]).unwrap();
            prop_assume!(sheet.cut(&into, &options).is_ok());
            let crossing = sheet
                .positions()
                .iter()
                .map(|q| Point2::new(q.x, q.y))
                .filter(|q| q.x == 0.0 || q.y == 0.0 || q.x == 1.0 || q.y == 1.0)
                .min_by(|a, b| (a - start).norm().total_cmp(&(b - start).norm()))
                .unwrap();
            prop_assume!((crossing - start).norm() < 0.1);
            start = crossing;
            // A later path running along the crack a hair from it (a point of it within
            // a few thousandths of an edge of the crack, the sliver between no wider)
            // is within the reach that merges crossings into vertices, and whether the
            // sliver is cut off then turns on which crossings merge: a rounding error
            // at the crack's end may tip it (a path back to the end along the crack
            // 6e-4 from it, on an edge of 0.33: proptest). The property is of paths
            // clear of that.
            let edge = 1.0 / (n - 1) as f64;
            prop_assume!(rest
                .iter()
                .all(|&(x, y)| common::invariants::distance_to_path(&into, Point2::new(x, y)) > 4e-3 * edge));
            earlier.push(into);
        }
        // With a dip, the path leaves across the outline at once, a hair outside, and
        // comes back in beside where it left.
        let normal = outward(side);
        let out = dip.map(|(d, along)| start + normal * d + nalgebra::Vector2::new(-normal.y, normal.x) * along);
        let points = |first: Point2<f64>| {
            let mut all: Vec<Point2<f64>> = std::iter::once(first)
                .chain(out)
                .chain(rest.iter().map(|&(x, y)| Point2::new(x, y)))
                .collect();
            if reversed {
                all.reverse();
            }
            all
        };
        let Ok(path) = CutPath::polyline(&points(start)) else {
            return Ok(());
        };
        let mut exact = sheet.clone();
        let Ok(report) = exact.cut(&path, &options) else {
            return Ok(());
        };
        let off = nudged(start, 10f64.powi(exponent), angle);
        let moved = CutPath::polyline(&points(off)).unwrap();
        let mut mesh = sheet.clone();
        let before = Before::of(&mesh);
        let nudged_report = match mesh.cut(&moved, &options) {
            Ok(r) => r,
            Err(e) => {
                prop_assert_eq!(&mesh, &sheet, "a refused cut changed the mesh: {}", e);
                return Err(TestCaseError::fail(format!(
                    "the start {off:?} refused where {start:?} cuts: {e}"
                )));
            }
        };
        let mut all: Vec<&CutPath> = earlier.iter().collect();
        all.push(&moved);
        assert_cut_invariants(&mesh, &before, &all);
        prop_assert_eq!(nudged_report.pieces, report.pieces, "start {:?} against {:?}", off, start);
    }
}
