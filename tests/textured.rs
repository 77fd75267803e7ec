//! Textured models: texture coordinates per triangle corner kept through cuts and
//! refinement, UV seams kept on both sides, and cuts drawn in texture space.

mod common;

use common::surfaces::triangle_indices;

use incise::{Blade, CutOptions, CutPath, Mesh, TriangleId, VertexId};
use nalgebra::{Point2, Point3, Vector3};

/// A 6 x 6 sheet of unit squares whose right half (x >= 3) has its own texture chart:
/// chart 0 maps (x, y) to (x / 6, y / 6), chart 1 to (10 + x / 6, y / 6). The edges
/// along x = 3 are a seam.
fn two_charts() -> Mesh {
    let grid = Mesh::grid(7, 7, 6.0, 6.0).unwrap();
    let positions: Vec<[f64; 3]> = grid.positions().iter().map(|p| [p.x, p.y, p.z]).collect();
    let triangles = triangle_indices(&grid);
    let corner_uvs: Vec<[[f64; 2]; 3]> = triangles
        .iter()
        .map(|t| {
            let right = t.iter().all(|&v| positions[v as usize][0] >= 3.0);
            t.map(|v| chart_uv(right, positions[v as usize]))
        })
        .collect();
    Mesh::from_indexed_with_corner_uvs(&positions, &triangles, &corner_uvs).unwrap()
}

/// A flat n x n grid over the unit square whose texture is a smooth distortion of it,
/// (x + 0.3 x y, y + 0.2 x²): one affine map inside each triangle, a different one in
/// each (no star's texture is one affine map of it).
fn distorted_grid(n: usize) -> Mesh {
    let grid = Mesh::grid(n, n, 1.0, 1.0).unwrap();
    let positions: Vec<[f64; 3]> = grid.positions().iter().map(|p| p.coords.into()).collect();
    let uvs: Vec<[f64; 2]> = grid
        .positions()
        .iter()
        .map(|p| [p.x + 0.3 * p.x * p.y, p.y + 0.2 * p.x * p.x])
        .collect();
    Mesh::from_indexed_with_uvs(&positions, &uvs, &triangle_indices(&grid)).unwrap()
}

fn chart_uv(right: bool, p: [f64; 3]) -> [f64; 2] {
    [if right { 10.0 } else { 0.0 } + p[0] / 6.0, p[1] / 6.0]
}

/// Every corner's texture coordinate is its chart's map of its rest position: the texture
/// is continuous on each side of the seam and nowhere smeared across it.
fn assert_charts_kept(mesh: &Mesh) {
    let uvs = mesh.corner_uvs().unwrap();
    for (t, tri) in mesh.triangles().iter().enumerate() {
        let right = uvs[t][0].x >= 5.0;
        for (k, v) in tri.vertices.iter().enumerate() {
            let p = mesh.positions()[v.index()];
            let expected = chart_uv(right, [p.x, p.y, p.z]);
            let got = uvs[t][k];
            assert!(
                (got.x - expected[0]).abs() < 1e-12 && (got.y - expected[1]).abs() < 1e-12,
                "triangle {t} corner {k}: {got} for {expected:?}"
            );
        }
    }
}

#[test]
fn a_cut_across_a_seam_keeps_both_sides_texture() {
    let mut mesh = two_charts();
    assert_eq!(mesh.seam_edge_count(), 6);
    let blade = Blade::plane(Point3::new(0.0, 2.5, 0.0), Vector3::new(0.1, 1.0, 0.0)).unwrap();
    let report = mesh.cut_blade(&blade, &CutOptions::default()).unwrap();
    assert_eq!(report.pieces, 2);
    mesh.check_conformity().unwrap();
    assert_charts_kept(&mesh);
    // The seam edge the crack crossed is split on both sides: more seam edges, not fewer.
    assert!(mesh.seam_edge_count() >= 6, "{}", mesh.seam_edge_count());
}

#[test]
fn a_texture_space_circle_punches_a_sheet_like_the_same_circle_in_material_space() {
    // A grid's texture coordinates are its (x, y) over its size: the circle of radius
    // 0.2 in UV is the circle of radius 0.2 in material space on the unit sheet.
    let mut by_uv = Mesh::grid(20, 20, 1.0, 1.0).unwrap();
    let circle = CutPath::circle(Point2::new(0.5, 0.5), 0.2).unwrap();
    let area = by_uv.rest_area();
    let report = by_uv
        .cut_uv(std::slice::from_ref(&circle), &CutOptions::default())
        .unwrap();
    assert_eq!(report.pieces, 2);
    by_uv.check_conformity().unwrap();
    assert!((by_uv.rest_area() - area).abs() < 1e-12);
    let tolerance = 0.05 / 19.0 * 1.2;
    assert!(
        report.max_deviation <= tolerance,
        "{}",
        report.max_deviation
    );
    // Every crack vertex lies on the circle within the chordal tolerance.
    for e in by_uv.edges().iter().filter(|e| e.is_crack()) {
        for v in e.vertices {
            let p = by_uv.positions()[v.index()];
            let r = (Point2::new(p.x, p.y) - Point2::new(0.5, 0.5)).norm();
            assert!((r - 0.2).abs() <= tolerance, "vertex {v} at radius {r}");
        }
    }
    let mut by_material = Mesh::grid(20, 20, 1.0, 1.0).unwrap();
    let material = by_material.cut(&circle, &CutOptions::default()).unwrap();
    assert_eq!(material.pieces, report.pieces);
}

#[test]
fn a_texture_space_circle_touching_an_edge_leaves_no_two_crack_vertices_a_hair_apart() {
    // The tube's texture columns lie at u = k / 40: a circle reaching exactly to one
    // (at its leftmost point, and at its start, its rightmost) dips across the column's
    // edge and back by rounding, 5e-9 along it; the two crossings made two crack vertices
    // that far apart, a triangle of aspect ratio 3e6.
    let tube = Mesh::tube(0.2, 1.0, 40, 40).unwrap();
    let spacing = 1.0 / 40.0;
    for (centre, radius) in [((0.3, 0.35), 0.1), ((0.55, 0.55), 0.15)] {
        let circle = CutPath::circle(Point2::new(centre.0, centre.1), radius).unwrap();
        let mut cut = tube.clone();
        let report = cut.cut_uv(&[circle], &CutOptions::default()).unwrap();
        assert_eq!(report.pieces, 2);
        cut.check_conformity().unwrap();
        let shortest = (0..cut.triangles().len())
            .flat_map(|t| cut.edge_lengths(TriangleId(t as u32)).unwrap())
            .fold(f64::INFINITY, f64::min);
        assert!(
            shortest > 1e-4 * spacing,
            "circle at {centre:?}: an edge {shortest:e} long"
        );
    }
}

#[test]
fn texture_space_circles_on_the_tube_with_curved_stars_snapped_keep_the_flat_sheets_quality_and_the_area()
 {
    // Every star of the tube is curved: only `snap_curved_stars` lets its vertices slide
    // onto a texture-space path, and the crack edges then split on the path where they
    // run inside one original triangle. One of these circles (the sixth) passes through
    // a vertex it moved nearly along that vertex's diagonal edge and crosses the edge
    // again a thirtieth along it: aspect ratio 17.8 unless that move is undone.
    let tube = Mesh::tube(0.2, 1.0, 40, 40).unwrap();
    let options = CutOptions {
        snap_curved_stars: true,
        ..CutOptions::default()
    };
    for k in 0..16 {
        let turn = k as f64 * 0.7;
        let centre = Point2::new(0.5 + 0.15 * turn.cos(), 0.5 + 0.15 * turn.sin());
        let radius = 0.05 + 0.1 * ((k * 7) % 16) as f64 / 16.0;
        let mut cut = tube.clone();
        let report = cut
            .cut_uv(&[CutPath::circle(centre, radius).unwrap()], &options)
            .unwrap();
        assert_eq!(report.pieces, 2, "circle {k}");
        cut.check_conformity().unwrap();
        let worst = worst_changed(&cut, &report);
        assert!(worst <= 3.0, "circle {k}: aspect ratio {worst}");
        assert_crack_on_circle(&cut, centre, radius, k);
        // Each moved vertex is lifted along a star triangle's normal to keep its star's
        // area, its texture coordinate on the circle.
        let change = (cut.rest_area() - tube.rest_area()).abs() / tube.rest_area();
        assert!(change < 1e-12, "circle {k}: area change {change:e}");
    }
}

#[test]
fn texture_space_circles_on_a_distorted_texture_leave_no_sliver_and_keep_the_area() {
    // A flat sheet whose texture is no one affine map over any star: its vertices slide
    // onto the circles in position and texture alike (the surface stays, the texture in
    // a moved vertex's star is interpolated anew), so no sliver is left beside them. One
    // circle of the sixteen passes through a vertex nearly along a diagonal and crosses
    // it a tenth of the way along: the short crack edge left triangles of aspect ratio
    // 3.82 beside it until its far end slid along the circle.
    let sheet = distorted_grid(40);
    for k in 0..16 {
        let turn = k as f64 * 0.7;
        let centre = Point2::new(0.5 + 0.15 * turn.cos(), 0.5 + 0.15 * turn.sin());
        let radius = 0.05 + 0.1 * ((k * 7) % 16) as f64 / 16.0;
        let mut cut = sheet.clone();
        let report = cut
            .cut_uv(
                &[CutPath::circle(centre, radius).unwrap()],
                &CutOptions::default(),
            )
            .unwrap();
        assert_eq!(report.pieces, 2, "circle {k}");
        assert!(report.snapped_vertices > 0, "circle {k}");
        cut.check_conformity().unwrap();
        assert!((cut.rest_area() - sheet.rest_area()).abs() <= 1e-12 * sheet.rest_area());
        let worst = worst_changed(&cut, &report);
        assert!(worst <= 3.0, "circle {k}: aspect ratio {worst}");
        assert_crack_on_circle(&cut, centre, radius, k);
    }
}

#[test]
fn a_texture_space_path_stops_where_it_leaves_its_chart() {
    let mut mesh = two_charts();
    // From x = 1.2 (u = 0.2) to u = 0.9, beyond chart 0 (which ends at u = 0.5, x = 3).
    let line = CutPath::polyline(&[Point2::new(0.2, 0.41), Point2::new(0.9, 0.43)]).unwrap();
    let report = mesh.cut_uv(&[line], &CutOptions::default()).unwrap();
    assert!(report.changed);
    assert_eq!(report.pieces, 1);
    mesh.check_conformity().unwrap();
    assert_charts_kept(&mesh);
    let reach = mesh
        .edges()
        .iter()
        .filter(|e| e.is_crack())
        .flat_map(|e| e.vertices)
        .map(|v| mesh.positions()[v.index()].x)
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(
        (reach - 3.0).abs() < 1e-9,
        "the crack reaches x = {reach}, not the seam"
    );
}

#[test]
fn refinement_and_flips_keep_the_charts() {
    let mut mesh = two_charts();
    let slit = CutPath::polyline(&[Point2::new(0.5, 3.3), Point2::new(5.5, 3.7)]).unwrap();
    mesh.cut(&slit, &CutOptions::default()).unwrap();
    mesh.check_conformity().unwrap();
    assert_charts_kept(&mesh);
    let t = TriangleId(0);
    assert!(
        mesh.uv_at(t, mesh.triangle(t).unwrap().vertices[0])
            .is_some()
    );
}

#[test]
fn a_texture_space_path_on_a_mesh_without_texture_coordinates_is_refused() {
    let mut sphere = Mesh::icosphere(1.0, 1).unwrap();
    let line = CutPath::polyline(&[Point2::new(0.1, 0.1), Point2::new(0.9, 0.9)]).unwrap();
    let err = sphere
        .cut_uv(&[line], &CutOptions::default())
        .unwrap_err()
        .to_string();
    assert!(err.starts_with("path:") && err.contains("texture"), "{err}");
}

#[test]
fn render_buffers_of_a_seamed_model_after_cuts_equal_a_fresh_build() {
    let mut sim = incise::Simulation::new(
        two_charts(),
        incise::Material::default(),
        incise::SimConfig::default(),
    )
    .unwrap();
    sim.step(1.0 / 60.0).unwrap();
    // A model with a seam has vertices drawn twice: its buffers are rebuilt after each
    // cut, away from the seam and across it.
    let left = CutPath::polyline(&[Point2::new(-0.5, 4.3), Point2::new(2.0, 4.6)]).unwrap();
    sim.cut(&left).unwrap();
    assert!(common::render_buffers_are_fresh(&sim));
    sim.step(1.0 / 60.0).unwrap();
    let across = Blade::plane(Point3::new(0.0, 2.5, 0.0), Vector3::new(0.1, 1.0, 0.0)).unwrap();
    assert_eq!(sim.cut_blade(&across).unwrap().pieces, 2);
    assert!(common::render_buffers_are_fresh(&sim));
    let buffers = sim.render_buffers();
    assert!(
        buffers.source_vertices.len() > sim.mesh().vertex_count(),
        "the seam drawn twice"
    );
}

#[test]
fn render_buffers_handed_a_foreign_delta_rebuild_rather_than_panic() {
    let big = Mesh::grid(6, 6, 1.0, 1.0).unwrap();
    let small = Mesh::grid(3, 3, 1.0, 1.0).unwrap();
    let mut buffers = incise::RenderBuffers::default();
    buffers.update(&big, big.positions(), true);
    // A delta of the big mesh handed in with the small one.
    let delta = incise::MeshDelta {
        changed_triangles: vec![TriangleId(0)],
        triangles_before: big.triangle_count(),
        vertices_before: big.vertex_count(),
        ..Default::default()
    };
    buffers.take_in_cut(&small, small.positions(), &delta);
    let mut fresh = incise::RenderBuffers::default();
    fresh.update(&small, small.positions(), true);
    assert_eq!(buffers, fresh);
}

/// The worst aspect ratio among the triangles a cut changed.
/// Every crack vertex of `cut` lies on the texture-space circle (circle `k` of a row) to
/// 1e-12, in each triangle's own texture coordinates.
fn assert_crack_on_circle(cut: &Mesh, centre: Point2<f64>, radius: f64, k: usize) {
    for (t, triangle) in cut.triangles().iter().enumerate() {
        for &e in triangle
            .edges
            .iter()
            .filter(|&&e| cut.edge(e).unwrap().is_crack())
        {
            for v in cut.edge(e).unwrap().vertices {
                let uv = cut.uv_at(TriangleId(t as u32), v).unwrap();
                let off = ((uv - centre).norm() - radius).abs();
                assert!(off <= 1e-12, "circle {k}: crack vertex {v} {off:e} off it");
            }
        }
    }
}

fn worst_changed(mesh: &Mesh, report: &incise::CutReport) -> f64 {
    mesh.quality_of(&report.delta.changed_triangles)
        .aspect_ratio
        .max
}

#[test]
fn a_texture_space_path_snaps_vertices_whose_texture_is_one_affine_map_and_keeps_it() {
    // A line passing near grid vertices: on the grid the texture is (x, y), one affine
    // map over every star, so a vertex slides onto the path in both and the texture is
    // kept to the bit of the map.
    let line = CutPath::polyline(&[Point2::new(0.02, 0.313), Point2::new(0.98, 0.4)]).unwrap();
    let unrefined = |snap_fraction| CutOptions {
        snap_fraction,
        refine: None,
        ..CutOptions::default()
    };
    let mut snapped = Mesh::grid(20, 20, 1.0, 1.0).unwrap();
    let area = snapped.rest_area();
    let report = snapped
        .cut_uv(std::slice::from_ref(&line), &unrefined(0.3))
        .unwrap();
    assert!(report.snapped_vertices > 0);
    snapped.check_conformity().unwrap();
    assert!((snapped.rest_area() - area).abs() < 1e-12);
    for (t, tri) in snapped.triangles().iter().enumerate() {
        for v in tri.vertices {
            let uv = snapped.uv_at(incise::TriangleId(t as u32), v).unwrap();
            let p = snapped.positions()[v.index()];
            assert!((uv - Point2::new(p.x, p.y)).norm() < 1e-12, "vertex {v}");
        }
    }
    // Every crack vertex lies on the line.
    let (a, b) = (Point2::new(0.02, 0.313), Point2::new(0.98, 0.4));
    let off_line = |p: Point2<f64>| ((b - a).perp(&(p - a)) / (b - a).norm()).abs();
    for e in snapped.edges().iter().filter(|e| e.is_crack()) {
        for v in e.vertices {
            let p = snapped.positions()[v.index()];
            assert!(off_line(Point2::new(p.x, p.y)) < 1e-12, "crack vertex {v}");
        }
    }
    let mut plain = Mesh::grid(20, 20, 1.0, 1.0).unwrap();
    let without = plain.cut_uv(&[line], &unrefined(0.0)).unwrap();
    assert!(
        worst_changed(&snapped, &report) < worst_changed(&plain, &without),
        "{} against {}",
        worst_changed(&snapped, &report),
        worst_changed(&plain, &without)
    );
}

#[test]
fn a_vertex_whose_texture_is_not_one_affine_map_of_its_star_slides_in_both() {
    // The grid with one vertex's texture coordinate nudged: its star's texture is no
    // longer one affine map, but the star is flat, so the vertex slides along its edge
    // in position and texture alike (the texture inside the star is interpolated anew,
    // as smoothing does) and the sheet keeps its area.
    let grid = Mesh::grid(20, 20, 1.0, 1.0).unwrap();
    let positions: Vec<[f64; 3]> = grid.positions().iter().map(|p| p.coords.into()).collect();
    let nudged = 20 * 6 + 7; // (7, 6): x = 7/19, y = 6/19 = 0.3158
    let uvs: Vec<[f64; 2]> = grid
        .positions()
        .iter()
        .enumerate()
        .map(|(i, p)| {
            if i == nudged {
                [p.x + 0.004, p.y - 0.003]
            } else {
                [p.x, p.y]
            }
        })
        .collect();
    let triangles = triangle_indices(&grid);
    let mut mesh = Mesh::from_indexed_with_uvs(&positions, &uvs, &triangles).unwrap();
    let (before, area) = (mesh.positions()[nudged], mesh.rest_area());
    // Through the nudged vertex's texture neighbourhood, a hair from it.
    let line = CutPath::polyline(&[Point2::new(0.02, 0.3138), Point2::new(0.98, 0.3138)]).unwrap();
    let unrefined = CutOptions {
        refine: None,
        ..CutOptions::default()
    };
    let report = mesh.cut_uv(&[line], &unrefined).unwrap();
    mesh.check_conformity().unwrap();
    assert!(report.snapped_vertices > 0);
    let after = mesh.positions()[nudged];
    assert!(after != before && after.z == 0.0, "{before} -> {after}");
    assert!((mesh.rest_area() - area).abs() < 1e-12 * area);
    let v = VertexId(nudged as u32);
    for &t in mesh.triangles_around(v).iter() {
        let uv = mesh.uv_at(t, v).unwrap();
        assert!((uv.y - 0.3138).abs() < 1e-12, "texture {uv} off the line");
    }
}

/// Across every edge two triangles share, the edge spans the same texture vector in both:
/// the texture is continuous there up to a translation (none off a seam; a tube's seam
/// is one turn of u).
fn assert_texture_continuous_up_to_translation(mesh: &Mesh) {
    let uvs = mesh.corner_uvs().unwrap();
    let span = |t: TriangleId, a: VertexId, b: VertexId| {
        let tri = mesh.triangles()[t.index()];
        let at = |v: VertexId| uvs[t.index()][tri.vertices.iter().position(|&w| w == v).unwrap()];
        at(b) - at(a)
    };
    for edge in mesh.edges() {
        let (t1, Some(t2)) = edge.triangles() else {
            continue;
        };
        let [a, b] = edge.vertices;
        let (d1, d2) = (span(t1, a, b), span(t2, a, b));
        assert!((d1 - d2).norm() < 1e-12, "edge {a}-{b}: {d1} against {d2}");
    }
}

#[test]
fn a_snapped_blade_moves_vertices_on_a_wrap_around_seam_and_keeps_both_sides_texture() {
    // A plane 0.004 above a ring of the textured tube (its seam along angle 0, u 0 on one
    // side and 1 on the other; rings 1/12 apart), curved stars snapped: the ring's
    // vertices move onto the plane, the seam's among them, each side's texture moving
    // with it.
    let mesh = Mesh::tube(0.2, 1.0, 24, 13).unwrap();
    let uvs = mesh.corner_uvs().unwrap();
    // The seam's vertex on the middle ring: its corners' u are 0 and 1.
    let seam_vertex = (0..mesh.vertex_count() as u32)
        .map(VertexId)
        .find(|&v| {
            let p = mesh.positions()[v.index()];
            let us: Vec<f64> = mesh
                .triangles()
                .iter()
                .enumerate()
                .flat_map(|(t, tri)| {
                    tri.vertices
                        .iter()
                        .position(|&w| w == v)
                        .map(|k| uvs[t][k].x)
                })
                .collect();
            (p.z - 0.5).abs() < 1e-12 && us.contains(&0.0) && us.contains(&1.0)
        })
        .unwrap();
    let blade = Blade::plane(Point3::new(0.0, 0.0, 0.504), Vector3::new(0.0, 0.02, 1.0)).unwrap();
    let options = CutOptions {
        snap_curved_stars: true,
        ..CutOptions::default()
    };
    let mut cut = mesh.clone();
    let report = cut.cut_blade(&blade, &options).unwrap();
    assert_eq!(report.pieces, 2);
    cut.check_conformity().unwrap();
    assert!(
        report
            .delta
            .moved_vertices
            .iter()
            .any(|m| m.id == seam_vertex),
        "the seam's vertex {seam_vertex} moved onto the plane"
    );
    assert!((blade.signed_distance(&cut.positions()[seam_vertex.index()])).abs() < 1e-12);
    assert_texture_continuous_up_to_translation(&cut);
    // The same cut in a running simulation: its render buffers take the moved seam in.
    let config = incise::SimConfig {
        cut: options,
        ..incise::SimConfig::default()
    };
    let mut sim = incise::Simulation::new(mesh, incise::Material::default(), config).unwrap();
    sim.step(1.0 / 60.0).unwrap();
    assert_eq!(sim.cut_blade(&blade).unwrap().pieces, 2);
    assert!(common::render_buffers_are_fresh(&sim));
    sim.step(1.0 / 60.0).unwrap();
    assert!(
        sim.positions()
            .iter()
            .all(|p| p.coords.iter().all(|c| c.is_finite()))
    );
}

/// A slit along the middle ring of a 24 x 23 tube's texture, from inside one ring edge
/// to inside another: the start lies on an inner edge, and the two triangles beside it
/// placed it an ulp apart (from their own barycentric coordinates), two points no
/// triangulation resolves, so the cut was refused.
#[test]
fn a_texture_space_slit_along_a_ring_from_inside_an_edge_is_cut() {
    for (around, rings) in [(24, 23), (28, 21), (24, 31)] {
        let mut tube = Mesh::tube(0.2, 1.0, around, rings).unwrap();
        let slit = CutPath::polyline(&[Point2::new(0.1, 0.5), Point2::new(0.3, 0.5)]).unwrap();
        let report = tube.cut_uv(&[slit], &CutOptions::default()).unwrap();
        assert_eq!(report.pieces, 1);
        assert!(report.crack_edges > 0);
        tube.check_conformity().unwrap();
    }
}

proptest::proptest! {
    #![proptest_config(common::config(48))]

    /// A straight texture-space slit along a ring or a column of the tube's texture grid
    /// (along its edges, from and to anywhere on the line, ends inside edges or at
    /// vertices): the cut is made, the tube stays one piece, conforming, an oriented
    /// manifold with its area, and every crack vertex lies on the line in texture space.
    /// Each path end on an inner edge is one point of it from either triangle (two an
    /// ulp apart made the cut fail on a 24 x 23 tube).
    #[test]
    fn a_texture_space_slit_along_the_tubes_grid_lines_cuts_along_its_edges(
        around in 12usize..32,
        rings in 6usize..32,
        along_a_ring in proptest::bool::ANY,
        line in 0.0f64..1.0,
        ends in (0.05f64..0.95, 0.05f64..0.95),
    ) {
        proptest::prop_assume!((ends.0 - ends.1).abs() > 0.05);
        let mesh = Mesh::tube(0.2, 1.0, around, rings).unwrap();
        // A ring or a column of vertices (not the seam at u = 0).
        let (fixed, p) = if along_a_ring {
            let j = ((line * (rings - 1) as f64) as usize).clamp(1, rings - 2);
            let v = j as f64 / (rings - 1) as f64;
            (v, [Point2::new(ends.0, v), Point2::new(ends.1, v)])
        } else {
            let i = ((line * around as f64) as usize).clamp(1, around - 1);
            let u = i as f64 / around as f64;
            (u, [Point2::new(u, ends.0), Point2::new(u, ends.1)])
        };
        let slit = CutPath::polyline(&p).unwrap();
        let mut cut = mesh.clone();
        let report = cut.cut_uv(&[slit], &CutOptions::default());
        proptest::prop_assert!(report.is_ok(), "{:?}", report.err());
        let report = report.unwrap();
        proptest::prop_assert_eq!(report.pieces, 1);
        proptest::prop_assert!(report.crack_edges > 0);
        cut.check_conformity().unwrap();
        common::surfaces::assert_oriented_manifold(&cut);
        let change = (cut.rest_area() - mesh.rest_area()).abs();
        proptest::prop_assert!(change <= 1e-12 * mesh.rest_area(), "area change {:e}", change);
        for (t, triangle) in cut.triangles().iter().enumerate() {
            for &e in triangle.edges.iter().filter(|&&e| cut.edge(e).unwrap().is_crack()) {
                for v in cut.edge(e).unwrap().vertices {
                    let uv = cut.uv_at(TriangleId(t as u32), v).unwrap();
                    let off = if along_a_ring { uv.y - fixed } else { uv.x - fixed };
                    proptest::prop_assert!(off.abs() <= 1e-12, "crack vertex {} {:e} off the line", v, off);
                }
            }
        }
        assert_texture_continuous_up_to_translation(&cut);
    }

    /// A random circle in texture space on the textured tube (its chart the unit square,
    /// its stars curved) or on a flat grid (its texture its own x, y, or a distortion of
    /// them), with curved stars
    /// snapped or left: the cut punches a disc (two pieces) out of a mesh that stays
    /// conforming, an oriented manifold with its area (a flat star's snap and a crack
    /// edge's split on the path keep it; a curved star's snap moves it by at most what a
    /// slide along an edge can), every crack vertex on the circle in texture space, and
    /// its texture continuous across every inner edge up to the seam's translation.
    #[test]
    fn a_texture_space_circle_punches_a_disc_out_of_a_curved_or_flat_mesh(
        surface in 0..3usize,
        centre in proptest::array::uniform2(0.3f64..0.7),
        radius in 0.01f64..0.2,
        snap_curved_stars in proptest::bool::ANY,
    ) {
        let mesh = match surface {
            0 => Mesh::tube(0.2, 1.0, 24, 16).unwrap(),
            1 => Mesh::grid(16, 16, 1.0, 1.0).unwrap(),
            _ => distorted_grid(16),
        };
        let circle = CutPath::circle(Point2::new(centre[0], centre[1]), radius).unwrap();
        let options = CutOptions { snap_curved_stars, ..CutOptions::default() };
        let mut cut = mesh.clone();
        let report = cut.cut_uv(&[circle], &options).unwrap();
        proptest::prop_assert_eq!(report.pieces, 2);
        cut.check_conformity().unwrap();
        common::surfaces::assert_oriented_manifold(&cut);
        // Kept whether curved stars move or not (a moved one is lifted to keep it).
        let change = (cut.rest_area() - mesh.rest_area()).abs();
        proptest::prop_assert!(change <= 1e-12 * mesh.rest_area(), "area change {:e}", change);
        for (t, triangle) in cut.triangles().iter().enumerate() {
            for &e in &triangle.edges {
                if !cut.edge(e).unwrap().is_crack() {
                    continue;
                }
                for v in cut.edge(e).unwrap().vertices {
                    let uv = cut.uv_at(TriangleId(t as u32), v).unwrap();
                    let off = ((uv - Point2::new(centre[0], centre[1])).norm() - radius).abs();
                    proptest::prop_assert!(off <= 1e-12, "crack vertex {} {:e} off the circle", v, off);
                }
            }
        }
        assert_texture_continuous_up_to_translation(&cut);
    }
}
