//! Snapping the vertices of curved stars onto a blade (`CutOptions::snap_curved_stars`):
//! the cut stays sound on any surface and its crack on the plane, the rest area moves by
//! no more than the moved stars allow, and the crack beside vertices of curved surfaces
//! keeps the flat sheet's element quality where, without it, slivers are left.

mod common;

use common::invariants::assembly_difference;
use common::surfaces::{
    assert_oriented_manifold, crack_points, extent, longest_edge, pieces_by_flood, random_blade,
    surface, tilted,
};
use incise::{Blade, CutOptions, Material, Mesh, SimConfig, Simulation, VertexId};
use nalgebra::{Isometry3, Perspective3, Point3, Vector3};
use proptest::prelude::*;

fn snapping_curved_stars() -> CutOptions {
    CutOptions {
        snap_curved_stars: true,
        ..CutOptions::default()
    }
}

/// A blade's worst aspect ratio over the triangles its cut (and refinement) changed.
fn worst_aspect_ratio(mesh: &Mesh, blade: &Blade, options: &CutOptions) -> f64 {
    let mut cut = mesh.clone();
    let report = cut.cut_blade(blade, options).unwrap();
    report.refine.unwrap().after.aspect_ratio.max
}

/// Planes through the middle of a surface, from a fixed sequence.
fn planes(centre: Point3<f64>, size: f64, count: usize) -> Vec<Blade> {
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    (0..count)
        .map(|_| {
            let offset = Vector3::new(next(), next(), next()) * 0.1 * size;
            let normal = Vector3::new(next(), next(), next());
            Blade::plane(centre + offset, normal).unwrap()
        })
        .collect()
}

proptest! {
    #![proptest_config(common::config(96))]

    /// A plane through a random surface with curved stars snapped: an oriented manifold,
    /// the pieces an independent flood counts, the crack on the plane, and the rest area
    /// kept to 1e-12, as a cut that moves no curved star keeps it.
    #[test]
    fn snapping_curved_stars_cuts_any_surface_soundly(
        mesh in surface(),
        offset in prop::array::uniform3(-1.0f64..1.0),
        normal in prop::array::uniform3(-1.0f64..1.0),
    ) {
        prop_assume!(Vector3::from(normal).norm() > 0.1);
        let (centre, size) = extent(&mesh);
        let blade = random_blade(centre, size, offset, normal);
        // Vertices within a thousandth of an edge of the plane pass the crack through them;
        // the flood judges sides exactly, so keep every vertex clear.
        let longest = longest_edge(&mesh);
        prop_assume!(mesh.positions().iter().all(|x| blade.signed_distance(x).abs() > 2e-3 * longest));
        let expected = pieces_by_flood(&mesh, &blade);
        let mut cut = mesh.clone();
        let report = cut.cut_blade(&blade, &snapping_curved_stars()).unwrap();
        assert_oriented_manifold(&cut);
        prop_assert_eq!(report.pieces, expected);
        prop_assert_eq!(cut.piece_count(), expected);
        for p in crack_points(&cut) {
            prop_assert!(blade.signed_distance(&p).abs() <= 1e-12 * size, "{p} off the plane");
        }
        // Each moved star's area given back by its lift, each bent flip's by a corner's.
        let change = (cut.rest_area() - mesh.rest_area()).abs();
        prop_assert!(change <= 1e-12 * mesh.rest_area(), "area change {change:e}");
    }
}

#[test]
fn snapped_curved_stars_keep_the_flat_sheets_quality_beside_vertices_of_a_sphere_a_torus_and_a_tube()
 {
    for mesh in [
        Mesh::icosphere(0.5, 4).unwrap(),
        Mesh::torus(0.4, 0.15, 60, 24).unwrap(),
        Mesh::tube(0.2, 1.0, 40, 40).unwrap(),
    ] {
        let (centre, size) = extent(&mesh);
        let (mut snapped, mut exact) = (Vec::new(), Vec::new());
        for blade in planes(centre, size, 16) {
            snapped.push(worst_aspect_ratio(&mesh, &blade, &snapping_curved_stars()));
            exact.push(worst_aspect_ratio(&mesh, &blade, &CutOptions::default()));
        }
        // The refinement's threshold, d = 3, holds in every cut.
        let worst = snapped.iter().copied().fold(0.0, f64::max);
        assert!(worst <= 3.0 + 1e-9, "worst aspect ratio {worst}");
        // Without it, a crossing a hair from a vertex that may not move leaves a sliver.
        exact.sort_by(f64::total_cmp);
        assert!(exact[exact.len() / 2] > 10.0, "median worst {exact:?}");
    }
}

#[test]
fn a_plane_a_hair_from_a_tubes_rim_vertex_moves_it_along_the_rim() {
    // The plane runs nearly along the tube's axis and passes 2.4e-4 from a vertex of the
    // top rim: the vertex's only neighbour on its side is the last of its open fan,
    // which the guard once never looked at, so the vertex stayed and left a sliver of
    // aspect ratio 118.
    let tube = Mesh::tube(0.2, 1.0, 40, 40).unwrap();
    let blade = Blade::plane(
        Point3::new(
            0.051_702_965_361_923_744,
            0.093_918_598_671_773_75,
            0.496_177_761_631_952,
        ),
        Vector3::new(
            0.245_328_863_041_415_4,
            0.273_233_722_894_133_7,
            -0.015_961_800_759_744_18,
        ),
    )
    .unwrap();
    let rim_vertex = tube
        .positions()
        .iter()
        .position(|p| p.z == 1.0 && blade.signed_distance(p).abs() < 1e-3)
        .unwrap();
    let mut cut = tube.clone();
    let report = cut.cut_blade(&blade, &snapping_curved_stars()).unwrap();
    let worst = report.refine.unwrap().after.aspect_ratio.max;
    assert!(worst <= 3.0, "worst aspect ratio {worst}");
    let moved = cut.positions()[rim_vertex];
    assert!(
        blade.signed_distance(&moved).abs() <= 1e-12,
        "{moved} off the plane"
    );
    assert_eq!(moved.z, 1.0, "along the rim");
    assert_oriented_manifold(&cut);
}

/// The unit sheet's outline vertices after a cut: each on one of its four sides.
fn on_the_unit_squares_sides(mesh: &Mesh) -> bool {
    mesh.positions().iter().all(|p| {
        let inside = p.x > 0.0 && p.x < 1.0 && p.y > 0.0 && p.y < 1.0;
        let on_side = (p.x == 0.0 || p.x == 1.0 || p.y == 0.0 || p.y == 1.0)
            && (0.0..=1.0).contains(&p.x)
            && (0.0..=1.0).contains(&p.y);
        inside || on_side
    })
}

#[test]
fn blades_across_a_flat_sheet_slide_its_outline_vertices_along_the_outline_and_leave_no_sliver() {
    let mesh = Mesh::grid(50, 50, 1.0, 1.0).unwrap();
    let (centre, size) = extent(&mesh);
    for options in [CutOptions::default(), snapping_curved_stars()] {
        for blade in planes(centre, size, 16) {
            let mut cut = mesh.clone();
            let report = cut.cut_blade(&blade, &options).unwrap();
            let worst = report.refine.unwrap().after.aspect_ratio.max;
            // The refinement's threshold, d = 3, holds beside the outline too: a border
            // vertex a crossing passes near slides along the border onto the plane.
            assert!(worst <= 3.0 + 1e-9, "worst aspect ratio {worst}");
            assert!(on_the_unit_squares_sides(&cut), "a vertex left the outline");
            let change = (cut.rest_area() - mesh.rest_area()).abs() / mesh.rest_area();
            assert!(change < 1e-12, "area change {change:e}");
            for p in crack_points(&cut) {
                assert!(
                    blade.signed_distance(&p).abs() <= 1e-12 * size,
                    "{p} off the plane"
                );
            }
        }
    }
}

#[test]
fn a_blade_a_hair_from_a_vertex_moves_the_vertex_onto_it_on_flat_sheets_in_any_orientation() {
    // A crossing this near a vertex merges into it; the vertex then slides onto the
    // plane (its star is flat), so the crack lies on the plane, not a hair beside it.
    for mesh in [
        Mesh::grid(10, 10, 1.0, 1.0).unwrap(),
        tilted(10, [0.4, -0.7, 0.3]),
    ] {
        let (_, size) = extent(&mesh);
        let h = longest_edge(&mesh);
        // Vertex 44 lies inside the sheet; the plane passes 1e-6 of an edge from it.
        let v = mesh.positions()[44];
        let (e1, e2) = (mesh.positions()[45] - v, mesh.positions()[54] - v);
        // A slope that meets no other vertex of the sheet, the normal in its plane.
        let along = e1 + e2 * 0.37;
        let normal = e1.cross(&e2).cross(&along);
        let blade = Blade::plane(v + normal.normalize() * (1e-6 * h), normal).unwrap();
        let mut cut = mesh.clone();
        let report = cut.cut_blade(&blade, &CutOptions::default()).unwrap();
        assert!(report.snapped_vertices >= 1);
        assert!(blade.signed_distance(&cut.positions()[44]).abs() <= 1e-12 * size);
        for p in crack_points(&cut) {
            assert!(
                blade.signed_distance(&p).abs() <= 1e-12 * size,
                "{p} off the plane"
            );
        }
        let change = (cut.rest_area() - mesh.rest_area()).abs() / mesh.rest_area();
        assert!(change < 1e-12, "area change {change:e}");
        assert_oriented_manifold(&cut);
    }
}

/// A camera looking at the origin from the side, a little above.
fn from_the_side() -> nalgebra::Matrix4<f64> {
    Perspective3::new(1.0, 0.9, 0.01, 20.0).to_homogeneous()
        * Isometry3::look_at_rh(
            &Point3::new(2.5, 0.3, 0.4),
            &Point3::origin(),
            &Vector3::z(),
        )
        .to_homogeneous()
}

#[test]
fn curved_screen_strokes_bend_their_crack_inside_triangles_and_leave_no_sliver_there() {
    // A stroke's chords meet where the ray through their shared corner meets the
    // surface; corners clear of the edges there, curved stars snapped onto the chords'
    // planes, and a joint left a hair beside an edge (or beside the straight line
    // between its neighbours on the crack) taken off, leave the flat sheet's aim: no
    // triangle above aspect ratio 3 (a corner a hair from an edge made slivers of 90-480;
    // a joint beside an edge whose two ends had snapped, slivers of 4-7).
    let camera = from_the_side();
    let sphere = Mesh::icosphere(0.5, 4).unwrap();
    let config = SimConfig {
        cut: snapping_curved_stars(),
        ..SimConfig::default()
    };
    for k in 0..4 {
        let y = 250.0 + 80.0 * k as f64;
        let clicks = [
            [150.0, y],
            [350.0, y + 30.0],
            [450.0, y - 25.0],
            [650.0, y + 10.0],
        ];
        let mut sim = Simulation::new(sphere.clone(), Material::default(), config).unwrap();
        let report = sim.cut_screen(&camera, [800.0, 800.0], &clicks).unwrap();
        assert!(
            report.max_deviation <= 0.25,
            "chords {} px off",
            report.max_deviation
        );
        let worst = report.refine.unwrap().after.aspect_ratio.max;
        assert!(worst <= 3.0, "stroke {k}: worst aspect ratio {worst}");
        assert_oriented_manifold(sim.mesh());
    }
}

#[test]
fn a_stroke_across_a_torus_whose_joint_lies_beside_an_edge_in_a_chords_plane_stays_whole() {
    // One chord's piece runs along an edge taken to lie in its plane (within a thousandth
    // of an edge), the next chord's starts inside the triangle beside it: the two ends at
    // the joint lay 0.0021 apart (barycentric), were not joined, and the crack's two tips
    // there left slivers of aspect ratio 420.
    let camera = from_the_side();
    let torus = Mesh::torus(0.4, 0.15, 60, 24).unwrap();
    let config = SimConfig {
        cut: snapping_curved_stars(),
        ..SimConfig::default()
    };
    let clicks = [
        [150.0, 370.0],
        [350.0, 400.0],
        [450.0, 345.0],
        [650.0, 380.0],
    ];
    let mut sim = Simulation::new(torus, Material::default(), config).unwrap();
    let report = sim.cut_screen(&camera, [800.0, 800.0], &clicks).unwrap();
    assert!(report.max_deviation <= 0.25);
    let worst = report.refine.unwrap().after.aspect_ratio.max;
    assert!(worst <= 3.0, "worst aspect ratio {worst}");
    assert_oriented_manifold(sim.mesh());
}

#[test]
fn a_stroke_whose_snapped_crossing_cannot_be_cut_is_cut_unsnapped() {
    // On this coarse sphere the stroke's snapped crossing makes a triangle that would
    // turn over in rest space; snapping is an improvement, never a condition, so the
    // cut is made without it instead of being refused.
    let mesh = Mesh::icosphere(1.0, 1).unwrap();
    let (centre, size) = extent(&mesh);
    let eye = Vector3::new(-0.238_868_272, -0.266_764_131, -0.373_733_865);
    let eye = centre + eye.normalize() * 2.5 * size;
    let camera = Perspective3::new(1.0, 0.9, 0.01 * size, 20.0 * size).to_homogeneous()
        * Isometry3::look_at_rh(&eye, &centre, &Vector3::z()).to_homogeneous();
    let clicks = [
        [511.809_590_330_921_3, 317.005_804_011_110_85],
        [268.536_608_038_419_84, 273.258_138_533_026_2],
        [469.833_209_116_099_45, 498.267_259_709_509_77],
        [649.484_999_984_466_5, 518.855_018_172_909_4],
    ];
    let config = SimConfig {
        cut: snapping_curved_stars(),
        ..SimConfig::default()
    };
    let mut sim = Simulation::new(mesh, Material::default(), config).unwrap();
    let report = sim
        .cut_screen_layers(
            &camera,
            [800.0, 800.0],
            &clicks,
            incise::ScreenLayers::Nearest,
        )
        .unwrap();
    assert!(report.changed);
    assert_oriented_manifold(sim.mesh());
}

#[test]
fn a_sphere_at_rest_cut_with_curved_stars_snapped_stays_at_rest_turned_or_not() {
    // Each snapped or smoothed vertex of a curved star is lifted off its star to keep
    // its area; the simulation carries the lift along the corners' normal where they
    // are, so a sphere at rest, or turned rigidly, stores no energy after the cut.
    let config = SimConfig {
        gravity: Vector3::zeros(),
        cut: snapping_curved_stars(),
        ..SimConfig::default()
    };
    let turn = nalgebra::Rotation3::from_axis_angle(&Vector3::x_axis(), 0.6)
        * nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), 0.4);
    for turned in [false, true] {
        let sim = Simulation::new(
            Mesh::icosphere(0.5, 3).unwrap(),
            Material::default(),
            config,
        )
        .unwrap();
        let area = sim.mesh().rest_area();
        let mut snapshot = sim.snapshot();
        if turned {
            for p in &mut snapshot.positions {
                *p = (turn * Point3::from(*p)).coords.into();
            }
        }
        let mut sim = Simulation::from_snapshot(snapshot).unwrap();
        let at = Point3::new(0.01, -0.02, 0.07);
        let normal = Vector3::new(0.1, 0.2, 1.0);
        let blade = if turned {
            Blade::plane(turn * at, turn * normal).unwrap()
        } else {
            Blade::plane(at, normal).unwrap()
        };
        let report = sim.cut_blade(&blade).unwrap();
        let lifted = report
            .delta
            .moved_vertices
            .iter()
            .chain(&report.delta.smoothed_vertices)
            .filter(|m| m.normal_offset != 0.0)
            .count();
        assert!(lifted > 0, "turned {turned}: the cut lifts some vertices");
        assert_eq!(report.pieces, 2);
        let change = (sim.mesh().rest_area() - area).abs() / area;
        assert!(change < 1e-12, "turned {turned}: area change {change:e}");
        let elastic = sim.energy().elastic;
        assert!(
            elastic.abs() < 1e-12,
            "turned {turned}: elastic energy {elastic:e}"
        );
        let fastest = common::fastest_after_steps(&mut sim, 10, 0.01);
        assert!(fastest < 1e-8, "turned {turned}: {fastest}");
    }
}

#[test]
fn a_blade_with_curved_stars_snapped_keeps_a_simulations_assembly_equal_to_a_fresh_one() {
    let mesh = Mesh::icosphere(0.5, 3).unwrap();
    let config = SimConfig {
        cut: snapping_curved_stars(),
        ..SimConfig::default()
    };
    // Bending on: a moved vertex changes its stencils' rest curvature too.
    let material = Material {
        bending: 1e-4,
        ..Material::default()
    };
    let mut sim = Simulation::new(mesh, material, config).unwrap();
    let top: Vec<VertexId> = (0..sim.mesh().vertex_count())
        .map(|v| VertexId(v as u32))
        .filter(|v| sim.positions()[v.index()].z > 0.45)
        .collect();
    sim.set_pinned(&top, true).unwrap();
    for _ in 0..10 {
        sim.step(1.0 / 60.0).unwrap();
    }
    let pinned_before: Vec<Point3<f64>> = top.iter().map(|v| sim.positions()[v.index()]).collect();
    let blade = Blade::plane(Point3::new(0.01, -0.02, 0.07), Vector3::new(0.1, 0.2, 1.0)).unwrap();
    let report = sim.cut_blade(&blade).unwrap();
    assert!(report.snapped_vertices > 0, "the blade moves some vertices");
    assert_eq!(report.pieces, 2);
    assert!(assembly_difference(&sim) <= 1e-9);
    // The blade cut the hanging sphere where it hangs: each crack vertex lies on the
    // plane there, the lifted ones too (their lifts carried within the plane).
    let lifted = report
        .delta
        .moved_vertices
        .iter()
        .filter(|m| m.normal_offset != 0.0)
        .count();
    assert!(lifted > 0, "some snapped vertices are lifted");
    for e in sim.mesh().edges().iter().filter(|e| e.is_crack()) {
        for v in e.vertices {
            let off = blade.signed_distance(&sim.positions()[v.index()]).abs();
            assert!(off <= 1e-12, "crack vertex {v} {off:e} off the plane");
        }
    }
    assert!(common::render_buffers_are_fresh(&sim));
    for (v, before) in top.iter().zip(&pinned_before) {
        assert_eq!(
            sim.positions()[v.index()],
            *before,
            "pinned vertex {v} moved"
        );
    }
    for _ in 0..20 {
        sim.step(1.0 / 60.0).unwrap();
    }
    assert!(sim.energy().total().is_finite());
}

#[test]
fn a_snap_fraction_outside_its_range_is_refused_naming_it_and_the_mesh_is_unchanged() {
    let sphere = Mesh::icosphere(0.5, 2).unwrap();
    let blade = Blade::plane(Point3::origin(), Vector3::z()).unwrap();
    for fraction in [-0.1, 0.5, 0.9, f64::NAN] {
        let options = CutOptions {
            snap_fraction: fraction,
            ..snapping_curved_stars()
        };
        let mut cut = sphere.clone();
        let e = cut.cut_blade(&blade, &options).unwrap_err();
        assert!(e.to_string().starts_with("snap_fraction"), "{e}");
        assert_eq!(cut, sphere);
    }
}

#[test]
fn a_blade_across_the_torus_leaves_no_sliver_beside_a_crack_vertex_below_the_area_floor() {
    // One of the forty planes of docs/method.md's table: bisection made a vertex a tenth
    // of an edge off the plane beside a crack vertex, and the star of that vertex held
    // triangles just below the area floor, so smoothing left it: aspect ratio 5.49.
    let torus = Mesh::torus(0.4, 0.15, 60, 24).unwrap();
    let blade = Blade::plane(
        Point3::new(
            0.057_691_046_722_817_66,
            0.092_659_517_413_238,
            -0.048_088_761_033_263_115,
        ),
        Vector3::new(
            -0.177_011_026_395_615_94,
            0.043_588_906_715_671_17,
            0.529_426_852_384_047_1,
        ),
    )
    .unwrap();
    let mut cut = torus.clone();
    let report = cut.cut_blade(&blade, &snapping_curved_stars()).unwrap();
    let worst = report.refine.unwrap().after.aspect_ratio.max;
    assert!(worst <= 3.0, "worst aspect ratio {worst}");
    assert_oriented_manifold(&cut);
    for p in crack_points(&cut) {
        assert!(
            blade.signed_distance(&p).abs() <= 1e-12,
            "{p} off the plane"
        );
    }
}

/// The camera of docs/method.md's stroke rows for `mesh`, and `count` strokes spread over
/// its height on the screen (four clicks each, wider than the surface on both sides).
fn strokes_across(mesh: &Mesh, count: usize) -> (nalgebra::Matrix4<f64>, Vec<[[f64; 2]; 4]>) {
    let p = mesh.positions();
    let lo = p.iter().fold(p[0], |a, b| a.inf(b));
    let hi = p.iter().fold(p[0], |a, b| a.sup(b));
    let (centre, size) = (nalgebra::center(&lo, &hi), (hi - lo).norm());
    let eye = centre + Vector3::new(2.5, 0.3, 0.4) * (size / 1.8);
    let view_projection = Perspective3::new(1.0, 0.9, 0.01, 20.0).to_homogeneous()
        * Isometry3::look_at_rh(&eye, &centre, &Vector3::z()).to_homogeneous();
    let camera = incise::Camera::new(view_projection, VIEWPORT).unwrap();
    let (mut top, mut bottom, mut left, mut right) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for q in camera.project_all(p).into_iter().flatten() {
        let (x, y) = (
            (q.x + 1.0) * 0.5 * VIEWPORT[0],
            (1.0 - q.y) * 0.5 * VIEWPORT[1],
        );
        (top, bottom) = (top.min(y), bottom.max(y));
        (left, right) = (left.min(x), right.max(x));
    }
    let strokes = (0..count)
        .map(|k| {
            let y = top + (bottom - top) * (k as f64 + 0.5) / count as f64;
            let (x0, x1) = (left - 40.0, right + 40.0);
            let w = x1 - x0;
            [
                [x0, y],
                [x0 + 0.4 * w, y + 0.06 * w],
                [x0 + 0.6 * w, y - 0.05 * w],
                [x1, y + 0.02 * w],
            ]
        })
        .collect();
    (view_projection, strokes)
}

const VIEWPORT: [f64; 2] = [800.0, 800.0];

#[test]
fn every_ill_shaped_triangle_a_stroke_leaves_on_a_curved_surface_is_one_the_report_accounts_for() {
    // The flat sheet's standard (tests/cut_scenarios.rs): a triangle above d is left only
    // where the report says why, below the area floor or on a crack edge refinement may
    // not split. docs/method.md's stroke rows, every stroke across the torus and the tube.
    for mesh in [
        Mesh::torus(0.4, 0.15, 60, 24).unwrap(),
        Mesh::tube(0.2, 1.0, 40, 40).unwrap(),
    ] {
        let (camera, strokes) = strokes_across(&mesh, 16);
        for (k, clicks) in strokes.iter().enumerate() {
            let config = SimConfig {
                cut: snapping_curved_stars(),
                ..SimConfig::default()
            };
            let mut sim = Simulation::new(mesh.clone(), Material::default(), config).unwrap();
            let report = sim.cut_screen(&camera, VIEWPORT, clicks).unwrap();
            assert!(report.refine.is_some(), "stroke {k}");
            let d = refined_options().max_aspect_ratio;
            common::invariants::assert_ill_shaped_triangles_accounted_for(sim.mesh(), &report, d);
        }
    }
}

#[test]
fn with_the_area_floor_at_one_percent_every_stroke_across_the_torus_meets_the_worst_aspect_ratio_aim()
 {
    // As on the flat sheet (the flower and the loop of tests/cut_scenarios.rs): the two
    // strokes that leave a triangle above 3 leave it just below the thesis's 3% floor
    // (a bisection vertex a twentieth of an edge beside a crack vertex), and a lower
    // floor lets refinement mend it.
    let torus = Mesh::torus(0.4, 0.15, 60, 24).unwrap();
    let (camera, strokes) = strokes_across(&torus, 16);
    let options = CutOptions {
        refine: Some(incise::RefineOptions {
            min_area_ratio: 0.01,
            ..refined_options()
        }),
        ..snapping_curved_stars()
    };
    for (k, clicks) in strokes.iter().enumerate() {
        let config = SimConfig {
            cut: options,
            ..SimConfig::default()
        };
        let mut sim = Simulation::new(torus.clone(), Material::default(), config).unwrap();
        let report = sim.cut_screen(&camera, VIEWPORT, clicks).unwrap();
        let worst = report.refine.unwrap().after.aspect_ratio.max;
        assert!(worst <= 3.0, "stroke {k}: worst aspect ratio {worst}");
        assert_oriented_manifold(sim.mesh());
    }
}

fn refined_options() -> incise::RefineOptions {
    snapping_curved_stars().refine.unwrap()
}
