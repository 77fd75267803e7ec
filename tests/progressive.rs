//! Progressive cuts: a path cut a stretch at a time ends as the same cut made at once
//! (the same pieces, the crack on the path), the assembly after every stretch equals a
//! fresh one, and bad handles and parameters are refused with the simulation unchanged.

mod common;

use common::invariants::{
    Before, assembly_difference, assert_cut_invariants, dense_distance_to_path, distance_to_path,
};
use common::strategies::path_over;
use incise::curve::PathParam;
use incise::cut::CutOptions;
use incise::{
    CutPath, CutSpace, EdgeId, EdgeKind, Material, Mesh, SimConfig, Simulation, VertexId,
};
use nalgebra::Point2;
use proptest::prelude::*;

const DT: f64 = 1.0 / 60.0;

fn hanging(n: usize, size: f64) -> Simulation {
    hanging_with(n, size, SimConfig::default())
}

fn hanging_with(n: usize, size: f64, config: SimConfig) -> Simulation {
    let mesh = Mesh::grid(n, n, size, size).unwrap();
    let mut sim = Simulation::new(mesh, Material::default(), config).unwrap();
    let top: Vec<VertexId> = (0..n).map(|i| VertexId((n * (n - 1) + i) as u32)).collect();
    sim.set_pinned(&top, true).unwrap();
    sim.step(DT).unwrap();
    sim
}

/// The parameter a fraction `f` of the way along `path` (by segment and parameter).
fn fraction_of(path: &CutPath, f: f64) -> PathParam {
    let n = path.segments().len();
    let g = f * n as f64;
    let segment = (g as usize).min(n - 1);
    PathParam {
        segment,
        t: (g - segment as f64).clamp(0.0, 1.0),
    }
}

/// `path` cut on the hanging `n` x `n` sheet with node snapping off, at once and in
/// `stretches` equal stretches by parameter (a step after each): the pieces at once, the
/// pieces the end of the stretched cut reports, and the stretched simulation.
fn at_once_and_in_stretches(
    n: usize,
    path: &CutPath,
    stretches: usize,
) -> (usize, usize, Simulation) {
    let mut config = SimConfig::default();
    config.cut.snap_fraction = 0.0;
    let start = hanging_with(n, 1.0, config);
    let mut at_once = Simulation::from_snapshot(start.snapshot()).unwrap();
    let whole = at_once.cut(path).unwrap().pieces;
    let mut sim = Simulation::from_snapshot(start.snapshot()).unwrap();
    let handle = sim.begin_cut(CutSpace::Material, path.clone()).unwrap();
    for k in 1..stretches {
        sim.extend_cut(handle, fraction_of(path, k as f64 / stretches as f64))
            .unwrap();
        sim.step(DT).unwrap();
    }
    let last = sim.end_cut(handle).unwrap().pieces;
    (whole, last, sim)
}

/// Every crack vertex of the simulation's mesh lies on `path` within `tolerance` of the
/// sheet's size (the dense search confirms any the quick one puts off it).
fn crack_on_path(sim: &Simulation, path: &CutPath, tolerance: f64) -> Result<(), String> {
    let mesh = sim.mesh();
    for e in mesh.edges().iter().filter(|e| e.is_crack()) {
        for v in e.vertices {
            let q = mesh.positions()[v.index()].xy();
            if distance_to_path(path, q) > tolerance && dense_distance_to_path(path, q) > tolerance
            {
                return Err(format!("crack vertex {v} at {q} is off the path"));
            }
        }
    }
    Ok(())
}

/// Whether the path crosses itself: two chords of its flattening (within 1e-4) that are
/// not neighbours intersect.
fn crosses_itself(path: &CutPath) -> bool {
    let points: Vec<Point2<f64>> = path.flatten(1e-4).into_iter().map(|(_, p)| p).collect();
    let orient = |a: Point2<f64>, b: Point2<f64>, c: Point2<f64>| (b - a).perp(&(c - a));
    let chords: Vec<_> = points.windows(2).map(|w| (w[0], w[1])).collect();
    let n = chords.len();
    (0..n).any(|i| {
        (i + 2..n).any(|j| {
            // A closed path's last chord meets its first at the start.
            if path.is_closed() && i == 0 && j == n - 1 {
                return false;
            }
            let ((a, b), (c, d)) = (chords[i], chords[j]);
            orient(a, b, c) * orient(a, b, d) <= 0.0 && orient(c, d, a) * orient(c, d, b) <= 0.0
        })
    })
}

/// Whether two parts of the path inside the unit sheet pass within `gap` of each other
/// while more than ten gaps apart along it (a spike, a corner turning back almost onto
/// itself, or a near touch): samples at most a quarter gap apart along the flattening,
/// bucketed by a grid of `gap` cells.
fn nearly_touches_itself(path: &CutPath, gap: f64) -> bool {
    let inside =
        |p: &Point2<f64>| (-gap..=1.0 + gap).contains(&p.x) && (-gap..=1.0 + gap).contains(&p.y);
    let flat: Vec<Point2<f64>> = path.flatten(1e-4).into_iter().map(|(_, p)| p).collect();
    // (arc length, point) of every sample inside the sheet.
    let mut samples: Vec<(f64, Point2<f64>)> = Vec::new();
    let mut arc = 0.0;
    for w in flat.windows(2) {
        let length = (w[1] - w[0]).norm();
        let pieces = (4.0 * length / gap).ceil().max(1.0) as usize;
        for k in 0..pieces {
            let f = k as f64 / pieces as f64;
            let p = w[0] + (w[1] - w[0]) * f;
            if inside(&p) {
                samples.push((arc + length * f, p));
            }
        }
        arc += length;
    }
    let cell = |p: &Point2<f64>| ((p.x / gap).floor() as i64, (p.y / gap).floor() as i64);
    let mut grid: std::collections::HashMap<(i64, i64), Vec<usize>> = Default::default();
    for (k, (_, p)) in samples.iter().enumerate() {
        grid.entry(cell(p)).or_default().push(k);
    }
    samples.iter().any(|(a, p)| {
        let (cx, cy) = cell(p);
        (cx - 1..=cx + 1).any(|x| {
            (cy - 1..=cy + 1).any(|y| {
                grid.get(&(x, y)).is_some_and(|ks| {
                    ks.iter().any(|&k| {
                        let (b, q) = samples[k];
                        let along = (b - a).abs();
                        // A closed path's start and end are one point.
                        let along = if path.is_closed() {
                            along.min(arc - along)
                        } else {
                            along
                        };
                        (q - p).norm() < gap && along > 10.0 * gap
                    })
                })
            })
        })
    })
}

proptest! {
    #![proptest_config(common::config(64))]

    #[test]
    fn a_path_cut_in_stretches_ends_as_the_same_cut_made_at_once(
        n in 4usize..14,
        path in path_over((1.0, 1.0)),
        stretches in 1usize..9,
        snapping in any::<bool>(),
    ) {
        let mut config = SimConfig::default();
        if !snapping {
            config.cut.snap_fraction = 0.0;
        }
        let start = hanging_with(n, 1.0, config);
        let mut at_once = Simulation::from_snapshot(start.snapshot()).unwrap();
        let Ok(whole) = at_once.cut(&path) else {
            // A path the cutter refuses at once (a degenerate self-touching one) is not
            // this test's subject.
            return Ok(());
        };
        let mut sim = Simulation::from_snapshot(start.snapshot()).unwrap();
        let handle = sim.begin_cut(CutSpace::Material, path.clone()).unwrap();
        let mut refused = 0;
        for k in 1..stretches {
            let to = fraction_of(&path, k as f64 / stretches as f64);
            if to.segment == 0 && to.t == 0.0 {
                continue;
            }
            let before = Before::of(sim.mesh());
            let state = sim.snapshot();
            if let Err(e) = sim.extend_cut(handle, to) {
                // A stretch the cutter refuses (its start at the tip beside a corner of a
                // freehand path too close to resolve) changes nothing; the next one
                // takes the refused part in.
                prop_assert!(sim.snapshot() == state, "a refused stretch changed the state: {e}");
                refused += 1;
                continue;
            }
            // Every stretch passes a cut's checks: conformal, area kept, every crack
            // vertex it made on the path to 1e-12 (one that was there before, as an
            // earlier stretch's refinement may have left beside the path, within the
            // merge reach a cut made at once allows).
            assert_cut_invariants(sim.mesh(), &before, &[&path]);
            let d = assembly_difference(&sim);
            prop_assert!(d <= 1e-12, "incremental assembly {d:e} off a fresh one");
            sim.step(DT).unwrap();
        }
        let before = Before::of(sim.mesh());
        let state = sim.snapshot();
        let last = match sim.end_cut(handle) {
            Ok(last) => last,
            Err(e) => {
                prop_assert!(sim.snapshot() == state, "a refused end changed the state: {e}");
                return Ok(());
            }
        };

        assert_cut_invariants(sim.mesh(), &before, &[&path]);
        prop_assert!(sim.cuts_in_progress().is_empty());
        prop_assert_eq!(last.pieces, sim.mesh().components().count);
        // A path that crosses itself can close a loop smaller than a triangle, which a cut
        // made at once leaves attached on a coarse sheet (the loop's inside is not split
        // off) while the stretch that closes it cuts it out: the pieces are compared for
        // paths that do not cross themselves. Nor do they agree for a path whose parts
        // pass within a few thousandths of an edge of each other (a spike, a corner
        // turning back almost onto itself): whether the two crossings of an edge there
        // are one depends on that edge's length, which the refinement after each
        // stretch changes (a spike 1.7e-4 wide at the border merged on the sheet's edge
        // of 0.25 and cut off a sliver on the refined edge of 0.0625: proptest). Node
        // snapping decides by the vertices near the path, and an open tip is one a cut
        // made at once never has: a path grazing a corner may snap its vertex onto the
        // path at once (no piece) and cut it off in stretches. The pieces are compared
        // without snapping.
        let edge = 1.0 / (n - 1) as f64;
        if !crosses_itself(&path)
            && !nearly_touches_itself(&path, 4e-3 * edge)
            && !snapping
            && refused == 0
        {
            prop_assert_eq!(last.pieces, whole.pieces, "pieces at the end");
        }
    }
}

proptest! {
    #![proptest_config(common::config(64))]

    /// A vertex on the outline where the path crosses it, as a stretch ending at its last
    /// crossing leaves one for the next, changes none of the pieces the whole path cuts
    /// (node snapping off; paths that cross or nearly touch themselves excepted, as
    /// above). A path in through such a vertex and out through the edge beside it left
    /// the cap between them on (proptest).
    #[test]
    fn a_vertex_where_the_path_crosses_the_outline_changes_no_piece(
        n in 3usize..10,
        path in path_over((1.0, 1.0)),
        pick in any::<prop::sample::Index>(),
    ) {
        let options = CutOptions { snap_fraction: 0.0, ..CutOptions::default() };
        let sheet = Mesh::grid(n, n, 1.0, 1.0).unwrap();
        let edge = 1.0 / (n - 1) as f64;
        prop_assume!(!crosses_itself(&path) && !nearly_touches_itself(&path, 4e-3 * edge));
        let crossings: Vec<(EdgeId, f64)> = sheet
            .edges()
            .iter()
            .enumerate()
            .filter(|(_, e)| e.kind() == EdgeKind::Boundary)
            .flat_map(|(i, e)| {
                let [a, b] = e.vertices.map(|v| sheet.position(v).unwrap().xy());
                path.crossings(&a, &b)
                    .into_iter()
                    .filter(|c| c.crossing.at_end.is_none() && (1e-3..1.0 - 1e-3).contains(&c.crossing.s))
                    .map(move |c| (EdgeId(i as u32), c.crossing.s))
            })
            .collect();
        prop_assume!(!crossings.is_empty());
        let mut plain = sheet.clone();
        let Ok(whole) = plain.cut(&path, &options) else {
            return Ok(());
        };
        let (e, s) = crossings[pick.index(crossings.len())];
        let mut with_vertex = sheet.clone();
        with_vertex.insert_vertex_on_edge(e, s).unwrap();
        let cut = with_vertex.cut(&path, &options);
        prop_assert!(cut.is_ok(), "refused with the vertex: {:?}", cut.err());
        prop_assert_eq!(cut.unwrap().pieces, whole.pieces);
    }
}

#[test]
fn a_path_turning_a_hair_past_the_tip_keeps_the_crack_whole() {
    // A closed triangle of a path whose corner lies 2e-4 past a crossing, in stretches:
    // the stretch from that crossing turns at the corner and crosses back over an edge
    // of the tip's fan at once. The crack runs on through the tip, and the triangle is
    // cut out as it is by the same path cut at once.
    let a = Point2::new(0.534_321_039_421_902_6, -0.112_208_176_330_666_7);
    let b = Point2::new(0.833_399_299_211_175_1, 0.831_743_838_464_579_7);
    let c = Point2::new(0.921_198_852_565_984_9, 0.557_028_134_317_555_4);
    let path = CutPath::polyline(&[a, b, c, a]).unwrap();
    let (whole, last, sim) = at_once_and_in_stretches(7, &path, 7);
    assert_eq!((whole, last), (2, 2));
    assert_eq!(sim.mesh().components().count, 2);
    // The turn is part of the passage through the tip, as it is at once: no crack edge
    // a hair long beside it (the turn's crossing, 2.8e-4 from the tip, would have made
    // one; a twentieth of this sheet's chordal tolerance is 4.7e-4).
    let mesh = sim.mesh();
    let shortest = mesh
        .edges()
        .iter()
        .filter(|e| e.is_crack())
        .map(|e| {
            (mesh.positions()[e.vertices[1].index()] - mesh.positions()[e.vertices[0].index()])
                .norm()
        })
        .fold(f64::INFINITY, f64::min);
    assert!(shortest > 5e-4, "a crack edge {shortest:e} long");
}

#[test]
fn a_circle_grazing_the_outline_cuts_off_its_cap_at_once_and_in_stretches() {
    // A circle reaching 0.0015 across the left border of a 4 x 4 sheet (0.45% of an
    // edge, within the chordal tolerance of the border edge): cut at once, its one chord
    // in the border triangle used to run along the border edge and cut nothing, while in
    // two stretches the stretch's end inside the cap kept a vertex there and cut the cap
    // off. Both cut it off now, the crack on the circle.
    let mut config = SimConfig::default();
    config.cut.snap_fraction = 0.0;
    let start = hanging_with(4, 1.0, config);
    let centre = Point2::new(-0.130_902_216_816_587_06, 0.520_376_621_604_852_3);
    let path = CutPath::circle(centre, 0.0015 - centre.x).unwrap();
    let mut at_once = Simulation::from_snapshot(start.snapshot()).unwrap();
    assert_eq!(at_once.cut(&path).unwrap().pieces, 2);
    crack_on_path(&at_once, &path, 1e-12).unwrap();
    let mut sim = Simulation::from_snapshot(start.snapshot()).unwrap();
    let handle = sim.begin_cut(CutSpace::Material, path.clone()).unwrap();
    sim.extend_cut(handle, fraction_of(&path, 0.5)).unwrap();
    assert_eq!(sim.end_cut(handle).unwrap().pieces, 2);
    crack_on_path(&sim, &path, 1e-12).unwrap();
}

#[test]
fn an_open_tip_keeps_the_sheet_in_one_piece_until_the_crack_reaches_the_border() {
    let mut sim = hanging(20, 1.0);
    let path = CutPath::cubic(
        Point2::new(-0.05, 0.4),
        Point2::new(0.3, 0.9),
        Point2::new(0.7, 0.1),
        Point2::new(1.05, 0.6),
    )
    .unwrap();
    let handle = sim.begin_cut(CutSpace::Material, path.clone()).unwrap();
    for k in 1..10 {
        let report = sim
            .extend_cut(
                handle,
                PathParam {
                    segment: 0,
                    t: k as f64 / 10.0,
                },
            )
            .unwrap();
        assert_eq!(report.pieces, 1, "stretch {k}: a partial cut");
        sim.step(DT).unwrap();
    }
    assert_eq!(sim.end_cut(handle).unwrap().pieces, 2);
    crack_on_path(&sim, &path, 1e-12).unwrap();
    let events = sim.poll_events();
    let grew = events
        .iter()
        .filter(|e| matches!(e, incise::SimEvent::CrackGrew { handle: h } if *h == handle))
        .count();
    assert!(grew >= 5, "each stretch that cut says so: {grew}");
    assert!(events.contains(&incise::SimEvent::PiecesChanged {
        before: 1,
        after: 2
    }));
}

#[test]
fn a_drag_grows_the_crack_segment_by_segment() {
    let mut sim = hanging(16, 1.0);
    let points: Vec<Point2<f64>> = (0..=12)
        .map(|k| {
            let x = -0.05 + 1.1 * k as f64 / 12.0;
            Point2::new(x, 0.5 + 0.15 * (6.0 * x).sin())
        })
        .collect();
    let first = CutPath::polyline(&points[..2]).unwrap();
    let handle = sim.begin_cut(CutSpace::Material, first).unwrap();
    sim.extend_cut(handle, PathParam { segment: 0, t: 1.0 })
        .unwrap();
    for w in points[1..].windows(2) {
        let more = CutPath::polyline(w).unwrap();
        sim.extend_cut_along(handle, &more).unwrap();
        sim.step(DT).unwrap();
    }
    assert_eq!(sim.end_cut(handle).unwrap().pieces, 2);
    crack_on_path(&sim, &CutPath::polyline(&points).unwrap(), 1e-12).unwrap();
}

#[test]
fn bad_handles_and_parameters_are_refused_and_change_nothing() {
    let mut sim = hanging(10, 1.0);
    let path = CutPath::polyline(&[Point2::new(-0.1, 0.45), Point2::new(1.1, 0.55)]).unwrap();
    let handle = sim.begin_cut(CutSpace::Material, path).unwrap();
    sim.extend_cut(handle, PathParam { segment: 0, t: 0.5 })
        .unwrap();
    let before = sim.snapshot();
    let refusals = [
        (
            "to",
            sim.extend_cut(
                handle,
                PathParam {
                    segment: 0,
                    t: 0.25,
                },
            ),
        ),
        (
            "to",
            sim.extend_cut(handle, PathParam { segment: 3, t: 0.5 }),
        ),
        (
            "to",
            sim.extend_cut(
                handle,
                PathParam {
                    segment: 0,
                    t: f64::NAN,
                },
            ),
        ),
        (
            "to",
            sim.extend_cut(handle, PathParam { segment: 0, t: 1.5 }),
        ),
    ];
    for (field, refused) in refusals {
        let e = refused.unwrap_err().to_string();
        assert!(e.starts_with(field), "{e}");
    }
    let apart = CutPath::polyline(&[Point2::new(0.0, 0.9), Point2::new(0.5, 0.9)]).unwrap();
    let e = sim
        .extend_cut_along(handle, &apart)
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("more"), "{e}");
    assert!(
        sim.snapshot() == before,
        "a refused stretch changed the simulation"
    );
    sim.end_cut(handle).unwrap();
    for refused in [
        sim.extend_cut(handle, PathParam { segment: 0, t: 1.0 }),
        sim.end_cut(handle),
    ] {
        let e = refused.unwrap_err().to_string();
        assert!(e.starts_with("handle"), "an ended cut: {e}");
    }
    // Texture space on a mesh without texture coordinates.
    let bare = Mesh::from_indexed(
        &[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        &[[0, 1, 2]],
    )
    .unwrap();
    let mut plain = Simulation::new(bare, Material::default(), SimConfig::default()).unwrap();
    let line = CutPath::polyline(&[Point2::new(0.0, 0.2), Point2::new(0.5, 0.2)]).unwrap();
    let e = plain.begin_cut(CutSpace::Uv, line).unwrap_err().to_string();
    assert!(e.starts_with("space"), "{e}");
}

#[test]
fn a_stretch_from_a_tip_a_hair_before_a_corner_continues_the_crack() {
    // A closed polygon on the 10 x 10 sheet whose corner dips 0.033 into the top row, in
    // six stretches: the third ends at its crossing 4.3e-5 before the corner, and the
    // fourth starts at that tip, runs on to the corner inside one triangle of the tip's
    // fan and turns back across an edge of it beside the tip. That crossing is part of
    // the stretch's start; the piece on from it used to be judged by a point inside the
    // turn, in the wrong triangle, and was lost: the crack had a gap and the cap under
    // the corner stayed on. It is cut off as by the same path cut at once.
    let corners = [
        Point2::new(0.982_885_277_853_733_9, 0.524_069_073_664_946_9),
        Point2::new(0.811_811_113_137_304, -0.057_892_383_708_775_77),
        Point2::new(-0.016_607_358_848_559_756, 1.157_077_778_257_036_3),
        Point2::new(0.160_234_781_363_617_5, 0.966_913_770_521_143_7),
        Point2::new(0.366_599_797_885_382, 1.145_474_123_538_997_6),
        Point2::new(0.701_759_951_629_664_6, 0.796_264_170_895_197_9),
        Point2::new(0.982_885_277_853_733_9, 0.524_069_073_664_946_9),
    ];
    let path = CutPath::polyline(&corners).unwrap();
    let (whole, last, sim) = at_once_and_in_stretches(10, &path, 6);
    assert_eq!((whole, last), (4, 4));
    assert_eq!(sim.mesh().components().count, 4);
}

#[test]
fn a_stretch_starts_at_its_tip_where_the_crack_merged_into_a_vertex_beside_the_path() {
    // A circle on the 13 x 13 sheet passing 1e-4 beside a grid vertex, in six stretches:
    // the second ends with its crossing there merged into the vertex, and the next
    // stretch, starting on the circle beside it, used to miss that vertex (the
    // refinement between had shortened the edges there, and the merge reach with them):
    // the crack had a gap of 1e-4 and the cap stayed on. The stretch now starts at the
    // tip vertex itself.
    let centre = Point2::new(0.733_415_309_898_082_2, 0.151_660_442_398_077_83);
    let path = CutPath::circle(centre, 1.112_771_136_140_441 - centre.x).unwrap();
    let (whole, last, sim) = at_once_and_in_stretches(13, &path, 6);
    assert_eq!((whole, last), (2, 2));
    assert_eq!(sim.mesh().components().count, 2);
    crack_on_path(&sim, &path, 1e-3).unwrap();
}

#[test]
fn a_stretch_after_the_crack_left_the_sheet_beside_an_outline_vertex_cuts_nothing_off() {
    // A freehand stroke on the 7 x 7 sheet leaving it through the bottom border 7.4e-4
    // beside a vertex there, in five stretches: the second's crack reaches the border
    // through that vertex (its crossing of an edge there, 9.8e-5 away, merged into it),
    // and the third, starting where the path passes the vertex, runs on along the border
    // to where the path leaves. Led in from the outline vertex, it cut off the sliver
    // between; the sheet stays one piece, as it does cut at once.
    let points = [
        (0.878_784_992_775_835_8, 0.113_485_475_414_672_88),
        (0.881_041_031_239_775, 0.069_198_148_177_023_29),
        (0.854_929_197_986_918_7, 0.033_356_423_503_390_985),
        (0.813_969_385_381_721_8, 0.016_363_754_061_758_65),
        (0.771_684_649_513_226, 0.003_004_930_163_788_530_8),
        (0.727_732_688_067_607_4, -0.002_884_224_995_339_506_5),
        (0.684_076_022_933_925_1, -0.010_665_783_503_181_15),
        (0.653_544_330_164_044, -0.042_825_895_443_456_205),
        (0.610_990_556_217_762_1, -0.055_301_206_515_095_784),
        (0.568_533_823_332_612_3, -0.068_102_882_035_295_02),
        (0.524_610_751_823_516_4, -0.062_001_992_541_763_834),
        (0.480_266_852_738_089_33, -0.061_726_897_454_750_83),
        (0.437_736_856_639_665_6, -0.074_283_031_225_681_03),
        (0.409_726_576_624_877_9, -0.108_661_531_438_730_11),
        (0.380_697_422_578_385_57, -0.142_184_139_910_483_18),
        (0.348_344_858_185_913_15, -0.172_511_827_600_716_95),
        (0.337_470_479_822_662_43, -0.215_502_581_939_508_2),
        (0.326_152_149_442_821_17, -0.258_378_594_590_152_33),
        (0.314_728_277_823_297_8, -0.301_226_607_620_234_4),
    ]
    .map(|(x, y)| Point2::new(x, y));
    let path = CutPath::polyline(&points).unwrap();
    let (whole, last, sim) = at_once_and_in_stretches(7, &path, 5);
    assert_eq!((whole, last), (1, 1));
    assert_eq!(sim.mesh().components().count, 1);
}

#[test]
fn a_closed_path_leaving_the_sheet_beside_an_outline_vertex_cuts_as_at_once() {
    // A triangle over the 8 x 8 sheet's bottom-left corner, in seven stretches (a
    // proptest case): its first side leaves the sheet through the left border 3.7e-5
    // beside a vertex there, so the crack reaches the border through that vertex, whose
    // nearest point on the path lies a hair before the crossing, inside. Started there,
    // the next stretch cut a stub back out to the border, and a later one a triangle of
    // three crack edges off beside the vertex: three pieces where the cut made at once
    // makes two.
    let (a, b, c) = (
        Point2::new(0.506_068_517_846_192_3, 0.785_850_543_226_874_4),
        Point2::new(-0.129_182_074_645_286_5, 0.516_639_845_195_485_9),
        Point2::new(0.0, 0.0),
    );
    let path = CutPath::polyline(&[a, b, c, a]).unwrap();
    let (whole, last, sim) = at_once_and_in_stretches(8, &path, 7);
    assert_eq!((whole, last), (2, 2));
    assert_eq!(sim.mesh().components().count, 2);
    crack_on_path(&sim, &path, 1e-3).unwrap();
}

#[test]
fn a_stretch_from_where_the_last_left_the_sheet_cuts_the_cap_it_dips_into() {
    // A freehand stroke weaving across the 4 x 4 sheet's top border (a proptest case),
    // in two stretches: the first ends where the stroke comes back in across the border,
    // a vertex there, and the second dips 9e-4 into the sheet and out again across the
    // same border edge, 8e-3 along. From the border's own vertex back to that edge, the
    // chain was pruned to a chord along the border and the cap a cut made at once cuts
    // off stayed on: four pieces where the cut made at once makes five.
    let points = [
        (0.0, 0.7150522238909832),
        (0.006345773752527646, 0.744825479581982),
        (0.018368481326806154, 0.7727927837342102),
        (0.044496775587542815, 0.7884141741327699),
        (0.06123106830347233, 0.8138440590372961),
        (0.08220352525499391, 0.8359092272527535),
        (0.11064077712175416, 0.8467737707418422),
        (0.13708325532280216, 0.861857236707825),
        (0.151121820211991, 0.8888689803540966),
        (0.16698632687294027, 0.914850378071782),
        (0.18156304390209102, 0.9415755519647977),
        (0.1940894254977295, 0.9693209184803135),
        (0.21562372331726368, 0.9908381119864255),
        (0.2439352384316524, 1.0020262177638837),
        (0.2736481558165481, 1.0086487655695415),
        (0.30406772799523935, 1.009817195039066),
        (0.3343013154235243, 1.013373287019894),
        (0.3636380541754135, 1.0052448579980435),
        (0.389901536960481, 0.9898518377954219),
        (0.42005281460999844, 0.9940489862394931),
        (0.44883014027351836, 1.003977789118772),
        (0.4788838790907175, 0.9991313077077444),
        (0.5077626426238875, 1.0087610852625537),
        (0.5366414061570575, 1.018390862817363),
        (0.5661631792686806, 1.0109625042297812),
        (0.5956849523803038, 1.0035341456421993),
        (0.625206725491927, 0.9961057870546174),
        (0.6547284986035502, 0.9886774284670354),
        (0.6833462899465594, 0.9990571017570694),
        (0.7119640812895687, 1.0094367750471034),
        (0.7405818726325779, 1.0198164483371375),
        (0.7691996639755871, 1.0301961216271716),
        (0.7931055347320419, 1.0490435337130664),
        (0.8170114054884967, 1.0678909457989612),
        (0.8438806166295174, 1.082200421387504),
        (0.8707498277705381, 1.096509896976047),
        (0.897066277107388, 1.111812187434043),
        (0.9233827264442378, 1.127114477892039),
        (0.9538047556203206, 1.126011871992623),
        (0.9842267847964035, 1.1249092660932072),
        (1.0139980641665955, 1.1185542268626565),
        (1.0437693435367876, 1.1121991876321058),
        (1.0710750303304961, 1.0987412878076996),
    ]
    .map(|(x, y)| Point2::new(x, y));
    let path = CutPath::polyline(&points).unwrap();
    let (whole, last, sim) = at_once_and_in_stretches(4, &path, 2);
    assert_eq!((whole, last), (5, 5));
    assert_eq!(sim.mesh().components().count, 5);
}

#[test]
fn a_stretch_back_in_a_hair_past_its_crossing_starts_where_the_crack_left() {
    // A circle over the 10 x 10 sheet poking out of its left and top borders, in seven
    // stretches (a proptest case). The fourth leaves the sheet on the left and ends at
    // its last edge crossing, 1.3e-4 back in past the border: the way back in, a stub,
    // is dropped, so its crack ends where it left. The next stretch started at that
    // crossing inside, and the way in was never cut: the disc stayed on (two pieces
    // against three at once). It starts where the crack left the sheet.
    let path = CutPath::circle(
        Point2::new(0.3467621204667099, 0.6762665334603685),
        0.3670511181692194,
    )
    .unwrap();
    let (whole, last, sim) = at_once_and_in_stretches(10, &path, 7);
    assert_eq!((whole, last), (3, 3));
    assert_eq!(sim.mesh().components().count, 3);
}

#[test]
fn a_stretch_ending_on_the_border_cuts_the_corner_cap_as_at_once() {
    // A triangle over the 4 x 4 sheet whose second side clips its bottom-right corner
    // (in 1e-3 of the corner on the right border, out 1.3e-2 from it on the bottom), in
    // two stretches (a proptest case). The first ends at its last edge crossing, the
    // bottom border's, found again on the path 9e-19 inside the sheet: taken for a tip
    // a hair past the crossing before, it was dropped as a stub and the corner stayed
    // on (three pieces where the cut made at once makes four).
    let (a, b, c) = (
        Point2::new(0.0, 0.801_456_661_948_350_7),
        Point2::new(1.035_001_255_047_374, 0.003_751_537_049_416_508),
        Point2::new(0.383_454_260_674_728_2, -0.047_210_178_897_646_81),
    );
    let path = CutPath::polyline(&[a, b, c, a]).unwrap();
    let (whole, last, sim) = at_once_and_in_stretches(4, &path, 2);
    assert_eq!((whole, last), (4, 4));
    assert_eq!(sim.mesh().components().count, 4);
}

#[test]
fn a_stretch_ending_at_its_border_crossing_ends_on_the_path() {
    // A circle over the 10 x 10 sheet's top border in six stretches (a proptest case).
    // The first ends at its last edge crossing, the top border's: the search for that
    // crossing's parameter on the path, converged, bisected on away from it, and the
    // stretch ended 1e-12 inside the sheet, a crack vertex 1.02e-12 off the path.
    let centre = Point2::new(-0.124_765_152_384_236_06, 0.889_436_935_846_433_6);
    let path = CutPath::circle(centre, 0.434_349_110_310_809_86 - centre.x).unwrap();
    let (whole, last, sim) = at_once_and_in_stretches(10, &path, 6);
    assert_eq!(whole, last);
    crack_on_path(&sim, &path, 1e-12).unwrap();
}

#[test]
fn a_stretch_along_an_inner_edge_from_a_crack_vertex_beside_the_path_opens_it() {
    // A closed quadrilateral over the 9 x 9 sheet in four stretches (a proptest case).
    // An earlier stretch's refinement left a vertex 6.6e-5 beside the path, which the
    // crack passes through; the last stretch runs from it along an inner edge, crossing
    // it 3.6e-4 further on. Between the two the path bulges 3e-5 off the edge, inside one
    // of its triangles: a chord there between two points of that triangle's edge lies
    // along the edge and cut nothing, the quadrilateral stayed on (one piece against two
    // at once). The piece is cut along the edge.
    let corners = [
        Point2::new(0.512515860960528, 0.7450135548334571),
        Point2::new(0.31944243434799574, 0.685984983037099),
        Point2::new(0.09378540035327945, 1.1186784220284012),
        Point2::new(0.403925487385016, 0.7745073281989956),
    ];
    let path =
        CutPath::polyline(&[corners[0], corners[1], corners[2], corners[3], corners[0]]).unwrap();
    let (whole, last, sim) = at_once_and_in_stretches(9, &path, 4);
    assert_eq!((whole, last), (2, 2));
    assert_eq!(sim.mesh().components().count, 2);
}
