//! Picking the deformed surface with a ray (a mouse's grab), and settings changed while a
//! simulation runs.

use incise::{
    Camera, CutOptions, CutPath, Material, Mesh, RefineOptions, SimConfig, Simulation, SolverKind,
    SolverSettings, VertexId,
};
use nalgebra::{Matrix4, Point2, Point3, Vector3};

mod common;

/// The top camera as a `Camera`.
fn top_camera() -> Camera {
    let (m, viewport) = common::top_camera();
    Camera::new(m, viewport).unwrap()
}

fn sheet(n: usize) -> Simulation {
    let mesh = Mesh::grid(n, n, 1.0, 1.0).unwrap();
    Simulation::new(mesh, Material::default(), SimConfig::default()).unwrap()
}

#[test]
fn a_pixels_ray_hits_the_material_point_under_it() {
    let sim = sheet(11);
    let camera = top_camera();
    // World (0.33, 0.71) is pixel (264, 232).
    let (origin, direction) = camera.ray([264.0, 232.0]).unwrap();
    let hit = sim
        .raycast(&origin, &direction)
        .unwrap()
        .expect("the sheet is under it");
    assert!((hit.point - Point3::new(0.33, 0.71, 0.0)).norm() < 1e-12);
    // At rest the deformed and the rest point coincide.
    assert!((hit.rest - hit.point).norm() < 1e-12);
    // The nearest grid vertex to (0.33, 0.71) is (0.3, 0.7), id 7 * 11 + 3.
    assert_eq!(hit.nearest_vertex, VertexId(7 * 11 + 3));
    assert!((hit.barycentric.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    let corners = sim.mesh().corners(hit.triangle).unwrap();
    let again = corners
        .iter()
        .zip(hit.barycentric)
        .fold(Vector3::zeros(), |s, (c, b)| s + c.coords * b);
    assert!((again - hit.rest.coords).norm() < 1e-12);
    // Beside the sheet the ray misses.
    let (o, d) = camera.ray([900.0, -50.0]).unwrap();
    assert_eq!(sim.raycast(&o, &d).unwrap(), None);
}

#[test]
fn the_hit_follows_the_deformed_sheet_and_maps_back_to_rest() {
    let mut sim = sheet(11);
    let top: Vec<VertexId> = (110..121).map(VertexId).collect();
    sim.set_pinned(&top, true).unwrap();
    for _ in 0..20 {
        sim.step(1.0 / 60.0).unwrap();
    }
    // Straight down through the sheet's middle: the hit lies on the sagging surface.
    let origin = Point3::new(0.5, 0.5, 10.0);
    let hit = sim.raycast(&origin, &-Vector3::z()).unwrap().unwrap();
    assert!(hit.point.z < -1e-3, "the sheet has sagged: {}", hit.point.z);
    assert!((hit.distance - (10.0 - hit.point.z)).abs() < 1e-9);
    let x = sim.mesh().triangles()[hit.triangle.index()]
        .vertices
        .map(|v| sim.positions()[v.index()]);
    let on = x
        .iter()
        .zip(hit.barycentric)
        .fold(Vector3::zeros(), |s, (c, b)| s + c.coords * b);
    assert!((on - hit.point.coords).norm() < 1e-12);
    assert!(
        hit.rest.z.abs() < 1e-15,
        "the rest point is on the flat sheet"
    );
}

#[test]
fn bad_rays_and_pixels_are_refused_by_name() {
    let sim = sheet(5);
    let err = sim
        .raycast(&Point3::new(f64::NAN, 0.0, 0.0), &Vector3::z())
        .unwrap_err();
    assert!(err.to_string().contains("origin"), "{err}");
    let err = sim
        .raycast(&Point3::origin(), &Vector3::zeros())
        .unwrap_err();
    assert!(err.to_string().contains("direction"), "{err}");
    let err = top_camera().ray([f64::INFINITY, 0.0]).unwrap_err();
    assert!(err.to_string().contains("pixel"), "{err}");
    let flat = Camera::new(Matrix4::zeros(), [10.0, 10.0]).unwrap();
    let err = flat.ray([1.0, 1.0]).unwrap_err();
    assert!(err.to_string().contains("view_projection"), "{err}");
}

#[test]
fn the_solver_and_the_cut_options_change_while_it_runs() {
    let mut sim = sheet(12);
    let top: Vec<VertexId> = (132..144).map(VertexId).collect();
    sim.set_pinned(&top, true).unwrap();
    sim.step(1.0 / 60.0).unwrap();
    let cg = SolverSettings {
        kind: SolverKind::Cg,
        ..SolverSettings::default()
    };
    sim.set_solver(cg).unwrap();
    assert_eq!(sim.config().solver, cg);
    let report = sim.step(1.0 / 60.0).unwrap();
    assert!(report.solve.iterations > 0, "CG iterates");
    let bad = SolverSettings {
        tolerance: -1.0,
        ..SolverSettings::default()
    };
    let err = sim.set_solver(bad).unwrap_err();
    assert!(err.to_string().contains("solver.tolerance"), "{err}");
    assert_eq!(
        sim.config().solver,
        cg,
        "a refused solver leaves the old one"
    );

    let unrefined = CutOptions {
        refine: None,
        ..CutOptions::default()
    };
    sim.set_cut_options(unrefined).unwrap();
    let path = CutPath::polyline(&[Point2::new(-0.1, 0.43), Point2::new(1.1, 0.47)]).unwrap();
    let report = sim.cut(&path).unwrap();
    assert!(report.refine.is_none(), "refinement is off now");
    let bad = CutOptions {
        chordal_tolerance: Some(0.0),
        refine: Some(RefineOptions::default()),
        ..CutOptions::default()
    };
    let err = sim.set_cut_options(bad).unwrap_err();
    assert!(err.to_string().contains("cut.chordal_tolerance"), "{err}");
    assert_eq!(sim.config().cut, unrefined);
}

#[test]
fn a_flat_sheet_takes_material_paths_and_a_sphere_does_not() {
    assert!(sheet(6).cuts_in_material_space());
    let sphere = Mesh::icosphere(0.5, 2).unwrap();
    let mut sim = Simulation::new(sphere, Material::default(), SimConfig::default()).unwrap();
    assert!(!sim.cuts_in_material_space());
}
