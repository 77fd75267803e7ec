//! Incremental assembly (thesis 3.20) equals a from-scratch one: after any sequence of
//! random cuts, the stiffness and mass kept up to date by each cut's delta match an
//! assembly of the final mesh at the same positions.

mod common;

use common::strategies::sheet_and_cuts;
use incise::cut::CutOptions;
use incise::fem::{Assembly, Material};
use incise::solve::SymmetricCsc;
use incise::{CutPath, Mesh, SimConfig, Simulation};
use nalgebra::{Point2, Point3};
use proptest::prelude::*;
use std::collections::BTreeMap;

/// A smooth deformation: the incremental and fresh assemblies are compared away from rest,
/// where co-rotation and the tension's stiffness matter.
fn deformed(rest: &Point3<f64>) -> Point3<f64> {
    Point3::new(
        rest.x * 1.02 + 0.03 * (2.0 * rest.y).sin(),
        rest.y * 0.99,
        0.1 * (rest.x + 0.5 * rest.y).sin(),
    )
}

fn entries(a: &SymmetricCsc) -> BTreeMap<(usize, usize), f64> {
    let mut m = BTreeMap::new();
    for c in 0..a.n() {
        for k in a.col_ptr()[c]..a.col_ptr()[c + 1] {
            *m.entry((a.rows()[k], c)).or_insert(0.0) += a.values()[k];
        }
    }
    m
}

/// Largest entry-wise difference (an entry missing on one side counts as 0) and the
/// largest entry.
fn max_difference(a: &SymmetricCsc, b: &SymmetricCsc) -> (f64, f64) {
    assert_eq!(a.n(), b.n(), "orders differ");
    let (ea, eb) = (entries(a), entries(b));
    let scale = ea.values().map(|v| v.abs()).fold(0.0, f64::max);
    let mut diff: f64 = 0.0;
    for (k, v) in &ea {
        diff = diff.max((v - eb.get(k).copied().unwrap_or(0.0)).abs());
    }
    for (k, v) in &eb {
        diff = diff.max((v - ea.get(k).copied().unwrap_or(0.0)).abs());
    }
    (diff, scale)
}

fn check(mesh: &mut Mesh, paths: &[CutPath]) -> Result<(), TestCaseError> {
    // With bending, so the stencils' incremental upkeep is checked too.
    let material = Material {
        bending: 1e-3,
        ..Material::default()
    };
    let x: Vec<Point3<f64>> = mesh.positions().iter().map(deformed).collect();
    let mut incremental = Assembly::new(mesh, &material, &x).unwrap();
    for path in paths {
        // A refused cut changes nothing (tests/cut_invariants.rs checks that).
        let Ok(report) = mesh.cut(path, &CutOptions::default()) else {
            continue;
        };
        // Old vertices keep their current positions; new and snapped ones get theirs
        // from the same deformation of their rest position.
        let x: Vec<Point3<f64>> = mesh.positions().iter().map(deformed).collect();
        incremental.apply_delta(mesh, &report.delta, &x).unwrap();
        let fresh = Assembly::new(mesh, &material, &x).unwrap();
        let (dk, sk) = max_difference(&incremental.stiffness_matrix(), &fresh.stiffness_matrix());
        prop_assert!(
            dk <= 1e-12 * sk,
            "stiffness differs by {dk:e} (scale {sk:e})"
        );
        let (dm, sm) = max_difference(&incremental.mass_matrix(), &fresh.mass_matrix());
        prop_assert!(dm <= 1e-12 * sm, "mass differs by {dm:e} (scale {sm:e})");
        // Each vertex a cut touches has its mass summed afresh, in the fresh assembly's
        // order: the lumped masses agree to the bit, and none is negative.
        prop_assert!(incremental.mass() == fresh.mass(), "lumped masses differ");
        prop_assert!(incremental.mass().iter().all(|&m| m >= 0.0));
    }
    Ok(())
}

proptest! {
    #![proptest_config(common::unpersisted(256, 2026))]

    #[test]
    fn incremental_assembly_equals_a_fresh_one((mesh, paths) in sheet_and_cuts(3)) {
        let mut mesh = mesh;
        check(&mut mesh, &paths)?;
    }

    /// The building blocks are public: a cut's delta handed to the assembly of another
    /// mesh is refused leaving it as it was, or taken in; either way nothing panics and
    /// the system built from it stays in bounds.
    #[test]
    fn a_foreign_delta_is_refused_or_taken_in_never_a_panic(
        own in common::strategies::sheet(),
        (other, paths) in sheet_and_cuts(1),
    ) {
        let material = Material::default();
        let mut assembly = Assembly::new(&own, &material, own.positions()).unwrap();
        let mut other = other;
        let Some(Ok(report)) = paths.first().map(|p| other.cut(p, &CutOptions::default()))
        else {
            return Ok(());
        };
        let before = (assembly.mass().to_vec(), assembly.stiffness_matrix());
        if assembly.apply_delta(&other, &report.delta, other.positions()).is_err() {
            prop_assert!((assembly.mass().to_vec(), assembly.stiffness_matrix()) == before);
        } else {
            let _ = assembly.refresh(other.positions());
        }
        let mut system = incise::fem::ReducedSystem::default();
        system.build(&assembly, &[], (0, 0));
        system.fill(&assembly, 1.0, 1e-3);
        let n = system.matrix.n();
        let mut y = vec![0.0; n];
        system.multiply_stiffness(&vec![1.0; n], &mut y);
        // The pattern the build made, checked again from its tables.
        let m = &system.matrix;
        prop_assert!(
            incise::solve::SparsityPattern::new(n, m.col_ptr().to_vec(), m.rows().to_vec()).is_ok()
        );
        prop_assert_eq!(m.values().len(), m.rows().len());
    }
}

#[test]
fn a_simulation_s_matrices_after_cuts_equal_a_fresh_assembly_at_its_positions() {
    let mesh = Mesh::grid(20, 20, 1.0, 1.0).unwrap();
    let mut sim = Simulation::new(mesh, Material::default(), SimConfig::default()).unwrap();
    let top: Vec<_> = (0..20).map(|i| incise::VertexId(380 + i)).collect();
    sim.set_pinned(&top, true).unwrap();
    for _ in 0..20 {
        sim.step(1.0 / 60.0).unwrap();
    }
    let a = CutPath::cubic(
        Point2::new(-0.1, 0.45),
        Point2::new(0.3, 0.7),
        Point2::new(0.6, 0.3),
        Point2::new(1.1, 0.5),
    )
    .unwrap();
    let b = CutPath::circle(Point2::new(0.5, 0.75), 0.12).unwrap();
    sim.cut(&a).unwrap();
    sim.cut(&b).unwrap();
    let fresh = Assembly::new(sim.mesh(), sim.material(), sim.positions()).unwrap();
    let (dk, sk) = max_difference(
        &sim.assembly().stiffness_matrix(),
        &fresh.stiffness_matrix(),
    );
    // The simulation's blocks for untouched elements were computed at the last step's
    // start positions; refresh both at the current positions to compare like with like.
    let mut kept = sim.assembly().clone();
    kept.refresh(sim.positions()).unwrap();
    let (dr, sr) = max_difference(&kept.stiffness_matrix(), &fresh.stiffness_matrix());
    assert!(
        dr <= 1e-12 * sr,
        "{dr:e} of {sr:e} (before the refresh: {dk:e} of {sk:e})"
    );
    let (dm, sm) = max_difference(&sim.assembly().mass_matrix(), &fresh.mass_matrix());
    assert!(dm <= 1e-12 * sm, "{dm:e} of {sm:e}");
    // New vertices start where their material point was, moving with it.
    assert!(
        sim.positions()
            .iter()
            .all(|p| p.iter().all(|c| c.is_finite()))
    );
    assert!(
        sim.velocities()
            .iter()
            .all(|v| v.iter().all(|c| c.is_finite()))
    );
}

#[test]
fn a_hanging_tube_s_matrices_after_cuts_with_curved_stars_snapped_equal_a_fresh_assembly() {
    // The tube's stars are all curved: the cuts slide vertices along their edges in rest
    // space and in the moving sleeve alike, the texture-space one splits crack edges on
    // its circle.
    let mesh = Mesh::tube(0.2, 1.0, 24, 16).unwrap();
    let top: Vec<_> = (0..24).map(|i| incise::VertexId(15 * 24 + i)).collect();
    let config = SimConfig {
        cut: CutOptions {
            snap_curved_stars: true,
            ..CutOptions::default()
        },
        ..SimConfig::default()
    };
    let mut sim = Simulation::new(mesh, Material::default(), config).unwrap();
    sim.set_pinned(&top, true).unwrap();
    for _ in 0..10 {
        sim.step(1.0 / 60.0).unwrap();
    }
    let circle = CutPath::circle(Point2::new(0.45, 0.4), 0.13).unwrap();
    let report = sim.cut_uv(&[circle]).unwrap();
    assert!(report.snapped_vertices > 0, "a curved star moved");
    assert_eq!(report.pieces, 2);
    // And a blade across the sleeve's deformed shape, whose refinement may bend the
    // surface (caps flipped across a bend, curved stars smoothed).
    let centre = sim.positions()[5 * 24].coords + sim.positions()[5 * 24 + 12].coords;
    let blade = incise::Blade::plane(
        Point3::from(centre * 0.5),
        nalgebra::Vector3::new(0.1, 0.2, 1.0),
    )
    .unwrap();
    let across = sim.cut_blade(&blade).unwrap();
    assert!(across.changed);
    let fresh = Assembly::new(sim.mesh(), sim.material(), sim.positions()).unwrap();
    let mut kept = sim.assembly().clone();
    kept.refresh(sim.positions()).unwrap();
    let (dr, sr) = max_difference(&kept.stiffness_matrix(), &fresh.stiffness_matrix());
    assert!(dr <= 1e-12 * sr, "{dr:e} of {sr:e}");
    let (dm, sm) = max_difference(&sim.assembly().mass_matrix(), &fresh.mass_matrix());
    assert!(dm <= 1e-12 * sm, "{dm:e} of {sm:e}");
    for _ in 0..5 {
        sim.step(1.0 / 60.0).unwrap();
    }
    assert!(
        sim.positions()
            .iter()
            .all(|p| p.iter().all(|c| c.is_finite()))
    );
}

/// A rational quadratic quarter arc through three points (a circle's or an ellipse's).
fn quarter(p: [(f64, f64); 3]) -> incise::curve::Segment {
    let p = p.map(|(x, y)| Point2::new(x, y));
    incise::curve::Segment::rational(&p, &[1.0, std::f64::consts::FRAC_1_SQRT_2, 1.0]).unwrap()
}

/// The case a hunt (seed 32) shrank to: after a circle, a straight cut and an ellipse on a
/// bending sheet, two vertices that no element joins any more are still opposite
/// vertices of a bending stencil. Their block, used by the stencil alone, kept the
/// removed element's part (40.5 against a largest entry of 4,773): the re-sum after a
/// cut only reset blocks that elements use.
#[test]
fn a_block_left_to_a_bending_stencil_alone_is_summed_afresh() {
    let mut mesh = Mesh::grid(11, 8, 0.2825448912020198, 0.8489453506128536).unwrap();
    let circle = CutPath::new(vec![
        quarter([
            (0.1279541038164626, 0.648583453290056),
            (0.1279541038164626, 0.6749036756592496),
            (0.10163388144726901, 0.6749036756592496),
        ]),
        quarter([
            (0.10163388144726901, 0.6749036756592496),
            (0.07531365907807541, 0.6749036756592496),
            (0.07531365907807541, 0.648583453290056),
        ]),
        quarter([
            (0.07531365907807541, 0.648583453290056),
            (0.07531365907807541, 0.6222632309208623),
            (0.10163388144726901, 0.6222632309208623),
        ]),
        quarter([
            (0.10163388144726901, 0.6222632309208623),
            (0.1279541038164626, 0.6222632309208623),
            (0.1279541038164626, 0.648583453290056),
        ]),
    ])
    .unwrap();
    let line = CutPath::polyline(&[
        Point2::new(0.23992175757029457, 1.0108965119364264),
        Point2::new(0.24314274665933952, 0.0),
    ])
    .unwrap();
    let ellipse = CutPath::new(vec![
        quarter([
            (0.11219261530434027, 0.5304704649601782),
            (-0.009461492536483845, 0.5655593668334149),
            (-0.041164507966385405, 0.4556442126937451),
        ]),
        quarter([
            (-0.041164507966385405, 0.4556442126937451),
            (-0.07286752339628697, 0.3457290585540753),
            (0.04878658444453715, 0.31064015668083866),
        ]),
        quarter([
            (0.04878658444453715, 0.31064015668083866),
            (0.17044069228536127, 0.275551254807602),
            (0.20214370771526283, 0.3854664089472718),
        ]),
        quarter([
            (0.20214370771526283, 0.3854664089472718),
            (0.2338467231451644, 0.4953815630869416),
            (0.11219261530434027, 0.5304704649601782),
        ]),
    ])
    .unwrap();
    check(&mut mesh, &[circle, line, ellipse]).unwrap();
}
