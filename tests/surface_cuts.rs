//! Cuts on any surface: closed, curved and folded meshes cut by planes, bounded blades,
//! screen strokes through a camera and surface polylines. The invariants hold as on a
//! flat sheet: an oriented 2-manifold, no flat triangle, the rest area kept, the crack on
//! the cut, and the pieces those an independent flood counts.

mod common;

use common::surfaces::{
    assert_oriented_manifold, blob, crack_points, extent, longest_edge, pieces_by_flood,
    pixels_from_stroke, random_blade, rolled, surface, tilted,
};

use incise::{
    Blade, CutOptions, CutPath, Material, Mesh, ScreenLayers, SimConfig, Simulation, SurfacePoint,
    TriangleId, VertexId,
};
use nalgebra::{Isometry3, Matrix4, Perspective3, Point2, Point3, Vector3};
use proptest::prelude::*;

proptest! {
    #![proptest_config(common::config(96))]

    /// A plane through a random surface: every invariant, and the pieces an independent
    /// flood of the uncut mesh counts.
    #[test]
    fn a_plane_cuts_any_surface_soundly(
        mesh in surface(),
        offset in prop::array::uniform3(-1.0f64..1.0),
        normal in prop::array::uniform3(-1.0f64..1.0),
        refine in any::<bool>(),
    ) {
        prop_assume!(Vector3::from(normal).norm() > 0.1);
        let (centre, size) = extent(&mesh);
        let blade = random_blade(centre, size, offset, normal);
        // Vertices within a thousandth of an edge of the plane pass the crack through them
        // (by design): the flood below judges sides exactly, so keep every vertex clear.
        let p = mesh.positions();
        let longest = mesh
            .edges()
            .iter()
            .map(|e| (p[e.vertices[1].index()] - p[e.vertices[0].index()]).norm())
            .fold(0.0, f64::max);
        let clear = p.iter().all(|x| blade.signed_distance(x).abs() > 2e-3 * longest);
        prop_assume!(clear);
        let expected = pieces_by_flood(&mesh, &blade);
        let mut cut = mesh.clone();
        let area = mesh.rest_area();
        let options = CutOptions { refine: refine.then(Default::default), ..CutOptions::default() };
        let report = cut.cut_blade(&blade, &options).unwrap();
        assert_oriented_manifold(&cut);
        prop_assert!(((cut.rest_area() - area) / area).abs() <= 1e-12);
        prop_assert_eq!(report.pieces, expected);
        prop_assert_eq!(cut.piece_count(), expected);
        for p in crack_points(&cut) {
            prop_assert!(blade.signed_distance(&p).abs() <= 1e-12 * size, "{p} off the plane");
        }
        prop_assert!(report.max_deviation <= 1e-12 * size);
    }

    /// A walk between two random points of a random surface, snapping the vertices it
    /// passes near onto its plane (curved stars too, or not): an oriented 2-manifold, the
    /// crack on the step's plane, the rest area kept (or changed no more than the moves
    /// can), and a refused walk (points on pieces no plane joins) changing nothing.
    #[test]
    fn a_surface_polyline_cuts_any_surface_soundly_with_snapping(
        mesh in surface(),
        from in (0usize..100_000, prop::array::uniform3(0.05f64..1.0)),
        to in (0usize..100_000, prop::array::uniform3(0.05f64..1.0)),
        snap_curved_stars in any::<bool>(),
    ) {
        let point = |(t, b): (usize, [f64; 3])| {
            let sum = b[0] + b[1] + b[2];
            SurfacePoint::Face {
                triangle: TriangleId((t % mesh.triangle_count()) as u32),
                bary: [b[0] / sum, b[1] / sum, b[2] / sum],
            }
        };
        let line = vec![point(from), point(to)];
        let ends: Vec<Point3<f64>> =
            line.iter().map(|p| p.position(&mesh, mesh.positions()).unwrap()).collect();
        prop_assume!((ends[1] - ends[0]).norm() > 1e-3);
        // The step's plane: through both points, holding the mean of their triangles'
        // normals.
        let normal_at = |p: &SurfacePoint| match *p {
            SurfacePoint::Face { triangle, .. } => {
                let c = mesh.corners(triangle).unwrap();
                (c[1] - c[0]).cross(&(c[2] - c[0])).normalize()
            }
            _ => unreachable!(),
        };
        let mean = normal_at(&line[0]) + normal_at(&line[1]);
        let Some(normal) = (ends[1] - ends[0]).cross(&mean).try_normalize(1e-9) else {
            return Ok(());
        };
        let options = CutOptions { snap_curved_stars, ..CutOptions::default() };
        let mut cut = mesh.clone();
        let Ok(_) = cut.cut_surface(std::slice::from_ref(&line), &options) else {
            prop_assert_eq!(cut.to_obj(), mesh.to_obj());
            return Ok(());
        };
        assert_oriented_manifold(&cut);
        // A crossing lies on the plane; an old vertex the walk passes through lies within
        // the merge's thousandth of an edge of it (snapping moves it onto the plane where
        // it may move: not a curved star's without the option), and so does the middle
        // of a crack edge at it, which the refinement may split there.
        let merge = 1e-3 * longest_edge(&mesh);
        for e in cut.edges().iter().filter(|e| e.is_crack()) {
            for v in e.vertices {
                let off = normal.dot(&(cut.positions()[v.index()] - ends[0])).abs();
                prop_assert!(off <= merge, "crack vertex {v} off the step's plane by {off:e}");
            }
        }
        // Kept whether curved stars move or not (a moved one is lifted to keep it).
        let change = (cut.rest_area() - mesh.rest_area()).abs();
        prop_assert!(change <= 1e-12 * mesh.rest_area(), "area change {change:e}");
    }

    /// A walk across an earlier cut: a plane cuts a random surface first, then a
    /// polyline joins two random points of one piece. The walk crosses the first crack
    /// as the step's plane does, so it is the walk the uncut surface has: as long, to the
    /// merging of its crossings into the first cut's vertices, never round a far side.
    #[test]
    fn a_walk_across_an_earlier_cut_is_the_walk_of_the_uncut_surface(
        mesh in surface(),
        offset in prop::array::uniform3(-1.0f64..1.0),
        normal in prop::array::uniform3(-1.0f64..1.0),
        from in (0usize..100_000, prop::array::uniform3(0.05f64..1.0)),
        to in (0usize..100_000, prop::array::uniform3(0.05f64..1.0)),
    ) {
        prop_assume!(Vector3::from(normal).norm() > 0.1);
        let exact = CutOptions { snap_fraction: 0.0, refine: None, ..CutOptions::default() };
        let point = |(t, b): (usize, [f64; 3])| {
            let t = TriangleId((t % mesh.triangle_count()) as u32);
            let c = mesh.corners(t).unwrap();
            let sum = b[0] + b[1] + b[2];
            Point3::from((c[0].coords * b[0] + c[1].coords * b[1] + c[2].coords * b[2]) / sum)
        };
        let ends = [point(from), point(to)];
        prop_assume!((ends[1] - ends[0]).norm() > 1e-3);
        let uncut_walk = |m: &Mesh| {
            let line: Vec<SurfacePoint> = ends.iter().map(|q| on_surface(m, q)).collect();
            let mut cut = m.clone();
            cut.cut_surface(&[line], &exact).map(|_| cut.crack_length() - m.crack_length())
        };
        let Ok(alone) = uncut_walk(&mesh) else {
            return Ok(());
        };
        let (centre, size) = extent(&mesh);
        let mut first = mesh.clone();
        first.cut_blade(&random_blade(centre, size, offset, normal), &exact).unwrap();
        let pieces = first.components();
        let piece = |q: &Point3<f64>| match on_surface(&first, q) {
            SurfacePoint::Face { triangle, .. } => pieces.of_triangle[triangle.index()],
            _ => unreachable!(),
        };
        prop_assume!(piece(&ends[0]) == piece(&ends[1]));
        let across = uncut_walk(&first);
        prop_assert!(across.is_ok(), "{:?}", across);
        let across = across.unwrap();
        let merge = 1e-3 * longest_edge(&mesh);
        prop_assert!(
            (across - alone).abs() <= merge,
            "the walk across the first cut {across}, on the uncut surface {alone}"
        );
    }

    /// Random sequences of cuts of a random surface, with the default options (snapping,
    /// refinement): planes, and surface polylines between random points of the mesh as
    /// it is by then (so walks cross the cracks before them, close loops, end on them).
    /// After each cut an oriented 2-manifold with its rest area; a refused cut leaves
    /// the mesh as it was.
    #[test]
    fn random_sequences_of_surface_cuts_keep_the_surface_sound(
        mesh in surface(),
        cuts in prop::collection::vec(
            (
                any::<bool>(),
                prop::array::uniform3(-1.0f64..1.0),
                prop::array::uniform3(-1.0f64..1.0),
                prop::collection::vec(
                    (0usize..100_000, prop::array::uniform3(0.05f64..1.0)),
                    2..4,
                ),
            ),
            1..5,
        ),
    ) {
        let (centre, size) = extent(&mesh);
        let area = mesh.rest_area();
        let mut cut = mesh.clone();
        for (plane, offset, normal, points) in cuts {
            let before = cut.clone();
            let result = if plane {
                if Vector3::from(normal).norm() < 0.1 {
                    continue;
                }
                let blade = random_blade(centre, size, offset, normal);
                cut.cut_blade(&blade, &CutOptions::default())
            } else {
                let line: Vec<SurfacePoint> = points
                    .iter()
                    .map(|&(t, b)| {
                        let sum = b[0] + b[1] + b[2];
                        SurfacePoint::Face {
                            triangle: TriangleId((t % cut.triangle_count()) as u32),
                            bary: b.map(|x| x / sum),
                        }
                    })
                    .collect();
                cut.cut_surface(&[line], &CutOptions::default())
            };
            match result {
                Ok(_) => {
                    assert_oriented_manifold(&cut);
                    let change = (cut.rest_area() - area).abs();
                    prop_assert!(change <= 1e-12 * area, "area change {change:e}");
                }
                Err(_) => prop_assert!(cut == before, "a refused cut changed the mesh"),
            }
        }
    }

    /// A disc blade cuts only what it reaches: the crack lies on the plane, inside the disc.
    #[test]
    fn a_bounded_blade_cuts_only_within_its_disc(
        mesh in surface(),
        offset in prop::array::uniform3(-1.0f64..1.0),
        normal in prop::array::uniform3(-1.0f64..1.0),
        radius in 0.05f64..0.6,
    ) {
        prop_assume!(Vector3::from(normal).norm() > 0.1);
        let (centre, size) = extent(&mesh);
        let plane = random_blade(centre, size, offset, normal);
        let disc = Blade::disc(plane.point(), plane.normal(), radius * size).unwrap();
        let mut cut = mesh.clone();
        let area = mesh.rest_area();
        cut.cut_blade(&disc, &CutOptions::default()).unwrap();
        assert_oriented_manifold(&cut);
        prop_assert!(((cut.rest_area() - area) / area).abs() <= 1e-12);
        for p in crack_points(&cut) {
            // A crossing within a thousandth of an edge of a vertex is that vertex.
            prop_assert!(disc.signed_distance(&p).abs() <= 1e-3 * size, "{p} off the plane");
            prop_assert!((p - disc.point()).norm() <= radius * size * (1.0 + 1e-9) + 1e-3 * size);
        }
    }
}

#[test]
fn a_plane_through_vertices_and_along_edges_cuts_a_tube_in_two() {
    // The plane z = 1 holds a whole ring of the tube's vertices and edges.
    let mut tube = Mesh::tube(0.5, 2.0, 16, 5).unwrap();
    let blade = Blade::plane(Point3::new(0.0, 0.0, 1.0), Vector3::z()).unwrap();
    let report = tube.cut_blade(&blade, &CutOptions::default()).unwrap();
    assert_eq!(report.pieces, 2);
    assert_eq!(report.crack_edges, 16);
    assert_oriented_manifold(&tube);
}

#[test]
fn a_blade_that_misses_changes_nothing() {
    let mut sphere = Mesh::icosphere(1.0, 2).unwrap();
    let before = sphere.to_obj();
    let far = Blade::plane(Point3::new(0.0, 0.0, 5.0), Vector3::z()).unwrap();
    let report = sphere.cut_blade(&far, &CutOptions::default()).unwrap();
    assert!(!report.changed);
    assert_eq!(sphere.to_obj(), before);
}

#[test]
fn a_material_space_cut_of_a_closed_surface_is_refused_naming_the_path() {
    let mut sphere = Mesh::icosphere(1.0, 2).unwrap();
    let before = sphere.to_obj();
    let circle = CutPath::circle(Point2::new(0.0, 0.0), 0.5).unwrap();
    let err = sphere
        .cut(&circle, &CutOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        err.starts_with("path:") && err.contains("one-to-one"),
        "{err}"
    );
    assert_eq!(sphere.to_obj(), before);
    // A rest shape rolled over itself is refused too; a flat sheet is not.
    let mut roll = rolled(20, 1.3);
    assert!(roll.cut(&circle, &CutOptions::default()).is_err());
    let mut sheet = Mesh::grid(10, 10, 1.0, 1.0).unwrap();
    assert!(sheet.cut(&circle, &CutOptions::default()).is_ok());
}

#[test]
fn a_surface_polyline_cuts_along_its_points_and_walks_between_points_apart() {
    let mut sphere = Mesh::icosphere(1.0, 2).unwrap();
    // A slit through the middles of two neighbouring triangles across their shared edge.
    let t = TriangleId(0);
    let tri = *sphere.triangle(t).unwrap();
    let edge = sphere.edge(tri.edges[0]).unwrap();
    let n = edge.other_triangle(t).unwrap();
    let third = [1.0 / 3.0; 3];
    let line = vec![
        SurfacePoint::Face {
            triangle: t,
            bary: third,
        },
        SurfacePoint::Edge {
            from: tri.vertices[0],
            to: tri.vertices[1],
            t: 0.5,
        },
        SurfacePoint::Face {
            triangle: n,
            bary: third,
        },
    ];
    let report = sphere.cut_surface(&[line], &CutOptions::default()).unwrap();
    assert_eq!(report.pieces, 1);
    assert_eq!(report.crack_edges, 2);
    assert_oriented_manifold(&sphere);
    // Points apart are joined by a walk along the surface.
    let far = vec![
        SurfacePoint::Face {
            triangle: TriangleId(0),
            bary: third,
        },
        SurfacePoint::Face {
            triangle: TriangleId(70),
            bary: third,
        },
    ];
    let before_area = sphere.rest_area();
    let report = sphere.cut_surface(&[far], &CutOptions::default()).unwrap();
    assert_eq!(report.pieces, 1, "a slit");
    assert!(report.crack_edges > 2);
    assert_oriented_manifold(&sphere);
    assert!((sphere.rest_area() - before_area).abs() < 1e-12);
}

/// The point `q` of `mesh`'s rest surface, on the triangle nearest it.
fn on_surface(mesh: &Mesh, q: &Point3<f64>) -> SurfacePoint {
    let (mut best, mut at) = (f64::INFINITY, SurfacePoint::Vertex(VertexId(0)));
    for t in (0..mesh.triangle_count()).map(|t| TriangleId(t as u32)) {
        let c = mesh.corners(t).unwrap();
        let n = (c[1] - c[0]).cross(&(c[2] - c[0]));
        let area =
            |a: &Point3<f64>, b: &Point3<f64>| (b - a).cross(&(q - a)).dot(&n) / n.norm_squared();
        let bary = [area(&c[1], &c[2]), area(&c[2], &c[0]), area(&c[0], &c[1])];
        let inside = bary.iter().all(|&b| b >= 0.0);
        let off = (q - c[0]).dot(&n).abs() / n.norm();
        if inside && off < best {
            let sum = bary[0] + bary[1] + bary[2];
            (best, at) = (
                off,
                SurfacePoint::Face {
                    triangle: t,
                    bary: bary.map(|b| b / sum),
                },
            );
        }
    }
    at
}

/// The point of the flat unit grid `grid` (vertex ids as `Mesh::grid`'s) at material
/// (x, y), as a point on the triangle holding it.
fn on_grid(grid: &Mesh, x: f64, y: f64) -> SurfacePoint {
    let q = Point2::new(x, y);
    (0..grid.triangle_count())
        .map(|t| TriangleId(t as u32))
        .find_map(|t| {
            let c = grid.corners(t).unwrap().map(|p| p.xy());
            let area = |a: Point2<f64>, b: Point2<f64>, c: Point2<f64>| (b - a).perp(&(c - a));
            let whole = area(c[0], c[1], c[2]);
            let bary = [
                area(q, c[1], c[2]) / whole,
                area(c[0], q, c[2]) / whole,
                area(c[0], c[1], q) / whole,
            ];
            bary.iter()
                .all(|&b| b > 0.0)
                .then_some(SurfacePoint::Face { triangle: t, bary })
        })
        .unwrap()
}

#[test]
fn a_walk_passing_a_hair_from_vertices_snaps_them_onto_its_plane_and_leaves_no_sliver() {
    let n = 10;
    let flat = Mesh::grid(n, n, 1.0, 1.0).unwrap();
    // From (0.03, 0.31) to (0.97, y), passing 2% of an edge above vertex (4/9, 3/9).
    let (a, v) = (
        Point2::new(0.03, 0.31),
        Point2::new(4.0 / 9.0, 3.0 / 9.0 + 0.02 / 9.0),
    );
    let y = a.y + (v.y - a.y) / (v.x - a.x) * (0.97 - a.x);
    let line = vec![on_grid(&flat, a.x, a.y), on_grid(&flat, 0.97, y)];
    for mesh in [flat.clone(), tilted(n, [0.4, -0.7, 0.3])] {
        let ends = line
            .iter()
            .map(|p| p.position(&mesh, mesh.positions()).unwrap());
        let ends: Vec<Point3<f64>> = ends.collect();
        let mut cut = mesh.clone();
        let report = cut
            .cut_surface(std::slice::from_ref(&line), &CutOptions::default())
            .unwrap();
        assert!(report.snapped_vertices >= 1);
        let worst = report.refine.unwrap().after.aspect_ratio.max;
        assert!(worst <= 3.0 + 1e-9, "worst aspect ratio {worst}");
        // The crack lies on the walk: the sheet's line between the two points.
        let along = (ends[1] - ends[0]).normalize();
        for p in crack_points(&cut) {
            let off = (p - ends[0]) - along * (p - ends[0]).dot(&along);
            assert!(off.norm() <= 1e-12, "{p} off the walk by {:e}", off.norm());
        }
        assert!((cut.rest_area() - mesh.rest_area()).abs() <= 1e-12 * mesh.rest_area());
        // The crack ends at the user's points, which snapping did not move.
        for end in &ends {
            let nearest = cut
                .positions()
                .iter()
                .map(|p| (p - end).norm())
                .fold(1.0, f64::min);
            assert!(nearest <= 1e-12, "no vertex at the point {end}");
        }
        assert_oriented_manifold(&cut);
        // Without snapping, the vertex stays and a sliver beside it.
        let mut unsnapped = mesh.clone();
        let options = CutOptions {
            snap_fraction: 0.0,
            ..CutOptions::default()
        };
        let report = unsnapped
            .cut_surface(std::slice::from_ref(&line), &options)
            .unwrap();
        assert!(report.refine.unwrap().after.aspect_ratio.max > 10.0);
    }
}

#[test]
fn a_closed_surface_polyline_of_three_points_walks_around_a_sphere_and_cuts_it_in_two() {
    let mut sphere = Mesh::icosphere(1.0, 3).unwrap();
    // The triangle under each of three points on a tilted great circle.
    let find = |target: Vector3<f64>| {
        let t = (0..sphere.triangle_count())
            .map(|t| TriangleId(t as u32))
            .max_by(|&a, &b| {
                let c = |t: TriangleId| {
                    let p = sphere.corners(t).unwrap();
                    ((p[0].coords + p[1].coords + p[2].coords) / 3.0)
                        .normalize()
                        .dot(&target)
                };
                c(a).total_cmp(&c(b))
            })
            .unwrap();
        SurfacePoint::Face {
            triangle: t,
            bary: [1.0 / 3.0; 3],
        }
    };
    let ring: Vec<SurfacePoint> = [0.0f64, 2.1, 4.2, 0.0]
        .iter()
        .map(|a| find(Vector3::new(a.cos(), a.sin(), 0.3 * a.cos()).normalize()))
        .collect();
    let report = sphere.cut_surface(&[ring], &CutOptions::default()).unwrap();
    assert_eq!(report.pieces, 2);
    assert_oriented_manifold(&sphere);
    // A walk between the two halves finds no way.
    let halves = sphere.components();
    let on = |piece: u32| {
        let t = halves.of_triangle.iter().position(|&c| c == piece).unwrap();
        SurfacePoint::Face {
            triangle: TriangleId(t as u32),
            bary: [1.0 / 3.0; 3],
        }
    };
    let apart = vec![on(0), on(1)];
    let before = sphere.to_obj();
    let err = sphere
        .cut_surface(&[apart], &CutOptions::default())
        .unwrap_err()
        .to_string();
    assert!(err.contains("polylines[0][0..2]"), "{err}");
    assert_eq!(sphere.to_obj(), before);
}

#[test]
fn a_walk_crosses_a_crack_on_its_way_rather_than_going_round_the_far_side() {
    // A tube slit along its axis (in texture space), then a polyline across the slit:
    // the near way between its points crosses the slit.
    let mut tube = Mesh::tube(0.2, 1.0, 24, 21).unwrap();
    let slit = CutPath::polyline(&[Point2::new(0.5, 0.3), Point2::new(0.5, 0.7)]).unwrap();
    tube.cut_uv(&[slit], &CutOptions::default()).unwrap();
    let nearest = |mesh: &Mesh, angle: f64| {
        let q = Point3::new(0.2 * angle.cos(), 0.2 * angle.sin(), 0.5);
        let t = (0..mesh.triangle_count())
            .map(|t| TriangleId(t as u32))
            .min_by(|&a, &b| {
                let d = |t: TriangleId| {
                    let c = mesh.corners(t).unwrap();
                    (Point3::from((c[0].coords + c[1].coords + c[2].coords) / 3.0) - q).norm()
                };
                d(a).total_cmp(&d(b))
            })
            .unwrap();
        SurfacePoint::Face {
            triangle: t,
            bary: [1.0 / 3.0; 3],
        }
    };
    let turn = std::f64::consts::TAU;
    let line = vec![nearest(&tube, 0.42 * turn), nearest(&tube, 0.58 * turn)];
    let ends: Vec<Point3<f64>> = line
        .iter()
        .map(|p| p.position(&tube, tube.positions()).unwrap())
        .collect();
    let (before, area) = (tube.crack_length(), tube.rest_area());
    let report = tube.cut_surface(&[line], &CutOptions::default()).unwrap();
    assert_eq!(report.pieces, 1, "a cross of two slits");
    assert_oriented_manifold(&tube);
    assert!((tube.rest_area() - area).abs() < 1e-12);
    // The new crack is the near arc (a little longer than its chord), not the far one.
    let chord = (ends[1] - ends[0]).norm();
    let grown = tube.crack_length() - before;
    assert!(
        grown > chord && grown < 1.2 * chord,
        "{grown} for a chord of {chord}"
    );
}

#[test]
fn a_step_between_points_whose_normals_are_opposite_is_refused_naming_it() {
    // Two points facing away from each other across a tube: the mean of their normals
    // is nil, and the plane rounding would give it is no plane the step asks for.
    let tube = Mesh::tube(0.2, 1.6, 16, 3).unwrap();
    let facing = |x: f64, z: f64| on_surface(&tube, &Point3::new(x, 0.0, z));
    let line = vec![facing(0.2, 1.1), facing(-0.2, 0.7)];
    let mut cut = tube.clone();
    let err = cut
        .cut_surface(&[line], &CutOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("polylines[0][0..2]") && err.contains("opposite"),
        "{err}"
    );
    assert_eq!(cut.to_obj(), tube.to_obj());
}

/// A perspective camera on the y axis looking at the origin, 800 x 800 pixels.
fn side_camera() -> Matrix4<f64> {
    Perspective3::new(1.0, 0.8, 0.1, 100.0).to_homogeneous()
        * Isometry3::look_at_rh(
            &Point3::new(0.0, -4.0, 0.0),
            &Point3::origin(),
            &Vector3::z(),
        )
        .to_homogeneous()
}

#[test]
fn a_screen_stroke_across_a_sphere_cuts_both_sides_or_the_nearest_only() {
    let clicks = [
        [50.0, 300.0],
        [250.0, 300.0],
        [550.0, 300.0],
        [750.0, 300.0],
    ];
    let sphere = Mesh::icosphere(1.0, 3).unwrap();
    let mut through =
        Simulation::new(sphere.clone(), Material::default(), SimConfig::default()).unwrap();
    let report = through
        .cut_screen_layers(&side_camera(), [800.0, 800.0], &clicks, ScreenLayers::All)
        .unwrap();
    assert_eq!(report.pieces, 2, "the cap comes off");
    assert!(report.max_deviation <= 0.25, "{} px", report.max_deviation);
    // Every crack vertex lies on the plane through the eye and the stroke's row: the
    // row 300 of 800 is a quarter of the way up the view's half-height.
    let eye = Point3::new(0.0, -4.0, 0.0);
    let slope = (0.4f64).tan() * 0.25;
    for p in crack_points(through.mesh()) {
        let expected = eye.z + slope * (p.y - eye.y);
        assert!((p.z - expected).abs() < 1e-9, "{p} off the stroke's plane");
    }
    assert!(crack_points(through.mesh()).iter().any(|p| p.y > 0.5));
    let mut nearest = Simulation::new(sphere, Material::default(), SimConfig::default()).unwrap();
    let report = nearest
        .cut_screen_layers(
            &side_camera(),
            [800.0, 800.0],
            &clicks,
            ScreenLayers::Nearest,
        )
        .unwrap();
    assert_eq!(report.pieces, 1);
    assert!(report.crack_edges > 0);
    assert!(
        crack_points(nearest.mesh()).iter().all(|p| p.y < 0.0),
        "the back is cut"
    );
}

#[test]
fn a_closed_sphere_at_rest_feels_no_force_with_or_without_bending() {
    let config = SimConfig {
        gravity: Vector3::zeros(),
        ..SimConfig::default()
    };
    for bending in [0.0, 1e-3] {
        let material = Material {
            bending,
            ..Material::default()
        };
        let mut sim = Simulation::new(Mesh::icosphere(1.0, 2).unwrap(), material, config).unwrap();
        assert_eq!(sim.assembly().bending_stencils() > 0, bending > 0.0);
        assert!(sim.energy().elastic.abs() < 1e-12, "{:?}", sim.energy());
        let fastest = common::fastest_after_steps(&mut sim, 10, 0.01);
        assert!(fastest < 1e-10, "bending {bending}: {fastest}");
    }
}

#[test]
fn a_sphere_curved_at_rest_turned_rigidly_feels_no_bending_force() {
    // Its rest curvature turns with it (co-rotated): a rigid turn of a curved surface
    // stores no energy and makes no force.
    let config = SimConfig {
        gravity: Vector3::zeros(),
        ..SimConfig::default()
    };
    let material = Material {
        bending: 1e-2,
        ..Material::default()
    };
    let sim = Simulation::new(Mesh::icosphere(1.0, 2).unwrap(), material, config).unwrap();
    let turn = nalgebra::Rotation3::from_axis_angle(&Vector3::x_axis(), 0.6)
        * nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), 0.4);
    let mut s = sim.snapshot();
    for p in &mut s.positions {
        *p = (turn * Point3::from(*p)).coords.into();
    }
    let mut sim = Simulation::from_snapshot(s).unwrap();
    assert!(sim.energy().elastic.abs() < 1e-9, "{:?}", sim.energy());
    let fastest = common::fastest_after_steps(&mut sim, 10, 0.01);
    assert!(fastest < 1e-8, "{fastest}");
}

#[test]
fn a_hanging_sphere_cut_mid_run_stays_finite_and_its_lower_part_falls() {
    let mesh = Mesh::icosphere(0.5, 3).unwrap();
    let mut sim = Simulation::new(mesh, Material::default(), SimConfig::default()).unwrap();
    let top: Vec<VertexId> = (0..sim.mesh().vertex_count())
        .map(|v| VertexId(v as u32))
        .filter(|v| sim.positions()[v.index()].z > 0.45)
        .collect();
    sim.set_pinned(&top, true).unwrap();
    for _ in 0..20 {
        sim.step(1.0 / 60.0).unwrap();
    }
    let blade = Blade::plane(Point3::new(0.0, 0.0, 0.05), Vector3::z()).unwrap();
    let report = sim.cut_blade(&blade).unwrap();
    assert_eq!(report.pieces, 2);
    assert!(common::render_buffers_are_fresh(&sim));
    // The crack lies on the blade in the world: the crossings were found in the current
    // positions.
    let mesh = sim.mesh();
    for e in mesh.edges().iter().filter(|e| e.is_crack()) {
        for v in e.vertices {
            let d = blade.signed_distance(&sim.positions()[v.index()]);
            assert!(d.abs() < 1e-3 * 0.1, "vertex {v} is {d:e} off the blade");
        }
    }
    let lower_z = |sim: &Simulation| {
        sim.positions()
            .iter()
            .map(|p| p.z)
            .fold(f64::INFINITY, f64::min)
    };
    let before = lower_z(&sim);
    for _ in 0..30 {
        sim.step(1.0 / 60.0).unwrap();
    }
    let energy = sim.energy();
    assert!(energy.total().is_finite());
    assert!(
        sim.positions()
            .iter()
            .all(|p| p.iter().all(|c| c.is_finite()))
    );
    assert!(lower_z(&sim) < before - 0.05, "the cut-off part falls");
}

proptest! {
    #![proptest_config(common::config(48))]

    /// A stroke of four random clicks through a camera looking at a random closed or
    /// curved surface from a random side: the mesh stays an oriented manifold with its
    /// area (changed, with curved stars snapped, by no more than the moves can), and
    /// every crack vertex projects onto the stroke (within the crack's quarter pixel,
    /// and the merge of a crossing a hair from a vertex).
    #[test]
    fn a_screen_stroke_cuts_any_surface_along_the_stroke(
        mesh in prop_oneof![
            (1usize..=2).prop_map(|k| Mesh::icosphere(1.0, k).unwrap()),
            (0.25f64..0.5, 10usize..20, 6usize..10)
                .prop_map(|(minor, a, b)| Mesh::torus(1.0, minor, a, b).unwrap()),
            (1usize..=2, prop::array::uniform3(-2.0f64..2.0)).prop_map(|(k, b)| blob(k, b)),
            (12usize..24, 1.05f64..1.5).prop_map(|(n, t)| rolled(n, t)),
        ],
        eye in prop::array::uniform3(-1.0f64..1.0),
        clicks in prop::array::uniform4(prop::array::uniform2(150.0f64..650.0)),
        nearest in any::<bool>(),
        snap_curved_stars in any::<bool>(),
    ) {
        let eye = Vector3::from(eye);
        prop_assume!(eye.norm() > 0.2);
        let (centre, size) = extent(&mesh);
        let eye = centre + eye.normalize() * 2.5 * size;
        let up = if eye.x.abs() + eye.y.abs() > 1e-3 { Vector3::z() } else { Vector3::x() };
        let camera = Perspective3::new(1.0, 0.9, 0.01 * size, 20.0 * size).to_homogeneous()
            * Isometry3::look_at_rh(&eye, &centre, &up).to_homogeneous();
        let cut = CutOptions { snap_curved_stars, ..CutOptions::default() };
        let config = SimConfig { cut, ..SimConfig::default() };
        let mut sim = Simulation::new(mesh, Material::default(), config).unwrap();
        let area = sim.mesh().rest_area();
        let layers = if nearest { ScreenLayers::Nearest } else { ScreenLayers::All };
        let report = sim.cut_screen_layers(&camera, [800.0, 800.0], &clicks, layers).unwrap();
        let mesh = sim.mesh();
        assert_oriented_manifold(mesh);
        prop_assert!((mesh.rest_area() - area).abs() <= 1e-12 * area);
        prop_assert!(report.max_deviation <= 0.25);
        let camera = incise::Camera::new(camera, [800.0, 800.0]).unwrap();
        for e in mesh.edges().iter().filter(|e| e.is_crack()) {
            for v in e.vertices {
                let x = sim.positions()[v.index()];
                let ndc = camera.project(&x).unwrap();
                let px = [(ndc.x + 1.0) * 400.0, (1.0 - ndc.y) * 400.0];
                let d = pixels_from_stroke(&clicks, px);
                prop_assert!(d <= 1.0, "crack vertex {v} is {d} px from the stroke");
            }
        }
    }
}

#[test]
fn a_stroke_that_misses_the_model_changes_nothing_and_a_degenerate_camera_is_refused() {
    let sphere = Mesh::icosphere(1.0, 2).unwrap();
    let mut sim = Simulation::new(sphere, Material::default(), SimConfig::default()).unwrap();
    let before = sim.mesh().to_obj();
    // Across the top corner of the view, far from the sphere in the middle.
    let clicks = [[5.0, 5.0], [40.0, 8.0], [80.0, 6.0], [120.0, 9.0]];
    let report = sim
        .cut_screen_layers(&side_camera(), [800.0, 800.0], &clicks, ScreenLayers::All)
        .unwrap();
    assert!(!report.changed);
    assert_eq!(sim.mesh().to_obj(), before);
    let flat = Matrix4::zeros();
    let err = sim
        .cut_screen_layers(&flat, [800.0, 800.0], &clicks, ScreenLayers::Nearest)
        .unwrap_err()
        .to_string();
    assert!(err.contains("view_projection"), "{err}");
    let err = Blade::plane(Point3::new(0.0, f64::INFINITY, 0.0), Vector3::z())
        .unwrap_err()
        .to_string();
    assert!(err.contains("point[1]"), "{err}");
    assert_eq!(sim.mesh().to_obj(), before);
}

#[test]
fn a_flat_sheet_is_cut_alike_in_any_orientation() {
    // Snapping, flips and smoothing work in the sheet's own plane, wherever it faces: the
    // same blade across the sheet, turned with it, gives the same cut.
    let axis = [0.4, -0.3, 0.2];
    let turn = nalgebra::Rotation3::new(Vector3::from(axis));
    let mut tilted = tilted(30, axis);
    let mut flat = Mesh::grid(30, 30, 1.0, 1.0).unwrap();
    let (point, normal) = (Point3::new(0.43, 0.3, 0.0), Vector3::new(1.0, 0.37, 0.0));
    let a = flat
        .cut_blade(
            &Blade::plane(point, normal).unwrap(),
            &CutOptions::default(),
        )
        .unwrap();
    let b = tilted
        .cut_blade(
            &Blade::plane(turn * point, turn * normal).unwrap(),
            &CutOptions::default(),
        )
        .unwrap();
    assert!(a.snapped_vertices > 0);
    assert_eq!(
        (a.crossed_triangles, a.snapped_vertices, a.new_triangles),
        (b.crossed_triangles, b.snapped_vertices, b.new_triangles)
    );
    let (qa, qb) = (a.refine.unwrap(), b.refine.unwrap());
    assert_eq!(qa.moved_vertices.len(), qb.moved_vertices.len());
    assert!((qa.after.aspect_ratio.mean - qb.after.aspect_ratio.mean).abs() < 1e-9);
    assert!((qa.after.aspect_ratio.max - qb.after.aspect_ratio.max).abs() < 1e-9);
}

#[test]
fn a_surface_cut_in_a_simulation_never_moves_a_pinned_vertex() {
    // Every vertex pinned: neither snapping nor the refinement's smoothing may move one
    // in rest space, whatever the source, but along the outline between two pinned
    // outline neighbours (a sheet held by a rod), where it stays on the pinned line.
    let sheet = Mesh::grid(12, 12, 1.0, 1.0).unwrap();
    let mut sim = Simulation::new(sheet, Material::default(), SimConfig::default()).unwrap();
    let all: Vec<VertexId> = (0..sim.mesh().vertex_count() as u32)
        .map(VertexId)
        .collect();
    sim.set_pinned(&all, true).unwrap();
    let before: Vec<Point3<f64>> = sim.mesh().positions().to_vec();
    // A walk whose crack the refinement smooths beside on an unpinned sheet.
    let far = vec![
        SurfacePoint::Face {
            triangle: TriangleId(0),
            bary: [0.2, 0.5, 0.3],
        },
        SurfacePoint::Face {
            triangle: TriangleId(150),
            bary: [0.6, 0.2, 0.2],
        },
    ];
    let mut free = Mesh::grid(12, 12, 1.0, 1.0).unwrap();
    let smoothed = free
        .cut_surface(std::slice::from_ref(&far), &CutOptions::default())
        .unwrap();
    assert!(!smoothed.refine.unwrap().moved_vertices.is_empty());
    sim.cut_surface(&[far]).unwrap();
    let blade = Blade::plane(Point3::new(0.52, 0.0, 0.0), Vector3::new(1.0, 0.3, 0.0)).unwrap();
    sim.cut_blade(&blade).unwrap();
    for (v, p) in before.iter().enumerate() {
        let now = sim.mesh().positions()[v];
        let along_the_rod = |k: usize| now[k] == p[k] && (p[k] == 0.0 || p[k] == 1.0);
        assert!(
            now == *p || (now.z == p.z && (along_the_rod(0) || along_the_rod(1))),
            "pinned vertex {v} moved from {p} to {now}"
        );
    }
}
